// Tests of the scalar builtin library: RSL 3.2 semantics, the rules chosen for open cases, and finiteness.
#include "runtime/rsl_math.h"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

namespace rsl = mortar::rsl;
using rsl::Mat4;
using rsl::Vec3;

constexpr float kPi = 3.14159265358979323846f;
const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kDenormMin = std::numeric_limits<float>::denorm_min();

::testing::AssertionResult near(const Vec3& got, const Vec3& want, float tol) {
    if (std::fabs(got.x - want.x) <= tol && std::fabs(got.y - want.y) <= tol && std::fabs(got.z - want.z) <= tol)
        return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << fmt::format("({}, {}, {}) is not within {} of ({}, {}, {})", got.x, got.y,
                                                        got.z, tol, want.x, want.y, want.z);
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A matrix written as its 16 numbers in RSL order (row by row, translation in the last row).
Mat4 rsl_matrix(std::initializer_list<float> m) {
    std::vector<float> v(m);
    return rsl::matrix_from_rsl(v.data());
}

const Mat4 kIdentity(1.0f);

// Values that stress the guards: signed zeros, denormals, the edges of float's range, values just
// outside [-1, 1], integers around 2^23.
const std::vector<float> kGrid = {
    0.0f,   -0.0f,      kDenormMin, -kDenormMin, 1e-30f, -1e-30f, FLT_MIN,   -FLT_MIN,   1e-7f,  -1e-7f,
    0.5f,   -0.5f,      1.0f,       -1.0f,       1.0000001f, -1.0000001f, 2.0f, -2.0f,   3.0f,   1.5707964f,
    -kPi,   100.0f,     -1000.0f,   8388608.0f,  -8388609.0f, 1e30f,  -1e30f,    FLT_MAX,    -FLT_MAX,
};

// Counts non-finite results over a sweep and reports the first one.
class Sweep {
public:
    explicit Sweep(std::string name) : m_name(std::move(name)) {}
    ~Sweep() { EXPECT_EQ(m_failures, 0) << m_name << ": first non-finite result at " << m_first; }
    template <class Describe>
    void check(bool ok, Describe&& describe) {
        ++m_checked;
        if (!ok && m_failures++ == 0) m_first = describe();
    }
    int checked() const { return m_checked; }

private:
    std::string m_name;
    std::string m_first;
    int m_failures = 0;
    int m_checked = 0;
};

#define SWEEP_CHECK(sweep, ok, ...) (sweep).check((ok), [&] { return fmt::format(__VA_ARGS__); })

bool finite(float x) { return std::isfinite(x); }
bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const Mat4& m) {
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            if (!std::isfinite(m[i][j])) return false;
    return true;
}

// Fixed-seed generator; the float conversion uses only raw mt19937 output, so it is the same on
// every standard library.
class Random {
public:
    explicit Random(std::uint32_t seed) : m_gen(seed) {}
    float unit() { return static_cast<float>(m_gen() >> 8) * 0x1p-24f; }  // [0, 1)
    float in(float lo, float hi) { return lo + (hi - lo) * unit(); }
    std::size_t index(std::size_t n) { return m_gen() % n; }
    float grid() { return kGrid[index(kGrid.size())]; }
    Vec3 grid3() { return {grid(), grid(), grid()}; }

private:
    std::mt19937 m_gen;
};

// ---------------------------------------------------------------------------------------------
// Rounding and sign

TEST(RslMath, FloorIsExactAtIntegersOfEitherSign) {
    EXPECT_EQ(rsl::floor(-1.0f), -1.0f);
    EXPECT_EQ(rsl::floor(-1.5f), -2.0f);
    EXPECT_EQ(rsl::floor(-0.5f), -1.0f);
    EXPECT_EQ(rsl::floor(2.7f), 2.0f);
    EXPECT_EQ(rsl::floor(0.0f), 0.0f);
    EXPECT_EQ(rsl::floor(-1e-30f), -1.0f);
    EXPECT_EQ(rsl::floor(0.99999994f), 0.0f);      // the float just below 1
    EXPECT_EQ(rsl::floor(8388607.5f), 8388607.0f);  // 2^23 - 0.5, the last float with a fraction
    EXPECT_EQ(rsl::floor(-8388607.5f), -8388608.0f);
    for (int i = -1000; i <= 1000; ++i) {
        const float f = static_cast<float>(i);
        EXPECT_EQ(rsl::floor(f), f) << i;
        EXPECT_EQ(rsl::floor(f + 0.25f), f) << i;
        EXPECT_EQ(rsl::floor(f - 0.25f), f - 1.0f) << i;
    }
}

TEST(RslMath, FloorCeilRoundReturnLargeValuesUnchanged) {
    // From 2^23 on, every float is an integer.
    for (float x : {8388608.0f, -8388608.0f, 8388609.0f, -16777216.0f, 1e30f, -1e30f, FLT_MAX, -FLT_MAX}) {
        EXPECT_EQ(rsl::floor(x), x) << x;
        EXPECT_EQ(rsl::ceil(x), x) << x;
        EXPECT_EQ(rsl::round(x), x) << x;
    }
}

TEST(RslMath, CeilIsTheSmallestIntegerNotBelow) {
    EXPECT_EQ(rsl::ceil(-1.0f), -1.0f);
    EXPECT_EQ(rsl::ceil(-1.5f), -1.0f);
    EXPECT_EQ(rsl::ceil(-0.5f), 0.0f);
    EXPECT_EQ(rsl::ceil(1.2f), 2.0f);
    EXPECT_EQ(rsl::ceil(3.0f), 3.0f);
    EXPECT_EQ(rsl::ceil(1e-30f), 1.0f);
}

TEST(RslMath, RoundHalvesAwayFromZero) {
    EXPECT_EQ(rsl::round(0.5f), 1.0f);
    EXPECT_EQ(rsl::round(-0.5f), -1.0f);
    EXPECT_EQ(rsl::round(1.5f), 2.0f);
    EXPECT_EQ(rsl::round(2.5f), 3.0f);  // not 2: away from zero, not to even
    EXPECT_EQ(rsl::round(-2.5f), -3.0f);
    EXPECT_EQ(rsl::round(1.4999999f), 1.0f);
    EXPECT_EQ(rsl::round(-1.7f), -2.0f);
    // 0.49999997 + 0.5 rounds to 1.0 in float, so floor(x + 0.5) would say 1; the answer is 0.
    EXPECT_EQ(rsl::round(0.49999997f), 0.0f);
    EXPECT_EQ(rsl::round(8388607.5f), 8388608.0f);
    EXPECT_TRUE(std::signbit(rsl::round(-0.25f)));  // keeps the sign of x
}

TEST(RslMath, SignOfZeroIsZero) {
    EXPECT_EQ(rsl::sign(0.0f), 0.0f);
    EXPECT_EQ(rsl::sign(-0.0f), 0.0f);
    EXPECT_EQ(rsl::sign(-3.0f), -1.0f);
    EXPECT_EQ(rsl::sign(1e-30f), 1.0f);
    EXPECT_EQ(rsl::sign(-kDenormMin), -1.0f);
    EXPECT_EQ(rsl::abs(-2.5f), 2.5f);
    EXPECT_EQ(rsl::abs(-0.0f), 0.0f);
}

// ---------------------------------------------------------------------------------------------
// mod

TEST(RslMath, ModHasTheSignOfTheDivisor) {
    EXPECT_EQ(rsl::mod(-1.0f, 3.0f), 2.0f);   // -1 - 3*floor(-1/3) = -1 + 3
    EXPECT_EQ(rsl::mod(1.0f, -3.0f), -2.0f);  // 1 - (-3)*floor(-1/3) = 1 - 3
    EXPECT_EQ(rsl::mod(5.5f, 2.0f), 1.5f);    // 5.5 - 2*2
    EXPECT_EQ(rsl::mod(-5.5f, 2.0f), 0.5f);   // -5.5 - 2*(-3)
    EXPECT_EQ(rsl::mod(-5.5f, -2.0f), -1.5f); // -5.5 - (-2)*2
    EXPECT_EQ(rsl::mod(7.0f, 2.5f), 2.0f);    // 7 - 2.5*2
    EXPECT_EQ(rsl::mod(3.0f, 3.0f), 0.0f);
    EXPECT_EQ(rsl::mod(-3.0f, 3.0f), 0.0f);
    EXPECT_EQ(rsl::mod(8388608.0f, 3.0f), 2.0f);  // 2^23 = 3*2796202 + 2
}

TEST(RslMath, ModByZeroIsZero) {
    EXPECT_EQ(rsl::mod(1.0f, 0.0f), 0.0f);
    EXPECT_EQ(rsl::mod(-1.0f, -0.0f), 0.0f);
    EXPECT_EQ(rsl::mod(0.0f, 0.0f), 0.0f);
    EXPECT_EQ(rsl::mod(FLT_MAX, 0.0f), 0.0f);
}

TEST(RslMath, ModOfAQuotientWithoutFractionBitsIsZero) {
    EXPECT_EQ(rsl::mod(1e30f, 3.0f), 0.0f);
    EXPECT_EQ(rsl::mod(1.0f, 1e-30f), 0.0f);  // 1/1e-30 is 1e30
    EXPECT_EQ(rsl::mod(FLT_MAX, FLT_MIN), 0.0f);  // the quotient overflows
}

TEST(RslMath, ModStaysInsideItsRange) {
    // -1e-8 - 1*floor(-1e-8) = 1 - 1e-8, which rounds to 1.0 in float; the rule folds it to 0.
    EXPECT_EQ(rsl::mod(-1e-8f, 1.0f), 0.0f);
    EXPECT_EQ(rsl::mod(1e-8f, -1.0f), 0.0f);
    Random rnd(20240611u);
    for (float b : {1.0f, 0.1f, 3.0f, -2.5f, 1e-3f, 7.77f}) {
        for (int i = 0; i < 20000; ++i) {
            const float a = rnd.in(-1000.0f, 1000.0f) * (i % 2 ? 1.0f : 1e-6f);
            const float r = rsl::mod(a, b);
            if (b > 0) {
                ASSERT_TRUE(r >= 0.0f && r < b) << "mod(" << a << ", " << b << ") = " << r;
            } else {
                ASSERT_TRUE(r <= 0.0f && r > b) << "mod(" << a << ", " << b << ") = " << r;
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// min, max, clamp, mix, step, smoothstep

TEST(RslMath, MinMaxClampWorkPerComponent) {
    EXPECT_EQ(rsl::min(1.0f, 2.0f), 1.0f);
    EXPECT_EQ(rsl::max(1.0f, 2.0f), 2.0f);
    EXPECT_EQ(rsl::clamp(5.0f, 0.0f, 1.0f), 1.0f);
    EXPECT_EQ(rsl::clamp(-5.0f, 0.0f, 1.0f), 0.0f);
    EXPECT_EQ(rsl::clamp(0.25f, 0.0f, 1.0f), 0.25f);
    EXPECT_EQ(rsl::clamp(0.5f, 1.0f, 0.0f), 0.0f);  // lo > hi: min(max(0.5, 1), 0) = 0
    EXPECT_EQ(rsl::min(Vec3(1, 5, -2), Vec3(3, 4, -1)), Vec3(1, 4, -2));
    EXPECT_EQ(rsl::max(Vec3(1, 5, -2), Vec3(3, 4, -1)), Vec3(3, 5, -1));
    EXPECT_EQ(rsl::clamp(Vec3(-1, 0.5f, 2), Vec3(0), Vec3(1)), Vec3(0, 0.5f, 1));
}

TEST(RslMath, MixIsExactAtTheEnds) {
    EXPECT_EQ(rsl::mix(2.0f, 7.0f, 0.0f), 2.0f);
    EXPECT_EQ(rsl::mix(2.0f, 7.0f, 1.0f), 7.0f);
    EXPECT_EQ(rsl::mix(0.1f, 0.3f, 1.0f), 0.3f);  // 0.1*0 + 0.3*1: no a + t*(b-a) rounding
    EXPECT_EQ(rsl::mix(2.0f, 7.0f, 0.5f), 4.5f);
    EXPECT_EQ(rsl::mix(2.0f, 6.0f, 2.0f), 10.0f);  // t is not clamped: 2*(-1) + 6*2
    EXPECT_EQ(rsl::mix(Vec3(0, 2, 4), Vec3(4, 2, 0), 0.25f), Vec3(1, 2, 3));
}

TEST(RslMath, StepIsOneAtTheEdge) {
    EXPECT_EQ(rsl::step(1.0f, 1.0f), 1.0f);
    EXPECT_EQ(rsl::step(1.0f, 0.99999994f), 0.0f);
    EXPECT_EQ(rsl::step(1.0f, 2.0f), 1.0f);
    EXPECT_EQ(rsl::step(0.0f, -0.0f), 1.0f);  // -0 is not below 0
}

TEST(RslMath, SmoothstepIsTheHermiteBetweenItsEdges) {
    EXPECT_EQ(rsl::smoothstep(0.0f, 1.0f, 0.5f), 0.5f);       // 0.25*(3-1)
    EXPECT_EQ(rsl::smoothstep(0.0f, 1.0f, 0.25f), 0.15625f);  // 0.0625*(3-0.5)
    EXPECT_EQ(rsl::smoothstep(0.0f, 2.0f, 1.0f), 0.5f);
    EXPECT_EQ(rsl::smoothstep(1.0f, 2.0f, 0.5f), 0.0f);
    EXPECT_EQ(rsl::smoothstep(1.0f, 2.0f, 1.0f), 0.0f);
    EXPECT_EQ(rsl::smoothstep(1.0f, 2.0f, 2.0f), 1.0f);
    EXPECT_EQ(rsl::smoothstep(1.0f, 2.0f, 9.0f), 1.0f);
    // b - a overflows here; the halves give t = 0.5.
    EXPECT_EQ(rsl::smoothstep(-FLT_MAX, FLT_MAX, 0.0f), 0.5f);
}

TEST(RslMath, DegenerateSmoothstepIsAStep) {
    EXPECT_EQ(rsl::smoothstep(1.0f, 1.0f, 0.5f), 0.0f);
    EXPECT_EQ(rsl::smoothstep(1.0f, 1.0f, 1.0f), 1.0f);
    EXPECT_EQ(rsl::smoothstep(2.0f, 1.0f, 1.5f), 0.0f);  // x < a
    EXPECT_EQ(rsl::smoothstep(2.0f, 1.0f, 2.0f), 1.0f);
    EXPECT_EQ(rsl::smoothstep(2.0f, 1.0f, 3.0f), 1.0f);
}

// ---------------------------------------------------------------------------------------------
// Powers, exponentials, logarithms

TEST(RslMath, SqrtOfANegativeIsZero) {
    EXPECT_EQ(rsl::sqrt(4.0f), 2.0f);
    EXPECT_EQ(rsl::sqrt(-4.0f), 0.0f);
    EXPECT_EQ(rsl::sqrt(-kDenormMin), 0.0f);
    EXPECT_EQ(rsl::sqrt(0.0f), 0.0f);
}

TEST(RslMath, InversesqrtOfZeroOrLessIsZero) {
    EXPECT_EQ(rsl::inversesqrt(4.0f), 0.5f);
    EXPECT_EQ(rsl::inversesqrt(0.0f), 0.0f);
    EXPECT_EQ(rsl::inversesqrt(-0.0f), 0.0f);
    EXPECT_EQ(rsl::inversesqrt(-1.0f), 0.0f);
}

TEST(RslMath, PowFollowsItsRules) {
    EXPECT_FLOAT_EQ(rsl::pow(2.0f, 10.0f), 1024.0f);
    EXPECT_FLOAT_EQ(rsl::pow(-2.0f, 3.0f), -8.0f);  // integer exponent: defined for x < 0
    EXPECT_FLOAT_EQ(rsl::pow(-2.0f, 2.0f), 4.0f);
    EXPECT_FLOAT_EQ(rsl::pow(9.0f, 0.5f), 3.0f);
    EXPECT_EQ(rsl::pow(0.0f, 0.0f), 1.0f);
    EXPECT_EQ(rsl::pow(-8.0f, 1.0f / 3.0f), 0.0f);  // x < 0, non-integer y
    EXPECT_EQ(rsl::pow(-2.0f, 0.5f), 0.0f);
    EXPECT_EQ(rsl::pow(0.0f, -1.0f), FLT_MAX);   // Inf, saturated
    EXPECT_EQ(rsl::pow(-0.0f, -1.0f), -FLT_MAX); // -Inf (odd exponent), saturated
    EXPECT_EQ(rsl::pow(10.0f, 100.0f), FLT_MAX);
    EXPECT_EQ(rsl::pow(-10.0f, 101.0f), -FLT_MAX);
}

TEST(RslMath, ExpAndLogSaturate) {
    EXPECT_EQ(rsl::exp(0.0f), 1.0f);
    EXPECT_NEAR(rsl::exp(1.0f), 2.7182818f, 1e-6f);
    EXPECT_EQ(rsl::exp(1000.0f), FLT_MAX);
    EXPECT_EQ(rsl::exp(-1000.0f), 0.0f);
    EXPECT_EQ(rsl::log(1.0f), 0.0f);
    EXPECT_NEAR(rsl::log(2.7182818f), 1.0f, 1e-6f);
    EXPECT_EQ(rsl::log(0.0f), -FLT_MAX);
    EXPECT_EQ(rsl::log(-1.0f), -FLT_MAX);
}

TEST(RslMath, LogWithABaseFollowsItsRules) {
    EXPECT_NEAR(rsl::log(8.0f, 2.0f), 3.0f, 1e-6f);
    EXPECT_NEAR(rsl::log(100.0f, 10.0f), 2.0f, 1e-6f);
    EXPECT_NEAR(rsl::log(0.25f, 0.5f), 2.0f, 1e-6f);
    EXPECT_EQ(rsl::log(5.0f, 1.0f), 0.0f);   // base 1
    EXPECT_EQ(rsl::log(5.0f, 0.0f), 0.0f);   // base <= 0
    EXPECT_EQ(rsl::log(5.0f, -2.0f), 0.0f);
    EXPECT_EQ(rsl::log(0.0f, 10.0f), -FLT_MAX);  // the limit at x -> 0+ for base > 1
    EXPECT_EQ(rsl::log(-3.0f, 0.5f), FLT_MAX);   // and for base < 1
}

// tan, exp, log and pow are the library's own too (in double, one rounding to float): within one
// ulp of long double over their ranges.
TEST(RslMath, TanExpLogPowAreWithinOneUlpOfLongDouble) {
    std::mt19937 rng(13);
    auto ulps = [](float got, long double want) {
        const float w = std::fabs(static_cast<float>(want));
        const float spacing =
            w == 0.0f ? kDenormMin : (w < FLT_MAX ? std::nextafter(w, INFINITY) - w : w - std::nextafter(w, 0.0f));
        return static_cast<double>(std::fabs(static_cast<long double>(got) - want) / spacing);
    };
    auto positive_float = [&rng] {  // uniform over the bit patterns of the positive finite floats
        for (;;) {
            const std::uint32_t u = static_cast<std::uint32_t>(rng()) & 0x7fffffffu;
            float f;
            std::memcpy(&f, &u, sizeof f);
            if (std::isfinite(f) && f > 0.0f) return f;
        }
    };
    std::uniform_real_distribution<double> angle(-1e5, 1e5), exponent(-103.0, 88.7), base(0.0, 10.0), power(-30.0, 30.0);
    double tan_worst = 0, exp_worst = 0, log_worst = 0, pow_worst = 0;
    for (int i = 0; i < 300000; ++i) {
        const float t = static_cast<float>(angle(rng)), e = static_cast<float>(exponent(rng)), l = positive_float();
        tan_worst = std::max(tan_worst, ulps(rsl::tan(t), tanl(t)));
        exp_worst = std::max(exp_worst, ulps(rsl::exp(e), expl(e)));
        log_worst = std::max(log_worst, ulps(rsl::log(l), logl(l)));
        const float x = static_cast<float>(base(rng)), y = static_cast<float>(power(rng));
        const long double want = powl(x, y);
        if (want < FLT_MAX) pow_worst = std::max(pow_worst, ulps(rsl::pow(x, y), want));
        // Negative bases with whole exponents.
        const float nx = -static_cast<float>(base(rng)), ny = std::round(static_cast<float>(power(rng)));
        const long double nwant = powl(nx, ny);
        if (std::fabs(nwant) < FLT_MAX) pow_worst = std::max(pow_worst, ulps(rsl::pow(nx, ny), nwant));
    }
    // Next to 1, where log and pow lose most if reduced carelessly.
    for (float x = 1.0f, k = 0; k < 5000; ++k, x = std::nextafter(x, 2.0f)) {
        log_worst = std::max({log_worst, ulps(rsl::log(x), logl(x)), ulps(rsl::log(2.0f - x), logl(2.0f - x))});
        pow_worst = std::max(pow_worst, ulps(rsl::pow(x, 1e6f), powl(x, 1e6f)));
    }
    EXPECT_LE(tan_worst, 1.0);
    EXPECT_LE(exp_worst, 1.0);
    EXPECT_LE(log_worst, 1.0);
    EXPECT_LE(pow_worst, 1.0);
    EXPECT_EQ(rsl::exp(0.0f), 1.0f);
    EXPECT_EQ(rsl::pow(2.0f, 10.0f), 1024.0f);
    EXPECT_EQ(rsl::pow(2.0f, -149.0f), kDenormMin);
    EXPECT_EQ(rsl::log(1.0f), 0.0f);
    EXPECT_EQ(rsl::log(kDenormMin), static_cast<float>(-149.0L * 0.693147180559945309417232121458176568L));
}

// pow's special cases as C99 (Annex F) gives them, under RSL's rules: an infinite result saturates
// to +-FLT_MAX, a NaN one is 0, and a negative base with a non-integer exponent gives 0.
TEST(RslMath, PowSpecialCasesFollowC99UnderTheRules) {
    const float inf = std::numeric_limits<float>::infinity();
    for (float x : {0.0f, -0.0f, 2.0f, -3.0f, inf, -inf, kNaN}) {
        EXPECT_EQ(rsl::pow(x, 0.0f), 1.0f) << x;
        EXPECT_EQ(rsl::pow(x, -0.0f), 1.0f) << x;
    }
    for (float y : {0.5f, -2.0f, inf, -inf, kNaN}) EXPECT_EQ(rsl::pow(1.0f, y), 1.0f) << y;
    EXPECT_EQ(rsl::pow(-1.0f, inf), 1.0f);
    EXPECT_EQ(rsl::pow(-1.0f, -inf), 1.0f);
    EXPECT_EQ(rsl::pow(-1.0f, 3.0f), -1.0f);
    EXPECT_EQ(rsl::pow(-1.0f, 4.0f), 1.0f);
    EXPECT_TRUE(same_bits(rsl::pow(-0.0f, 3.0f), -0.0f));  // odd exponent keeps the sign
    EXPECT_TRUE(same_bits(rsl::pow(-0.0f, 2.0f), 0.0f));
    EXPECT_TRUE(same_bits(rsl::pow(-0.0f, 0.5f), 0.0f));
    EXPECT_EQ(rsl::pow(-0.0f, -3.0f), -FLT_MAX);  // -Inf, saturated
    EXPECT_EQ(rsl::pow(-0.0f, -2.0f), FLT_MAX);
    EXPECT_EQ(rsl::pow(0.0f, -inf), FLT_MAX);
    EXPECT_TRUE(same_bits(rsl::pow(0.0f, inf), 0.0f));
    EXPECT_TRUE(same_bits(rsl::pow(0.5f, inf), 0.0f));
    EXPECT_EQ(rsl::pow(0.5f, -inf), FLT_MAX);
    EXPECT_EQ(rsl::pow(-2.0f, inf), FLT_MAX);
    EXPECT_TRUE(same_bits(rsl::pow(-2.0f, -inf), 0.0f));
    EXPECT_TRUE(same_bits(rsl::pow(-inf, -3.0f), -0.0f));
    EXPECT_TRUE(same_bits(rsl::pow(-inf, -2.0f), 0.0f));
    EXPECT_EQ(rsl::pow(-inf, 3.0f), -FLT_MAX);
    EXPECT_EQ(rsl::pow(-inf, 2.0f), FLT_MAX);
    EXPECT_TRUE(same_bits(rsl::pow(inf, -1.0f), 0.0f));
    EXPECT_EQ(rsl::pow(inf, 0.5f), FLT_MAX);
    EXPECT_EQ(rsl::pow(-2.0f, 0.5f), 0.0f);       // the rule, not NaN
    EXPECT_EQ(rsl::pow(kNaN, 2.0f), 0.0f);        // NaN results are 0
    EXPECT_EQ(rsl::pow(2.0f, kNaN), 0.0f);
    EXPECT_EQ(rsl::pow(-8.0f, 16777217.0f), FLT_MAX);  // 2^24 + 1 rounds to 2^24, which is even
    EXPECT_EQ(rsl::pow(-1.0f, 16777216.0f), 1.0f);
    EXPECT_EQ(rsl::pow(-2.0f, -149.0f), -kDenormMin);
    EXPECT_TRUE(std::signbit(rsl::tan(-0.0f)));
    EXPECT_EQ(rsl::tan(kNaN), 0.0f);
    EXPECT_EQ(rsl::tan(inf), 0.0f);
    EXPECT_EQ(rsl::exp(kNaN), 0.0f);
    EXPECT_EQ(rsl::exp(-inf), 0.0f);
    EXPECT_EQ(rsl::exp(inf), FLT_MAX);
    EXPECT_EQ(rsl::log(inf), inf);
    EXPECT_EQ(rsl::log(kNaN), -FLT_MAX);
}

// ---------------------------------------------------------------------------------------------
// Trigonometry

TEST(RslMath, RadiansAndDegreesConvert) {
    EXPECT_NEAR(rsl::radians(180.0f), kPi, 1e-6f);
    EXPECT_NEAR(rsl::radians(-90.0f), -kPi / 2, 1e-6f);
    EXPECT_NEAR(rsl::degrees(kPi), 180.0f, 1e-4f);
    EXPECT_EQ(rsl::degrees(FLT_MAX), FLT_MAX);  // saturated
}

TEST(RslMath, TrigFunctionsMatchKnownValues) {
    EXPECT_NEAR(rsl::sin(kPi / 2), 1.0f, 1e-7f);
    EXPECT_NEAR(rsl::sin(kPi / 6), 0.5f, 1e-7f);
    EXPECT_EQ(rsl::cos(0.0f), 1.0f);
    EXPECT_NEAR(rsl::cos(kPi / 3), 0.5f, 1e-7f);
    EXPECT_NEAR(rsl::tan(kPi / 4), 1.0f, 1e-6f);
    EXPECT_NEAR(rsl::atan(1.0f), kPi / 4, 1e-7f);
}

// sin and cos are the library's own (reduced by pi/2 in double): within one ulp of long double
// sinl/cosl everywhere up to |x| = 1e5 (the rounding to float is half an ulp; the rest is below
// 1e-9), and the special values as libm gives them.
TEST(RslMath, SinAndCosAreWithinOneUlpOfLongDoubleUpToTenToTheFive) {
    std::mt19937 rng(7);
    auto ulps = [](float got, long double want) {
        const float w = std::fabs(static_cast<float>(want));
        const float spacing = w < 1e-30f ? std::nextafter(0.0f, 1.0f) : std::nextafter(w, INFINITY) - w;
        return static_cast<double>(std::fabs(static_cast<long double>(got) - want) / spacing);
    };
    double worst = 0;
    for (double range : {1.0, 7.0, 1e3, 1e5}) {
        std::uniform_real_distribution<double> pick(-range, range);
        for (int i = 0; i < 200000; ++i) {
            const float x = static_cast<float>(pick(rng));
            worst = std::max({worst, ulps(rsl::sin(x), sinl(x)), ulps(rsl::cos(x), cosl(x))});
        }
    }
    // Whole multiples of pi/2 as floats, where the reduction cancels most.
    for (int k = -60000; k <= 60000; k += 7) {
        const float x = static_cast<float>(k * 1.5707963267948966);
        worst = std::max({worst, ulps(rsl::sin(x), sinl(x)), ulps(rsl::cos(x), cosl(x))});
    }
    EXPECT_LE(worst, 1.0);
    EXPECT_TRUE(std::signbit(rsl::sin(-0.0f)));
    EXPECT_EQ(rsl::sin(0.0f), 0.0f);
    EXPECT_EQ(rsl::cos(-0.0f), 1.0f);
    EXPECT_TRUE(std::isnan(rsl::sin(std::numeric_limits<float>::infinity())));
    EXPECT_TRUE(std::isnan(rsl::cos(-std::numeric_limits<float>::infinity())));
    EXPECT_TRUE(std::isnan(rsl::sin(std::numeric_limits<float>::quiet_NaN())));
    for (float huge : {1e20f, -3e38f, std::numeric_limits<float>::max()}) {
        EXPECT_LE(std::fabs(rsl::sin(huge)), 1.0f) << huge;
        EXPECT_LE(std::fabs(rsl::cos(huge)), 1.0f) << huge;
    }
}

// asin, acos, atan and atan2 are the library's own (runtime/rsl_math.h, worked in double with one
// rounding to float): within one ulp of long double everywhere, tiny and huge arguments included.
TEST(RslMath, InverseTrigIsWithinOneUlpOfLongDouble) {
    std::mt19937 rng(11);
    // |got - want| in units of the float spacing at |want| (the smallest denormal at zero).
    auto ulps = [](float got, long double want) {
        const float w = std::fabs(static_cast<float>(want));
        const float spacing =
            w == 0.0f ? kDenormMin : (w < FLT_MAX ? std::nextafter(w, INFINITY) - w : w - std::nextafter(w, 0.0f));
        return static_cast<double>(std::fabs(static_cast<long double>(got) - want) / spacing);
    };
    auto any_float = [&rng] {  // uniform over the bit patterns: every binade of either sign
        for (;;) {
            const std::uint32_t u = static_cast<std::uint32_t>(rng());
            float f;
            std::memcpy(&f, &u, sizeof f);
            if (std::isfinite(f)) return f;
        }
    };
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    double asin_worst = 0, acos_worst = 0, atan_worst = 0, atan2_worst = 0;
    for (int i = 0; i < 300000; ++i) {
        const float x = unit(rng), w = unit(rng), y = any_float(), z = any_float();
        asin_worst = std::max(asin_worst, ulps(rsl::asin(x), asinl(x)));
        acos_worst = std::max(acos_worst, ulps(rsl::acos(x), acosl(x)));
        atan_worst = std::max({atan_worst, ulps(rsl::atan(y), atanl(y)), ulps(rsl::atan(x), atanl(x))});
        atan2_worst = std::max({atan2_worst, ulps(rsl::atan(y, z), atan2l(y, z)), ulps(rsl::atan(x, w), atan2l(x, w))});
    }
    // Next to +-1, where asin and acos are steepest, and every tiny binade.
    for (float x = 1.0f, k = 0; k < 20000; ++k, x = std::nextafter(x, 0.0f))
        for (float s : {x, -x}) {
            asin_worst = std::max(asin_worst, ulps(rsl::asin(s), asinl(s)));
            acos_worst = std::max(acos_worst, ulps(rsl::acos(s), acosl(s)));
        }
    for (float x = kDenormMin; x < 1e-3f; x = std::max(x * 1.37f, std::nextafter(x, 1.0f))) {
        asin_worst = std::max(asin_worst, ulps(rsl::asin(x), asinl(x)));
        atan_worst = std::max(atan_worst, ulps(rsl::atan(-x), atanl(-x)));
    }
    EXPECT_LE(asin_worst, 1.0);
    EXPECT_LE(acos_worst, 1.0);
    EXPECT_LE(atan_worst, 1.0);
    EXPECT_LE(atan2_worst, 1.0);
}

// The special values as C99's Annex F (and glibc) gives them, the values being the floats nearest
// the multiples of pi.
TEST(RslMath, InverseTrigSpecialValuesFollowC99) {
    const float inf = std::numeric_limits<float>::infinity();
    const float pi = static_cast<float>(3.14159265358979323846264338327950288L);
    const float half_pi = static_cast<float>(1.57079632679489661923132169163975144L);
    const float quarter_pi = static_cast<float>(0.785398163397448309615660845819875721L);
    const float three_quarter_pi = static_cast<float>(2.35619449019234492884698253745962716L);
    EXPECT_TRUE(same_bits(rsl::asin(0.0f), 0.0f));
    EXPECT_TRUE(same_bits(rsl::asin(-0.0f), -0.0f));
    EXPECT_EQ(rsl::asin(1.0f), half_pi);
    EXPECT_EQ(rsl::asin(-1.0f), -half_pi);
    EXPECT_TRUE(same_bits(rsl::acos(1.0f), 0.0f));
    EXPECT_EQ(rsl::acos(-1.0f), pi);
    EXPECT_EQ(rsl::acos(0.0f), half_pi);
    EXPECT_EQ(rsl::acos(-0.0f), half_pi);
    EXPECT_TRUE(same_bits(rsl::atan(-0.0f), -0.0f));
    EXPECT_EQ(rsl::atan(inf), half_pi);
    EXPECT_EQ(rsl::atan(-inf), -half_pi);
    EXPECT_EQ(rsl::atan(1.0f), quarter_pi);
    EXPECT_TRUE(same_bits(rsl::atan(kDenormMin), kDenormMin));  // atan(x) ~ x - x^3/3
    EXPECT_EQ(rsl::atan(0.0f, -1.0f), pi);
    EXPECT_EQ(rsl::atan(-0.0f, -1.0f), -pi);
    EXPECT_TRUE(same_bits(rsl::atan(-0.0f, 1.0f), -0.0f));
    EXPECT_EQ(rsl::atan(1.0f, -0.0f), half_pi);
    EXPECT_EQ(rsl::atan(-1.0f, 0.0f), -half_pi);
    EXPECT_EQ(rsl::atan(inf, inf), quarter_pi);
    EXPECT_EQ(rsl::atan(inf, -inf), three_quarter_pi);
    EXPECT_EQ(rsl::atan(-inf, -inf), -three_quarter_pi);
    EXPECT_EQ(rsl::atan(-inf, 5.0f), -half_pi);
    EXPECT_TRUE(same_bits(rsl::atan(1.0f, inf), 0.0f));
    EXPECT_TRUE(same_bits(rsl::atan(-1.0f, inf), -0.0f));
    EXPECT_EQ(rsl::atan(1.0f, -inf), pi);
    EXPECT_EQ(rsl::atan(-1.0f, -inf), -pi);
    EXPECT_EQ(rsl::atan(FLT_MAX, kDenormMin), half_pi);
    EXPECT_TRUE(same_bits(rsl::atan(kDenormMin, FLT_MAX), 0.0f));  // underflows
    for (float nan_case : {rsl::asin(kNaN), rsl::acos(kNaN), rsl::atan(kNaN), rsl::atan(kNaN, 1.0f), rsl::atan(1.0f, kNaN),
                           rsl::atan(kNaN, 0.0f), rsl::atan(0.0f, kNaN)})
        EXPECT_TRUE(std::isnan(nan_case));
}

TEST(RslMath, AsinAndAcosClampTheirArgument) {
    EXPECT_EQ(rsl::asin(1.0000001f), rsl::asin(1.0f));
    EXPECT_NEAR(rsl::asin(1.0000001f), kPi / 2, 1e-6f);
    EXPECT_EQ(rsl::asin(-2.0f), rsl::asin(-1.0f));
    EXPECT_EQ(rsl::acos(-1.0000001f), rsl::acos(-1.0f));
    EXPECT_NEAR(rsl::acos(-1.0000001f), kPi, 1e-6f);
    EXPECT_EQ(rsl::acos(2.0f), 0.0f);
    EXPECT_NEAR(rsl::acos(0.5f), kPi / 3, 1e-6f);
}

TEST(RslMath, AtanOfZeroOverZeroIsZero) {
    // IEEE atan2 gives +-pi for a -0 x; the rule is 0 for every signed zero.
    EXPECT_EQ(rsl::atan(0.0f, 0.0f), 0.0f);
    EXPECT_EQ(rsl::atan(-0.0f, 0.0f), 0.0f);
    EXPECT_EQ(rsl::atan(0.0f, -0.0f), 0.0f);
    EXPECT_EQ(rsl::atan(-0.0f, -0.0f), 0.0f);
    EXPECT_NEAR(rsl::atan(1.0f, 1.0f), kPi / 4, 1e-7f);
    EXPECT_NEAR(rsl::atan(0.0f, -1.0f), kPi, 1e-6f);
    EXPECT_NEAR(rsl::atan(-1.0f, 0.0f), -kPi / 2, 1e-6f);
    EXPECT_NEAR(rsl::atan(1.0f, -1.0f), 3 * kPi / 4, 1e-6f);
}

// ---------------------------------------------------------------------------------------------
// Division

TEST(RslMath, DivisionByZeroIsZero) {
    EXPECT_EQ(rsl::safe_div(1.0f, 0.0f), 0.0f);
    EXPECT_EQ(rsl::safe_div(-1.0f, -0.0f), 0.0f);
    EXPECT_EQ(rsl::safe_div(0.0f, 0.0f), 0.0f);
    EXPECT_EQ(rsl::safe_div(6.0f, 3.0f), 2.0f);
    EXPECT_EQ(rsl::safe_div(1e30f, 1e-30f), FLT_MAX);  // overflow saturates
    EXPECT_EQ(rsl::safe_div(-1e30f, 1e-30f), -FLT_MAX);
    EXPECT_EQ(rsl::safe_div(Vec3(1, 2, 3), Vec3(2, 0, -3)), Vec3(0.5f, 0, -1));
    EXPECT_EQ(rsl::safe_div(Vec3(1, 2, 3), 0.0f), Vec3(0));
    EXPECT_EQ(rsl::safe_div(Vec3(1, 2, 3), 2.0f), Vec3(0.5f, 1, 1.5f));
}

// ---------------------------------------------------------------------------------------------
// Geometry

TEST(RslMath, DotCrossAndLength) {
    EXPECT_EQ(rsl::dot(Vec3(1, 2, 3), Vec3(4, 5, 6)), 32.0f);  // 4 + 10 + 18
    EXPECT_EQ(rsl::cross(Vec3(1, 0, 0), Vec3(0, 1, 0)), Vec3(0, 0, 1));
    EXPECT_EQ(rsl::cross(Vec3(0, 1, 0), Vec3(1, 0, 0)), Vec3(0, 0, -1));
    EXPECT_EQ(rsl::cross(Vec3(1, 2, 3), Vec3(4, 5, 6)), Vec3(-3, 6, -3));  // (12-15, 12-6, 5-8)
    EXPECT_EQ(rsl::length(Vec3(3, 4, 0)), 5.0f);
    EXPECT_EQ(rsl::length(Vec3(0)), 0.0f);
    EXPECT_EQ(rsl::distance(Vec3(1, 1, 1), Vec3(4, 5, 1)), 5.0f);
    EXPECT_EQ(rsl::xcomp(Vec3(1, 2, 3)), 1.0f);
    EXPECT_EQ(rsl::ycomp(Vec3(1, 2, 3)), 2.0f);
    EXPECT_EQ(rsl::zcomp(Vec3(1, 2, 3)), 3.0f);
}

TEST(RslMath, LengthNeitherOverflowsNorUnderflows) {
    EXPECT_EQ(rsl::length(Vec3(1e30f, 0, 0)), 1e30f);  // 1e60 overflows a float
    EXPECT_EQ(rsl::length(Vec3(0, -1e-30f, 0)), 1e-30f);  // 1e-60 underflows to 0
    EXPECT_NEAR(rsl::length(Vec3(3e-30f, 4e-30f, 0)), 5e-30f, 1e-36f);
    EXPECT_NEAR(rsl::length(Vec3(3e20f, 0, 4e20f)), 5e20f, 1e14f);
    EXPECT_EQ(rsl::length(Vec3(kDenormMin, 0, 0)), kDenormMin);
    // sqrt(2)*FLT_MAX does not fit: saturated.
    EXPECT_EQ(rsl::length(Vec3(FLT_MAX, -FLT_MAX, 0)), FLT_MAX);
    EXPECT_EQ(rsl::distance(Vec3(-FLT_MAX, 0, 0), Vec3(FLT_MAX, 0, 0)), FLT_MAX);
}

TEST(RslMath, NormalizeOfZeroIsZero) {
    EXPECT_EQ(rsl::normalize(Vec3(0)), Vec3(0));
    EXPECT_EQ(rsl::normalize(Vec3(-0.0f, 0.0f, -0.0f)), Vec3(0));
    EXPECT_TRUE(near(rsl::normalize(Vec3(3, 0, 4)), Vec3(0.6f, 0, 0.8f), 1e-7f));
    EXPECT_EQ(rsl::normalize(Vec3(1e-30f, 0, 0)), Vec3(1, 0, 0));
    EXPECT_EQ(rsl::normalize(Vec3(kDenormMin, 0, 0)), Vec3(1, 0, 0));
    EXPECT_EQ(rsl::normalize(Vec3(0, 1e30f, 0)), Vec3(0, 1, 0));
    const float h = 0.70710678f;  // 1/sqrt(2)
    EXPECT_TRUE(near(rsl::normalize(Vec3(FLT_MAX, FLT_MAX, 0)), Vec3(h, h, 0), 1e-7f));
    EXPECT_TRUE(near(rsl::normalize(Vec3(-1e-40f, 1e-40f, 0)), Vec3(-h, h, 0), 1e-6f));
}

TEST(RslMath, FaceforwardFacesAgainstI) {
    const Vec3 N(0, 0, 1);
    EXPECT_EQ(rsl::faceforward(N, Vec3(0, 0, -1), N), N);    // I heads into the surface: keep N
    EXPECT_EQ(rsl::faceforward(N, Vec3(1, 0, 1), N), -N);    // I heads the way N points: flip
    EXPECT_EQ(rsl::faceforward(N, Vec3(1, 0, 0), N), -N);    // rule: perpendicular I gives -N
    EXPECT_EQ(rsl::faceforward(N, Vec3(0, 0, 1), -N), N);    // Nref decides, not N
}

TEST(RslMath, ReflectMirrorsAboutN) {
    EXPECT_EQ(rsl::reflect(Vec3(1, -1, 0), Vec3(0, 1, 0)), Vec3(1, 1, 0));  // I - 2*(-1)*N
    EXPECT_EQ(rsl::reflect(Vec3(0, 0, -1), Vec3(0, 0, 1)), Vec3(0, 0, 1));
}

TEST(RslMath, RefractFollowsSnell) {
    const Vec3 N(0, 0, 1);
    const float eta = 1.0f / 1.5f;  // air into glass
    // Normal incidence goes straight through: IdotN = -1, k = 1, T = eta*I - (1 - eta)*N = -N.
    EXPECT_TRUE(near(rsl::refract(Vec3(0, 0, -1), N, eta), Vec3(0, 0, -1), 1e-7f));
    // 45 degrees: IdotN = -0.7071068, k = 1 - (4/9)*(1/2) = 7/9, sqrt(k) = 0.8819171;
    // T = (eta*0.7071068, 0, -eta*0.7071068) - (-0.4714045 + 0.8819171)*N = (0.4714045, 0, -0.8819171),
    // and sin(t) = 0.4714045 = sin(45)/1.5 as Snell says.
    const float s = 0.70710678f;
    EXPECT_TRUE(near(rsl::refract(Vec3(s, 0, -s), N, eta), Vec3(0.4714045f, 0, -0.8819171f), 1e-6f));
    // eta 1 leaves I alone: k = IdotN^2, T = I - (IdotN + |IdotN|)*N = I.
    EXPECT_TRUE(near(rsl::refract(Vec3(s, 0, -s), N, 1.0f), Vec3(s, 0, -s), 1e-6f));
    // Glass to air at 60 degrees: k = 1 - 2.25*(1 - 0.25) = -0.6875 < 0, total internal reflection.
    EXPECT_EQ(rsl::refract(Vec3(0.8660254f, 0, -0.5f), N, 1.5f), Vec3(0));
}

TEST(RslMath, FresnelAtNormalIncidence) {
    float Kr = -1, Kt = -1;
    // ((eta-1)/(eta+1))^2: for eta = 1/1.5, ((-1/3)/(5/3))^2 = 1/25.
    rsl::fresnel(Vec3(0, 0, -1), Vec3(0, 0, 1), 1.0f / 1.5f, Kr, Kt);
    EXPECT_NEAR(Kr, 0.04f, 1e-6f);
    EXPECT_NEAR(Kt, 0.96f, 1e-6f);
    // The same from the glass side: (0.5/2.5)^2.
    rsl::fresnel(Vec3(0, 0, -1), Vec3(0, 0, 1), 1.5f, Kr, Kt);
    EXPECT_NEAR(Kr, 0.04f, 1e-6f);
    // No interface, no reflection.
    rsl::fresnel(Vec3(0, 0, -1), Vec3(0, 0, 1), 1.0f, Kr, Kt);
    EXPECT_EQ(Kr, 0.0f);
    EXPECT_EQ(Kt, 1.0f);
}

TEST(RslMath, FresnelAtAnAngleAveragesBothPolarisations) {
    // Air into glass (eta = 1/1.5) at 45 degrees: ci = 0.7071068, sin^2(t) = (4/9)*(1/2) = 2/9,
    // ct = sqrt(7/9) = 0.8819171, eta*ci = 0.4714045, eta*ct = 0.5879447.
    // rs = (0.4714045 - 0.8819171)/(0.4714045 + 0.8819171) = -0.3033370, rs^2 = 0.0920134;
    // rp = (0.7071068 - 0.5879447)/(0.7071068 + 0.5879447) = 0.0920134, rp^2 = 0.0084665;
    // Kr = (0.0920134 + 0.0084665)/2 = 0.0502399.
    float Kr = 0, Kt = 0;
    const float s = 0.70710678f;
    rsl::fresnel(Vec3(s, 0, -s), Vec3(0, 0, 1), 1.0f / 1.5f, Kr, Kt);
    EXPECT_NEAR(Kr, 0.0502399f, 1e-6f);
    EXPECT_FLOAT_EQ(Kr + Kt, 1.0f);
    // I and N need not be unit length, and I may come from either side.
    float Kr2 = 0, Kt2 = 0;
    rsl::fresnel(Vec3(3, 0, -3), Vec3(0, 0, 0.5f), 1.0f / 1.5f, Kr2, Kt2);
    EXPECT_NEAR(Kr2, Kr, 1e-6f);
    rsl::fresnel(Vec3(s, 0, s), Vec3(0, 0, 1), 1.0f / 1.5f, Kr2, Kt2);
    EXPECT_NEAR(Kr2, Kr, 1e-6f);
}

TEST(RslMath, FresnelTotalInternalReflection) {
    // Glass to air (eta = 1.5) at 60 degrees: sin^2(t) = 2.25*0.75 = 1.6875 > 1.
    float Kr = 0, Kt = 1;
    Vec3 R, T(1);
    const Vec3 I(0.8660254f, 0, -0.5f), N(0, 0, 1);
    rsl::fresnel(I, N, 1.5f, Kr, Kt, R, T);
    EXPECT_EQ(Kr, 1.0f);
    EXPECT_EQ(Kt, 0.0f);
    EXPECT_EQ(T, Vec3(0));
    EXPECT_EQ(R, rsl::reflect(I, N));
}

TEST(RslMath, FresnelAtGrazingReflectsEverything) {
    float Kr = 0, Kt = 1;
    rsl::fresnel(Vec3(1, 0, 0), Vec3(0, 0, 1), 1.0f / 1.5f, Kr, Kt);  // I along the surface
    EXPECT_EQ(Kr, 1.0f);
    EXPECT_EQ(Kt, 0.0f);
    rsl::fresnel(Vec3(0), Vec3(0, 0, 1), 1.0f / 1.5f, Kr, Kt);  // zero I counts as grazing
    EXPECT_EQ(Kr, 1.0f);
    rsl::fresnel(Vec3(1, 0, 0), Vec3(0, 0, 1), 0.0f, Kr, Kt);  // even for eta 0 (limit, not 0/0)
    EXPECT_EQ(Kr, 1.0f);
}

TEST(RslMath, FresnelAlsoGivesTheRays) {
    float Kr = 0, Kt = 0;
    Vec3 R, T;
    const float s = 0.70710678f;
    const Vec3 I(s, 0, -s), N(0, 0, 1);
    rsl::fresnel(I, N, 1.0f / 1.5f, Kr, Kt, R, T);
    EXPECT_EQ(R, rsl::reflect(I, N));
    EXPECT_EQ(T, rsl::refract(I, N, 1.0f / 1.5f));
    EXPECT_TRUE(near(R, Vec3(s, 0, s), 1e-7f));
}

TEST(RslMath, ComponentIndicesAreClamped) {
    Vec3 v(1, 2, 3);
    EXPECT_EQ(rsl::comp(v, 0), 1.0f);
    EXPECT_EQ(rsl::comp(v, 2), 3.0f);
    EXPECT_EQ(rsl::comp(v, -1), 1.0f);
    EXPECT_EQ(rsl::comp(v, 7), 3.0f);
    rsl::setcomp(v, 9, 5.0f);
    EXPECT_EQ(v, Vec3(1, 2, 5));
    EXPECT_EQ(rsl::clamp_index(1.7f, 2), 1);  // truncated
    EXPECT_EQ(rsl::clamp_index(2.0f, 2), 2);
    EXPECT_EQ(rsl::clamp_index(-3.0f, 2), 0);
    EXPECT_EQ(rsl::clamp_index(1e30f, 3), 3);
    EXPECT_EQ(rsl::clamp_index(kNaN, 3), 0);
}

// ---------------------------------------------------------------------------------------------
// Color

TEST(RslMath, ColorSpaceNamesParse) {
    EXPECT_EQ(rsl::parse_color_space("rgb"), rsl::ColorSpace::Rgb);
    EXPECT_EQ(rsl::parse_color_space("hsv"), rsl::ColorSpace::Hsv);
    EXPECT_EQ(rsl::parse_color_space("hsl"), rsl::ColorSpace::Hsl);
    EXPECT_EQ(rsl::parse_color_space("XYZ"), rsl::ColorSpace::Xyz);
    EXPECT_EQ(rsl::parse_color_space("xyz"), rsl::ColorSpace::Xyz);
    EXPECT_EQ(rsl::parse_color_space("xyY"), rsl::ColorSpace::XyY);
    EXPECT_EQ(rsl::parse_color_space("YIQ"), rsl::ColorSpace::Yiq);
    EXPECT_EQ(rsl::parse_color_space("RGB"), std::nullopt);
    EXPECT_EQ(rsl::parse_color_space("cmy"), std::nullopt);
    EXPECT_EQ(rsl::parse_color_space(""), std::nullopt);
}

TEST(RslMath, RgbToHsvHandValues) {
    using rsl::ColorSpace;
    EXPECT_TRUE(near(rsl::ctransform(ColorSpace::Hsv, Vec3(1, 0, 0)), Vec3(0, 1, 1), 1e-7f));
    EXPECT_TRUE(near(rsl::ctransform(ColorSpace::Hsv, Vec3(0, 1, 0)), Vec3(1.0f / 3, 1, 1), 1e-7f));
    EXPECT_TRUE(near(rsl::ctransform(ColorSpace::Hsv, Vec3(0, 0, 1)), Vec3(2.0f / 3, 1, 1), 1e-7f));
    EXPECT_TRUE(near(rsl::ctransform(ColorSpace::Hsv, Vec3(1, 1, 0)), Vec3(1.0f / 6, 1, 1), 1e-7f));
    // Magenta: red is largest, (g - b)/chroma = -1 sixth, wrapped to 5/6.
    EXPECT_TRUE(near(rsl::ctransform(ColorSpace::Hsv, Vec3(1, 0, 1)), Vec3(5.0f / 6, 1, 1), 1e-7f));
    // v = 0.5, chroma 0.25, s = 0.25/0.5.
    EXPECT_TRUE(near(rsl::ctransform(ColorSpace::Hsv, Vec3(0.5f, 0.25f, 0.25f)), Vec3(0, 0.5f, 0.5f), 1e-7f));
    // Grays have hue 0 and saturation 0.
    EXPECT_EQ(rsl::ctransform(ColorSpace::Hsv, Vec3(0.25f)), Vec3(0, 0, 0.25f));
    EXPECT_EQ(rsl::ctransform(ColorSpace::Hsv, Vec3(0)), Vec3(0));
    EXPECT_EQ(rsl::ctransform(ColorSpace::Hsv, Vec3(1)), Vec3(0, 0, 1));
}

TEST(RslMath, HsvHueIsTakenModuloOne) {
    using rsl::ColorSpace;
    EXPECT_TRUE(near(rsl::to_rgb(ColorSpace::Hsv, Vec3(1, 1, 1)), Vec3(1, 0, 0), 1e-6f));
    EXPECT_TRUE(near(rsl::to_rgb(ColorSpace::Hsv, Vec3(-2.0f / 3, 1, 1)), Vec3(0, 1, 0), 1e-6f));
    EXPECT_TRUE(near(rsl::to_rgb(ColorSpace::Hsv, Vec3(0.5f, 1, 0.5f)), Vec3(0, 0.5f, 0.5f), 1e-6f));  // cyan
}

TEST(RslMath, RgbToHslHandValues) {
    using rsl::ColorSpace;
    EXPECT_TRUE(near(rsl::ctransform(ColorSpace::Hsl, Vec3(1, 0, 0)), Vec3(0, 1, 0.5f), 1e-7f));
    EXPECT_EQ(rsl::ctransform(ColorSpace::Hsl, Vec3(1)), Vec3(0, 0, 1));
    EXPECT_EQ(rsl::ctransform(ColorSpace::Hsl, Vec3(0)), Vec3(0));
    // l = (0.75 + 0.25)/2 = 0.5, chroma 0.5, s = 0.5/(1 - |0|) = 0.5.
    EXPECT_TRUE(near(rsl::ctransform(ColorSpace::Hsl, Vec3(0.75f, 0.25f, 0.25f)), Vec3(0, 0.5f, 0.5f), 1e-7f));
    // l = 0.375, chroma 0.25, s = 0.25/(1 - |0.75 - 1|) = 1/3; green largest: hue 2/6.
    EXPECT_TRUE(near(rsl::ctransform(ColorSpace::Hsl, Vec3(0.25f, 0.5f, 0.25f)), Vec3(1.0f / 3, 1.0f / 3, 0.375f), 1e-7f));
}

TEST(RslMath, RgbToXyzUsesTheSrgbMatrix) {
    using rsl::ColorSpace;
    // White is the sum of the matrix's columns: (0.4124+0.3576+0.1805, 0.2126+0.7152+0.0722,
    // 0.0193+0.1192+0.9505), D65.
    EXPECT_TRUE(near(rsl::ctransform(ColorSpace::Xyz, Vec3(1)), Vec3(0.9505f, 1.0f, 1.089f), 1e-3f));
    EXPECT_TRUE(near(rsl::ctransform(ColorSpace::Xyz, Vec3(1, 0, 0)), Vec3(0.4124f, 0.2126f, 0.0193f), 1e-6f));
    EXPECT_TRUE(near(rsl::ctransform(ColorSpace::Xyz, Vec3(0, 0, 1)), Vec3(0.1805f, 0.0722f, 0.9505f), 1e-6f));
}

TEST(RslMath, RgbToXyyHandValues) {
    using rsl::ColorSpace;
    // White: x = 0.9505/3.0395 = 0.31272, y = 1/3.0395 = 0.32900, Y = 1.
    EXPECT_TRUE(near(rsl::ctransform(ColorSpace::XyY, Vec3(1)), Vec3(0.31272f, 0.32900f, 1.0f), 1e-5f));
    // Black takes the white's chromaticity.
    EXPECT_TRUE(near(rsl::ctransform(ColorSpace::XyY, Vec3(0)), Vec3(0.31272f, 0.32900f, 0.0f), 1e-5f));
    // Red: X+Y+Z = 0.4124+0.2126+0.0193 = 0.6443, x = 0.64007, y = 0.32997 (the sRGB red primary).
    EXPECT_TRUE(near(rsl::ctransform(ColorSpace::XyY, Vec3(1, 0, 0)), Vec3(0.64007f, 0.32997f, 0.2126f), 1e-5f));
}

TEST(RslMath, RgbToYiqUsesTheNtscMatrix) {
    using rsl::ColorSpace;
    EXPECT_TRUE(near(rsl::ctransform(ColorSpace::Yiq, Vec3(1)), Vec3(1, 0, 0), 1e-6f));  // grays have no chroma
    EXPECT_TRUE(near(rsl::ctransform(ColorSpace::Yiq, Vec3(1, 0, 0)), Vec3(0.299f, 0.596f, 0.211f), 1e-6f));
    EXPECT_TRUE(near(rsl::ctransform(ColorSpace::Yiq, Vec3(0, 1, 0)), Vec3(0.587f, -0.274f, -0.523f), 1e-6f));
}

TEST(RslMath, ColorRoundTripsThroughEverySpace) {
    using rsl::ColorSpace;
    Random rnd(7u);
    std::vector<Vec3> colors = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 0), Vec3(0, 1, 1),
                                Vec3(1, 0, 1), Vec3(0.5f), Vec3(0.2f, 0.4f, 0.9f)};
    for (int i = 0; i < 2000; ++i) colors.emplace_back(rnd.unit(), rnd.unit(), rnd.unit());
    for (ColorSpace space : {ColorSpace::Hsv, ColorSpace::Hsl, ColorSpace::Xyz, ColorSpace::XyY, ColorSpace::Yiq}) {
        for (const Vec3& c : colors) {
            const Vec3 there = rsl::ctransform(ColorSpace::Rgb, space, c);
            const Vec3 back = rsl::ctransform(space, ColorSpace::Rgb, there);
            ASSERT_TRUE(near(back, c, 1e-5f)) << "space " << static_cast<int>(space);
        }
    }
}

TEST(RslMath, CtransformBetweenTwoSpacesGoesThroughRgb) {
    using rsl::ColorSpace;
    const Vec3 hsv(2.0f / 3, 1, 1);  // blue
    EXPECT_TRUE(near(rsl::ctransform(ColorSpace::Hsv, ColorSpace::Xyz, hsv), Vec3(0.1805f, 0.0722f, 0.9505f), 1e-6f));
    EXPECT_TRUE(near(rsl::ctransform(ColorSpace::Hsv, ColorSpace::Hsl, hsv), Vec3(2.0f / 3, 1, 0.5f), 1e-6f));
    // The same space on both sides returns the color untouched, bit for bit.
    const Vec3 odd(0.1f, -7.0f, 1e30f);
    for (ColorSpace s : {ColorSpace::Rgb, ColorSpace::Hsv, ColorSpace::Hsl, ColorSpace::Xyz, ColorSpace::XyY,
                         ColorSpace::Yiq})
        EXPECT_EQ(rsl::ctransform(s, s, odd), odd);
}

// ---------------------------------------------------------------------------------------------
// Matrices

TEST(RslMath, MatricesUseRslOrder) {
    float m[16];
    for (int i = 0; i < 16; ++i) m[i] = static_cast<float>(i);
    const Mat4 M = rsl::matrix_from_rsl(m);
    EXPECT_EQ(rsl::comp(M, 0, 1), 1.0f);
    EXPECT_EQ(rsl::comp(M, 1, 0), 4.0f);
    EXPECT_EQ(rsl::comp(M, 3, 2), 14.0f);
    EXPECT_EQ(rsl::comp(M, 9, -2), 12.0f);  // clamped to (3, 0)
    float out[16];
    rsl::matrix_to_rsl(M, out);
    for (int i = 0; i < 16; ++i) EXPECT_EQ(out[i], m[i]);
    Mat4 S = M;
    rsl::setcomp(S, 2, 3, -1.0f);
    rsl::matrix_to_rsl(S, out);
    EXPECT_EQ(out[11], -1.0f);  // row 2, column 3
}

TEST(RslMath, TranslationSitsInTheBottomRow) {
    const Mat4 T = rsl::translate(kIdentity, Vec3(1, 2, 3));
    float out[16];
    rsl::matrix_to_rsl(T, out);
    const float want[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 2, 3, 1};
    for (int i = 0; i < 16; ++i) EXPECT_EQ(out[i], want[i]) << i;
    EXPECT_EQ(rsl::transform_point(T, Vec3(0)), Vec3(1, 2, 3));
    EXPECT_EQ(rsl::transform_point(T, Vec3(1, 1, 1)), Vec3(2, 3, 4));
}

TEST(RslMath, TransformPointDividesByW) {
    // m33 = 2: (2,4,6,1) * M = (2,4,6,2), divided by 2.
    const Mat4 half = rsl_matrix({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 2});
    EXPECT_EQ(rsl::transform_point(half, Vec3(2, 4, 6)), Vec3(1, 2, 3));
    // A perspective divide by z: column 3 is (0,0,1,0), so w = z.
    const Mat4 persp = rsl_matrix({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0});
    EXPECT_EQ(rsl::transform_point(persp, Vec3(2, 4, 2)), Vec3(1, 2, 1));
    // Rule: w == 0 skips the divide.
    EXPECT_EQ(rsl::transform_point(persp, Vec3(2, 4, 0)), Vec3(2, 4, 0));
}

TEST(RslMath, TransformVectorIgnoresTranslation) {
    const Mat4 M = rsl::translate(rsl::scale(kIdentity, Vec3(2, 3, 4)), Vec3(5, 6, 7));
    EXPECT_EQ(rsl::transform_vector(M, Vec3(1, 1, 1)), Vec3(2, 3, 4));
    EXPECT_EQ(rsl::transform_vector(rsl::translate(kIdentity, Vec3(9)), Vec3(1, 2, 3)), Vec3(1, 2, 3));
}

TEST(RslMath, TransformNormalUsesTheInverseTranspose) {
    const Mat4 S = rsl::scale(kIdentity, Vec3(2, 1, 1));
    EXPECT_EQ(rsl::transform_normal(S, Vec3(1, 0, 0)), Vec3(0.5f, 0, 0));
    // The plane x = y: tangent (1,1,0), normal (1,-1,0). Stretched in x, the tangent becomes
    // (2,1,0) and the normal (0.5,-1,0); their dot is 1 - 1 = 0, so the normal stays normal.
    const Vec3 t = rsl::transform_vector(S, Vec3(1, 1, 0));
    const Vec3 n = rsl::transform_normal(S, Vec3(1, -1, 0));
    EXPECT_EQ(t, Vec3(2, 1, 0));
    EXPECT_EQ(n, Vec3(0.5f, -1, 0));
    EXPECT_EQ(rsl::dot(t, n), 0.0f);
    // Translation does not move normals.
    EXPECT_EQ(rsl::transform_normal(rsl::translate(kIdentity, Vec3(3)), Vec3(0, 0, 1)), Vec3(0, 0, 1));
    // The hoisted form agrees.
    EXPECT_EQ(rsl::transform_normal_by_inverse(rsl::inverse(S), Vec3(1, -1, 0)), n);
    // Rule: a singular matrix flattens normals to zero.
    EXPECT_EQ(rsl::transform_normal(rsl::scale(kIdentity, Vec3(0, 1, 1)), Vec3(1, 0, 0)), Vec3(0));
}

TEST(RslMath, NewTransformsApplyFirst) {
    // translate(scale(I, 2), (1,0,0)): the origin is translated to (1,0,0), then scaled to (2,0,0).
    const Mat4 scale_then_translate = rsl::translate(rsl::scale(kIdentity, Vec3(2)), Vec3(1, 0, 0));
    EXPECT_EQ(rsl::transform_point(scale_then_translate, Vec3(0)), Vec3(2, 0, 0));
    // scale(translate(I, (1,0,0)), 2): the origin is scaled (stays), then translated to (1,0,0).
    const Mat4 translate_then_scale = rsl::scale(rsl::translate(kIdentity, Vec3(1, 0, 0)), Vec3(2));
    EXPECT_EQ(rsl::transform_point(translate_then_scale, Vec3(0)), Vec3(1, 0, 0));
    // A quarter turn about z, then the translation: (1,0,0) -> (0,1,0) -> (1,1,0).
    const Mat4 TR = rsl::rotate(rsl::translate(kIdentity, Vec3(1, 0, 0)), kPi / 2, Vec3(0, 0, 1));
    EXPECT_TRUE(near(rsl::transform_point(TR, Vec3(1, 0, 0)), Vec3(1, 1, 0), 1e-6f));
    // The translation first: the origin -> (1,0,0) -> (0,1,0).
    const Mat4 RT = rsl::translate(rsl::rotate(kIdentity, kPi / 2, Vec3(0, 0, 1)), Vec3(1, 0, 0));
    EXPECT_TRUE(near(rsl::transform_point(RT, Vec3(0)), Vec3(0, 1, 0), 1e-6f));
}

TEST(RslMath, RotateIsRightHandedAboutItsAxis) {
    const float q = kPi / 2;
    EXPECT_TRUE(near(rsl::transform_point(rsl::rotate(kIdentity, q, Vec3(0, 0, 1)), Vec3(1, 0, 0)), Vec3(0, 1, 0), 1e-6f));
    EXPECT_TRUE(near(rsl::transform_point(rsl::rotate(kIdentity, q, Vec3(1, 0, 0)), Vec3(0, 1, 0)), Vec3(0, 0, 1), 1e-6f));
    EXPECT_TRUE(near(rsl::transform_point(rsl::rotate(kIdentity, q, Vec3(0, 1, 0)), Vec3(0, 0, 1)), Vec3(1, 0, 0), 1e-6f));
    // The axis need not be unit length; a third of a turn about (1,1,1) cycles x -> y -> z.
    EXPECT_TRUE(near(rsl::transform_point(rsl::rotate(kIdentity, 2 * kPi / 3, Vec3(5, 5, 5)), Vec3(1, 0, 0)),
                     Vec3(0, 1, 0), 1e-6f));
    // Rule: a zero axis leaves the matrix as it was.
    const Mat4 T = rsl::translate(kIdentity, Vec3(1, 2, 3));
    EXPECT_EQ(rsl::rotate(T, 1.0f, Vec3(0)), T);
}

TEST(RslMath, MulIsTheRslProduct) {
    // p * (A*B) applies A first: translate by (1,0,0), then scale by 3: (1,1,1) -> (2,1,1) -> (6,3,3).
    const Mat4 A = rsl::translate(kIdentity, Vec3(1, 0, 0));
    const Mat4 B = rsl::scale(kIdentity, Vec3(3));
    EXPECT_EQ(rsl::transform_point(rsl::mul(A, B), Vec3(1)), Vec3(6, 3, 3));
    EXPECT_EQ(rsl::transform_point(rsl::mul(B, A), Vec3(1)), Vec3(4, 3, 3));
    EXPECT_EQ(rsl::mul(A, kIdentity), A);
}

TEST(RslMath, DeterminantHandValues) {
    EXPECT_EQ(rsl::determinant(kIdentity), 1.0f);
    EXPECT_EQ(rsl::determinant(rsl::scale(kIdentity, Vec3(2, 3, 4))), 24.0f);
    EXPECT_EQ(rsl::determinant(rsl::translate(kIdentity, Vec3(5, 6, 7))), 1.0f);
    // Block diagonal: det [[1,2],[3,4]] * det [[1,1],[1,2]] = (4 - 6) * (2 - 1) = -2.
    EXPECT_EQ(rsl::determinant(rsl_matrix({1, 2, 0, 0, 3, 4, 0, 0, 0, 0, 1, 1, 0, 0, 1, 2})), -2.0f);
    // Swapping two rows of the identity: -1.
    EXPECT_EQ(rsl::determinant(rsl_matrix({0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1})), -1.0f);
    // A full matrix: [[2,1,0,0],[1,2,1,0],[0,1,2,1],[0,0,1,2]] (the 1-2-1 band) has det 5.
    EXPECT_EQ(rsl::determinant(rsl_matrix({2, 1, 0, 0, 1, 2, 1, 0, 0, 1, 2, 1, 0, 0, 1, 2})), 5.0f);
    EXPECT_EQ(rsl::determinant(Mat4(0.0f)), 0.0f);
}

TEST(RslMath, DeterminantRescalesLargeAndSmallEntries) {
    // 1e8 * 1e8 * 1e-8 * 1e-8 = 1, through the rescaled path (entries beyond 2^20).
    // 1e8 * 1e8 * 1e-8 * 1 = 1e8.
    EXPECT_NEAR(rsl::determinant(rsl::scale(kIdentity, Vec3(1e8f, 1e8f, 1e-8f))) / 1e8f, 1.0f, 1e-6f);
    EXPECT_NEAR(rsl::determinant(rsl_matrix({1e8f, 0, 0, 0, 0, 1e8f, 0, 0, 0, 0, 1e-8f, 0, 0, 0, 0, 1e-8f})), 1.0f, 1e-6f);
    // (1e10)^4 = 1e40 does not fit: saturated.
    EXPECT_EQ(rsl::determinant(Mat4(1e10f)), FLT_MAX);
    // (1e-7)^4 = 1e-28 (entries below 2^-20).
    EXPECT_NEAR(rsl::determinant(Mat4(1e-7f)) / 1e-28f, 1.0f, 1e-5f);
}

TEST(RslMath, InverseUndoesTheTransform) {
    // Exact cases.
    EXPECT_EQ(rsl::inverse(rsl::scale(kIdentity, Vec3(2, 4, 8))), rsl::scale(kIdentity, Vec3(0.5f, 0.25f, 0.125f)));
    EXPECT_EQ(rsl::inverse(rsl::translate(kIdentity, Vec3(1, 2, 3))), rsl::translate(kIdentity, Vec3(-1, -2, -3)));
    EXPECT_EQ(rsl::inverse(kIdentity), kIdentity);
    // [[2,1],[1,1]]^-1 = [[1,-1],[-1,2]] in the upper block, identity below.
    EXPECT_EQ(rsl::inverse(rsl_matrix({2, 1, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1})),
              rsl_matrix({1, -1, 0, 0, -1, 2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}));
    // Random well-conditioned matrices: M * inverse(M) is the identity.
    Random rnd(99u);
    for (int n = 0; n < 500; ++n) {
        float m[16];
        for (int i = 0; i < 16; ++i) m[i] = rnd.in(-1.0f, 1.0f) + (i % 5 == 0 ? 4.0f : 0.0f);
        const Mat4 M = rsl::matrix_from_rsl(m);
        const Mat4 P = rsl::mul(M, rsl::inverse(M));
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) ASSERT_NEAR(P[i][j], i == j ? 1.0f : 0.0f, 1e-5f) << n;
    }
    // Huge and tiny scales invert through the rescaled path.
    EXPECT_NEAR(rsl::inverse(Mat4(1e20f))[1][1] * 1e20f, 1.0f, 1e-6f);
    EXPECT_NEAR(rsl::inverse(Mat4(1e-20f))[2][2] * 1e-20f, 1.0f, 1e-6f);
}

TEST(RslMath, InverseOfASingularMatrixIsZero) {
    const Mat4 zero(0.0f);
    EXPECT_EQ(rsl::inverse(zero), zero);
    EXPECT_EQ(rsl::inverse(rsl::scale(kIdentity, Vec3(1, 0, 1))), zero);
    // Two equal rows.
    EXPECT_EQ(rsl::inverse(rsl_matrix({1, 2, 3, 4, 1, 2, 3, 4, 0, 0, 1, 0, 0, 0, 0, 1})), zero);
    // Its inverse would need an entry of 1e39, beyond float: treated as singular.
    EXPECT_EQ(rsl::inverse(rsl::scale(kIdentity, Vec3(1e-39f, 1, 1))), zero);
}

// ---------------------------------------------------------------------------------------------
// Splines

TEST(RslMath, SplineBasisNamesParse) {
    EXPECT_EQ(rsl::parse_spline_basis("catmull-rom"), rsl::SplineBasis::CatmullRom);
    EXPECT_EQ(rsl::parse_spline_basis("b-spline"), rsl::SplineBasis::BSpline);
    EXPECT_EQ(rsl::parse_spline_basis("bspline"), rsl::SplineBasis::BSpline);
    EXPECT_EQ(rsl::parse_spline_basis("bezier"), rsl::SplineBasis::Bezier);
    EXPECT_EQ(rsl::parse_spline_basis("hermite"), rsl::SplineBasis::Hermite);
    EXPECT_EQ(rsl::parse_spline_basis("linear"), rsl::SplineBasis::Linear);
    EXPECT_EQ(rsl::parse_spline_basis("power"), std::nullopt);
    EXPECT_EQ(rsl::parse_spline_basis("Linear"), std::nullopt);
}

TEST(RslMath, CatmullRomInterpolatesTheInnerKnots) {
    const float k[] = {7, 1, 4, 9, 16, -3};  // n = 6: three segments over 1, 4, 9, 16
    EXPECT_EQ(rsl::spline(0.0f, k, 6), 1.0f);   // knots[1]
    EXPECT_EQ(rsl::spline(1.0f, k, 6), 16.0f);  // knots[n-2]
    // Segment boundaries land on knots: t = 1/3 and 2/3 (x = t*3 rounds to 1 and 2 exactly).
    EXPECT_EQ(rsl::spline(1.0f / 3.0f, k, 6), 4.0f);
    EXPECT_EQ(rsl::spline(2.0f / 3.0f, k, 6), 9.0f);
    // t is clamped to [0, 1].
    EXPECT_EQ(rsl::spline(-5.0f, k, 6), 1.0f);
    EXPECT_EQ(rsl::spline(5.0f, k, 6), 16.0f);
    EXPECT_EQ(rsl::spline(kNaN, k, 6), 1.0f);
}

TEST(RslMath, CatmullRomHandValues) {
    // Knots 0,0,1,1 at u = 0.5: weights ((-0.5u + 1)u - 0.5)u = -0.0625, ((1.5u - 2.5)u)u + 1 = 0.5625,
    // ((-1.5u + 2)u + 0.5)u = 0.5625, ((0.5u - 0.5)u)u = -0.0625; value 0.5625 - 0.0625 = 0.5.
    const float step[] = {0, 0, 1, 1};
    EXPECT_EQ(rsl::spline(0.5f, step, 4), 0.5f);
    // On a straight line the spline is the line: knots 0,1,2,3 give 1 + u.
    const float line[] = {0, 1, 2, 3};
    EXPECT_EQ(rsl::spline(0.5f, line, 4), 1.5f);
    EXPECT_EQ(rsl::spline(0.25f, line, 4), 1.25f);
    EXPECT_EQ(rsl::spline(rsl::SplineBasis::CatmullRom, 0.75f, line, 4), 1.75f);
}

TEST(RslMath, OtherBasesHandValues) {
    using rsl::SplineBasis;
    const float step[] = {0, 0, 1, 1};
    // B-spline weights at u = 0: (1, 4, 1, 0)/6, so 1/6; at u = 0.5: (1, 23, 23, 1)/48, so 24/48.
    EXPECT_NEAR(rsl::spline(SplineBasis::BSpline, 0.0f, step, 4), 1.0f / 6.0f, 1e-7f);
    EXPECT_NEAR(rsl::spline(SplineBasis::BSpline, 0.5f, step, 4), 0.5f, 1e-7f);
    EXPECT_NEAR(rsl::spline(SplineBasis::BSpline, 1.0f, step, 4), 5.0f / 6.0f, 1e-7f);  // (0,1,4,1)/6
    // Bezier passes through its end knots; at u = 0.5 the Bernstein weights are (1, 3, 3, 1)/8.
    EXPECT_EQ(rsl::spline(SplineBasis::Bezier, 0.0f, step, 4), 0.0f);
    EXPECT_EQ(rsl::spline(SplineBasis::Bezier, 1.0f, step, 4), 1.0f);
    EXPECT_EQ(rsl::spline(SplineBasis::Bezier, 0.5f, step, 4), 0.5f);
    // Two bezier segments over 7 knots: t = 0.5 is the shared knot, knots[3].
    const float bez2[] = {0, 1, 2, 5, 8, 9, 10};
    EXPECT_EQ(rsl::spline(SplineBasis::Bezier, 0.5f, bez2, 7), 5.0f);
    EXPECT_EQ(rsl::spline(SplineBasis::Bezier, 1.0f, bez2, 7), 10.0f);
    // Hermite (p0, m0, p1, m1) = (0, 1, 1, 1) is the line u: at u = 0.25,
    // h10 = 1/64 - 2/16 + 1/4 = 0.140625, h01 = -2/64 + 3/16 = 0.15625, h11 = 1/64 - 1/16 = -0.046875,
    // value 0.140625 + 0.15625 - 0.046875 = 0.25.
    const float herm[] = {0, 1, 1, 1};
    EXPECT_EQ(rsl::spline(SplineBasis::Hermite, 0.25f, herm, 4), 0.25f);
    EXPECT_EQ(rsl::spline(SplineBasis::Hermite, 0.0f, herm, 4), 0.0f);
    EXPECT_EQ(rsl::spline(SplineBasis::Hermite, 1.0f, herm, 4), 1.0f);
    // Zero tangents: at u = 0.5, h01 = -2/8 + 3/4 = 0.5.
    const float flat[] = {0, 0, 1, 0};
    EXPECT_EQ(rsl::spline(SplineBasis::Hermite, 0.5f, flat, 4), 0.5f);
}

TEST(RslMath, LinearSplineIgnoresTheEndKnots) {
    using rsl::SplineBasis;
    const float k[] = {5, 0, 10, 20, 99};  // interpolates 0, 10, 20 over two segments
    EXPECT_EQ(rsl::spline(SplineBasis::Linear, 0.0f, k, 5), 0.0f);
    EXPECT_EQ(rsl::spline(SplineBasis::Linear, 0.25f, k, 5), 5.0f);
    EXPECT_EQ(rsl::spline(SplineBasis::Linear, 0.5f, k, 5), 10.0f);
    EXPECT_EQ(rsl::spline(SplineBasis::Linear, 0.75f, k, 5), 15.0f);
    EXPECT_EQ(rsl::spline(SplineBasis::Linear, 1.0f, k, 5), 20.0f);
}

TEST(RslMath, SplineWithFewerThanFourKnots) {
    const float k[] = {3, 4, 5};
    for (rsl::SplineBasis b : {rsl::SplineBasis::CatmullRom, rsl::SplineBasis::Linear, rsl::SplineBasis::Hermite}) {
        EXPECT_EQ(rsl::spline(b, 0.5f, k, 3), 3.0f);
        EXPECT_EQ(rsl::spline(b, 0.5f, k, 1), 3.0f);
        EXPECT_EQ(rsl::spline(b, 0.5f, k, 0), 0.0f);
        EXPECT_EQ(rsl::spline(b, 0.5f, static_cast<const float*>(nullptr), 0), 0.0f);
    }
    const Vec3 v[] = {Vec3(1, 2, 3), Vec3(4)};
    EXPECT_EQ(rsl::spline(0.7f, v, 2), Vec3(1, 2, 3));
    EXPECT_EQ(rsl::spline(0.7f, v, 0), Vec3(0));
}

TEST(RslMath, TripleSplineMatchesTheFloatSplinePerComponent) {
    Random rnd(31337u);
    for (rsl::SplineBasis b : {rsl::SplineBasis::CatmullRom, rsl::SplineBasis::BSpline, rsl::SplineBasis::Bezier,
                               rsl::SplineBasis::Hermite, rsl::SplineBasis::Linear}) {
        Vec3 v[10];
        float x[10], y[10], z[10];
        for (int i = 0; i < 10; ++i) {
            v[i] = Vec3(rnd.in(-5, 5), rnd.in(-5, 5), rnd.in(-5, 5));
            x[i] = v[i].x;
            y[i] = v[i].y;
            z[i] = v[i].z;
        }
        for (int i = 0; i <= 64; ++i) {
            const float t = static_cast<float>(i) / 64.0f;
            const Vec3 s = rsl::spline(b, t, v, 10);
            EXPECT_TRUE(same_bits(s.x, rsl::spline(b, t, x, 10)));
            EXPECT_TRUE(same_bits(s.y, rsl::spline(b, t, y, 10)));
            EXPECT_TRUE(same_bits(s.z, rsl::spline(b, t, z, 10)));
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Finite arguments give finite results

TEST(RslMath, OneArgumentFunctionsStayFinite) {
    struct Fn {
        const char* name;
        float (*f)(float);
    };
    const Fn fns[] = {
        {"floor", [](float x) { return rsl::floor(x); }},
        {"ceil", [](float x) { return rsl::ceil(x); }},
        {"round", [](float x) { return rsl::round(x); }},
        {"sign", [](float x) { return rsl::sign(x); }},
        {"abs", [](float x) { return rsl::abs(x); }},
        {"sqrt", [](float x) { return rsl::sqrt(x); }},
        {"inversesqrt", [](float x) { return rsl::inversesqrt(x); }},
        {"exp", [](float x) { return rsl::exp(x); }},
        {"log", [](float x) { return rsl::log(x); }},
        {"radians", [](float x) { return rsl::radians(x); }},
        {"degrees", [](float x) { return rsl::degrees(x); }},
        {"sin", [](float x) { return rsl::sin(x); }},
        {"cos", [](float x) { return rsl::cos(x); }},
        {"tan", [](float x) { return rsl::tan(x); }},
        {"asin", [](float x) { return rsl::asin(x); }},
        {"acos", [](float x) { return rsl::acos(x); }},
        {"atan", [](float x) { return rsl::atan(x); }},
    };
    for (const Fn& fn : fns) {
        Sweep sweep(fn.name);
        for (float x : kGrid) SWEEP_CHECK(sweep, finite(fn.f(x)), "{}({})", fn.name, x);
        for (int i = -2000; i <= 2000; ++i) {
            const float x = static_cast<float>(i) * 0.37f;
            SWEEP_CHECK(sweep, finite(fn.f(x)), "{}({})", fn.name, x);
        }
    }
}

TEST(RslMath, TwoAndThreeArgumentFunctionsStayFinite) {
    struct Fn2 {
        const char* name;
        float (*f)(float, float);
    };
    const Fn2 fns2[] = {
        {"mod", [](float a, float b) { return rsl::mod(a, b); }},
        {"min", [](float a, float b) { return rsl::min(a, b); }},
        {"max", [](float a, float b) { return rsl::max(a, b); }},
        {"step", [](float a, float b) { return rsl::step(a, b); }},
        {"pow", [](float a, float b) { return rsl::pow(a, b); }},
        {"log", [](float a, float b) { return rsl::log(a, b); }},
        {"atan", [](float a, float b) { return rsl::atan(a, b); }},
        {"safe_div", [](float a, float b) { return rsl::safe_div(a, b); }},
    };
    for (const Fn2& fn : fns2) {
        Sweep sweep(fn.name);
        for (float a : kGrid)
            for (float b : kGrid) SWEEP_CHECK(sweep, finite(fn.f(a, b)), "{}({}, {})", fn.name, a, b);
    }
    struct Fn3 {
        const char* name;
        float (*f)(float, float, float);
    };
    const Fn3 fns3[] = {
        {"clamp", [](float a, float b, float c) { return rsl::clamp(a, b, c); }},
        {"mix", [](float a, float b, float c) { return rsl::mix(a, b, c); }},
        {"smoothstep", [](float a, float b, float c) { return rsl::smoothstep(a, b, c); }},
    };
    for (const Fn3& fn : fns3) {
        Sweep sweep(fn.name);
        for (float a : kGrid)
            for (float b : kGrid)
                for (float c : kGrid) SWEEP_CHECK(sweep, finite(fn.f(a, b, c)), "{}({}, {}, {})", fn.name, a, b, c);
    }
}

TEST(RslMath, GeometryStaysFinite) {
    std::vector<Vec3> vectors;
    for (float x : kGrid)
        for (float y : kGrid)
            for (float z : kGrid) vectors.emplace_back(x, y, z);
    {
        Sweep len("length"), nrm("normalize");
        for (const Vec3& v : vectors) {
            SWEEP_CHECK(len, finite(rsl::length(v)), "length({}, {}, {})", v.x, v.y, v.z);
            SWEEP_CHECK(nrm, finite(rsl::normalize(v)), "normalize({}, {}, {})", v.x, v.y, v.z);
        }
    }
    Random rnd(4242u);
    Sweep sweep("geometry");
    for (int i = 0; i < 40000; ++i) {
        const Vec3 a = rnd.grid3(), b = rnd.grid3(), c = rnd.grid3();
        const float eta = rnd.grid();
        const auto args = [&] {
            return fmt::format("a=({}, {}, {}) b=({}, {}, {}) c=({}, {}, {}) eta={}", a.x, a.y, a.z, b.x, b.y, b.z,
                               c.x, c.y, c.z, eta);
        };
        sweep.check(finite(rsl::dot(a, b)), [&] { return "dot " + args(); });
        sweep.check(finite(rsl::cross(a, b)), [&] { return "cross " + args(); });
        sweep.check(finite(rsl::distance(a, b)), [&] { return "distance " + args(); });
        sweep.check(finite(rsl::faceforward(a, b, c)), [&] { return "faceforward " + args(); });
        sweep.check(finite(rsl::reflect(a, b)), [&] { return "reflect " + args(); });
        sweep.check(finite(rsl::refract(a, b, eta)), [&] { return "refract " + args(); });
        sweep.check(finite(rsl::mix(a, b, eta)), [&] { return "mix " + args(); });
        sweep.check(finite(rsl::safe_div(a, b)), [&] { return "safe_div " + args(); });
        float Kr = kNaN, Kt = kNaN;
        Vec3 R(kNaN), T(kNaN);
        rsl::fresnel(a, b, eta, Kr, Kt, R, T);
        sweep.check(finite(Kr) && finite(Kt) && finite(R) && finite(T) && Kr >= 0 && Kr <= 1,
                    [&] { return "fresnel " + args(); });
    }
}

TEST(RslMath, ColorConversionsStayFinite) {
    using rsl::ColorSpace;
    Sweep sweep("color");
    for (float x : kGrid)
        for (float y : kGrid)
            for (float z : kGrid) {
                const Vec3 c(x, y, z);
                for (ColorSpace s : {ColorSpace::Rgb, ColorSpace::Hsv, ColorSpace::Hsl, ColorSpace::Xyz,
                                     ColorSpace::XyY, ColorSpace::Yiq}) {
                    SWEEP_CHECK(sweep, finite(rsl::to_rgb(s, c)), "to_rgb({}, ({}, {}, {}))", static_cast<int>(s), x, y, z);
                    SWEEP_CHECK(sweep, finite(rsl::from_rgb(s, c)), "from_rgb({}, ({}, {}, {}))", static_cast<int>(s), x,
                                y, z);
                }
            }
}

TEST(RslMath, MatrixFunctionsStayFinite) {
    Random rnd(8675309u);
    Sweep sweep("matrix");
    for (int n = 0; n < 5000; ++n) {
        float m[16];
        // Mostly-sparse matrices of grid values, so that structure (zeros, ones) shows up too.
        for (float& e : m) e = rnd.index(3) == 0 ? 0.0f : rnd.grid();
        const Mat4 M = rsl::matrix_from_rsl(m);
        const Vec3 p = rnd.grid3();
        const float angle = rnd.grid();
        const auto args = [&] { return fmt::format("matrix #{} p=({}, {}, {}) angle={}", n, p.x, p.y, p.z, angle); };
        sweep.check(finite(rsl::determinant(M)), [&] { return "determinant " + args(); });
        sweep.check(finite(rsl::inverse(M)), [&] { return "inverse " + args(); });
        sweep.check(finite(rsl::transform_point(M, p)), [&] { return "transform_point " + args(); });
        sweep.check(finite(rsl::transform_vector(M, p)), [&] { return "transform_vector " + args(); });
        sweep.check(finite(rsl::transform_normal(M, p)), [&] { return "transform_normal " + args(); });
        sweep.check(finite(rsl::translate(M, p)), [&] { return "translate " + args(); });
        sweep.check(finite(rsl::scale(M, p)), [&] { return "scale " + args(); });
        sweep.check(finite(rsl::rotate(M, angle, p)), [&] { return "rotate " + args(); });
        sweep.check(finite(rsl::mul(M, rsl::inverse(M))), [&] { return "mul " + args(); });
    }
}

TEST(RslMath, SplinesStayFinite) {
    Random rnd(1234u);
    Sweep sweep("spline");
    for (int n = 0; n < 20000; ++n) {
        const int count = static_cast<int>(rnd.index(11));
        float k[10];
        Vec3 kv[10];
        for (int i = 0; i < 10; ++i) {
            k[i] = rnd.grid();
            kv[i] = rnd.grid3();
        }
        const float t = rnd.grid();
        const auto basis = static_cast<rsl::SplineBasis>(rnd.index(5));
        SWEEP_CHECK(sweep, finite(rsl::spline(basis, t, k, count)), "spline #{} basis {} t={}", n,
                    static_cast<int>(basis), t);
        SWEEP_CHECK(sweep, finite(rsl::spline(basis, t, kv, count)), "triple spline #{} basis {} t={}", n,
                    static_cast<int>(basis), t);
    }
}

// detail::atan_split's claim (runtime/rsl_math.h): for floats 0 <= num <= den, c den, c num, their
// difference and their sum are exact in double, so u is the exact (num - c den)/(den + c num)
// rounded once; c is the quarter nearest num/den, ties as round-half-even of 4 num/den.

// num = N 2^e with N a whole number below 2^24 (any float, subnormals included).
struct FloatParts {
    std::int64_t n;
    int e;
};
FloatParts float_parts(float f) {
    int e = 0;
    const double m = std::frexp(static_cast<double>(f), &e);
    return {static_cast<std::int64_t>(std::ldexp(m, 24)), e - 24};
}

// Whether q is the double nearest a / b (b > 0, whole numbers), ties to the even significand: in
// whole numbers, |a - M 2^h b| against half the spacing at q = M 2^h, 2^52 <= M < 2^53.
::testing::AssertionResult rounded_once(__int128 a, __int128 b, double q) {
    if (q == 0.0) return a == 0 ? ::testing::AssertionSuccess() : ::testing::AssertionFailure() << "q is 0, a is not";
    if ((a < 0) != (q < 0.0)) return ::testing::AssertionFailure() << "sign of " << q;
    const __int128 abs_a = a < 0 ? -a : a;
    int e = 0;
    const double m = std::frexp(std::fabs(q), &e);
    const __int128 big_m = static_cast<std::int64_t>(std::ldexp(m, 53));
    const int shift = 2 - (e - 53);  // scales by 2^(2 - h), so the half spacing 2^(h-1) becomes 2
    if (shift < 0 || shift > 100 || (abs_a >> (126 - shift)) != 0)
        return ::testing::AssertionFailure() << "out of range: " << q;
    const __int128 lhs = abs_a << shift, rhs = 4 * big_m * b;
    const __int128 diff = lhs > rhs ? lhs - rhs : rhs - lhs;
    const bool below = lhs < rhs, binade_bottom = big_m == (static_cast<__int128>(1) << 52);
    const __int128 bound = (below && binade_bottom) ? b : 2 * b;  // the spacing halves below 2^52 M
    if (diff < bound || (diff == bound && (big_m % 2 == 0)))
        return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << fmt::format("{:a} is not the quotient rounded once", q);
}

::testing::AssertionResult split_is_exact(float num, float den) {
    const rsl::detail::AtanSplit s = rsl::detail::atan_split(num, den);
    const long double t_minus_c = static_cast<long double>(num) * 8 - static_cast<long double>(s.c) * 8 * den;
    if (std::fabs(t_minus_c) > den)  // |t - c| <= 1/8, so c is a nearest quarter (exact in long double)
        return ::testing::AssertionFailure() << fmt::format("c = {} is not a nearest quarter of {:a} / {:a}", s.c, num, den);
    if (std::fabs(s.u) > 0.125) return ::testing::AssertionFailure() << fmt::format("|u| = {} > 1/8", s.u);
    if (s.base != static_cast<double>(atanl(static_cast<long double>(s.c))))
        return ::testing::AssertionFailure() << fmt::format("base {} is not atan({})", s.base, s.c);
    const FloatParts n = float_parts(num), d = float_parts(den);
    const int e = num == 0.0f ? d.e : std::min(n.e, d.e);
    if (num != 0.0f && std::abs(n.e - d.e) > 40) {  // only c = 0 gets here: u is the IEEE quotient
        if (s.c == 0.0 && s.u == static_cast<double>(num) / den) return ::testing::AssertionSuccess();
        return ::testing::AssertionFailure() << fmt::format("{:a} / {:a} is not the quotient", num, den);
    }
    const __int128 nn = static_cast<__int128>(n.n) << (num == 0.0f ? 0 : n.e - e), dd = static_cast<__int128>(d.n) << (d.e - e);
    const __int128 k = static_cast<__int128>(s.c * 4.0);
    auto result = rounded_once(4 * nn - k * dd, 4 * dd + k * nn, s.u);  // (num - c den) / (den + c num), times 4
    if (!result) return result << fmt::format(" for {:a} / {:a}", num, den);
    return result;
}


TEST(RslMath, AtanSplitRoundsOnceOnHardCases) {
    // The ties t = m/8 exactly, in every range of float (num = m f, den = 8 f), and their neighbours.
    const float fs[] = {1.0f, 0x1.5p-3f, 0x1.fffffp0f, kDenormMin, 3 * kDenormMin, 0x1p-130f, FLT_MIN, 0x1p100f, 0x1.fffffp123f};
    const double tie_c[] = {0.0, 0.5, 0.5, 1.0}, above_c[] = {0.25, 0.5, 0.75, 1.0}, below_c[] = {0.0, 0.25, 0.5, 0.75};
    for (float f : fs)
        for (int i = 0; i < 4; ++i) {
            const float den = 8 * f, num = static_cast<float>(2 * i + 1) * f;
            ASSERT_EQ(static_cast<double>(num) * 8, static_cast<double>(den) * (2 * i + 1)) << f;  // an exact tie
            EXPECT_TRUE(split_is_exact(num, den));
            EXPECT_EQ(rsl::detail::atan_split(num, den).c, tie_c[i]) << num << " / " << den;
            const float up = std::nextafter(num, INFINITY), down = std::nextafter(num, 0.0f);
            EXPECT_TRUE(split_is_exact(up, den));
            EXPECT_TRUE(split_is_exact(down, den));
            EXPECT_EQ(rsl::detail::atan_split(up, den).c, above_c[i]) << up << " / " << den;
            EXPECT_EQ(rsl::detail::atan_split(down, den).c, below_c[i]) << down << " / " << den;
        }
    // Full significands, subnormal against normal, the top of the range, equal, zero.
    const std::pair<float, float> cases[] = {
        {0x1.fffffep-1f, 0x1.000002p0f}, {0x1.555556p-2f, 0x1.fffffep0f}, {0x1.fffffep126f, FLT_MAX},
        {0.6f * FLT_MAX, FLT_MAX}, {0.37f * FLT_MAX, FLT_MAX}, {0x1.7ffffcp-127f, 1.5f * FLT_MIN},
        {0x1.fffffcp-127f, 0x1.000002p-126f}, {5 * kDenormMin, 7 * kDenormMin}, {kDenormMin, 2 * kDenormMin},
        {kDenormMin, FLT_MAX}, {0.0f, 1.0f}, {0.0f, kDenormMin}, {FLT_MAX, FLT_MAX}, {kDenormMin, kDenormMin},
        {0x1.3p-140f, 0x1.fffffep-127f}, {0x1.ffffffp-3f, 1.0f}};
    for (const auto& [num, den] : cases) EXPECT_TRUE(split_is_exact(num, den));
    // Random pairs: den over every binade, num = den times a uniform ratio (so every quarter), and
    // num next to den's five boundaries m/8.
    Random rng(23);
    int checked = 0;
    for (int i = 0; i < 200000; ++i) {
        const float den = std::ldexp(1.0f + rng.unit(), static_cast<int>(rng.index(276)) - 149);  // 2^-149 .. 2^127
        if (!(den > 0.0f) || !std::isfinite(den)) continue;
        const float r = (i % 2 == 0) ? rng.unit() : static_cast<float>(2 * rng.index(4) + 1) / 8 + (rng.unit() - 0.5f) * 0x1p-20f;
        const float num = std::min(den * r, den);
        ASSERT_TRUE(split_is_exact(num, den)) << i;
        ++checked;
    }
    EXPECT_GT(checked, 190000);
}

}  // namespace
