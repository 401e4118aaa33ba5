// The rules of --bandlimit (issue 19): each value as a mean and a variance under the footprint's
// gaussian, and each operation's exact convolution with it (Yang and Barnes 2018). The pass that
// rewrites a program with these rules is not written yet; these are its tested arithmetic.
#pragma once

namespace mortar::bandlimit {

/// A value's mean and variance when its input is spread by the footprint's gaussian.
struct Moments {
    double mean = 0;
    double var = 0;
};

/// A value the footprint does not spread.
inline Moments exact(double x) { return {x, 0}; }

/// Sums, differences and scalings: exact for the mean; the variance assumes independent operands
/// (the paper's rule: their correlation is not tracked).
Moments add(Moments a, Moments b);
Moments sub(Moments a, Moments b);
Moments scale(Moments a, double k);
/// a * b for independent operands: mean ma mb, variance va vb + va mb^2 + vb ma^2.
Moments mul(Moments a, Moments b);
/// mix(a, b, t) = a (1 - t) + b t, from the rules above.
Moments mix(Moments a, Moments b, Moments t);

/// The rules below take x ~ N(mean, var) and give E[f(x)] and Var[f(x)] in closed form.
/// sin and cos: E sin x = sin(m) exp(-v/2), E sin^2 x = (1 - cos(2m) exp(-2v)) / 2.
Moments sin(Moments x);
Moments cos(Moments x);
/// step(edge, x): Phi((m - edge) / sigma), a Bernoulli's variance p (1 - p).
Moments step(double edge, Moments x);
/// |x|: the folded normal.
Moments abs(Moments x);
/// max(x, c), min(x, c) and clamp(x, lo, hi) against constants: the (doubly) censored normal.
Moments max(Moments x, double c);
Moments min(Moments x, double c);
Moments clamp(Moments x, double lo, double hi);
/// floor(x): the distribution over the whole numbers the gaussian reaches (exact to 1e-12 for
/// sigma up to 1e4; beyond, mean m - 1/2 and variance v + 1/12).
Moments floor(Moments x);
/// x - floor(x), and mod(x, p) = p fract(x / p) for p > 0 (the mean tends to p/2 as sigma grows).
Moments fract(Moments x);
Moments mod(Moments x, double p);

}  // namespace mortar::bandlimit
