// The renderer's stages, in the order each grid passes through them: rays (one camera ray per
// lane), hit (intersection, parametrisation, dPdu/dPdv, footprint, du/dv), globals (binding into
// the shaders' registers), shade, lights, film (compositing, the box and gaussian filters, the
// tile's write-out). The lane loops of rays, hit and film are written once (stages/*.inc) and
// compiled for every SIMD target; render.cpp runs the stages per grid.
#pragma once

#include <cstdint>
#include <vector>

#include "runtime/render/render.h"
#include "runtime/rsl_math.h"

namespace mortar::render::stage {

using rsl::Mat4;
using rsl::Vec3;
constexpr int kLanes = kGridSize;
/// A grid is one sample stratum of a 16x16-pixel tile.
constexpr int kTile = 16;
constexpr float kPi = 3.14159265358979f;

/// The camera and the object's placement.
struct View {
    Vec3 pos, right, up, forward;
    float tan_half;
    Mat4 camera_from_world;  // RSL order
    Mat4 world_from_object;
    Mat4 camera_from_object;
    Mat4 object_from_camera;  // its inverse, for normals (computed once, not per hit)
};
View make_view(const RenderOptions& o);

/// What the ray stage needs of the frame, fixed for a render.
struct RayFrame {
    int width = 0, height = 0;  // the full frame's
    int sx = 1, sy = 1;         // strata across and down a pixel
    bool jitter = false;        // jitter within strata (only with more than one sample)
    uint32_t seed = 0;
    float scale = 0;            // tan(fov / 2)
    float ax = 1, ay = 1;       // the aspect correction: width / height across, or down when taller
    Vec3 forward, right, up;
    RayFrame() = default;
    RayFrame(const RenderOptions& o, const View& v);
};

/// One grid's camera rays: the pixels (x0 + l % tw, y0 + l / tw), sample `sample` of each.
struct Rays {
    int lanes = 0;
    float film_x[kLanes], film_y[kLanes];  // the sample on the film, in pixels
    float jx[kLanes], jy[kLanes];          // its place in its stratum, in [0, 1)
    float d[3][kLanes];                    // the unit world-space direction
};

/// rays: the camera ray of every lane of the grid of tw x th pixels at (x0, y0).
void camera_rays(const RayFrame& f, int x0, int y0, int tw, int th, int sample, Rays& out);

/// True if no camera ray through the pixels [x0, x0 + tw) x [y0, y0 + th), whatever its sample and
/// jitter, can meet the unit sphere at the origin seen from `eye`: the block's cone of directions
/// (bounded in double) lies more than a margin of 1e-3 radians outside the sphere's. False when in
/// doubt (the eye at or inside the sphere), so it only ever spares work whose result is a miss.
bool block_misses_sphere(const RayFrame& f, const Vec3& eye, int x0, int y0, int tw, int th);

/// The parts of a grid's hits beyond the mask and P, each worked out only when something reads it
/// (a shader's global, a light's, the footprint): the flat shader that reads u and v alone costs
/// the renderer no normals, tangents or footprints.
enum HitPart : unsigned {
    kPartUV = 1,         // u, v
    kPartNormals = 2,    // N, Ng
    kPartTangents = 4,   // dPdu, dPdv
    kPartFootprint = 8,  // foot, du, dv (brings the normals and the tangents with it)
    kPartsBeyondFootprint = kPartUV | kPartNormals | kPartTangents,
    kAllParts = kPartsBeyondFootprint | kPartFootprint,
};

/// One grid's hits in camera space, component-major as the VM's registers hold them (component c
/// of lane l at [c][l]). A lane that misses has mask 0 and zeros in every global the grid has
/// (and the footprint the formula makes of them).
struct Hits {
    uint8_t mask[kLanes];
    bool any = false;
    float P[3][kLanes], N[3][kLanes], Ng[3][kLanes], dPdu[3][kLanes], dPdv[3][kLanes];
    float u[kLanes], v[kLanes];
    /// Footprint's ux, vx, uy, vy (how u and v change across the sample's cell along x and y)
    /// and cx, cy (the stratum's centre from the sample, in cells).
    float foot[6][kLanes];
    float du[kLanes], dv[kLanes];  // the lengths of (ux, uy) and (vx, vy)
    /// The HitParts this grid has so far; complete() adds the others.
    unsigned have = 0;
    /// Set by a grid that met nothing: mask, P, N, Ng, dPdu, dPdv, u, v are zero over the first
    /// zeroed_lanes lanes, so the next empty grid need not write them again.
    bool zeroed = false;
    int zeroed_lanes = 0;
    /// What hit() leaves for complete(): the object, what each ray met (a shape code of hit.inc)
    /// and where in object space, whether any lane is on the sphere, whether every lane met.
    Object object = Object::Sphere;
    bool round = false, all_met = false;
    uint8_t shape[kLanes];
    float po[3][kLanes];
};

/// hit: every ray against the object: the mask and P, and the `parts` (HitParts but the
/// footprint) of the globals.
void hit(const View& view, Object object, const Rays& rays, Hits& out, unsigned parts = kPartsBeyondFootprint);
/// The `parts` that the grid's hits (the last hit() on `rays`) do not have yet. The footprints and
/// du, dv come from the ray differentials (`cell_x` by `cell_y` image-plane units: the pixel
/// divided among the strata; cell_y is negative, down the image), with the normals and tangents
/// they need.
void complete(const View& view, const Rays& rays, float cell_x, float cell_y, unsigned parts, Hits& hits);

/// One grid's samples as the film takes them: the surface's colour over what lies behind it, and
/// the coverage (the mean of Oi, 0 on a miss).
struct Samples {
    float rgb[3][kLanes];
    float alpha[kLanes];
};

/// film, first step: composites `ci` over `behind` with `oi` (null: black, opaque) on the lanes
/// of `mask`; the misses show `behind`. A non-finite sample becomes black and transparent.
/// Adds the lanes shaded and the non-finite ones to the counts.
void composite(const uint8_t* mask, int lanes, const float* ci, const float* oi, const float (*behind)[kLanes],
               Samples& out, uint64_t& shaded, uint64_t& nonfinite);

/// The pixel filter: a box, or a gaussian exp(-2 d^2) cut at 1.5 pixels and lowered to zero there.
struct FilterShape {
    static constexpr float kRadius = 1.5f, kAlpha = 2.0f;
    /// The gaussian's weight at squared distance d2 (in pixels); only for d2 < kRadius^2.
    static float gaussian(float d2);
};

/// A tile's sums over its samples: colour, coverage, filter weight and AOVs per core pixel,
/// structure of arrays, held by the worker and reused for every tile.
struct Film {
    int cx0 = 0, cy0 = 0, cw = 0, ch = 0;  // the core pixels the tile writes
    size_t naov = 0;
    std::vector<float> r, g, b, alpha, weight, aov;
    explicit Film(size_t naov = 0);
    void begin(int cx0, int cy0, int cw, int ch);
};

/// The gaussian's weights of the samples of a grid on the 5x5 pixels around each (row-major,
/// offsets -2..2), or -1 where a pixel lies beyond the radius. With the samples at fixed places
/// in their strata (no jitter) and offsets the film's floats hold exactly, they are the same for
/// every pixel of a stratum: the table is computed once per render and the lanes share it.
class GaussianWeights {
public:
    GaussianWeights(const RayFrame& f, int spp);
    /// The 25 weights of lane l of `rays` (taken from the stratum's table when it has one).
    const float* at(const Rays& rays, int sample, int px, int py, int l, float scratch[25]) const;
    bool tabled() const { return m_tabled; }

private:
    bool m_tabled = false;
    std::vector<float> m_table;  // 25 per sample
};

/// film, second step: each sample's colour, coverage and AOVs (`aov`: film.naov per lane, or
/// null) into the tile, by the box (lane l is core pixel l: the grid is the tile) or the gaussian
/// (over the core pixels within 2 pixels; the grid's pixels are (x0 + l % tw, y0 + l / tw)).
void accumulate_box(int lanes, const Samples& s, const float* aov, Film& film);
void accumulate_gaussian(const GaussianWeights& weights, const Rays& rays, int sample, int x0, int y0, int tw, int lanes,
                         const Samples& s, const float* aov, Film& film);

/// film, last step: the tile's pixels that lie in the image's window into it (`spp` samples
/// each for the box; the gaussian divides by the weight, and an unreached pixel is `background`).
void write_tile(const Film& film, Filter filter, int spp, const Vec3& background, Image& out);

}  // namespace mortar::render::stage
