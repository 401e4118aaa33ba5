// The speed-versus-accuracy study (docs/study.md): converged references for the shipped procedural
// shaders, then every way of trading speed for accuracy timed through the VM and the native C++
// shaders and measured against them, all written to one CSV. bench/study/run.sh runs it and charts it.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "bench/bench_util.h"
#include "bench/native_shaders.h"
#include "compiler/frontend.h"
#include "runtime/render/image_io.h"
#include "runtime/render/render.h"

using namespace mortar;
namespace fs = std::filesystem;

namespace {

// --- settings ------------------------------------------------------------------------------------

struct Settings {
    std::string out = "docs/images/study";
    bool smoke = false;
    int size = 256;     // the side of every configuration's image and of the references
    int runs = 5;       // timed runs per measurement; the median is kept
    int threads = 2;    // for the configurations (the thread sweep measures 1 against 2)
    std::vector<int> spps = {1, 4, 16, 64, 256};
    // Fewer sample counts for clamping off (both objects), the other noise variants and the
    // double path (the plane only).
    std::vector<int> knob_spps = {1, 4, 16, 64};
    // --bandlimit's configurations (every shader but brick_aa, both objects, the VM only).
    std::vector<int> bandlimit_spps = {1, 4};
    // References: means of independent renders (different jitter seeds) of as many spp as the
    // most any configuration measured against them takes, at least ref_batches of them, doubled
    // until doubling changes no configuration's RMSE by ref_tolerance or more (or ref_max_spp).
    int ref_batches = 2, ref_max_spp = 16384;
    double ref_tolerance = 1e-4;
    std::vector<std::string> shaders = {"brick", "brick_aa", "wood", "wood_trig", "wood_z", "wood_noise", "fractalsum", "marble"};
    std::vector<int> resolutions = {256, 512, 1024, 2048, 4096};
    std::vector<std::string> resolution_shaders = {"brick", "marble"};
    int resolution_runs = 3;  // a 4096x4096 marble is the study's longest render
    int thread_size = 1024;
    std::vector<std::string> phases = {"configs", "resolution", "threads"};
};

bool uses_noise(const std::string& shader) { return shader == "wood_noise" || shader == "fractalsum" || shader == "marble"; }
bool has_octaves(const std::string& shader) { return shader == "fractalsum" || shader == "marble"; }
// brick_aa approximates the brick pattern box-filtered over each pixel, so brick's converged image
// is its reference too.
std::string reference_shader(const std::string& shader) { return shader == "brick_aa" ? "brick" : shader; }
const char* object_name(render::Object o) { return o == render::Object::Plane ? "plane" : "sphere"; }
// Every shader but brick_aa, which filters itself, also gets its --bandlimit version (issue 19).
bool gets_bandlimit(const std::string& shader) { return shader != "brick_aa"; }
constexpr render::Object kObjects[] = {render::Object::Plane, render::Object::Sphere};

// --- rendering -----------------------------------------------------------------------------------

struct Scene {
    std::map<std::string, bc::Program> programs;
    std::map<std::string, bc::Program> bandlimited;  // the same shaders compiled with --bandlimit
    std::vector<render::ShaderInstance> lights;
};

bc::Program compile(const std::string& path, bool bandlimit = false) {
    FrontEnd fe;
    bc::Program p;
    if (!fe.run_file(path, {}) || !fe.generate(p, true, bandlimit)) {
        std::fputs(fe.report().c_str(), stderr);
        std::exit(1);
    }
    return p;
}

Scene make_scene(const Settings& s) {
    const std::string dir = std::string(MORTAR_SOURCE_DIR) + "/shaders/";
    Scene scene;
    std::vector<std::string> names = s.shaders;
    names.insert(names.end(), s.resolution_shaders.begin(), s.resolution_shaders.end());
    for (const auto& name : names) scene.programs[name] = compile(dir + name + ".sl");
    for (const auto& name : s.shaders)
        if (gets_bandlimit(name)) scene.bandlimited[name] = compile(dir + name + ".sl", true);
    // slrender's default rig: ambient 0.2 and a distant key light from the upper left.
    render::ShaderInstance ambient{compile(dir + "ambientlight.sl"), {{"intensity", {0.2f}}}, {}};
    render::ShaderInstance key{compile(dir + "distantlight.sl"), {{"from", {-1, 1.5f, -2}}, {"to", {0, 0, 0}}}, {}};
    scene.lights = {ambient, key};
    return scene;
}

/// One way of rendering a shader: the knobs the study turns.
struct Config {
    std::string shader;
    render::Object object = render::Object::Plane;
    noise::Variant variant = noise::Variant::Gradient;
    bool clampoctaves = true;
    bool use_double = false;  // the native path only
    bool bandlimit = false;   // the VM only: the shader compiled with --bandlimit has no native twin
    int spp = 1;
    int size = 256;
    int threads = 1;
    uint32_t seed = 1;
};

struct Timing {
    double wall = 0;     // the whole render() call
    double cpu = 0;      // the process's CPU time during it, over every thread
    double surface = 0;  // CPU time inside the surface shader only (RenderStats::surface_seconds)
};

double process_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

/// Renders through the VM (native = false) or the native shader, and times it.
Timing render_once(const Scene& scene, const Config& c, bool native, render::Image& img) {
    render::RenderOptions opt;
    opt.width = opt.height = c.size;
    opt.spp = c.spp;
    opt.object = c.object;
    opt.noise = c.variant;
    opt.threads = c.threads;
    opt.seed = c.seed;
    render::RenderStats stats;
    std::string err;
    bool ok;
    double cpu0 = process_cpu_seconds();
    auto t0 = std::chrono::steady_clock::now();
    if (native) {
        native::NativeOptions no;
        no.clampoctaves = c.clampoctaves;
        no.use_double = c.use_double;
        ok = render::render_native(native::surface_for(c.shader, no), scene.lights, opt, img, stats, err);
    } else {
        render::ShaderInstance surface{(c.bandlimit ? scene.bandlimited : scene.programs).at(c.shader), {}, {}};
        if (has_octaves(c.shader)) surface.params = {{"clampoctaves", {c.clampoctaves ? 1.0f : 0.0f}}};
        ok = render::render(surface, scene.lights, opt, img, stats, err);
    }
    double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double cpu = process_cpu_seconds() - cpu0;
    if (!ok) {
        std::fprintf(stderr, "study: %s: %s\n", c.shader.c_str(), err.c_str());
        std::exit(1);
    }
    return Timing{wall, cpu, stats.surface_seconds};
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    size_t n = v.size();
    return n == 0 ? NAN : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Error {
    double rmse = 0, max = 0;
};

/// RMSE and largest difference over every channel of every pixel (linear values).
/// An image's colour as a plain vector (render::Image's uses an allocator that does not fill).
std::vector<float> pixels(const render::Image& img) { return std::vector<float>(img.rgb.begin(), img.rgb.end()); }

Error compare(const std::vector<float>& a, const std::vector<float>& b) {
    Error e;
    double sum = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        double d = std::fabs(static_cast<double>(a[i]) - static_cast<double>(b[i]));
        sum += d * d;
        e.max = std::max(e.max, d);
    }
    e.rmse = a.empty() ? 0 : std::sqrt(sum / static_cast<double>(a.size()));
    return e;
}

// --- the CSV -------------------------------------------------------------------------------------

/// One row of the CSV. Times are medians over the runs; a cell is empty where it does not apply
/// (no VM time for the native double path, no error where there is no reference).
struct Row {
    std::string study;      // reference, config, resolution or threads
    Config c;
    std::string technique;  // what sets the configuration apart, besides noise and spp
    int runs = 0;
    std::optional<double> vm_s, native_s, vm_cpu_s, native_cpu_s, vm_surface_s, native_surface_s, rmse, max_error,
        vm_native_diff;
    int reference_spp = 0;
    std::optional<double> reference_change;
    std::optional<double> float_double_diff;  // the double path: its image against the float one
    std::optional<double> load;               // the machine's 1-minute load average while it ran
};

std::string cell(const std::optional<double>& v, const char* f = "{:.6g}") {
    return v ? fmt::format(fmt::runtime(f), *v) : std::string();
}

class Csv {
public:
    explicit Csv(const fs::path& path) : m_file(std::fopen(path.c_str(), "w")) {
        if (!m_file) {
            std::fprintf(stderr, "study: cannot write %s\n", path.c_str());
            std::exit(1);
        }
        std::fputs("study,shader,object,technique,noise,clampoctaves,precision,spp,width,height,threads,runs,"
                   "vm_seconds,native_seconds,vm_native_ratio,vm_cpu_seconds,native_cpu_seconds,cpu_ratio,"
                   "vm_surface_seconds,native_surface_seconds,surface_ratio,rmse,max_error,vm_native_max_diff,"
                   "reference_spp,reference_change,float_double_max_diff,load_average\n",
                   m_file);
    }
    Csv(const Csv&) = delete;
    Csv& operator=(const Csv&) = delete;
    ~Csv() { std::fclose(m_file); }

    void add(const Row& r) {
        const Config& c = r.c;
        auto ratio_of = [](const std::optional<double>& a, const std::optional<double>& b) -> std::optional<double> {
            if (a && b && *b > 0) return *a / *b;
            return std::nullopt;
        };
        std::string line = fmt::format(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.study, c.shader,
            object_name(c.object),
            r.technique, uses_noise(c.shader) ? noise::variant_name(c.variant) : "-",
            has_octaves(c.shader) ? (c.clampoctaves ? "on" : "off") : "-", c.use_double ? "double" : "float", c.spp, c.size,
            c.size, c.threads, r.runs, cell(r.vm_s), cell(r.native_s), cell(ratio_of(r.vm_s, r.native_s), "{:.4g}"),
            cell(r.vm_cpu_s), cell(r.native_cpu_s), cell(ratio_of(r.vm_cpu_s, r.native_cpu_s), "{:.4g}"), cell(r.vm_surface_s),
            cell(r.native_surface_s), cell(ratio_of(r.vm_surface_s, r.native_surface_s), "{:.4g}"), cell(r.rmse), cell(r.max_error),
            cell(r.vm_native_diff, "{:.3g}"), r.reference_spp ? std::to_string(r.reference_spp) : "",
            cell(r.reference_change, "{:.3g}"), cell(r.float_double_diff, "{:.3g}"), cell(r.load, "{:.2f}"));
        std::fputs(line.c_str(), m_file);
        std::fflush(m_file);
    }

private:
    std::FILE* m_file;
};

// --- references ----------------------------------------------------------------------------------

/// A converging reference: the sum of independent renders of `batch` spp each, so its samples
/// double exactly (half of them are the previous reference) and no sample is wasted.
struct Reference {
    std::vector<std::vector<float>> batches;  // each one render's pixels
    int batch = 0;                            // its spp
    double seconds = 0;
    std::vector<float> image(size_t count) const;  // the mean of the first `count` batches
    int spp() const { return static_cast<int>(batches.size()) * batch; }
};

std::vector<float> Reference::image(size_t count) const {
    std::vector<double> acc(batches.empty() ? 0 : batches[0].size(), 0.0);
    for (size_t b = 0; b < count; ++b)
        for (size_t i = 0; i < acc.size(); ++i) acc[i] += batches[b][i];
    std::vector<float> out(acc.size());
    for (size_t i = 0; i < acc.size(); ++i) out[i] = static_cast<float>(acc[i] / static_cast<double>(count));
    return out;
}

/// The jitter seed of reference batch k; the configurations' own images use seed 1.
uint32_t reference_seed(size_t k) { return 1001 + static_cast<uint32_t>(k); }

/// Renders batches (natively: the test suite holds the VM to the same image) until the reference
/// has `spp` samples per pixel. Octave sums are summed in full (clampoctaves off): the reference is
/// the pattern itself averaged over each pixel, not what a clamp leaves of it.
void grow(const Scene& scene, const Settings& s, const Config& base, Reference& ref, int spp) {
    while (ref.spp() < spp) {
        Config c = base;
        c.clampoctaves = false;
        c.use_double = false;
        c.spp = ref.batch;
        c.threads = s.threads;
        c.seed = reference_seed(ref.batches.size());
        render::Image img;
        ref.seconds += render_once(scene, c, true, img).wall;
        ref.batches.emplace_back(img.rgb.begin(), img.rgb.end());
    }
}

// --- the study -----------------------------------------------------------------------------------

/// What sets a family of configurations apart, with the sample counts it is measured at.
struct Technique {
    std::string label;  // never holds a comma: it is a CSV cell
    noise::Variant variant = noise::Variant::Gradient;
    bool clampoctaves = true;
    bool use_double = false;
    std::vector<int> spps;
    bool plane_only = false;
    bool bandlimit = false;
};

std::vector<Technique> techniques_for(const std::string& shader, const Settings& s) {
    std::vector<Technique> out;
    // --bandlimit at the sample counts where it competes (issue 19): gradient noise, octaves
    // clamped as shipped, both objects, through the VM only.
    const Technique bandlimited{"bandlimit", noise::Variant::Gradient, true, false, s.bandlimit_spps, false, true};
    if (!uses_noise(shader)) {
        out.push_back({shader == "brick_aa" ? "analytic AA" : "supersampling", noise::Variant::Gradient, true, false, s.spps});
        if (gets_bandlimit(shader)) out.push_back(bandlimited);
        return out;
    }
    // The shader's defaults (gradient noise, octaves clamped) over every sample count; clamping
    // off, the other noise variants and the double path over fewer (an unclamped octave sum at
    // 256 spp costs more than the rest of its shader's study).
    if (has_octaves(shader)) {
        out.push_back({"clamped", noise::Variant::Gradient, true, false, s.spps});
        out.push_back({"unclamped", noise::Variant::Gradient, false, false, s.knob_spps});
    } else {
        out.push_back({"float", noise::Variant::Gradient, true, false, s.spps});
    }
    for (noise::Variant v : noise::kVariants)
        if (v != noise::Variant::Gradient && !s.smoke)
            out.push_back({has_octaves(shader) ? "clamped" : "float", v, true, false, s.knob_spps, true});
    out.push_back({has_octaves(shader) ? "clamped double" : "double", noise::Variant::Gradient, true, true, s.knob_spps, true});
    out.push_back(bandlimited);
    return out;
}

/// The machine's 1-, 5- and 15-minute load averages (it is shared, so they explain the timings).
std::string load_average() {
    std::string text;
    if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
        char buf[128] = {};
        if (std::fgets(buf, sizeof buf, f)) text = buf;
        std::fclose(f);
    }
    size_t end = 0;
    for (int fields = 0; fields < 3 && end < text.size(); ++fields) end = text.find(' ', end + 1);
    return text.substr(0, std::min(end, text.size()));
}

/// One measurement: a configuration rendered through the VM (unless it is the native double
/// path) and natively, once per round.
struct Job {
    std::string study;  // config, resolution or threads
    std::string technique;
    Config c;
    bool vm_too = true;
    bool native_too = true;  // false for --bandlimit, which has no native twin
    bool feeds = false;  // its later rounds render reference batches (see Study::plan)
    int group = -1;      // the reference it is measured against
    int runs = 0;
    std::vector<double> vm, native, vm_cpu, native_cpu, vm_surface, native_surface, load;
    double vm_native = 0;       // the largest VM-native difference over the rounds
    std::vector<float> image;   // the first round's (the VM's, or the native one without VM)
};

/// The configurations measured against one reference, and the reference.
struct Group {
    std::string shader;  // the reference's
    render::Object object;
    noise::Variant variant;
    int batch = 0;  // spp per reference batch: the most any of its configurations takes
    Reference ref;
    std::vector<size_t> jobs;
};

std::string describe(const Job& j) {
    const Config& c = j.c;
    std::string t = fmt::format("{:<10} {:<6} {:<14} {:<8} {:>4} spp", c.shader, object_name(c.object), j.technique,
                                uses_noise(c.shader) ? noise::variant_name(c.variant) : "", c.spp);
    if (j.study != "config") t += fmt::format(" {}x{} {} thr", c.size, c.size, c.threads);
    if (!j.vm.empty()) t += fmt::format("  VM {:7.3f} s", median(j.vm));
    if (!j.native.empty()) t += fmt::format("  native {:7.3f} s", median(j.native));
    if (!j.vm.empty() && !j.native.empty()) t += fmt::format("  x{:.2f}", median(j.vm) / median(j.native));
    return t;
}

class Study {
public:
    explicit Study(const Settings& s) : m_s(s), m_scene(make_scene(s)), m_csv(fs::path(s.out) / "study.csv") {}

    double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count(); }
    double worst_difference() const { return m_worst; }
    bool unconverged() const { return m_unconverged; }

    /// Lists every measurement. Configurations are grouped by the reference they are measured
    /// against: a shader's own (brick's for brick_aa), on one object, with one noise variant.
    void plan() {
        auto has = [&](const char* p) { return std::find(m_s.phases.begin(), m_s.phases.end(), p) != m_s.phases.end(); };
        if (has("configs")) {
            std::vector<std::string> refs;
            for (const auto& shader : m_s.shaders)
                if (std::find(refs.begin(), refs.end(), reference_shader(shader)) == refs.end())
                    refs.push_back(reference_shader(shader));
            for (const auto& ref_shader : refs)
                for (render::Object object : kObjects)
                    for (noise::Variant v : noise::kVariants)
                        if (v == noise::Variant::Gradient || uses_noise(ref_shader)) plan_group(ref_shader, object, v);
        }
        if (has("resolution"))
            for (const auto& shader : m_s.resolution_shaders)
                for (int size : m_s.resolutions) add_timing("resolution", shader, size, m_s.threads, m_s.resolution_runs);
        if (has("threads"))
            for (const auto& shader : m_s.shaders)
                for (int threads : {1, 2}) add_timing("threads", shader, m_s.thread_size, threads, m_s.runs);
    }

    /// Runs every measurement once per round, so that each median is taken over the whole study
    /// (the machine is shared: a busy stretch then slows every configuration alike instead of
    /// the few measured during it).
    void measure() {
        for (int round = 0; round < m_s.runs; ++round) {
            for (Job& j : m_jobs) {
                if (round >= j.runs) continue;
                Config c = j.c;
                // The work, and so the time, is the same whatever the seed; later rounds of a
                // feeding job render the reference's batches.
                if (j.feeds && round > 0) c.seed = reference_seed(static_cast<size_t>(round - 1));
                render::Image img_vm, img_native;
                if (j.vm_too) {
                    Timing t = render_once(m_scene, c, false, img_vm);
                    j.vm.push_back(t.wall);
                    j.vm_cpu.push_back(t.cpu);
                    j.vm_surface.push_back(t.surface);
                }
                if (j.native_too) {
                    Timing t = render_once(m_scene, c, true, img_native);
                    j.native.push_back(t.wall);
                    j.native_cpu.push_back(t.cpu);
                    j.native_surface.push_back(t.surface);
                }
                j.load.push_back(std::atof(load_average().c_str()));
                if (j.vm_too && j.native_too) j.vm_native = std::max(j.vm_native, compare(pixels(img_vm), pixels(img_native)).max);
                if (round == 0 && j.study == "config") j.image = pixels(j.vm_too ? img_vm : img_native);
                if (j.feeds && round > 0) m_groups[static_cast<size_t>(j.group)].ref.batches.push_back(pixels(img_native));
                if (round == 0) std::fprintf(stderr, "[%5.0f s] %s\n", seconds(), describe(j).c_str());
            }
            std::fprintf(stderr, "[%5.0f s] round %d of %d done (load average %s)\n", seconds(), round + 1, m_s.runs,
                         load_average().c_str());
        }
        for (const Job& j : m_jobs) {
            m_worst = std::max(m_worst, j.vm_native);
            if (j.vm_native > 1e-5)
                std::fprintf(stderr, "study: %s on the %s: the VM's image differs from the native one by %g\n",
                             j.c.shader.c_str(), object_name(j.c.object), j.vm_native);
        }
    }

    /// Completes each reference and writes the CSV.
    void finish() {
        for (Group& g : m_groups) finish_group(g);
        std::fprintf(stderr, "study: the references' own renders took %.0f s\n", m_reference_seconds);
        for (const Job& j : m_jobs)
            if (j.study != "config") m_csv.add(row_of(j));
    }

private:
    void plan_group(const std::string& ref_shader, render::Object object, noise::Variant variant) {
        Group g;
        g.shader = ref_shader;
        g.object = object;
        g.variant = variant;
        std::vector<std::pair<std::string, Technique>> techniques;
        for (const auto& shader : m_s.shaders) {
            if (reference_shader(shader) != ref_shader) continue;
            for (const Technique& t : techniques_for(shader, m_s)) {
                if (t.variant != variant || (t.plane_only && object != render::Object::Plane)) continue;
                techniques.emplace_back(shader, t);
                for (int spp : t.spps) g.batch = std::max(g.batch, spp);
            }
        }
        if (techniques.empty()) return;
        g.ref.batch = g.batch;
        bool fed = false;
        for (const auto& [shader, t] : techniques)
            for (int spp : t.spps) {
                Job j;
                j.study = "config";
                j.technique = t.label;
                j.c.shader = shader;
                j.c.object = object;
                j.c.variant = variant;
                j.c.clampoctaves = t.clampoctaves;
                j.c.use_double = t.use_double;
                j.c.bandlimit = t.bandlimit;
                j.c.spp = spp;
                j.c.size = m_s.size;
                j.c.threads = m_s.threads;
                j.vm_too = !t.use_double;
                j.native_too = !t.bandlimit;
                j.runs = m_s.runs;
                j.group = static_cast<int>(m_groups.size());
                // A configuration that renders exactly what a reference batch renders (the
                // reference's shader, in float, octaves unclamped, at the batch's spp) lends
                // the renders of its later rounds to the reference: one render, two uses.
                j.feeds = !fed && shader == ref_shader && !t.use_double && !t.bandlimit && !(has_octaves(shader) && t.clampoctaves) &&
                          spp == g.batch;
                fed |= j.feeds;
                g.jobs.push_back(m_jobs.size());
                m_jobs.push_back(std::move(j));
            }
        m_groups.push_back(std::move(g));
    }

    void add_timing(const char* study, const std::string& shader, int size, int threads, int runs) {
        Job j;
        j.runs = std::min(runs, m_s.runs);
        j.study = study;
        j.technique = study;
        j.c.shader = shader;
        j.c.object = render::Object::Sphere;
        j.c.size = size;
        j.c.threads = threads;
        m_jobs.push_back(std::move(j));
    }

    Row row_of(const Job& j) const {
        Row r;
        r.study = j.study;
        r.c = j.c;
        r.technique = j.technique;
        r.runs = static_cast<int>(std::max(j.native.size(), j.vm.size()));
        r.load = median(j.load);
        if (j.native_too) {
            r.native_s = median(j.native);
            r.native_cpu_s = median(j.native_cpu);
            r.native_surface_s = median(j.native_surface);
        }
        if (j.vm_too) {
            r.vm_s = median(j.vm);
            r.vm_cpu_s = median(j.vm_cpu);
            r.vm_surface_s = median(j.vm_surface);
        }
        if (j.vm_too && j.native_too) r.vm_native_diff = j.vm_native;
        return r;
    }

    /// The reference doubles until doubling it changes no configuration's RMSE by the tolerance.
    void finish_group(Group& g) {
        Config base;
        base.shader = g.shader;
        base.object = g.object;
        base.variant = g.variant;
        base.size = m_s.size;
        Reference& ref = g.ref;
        size_t lent = ref.batches.size();
        grow(m_scene, m_s, base, ref, m_s.ref_batches * g.batch);
        double change = 0;
        std::vector<float> full, half;
        while (true) {
            full = ref.image(ref.batches.size());
            half = ref.image(ref.batches.size() / 2);
            change = 0;
            for (size_t k : g.jobs)
                change = std::max(change, std::fabs(compare(m_jobs[k].image, full).rmse - compare(m_jobs[k].image, half).rmse));
            if (change < m_s.ref_tolerance || ref.spp() * 2 > m_s.ref_max_spp) break;
            grow(m_scene, m_s, base, ref, ref.spp() * 2);
        }
        std::string key = fmt::format("{} on the {}{}", g.shader, object_name(g.object),
                                      uses_noise(g.shader) ? fmt::format(", {} noise", noise::variant_name(g.variant)) : "");
        if (change >= m_s.ref_tolerance) {
            std::fprintf(stderr, "study: the reference for %s still changes RMSEs by %.3g at %d spp\n", key.c_str(), change,
                         ref.spp());
            m_unconverged = true;
        }
        Row r;
        r.study = "reference";
        r.c = base;
        r.c.clampoctaves = false;
        r.c.spp = ref.spp();
        r.c.threads = m_s.threads;
        r.technique = "reference";
        r.runs = 1;
        r.native_s = ref.seconds;  // the renders made for the reference alone
        Error e = compare(half, full);
        r.rmse = e.rmse;  // against its own first half: how much the last doubling moved it
        r.max_error = e.max;
        r.reference_spp = ref.spp() / 2;
        r.reference_change = change;
        m_csv.add(r);
        m_reference_seconds += ref.seconds;
        std::fprintf(stderr, "[%5.0f s] reference %s: %d spp (%zu of %zu batches lent by timing runs, %.0f s more); the last "
                     "doubling moved it by RMSE %.3g and the configurations' RMSEs by at most %.3g\n",
                     seconds(), key.c_str(), ref.spp(), lent, ref.batches.size(), ref.seconds, e.rmse, change);
        std::string name = fmt::format("{}_{}{}.png", g.shader, object_name(g.object),
                                       uses_noise(g.shader) ? std::string("_") + noise::variant_name(g.variant) : "");
        render::Image img;
        img.width = img.height = img.full_width = img.full_height = m_s.size;
        img.rgb.assign(full.begin(), full.end());
        std::string err;
        if (!render::write_image((fs::path(m_s.out) / "references" / name).string(), img, err))
            std::fprintf(stderr, "study: %s\n", err.c_str());
        for (size_t k : g.jobs) {
            const Job& j = m_jobs[k];
            Row row = row_of(j);
            Error against = compare(j.image, full);
            row.rmse = against.rmse;
            row.max_error = against.max;
            row.reference_spp = ref.spp();
            row.reference_change = std::fabs(against.rmse - compare(j.image, half).rmse);
            if (j.c.use_double)
                for (size_t f : g.jobs) {
                    const Config& o = m_jobs[f].c;
                    if (!o.use_double && !o.bandlimit && o.shader == j.c.shader && o.spp == j.c.spp && o.clampoctaves == j.c.clampoctaves)
                        row.float_double_diff = compare(j.image, m_jobs[f].image).max;
                }
            m_csv.add(row);
        }
    }

    const Settings& m_s;
    Scene m_scene;
    Csv m_csv;
    std::vector<Job> m_jobs;
    std::vector<Group> m_groups;
    std::chrono::steady_clock::time_point m_start = std::chrono::steady_clock::now();
    double m_worst = 0, m_reference_seconds = 0;
    bool m_unconverged = false;
};

using mortar::bench::split;

int usage() {
    std::fputs("usage: bench_study [--smoke] [--out DIR] [--runs N] [--threads N] [--shaders a,b,...]\n"
               "                   [--bandlimit-spps 1,4]\n"
               "                   [--phases configs,resolution,threads]\n"
               "Writes DIR/study.csv (every measurement) and DIR/references/*.png; docs/study.md explains them.\n"
               "--smoke: one shader at 32x32, few samples, one run each: a quick check that the study works.\n",
               stderr);
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    Settings s;
    std::vector<std::string> args(argv + 1, argv + argc);
    if (std::find(args.begin(), args.end(), "--smoke") != args.end()) {
        s.smoke = true;
        s.size = 32;
        s.runs = 2;  // so that a timing run lends its render to a reference, as in the full study
        s.spps = s.knob_spps = {1, 4};
        s.ref_batches = 4;
        s.ref_max_spp = 1024;
        s.ref_tolerance = 2e-3;
        s.shaders = {"fractalsum"};
        s.resolutions = {16, 32};
        s.resolution_shaders = {"fractalsum"};
        s.resolution_runs = 1;
        s.thread_size = 32;
    }
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        auto next = [&]() -> std::string {
            if (i + 1 >= args.size()) std::exit(usage());
            return args[++i];
        };
        if (a == "--smoke") continue;
        if (a == "--out") s.out = next();
        else if (a == "--runs") s.runs = std::atoi(next().c_str());
        else if (a == "--threads") s.threads = std::atoi(next().c_str());
        else if (a == "--shaders") s.shaders = split(next());
        else if (a == "--bandlimit-spps") {
            s.bandlimit_spps.clear();
            for (const auto& n : split(next())) s.bandlimit_spps.push_back(std::atoi(n.c_str()));
        }
        else if (a == "--phases") s.phases = split(next());
        else return usage();
    }
    for (const auto& name : s.shaders)
        if (!native::surface_for(name)) {
            std::fprintf(stderr, "bench_study: no native version of '%s'\n", name.c_str());
            return 2;
        }
    if (s.runs < 1 || s.threads < 1) return usage();
    for (int spp : s.bandlimit_spps)
        if (spp < 1) {
            std::fprintf(stderr, "bench_study: --bandlimit-spps takes sample counts of 1 or more\n");
            return 2;
        }
    fs::create_directories(fs::path(s.out) / "references");
    Study study(s);
    std::fprintf(stderr, "study: starting (load average %s)\n", load_average().c_str());
    study.plan();
    study.measure();
    study.finish();
    std::fprintf(stderr, "study: %.0f s in all; the VM's and native images differ by at most %.3g; wrote %s\n", study.seconds(),
                 study.worst_difference(), (fs::path(s.out) / "study.csv").c_str());
    if (study.worst_difference() > 1e-5) {
        std::fprintf(stderr, "study: FAILED: the VM's images must equal the native ones within 1e-5\n");
        return 1;
    }
    if (study.unconverged()) {
        std::fprintf(stderr, "study: FAILED: a reference did not converge\n");
        return 1;
    }
    return 0;
}
