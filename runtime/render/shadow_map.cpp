// Shadow maps: depth rendered from a light's camera against the analytic scene, read once per
// render, and filtered by percentage-closer filtering.
#include "runtime/render/shadow_map.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <vector>

#include <fmt/format.h>

#include "runtime/hash.h"
#include "runtime/render/scene.h"

namespace mortar::render {

using rsl::Mat4;
using rsl::Vec3;

namespace {

constexpr float kNear = 0.1f, kFar = 1000.0f;

// The camera's axes, as the renderer's camera takes them: left-handed, x right, y up, z forward.
void camera_axes(const ShadowCamera& cam, Vec3& right, Vec3& up, Vec3& forward) {
    forward = rsl::normalize(cam.to - cam.from);
    Vec3 world_up(0.0f, 1.0f, 0.0f);
    if (std::fabs(rsl::dot(world_up, forward)) > 0.999f) world_up = Vec3(0.0f, 0.0f, 1.0f);
    right = rsl::normalize(rsl::cross(world_up, forward));
    up = rsl::cross(forward, right);
}

// The extent of the screen window in camera units at z = 1 (perspective) or absolute (ortho),
// x and y: the fov (or the ortho size) across the shorter side, as the renderer's camera.
void screen_extent(const ShadowCamera& cam, int width, int height, float& ex, float& ey) {
    const float half = cam.ortho_half > 0 ? cam.ortho_half : std::tan(cam.fov * 0.5f * 3.14159265f / 180.0f);
    const float aspect = static_cast<float>(width) / static_cast<float>(height);
    ex = half * (aspect >= 1 ? aspect : 1.0f);
    ey = half / (aspect >= 1 ? 1.0f : aspect);
}

}  // namespace

void shadow_camera_matrices(const ShadowCamera& cam, int width, int height, Mat4& world_to_camera, Mat4& world_to_screen) {
    Vec3 right, up, forward;
    camera_axes(cam, right, up, forward);
    world_to_camera = Mat4(1.0f);
    const Vec3 axes[3] = {right, up, forward};
    for (int j = 0; j < 3; ++j) {
        for (int i = 0; i < 3; ++i) world_to_camera[i][j] = axes[j][i];
        world_to_camera[3][j] = -rsl::dot(cam.from, axes[j]);
    }
    float ex, ey;
    screen_extent(cam, width, height, ex, ey);
    Mat4 proj(0.0f);
    proj[0][0] = 1.0f / ex;
    proj[1][1] = 1.0f / ey;
    if (cam.ortho_half > 0) {
        proj[2][2] = 1.0f / (kFar - kNear);
        proj[3][2] = -kNear / (kFar - kNear);
        proj[3][3] = 1.0f;
    } else {
        // (x, y, z, 1) -> (x / ex, y / ey, z a + b, z): divided by z, the screen position.
        proj[2][2] = kFar / (kFar - kNear);
        proj[3][2] = -kFar * kNear / (kFar - kNear);
        proj[2][3] = 1.0f;
    }
    world_to_screen = rsl::mul(world_to_camera, proj);
}

bool parse_shadow_camera(std::string_view spec, ShadowCamera& out, std::string& error) {
    out = ShadowCamera{};
    if (size_t colon = spec.find(':'); colon != std::string_view::npos && spec.substr(0, colon).find('=') == std::string_view::npos)
        spec.remove_prefix(colon + 1);
    // name=v1,v2,...,name=...: a word with '=' starts the next setting.
    std::vector<std::pair<std::string, std::vector<std::string>>> settings;
    size_t at = 0;
    while (at <= spec.size()) {
        size_t comma = spec.find(',', at);
        std::string_view item = spec.substr(at, comma == std::string_view::npos ? std::string_view::npos : comma - at);
        if (size_t eq = item.find('='); eq != std::string_view::npos) {
            settings.emplace_back(std::string(item.substr(0, eq)), std::vector<std::string>{std::string(item.substr(eq + 1))});
        } else if (!settings.empty()) {
            settings.back().second.emplace_back(item);
        } else {
            error = fmt::format("'{}' is not name=value (expected from=X,Y,Z,to=X,Y,Z[,fov=DEGREES|coneangle=RADIANS|ortho=HALF])",
                                item);
            return false;
        }
        if (comma == std::string_view::npos) break;
        at = comma + 1;
    }
    bool have_from = false, have_to = false;
    for (const auto& [name, values] : settings) {
        std::vector<float> v;
        for (const std::string& text : values) {
            char* end = nullptr;
            float f = std::strtof(text.c_str(), &end);
            if (text.empty() || *end != '\0' || !std::isfinite(f)) {
                error = fmt::format("{}: '{}' is not a number", name, text);
                return false;
            }
            v.push_back(f);
        }
        const bool triple = name == "from" || name == "to";
        if (!triple && name != "fov" && name != "coneangle" && name != "ortho") {
            error = fmt::format("unknown setting '{}' (the camera takes from, to, fov, coneangle and ortho)", name);
            return false;
        }
        if (v.size() != (triple ? 3u : 1u)) {
            error = fmt::format("{} takes {} but was given {} value{}", name, triple ? "3 numbers" : "one number", v.size(),
                                v.size() == 1 ? "" : "s");
            return false;
        }
        if (name == "from") out.from = Vec3(v[0], v[1], v[2]), have_from = true;
        else if (name == "to") out.to = Vec3(v[0], v[1], v[2]), have_to = true;
        else if (name == "fov") out.fov = v[0];
        else if (name == "coneangle") out.fov = 2.0f * v[0] * 180.0f / 3.14159265f;
        else if (!(v[0] > 0.0f)) return (error = "ortho must be a positive half-width", false);
        else out.ortho_half = v[0];
    }
    if (!have_from || !have_to) {
        error = "the camera needs both from=X,Y,Z and to=X,Y,Z";
        return false;
    }
    return true;
}

bool render_depth_map(Object object, const ShadowCamera& cam, int width, int height, DepthMap& out, std::string& error) {
    if (width < 1 || height < 1 || static_cast<int64_t>(width) * height > (int64_t{1} << 26)) {
        error = fmt::format("a {}x{} shadow map: the size must be at least 1x1 and at most 2^26 texels", width, height);
        return false;
    }
    if (!(rsl::length(cam.to - cam.from) > 0.0f)) {
        error = "the light's 'from' and 'to' are the same point: it looks nowhere";
        return false;
    }
    if (cam.ortho_half <= 0 && !(cam.fov > 0.0f && cam.fov < 179.0f)) {
        error = fmt::format("a shadow map's field of view must lie between 0 and 179 degrees, not {}", cam.fov);
        return false;
    }
    const Scene scene(object);
    Vec3 right, up, forward;
    camera_axes(cam, right, up, forward);
    float ex, ey;
    screen_extent(cam, width, height, ex, ey);
    Mat4 w2c, w2s;
    shadow_camera_matrices(cam, width, height, w2c, w2s);
    out.width = width;
    out.height = height;
    rsl::matrix_to_rsl(w2c, out.world_to_camera);
    rsl::matrix_to_rsl(w2s, out.world_to_screen);
    out.z.assign(static_cast<size_t>(width) * static_cast<size_t>(height), kNoDepth);
    for (int j = 0; j < height; ++j)
        for (int i = 0; i < width; ++i) {
            const float sx = (2.0f * (static_cast<float>(i) + 0.5f) / static_cast<float>(width) - 1.0f) * ex;
            const float sy = (1.0f - 2.0f * (static_cast<float>(j) + 0.5f) / static_cast<float>(height)) * ey;
            Vec3 o = cam.from, d = forward;
            if (cam.ortho_half > 0) o = cam.from + right * sx + up * sy;
            else d = rsl::normalize(forward + right * sx + up * sy);
            float t;
            if (scene.nearest(o, d, 0.0f, __builtin_inff(), t) == Shape::None) continue;
            out.z[static_cast<size_t>(j) * static_cast<size_t>(width) + static_cast<size_t>(i)] = rsl::dot(o + d * t - cam.from, forward);
        }
    return true;
}

bool load_shadow_map(DepthMap map, LoadedShadowMap& out, std::string& error) {
    if (map.width < 1 || map.height < 1 || map.z.size() != static_cast<size_t>(map.width) * static_cast<size_t>(map.height)) {
        error = fmt::format("a shadow map of {}x{} texels holds {} depths", map.width, map.height, map.z.size());
        return false;
    }
    out.world_to_camera = rsl::matrix_from_rsl(map.world_to_camera);
    out.world_to_screen = rsl::matrix_from_rsl(map.world_to_screen);
    out.map = std::move(map);
    return true;
}

float filter_shadow(const LoadedShadowMap& m, const Vec3& P, const Vec3& dPdx, const Vec3& dPdy, const ShadowOptions& o) {
    const float depth = rsl::transform_point(m.world_to_camera, P).z;
    if (!(depth > 0.0f)) return 0.0f;  // behind the light
    auto st = [&](const Vec3& p, float& s, float& t) {
        const Vec3 q = rsl::transform_point(m.world_to_screen, p);
        s = (q.x + 1.0f) * 0.5f;
        t = (1.0f - q.y) * 0.5f;
    };
    float s, t, sx, tx, sy, ty;
    st(P, s, t);
    st(P + dPdx, sx, tx);
    st(P + dPdy, sy, ty);
    const float ws = std::max(std::fabs(sx - s), std::fabs(sy - s)) * o.swidth + o.blur;
    const float wt = std::max(std::fabs(tx - t), std::fabs(ty - t)) * o.twidth + o.blur;
    const float bias = std::isnan(o.bias) ? kDefaultShadowBias : o.bias;
    const int want = o.samples >= 1 ? (o.samples < 4096 ? static_cast<int>(o.samples) : 4096) : 1;
    const int nx = static_cast<int>(std::ceil(std::sqrt(static_cast<float>(want))));
    const int ny = (want + nx - 1) / nx;
    const uint32_t seed = point_seed(P);
    const DepthMap& map = m.map;
    int hidden = 0;
    for (int b = 0; b < ny; ++b)
        for (int a = 0; a < nx; ++a) {
            const uint32_t k = static_cast<uint32_t>(b * nx + a);
            // One sample at the centre of each stratum when the footprint is a point (no jitter
            // can move it); jittered inside the stratum otherwise.
            float js = 0.5f, jt = 0.5f;
            if (ws > 0 || wt > 0) {
                js = hash_unit(hash3(seed, k, 11u));
                jt = hash_unit(hash3(seed, k, 12u));
            }
            const float ss = s + ws * ((static_cast<float>(a) + js) / static_cast<float>(nx) - 0.5f);
            const float tt = t + wt * ((static_cast<float>(b) + jt) / static_cast<float>(ny) - 0.5f);
            if (!(ss >= 0.0f && ss < 1.0f && tt >= 0.0f && tt < 1.0f)) continue;  // outside the map: lit
            const int ix = std::min(map.width - 1, static_cast<int>(ss * static_cast<float>(map.width)));
            const int iy = std::min(map.height - 1, static_cast<int>(tt * static_cast<float>(map.height)));
            if (map.z[static_cast<size_t>(iy) * static_cast<size_t>(map.width) + static_cast<size_t>(ix)] < depth - bias) ++hidden;
        }
    return static_cast<float>(hidden) / static_cast<float>(nx * ny);
}

const LoadedShadowMap* ShadowMaps::get(std::string_view name, std::string& error) {
    std::lock_guard<std::mutex> lock(m_mutex);
    if (auto it = m_maps.find(name); it != m_maps.end()) return it->second.get();
    if (auto it = m_failed.find(name); it != m_failed.end()) {
        error = it->second;
        return nullptr;
    }
    DepthMap map;
    auto loaded = std::make_unique<LoadedShadowMap>();
    std::string why = "this renderer was given no texture reader";
    if (m_files && m_files->depth_map(name, map, why) && load_shadow_map(std::move(map), *loaded, why))
        return m_maps.emplace(std::string(name), std::move(loaded)).first->second.get();
    m_failed.emplace(std::string(name), why);
    error = why;
    return nullptr;
}

}  // namespace mortar::render
