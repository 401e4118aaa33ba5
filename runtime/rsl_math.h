// The scalar builtin library (RSL 3.2 math, geometry, color, matrix, spline) that the VM and native shaders share.
#pragma once

// Contract
// --------
// Every function here returns finite values (no NaN, no Inf) for finite arguments. Where the true
// result does not fit in a float it saturates to +-FLT_MAX; where an intermediate overflow leaves
// no meaningful value (Inf - Inf), the component is 0. Each open case of the RSL 3.2 spec has one
// rule, stated in a `///` comment on the function and pinned by tests/runtime/rsl_math_test.cpp.
// Non-finite arguments give unspecified (but deterministic) results.
//
// Per-lane functions are inline, noexcept and allocation-free, so the VM's kernel loops can inline
// and vectorise them; only the large ones (color spaces, inverse, spline) live in rsl_math.cpp.
//
// Bit-for-bit agreement between the VM and a native C++ shader holds when both are compiled with the
// same floating-point model:
// - no -ffast-math / -ffinite-math-only (refused below: they change results and remove the NaN
//   guards);
// - -ffp-contract=off whenever the target has FMA (GCC fuses a*b+c across inlined code by default
//   in C++, and may fuse in one caller but not another); on such a target GCC builds are refused
//   below unless the build also defines MORTAR_FP_CONTRACT_OFF to say it passed the flag;
// - float evaluation in float (FLT_EVAL_METHOD == 0, checked below), in the default rounding mode
//   (round to nearest; floor and its kin depend on it).
// The transcendental functions (sin, cos, tan, asin, acos, atan, exp, log, pow) are the library's
// own, worked in double and rounded once, so they vectorise and give the same bits on every SIMD
// target. A remaining libm call (erfc) goes through detail::opaque so that a compiler cannot fold it
// at build time with its own (correctly rounded) arithmetic while the VM calls libm at run time.
//
// Matrix layout: a Mat4 holds an RSL matrix so that M[i][j] is the RSL element (row i, column j),
// where points are row vectors multiplied on the left (p' = p * M) and a translation sits in row 3.
// This is the same memory layout as a glm matrix that transforms column vectors, so glm::value_ptr
// of a Mat4 is the 16 numbers in RSL order.

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string_view>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#if defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__)
#error "runtime/rsl_math.h needs IEEE float semantics: do not build it with -ffast-math or -ffinite-math-only"
#endif
#if defined(__FP_FAST_FMAF) && !defined(MORTAR_FP_CONTRACT_OFF)
// GCC defines __FP_FAST_FMAF for targets with FMA, where it fuses a*b+c wherever it likes.
#error "FMA target: build everything that includes runtime/rsl_math.h with -ffp-contract=off and define MORTAR_FP_CONTRACT_OFF"
#endif
#if defined(FLT_EVAL_METHOD) && FLT_EVAL_METHOD != 0
#error "runtime/rsl_math.h needs float expressions evaluated in float (FLT_EVAL_METHOD == 0)"
#endif

namespace mortar::rsl {

using Vec3 = glm::vec3;  // point, vector, normal and color alike
using Mat4 = glm::mat4;  // see "Matrix layout" above

namespace detail {

/// NaN -> 0, +-Inf -> +-FLT_MAX, anything else unchanged.
inline float saturate(float x) noexcept {
    x = (x == x) ? x : 0.0f;
    x = x > FLT_MAX ? FLT_MAX : x;
    return x < -FLT_MAX ? -FLT_MAX : x;
}
inline Vec3 saturate(const Vec3& v) noexcept { return {saturate(v.x), saturate(v.y), saturate(v.z)}; }

/// Returns x, but hides its value from the optimiser, so a libm call on a constant is made at run
/// time (as the VM makes it) instead of being folded by the compiler.
inline float opaque(float x) noexcept {
#if defined(__GNUC__) && defined(__x86_64__)
    __asm__("" : "+x"(x));
#elif defined(__GNUC__) && defined(__aarch64__)
    __asm__("" : "+w"(x));
#endif
    return x;
}

inline constexpr float kTwo23 = 8388608.0f;  // 2^23: floats at least this large have no fraction bits

/// The integer nearest to x (ties to even) for |x| < 2^23: adding and removing 2^23 drops the
/// fraction bits in the float adder. Defined (if meaningless) for every x, so it can run unguarded
/// in vectorised code, unlike a float-to-int conversion.
inline float nearest_small(float x) noexcept {
    const float big = std::copysign(kTwo23, x);
    return (x + big) - big;
}

inline float max_abs(const Vec3& v) noexcept {
    const float ax = std::fabs(v.x), ay = std::fabs(v.y), az = std::fabs(v.z);
    const float m = ax < ay ? ay : ax;
    return m < az ? az : m;
}

float determinant_scaled(const Mat4& m) noexcept;  // rsl_math.cpp

}  // namespace detail

// Per-lane code below computes every candidate result and then selects (c ? x : y on values
// already computed) rather than computing inside a branch, so that a kernel loop can be
// if-converted. With its default -ftrapping-math and -fmath-errno GCC still keeps some of these
// loops scalar (it will not speculate a float operation, and sqrt may set errno); built with
// -fno-trapping-math -fno-math-errno, which change no computed value, it vectorises them all.

// ---------------------------------------------------------------------------------------------
// Rounding and sign

/// Largest integer <= x. Exact at integers of either sign (floor(-1) == -1); |x| >= 2^23 returns x.
/// A result of zero is +0.
inline float floor(float x) noexcept {
    const float t = detail::nearest_small(x);
    const float f = t - (t > x ? 1.0f : 0.0f);
    return std::fabs(x) < detail::kTwo23 ? f : x;
}

/// Smallest integer >= x; |x| >= 2^23 returns x. A result of zero is +0.
inline float ceil(float x) noexcept {
    const float t = detail::nearest_small(x);
    const float c = t + (t < x ? 1.0f : 0.0f);
    return std::fabs(x) < detail::kTwo23 ? c : x;
}

/// Nearest integer, halves away from zero: round(0.5) == 1, round(-0.5) == -1, round(2.5) == 3.
/// The result keeps the sign of x (round(-0.25) == -0); |x| >= 2^23 returns x.
inline float round(float x) noexcept {
    const float a = std::fabs(x);
    const float f = floor(a);
    const float r = f + (a - f >= 0.5f ? 1.0f : 0.0f);  // a - f is exact
    return a < detail::kTwo23 ? std::copysign(r, x) : x;
}

/// -1, 0 or 1; sign(0) == sign(-0) == 0.
inline float sign(float x) noexcept { return x > 0.0f ? 1.0f : (x < 0.0f ? -1.0f : 0.0f); }

inline float abs(float x) noexcept { return std::fabs(x); }

/// a - b*floor(a/b): the result has the sign of b and lies in [0, b) for b > 0, (b, 0] for b < 0;
/// mod(-1, 3) == 2, mod(1, -3) == -2. Rules: mod(a, 0) == 0; when |a/b| >= 2^23 the float quotient
/// has no fraction bits left, and the result is 0. One-ulp rounding slips of the formula (a result
/// equal to b, or of the wrong sign) are folded back into the range.
inline float mod(float a, float b) noexcept {
    // Worked on |b| and a*sign(b), then signed back: mod(a, b) == -mod(-a, -b), and negation is
    // exact, so this rounds exactly as the formula does.
    const float s = b < 0.0f ? -1.0f : 1.0f;
    const float A = a * s, B = std::fabs(b);
    const float q = A / B;
    float r = A - B * floor(q);
    r = r + (r < 0.0f ? B : 0.0f);   // floor(q) came out one too big
    r = r - (r >= B ? B : 0.0f);     // one too small, or the sum rounded up to B
    r = r < 0.0f ? 0.0f : r;         // leftover rounding residue
    return (B != 0.0f && std::fabs(q) < detail::kTwo23) ? r * s : 0.0f;
}

// ---------------------------------------------------------------------------------------------
// min, max, clamp, mix, step, smoothstep (triples componentwise)

/// On equal arguments (and when b is NaN) returns a.
inline float min(float a, float b) noexcept { return b < a ? b : a; }
/// On equal arguments (and when b is NaN) returns a.
inline float max(float a, float b) noexcept { return a < b ? b : a; }
/// min(max(x, lo), hi): when lo > hi the result is hi.
inline float clamp(float x, float lo, float hi) noexcept { return min(max(x, lo), hi); }

inline Vec3 min(const Vec3& a, const Vec3& b) noexcept { return {min(a.x, b.x), min(a.y, b.y), min(a.z, b.z)}; }
inline Vec3 max(const Vec3& a, const Vec3& b) noexcept { return {max(a.x, b.x), max(a.y, b.y), max(a.z, b.z)}; }
inline Vec3 clamp(const Vec3& x, const Vec3& lo, const Vec3& hi) noexcept { return min(max(x, lo), hi); }

/// a*(1-t) + b*t (exact at t == 0 and t == 1); t is not clamped. Overflow saturates.
inline float mix(float a, float b, float t) noexcept { return detail::saturate(a * (1.0f - t) + b * t); }
inline Vec3 mix(const Vec3& a, const Vec3& b, float t) noexcept {
    return {mix(a.x, b.x, t), mix(a.y, b.y, t), mix(a.z, b.z, t)};
}

/// 0 if x < edge, else 1; so step(e, e) == 1.
inline float step(float edge, float x) noexcept { return x < edge ? 0.0f : 1.0f; }

/// 0 if x < a, 1 if x >= b, else the Hermite t*t*(3-2t) with t = (x-a)/(b-a).
/// Rule: when a >= b (degenerate) the result is step(a, x), i.e. x < a ? 0 : 1.
inline float smoothstep(float a, float b, float x) noexcept {
    const float d = b - a;
    const float t_full = (x - a) / d;
    // When b - a overflows, the halves (exact at that magnitude) give the same t.
    const float t_half = (x * 0.5f - a * 0.5f) / (b * 0.5f - a * 0.5f);
    const float t = d > FLT_MAX ? t_half : t_full;
    const float h = t * t * (3.0f - 2.0f * t);
    const float s = x < a ? 0.0f : (x >= b ? 1.0f : h);
    return a < b ? s : step(a, x);
}

// ---------------------------------------------------------------------------------------------
// Powers, exponentials, logarithms

/// Rule: x < 0 gives 0 (no NaN); sqrt(-0) == -0.
inline float sqrt(float x) noexcept { return std::sqrt(max(x, 0.0f)); }

/// 1/sqrt(x). Rule: x <= 0 gives 0.
inline float inversesqrt(float x) noexcept {
    const float r = 1.0f / std::sqrt(max(x, 0.0f));
    return x > 0.0f ? r : 0.0f;
}

namespace detail {

/// 2^k for a whole number k in [-1022, 1023] held in a double, built from its exponent field.
inline double two_to(double k) noexcept {
    const double shifted = k + 0x1.8p52;  // k in the low bits
    uint64_t bits;
    std::memcpy(&bits, &shifted, sizeof bits);
    const uint64_t e = ((bits + 1023u) & 0x7ffu) << 52;
    double r;
    std::memcpy(&r, &e, sizeof r);
    return r;
}

/// 2^t in double for t in [-1000, 1000] (NaN passes through): t = k + f with k = round(t) and
/// |f| <= 1/2 (exact), and e^(f ln 2) by its Taylor series through the 13th power (|f ln 2| <=
/// 0.347, the rest below 1e-16 relative).
inline double exp2_double(double t) noexcept {
    constexpr double kRound = 0x1.8p52;
    const double k = (t + kRound) - kRound;
    const double r = (t - k) * 0.693147180559945309417232121458176568;  // ln 2
    constexpr double c2 = 1.0 / 2, c3 = 1.0 / 6, c4 = 1.0 / 24, c5 = 1.0 / 120, c6 = 1.0 / 720, c7 = 1.0 / 5040,
                     c8 = 1.0 / 40320, c9 = 1.0 / 362880, c10 = 1.0 / 3628800, c11 = 1.0 / 39916800,
                     c12 = 1.0 / 479001600, c13 = 1.0 / 6227020800;
    const double p =
        1.0 + r * (1.0 + r * (c2 + r * (c3 + r * (c4 + r * (c5 + r * (c6 + r * (c7 + r * (c8 + r * (c9 + r * (c10 + r * (c11 + r * (c12 + r * c13))))))))))));
    return p * two_to(k);
}

/// A positive finite float x as 2^k * m with m in [sqrt(1/2), sqrt(2)), read from its bits
/// (denormals scaled by 2^24 first), and atanh(s) = ln(m)/2 for s = (m - 1)/(m + 1), |s| <= 0.172,
/// by its series through s^21 (the rest below 1e-17 relative). In double.
struct LogParts {
    double k, half_log_m;
};
inline LogParts log_parts(float x) noexcept {
    const bool tiny = x < FLT_MIN;
    const float xs = tiny ? x * 0x1p24f : x;
    uint32_t bits;
    std::memcpy(&bits, &xs, sizeof bits);
    // Subtracting the bits of sqrt(1/2) puts the mantissas at or above it in exponent e.
    const int32_t e = static_cast<int32_t>(bits - 0x3f3504f3u) >> 23;
    const uint32_t mbits = bits - (static_cast<uint32_t>(e) << 23);
    float mf;
    std::memcpy(&mf, &mbits, sizeof mf);
    const double m = mf;
    const double s = (m - 1.0) / (m + 1.0);  // m - 1 and m + 1 are exact
    const double z = s * s;
    constexpr double c3 = 1.0 / 3, c5 = 1.0 / 5, c7 = 1.0 / 7, c9 = 1.0 / 9, c11 = 1.0 / 11, c13 = 1.0 / 13,
                     c15 = 1.0 / 15, c17 = 1.0 / 17, c19 = 1.0 / 19, c21 = 1.0 / 21;
    const double atanh =
        s + s * z * (c3 + z * (c5 + z * (c7 + z * (c9 + z * (c11 + z * (c13 + z * (c15 + z * (c17 + z * (c19 + z * c21)))))))));
    return {static_cast<double>(e) - (tiny ? 24.0 : 0.0), atanh};
}

/// log2(x) in double for a positive finite float x.
inline double log2_of_float(float x) noexcept {
    const LogParts p = log_parts(x);
    return p.k + p.half_log_m * 2.88539008177792681471984936200378427;  // 2 / ln 2
}

/// ln(x) in double for a positive finite float x.
inline double log_of_float(float x) noexcept {
    const LogParts p = log_parts(x);
    return p.k * 0.693147180559945309417232121458176568 + 2.0 * p.half_log_m;  // ln 2
}

/// Whether y is an odd whole number (every float of magnitude 2^24 or more is even).
inline bool odd_integer(float y) noexcept {
    const float h = y * 0.5f;
    const bool small = std::fabs(y) < 0x1p24f, whole = floor(y) == y, odd_half = floor(h) != h;
    return small & whole & odd_half;  // & not &&: no branches
}

}  // namespace detail

/// Our own (in double: 2^(y log2|x|), one rounding to float), so the lane loops vectorise it and every
/// target gives the same bits. Rules: x < 0 with a non-integer y gives 0; an infinite result
/// (pow(0, -1), overflow) saturates to +-FLT_MAX, a NaN one is 0. Otherwise C99's pow: pow(x, +-0)
/// == 1 and pow(1, y) == 1 for every x and y, pow(-1, +-Inf) == 1, a negative x with an integer y
/// gives the sign of (-1)^y (pow(-2, 3) == -8), pow(+-0, y) is +-0 or +-Inf by the sign and parity
/// of y, and |x| != 1 to the power +-Inf is 0 or Inf.
inline float pow(float x, float y) noexcept {
    const float ax = std::fabs(x);
    const bool positive_finite = (ax > 0.0f) & (ax <= FLT_MAX);
    const double l = detail::log2_of_float(positive_finite ? ax : 1.0f);
    // log2|x| for zero and Inf, so that y*l gives the limits (0 * Inf is settled below).
    // (Flat selects, not nested ones: GCC 12 leaves a nested select on a loop-invariant x unvectorised.)
    double lx = ax == ax ? l : static_cast<double>(ax);
    lx = ax > FLT_MAX ? HUGE_VAL : lx;
    lx = ax == 0.0f ? -HUGE_VAL : lx;
    const double t = static_cast<double>(y) * lx;
    const double tc = t < -1000.0 ? -1000.0 : (t > 1000.0 ? 1000.0 : t);  // keeps NaN
    const double magnitude = detail::exp2_double(tc);
    const bool odd = detail::odd_integer(y);
    const float v = static_cast<float>(((x < 0.0f) & odd) ? -magnitude : magnitude);
    // Zero: the sign of x survives an odd y.
    const float zero_sign = odd ? x : 0.0f;
    const float at_zero = y < 0.0f ? std::copysign(FLT_MAX, zero_sign) : std::copysign(0.0f, zero_sign);
    float r = detail::saturate(v);
    r = ax == 0.0f ? at_zero : r;
    r = ((ax == 1.0f) & (std::fabs(y) > FLT_MAX)) ? 1.0f : r;  // pow(+-1, +-Inf)
    r = ((x == 1.0f) | (y == 0.0f)) ? 1.0f : r;
    return ((x < 0.0f) & (floor(y) != y)) ? 0.0f : r;
}

/// Our own, as pow: e^x = 2^(x log2 e) in double, one rounding to float. Overflow saturates to
/// FLT_MAX; NaN gives 0.
inline float exp(float x) noexcept {
    const float xc = x < -200.0f ? -200.0f : (x > 200.0f ? 200.0f : x);  // keeps NaN
    return detail::saturate(static_cast<float>(detail::exp2_double(static_cast<double>(xc) * 1.44269504088896340735992468100189214)));
}

/// Natural logarithm; our own, as pow. Rules: x <= 0 (and NaN) gives -FLT_MAX; log(+Inf) == +Inf.
inline float log(float x) noexcept {
    const bool ordinary = x > 0.0f && x <= FLT_MAX;
    const float r = static_cast<float>(detail::log_of_float(ordinary ? x : 1.0f));
    return ordinary ? r : (x > 0.0f ? x : -FLT_MAX);
}

/// log(x)/log(base). Rules: base <= 0 or base == 1 gives 0; x <= 0 gives the saturated limit at
/// x -> 0+, i.e. -FLT_MAX for base > 1 and +FLT_MAX for base < 1; an overflowing quotient (base
/// next to 1) saturates.
inline float log(float x, float base) noexcept {
    if (!(base > 0.0f) || base == 1.0f) return 0.0f;
    if (!(x > 0.0f)) return base > 1.0f ? -FLT_MAX : FLT_MAX;
    return detail::saturate(log(x) / log(base));
}

// ---------------------------------------------------------------------------------------------
// Trigonometry (radians)

inline constexpr float kPi = 3.14159265358979323846f;

/// x * (pi/180), multiplying by the float nearest pi/180.
inline float radians(float deg) noexcept { return deg * 0.0174532925199432958f; }
/// x * (180/pi), multiplying by the float nearest 180/pi; overflow saturates.
inline float degrees(float rad) noexcept { return detail::saturate(rad * 57.2957795130823209f); }

namespace detail {

/// x = k*pi/2 + r, in double: r in [-pi/4, pi/4] (up to rounding) and k mod 4. k is x*2/pi rounded
/// to the nearest whole number by adding and removing 1.5*2^52 (its low bits then hold k), and
/// pi/2 is split in three (33, 33 and 53 bits) so that k times each of the first two is exact for
/// |k| < 2^20 (|x| < 1.6e6): the reduction is then correct to about 2^-80. Beyond, the products
/// round, and the error grows as |x|*2^-53 (1e-9 at 1e7). Straight-line code, so the lane loops
/// vectorise it.
struct QuarterTurns {
    double r;
    uint32_t quadrant;
};
inline QuarterTurns quarter_turns(float x) noexcept {
    constexpr double kRound = 0x1.8p52;
    const double xd = x;
    const double shifted = xd * 0x1.45f306dc9c883p-1 + kRound;  // 2/pi
    const double k = shifted - kRound;
    uint64_t bits;
    std::memcpy(&bits, &shifted, sizeof bits);
    const double r = ((xd - k * 0x1.921fb544p+0) - k * 0x1.0b4611a6p-34) - k * 0x1.3198a2e037073p-69;
    return {r, static_cast<uint32_t>(bits) & 3u};
}
/// sin and cos on [-pi/4, pi/4] by their Taylor series through r^13 and r^12 (the next terms are
/// below 1e-11 relative there), in double, so one rounding to float is all the error left.
inline double sin_quarter(double r) noexcept {
    const double z = r * r;
    constexpr double c3 = -1.0 / 6, c5 = 1.0 / 120, c7 = -1.0 / 5040, c9 = 1.0 / 362880, c11 = -1.0 / 39916800,
                     c13 = 1.0 / 6227020800;
    return r + r * z * (c3 + z * (c5 + z * (c7 + z * (c9 + z * (c11 + z * c13)))));
}
inline double cos_quarter(double r) noexcept {
    const double z = r * r;
    constexpr double c2 = -1.0 / 2, c4 = 1.0 / 24, c6 = -1.0 / 720, c8 = 1.0 / 40320, c10 = -1.0 / 3628800,
                     c12 = 1.0 / 479001600;
    return 1.0 + z * (c2 + z * (c4 + z * (c6 + z * (c8 + z * (c10 + z * c12)))));
}
/// sin (cosine = false) or cos of x: the quarter-turn's function, by quadrant. NaN and infinities
/// give NaN; the result is kept in [-1, 1] for the huge arguments whose reduction is inexact.
inline float sin_or_cos(float x, bool cosine) noexcept {
    const QuarterTurns q = quarter_turns(x);
    const double s = sin_quarter(q.r), c = cos_quarter(q.r);
    const uint32_t quadrant = (q.quadrant + (cosine ? 1u : 0u)) & 3u;  // cos(x) = sin(x + pi/2)
    const double v = (quadrant & 1u) ? c : s;
    const float f = static_cast<float>((quadrant & 2u) ? -v : v);
    const float bounded = f < -1.0f ? -1.0f : (f > 1.0f ? 1.0f : f);
    return x != x ? x : bounded;
}

}  // namespace detail

/// Our own, not libm's: the same arithmetic in the scalar library, the folded constants and every
/// SIMD target's lane loops (docs/architecture.md gives the accuracy). sin(-0) == -0.
inline float sin(float x) noexcept {
    const float r = detail::sin_or_cos(x, false);
    return x == 0.0f ? x : r;
}
inline float cos(float x) noexcept { return detail::sin_or_cos(x, true); }
/// Our own, as sin: the quarter-turn's sin over its cos (or -cos over sin in the odd quadrants), in
/// double, one rounding to float. tan(-0) == -0; NaN and the infinities give 0 (saturated, as libm's
/// NaN was); a result beyond FLT_MAX (float arguments never land on a pole) saturates.
inline float tan(float x) noexcept {
    const detail::QuarterTurns q = detail::quarter_turns(x);
    const double s = detail::sin_quarter(q.r), c = detail::cos_quarter(q.r);
    const bool odd = (q.quadrant & 1u) != 0;
    const double t = odd ? -c / s : s / c;
    const float r = detail::saturate(static_cast<float>(t));
    return x == 0.0f ? x : r;
}
namespace detail {

/// atan(num/den) split as atan(c) + atan(u), 0 <= num <= den, den > 0 and finite: c = k/4 is the
/// quarter nearest num/den and u = (num - c den)/(den + c num) = (t - c)/(1 + tc) for t = num/den,
/// so |u| <= 1/8, with one division and without t. k comes from exact comparisons of 8 num with den,
/// 3 den, 5 den and 7 den, ties as round-half-even of 4t (t = 1/8 and 3/8 go to c = 0 and 1/2, 5/8
/// and 7/8 to 1/2 and 1). When num and den are floats, c den, c num, the difference and the sum are
/// exact in double (at most 30 significant bits between exponents no more than 3 apart, subnormal
/// floats included, or c = 0), so u is the exact quotient rounded once. base is atan(c).
struct AtanSplit {
    double c, base, u;
};
inline AtanSplit atan_split(double num, double den) noexcept {
    // The products are exact for a float den; for asin's double den, 3, 5 and 7 den may round, which
    // moves k only where t is within 2^-52 of a tie, where either k leaves |u| <= 1/8 (1 + 2^-52).
    const double n8 = num * 8.0;
    const bool k1 = n8 > den, k2 = n8 >= den * 3.0, k3 = n8 > den * 5.0, k4 = n8 >= den * 7.0;
    double c = 0.0, base = 0.0;
    c = k1 ? 0.25 : c;
    base = k1 ? 0.2449786631268641541720825 : base;  // atan(1/4)
    c = k2 ? 0.50 : c;
    base = k2 ? 0.4636476090008061162142562 : base;  // atan(1/2)
    c = k3 ? 0.75 : c;
    base = k3 ? 0.6435011087932843868028092 : base;  // atan(3/4)
    c = k4 ? 1.00 : c;
    base = k4 ? 0.7853981633974483096156608 : base;  // atan(1) = pi/4
    return {c, base, (num - c * den) / (den + c * num)};
}

/// atan(num/den) for 0 <= num <= den, den > 0 and finite (NaN passes through), in double: atan(c)
/// plus the Taylor series of atan(u) through u^13, whose relative error for |u| <= 1/8 is below
/// 2e-14. The five atan(k/4) are selected, not looked up, so the lane loops vectorise it without
/// gathers.
inline double atan_of_ratio(double num, double den) noexcept {
    const AtanSplit s = atan_split(num, den);
    const double u = s.u, z = u * u;
    constexpr double c3 = -1.0 / 3, c5 = 1.0 / 5, c7 = -1.0 / 7, c9 = 1.0 / 9, c11 = -1.0 / 11, c13 = 1.0 / 13;
    const double series = u + u * z * (c3 + z * (c5 + z * (c7 + z * (c9 + z * (c11 + z * c13)))));
    return s.base + series;
}

/// atan2 folded out from the first octant's angle a = atan(min(|y|, |x|) / max(|y|, |x|)).
inline double atan2_from_octant(double a, bool steep, double y, double x) noexcept {
    constexpr double kHalfPi = 1.570796326794896619231322, kPiD = 3.141592653589793238462643;
    const double octant = steep ? kHalfPi - a : a;
    const double half = x < 0.0 ? kPiD - octant : octant;
    return std::copysign(half, y);
}

/// atan2(y, x) in double for finite y and x, not both zero (asin's and acos's case, where one of
/// them is the double cos(asin)): the smaller magnitude over the larger through atan_of_ratio, then
/// folded out by octant.
inline double atan2_of_finite(double y, double x) noexcept {
    const double ay = std::fabs(y), ax = std::fabs(x);
    const bool steep = ay > ax;
    return atan2_from_octant(atan_of_ratio(steep ? ax : ay, steep ? ay : ax), steep, y, x);
}

/// atan2(y, x) in double for arguments that are floats (so every step of atan_split is exact): as
/// atan2_of_finite, with the magnitudes held to DBL_MAX: a finite float over an infinite one gives
/// c = 0 and u < 2^-895, which rounds to a zero float, and both infinite give c = 1 and u = 0 / Inf,
/// the diagonal. NaN gives NaN; both zero give NaN too, which the callers replace.
inline double atan2_of_floats(double y, double x) noexcept {
    const double fy = std::fabs(y), fx = std::fabs(x);
    const double ay = fy > DBL_MAX ? DBL_MAX : fy, ax = fx > DBL_MAX ? DBL_MAX : fx;  // NaN stays
    const bool steep = ay > ax;
    return atan2_from_octant(atan_of_ratio(steep ? ax : ay, steep ? ay : ax), steep, y, x);
}

}  // namespace detail

/// Our own (detail::atan_of_ratio in double, one rounding to float), so the lane loops vectorise it
/// and every target gives the same bits. Rule: the argument is clamped to [-1, 1] first, so
/// asin(1.0000001) == pi/2. asin(-0) == -0; NaN gives NaN.
inline float asin(float x) noexcept {
    const double c = clamp(x, -1.0f, 1.0f);
    const double s = std::sqrt((1.0 - c) * (1.0 + c));  // cos(asin(c)), exact factors
    const float r = static_cast<float>(detail::atan2_of_finite(c, s));
    return x != x ? x : r;
}
/// Our own, as asin. Rule: the argument is clamped to [-1, 1] first, so acos(-1.0000001) == pi.
/// acos(1) == +0; NaN gives NaN.
inline float acos(float x) noexcept {
    const double c = clamp(x, -1.0f, 1.0f);
    const double s = std::sqrt((1.0 - c) * (1.0 + c));
    const float r = static_cast<float>(detail::atan2_of_finite(s, c));
    return x != x ? x : r;
}
/// Arc tangent of y, in [-pi/2, pi/2]; our own, as asin. atan(-0) == -0, atan(+-Inf) == +-pi/2.
inline float atan(float y) noexcept {
    const float r = static_cast<float>(detail::atan2_of_floats(y, 1.0));
    return y != y ? y : r;
}
/// Arc tangent of y/x in [-pi, pi], by quadrant; our own, as asin, with libm's signs and infinities
/// (atan(-0, -1) == -pi, atan(Inf, -Inf) == 3pi/4). Rule: atan(0, 0) == 0 for every sign of zero.
inline float atan(float y, float x) noexcept {
    const float r = static_cast<float>(detail::atan2_of_floats(y, x));
    const float nan_or_r = (x != x) ? x : ((y != y) ? y : r);
    return (y == 0.0f && x == 0.0f) ? 0.0f : nan_or_r;
}

// ---------------------------------------------------------------------------------------------
// Division (the VM's `/`)

/// a/b. Rule: b == 0 gives 0; an overflowing quotient saturates to +-FLT_MAX.
inline float safe_div(float a, float b) noexcept {
    const float q = detail::saturate(a / b);
    return b == 0.0f ? 0.0f : q;
}
/// Componentwise safe_div.
inline Vec3 safe_div(const Vec3& a, const Vec3& b) noexcept {
    return {safe_div(a.x, b.x), safe_div(a.y, b.y), safe_div(a.z, b.z)};
}
/// Each component divided by b with safe_div's rules.
inline Vec3 safe_div(const Vec3& a, float b) noexcept { return {safe_div(a.x, b), safe_div(a.y, b), safe_div(a.z, b)}; }

// ---------------------------------------------------------------------------------------------
// Pulses and their box-filtered forms (extensions beyond RSL). A pattern averaged over the
// footprint [x - w/2, x + w/2] is the difference of its integral at the ends, divided by w; a width
// that is not positive gives the unfiltered pattern.

/// 1 on [edge0, edge1), else 0 (so 0 everywhere when edge1 <= edge0).
inline float pulse(float edge0, float edge1, float x) noexcept { return x >= edge0 && x < edge1 ? 1.0f : 0.0f; }

/// In each period: 0 on [0, edge), 1 on [edge, period); that is, step(edge, mod(x, period)).
inline float pulsetrain(float edge, float period, float x) noexcept { return step(edge, mod(x, period)); }

/// step(edge, .) averaged over the footprint.
inline float filteredstep(float edge, float x, float w) noexcept {
    if (!(w > 0.0f)) return step(edge, x);
    return clamp(safe_div(x + 0.5f * w - edge, w), 0.0f, 1.0f);
}

/// pulse(edge0, edge1, .) averaged over the footprint: the share of it inside [edge0, edge1).
inline float filteredpulse(float edge0, float edge1, float x, float w) noexcept {
    if (!(w > 0.0f)) return pulse(edge0, edge1, x);
    const float lo = max(x - 0.5f * w, edge0), hi = min(x + 0.5f * w, edge1);
    return clamp(safe_div(max(hi - lo, 0.0f), w), 0.0f, 1.0f);
}

/// pulsetrain(edge, period, .) averaged over the footprint, from its integral
/// I(x) = floor(x / period) (period - edge) + max(0, mod(x, period) - edge), edge in [0, period].
/// A footprint too wide to resolve gives the train's mean, (period - edge) / period.
inline float filteredpulsetrain(float edge, float period, float x, float w) noexcept {
    if (!(w > 0.0f) || !(period > 0.0f)) return pulsetrain(edge, period, x);
    const float e = clamp(edge, 0.0f, period);
    if (!(w < 1e6f * period) || !(std::fabs(x) < 1e30f)) return safe_div(period - e, period);
    auto integral = [&](float y) { return floor(y / period) * (period - e) + max(mod(y, period) - e, 0.0f); };
    return clamp(safe_div(integral(x + 0.5f * w) - integral(x - 0.5f * w), w), 0.0f, 1.0f);
}

/// The filters of filterstep (RI 3.2's names), each spanning the interval [lo, hi] it is given:
/// a box over it; a triangle peaking at its centre; a gaussian exp(-8 ((x - c) / (hi - lo))^2),
/// RI's gaussian filter of that width (standard deviation (hi - lo) / 4), not truncated.
enum class StepFilter { Box, Triangle, Gaussian };

/// step(edge, .) filtered with `f` over [lo, hi]: the share of the filter at or above `edge`.
/// The box gives a clamped linear ramp, the triangle a clamped pair of parabolas, the gaussian its
/// cumulative distribution. An empty or reversed interval gives step(edge, lo).
inline float filtered_step(StepFilter f, float edge, float lo, float hi) noexcept {
    if (!(hi > lo)) return step(edge, lo);
    const float w = hi - lo;
    if (f == StepFilter::Box) return clamp(safe_div(hi - edge, w), 0.0f, 1.0f);
    // z: the centre's distance above the edge in half-widths.
    const float z = safe_div((lo + 0.5f * w) - edge, 0.5f * w);
    if (f == StepFilter::Triangle) {
        const float t = clamp(z, -1.0f, 1.0f);
        return t < 0.0f ? 0.5f * (1.0f + t) * (1.0f + t) : 1.0f - 0.5f * (1.0f - t) * (1.0f - t);
    }
    // sigma = w / 4, so (c - edge) / sigma = 2 z; Phi(y) = erfc(-y / sqrt(2)) / 2.
    return clamp(0.5f * std::erfc(-z * 1.41421356f), 0.0f, 1.0f);
}

// ---------------------------------------------------------------------------------------------
// Geometry

/// Saturates on overflow (an undefined Inf - Inf sum gives 0).
inline float dot(const Vec3& a, const Vec3& b) noexcept {
    return detail::saturate(a.x * b.x + a.y * b.y + a.z * b.z);
}

/// Componentwise saturating.
inline Vec3 cross(const Vec3& a, const Vec3& b) noexcept {
    return detail::saturate(Vec3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x));
}

/// Euclidean length, without overflow or underflow in the sum of squares: length((1e30,0,0)) is
/// 1e30 and length((1e-30,0,0)) is 1e-30. A length beyond FLT_MAX saturates.
inline float length(const Vec3& v) noexcept {
    // Both ways are computed and one is selected, so a vectorised loop needs no branch.
    const float d = v.x * v.x + v.y * v.y + v.z * v.z;
    const float m = detail::max_abs(v);
    const Vec3 s = safe_div(v, m);  // rescaled: the largest component is +-1
    const float scaled = detail::saturate(m * std::sqrt(s.x * s.x + s.y * s.y + s.z * s.z));
    const float ordinary = std::sqrt(d);
    return (d >= FLT_MIN && d <= FLT_MAX) ? ordinary : (m > FLT_MAX ? FLT_MAX : scaled);
}

/// length(a - b); a difference beyond FLT_MAX saturates.
inline float distance(const Vec3& a, const Vec3& b) noexcept { return length(a - b); }

/// v / length(v). Rule: the zero vector normalises to the zero vector. Tiny and huge vectors are
/// rescaled first, so normalize((1e-30,0,0)) == (1,0,0).
inline Vec3 normalize(const Vec3& v) noexcept {
    const float d = v.x * v.x + v.y * v.y + v.z * v.z;
    const bool ordinary = d >= FLT_MIN && d <= FLT_MAX;
    const float m = detail::max_abs(v);
    const Vec3 rescaled = safe_div(v, m);  // the largest component is +-1
    const Vec3 s = ordinary ? v : rescaled;
    const float ds = rescaled.x * rescaled.x + rescaled.y * rescaled.y + rescaled.z * rescaled.z;
    const float l = std::sqrt(ordinary ? d : ds);
    const Vec3 r(s.x / l, s.y / l, s.z / l);  // 0/0 for the zero vector, not selected below
    return (m > 0.0f && m <= FLT_MAX) ? r : Vec3(0.0f);
}

/// N flipped if need be so that it faces against I: dot(I, Nref) < 0 ? N : -N.
/// Rule: when I is perpendicular to Nref (dot == 0) the result is -N (the spec's sign(-I.Nref)*N
/// would be the zero vector there). The VM passes Ng as Nref for the two-argument form.
inline Vec3 faceforward(const Vec3& N, const Vec3& I, const Vec3& Nref) noexcept {
    return dot(I, Nref) < 0.0f ? N : -N;
}

/// I - 2*dot(I,N)*N; N is used as given (RSL expects it normalised). Saturates.
inline Vec3 reflect(const Vec3& I, const Vec3& N) noexcept {
    const float k = 2.0f * dot(I, N);
    return detail::saturate(I - k * N);
}

/// RSL's formula: with IdotN = dot(I,N) and k = 1 - eta*eta*(1 - IdotN*IdotN), the zero vector if
/// k < 0 (total internal reflection), else eta*I - (eta*IdotN + sqrt(k))*N. eta is the ratio of the
/// index on I's side to the index on the far side; I and N are used as given. Saturates.
inline Vec3 refract(const Vec3& I, const Vec3& N, float eta) noexcept {
    const float IdotN = dot(I, N);
    const float k = 1.0f - eta * eta * (1.0f - IdotN * IdotN);
    if (!(k >= 0.0f)) return Vec3(0.0f);
    return detail::saturate(eta * I - (eta * IdotN + std::sqrt(k)) * N);
}

/// Dielectric Fresnel coefficients: Kr is the mean of the s- and p-polarised reflectances
/// ((eta*ci - ct)/(eta*ci + ct))^2 and ((ci - eta*ct)/(ci + eta*ct))^2, with ci the cosine of
/// incidence and ct of transmission; Kt = 1 - Kr. Rules: I and N are normalised internally (only
/// the angle between them matters, and either side of the surface is accepted); eta is used by
/// magnitude; total internal reflection gives Kr = 1, Kt = 0; a zero I or N counts as grazing
/// (Kr = 1). At normal incidence Kr = ((eta-1)/(eta+1))^2.
inline void fresnel(const Vec3& I, const Vec3& N, float eta, float& Kr, float& Kt) noexcept {
    const float e = std::fabs(eta);
    const float ci = min(std::fabs(dot(normalize(I), normalize(N))), 1.0f);
    const float sin2t = e * e * (1.0f - ci * ci);
    if (!(sin2t < 1.0f)) {
        Kr = 1.0f;
        Kt = 0.0f;
        return;
    }
    const float ct = std::sqrt(1.0f - sin2t);
    // Both ratios lie in [-1, 1]. The first denominator is positive (ct > 0 here); the second is 0
    // only at grazing incidence with eta == 0, where the reflectance's limit is 1.
    const float rs = (e * ci - ct) / (e * ci + ct);
    const float dp = ci + e * ct;
    const float rp = dp == 0.0f ? 1.0f : (ci - e * ct) / dp;
    const float kr = clamp(0.5f * (rs * rs + rp * rp), 0.0f, 1.0f);
    Kr = kr;
    Kt = 1.0f - kr;
}

/// As above, and also R = reflect(I, N) and T = refract(I, N, eta) (not normalised; T is the zero
/// vector under total internal reflection).
inline void fresnel(const Vec3& I, const Vec3& N, float eta, float& Kr, float& Kt, Vec3& R, Vec3& T) noexcept {
    fresnel(I, N, eta, Kr, Kt);
    R = reflect(I, N);
    T = refract(I, N, eta);
}

inline float xcomp(const Vec3& v) noexcept { return v.x; }
inline float ycomp(const Vec3& v) noexcept { return v.y; }
inline float zcomp(const Vec3& v) noexcept { return v.z; }

/// An RSL float index as an int in [0, last]: truncated toward zero, then clamped; NaN gives 0.
/// No float-to-int conversion happens out of range.
inline int clamp_index(float i, int last) noexcept {
    if (!(i >= 1.0f)) return 0;
    return i >= static_cast<float>(last) ? last : static_cast<int>(i);
}

/// Component i of v. Rule: i is clamped to 0..2.
inline float comp(const Vec3& v, int i) noexcept { return v[i < 0 ? 0 : (i > 2 ? 2 : i)]; }
/// Sets component i of v. Rule: i is clamped to 0..2.
inline void setcomp(Vec3& v, int i, float x) noexcept { v[i < 0 ? 0 : (i > 2 ? 2 : i)] = x; }

// ---------------------------------------------------------------------------------------------
// Color spaces

/// ctransform's spaces. Hue (hsv, hsl) is in [0, 1), not degrees.
enum class ColorSpace : std::uint8_t { Rgb, Hsv, Hsl, Xyz, XyY, Yiq };

/// "rgb", "hsv", "hsl", "xyz" or "XYZ", "xyY", "YIQ" (case as written); anything else is nullopt.
std::optional<ColorSpace> parse_color_space(std::string_view name) noexcept;

/// c (in space `from`) as linear rgb.
Vec3 to_rgb(ColorSpace from, const Vec3& c) noexcept;
/// Linear rgb c in space `to`.
Vec3 from_rgb(ColorSpace to, const Vec3& c) noexcept;
/// c converted from space `from` to space `to` through rgb; from == to returns c unchanged.
Vec3 ctransform(ColorSpace from, ColorSpace to, const Vec3& c) noexcept;
/// RSL's two-argument ctransform: from rgb to `to`.
inline Vec3 ctransform(ColorSpace to, const Vec3& c) noexcept { return ctransform(ColorSpace::Rgb, to, c); }

// ---------------------------------------------------------------------------------------------
// Matrices (RSL convention: p' = p * M, see "Matrix layout" above)

/// The matrix whose RSL element (row, col) is m[row*4 + col]; a translation is in m[12..14].
inline Mat4 matrix_from_rsl(const float m[16]) noexcept {
    Mat4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) r[i][j] = m[i * 4 + j];
    return r;
}

/// The inverse of matrix_from_rsl: out[row*4 + col] is comp(M, row, col).
inline void matrix_to_rsl(const Mat4& M, float out[16]) noexcept {
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) out[i * 4 + j] = M[i][j];
}

/// RSL element (row, col). Rule: row and col are clamped to 0..3.
inline float comp(const Mat4& M, int row, int col) noexcept {
    return M[row < 0 ? 0 : (row > 3 ? 3 : row)][col < 0 ? 0 : (col > 3 ? 3 : col)];
}
/// Sets RSL element (row, col). Rule: row and col are clamped to 0..3.
inline void setcomp(Mat4& M, int row, int col, float x) noexcept {
    M[row < 0 ? 0 : (row > 3 ? 3 : row)][col < 0 ? 0 : (col > 3 ? 3 : col)] = x;
}

/// The RSL product a*b: p * (a*b) applies a first, then b. Saturates.
inline Mat4 mul(const Mat4& a, const Mat4& b) noexcept {
    Mat4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            r[i][j] = detail::saturate(a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j] + a[i][3] * b[3][j]);
    return r;
}

/// (p, 1) * M with the homogeneous divide. Rule: w == 0 skips the divide. Saturates.
inline Vec3 transform_point(const Mat4& M, const Vec3& p) noexcept {
    const float x = detail::saturate(p.x * M[0][0] + p.y * M[1][0] + p.z * M[2][0] + M[3][0]);
    const float y = detail::saturate(p.x * M[0][1] + p.y * M[1][1] + p.z * M[2][1] + M[3][1]);
    const float z = detail::saturate(p.x * M[0][2] + p.y * M[1][2] + p.z * M[2][2] + M[3][2]);
    const float w = detail::saturate(p.x * M[0][3] + p.y * M[1][3] + p.z * M[2][3] + M[3][3]);
    const Vec3 divided = detail::saturate(Vec3(x / w, y / w, z / w));  // selected, not branched to
    return w == 0.0f ? Vec3(x, y, z) : divided;
}

/// (v, 0) * M: the upper 3x3 only, no translation and no divide. Saturates.
inline Vec3 transform_vector(const Mat4& M, const Vec3& v) noexcept {
    return detail::saturate(Vec3(v.x * M[0][0] + v.y * M[1][0] + v.z * M[2][0],
                                 v.x * M[0][1] + v.y * M[1][1] + v.z * M[2][1],
                                 v.x * M[0][2] + v.y * M[1][2] + v.z * M[2][2]));
}

/// Determinant of the 4x4 matrix. Entries far from 1 are rescaled by a power of two first, so the
/// products neither overflow nor underflow; a determinant beyond FLT_MAX saturates.
inline float determinant(const Mat4& M) noexcept {
    float big = 0.0f;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) big = max(big, std::fabs(M[i][j]));
    if (!(big >= 0x1p-20f && big <= 0x1p20f)) return detail::determinant_scaled(M);
    // Laplace expansion along row 0 through the 2x2 minors of rows 2 and 3.
    const float s01 = M[2][0] * M[3][1] - M[2][1] * M[3][0];
    const float s02 = M[2][0] * M[3][2] - M[2][2] * M[3][0];
    const float s03 = M[2][0] * M[3][3] - M[2][3] * M[3][0];
    const float s12 = M[2][1] * M[3][2] - M[2][2] * M[3][1];
    const float s13 = M[2][1] * M[3][3] - M[2][3] * M[3][1];
    const float s23 = M[2][2] * M[3][3] - M[2][3] * M[3][2];
    const float c0 = M[1][1] * s23 - M[1][2] * s13 + M[1][3] * s12;
    const float c1 = M[1][0] * s23 - M[1][2] * s03 + M[1][3] * s02;
    const float c2 = M[1][0] * s13 - M[1][1] * s03 + M[1][3] * s01;
    const float c3 = M[1][0] * s12 - M[1][1] * s02 + M[1][2] * s01;
    return M[0][0] * c0 - M[0][1] * c1 + M[0][2] * c2 - M[0][3] * c3;
}

/// The inverse. Rule: a matrix whose inverse is not representable (determinant 0, or an entry of the
/// inverse beyond FLT_MAX) gives the zero matrix, so the error shows and no NaN appears.
Mat4 inverse(const Mat4& M) noexcept;

/// n * transpose(Minv) for a precomputed Minv = inverse(M): the VM hoists the inverse out of its
/// lane loop and calls this per lane. Saturates.
inline Vec3 transform_normal_by_inverse(const Mat4& Minv, const Vec3& n) noexcept {
    return detail::saturate(Vec3(n.x * Minv[0][0] + n.y * Minv[0][1] + n.z * Minv[0][2],
                                 n.x * Minv[1][0] + n.y * Minv[1][1] + n.z * Minv[1][2],
                                 n.x * Minv[2][0] + n.y * Minv[2][1] + n.z * Minv[2][2]));
}

/// A normal transformed by the inverse transpose of M (not renormalised). Rule: a singular M gives
/// the zero vector (its inverse is the zero matrix).
inline Vec3 transform_normal(const Mat4& M, const Vec3& n) noexcept {
    return transform_normal_by_inverse(inverse(M), n);
}

/// RSL translate(m, t): T * m, so the translation applies to points first, then m (as RiTranslate
/// appends to the current transform): transform_point(translate(m, t), p) == transform_point(m, p + t).
inline Mat4 translate(const Mat4& M, const Vec3& t) noexcept {
    Mat4 r = M;
    for (int j = 0; j < 4; ++j)
        r[3][j] = detail::saturate(t.x * M[0][j] + t.y * M[1][j] + t.z * M[2][j] + M[3][j]);
    return r;
}

/// RSL scale(m, s): S * m, the scaling applies first.
inline Mat4 scale(const Mat4& M, const Vec3& s) noexcept {
    Mat4 r = M;
    for (int j = 0; j < 4; ++j) {
        r[0][j] = detail::saturate(s.x * M[0][j]);
        r[1][j] = detail::saturate(s.y * M[1][j]);
        r[2][j] = detail::saturate(s.z * M[2][j]);
    }
    return r;
}

/// RSL rotate(m, angle, axis): R * m, the rotation (angle in radians, right-handed about the axis:
/// a quarter turn about +z takes +x to +y) applies first. Rule: a zero axis returns m unchanged.
inline Mat4 rotate(const Mat4& M, float angle, const Vec3& axis) noexcept {
    const Vec3 a = normalize(axis);
    if (a.x == 0.0f && a.y == 0.0f && a.z == 0.0f) return M;
    const float c = cos(angle), s = sin(angle), k = 1.0f - c;
    // Rows of R for row vectors: p * R rotates p.
    const float R[3][3] = {
        {c + a.x * a.x * k, a.x * a.y * k + a.z * s, a.x * a.z * k - a.y * s},
        {a.y * a.x * k - a.z * s, c + a.y * a.y * k, a.y * a.z * k + a.x * s},
        {a.z * a.x * k + a.y * s, a.z * a.y * k - a.x * s, c + a.z * a.z * k},
    };
    Mat4 r = M;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 4; ++j)
            r[i][j] = detail::saturate(R[i][0] * M[0][j] + R[i][1] * M[1][j] + R[i][2] * M[2][j]);
    return r;
}

// ---------------------------------------------------------------------------------------------
// Splines

/// spline's bases. Knots per segment and step between segments: catmull-rom, b-spline and linear
/// use 4 knots stepping by 1 (n-3 segments); bezier steps by 3 ((n-1)/3 segments, extra knots
/// ignored); hermite takes (point, tangent) pairs and steps by 2 ((n-2)/2 segments).
enum class SplineBasis : std::uint8_t { CatmullRom, BSpline, Bezier, Hermite, Linear };

/// "catmull-rom", "b-spline" (or "bspline"), "bezier", "hermite", "linear"; anything else is nullopt.
std::optional<SplineBasis> parse_spline_basis(std::string_view name) noexcept;

/// The spline through n knots at parameter t. Rules: t is clamped to [0, 1] (NaN counts as 0);
/// fewer than 4 knots give knots[0] (0 when n < 1). Catmull-rom gives knots[1] at t = 0 and
/// knots[n-2] at t = 1; linear interpolates knots[1..n-2] piecewise linearly and ignores the first
/// and last knots. Saturates.
float spline(SplineBasis basis, float t, const float* knots, int n) noexcept;
/// As above, per component.
Vec3 spline(SplineBasis basis, float t, const Vec3* knots, int n) noexcept;
/// The default basis, catmull-rom.
inline float spline(float t, const float* knots, int n) noexcept { return spline(SplineBasis::CatmullRom, t, knots, n); }
inline Vec3 spline(float t, const Vec3* knots, int n) noexcept { return spline(SplineBasis::CatmullRom, t, knots, n); }

}  // namespace mortar::rsl
