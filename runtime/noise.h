// The noise family: the lecture's gradient noise (Perlin 1985) and its variants (the lecture's
// value noise, Perlin's improved noise of 2002, simplex noise) in 1 to 4 dimensions, periodic
// forms, and cellular noise. Shared by the VM's kernels, native shaders and the quality tool.
//
// The lecture's formula: Noise(p) is the sum over the 2^D lattice corners c around p of
//   omega(p - c) . <Gamma_c, p - c>,   omega(t) = prod over axes of (2|t|^3 - 3|t|^2 + 1),
//   Gamma_c = G[R(i + R(j + R(k ...)))],   R(i) = P[i mod 256],
// with P a permutation of 0..255 and G a table of 256 unit gradients, both doubled so no `mod` is
// left in the chain. It is zero at every lattice point. RSL's noise is 0.5 + 0.5 * Noise, so
// exactly 0.5 there.
//
// Every variant comes in float and double (overloaded on the pointer type); the double forms use
// the same tables, so they differ from the float ones only by rounding and hold their fraction
// bits to far larger coordinates. Lattice coordinates are reduced by the table period (256) while
// still floating point, before any conversion to an integer, so no coordinate overflows an index;
// a non-finite coordinate counts as 0.
#pragma once

#include <cstdint>
#include <string_view>

#include "runtime/rsl_math.h"

namespace mortar::noise {

using rsl::Vec3;

/// The selectable noise functions behind RSL's `noise`, `snoise` and `pnoise`.
enum class Variant : uint8_t { Gradient, Value, Improved, Simplex };
inline constexpr Variant kVariants[] = {Variant::Gradient, Variant::Value, Variant::Improved, Variant::Simplex};
/// "gradient", "value", "improved", "simplex".
const char* variant_name(Variant v) noexcept;
/// The variant named `name`; false if there is none.
bool variant_from_name(std::string_view name, Variant& out) noexcept;

/// Signed gradient noise of dimension D at p[0..D-1]; `period`, if not null, makes it periodic with
/// those (whole-number, at least 1) periods per axis. Zero at lattice points.
template <int D> float gradient(const float* p, const float* period = nullptr) noexcept;
template <int D> double gradient(const double* p, const double* period = nullptr) noexcept;

/// The gradient Gamma at lattice corner `index` (each in 0..255): for tests of the formula.
template <int D> const float* lattice_gradient(const int* index) noexcept;

/// The lecture's value noise: random values at the lattice points, interpolated by Catmull-Rom
/// splines through the 4 lattice values along each axis (4^D of them; 64 in 3D). It passes
/// through the lattice values (uniform in [-0.5, 0.5]), so unlike gradient noise it is not zero
/// there. Signed; the spline's overshoot keeps it within 0.5 * 1.25^D (below 1 up to 3D).
template <int D> float value(const float* p, const float* period = nullptr) noexcept;
template <int D> double value(const double* p, const double* period = nullptr) noexcept;

/// The lattice value that value noise interpolates at corner `index` (each in 0..255).
template <int D> float lattice_value(const int* index) noexcept;

/// Perlin's improved noise (SIGGRAPH 2002) exactly as his reference implementation computes it, in
/// double precision: quintic fade 6t^5 - 15t^4 + 10t^3, the 12 cube-edge gradients chosen by the
/// low four bits of the hash, and his reference permutation. Signed, zero at lattice points.
double improved(double x, double y, double z) noexcept;

/// Improved noise in D dimensions (the same lattice, hash and fade; D = 3 is the reference above).
/// The gradients: 1D, 16 slopes of magnitude 0.5 to 1; 2D, 8 unit directions 45 degrees apart;
/// 3D, Perlin's 12 cube edges; 4D, the 32 edges of the tesseract (one coordinate 0, three +-1),
/// the 4D sum scaled by 0.85 to about [-1, 1].
template <int D> float improved(const float* p, const float* period = nullptr) noexcept;
template <int D> double improved(const double* p, const double* period = nullptr) noexcept;

/// Simplex noise (Perlin 2001, in Gustavson's formulation): the 1 + D corners of the simplex of the
/// skewed lattice around p, each contributing (r^2 - |d|^2)^4 <g, d> with r^2 = 0.5 (so that it is
/// continuous), scaled to about [-1, 1]; Perlin's permutation; gradients from the cube (2D, 3D) or
/// tesseract (4D) edges. Not periodic: the skewed lattice does not repeat along the axes.
template <int D> float simplex(const float* p) noexcept;
template <int D> double simplex(const double* p) noexcept;

/// Cellular noise: one value in [0, 1) per unit cell of the lattice (what floor(p) gives).
template <int D> float cell(const float* p) noexcept;

/// Signed noise of variant V. Periodic simplex noise is periodic gradient noise: the simplex
/// lattice cannot repeat with arbitrary whole periods along the axes.
template <Variant V, int D, class T> inline T evaluate(const T* p, const T* period = nullptr) noexcept {
    if constexpr (V == Variant::Gradient) return gradient<D>(p, period);
    else if constexpr (V == Variant::Value) return value<D>(p, period);
    else if constexpr (V == Variant::Improved) return improved<D>(p, period);
    else return period ? gradient<D>(p, period) : simplex<D>(p);
}

/// The same with the variant chosen at run time.
template <int D, class T> T evaluate(Variant v, const T* p, const T* period = nullptr) noexcept {
    switch (v) {
    case Variant::Value: return evaluate<Variant::Value, D>(p, period);
    case Variant::Improved: return evaluate<Variant::Improved, D>(p, period);
    case Variant::Simplex: return evaluate<Variant::Simplex, D>(p, period);
    case Variant::Gradient: break;
    }
    return evaluate<Variant::Gradient, D>(p, period);
}

/// RSL's [0, 1] form of a signed noise: 0.5 + 0.5 s, clamped (only value, improved and simplex
/// noise ever reach past +-1, and rarely; see docs/noise.md).
inline float to_unit(float s) noexcept { return rsl::clamp(0.5f + 0.5f * s, 0.0f, 1.0f); }

// RSL's forms of the lecture's noise, in [0, 1].
inline float noise1(float x) noexcept { return 0.5f + 0.5f * gradient<1>(&x); }
inline float noise2(float s, float t) noexcept {
    const float p[2] = {s, t};
    return 0.5f + 0.5f * gradient<2>(p);
}
inline float noise3(const Vec3& v) noexcept {
    const float p[3] = {v.x, v.y, v.z};
    return 0.5f + 0.5f * gradient<3>(p);
}
inline float noise4(const Vec3& v, float t) noexcept {
    const float p[4] = {v.x, v.y, v.z, t};
    return 0.5f + 0.5f * gradient<4>(p);
}

/// The gradient noise's tables, for the SIMD kernels (runtime/simd_noise.cpp), which must read the
/// very values the scalar functions read: the permutation, doubled (512 entries), and for each
/// dimension D = 1..4 the gradients at the permutation's entries, `grad_of_perm[D - 1][4 * i + k]`
/// = component k of the gradient at hash perm[i], so that the last axis' lookup and its gradient's
/// are one gather.
/// The other variants' tables likewise: Perlin's permutation, doubled (improved and simplex noise);
/// `value_of_perm[i]` = the value noise's lattice value at hash perm[i] (512 entries); and
/// `simplex_edge[4 * h + k]` = component k of the cube edge simplex noise takes for hash h (h % 12).
struct Lattice {
    const int32_t* perm;
    const float* grad_of_perm[4];
    const int32_t* perlin;
    const float* value_of_perm;
    const float* simplex_edge;
};
const Lattice& lattice() noexcept;

/// The offsets that decorrelate the components of a triple-valued noise.
inline constexpr float kComponentOffset[3][4] = {
    {0.0f, 0.0f, 0.0f, 0.0f}, {31.416f, 77.13f, 13.7f, 5.9f}, {-57.7f, 11.3f, 91.1f, -23.4f}};

}  // namespace mortar::noise
