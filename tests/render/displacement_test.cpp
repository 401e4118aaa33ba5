// Displacement shaders in the renderer: they run on each grid before the surface, the surface and
// the lights see the P and N they leave, Ng and the silhouette stay the object's (rays hit the
// undisplaced surface, so displacement acts as bump mapping), and brickbump sinks only the mortar.
#include <cmath>

#include <gtest/gtest.h>

#include "compiler/frontend.h"
#include "runtime/render/render.h"
#include "tests/render/render_util.h"

using namespace mortar;
using mortar::test::compile_file;
using mortar::test::compile_text;

namespace {

const std::string kShaders = std::string(MORTAR_SOURCE_DIR) + "/shaders/";

bool render_with(const render::ShaderInstance& surface, const render::ShaderInstance* displacement,
                 const std::vector<render::ShaderInstance>& lights, render::RenderOptions opt, render::Image& img) {
    opt.displacement = displacement;
    render::RenderStats stats;
    std::string err;
    bool ok = render::render(surface, lights, opt, img, stats, err);
    EXPECT_TRUE(ok) << err;
    return ok;
}

const float* pixel(const render::Image& img, int x, int y) {
    return &img.rgb[static_cast<size_t>((y * img.width + x) * 3)];
}

}  // namespace

TEST(Displacement, TheSurfaceSeesTheMovedPointAtTheUndisplacedHit) {
    // The plane z = 0 faces the camera with N = (0, 0, -1) in object space. Moving P by 0.25 along
    // the unit normal puts it at object z = -0.25, above the very (x, y) the ray hit.
    auto lift = compile_text("lift.sl", "displacement lift(float d = 0.25) { P += normalize(N) * d; }");
    auto show = compile_text("show.sl", "surface show() { Ci = color(transform(\"object\", P)); }");
    render::RenderOptions opt;
    opt.width = opt.height = 33;
    opt.object = render::Object::Plane;
    render::Image flat, lifted;
    ASSERT_TRUE(render_with(show, nullptr, {}, opt, flat));
    ASSERT_TRUE(render_with(show, &lift, {}, opt, lifted));
    // The camera at (0, 0, -4.7) looks along +z; pixel (x, y)'s centre ray meets z = 0 at
    // 4.7 * (cx, cy) with cx, cy the ray's slopes (30 degrees across the image).
    const float tan_half = std::tan(15.0f * 3.14159265358979f / 180.0f);
    for (int y = 0; y < 33; y += 4)
        for (int x = 0; x < 33; x += 4) {
            float cx = (2 * (static_cast<float>(x) + 0.5f) / 33 - 1) * tan_half;
            float cy = (1 - 2 * (static_cast<float>(y) + 0.5f) / 33) * tan_half;
            if (std::fabs(4.7f * cx) > 0.99f || std::fabs(4.7f * cy) > 0.99f) continue;  // off the plane
            const float* f = pixel(flat, x, y);
            const float* l = pixel(lifted, x, y);
            EXPECT_NEAR(f[0], 4.7f * cx, 1e-4f) << x << "," << y;
            EXPECT_NEAR(f[1], 4.7f * cy, 1e-4f) << x << "," << y;
            EXPECT_NEAR(f[2], 0.0f, 1e-5f);
            EXPECT_NEAR(l[0], f[0], 1e-5f);
            EXPECT_NEAR(l[1], f[1], 1e-5f);
            EXPECT_NEAR(l[2], -0.25f, 1e-5f);
        }
}

TEST(Displacement, LightsSeeTheDisplacedPoint) {
    // A point light at world (0, 0, -2) of intensity 4 over the plane's centre: matte gives
    // Kd * intensity / distance^2 * (N . L) = 4 / 2^2 = 1 there; lifted by 0.5 toward the light,
    // the point is 1.5 away: 4 / 2.25.
    auto lift = compile_text("lift.sl", "displacement lift(float d = 0.5) { P += normalize(N) * d; }");
    auto matte = compile_file(kShaders + "matte.sl");
    auto lamp = compile_file(kShaders + "pointlight.sl");
    lamp.params = {{"intensity", {4.0f}}, {"from", {0.0f, 0.0f, -2.0f}}};
    matte.params = {{"Ka", {0.0f}}};
    render::RenderOptions opt;
    opt.width = opt.height = 33;  // an odd size puts a pixel centre on the axis
    opt.object = render::Object::Plane;
    render::Image flat, lifted;
    ASSERT_TRUE(render_with(matte, nullptr, {lamp}, opt, flat));
    ASSERT_TRUE(render_with(matte, &lift, {lamp}, opt, lifted));
    EXPECT_NEAR(pixel(flat, 16, 16)[0], 1.0f, 1e-4f);
    EXPECT_NEAR(pixel(lifted, 16, 16)[0], 4.0f / 2.25f, 1e-4f);
}

TEST(Displacement, NgAndTheSilhouetteStayTheObjects) {
    // Flipping N and pushing P out by half the radius changes neither which pixels the sphere
    // covers nor Ng: N . Ng comes out -1 at every hit.
    auto flip = compile_text("flip.sl", "displacement flip() { P += N * 0.5; N = -N; }");
    auto show = compile_text("show.sl", "surface show() { Ci = normalize(N) . normalize(Ng); }");
    render::RenderOptions opt;
    opt.width = opt.height = 48;
    opt.background[0] = opt.background[1] = opt.background[2] = -5;  // marks a miss
    render::Image plain, flipped;
    ASSERT_TRUE(render_with(show, nullptr, {}, opt, plain));
    ASSERT_TRUE(render_with(show, &flip, {}, opt, flipped));
    int hits = 0;
    for (size_t p = 0; p < plain.rgb.size(); p += 3) {
        ASSERT_EQ(plain.rgb[p] == -5, flipped.rgb[p] == -5) << "pixel " << p / 3;
        if (plain.rgb[p] == -5) continue;
        ++hits;
        EXPECT_NEAR(plain.rgb[p], 1.0f, 1e-4f);
        EXPECT_NEAR(flipped.rgb[p], -1.0f, 1e-4f);
    }
    EXPECT_GT(hits, 48 * 48 / 3);
}

TEST(Displacement, BrickbumpSinksTheMortarOnlyAndTiltsTheNormalAtTheBrickEdges) {
    // On the plane s = (x + 1) / 2 and t = (1 - y) / 2 (object space), and brickbump's joints are
    // brick.sl's: the mortar takes MWF = 0.005 / 0.26 of each brick-and-joint period in s at either
    // end, MHF = 0.005 / 0.09 in t, alternate rows shifted by half a brick. Points well inside a
    // brick keep P and N; points in the middle of a joint sink by `depth` (away from the camera:
    // object z = +depth).
    auto bump = compile_file(kShaders + "brickbump.sl");
    bump.params = {{"depth", {0.02f}}};
    auto show = compile_text("show.sl",
                             "surface show() { Ci = color(zcomp(transform(\"object\", P)), normalize(N) . normalize(Ng), 0); }");
    render::RenderOptions opt;
    opt.width = opt.height = 400;
    opt.object = render::Object::Plane;
    opt.camera.fov = 24;  // the plane [-1, 1]^2 fills the frame
    render::Image img;
    ASSERT_TRUE(render_with(show, &bump, {}, opt, img));
    const double mwf = 0.005 / 0.26, mhf = 0.005 / 0.09;
    int inside = 0, joint = 0, tilted = 0;
    for (int y = 0; y < 400; ++y)
        for (int x = 0; x < 400; ++x) {
            const float* p = pixel(img, x, y);
            // Where the ray hit: object x and y are the pixel's values of an undisplaced render;
            // recover s and t from the image plane instead (the camera looks straight at it).
            const double tan_half = std::tan(12.0 * 3.14159265358979 / 180.0);
            double cx = (2 * (x + 0.5) / 400 - 1) * tan_half, cy = (1 - 2 * (y + 0.5) / 400) * tan_half;
            double ox = 4.7 * cx, oy = 4.7 * cy;
            if (std::fabs(ox) > 1 || std::fabs(oy) > 1) continue;
            double s = (ox + 1) / 2, t = (1 - oy) / 2;
            double ss = s / 0.26, tt = t / 0.09;
            if (std::fmod(tt * 0.5, 1.0) > 0.5) ss += 0.5;
            ss -= std::floor(ss);
            tt -= std::floor(tt);
            bool brick = ss > 3 * mwf && ss < 1 - 3 * mwf && tt > 3 * mhf && tt < 1 - 3 * mhf;
            bool mortar = ss < 0.3 * mwf || ss > 1 - 0.3 * mwf || tt < 0.3 * mhf || tt > 1 - 0.3 * mhf;
            // Between the two ranges lie the bevels, where neither is asserted.
            if (brick) {
                ++inside;
                EXPECT_NEAR(p[0], 0.0f, 1e-6f) << x << "," << y;
                EXPECT_NEAR(p[1], 1.0f, 1e-4f) << x << "," << y;
            } else if (mortar) {
                ++joint;
                EXPECT_NEAR(p[0], 0.02f, 1e-5f) << x << "," << y;
            }
            tilted += p[1] < 0.99f;
        }
    EXPECT_GT(inside, 400 * 400 / 2);
    EXPECT_GT(joint, 100);
    EXPECT_GT(tilted, 100);  // the bevels: calculatenormal follows the displaced P
}

TEST(Displacement, TheSurfaceReadsTheDisplacementsOutputParameters) {
    // RI 3.2 15.8: displacement("name", v) gives the surface an output parameter of the
    // displacement shader that ran on the same points; with none bound it returns 0 and leaves v.
    auto mark = compile_text("mark.sl", "displacement mark(output varying float height = 0) { height = 0.25 + u; }");
    auto read = compile_text("read.sl",
                             "surface read() { float h = -1; float ok = displacement(\"height\", h); Ci = color(h, ok, u); }");
    render::RenderOptions opt;
    opt.width = opt.height = 16;
    opt.object = render::Object::Plane;
    opt.camera.fov = 20;  // the plane fills the frame
    render::Image with, without;
    ASSERT_TRUE(render_with(read, &mark, {}, opt, with));
    ASSERT_TRUE(render_with(read, nullptr, {}, opt, without));
    for (int y = 0; y < 16; y += 3)
        for (int x = 0; x < 16; x += 3) {
            const float* p = pixel(with, x, y);
            EXPECT_FLOAT_EQ(p[0], 0.25f + p[2]) << x << "," << y;
            EXPECT_EQ(p[1], 1.0f);
            EXPECT_EQ(pixel(without, x, y)[0], -1.0f);
            EXPECT_EQ(pixel(without, x, y)[1], 0.0f);
        }
}
