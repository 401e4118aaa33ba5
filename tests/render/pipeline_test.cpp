// The renderer's stages (runtime/render/pipeline.h) against hand geometry computed here in double:
// the camera rays, the sphere's and the square's hits (P, N, u, v, dPdu, dPdv), and the film's
// box and gaussian weights; on every SIMD target the machine has.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "runtime/render/pipeline.h"
#include "runtime/render/stages/lane_math.h"
#include "runtime/simd.h"
#include "tests/runtime/simd_test_util.h"

using namespace mortar;
using namespace mortar::render;

namespace {

struct D3 {
    double x, y, z;
};
D3 operator+(D3 a, D3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
D3 operator-(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
D3 operator*(D3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dot(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
D3 cross(D3 a, D3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
D3 unit(D3 a) { return a * (1.0 / std::sqrt(dot(a, a))); }

// The camera of RenderOptions in double: RenderMan's left-handed camera space (x right, y up, z
// toward the look-at point), and the ray through a film position (in pixels).
struct HandCamera {
    D3 pos, right, up, forward;
    double tan_half, ax, ay;
    int width, height;
    explicit HandCamera(const RenderOptions& o) : width(o.width), height(o.height) {
        pos = {o.camera.position[0], o.camera.position[1], o.camera.position[2]};
        forward = unit(D3{o.camera.look_at[0], o.camera.look_at[1], o.camera.look_at[2]} - pos);
        right = unit(cross({0, 1, 0}, forward));
        up = cross(forward, right);
        tan_half = std::tan(o.camera.fov * M_PI / 360.0);
        const double aspect = static_cast<double>(o.width) / o.height;
        ax = aspect >= 1 ? aspect : 1;
        ay = aspect >= 1 ? 1 : aspect;
    }
    D3 ray(double fx, double fy) const {
        const double cx = (2 * fx / width - 1) * tan_half * ax, cy = (1 - 2 * fy / height) * tan_half / ay;
        return unit(forward + right * cx + up * cy);
    }
    D3 to_camera(D3 world_vector) const { return {dot(world_vector, right), dot(world_vector, up), dot(world_vector, forward)}; }
};

// The stage functions on one grid of tw x th pixels at (x0, y0), sample 0.
struct Grid {
    std::unique_ptr<stage::Rays> rays = std::make_unique<stage::Rays>();
    std::unique_ptr<stage::Hits> hits = std::make_unique<stage::Hits>();
    Grid(const RenderOptions& o, int x0, int y0, int tw, int th) {
        const stage::View view = stage::make_view(o);
        const stage::RayFrame frame(o, view);
        stage::camera_rays(frame, x0, y0, tw, th, 0, *rays);
        stage::hit(view, o.object, *rays, *hits);
    }
};

void expect_near3(const float (*got)[kGridSize], int l, D3 want, double tol, const char* what) {
    EXPECT_NEAR(got[0][l], want.x, tol) << what << " x, lane " << l;
    EXPECT_NEAR(got[1][l], want.y, tol) << what << " y, lane " << l;
    EXPECT_NEAR(got[2][l], want.z, tol) << what << " z, lane " << l;
}

}  // namespace

TEST(PipelineStages, CameraRaysAreTheClosedFormOnEveryTarget) {
    RenderOptions o;
    o.width = 64;
    o.height = 48;
    test::on_every_target([&] {
        const HandCamera cam(o);
        Grid g(o, 16, 32, 16, 16);
        ASSERT_EQ(g.rays->lanes, 256);
        for (int l : {0, 7, 100, 255}) {
            const double fx = 16 + l % 16 + 0.5, fy = 32 + l / 16 + 0.5;  // one sample: the centre
            EXPECT_FLOAT_EQ(g.rays->film_x[l], fx);
            EXPECT_FLOAT_EQ(g.rays->film_y[l], fy);
            expect_near3(g.rays->d, l, cam.ray(fx, fy), 1e-6, "direction");
        }
    });
}

TEST(PipelineStages, SphereHitsAreTheClosedFormOnEveryTarget) {
    RenderOptions o;
    o.width = o.height = 32;
    o.object = Object::Sphere;
    test::on_every_target([&] {
        const HandCamera cam(o);
        Grid g(o, 8, 8, 16, 16);  // the middle of the frame: the sphere covers it
        int checked = 0;
        for (int l = 0; l < 256; ++l) {
            const double fx = 8 + l % 16 + 0.5, fy = 8 + l / 16 + 0.5;
            const D3 d = cam.ray(fx, fy);
            // |pos + t d| = 1, the nearer root.
            const double b = dot(cam.pos, d), c = dot(cam.pos, cam.pos) - 1, disc = b * b - c;
            ASSERT_EQ(g.hits->mask[l] != 0, disc > 1e-4) << "lane " << l;
            if (disc <= 1e-4) continue;
            const D3 pw = cam.pos + d * (-b - std::sqrt(disc));
            // Object space: world (x, y, z) is (x, -z, y); u the longitude over 2pi, v the latitude.
            const D3 po{pw.x, -pw.z, pw.y};
            const double theta = std::asin(po.z), phi = std::atan2(po.y, po.x) + (po.y < 0 ? 2 * M_PI : 0);
            EXPECT_NEAR(g.hits->u[l], phi / (2 * M_PI), 1e-6) << "lane " << l;
            EXPECT_NEAR(g.hits->v[l], (theta + M_PI / 2) / M_PI, 1e-6) << "lane " << l;
            expect_near3(g.hits->P, l, cam.to_camera(pw - cam.pos), 5e-6, "P");  // a few float ulps of |P| ~ 4
            expect_near3(g.hits->N, l, cam.to_camera(pw), 2e-6, "N");
            expect_near3(g.hits->Ng, l, cam.to_camera(pw), 2e-6, "Ng");
            // dP/du = 2pi (-cos theta sin phi, cos theta cos phi, 0), dP/dv = pi (-sin theta cos phi,
            // -sin theta sin phi, cos theta), in object space; back to the world: (x, y, z) -> (x, z, -y).
            const D3 du_o{-std::cos(theta) * std::sin(phi) * 2 * M_PI, std::cos(theta) * std::cos(phi) * 2 * M_PI, 0};
            const D3 dv_o{-std::sin(theta) * std::cos(phi) * M_PI, -std::sin(theta) * std::sin(phi) * M_PI, std::cos(theta) * M_PI};
            expect_near3(g.hits->dPdu, l, cam.to_camera({du_o.x, du_o.z, -du_o.y}), 2e-5, "dPdu");
            expect_near3(g.hits->dPdv, l, cam.to_camera({dv_o.x, dv_o.z, -dv_o.y}), 2e-5, "dPdv");
            ++checked;
        }
        EXPECT_GT(checked, 150);
    });
}

TEST(PipelineStages, ReusedHitsGiveWhatAFreshGridGivesAfterEmptyFullAndPartialGrids) {
    // The hit stage writes an empty grid's zeros once per run of empty grids (Hits::zeroed) and
    // skips the masking on a grid whose every lane hits: one Hits reused through grids that
    // miss, hit everywhere, hit in part, and miss again (a smaller grid, then a larger one) must
    // hold what a fresh Hits holds after each, bit for bit, with every miss zero.
    RenderOptions o;
    o.width = o.height = 128;
    o.object = Object::Sphere;
    struct Window {
        int x0, y0, tw, th;
        const char* what;
    };
    // How many of a window's rays meet the sphere, by the camera in double.
    const HandCamera cam(o);
    const auto met = [&](int x0, int y0, int tw, int th) {
        int m = 0;
        for (int l = 0; l < tw * th; ++l) {
            const D3 d = cam.ray(x0 + l % tw + 0.5, y0 + l / tw + 0.5);
            const double b = dot(cam.pos, d), disc = b * b - (dot(cam.pos, cam.pos) - 1);
            m += disc > 0 ? 1 : 0;
        }
        return m;
    };
    // A tile along the middle row that the outline crosses.
    int edge = -1;
    for (int x0 = 0; x0 < 64 && edge < 0; x0 += 4)
        if (const int m = met(x0, 56, 16, 16); m > 16 && m < 240) edge = x0;
    ASSERT_GE(edge, 0);
    const Window windows[] = {{0, 0, 16, 16, "empty corner"},      {56, 56, 16, 16, "full centre"},
                              {0, 0, 8, 4, "small empty"},         {0, 0, 16, 16, "empty again"},
                              {edge, 56, 16, 16, "partial edge"},  {112, 112, 16, 16, "empty last"},
                              {56, 56, 16, 16, "full again"}};
    for (const Window& w : windows) {
        const int m = met(w.x0, w.y0, w.tw, w.th);
        const std::string what = w.what;
        if (what.find("empty") != std::string::npos) {
            ASSERT_EQ(m, 0) << what;
        } else if (what.find("full") != std::string::npos) {
            ASSERT_EQ(m, w.tw * w.th) << what;
        }
    }
    const stage::View view = stage::make_view(o);
    const stage::RayFrame frame(o, view);
    test::on_every_target([&] {
        auto reused = std::make_unique<stage::Hits>();
        auto rays = std::make_unique<stage::Rays>();
        for (const Window& w : windows) {
            SCOPED_TRACE(w.what);
            stage::camera_rays(frame, w.x0, w.y0, w.tw, w.th, 0, *rays);
            stage::hit(view, o.object, *rays, *reused);
            const Grid fresh(o, w.x0, w.y0, w.tw, w.th);
            const stage::Hits& f = *fresh.hits;
            const int n = w.tw * w.th;
            EXPECT_EQ(reused->any, f.any);
            for (int l = 0; l < n; ++l) {
                ASSERT_EQ(reused->mask[l], f.mask[l]) << "lane " << l;
                const bool in = f.mask[l] != 0;
                for (int c = 0; c < 3; ++c)
                    for (const auto& [got, want] : {std::pair{reused->P, f.P}, {reused->N, f.N}, {reused->Ng, f.Ng},
                                                    {reused->dPdu, f.dPdu}, {reused->dPdv, f.dPdv}}) {
                        ASSERT_EQ(std::bit_cast<uint32_t>(got[c][l]), std::bit_cast<uint32_t>(want[c][l])) << "lane " << l;
                        if (!in) {
                            ASSERT_EQ(got[c][l], 0.0f) << "lane " << l;
                        }
                    }
                ASSERT_EQ(std::bit_cast<uint32_t>(reused->u[l]), std::bit_cast<uint32_t>(f.u[l])) << "lane " << l;
                ASSERT_EQ(std::bit_cast<uint32_t>(reused->v[l]), std::bit_cast<uint32_t>(f.v[l])) << "lane " << l;
                if (!in) {
                    ASSERT_TRUE(reused->u[l] == 0.0f && reused->v[l] == 0.0f) << "lane " << l;
                }
            }
        }
    });
}

TEST(PipelineStages, PartsWorkedOutLaterHaveTheBitsOfPartsWorkedOutAtOnce) {
    // The hit stage's parts (u and v, the normals, the tangents, the footprint) worked out in any
    // order and any grouping, later than the hit, give the bits that all of them at once give,
    // zeros at the misses included; a grid has exactly the parts asked of it (the footprint
    // bringing the normals and tangents it reads), and an empty grid has every global (zeros)
    // and, asked for it, the footprint of those zeros.
    const unsigned orders[][4] = {{0, stage::kPartFootprint, stage::kPartUV, 0},
                                  {stage::kPartTangents, stage::kPartUV, stage::kPartNormals, stage::kPartFootprint},
                                  {stage::kPartUV, stage::kPartNormals | stage::kPartFootprint, 0, 0}};
    for (const Object object : {Object::Plane, Object::Sphere, Object::SpherePlane}) {
        RenderOptions o;
        o.width = o.height = 64;
        o.object = object;
        o.camera.position[0] = 0.7f;  // off-axis, so that no part is the same at every lane
        o.camera.position[1] = object == Object::SpherePlane ? 1.5f : 0.3f;
        o.camera.fov = 70;  // wide, so that the frame's corners miss the plane and the sphere
        const stage::View view = stage::make_view(o);
        const stage::RayFrame frame(o, view);
        test::on_every_target([&] {
            SCOPED_TRACE("object " + std::to_string(static_cast<int>(object)));
            auto rays = std::make_unique<stage::Rays>();
            auto all = std::make_unique<stage::Hits>();
            auto later = std::make_unique<stage::Hits>();
            int partial = 0, empty = 0;
            for (int y0 = 0; y0 < 64; y0 += 16)
                for (int x0 = 0; x0 < 64; x0 += 16)
                    for (const auto& order : orders) {
                        stage::camera_rays(frame, x0, y0, 16, 16, 0, *rays);
                        stage::hit(view, object, *rays, *all, stage::kPartsBeyondFootprint);
                        stage::complete(view, *rays, 0.01f, -0.01f, stage::kPartFootprint, *all);
                        stage::hit(view, object, *rays, *later, order[0]);
                        const unsigned first = all->any ? order[0] : stage::kPartsBeyondFootprint;
                        if (!all->any) {
                            ++empty;
                            EXPECT_FALSE(later->any);
                        }
                        EXPECT_EQ(later->have, first);
                        unsigned want = first;
                        for (int k = 1; k < 4; ++k) {
                            stage::complete(view, *rays, 0.01f, -0.01f, order[k], *later);
                            want |= order[k];
                            if (want & stage::kPartFootprint) want |= stage::kPartNormals | stage::kPartTangents;
                            EXPECT_EQ(later->have, want);
                        }
                        ASSERT_EQ(later->have, stage::kAllParts);
                        int met = 0;
                        for (int l = 0; l < 256; ++l) {
                            ASSERT_EQ(later->mask[l], all->mask[l]) << "lane " << l;
                            met += all->mask[l];
                            // The globals are zeros at a miss; the footprint is whatever its formula makes of them.
                            const auto same = [&](const float* got, const float* want_bits, const char* what, bool global = true) {
                                ASSERT_EQ(std::bit_cast<uint32_t>(got[l]), std::bit_cast<uint32_t>(want_bits[l])) << what << ", lane " << l;
                                if (global && !all->mask[l]) {
                                    ASSERT_EQ(got[l], 0.0f) << what << ", a miss, lane " << l;
                                }
                            };
                            for (int c = 0; c < 3; ++c) {
                                same(later->P[c], all->P[c], "P");
                                same(later->N[c], all->N[c], "N");
                                same(later->Ng[c], all->Ng[c], "Ng");
                                same(later->dPdu[c], all->dPdu[c], "dPdu");
                                same(later->dPdv[c], all->dPdv[c], "dPdv");
                            }
                            same(later->u, all->u, "u");
                            same(later->v, all->v, "v");
                            for (int k = 0; k < 6; ++k) same(later->foot[k], all->foot[k], "foot", false);
                            same(later->du, all->du, "du", false);
                            same(later->dv, all->dv, "dv", false);
                        }
                        partial += met > 0 && met < 256 ? 1 : 0;
                    }
            EXPECT_GT(partial, 0) << "some grid met the object in part";
            if (object != Object::SpherePlane) {
                EXPECT_GT(empty, 0) << "some grid met nothing";
            }
        });
    }
}

TEST(PipelineStages, SquareHitsAreTheClosedFormOnEveryTarget) {
    RenderOptions o;
    o.width = o.height = 32;
    o.object = Object::Plane;
    o.camera.position[0] = 0.5f;  // off-axis, so the square is seen at an angle
    test::on_every_target([&] {
        const HandCamera cam(o);
        for (auto [x0, y0] : {std::pair{0, 0}, std::pair{16, 16}}) {
            Grid g(o, x0, y0, 16, 16);
            for (int l = 0; l < 256; ++l) {
                const double fx = x0 + l % 16 + 0.5, fy = y0 + l / 16 + 0.5;
                const D3 d = cam.ray(fx, fy);
                const D3 pw = cam.pos + d * (-cam.pos.z / d.z);  // the plane z = 0
                const bool in = std::fabs(pw.x) < 1 - 1e-4 && std::fabs(pw.y) < 1 - 1e-4;
                if (!in && (std::fabs(pw.x) < 1 + 1e-4 && std::fabs(pw.y) < 1 + 1e-4)) continue;  // on the edge
                ASSERT_EQ(g.hits->mask[l] != 0, in) << "lane " << l;
                if (!in) {
                    EXPECT_EQ(g.hits->P[2][l], 0.0f) << "a miss has zeros";
                    continue;
                }
                EXPECT_NEAR(g.hits->u[l], (pw.x + 1) / 2, 1e-6);
                EXPECT_NEAR(g.hits->v[l], (1 - pw.y) / 2, 1e-6);
                expect_near3(g.hits->P, l, cam.to_camera(pw - cam.pos), 5e-6, "P");  // a few float ulps of |P| ~ 4
                expect_near3(g.hits->N, l, cam.to_camera({0, 0, -1}), 1e-6, "N");
                expect_near3(g.hits->dPdu, l, cam.to_camera({2, 0, 0}), 1e-6, "dPdu");
                expect_near3(g.hits->dPdv, l, cam.to_camera({0, -2, 0}), 1e-6, "dPdv");
            }
        }
    });
}

TEST(PipelineStages, GaussianWeightsAreTheFormula) {
    // exp(-2 d^2) - exp(-2 * 1.5^2) within 1.5 pixels, none beyond; the table (no jitter) and the
    // per-lane weights (jitter) agree with it.
    RenderOptions o;
    o.width = o.height = 40;
    for (bool jitter : {false, true}) {
        o.spp = 4;
        o.jitter = jitter;
        const stage::View view = stage::make_view(o);
        const stage::RayFrame frame(o, view);
        const stage::GaussianWeights weights(frame, o.spp);
        EXPECT_EQ(weights.tabled(), !jitter);
        auto rays = std::make_unique<stage::Rays>();
        for (int sample = 0; sample < o.spp; ++sample) {
            stage::camera_rays(frame, 8, 8, 16, 16, sample, *rays);
            for (int l : {0, 17, 255}) {
                const int px = 8 + l % 16, py = 8 + l / 16;
                float scratch[25];
                const float* w = weights.at(*rays, sample, px, py, l, scratch);
                for (int oy = -2; oy <= 2; ++oy)
                    for (int ox = -2; ox <= 2; ++ox) {
                        const double dx = rays->film_x[l] - (px + ox + 0.5), dy = rays->film_y[l] - (py + oy + 0.5);
                        const double d2 = dx * dx + dy * dy;
                        const float got = w[(oy + 2) * 5 + ox + 2];
                        if (d2 >= 2.25 + 1e-6) {
                            EXPECT_EQ(got, -1.0f) << "beyond the radius";
                        } else if (d2 < 2.25 - 1e-6) {
                            EXPECT_NEAR(got, std::exp(-2 * d2) - std::exp(-4.5), 1e-6);
                        }
                    }
            }
        }
    }
}

TEST(PipelineStages, FilmAveragesTheBoxAndNormalisesTheGaussian) {
    // Four samples of one tile by the box: the pixel is their mean. By the gaussian, one sample at
    // a pixel's centre: that pixel is the sample's colour (its own weight over itself).
    stage::Film film;
    film.begin(0, 0, 16, 16);
    auto s = std::make_unique<stage::Samples>();
    for (int k = 0; k < 4; ++k) {
        for (int l = 0; l < 256; ++l) {
            s->rgb[0][l] = static_cast<float>(k);
            s->rgb[1][l] = 1.0f;
            s->rgb[2][l] = static_cast<float>(l);
            s->alpha[l] = k < 2 ? 1.0f : 0.0f;
        }
        stage::accumulate_box(256, *s, nullptr, film);
    }
    Image out;
    out.width = out.height = 16;
    out.rgb.assign(16 * 16 * 3, -1.0f);
    out.alpha.assign(16 * 16, -1.0f);
    stage::write_tile(film, Filter::Box, 4, stage::Vec3(0.0f), out);
    EXPECT_FLOAT_EQ(out.rgb[3 * 37], 1.5f);  // (0 + 1 + 2 + 3) / 4
    EXPECT_FLOAT_EQ(out.rgb[3 * 37 + 1], 1.0f);
    EXPECT_FLOAT_EQ(out.rgb[3 * 37 + 2], 37.0f);
    EXPECT_FLOAT_EQ(out.alpha[37], 0.5f);

    RenderOptions o;
    o.width = o.height = 16;
    o.spp = 1;
    o.filter = Filter::Gaussian;
    const stage::View view = stage::make_view(o);
    const stage::RayFrame frame(o, view);
    const stage::GaussianWeights weights(frame, 1);
    auto rays = std::make_unique<stage::Rays>();
    stage::camera_rays(frame, 0, 0, 16, 16, 0, *rays);
    film.begin(2, 2, 12, 12);
    for (int l = 0; l < 256; ++l) s->rgb[0][l] = s->rgb[1][l] = s->rgb[2][l] = s->alpha[l] = 0.0f;
    s->rgb[0][8 * 16 + 8] = 2.0f;  // pixel (8, 8) alone is red
    stage::accumulate_gaussian(weights, *rays, 0, 0, 0, 16, 256, *s, nullptr, film);
    out.rgb.assign(16 * 16 * 3, -1.0f);
    out.alpha.assign(16 * 16, -1.0f);
    stage::write_tile(film, Filter::Gaussian, 1, stage::Vec3(0.0f), out);
    // Around (8, 8) every neighbour within the radius weighs exp(-2 d^2) - exp(-4.5).
    const double tail = std::exp(-4.5), w0 = 1 - tail, w1 = std::exp(-2.0) - tail, w2 = std::exp(-4.0) - tail;
    const double sum = w0 + 4 * w1 + 4 * w2;  // the pixel's own, its 4 edge and 4 corner neighbours
    EXPECT_NEAR(out.rgb[3 * (8 * 16 + 8)], 2.0 * w0 / sum, 1e-6);
    const double sum_right = w0 + 4 * w1 + 4 * w2;  // (9, 8) sees the same pattern of samples
    EXPECT_NEAR(out.rgb[3 * (8 * 16 + 9)], 2.0 * w1 / sum_right, 1e-6);
    EXPECT_NEAR(out.rgb[3 * (8 * 16 + 10)], 0.0, 1e-6) << "two pixels away is beyond the radius";
    EXPECT_EQ(out.rgb[0], -1.0f) << "the apron is not written";
}

TEST(PipelineStages, ABlockProvedToMissTheSphereHasNoRayThatMeetsIt) {
    // Every block of pixels that block_misses_sphere clears, under several cameras, aspects and
    // block sizes (the box's 16x16 tiles and the gaussian's 16x16 grids around 12x12 cores), has
    // no lane of any jittered sample that the hit stage finds on the sphere. And the bound is not
    // idle: at ordinary fields of view it clears most of the blocks that no ray meets (all but
    // those near the outline).
    struct Case {
        int width, height;
        float pos[3], look[3], fov;
    };
    const Case cases[] = {{256, 256, {0, 0, -4.7f}, {0, 0, 0}, 30},
                          {240, 120, {0, 0, -4.7f}, {0, 0, 0}, 30},
                          {90, 200, {2, 1, -3}, {0.3f, 0, 0}, 60},
                          {128, 128, {0, 0, -1.4f}, {0, 0, 0}, 100},
                          {200, 200, {0, 6, -9}, {1.5f, 0, 0}, 20}};
    int cleared_somewhere = 0;
    for (const Case& c : cases) {
        RenderOptions o;
        o.width = c.width;
        o.height = c.height;
        o.spp = 4;
        o.jitter = true;
        std::copy(c.pos, c.pos + 3, o.camera.position);
        std::copy(c.look, c.look + 3, o.camera.look_at);
        o.camera.fov = c.fov;
        const stage::View view = stage::make_view(o);
        const stage::RayFrame frame(o, view);
        auto rays = std::make_unique<stage::Rays>();
        auto hits = std::make_unique<stage::Hits>();
        for (const int step : {16, 12}) {
            const int reach = step == 12 ? 2 : 0;  // the gaussian's apron
            int empty = 0, cleared = 0;
            for (int by = 0; by < o.height; by += step)
                for (int bx = 0; bx < o.width; bx += step) {
                    const int x0 = std::max(0, bx - reach), y0 = std::max(0, by - reach);
                    const int tw = std::min(o.width, bx + step + reach) - x0, th = std::min(o.height, by + step + reach) - y0;
                    const bool proved = stage::block_misses_sphere(frame, view.pos, x0, y0, tw, th);
                    bool any = false;
                    for (int sample = 0; sample < o.spp; ++sample) {
                        stage::camera_rays(frame, x0, y0, tw, th, sample, *rays);
                        stage::hit(view, Object::Sphere, *rays, *hits);
                        any = any || hits->any;
                    }
                    ASSERT_FALSE(proved && any) << c.width << "x" << c.height << " block at " << x0 << ", " << y0;
                    empty += any ? 0 : 1;
                    cleared += proved ? 1 : 0;
                }
            // (At a 100-degree field a block spans 20 degrees, and a cone round it is loose.)
            if (c.fov <= 60) {
                EXPECT_GE(cleared, empty * 7 / 10) << c.width << "x" << c.height << " step " << step << ": " << empty << " empty";
            }
            cleared_somewhere += cleared;
        }
    }
    EXPECT_GT(cleared_somewhere, 100);
    // From inside the sphere every ray meets it, and nothing is cleared.
    RenderOptions inside;
    inside.camera.position[2] = -0.5f;
    const stage::View view = stage::make_view(inside);
    const stage::RayFrame frame(inside, view);
    for (int y0 = 0; y0 < inside.height; y0 += 16)
        for (int x0 = 0; x0 < inside.width; x0 += 16) ASSERT_FALSE(stage::block_misses_sphere(frame, view.pos, x0, y0, 16, 16));
}

TEST(PipelineStages, AtThePoleTheSphereTangentsStayFiniteAndTheClosedForm) {
    // The camera over the pole (world +y, object +z), the frame odd so that the middle pixel's ray
    // is the axis itself: there x = y = 0 and phi = atan(0, 0) = 0, so cos theta = 0, dPdu = 0 and
    // dPdv = pi (-1, 0, 0) in object space; around it the closed form, as above, where dPdu is small.
    RenderOptions o;
    o.width = o.height = 33;
    o.object = Object::Sphere;
    o.camera.position[0] = 0;
    o.camera.position[1] = 4.7f;
    o.camera.position[2] = 0;
    const stage::View view = stage::make_view(o);
    const stage::RayFrame frame(o, view);
    test::on_every_target([&] {
        auto rays = std::make_unique<stage::Rays>();
        auto hits = std::make_unique<stage::Hits>();
        stage::camera_rays(frame, 8, 8, 16, 16, 0, *rays);
        stage::hit(view, Object::Sphere, *rays, *hits);
        stage::complete(view, *rays, 0.01f, -0.01f, stage::kPartFootprint, *hits);
        const int pole = (16 - 8) * 16 + (16 - 8);
        ASSERT_TRUE(hits->mask[pole]);
        // World (x, y, z) from object (x, y, z) is (x, z, -y); camera space from world by the view.
        D3 want_dv{-M_PI, 0, 0};
        const D3 dv_world{want_dv.x, want_dv.z, -want_dv.y};
        for (int c = 0; c < 3; ++c) EXPECT_EQ(hits->dPdu[c][pole], 0.0f) << c;
        double len2 = 0;
        for (int c = 0; c < 3; ++c) len2 += static_cast<double>(hits->dPdv[c][pole]) * hits->dPdv[c][pole];
        EXPECT_NEAR(std::sqrt(len2), M_PI, 1e-5);
        const D3 got_dv{hits->dPdv[0][pole], hits->dPdv[1][pole], hits->dPdv[2][pole]};
        const D3 cam_dv{dot(dv_world, D3{view.right.x, view.right.y, view.right.z}), dot(dv_world, D3{view.up.x, view.up.y, view.up.z}),
                        dot(dv_world, D3{view.forward.x, view.forward.y, view.forward.z})};
        EXPECT_NEAR(got_dv.x, cam_dv.x, 1e-5);
        EXPECT_NEAR(got_dv.y, cam_dv.y, 1e-5);
        EXPECT_NEAR(got_dv.z, cam_dv.z, 1e-5);
        EXPECT_EQ(hits->u[pole], 0.0f);
        for (int l = 0; l < 256; ++l) {
            ASSERT_TRUE(hits->mask[l]) << "lane " << l;
            for (int k = 0; k < 6; ++k) ASSERT_TRUE(std::isfinite(hits->foot[k][l])) << "lane " << l << " footprint " << k;
            // The closed form from the hit's own object-space point.
            const D3 P{hits->P[0][l], hits->P[1][l], hits->P[2][l]};
            const D3 to_world = D3{view.right.x, view.right.y, view.right.z} * P.x + D3{view.up.x, view.up.y, view.up.z} * P.y +
                                D3{view.forward.x, view.forward.y, view.forward.z} * P.z + D3{view.pos.x, view.pos.y, view.pos.z};
            const D3 po{to_world.x, -to_world.z, to_world.y};
            const double theta = std::asin(std::min(1.0, po.z)), phi = std::atan2(po.y, po.x);
            const D3 du_o{-std::cos(theta) * std::sin(phi) * 2 * M_PI, std::cos(theta) * std::cos(phi) * 2 * M_PI, 0};
            const D3 du_w{du_o.x, du_o.z, -du_o.y};
            const D3 du_c{dot(du_w, D3{view.right.x, view.right.y, view.right.z}), dot(du_w, D3{view.up.x, view.up.y, view.up.z}),
                          dot(du_w, D3{view.forward.x, view.forward.y, view.forward.z})};
            expect_near3(hits->dPdu, l, du_c, 2e-5, "dPdu");
        }
    });
}

TEST(PipelineStages, NormalizesShortFormHasItsBitsWhereverTheLengthIsOrdinary) {
    // lane::normalize_ordinary, which the ray and hit stages take for a grid whose every length
    // is ordinary, against lane::normalize (rsl::normalize's rules) and against double; and
    // ordinary_length refuses what only the long form handles (tiny, huge, zero, NaN, infinite).
    uint32_t state = 12345;
    const auto next = [&]() {
        state = state * 1664525u + 1013904223u;
        return state;
    };
    int ordinary = 0;
    for (int k = 0; k < 200000; ++k) {
        // Components of every magnitude and sign, from their bits.
        rsl::Vec3 v;
        for (int c = 0; c < 3; ++c) v[c] = std::bit_cast<float>(next());
        if (k % 2 == 0)
            for (int c = 0; c < 3; ++c) v[c] = std::ldexp(static_cast<float>(next() % 2000001) / 1e6f - 1.0f, k % 40 - 20);
        if (!render::stage::lane::ordinary_length(v)) continue;
        ++ordinary;
        const rsl::Vec3 a = render::stage::lane::normalize_ordinary(v), b = render::stage::lane::normalize(v);
        const double len = std::sqrt(static_cast<double>(v.x) * v.x + static_cast<double>(v.y) * v.y + static_cast<double>(v.z) * v.z);
        for (int c = 0; c < 3; ++c) {
            ASSERT_EQ(std::bit_cast<uint32_t>(a[c]), std::bit_cast<uint32_t>(b[c])) << k << " " << c;
            ASSERT_NEAR(a[c], v[c] / len, 4e-7) << k << " " << c;
        }
    }
    EXPECT_GT(ordinary, 90000);
    const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
    for (const rsl::Vec3& v : {rsl::Vec3(0.0f), rsl::Vec3(1e-30f, 0, 0), rsl::Vec3(3e19f, 3e19f, 0), rsl::Vec3(inf, 0, 0),
                               rsl::Vec3(nan, 1, 1), rsl::Vec3(1e-20f, 1e-20f, 1e-20f)})
        EXPECT_FALSE(render::stage::lane::ordinary_length(v)) << v.x << " " << v.y << " " << v.z;
}
