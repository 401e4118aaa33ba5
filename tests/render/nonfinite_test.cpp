// NaN tracing: a NaN that reaches a shader (here through a parameter the host set) is counted per
// sample, shaded black instead of entering the image, and traced to the instruction that made it.
// Resource bounds: printf output is capped, and an image that cannot fit is refused up front.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "compiler/frontend.h"
#include "runtime/render/render.h"
#include "tests/render/render_util.h"

using namespace mortar;
using mortar::test::compile_file;
using mortar::test::compile_text;

namespace {

}  // namespace

TEST(NonFinite, ASampleThatComesOutNaNIsCountedShadedBlackAndTraced) {
    // Line 3 multiplies the NaN parameter into `a`: the first instruction to write a NaN.
    render::ShaderInstance s = compile_text("nan.sl",
                                            "surface nanny(float k = 1) {\n"
                                            "    float one = 1;\n"
                                            "    float a = k * (u + one);\n"
                                            "    Ci = color(a, 0.5, 0);\n"
                                            "}\n");
    s.params = {{"k", {std::numeric_limits<float>::quiet_NaN()}}};
    render::RenderOptions opt;
    opt.width = opt.height = 24;
    opt.check_nonfinite = true;
    render::Image img;
    render::RenderStats stats;
    std::string err;
    ASSERT_TRUE(render::render(s, {}, opt, img, stats, err)) << err;
    // Every sample on the sphere has a NaN red channel.
    EXPECT_GT(stats.samples, 0u);
    EXPECT_EQ(stats.nonfinite_samples, stats.samples);
    for (float c : img.rgb) EXPECT_TRUE(std::isfinite(c));
    EXPECT_NE(stats.first_nonfinite.find("nan.sl:3"), std::string::npos) << stats.first_nonfinite;
    EXPECT_NE(stats.first_nonfinite.find("shader 'nanny'"), std::string::npos) << stats.first_nonfinite;
    EXPECT_NE(stats.first_nonfinite.find("k = nan"), std::string::npos) << stats.first_nonfinite;
    EXPECT_NE(stats.first_nonfinite.find("pixel ("), std::string::npos) << stats.first_nonfinite;

    // Without tracing the samples are still counted and kept out of the image, and nothing is traced.
    opt.check_nonfinite = false;
    ASSERT_TRUE(render::render(s, {}, opt, img, stats, err)) << err;
    EXPECT_EQ(stats.nonfinite_samples, stats.samples);
    EXPECT_TRUE(stats.first_nonfinite.empty());

    // A finite parameter: nothing to count.
    s.params = {{"k", {2.0f}}};
    opt.check_nonfinite = true;
    ASSERT_TRUE(render::render(s, {}, opt, img, stats, err)) << err;
    EXPECT_EQ(stats.nonfinite_samples, 0u);
    EXPECT_TRUE(stats.first_nonfinite.empty()) << stats.first_nonfinite;
}

TEST(RenderBounds, PrintfOutputIsPassedOnUpToItsLimit) {
    // Every sample prints u with %f and a newline: 9 bytes ("0.123456\n"; u is in [0, 1]); a 32x32
    // sphere has hundreds of samples. With a limit of 100 bytes exactly 100 bytes arrive and the
    // rest is counted as dropped.
    render::ShaderInstance s = compile_text("p.sl", "surface p() { printf(\"%f\\n\", u); Ci = 1; }");
    render::RenderOptions opt;
    opt.width = opt.height = 32;
    std::string got;
    opt.print = [&](std::string_view text) { got += text; };
    opt.print_limit = 100;
    render::Image img;
    render::RenderStats stats;
    std::string err;
    ASSERT_TRUE(render::render(s, {}, opt, img, stats, err)) << err;
    ASSERT_GT(stats.samples, 50u);
    EXPECT_EQ(got.size(), 100u);
    EXPECT_EQ(got[8], '\n');
    EXPECT_EQ(got[1], '.');
    EXPECT_EQ(stats.print_dropped, 9 * stats.samples - 100);
}

TEST(RenderBounds, AnImageThatCannotFitIsRefusedBeforeAllocating) {
    // 16384 x 16384 colour floats are 3.2 GB; with a 1 GB limit the render must fail at once.
    render::ShaderInstance s = compile_text("c.sl", "surface c() { Ci = 1; }");
    render::RenderOptions opt;
    opt.width = opt.height = 16384;
    opt.max_image_bytes = uint64_t{1} << 30;
    render::Image img;
    render::RenderStats stats;
    std::string err;
    EXPECT_FALSE(render::render(s, {}, opt, img, stats, err));
    EXPECT_NE(err.find("GB of memory"), std::string::npos) << err;
    EXPECT_TRUE(img.rgb.empty());
}
