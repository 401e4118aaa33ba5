// --bandlimit (issue 19): the pass's rules checked on the plane facing the camera, where s is a
// known linear function of the pixel position (footprint_render_test.cpp's geometry), against
// closed forms and numerical integration worked out here; the lane rules against the moment rules
// of compiler/bandlimit.h; and every shipped shader run bandlimited, unchanged, within its range.
#include <algorithm>
#include <cmath>
#include <functional>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "compiler/bandlimit.h"
#include "compiler/frontend.h"
#include "runtime/bandlimit_kernels.h"
#include "runtime/render/render.h"

using namespace mortar;

namespace {

const std::string kShaders = std::string(MORTAR_SOURCE_DIR) + "/shaders/";

render::ShaderInstance compile(const std::string& path, const std::string* source, bool bandlimit,
                               std::vector<std::string>* notes = nullptr) {
    FrontEnd fe;
    render::ShaderInstance s;
    const bool ok = source ? fe.run_text(path, *source, {}) : fe.run_file(path, {});
    EXPECT_TRUE(ok && fe.generate(s.program, true, bandlimit)) << fe.report();
    if (notes) *notes = fe.bandlimit_notes;
    return s;
}

render::ShaderInstance compile_source(const std::string& source, bool bandlimit, std::vector<std::string>* notes = nullptr) {
    return compile("probe.sl", &source, bandlimit, notes);
}

// The default camera looking at the plane z = 0 (see footprint_render_test.cpp): s is linear in the
// pixel position, changing by kDs per pixel along x and not at all along y.
constexpr int kSize = 128;
const double kDs = 4.7 * std::tan(15.0 * M_PI / 180.0) / kSize;
double s_at(double fx) { return (4.7 * (2 * fx - 1) * std::tan(15.0 * M_PI / 180.0) + 1) / 2; }
// A pixel's footprint as the pass reads it: a gaussian of the box's variance, kDs^2 / 12.
const double kSigma = kDs / std::sqrt(12.0);

double Phi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

// E[f(x)] for x ~ N(m, s^2) by the midpoint rule over +-10 s (independent of the pass's forms).
double gaussian_average(const std::function<double(double)>& f, double m, double s, int steps = 20000) {
    double sum = 0, weight = 0;
    for (int i = 0; i < steps; ++i) {
        const double z = -10 + 20 * (i + 0.5) / steps, w = std::exp(-0.5 * z * z);
        sum += w * f(m + s * z);
        weight += w;
    }
    return sum / weight;
}

// The mean of f over the box [m - w/2, m + w/2] by the midpoint rule (independent of the pass's
// antiderivative): an indicator's error is at most one step's share per jump inside the box.
double box_average(const std::function<double(double)>& f, double m, double w, int steps = 200000) {
    double sum = 0;
    for (int i = 0; i < steps; ++i) sum += f(m + w * ((i + 0.5) / steps - 0.5));
    return sum / steps;
}

// `shader` rendered at 1 spp on the facing plane, kSize square, with no lights (the shaders here
// set Ci themselves).
render::Image plane_image(const render::ShaderInstance& shader) {
    render::RenderOptions opt;
    opt.width = opt.height = kSize;
    opt.object = render::Object::Plane;
    render::Image img;
    render::RenderStats stats;
    std::string err;
    EXPECT_TRUE(render::render(shader, {}, opt, img, stats, err)) << err;
    img.rgb.resize(static_cast<size_t>(kSize) * kSize * 3, 0.0f);  // a failed render reads as black, not out of range
    return img;
}

// Renders `shader` at 1 spp on the facing plane (no lights: the shaders set Ci themselves) and
// checks each pixel in the middle of the plane, whose centre has s = s_at((x + 0.5) / kSize),
// against expected(s).
void expect_pixels(const render::ShaderInstance& shader, const std::function<double(double)>& expected, double tolerance,
                   const std::string& what) {
    const render::Image img = plane_image(shader);
    double worst = 0;
    int checked = 0;
    for (int y = 20; y < kSize - 20; y += 9)
        for (int x = 16; x < kSize - 16; ++x) {
            const double want = expected(s_at((x + 0.5) / kSize));
            const float got = img.rgb[(static_cast<size_t>(y) * kSize + static_cast<size_t>(x)) * 3];
            worst = std::max(worst, std::fabs(got - want));
            ++checked;
            EXPECT_NEAR(got, want, tolerance) << what << " at pixel " << x << "," << y;
        }
    EXPECT_GT(checked, 900);
    ::testing::Test::RecordProperty("worst_" + what, std::to_string(worst));
}

}  // namespace

TEST(Bandlimit, TheSmoothedStepOfARampIsTheGaussianCdf) {
    // step(0.5, s) over a pixel's footprint: Phi((s_c - 0.5) / sigma), s_c the pixel centre's s.
    // A row crosses the edge near x = 64; the pixels within a few sigma of it are the test.
    render::ShaderInstance shader = compile_source("surface probe() { Ci = step(0.5, s); Oi = 1; }", true);
    expect_pixels(shader, [](double s) { return Phi((s - 0.5) / kSigma); }, 2e-5, "step");
    // Unsmoothed, the same pixels are 0 or 1 (the test above can fail).
    render::ShaderInstance plain = compile_source("surface probe() { Ci = step(0.5, s); Oi = 1; }", false);
    const render::Image img = plane_image(plain);
    for (int y = 20; y < kSize - 20; y += 9)
        for (int x = 16; x < kSize - 16; ++x) {
            const float v = img.rgb[(static_cast<size_t>(y) * kSize + static_cast<size_t>(x)) * 3];
            EXPECT_TRUE(v == 0.0f || v == 1.0f) << v << " at " << x << "," << y;
        }
}

TEST(Bandlimit, AVaryingIfBlendsItsBranchesByTheSmoothedCondition) {
    // if (s > 0.5) Ci = 1; else Ci = 0.25: 0.25 + 0.75 Phi((s_c - 0.5) / sigma).
    render::ShaderInstance shader = compile_source(
        "surface probe() { color c = 0; if (s > 0.5) c = 1; else c = 0.25; Ci = c; Oi = 1; }", true);
    expect_pixels(shader, [](double s) { return 0.25 + 0.75 * Phi((s - 0.5) / kSigma); }, 2e-5, "if");
    // ?: alike, with the comparison the other way round.
    render::ShaderInstance ternary = compile_source("surface probe() { Ci = 0.5 < s ? 0.2 : 0.6; Oi = 1; }", true);
    expect_pixels(ternary, [](double s) { return 0.6 - 0.4 * Phi((s - 0.5) / kSigma); }, 2e-5, "ternary");
}

TEST(Bandlimit, SinIsDampedByTheGaussian) {
    // E sin(k x) = sin(k m) exp(-k^2 sigma^2 / 2); k = 300 puts about 2.1 pixels in a period, where
    // the damping is 0.57.
    render::ShaderInstance shader = compile_source("surface probe() { Ci = 0.5 + 0.5 * sin(300 * s); Oi = 1; }", true);
    expect_pixels(shader, [](double s) { return 0.5 + 0.5 * std::sin(300 * s) * std::exp(-0.5 * 300 * 300 * kSigma * kSigma); },
                  2e-4, "sin");
}

TEST(Bandlimit, ThePulseTrainIsItsExactMeanOverTheBox) {
    // step(e, mod(x, p)) averaged over [m - w/2, m + w/2]: first cases worked by hand, then the
    // indicator integrated numerically over widths from 1e-4 of a period to 50 periods, with the
    // box's centre and ends on the pulses' edges and between them.
    namespace bl = mortar::bandlimit_lanes;
    // Edge 0.3, period 0.7: the pulses are [0.3, 0.7) + 0.7 k. [0.6, 0.8] is half on [0.6, 0.7).
    EXPECT_NEAR(bl::stepfract(0.3f, 0.7f, 0.2f, 0.7f), 0.5, 1e-6);
    // A box one period wide holds one pulse wherever it sits: 0.4 / 0.7.
    for (float m : {0.0f, 0.13f, 0.3f, 0.65f, 5.01f, -2.2f}) EXPECT_NEAR(bl::stepfract(0.3f, m, 0.7f, 0.7f), 4.0 / 7.0, 1e-6) << m;
    // Inside a pulse, inside a gap: 1 and 0; centred on a rising edge: 1/2.
    EXPECT_NEAR(bl::stepfract(0.3f, 0.5f, 0.1f, 0.7f), 1.0, 1e-6);
    EXPECT_NEAR(bl::stepfract(0.3f, 0.85f, 0.1f, 0.7f), 0.0, 1e-6);
    EXPECT_NEAR(bl::stepfract(0.3f, 1.0f, 0.1f, 0.7f), 0.5, 1e-6);
    // Three quarters of a box 1e-4 wide past the edge at 0.3 (the expectation from the floats' own
    // values, whose rounding is a visible share of so narrow a box).
    {
        const float m = 0.300025f, w = 1e-4f;
        const double want = (static_cast<double>(m) + 0.5 * w - 0.3f) / w;
        EXPECT_NEAR(bl::stepfract(0.3f, m, w, 1.0f), want, 1e-6);
        EXPECT_NEAR(want, 0.75, 1e-3);
    }
    // Wider than many periods: the mean tends to 1 - e, within (one period's share) / width.
    EXPECT_NEAR(bl::stepfract(0.25f, 0.1f, 1000.0f, 1.0f), 0.75, 1e-3);
    for (float edge : {0.0f, 0.1f, 0.5f, 0.95f, 1.3f})
        for (double w : {1e-4, 1e-3, 0.05, 0.5, 0.999, 1.0, 1.001, 2.5, 7.3, 20.0})
            for (double m : {-3.0, 0.0, 0.05, 0.5, 1.0, 2.0 + 0.5e-4, 17.35}) {
                // Steps enough that each of the box's 2w + 2 jumps costs at most 1/(20000 max(w, 1)).
                const int steps = 20000 * static_cast<int>(std::ceil(std::max(w, 1.0)));
                const float mf = static_cast<float>(m), wf = static_cast<float>(w);
                const double e = std::clamp(static_cast<double>(edge), 0.0, 1.0);
                auto train = [e](double x) { return x - std::floor(x) >= e ? 1.0 : 0.0; };
                const double want = box_average(train, mf, wf, steps);
                EXPECT_NEAR(bl::stepfract(edge, mf, wf, 1.0f), want, 3e-4) << edge << " " << m << " " << w;
                // A period of 2.5, everything scaled by it (expected from the scaled floats).
                const float es = edge * 2.5f, ms = mf * 2.5f, ws = wf * 2.5f;
                const double e2 = std::clamp(static_cast<double>(es) / 2.5, 0.0, 1.0);
                auto train2 = [e2](double x) { return x / 2.5 - std::floor(x / 2.5) >= e2 ? 1.0 : 0.0; };
                EXPECT_NEAR(bl::stepfract(es, ms, ws, 2.5f), box_average(train2, ms, ws, steps), 3e-4) << edge << " " << m << " " << w;
            }
    // No footprint, no number: point-sampled; a centre that is no number: the train's mean.
    EXPECT_EQ(bl::stepfract(0.3f, 0.5f, 0.0f, 1.0f), 1.0f);
    EXPECT_EQ(bl::stepfract(0.3f, 0.2f, NAN, 1.0f), 0.0f);
    EXPECT_NEAR(bl::stepfract(0.3f, INFINITY, 0.1f, 1.0f), 0.7, 1e-6);
}

TEST(Bandlimit, PeriodicPatternsAreTheirPulseTrainsAveragedOverTheFootprintsBox) {
    // The lecture's two forms of a periodic ramp: x - floor(x) in one expression (the woods) and
    // floor then subtract (brick), and mod against a constant; each thresholded. Expected: the
    // indicator averaged over the pixel's box numerically. 20 periods across the plane put a
    // period at about 4.5 pixels.
    const double f = 20;
    auto train = [](double edge) {
        return [edge](double x) { return x - std::floor(x) >= edge ? 1.0 : 0.0; };
    };
    for (const char* body : {"float x = s * 20; Ci = (x - floor(x)) > 0.3 ? 1 : 0;",
                             "float x = s * 20; float k = floor(x); x -= k; Ci = step(0.3, x);",
                             "Ci = step(0.3, mod(s * 20, 1));", "Ci = mod(s * 20, 1) > 0.3 ? 1 : 0;"}) {
        std::vector<std::string> notes;
        render::ShaderInstance shader = compile_source(std::string("surface probe() { ") + body + " Oi = 1; }", true, &notes);
        std::string joined;
        for (const auto& n : notes) joined += n + "\n";
        // The pulse train's rule is the box of the pixel's footprint, kDs wide in s.
        expect_pixels(shader, [&](double s) { return box_average(train(0.3), f * s, f * kDs, 20000); }, 5e-4, body);
        EXPECT_NE(joined.find("pulse train"), std::string::npos) << body << "\n" << joined;
    }
}

TEST(Bandlimit, AShiftInABlendedIfKeepsTheFootprintOfWhatItShifts) {
    // Brick's row shift: if (mod(t, 1) > T) x += 0.5, then the pulse train of x. t is linear in y
    // (pixel row y spans t_at(y / kSize) .. t_at((y + 1) / kSize), kDs wide, within [0, 1)), and T
    // lies 30% into row 64, whose blend weight (the box share of the pulse train mod(t, 1) > T) is
    // the only one strictly between 0 and 1. Every other row is then exactly the
    // train's box average over the pixel, at x + 0.5 or x. The rows next to row 64 are the test:
    // x's footprint taken from its neighbours after the blend would see a jump of 0.5 0.3 there.
    const double f = 20;
    auto t_at = [](double fy) { return (1 - 4.7 * (1 - 2 * fy) * std::tan(15.0 * M_PI / 180.0)) / 2; };
    const float edge_t = static_cast<float>(t_at((64 + 0.3) / kSize));
    const std::string source = fmt::format(
        "surface probe() {{ float x = s * 20; if (mod(t, 1) > {:.9g}) x += 0.5; float k = floor(x); x -= k; Ci = step(0.3, x); Oi = 1; }}",
        edge_t);
    render::ShaderInstance shader = compile_source(source, true);
    const render::Image img = plane_image(shader);
    auto train = [](double x) { return x - std::floor(x) >= 0.3 ? 1.0 : 0.0; };
    for (int y = 58; y <= 70; ++y) {
        if (y == 64) continue;
        const double shift = t_at((y + 0.5) / kSize) > edge_t ? 0.5 : 0.0;
        for (int x = 16; x < kSize - 16; ++x) {
            const double want = box_average(train, f * s_at((x + 0.5) / kSize) + shift, f * kDs, 20000);
            const float got = img.rgb[(static_cast<size_t>(y) * kSize + static_cast<size_t>(x)) * 3];
            EXPECT_NEAR(got, want, 5e-4) << "pixel " << x << "," << y;
        }
    }
}

TEST(Bandlimit, LaneRulesAgreeWithTheMomentRules) {
    // runtime/bandlimit_kernels.h's fast forms (what the VM runs) against compiler/bandlimit.h's
    // moment rules, which bandlimit_test.cpp holds to numerical integration.
    namespace bl = mortar::bandlimit_lanes;
    namespace ref = mortar::bandlimit;
    for (double m : {-3.7, -1.0, -0.2, 0.0, 0.3, 0.5, 0.97, 2.5, 41.3})
        for (double w : {0.01, 0.2, 0.9, 1.7, 3.0, 12.0}) {
            const double s = w / std::sqrt(12.0);
            const ref::Moments x{m, s * s};
            const float mf = static_cast<float>(m), wf = static_cast<float>(w);
            EXPECT_NEAR(bl::step(0.4f, mf, wf), ref::step(0.4, x).mean, 1e-6) << m << " " << w;
            EXPECT_NEAR(bl::floor(mf, wf), ref::floor(x).mean, 2e-5 * std::max(1.0, std::fabs(m))) << m << " " << w;
            EXPECT_NEAR(bl::ceil(mf, wf), -ref::floor(ref::Moments{-m, s * s}).mean, 2e-5 * std::max(1.0, std::fabs(m)));
            EXPECT_NEAR(bl::mod(mf, wf, 0.7f), ref::mod(x, 0.7).mean, 2e-5) << m << " " << w;
            EXPECT_NEAR(bl::abs(mf, wf), ref::abs(x).mean, 2e-6 * std::max(1.0, std::fabs(m)));
            EXPECT_NEAR(bl::max(mf, wf, 0.25f), ref::max(x, 0.25).mean, 2e-6 * std::max(1.0, std::fabs(m)));
            EXPECT_NEAR(bl::min(mf, wf, 0.25f), ref::min(x, 0.25).mean, 2e-6 * std::max(1.0, std::fabs(m)));
            EXPECT_NEAR(bl::clamp(mf, wf, -0.5f, 0.75f), ref::clamp(x, -0.5, 0.75).mean, 2e-6);
            EXPECT_NEAR(bl::sin(mf, wf), ref::sin(x).mean, 2e-6);
            EXPECT_NEAR(bl::cos(mf, wf), ref::cos(x).mean, 2e-6);
            // smoothstep and the pulse train have no moment rule there: numerical integration.
            auto ss = [](double v) {
                const double t = std::clamp((v - 0.1) / 0.8, 0.0, 1.0);
                return t * t * (3 - 2 * t);
            };
            EXPECT_NEAR(bl::smoothstep(0.1f, 0.9f, mf, wf), gaussian_average(ss, m, s), 2e-5) << m << " " << w;
            auto train = [](double v) { return v / 0.7 - std::floor(v / 0.7) >= 0.3 / 0.7 ? 1.0 : 0.0; };
            EXPECT_NEAR(bl::stepfract(0.3f, mf, wf, 0.7f), box_average(train, m, w), 2e-4) << m << " " << w;
        }
}

TEST(Bandlimit, NoiseDecayMatchesTheNoisesOwnGaussianAverage) {
    // noise() pulled to 0.5 by exp(-k sigma^2): the decay the VM applies against the gradient noise
    // averaged over a gaussian numerically (the average over many points of the least-squares
    // factor between the two), within 0.05 for sigma from 0.1 to 0.6 lattice units.
    for (double sigma : {0.1, 0.2, 0.35, 0.6}) {
        double num = 0, den = 0;
        for (int i = 0; i < 400; ++i) {
            const float p[3] = {0.37f * static_cast<float>(i) + 0.11f, 0.53f * static_cast<float>(i % 17) + 0.29f, 0.71f};
            const double n0 = noise::gradient<3>(p);
            // The 3-D gaussian average, by 16^3 midpoint samples over +-3 sigma per axis.
            double sum = 0, weight = 0;
            for (int a = 0; a < 16; ++a)
                for (int b = 0; b < 16; ++b)
                    for (int c = 0; c < 16; ++c) {
                        const double za = -3 + 6 * (a + 0.5) / 16, zb = -3 + 6 * (b + 0.5) / 16, zc = -3 + 6 * (c + 0.5) / 16;
                        const double wgt = std::exp(-0.5 * (za * za + zb * zb + zc * zc));
                        const float q[3] = {p[0] + static_cast<float>(sigma * za), p[1] + static_cast<float>(sigma * zb),
                                            p[2] + static_cast<float>(sigma * zc)};
                        sum += wgt * noise::gradient<3>(q);
                        weight += wgt;
                    }
            num += n0 * (sum / weight);
            den += n0 * n0;
        }
        const double measured = num / den, modelled = std::exp(-mortar::bandlimit_lanes::kNoiseDecay * sigma * sigma);
        RecordProperty("decay_" + std::to_string(sigma), std::to_string(measured));
        EXPECT_NEAR(modelled, measured, 0.05) << "sigma " << sigma;
    }
}

TEST(Bandlimit, EveryShippedShaderRunsBandlimitedUnchangedWithinItsRange) {
    // The lecture's shaders and the classic ones, compiled with --bandlimit as they are, on the
    // sphere over the ground: every pixel finite, and each channel within the range the unmodified
    // shader reaches at 1 and 16 spp, to 0.02 (smoothing averages a shader's values).
    std::vector<std::string> names = {"brick", "brick_aa", "wood", "wood_trig", "wood_z", "wood_noise", "marble",
                                      "fractalsum", "plastic", "matte", "metal", "shinymetal", "paintedplastic", "constant"};
    for (const char* classic : {"bumpy", "bumpyplastic", "cellspots", "checker", "granite", "polkadots", "screen",
                                "stainedglass", "star", "stripes", "veinedmarble", "woodgrain"})
        names.push_back(std::string("classic/") + classic);
    render::ShaderInstance ambient = compile(kShaders + "ambientlight.sl", nullptr, false);
    render::ShaderInstance key = compile(kShaders + "distantlight.sl", nullptr, false);
    key.params = {{"from", {-1, 1.5f, -2}}, {"to", {0, 0, 0}}};
    for (const auto& name : names) {
        render::RenderOptions opt;
        opt.width = opt.height = 48;
        opt.object = render::Object::SpherePlane;
        render::Image smooth, plain;
        render::RenderStats stats;
        std::string err;
        opt.spp = 1;
        ASSERT_TRUE(render::render(compile(kShaders + name + ".sl", nullptr, true), {ambient, key}, opt, smooth, stats, err))
            << name << ": " << err;
        render::Image point;
        ASSERT_TRUE(render::render(compile(kShaders + name + ".sl", nullptr, false), {ambient, key}, opt, point, stats, err))
            << name << ": " << err;
        opt.spp = 16;
        ASSERT_TRUE(render::render(compile(kShaders + name + ".sl", nullptr, false), {ambient, key}, opt, plain, stats, err))
            << name << ": " << err;
        for (int c = 0; c < 3; ++c) {
            float lo = INFINITY, hi = -INFINITY;
            for (const render::Image* im : {&plain, &point})
                for (size_t i = static_cast<size_t>(c); i < im->rgb.size(); i += 3) {
                    lo = std::min(lo, im->rgb[i]);
                    hi = std::max(hi, im->rgb[i]);
                }
            for (size_t i = static_cast<size_t>(c); i < smooth.rgb.size(); i += 3) {
                ASSERT_TRUE(std::isfinite(smooth.rgb[i])) << name << " pixel " << i / 3;
                EXPECT_GE(smooth.rgb[i], lo - 0.02f) << name << " channel " << c << " pixel " << i / 3;
                EXPECT_LE(smooth.rgb[i], hi + 0.02f) << name << " channel " << c << " pixel " << i / 3;
            }
        }
    }
}
