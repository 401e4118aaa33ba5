// The embedding API (include/mortar/mortar.h) over the compiler, the VM and the renderer.
#include "mortar/mortar.h"

#include <algorithm>
#include <cstring>
#include <mutex>

#include <fmt/format.h>

#include "compiler/frontend.h"
#include "runtime/bytecode.h"
#include "runtime/render/render.h"
#include "runtime/vm.h"
#include "tools/embedded_shaders.h"

namespace mortar {

namespace {

void set_error(std::string* error, std::string message) {
    if (error) *error = std::move(message);
}

ParamType param_type(char letter) {
    switch (letter) {
    case 'c': return ParamType::Color;
    case 'p': return ParamType::Point;
    case 'v': return ParamType::Vector;
    case 'n': return ParamType::Normal;
    case 'm': return ParamType::Matrix;
    case 's': return ParamType::String;
    default: return ParamType::Float;
    }
}

ShaderType public_kind(bc::ShaderKind k) {
    switch (k) {
    case bc::ShaderKind::Displacement: return ShaderType::Displacement;
    case bc::ShaderKind::Light: return ShaderType::Light;
    case bc::ShaderKind::Volume: return ShaderType::Volume;
    case bc::ShaderKind::Imager: return ShaderType::Imager;
    default: return ShaderType::Surface;
    }
}

// The predefined variables (runtime/globals.def) and their floats per point.
struct GlobalRow {
    const char* name;
    int components;
};
constexpr GlobalRow kGlobals[] = {
#define MORTAR_GLOBAL(name, type, detail, surface, displacement, light, volume, imager) \
    {#name, #type[0] == 'f' ? 1 : 3},
#include "runtime/globals.def"
#undef MORTAR_GLOBAL
};

const GlobalRow* find_global(std::string_view name) {
    for (const GlobalRow& g : kGlobals)
        if (name == g.name) return &g;
    return nullptr;
}

// A global's value where the host gave none.
float default_global(std::string_view name, int component) {
    if (name == "Cs" || name == "Os" || name == "alpha") return 1.0f;
    if (name == "ncomps") return component == 0 ? 3.0f : 0.0f;
    return 0.0f;
}

}  // namespace

namespace detail {

/// What all copies of one compiled shader share.
struct Compiled {
    bc::Program program;
    std::vector<ParamInfo> params;
};

}  // namespace detail

struct Shader::Impl {
    std::shared_ptr<const detail::Compiled> code;
    std::vector<std::pair<std::string, std::vector<float>>> values;
    std::vector<std::pair<std::string, std::string>> strings;

    /// The parameter values as the renderer takes them.
    render::ShaderInstance instance() const {
        render::ShaderInstance s;
        s.program = code->program;
        s.params = values;
        s.string_params = strings;
        return s;
    }
};

namespace {

// Wraps a program that verified: its parameters with their defaults, computed by running the
// default code once on a single point.
void make_shader(bc::Program program, Shader::Impl& impl) {
    auto code = std::make_shared<detail::Compiled>();
    code->program = std::move(program);
    const bc::Program& prog = code->program;
    const bc::Program defaults = bc::defaults_only(prog);
    std::string why;
    std::unique_ptr<Vm> vm = Vm::create(defaults, why);
    if (vm) vm->set_instruction_budget(1'000'000);
    bool have_defaults = vm && vm->run(1, 1, why);
    for (const bc::Param& p : prog.params) {
        const bc::Register& reg = prog.regs[p.reg];
        ParamInfo info;
        info.name = prog.str(p.name);
        info.type = param_type(p.type);
        info.array_length = static_cast<int>(reg.length);
        info.varying = p.varying;
        info.output = p.output;
        if (have_defaults && reg.kind == bc::RegKind::String) {
            info.default_string = vm->reg_string(p.reg);
        } else if (have_defaults) {
            const float* d = vm->reg_data(p.reg);
            int comps = bc::components(reg.kind);
            for (uint32_t e = 0; e < reg.length; ++e)
                for (int c = 0; c < comps; ++c) {
                    size_t at = static_cast<size_t>(e) * static_cast<size_t>(comps) + static_cast<size_t>(c);
                    info.default_value.push_back(d[reg.varying ? at * kGridSize : at]);
                }
        } else if (reg.kind != bc::RegKind::String) {
            // Not computed: zeros, so that default_value still has the size params() promises.
            info.default_value.assign(static_cast<size_t>(bc::components(reg.kind)) * reg.length, 0.0f);
        }
        code->params.push_back(std::move(info));
    }
    impl.code = std::move(code);
    impl.values.clear();
    impl.strings.clear();
}

}  // namespace

// ---- small free functions ----------------------------------------------------------------------

const char* version() { return MORTAR_VERSION_STRING; }
int chunk_size() { return kGridSize; }

const char* shader_type_name(ShaderType type) {
    switch (type) {
    case ShaderType::Surface: return "surface";
    case ShaderType::Displacement: return "displacement";
    case ShaderType::Light: return "light";
    case ShaderType::Volume: return "volume";
    case ShaderType::Imager: return "imager";
    }
    return "?";
}

const char* param_type_name(ParamType type) {
    switch (type) {
    case ParamType::Float: return "float";
    case ParamType::Color: return "color";
    case ParamType::Point: return "point";
    case ParamType::Vector: return "vector";
    case ParamType::Normal: return "normal";
    case ParamType::Matrix: return "matrix";
    case ParamType::String: return "string";
    }
    return "?";
}

int ParamInfo::components() const {
    switch (type) {
    case ParamType::Float: return 1;
    case ParamType::Matrix: return 16;
    case ParamType::String: return 0;
    default: return 3;
    }
}

const std::vector<float>* BatchResult::find(std::string_view name) const {
    for (const auto& [n, v] : values)
        if (n == name) return &v;
    return nullptr;
}

// ---- Shader ------------------------------------------------------------------------------------

Shader::Shader() : m_impl(std::make_unique<Impl>()) {}
Shader::~Shader() = default;
Shader::Shader(const Shader& o) : m_impl(std::make_unique<Impl>(*o.m_impl)) {}
Shader& Shader::operator=(const Shader& o) {
    if (this != &o) *m_impl = *o.m_impl;
    return *this;
}
Shader::Shader(Shader&& o) noexcept : m_impl(std::make_unique<Impl>()) { std::swap(m_impl, o.m_impl); }
Shader& Shader::operator=(Shader&& o) noexcept {
    std::swap(m_impl, o.m_impl);
    return *this;
}

bool Shader::valid() const { return m_impl->code != nullptr; }

std::string Shader::name() const { return valid() ? m_impl->code->program.str(m_impl->code->program.name) : std::string(); }

ShaderType Shader::type() const { return valid() ? public_kind(m_impl->code->program.kind) : ShaderType::Surface; }

const std::vector<ParamInfo>& Shader::params() const {
    static const std::vector<ParamInfo> none;
    return valid() ? m_impl->code->params : none;
}

const ParamInfo* Shader::find_param(std::string_view name) const {
    for (const ParamInfo& p : params())
        if (p.name == name) return &p;
    return nullptr;
}

bool Shader::set_param(std::string_view name, const std::vector<float>& values, std::string* error) {
    if (!valid()) {
        set_error(error, "the shader did not compile");
        return false;
    }
    const ParamInfo* p = find_param(name);
    if (!p) {
        std::string known;
        for (const ParamInfo& q : params()) known += (known.empty() ? "" : ", ") + q.name;
        set_error(error, fmt::format("shader '{}' has no parameter '{}' (its parameters: {})", this->name(), name,
                                     known.empty() ? "none" : known));
        return false;
    }
    if (p->type == ParamType::String) {
        set_error(error, fmt::format("parameter '{}' is a string: use set_param_string", name));
        return false;
    }
    size_t want = static_cast<size_t>(p->components()) * static_cast<size_t>(p->array_length);
    std::vector<float> v = values;
    if (v.size() == 1 && p->components() == 3 && p->array_length == 1) v.assign(3, values[0]);
    if (v.size() != want) {
        set_error(error, fmt::format("parameter '{}' is a {}{}: give {} value{} (got {})", name, param_type_name(p->type),
                                     p->array_length > 1 ? fmt::format("[{}]", p->array_length) : "", want,
                                     want == 1 ? "" : "s", values.size()));
        return false;
    }
    for (auto& [n, old] : m_impl->values)
        if (n == name) {
            old = std::move(v);
            return true;
        }
    m_impl->values.emplace_back(std::string(name), std::move(v));
    return true;
}

bool Shader::set_param(std::string_view name, float value, std::string* error) {
    return set_param(name, std::vector<float>{value}, error);
}

bool Shader::set_param_string(std::string_view name, std::string value, std::string* error) {
    if (!valid()) {
        set_error(error, "the shader did not compile");
        return false;
    }
    const ParamInfo* p = find_param(name);
    if (!p || p->type != ParamType::String) {
        set_error(error, fmt::format("shader '{}' has no string parameter '{}'", this->name(), name));
        return false;
    }
    for (auto& [n, old] : m_impl->strings)
        if (n == name) {
            old = std::move(value);
            return true;
        }
    m_impl->strings.emplace_back(std::string(name), std::move(value));
    return true;
}

void Shader::clear_params() {
    m_impl->values.clear();
    m_impl->strings.clear();
}

std::vector<uint8_t> Shader::bytecode() const { return valid() ? bc::serialize(m_impl->code->program) : std::vector<uint8_t>(); }

// ---- ShadingSystem -----------------------------------------------------------------------------

struct ShadingSystem::Impl {
    PreprocessOptions preprocess;
    uint64_t budget = 50'000'000;
    bool bandlimit = false;
    // slrender's default lights, compiled on first use.
    mutable std::once_flag rig_once;
    mutable std::vector<render::ShaderInstance> rig;
    mutable std::string rig_error;

    CompileResult finish(FrontEnd& fe, bool ok) const {
        CompileResult r;
        bc::Program prog;
        if (ok) ok = fe.generate(prog, true, bandlimit);
        auto message = [&](MessageSeverity s, SourceLoc loc, const std::string& text) {
            CompileMessage m;
            m.severity = s;
            m.message = text;
            SourceLoc u = fe.sources.user_loc(loc);
            if (u.valid()) {
                m.file = fe.sources.file(u.file).path;
                m.line = static_cast<int>(u.line);
                m.column = static_cast<int>(u.column);
            }
            r.messages.push_back(std::move(m));
        };
        for (const Diagnostic& d : fe.diags.all()) {
            message(d.severity == Severity::Error     ? MessageSeverity::Error
                    : d.severity == Severity::Warning ? MessageSeverity::Warning
                                                      : MessageSeverity::Note,
                    d.loc, d.message);
            // The macro expansions the location came through, outermost first, as render() prints them.
            std::vector<SourceLoc> chain;
            for (SourceLoc l = d.loc; l.expansion != 0; l = fe.sources.expansion(l.expansion).use_site) chain.push_back(l);
            for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
                SourceLoc spelled = *it;
                std::string name = fe.sources.expansion(spelled.expansion).name;
                spelled.expansion = 0;
                message(MessageSeverity::Note, spelled, fmt::format("expanded from macro '{}'", name));
            }
            for (const Note& n : d.notes) message(MessageSeverity::Note, n.loc, n.message);
        }
        r.text = fe.report();
        if (ok) make_shader(std::move(prog), *r.shader.m_impl);
        return r;
    }

    const std::vector<render::ShaderInstance>* default_rig(std::string& error) const {
        std::call_once(rig_once, [&] {
            for (const char* name : {"ambientlight", "distantlight"}) {
                FrontEnd fe;
                render::ShaderInstance s;
                if (!fe.run_text(std::string(name) + ".sl", tools::embedded_shader(name), {}) || !fe.generate(s.program)) {
                    rig_error = fe.report();
                    return;
                }
                rig.push_back(std::move(s));
            }
            rig[0].params.emplace_back("intensity", std::vector<float>{0.2f});
            rig[1].params.emplace_back("from", std::vector<float>{-1.0f, 1.5f, -2.0f});
            rig[1].params.emplace_back("to", std::vector<float>{0.0f, 0.0f, 0.0f});
        });
        error = rig_error;
        return rig_error.empty() ? &rig : nullptr;
    }
};

ShadingSystem::ShadingSystem() : m_impl(std::make_unique<Impl>()) {}
ShadingSystem::~ShadingSystem() = default;
ShadingSystem::ShadingSystem(ShadingSystem&&) noexcept = default;
ShadingSystem& ShadingSystem::operator=(ShadingSystem&&) noexcept = default;

void ShadingSystem::add_include_dir(std::string dir) { m_impl->preprocess.include_dirs.push_back(std::move(dir)); }

void ShadingSystem::define(std::string name, std::string value) {
    m_impl->preprocess.defines.emplace_back(std::move(name), std::move(value));
}

void ShadingSystem::set_instruction_budget(uint64_t budget) { m_impl->budget = budget; }

void ShadingSystem::set_bandlimit(bool on) { m_impl->bandlimit = on; }

CompileResult ShadingSystem::compile_file(const std::string& path) const {
    if (path.size() >= 4 && path.compare(path.size() - 4, 4, ".slo") == 0) {
        CompileResult r;
        std::string bytes, why;
        bc::Program prog;
        if (m_impl->bandlimit) why = "set_bandlimit needs the shader's source (.sl); a compiled .slo cannot be bandlimited";
        if (!why.empty() || !read_file(path, bytes, why) ||
            !bc::deserialize(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), prog, why)) {
            r.messages.push_back(CompileMessage{MessageSeverity::Error, path, 0, 0, why});
            r.text = fmt::format("{}: error: {}\n", path, why);
            return r;
        }
        make_shader(std::move(prog), *r.shader.m_impl);
        return r;
    }
    FrontEnd fe;
    bool ok = fe.run_file(path, m_impl->preprocess);
    return m_impl->finish(fe, ok);
}

CompileResult ShadingSystem::compile_string(std::string_view source, const std::string& name) const {
    FrontEnd fe;
    bool ok = fe.run_text(name, std::string(source), m_impl->preprocess);
    return m_impl->finish(fe, ok);
}

CompileResult ShadingSystem::compile_shipped(const std::string& name) const {
    const char* text = tools::embedded_shader(name);
    if (!text) {
        CompileResult r;
        std::string known;
        for (const std::string& n : tools::embedded_shader_names()) known += (known.empty() ? "" : ", ") + n;
        std::string why = fmt::format("no shipped shader is called '{}' (they are: {})", name, known);
        r.messages.push_back(CompileMessage{MessageSeverity::Error, "", 0, 0, why});
        r.text = "error: " + why + "\n";
        return r;
    }
    return compile_string(text, name + ".sl");
}

std::vector<std::string> ShadingSystem::shipped_shaders() { return tools::embedded_shader_names(); }

bool ShadingSystem::run(const Shader& shader, const Batch& batch, BatchResult& out, std::string* error) const {
    out = BatchResult{};
    if (!shader.valid()) {
        set_error(error, "the shader did not compile");
        return false;
    }
    const Shader::Impl& s = *shader.m_impl;
    const bc::Program& prog = s.code->program;
    const std::string shader_name = prog.str(prog.name);
    const size_t n = batch.size;
    if (batch.row_length < 0 || (batch.row_length > 0 && n % static_cast<size_t>(batch.row_length) != 0)) {
        set_error(error, fmt::format("a batch of {} points cannot be rows of {}", n, batch.row_length));
        return false;
    }

    // The largest output (a matrix array parameter) holds 16 * length floats per point: a size
    // whose arrays cannot exist would wrap the sizes below.
    size_t widest = 3;
    for (const bc::Register& r : prog.regs) widest = std::max(widest, static_cast<size_t>(bc::components(r.kind)) * r.length);
    if (n > std::vector<float>().max_size() / widest) {
        set_error(error, fmt::format("a batch of {} points is too large: the sizes of its outputs overflow", n));
        return false;
    }

    // Each input is a global or a varying parameter; anything else is a mistake worth naming.
    struct Input {
        const float* data;
        int comps;       // floats per element
        uint32_t elems;  // array elements (parameters)
    };
    std::vector<std::pair<std::string, Input>> globals, varying_params;
    for (const BatchInput& in : batch.inputs) {
        if (!in.data && n > 0) {
            set_error(error, fmt::format("batch input '{}' has no data", in.name));
            return false;
        }
        if (const GlobalRow* g = find_global(in.name)) {
            globals.emplace_back(in.name, Input{in.data, g->components, 1});
            continue;
        }
        const ParamInfo* p = shader.find_param(in.name);
        if (p && p->varying && p->type != ParamType::String) {
            varying_params.emplace_back(in.name, Input{in.data, p->components(), static_cast<uint32_t>(p->array_length)});
            continue;
        }
        if (p) {
            set_error(error, fmt::format("parameter '{}' of shader '{}' is {}: set it with Shader::set_param", in.name,
                                         shader_name, p->type == ParamType::String ? "a string" : "uniform"));
            return false;
        }
        set_error(error, fmt::format("batch input '{}' is neither a global variable nor a parameter of shader '{}'",
                                     in.name, shader_name));
        return false;
    }

    // Where each output lives: a global the shader uses, or a parameter. A global the shader
    // never touches comes back as it went in (given, or its default).
    struct Output {
        uint32_t reg;
        int comps;
        bool varying;
    };
    std::vector<Output> outputs;
    for (const std::string& name : batch.outputs) {
        uint32_t reg = UINT32_MAX;
        for (const bc::Global& g : prog.globals)
            if (prog.str(g.name) == name) reg = g.reg;
        for (const bc::Param& p : prog.params)
            if (prog.str(p.name) == name) reg = p.reg;
        if (reg == UINT32_MAX) {
            const GlobalRow* g = find_global(name);
            if (!g) {
                set_error(error, fmt::format("shader '{}' has no global variable or parameter called '{}'", shader_name, name));
                return false;
            }
            const Input* given = nullptr;
            for (const auto& [gn, in] : globals)
                if (gn == name) given = &in;
            std::vector<float> values(n * static_cast<size_t>(g->components));
            for (size_t i = 0; i < values.size(); ++i)
                values[i] = given ? given->data[i] : default_global(name, static_cast<int>(i % static_cast<size_t>(g->components)));
            outputs.push_back(Output{UINT32_MAX, 0, false});
            out.values.emplace_back(name, std::move(values));
            continue;
        }
        const bc::Register& r = prog.regs[reg];
        if (r.kind == bc::RegKind::String) {
            set_error(error, fmt::format("output '{}' is a string; read strings with Shader::params", name));
            return false;
        }
        outputs.push_back(Output{reg, bc::components(r.kind) * static_cast<int>(r.length), r.varying});
        out.values.emplace_back(name, std::vector<float>(n * static_cast<size_t>(outputs.back().comps)));
    }
    if (n == 0) return true;

    std::string why;
    std::unique_ptr<Vm> vm = Vm::create(prog, why);
    if (!vm) {
        set_error(error, why);
        return false;
    }
    vm->set_instruction_budget(m_impl->budget);
    constexpr size_t N = kGridSize;
    // Chunks: whole rows when the batch has rows that fit, else runs of one row.
    const size_t row = batch.row_length > 0 ? static_cast<size_t>(batch.row_length) : n;
    const size_t rows_per_chunk = row <= N ? N / row : 1;
    std::vector<float> spread;
    uint32_t chunk_index = 0;
    for (size_t start = 0; start < n;) {
        size_t w, h;
        if (row <= N) {
            w = row;
            h = std::min(rows_per_chunk, (n - start) / row);
        } else {
            w = std::min(N, row - start % row);
            h = 1;
        }
        const size_t count = w * h;
        for (const bc::Global& g : prog.globals) {
            const std::string& name = prog.str(g.name);
            float* dst = vm->global(name);
            if (!dst) continue;
            const bool varying = vm->global_is_varying(name);
            const int comps = bc::components(prog.regs[g.reg].kind);
            const Input* given = nullptr;
            for (const auto& [gn, in] : globals)
                if (gn == name) given = &in;
            for (int c = 0; c < comps; ++c) {
                const size_t cc = static_cast<size_t>(c);
                if (!varying) {
                    dst[cc] = given ? given->data[cc] : default_global(name, c);
                    continue;
                }
                float* lanes = dst + cc * N;
                if (given) {
                    const float* src = given->data + start * static_cast<size_t>(comps) + cc;
                    for (size_t i = 0; i < count; ++i) lanes[i] = src[i * static_cast<size_t>(comps)];
                } else {
                    std::fill(lanes, lanes + count, default_global(name, c));
                }
            }
        }
        vm->clear_params();
        for (const auto& [name, values] : s.values) {
            if (vm->set_param(name, values.data(), values.size())) continue;
            // A varying parameter: the same value at every lane.
            spread.assign(values.size() * N, 0.0f);
            for (size_t c = 0; c < values.size(); ++c) std::fill(spread.begin() + static_cast<std::ptrdiff_t>(c * N),
                                                                 spread.begin() + static_cast<std::ptrdiff_t>((c + 1) * N), values[c]);
            if (!vm->set_param(name, spread.data(), spread.size())) {
                set_error(error, fmt::format("shader '{}': cannot set parameter '{}'", shader_name, name));
                return false;
            }
        }
        for (const auto& [name, value] : s.strings) vm->set_param_string(name, value);
        for (const auto& [name, in] : varying_params) {
            const size_t floats = static_cast<size_t>(in.comps) * in.elems;
            spread.assign(floats * N, 0.0f);
            for (size_t k = 0; k < floats; ++k)
                for (size_t i = 0; i < count; ++i) spread[k * N + i] = in.data[(start + i) * floats + k];
            if (!vm->set_param(name, spread.data(), spread.size())) {
                set_error(error, fmt::format("shader '{}': cannot set parameter '{}'", shader_name, name));
                return false;
            }
        }
        if (!vm->run(static_cast<int>(w), static_cast<int>(h), why, nullptr, chunk_index++)) {
            set_error(error, why);
            return false;
        }
        out.instructions += vm->executed();
        out.printed += vm->take_output();
        for (std::string& warning : vm->take_warnings())
            if (std::find(out.warnings.begin(), out.warnings.end(), warning) == out.warnings.end())
                out.warnings.push_back(std::move(warning));
        for (size_t k = 0; k < outputs.size(); ++k) {
            const Output& o = outputs[k];
            if (o.reg == UINT32_MAX) continue;
            const float* data = vm->reg_data(o.reg);
            float* dst = out.values[k].second.data() + start * static_cast<size_t>(o.comps);
            for (size_t i = 0; i < count; ++i)
                for (int c = 0; c < o.comps; ++c)
                    dst[i * static_cast<size_t>(o.comps) + static_cast<size_t>(c)] =
                        o.varying ? data[static_cast<size_t>(c) * N + i] : data[c];
        }
        start += count;
    }
    return true;
}

bool ShadingSystem::render(const Shader& surface, const RenderSettings& settings, Image& out, std::string* error) const {
    out = Image{};
    constexpr int kMaxSide = 16384;
    if (settings.width < 1 || settings.height < 1 || settings.width > kMaxSide || settings.height > kMaxSide) {
        set_error(error, fmt::format("resolution {}x{}: each side must be between 1 and {} pixels", settings.width,
                                     settings.height, kMaxSide));
        return false;
    }
    if (settings.samples < 1 || settings.samples > 4096) {
        set_error(error, fmt::format("{} samples per pixel: give 1 to 4096", settings.samples));
        return false;
    }
    if (settings.threads < 1 || settings.threads > 256) {
        set_error(error, fmt::format("{} threads: give 1 to 256", settings.threads));
        return false;
    }
    if (!(settings.fov >= 1.0f && settings.fov <= 170.0f)) {
        set_error(error, fmt::format("field of view {} degrees: give 1 to 170", settings.fov));
        return false;
    }
    if (!surface.valid() || surface.type() != ShaderType::Surface) {
        set_error(error, surface.valid() ? fmt::format("'{}' is a {} shader, not a surface shader", surface.name(),
                                                       shader_type_name(surface.type()))
                                         : std::string("the shader did not compile"));
        return false;
    }
    std::vector<render::ShaderInstance> lights;
    for (const Shader& l : settings.lights) {
        if (!l.valid() || l.type() != ShaderType::Light) {
            set_error(error, l.valid() ? fmt::format("'{}' is a {} shader, not a light", l.name(), shader_type_name(l.type()))
                                       : std::string("a light shader did not compile"));
            return false;
        }
        lights.push_back(l.m_impl->instance());
    }
    std::string why;
    if (lights.empty() && settings.default_lights) {
        const std::vector<render::ShaderInstance>* rig = m_impl->default_rig(why);
        if (!rig) {
            set_error(error, why);
            return false;
        }
        lights = *rig;
    }
    render::RenderOptions opt;
    opt.width = settings.width;
    opt.height = settings.height;
    opt.spp = settings.samples;
    opt.seed = settings.seed;
    opt.threads = settings.threads;
    opt.object = settings.object == Object::Plane ? render::Object::Plane : render::Object::Sphere;
    std::copy(settings.camera, settings.camera + 3, opt.camera.position);
    std::copy(settings.look_at, settings.look_at + 3, opt.camera.look_at);
    opt.camera.fov = settings.fov;
    std::copy(settings.background, settings.background + 3, opt.background);
    opt.instruction_budget = m_impl->budget;
    // printf output from a render has nowhere useful to go in a host: it is dropped, not printed.
    opt.print = [](std::string_view) {};
    render::Image image;
    render::RenderStats stats;
    if (!render::render(surface.m_impl->instance(), lights, opt, image, stats, why)) {
        set_error(error, why);
        return false;
    }
    out.width = image.width;
    out.height = image.height;
    out.rgb.assign(image.rgb.begin(), image.rgb.end());  // another allocator's vector: a copy
    return true;
}

}  // namespace mortar
