// Mean-variance rules of --bandlimit: each operation convolved with the footprint's gaussian.
#include "compiler/bandlimit.h"

#include <algorithm>
#include <cmath>

namespace mortar::bandlimit {

namespace {

constexpr double kPi = 3.14159265358979323846;

double Phi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }
double pdf(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2 * kPi); }
double sigma_of(const Moments& x) { return std::sqrt(std::max(x.var, 0.0)); }
Moments from_moments(double m1, double m2) { return {m1, std::max(m2 - m1 * m1, 0.0)}; }

// E[x; lo < x < hi] and E[x^2; lo < x < hi] for x ~ N(m, s^2), s > 0 (infinite ends allowed).
void truncated(double m, double s, double lo, double hi, double& p, double& e1, double& e2) {
    const double a = std::isinf(lo) ? -INFINITY : (lo - m) / s, b = std::isinf(hi) ? INFINITY : (hi - m) / s;
    const double pa = std::isinf(a) ? 0 : pdf(a), pb = std::isinf(b) ? 0 : pdf(b);
    const double apa = std::isinf(a) ? 0 : a * pa, bpb = std::isinf(b) ? 0 : b * pb;
    p = Phi(b) - Phi(a);
    e1 = m * p + s * (pa - pb);
    e2 = m * m * p + 2 * m * s * (pa - pb) + s * s * (p + apa - bpb);
}

// Beyond this spread, floor and fract take their limits (the gaussian covers too many whole numbers).
constexpr double kWideSigma = 1e3;

}  // namespace

Moments add(Moments a, Moments b) { return {a.mean + b.mean, a.var + b.var}; }
Moments sub(Moments a, Moments b) { return {a.mean - b.mean, a.var + b.var}; }
Moments scale(Moments a, double k) { return {a.mean * k, a.var * k * k}; }

Moments mul(Moments a, Moments b) {
    return {a.mean * b.mean, a.var * b.var + a.var * b.mean * b.mean + b.var * a.mean * a.mean};
}

Moments mix(Moments a, Moments b, Moments t) { return add(mul(a, sub(exact(1), t)), mul(b, t)); }

Moments sin(Moments x) {
    const double m1 = std::sin(x.mean) * std::exp(-0.5 * x.var);
    const double m2 = 0.5 * (1 - std::cos(2 * x.mean) * std::exp(-2 * x.var));
    return from_moments(m1, m2);
}

Moments cos(Moments x) {
    const double m1 = std::cos(x.mean) * std::exp(-0.5 * x.var);
    const double m2 = 0.5 * (1 + std::cos(2 * x.mean) * std::exp(-2 * x.var));
    return from_moments(m1, m2);
}

Moments step(double edge, Moments x) {
    const double s = sigma_of(x);
    const double p = s > 0 ? Phi((x.mean - edge) / s) : (x.mean < edge ? 0.0 : 1.0);
    return {p, p * (1 - p)};
}

Moments abs(Moments x) {
    const double s = sigma_of(x);
    if (s == 0) return exact(std::fabs(x.mean));
    const double m1 = s * std::sqrt(2 / kPi) * std::exp(-x.mean * x.mean / (2 * x.var)) + x.mean * (1 - 2 * Phi(-x.mean / s));
    return from_moments(m1, x.mean * x.mean + x.var);
}

Moments clamp(Moments x, double lo, double hi) {
    const double s = sigma_of(x);
    if (s == 0) return exact(std::clamp(x.mean, lo, hi));
    double p, e1, e2;
    truncated(x.mean, s, lo, hi, p, e1, e2);
    const double below = std::isinf(lo) ? 0 : Phi((lo - x.mean) / s), above = std::isinf(hi) ? 0 : 1 - Phi((hi - x.mean) / s);
    const double lo_part = std::isinf(lo) ? 0 : lo * below, hi_part = std::isinf(hi) ? 0 : hi * above;
    const double lo_sq = std::isinf(lo) ? 0 : lo * lo * below, hi_sq = std::isinf(hi) ? 0 : hi * hi * above;
    return from_moments(lo_part + e1 + hi_part, lo_sq + e2 + hi_sq);
}

Moments max(Moments x, double c) { return clamp(x, c, INFINITY); }
Moments min(Moments x, double c) { return clamp(x, -INFINITY, c); }

Moments floor(Moments x) {
    const double s = sigma_of(x);
    if (s == 0) return exact(std::floor(x.mean));
    if (s > kWideSigma) return {x.mean - 0.5, x.var + 1.0 / 12};
    double m1 = 0, m2 = 0;
    const double first = std::floor(x.mean - 9 * s), last = std::floor(x.mean + 9 * s);
    for (double k = first; k <= last; k += 1) {
        const double p = Phi((k + 1 - x.mean) / s) - Phi((k - x.mean) / s);
        m1 += k * p;
        m2 += k * k * p;
    }
    return from_moments(m1, m2);
}

Moments fract(Moments x) {
    const double s = sigma_of(x);
    if (s == 0) return exact(x.mean - std::floor(x.mean));
    if (s > kWideSigma) return {0.5, 1.0 / 12};
    double m1 = 0, m2 = 0;
    const double first = std::floor(x.mean - 9 * s), last = std::floor(x.mean + 9 * s);
    for (double k = first; k <= last; k += 1) {
        // y = x - k over [k, k + 1): y ~ N(m - k, s^2) truncated to [0, 1).
        double p, e1, e2;
        truncated(x.mean - k, s, 0, 1, p, e1, e2);
        m1 += e1;
        m2 += e2;
    }
    return from_moments(m1, m2);
}

Moments mod(Moments x, double p) {
    if (!(p > 0)) return exact(0);
    return scale(fract(scale(x, 1 / p)), p);
}

}  // namespace mortar::bandlimit
