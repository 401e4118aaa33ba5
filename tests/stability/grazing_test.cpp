// Grazing angles and silhouettes: faceforward where I . N is 0 or nearly, derivatives where a
// pixel's neighbours miss the object, and a plane seen nearly edge-on, where a whole row of bricks
// shrinks into a pixel. No NaN, no sparkle (defined below), and derivatives that are known exactly
// (s is u and t is v on both objects) where the grid can tell them.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "tests/stability/measure.h"

using namespace mortar;
using namespace mortar::stability;

namespace {

struct Shaders {
    bc::Program brick, brick_aa, matte, plastic, ambient, distant, coverage, probe;
    Shaders() {
        std::string err;
        for (auto [name, prog] : {std::pair{"brick", &brick}, {"brick_aa", &brick_aa}, {"matte", &matte}, {"plastic", &plastic},
                                  {"ambientlight", &ambient}, {"distantlight", &distant}})
            EXPECT_TRUE(compile_shipped(name, *prog, err)) << err;
        EXPECT_TRUE(compile_text("coverage.sl", kCoverage, coverage, err)) << err;
        EXPECT_TRUE(compile_text("derivs.sl", kDerivativeProbe, probe, err)) << err;
    }
};

const Shaders& shaders() {
    static const Shaders s;
    return s;
}

constexpr int kSize = 128;

render::RenderOptions sphere_view() {
    render::RenderOptions o;
    o.width = o.height = kSize;
    return o;
}

// The brightest and darkest values (any channel) a lit shader can give under the two lights used
// here, an ambient light and a distant light of intensity 1 (Cl = 1 each), worked out from the
// shader's source: ambient() = 1, 0 <= diffuse() <= 1, 0 <= specular() <= 1.
struct Bounds {
    const char* name;
    const bc::Program* program;
    float lo, hi;
};

std::vector<Bounds> lit_shaders(bool with_brick_aa) {
    const Shaders& s = shaders();
    std::vector<Bounds> b = {
        // Ct in [0.14, 0.5] per channel (Cbrick and Cmortar), Ka = Kd = 1: Ct * (1 + diffuse).
        {"brick", &s.brick, 0.14f, 1.0f},
        // Cs = 1, Ka = Kd = 1: 1 + diffuse.
        {"matte", &s.matte, 1.0f, 2.0f},
        // Cs = 1, Ka = 1, Kd = Ks = 0.5: 1 + 0.5 diffuse + 0.5 specular.
        {"plastic", &s.plastic, 1.0f, 2.0f},
    };
    // brick_aa: the same as brick, if its filtered w * h stays in [0, 1].
    if (with_brick_aa) b.push_back({"brick_aa", &s.brick_aa, 0.14f, 1.0f});
    return b;
}

struct View {
    std::string name;
    render::RenderOptions options;
};

std::vector<View> views(int spp) {
    std::vector<View> v;
    v.push_back({"sphere", sphere_view()});
    v.back().options.spp = spp;
    render::RenderOptions pole = pole_view(kSize, spp);
    v.push_back({"sphere from above the pole", pole});
    for (double e : {30.0, 10.0, 3.0, 1.0, 0.3, 0.1, 0.03, 0.01, 0.0})
        v.push_back({fmt::format("plane at {} degrees", e), grazing_view(e, kSize, spp)});
    return v;
}

}  // namespace

TEST(Grazing, FaceforwardFollowsItsRuleWhereIDotNrefIsZeroOrNearly) {
    // docs/language.md: faceforward(N, I, Nref) is N when I . Nref < 0, and -N otherwise, -N when
    // the dot product is exactly 0 (the spec's sign(-I . Nref) * N would be the zero vector). With
    // N = Nref = (0, 0, 1) and I = (1, 0, z) the float dot product is z exactly, so z decides. Run
    // as a uniform, a varying and a masked (only the lanes with u > 0.5) computation.
    const char* src = R"(
surface ff(uniform float z = 0; varying float zv = 0;
           output uniform float r_uniform = 0; output varying float r_varying = 0; output varying float r_masked = 0;)
{
    uniform normal Nu = normal (0, 0, 1);
    r_uniform = zcomp(faceforward(Nu, vector (1, 0, z), Nu));
    normal Nv = normal (0, 0, 1) * (1 + 0 * u);
    r_varying = zcomp(faceforward(Nv, vector (1, 0, zv), Nv));
    r_masked = 7;
    if (u > 0.5)
        r_masked = zcomp(faceforward(Nv, vector (1, 0, zv), Nv));
    Ci = 0;
}
)";
    bc::Program prog;
    std::string err;
    ASSERT_TRUE(compile_text("ff.sl", src, prog, err)) << err;
    for (float z : {0.0f, -0.0f, 1e-45f, -1e-45f, 1e-30f, -1e-30f, 1e-7f, -1e-7f, 1.0f, -1.0f}) {
        GridOptions opt;
        opt.width = opt.height = 16;
        opt.params = {{"z", {z}}, {"zv", std::vector<float>(kGridSize, z)}};
        opt.capture = {"r_uniform", "r_varying", "r_masked"};
        GridResult r;
        ASSERT_TRUE(run_grid(prog, opt, r, err)) << err;
        const float want = z < 0.0f ? 1.0f : -1.0f;
        for (int lane = 0; lane < 256; ++lane) {
            const size_t l = static_cast<size_t>(lane);
            const float u = static_cast<float>(lane % 16) * (1.0f / 15.0f);
            EXPECT_EQ(r.values[0].second[l], want) << "uniform, z = " << z;
            EXPECT_EQ(r.values[1].second[l], want) << "varying, z = " << z;
            EXPECT_EQ(r.values[2].second[l], u > 0.5f ? want : 7.0f) << "masked, z = " << z << " lane " << lane;
        }
    }
}

TEST(Grazing, AtTheSilhouetteTheFacingNormalFacesTheViewerAndEveryDerivativeIsFinite) {
    // Nf = faceforward(normalize(N), I) must satisfy Nf . I <= 0 at every hit pixel, grazing ones
    // included, and Du, Dv, filterwidth, area and calculatenormal must be finite where a pixel's
    // neighbours miss.
    const Shaders& sh = shaders();
    for (const View& v : views(1)) {
        render::RenderOptions o = v.options;
        o.aovs = kDerivativeAovs;
        const Rendered r = render_with(sh.probe, {}, o);
        ASSERT_TRUE(r.ok) << r.error;
        const Neighbours n = neighbours(sh.coverage, o);
        for (size_t i = 0; i < n.hit.size(); ++i) {
            if (!n.hit[i]) continue;
            const float* a = &r.image.aov[i * kDerivativeAovs.size()];
            for (size_t k = 0; k < kDerivativeAovs.size(); ++k) ASSERT_TRUE(std::isfinite(a[k])) << v.name << " pixel " << i << " " << o.aovs[k];
            EXPECT_LE(a[kFacing], 1e-6f) << v.name << " pixel " << i;
            EXPECT_GE(a[kFws], 0.0f);
        }
    }
}

TEST(Grazing, DerivativesOfSAndTAreExactWhereTheGridHasNeighboursBothWays) {
    // s is u and t is v, so Du(s) = Dv(t) = 1 and Dv(s) = Du(t) = 0. Where a pixel has running
    // neighbours along x and along y, the VM inverts the 2x2 Jacobian of (u, v) and gets these up
    // to rounding. Pixels next to the sphere's seam (s within 0.02 of 0 or 1) are left out: s jumps
    // there and only u is known to wrap.
    const Shaders& sh = shaders();
    for (const View& v : views(1)) {
        render::RenderOptions o = v.options;
        o.aovs = kDerivativeAovs;
        const Rendered r = render_with(sh.probe, {}, o);
        ASSERT_TRUE(r.ok) << r.error;
        const Neighbours n = neighbours(sh.coverage, o);
        int checked = 0;
        for (size_t i = 0; i < n.hit.size(); ++i) {
            if (!n.hit[i] || !n.along_x[i] || !n.along_y[i]) continue;
            const float* a = &r.image.aov[i * kDerivativeAovs.size()];
            if (a[kS] < 0.02f || a[kS] > 0.98f) continue;
            ++checked;
            EXPECT_NEAR(a[kDus], 1.0f, 1e-4f) << v.name << " Du(s) at pixel " << i;
            EXPECT_NEAR(a[kDvs], 0.0f, 1e-4f) << v.name << " Dv(s) at pixel " << i;
            EXPECT_NEAR(a[kDut], 0.0f, 1e-4f) << v.name << " Du(t) at pixel " << i;
            EXPECT_NEAR(a[kDvt], 1.0f, 1e-4f) << v.name << " Dv(t) at pixel " << i;
        }
        std::string key = v.name;
        std::replace(key.begin(), key.end(), ' ', '_');
        RecordProperty(key, checked);
    }
}

TEST(Grazing, WhereOnlyOneDirectionIsKnownTheOtherDerivativeStaysBounded) {
    // A pixel whose vertical neighbours miss (a plane seen so flat that it is one pixel high)
    // tells the VM how s, u and v change along x only. On the plane v does not change along a
    // row (it is (1 - y) / 2 and a row has one y), so Dv(s), whose true value is 0, cannot be
    // learnt from the row; 0 (or any value of the order of Du(s) = 1) is acceptable, 1e4 is not.
    const Shaders& sh = shaders();
    int one_way = 0, wild = 0;
    std::string first;
    for (double e : {30.0, 10.0, 3.0, 1.0}) {
        render::RenderOptions o = grazing_view(e, kSize, 1);
        o.aovs = kDerivativeAovs;
        const Rendered r = render_with(sh.probe, {}, o);
        ASSERT_TRUE(r.ok) << r.error;
        const Neighbours n = neighbours(sh.coverage, o);
        for (size_t i = 0; i < n.hit.size(); ++i) {
            if (!n.hit[i] || n.along_y[i] || !n.along_x[i]) continue;
            ++one_way;
            const float* a = &r.image.aov[i * kDerivativeAovs.size()];
            EXPECT_NEAR(a[kDus], 1.0f, 1e-4f) << "Du(s) at " << e << " degrees, pixel " << i;
            if (std::fabs(a[kDvs]) > 1.0f && wild++ == 0)
                first = fmt::format("Dv(s) = {} at pixel ({}, {}) of the plane at {} degrees", a[kDvs], i % kSize, i / kSize, e);
        }
    }
    ASSERT_GT(one_way, 50);
    RecordProperty("one_way", one_way);
    RecordProperty("wild", wild);
    // Once a bug (98 pixels up to 1e5: the fallback took v's rounding along the row for its rate);
    // each axis now serves the parameter that changes more along it.
    EXPECT_EQ(wild, 0) << first;
}

TEST(Grazing, LitShadersNeverSparkle) {
    // Every view: the sphere (its silhouette), the sphere from above its pole, and the plane from
    // 30 degrees down to 0 (edge-on, where nothing is hit and the image is the background); at 1
    // sample per pixel and at 16, so that a plane thinner than a pixel is still hit.
    const Shaders& sh = shaders();
    for (int spp : {1, 16})
    for (const View& v : views(spp))
        for (const Bounds& b : lit_shaders(false)) {
            const Rendered r = render_with(*b.program, {sh.ambient, sh.distant}, v.options);
            ASSERT_TRUE(r.ok) << r.error;
            for (float c : r.image.rgb) ASSERT_TRUE(std::isfinite(c)) << b.name << ", " << v.name;
            std::string first;
            EXPECT_EQ(count_sparkles(r.image, b.lo, b.hi, v.options, &first), 0) << b.name << ", " << v.name << ", " << spp << " spp: " << first;
        }
}

TEST(Grazing, AntialiasedBrickNeverSparkles) {
    // The same for brick_aa, whose filters once left [0, 1] where a width collapsed (a pixel with
    // no hit neighbour one way, e.g. a plane one pixel high, gave du or dv 0 and the box a quotient
    // of rounding errors, down to -0.44). The footprint now comes from the ray's differentials,
    // and w and h are sums of filtered steps, clamped.
    const Shaders& sh = shaders();
    const Bounds b = lit_shaders(true).back();
    int total = 0;
    std::string report;
    for (int spp : {1, 16})
        for (const View& v : views(spp)) {
            const Rendered r = render_with(*b.program, {sh.ambient, sh.distant}, v.options);
            ASSERT_TRUE(r.ok) << r.error;
            for (float c : r.image.rgb) ASSERT_TRUE(std::isfinite(c)) << v.name;
            std::string first;
            const int n = count_sparkles(r.image, b.lo, b.hi, v.options, &first);
            if (n > 0) report += fmt::format(" {}, {} spp: {} ({});", v.name, spp, n, first);
            total += n;
        }
    RecordProperty("sparkles", total);
    EXPECT_EQ(total, 0) << report;
}
