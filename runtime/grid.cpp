// The grid runner.
#include "runtime/grid.h"

#include <algorithm>
#include <array>

#include <fmt/format.h>

namespace mortar {

namespace {

struct Point {
    float u, v;
};

// Fills every global the shader uses for the points of one tile.
void bind_globals(Vm& vm, const std::vector<Point>& pts, int w, int h) {
    const float du = w > 1 ? 1.0f / static_cast<float>(w - 1) : 1.0f;
    const float dv = h > 1 ? 1.0f / static_cast<float>(h - 1) : 1.0f;
    auto fill = [&](const char* name, auto value_at) {
        float* g = vm.global(name);
        if (!g) return;
        bool varying = vm.global_is_varying(name);
        size_t lanes = varying ? pts.size() : 1;
        int comps = 0;
        for (const auto& gl : vm.program().globals)
            if (vm.program().str(gl.name) == name) comps = bc::components(vm.program().regs[gl.reg].kind);
        for (size_t i = 0; i < lanes; ++i) {
            std::array<float, 3> v = value_at(pts[i]);
            for (int c = 0; c < comps; ++c) g[varying ? i + static_cast<size_t>(c) * kGridSize : static_cast<size_t>(c)] = v[static_cast<size_t>(c)];
        }
    };
    using A = std::array<float, 3>;
    fill("u", [](Point p) { return A{p.u, 0, 0}; });
    fill("v", [](Point p) { return A{p.v, 0, 0}; });
    fill("s", [](Point p) { return A{p.u, 0, 0}; });
    fill("t", [](Point p) { return A{p.v, 0, 0}; });
    fill("du", [&](Point) { return A{du, 0, 0}; });
    fill("dv", [&](Point) { return A{dv, 0, 0}; });
    fill("P", [](Point p) { return A{p.u, p.v, 0}; });
    fill("Ps", [](Point p) { return A{p.u, p.v, 0}; });
    fill("dPdu", [](Point) { return A{1, 0, 0}; });
    fill("dPdv", [](Point) { return A{0, 1, 0}; });
    fill("N", [](Point) { return A{0, 0, -1}; });
    fill("Ng", [](Point) { return A{0, 0, -1}; });
    fill("E", [](Point) { return A{0, 0, -1}; });
    fill("I", [](Point p) { return A{p.u, p.v, 1}; });
    fill("Cs", [](Point) { return A{1, 1, 1}; });
    fill("Os", [](Point) { return A{1, 1, 1}; });
    fill("Ci", [](Point) { return A{0, 0, 0}; });
    fill("Oi", [](Point) { return A{0, 0, 0}; });
    fill("L", [](Point) { return A{0, 0, 0}; });
    fill("Cl", [](Point) { return A{0, 0, 0}; });
    fill("Ol", [](Point) { return A{0, 0, 0}; });
    fill("ncomps", [](Point) { return A{3, 0, 0}; });
    fill("alpha", [](Point) { return A{1, 0, 0}; });
    fill("time", [](Point) { return A{0, 0, 0}; });
    fill("dtime", [](Point) { return A{0, 0, 0}; });
    fill("dPdtime", [](Point) { return A{0, 0, 0}; });
}

// Where to read a captured name: a global or a parameter, its register and its layout.
struct Capture {
    std::string name;
    uint32_t reg = UINT32_MAX;
    int comps = 0;
    bool varying = false;
};

// A bare grid's services with the chosen noise.
struct NoiseServices : ShadingServices {
    noise::Variant variant = noise::Variant::Gradient;
    noise::Variant noise_variant() const override { return variant; }
};

}  // namespace

bool run_grid(const bc::Program& program, const GridOptions& opt, GridResult& result, std::string& error,
              ShadingServices* services) {
    if (opt.width < 1 || opt.height < 1 || opt.tile_width < 1 || opt.tile_height < 1 ||
        opt.tile_width * opt.tile_height > kGridSize) {
        error = fmt::format("bad grid {}x{} with tiles of {}x{}", opt.width, opt.height, opt.tile_width, opt.tile_height);
        return false;
    }
    NoiseServices bare;
    bare.variant = opt.noise;
    auto vm = Vm::create(program, error, services ? services : &bare);
    if (!vm) return false;
    vm->set_instruction_budget(opt.instruction_budget);
    vm->set_profiling(opt.profile);
    std::vector<Capture> caps;
    for (const auto& name : opt.capture) {
        Capture c;
        c.name = name;
        for (const auto& g : program.globals)
            if (program.str(g.name) == name) c.reg = g.reg;
        for (const auto& p : program.params)
            if (program.str(p.name) == name) c.reg = p.reg;
        if (c.reg == UINT32_MAX) {
            error = fmt::format("the shader has no global or parameter '{}' to read back", name);
            return false;
        }
        c.comps = bc::components(program.regs[c.reg].kind);
        c.varying = program.regs[c.reg].varying;
        caps.push_back(c);
    }
    result = GridResult{};
    for (const auto& c : caps)
        result.values.emplace_back(c.name, std::vector<float>(static_cast<size_t>(opt.width * opt.height * c.comps)));
    const float su = opt.width > 1 ? 1.0f / static_cast<float>(opt.width - 1) : 0.0f;
    const float sv = opt.height > 1 ? 1.0f / static_cast<float>(opt.height - 1) : 0.0f;
    uint32_t tile_index = 0;
    for (int ty = 0; ty < opt.height; ty += opt.tile_height) {
        for (int tx = 0; tx < opt.width; tx += opt.tile_width) {
            int w = std::min(opt.tile_width, opt.width - tx);
            int h = std::min(opt.tile_height, opt.height - ty);
            std::vector<Point> pts;
            for (int j = 0; j < h; ++j)
                for (int i = 0; i < w; ++i)
                    pts.push_back(Point{static_cast<float>(tx + i) * su, static_cast<float>(ty + j) * sv});
            bind_globals(*vm, pts, opt.width, opt.height);
            vm->clear_params();
            for (const auto& [name, values] : opt.params) {
                if (!vm->set_param(name, values.data(), values.size())) {
                    error = fmt::format("cannot set parameter '{}' from {} value{}", name, values.size(), values.size() == 1 ? "" : "s");
                    return false;
                }
            }
            for (const auto& [name, value] : opt.string_params) {
                if (!vm->set_param_string(name, value)) {
                    error = fmt::format("cannot set string parameter '{}'", name);
                    return false;
                }
            }
            const int64_t start = opt.measure_time ? thread_cpu_ns() : 0;
            const bool ran = vm->run(w, h, error, nullptr, tile_index++);
            if (opt.measure_time) result.vm_seconds += static_cast<double>(thread_cpu_ns() - start) * 1e-9;
            if (opt.profile && (!ran || (tx + opt.tile_width >= opt.width && ty + opt.tile_height >= opt.height)))
                result.profile = vm->profile();  // after the last tile, or the one that failed
            if (!ran) return false;
            result.instructions += vm->executed();
            ++result.tiles;
            result.output += vm->take_output();
            for (auto& w : vm->take_warnings()) result.warnings.push_back(std::move(w));
            for (size_t k = 0; k < caps.size(); ++k) {
                const Capture& c = caps[k];
                const float* data = vm->reg_data(c.reg);
                auto& out = result.values[k].second;
                for (int j = 0; j < h; ++j)
                    for (int i = 0; i < w; ++i) {
                        size_t lane = static_cast<size_t>(j * w + i);
                        size_t point = static_cast<size_t>((ty + j) * opt.width + tx + i);
                        for (int comp = 0; comp < c.comps; ++comp)
                            out[point * static_cast<size_t>(c.comps) + static_cast<size_t>(comp)] =
                                c.varying ? data[lane + static_cast<size_t>(comp) * kGridSize] : data[comp];
                    }
            }
        }
    }
    return true;
}

}  // namespace mortar
