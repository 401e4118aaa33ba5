// RSL's lighting integrals at one point over a grid's lights (RenderMan Interface 3.2, 15.6),
// shared by the VM's kernels and native shaders so both give the same bits.
#pragma once

#include <vector>

#include "runtime/rsl_math.h"
#include "runtime/vm.h"

namespace mortar {

enum class Integral { Ambient, Diffuse, Specular, Phong };

/// The exponent specular and phong raise their cosine to: 8/roughness (PRMan's and BMRT's choice;
/// the specification's example uses 1/roughness) for specular, `size` for phong.
template <Integral K> inline float light_exponent(float arg) noexcept {
    return K == Integral::Specular ? rsl::safe_div(8.0f, arg) : arg;
}

/// One light's term added to `sum` at one point: L toward the light (zero: an ambient light), its
/// colour Cl, the unit normal Nn, the unit view vector V and the exponent e. Ambient adds the
/// ambient lights' Cl; diffuse, specular and phong the others' in the hemisphere around Nn, as
/// `illuminance(P, N, PI/2)` gathers them (a light at ndotl <= 0 adds nothing), with H the half
/// vector of L and V. Straight-line code: every term is computed and then selected.
template <Integral K>
inline rsl::Vec3 light_lane(const rsl::Vec3& sum, const rsl::Vec3& L, const rsl::Vec3& Cl, const rsl::Vec3& Nn,
                            const rsl::Vec3& V, float e) noexcept {
    using rsl::Vec3;
    const bool ambient = (L.x == 0.0f) & (L.y == 0.0f) & (L.z == 0.0f);
    if constexpr (K == Integral::Ambient) {
        const Vec3 with = sum + Cl;
        return ambient ? with : sum;
    } else {
        const Vec3 Ln = rsl::normalize(L);
        const float ndotl = rsl::dot(Nn, Ln);
        Vec3 term;
        if constexpr (K == Integral::Diffuse) {
            term = Cl * ndotl;
        } else if constexpr (K == Integral::Specular) {
            const Vec3 H = rsl::normalize(Ln + V);
            term = Cl * rsl::pow(rsl::max(0.0f, rsl::dot(Nn, H)), e);
        } else {
            const Vec3 R = rsl::reflect(-V, Nn);
            term = Cl * rsl::pow(rsl::max(0.0f, rsl::dot(R, Ln)), e);
        }
        const Vec3 with = sum + term;
        const bool take = !ambient & !(ndotl <= 0.0f);
        return take ? with : sum;
    }
}

/// The integral at lane i over the grid's lights (L and Cl component-major, kGridSize lanes a
/// component; a null L is ambient, a null Cl black): light_lane light by light, in order.
template <Integral K>
inline rsl::Vec3 light_integral(const std::vector<LightValues>& lights, int i, const rsl::Vec3& Nn,
                                const rsl::Vec3& V, float exponent_arg) {
    using rsl::Vec3;
    constexpr int N = kGridSize;
    Vec3 sum(0.0f);
    const float e = light_exponent<K>(exponent_arg);
    for (const LightValues& l : lights) {
        const Vec3 L = l.L ? Vec3(l.L[i], l.L[i + N], l.L[i + 2 * N]) : Vec3(0.0f);
        const Vec3 Cl = l.Cl ? Vec3(l.Cl[i], l.Cl[i + N], l.Cl[i + 2 * N]) : Vec3(0.0f);
        sum = light_lane<K>(sum, L, Cl, Nn, V, e);
    }
    return sum;
}

}  // namespace mortar
