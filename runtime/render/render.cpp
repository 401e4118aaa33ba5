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
#include <ctime>
#include <mutex>
#include <thread>

#include <unistd.h>

#include <fmt/format.h>

#include "runtime/camera_spaces.h"
#include "runtime/hash.h"
#include "runtime/render/stages.h"
#include "runtime/render/scene.h"
#include "runtime/render/shadow_map.h"
#include "runtime/rsl_math.h"
#include "runtime/vm.h"

namespace mortar::render {

namespace {

using rsl::Mat4;
using rsl::Vec3;
constexpr int N = kGridSize;
constexpr int kTile = 16;
constexpr float kPi = 3.14159265358979f;

// RSL matrices are row-vector transforms: p' = p * M, so a composition reads left to right.
Mat4 matrix_rows(const Vec3& x, const Vec3& y, const Vec3& z, const Vec3& t) {
    Mat4 m(1.0f);
    for (int j = 0; j < 3; ++j) {
        m[0][j] = x[j];
        m[1][j] = y[j];
        m[2][j] = z[j];
        m[3][j] = t[j];
    }
    return m;
}

// The calling thread's CPU time, which RenderStats::surface_seconds sums: unlike wall time, it
// leaves out the time other work on a shared machine takes the core away.
std::chrono::nanoseconds thread_cpu_time() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec);
}

// What one thread_cpu_time() costs in CPU time (a system call: about 3 us in a VM): the median
// step between consecutive reads. An interval timed with two reads holds half of each, and so
// does the light time taken out of the surface's, so each leaves one read's cost behind.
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

struct View {
    Vec3 pos, right, up, forward;
    float tan_half;
    Mat4 camera_from_world;  // RSL order
    Mat4 world_from_object;
    Mat4 camera_from_object;
    Mat4 object_from_camera;  // its inverse, for normals (computed once, not per hit)
};

View make_view(const RenderOptions& o) {
    View v;
    v.pos = Vec3(o.camera.position[0], o.camera.position[1], o.camera.position[2]);
    Vec3 target(o.camera.look_at[0], o.camera.look_at[1], o.camera.look_at[2]);
    v.forward = rsl::normalize(target - v.pos);
    Vec3 world_up(0.0f, 1.0f, 0.0f);
    if (std::fabs(rsl::dot(world_up, v.forward)) > 0.999f) world_up = Vec3(0.0f, 0.0f, 1.0f);
    // RenderMan's camera space is left-handed: x right, y up, z forward.
    v.right = rsl::normalize(rsl::cross(world_up, v.forward));
    v.up = rsl::cross(v.forward, v.right);
    v.tan_half = std::tan(o.camera.fov * 0.5f * kPi / 180.0f);
    // p_cam[j] = (p - pos) . axis_j
    Vec3 t(-rsl::dot(v.pos, v.right), -rsl::dot(v.pos, v.up), -rsl::dot(v.pos, v.forward));
    v.camera_from_world = matrix_rows(Vec3(v.right.x, v.up.x, v.forward.x), Vec3(v.right.y, v.up.y, v.forward.y),
                                      Vec3(v.right.z, v.up.z, v.forward.z), t);
    if (o.object != Object::Plane) {
        // With the ground too, both share this object space: the ground is the plane z = -1 in it.
        // The sphere's pole axis (object z) points up the world's y; object y faces the camera (-z).
        v.world_from_object = matrix_rows(Vec3(1, 0, 0), Vec3(0, 0, -1), Vec3(0, 1, 0), Vec3(0, 0, 0));
    } else {
        v.world_from_object = Mat4(1.0f);
    }
    v.camera_from_object = rsl::mul(v.world_from_object, v.camera_from_world);
    v.object_from_camera = rsl::inverse(v.camera_from_object);
    return v;
}

struct Hit {
    bool hit = false;
    Vec3 P, N, Ng, dPdu, dPdv;  // camera space (P and N as a displacement shader leaves them)
    float u = 0, v = 0;
};

Hit intersect(const View& view, Object object, const Vec3& dir_world) {
    Hit h;
    const Vec3& o = view.pos;
    Vec3 pw;
    Vec3 po, n_o, dpdu_o, dpdv_o;
    bool ground = false;
    if (object == Object::SpherePlane) {
        float t;
        Shape s = Scene(object).nearest(o, dir_world, 0.0f, __builtin_inff(), t);
        if (s == Shape::None) return h;
        ground = s == Shape::Ground;
    }
    if (ground) {
        // The ground in the shared object space: z = -1, u along x and v along y over its square.
        const float g = Scene::kGroundHalf;
        float t = (Scene::kGroundY - o.y) / dir_world.y;
        pw = o + dir_world * t;
        po = Vec3(pw.x, -pw.z, pw.y);
        h.u = (po.x + g) / (2 * g);
        h.v = (po.y + g) / (2 * g);
        dpdu_o = Vec3(2 * g, 0, 0);
        dpdv_o = Vec3(0, 2 * g, 0);
        n_o = Vec3(0, 0, 1);
    } else if (object != Object::Plane) {
        // |o + t d|^2 = 1, nearest t > 0.
        float b = rsl::dot(o, dir_world);
        float c = rsl::dot(o, o) - 1.0f;
        float disc = b * b - c;
        if (disc < 0) return h;
        float t = -b - std::sqrt(disc);
        if (t <= 0) t = -b + std::sqrt(disc);
        if (t <= 0) return h;
        pw = o + dir_world * t;
        po = Vec3(pw.x, -pw.z, pw.y);  // world to object (inverse of world_from_object)
        float z = rsl::clamp(po.z, -1.0f, 1.0f);
        float theta = std::asin(z);                 // latitude, -pi/2 at v = 0
        float phi = std::atan2(po.y, po.x);
        if (phi < 0) phi += 2 * kPi;
        h.u = phi / (2 * kPi);
        h.v = (theta + kPi / 2) / kPi;
        float ct = std::cos(theta), st = std::sin(theta), cp = std::cos(phi), sp = std::sin(phi);
        dpdu_o = Vec3(-ct * sp, ct * cp, 0.0f) * (2 * kPi);
        dpdv_o = Vec3(-st * cp, -st * sp, ct) * kPi;
        n_o = rsl::normalize(po);
    } else {
        if (std::fabs(dir_world.z) < 1e-12f) return h;
        float t = -o.z / dir_world.z;
        if (t <= 0) return h;
        pw = o + dir_world * t;
        if (pw.x < -1 || pw.x > 1 || pw.y < -1 || pw.y > 1) return h;
        po = pw;
        h.u = (pw.x + 1) * 0.5f;
        h.v = (1 - pw.y) * 0.5f;
        dpdu_o = Vec3(2, 0, 0);
        dpdv_o = Vec3(0, -2, 0);
        n_o = Vec3(0, 0, -1);
    }
    h.hit = true;
    h.P = rsl::transform_point(view.camera_from_object, po);
    h.N = h.Ng = rsl::normalize(rsl::transform_normal_by_inverse(view.object_from_camera, n_o));
    h.dPdu = rsl::transform_vector(view.camera_from_object, dpdu_o);
    h.dPdv = rsl::transform_vector(view.camera_from_object, dpdv_o);
    return h;
}

// How u and v change across a sample's share of the image (its cell: `cell_x` by `cell_y`
// image-plane units, the pixel divided among the strata), from the ray differentials of the hit
// (Igehy 1999): in camera space the eye is at the origin and the ray through image-plane point
// (cx, cy) runs along d = (cx, cy, 1), so P = P.z d, and moving the image point by e moves the hit,
// within its tangent plane, by P.z (e - d (Ng . e) / (Ng . d)). That motion is then written in
// dPdu and dPdv (least squares). A change beyond the whole parameter range (at the pole, where
// dPdu vanishes, and edge-on, where Ng . d does) is taken as the whole range, 1.
void footprint_of(const Hit& h, float cell_x, float cell_y, float out[4]) {
    const Vec3 d = h.P * rsl::safe_div(1.0f, h.P.z);
    const float nd = rsl::dot(h.Ng, d);
    const float a = rsl::dot(h.dPdu, h.dPdu), b = rsl::dot(h.dPdu, h.dPdv), c = rsl::dot(h.dPdv, h.dPdv);
    const float det = a * c - b * b;
    for (int axis = 0; axis < 2; ++axis) {
        const Vec3 e = axis == 0 ? Vec3(cell_x, 0.0f, 0.0f) : Vec3(0.0f, cell_y, 0.0f);
        const Vec3 dP = (e - d * rsl::safe_div(rsl::dot(h.Ng, e), nd)) * h.P.z;
        const float pu = rsl::dot(h.dPdu, dP), pv = rsl::dot(h.dPdv, dP);
        float du = 1.0f, dv = 1.0f;
        if (det > 1e-12f * a * c) {
            du = (c * pu - b * pv) / det;
            dv = (a * pv - b * pu) / det;
        } else {
            if (a > 0) du = pu / a;
            if (c > 0) dv = pv / c;
        }
        auto bound = [](float x) { return std::isfinite(x) ? std::clamp(x, -1.0f, 1.0f) : 1.0f; };
        out[2 * axis] = bound(du);
        out[2 * axis + 1] = bound(dv);
    }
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
    const Footprint* footprint() const override { return &m_footprint; }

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

private:
    const View& m_view;
    bool m_light_side;
    bool m_u_wraps;
    bool m_lit = false;
};

void set_triple(float* g, int lane, const Vec3& v) {
    g[lane] = v.x;
    g[lane + N] = v.y;
    g[lane + 2 * N] = v.z;
}

struct Worker {
    std::unique_ptr<Vm> surface;
    std::unique_ptr<Vm> displacement;
    std::vector<std::unique_ptr<Vm>> lights;
    std::vector<std::vector<float>> light_L;  // toward the light, per light
    std::unique_ptr<Atmosphere> atmosphere;
    Services surface_services;
    Services light_services;
    Worker(const View& v, bool sphere) : surface_services(v, false, sphere), light_services(v, true, sphere) {}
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

}  // namespace

namespace {

bool render_any(const ShaderInstance* surface, const NativeSurface* native, const std::vector<ShaderInstance>& lights,
                const RenderOptions& o, Image& out, RenderStats& stats, std::string& error) {
    if (o.width < 1 || o.height < 1 || o.spp < 1 || o.threads < 1) {
        error = "the image size, samples per pixel and threads must all be at least 1";
        return false;
    }
    const View view = make_view(o);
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
    constexpr float kRadius = 1.5f, kAlpha = 2.0f;
    const float tail = std::exp(-kAlpha * kRadius * kRadius);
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
    // Refuse, before allocating, an image that cannot fit: the colour and every AOV channel (at
    // most 3 each) in floats, against RenderOptions::max_image_bytes or half the machine's memory.
    {
        const double bytes = static_cast<double>(out.width) * out.height * (4.0 + 3.0 * static_cast<double>(o.aovs.size())) * sizeof(float);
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
    out.rgb.assign(static_cast<size_t>(out.width) * static_cast<size_t>(out.height) * 3, 0.0f);
    out.alpha.assign(static_cast<size_t>(out.width) * static_cast<size_t>(out.height), 0.0f);
    // AOVs: output varying parameters, read from their registers after each grid.
    struct Aov {
        uint32_t reg;
        int comps;
    };
    std::vector<Aov> aovs;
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
        aovs.push_back(Aov{found->reg, comps});
        if (comps == 1) out.aov_names.push_back(name);
        else
            for (const char* c : {".x", ".y", ".z"}) out.aov_names.push_back(name + c);
    }
    const size_t naov = out.aov_names.size();
    out.aov.assign(static_cast<size_t>(out.width) * static_cast<size_t>(out.height) * naov, 0.0f);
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

    std::atomic<int> next{0};
    int done = 0;  // guarded by error_mutex
    std::mutex error_mutex;
    std::string first_error;
    std::atomic<uint64_t> samples{0}, instructions{0}, grids{0}, nonfinite{0};
    std::string first_nonfinite;  // guarded by error_mutex
    std::atomic<bool> nonfinite_noted{false};  // first_nonfinite is set: no thread looks again
    uint64_t printed = 0, print_dropped = 0;  // guarded by error_mutex
    std::vector<std::string> warnings;        // guarded by error_mutex
    std::atomic<int64_t> surface_ns{0}, displacement_ns{0}, atmosphere_ns{0};  // RenderStats::*_seconds
    const std::chrono::nanoseconds read_cost = cpu_read_cost();
    auto t0 = std::chrono::steady_clock::now();

    VmProfile profile;  // guarded by error_mutex
    auto work = [&]() {
        Worker w(view, o.object != Object::Plane);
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
        } join_profile{w.surface, profile, error_mutex};
        std::string err;
        for (Services* s : {&w.surface_services, &w.light_services}) {
            s->m_noise = o.noise;
            s->m_textures = &maps;
            s->m_format[0] = static_cast<float>(o.width);
            s->m_format[1] = static_cast<float>(o.height);
            s->m_object_name = o.object == Object::Sphere ? "sphere" : o.object == Object::Plane ? "plane" : "sphere+plane";
            s->m_spaces = &spaces;
            s->m_scene = &queries;
            s->m_pixel_filter = o.filter == Filter::Gaussian ? "gaussian" : "box";
        }
        if (surface) {
            w.surface = Vm::create(surface->program, err, &w.surface_services);
            w.light_services.m_surface = w.surface.get();
            if (!w.surface || !apply_params(*w.surface, *surface, view.camera_from_object, err)) {
                std::lock_guard<std::mutex> lock(error_mutex);
                if (first_error.empty()) first_error = err;
                return;
            }
            w.surface->set_instruction_budget(o.instruction_budget);
            w.surface->set_check_nonfinite(o.check_nonfinite);
            w.surface->set_profiling(o.profile);
        }
        if (o.displacement) {
            w.displacement = Vm::create(o.displacement->program, err, &w.surface_services);
            if (!w.displacement || !apply_params(*w.displacement, *o.displacement, view.camera_from_object, err)) {
                std::lock_guard<std::mutex> lock(error_mutex);
                if (first_error.empty()) first_error = err;
                return;
            }
            w.displacement->set_instruction_budget(o.instruction_budget);
            w.displacement->set_check_nonfinite(o.check_nonfinite);
            w.surface_services.m_displacement = w.light_services.m_displacement = w.displacement.get();
        }
        if (o.atmosphere) {
            w.atmosphere = Atmosphere::create(*o.atmosphere, w.surface_services, [&](Vm& vm, std::string& e) {
                return apply_params(vm, *o.atmosphere, view.camera_from_world, e);
            }, err);
            if (!w.atmosphere) {
                std::lock_guard<std::mutex> lock(error_mutex);
                if (first_error.empty()) first_error = err;
                return;
            }
            w.atmosphere->vm().set_instruction_budget(o.instruction_budget);
            w.atmosphere->vm().set_check_nonfinite(o.check_nonfinite);
        }
        // A native surface reads its globals from these buffers instead of VM registers.
        std::vector<float> nbuf(24 * N, 0.0f);
        auto native_slot = [&](std::string_view name) -> float* {
            static constexpr std::string_view kNames[] = {"P", "N", "Ng", "I", "Ci", "Oi"};
            for (size_t k = 0; k < 6; ++k)
                if (name == kNames[k]) return nbuf.data() + k * 3 * N;
            static constexpr std::string_view kFloats[] = {"s", "t", "u", "v", "du", "dv"};
            for (size_t k = 0; k < 6; ++k)
                if (name == kFloats[k]) return nbuf.data() + (18 + k) * N;
            return nullptr;
        };
        auto slot = [&](std::string_view name) -> float* { return w.surface ? w.surface->global(name) : native_slot(name); };
        for (const auto& l : lights) {
            auto vm = Vm::create(l.program, err, &w.light_services);
            if (!vm || !apply_params(*vm, l, view.camera_from_world, err)) {
                std::lock_guard<std::mutex> lock(error_mutex);
                if (first_error.empty()) first_error = err;
                return;
            }
            vm->set_instruction_budget(o.instruction_budget);
            vm->set_check_nonfinite(o.check_nonfinite);
            w.lights.push_back(std::move(vm));
            w.light_L.emplace_back(3 * N, 0.0f);
        }
        std::vector<Hit> hits(N);
        uint8_t mask[N];
        // Each lane's footprint (Footprint's ux, vx, uy, vy, cx, cy, N lanes each), which the VMs read.
        std::vector<float> foot(6 * N, 0.0f);
        for (Services* s : {&w.surface_services, &w.light_services})
            s->m_footprint = Footprint{foot.data(),         foot.data() + N,     foot.data() + 2 * N,
                                       foot.data() + 3 * N, foot.data() + 4 * N, foot.data() + 5 * N};
        std::vector<Vec3> behind(N, bg);                       // what each lane sees past the object
        std::vector<TextureLookup> sky_at(N), sky_query;  // every lane's ray; those looked up
        std::vector<int> sky_lanes;
        std::vector<float> sky_rgb(3 * N);
        while (true) {
            int job = next++;
            if (job >= tiles || !first_error.empty()) return;
            int tile_col = tx0 + job % crop_tiles_x, tile_row = ty0 + job / crop_tiles_x;
            int tile = tile_row * tiles_x + tile_col;
            int cx0 = tile_col * core, cy0 = tile_row * core;  // the core pixels this tile writes
            int cw = std::min(core, o.width - cx0), ch = std::min(core, o.height - cy0);
            int x0 = std::max(0, cx0 - apron), y0 = std::max(0, cy0 - apron);  // the grid's pixels
            int tw = std::min(o.width, cx0 + core + apron) - x0, th = std::min(o.height, cy0 + core + apron) - y0;
            std::vector<Vec3> sum(static_cast<size_t>(cw * ch), Vec3(0.0f));
            std::vector<float> weight(static_cast<size_t>(cw * ch), 0.0f);
            std::vector<float> alpha_sum(static_cast<size_t>(cw * ch), 0.0f);
            std::vector<float> aov_sum(static_cast<size_t>(cw * ch) * naov, 0.0f);
            std::vector<float> lane_aov(naov);
            std::vector<float> film_x(N), film_y(N);  // each lane's sample position, in pixels
            for (int sample = 0; sample < o.spp; ++sample) {
                if (o.cancel && o.cancel->load(std::memory_order_relaxed)) {
                    std::lock_guard<std::mutex> lock(error_mutex);
                    if (first_error.empty()) first_error = "cancelled";
                    return;
                }
                int stx = sample % sx, sty = sample / sx;
                int lanes = tw * th;
                for (int j = 0; j < th; ++j)
                    for (int i = 0; i < tw; ++i) {
                        int px = x0 + i, py = y0 + j, lane = j * tw + i;
                        float jx = 0.5f, jy = 0.5f;
                        if (o.spp > 1 && o.jitter) {
                            uint32_t pix = static_cast<uint32_t>(py * o.width + px);
                            jx = hash_unit(hash3(o.seed, pix, static_cast<uint32_t>(sample) * 2));
                            jy = hash_unit(hash3(o.seed, pix, static_cast<uint32_t>(sample) * 2 + 1));
                        }
                        film_x[static_cast<size_t>(lane)] = static_cast<float>(px) + (static_cast<float>(stx) + jx) / static_cast<float>(sx);
                        film_y[static_cast<size_t>(lane)] = static_cast<float>(py) + (static_cast<float>(sty) + jy) / static_cast<float>(sy);
                        float fx = film_x[static_cast<size_t>(lane)] / static_cast<float>(o.width);
                        float fy = film_y[static_cast<size_t>(lane)] / static_cast<float>(o.height);
                        float cx = (2 * fx - 1) * scale * (aspect >= 1 ? aspect : 1);
                        float cy = (1 - 2 * fy) * scale / (aspect >= 1 ? 1 : aspect);
                        Vec3 dir = rsl::normalize(view.forward + view.right * cx + view.up * cy);
                        hits[static_cast<size_t>(lane)] = intersect(view, o.object, dir);
                        mask[lane] = hits[static_cast<size_t>(lane)].hit ? 1 : 0;
                        if (mask[lane]) {
                            float f[4];
                            footprint_of(hits[static_cast<size_t>(lane)], cell_x, cell_y, f);
                            for (int k = 0; k < 4; ++k) foot[static_cast<size_t>(k * N + lane)] = f[k];
                            // The stratum's centre from the sample, in cells.
                            foot[static_cast<size_t>(4 * N + lane)] = 0.5f - jx;
                            foot[static_cast<size_t>(5 * N + lane)] = 0.5f - jy;
                        }
                        if (!o.environment.empty()) {
                            TextureLookup& l = sky_at[static_cast<size_t>(lane)];
                            for (int c = 0; c < 3; ++c) {
                                l.R[c] = dir[c];
                                l.dRdx[c] = ray_dx[c];
                                l.dRdy[c] = ray_dy[c];
                            }
                        }
                    }
                bool any = false;
                for (int l = 0; l < lanes; ++l) any |= mask[l] != 0;
                if (any) {
                    // du, dv: how far u and v reach across the sample's footprint (the length
                    // of their change along the image's two axes, so filterwidth(u) == du).
                    auto step = [&](int l, bool along_u) {
                        float x = foot[static_cast<size_t>((along_u ? 0 : 1) * N + l)];
                        float y = foot[static_cast<size_t>((along_u ? 2 : 3) * N + l)];
                        return std::sqrt(x * x + y * y);
                    };
                    // The surface's globals (and first a displacement's, through its own slots).
                    auto bind = [&](auto&& slot_of) {
                        auto fill3 = [&](const char* name, auto get) {
                            if (float* g = slot_of(name))
                                for (int l = 0; l < lanes; ++l) set_triple(g, l, get(hits[static_cast<size_t>(l)]));
                        };
                        auto fill1 = [&](const char* name, auto get) {
                            if (float* g = slot_of(name))
                                for (int l = 0; l < lanes; ++l) g[l] = get(l);
                        };
                    fill3("P", [](const Hit& h) { return h.P; });
                    fill3("N", [](const Hit& h) { return h.N; });
                    fill3("Ng", [](const Hit& h) { return h.Ng; });
                    fill3("I", [](const Hit& h) { return h.P; });
                    fill3("dPdu", [](const Hit& h) { return h.dPdu; });
                    fill3("dPdv", [](const Hit& h) { return h.dPdv; });
                    fill3("Cs", [](const Hit&) { return Vec3(1.0f); });
                    fill3("Os", [](const Hit&) { return Vec3(1.0f); });
                    fill3("Ci", [](const Hit&) { return Vec3(0.0f); });
                    fill3("Oi", [](const Hit&) { return Vec3(1.0f); });
                    fill1("u", [&](int l) { return hits[static_cast<size_t>(l)].u; });
                    fill1("v", [&](int l) { return hits[static_cast<size_t>(l)].v; });
                    fill1("s", [&](int l) { return hits[static_cast<size_t>(l)].u; });
                    fill1("t", [&](int l) { return hits[static_cast<size_t>(l)].v; });
                    fill1("du", [&](int l) { return step(l, true); });
                    fill1("dv", [&](int l) { return step(l, false); });
                    if (float* e = slot_of("E")) e[0] = e[1] = e[2] = 0.0f;
                    if (float* n = slot_of("ncomps")) n[0] = 3.0f;
                    };
                    if (w.displacement) {
                        Vm& dv = *w.displacement;
                        bind([&](std::string_view name) { return dv.global(name); });
                        auto start = thread_cpu_time();
                        if (!dv.run(tw, th, err, mask, static_cast<uint32_t>(tile * o.spp + sample))) {
                            std::lock_guard<std::mutex> lock(error_mutex);
                            if (first_error.empty()) first_error = err;
                            return;
                        }
                        displacement_ns += (thread_cpu_time() - start).count();
                        // What the displacement left in P and N is the surface's P and N.
                        const float* P = dv.global("P");
                        const float* Nn = dv.global("N");
                        for (int l = 0; l < lanes; ++l) {
                            if (!mask[l]) continue;
                            Hit& h = hits[static_cast<size_t>(l)];
                            if (P) h.P = Vec3(P[l], P[l + N], P[l + 2 * N]);
                            if (Nn) h.N = Vec3(Nn[l], Nn[l + N], Nn[l + 2 * N]);
                        }
                    }
                    bind(slot);
                    // Lights run for this grid only if the surface asks for light.
                    w.surface_services.begin_grid();
                    // Time in the surface shader, less the light shaders it runs (the same VMs
                    // whether the surface is a VM or native): what a VM/native ratio compares.
                    std::chrono::nanoseconds light_time{};
                    auto run_lights = [&]() -> std::string {
                        for (size_t k = 0; k < w.lights.size(); ++k) {
                            Vm& lv = *w.lights[k];
                            auto lfill3 = [&](const char* name, auto get) {
                                if (float* g = lv.global(name))
                                    for (int l = 0; l < lanes; ++l) set_triple(g, l, get(hits[static_cast<size_t>(l)]));
                            };
                            lfill3("Ps", [](const Hit& h) { return h.P; });
                            lfill3("P", [](const Hit& h) { return h.P; });
                            lfill3("N", [](const Hit& h) { return h.N; });
                            lfill3("Ng", [](const Hit& h) { return h.Ng; });
                            lfill3("L", [](const Hit&) { return Vec3(0.0f); });
                            lfill3("Cl", [](const Hit&) { return Vec3(0.0f); });
                            lfill3("Ol", [](const Hit&) { return Vec3(0.0f); });
                            if (float* e = lv.global("E")) e[0] = e[1] = e[2] = 0.0f;
                            std::string lerr;
                            if (!lv.run(tw, th, lerr, mask, static_cast<uint32_t>(tile))) return lerr;
                            // The light's L runs from the light to the surface; the surface sees it reversed.
                            const float* L = lv.global("L");
                            const float* Cl = lv.global("Cl");
                            std::vector<float>& toward = w.light_L[k];
                            std::fill(toward.begin(), toward.end(), 0.0f);
                            if (L)
                                for (int c = 0; c < 3; ++c)
                                    for (int l = 0; l < lanes; ++l) toward[static_cast<size_t>(c * N + l)] = -L[c * N + l];
                            static const std::vector<float> zeros(3 * N, 0.0f);
                            const std::string* category = lv.param_string("__category");
                            w.surface_services.m_values.push_back(
                                LightValues{toward.data(), Cl ? Cl : zeros.data(),
                                            category ? std::string_view(*category) : std::string_view(), &lv});
                        }
                        return {};
                    };
                    w.surface_services.m_light_runner = [&]() -> std::string {
                        auto lights_start = thread_cpu_time();
                        std::string lights_error = run_lights();
                        light_time += thread_cpu_time() - lights_start + read_cost;
                        return lights_error;
                    };
                    auto surface_start = thread_cpu_time();
                    if (w.surface) {
                        if (!w.surface->run(tw, th, err, mask, static_cast<uint32_t>(tile * o.spp + sample))) {
                            std::lock_guard<std::mutex> lock(error_mutex);
                            if (first_error.empty()) first_error = err;
                            return;
                        }
                        instructions += w.surface->executed();
                    } else {
                        NativeGrid g;
                        g.n = lanes;
                        g.mask = mask;
                        g.P = slot("P");
                        g.N = slot("N");
                        g.Ng = slot("Ng");
                        g.I = slot("I");
                        g.s = slot("s");
                        g.t = slot("t");
                        g.Ci = slot("Ci");
                        g.Oi = slot("Oi");
                        g.lights = [&]() -> const std::vector<LightValues>& { return w.surface_services.lights(); };
                        g.width = tw;
                        g.height = th;
                        g.u = slot("u");
                        g.v = slot("v");
                        g.du = slot("du");
                        g.dv = slot("dv");
                        g.services = &w.surface_services;
                        (*native)(g);
                    }
                    surface_ns += std::max<int64_t>((thread_cpu_time() - surface_start - light_time - read_cost).count(), 0);
                    if (!w.surface_services.m_light_error.empty()) {
                        std::lock_guard<std::mutex> lock(error_mutex);
                        if (first_error.empty()) first_error = w.surface_services.m_light_error;
                        return;
                    }
                    if (w.atmosphere) {
                        // The atmosphere along the eye ray, after the surface (P, I, E as the surface's).
                        bind([&](std::string_view name) { return w.atmosphere->vm().global(name); });
                        auto atmosphere_start = thread_cpu_time();
                        bool ran = w.atmosphere->run(tw, th, mask, slot("Ci"), slot("Oi"), static_cast<uint32_t>(tile * o.spp + sample), err);
                        atmosphere_ns += (thread_cpu_time() - atmosphere_start).count();
                        if (!ran || !(err = w.surface_services.m_light_error).empty()) {
                            std::lock_guard<std::mutex> lock(error_mutex);
                            if (first_error.empty()) first_error = err;
                            return;
                        }
                    }
                    ++grids;
                    // What each shader of this worker left from the grid: printf output (passed on
                    // up to the limit), warnings (each once), and with check_nonfinite the first
                    // NaN or infinity it made.
                    auto report = [&](Vm& vm) {
                        std::string text = vm.take_output();
                        std::vector<std::string> found = vm.take_warnings();
                        const Vm::NonFinite* f = o.check_nonfinite && !nonfinite_noted ? vm.first_nonfinite() : nullptr;
                        if (text.empty() && found.empty() && !f) return;
                        std::lock_guard<std::mutex> lock(error_mutex);
                        size_t room = printed < o.print_limit ? static_cast<size_t>(o.print_limit - printed) : 0;
                        size_t n = std::min(room, text.size());
                        if (n > 0) {
                            if (o.print) o.print(std::string_view(text).substr(0, n));
                            else std::fwrite(text.data(), 1, n, stdout);
                        }
                        printed += n;
                        print_dropped += text.size() - n;
                        for (auto& m : found)
                            if (std::find(warnings.begin(), warnings.end(), m) == warnings.end()) warnings.push_back(std::move(m));
                        if (f && !nonfinite_noted) {
                            nonfinite_noted = true;
                            const bc::Program& p = vm.program();
                            first_nonfinite = fmt::format("pixel ({}, {}), sample {}: shader '{}'{}{}: {} with {}", x0 + f->lane % tw,
                                                          y0 + f->lane / tw, sample, p.str(p.name), f->where.empty() ? "" : " at ",
                                                          f->where, f->instruction, f->values);
                        }
                    };
                    if (w.displacement) report(*w.displacement);
                    if (w.surface) report(*w.surface);
                    if (w.atmosphere) report(w.atmosphere->vm());
                    for (const auto& lv : w.lights) report(*lv);
                }
                const float* ci = any ? slot("Ci") : nullptr;
                const float* oi = any ? slot("Oi") : nullptr;
                if (any && w.atmosphere) {
                    ci = w.atmosphere->ci(ci);
                    oi = w.atmosphere->oi(oi);
                }
                if (!o.environment.empty()) {
                    // The sky behind each lane that shows it: a miss, or a hit the surface left
                    // partly transparent (an opaque hit needs no lookup).
                    sky_lanes.clear();
                    sky_query.clear();
                    for (int l = 0; l < lanes; ++l) {
                        if (mask[l] && (!oi || (oi[l] == 1 && oi[l + N] == 1 && oi[l + 2 * N] == 1))) continue;
                        sky_lanes.push_back(l);
                        sky_query.push_back(sky_at[static_cast<size_t>(l)]);
                    }
                    std::string sky_error;
                    if (!sky_query.empty() && !maps.sky(static_cast<int>(sky_query.size()), sky_query.data(), sky_rgb.data(), sky_error)) {
                        std::lock_guard<std::mutex> lock(error_mutex);
                        if (first_error.empty()) first_error = fmt::format("environment map '{}': {}", o.environment, sky_error);
                        return;
                    }
                    for (size_t k = 0; k < sky_lanes.size(); ++k)
                        behind[static_cast<size_t>(sky_lanes[k])] = Vec3(sky_rgb[3 * k], sky_rgb[3 * k + 1], sky_rgb[3 * k + 2]);
                }
                for (int l = 0; l < lanes; ++l) {
                    const Vec3& back = behind[static_cast<size_t>(l)];
                    Vec3 c = back;
                    float alpha = 0.0f;
                    if (mask[l]) {
                        Vec3 col = ci ? Vec3(ci[l], ci[l + N], ci[l + 2 * N]) : Vec3(0.0f);
                        Vec3 op = oi ? Vec3(oi[l], oi[l + N], oi[l + 2 * N]) : Vec3(1.0f);
                        c = col + (Vec3(1.0f) - op) * back;
                        alpha = (op.x + op.y + op.z) / 3.0f;
                        ++samples;
                        if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z) || !std::isfinite(alpha)) {
                            c = Vec3(0.0f);  // counted and reported, never carried into the image
                            alpha = 0.0f;
                            ++nonfinite;
                        }
                    }
                    int px = x0 + l % tw, py = y0 + l / tw;
                    size_t k = 0;
                    for (const Aov& a : aovs) {
                        const float* data = mask[l] && w.surface ? w.surface->reg_data(a.reg) : nullptr;
                        for (int comp = 0; comp < a.comps; ++comp) lane_aov[k++] = data ? data[l + comp * N] : 0.0f;
                    }
                    if (!gaussian) {
                        size_t q = static_cast<size_t>((py - cy0) * cw + (px - cx0));
                        sum[q] += c;
                        alpha_sum[q] += alpha;
                        for (size_t a = 0; a < naov; ++a) aov_sum[q * naov + a] += lane_aov[a];
                        continue;
                    }
                    float fxs = film_x[static_cast<size_t>(l)], fys = film_y[static_cast<size_t>(l)];
                    for (int qy = std::max(cy0, py - 2); qy <= std::min(cy0 + ch - 1, py + 2); ++qy)
                        for (int qx = std::max(cx0, px - 2); qx <= std::min(cx0 + cw - 1, px + 2); ++qx) {
                            float dx = fxs - (static_cast<float>(qx) + 0.5f), dy = fys - (static_cast<float>(qy) + 0.5f);
                            float d2 = dx * dx + dy * dy;
                            if (d2 >= kRadius * kRadius) continue;
                            float wgt = std::exp(-kAlpha * d2) - tail;
                            size_t q = static_cast<size_t>((qy - cy0) * cw + (qx - cx0));
                            sum[q] += c * wgt;
                            alpha_sum[q] += alpha * wgt;
                            weight[q] += wgt;
                            for (size_t a = 0; a < naov; ++a) aov_sum[q * naov + a] += lane_aov[a] * wgt;
                        }
                }
            }
            float inv = 1.0f / static_cast<float>(o.spp);
            for (int j = 0; j < ch; ++j)
                for (int i = 0; i < cw; ++i) {
                    int px = cx0 + i, py = cy0 + j;
                    if (px < wx0 || px >= wx1 || py < wy0 || py >= wy1) continue;
                    size_t q = static_cast<size_t>(j * cw + i);
                    Vec3 c = gaussian ? (weight[q] > 0 ? sum[q] / weight[q] : bg) : sum[q] * inv;
                    size_t at = (static_cast<size_t>(py - wy0) * static_cast<size_t>(out.width) + static_cast<size_t>(px - wx0)) * 3;
                    out.rgb[at] = c.x;
                    out.rgb[at + 1] = c.y;
                    out.rgb[at + 2] = c.z;
                    size_t pixel = at / 3;
                    out.alpha[pixel] = gaussian ? (weight[q] > 0 ? alpha_sum[q] / weight[q] : 0.0f) : alpha_sum[q] * inv;
                    for (size_t a = 0; a < naov; ++a) {
                        float v = aov_sum[q * naov + a];
                        out.aov[pixel * naov + a] = gaussian ? (weight[q] > 0 ? v / weight[q] : 0.0f) : v * inv;
                    }
                }
            if (o.progress) {
                std::lock_guard<std::mutex> lock(error_mutex);
                o.progress(++done, tiles);
            }
        }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < o.threads; ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    stats.imager_seconds = 0;
    if (o.imager && first_error.empty()) {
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
        stats.warnings = warnings;
        stats.first_nonfinite = first_nonfinite;
        stats.nonfinite_samples = 0;
        stats.print_dropped = 0;
        run_imager(*o.imager, imager, o, out, stats, first_error);
        warnings = stats.warnings;
        first_nonfinite = stats.first_nonfinite;
        nonfinite += stats.nonfinite_samples;
        print_dropped += stats.print_dropped;
    }
    stats.shade_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats.samples = samples;
    stats.instructions = instructions;
    stats.grids = grids;
    stats.surface_seconds = static_cast<double>(surface_ns.load()) * 1e-9;
    stats.displacement_seconds = static_cast<double>(displacement_ns.load()) * 1e-9;
    stats.atmosphere_seconds = static_cast<double>(atmosphere_ns.load()) * 1e-9;
    stats.nonfinite_samples = nonfinite;
    stats.print_dropped = print_dropped;
    stats.warnings = warnings;
    stats.first_nonfinite = first_nonfinite;
    stats.profile = std::move(profile);
    if (!first_error.empty()) {
        error = first_error;
        return false;
    }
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
