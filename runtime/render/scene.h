// The analytic scene in world space (the sphere, the facing square, the ground) and the rays cast
// against it: camera rays' nearest object, shadow rays, and occlusion()'s hemisphere of rays.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "runtime/render/render.h"
#include "runtime/rsl_math.h"
#include "runtime/vm.h"

namespace mortar::render {

class ShadowMaps;

/// What a ray can meet. World space: y up, the camera looks along +z by default.
enum class Shape { None, Sphere, Square, Ground };

class Scene {
public:
    /// The ground of Object::SpherePlane: the square |x|, |z| <= kGroundHalf at y = kGroundY, on
    /// which the unit sphere at the origin rests (they touch at (0, -1, 0)).
    static constexpr float kGroundY = -1.0f;
    static constexpr float kGroundHalf = 4.0f;
    /// Rays start this far from their origin, so a surface does not shadow itself where it starts.
    static constexpr float kRayStart = 1e-4f;

    explicit Scene(Object object);

    /// The nearest shape along o + t d with tmin < t < tmax (d need not be unit: t counts in d's
    /// length), and its t; Shape::None if there is none.
    Shape nearest(const rsl::Vec3& o, const rsl::Vec3& d, float tmin, float tmax, float& t) const;
    /// True if a shape lies along o + t d for tmin < t < tmax.
    bool blocked(const rsl::Vec3& o, const rsl::Vec3& d, float tmin, float tmax) const;

    /// occlusion() at world point P with unit normal N: `samples` rays over the cone of half-angle
    /// `coneangle` around N, cosine-distributed (stratified in one dimension, a radical inverse in
    /// the other, both rotated by a hash of P's bits, so the same point gives the same rays on any
    /// thread or SIMD target). Returns the fraction that meets a shape within maxdist; each
    /// unblocked ray's direction is passed to `open` (may be null).
    template <class Open>
    float occlusion(const rsl::Vec3& P, const rsl::Vec3& N, const OcclusionOptions& o, Open&& open) const;

    Object object() const { return m_object; }

private:
    Object m_object;
    bool m_sphere = false, m_square = false, m_ground = false;
};

/// The orthonormal frame around unit n (Duff et al.'s branchless construction).
void frame_around(const rsl::Vec3& n, rsl::Vec3& a, rsl::Vec3& b);
/// The k-th of `count` deterministic cosine-weighted directions in the cone of half-angle `cone`
/// around the z axis, for a point hashed to `seed`.
rsl::Vec3 cone_direction(int k, int count, float cone, uint32_t seed);
/// A hash of a point's float bits.
uint32_t point_seed(const rsl::Vec3& p);

template <class Open>
float Scene::occlusion(const rsl::Vec3& P, const rsl::Vec3& N, const OcclusionOptions& o, Open&& open) const {
    rsl::Vec3 a, b;
    frame_around(N, a, b);
    const uint32_t seed = point_seed(P);
    const int count = o.samples < 1 ? 1 : o.samples;
    int hidden = 0;
    for (int k = 0; k < count; ++k) {
        rsl::Vec3 l = cone_direction(k, count, o.coneangle, seed);
        rsl::Vec3 d = a * l.x + b * l.y + N * l.z;
        if (blocked(P, d, kRayStart, o.maxdist)) ++hidden;
        else open(d);
    }
    return static_cast<float>(hidden) / static_cast<float>(count);
}

/// What the renderer's shading services answer shadow(), occlusion() and indirectdiffuse() with:
/// the scene, the camera's matrices, the render's shadow maps and the sky.
class SceneQueries {
public:
    /// `sky(n, world directions, rgb)` gives the light arriving along each direction (the skybox
    /// or the background colour).
    using Sky = std::function<void(int n, const rsl::Vec3* dirs, float* rgb)>;
    SceneQueries(const Scene& scene, const rsl::Mat4& camera_from_world, ShadowMaps* maps, Sky sky);

    bool shadow(std::string_view name, const ShadowOptions& o, int n, const ShadowLookup* at, float* out,
                std::string& error) const;
    void occlusion(const OcclusionOptions& o, int n, const float* P, const float* N, float* occlusion,
                   float* indirect) const;

private:
    const Scene& m_scene;
    rsl::Mat4 m_world_from_camera;
    ShadowMaps* m_maps;
    Sky m_sky;
};

}  // namespace mortar::render
