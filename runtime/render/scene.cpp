// The analytic scene's ray casts: camera rays, shadow rays and occlusion's hemisphere of rays, and
// the shading services' shadow(), occlusion() and indirectdiffuse() built on them.
#include "runtime/render/scene.h"

#include <bit>
#include <cmath>
#include <vector>

#include "runtime/hash.h"
#include "runtime/render/shadow_map.h"

namespace mortar::render {

using rsl::Vec3;

Scene::Scene(Object object) : m_object(object) {
    m_sphere = object == Object::Sphere || object == Object::SpherePlane;
    m_square = object == Object::Plane;
    m_ground = object == Object::SpherePlane;
}

Shape Scene::nearest(const Vec3& o, const Vec3& d, float tmin, float tmax, float& t) const {
    Shape found = Shape::None;
    float best = tmax;
    if (m_sphere) {
        // |o + t d|^2 = 1: a t^2 + 2 b t + c = 0.
        const float a = rsl::dot(d, d), b = rsl::dot(o, d), c = rsl::dot(o, o) - 1.0f;
        const float disc = b * b - a * c;
        if (disc >= 0 && a > 0) {
            const float r = std::sqrt(disc);
            for (float root : {(-b - r) / a, (-b + r) / a})
                if (root > tmin && root < best) {
                    best = root;
                    found = Shape::Sphere;
                    break;
                }
        }
    }
    if (m_square && d.z != 0.0f) {
        const float root = -o.z / d.z;
        if (root > tmin && root < best) {
            const Vec3 p = o + d * root;
            if (std::fabs(p.x) <= 1.0f && std::fabs(p.y) <= 1.0f) {
                best = root;
                found = Shape::Square;
            }
        }
    }
    if (m_ground && d.y != 0.0f) {
        const float root = (kGroundY - o.y) / d.y;
        if (root > tmin && root < best) {
            const Vec3 p = o + d * root;
            if (std::fabs(p.x) <= kGroundHalf && std::fabs(p.z) <= kGroundHalf) {
                best = root;
                found = Shape::Ground;
            }
        }
    }
    t = best;
    return found;
}

bool Scene::blocked(const Vec3& o, const Vec3& d, float tmin, float tmax) const {
    float t;
    return nearest(o, d, tmin, tmax, t) != Shape::None;
}

void frame_around(const Vec3& n, Vec3& a, Vec3& b) {
    const float sign = std::copysign(1.0f, n.z);
    const float p = -1.0f / (sign + n.z);
    const float q = n.x * n.y * p;
    a = Vec3(1.0f + sign * n.x * n.x * p, sign * q, -sign * n.x);
    b = Vec3(q, sign + n.y * n.y * p, -n.y);
}

uint32_t point_seed(const Vec3& p) {
    return hash3(std::bit_cast<uint32_t>(p.x), std::bit_cast<uint32_t>(p.y), std::bit_cast<uint32_t>(p.z));
}

namespace {

// Van der Corput's radical inverse in base 2: the bits of k mirrored behind the binary point.
float radical_inverse(uint32_t k) {
    k = (k << 16) | (k >> 16);
    k = ((k & 0x00ff00ffu) << 8) | ((k & 0xff00ff00u) >> 8);
    k = ((k & 0x0f0f0f0fu) << 4) | ((k & 0xf0f0f0f0u) >> 4);
    k = ((k & 0x33333333u) << 2) | ((k & 0xccccccccu) >> 2);
    k = ((k & 0x55555555u) << 1) | ((k & 0xaaaaaaaau) >> 1);
    return static_cast<float>(k >> 8) * (1.0f / 16777216.0f);
}

float wrap01(float x) { return x >= 1.0f ? x - 1.0f : x; }

}  // namespace

Vec3 cone_direction(int k, int count, float cone, uint32_t seed) {
    const float r1 = hash_unit(hash3(seed, 0x9e3779b9u, 1u)), r2 = hash_unit(hash3(seed, 0x9e3779b9u, 2u));
    const float u1 = wrap01((static_cast<float>(k) + 0.5f) / static_cast<float>(count) + r1);
    const float u2 = wrap01(radical_inverse(static_cast<uint32_t>(k)) + r2);
    // Cosine-distributed inside the cone: sin^2 of the polar angle is uniform on [0, sin^2 cone].
    const float sc = std::sin(cone);
    const float s = std::sqrt(u1) * sc;
    const float c = std::sqrt(std::max(0.0f, 1.0f - s * s));
    const float phi = 6.28318531f * u2;
    return Vec3(s * std::cos(phi), s * std::sin(phi), c);
}

SceneQueries::SceneQueries(const Scene& scene, const rsl::Mat4& camera_from_world, ShadowMaps* maps, Sky sky)
    : m_scene(scene), m_world_from_camera(rsl::inverse(camera_from_world)),
      m_maps(maps), m_sky(std::move(sky)) {}

bool SceneQueries::shadow(std::string_view name, const ShadowOptions& o, int n, const ShadowLookup* at, float* out,
                          std::string& error) const {
    if (name == "raytrace") {
        for (int k = 0; k < n; ++k) {
            const ShadowLookup& l = at[k];
            out[k] = 0.0f;
            if (!l.has_light) continue;  // no light to cast toward (a surface shader's call)
            const Vec3 p = rsl::transform_point(m_world_from_camera, Vec3(l.P[0], l.P[1], l.P[2]));
            const Vec3 light(l.light[0], l.light[1], l.light[2]);
            Vec3 d;
            float len = __builtin_inff();
            if (l.light_at_infinity) {
                d = rsl::transform_vector(m_world_from_camera, light);
            } else {
                d = rsl::transform_point(m_world_from_camera, light) - p;
                len = rsl::length(d);
            }
            const float dl = rsl::length(d);
            if (!(dl > 0.0f)) continue;
            d = d / dl;
            out[k] = m_scene.blocked(p, d, Scene::kRayStart, len) ? 1.0f : 0.0f;
        }
        return true;
    }
    const LoadedShadowMap* map = m_maps ? m_maps->get(name, error) : nullptr;
    if (!map) {
        if (!m_maps) error = "this renderer was given no shadow maps";
        return false;
    }
    for (int k = 0; k < n; ++k) {
        const ShadowLookup& l = at[k];
        const Vec3 p = rsl::transform_point(m_world_from_camera, Vec3(l.P[0], l.P[1], l.P[2]));
        const Vec3 dx = rsl::transform_vector(m_world_from_camera, Vec3(l.dPdx[0], l.dPdx[1], l.dPdx[2]));
        const Vec3 dy = rsl::transform_vector(m_world_from_camera, Vec3(l.dPdy[0], l.dPdy[1], l.dPdy[2]));
        out[k] = filter_shadow(*map, p, dx, dy, o);
    }
    return true;
}

void SceneQueries::occlusion(const OcclusionOptions& o, int n, const float* P, const float* N, float* occlusion,
                             float* indirect) const {
    std::vector<Vec3> open;
    std::vector<int> owner;
    for (int k = 0; k < n; ++k) {
        const Vec3 p = rsl::transform_point(m_world_from_camera, Vec3(P[3 * k], P[3 * k + 1], P[3 * k + 2]));
        Vec3 nn = rsl::transform_vector(m_world_from_camera, Vec3(N[3 * k], N[3 * k + 1], N[3 * k + 2]));
        const float len = rsl::length(nn);
        if (!(len > 0.0f)) {
            occlusion[k] = 0.0f;
            continue;
        }
        nn = nn / len;
        occlusion[k] = m_scene.occlusion(p, nn, o, [&](const Vec3& d) {
            if (!indirect) return;
            open.push_back(d);
            owner.push_back(k);
        });
    }
    if (!indirect) return;
    // One bounce of the sky: the cosine-weighted mean of what the open rays see. The rays that
    // meet a shape bring nothing (its surface is not shaded again).
    std::fill(indirect, indirect + 3 * n, 0.0f);
    std::vector<float> rgb(3 * open.size());
    if (!open.empty() && m_sky) m_sky(static_cast<int>(open.size()), open.data(), rgb.data());
    const float w = 1.0f / static_cast<float>(o.samples < 1 ? 1 : o.samples);
    for (size_t r = 0; r < open.size(); ++r)
        for (int c = 0; c < 3; ++c) indirect[3 * owner[r] + c] += rgb[3 * r + static_cast<size_t>(c)] * w;
}

}  // namespace mortar::render
