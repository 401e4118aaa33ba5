// The grid runner.
#include "runtime/grid.h"

#include "runtime/camera_spaces.h"

#include <algorithm>
#include <array>

#include <fmt/format.h>

namespace mortar {

namespace {

// How a global the shader uses is filled at each point of a tile.
enum class Fill : uint8_t { U, V, P, I, Constant };

struct Bound {
    float* storage = nullptr;
    bool varying = false;
    int comps = 0;
    Fill fill = Fill::Constant;
    std::array<float, 3> value{};  // Fill::Constant
};

// The globals the shader uses and what each holds, looked up once per grid (by name, through the
// VM), so that a tile only writes numbers. A constant the shader overwrites before it reads it
// (Ci and Oi, as a rule) is left out: the value would never be seen.
std::vector<Bound> bind_plan(Vm& vm, int w, int h) {
    const float du = w > 1 ? 1.0f / static_cast<float>(w - 1) : 1.0f;
    const float dv = h > 1 ? 1.0f / static_cast<float>(h - 1) : 1.0f;
    using A = std::array<float, 3>;
    struct Default {
        const char* name;
        Fill fill;
        A value;
    };
    const Default defaults[] = {
        {"u", Fill::U, {}},           {"v", Fill::V, {}},           {"s", Fill::U, {}},           {"t", Fill::V, {}},
        {"du", Fill::Constant, {du}}, {"dv", Fill::Constant, {dv}}, {"P", Fill::P, {}},           {"Ps", Fill::P, {}},
        {"dPdu", Fill::Constant, {1, 0, 0}}, {"dPdv", Fill::Constant, {0, 1, 0}}, {"N", Fill::Constant, {0, 0, -1}},
        {"Ng", Fill::Constant, {0, 0, -1}},  {"E", Fill::Constant, {0, 0, -1}},   {"I", Fill::I, {}},
        {"Cs", Fill::Constant, {1, 1, 1}},   {"Os", Fill::Constant, {1, 1, 1}},   {"Ci", Fill::Constant, {}},
        {"Oi", Fill::Constant, {}},          {"L", Fill::Constant, {}},           {"Cl", Fill::Constant, {}},
        {"Ol", Fill::Constant, {}},          {"ncomps", Fill::Constant, {3}},     {"alpha", Fill::Constant, {1}},
        {"time", Fill::Constant, {}},        {"dtime", Fill::Constant, {}},       {"dPdtime", Fill::Constant, {}},
    };
    std::vector<Bound> plan;
    for (const Default& d : defaults) {
        Bound b;
        b.storage = vm.global(d.name);
        if (!b.storage || (d.fill == Fill::Constant && vm.global_overwritten(d.name))) continue;
        b.varying = vm.global_is_varying(d.name);
        for (const auto& gl : vm.program().globals)
            if (vm.program().str(gl.name) == d.name) b.comps = bc::components(vm.program().regs[gl.reg].kind);
        b.fill = d.fill;
        b.value = d.value;
        plan.push_back(b);
    }
    return plan;
}

// Fills the planned globals for the n points of one tile at (u[i], v[i]).
void bind_globals(const std::vector<Bound>& plan, const float* u, const float* v, int n) {
    for (const Bound& b : plan) {
        const int lanes = b.varying ? n : 1;
        float* g = b.storage;
        const size_t stride = b.varying ? static_cast<size_t>(kGridSize) : 1;
        auto component = [&](int c) { return g + static_cast<size_t>(c) * stride; };
        auto fill = [&](int c, float x) { std::fill(component(c), component(c) + lanes, x); };
        auto copy = [&](int c, const float* from) {
            if (from != component(c)) std::copy(from, from + lanes, component(c));  // u and v are built in place
        };
        switch (b.fill) {
        case Fill::U: copy(0, u); break;
        case Fill::V: copy(0, v); break;
        case Fill::P:
        case Fill::I:
            copy(0, u);
            if (b.comps > 1) copy(1, v);
            if (b.comps > 2) fill(2, b.fill == Fill::I ? 1.0f : 0.0f);
            break;
        case Fill::Constant:
            for (int c = 0; c < b.comps; ++c) fill(c, b.value[static_cast<size_t>(c)]);
            break;
        }
    }
}

// Where to read a captured name: a global or a parameter, its register and its layout.
struct Capture {
    std::string name;
    uint32_t reg = UINT32_MAX;
    int comps = 0;
    bool varying = false;
};

// A bare grid's services with the chosen noise, and the grid's screen, NDC and raster spaces.
struct NoiseServices : ShadingServices {
    noise::Variant variant = noise::Variant::Gradient;
    int width = 1, height = 1;
    noise::Variant noise_variant() const override { return variant; }
    bool space_to_current(std::string_view from, float out[16]) override {
        return grid_space_to_current(from, width, height, out);
    }
};

}  // namespace

bool grid_space_to_current(std::string_view from, int width, int height, float out[16]) {
    rsl::Mat4 m;
    if (!CameraSpaces::grid(width, height).camera_from(from, m)) return ShadingServices().space_to_current(from, out);
    rsl::matrix_to_rsl(m, out);
    return true;
}

bool run_grid(const bc::Program& program, const GridOptions& opt, GridResult& result, std::string& error,
              ShadingServices* services) {
    if (opt.width < 1 || opt.height < 1 || opt.tile_width < 1 || opt.tile_height < 1 ||
        opt.tile_width * opt.tile_height > kGridSize) {
        error = fmt::format("bad grid {}x{} with tiles of {}x{}", opt.width, opt.height, opt.tile_width, opt.tile_height);
        return false;
    }
    NoiseServices bare;
    bare.variant = opt.noise;
    bare.width = opt.width;
    bare.height = opt.height;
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
    const std::vector<Bound> plan = bind_plan(*vm, opt.width, opt.height);
    // A tile's u and v are built straight into the shader's varying u and v where it has them
    // (the other globals are filled from there), else into a buffer of the runner's.
    std::array<float, kGridSize> tile_u{}, tile_v{};
    float* const u_at = vm->global_is_varying("u") ? vm->global("u") : tile_u.data();
    float* const v_at = vm->global_is_varying("v") ? vm->global("v") : tile_v.data();
    uint32_t tile_index = 0;
    for (int ty = 0; ty < opt.height; ty += opt.tile_height) {
        for (int tx = 0; tx < opt.width; tx += opt.tile_width) {
            int w = std::min(opt.tile_width, opt.width - tx);
            int h = std::min(opt.tile_height, opt.height - ty);
            // u depends on the column only: one row of it, copied to every row; v is one value a row.
            for (int i = 0; i < w; ++i) u_at[i] = static_cast<float>(tx + i) * su;
            for (int j = 0; j < h; ++j) {
                if (j > 0) std::copy_n(u_at, w, u_at + j * w);
                std::fill_n(v_at + j * w, w, static_cast<float>(ty + j) * sv);
            }
            bind_globals(plan, u_at, v_at, w * h);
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
            if (vm->has_output()) result.output += vm->take_output();
            if (vm->has_warnings())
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
