// --bandlimit's mean-variance rules against the gaussian's expectations, integrated numerically in
// double (Simpson's rule on each smooth piece between the function's breakpoints), and against the
// closed forms the issue names: the smoothed step is the gaussian CDF, a sine's mean is damped by
// exp(-sigma^2 / 2), a sawtooth's mean tends to 1/2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "compiler/bandlimit.h"

namespace bl = mortar::bandlimit;

namespace {

constexpr double kPi = 3.14159265358979323846;

// E[f(x)] and E[f(x)^2] for x ~ N(m, s^2): Simpson's rule on [m - 12 s, m + 12 s], split at the
// breakpoints where f jumps or bends.
bl::Moments integrate(const std::function<double(double)>& f, double m, double s, std::vector<double> breaks = {}) {
    std::vector<double> cuts = {m - 12 * s, m + 12 * s};
    for (double b : breaks)
        if (b > cuts[0] && b < cuts[1]) cuts.push_back(b);
    std::sort(cuts.begin(), cuts.end());
    double e1 = 0, e2 = 0;
    const int n = 4000;  // even
    for (size_t k = 0; k + 1 < cuts.size(); ++k) {
        const double a = cuts[k], b = cuts[k + 1], h = (b - a) / n;
        if (h <= 0) continue;
        for (int i = 0; i <= n; ++i) {
            // Inside the piece: nudge the ends inwards so f takes the piece's own side.
            const double x = i == 0 ? a + 1e-12 * (b - a) : i == n ? b - 1e-12 * (b - a) : a + i * h;
            const double w = (i == 0 || i == n ? 1 : i % 2 ? 4 : 2) * h / 3;
            const double density = std::exp(-0.5 * (x - m) * (x - m) / (s * s)) / (s * std::sqrt(2 * kPi));
            const double v = f(x);
            e1 += w * density * v;
            e2 += w * density * v * v;
        }
    }
    return {e1, e2 - e1 * e1};
}

std::vector<double> integers(double m, double s) {
    std::vector<double> out;
    for (double k = std::floor(m - 12 * s); k <= m + 12 * s + 1; k += 1) out.push_back(k);
    return out;
}

void expect_moments(const bl::Moments& got, const bl::Moments& want, double tol, const char* what, double m, double s) {
    EXPECT_NEAR(got.mean, want.mean, tol) << what << " mean at m " << m << " sigma " << s;
    EXPECT_NEAR(got.var, want.var, tol) << what << " variance at m " << m << " sigma " << s;
}

const double kMeans[] = {-2.3, -0.5, 0.0, 0.3, 0.75, 1.0, 4.1};
const double kSigmas[] = {0.01, 0.1, 0.3, 1.0, 2.5};

}  // namespace

TEST(Bandlimit, TheSmoothedStepIsTheGaussianCdf) {
    for (double m : kMeans)
        for (double s : kSigmas) {
            const bl::Moments got = bl::step(0.4, {m, s * s});
            const double p = 0.5 * std::erfc(-(m - 0.4) / (s * std::sqrt(2.0)));
            EXPECT_NEAR(got.mean, p, 1e-12);
            EXPECT_NEAR(got.var, p * (1 - p), 1e-12);
            expect_moments(got, integrate([](double x) { return x < 0.4 ? 0.0 : 1.0; }, m, s, {0.4}), 1e-9, "step", m, s);
        }
    EXPECT_EQ(bl::step(0.4, bl::exact(0.4)).mean, 1.0);  // step(e, e) is 1
}

TEST(Bandlimit, SineAndCosineAreDampedByTheGaussiansCharacteristicFunction) {
    for (double m : kMeans)
        for (double s : kSigmas) {
            EXPECT_NEAR(bl::sin({m, s * s}).mean, std::sin(m) * std::exp(-s * s / 2), 1e-12);
            EXPECT_NEAR(bl::cos({m, s * s}).mean, std::cos(m) * std::exp(-s * s / 2), 1e-12);
            expect_moments(bl::sin({m, s * s}), integrate([](double x) { return std::sin(x); }, m, s), 1e-9, "sin", m, s);
            expect_moments(bl::cos({m, s * s}), integrate([](double x) { return std::cos(x); }, m, s), 1e-9, "cos", m, s);
        }
}

TEST(Bandlimit, AbsMinMaxAndClampAreTheCensoredNormal) {
    for (double m : kMeans)
        for (double s : kSigmas) {
            const bl::Moments x{m, s * s};
            expect_moments(bl::abs(x), integrate([](double y) { return std::fabs(y); }, m, s, {0}), 1e-9, "abs", m, s);
            expect_moments(bl::max(x, 0.2), integrate([](double y) { return std::max(y, 0.2); }, m, s, {0.2}), 1e-9, "max", m, s);
            expect_moments(bl::min(x, 0.2), integrate([](double y) { return std::min(y, 0.2); }, m, s, {0.2}), 1e-9, "min", m, s);
            expect_moments(bl::clamp(x, -0.5, 1.5), integrate([](double y) { return std::clamp(y, -0.5, 1.5); }, m, s, {-0.5, 1.5}),
                           1e-9, "clamp", m, s);
        }
    // No spread: the functions themselves.
    EXPECT_EQ(bl::clamp(bl::exact(3), 0, 1).mean, 1.0);
    EXPECT_EQ(bl::abs(bl::exact(-2)).mean, 2.0);
}

TEST(Bandlimit, FloorFractAndModSumOverTheWholeNumbersTheGaussianReaches) {
    for (double m : kMeans)
        for (double s : kSigmas) {
            const bl::Moments x{m, s * s};
            const std::vector<double> ks = integers(m, s);
            expect_moments(bl::floor(x), integrate([](double y) { return std::floor(y); }, m, s, ks), 1e-8, "floor", m, s);
            expect_moments(bl::fract(x), integrate([](double y) { return y - std::floor(y); }, m, s, ks), 1e-8, "fract", m, s);
            std::vector<double> thirds;
            for (double k : integers(m / 3, s / 3)) thirds.push_back(3 * k);
            expect_moments(bl::mod(x, 3), integrate([](double y) { return y - 3 * std::floor(y / 3); }, m, s, thirds), 1e-8, "mod", m,
                           s);
        }
    // A wide footprint: the sawtooth's mean is 1/2 and its variance 1/12 (uniform on [0, 1)).
    expect_moments(bl::fract({0.3, 25.0}), {0.5, 1.0 / 12}, 1e-9, "fract", 0.3, 5.0);
    expect_moments(bl::fract({0.3, 1e8}), {0.5, 1.0 / 12}, 0, "fract", 0.3, 1e4);
    EXPECT_EQ(bl::mod({0.3, 1.0}, 0).mean, 0.0);  // mod(x, 0) is 0
}

TEST(Bandlimit, SumsAndProductsOfIndependentValues) {
    // x ~ (2, 0.5), y ~ (-3, 0.25): E[xy] = -6, Var[xy] = 0.5 * 0.25 + 0.5 * 9 + 0.25 * 4 = 5.625.
    const bl::Moments x{2, 0.5}, y{-3, 0.25};
    EXPECT_DOUBLE_EQ(bl::mul(x, y).mean, -6);
    EXPECT_DOUBLE_EQ(bl::mul(x, y).var, 5.625);
    EXPECT_DOUBLE_EQ(bl::add(x, y).mean, -1);
    EXPECT_DOUBLE_EQ(bl::add(x, y).var, 0.75);
    EXPECT_DOUBLE_EQ(bl::sub(x, y).var, 0.75);
    EXPECT_DOUBLE_EQ(bl::scale(x, -4).var, 8);
    // mix with a certain t is the linear blend.
    EXPECT_DOUBLE_EQ(bl::mix(x, y, bl::exact(0.25)).mean, 2 * 0.75 - 3 * 0.25);
    EXPECT_DOUBLE_EQ(bl::mix(x, y, bl::exact(0.25)).var, 0.5 * 0.75 * 0.75 + 0.25 * 0.25 * 0.25);
}
