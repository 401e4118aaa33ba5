// libFuzzer target: the .slo loader on arbitrary bytes; a program it accepts is disassembled,
// re-encoded, run over one small grid, and a surface shader renders a tiny image as well.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "runtime/bytecode.h"
#include "runtime/grid.h"
#include "runtime/render/render.h"

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail) {
    std::fprintf(stderr, "slo_fuzz: %s: %s\n", what, detail.c_str());
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace mortar;
    bc::Program program;
    std::string error;
    if (!bc::deserialize(data, size, program, error)) {
        // A regression input that no longer loads (the format or the builtin table changed) tests
        // nothing any more: tools/sanitize_and_fuzz.sh sets this to have it remade.
        static const bool must_load = std::getenv("MORTAR_SLO_FUZZ_MUST_LOAD") != nullptr;
        if (must_load) fail("this input no longer loads; remake it (docs/architecture.md)", error);
        return 0;
    }
    // What the loader accepts, the verifier accepts, and its encoding loads back to the same bytes.
    if (!bc::verify(program, error)) fail("deserialize accepted a program that verify rejects", error);
    std::vector<uint8_t> bytes = bc::serialize(program);
    bc::Program again;
    if (!bc::deserialize(bytes.data(), bytes.size(), again, error)) fail("a re-encoded program does not load", error);
    if (bc::serialize(again) != bytes) fail("re-encoding is not stable", "");
    std::string listing = bc::disassemble(program, [](const std::string&, uint32_t) { return std::string("// line"); });
    // The verifier bounds one VM's registers (Limits::kMaxVmBytes, 256 MiB); zeroing that much for
    // every input would starve the search, so programs above 64 MiB are loaded but not run.
    uint64_t floats = 0;
    for (const bc::Register& r : program.regs)
        floats += static_cast<uint64_t>(bc::components(r.kind)) * r.length * (r.varying ? kGridSize : 1);
    if (floats > (uint64_t{64} << 20) / sizeof(float)) return 0;
    // A runtime error (an exhausted budget, a missing builtin) is an answer; only a crash is a bug.
    GridOptions options;
    options.width = options.height = 4;
    options.tile_width = options.tile_height = 4;
    options.instruction_budget = 5000;
    GridResult result;
    run_grid(program, options, result, error);
    // The renderer binds globals by its own code, as slrender runs a surface shader from a .slo.
    if (program.kind == bc::ShaderKind::Surface) {
        render::ShaderInstance surface;
        surface.program = std::move(program);
        render::RenderOptions render_options;
        render_options.width = render_options.height = 4;
        render_options.instruction_budget = 5000;
        render::Image image;
        render::RenderStats stats;
        render::render(surface, {}, render_options, image, stats, error);
    }
    return 0;
}
