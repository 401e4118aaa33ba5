// The camera's screen, NDC and raster spaces against the projection worked out by hand, and the
// atmosphere and imager stages against the standard shaders' formulas (RI 3.2 Appendix A) with
// distances from an independent ray-sphere intersection.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "runtime/camera_spaces.h"
#include "runtime/grid.h"
#include "runtime/render/render.h"
#include "runtime/render/stages.h"
#include "runtime/rsl_math.h"
#include "tests/render/render_util.h"

using namespace mortar;

namespace {

const std::string kShaders = std::string(MORTAR_SOURCE_DIR) + "/shaders/";
constexpr double kPi = 3.14159265358979323846;
// The renderer's clipping planes (ShadingServices::clipping's defaults), which depth() uses too.
constexpr double kNear = 0.1, kFar = 1000.0;

render::Image render_image(const render::ShaderInstance& surface, const render::RenderOptions& opt,
                           const std::vector<render::ShaderInstance>& lights = {}, render::RenderStats* out_stats = nullptr) {
    render::Image img;
    render::RenderStats stats;
    std::string error;
    EXPECT_TRUE(render::render(surface, lights, opt, img, stats, error)) << error;
    EXPECT_EQ(stats.nonfinite_samples, 0u);
    if (out_stats) *out_stats = stats;
    return img;
}

const float* pixel(const render::Image& img, int x, int y) {
    return &img.rgb[(static_cast<size_t>(y) * static_cast<size_t>(img.width) + static_cast<size_t>(x)) * 3];
}

// The default camera (at (0, 0, -4.7) looking at the unit sphere at the origin, 30 degrees across the
// shorter side): the distance along pixel (x, y)'s central ray to the sphere, or -1 if it misses.
// Camera space shares the world's axes here, so the hit's camera z is the distance times the ray's z.
double sphere_distance(int x, int y, int w, int h, double* camera_z = nullptr) {
    const double t = std::tan(15.0 * kPi / 180.0), aspect = static_cast<double>(w) / h;
    double cx = (2 * (x + 0.5) / w - 1) * t * (aspect >= 1 ? aspect : 1);
    double cy = (1 - 2 * (y + 0.5) / h) * t / (aspect >= 1 ? 1 : aspect);
    double len = std::sqrt(cx * cx + cy * cy + 1);
    double dx = cx / len, dy = cy / len, dz = 1 / len;
    double oz = -4.7, b = oz * dz, c = oz * oz - 1, disc = b * b - c;
    if (disc < 0) return -1;
    double d = -b - std::sqrt(disc);
    if (camera_z) *camera_z = d * dz;
    (void)dx;
    (void)dy;
    return d;
}

// A surface of one colour and opacity, unlit.
render::ShaderInstance flat(float r, float g, float b, float opacity = 1) {
    return test::compile_text("flat.sl", "surface flat(color c = color(" + std::to_string(r) + "," + std::to_string(g) + "," +
                                             std::to_string(b) + "); float o = " + std::to_string(opacity) +
                                             ";) { Oi = o; Ci = c * Oi; }");
}

}  // namespace

TEST(CameraSpaces, RasterOfEachHitIsItsPixelCentre) {
    // Ci = transform("raster", P): the ray through pixel (x, y)'s centre hits P, whose raster
    // position must be (x + 0.5, y + 0.5) by definition; raster z is screen z, f (z - n) / (z (f - n)).
    render::ShaderInstance s = test::compile_text("r.sl", "surface r() { point p = transform(\"raster\", P); Ci = color(xcomp(p), ycomp(p), zcomp(p)); }");
    render::RenderOptions opt;
    opt.width = 48;
    opt.height = 32;
    render::Image img = render_image(s, opt);
    int hits = 0;
    for (int y = 0; y < opt.height; ++y)
        for (int x = 0; x < opt.width; ++x) {
            double z = 0;
            if (sphere_distance(x, y, opt.width, opt.height, &z) < 0) continue;
            ++hits;
            const float* c = pixel(img, x, y);
            EXPECT_NEAR(c[0], x + 0.5, 2e-3) << x << "," << y;
            EXPECT_NEAR(c[1], y + 0.5, 2e-3) << x << "," << y;
            EXPECT_NEAR(c[2], kFar * (z - kNear) / (z * (kFar - kNear)), 1e-5) << x << "," << y;
        }
    EXPECT_GT(hits, 200);
}

TEST(CameraSpaces, TheLookAtPointIsTheImageCentreFromAnyCamera) {
    // Whatever the camera, the point it looks at projects to the middle of the frame: raster
    // (W/2, H/2), NDC (0.5, 0.5), screen (0, 0).
    render::ShaderInstance s = test::compile_text("c.sl", R"(
surface c(point target = 0; output varying color ndc = 0; output varying color scr = 0;) {
    point r = transform("raster", target);
    point n = transform("NDC", target);
    point q = transform("screen", target);
    Ci = color(xcomp(r), ycomp(r), 0);
    ndc = color(xcomp(n), ycomp(n), 0);
    scr = color(xcomp(q), ycomp(q), 0);
})");
    s.params = {{"target", {0.3f, 0.1f, 0.2f}}};  // object space; the sphere's object space is rotated
    render::RenderOptions opt;
    opt.width = 64;
    opt.height = 40;
    opt.camera.position[0] = 1.5f;
    opt.camera.position[1] = 2.0f;
    opt.camera.position[2] = -5.0f;
    // The target in world space: object (x, y, z) is world (x, z, -y) (render.cpp's sphere frame).
    opt.camera.look_at[0] = 0.3f;
    opt.camera.look_at[1] = 0.2f;
    opt.camera.look_at[2] = -0.1f;
    opt.camera.fov = 40;
    opt.aovs = {"ndc", "scr"};
    render::Image img = render_image(s, opt);
    const float* c = pixel(img, 32, 20);
    EXPECT_NEAR(c[0], 32.0, 1e-3);
    EXPECT_NEAR(c[1], 20.0, 1e-3);
    const float* aov = &img.aov[(20 * 64 + 32) * 6];
    EXPECT_NEAR(aov[0], 0.5, 1e-5);
    EXPECT_NEAR(aov[1], 0.5, 1e-5);
    EXPECT_NEAR(aov[3], 0.0, 1e-5);
    EXPECT_NEAR(aov[4], 0.0, 1e-5);
}

TEST(CameraSpaces, TheFrameCornersAreNdcZeroAndOne) {
    // A point on the ray through the frame's top-left corner: camera (-a t z, t z, z) for an image
    // a = W/H times as wide as high (t = tan(fov/2), the screen window [-a, a] x [-1, 1]); it must be
    // NDC (0, 0), and the bottom-right corner's NDC (1, 1); raster (0, 0) and (W, H).
    const int W = 60, H = 40;
    const double a = static_cast<double>(W) / H, t = std::tan(30.0 * 0.5 * kPi / 180.0), z = 7.0;
    auto f = [](double v) { return std::to_string(v); };
    std::string corner_tl = f(-a * t * z) + "," + f(t * z) + "," + f(z), corner_br = f(a * t * z) + "," + f(-t * z) + "," + f(z);
    render::ShaderInstance s = test::compile_text("k.sl", "surface k(output varying color tl = 0; output varying color br = 0; "
                                                          "output varying color rtl = 0; output varying color rbr = 0;) {"
                                                          "point p = transform(\"camera\", \"NDC\", point(" + corner_tl + "));"
                                                          "point q = transform(\"camera\", \"NDC\", point(" + corner_br + "));"
                                                          "point r = transform(\"camera\", \"raster\", point(" + corner_tl + "));"
                                                          "point u = transform(\"camera\", \"raster\", point(" + corner_br + "));"
                                                          "tl = color(xcomp(p), ycomp(p), zcomp(p)); br = color(xcomp(q), ycomp(q), 0);"
                                                          "rtl = color(xcomp(r), ycomp(r), 0); rbr = color(xcomp(u), ycomp(u), 0); }");
    render::RenderOptions opt;
    opt.width = W;
    opt.height = H;
    opt.aovs = {"tl", "br", "rtl", "rbr"};
    render::Image img = render_image(s, opt);
    const float* v = &img.aov[(static_cast<size_t>(H / 2) * W + W / 2) * 12];
    EXPECT_NEAR(v[0], 0.0, 1e-5);
    EXPECT_NEAR(v[1], 0.0, 1e-5);
    EXPECT_NEAR(v[2], kFar * (z - kNear) / (z * (kFar - kNear)), 1e-5);
    EXPECT_NEAR(v[3], 1.0, 1e-5);
    EXPECT_NEAR(v[4], 1.0, 1e-5);
    EXPECT_NEAR(v[6], 0.0, 1e-3);
    EXPECT_NEAR(v[7], 0.0, 1e-3);
    EXPECT_NEAR(v[9], W, 1e-3);
    EXPECT_NEAR(v[10], H, 1e-3);
}

TEST(CameraSpaces, MatrixSpacesAndVectorsAgreeWithTransform) {
    // matrix "raster" 1 takes points from current to raster (RI 3.2 section 11.4), so it agrees with
    // transform("raster", P); raster back to current is P again; "screen" x is x / (z tan(fov/2)).
    render::ShaderInstance s = test::compile_text("m.sl", R"(
surface m(output varying color back = 0; output varying color same = 0; output varying color scr = 0;) {
    matrix to_raster = matrix "raster" 1;
    point r = transform("raster", P);
    point r2 = transform(to_raster, P);
    point again = transform("raster", "current", r);
    back = color(xcomp(again - P), ycomp(again - P), zcomp(again - P));
    same = color(xcomp(r2 - r), ycomp(r2 - r), zcomp(r2 - r));
    point q = transform("screen", P);
    scr = color(xcomp(q) * zcomp(P), ycomp(q) * zcomp(P), 0);
    Ci = color(xcomp(P), ycomp(P), zcomp(P));
})");
    render::RenderOptions opt;
    opt.width = opt.height = 32;
    opt.aovs = {"back", "same", "scr"};
    render::Image img = render_image(s, opt);
    const double t = std::tan(15.0 * kPi / 180.0);
    int hits = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            if (sphere_distance(x, y, 32, 32) < 0) continue;
            ++hits;
            size_t q = static_cast<size_t>(y * 32 + x);
            const float* P = &img.rgb[q * 3];
            const float* v = &img.aov[q * 9];
            for (int k = 0; k < 3; ++k) EXPECT_NEAR(v[k], 0.0, 1e-4);
            for (int k = 3; k < 6; ++k) EXPECT_NEAR(v[k], 0.0, 1e-4);
            EXPECT_NEAR(v[6], P[0] / t, 1e-4);
            EXPECT_NEAR(v[7], P[1] / t, 1e-4);
        }
    EXPECT_GT(hits, 100);
}

TEST(CameraSpaces, ACropKeepsTheFullFramesSpaces) {
    // The crop's pixel (i, j) is the full frame's (x0 + i, y0 + j), and its raster position says so.
    render::ShaderInstance s = test::compile_text("r.sl", "surface r() { point p = transform(\"raster\", P); Ci = color(xcomp(p), ycomp(p), 0); }");
    render::RenderOptions opt;
    opt.width = opt.height = 40;
    opt.crop[0] = 0.5f;
    opt.crop[1] = 0.75f;
    opt.crop[2] = 0.25f;
    opt.crop[3] = 0.5f;
    render::Image img = render_image(s, opt);
    ASSERT_EQ(img.x, 20);
    ASSERT_EQ(img.y, 10);
    int hits = 0;
    for (int j = 0; j < img.height; ++j)
        for (int i = 0; i < img.width; ++i) {
            if (sphere_distance(img.x + i, img.y + j, 40, 40) < 0) continue;
            ++hits;
            EXPECT_NEAR(pixel(img, i, j)[0], img.x + i + 0.5, 2e-3);
            EXPECT_NEAR(pixel(img, i, j)[1], img.y + j + 0.5, 2e-3);
        }
    EXPECT_GT(hits, 20);
}

TEST(CameraSpaces, TheBareGridIsItsOwnFrame) {
    // slrun's stand-in (runtime/grid.h): NDC is P, raster P times the grid's size, screen the
    // window [-1, 1]^2 of a square grid with y up.
    FrontEnd fe;
    bc::Program p;
    ASSERT_TRUE(fe.run_text("g.sl", R"(
surface g(output varying point r = 0; output varying point n = 0; output varying point q = 0;) {
    r = transform("raster", P); n = transform("NDC", P); q = transform("screen", P);
})", {}) && fe.generate(p)) << fe.report();
    GridOptions opt;
    opt.width = opt.height = 5;
    opt.capture = {"P", "r", "n", "q"};
    GridResult res;
    std::string error;
    ASSERT_TRUE(run_grid(p, opt, res, error)) << error;
    const auto& P = res.values[0].second;
    for (size_t k = 0; k < 25; ++k) {
        float u = P[k * 3], v = P[k * 3 + 1];
        EXPECT_NEAR(res.values[1].second[k * 3], 5 * u, 1e-5);
        EXPECT_NEAR(res.values[1].second[k * 3 + 1], 5 * v, 1e-5);
        EXPECT_NEAR(res.values[2].second[k * 3], u, 1e-6);
        EXPECT_NEAR(res.values[2].second[k * 3 + 1], v, 1e-6);
        EXPECT_NEAR(res.values[3].second[k * 3], 2 * u - 1, 1e-6);
        EXPECT_NEAR(res.values[3].second[k * 3 + 1], 1 - 2 * v, 1e-6);
    }
}

TEST(Atmosphere, FogKeepsExpOfMinusDistanceOverItsScale) {
    // fog: Ci' = mix(Ci, background, 1 - exp(-d / distance)), d = |I| the camera-to-hit distance,
    // worked out here by intersecting each pixel's ray with the sphere.
    render::ShaderInstance surface = flat(0.2f, 0.4f, 0.6f);
    render::ShaderInstance fog = test::compile_file(kShaders + "fog.sl");
    fog.params = {{"distance", {3.0f}}, {"background", {0.9f, 0.8f, 0.7f}}};
    render::RenderOptions opt;
    opt.width = opt.height = 32;
    opt.atmosphere = &fog;
    render::Image img = render_image(surface, opt);
    const double fogc[3] = {0.9, 0.8, 0.7}, surf[3] = {0.2, 0.4, 0.6}, bg[3] = {0.08, 0.08, 0.1};
    int hits = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            double d = sphere_distance(x, y, 32, 32);
            const float* c = pixel(img, x, y);
            if (d < 0) {
                // The atmosphere is attached to the object: rays that miss keep the background.
                for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(c[k], static_cast<float>(bg[k]));
                continue;
            }
            ++hits;
            double keep = std::exp(-d / 3.0);
            for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], surf[k] * keep + fogc[k] * (1 - keep), 1e-5) << x << "," << y;
        }
    EXPECT_GT(hits, 100);
}

TEST(Atmosphere, DepthcueMixesByDepthBetweenItsDistances) {
    // depthcue: mix(Ci, background, clamp((depth(P) - min) / (max - min), 0, 1)), depth(P) =
    // (z - near) / (far - near) for the hit's camera z. The limits are set around the sphere's front
    // (z from 3.7 at the centre to about 4.58 at the rim) so both the clamp and the ramp are met.
    const double dmin = (3.75 - kNear) / (kFar - kNear), dmax = (4.2 - kNear) / (kFar - kNear);
    render::ShaderInstance surface = flat(1, 1, 1);
    render::ShaderInstance cue = test::compile_file(kShaders + "depthcue.sl");
    cue.params = {{"mindistance", {static_cast<float>(dmin)}}, {"maxdistance", {static_cast<float>(dmax)}}, {"background", {0, 0, 0}}};
    render::RenderOptions opt;
    opt.width = opt.height = 32;
    opt.atmosphere = &cue;
    render::Image img = render_image(surface, opt);
    int ramp = 0, near_full = 0, far_full = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            double z = 0;
            if (sphere_distance(x, y, 32, 32, &z) < 0) continue;
            double depth = (z - kNear) / (kFar - kNear);
            double f = std::min(1.0, std::max(0.0, (depth - dmin) / (dmax - dmin)));
            ramp += f > 0 && f < 1;
            near_full += f == 0;
            far_full += f == 1;
            // The depths differ in their fifth digit: float rounding of depth() and of the limits
            // moves f by up to a few thousandths.
            EXPECT_NEAR(pixel(img, x, y)[0], 1 - f, 5e-3) << x << "," << y;
        }
    EXPECT_GT(ramp, 50);
    EXPECT_GT(near_full, 4);
    EXPECT_GT(far_full, 4);
}

TEST(Atmosphere, IlluminanceGathersTheGridsLights) {
    // A volume shader that adds every light's Cl: one distant light of intensity 0.5 reaches every
    // hit with Cl = 0.5; the ambient light (no direction) is not gathered by illuminance.
    render::ShaderInstance surface = flat(0.1f, 0.2f, 0.3f);
    render::ShaderInstance glow = test::compile_text("glow.sl", "volume glow() { illuminance(P) { Ci += Cl; } }");
    std::vector<render::ShaderInstance> lights{test::compile_file(kShaders + "distantlight.sl"),
                                               test::compile_file(kShaders + "ambientlight.sl")};
    lights[0].params = {{"intensity", {0.5f}}};
    render::RenderOptions opt;
    opt.width = opt.height = 24;
    opt.atmosphere = &glow;
    render::Image img = render_image(surface, opt, lights);
    int hits = 0;
    for (int y = 0; y < 24; ++y)
        for (int x = 0; x < 24; ++x) {
            if (sphere_distance(x, y, 24, 24) < 0) continue;
            ++hits;
            EXPECT_NEAR(pixel(img, x, y)[0], 0.6, 1e-6);
            EXPECT_NEAR(pixel(img, x, y)[2], 0.8, 1e-6);
        }
    EXPECT_GT(hits, 50);
}

TEST(Imager, BackgroundFillsExactlyThePixelsWithAlphaZero) {
    // Before the imager, uncovered pixels are Ci = 0, alpha = 0; background adds (1 - alpha) * its
    // colour and makes alpha 1. A half-transparent surface (Oi = 0.5) shows the colour through.
    render::ShaderInstance surface = flat(0.6f, 0.4f, 0.2f, 0.5f);
    render::ShaderInstance back = test::compile_file(kShaders + "background.sl");
    back.params = {{"background", {0.1f, 0.3f, 0.9f}}};
    render::RenderOptions opt;
    opt.width = opt.height = 32;
    render::Image before = render_image(surface, opt);
    opt.imager = &back;
    render::Image after = render_image(surface, opt);
    const double colour[3] = {0.1, 0.3, 0.9}, surf[3] = {0.6, 0.4, 0.2};
    int covered = 0, empty = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            size_t q = static_cast<size_t>(y * 32 + x);
            const float* c = pixel(after, x, y);
            EXPECT_EQ(after.alpha[q], 1.0f);
            if (sphere_distance(x, y, 32, 32) < 0) {
                ++empty;
                EXPECT_EQ(before.alpha[q], 0.0f);
                for (int k = 0; k < 3; ++k) EXPECT_EQ(c[k], static_cast<float>(colour[k])) << x << "," << y;
            } else {
                ++covered;
                EXPECT_NEAR(before.alpha[q], 0.5, 1e-6);
                for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], surf[k] * 0.5 + 0.5 * colour[k], 1e-6) << x << "," << y;
            }
        }
    EXPECT_GT(covered, 100);
    EXPECT_GT(empty, 100);
}

TEST(Imager, SeesFilteredPixelsAtTheirRasterPositionsAlsoInACrop) {
    // P is the pixel centre in the full frame's raster space; Ci and alpha are what the filter made
    // of the samples (0 and 0 where the object is missed).
    render::ShaderInstance surface = flat(0.25f, 0.25f, 0.25f);
    render::ShaderInstance probe = test::compile_text("probe.sl", "imager probe() { Ci = color(xcomp(P), ycomp(P), comp(Ci, 0) + 10 * alpha); alpha = 0.5; }");
    render::RenderOptions opt;
    opt.width = opt.height = 40;
    opt.crop[0] = 0.25f;
    opt.crop[1] = 1.0f;
    opt.crop[2] = 0.5f;
    opt.crop[3] = 0.9f;
    opt.imager = &probe;
    render::Image img = render_image(surface, opt);
    ASSERT_EQ(img.x, 10);
    ASSERT_EQ(img.y, 20);
    for (int j = 0; j < img.height; ++j)
        for (int i = 0; i < img.width; ++i) {
            const float* c = pixel(img, i, j);
            EXPECT_EQ(c[0], img.x + i + 0.5f);
            EXPECT_EQ(c[1], img.y + j + 0.5f);
            bool hit = sphere_distance(img.x + i, img.y + j, 40, 40) >= 0;
            EXPECT_NEAR(c[2], hit ? 10.25 : 0.0, 1e-6);
            EXPECT_EQ(img.alpha[static_cast<size_t>(j * img.width + i)], 0.5f);
        }
}

TEST(Imager, ExposureRaisesGainTimesColourToOneOverGamma) {
    render::ShaderInstance surface = flat(0.3f, 0.5f, 0.7f);
    render::ShaderInstance exposure = test::compile_file(kShaders + "exposure.sl");
    exposure.params = {{"gain", {1.5f}}, {"gamma", {2.2f}}};
    render::RenderOptions opt;
    opt.width = opt.height = 16;
    opt.imager = &exposure;
    render::Image img = render_image(surface, opt);
    const double c[3] = {0.3, 0.5, 0.7};
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(pixel(img, 8, 8)[k], std::pow(1.5 * c[k], 1 / 2.2), 1e-5);
    EXPECT_EQ(pixel(img, 0, 0)[0], 0.0f);  // a miss: black, and pow(0, 1/gamma) is 0
}

TEST(Stages, ShadersOfTheWrongKindAndAnImagerWithASkyAreRefused) {
    render::ShaderInstance surface = flat(1, 1, 1);
    render::ShaderInstance fog = test::compile_file(kShaders + "fog.sl");
    render::ShaderInstance back = test::compile_file(kShaders + "background.sl");
    render::RenderOptions opt;
    opt.width = opt.height = 8;
    render::Image img;
    render::RenderStats stats;
    std::string error;
    opt.atmosphere = &back;
    EXPECT_FALSE(render::render(surface, {}, opt, img, stats, error));
    EXPECT_NE(error.find("'background' is an imager shader, not a volume shader"), std::string::npos) << error;
    opt.atmosphere = nullptr;
    opt.imager = &fog;
    EXPECT_FALSE(render::render(surface, {}, opt, img, stats, error));
    EXPECT_NE(error.find("'fog' is a volume shader, not an imager shader"), std::string::npos) << error;
    opt.imager = &back;
    opt.environment = "sky.exr";
    EXPECT_FALSE(render::render(surface, {}, opt, img, stats, error));
    EXPECT_NE(error.find("environment"), std::string::npos) << error;
}

TEST(Stages, AVolumeOrImagerRunErrorStopsTheRenderWithItsMessage) {
    render::ShaderInstance surface = flat(1, 1, 1);
    render::ShaderInstance bad = test::compile_text("bad.sl", "volume bad() { Ci = xcomp(transform(\"nowhere\", P)); }");
    render::ShaderInstance bad_imager = test::compile_text("badi.sl", "imager badi() { Ci = xcomp(transform(\"nowhere\", P)); }");
    render::RenderOptions opt;
    opt.width = opt.height = 8;
    render::Image img;
    render::RenderStats stats;
    std::string error;
    opt.atmosphere = &bad;
    EXPECT_FALSE(render::render(surface, {}, opt, img, stats, error));
    EXPECT_NE(error.find("nowhere"), std::string::npos) << error;
    opt.atmosphere = nullptr;
    opt.imager = &bad_imager;
    EXPECT_FALSE(render::render(surface, {}, opt, img, stats, error));
    EXPECT_NE(error.find("nowhere"), std::string::npos) << error;
}

TEST(Stages, TheImageIsTheSameForAnyThreadCount) {
    render::ShaderInstance surface = test::compile_file(kShaders + "plastic.sl");
    render::ShaderInstance fog = test::compile_file(kShaders + "fog.sl");
    render::ShaderInstance back = test::compile_file(kShaders + "background.sl");
    std::vector<render::ShaderInstance> lights{test::compile_file(kShaders + "distantlight.sl")};
    render::RenderOptions opt;
    opt.width = opt.height = 48;
    opt.spp = 4;
    opt.atmosphere = &fog;
    opt.imager = &back;
    render::Image one = render_image(surface, opt, lights);
    opt.threads = 3;
    render::Image three = render_image(surface, opt, lights);
    EXPECT_EQ(one.rgb, three.rgb);
    EXPECT_EQ(one.alpha, three.alpha);
}
