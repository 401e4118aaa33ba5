// Renderer tests: pixels against an independent ray cast and the native brick, lit and unlit sides
// of the sphere, the background, the same image for any thread count, and cancelling.
#include <algorithm>
#include <atomic>
#include <cmath>

#include <gtest/gtest.h>

#include "bench/native_shaders.h"
#include "compiler/frontend.h"
#include "runtime/render/render.h"
#include "tests/render/render_util.h"

using namespace mortar;
using mortar::test::compile_file;
using mortar::test::compile_text;

namespace {

const std::string kShaders = std::string(MORTAR_SOURCE_DIR) + "/shaders/";

render::ShaderInstance light(const std::string& name, std::vector<std::pair<std::string, std::vector<float>>> params) {
    render::ShaderInstance l = compile_file(kShaders + name + ".sl");
    l.params = std::move(params);
    return l;
}

// The camera's ray through pixel (x, y)'s centre, as the renderer documents it: camera at
// (0, 0, -4.7) looking at the origin, 30 degrees across a square image.
rsl::Vec3 ray(int x, int y, int w, int h) {
    float t = std::tan(15.0f * 3.14159265358979f / 180.0f);
    float cx = (2 * (static_cast<float>(x) + 0.5f) / static_cast<float>(w) - 1) * t;
    float cy = (1 - 2 * (static_cast<float>(y) + 0.5f) / static_cast<float>(h)) * t;
    return rsl::normalize(rsl::Vec3(cx, cy, 1.0f));
}

// The crop window [0.3, 0.7] x [0.1, 0.45] of the frame, or the whole frame.
void set_crop(render::RenderOptions& opt, bool crop) {
    const float window[4] = {0.3f, 0.7f, 0.1f, 0.45f}, whole[4] = {0.0f, 1.0f, 0.0f, 1.0f};
    std::copy_n(crop ? window : whole, 4, opt.crop);
}

}  // namespace

TEST(Render, BrickOnAPlaneMatchesTheNativeBrickAtEveryPixel) {
    render::ShaderInstance brick = compile_file(kShaders + "brick.sl");
    // Only an ambient light of intensity 1: Ci = Os * Ct * (Ka * 1 + Kd * 0) = Ct.
    std::vector<render::ShaderInstance> lights{light("ambientlight", {{"intensity", {1.0f}}})};
    render::RenderOptions opt;
    opt.width = opt.height = 96;
    opt.object = render::Object::Plane;
    render::Image img;
    render::RenderStats stats;
    std::string err;
    ASSERT_TRUE(render::render(brick, lights, opt, img, stats, err)) << err;
    int brick_px = 0, mortar_px = 0, background_px = 0;
    for (int y = 0; y < opt.height; ++y)
        for (int x = 0; x < opt.width; ++x) {
            rsl::Vec3 d = ray(x, y, opt.width, opt.height);
            // The plane z = 0, x and y in [-1, 1], seen from z = -4.7: u = (x+1)/2, v = (1-y)/2.
            float t = 4.7f / d.z;
            float px = d.x * t, py = d.y * t;
            const float* got = &img.rgb[static_cast<size_t>((y * opt.width + x) * 3)];
            if (px < -1 || px > 1 || py < -1 || py > 1) {
                EXPECT_FLOAT_EQ(got[0], opt.background[0]);
                ++background_px;
                continue;
            }
            rsl::Vec3 want = native::brick_pattern((px + 1) * 0.5f, (1 - py) * 0.5f);
            EXPECT_NEAR(got[0], want.x, 1e-5f) << x << "," << y;
            EXPECT_NEAR(got[1], want.y, 1e-5f) << x << "," << y;
            EXPECT_NEAR(got[2], want.z, 1e-5f) << x << "," << y;
            (want.x == 0.5f && want.y == 0.5f ? mortar_px : brick_px)++;
        }
    // Mortar grey (0.5, 0.5, 0.5) and brick red (0.5, 0.15, 0.14) both appear, and the plane does
    // not fill the frame.
    EXPECT_GT(brick_px, 1000);
    EXPECT_GT(mortar_px, 100);
    EXPECT_GT(background_px, 100);
}

TEST(Render, TheSphereIsLitOnTheLightsSideOnly) {
    render::ShaderInstance matte = compile_file(kShaders + "matte.sl");
    // A distant light shining along -x (from +x): the sphere's right half is lit, its left half black.
    std::vector<render::ShaderInstance> lights{light("distantlight", {{"from", {10, 0, 0}}, {"to", {0, 0, 0}}})};
    render::RenderOptions opt;
    opt.width = opt.height = 64;
    render::Image img;
    render::RenderStats stats;
    std::string err;
    ASSERT_TRUE(render::render(matte, lights, opt, img, stats, err)) << err;
    auto at = [&](int x, int y) { return &img.rgb[static_cast<size_t>((y * opt.width + x) * 3)]; };
    // Row 32 crosses the middle. Hit the unit sphere from (0,0,-4.7): the normal at the hit is the
    // hit point itself, and matte's value is Kd * Cs * (N . L) = N.x.
    for (int x : {8, 20, 40, 52}) {
        rsl::Vec3 d = ray(x, 32, opt.width, opt.height);
        rsl::Vec3 o(0, 0, -4.7f);
        float b = rsl::dot(o, d), c = rsl::dot(o, o) - 1;
        ASSERT_GT(b * b - c, 0) << "pixel " << x << " misses the sphere";
        rsl::Vec3 n = o + d * (-b - std::sqrt(b * b - c));
        float want = std::max(0.0f, n.x);
        EXPECT_NEAR(at(x, 32)[0], want, 1e-4f) << x;
        EXPECT_NEAR(at(x, 32)[1], want, 1e-4f) << x;
    }
    EXPECT_FLOAT_EQ(at(0, 0)[0], opt.background[0]);
    EXPECT_FLOAT_EQ(at(0, 0)[2], opt.background[2]);
}

TEST(Render, ALightThatReadsNGetsTheNormalsTheSurfaceDoesNotBind) {
    // The grids work out the normals only where some shader binds N or Ng. Here the surface does
    // not (it gathers Cl at P alone), and the light's colour is the N it is handed: so Ci is the
    // sphere's normal in camera space, which for the default camera (axes the world's) is the
    // world's unit hit point, worked out here by the same ray cast as above.
    render::ShaderInstance gather =
        compile_text("gather.sl", "surface gather() { color c = 0; illuminance(P) { c += Cl; } Ci = c; Oi = 1; }");
    for (const auto& g : gather.program.globals) {
        ASSERT_NE(gather.program.str(g.name), "N");
        ASSERT_NE(gather.program.str(g.name), "Ng");
    }
    render::ShaderInstance normals = compile_text(
        "normals.sl", "light normals() { illuminate(point \"camera\" (0, 0, 0)) { Cl = color(xcomp(N), ycomp(N), zcomp(N)); } }");
    render::RenderOptions opt;
    opt.width = opt.height = 64;
    render::Image img;
    render::RenderStats stats;
    std::string err;
    ASSERT_TRUE(render::render(gather, {normals}, opt, img, stats, err)) << err;
    int checked = 0;
    for (int y = 4; y < 64; y += 9)
        for (int x = 3; x < 64; x += 7) {
            const rsl::Vec3 d = ray(x, y, opt.width, opt.height);
            const rsl::Vec3 o(0, 0, -4.7f);
            const float b = rsl::dot(o, d), c = rsl::dot(o, o) - 1;
            if (b * b - c < 0.05f) continue;  // a miss, or too near the outline
            const rsl::Vec3 n = o + d * (-b - std::sqrt(b * b - c));
            const float* got = &img.rgb[static_cast<size_t>((y * opt.width + x) * 3)];
            for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], n[k], 1e-4f) << x << "," << y << " component " << k;
            ++checked;
        }
    EXPECT_GT(checked, 30);
}

TEST(Render, TheImageIsTheSameForAnyThreadCount) {
    render::ShaderInstance plastic = compile_file(kShaders + "plastic.sl");
    std::vector<render::ShaderInstance> lights{light("ambientlight", {{"intensity", {0.2f}}}),
                                               light("distantlight", {{"from", {-1, 1.5f, -2}}, {"to", {0, 0, 0}}})};
    render::RenderOptions opt;
    opt.width = 70;
    opt.height = 50;  // not a multiple of the 16-pixel tile
    opt.spp = 4;
    for (render::Filter filter : {render::Filter::Box, render::Filter::Gaussian}) {
        opt.filter = filter;
        opt.threads = 1;
        render::Image one, two;
        render::RenderStats stats;
        std::string err;
        ASSERT_TRUE(render::render(plastic, lights, opt, one, stats, err)) << err;
        opt.threads = 2;
        ASSERT_TRUE(render::render(plastic, lights, opt, two, stats, err)) << err;
        EXPECT_EQ(one.rgb, two.rgb);
    }
}

TEST(Render, TheGaussianFilterKeepsFlatRegionsAndSoftensEdges) {
    // A constant surface under one ambient light: every sample is the same colour, so any
    // normalised filter gives it back; at the sphere's silhouette the gaussian mixes in the
    // background over more than one pixel, where the box changes within one.
    FrontEnd fe;
    render::ShaderInstance flat;
    ASSERT_TRUE(fe.run_text("f.sl", "surface f() { Ci = 0.75; Oi = 1; }", {}) && fe.generate(flat.program));
    render::RenderOptions opt;
    opt.width = opt.height = 64;
    opt.spp = 16;
    opt.background[0] = opt.background[1] = opt.background[2] = 0.0f;
    opt.filter = render::Filter::Gaussian;
    render::Image g;
    render::RenderStats stats;
    std::string err;
    ASSERT_TRUE(render::render(flat, {}, opt, g, stats, err)) << err;
    EXPECT_NEAR(g.rgb[static_cast<size_t>((32 * 64 + 32) * 3)], 0.75f, 1e-6f);
    EXPECT_NEAR(g.rgb[0], 0.0f, 1e-6f);
    int partial = 0;
    for (size_t p = 0; p < g.rgb.size(); p += 3) partial += g.rgb[p] > 0.01f && g.rgb[p] < 0.74f;
    // The silhouette's circumference is about 2 pi 14 = 88 pixels; the soft edge is wider than that.
    EXPECT_GT(partial, 100);
}

TEST(Render, AnIlluminanceLoopGathersWhatDiffuseDoes) {
    // diffuse(N) is the sum over non-ambient lights within 90 degrees of N of Cl * (L . N), as an
    // illuminance(P, N, PI/2) loop computes it; the ambient light takes part in neither.
    auto from_text = [](const std::string& src) {
        FrontEnd fe;
        render::ShaderInstance s;
        EXPECT_TRUE(fe.run_text("t.sl", src, {}) && fe.generate(s.program)) << fe.report();
        return s;
    };
    render::ShaderInstance gather = from_text(R"(
        surface gather() {
            normal Nf = faceforward(normalize(N), I);
            color C = 0;
            illuminance(P, Nf, PI / 2) { C += Cl * normalize(L) . Nf; }
            Ci = C;
        })");
    render::ShaderInstance builtin = from_text("surface d() { Ci = diffuse(faceforward(normalize(N), I)); }");
    std::vector<render::ShaderInstance> lights{light("ambientlight", {{"intensity", {0.3f}}}),
                                               light("distantlight", {{"from", {-1, 1.5f, -2}}, {"to", {0, 0, 0}}}),
                                               light("pointlight", {{"from", {2, 0, -2}}, {"intensity", {4}}})};
    render::RenderOptions opt;
    opt.width = opt.height = 48;
    render::Image a, b;
    render::RenderStats stats;
    std::string err;
    ASSERT_TRUE(render::render(gather, lights, opt, a, stats, err)) << err;
    ASSERT_TRUE(render::render(builtin, lights, opt, b, stats, err)) << err;
    ASSERT_EQ(a.rgb.size(), b.rgb.size());
    float max_diff = 0, max_value = 0;
    for (size_t i = 0; i < a.rgb.size(); ++i) {
        max_diff = std::max(max_diff, std::fabs(a.rgb[i] - b.rgb[i]));
        max_value = std::max(max_value, a.rgb[i]);
    }
    EXPECT_LT(max_diff, 1e-5f);
    EXPECT_GT(max_value, 0.5f);  // the lights do reach the sphere
}

TEST(Render, CalculatenormalFollowsTheSurface) {
    // calculatenormal(P) = Du(P) ^ Dv(P) from neighbouring samples: on the sphere and the plane it
    // must point along the true normal N (dot of the unit vectors near 1) away from silhouettes.
    FrontEnd fe;
    render::ShaderInstance s;
    ASSERT_TRUE(fe.run_text("cn.sl", "surface cn() { Ci = normalize(calculatenormal(P)) . normalize(N); }", {}) &&
                fe.generate(s.program))
        << fe.report();
    for (render::Object object : {render::Object::Sphere, render::Object::Plane}) {
        render::RenderOptions opt;
        opt.width = opt.height = 64;
        opt.object = object;
        opt.background[0] = -5;  // marks pixels that miss
        render::Image img;
        render::RenderStats stats;
        std::string err;
        ASSERT_TRUE(render::render(s, {}, opt, img, stats, err)) << err;
        int hits = 0, aligned = 0;
        for (size_t p = 0; p < img.rgb.size(); p += 3) {
            if (img.rgb[p] == -5) continue;
            ++hits;
            aligned += img.rgb[p] > 0.995f;
        }
        EXPECT_GT(hits, 1000);
        EXPECT_GT(aligned, hits * 95 / 100) << aligned << " of " << hits;
    }
}

TEST(Render, CropsAssembleIntoTheFullFrameBitForBit) {
    render::ShaderInstance brick = compile_file(kShaders + "brick.sl");
    std::vector<render::ShaderInstance> lights{light("ambientlight", {{"intensity", {0.2f}}}),
                                               light("distantlight", {{"from", {-1, 1.5f, -2}}, {"to", {0, 0, 0}}})};
    render::RenderOptions opt;
    opt.width = 75;  // crop edges that fall inside tiles
    opt.height = 61;
    opt.spp = 4;
    for (render::Filter filter : {render::Filter::Box, render::Filter::Gaussian}) {
        opt.filter = filter;
        render::Image full;
        render::RenderStats stats;
        std::string err;
        ASSERT_TRUE(render::render(brick, lights, opt, full, stats, err)) << err;
        // Three by two crops: ceil(75 * 0.3) = 23, ceil(75 * 0.7) = 53; ceil(61 * 0.45) = 28.
        const float xs[] = {0, 0.3f, 0.7f, 1}, ys[] = {0, 0.45f, 1};
        render::Pixels assembled(full.rgb.size(), -1.0f);
        int pixels = 0;
        for (int cy = 0; cy < 2; ++cy)
            for (int cx = 0; cx < 3; ++cx) {
                render::RenderOptions c = opt;
                c.crop[0] = xs[cx];
                c.crop[1] = xs[cx + 1];
                c.crop[2] = ys[cy];
                c.crop[3] = ys[cy + 1];
                render::Image part;
                ASSERT_TRUE(render::render(brick, lights, c, part, stats, err)) << err;
                EXPECT_EQ(part.full_width, 75);
                for (int y = 0; y < part.height; ++y)
                    for (int x = 0; x < part.width; ++x) {
                        for (int k = 0; k < 3; ++k)
                            assembled[static_cast<size_t>(((part.y + y) * 75 + part.x + x) * 3 + k)] =
                                part.rgb[static_cast<size_t>((y * part.width + x) * 3 + k)];
                        ++pixels;
                    }
            }
        EXPECT_EQ(pixels, 75 * 61);  // the crops tile the frame exactly
        EXPECT_EQ(assembled, full.rgb);
    }
}

// The image's buffers are not zero-filled before the tiles write them (render::Pixels): every
// pixel of the window must be written, so an image whose old buffers hold NaN comes out equal to a
// fresh one, for both filters, the full frame and a crop whose edges fall inside tiles.
TEST(Render, EveryPixelIsWrittenOverWhateverTheImageHeld) {
    render::ShaderInstance brick = compile_file(kShaders + "brick.sl");
    std::vector<render::ShaderInstance> lights{light("ambientlight", {{"intensity", {0.2f}}}),
                                               light("distantlight", {{"from", {-1, 1.5f, -2}}, {"to", {0, 0, 0}}})};
    const float nan = std::nanf("");
    render::RenderOptions opt;
    opt.width = 75;
    opt.height = 61;
    opt.spp = 4;
    opt.jitter = true;
    for (render::Filter filter : {render::Filter::Box, render::Filter::Gaussian})
        for (bool crop : {false, true}) {
            opt.filter = filter;
            set_crop(opt, crop);
            render::Image fresh, reused;
            render::RenderStats stats;
            std::string err;
            ASSERT_TRUE(render::render(brick, lights, opt, fresh, stats, err)) << err;
            // Larger than the frame, so resizing keeps the storage and its NaNs.
            reused.rgb.assign(75 * 61 * 3 + 64, nan);
            reused.alpha.assign(75 * 61 + 64, nan);
            ASSERT_TRUE(render::render(brick, lights, opt, reused, stats, err)) << err;
            ASSERT_EQ(reused.rgb.size(), static_cast<size_t>(fresh.width * fresh.height * 3));
            EXPECT_EQ(reused.rgb, fresh.rgb) << "filter " << static_cast<int>(filter) << " crop " << crop;
            EXPECT_EQ(reused.alpha, fresh.alpha) << "filter " << static_cast<int>(filter) << " crop " << crop;
            for (float a : fresh.alpha) ASSERT_FALSE(std::isnan(a));
        }
}

// Without alpha (RenderOptions::alpha off, as slrender renders) the colour is the same, bit for
// bit, and Image::alpha is left empty, also where the image held an alpha before; an imager, which
// works on alpha, still gets it.
TEST(Render, WithoutAlphaTheColourIsTheSameAndAlphaStaysEmpty) {
    render::ShaderInstance brick = compile_file(kShaders + "brick.sl");
    std::vector<render::ShaderInstance> lights{light("ambientlight", {{"intensity", {0.2f}}}),
                                               light("distantlight", {{"from", {-1, 1.5f, -2}}, {"to", {0, 0, 0}}})};
    render::RenderOptions opt;
    opt.width = 75;
    opt.height = 61;
    for (render::Filter filter : {render::Filter::Box, render::Filter::Gaussian})
        for (int spp : {1, 4})
            for (bool crop : {false, true}) {
                opt.filter = filter;
                opt.spp = spp;
                set_crop(opt, crop);
                render::Image with, without;
                render::RenderStats stats;
                std::string err;
                opt.alpha = true;
                ASSERT_TRUE(render::render(brick, lights, opt, with, stats, err)) << err;
                ASSERT_EQ(with.alpha.size(), static_cast<size_t>(with.width * with.height));
                without.alpha.assign(16, 0.5f);
                opt.alpha = false;
                ASSERT_TRUE(render::render(brick, lights, opt, without, stats, err)) << err;
                EXPECT_EQ(without.rgb, with.rgb) << "filter " << static_cast<int>(filter) << " spp " << spp << " crop " << crop;
                EXPECT_TRUE(without.alpha.empty());
            }
    render::ShaderInstance exposure = compile_file(kShaders + "exposure.sl");
    opt = render::RenderOptions();
    opt.width = opt.height = 40;
    opt.imager = &exposure;
    render::Image with, without;
    render::RenderStats stats;
    std::string err;
    ASSERT_TRUE(render::render(brick, lights, opt, with, stats, err)) << err;
    opt.alpha = false;
    ASSERT_TRUE(render::render(brick, lights, opt, without, stats, err)) << err;
    EXPECT_EQ(without.rgb, with.rgb);
    EXPECT_EQ(without.alpha, with.alpha);
    EXPECT_EQ(without.alpha.size(), 40u * 40u);
}

// A render that stops before its last tile leaves zeros where the tiles were not written, not
// what the buffers held before.
TEST(Render, ACancelledRenderLeavesZerosNotOldValues) {
    render::ShaderInstance brick = compile_file(kShaders + "brick.sl");
    std::vector<render::ShaderInstance> lights{light("ambientlight", {{"intensity", {1.0f}}})};
    render::RenderOptions opt;
    opt.width = opt.height = 64;
    opt.threads = 1;
    std::atomic<bool> cancel{true};
    opt.cancel = &cancel;
    render::Image img;
    img.rgb.assign(64 * 64 * 3, std::nanf(""));
    img.alpha.assign(64 * 64, std::nanf(""));
    render::RenderStats stats;
    std::string err;
    EXPECT_FALSE(render::render(brick, lights, opt, img, stats, err));
    EXPECT_EQ(err, "cancelled");
    ASSERT_EQ(img.rgb.size(), 64u * 64u * 3u);
    for (float v : img.rgb) ASSERT_EQ(v, 0.0f);
    for (float v : img.alpha) ASSERT_EQ(v, 0.0f);
}

TEST(Render, AovsCarryOutputParametersFilteredLikeTheColour) {
    FrontEnd fe;
    render::ShaderInstance s;
    ASSERT_TRUE(fe.run_text("a.sl", "surface a(output varying float cov = 0; output varying point where = 0;) {"
                                    " cov = s; where = P; Ci = 0; }", {}) &&
                fe.generate(s.program))
        << fe.report();
    render::RenderOptions opt;
    opt.width = opt.height = 32;
    opt.object = render::Object::Plane;
    opt.aovs = {"cov", "where"};
    render::Image img;
    render::RenderStats stats;
    std::string err;
    ASSERT_TRUE(render::render(s, {}, opt, img, stats, err)) << err;
    ASSERT_EQ(img.aov_names, (std::vector<std::string>{"cov", "where.x", "where.y", "where.z"}));
    // Pixel (16, 16): the plane's s there is (x + 1) / 2 along the camera ray, and P is the hit
    // in camera space, 4.7 / d.z along the ray from the camera at the origin.
    rsl::Vec3 d = ray(16, 16, 32, 32);
    float t = 4.7f / d.z;
    const float* a = &img.aov[static_cast<size_t>((16 * 32 + 16) * 4)];
    EXPECT_NEAR(a[0], (d.x * t + 1) * 0.5f, 1e-5f);
    EXPECT_NEAR(a[1], d.x * t, 1e-5f);
    EXPECT_NEAR(a[3], 4.7f, 1e-4f);
    EXPECT_EQ(img.aov[0], 0.0f);  // a corner misses the plane
    opt.aovs = {"Ci"};
    EXPECT_FALSE(render::render(s, {}, opt, img, stats, err));
    EXPECT_NE(err.find("no output varying parameter"), std::string::npos) << err;
}

TEST(Render, ACancelledRenderStopsAtTheNextGrid) {
    render::ShaderInstance brick = compile_file(kShaders + "brick.sl");
    std::vector<render::ShaderInstance> lights{light("ambientlight", {{"intensity", {1.0f}}})};
    render::RenderOptions opt;
    opt.width = opt.height = 256;
    opt.spp = 4;
    opt.threads = 2;
    std::atomic<bool> cancel{false};
    opt.cancel = &cancel;
    int tiles_done = 0;
    opt.progress = [&](int done, int) {
        tiles_done = done;
        if (done == 3) cancel = true;  // called under the renderer's lock
    };
    render::Image img;
    render::RenderStats stats;
    std::string err;
    EXPECT_FALSE(render::render(brick, lights, opt, img, stats, err));
    EXPECT_EQ(err, "cancelled");
    // The other thread may finish the tile it was on; neither starts another grid.
    EXPECT_LE(tiles_done, 4);
    EXPECT_LT(stats.grids, 6u * 4u);
    // Without the flag, the same options render the whole frame.
    cancel = false;
    opt.progress = nullptr;
    EXPECT_TRUE(render::render(brick, lights, opt, img, stats, err)) << err;
}
