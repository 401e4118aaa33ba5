// coverage: the object's outline on the image plane, and the coverage stage's lane loops
// (coverage.inc) compiled once per SIMD target, as lanes.cpp compiles the other stages'.
#include "runtime/render/stages/coverage.h"

#include <cmath>

#include "runtime/simd_internal.h"
#include "runtime/target_region.h"

namespace mortar::render::stage {

#define MORTAR_PER_TARGET_FILE "runtime/render/stages/coverage.inc"
#define MORTAR_PER_TARGET_PREFIX coverage
#include "runtime/per_target.h"
#define MORTAR_COVERAGE(fn, ...) MORTAR_PER_TARGET_CALL(coverage, fn, __VA_ARGS__)

Outline make_outline(const RenderOptions& o, const View& v, const RayFrame& f) {
    Outline out;
    out.half_x = static_cast<double>(f.scale) * f.ax / (static_cast<double>(f.width) * f.sx);
    out.half_y = static_cast<double>(f.scale) / (static_cast<double>(f.ay) * f.height * f.sy);
    // A world point in camera space (x right, y up, z forward from the eye).
    const auto camera = [&](double x, double y, double z, double p[3]) {
        const double w[3] = {x - v.pos.x, y - v.pos.y, z - v.pos.z};
        const Vec3* axes[3] = {&v.right, &v.up, &v.forward};
        for (int j = 0; j < 3; ++j) p[j] = w[0] * axes[j]->x + w[1] * axes[j]->y + w[2] * axes[j]->z;
    };
    if (o.object == Object::Plane) {
        // The square's corners (world z = 0) on the image plane, in order around it.
        const double corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        double px[4], py[4];
        for (int i = 0; i < 4; ++i) {
            double p[3];
            camera(corners[i][0], corners[i][1], 0.0, p);
            if (!(p[2] > 1e-6)) return out;  // a corner at or behind the eye: no projected outline
            px[i] = p[0] / p[2];
            py[i] = p[1] / p[2];
        }
        double twice_area = 0;
        for (int i = 0; i < 4; ++i) twice_area += px[i] * py[(i + 1) % 4] - px[(i + 1) % 4] * py[i];
        if (!(std::fabs(twice_area) > 0)) return out;  // edge-on: every ray misses anyway
        const double side = twice_area > 0 ? 1.0 : -1.0;
        for (int i = 0; i < 4; ++i) {
            const int j = (i + 1) % 4;
            // Left of the edge i -> j is inside for a counter-clockwise polygon.
            const double a = -(py[j] - py[i]) * side, b = (px[j] - px[i]) * side;
            const double len = std::sqrt(a * a + b * b);
            out.line[i][0] = a / len;
            out.line[i][1] = b / len;
            out.line[i][2] = -(a * px[i] + b * py[i]) / len;
        }
        out.kind = Outline::Kind::Square;
    } else if (o.object == Object::Sphere) {
        double c[3];
        camera(0, 0, 0, c);
        const double k = c[0] * c[0] + c[1] * c[1] + c[2] * c[2] - 1;
        if (!(c[2] > 1) || !(k > 0)) return out;  // the sphere reaches the eye's plane
        for (int j = 0; j < 3; ++j) out.centre[j] = c[j];
        out.k = k;
        out.kind = Outline::Kind::Sphere;
    }
    return out;
}

void coverage(const Outline& outline, const RayFrame& f, int x0, int y0, int tw, int sample, Rays& rays, float* cover) {
    MORTAR_COVERAGE(coverage, outline, f, x0, y0, tw, sample, rays, cover)
}

void blend_coverage(const float* cover, int lanes, const float (*behind)[kLanes], Samples& s) {
    MORTAR_COVERAGE(blend_coverage, cover, lanes, behind, s)
}

double box_coverage(const double (*lines)[3], int n, double bx, double by, double hx, double hy, double centroid[2]) {
    double moved[4][3];
    for (int i = 0; i < n && i < 4; ++i) {
        moved[i][0] = lines[i][0];
        moved[i][1] = lines[i][1];
        moved[i][2] = lines[i][2] + lines[i][0] * bx + lines[i][1] * by;
    }
    const double f = coverage_scalar::clip_cell(moved, n < 4 ? n : 4, hx, hy, centroid);
    centroid[0] += bx;
    centroid[1] += by;
    return f;
}

}  // namespace mortar::render::stage
