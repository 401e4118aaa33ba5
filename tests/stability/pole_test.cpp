// The sphere's pole, seen from straight above: s (the longitude u) is singular there, every value
// of it meeting at one point, and t runs radially. brick and brick_aa must stay finite with finite
// filter widths, and brick_aa must stay close to a converged reference.
#include <cmath>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "tests/stability/measure.h"

using namespace mortar;
using namespace mortar::stability;

namespace {

// An odd size puts the centre pixel's ray exactly through the pole (the camera at (0, 4.7, 0)
// looks down the sphere's pole axis, the world's y).
constexpr int kSize = 129;

struct Shaders {
    bc::Program brick, brick_aa, ambient, distant, probe;
    Shaders() {
        std::string err;
        EXPECT_TRUE(compile_shipped("brick", brick, err)) << err;
        EXPECT_TRUE(compile_text("brick_aa.sl", with_outputs("brick_aa", "swidth", "twidth"), brick_aa, err)) << err;
        EXPECT_TRUE(compile_shipped("ambientlight", ambient, err)) << err;
        EXPECT_TRUE(compile_shipped("distantlight", distant, err)) << err;
        EXPECT_TRUE(compile_text("derivs.sl", kDerivativeProbe, probe, err)) << err;
    }
};

const Shaders& shaders() {
    static const Shaders s;
    return s;
}

const float* aov_at(const render::Image& img, int x, int y) {
    return &img.aov[(static_cast<size_t>(y) * static_cast<size_t>(img.width) + static_cast<size_t>(x)) * img.aov_names.size()];
}

}  // namespace

TEST(SpherePole, BrickAndBrickAaStayFiniteWithFiniteFilterWidths) {
    const Shaders& sh = shaders();
    render::RenderOptions opt = pole_view(kSize, 1);
    opt.background[0] = opt.background[1] = opt.background[2] = -1.0f;  // marks the pixels that miss
    for (const bc::Program* surface : {&sh.brick, &sh.brick_aa}) {
        if (surface == &sh.brick_aa) opt.aovs = {"out_swidth", "out_twidth"};
        const Rendered r = render_with(*surface, {sh.ambient, sh.distant}, opt);
        ASSERT_TRUE(r.ok) << r.error;
        int hits = 0;
        for (int px = 0; px < kSize * kSize; ++px) {
            const float* c = &r.image.rgb[static_cast<size_t>(px) * 3];
            for (int k = 0; k < 3; ++k) ASSERT_TRUE(std::isfinite(c[k])) << "pixel " << px;
            if (c[0] < 0 || r.image.aov.empty()) continue;
            ++hits;
            for (int k = 0; k < 2; ++k) {
                const float w = r.image.aov[static_cast<size_t>(px) * 2 + static_cast<size_t>(k)];
                ASSERT_TRUE(std::isfinite(w)) << "pixel " << px;
                ASSERT_GT(w, 0.0f) << "pixel " << px;  // the ray's footprint has an extent everywhere
                ASSERT_LT(w, 100.0f) << "pixel " << px;
            }
        }
        if (!r.image.aov.empty()) {
            EXPECT_GT(hits, 8000);
        }
    }
    // The VM's derivatives there: finite everywhere, the exact pole (the centre pixel) included.
    opt.aovs = kDerivativeAovs;
    const Rendered p = render_with(sh.probe, {}, opt);
    ASSERT_TRUE(p.ok) << p.error;
    for (float v : p.image.aov) ASSERT_TRUE(std::isfinite(v));
    EXPECT_EQ(p.image.rgb[(static_cast<size_t>(kSize / 2) * kSize + kSize / 2) * 3], 1.0f);  // the pole is hit
}

TEST(SpherePole, AntialiasedBrickIsWithinItsStatedErrorOfAConvergedReferenceNearThePole) {
    // Only an ambient light of intensity 1, so a pixel is the pattern itself, Ct. The reference is
    // brick at 256 stratified, jittered samples per pixel, box-filtered: the pixel's true average
    // of the pattern to about 0.001 (stability_report compares it with 1024 samples). brick_aa at
    // 1 sample per pixel should come close to it; the bounds were measured (mean error within 16
    // pixels of the pole 0.0024, within 4 pixels 0.0070 on this machine) and are asserted with a
    // margin of about 1.5x. The unfiltered brick at 1 sample is measured for comparison (0.0154 and
    // 0.0704). Before the footprints came from the rays, brick_aa managed only 0.0137 and 0.0351:
    // its widths missed u's change down the screen (the next test).
    const Shaders& sh = shaders();
    render::RenderOptions one = pole_view(kSize, 1), ref = pole_view(kSize, 256);
    for (render::RenderOptions* o : {&one, &ref}) {
        o->crop[0] = o->crop[2] = 0.3f;
        o->crop[1] = o->crop[3] = 0.7f;
    }
    const Rendered aa = render_with(sh.brick_aa, {sh.ambient}, one);
    const Rendered reference = render_with(sh.brick, {sh.ambient}, ref);
    ASSERT_TRUE(aa.ok && reference.ok) << aa.error << reference.error;
    const Disc near16 = disc_difference(aa.image, reference.image, 16), near4 = disc_difference(aa.image, reference.image, 4);
    ASSERT_GT(near16.pixels, 700);
    ASSERT_GT(near4.pixels, 40);
    RecordProperty("mean_error_16px", std::to_string(near16.mean));
    RecordProperty("mean_error_4px", std::to_string(near4.mean));
    EXPECT_LT(near16.mean, 0.0036) << "within 16 pixels of the pole";
    EXPECT_LT(near4.mean, 0.0105) << "within 4 pixels of the pole";
}

TEST(SpherePole, FilterWidthOfSCoversAtLeastHalfOfItsChangeToTheNeighbouringPixels) {
    // filterwidth(s) is |Du(s) du| + |Dv(s) dv| = du here (s is u), the renderer's step of u to the
    // neighbouring pixel. Whichever way u runs on the screen, it should be at least half of the
    // larger of s's changes to the pixels beside and below, taken from a ray cast of our own
    // (pole_u in measure.h) by central differences, across the seam the short way. Pixels near
    // the sphere's rim and next to the seam (where the VM differentiates one-sidedly) are left out.
    const Shaders& sh = shaders();
    render::RenderOptions opt = pole_view(kSize, 1);
    opt.aovs = kDerivativeAovs;
    const Rendered p = render_with(sh.probe, {}, opt);
    ASSERT_TRUE(p.ok) << p.error;
    int checked = 0, short_width = 0, zero_width = 0;
    for (int y = 1; y + 1 < kSize; ++y)
        for (int x = 1; x + 1 < kSize; ++x) {
            const double r = std::hypot(x + 0.5 - kSize / 2.0, y + 0.5 - kSize / 2.0);
            if (r > 45) continue;  // the sphere's rim is at about 52 pixels
            const double u0 = pole_u(x + 0.5, y + 0.5, kSize);
            if (u0 < 0.02 || u0 > 0.98) continue;
            const double along_x = 0.5 * u_step(pole_u(x - 0.5, y + 0.5, kSize), pole_u(x + 1.5, y + 0.5, kSize));
            const double along_y = 0.5 * u_step(pole_u(x + 0.5, y - 0.5, kSize), pole_u(x + 0.5, y + 1.5, kSize));
            const double footprint = std::fmax(along_x, along_y);
            const float fw = aov_at(p.image, x, y)[kFws];
            ++checked;
            if (fw < 0.5 * footprint) ++short_width;
            if (fw == 0.0f) ++zero_width;
        }
    ASSERT_GT(checked, 5000);
    RecordProperty("short_widths", short_width);
    RecordProperty("zero_widths", zero_width);
    // Once a bug: du was u's change to the pixel on the right only, so where u ran down the screen
    // filterwidth(s) missed it (1619 of 6105 pixels short, 45 of them 0). The footprint now spans
    // both of the image's axes.
    EXPECT_EQ(short_width, 0) << short_width << " of " << checked << " pixels within 45 px of the pole have filterwidth(s) below half of "
                              << "s's change to their neighbours, " << zero_width << " of them exactly 0";
}

TEST(SpherePole, AntialiasedBrickStaysWithinTheMixOfItsTwoColours) {
    // Ct = mix(Cmortar, Cbrick, w * h) with w and h box-filter averages of a 0/1 pattern, so under
    // an ambient light of intensity 1 each channel lies between Cbrick's and Cmortar's: green in
    // [0.15, 0.5], blue in [0.14, 0.5] (red is 0.5 in both). 1e-3 is allowed for rounding.
    const Shaders& sh = shaders();
    render::RenderOptions opt = pole_view(kSize, 1);
    opt.background[0] = opt.background[1] = opt.background[2] = -1.0f;  // marks the pixels that miss
    opt.aovs = {"out_swidth", "out_twidth"};
    const Rendered aa = render_with(sh.brick_aa, {sh.ambient}, opt);
    ASSERT_TRUE(aa.ok) << aa.error;
    int outside = 0, hits = 0, shown = 0;
    std::string where;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const float* c = &aa.image.rgb[(static_cast<size_t>(y) * kSize + static_cast<size_t>(x)) * 3];
            if (c[0] < 0) continue;
            ++hits;
            const bool in = c[1] >= 0.15f - 1e-3f && c[1] <= 0.5f + 1e-3f && c[2] >= 0.14f - 1e-3f && c[2] <= 0.5f + 1e-3f;
            if (in) continue;
            ++outside;
            if (shown++ < 3)
                where += fmt::format(" ({},{}): green {:.4f}, swidth {:g}, twidth {:g};", x, y, c[1], aov_at(aa.image, x, y)[0],
                                     aov_at(aa.image, x, y)[1]);
        }
    ASSERT_GT(hits, 8000);
    RecordProperty("outside", outside);
    // Once a bug (18 pixels, w * h up to 1.19, where a width fell to 1e-7 and the integrals'
    // difference was rounding); w and h are now clamped sums of filtered steps.
    EXPECT_EQ(outside, 0) << outside << " of " << hits << " pixels," << where;
}
