// Footprints and filtered steps: filterwidth, area and filterstep over a host's footprint, the
// filters' closed forms, and brick_aa's filtered brick rows against the pattern's exact averages.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <vector>

#include "compiler/frontend.h"
#include "runtime/grid.h"
#include "runtime/rsl_math.h"
#include "tests/test_util.h"

namespace {

using mortar::GridOptions;
using mortar::GridResult;
namespace rsl = mortar::rsl;

// Phi, the standard normal distribution, in double.
double phi(double y) { return 0.5 * std::erfc(-y / std::sqrt(2.0)); }

// A host that gives every lane the same footprint.
struct FixedFootprint : mortar::ShadingServices {
    std::vector<float> ux, vx, uy, vy;
    mortar::Footprint f;
    FixedFootprint(float a, float b, float c, float d)
        : ux(mortar::kGridSize, a), vx(mortar::kGridSize, b), uy(mortar::kGridSize, c), vy(mortar::kGridSize, d) {
        f = mortar::Footprint{ux.data(), vx.data(), uy.data(), vy.data()};
    }
    const mortar::Footprint* footprint() const override { return &f; }
};

bool compile(const std::string& name, const std::string& source, mortar::bc::Program& prog) {
    mortar::FrontEnd fe;
    if (!fe.run_text(name, source, {}) || !fe.generate(prog)) {
        ADD_FAILURE() << "does not compile:\n" << source << fe.report();
        return false;
    }
    return true;
}

// Runs `surface t(<params>) { <body> }` on a width x height grid and returns Ci (3 per point).
std::vector<float> shade(const std::string& params, const std::string& body, int width, int height,
                         mortar::ShadingServices* services = nullptr,
                         std::vector<std::pair<std::string, std::vector<float>>> values = {}) {
    mortar::bc::Program prog;
    if (!compile("t.sl", "surface t(" + params + ") {\n" + body + "\n}\n", prog)) return {};
    GridOptions opt;
    opt.width = width;
    opt.height = height;
    opt.capture = {"Ci"};
    opt.params = std::move(values);
    GridResult r;
    std::string err;
    if (!mortar::run_grid(prog, opt, r, err, services)) {
        ADD_FAILURE() << body << ": " << err;
        return {};
    }
    return r.values[0].second;
}

}  // namespace

// --- the filters' closed forms -------------------------------------------------------------------

TEST(FilteredStep, TheBoxFilteredStepOfALinearRampIsAClampedLinearRamp) {
    // A box over [lo, hi] sees step(e, .) switch on for the share (hi - e) / (hi - lo) of it.
    for (double e : {-0.3, 0.0, 0.25, 0.5, 1.7})
        for (double c = -1.0; c <= 2.0; c += 0.0625)
            for (double w : {0.01, 0.1, 0.5, 2.0}) {
                const double want = std::clamp((c + w / 2 - e) / w, 0.0, 1.0);
                const float got = rsl::filtered_step(rsl::StepFilter::Box, static_cast<float>(e), static_cast<float>(c - w / 2),
                                                     static_cast<float>(c + w / 2));
                EXPECT_NEAR(got, want, 2e-5) << "e " << e << " c " << c << " w " << w;
            }
}

TEST(FilteredStep, TheGaussianFilteredStepIsTheGaussianCdf) {
    // RI's gaussian over an interval of width w: standard deviation w / 4, so the filtered step at
    // centre c is Phi((c - e) / (w / 4)).
    for (double e : {-0.3, 0.0, 0.5})
        for (double c = -1.0; c <= 1.5; c += 0.03125)
            for (double w : {0.02, 0.2, 1.0}) {
                const double want = phi((c - e) / (w / 4));
                const float got = rsl::filtered_step(rsl::StepFilter::Gaussian, static_cast<float>(e), static_cast<float>(c - w / 2),
                                                     static_cast<float>(c + w / 2));
                EXPECT_NEAR(got, want, 2e-5) << "e " << e << " c " << c << " w " << w;
            }
    EXPECT_EQ(rsl::filtered_step(rsl::StepFilter::Gaussian, 0.5f, 0.5f, 0.5f), 1.0f);  // no width: step itself
    EXPECT_EQ(rsl::filtered_step(rsl::StepFilter::Gaussian, 0.5f, 0.4f, 0.4f), 0.0f);
}

TEST(FilteredStep, TheTriangleFilteredStepIsTheTentsCdf) {
    // A tent of half-width h centred at c: below the edge lies (h - d)^2 / (2 h^2) of it for
    // d = c - e in [0, h] (its right part), so the step sees 1 - that; symmetric for d < 0.
    const double h = 0.25;
    for (double d = -0.4; d <= 0.4; d += 0.01) {
        const double t = std::clamp(d / h, -1.0, 1.0);
        const double want = t < 0 ? 0.5 * (1 + t) * (1 + t) : 1 - 0.5 * (1 - t) * (1 - t);
        const float got = rsl::filtered_step(rsl::StepFilter::Triangle, 0.0f, static_cast<float>(d - h), static_cast<float>(d + h));
        EXPECT_NEAR(got, want, 1e-6) << d;
    }
}

TEST(FilteredStep, FilterstepTakesItsFilterAndWidthOptions) {
    // The range form through the VM, each filter, and "width" scaling the interval about its centre:
    // on a 5x1 grid u = 0, 0.25, .., 1; the step at 0.5 filtered over [u - 0.25, u + 0.25].
    const std::vector<float> ci = shade("",
                                        "Ci = color(filterstep(0.5, u - 0.25, u + 0.25),"
                                        " filterstep(0.5, u - 0.25, u + 0.25, \"filter\", \"gaussian\"),"
                                        " filterstep(0.5, u - 0.125, u + 0.125, \"filter\", \"triangle\", \"width\", 2));",
                                        5, 1);
    ASSERT_EQ(ci.size(), 15u);
    for (int i = 0; i < 5; ++i) {
        const double u = i * 0.25, d = u - 0.5, t = std::clamp(d / 0.25, -1.0, 1.0);
        EXPECT_NEAR(ci[static_cast<size_t>(3 * i)], std::clamp((u + 0.25 - 0.5) / 0.5, 0.0, 1.0), 1e-6) << i;
        EXPECT_NEAR(ci[static_cast<size_t>(3 * i + 1)], phi(d / 0.125), 1e-6) << i;
        EXPECT_NEAR(ci[static_cast<size_t>(3 * i + 2)], t < 0 ? 0.5 * (1 + t) * (1 + t) : 1 - 0.5 * (1 - t) * (1 - t), 1e-6) << i;
    }
}

// --- widths from the host's footprint ------------------------------------------------------------

TEST(Footprint, FilterwidthAndAreaComeFromTheFootprint) {
    // x = 3u + 5v has d/du 3 and d/dv 5 everywhere, so across a footprint whose image axes move
    // (u, v) by (0.01, 0.02) and (-0.03, 0.004) it changes by 3*0.01 + 5*0.02 = 0.13 along one and
    // 3*(-0.03) + 5*0.004 = -0.07 along the other: filterwidth = sqrt(0.13^2 + 0.07^2). P = (u, v, 0)
    // sweeps the parallelogram of (0.01, 0.02) and (-0.03, 0.004): area |0.01*0.004 + 0.02*0.03|.
    FixedFootprint fp(0.01f, 0.02f, -0.03f, 0.004f);
    const std::vector<float> ci = shade("", "Ci = color(filterwidth(3 * u + 5 * v), area(P), filterwidth(u));", 8, 6, &fp);
    ASSERT_EQ(ci.size(), 8u * 6 * 3);
    for (size_t p = 0; p < 48; ++p) {
        EXPECT_NEAR(ci[3 * p], std::hypot(0.13, 0.07), 1e-6) << p;
        EXPECT_NEAR(ci[3 * p + 1], 0.01 * 0.004 + 0.02 * 0.03, 1e-8) << p;
        EXPECT_NEAR(ci[3 * p + 2], std::hypot(0.01, 0.03), 1e-7) << p;
    }
}

TEST(Footprint, FilterstepFiltersOverTheFootprint) {
    // filterstep(0.5, u) on a 9x1 grid (u = i/8) with a footprint moving u by 0.1 along the image's
    // x only: a box of width 0.1 around u, so the clamped ramp (u + 0.05 - 0.5) / 0.1; with the
    // gaussian, Phi((u - 0.5) / 0.025).
    FixedFootprint fp(0.1f, 0.0f, 0.0f, 0.0f);
    const std::vector<float> ci = shade("", "Ci = color(filterstep(0.5, u), filterstep(0.5, u, \"filter\", \"gaussian\"), 0);", 9, 1, &fp);
    ASSERT_EQ(ci.size(), 27u);
    for (int i = 0; i < 9; ++i) {
        const double u = i / 8.0;
        EXPECT_NEAR(ci[static_cast<size_t>(3 * i)], std::clamp((u + 0.05 - 0.5) / 0.1, 0.0, 1.0), 1e-5) << i;
        EXPECT_NEAR(ci[static_cast<size_t>(3 * i + 1)], phi((u - 0.5) / 0.025), 1e-5) << i;
    }
}

// --- brick_aa's filtered rows --------------------------------------------------------------------

namespace {

// brick_aa.sl's functions with a test surface in place of its own: Ci's red is
// brickfiltered(x, w, m, filter) for the parameters x, w, m.
std::string brick_row_probe(const std::string& filter) {
    std::string text = mortar::test::slurp(std::string(MORTAR_SOURCE_DIR) + "/shaders/brick_aa.sl");
    const size_t at = text.find("surface brick_aa");
    if (at == std::string::npos) return {};
    return text.substr(0, at) + "surface probe(float x = 0; float w = 0; float m = 0;) { Ci = brickfiltered(x, w, m, \"" + filter + "\"); }\n";
}

// The exact average of the 1-D brick indicator (1 on [k + m, k + 1 - m]) over [a, b], in double.
double brick_average(double a, double b, double m) {
    auto integral = [m](double y) {
        const double f = std::floor(y), r = y - f;
        return f * (1 - 2 * m) + std::clamp(r - m, 0.0, 1 - 2 * m);
    };
    return (integral(b) - integral(a)) / (b - a);
}

// The indicator filtered with a gaussian of standard deviation sigma, in double: the sum of the
// filtered steps over every period within reach.
double brick_gaussian(double x, double sigma, double m) {
    double r = 0;
    for (int k = -20; k <= 20; ++k) r += phi((x - (k + m)) / sigma) - phi((x - (k + 1 - m)) / sigma);
    return r;
}

float run_probe(const mortar::bc::Program& prog, float x, float w, float m) {
    GridOptions opt;
    opt.capture = {"Ci"};
    opt.params = {{"x", {x}}, {"w", {w}}, {"m", {m}}};
    GridResult r;
    std::string err;
    if (!mortar::run_grid(prog, opt, r, err)) {
        ADD_FAILURE() << err;
        return -1;
    }
    return r.values[0].second[0];
}

}  // namespace

TEST(BrickAa, TheBoxFilteredRowIsThePatternsExactAverage) {
    // brick_aa's box: the average of the row's indicator over [x - w/2, x + w/2], for footprints
    // inside one brick, across its mortar, over several periods and past the three the edges hold.
    mortar::bc::Program prog;
    ASSERT_TRUE(compile("probe.sl", brick_row_probe("box"), prog));
    const double m = 0.01 * 0.5 / 0.26;  // MWF
    for (double x = 0.0; x < 1.0; x += 1.0 / 64)
        for (double w : {1e-3, 0.01, 0.05, 0.3, 1.0, 1.9, 2.0, 2.5, 3.9, 7.3, 50.0}) {
            const float got = run_probe(prog, static_cast<float>(x), static_cast<float>(w), static_cast<float>(m));
            EXPECT_NEAR(got, brick_average(x - w / 2, x + w / 2, m), 2e-5) << "x " << x << " w " << w;
        }
    // The mean over whole periods is the duty cycle, 1 - 2m.
    for (double w : {1.0, 2.0, 3.0, 5.0, 8.0})
        EXPECT_NEAR(run_probe(prog, 0.3f, static_cast<float>(w), static_cast<float>(m)), 1 - 2 * m, 2e-5) << w;
}

TEST(BrickAa, TheGaussianFilteredRowIsTheSumOfGaussianCdfs) {
    // With the gaussian pixel filter: the indicator convolved with a gaussian of the footprint box's
    // standard deviation, w / sqrt(12); past sigma 0.6 its mean, the duty cycle (the first harmonic
    // is then below 1e-4: 2 sin(pi (1 - 2m)) / pi * exp(-2 pi^2 sigma^2)).
    mortar::bc::Program prog;
    ASSERT_TRUE(compile("probe.sl", brick_row_probe("gaussian"), prog));
    const double m = 0.01 * 0.5 / 0.09;  // MHF
    for (double x = 0.0; x < 1.0; x += 1.0 / 64)
        for (double w : {1e-3, 0.01, 0.05, 0.3, 1.0, 2.0, 2.5, 5.0}) {
            const double sigma = w / std::sqrt(12.0);
            const float got = run_probe(prog, static_cast<float>(x), static_cast<float>(w), static_cast<float>(m));
            EXPECT_NEAR(got, brick_gaussian(x, sigma, m), 2e-4) << "x " << x << " w " << w;
            if (sigma >= 0.6) {
                EXPECT_NEAR(got, 1 - 2 * m, 1e-6) << "x " << x << " w " << w;
            }
        }
}

TEST(Footprint, ADerivativeWrittenBackIntoItsOperandDifferencesTheOldValues) {
    // x = Du(x) and x = filtercenter(x) write the register they differentiate: each lane must still
    // see its neighbours' old values. On a 9x1 grid (u = i/8) Du(u*u) = 2u (central differences
    // are exact for quadratics, one-sided at the ends: 2u +- 1/8), and with the footprint moving u
    // by 0.1 per step and the cell's centre a quarter step along x, filtercenter(u*u) = u*u + 2u * 0.025.
    FixedFootprint fp(0.1f, 0.0f, 0.0f, 0.0f);
    std::vector<float> cx(mortar::kGridSize, 0.25f), cy(mortar::kGridSize, 0.0f);
    fp.f.cx = cx.data();
    fp.f.cy = cy.data();
    const std::vector<float> ci = shade("",
                                        "float x = u * u, y = u * u, z = u * u;"
                                        " x = Du(x); y = filtercenter(y); z = filterstep(0.3, z);"
                                        " Ci = color(x, y, z);",
                                        9, 1, &fp);
    ASSERT_EQ(ci.size(), 27u);
    for (int i = 1; i < 8; ++i) {
        const double u = i / 8.0;
        EXPECT_NEAR(ci[static_cast<size_t>(3 * i)], 2 * u, 1e-5) << i;
        EXPECT_NEAR(ci[static_cast<size_t>(3 * i + 1)], u * u + 2 * u * 0.025, 1e-6) << i;
        // A box of width 2u * 0.1 around the centre u*u + 2u * 0.025.
        const double c = u * u + 2 * u * 0.025, w = 2 * u * 0.1;
        EXPECT_NEAR(ci[static_cast<size_t>(3 * i + 2)], std::clamp((c + w / 2 - 0.3) / w, 0.0, 1.0), 1e-5) << i;
    }
}
