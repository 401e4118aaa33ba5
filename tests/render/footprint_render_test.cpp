// The renderer's footprints: du, dv and filterwidth follow the samples (a pixel over the strata),
// and brick_aa on the plane facing the camera gives each pixel the brick pattern's exact average
// over it, worked out here from the camera's geometry, at any sample count, jittered or not.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "compiler/frontend.h"
#include "runtime/render/render.h"

using namespace mortar;

namespace {

const std::string kShaders = std::string(MORTAR_SOURCE_DIR) + "/shaders/";

render::ShaderInstance compile_file(const std::string& name) {
    FrontEnd fe;
    render::ShaderInstance s;
    EXPECT_TRUE(fe.run_file(kShaders + name + ".sl", {}) && fe.generate(s.program)) << fe.report();
    return s;
}

render::ShaderInstance compile_source(const std::string& source) {
    FrontEnd fe;
    render::ShaderInstance s;
    EXPECT_TRUE(fe.run_text("probe.sl", source, {}) && fe.generate(s.program)) << fe.report();
    return s;
}

// The default camera (0, 0, -4.7), 30 degrees across, looking at the plane z = 0: the image-plane
// coordinate x_img = (2 fx - 1) tan(15 deg) meets the plane at world x = 4.7 x_img, and s = (x + 1) / 2;
// likewise t = (1 - y) / 2 with y = 4.7 (1 - 2 fy) tan(15 deg). Both are linear in the pixel position.
constexpr int kSize = 128;
double s_at(double fx) { return (4.7 * (2 * fx - 1) * std::tan(15.0 * M_PI / 180.0) + 1) / 2; }
double t_at(double fy) { return (1 - 4.7 * (1 - 2 * fy) * std::tan(15.0 * M_PI / 180.0)) / 2; }

// The average over [a, b] of the 1-D brick indicator, 1 on [k + m, k + 1 - m] for whole k.
double brick_average(double a, double b, double m) {
    auto integral = [m](double y) {
        const double f = std::floor(y);
        return f * (1 - 2 * m) + std::clamp(y - f - m, 0.0, 1 - 2 * m);
    };
    return (integral(b) - integral(a)) / (b - a);
}

}  // namespace

TEST(Footprint, DuAndFilterwidthShrinkWithTheStrata) {
    // On the facing plane s changes by ds = 4.7 tan(15 deg) / kSize per pixel along x and not along
    // y; with n x n strata a sample's footprint is 1/n of that. du (s is u) and filterwidth(s)
    // follow, and so does area(P), the footprint's area on the plane: (2 ds / n)^2 world units.
    render::ShaderInstance probe = compile_source(
        "surface probe(output varying float fw = 0; output varying float d = 0; output varying float a = 0;) {"
        " fw = filterwidth(s); d = du; a = area(P); Ci = 1; Oi = 1; }");
    const double ds = 4.7 * std::tan(15.0 * M_PI / 180.0) / kSize;
    for (int n : {1, 2, 4}) {
        render::RenderOptions opt;
        opt.width = opt.height = kSize;
        opt.object = render::Object::Plane;
        opt.spp = n * n;
        opt.aovs = {"fw", "d", "a"};
        render::Image img;
        render::RenderStats stats;
        std::string err;
        ASSERT_TRUE(render::render(probe, {}, opt, img, stats, err)) << err;
        for (int y = 20; y < kSize - 20; y += 7)
            for (int x = 20; x < kSize - 20; x += 5) {
                const float* v = &img.aov[(static_cast<size_t>(y) * kSize + static_cast<size_t>(x)) * 3];
                EXPECT_NEAR(v[0], ds / n, 1e-4 * ds) << "spp " << n * n << " at " << x << "," << y;
                EXPECT_NEAR(v[1], ds / n, 1e-4 * ds) << "spp " << n * n << " at " << x << "," << y;
                EXPECT_NEAR(v[2], std::pow(2 * ds / n, 2), 1e-3 * std::pow(2 * ds / n, 2)) << "spp " << n * n;
            }
    }
}

TEST(Footprint, AShaderThatAsksForItWithoutDuOrDvGetsTheSameFootprint) {
    // The renderer works the footprint out before the shader runs when it binds du or dv, and
    // otherwise only when a kernel first asks for it. The compiler binds both wherever a
    // derivative or a filter width is taken, so here they are taken out of a compiled program's
    // globals (their registers stay, unbound): its filterwidth and area then reach the footprint
    // through the services alone. On the facing plane that is the closed form above; on the lit
    // sphere, the bits the program with du and dv bound gets.
    render::ShaderInstance eager = compile_source(
        "surface probe(output varying float fw = 0; output varying float fv = 0; output varying float a = 0;) {"
        " fw = filterwidth(s); fv = filterwidth(t); a = area(P); Ci = diffuse(normalize(N)); Oi = 1; }");
    render::ShaderInstance lazy = eager;
    auto& globals = lazy.program.globals;
    const auto unbound = [&](const bc::Global& g) { return lazy.program.str(g.name) == "du" || lazy.program.str(g.name) == "dv"; };
    ASSERT_EQ(std::count_if(globals.begin(), globals.end(), unbound), 2);
    globals.erase(std::remove_if(globals.begin(), globals.end(), unbound), globals.end());
    render::ShaderInstance key = compile_file("distantlight");
    key.params = {{"from", {-1, 1.5f, -2}}, {"to", {0, 0, 0}}};
    const double ds = 4.7 * std::tan(15.0 * M_PI / 180.0) / kSize;
    for (const render::Object object : {render::Object::Plane, render::Object::Sphere}) {
        render::RenderOptions opt;
        opt.width = opt.height = kSize;
        opt.object = object;
        opt.spp = 4;
        opt.aovs = {"fw", "fv", "a"};
        render::Image asked, bound;
        render::RenderStats stats;
        std::string err;
        ASSERT_TRUE(render::render(lazy, {key}, opt, asked, stats, err)) << err;
        ASSERT_TRUE(render::render(eager, {key}, opt, bound, stats, err)) << err;
        ASSERT_EQ(asked.aov.size(), bound.aov.size());
        size_t differ = 0, nonzero = 0;
        for (size_t k = 0; k < asked.aov.size(); ++k) {
            differ += asked.aov[k] != bound.aov[k] ? 1 : 0;
            nonzero += asked.aov[k] != 0.0f ? 1 : 0;
        }
        EXPECT_EQ(differ, 0u);
        EXPECT_GT(nonzero, asked.aov.size() / 4);
        EXPECT_EQ(asked.rgb, bound.rgb);
        if (object != render::Object::Plane) continue;
        for (int y = 20; y < kSize - 20; y += 7)
            for (int x = 20; x < kSize - 20; x += 5) {
                const float* v = &asked.aov[(static_cast<size_t>(y) * kSize + static_cast<size_t>(x)) * 3];
                EXPECT_NEAR(v[0], ds / 2, 1e-4 * ds) << x << "," << y;
                EXPECT_NEAR(v[1], ds / 2, 1e-4 * ds) << x << "," << y;
                EXPECT_NEAR(v[2], std::pow(ds, 2), 1e-3 * std::pow(ds, 2)) << x << "," << y;
            }
    }
}

TEST(Footprint, AntialiasedBrickOnTheFacingPlaneIsThePatternsExactPixelAverage) {
    // Under an ambient light of intensity 1 a pixel is Ct = mix(Cmortar, Cbrick, <w h>). Over a
    // pixel, s and t are linear, and a pixel never straddles a brick row's edge outside the
    // mortar (its t extent, 0.0049, is below the mortar's half-thickness 0.005, and h is 0 there),
    // so <w h> = <w> <h>, the averages of the two 1-D indicators over the pixel's s and t ranges,
    // in the row of the pixel's centre. Each sample filters its own cell around the cell's centre,
    // so every sample count, jittered or not, gives that average.
    render::ShaderInstance aa = compile_file("brick_aa");
    render::ShaderInstance ambient = compile_file("ambientlight");
    ambient.params = {{"intensity", {1.0f}}};
    const double mwf = 0.01 * 0.5 / 0.26, mhf = 0.01 * 0.5 / 0.09;
    for (int spp : {1, 4, 9, 16}) {
        render::RenderOptions opt;
        opt.width = opt.height = kSize;
        opt.object = render::Object::Plane;
        opt.spp = spp;
        render::Image img;
        render::RenderStats stats;
        std::string err;
        ASSERT_TRUE(render::render(aa, {ambient}, opt, img, stats, err)) << err;
        double worst = 0;
        int checked = 0;
        for (int y = 16; y < kSize - 16; ++y)
            for (int x = 16; x < kSize - 16; ++x) {
                const double s0 = s_at(x / double(kSize)), s1 = s_at((x + 1) / double(kSize));
                const double t0 = t_at(y / double(kSize)), t1 = t_at((y + 1) / double(kSize));
                const double tc = (t0 + t1) / 2 / 0.09;
                const double shift = std::fmod(tc * 0.5, 1.0) > 0.5 ? 0.5 : 0.0;
                const double w = brick_average(s0 / 0.26 + shift, s1 / 0.26 + shift, mwf);
                const double h = brick_average(t0 / 0.09, t1 / 0.09, mhf);
                const double green = 0.5 + (0.15 - 0.5) * w * h;  // Cmortar 0.5, Cbrick 0.15
                const float got = img.rgb[(static_cast<size_t>(y) * kSize + static_cast<size_t>(x)) * 3 + 1];
                worst = std::max(worst, std::fabs(got - green));
                ++checked;
                EXPECT_NEAR(got, green, 2e-4) << "spp " << spp << " at " << x << "," << y;
            }
        RecordProperty("worst_spp" + std::to_string(spp), std::to_string(worst));
        EXPECT_GT(checked, 9000);
    }
}
