// The skybox (RenderOptions::environment): the map drawn behind the object along each pixel's
// world-space ray, and reached by shaders as environment("raytrace", R) and trace() with R in
// current space. The test writes a smooth lat-long map (no seam jump, nothing singular) and
// checks the renderer's pixels against direct lookups of the directions worked out by hand.
#include <cmath>
#include <filesystem>

#include <unistd.h>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "compiler/frontend.h"
#include "runtime/render/image_io.h"
#include "runtime/render/render.h"
#include "tests/render/render_util.h"

using namespace mortar;
using mortar::test::compile_file;
using mortar::test::compile_text;

namespace {

constexpr float kPi = 3.14159265358979f;

struct Sky {
    std::filesystem::path dir = std::filesystem::temp_directory_path() / ("mortar_sky_" + std::to_string(::getpid()));
    std::string file;
    std::unique_ptr<TextureSource> source = render::make_texture_source();
    Sky() {
        std::filesystem::create_directories(dir);
        file = (dir / "sky.exr").string();
        // 128x64 lat-long: red and blue follow the longitude as cos and sin (periodic, so no jump
        // at the seam), green the latitude.
        const int w = 128, h = 64;
        std::vector<float> px(static_cast<size_t>(w * h * 3));
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                float s = (static_cast<float>(x) + 0.5f) / w, t = (static_cast<float>(y) + 0.5f) / h;
                float* p = &px[static_cast<size_t>((y * w + x) * 3)];
                p[0] = 0.5f + 0.4f * std::cos(2 * kPi * s);
                p[1] = t;
                p[2] = 0.5f + 0.4f * std::sin(2 * kPi * s);
            }
        auto out = OIIO::ImageOutput::create(file);
        OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::FLOAT);
        EXPECT_TRUE(out && out->open(file, spec) && out->write_image(OIIO::TypeDesc::FLOAT, px.data()) && out->close());
    }
    ~Sky() {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
    }
    // The map along a world direction, with a small footprint.
    rsl::Vec3 at(const rsl::Vec3& d) const {
        TextureLookup l;
        rsl::Vec3 n = rsl::normalize(d);
        for (int c = 0; c < 3; ++c) {
            l.R[c] = n[c];
            l.dRdx[c] = l.dRdy[c] = 0;
        }
        l.dRdx[0] = 1e-3f;
        l.dRdy[1] = 1e-3f;
        float rgb[3] = {};
        std::string err;
        EXPECT_TRUE(source->environment(file, TextureOptions{}, 3, 1, &l, rgb, err)) << err;
        return {rgb[0], rgb[1], rgb[2]};
    }
};

render::Image render_sky(const Sky& sky, const render::ShaderInstance& surface, render::RenderOptions opt) {
    opt.textures = sky.source.get();
    opt.environment = sky.file;
    render::Image img;
    render::RenderStats stats;
    std::string err;
    EXPECT_TRUE(render::render(surface, {}, opt, img, stats, err)) << err;
    EXPECT_TRUE(stats.warnings.empty()) << stats.warnings.front();
    return img;
}

rsl::Vec3 pixel(const render::Image& img, int x, int y) {
    const float* p = &img.rgb[static_cast<size_t>((y * img.width + x) * 3)];
    return {p[0], p[1], p[2]};
}

void expect_near(const rsl::Vec3& a, const rsl::Vec3& b, float tol, const std::string& where) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], tol) << where << " channel " << c;
}

}  // namespace

TEST(Skybox, TheBackgroundIsTheMapAlongEachPixelsRay) {
    Sky sky;
    auto constant = compile_text("t.sl", "surface k() { Ci = 1; }");
    render::RenderOptions opt;
    opt.width = opt.height = 32;
    opt.object = render::Object::Plane;
    // The camera at (3, 1, -2) looks at (5, 2, 0): away from the plane's square, so every ray
    // misses. Its frame: forward f, right = normalize(up x f), up' = f x right (left-handed).
    const rsl::Vec3 pos(3, 1, -2), target(5, 2, 0);
    for (int c = 0; c < 3; ++c) {
        opt.camera.position[c] = pos[c];
        opt.camera.look_at[c] = target[c];
    }
    render::Image img = render_sky(sky, constant, opt);
    rsl::Vec3 f = rsl::normalize(target - pos);
    rsl::Vec3 right = rsl::normalize(rsl::cross(rsl::Vec3(0, 1, 0), f)), up = rsl::cross(f, right);
    const float tan_half = std::tan(15.0f * kPi / 180.0f);
    for (int y = 1; y < 32; y += 5)
        for (int x = 1; x < 32; x += 5) {
            float cx = (2 * (static_cast<float>(x) + 0.5f) / 32 - 1) * tan_half;
            float cy = (1 - 2 * (static_cast<float>(y) + 0.5f) / 32) * tan_half;
            expect_near(pixel(img, x, y), sky.at(f + right * cx + up * cy), 0.01f, std::to_string(x) + "," + std::to_string(y));
        }
}

TEST(Skybox, AMirrorSphereReflectsTheSkyInWorldSpaceWhereverTheCameraIs) {
    // Seen from 4.7 * d, the sphere's point nearest the camera is d itself, its normal is d, and
    // the ray along -d comes back along d: the centre pixel mirrors the sky at world direction d.
    // Two surfaces that should agree: environment("raytrace") and trace() take R in current space.
    Sky sky;
    auto mirror = compile_text("t.sl", "surface m() { Ci = environment(\"raytrace\", reflect(normalize(I), normalize(N))); }");
    auto tracer = compile_text("t.sl", "surface m() { Ci = trace(P, reflect(normalize(I), normalize(N))); }");
    for (rsl::Vec3 d : {rsl::Vec3(0.6f, 0.5f, -0.62f), rsl::Vec3(-0.7f, -0.3f, 0.64f), rsl::Vec3(0.2f, -0.4f, -0.9f)}) {
        d = rsl::normalize(d);
        render::RenderOptions opt;
        opt.width = opt.height = 33;  // a pixel centre on the axis
        for (int c = 0; c < 3; ++c) opt.camera.position[c] = 4.7f * d[c];
        rsl::Vec3 want = sky.at(d);
        std::string where = "d = " + std::to_string(d.x) + "," + std::to_string(d.y) + "," + std::to_string(d.z);
        expect_near(pixel(render_sky(sky, mirror, opt), 16, 16), want, 0.02f, where + " (environment)");
        expect_near(pixel(render_sky(sky, tracer, opt), 16, 16), want, 0.02f, where + " (trace)");
    }
}

TEST(Skybox, ShinymetalReflectsTheSkyDrawnBehindIt) {
    // shinymetal turns its reflection into world space itself and looks the file up by name (so
    // it takes the file, not "raytrace", which expects current space); with only its mirror term
    // it must give what a mirror reading "raytrace" gives, the camera off the axis so that camera
    // and world spaces differ.
    Sky sky;
    FrontEnd fe;
    render::ShaderInstance shiny;
    ASSERT_TRUE(fe.run_file(std::string(MORTAR_SOURCE_DIR) + "/shaders/shinymetal.sl", {}) && fe.generate(shiny.program))
        << fe.report();
    shiny.string_params = {{"texturename", sky.file}};
    shiny.params = {{"Ka", {0.0f}}, {"Ks", {0.0f}}, {"Kr", {1.0f}}};
    auto mirror = compile_text(
        "t.sl", "surface m() { Ci = environment(\"raytrace\", reflect(normalize(I), faceforward(normalize(N), I))); }");
    render::RenderOptions opt;
    opt.width = opt.height = 48;
    opt.camera.position[0] = 2;
    opt.camera.position[1] = 1;
    render::Image a = render_sky(sky, shiny, opt), b = render_sky(sky, mirror, opt);
    double worst = 0;
    for (size_t k = 0; k < a.rgb.size(); ++k) worst = std::max(worst, static_cast<double>(std::fabs(a.rgb[k] - b.rgb[k])));
    EXPECT_LT(worst, 1e-4);
}
