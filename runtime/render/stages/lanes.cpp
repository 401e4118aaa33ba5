// The stages' lane loops (rays.inc, hit.inc, film.inc) compiled once per SIMD target, as the VM's
// lane loops are (runtime/vm_internal.h), and the stage functions that pick the target's build.
// With FMA contraction off and no library call between them, every build gives the same bits.
#include <algorithm>
#include <cfloat>
#include <cmath>

#include "runtime/hash.h"
#include "runtime/render/pipeline.h"
#include "runtime/render/scene.h"
#include "runtime/render/stages/lane_math.h"
#include "runtime/simd_internal.h"
#include "runtime/target_region.h"

namespace mortar::render::stage {

#define MORTAR_PER_TARGET_FILE "runtime/render/stages/rays.inc"
#define MORTAR_PER_TARGET_FILE_2 "runtime/render/stages/hit.inc"
#define MORTAR_PER_TARGET_FILE_3 "runtime/render/stages/film.inc"
#define MORTAR_PER_TARGET_PREFIX lanes
#include "runtime/per_target.h"

// The build of `fn` for the target the kernels use (simd.h).
#define MORTAR_STAGE(fn, ...) MORTAR_PER_TARGET_CALL(lanes, fn, __VA_ARGS__)

void camera_rays(const RayFrame& f, int x0, int y0, int tw, int th, int sample, Rays& out) {
    MORTAR_STAGE(camera_rays, f, x0, y0, tw, th, sample, out)
}
void hit(const View& view, Object object, const Rays& rays, Hits& out, unsigned parts) {
    MORTAR_STAGE(hit, view, object, rays, out, parts)
}
void complete(const View& view, const Rays& rays, float cell_x, float cell_y, unsigned parts, Hits& hits) {
    MORTAR_STAGE(add_parts, view, rays, cell_x, cell_y, parts, hits)
}
void composite(const uint8_t* mask, int lanes, const float* ci, const float* oi, const float (*behind)[kLanes],
               Samples& out, uint64_t& shaded, uint64_t& nonfinite) {
    MORTAR_STAGE(composite, mask, lanes, ci, oi, behind, out, shaded, nonfinite)
}
void accumulate_box(int lanes, const Samples& s, const float* aov, Film& film) {
    MORTAR_STAGE(accumulate_box, lanes, s, aov, film)
}

}  // namespace mortar::render::stage
