// The coverage stage (runtime/render/stages/coverage.h): each pixel's alpha is the fraction of it
// the object covers, checked against the square's edge at a sub-pixel place worked out by hand and
// against ray tests in double over each pixel (the sphere's silhouette, a tilted square); at 1, 4
// and 9 samples alike; the same bits on every SIMD target and thread count.
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "runtime/render/render.h"
#include "runtime/render/stages/coverage.h"
#include "runtime/simd.h"
#include "tests/render/render_util.h"
#include "tests/runtime/simd_test_util.h"

using namespace mortar;

namespace {

// Opaque white: a pixel's alpha is its coverage, its red cover + (1 - cover) background.
const char* kWhite = "surface white() { Oi = 1; Ci = 1; }";

render::Image render_white(const render::RenderOptions& opt) {
    render::ShaderInstance white = test::compile_text("white.sl", kWhite);
    render::RenderOptions o = opt;
    o.coverage = true;
    render::Image img;
    render::RenderStats stats;
    std::string error;
    EXPECT_TRUE(render::render(white, {}, o, img, stats, error)) << error;
    return img;
}

struct D3 {
    double x, y, z;
};
D3 operator-(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
D3 operator+(D3 a, D3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
D3 operator*(D3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dot(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
D3 cross(D3 a, D3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
D3 unit(D3 a) { return a * (1 / std::sqrt(dot(a, a))); }

// The fraction of pixel (px, py) whose rays meet the object, by n x n ray tests in double (the
// camera's frame as the renderer defines it: x right, y up, fov across the square image).
double covered(const render::RenderOptions& o, int px, int py, int n) {
    const D3 pos{o.camera.position[0], o.camera.position[1], o.camera.position[2]};
    const D3 at{o.camera.look_at[0], o.camera.look_at[1], o.camera.look_at[2]};
    const D3 forward = unit(at - pos), right = unit(cross(D3{0, 1, 0}, forward)), up = cross(forward, right);
    const double scale = std::tan(o.camera.fov * 0.5 * M_PI / 180.0);
    int hits = 0;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const double fx = px + (i + 0.5) / n, fy = py + (j + 0.5) / n;
            const D3 d = forward + right * ((2 * fx / o.width - 1) * scale) + up * ((1 - 2 * fy / o.height) * scale);
            bool hit = false;
            if (o.object == render::Object::Plane) {
                const double t = -pos.z / d.z;
                const D3 p = pos + d * t;
                hit = t > 0 && std::fabs(p.x) <= 1 && std::fabs(p.y) <= 1;
            } else {
                const double b = dot(pos, d), a = dot(d, d), c = dot(pos, pos) - 1;
                hit = b * b - a * c >= 0 && -b > 0;
            }
            hits += hit ? 1 : 0;
        }
    return static_cast<double>(hits) / (static_cast<double>(n) * n);
}

// Every pixel's alpha against the ray tests: a coarse 8 x 8 look, and n x n where an edge passes.
void expect_alpha_is_coverage(const render::RenderOptions& opt, int n, double tolerance, int min_partial) {
    render::Image img = render_white(opt);
    int partial = 0;
    double worst = 0;
    for (int y = 0; y < opt.height; ++y)
        for (int x = 0; x < opt.width; ++x) {
            const double alpha = img.alpha[static_cast<size_t>(y * opt.width + x)];
            double want = covered(opt, x, y, 8);
            const bool edge = (want > 0 && want < 1) || (alpha > 0 && alpha < 1);
            if (edge) {
                want = covered(opt, x, y, n);
                ++partial;
            }
            worst = std::max(worst, std::fabs(alpha - want));
            EXPECT_NEAR(alpha, want, edge ? tolerance : 0.0) << "pixel (" << x << ", " << y << ")";
            const double red = img.rgb[static_cast<size_t>(y * opt.width + x) * 3];
            EXPECT_NEAR(red, alpha + (1 - alpha) * opt.background[0], 1e-6) << "pixel (" << x << ", " << y << ")";
        }
    EXPECT_GE(partial, min_partial);
    ::testing::Test::RecordProperty("worst", std::to_string(worst));
}

}  // namespace

TEST(Coverage, TheSquaresEdgePixelsAreTheirCoveredFractions) {
    // The default camera, 4.7 in front of the square, fov 30: the edge x = 1 sits on the film at
    // (1 / (4.7 tan 15deg) + 1) / 2 * 64 = 57.4096...; the edge y = 1 at 64 - that = 6.5903...
    // Pixel 57 is covered left of the edge, row 6 below its edge; the corner pixel is both.
    const double edge = (1 / (4.7 * std::tan(15.0 * M_PI / 180.0)) + 1) / 2 * 64;
    const double across = edge - 57, down = 7 - (64 - edge);
    ASSERT_GT(across, 0.3);
    ASSERT_LT(across, 0.5);
    for (int spp : {1, 4, 9}) {
        SCOPED_TRACE(spp);
        render::RenderOptions opt;
        opt.width = opt.height = 64;
        opt.spp = spp;
        opt.object = render::Object::Plane;
        render::Image img = render_white(opt);
        const auto alpha = [&](int x, int y) { return img.alpha[static_cast<size_t>(y * 64 + x)]; };
        for (int y = 10; y < 54; y += 7) EXPECT_NEAR(alpha(57, y), across, 2e-5) << "row " << y;
        for (int x = 10; x < 54; x += 7) EXPECT_NEAR(alpha(x, 6), down, 2e-5) << "column " << x;
        EXPECT_NEAR(alpha(57, 6), across * down, 2e-5);
        EXPECT_NEAR(alpha(64 - 58, 32), across, 2e-5);  // the left edge, mirrored
        EXPECT_EQ(alpha(56, 32), 1.0f);
        EXPECT_EQ(alpha(58, 32), 0.0f);
        // The colour is the blend: cover white + (1 - cover) background.
        EXPECT_NEAR(img.rgb[(32 * 64 + 57) * 3 + 2], across + (1 - across) * opt.background[2], 2e-5);
    }
}

TEST(Coverage, ATiltedSquaresPixelsAreTheirCoveredFractions) {
    // Edges at every slope: against 256 x 256 ray tests per edge pixel (midpoint error under 1/256).
    for (int spp : {1, 4}) {
        SCOPED_TRACE(spp);
        render::RenderOptions opt;
        opt.width = opt.height = 48;
        opt.spp = spp;
        opt.object = render::Object::Plane;
        const float pos[3] = {1.9f, 1.3f, -3.6f};
        std::copy(pos, pos + 3, opt.camera.position);
        expect_alpha_is_coverage(opt, 256, 5e-3, 100);
    }
}

TEST(Coverage, TheSpheresOutlinePixelsAreTheirCoveredFractionsWithinHalfAPercent) {
    // The silhouette is taken as its tangent line across each cell: its curvature (a radius of
    // about 12 pixels here) leaves at most 0.5% of a pixel (0.19% measured).
    for (int spp : {1, 4}) {
        SCOPED_TRACE(spp);
        render::RenderOptions opt;
        opt.width = opt.height = 48;
        opt.spp = spp;
        opt.object = render::Object::Sphere;
        expect_alpha_is_coverage(opt, 256, 5e-3, 60);
    }
}

TEST(Coverage, BoxCoverageIsTheClippedArea) {
    // A unit box (half-widths 0.5) cut by x >= 0.2: 0.3 of it, centroid at x = 0.35.
    double c[2];
    const double vertical[1][3] = {{1, 0, -0.2}};
    EXPECT_NEAR(render::stage::box_coverage(vertical, 1, 0, 0, 0.5, 0.5, c), 0.3, 1e-12);
    EXPECT_NEAR(c[0], 0.35, 1e-12);
    EXPECT_NEAR(c[1], 0.0, 1e-12);
    // The diagonal x + y >= 0 halves it; x + y >= 0.5 leaves the corner triangle of area 1/8.
    const double r = 1 / std::sqrt(2.0);
    const double diagonal[1][3] = {{r, r, 0}}, corner[1][3] = {{r, r, -0.5 * r}};
    EXPECT_NEAR(render::stage::box_coverage(diagonal, 1, 0, 0, 0.5, 0.5, c), 0.5, 1e-12);
    EXPECT_NEAR(render::stage::box_coverage(corner, 1, 0, 0, 0.5, 0.5, c), 0.125, 1e-12);
    EXPECT_NEAR(c[0], 0.5 - 1.0 / 6, 1e-12);  // the triangle's centroid, a third of the way in
    // Two lines: the quadrant x >= 0, y >= 0 of a box centred at (1, 1) is a quarter.
    const double quadrant[2][3] = {{1, 0, -1}, {0, 1, -1}};
    EXPECT_NEAR(render::stage::box_coverage(quadrant, 2, 1, 1, 0.5, 0.5, c), 0.25, 1e-12);
    EXPECT_NEAR(c[0], 1.25, 1e-12);
}

TEST(Coverage, OutlinesAreTheSameBitsOnEveryTargetAndThreadCount) {
    test::TargetScope restore;
    for (render::Object object : {render::Object::Plane, render::Object::Sphere})
        for (int spp : {1, 4}) {
            render::RenderOptions opt;
            opt.width = 45;
            opt.height = 38;
            opt.spp = spp;
            opt.object = object;
            const float pos[3] = {1.2f, 0.7f, -4.1f};
            std::copy(pos, pos + 3, opt.camera.position);
            std::string error;
            ASSERT_TRUE(simd::use_target("scalar", error)) << error;
            const render::Image reference = render_white(opt);
            for (const std::string& target : simd::available_targets())
                for (int threads : {1, 3}) {
                    ASSERT_TRUE(simd::use_target(target, error)) << error;
                    opt.threads = threads;
                    const render::Image img = render_white(opt);
                    ASSERT_EQ(img.rgb.size(), reference.rgb.size());
                    EXPECT_EQ(std::memcmp(img.rgb.data(), reference.rgb.data(), img.rgb.size() * sizeof(float)), 0)
                        << target << ", " << threads << " threads";
                    EXPECT_EQ(std::memcmp(img.alpha.data(), reference.alpha.data(), img.alpha.size() * sizeof(float)), 0)
                        << target << ", " << threads << " threads";
                }
        }
}

TEST(Coverage, WithoutItAnEdgePixelIsAllOrNothing) {
    // RenderOptions::coverage off (the default): the pixel is covered when its centre's ray hits.
    render::RenderOptions opt;
    opt.width = opt.height = 64;
    opt.object = render::Object::Plane;
    render::ShaderInstance white = test::compile_text("white.sl", kWhite);
    render::Image img;
    render::RenderStats stats;
    std::string error;
    ASSERT_TRUE(render::render(white, {}, opt, img, stats, error)) << error;
    EXPECT_EQ(img.alpha[32 * 64 + 57], 0.0f);  // its centre, 57.5, is right of 57.41: it misses
    EXPECT_EQ(img.alpha[32 * 64 + 6], 0.0f);   // and 6.5 is left of the left edge, 6.59
    EXPECT_EQ(img.alpha[32 * 64 + 7], 1.0f);
}
