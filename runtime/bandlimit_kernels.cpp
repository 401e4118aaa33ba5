// The smoothed operations of --bandlimit and their kernels (see bandlimit_kernels.h). Each lane is
// computed in double by plain scalar code, so every SIMD target gives the same bits.
#include "runtime/bandlimit_kernels.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

namespace mortar::bandlimit_lanes {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Beyond 9 standard deviations Phi is 0 or 1 and phi 0 in double to 1e-19: no call needed (most
// lanes of a pattern are that far from its edges).
double Phi(double z) { return z > 9 ? 1.0 : z < -9 ? 0.0 : 0.5 * std::erfc(-z * 0.70710678118654752440); }
double pdf(double z) { return std::fabs(z) > 9 ? 0.0 : 0.39894228040143267794 * std::exp(-0.5 * z * z); }

// The standard deviation of x for footprint width w; 0 for a point (or a width that is no number).
// A mean that is not finite is point-sampled too (the closed forms would give 0 * inf there).
double sigma_of(float w) { return w > 0 && std::isfinite(w) ? kSigmaPerWidth * static_cast<double>(w) : 0.0; }

// E[max(y, 0)] for y ~ N(mu, s^2), s > 0: mu Phi(mu / s) + s phi(mu / s).
double ramp_mean(double mu, double s) {
    const double z = mu / s;
    return mu * Phi(z) + s * pdf(z);
}

float narrow(double x) { return static_cast<float>(x); }

}  // namespace

double fract_mean(double m, double s) noexcept {
    if (!std::isfinite(m)) return 0.5;
    m -= std::floor(m);  // fract's mean has period 1 in m; keeps the sums' arguments small
    if (!(s > 0)) return m;
    if (m > 9 * s && 1 - m > 9 * s) return m;  // no whole number within reach: fract is x itself
    if (s < 0.25) {
        // The gaussian's mass over each period [k, k + 1) it reaches (7 sigma either side), with
        // x - k truncated to [0, 1) there: E[y; 0 <= y < 1] = mu P + s (phi(a) - phi(b)).
        double sum = 0;
        for (double k = std::floor(m - 7 * s); k <= std::floor(m + 7 * s); k += 1) {
            const double mu = m - k, a = -mu / s, b = (1 - mu) / s;
            sum += mu * (Phi(b) - Phi(a)) + s * (pdf(a) - pdf(b));
        }
        return sum;
    }
    // Wide: fract's Fourier series 1/2 - sum sin(2 pi k x) / (pi k), each harmonic damped by the
    // gaussian's exp(-2 pi^2 k^2 s^2); the terms kept reach below 1e-10.
    double sum = 0.5;
    const int harmonics = static_cast<int>(std::ceil(1.08 / s));
    for (int k = 1; k <= harmonics; ++k) {
        const double damp = std::exp(-2 * kPi * kPi * k * k * s * s);
        sum -= std::sin(2 * kPi * k * m) * damp / (kPi * k);
    }
    return sum;
}

float step(float edge, float m, float w) noexcept {
    const double s = sigma_of(w);
    if (s == 0 || !std::isfinite(m)) return m < edge ? 0.0f : 1.0f;
    return narrow(Phi((static_cast<double>(m) - edge) / s));
}

float floor(float m, float w) noexcept {
    const double s = sigma_of(w);
    if (s == 0 || !std::isfinite(m)) return std::floor(m);
    return narrow(static_cast<double>(m) - fract_mean(m, s));
}

float ceil(float m, float w) noexcept { return -floor(-m, w); }

float mod(float m, float w, float period) noexcept {
    const double s = sigma_of(w);
    if (s == 0 || !(period > 0) || !std::isfinite(m)) return rsl::mod(m, period);
    const double p = period;
    return narrow(p * fract_mean(m / p, s / p));
}

float abs(float m, float w) noexcept {
    const double s = sigma_of(w);
    if (s == 0 || !std::isfinite(m)) return std::fabs(m);
    // The folded normal's mean: |x| = max(x, 0) + max(-x, 0).
    return narrow(ramp_mean(m, s) + ramp_mean(-static_cast<double>(m), s));
}

float max(float m, float w, float c) noexcept {
    const double s = sigma_of(w);
    if (s == 0 || !std::isfinite(m)) return std::max(m, c);
    return narrow(c + ramp_mean(static_cast<double>(m) - c, s));
}

float min(float m, float w, float c) noexcept {
    const double s = sigma_of(w);
    if (s == 0 || !std::isfinite(m)) return std::min(m, c);
    return narrow(m - ramp_mean(static_cast<double>(m) - c, s));
}

float clamp(float m, float w, float lo, float hi) noexcept {
    const double s = sigma_of(w);
    if (s == 0 || !(lo <= hi) || !std::isfinite(m)) return rsl::clamp(m, lo, hi);
    // clamp(x, lo, hi) = lo + max(x - lo, 0) - max(x - hi, 0) for lo <= hi.
    const double x = m;
    return narrow(lo + ramp_mean(x - lo, s) - ramp_mean(x - hi, s));
}

float sin(float m, float w) noexcept {
    const double s = sigma_of(w);
    if (s == 0 || !std::isfinite(m)) return rsl::sin(m);
    return narrow(std::sin(static_cast<double>(m)) * std::exp(-0.5 * s * s));
}

float cos(float m, float w) noexcept {
    const double s = sigma_of(w);
    if (s == 0 || !std::isfinite(m)) return rsl::cos(m);
    return narrow(std::cos(static_cast<double>(m)) * std::exp(-0.5 * s * s));
}

float smoothstep(float e0, float e1, float m, float w) noexcept {
    const double s = sigma_of(w);
    if (s == 0 || !(e1 > e0) || !std::isfinite(m)) return rsl::smoothstep(e0, e1, m);
    // t = (x - e0) / (e1 - e0) ~ N(mt, st^2); E = E[3t^2 - 2t^3; 0 < t < 1] + P(t >= 1), from the
    // standard normal's partial moments M_k over [a, b] (M_k = (k-1) M_(k-2) + a^(k-1) phi(a) - b^(k-1) phi(b)).
    const double d = static_cast<double>(e1) - e0, mt = (m - static_cast<double>(e0)) / d, st = s / d;
    const double a = -mt / st, b = (1 - mt) / st;
    const double pa = pdf(a), pb = pdf(b);
    const double M0 = Phi(b) - Phi(a), M1 = pa - pb, M2 = M0 + a * pa - b * pb, M3 = 2 * M1 + a * a * pa - b * b * pb;
    const double E2 = mt * mt * M0 + 2 * mt * st * M1 + st * st * M2;
    const double E3 = mt * mt * mt * M0 + 3 * mt * mt * st * M1 + 3 * mt * st * st * M2 + st * st * st * M3;
    return narrow(std::clamp(3 * E2 - 2 * E3 + (1 - Phi(b)), 0.0, 1.0));
}

float stepfract(float edge, float m, float w, float period) noexcept {
    // In units of the period: x' = x / p, edge e in [0, 1]; the pattern is 1 on [k + e, k + 1).
    // The mean over the footprint's box [x - h, x + h] is the train's antiderivative at the two
    // ends, G(y) = floor(y) (1 - e) + max(fract(y) - e, 0), differenced and divided by 2h.
    const bool wide = w > 0 && std::isfinite(w) && period > 0;
    const double p = period, h = wide ? 0.5 * static_cast<double>(w) / p : 0.0;
    if (!(h >= kTinyHalfWidth)) return step(edge, rsl::mod(m, period), 0.0f);
    const double e = std::clamp(edge / p, 0.0, 1.0);
    double x = static_cast<double>(m) / p;
    if (!std::isfinite(x)) return static_cast<float>(1 - e);
    x -= std::floor(x);  // the mean has period 1 in x; keeps the antiderivative's terms small
    auto G = [e](double y) {
        const double k = std::floor(y);
        return k * (1 - e) + std::max(y - k - e, 0.0);
    };
    return narrow(std::clamp((G(x + h) - G(x - h)) / (2 * h), 0.0, 1.0));
}

float noise(float n, float w, float centre) noexcept {
    const double s = sigma_of(w);
    if (s == 0 || !std::isfinite(n)) return n;
    return narrow(centre + (static_cast<double>(n) - centre) * std::exp(-kNoiseDecay * s * s));
}

}  // namespace mortar::bandlimit_lanes

namespace mortar::vmi {

namespace {

namespace bl = mortar::bandlimit_lanes;

float operand(const PInstr& in, int a, int i) { return in.varying[a] ? in.p[a][i] : in.p[a][0]; }

// A float result from K float operands, lane by lane (once for a uniform result).
template <int K, class F> void run_lanes(Exec& x, const PInstr& in, F f) {
    auto lane = [&](int i) {
        float v[4] = {};
        for (int a = 0; a < K; ++a) v[a] = operand(in, a + 1, i);
        return f(v);
    };
    if (!in.varying[0]) {
        in.p[0][0] = lane(0);
        return;
    }
    for_active(x, [&](int i) { in.p[0][i] = lane(i); });
}

template <float (*F)(float, float) noexcept> void k2(Exec& x, const PInstr& in) {
    run_lanes<2>(x, in, [](const float* v) { return F(v[0], v[1]); });
}
template <float (*F)(float, float, float) noexcept> void k3(Exec& x, const PInstr& in) {
    run_lanes<3>(x, in, [](const float* v) { return F(v[0], v[1], v[2]); });
}
template <float (*F)(float, float, float, float) noexcept> void k4(Exec& x, const PInstr& in) {
    run_lanes<4>(x, in, [](const float* v) { return F(v[0], v[1], v[2], v[3]); });
}

// __bl_noise t(t,f,f): each component of a triple noise value pulled to its centre.
void k_noise_triple(Exec& x, const PInstr& in) {
    auto lane = [&](int i, int r) {
        for (int c = 0; c < 3; ++c) {
            const float n = in.varying[1] ? in.p[1][i + c * N] : in.p[1][c];
            in.p[0][r + c * N] = bl::noise(n, operand(in, 2, i), operand(in, 3, i));
        }
    };
    if (!in.varying[0]) {
        lane(0, 0);
        return;
    }
    for_active(x, [&](int i) { lane(i, i); });
}

}  // namespace

Kernel select_bandlimit_builtin(std::string_view row, const PInstr&) {
    static const std::unordered_map<std::string_view, Kernel> table = {
        {"__bl_step f(f,f,f)", &k3<&bl::step>},
        {"__bl_floor f(f,f)", &k2<&bl::floor>},
        {"__bl_ceil f(f,f)", &k2<&bl::ceil>},
        {"__bl_mod f(f,f,f)", &k3<&bl::mod>},
        {"__bl_abs f(f,f)", &k2<&bl::abs>},
        {"__bl_max f(f,f,f)", &k3<&bl::max>},
        {"__bl_min f(f,f,f)", &k3<&bl::min>},
        {"__bl_clamp f(f,f,f,f)", &k4<&bl::clamp>},
        {"__bl_sin f(f,f)", &k2<&bl::sin>},
        {"__bl_cos f(f,f)", &k2<&bl::cos>},
        {"__bl_smoothstep f(f,f,f,f)", &k4<&bl::smoothstep>},
        {"__bl_noise f(f,f,f)", &k3<&bl::noise>},
        {"__bl_noise t(t,f,f)", &k_noise_triple},
        {"__bl_stepfract f(f,f,f,f)", &k4<&bl::stepfract>},
    };
    auto it = table.find(row);
    return it == table.end() ? nullptr : it->second;
}

}  // namespace mortar::vmi
