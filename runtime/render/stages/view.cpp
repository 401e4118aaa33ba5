// The camera and the object's placement (View), and what the ray stage needs of the frame.
#include <algorithm>
#include <cmath>
#include <utility>

#include "runtime/render/pipeline.h"

namespace mortar::render::stage {

namespace {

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

}  // namespace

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

RayFrame::RayFrame(const RenderOptions& o, const View& v)
    : width(o.width), height(o.height), jitter(o.spp > 1 && o.jitter), seed(o.seed), scale(v.tan_half),
      forward(v.forward), right(v.right), up(v.up) {
    sx = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(o.spp))));
    sy = (o.spp + sx - 1) / sx;
    const float aspect = static_cast<float>(o.width) / static_cast<float>(o.height);
    ax = aspect >= 1 ? aspect : 1;
    ay = aspect >= 1 ? 1 : aspect;
}

bool block_misses_sphere(const RayFrame& f, const Vec3& eye, int x0, int y0, int tw, int th) {
    // Every ray of the block is the normalised forward + right cx + up cy of a film position in
    // the block's closed rectangle (camera_rays' formula). Those points lie on a plane away from
    // the eye, where the angle from the centre's direction has convex sublevel sets, so the
    // largest angle from it is at a corner; a ray then makes at least (centre's angle to the
    // sphere) - (that largest angle) with the direction to the sphere, which misses it when over
    // the sphere's angular radius asin(1 / distance). The margin covers the lanes' float rounding
    // (under 1e-6 here) many times over.
    constexpr double kMargin = 1e-3;
    const double e[3] = {eye.x, eye.y, eye.z};
    const double dist2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
    if (!(dist2 > 1.0 + 1e-3) || !(dist2 < 1e30)) return false;
    const double dist = std::sqrt(dist2);
    const auto dir = [&](double fx, double fy, double out[3]) {
        const double cx = (2 * fx / f.width - 1) * f.scale * f.ax, cy = (1 - 2 * fy / f.height) * f.scale / f.ay;
        double len2 = 0;
        for (int k = 0; k < 3; ++k) {
            out[k] = static_cast<double>(f.forward[k]) + static_cast<double>(f.right[k]) * cx + static_cast<double>(f.up[k]) * cy;
            len2 += out[k] * out[k];
        }
        for (int k = 0; k < 3; ++k) out[k] /= std::sqrt(len2);
    };
    // The angle between unit vectors, accurate near 0 and pi.
    const auto angle = [](const double a[3], const double b[3]) {
        const double c0 = a[1] * b[2] - a[2] * b[1], c1 = a[2] * b[0] - a[0] * b[2], c2 = a[0] * b[1] - a[1] * b[0];
        return std::atan2(std::sqrt(c0 * c0 + c1 * c1 + c2 * c2), a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
    };
    double centre[3], corner[3];
    dir(x0 + 0.5 * tw, y0 + 0.5 * th, centre);
    double spread = 0;
    for (const auto& [fx, fy] : {std::pair{x0, y0}, {x0 + tw, y0}, {x0, y0 + th}, {x0 + tw, y0 + th}}) {
        dir(fx, fy, corner);
        spread = std::max(spread, angle(centre, corner));
    }
    const double to_sphere[3] = {-e[0] / dist, -e[1] / dist, -e[2] / dist};
    return angle(centre, to_sphere) > std::asin(1.0 / dist) + spread + kMargin;
}

}  // namespace mortar::render::stage
