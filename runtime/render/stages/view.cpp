// The camera and the object's placement (View), and what the ray stage needs of the frame.
#include <cmath>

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

}  // namespace mortar::render::stage
