// The live preview behind slrender --serve: routes, request checking, compile and render, answers.
#include "tools/serve.h"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <regex>
#include <thread>

#include <dlfcn.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "compiler/frontend.h"
#include "compiler/preprocess.h"
#include "runtime/render/cube_map.h"
#include "runtime/render/image_io.h"
#include "runtime/render/render.h"
#include "runtime/vm.h"
#include "tools/embedded_shaders.h"
#include "tools/http_plugin.h"
#include "tools/interrupt.h"
#include "tools/serve_assets.h"
#include "tools/tool_util.h"

namespace mortar::tools {

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr uint64_t kDefaultsBudget = 200'000;  // instructions, for computing the defaults

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// Diagnostics may quote bytes of the user's source that are not UTF-8: never let that throw.
std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

std::string base64(const std::vector<unsigned char>& in) {
    static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((in.size() + 2) / 3 * 4);
    for (size_t i = 0; i < in.size(); i += 3) {
        uint32_t n = static_cast<uint32_t>(in[i]) << 16;
        if (i + 1 < in.size()) n |= static_cast<uint32_t>(in[i + 1]) << 8;
        if (i + 2 < in.size()) n |= in[i + 2];
        out += kDigits[(n >> 18) & 63];
        out += kDigits[(n >> 12) & 63];
        out += i + 1 < in.size() ? kDigits[(n >> 6) & 63] : '=';
        out += i + 2 < in.size() ? kDigits[n & 63] : '=';
    }
    return out;
}

const char* severity_name(Severity s) {
    return s == Severity::Error ? "error" : s == Severity::Warning ? "warning" : "note";
}

namespace fs = std::filesystem;

constexpr const char* kOutside = "outside the folders this preview may read";

// Whether `p` is `root` or lies under it; both canonical, compared component by component so
// that /a/bc is not taken to be inside /a/b.
bool within(const fs::path& p, const fs::path& root) {
    return std::mismatch(root.begin(), root.end(), p.begin(), p.end()).first == root.end();
}

// The folders whose files a shader sent by the page may reach, through #include and texture
// names: the served shader's folder and the -I folders. Paths are resolved (symlinks followed,
// `..` applied) before they are compared, so neither can step out; absolute names are refused
// outright, and a refused path is never opened or even looked for.
class Confinement {
public:
    explicit Confinement(const std::vector<std::string>& folders) {
        for (const std::string& f : folders) {
            std::error_code ec;
            fs::path c = fs::weakly_canonical(fs::absolute(f, ec), ec);
            if (!c.has_filename()) c = c.parent_path();  // "dir/" has an empty last component
            if (!ec && std::find(m_roots.begin(), m_roots.end(), c) == m_roots.end()) m_roots.push_back(c);
        }
    }

    const std::vector<fs::path>& roots() const { return m_roots; }

    /// Why a name given by the page may not be read (empty: it may be looked for).
    std::string check_name(std::string_view name) const {
        if (name.find('\0') != std::string_view::npos) return "a file name cannot hold a NUL character";
        if (fs::path(name).is_absolute()) return refusal();
        return {};
    }

    /// Why `path` may not be read (empty: it may); relative paths are taken from the current folder,
    /// as opening them would.
    std::string check_path(const fs::path& path) const {
        std::error_code ec;
        fs::path c = fs::weakly_canonical(fs::absolute(path, ec), ec);
        if (ec) return refusal();
        for (const fs::path& root : m_roots)
            if (within(c, root)) return {};
        return refusal();
    }

    /// The preprocessor's include policy.
    std::string include_policy(const std::string& name, const std::string& path) const {
        std::string why = check_name(name);
        return why.empty() ? check_path(path) : why;
    }

    /// The file a texture name stands for: the first of the folders holding it (every face of a
    /// `%s` cube map inside them), as a canonical path; false with `why` otherwise. A name that
    /// resolves outside from any folder is refused, like an include.
    bool resolve_texture(std::string_view name, std::string& path, std::string& why) const {
        why = check_name(name);
        if (!why.empty()) return false;
        bool refused = false;
        for (const fs::path& root : m_roots) {
            const fs::path candidate = root / std::string(name);
            std::vector<fs::path> files;
            const std::string text = candidate.string();
            if (size_t at = text.find("%s"); at != std::string::npos) {
                for (const char* face : render::kCubeFaceSuffix)
                    files.emplace_back(std::string(text).replace(at, 2, face));
            } else {
                files.push_back(candidate);
            }
            bool ok = true;
            for (const fs::path& f : files) ok = ok && check_path(f).empty();
            if (!ok) {
                refused = true;
                continue;
            }
            std::error_code ec;
            if (!fs::is_regular_file(files[0], ec)) continue;
            // A cube map's pattern is returned as it is: its faces are what was checked, and
            // canonicalising the pattern would apply a '..' after '%s' to the text alone.
            if (files.size() > 1) {
                path = candidate.string();
                return true;
            }
            path = fs::weakly_canonical(candidate, ec).string();
            if (!ec) return true;
        }
        // As for includes: a place refused outranks places where the file is not.
        why = refused || m_roots.empty() ? refusal() : "no such file in the folders this preview may read";
        return false;
    }

private:
    std::string refusal() const {
        return m_roots.empty() ? std::string(kOutside) + " (it may read none: serve a .sl file or give -I DIR)"
                               : std::string(kOutside);
    }

    std::vector<fs::path> m_roots;
};

// The texture reader for the page's shaders: names pass through the confinement first (each
// resolved once per render), except the environment map the owner named on the command line.
class ConfinedTextures : public TextureSource {
public:
    ConfinedTextures(const TextureSource& files, const Confinement& folders, const std::string& sky)
        : m_files(files), m_folders(folders), m_sky(sky) {}

    bool texture(std::string_view file, const TextureOptions& o, int channels, int n, const TextureLookup* at,
                 float* out, std::string& error) const override {
        std::string path;
        return resolve(file, path, error) && m_files.texture(path, o, channels, n, at, out, error);
    }
    bool environment(std::string_view file, const TextureOptions& o, int channels, int n, const TextureLookup* at,
                     float* out, std::string& error) const override {
        std::string path;
        return resolve(file, path, error) && m_files.environment(path, o, channels, n, at, out, error);
    }
    bool info(std::string_view file, std::string_view name, TextureInfo& out) const override {
        std::string path, error;
        return resolve(file, path, error) && m_files.info(path, name, out);
    }

private:
    bool resolve(std::string_view file, std::string& path, std::string& error) const {
        if (!m_sky.empty() && file == m_sky) {
            path = m_sky;
            return true;
        }
        std::lock_guard<std::mutex> lock(m_mutex);
        auto it = m_seen.find(std::string(file));
        if (it == m_seen.end()) {
            Resolved r;
            r.ok = m_folders.resolve_texture(file, r.path, r.why);
            it = m_seen.emplace(std::string(file), std::move(r)).first;
        }
        if (!it->second.ok) {
            error = it->second.why;
            return false;
        }
        path = it->second.path;
        return true;
    }

    struct Resolved {
        bool ok = false;
        std::string path, why;
    };
    const TextureSource& m_files;
    const Confinement& m_folders;
    const std::string& m_sky;
    mutable std::mutex m_mutex;
    mutable std::map<std::string, Resolved> m_seen;  // guarded by m_mutex
};

// 128 bits from the kernel's random source as hex digits, so that only whoever reads slrender's
// output (the owner) can use the preview.
bool make_token(std::string& token, std::string& error) {
    unsigned char bytes[ServeLimits::kTokenBytes];
    std::ifstream in("/dev/urandom", std::ios::binary);
    if (!in.read(reinterpret_cast<char*>(bytes), sizeof bytes)) {
        error = "cannot read /dev/urandom for the preview's access token";
        return false;
    }
    token.clear();
    for (unsigned char b : bytes) token += fmt::format("{:02x}", b);
    return true;
}

// Compares in time that does not depend on where the two differ, so the answer's timing cannot
// reveal the token digit by digit. The length is no secret (every token has the same).
bool same_token(std::string_view given, std::string_view token) {
    if (given.size() != token.size()) return false;
    unsigned char diff = 0;
    for (size_t i = 0; i < token.size(); ++i) diff |= static_cast<unsigned char>(given[i] ^ token[i]);
    return diff == 0;
}

// A shader's compile, kept while the source stays the same (slider moves only re-render).
struct Compiled {
    std::string source;
    bool ok = false;
    bc::Program program;
    json diagnostics = json::array();
    json params = json::array();
};

// The page's text is compiled as if it sat in the served folder (`path`), so its includes are
// looked for there and not in the server's working folder; the page knows it by its name alone.
struct SourceName {
    std::string name, path;
    std::string shown(const std::string& p) const { return p == path ? name : p; }
    /// `text` (a run-time message) with the path written as the name.
    std::string in_text(std::string text) const {
        for (size_t at = 0; path != name && (at = text.find(path, at)) != std::string::npos; at += name.size())
            text.replace(at, path.size(), name);
        return text;
    }
};

json diagnostic_json(const SourceManager& sm, const SourceName& source, Severity severity, SourceLoc loc,
                     const std::string& message) {
    SourceLoc u = sm.user_loc(loc);
    json d = {{"severity", severity_name(severity)}, {"message", message}, {"line", u.valid() ? u.line : 0},
              {"column", u.valid() ? u.column : 0}, {"file", u.valid() ? source.shown(sm.file(u.file).path) : ""}};
    return d;
}

// What the page needs to draw a parameter's control: the type, the default, and a control with
// its range chosen from the default.
json param_json(const bc::Program& prog, const bc::Param& p, Vm* vm) {
    const bc::Register& reg = prog.regs[p.reg];
    json j = {{"name", prog.str(p.name)}, {"type", bc::param_type_name(p.type)}, {"output", p.output},
              {"varying", p.varying}, {"length", reg.length}};
    int comps = bc::components(reg.kind);
    json def = nullptr;
    if (vm && reg.kind == bc::RegKind::String) {
        def = vm->reg_string(p.reg);
    } else if (vm) {
        const float* d = vm->reg_data(p.reg);
        std::vector<float> values;
        for (uint32_t e = 0; e < reg.length; ++e)
            for (int c = 0; c < comps; ++c) {
                size_t at = (e * static_cast<size_t>(comps) + static_cast<size_t>(c)) * (reg.varying ? kGridSize : 1);
                values.push_back(std::isfinite(d[at]) ? d[at] : 0.0f);
            }
        def = values.size() == 1 ? json(values[0]) : json(values);
    }
    j["default"] = def;
    std::string control = "none";
    if (reg.length == 1 && !def.is_null()) {
        if (p.type == 'f') {
            float d = def.get<float>();
            if ((d == 0.0f || d == 1.0f) && is_switch_name(prog.str(p.name))) {
                control = "checkbox";
            } else {
                control = "slider";
            }
            // A range that holds the default well inside it: [0, 1] for small positive values,
            // four times the default for larger ones, symmetric around zero for negative ones.
            double span = std::fabs(d) <= 1.0f ? 1.0 : 4.0 * std::fabs(static_cast<double>(d));
            j["min"] = d >= 0 ? 0.0 : -span;
            j["max"] = span;
            j["step"] = span / 200.0;
        } else if (p.type == 'c') {
            control = "color";
        } else if (p.type == 'p' || p.type == 'v' || p.type == 'n') {
            control = "triple";
        } else if (p.type == 's') {
            control = "text";
        }
    }
    j["control"] = control;
    return j;
}

Compiled compile(const SourceName& file, const std::string& source, const std::vector<std::string>& includes,
                 const Confinement& folders) {
    Compiled c;
    c.source = source;
    FrontEnd fe;
    PreprocessOptions pp;
    pp.include_dirs = includes;
    pp.include_policy = [&folders](const std::string& name, const std::string& path) {
        return folders.include_policy(name, path);
    };
    c.ok = fe.run_text(file.path, source, pp) && fe.generate(c.program);
    for (const Diagnostic& d : fe.diags.all()) {
        json j = diagnostic_json(fe.sources, file, d.severity, d.loc, d.message);
        json notes = json::array();
        for (const Note& n : d.notes) notes.push_back(diagnostic_json(fe.sources, file, Severity::Note, n.loc, n.message));
        j["notes"] = notes;
        c.diagnostics.push_back(j);
    }
    if (c.ok && c.program.kind != bc::ShaderKind::Surface) {
        c.ok = false;
        c.diagnostics.push_back({{"severity", "error"}, {"line", 0}, {"column", 0}, {"file", file.name},
                                 {"notes", json::array()},
                                 {"message", fmt::format("the preview renders surface shaders; this is a {} shader",
                                                         bc::shader_kind_name(c.program.kind))}});
    }
    if (!c.ok) return c;
    // Defaults may be expressions: run the program's default code once on one point. The body is
    // cut off (it may assign a parameter, whose control would then show the body's value); the
    // small budget covers the whole program when the cut does not verify.
    const bc::Program defaults = bc::defaults_only(c.program);
    std::string why;
    auto vm = Vm::create(defaults, why);
    if (vm) {
        vm->set_instruction_budget(kDefaultsBudget);
        vm->run(1, 1, why);
    }
    for (const bc::Param& p : c.program.params) c.params.push_back(param_json(c.program, p, vm.get()));
    return c;
}

// A render request after checking; `error` says what was wrong with it (a 400).
// The per-line profile for the page's cost gutter: the lines of the page's text under its name,
// an include's under its path, and the VM's entry and exit with file "" and line 0.
json profile_json(const LineProfile& p, const SourceName& source) {
    json lines = json::array();
    for (const LineCost& l : p.lines) {
        json builtins = json::array();
        for (const BuiltinCost& b : l.builtins)
            builtins.push_back({{"name", b.name}, {"share", l.seconds > 0 ? b.seconds / l.seconds : 0.0}});
        lines.push_back({{"file", l.file.empty() ? "" : source.shown(l.file)}, {"line", l.line}, {"share", l.share},
                         {"ms", 1e3 * l.seconds}, {"instructions", l.instructions}, {"lanes", l.lanes},
                         {"builtins", builtins}});
    }
    return {{"ms", 1e3 * p.seconds}, {"grids", p.runs}, {"instructions", p.instructions}, {"lanes", p.lanes},
            {"lines", lines}};
}

struct Request {
    std::string source;
    json params = json::object();
    render::Object object = render::Object::Sphere;
    int width = 256, height = 256, spp = 1;
    bool profile = false;  // answer with the per-line profile, for the editor's cost gutter
};

bool int_field(const json& body, const char* name, int lo, int hi, int& out, std::string& error) {
    if (!body.contains(name)) return true;
    const json& v = body[name];
    // nlohmann keeps non-negative integers as unsigned and negative ones as signed: is_number_integer
    // holds for both, and an unsigned one beyond int64_t is out of range anyway.
    bool in_range = v.is_number_integer() &&
                    (v.is_number_unsigned() ? v.get<uint64_t>() <= static_cast<uint64_t>(hi) && v.get<uint64_t>() >= static_cast<uint64_t>(lo)
                                            : v.get<int64_t>() >= lo && v.get<int64_t>() <= hi);
    if (!v.is_number_integer()) {
        error = fmt::format("'{}' must be an integer", name);
        return false;
    }
    if (!in_range) {
        error = fmt::format("'{}' must be between {} and {} (got {})", name, lo, hi, v.dump());
        return false;
    }
    out = static_cast<int>(v.get<int64_t>());
    return true;
}

bool parse_request(const std::string& body, Request& r, std::string& error) {
    json j = json::parse(body, nullptr, false);
    if (j.is_discarded()) {
        error = "the body is not valid JSON";
        return false;
    }
    if (!j.is_object()) {
        error = "the body must be a JSON object";
        return false;
    }
    if (!j.contains("source") || !j["source"].is_string()) {
        error = "'source' (the shader's text) must be a string";
        return false;
    }
    r.source = j["source"].get<std::string>();
    if (j.contains("params")) {
        const json& p = j["params"];
        if (!p.is_object()) {
            error = "'params' must be an object of NAME: VALUE";
            return false;
        }
        if (p.size() > ServeLimits::kMaxParams) {
            error = fmt::format("'params' has {} entries; at most {}", p.size(), ServeLimits::kMaxParams);
            return false;
        }
        for (const auto& [name, v] : p.items()) {
            bool ok = v.is_number() || v.is_boolean() || v.is_string();
            if (v.is_array()) {
                ok = v.size() <= ServeLimits::kMaxParamValues;
                for (const json& x : v) ok = ok && x.is_number();
            }
            if (!ok) {
                error = fmt::format("parameter '{}': expected a number, a list of at most {} numbers or a string", name,
                                    ServeLimits::kMaxParamValues);
                return false;
            }
        }
        r.params = p;
    }
    if (j.contains("profile")) {
        if (!j["profile"].is_boolean()) {
            error = "'profile' must be true or false";
            return false;
        }
        r.profile = j["profile"].get<bool>();
    }
    if (j.contains("object")) {
        const json& o = j["object"];
        if (o == "plane") r.object = render::Object::Plane;
        else if (o == "sphere") r.object = render::Object::Sphere;
        else {
            error = "'object' must be \"plane\" or \"sphere\"";
            return false;
        }
    }
    return int_field(j, "width", ServeLimits::kMinSide, ServeLimits::kMaxSide, r.width, error) &&
           int_field(j, "height", ServeLimits::kMinSide, ServeLimits::kMaxSide, r.height, error) &&
           int_field(j, "spp", 1, ServeLimits::kMaxSpp, r.spp, error);
}

// The page's parameter values onto the shader. A value that no longer fits (the edit renamed the
// parameter or changed its type) is skipped with a warning: the page's controls lag one compile.
void apply_values(const json& values, render::ShaderInstance& s, json& warnings) {
    for (const auto& [name, v] : values.items()) {
        const bc::Param* param = nullptr;
        for (const bc::Param& p : s.program.params)
            if (s.program.str(p.name) == name) param = &p;
        if (!param) {
            warnings.push_back(fmt::format("the shader has no parameter '{}'; its value was not used", name));
            continue;
        }
        const bc::Register& reg = s.program.regs[param->reg];
        if (param->type == 's') {
            if (v.is_string()) s.string_params.emplace_back(name, v.get<std::string>());
            else warnings.push_back(fmt::format("parameter '{}' is a string; its value was not used", name));
            continue;
        }
        std::vector<float> numbers;
        bool finite = true;
        auto add = [&](const json& x) {
            double d = x.is_boolean() ? (x.get<bool>() ? 1.0 : 0.0) : x.is_number() ? x.get<double>() : NAN;
            finite = finite && std::isfinite(d) && std::fabs(d) <= 3.4e38;
            numbers.push_back(static_cast<float>(d));
        };
        if (v.is_array()) for (const json& x : v) add(x);
        else if (!v.is_string()) add(v);
        size_t want = static_cast<size_t>(bc::components(reg.kind)) * reg.length;
        if (numbers.size() == 1 && want == 3 && reg.length == 1) numbers.assign(3, numbers[0]);
        if (!finite || numbers.size() != want) {
            warnings.push_back(fmt::format("parameter '{}' is a {}{} ({} number{}); its value was not used", name,
                                           bc::param_type_name(param->type),
                                           reg.length > 1 ? fmt::format("[{}]", reg.length) : "", want,
                                           want == 1 ? "" : "s"));
            continue;
        }
        s.params.emplace_back(name, std::move(numbers));
    }
}

// One render at a time: a new request cancels the one running (its page has moved on) and waits
// for it to stop, which takes at most one grid per thread.
class Preview {
public:
    Preview(std::string file, std::vector<std::string> includes, int threads, const ServeOptions& scene,
            const Confinement& folders)
        : m_file(std::move(file)), m_includes(std::move(includes)), m_threads(threads), m_folders(folders),
          m_source_name{m_file, folders.roots().empty() ? m_file : (folders.roots()[0] / m_file).string()},
          m_textures(render::make_texture_source()), m_lights(scene.lights), m_displacement(scene.displacement),
          m_environment(scene.environment), m_camera(scene.camera) {
        const render::RenderOptions defaults;
        std::copy(defaults.background, defaults.background + 3, m_background);
        if (scene.background) std::copy(scene.background->begin(), scene.background->end(), m_background);
    }

    /// What the page is told of the scene it previews.
    json scene() const {
        json lights = json::array();
        for (const render::ShaderInstance& l : m_lights) lights.push_back(l.program.str(l.program.name));
        json folders = json::array();
        for (const fs::path& f : m_folders.roots()) folders.push_back(f.string());
        const render::Camera& c = m_camera;
        return {{"lights", lights},
                {"displacement", m_displacement ? json(m_displacement->program.str(m_displacement->program.name)) : json()},
                {"environment", m_environment.empty() ? json() : json(m_environment)},
                {"camera", {c.position[0], c.position[1], c.position[2]}},
                {"look_at", {c.look_at[0], c.look_at[1], c.look_at[2]}},
                {"fov", c.fov},
                {"background", {m_background[0], m_background[1], m_background[2]}},
                {"folders", folders}};
    }

    /// slrender's default rig when no --light was given.
    bool load_lights(std::string& error) {
        if (!m_lights.empty()) return true;
        // slrender's default rig: an ambient light and a distant light from the upper left.
        const char* rig[][3] = {{"ambientlight", "intensity=0.2", nullptr},
                                {"distantlight", "from=-1,1.5,-2", "to=0,0,0"}};
        for (const auto& spec : rig) {
            render::ShaderInstance l;
            if (!load_named_shader(spec[0], {}, l.program, error)) return false;
            for (int k = 1; k < 3 && spec[k]; ++k) {
                ParamValue v;
                if (!parse_param(l.program, spec[k], v, error)) return false;
                l.params.emplace_back(v.name, v.numbers);
            }
            m_lights.push_back(std::move(l));
        }
        return true;
    }

    /// Cancels whatever runs (the server is stopping).
    void cancel_all() {
        std::lock_guard<std::mutex> lock(m_latest_mutex);
        m_stopping = true;
        if (m_latest) m_latest->store(true);
    }

    json run(const Request& req) {
        auto t0 = Clock::now();
        auto mine = std::make_shared<std::atomic<bool>>(false);
        {
            std::lock_guard<std::mutex> lock(m_latest_mutex);
            if (m_latest) m_latest->store(true);
            m_latest = mine;
            if (m_stopping) mine->store(true);
        }
        std::lock_guard<std::mutex> run_lock(m_run_mutex);
        json out = {{"ok", false}, {"cancelled", false}, {"file", m_file}, {"warnings", json::array()},
                    {"output", ""}, {"width", req.width}, {"height", req.height}, {"spp", req.spp}};
        if (mine->load()) return cancelled(out);
        auto tc = Clock::now();
        bool cached = m_compiled && m_compiled->source == req.source;
        if (!cached) m_compiled = std::make_shared<Compiled>(compile(m_source_name, req.source, m_includes, m_folders));
        out["compile_cached"] = cached;
        const Compiled& c = *m_compiled;
        out["diagnostics"] = c.diagnostics;
        out["params"] = c.params;
        out["compile_ms"] = ms_since(tc);
        out["compiled"] = c.ok;
        if (!c.ok) {
            out["error"] = "the shader does not compile";
            out["ms"] = ms_since(t0);
            return out;
        }
        if (mine->load()) return cancelled(out);

        render::ShaderInstance surface;
        surface.program = c.program;
        apply_values(req.params, surface, out["warnings"]);
        render::RenderOptions opt;
        opt.width = req.width;
        opt.height = req.height;
        opt.spp = req.spp;
        opt.object = req.object;
        opt.threads = m_threads;
        // Resolved anew for each render, so a map saved since the last one is found.
        const ConfinedTextures textures(*m_textures, m_folders, m_environment);
        opt.textures = &textures;
        opt.environment = m_environment;
        if (m_displacement) opt.displacement = &*m_displacement;
        opt.camera = m_camera;
        std::copy(m_background, m_background + 3, opt.background);
        opt.instruction_budget = ServeLimits::kInstructionBudget;
        opt.profile = req.profile;
        std::mutex print_mutex;
        std::string printed;
        opt.print = [&](std::string_view text) {
            std::lock_guard<std::mutex> lock(print_mutex);
            printed.append(text.substr(0, ServeLimits::kMaxPrintBytes - std::min(printed.size(), ServeLimits::kMaxPrintBytes)));
        };
        opt.print_limit = ServeLimits::kMaxPrintBytes;
        // The time limit rides on the progress callback (after each tile, on worker threads).
        std::atomic<bool> timed_out{false};
        auto tr = Clock::now();
        opt.progress = [&, mine_flag = mine.get()](int, int) {
            if (ms_since(tr) > ServeLimits::kTimeLimitSeconds * 1000.0) {
                timed_out.store(true);
                mine_flag->store(true);
            }
        };
        opt.cancel = mine.get();
        render::Image image;
        render::RenderStats stats;
        std::string error;
        bool ok = render::render(surface, m_lights, opt, image, stats, error);
        out["render_ms"] = ms_since(tr);
        out["output"] = printed;
        for (const std::string& w : stats.warnings) out["warnings"].push_back(m_source_name.in_text(w));
        error = m_source_name.in_text(error);
        if (stats.nonfinite_samples)
            out["warnings"].push_back(fmt::format("{} samples came out NaN or infinite and were shaded black",
                                                  stats.nonfinite_samples));
        // A shader's own run-time error (its instruction budget, say) outranks the time limit: in a
        // slow build another thread may pass the limit while the grid that failed is reporting.
        const bool stopped = !ok && error == "cancelled";
        if (stopped && timed_out.load()) {
            out["error"] = fmt::format("the render took longer than {:g} s and was stopped", ServeLimits::kTimeLimitSeconds);
            out["ms"] = ms_since(t0);
            return out;
        }
        if (!ok && mine->load() && !timed_out.load()) return cancelled(out);
        if (!ok) {
            // A run-time error names its source line ("... at FILE:LINE"): show it there too.
            out["error"] = error;
            static const std::regex kAt(R"( at ([^ :]+):(\d+))");
            std::smatch m;
            if (std::regex_search(error, m, kAt) && m[1] == m_file)
                out["diagnostics"].push_back({{"severity", "error"}, {"message", error}, {"file", m_file},
                                              {"line", std::stoi(m[2])}, {"column", 0}, {"notes", json::array()}});
            out["ms"] = ms_since(t0);
            return out;
        }
        auto te = Clock::now();
        std::vector<unsigned char> png;
        if (!render::encode_png(image, png, error)) {
            out["error"] = "cannot encode the image: " + error;
            return out;
        }
        out["encode_ms"] = ms_since(te);
        out["image"] = base64(png);
        out["samples"] = stats.samples;
        out["instructions_per_sample"] =
            stats.samples ? static_cast<double>(stats.instructions) / static_cast<double>(stats.samples) : 0.0;
        if (req.profile) out["profile"] = profile_json(profile_by_line(surface.program, stats.profile), m_source_name);
        out["ok"] = true;
        out["ms"] = ms_since(t0);
        return out;
    }

private:
    static json cancelled(json& out) {
        out["cancelled"] = true;
        out["error"] = "a newer request replaced this one";
        return out;
    }

    std::string m_file;
    std::vector<std::string> m_includes;
    int m_threads;
    const Confinement& m_folders;
    SourceName m_source_name;
    std::unique_ptr<TextureSource> m_textures;
    std::vector<render::ShaderInstance> m_lights;
    std::optional<render::ShaderInstance> m_displacement;
    std::string m_environment;
    render::Camera m_camera;
    float m_background[3];
    std::mutex m_run_mutex;
    std::shared_ptr<Compiled> m_compiled;  // guarded by m_run_mutex
    std::mutex m_latest_mutex;
    std::shared_ptr<std::atomic<bool>> m_latest;  // the newest request's cancel flag
    bool m_stopping = false;
};

// libmortar_http.so (http_plugin.h), opened once: beside the program, then in its library folder
// (../lib from bin/, in the build tree and the install); null with `error` saying which file and why.
const http::Plugin* http_plugin(std::string& error) {
    static std::once_flag once;
    static const http::Plugin* plugin = nullptr;
    static std::string why;
    std::call_once(once, [] {
        namespace fs = std::filesystem;
        std::error_code ec;
        fs::path exe = fs::read_symlink("/proc/self/exe", ec);
        std::vector<fs::path> files;
        if (!ec)
            for (const fs::path& f : {exe.parent_path() / http::kPluginFile,
                                      exe.parent_path() / MORTAR_LIB_FROM_BIN / http::kPluginFile})
                files.push_back(f.lexically_normal());
        auto found = std::find_if(files.begin(), files.end(), [&](const fs::path& f) { return fs::exists(f, ec); });
        if (found == files.end()) {
            std::string looked;
            for (const auto& f : files) looked += (looked.empty() ? "'" : ", '") + f.string() + "'";
            why = fmt::format("{} is not installed (looked for {})", http::kPluginFile, looked);
            return;
        }
        void* lib = dlopen(found->c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!lib) {
            const char* e = dlerror();
            why = fmt::format("cannot load '{}': {}", found->string(), e ? e : "unknown error");
            return;
        }
        auto entry = reinterpret_cast<MortarHttpPluginEntry>(dlsym(lib, http::kPluginEntry));
        const http::Plugin* table = entry ? entry() : nullptr;
        if (!table || table->version != http::kPluginVersion) {
            why = fmt::format("'{}' is not the HTTP plugin of this build of Mortar", found->string());
            dlclose(lib);
            return;
        }
        plugin = table;  // kept open for the life of the process
    });
    if (!plugin) error = why;
    return plugin;
}

void send_json(http::Response& res, int status, const json& body) {
    res.set_status(status);
    std::string text = dump(body);
    res.set_content(text.data(), text.size(), "application/json");
}

void send_error(http::Response& res, int status, const std::string& message) {
    send_json(res, status, {{"ok", false}, {"error", message}});
}

const char* content_type(std::string_view path) {
    auto ends = [&](std::string_view e) { return path.size() >= e.size() && path.substr(path.size() - e.size()) == e; };
    if (ends(".html")) return "text/html; charset=utf-8";
    if (ends(".js")) return "text/javascript; charset=utf-8";
    if (ends(".css")) return "text/css; charset=utf-8";
    if (ends(".svg")) return "image/svg+xml";
    if (ends(".png")) return "image/png";
    return "application/octet-stream";
}

bool read_start_shader(const std::string& spec, std::string& file, std::string& text, std::string& error) {
    std::string name = spec.empty() ? "brick" : spec;
    std::error_code ec;
    if (!std::filesystem::exists(name, ec) && name.find('/') == std::string::npos &&
        name.find('.') == std::string::npos && embedded_shader(name)) {
        file = name + ".sl";
        text = embedded_shader(name);
        return true;
    }
    if (name.size() >= 4 && name.substr(name.size() - 4) == ".slo") {
        error = fmt::format("{}: the preview edits source; give the .sl file", name);
        return false;
    }
    std::string why;
    if (!read_file(name, text, why)) {
        error = fmt::format("{}: {}", name, why);
        return false;
    }
    file = std::filesystem::path(name).filename().string();
    return true;
}

}  // namespace

bool is_switch_name(std::string_view name) {
    std::vector<std::string> words(1);
    for (size_t i = 0; i < name.size(); ++i) {
        const unsigned char c = static_cast<unsigned char>(name[i]);
        const unsigned char before = i ? static_cast<unsigned char>(name[i - 1]) : 0;
        if (c == '_') {
            if (!words.back().empty()) words.emplace_back();
            continue;
        }
        if (std::isupper(c) && (std::islower(before) || std::isdigit(before)) && !words.back().empty()) words.emplace_back();
        words.back() += static_cast<char>(std::tolower(c));
    }
    if (words.back().empty()) words.pop_back();
    if (words.empty()) return false;
    static const char* const kFirst[] = {"use", "do", "enable", "enabled", "disable", "show", "hide",
                                         "is", "has", "no", "invert", "flip", "toggle"};
    static const char* const kLast[] = {"on", "off", "flag", "enabled", "switch"};
    auto among = [](const std::string& w, const auto& list) {
        return std::any_of(std::begin(list), std::end(list), [&](const char* x) { return w == x; });
    };
    return among(words.front(), kFirst) || among(words.back(), kLast);
}

int serve(const ServeOptions& o) {
    int port = ServeLimits::kDefaultPort;
    if (!o.port.empty()) {
        auto [end, ec] = std::from_chars(o.port.data(), o.port.data() + o.port.size(), port);
        if (ec != std::errc() || end != o.port.data() + o.port.size() || port < 0 || port > 65535) {
            std::fprintf(stderr, "error: --serve %s: expected a port number from 0 (any free port) to 65535\n",
                         o.port.c_str());
            return 2;
        }
    }
    std::string file, source, error;
    if (!read_start_shader(o.shader, file, source, error)) {
        std::fprintf(stderr, "error: %s\n", error.c_str());
        return 1;
    }
    std::string token;
    if (!make_token(token, error)) {
        std::fprintf(stderr, "error: %s\n", error.c_str());
        return 1;
    }
    // The starting file's folder comes first, so its #includes resolve as they do for slrender.
    std::vector<std::string> includes;
    if (!o.shader.empty() && o.shader.find('/') != std::string::npos)
        includes.push_back(std::filesystem::path(o.shader).parent_path().string());
    includes.insert(includes.end(), o.includes.begin(), o.includes.end());
    // The page reads files only from the served shader's folder and the -I folders (a shipped
    // shader is served from memory and has no folder).
    std::vector<std::string> readable = o.includes;
    std::error_code ec;
    if (!o.shader.empty() && std::filesystem::is_regular_file(o.shader, ec))
        readable.insert(readable.begin(), std::filesystem::absolute(o.shader, ec).parent_path().string());
    const Confinement folders(readable);
    int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    Preview preview(file, includes, threads, o, folders);
    if (!preview.load_lights(error)) {
        std::fprintf(stderr, "error: the preview's lights do not load: %s\n", error.c_str());
        return 1;
    }

    // The page's menu of shipped shaders lists the surfaces (lights cannot be previewed).
    json examples = json::array();
    for (const std::string& n : embedded_shader_names()) {
        bc::Program p;
        std::string why;
        if (load_named_shader(n, {}, p, why) && p.kind == bc::ShaderKind::Surface) examples.push_back(n);
    }

    std::string why;
    const http::Plugin* plugin = http_plugin(why);
    if (!plugin) {
        std::fprintf(stderr, "error: the preview's HTTP server is a plugin, and %s\n", why.c_str());
        return 1;
    }
    http::Settings settings;
    settings.max_body_bytes = ServeLimits::kMaxBodyBytes;
    settings.default_headers = {{"Cache-Control", "no-store"},
                                {"X-Content-Type-Options", "nosniff"},
                                {"Referrer-Policy", "no-referrer"},
                                {"Content-Security-Policy",
                                 "default-src 'self'; img-src 'self' data:; style-src 'self'; script-src 'self'"}};
    std::unique_ptr<http::Server> owned(plugin->make_server(settings));
    http::Server& server = *owned;
    int bound_port = port;
    // Only this machine's pages may talk to the server: a Host header other than 127.0.0.1 or
    // localhost with our port is a page elsewhere reaching in through DNS rebinding.
    server.pre_routing([&](const http::Request& req, http::Response& res) {
        if (req.header_count("Host")) {
            std::string host = req.header("Host");
            if (host != fmt::format("127.0.0.1:{}", bound_port) && host != fmt::format("localhost:{}", bound_port)) {
                send_error(res, 403, "the preview answers only requests for 127.0.0.1 or localhost");
                return true;
            }
        }
        // The API is the owner's alone: every request carries this start's token, as the header
        // X-Mortar-Token or the query parameter token, and every copy given must be right. The
        // page's own files hold nothing of the owner's and are served to anyone.
        if (req.path().rfind("/api/", 0) == 0) {
            size_t given = 0;
            bool right = true;
            for (size_t k = 0, n = req.header_count("X-Mortar-Token"); k < n; ++k, ++given)
                right = same_token(req.header("X-Mortar-Token", k), token) && right;
            for (size_t k = 0, n = req.param_count("token"); k < n; ++k, ++given)
                right = same_token(req.param("token", k), token) && right;
            if (given == 0 || !right) {
                send_error(res, 403, given == 0 ? "this preview needs its token: open the address slrender printed "
                                                  "(it ends in ?token=...)"
                                                : "wrong token: open the address this slrender printed");
                return true;
            }
        }
        return false;
    });
    // Every 4xx and 5xx carries a JSON body, including those httplib makes itself (413, 404).
    server.on_error([](const http::Request&, http::Response& res) {
        if (res.has_body()) return;
        const int status = res.status();
        const char* what = status == 404 ? "no such route"
                         : status == 413 ? "the request is larger than the preview accepts"
                         : status == 405 ? "method not allowed"
                                         : "bad request";
        send_error(res, status, fmt::format("{} ({})", what, status));
    });
    server.on_exception([](const http::Request&, http::Response& res, std::exception_ptr ep) {
        std::string what = "internal error";
        try {
            if (ep) std::rethrow_exception(ep);
        } catch (const std::exception& e) {
            what = e.what();
        } catch (...) {
        }
        send_error(res, 500, what);
    });

    server.get("/api/start", [&](const http::Request&, http::Response& res) {
        json limits = {{"max_side", ServeLimits::kMaxSide}, {"min_side", ServeLimits::kMinSide},
                       {"max_spp", ServeLimits::kMaxSpp}, {"max_body_bytes", ServeLimits::kMaxBodyBytes},
                       {"time_limit_s", ServeLimits::kTimeLimitSeconds},
                       {"instruction_budget", ServeLimits::kInstructionBudget}};
        send_json(res, 200, {{"file", file}, {"source", source}, {"examples", examples}, {"limits", limits},
                             {"scene", preview.scene()}, {"version", kVersion}});
    });
    server.get(R"(/api/example/([A-Za-z0-9_]+))", [&](const http::Request& req, http::Response& res) {
        const std::string name = req.match(1);
        const char* text = embedded_shader(name);
        if (!text) return send_error(res, 404, fmt::format("no shipped shader '{}'", name));
        send_json(res, 200, {{"name", name}, {"source", text}});
    });
    server.post("/api/render", [&](const http::Request& req, http::Response& res) {
        // A JSON content type makes a browser ask first before a page from elsewhere may post.
        if (req.header("Content-Type").rfind("application/json", 0) != 0)
            return send_error(res, 415, "send the request as application/json");
        Request r;
        std::string why;
        if (!parse_request(req.body(), r, why)) return send_error(res, 400, why);
        send_json(res, 200, preview.run(r));
    });
    server.get(R"(/(.*))", [&](const http::Request& req, http::Response& res) {
        std::string path = req.match(1);
        if (path.find("..") != std::string::npos || path.find('\\') != std::string::npos)
            return send_error(res, 400, "paths may not leave the page's folder");
        if (path.empty()) path = "index.html";
        const ServeAsset* a = find_serve_asset(path);
        if (!a) return send_error(res, 404, fmt::format("no such file '{}'", path));
        res.set_content(reinterpret_cast<const char*>(a->data), a->size, content_type(path));
    });

    catch_interrupts();
    bound_port = server.bind("127.0.0.1", port);
    if (bound_port < 0) port = -1;
    if (port < 0) {
        std::fprintf(stderr, "error: cannot listen on 127.0.0.1:%s (is the port in use?)\n",
                     o.port.empty() ? std::to_string(ServeLimits::kDefaultPort).c_str() : o.port.c_str());
        return 1;
    }
    std::printf("slrender: preview at http://127.0.0.1:%d/?token=%s (editing %s; Ctrl-C stops)\n", bound_port,
                token.c_str(), file.c_str());
    std::fflush(stdout);
    // The signal handler only sets a flag; this thread turns it into a stop of the server.
    // It waits on the interrupt or the server's end, whichever comes first (no polling, so the
    // process ends as soon as the server does).
    Event done;
    std::thread watcher([&] {
        while (!wait_for(&done, std::chrono::hours(24))) {
            if (!interrupted().load()) continue;
            preview.cancel_all();
            // A stop before listen has started would be lost; that window is a moment at start-up.
            while (!done.is_set() && !server.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
            if (!done.is_set()) server.stop();
            return;
        }
    });
    bool ok = server.listen();
    done.set();
    watcher.join();
    if (interrupted()) stop_for_interrupt("slrender", "preview stopped");
    if (!ok) {
        std::fprintf(stderr, "error: the preview server stopped unexpectedly\n");
        return 1;
    }
    return 0;
}

}  // namespace mortar::tools
