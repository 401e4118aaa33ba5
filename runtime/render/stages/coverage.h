// coverage: how much of each sample's cell (the pixel divided among the strata) the analytic object
// covers, where a partly covered sample is shaded, and the blend of its colour with what lies behind.
#pragma once

#include "runtime/render/pipeline.h"

namespace mortar::render::stage {

/// The object's outline on the image plane (camera space z = 1), fixed for a render: the square's
/// four edges as lines, or the sphere's silhouette as the cone of rays that touch it. None where
/// the outline cannot be projected (the object reaches behind the eye, the eye inside the sphere)
/// or the renderer does not draw it (the sphere over the ground): every lane then counts as
/// covered by what its ray hits, as without the stage.
struct Outline {
    enum class Kind { None, Square, Sphere } kind = Kind::None;
    /// Square: the edges a x + b y + c >= 0 inside, (a, b) of unit length (image-plane units).
    double line[4][3] = {};
    /// Sphere: its centre in camera space and |centre|^2 - 1 (the radius is 1).
    double centre[3] = {}, k = 0;
    /// Half a cell's width and height in image-plane units.
    double half_x = 0, half_y = 0;
};
Outline make_outline(const RenderOptions& o, const View& v, const RayFrame& f);

/// The fraction of each lane's cell (centred on its stratum, `cover` per lane, in [0, 1]) that the
/// object covers. A partly covered lane's ray is moved to the centroid of the covered part, where
/// it is shaded; a covered or an uncovered lane keeps its ray.
void coverage(const Outline& outline, const RayFrame& f, int x0, int y0, int tw, int sample, Rays& rays, float* cover);

/// Each partly covered lane's colour over what lies behind it by its coverage:
/// rgb = cover rgb + (1 - cover) behind, alpha = cover alpha. Lanes with cover 1 are unchanged.
void blend_coverage(const float* cover, int lanes, const float (*behind)[kLanes], Samples& s);

/// The fraction of the box |x - bx| <= hx, |y - by| <= hy inside the half-planes a x + b y + c >= 0
/// ((a, b) of unit length), and the covered part's centroid; the exact area of the clipped polygon.
/// The closed form the lane loop uses, for tests.
double box_coverage(const double (*lines)[3], int n, double bx, double by, double hx, double hy, double centroid[2]);

}  // namespace mortar::render::stage
