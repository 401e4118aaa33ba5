// The renderer: rays against one analytic object, RenderMan's shading globals in camera space,
// 16x16-pixel grids per sample stratum (so neighbours in a grid are neighbouring pixels), light
// shaders run per grid on demand, and a box filter.
#include "runtime/render/render.h"

#include <algorithm>
#include <array>
#include <functional>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <mutex>
#include <thread>

#include <sys/mman.h>
#include <unistd.h>

#include <fmt/format.h>

#include "runtime/camera_spaces.h"
#include "runtime/hash.h"
#include "runtime/render/pipeline.h"
#include "runtime/render/stages/coverage.h"
#include "runtime/render/stages.h"
#include "runtime/render/scene.h"
#include "runtime/render/shadow_map.h"
#include "runtime/rsl_math.h"
#include "runtime/vm.h"

namespace mortar::render {

void* allocate_pixels(std::size_t bytes) {
    constexpr std::size_t kHuge = std::size_t{2} << 20;
    if (bytes >= kHuge) {
        const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
        void* p = std::aligned_alloc(kHuge, rounded);
        if (!p) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
        madvise(p, rounded, MADV_HUGEPAGE);  // advice: where refused, the pages stay small
#endif
        return p;
    }
    void* p = std::malloc(bytes > 0 ? bytes : 1);
    if (!p) throw std::bad_alloc();
    return p;
}

void free_pixels(void* p) noexcept { std::free(p); }

namespace {

using rsl::Mat4;
using rsl::Vec3;
using stage::kTile;
using stage::View;
constexpr int N = kGridSize;


// The shaders' times are taken per grid on the steady clock (a vDSO read, about 30 ns), not on
// the thread's CPU clock, which is a system call (1.4 to 3 us in this virtual machine, twice a
// grid: more than the renderer's own work on a grid of the flat shader). Each worker reads its CPU
// clock once at its start and once at its end, and scales its wall times by its share of the CPU,
// so time the machine gave to other work is still left out, spread evenly over the grids. With
// --profile the grids are timed on the CPU clock, as the VM's profile is (Worker::shader_clock).
std::chrono::nanoseconds thread_cpu_time() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec);
}

// What one thread_cpu_time() costs in CPU time: the median step between consecutive reads. An
// interval timed with two reads holds half of each, and so does the light time taken out of the
// surface's, so each leaves one read's cost behind (taken off when the grids are timed so).
std::chrono::nanoseconds cpu_read_cost() {
    std::array<std::chrono::nanoseconds, 15> steps;
    std::chrono::nanoseconds last = thread_cpu_time();
    for (auto& step : steps) {
        std::chrono::nanoseconds now = thread_cpu_time();
        step = now - last;
        last = now;
    }
    std::nth_element(steps.begin(), steps.begin() + 7, steps.end());
    return steps[7];
}

std::chrono::nanoseconds wall_time() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch());
}

// The maps the shaders see: the host's files, plus the skybox as "raytrace". A file is looked up
// along the direction as given (RSL shaders turn R into the map's space themselves, as shinymetal
// does with vtransform("world", R)); "raytrace" takes current-space directions, like trace(), and
// turns them to world space, so a reflection agrees with the sky drawn behind the object.
class SceneMaps : public TextureSource {
public:
    SceneMaps(const TextureSource* files, std::string sky, const Mat4& camera_from_world, const Vec3& background)
        : m_files(files), m_sky(std::move(sky)), m_background(background) {
        // The inverse of a rotation is its transpose; directions ignore the translation row.
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) m_world_from_camera[i][j] = camera_from_world[j][i];
    }

    bool texture(std::string_view file, const TextureOptions& o, int channels, int n, const TextureLookup* at, float* out,
                 std::string& error) const override {
        if (!m_files) return (error = "this renderer was given no texture reader", false);
        return m_files->texture(file, o, channels, n, at, out, error);
    }

    bool info(std::string_view file, std::string_view name, TextureInfo& out) const override {
        return m_files && m_files->info(file == "raytrace" ? std::string_view(m_sky) : file, name, out);
    }

    bool environment(std::string_view file, const TextureOptions& o, int channels, int n, const TextureLookup* at,
                     float* out, std::string& error) const override {
        if (file != "raytrace") {
            if (!m_files) return (error = "this renderer was given no texture reader", false);
            return m_files->environment(file, o, channels, n, at, out, error);
        }
        if (m_sky.empty()) {
            for (int k = 0; k < n; ++k)
                for (int c = 0; c < channels; ++c)
                    out[k * channels + c] = channels == 1 ? (m_background.x + m_background.y + m_background.z) / 3 : m_background[c];
            return true;
        }
        std::vector<TextureLookup> world(at, at + n);
        for (TextureLookup& l : world)
            for (float* v : {l.R, l.dRdx, l.dRdy}) {
                float r[3];
                for (int j = 0; j < 3; ++j)
                    r[j] = v[0] * m_world_from_camera[0][j] + v[1] * m_world_from_camera[1][j] + v[2] * m_world_from_camera[2][j];
                std::copy(r, r + 3, v);
            }
        return m_files->environment(m_sky, o, channels, n, world.data(), out, error);
    }

    /// The sky along world-space directions (the background's lookups).
    bool sky(int n, const TextureLookup* at, float* rgb, std::string& error) const {
        return m_files->environment(m_sky, TextureOptions{}, 3, n, at, rgb, error);
    }

private:
    const TextureSource* m_files;
    std::string m_sky;
    Vec3 m_background;
    float m_world_from_camera[3][3] = {};
};

// What arrives along world-space directions from past the scene: the skybox, or the background.
void sky_along(const SceneMaps& maps, bool skybox, const Vec3& bg, int n, const Vec3* dirs, float* rgb) {
    std::string error;
    if (skybox) {
        std::vector<TextureLookup> at(static_cast<size_t>(n));
        for (int k = 0; k < n; ++k)
            for (int c = 0; c < 3; ++c) at[static_cast<size_t>(k)].R[c] = dirs[k][c];
        if (maps.sky(n, at.data(), rgb, error)) return;
    }
    for (int k = 0; k < n; ++k)
        for (int c = 0; c < 3; ++c) rgb[3 * k + c] = bg[c];
}

// Per-thread shading services: named spaces, and the lights of the grid being shaded.
class Services : public ShadingServices {
public:
    Services(const View& view, bool light_side, bool u_wraps)
        : m_view(view), m_light_side(light_side), m_u_wraps(u_wraps) {}

    bool u_wraps() const override { return m_u_wraps; }
    noise::Variant noise_variant() const override { return m_noise; }
    const Vm* surface_shader() const override { return m_surface; }
    const Vm* displacement_shader() const override { return m_displacement; }
    const TextureSource* textures() const override { return m_textures; }
    // Worked out for the grid the first time a shader asks (stage::complete), unless the grid has it.
    const Footprint* footprint() const override {
        if (m_hits && !(m_hits->have & stage::kPartFootprint)) m_complete_footprint();
        return &m_footprint;
    }

    // option("Format") is the full frame's width, height and pixel aspect ratio (1);
    // attribute("identifier:name") names the object.
    bool info(std::string_view kind, std::string_view name, NamedValue& out) const override {
        if (kind == "option" && name == "Format") {
            out.kind = bc::RegKind::Float;
            out.length = 3;
            out.data = m_format;
            return true;
        }
        if (kind == "option" && name == "PixelFilter") {
            out.kind = bc::RegKind::String;
            out.text = &m_pixel_filter;
            return true;
        }
        if (kind == "attribute" && name == "identifier:name") {
            out.kind = bc::RegKind::String;
            out.text = &m_object_name;
            return true;
        }
        return false;
    }

    bool shadow(std::string_view name, const ShadowOptions& o, int n, const ShadowLookup* at, float* out,
                std::string& error) override {
        return m_scene->shadow(name, o, n, at, out, error);
    }
    void occlusion(const OcclusionOptions& o, int n, const float* P, const float* N, float* occlusion, float* indirect) override {
        m_scene->occlusion(o, n, P, N, occlusion, indirect);
    }

    bool space_to_current(std::string_view from, float out[16]) override {
        Mat4 m;
        if (from == "current" || from == "camera") {
            m = Mat4(1.0f);
        } else if (from == "world") {
            m = m_view.camera_from_world;
        } else if (from == "object") {
            m = m_view.camera_from_object;
        } else if (from == "shader") {
            // A surface's shader space is its object's; a light's is the world.
            m = m_light_side ? m_view.camera_from_world : m_view.camera_from_object;
        } else if (!m_spaces || !m_spaces->camera_from(from, m)) {  // screen, NDC, raster
            return false;
        }
        rsl::matrix_to_rsl(m, out);
        return true;
    }

    const std::vector<LightValues>& lights() override {
        if (!m_lit) {
            m_lit = true;
            m_light_error = m_light_runner ? m_light_runner() : std::string();
        }
        return m_values;
    }

    void begin_grid() {
        m_lit = false;
        m_values.clear();
    }

    std::function<std::string()> m_light_runner;
    std::vector<LightValues> m_values;
    std::string m_light_error;
    noise::Variant m_noise = noise::Variant::Gradient;
    const Vm* m_surface = nullptr;
    const Vm* m_displacement = nullptr;
    const TextureSource* m_textures = nullptr;
    const SceneQueries* m_scene = nullptr;
    float m_format[3] = {0, 0, 1};
    std::string m_object_name;
    const CameraSpaces* m_spaces = nullptr;
    std::string m_pixel_filter;
    Footprint m_footprint;
    const stage::Hits* m_hits = nullptr;       // the grid's hits, whose footprint m_footprint points at
    std::function<void()> m_complete_footprint;  // adds it to them

private:
    const View& m_view;
    bool m_light_side;
    bool m_u_wraps;
    bool m_lit = false;
};


// Sets the instance's parameter values. Point, vector and normal values are given in the shader's
// own space (`current_from_shader`: the object's for a surface, the world's for a light), as
// RenderMan passes them, and are transformed to "current" like the shader's own defaults.
bool apply_params(Vm& vm, const ShaderInstance& s, const Mat4& current_from_shader, std::string& error) {
    for (const auto& [name, values] : s.params) {
        // A uniform parameter takes its values once; a varying one the same values at every lane.
        std::vector<float> data = values;
        for (const bc::Param& p : s.program.params) {
            if (s.program.str(p.name) != name || (p.type != 'p' && p.type != 'v' && p.type != 'n')) continue;
            for (size_t k = 0; k + 3 <= data.size(); k += 3) {
                Vec3 t(data[k], data[k + 1], data[k + 2]);
                t = p.type == 'p' ? rsl::transform_point(current_from_shader, t)
                  : p.type == 'v' ? rsl::transform_vector(current_from_shader, t)
                                  : rsl::transform_normal(current_from_shader, t);
                data[k] = t.x;
                data[k + 1] = t.y;
                data[k + 2] = t.z;
            }
        }
        if (!vm.set_param(name, data.data(), data.size())) {
            error = fmt::format("shader '{}': cannot set parameter '{}' from {} value{}", s.program.str(s.program.name), name,
                                values.size(), values.size() == 1 ? "" : "s");
            return false;
        }
    }
    for (const auto& [name, value] : s.string_params) {
        if (!vm.set_param_string(name, value)) {
            error = fmt::format("shader '{}': cannot set string parameter '{}'", s.program.str(s.program.name), name);
            return false;
        }
    }
    return true;
}


// The globals a surface, displacement or atmosphere binds (null: the shader does not use it),
// looked up by name once per VM, not per grid.
struct SurfaceSlots {
    float *P, *N, *Ng, *I, *dPdu, *dPdv, *Cs, *Os, *Ci, *Oi, *u, *v, *s, *t, *du, *dv, *E, *ncomps;
    template <class F> static SurfaceSlots find(F&& slot) {
        return {slot("P"),  slot("N"),  slot("Ng"), slot("I"), slot("dPdu"), slot("dPdv"), slot("Cs"), slot("Os"), slot("Ci"),
                slot("Oi"), slot("u"),  slot("v"),  slot("s"), slot("t"),    slot("du"),   slot("dv"), slot("E"),  slot("ncomps")};
    }
};

// A light shader's globals, likewise.
struct LightSlots {
    float *Ps, *P, *N, *Ng, *L, *Cl, *Ol, *E;
    static LightSlots find(Vm& vm) {
        return {vm.global("Ps"), vm.global("P"), vm.global("N"), vm.global("Ng"),
                vm.global("L"),  vm.global("Cl"), vm.global("Ol"), vm.global("E")};
    }
};

// A register's lanes from the grid's (registers are component-major, kLanes apart).
void copy_lanes(float* g, const float (*from)[N], int lanes) {
    if (g)
        for (int c = 0; c < 3; ++c) std::copy_n(from[c], lanes, g + c * N);
}
void copy_lanes(float* g, const float* from, int lanes) {
    if (g) std::copy_n(from, lanes, g);
}
void fill_lanes(float* g, const Vec3& value, int lanes) {
    if (g)
        for (int c = 0; c < 3; ++c) std::fill_n(g + c * N, lanes, value[c]);
}

// globals: the surface's (or a displacement's or an atmosphere's) globals from the grid's hits,
// written straight into its registers.
void bind_globals(const SurfaceSlots& g, const stage::Hits& h, int lanes) {
    copy_lanes(g.P, h.P, lanes);
    copy_lanes(g.N, h.N, lanes);
    copy_lanes(g.Ng, h.Ng, lanes);
    copy_lanes(g.I, h.P, lanes);
    copy_lanes(g.dPdu, h.dPdu, lanes);
    copy_lanes(g.dPdv, h.dPdv, lanes);
    fill_lanes(g.Cs, Vec3(1.0f), lanes);
    fill_lanes(g.Os, Vec3(1.0f), lanes);
    fill_lanes(g.Ci, Vec3(0.0f), lanes);
    fill_lanes(g.Oi, Vec3(1.0f), lanes);
    copy_lanes(g.u, h.u, lanes);
    copy_lanes(g.v, h.v, lanes);
    copy_lanes(g.s, h.u, lanes);
    copy_lanes(g.t, h.v, lanes);
    copy_lanes(g.du, h.du, lanes);
    copy_lanes(g.dv, h.dv, lanes);
    if (g.E) g.E[0] = g.E[1] = g.E[2] = 0.0f;
    if (g.ncomps) g.ncomps[0] = 3.0f;
}

// The parts of the hits (stage::HitPart) that a shader binding these slots reads.
unsigned parts_read(const SurfaceSlots& g) {
    unsigned parts = 0;
    if (g.u || g.v || g.s || g.t) parts |= stage::kPartUV;
    if (g.N || g.Ng) parts |= stage::kPartNormals;
    if (g.dPdu || g.dPdv) parts |= stage::kPartTangents;
    if (g.du || g.dv) parts |= stage::kPartFootprint;
    return parts;
}

// What the renderer shares between its workers: the frame, the scene, and the results so far.
struct Shared {
    const RenderOptions& o;
    const View& view;
    const ShaderInstance* surface;
    const NativeSurface* native;
    const std::vector<ShaderInstance>& lights;
    const SceneMaps& maps;
    const CameraSpaces& spaces;
    const SceneQueries& queries;
    const stage::RayFrame frame;
    const stage::GaussianWeights gaussian_weights;
    const stage::Outline outline;
    struct Aov {
        uint32_t reg;
        int comps;
    };
    std::vector<Aov> aovs;
    size_t naov = 0;
    Vec3 bg;
    bool gaussian = false;
    int apron = 0, core = kTile, tiles_x = 0, tx0 = 0, ty0 = 0, crop_tiles_x = 0, tiles = 0;
    float cell_x = 0, cell_y = 0;
    Vec3 ray_dx, ray_dy;
    // Grids that stage::block_misses_sphere proves empty skip rays, hit and composite: only for the
    // sphere alone, with nothing looked up behind it (no skybox) and no coverage stage.
    bool skip_missing_blocks = false;
    Image& out;

    std::atomic<int> next{0};
    std::atomic<bool> failed{false};
    std::mutex mutex;
    int done = 0;             // guarded by mutex
    std::string first_error;  // guarded by mutex
    std::atomic<uint64_t> samples{0}, instructions{0}, grids{0}, nonfinite{0};
    std::string first_nonfinite;               // guarded by mutex
    std::atomic<bool> nonfinite_noted{false};  // first_nonfinite is set: no thread looks again
    uint64_t printed = 0, print_dropped = 0;   // guarded by mutex
    std::vector<std::string> warnings;         // guarded by mutex
    std::atomic<int64_t> surface_ns{0}, displacement_ns{0}, atmosphere_ns{0};  // RenderStats::*_seconds
    VmProfile profile;                                                         // guarded by mutex

    Shared(const RenderOptions& opt, const View& v, const ShaderInstance* s, const NativeSurface* n,
           const std::vector<ShaderInstance>& l, const SceneMaps& m, const CameraSpaces& sp, const SceneQueries& q, Image& image)
        : o(opt), view(v), surface(s), native(n), lights(l), maps(m), spaces(sp), queries(q), frame(opt, v),
          gaussian_weights(frame, opt.spp),
          outline(opt.coverage ? stage::make_outline(opt, v, frame) : stage::Outline()), out(image) {}

    bool fail(const std::string& error) {
        std::lock_guard<std::mutex> lock(mutex);
        if (first_error.empty()) first_error = error;
        failed = true;
        return false;
    }
};

// One thread's state: its VMs and their globals' slots, and every buffer a grid and a tile need,
// allocated once here and reused.
struct Worker {
    Shared& sh;
    const RenderOptions& o;
    std::unique_ptr<Vm> surface;
    std::unique_ptr<Vm> displacement;
    std::vector<std::unique_ptr<Vm>> lights;
    std::vector<LightSlots> light_slots;
    std::vector<std::vector<float>> light_L;  // toward the light, per light
    std::unique_ptr<Atmosphere> atmosphere;
    Services surface_services;
    Services light_services;
    SurfaceSlots surface_slots{}, displacement_slots{}, atmosphere_slots{};
    std::vector<float> native_globals;  // a native surface's globals (no VM registers)

    stage::Rays rays;
    stage::Hits hits;
    // The parts of the hits every grid works out (the globals some shader binds); the footprint,
    // when not among them, waits for a shader to ask for it (Services::footprint).
    unsigned eager_parts = stage::kAllParts;
    stage::Samples samples;
    int background_lanes = 0;  // samples holds the background (alpha 0) over these lanes
    stage::Film film;
    float behind[3][N];  // what each lane sees past the object
    // How much of each lane's cell the object covers: set to 1 once a tile unless the coverage
    // stage runs (RenderOptions::coverage), which writes it every grid.
    float cover[N];
    std::vector<TextureLookup> sky_query;
    std::vector<int> sky_lanes;
    std::vector<float> sky_rgb = std::vector<float>(3 * N);
    std::vector<float> lane_aov;
    // The grid being shaded (what the light stage needs when the surface asks for light).
    int tw = 0, th = 0, lanes = 0;
    uint32_t seed = 0;
    // The shaders' wall times on this thread (scaled to CPU time by add_times), and the clocks
    // at the worker's start.
    std::chrono::nanoseconds light_time{}, surface_wall{}, displacement_wall{}, atmosphere_wall{};
    std::chrono::nanoseconds cpu_start = thread_cpu_time(), wall_start = wall_time();
    // Profiled, the VM reads the CPU clock around each run anyway, and its figures are compared
    // with these: then the shaders are timed on the CPU clock too, exactly, and not scaled.
    const bool cpu_clock_per_grid;
    std::chrono::nanoseconds shader_clock() const { return cpu_clock_per_grid ? thread_cpu_time() : wall_time(); }
    std::chrono::nanoseconds read_cost{};  // one shader_clock() read's own cost, on the CPU clock

    Worker(Shared& s)
        : sh(s), o(s.o), surface_services(s.view, false, s.o.object != Object::Plane),
          light_services(s.view, true, s.o.object != Object::Plane), film(s.naov), lane_aov(N * s.naov),
          cpu_clock_per_grid(s.o.profile) {
        if (cpu_clock_per_grid) read_cost = cpu_read_cost();
    }

    bool init();
    bool run_tile(int job);
    bool shade(int sample, int x0, int y0);
    std::string run_lights();
    void report(Vm& vm, int sample, int x0, int y0);
    void add_times();
};

// The shaders' wall times, scaled by the share of the worker's life it had the CPU, into the
// render's CPU times.
void Worker::add_times() {
    const double wall = static_cast<double>((wall_time() - wall_start).count());
    const double cpu = static_cast<double>((thread_cpu_time() - cpu_start).count());
    const double share = cpu_clock_per_grid ? 1.0 : wall > 0 ? std::clamp(cpu / wall, 0.0, 1.0) : 1.0;
    const auto scaled = [&](std::chrono::nanoseconds t) { return static_cast<int64_t>(static_cast<double>(t.count()) * share); };
    sh.surface_ns += scaled(surface_wall);
    sh.displacement_ns += scaled(displacement_wall);
    sh.atmosphere_ns += scaled(atmosphere_wall);
}

bool Worker::init() {
    std::string err;
    for (Services* s : {&surface_services, &light_services}) {
        s->m_noise = o.noise;
        s->m_textures = &sh.maps;
        s->m_format[0] = static_cast<float>(o.width);
        s->m_format[1] = static_cast<float>(o.height);
        s->m_object_name = o.object == Object::Sphere ? "sphere" : o.object == Object::Plane ? "plane" : "sphere+plane";
        s->m_spaces = &sh.spaces;
        s->m_scene = &sh.queries;
        s->m_pixel_filter = o.filter == Filter::Gaussian ? "gaussian" : "box";
        // Each lane's footprint, which the VMs read.
        s->m_footprint = Footprint{hits.foot[0], hits.foot[1], hits.foot[2], hits.foot[3], hits.foot[4], hits.foot[5]};
        s->m_hits = &hits;
        s->m_complete_footprint = [this] { stage::complete(sh.view, rays, sh.cell_x, sh.cell_y, stage::kPartFootprint, hits); };
    }
    const View& view = sh.view;
    if (sh.surface) {
        surface = Vm::create(sh.surface->program, err, &surface_services);
        light_services.m_surface = surface.get();
        if (!surface || !apply_params(*surface, *sh.surface, view.camera_from_object, err)) return sh.fail(err);
        surface->set_instruction_budget(o.instruction_budget);
        surface->set_check_nonfinite(o.check_nonfinite);
        surface->set_profiling(o.profile);
        surface_slots = SurfaceSlots::find([&](const char* name) { return surface->global(name); });
    } else {
        // A native surface reads its globals from these buffers instead of VM registers: those
        // it names (all, if it names none), and Ci and Oi.
        native_globals.assign(24 * N, 0.0f);
        const std::vector<std::string>& reads = sh.native->reads;
        const auto bound = [&](std::string_view name) {
            return reads.empty() || name == "Ci" || name == "Oi" || std::find(reads.begin(), reads.end(), name) != reads.end();
        };
        surface_slots = SurfaceSlots::find([&](std::string_view name) -> float* {
            static constexpr std::string_view kTriples[] = {"P", "N", "Ng", "I", "Ci", "Oi"};
            for (size_t k = 0; k < 6; ++k)
                if (name == kTriples[k]) return bound(name) ? native_globals.data() + k * 3 * N : nullptr;
            static constexpr std::string_view kFloats[] = {"s", "t", "u", "v", "du", "dv"};
            for (size_t k = 0; k < 6; ++k)
                if (name == kFloats[k]) return bound(name) ? native_globals.data() + (18 + k) * N : nullptr;
            return nullptr;
        });
    }
    if (o.displacement) {
        displacement = Vm::create(o.displacement->program, err, &surface_services);
        if (!displacement || !apply_params(*displacement, *o.displacement, view.camera_from_object, err)) return sh.fail(err);
        displacement->set_instruction_budget(o.instruction_budget);
        displacement->set_check_nonfinite(o.check_nonfinite);
        surface_services.m_displacement = light_services.m_displacement = displacement.get();
        displacement_slots = SurfaceSlots::find([&](const char* name) { return displacement->global(name); });
    }
    if (o.atmosphere) {
        atmosphere = Atmosphere::create(*o.atmosphere, surface_services, [&](Vm& vm, std::string& e) {
            return apply_params(vm, *o.atmosphere, view.camera_from_world, e);
        }, err);
        if (!atmosphere) return sh.fail(err);
        atmosphere->vm().set_instruction_budget(o.instruction_budget);
        atmosphere->vm().set_check_nonfinite(o.check_nonfinite);
        atmosphere_slots = SurfaceSlots::find([&](const char* name) { return atmosphere->vm().global(name); });
    }
    for (const auto& l : sh.lights) {
        auto vm = Vm::create(l.program, err, &light_services);
        if (!vm || !apply_params(*vm, l, view.camera_from_world, err)) return sh.fail(err);
        vm->set_instruction_budget(o.instruction_budget);
        vm->set_check_nonfinite(o.check_nonfinite);
        light_slots.push_back(LightSlots::find(*vm));
        lights.push_back(std::move(vm));
        light_L.emplace_back(3 * N, 0.0f);
    }
    // What the grids work out: the parts the shaders' globals read (a native surface's included).
    // With a displacement, which moves P and N, the footprint is taken before it runs, as from
    // the undisplaced surface.
    if (displacement) {
        eager_parts = stage::kAllParts;
    } else {
        eager_parts = parts_read(surface_slots) | parts_read(atmosphere_slots);
        for (const LightSlots& l : light_slots)
            if (l.N || l.Ng) eager_parts |= stage::kPartNormals;
    }
    // Lights run for a grid only if the surface asks for light; their time is not the surface's.
    surface_services.m_light_runner = [this]() -> std::string {
        auto lights_start = shader_clock();
        std::string lights_error = run_lights();
        light_time += shader_clock() - lights_start + read_cost;
        return lights_error;
    };
    return true;
}

// lights: every light shader on the grid's hits, its globals bound from them; the surface sees
// L reversed (toward the light) and Cl.
std::string Worker::run_lights() {
    static const std::vector<float> zeros(3 * N, 0.0f);
    for (size_t k = 0; k < lights.size(); ++k) {
        Vm& lv = *lights[k];
        const LightSlots& g = light_slots[k];
        copy_lanes(g.Ps, hits.P, lanes);
        copy_lanes(g.P, hits.P, lanes);
        copy_lanes(g.N, hits.N, lanes);
        copy_lanes(g.Ng, hits.Ng, lanes);
        fill_lanes(g.L, Vec3(0.0f), lanes);
        fill_lanes(g.Cl, Vec3(0.0f), lanes);
        fill_lanes(g.Ol, Vec3(0.0f), lanes);
        if (g.E) g.E[0] = g.E[1] = g.E[2] = 0.0f;
        std::string lerr;
        if (!lv.run(tw, th, lerr, hits.mask, seed)) return lerr;
        std::vector<float>& toward = light_L[k];
        // A light whose L is zero at every lane (an ambient light) is handed on without one: each
        // integral, illuminance and ambient() alike, treats a null L as it treats a zero one, and
        // diffuse, specular and phong then skip it instead of working every term to discard it.
        uint32_t directed = 0;
        if (g.L) {
            for (int c = 0; c < 3; ++c) {
                float* t = toward.data() + c * N;
                const float* L = g.L + c * N;
                for (int l = 0; l < lanes; ++l) {
                    t[l] = -L[l];
                    directed |= static_cast<uint32_t>(L[l] != 0.0f);
                }
            }
        }
        const std::string* category = lv.param_string("__category");
        surface_services.m_values.push_back(LightValues{directed ? toward.data() : nullptr, g.Cl ? g.Cl : zeros.data(),
                                                        category ? std::string_view(*category) : std::string_view(), &lv});
    }
    return {};
}

// What a shader of this worker left from the grid: printf output (passed on up to the limit),
// warnings (each once), and with check_nonfinite the first NaN or infinity it made.
void Worker::report(Vm& vm, int sample, int x0, int y0) {
    std::string text = vm.take_output();
    std::vector<std::string> found = vm.take_warnings();
    const Vm::NonFinite* f = o.check_nonfinite && !sh.nonfinite_noted ? vm.first_nonfinite() : nullptr;
    if (text.empty() && found.empty() && !f) return;
    std::lock_guard<std::mutex> lock(sh.mutex);
    size_t room = sh.printed < o.print_limit ? static_cast<size_t>(o.print_limit - sh.printed) : 0;
    size_t n = std::min(room, text.size());
    if (n > 0) {
        if (o.print) o.print(std::string_view(text).substr(0, n));
        else std::fwrite(text.data(), 1, n, stdout);
    }
    sh.printed += n;
    sh.print_dropped += text.size() - n;
    for (auto& m : found)
        if (std::find(sh.warnings.begin(), sh.warnings.end(), m) == sh.warnings.end()) sh.warnings.push_back(std::move(m));
    if (f && !sh.nonfinite_noted) {
        sh.nonfinite_noted = true;
        const bc::Program& p = vm.program();
        sh.first_nonfinite = fmt::format("pixel ({}, {}), sample {}: shader '{}'{}{}: {} with {}", x0 + f->lane % tw, y0 + f->lane / tw,
                                         sample, p.str(p.name), f->where.empty() ? "" : " at ", f->where, f->instruction, f->values);
    }
}

// shade: the displacement, the surface (which may run the lights) and the atmosphere on the
// grid's hits. False once the render has failed.
bool Worker::shade(int sample, int x0, int y0) {
    std::string err;
    if (displacement) {
        Vm& dv = *displacement;
        bind_globals(displacement_slots, hits, lanes);
        auto start = shader_clock();
        if (!dv.run(tw, th, err, hits.mask, seed)) return sh.fail(err);
        displacement_wall += shader_clock() - start;
        // What the displacement left in P and N is the surface's P and N.
        for (int c = 0; c < 3; ++c)
            for (int l = 0; l < lanes; ++l) {
                if (!hits.mask[l]) continue;
                if (displacement_slots.P) hits.P[c][l] = displacement_slots.P[l + c * N];
                if (displacement_slots.N) hits.N[c][l] = displacement_slots.N[l + c * N];
            }
    }
    bind_globals(surface_slots, hits, lanes);
    surface_services.begin_grid();
    // Time in the surface shader, less the light shaders it runs (the same VMs whether the
    // surface is a VM or native): what a VM/native ratio compares.
    light_time = {};
    auto surface_start = shader_clock();
    if (surface) {
        if (!surface->run(tw, th, err, hits.mask, seed)) return sh.fail(err);
        sh.instructions += surface->executed();
    } else {
        NativeGrid g;
        const SurfaceSlots& s = surface_slots;
        g.n = lanes;
        g.mask = hits.mask;
        g.P = s.P;
        g.N = s.N;
        g.Ng = s.Ng;
        g.I = s.I;
        g.s = s.s;
        g.t = s.t;
        g.Ci = s.Ci;
        g.Oi = s.Oi;
        g.lights = [&]() -> const std::vector<LightValues>& { return surface_services.lights(); };
        g.width = tw;
        g.height = th;
        g.u = s.u;
        g.v = s.v;
        g.du = s.du;
        g.dv = s.dv;
        g.services = &surface_services;
        sh.native->shade(g);
    }
    surface_wall += std::max(shader_clock() - surface_start - light_time - read_cost, std::chrono::nanoseconds{0});
    if (!surface_services.m_light_error.empty()) return sh.fail(surface_services.m_light_error);
    if (atmosphere) {
        // The atmosphere along the eye ray, after the surface (P, I, E as the surface's).
        bind_globals(atmosphere_slots, hits, lanes);
        auto atmosphere_start = shader_clock();
        bool ran = atmosphere->run(tw, th, hits.mask, surface_slots.Ci, surface_slots.Oi, seed, err);
        atmosphere_wall += shader_clock() - atmosphere_start;
        if (!ran || !(err = surface_services.m_light_error).empty()) return sh.fail(err);
    }
    ++sh.grids;
    if (displacement) report(*displacement, sample, x0, y0);
    if (surface) report(*surface, sample, x0, y0);
    if (atmosphere) report(atmosphere->vm(), sample, x0, y0);
    for (const auto& lv : lights) report(*lv, sample, x0, y0);
    return true;
}

// One tile: its grids (one per sample stratum) through rays, hit, globals, shade and film, then
// the tile's pixels into the image. False once the render has failed.
bool Worker::run_tile(int job) {
    const int tile_col = sh.tx0 + job % sh.crop_tiles_x, tile_row = sh.ty0 + job / sh.crop_tiles_x;
    const int tile = tile_row * sh.tiles_x + tile_col;
    const int cx0 = tile_col * sh.core, cy0 = tile_row * sh.core;  // the core pixels this tile writes
    const int cw = std::min(sh.core, o.width - cx0), ch = std::min(sh.core, o.height - cy0);
    const int x0 = std::max(0, cx0 - sh.apron), y0 = std::max(0, cy0 - sh.apron);  // the grid's pixels
    tw = std::min(o.width, cx0 + sh.core + sh.apron) - x0;
    th = std::min(o.height, cy0 + sh.core + sh.apron) - y0;
    lanes = tw * th;
    film.begin(cx0, cy0, cw, ch);
    // Without an outline to cover, every cell is whole: cover stays 1 and no lane is blended.
    const bool covering = sh.outline.kind != stage::Outline::Kind::None;
    if (!covering) std::fill_n(cover, lanes, 1.0f);
    // A grid whose rays cannot reach the sphere is all background: its samples are what a miss
    // composites to (the background, alpha 0, AOVs 0), filled once and kept while no grid
    // composites, and its hits are not worked out. The film takes them as it takes any samples.
    if (sh.skip_missing_blocks && stage::block_misses_sphere(sh.frame, sh.view.pos, x0, y0, tw, th)) {
        if (background_lanes < lanes) {
            for (int c = 0; c < 3; ++c) std::fill_n(samples.rgb[c], lanes, sh.bg[c]);
            std::fill_n(samples.alpha, lanes, 0.0f);
            background_lanes = lanes;
        }
        std::fill_n(lane_aov.begin(), static_cast<size_t>(lanes) * sh.naov, 0.0f);
        const float* aov = sh.naov > 0 ? lane_aov.data() : nullptr;
        for (int sample = 0; sample < o.spp; ++sample) {
            if (o.cancel && o.cancel->load(std::memory_order_relaxed)) return sh.fail("cancelled");
            if (sh.gaussian) {
                // Jittered weights read the film positions of the rays.
                if (!sh.gaussian_weights.tabled()) stage::camera_rays(sh.frame, x0, y0, tw, th, sample, rays);
                stage::accumulate_gaussian(sh.gaussian_weights, rays, sample, x0, y0, tw, lanes, samples, aov, film);
            } else {
                stage::accumulate_box(lanes, samples, aov, film);
            }
        }
        stage::write_tile(film, o.filter, o.spp, sh.bg, sh.out);
        if (o.progress) {
            std::lock_guard<std::mutex> lock(sh.mutex);
            o.progress(++sh.done, sh.tiles);
        }
        return true;
    }
    for (int sample = 0; sample < o.spp; ++sample) {
        if (o.cancel && o.cancel->load(std::memory_order_relaxed)) return sh.fail("cancelled");
        seed = static_cast<uint32_t>(tile * o.spp + sample);
        stage::camera_rays(sh.frame, x0, y0, tw, th, sample, rays);
        if (covering) stage::coverage(sh.outline, sh.frame, x0, y0, tw, sample, rays, cover);
        stage::hit(sh.view, o.object, rays, hits, eager_parts & stage::kPartsBeyondFootprint);
        const bool any = hits.any;
        if (any) {
            if (eager_parts & stage::kPartFootprint) stage::complete(sh.view, rays, sh.cell_x, sh.cell_y, eager_parts, hits);
            if (!shade(sample, x0, y0)) return false;
        }
        const float* ci = any ? surface_slots.Ci : nullptr;
        const float* oi = any ? surface_slots.Oi : nullptr;
        if (any && atmosphere) {
            ci = atmosphere->ci(ci);
            oi = atmosphere->oi(oi);
        }
        for (int c = 0; c < 3; ++c) std::fill_n(behind[c], lanes, sh.bg[c]);
        if (!o.environment.empty()) {
            // The sky behind each lane that shows it: a miss, a hit the surface left partly
            // transparent or one that covers part of its cell (an opaque, covering hit needs no lookup).
            sky_lanes.clear();
            sky_query.clear();
            for (int l = 0; l < lanes; ++l) {
                if (hits.mask[l] && cover[l] == 1.0f && (!oi || (oi[l] == 1 && oi[l + N] == 1 && oi[l + 2 * N] == 1))) continue;
                sky_lanes.push_back(l);
                TextureLookup at;
                for (int c = 0; c < 3; ++c) {
                    at.R[c] = rays.d[c][l];
                    at.dRdx[c] = sh.ray_dx[c];
                    at.dRdy[c] = sh.ray_dy[c];
                }
                sky_query.push_back(at);
            }
            std::string sky_error;
            if (!sky_query.empty() && !sh.maps.sky(static_cast<int>(sky_query.size()), sky_query.data(), sky_rgb.data(), sky_error))
                return sh.fail(fmt::format("environment map '{}': {}", o.environment, sky_error));
            for (size_t k = 0; k < sky_lanes.size(); ++k)
                for (int c = 0; c < 3; ++c) behind[c][sky_lanes[k]] = sky_rgb[3 * k + static_cast<size_t>(c)];
        }
        uint64_t shaded = 0, bad = 0;
        stage::composite(hits.mask, lanes, ci, oi, behind, samples, shaded, bad);
        background_lanes = 0;
        if (covering) stage::blend_coverage(cover, lanes, behind, samples);
        sh.samples += shaded;
        sh.nonfinite += bad;
        const float* aov = nullptr;
        if (sh.naov > 0) {
            size_t k = 0;
            for (const Shared::Aov& a : sh.aovs) {
                const float* data = surface ? surface->reg_data(a.reg) : nullptr;
                for (int comp = 0; comp < a.comps; ++comp, ++k)
                    for (int l = 0; l < lanes; ++l)
                        lane_aov[static_cast<size_t>(l) * sh.naov + k] = hits.mask[l] && data ? data[l + comp * N] : 0.0f;
            }
            aov = lane_aov.data();
        }
        if (sh.gaussian) stage::accumulate_gaussian(sh.gaussian_weights, rays, sample, x0, y0, tw, lanes, samples, aov, film);
        else stage::accumulate_box(lanes, samples, aov, film);
    }
    stage::write_tile(film, o.filter, o.spp, sh.bg, sh.out);
    if (o.progress) {
        std::lock_guard<std::mutex> lock(sh.mutex);
        o.progress(++sh.done, sh.tiles);
    }
    return true;
}

}  // namespace

namespace {


bool render_any(const ShaderInstance* surface, const NativeSurface* native, const std::vector<ShaderInstance>& lights,
                const RenderOptions& o, Image& out, RenderStats& stats, std::string& error) {
    if (o.width < 1 || o.height < 1 || o.spp < 1 || o.threads < 1) {
        error = "the image size, samples per pixel and threads must all be at least 1";
        return false;
    }
    const View view = stage::make_view(o);
    auto edge = [](int size, float f) { return std::clamp(static_cast<int>(std::ceil(static_cast<double>(size) * f)), 0, size); };
    const int wx0 = edge(o.width, o.crop[0]), wx1 = edge(o.width, o.crop[1]);
    const int wy0 = edge(o.height, o.crop[2]), wy1 = edge(o.height, o.crop[3]);
    if (wx1 <= wx0 || wy1 <= wy0) {
        error = "the crop window holds no pixels";
        return false;
    }
    // Tiles stay on the full frame's lattice (and keep its tile numbers, which seed random()), so
    // a crop renders its pixels exactly as the full frame does. A gaussian needs the samples around
    // each pixel: its tiles have 12x12-pixel cores inside 16x16 grids that reach 2 pixels beyond.
    const bool gaussian = o.filter == Filter::Gaussian;
    const int apron = gaussian ? 2 : 0, core = kTile - 2 * apron;
    const int tiles_x = (o.width + core - 1) / core;
    const int tx0 = wx0 / core, tx1 = (wx1 - 1) / core, ty0 = wy0 / core, ty1 = (wy1 - 1) / core;
    const int crop_tiles_x = tx1 - tx0 + 1;
    const int tiles = crop_tiles_x * (ty1 - ty0 + 1);
    const int sx = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(o.spp))));
    const int sy = (o.spp + sx - 1) / sx;
    out.width = wx1 - wx0;
    out.height = wy1 - wy0;
    out.x = wx0;
    out.y = wy0;
    out.full_width = o.width;
    out.full_height = o.height;
    // Alpha only for a host that reads it, or the imager, which works on it.
    const bool want_alpha = o.alpha || o.imager;
    // Refuse, before allocating, an image that cannot fit: the colour and every AOV channel (at
    // most 3 each) in floats, against RenderOptions::max_image_bytes or half the machine's memory.
    {
        const double bytes = static_cast<double>(out.width) * out.height *
                             ((want_alpha ? 4.0 : 3.0) + 3.0 * static_cast<double>(o.aovs.size())) * sizeof(float);
        double limit = static_cast<double>(o.max_image_bytes);
        if (limit <= 0) {
            const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
            limit = pages > 0 && page > 0 ? 0.5 * static_cast<double>(pages) * static_cast<double>(page) : 8e9;
        }
        if (bytes > limit) {
            error = fmt::format("a {}x{} image needs {:.1f} GB of memory, more than the {:.1f} GB allowed", out.width, out.height,
                                bytes / 1e9, limit / 1e9);
            return false;
        }
    }
    // Not filled: write_tile writes every pixel of the window (the background where no sample
    // landed), so the pages are first touched by the worker that writes them; a failed render
    // zeroes them before it returns (whichever way it returns).
    struct ZeroUnlessDone {
        Image& img;
        bool done = false;
        ~ZeroUnlessDone() {
            if (done) return;
            std::fill(img.rgb.begin(), img.rgb.end(), 0.0f);
            std::fill(img.alpha.begin(), img.alpha.end(), 0.0f);
            std::fill(img.aov.begin(), img.aov.end(), 0.0f);
        }
    } unwritten{out};
    out.rgb.clear();
    out.alpha.clear();
    out.rgb.resize(static_cast<size_t>(out.width) * static_cast<size_t>(out.height) * 3);
    if (want_alpha) out.alpha.resize(static_cast<size_t>(out.width) * static_cast<size_t>(out.height));
    // AOVs: output varying parameters, read from their registers after each grid.
    std::vector<Shared::Aov> aovs;
    out.aov_names.clear();
    for (const auto& name : o.aovs) {
        const bc::Param* found = nullptr;
        std::string outputs;
        if (surface)
            for (const auto& p : surface->program.params) {
                if (p.output && p.varying) outputs += (outputs.empty() ? "" : ", ") + surface->program.str(p.name);
                if (surface->program.str(p.name) == name && p.output && p.varying) found = &p;
            }
        if (!found) {
            error = fmt::format("--aov {}: the surface has no output varying parameter of that name ({})", name,
                                outputs.empty() ? "it has none" : "it has: " + outputs);
            return false;
        }
        const bc::Register& r = surface->program.regs[found->reg];
        int comps = bc::components(r.kind);
        if (r.kind == bc::RegKind::String || r.kind == bc::RegKind::Matrix || r.length != 1) {
            error = fmt::format("--aov {}: only float and triple parameters can be written as channels", name);
            return false;
        }
        aovs.push_back(Shared::Aov{found->reg, comps});
        if (comps == 1) out.aov_names.push_back(name);
        else
            for (const char* c : {".x", ".y", ".z"}) out.aov_names.push_back(name + c);
    }
    const size_t naov = out.aov_names.size();
    out.aov.clear();
    out.aov.resize(static_cast<size_t>(out.width) * static_cast<size_t>(out.height) * naov);
    const float aspect = static_cast<float>(o.width) / static_cast<float>(o.height);
    const float scale = view.tan_half;
    // With an imager, nothing is drawn behind the object: the imager sees Ci = 0, alpha = 0 there.
    const Vec3 bg = o.imager ? Vec3(0.0f) : Vec3(o.background[0], o.background[1], o.background[2]);
    if (!o.environment.empty() && !o.textures) {
        error = fmt::format("the environment map '{}' needs a texture reader (RenderOptions::textures)", o.environment);
        return false;
    }
    const SceneMaps maps(o.textures, o.environment, view.camera_from_world, bg);
    // The scene's rays for shadow(), occlusion() and indirectdiffuse(); the open rays see the sky.
    const Scene scene(o.object);
    ShadowMaps shadow_maps(o.shadow_maps ? o.shadow_maps : o.textures);
    const SceneQueries queries(scene, view.camera_from_world, &shadow_maps, [&](int n, const Vec3* dirs, float* rgb) {
        sky_along(maps, !o.environment.empty(), bg, n, dirs, rgb);
    });
    if (o.displacement && o.displacement->program.kind != bc::ShaderKind::Displacement) {
        error = fmt::format("'{}' is a {} shader, not a displacement shader", o.displacement->program.str(o.displacement->program.name),
                            bc::shader_kind_name(o.displacement->program.kind));
        return false;
    }
    if (!check_stage_kind(o.atmosphere, bc::ShaderKind::Volume, "a volume shader (an atmosphere)", error) ||
        !check_stage_kind(o.imager, bc::ShaderKind::Imager, "an imager shader", error))
        return false;
    if (o.imager && !o.environment.empty()) {
        error = "an imager replaces the background, so it cannot be combined with an environment map drawn behind the object";
        return false;
    }
    // screen, NDC and raster: the full frame's, also for a crop.
    float near_plane = 0, far_plane = 0;
    ShadingServices().clipping(near_plane, far_plane);
    const CameraSpaces spaces = CameraSpaces::perspective(o.width, o.height, o.camera.fov, near_plane, far_plane);
    // A sample's cell in image-plane units (the footprints' extent): the pixel over the strata.
    const float cell_x = 2 * scale * (aspect >= 1 ? aspect : 1) / static_cast<float>(o.width) / static_cast<float>(sx);
    const float cell_y = -2 * scale / (aspect >= 1 ? 1 : aspect) / static_cast<float>(o.height) / static_cast<float>(sy);
    // How a ray's direction changes to the next pixel's, for the sky's filter footprint.
    const Vec3 ray_dx = view.right * (2 * scale * (aspect >= 1 ? aspect : 1) / static_cast<float>(o.width));
    const Vec3 ray_dy = view.up * (-2 * scale / (aspect >= 1 ? 1 : aspect) / static_cast<float>(o.height));


    Shared sh(o, view, surface, native, lights, maps, spaces, queries, out);
    sh.aovs = std::move(aovs);
    sh.naov = naov;
    sh.bg = bg;
    sh.gaussian = gaussian;
    sh.apron = apron;
    sh.core = core;
    sh.tiles_x = tiles_x;
    sh.tx0 = tx0;
    sh.ty0 = ty0;
    sh.crop_tiles_x = crop_tiles_x;
    sh.tiles = tiles;
    sh.cell_x = cell_x;
    sh.cell_y = cell_y;
    sh.ray_dx = ray_dx;
    sh.ray_dy = ray_dy;
    sh.skip_missing_blocks = o.object == Object::Sphere && o.environment.empty() && sh.outline.kind == stage::Outline::Kind::None;
    auto t0 = std::chrono::steady_clock::now();
    auto work = [&sh]() {
        auto w = std::make_unique<Worker>(sh);
        // The thread's profile joins the render's when the thread is done, however it ends.
        struct JoinProfile {
            const std::unique_ptr<Vm>& vm;
            VmProfile& into;
            std::mutex& mutex;
            ~JoinProfile() {
                if (!vm || !vm->profiling()) return;
                std::lock_guard<std::mutex> lock(mutex);
                into.merge(vm->profile());
            }
        } join_profile{w->surface, sh.profile, sh.mutex};
        // Its shaders' times join the render's likewise.
        struct JoinTimes {
            Worker& w;
            ~JoinTimes() { w.add_times(); }
        } join_times{*w};
        if (!w->init()) return;
        while (true) {
            int job = sh.next++;
            if (job >= sh.tiles || sh.failed) return;
            if (!w->run_tile(job)) return;
        }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < o.threads; ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    stats.imager_seconds = 0;
    if (o.imager && sh.first_error.empty()) {
        ImagerContext imager;
        imager.services = [&]() -> std::unique_ptr<ShadingServices> {
            auto s = std::make_unique<Services>(view, true, false);
            s->m_noise = o.noise;
            s->m_textures = &maps;
            s->m_format[0] = static_cast<float>(o.width);
            s->m_format[1] = static_cast<float>(o.height);
            s->m_spaces = &spaces;
            return s;
        };
        imager.setup = [&](Vm& vm, std::string& e) { return apply_params(vm, *o.imager, view.camera_from_world, e); };
        // The imager adds its warnings, NaNs and dropped printf output to these.
        stats.warnings = sh.warnings;
        stats.first_nonfinite = sh.first_nonfinite;
        stats.nonfinite_samples = 0;
        stats.print_dropped = 0;
        run_imager(*o.imager, imager, o, out, stats, sh.first_error);
        sh.warnings = stats.warnings;
        sh.first_nonfinite = stats.first_nonfinite;
        sh.nonfinite += stats.nonfinite_samples;
        sh.print_dropped += stats.print_dropped;
    }
    stats.shade_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats.samples = sh.samples;
    stats.instructions = sh.instructions;
    stats.grids = sh.grids;
    stats.surface_seconds = static_cast<double>(sh.surface_ns.load()) * 1e-9;
    stats.displacement_seconds = static_cast<double>(sh.displacement_ns.load()) * 1e-9;
    stats.atmosphere_seconds = static_cast<double>(sh.atmosphere_ns.load()) * 1e-9;
    stats.nonfinite_samples = sh.nonfinite;
    stats.print_dropped = sh.print_dropped;
    stats.warnings = sh.warnings;
    stats.first_nonfinite = sh.first_nonfinite;
    stats.profile = std::move(sh.profile);
    if (!sh.first_error.empty()) {
        error = sh.first_error;
        return false;
    }
    unwritten.done = true;
    return true;
}


}  // namespace

bool render(const ShaderInstance& surface, const std::vector<ShaderInstance>& lights, const RenderOptions& o,
            Image& out, RenderStats& stats, std::string& error) {
    return render_any(&surface, nullptr, lights, o, out, stats, error);
}

bool render_native(const NativeSurface& surface, const std::vector<ShaderInstance>& lights, const RenderOptions& o,
                   Image& out, RenderStats& stats, std::string& error) {
    return render_any(nullptr, &surface, lights, o, out, stats, error);
}

}  // namespace mortar::render
