// The few rsl_math.h operations the hit stage runs per lane, in forms GCC if-converts and so
// vectorises (rsl::detail::saturate's chain of selects defeats its if-conversion inside the
// longer loops): the same arithmetic and the same rules, bit for bit.
#pragma once

#include <bit>
#include <cfloat>
#include <cstdint>
#include <cmath>

#include "runtime/rsl_math.h"

namespace mortar::render::stage::lane {

using rsl::Mat4;
using rsl::Vec3;

/// rsl::detail::saturate: NaN -> 0, +-Inf -> +-FLT_MAX, anything else unchanged. In integer
/// masks on the bits, so no select is left for the if-conversion to fail on.
inline float saturate(float x) noexcept {
    const uint32_t u = std::bit_cast<uint32_t>(x);
    const uint32_t magnitude = u & 0x7fffffffu;
    const uint32_t inf = 0u - static_cast<uint32_t>(magnitude == 0x7f800000u);
    const uint32_t nan = 0u - static_cast<uint32_t>(magnitude > 0x7f800000u);
    const uint32_t largest = (u & 0x80000000u) | 0x7f7fffffu;
    return std::bit_cast<float>(((u & ~inf) | (largest & inf)) & ~nan);
}
inline Vec3 saturate(const Vec3& v) noexcept { return {saturate(v.x), saturate(v.y), saturate(v.z)}; }

/// rsl::dot.
inline float dot(const Vec3& a, const Vec3& b) noexcept { return saturate(a.x * b.x + a.y * b.y + a.z * b.z); }

/// rsl::transform_vector.
inline Vec3 transform_vector(const Mat4& M, const Vec3& v) noexcept {
    return saturate(Vec3(v.x * M[0][0] + v.y * M[1][0] + v.z * M[2][0], v.x * M[0][1] + v.y * M[1][1] + v.z * M[2][1],
                         v.x * M[0][2] + v.y * M[1][2] + v.z * M[2][2]));
}

/// rsl::transform_normal_by_inverse.
inline Vec3 transform_normal_by_inverse(const Mat4& Minv, const Vec3& n) noexcept {
    return saturate(Vec3(n.x * Minv[0][0] + n.y * Minv[0][1] + n.z * Minv[0][2], n.x * Minv[1][0] + n.y * Minv[1][1] + n.z * Minv[1][2],
                         n.x * Minv[2][0] + n.y * Minv[2][1] + n.z * Minv[2][2]));
}

/// rsl::safe_div.
inline float safe_div(float a, float b) noexcept {
    const float q = saturate(a / b);
    return b == 0.0f ? 0.0f : q;
}

/// rsl::normalize: v / length(v), the zero vector for the zero vector, tiny and huge vectors
/// rescaled by their largest component first.
inline Vec3 normalize(const Vec3& v) noexcept {
    const float d = v.x * v.x + v.y * v.y + v.z * v.z;
    const bool ordinary = (d >= FLT_MIN) & (d <= FLT_MAX);
    const float ax = std::fabs(v.x), ay = std::fabs(v.y), az = std::fabs(v.z);
    const float m0 = ax < ay ? ay : ax;
    const float m = m0 < az ? az : m0;
    const Vec3 rescaled(safe_div(v.x, m), safe_div(v.y, m), safe_div(v.z, m));  // the largest component is +-1
    const Vec3 s(ordinary ? v.x : rescaled.x, ordinary ? v.y : rescaled.y, ordinary ? v.z : rescaled.z);
    const float ds = rescaled.x * rescaled.x + rescaled.y * rescaled.y + rescaled.z * rescaled.z;
    const float l = std::sqrt(ordinary ? d : ds);
    const bool nonzero = (m > 0.0f) & (m <= FLT_MAX);
    return {nonzero ? s.x / l : 0.0f, nonzero ? s.y / l : 0.0f, nonzero ? s.z / l : 0.0f};
}

/// True if v's squared length (summed as normalize sums it) is a normal float, where normalize is
/// v / sqrt of it and normalize_ordinary gives the same bits.
inline bool ordinary_length(const Vec3& v) noexcept {
    const float d = v.x * v.x + v.y * v.y + v.z * v.z;
    return (d >= FLT_MIN) & (d <= FLT_MAX);
}

/// normalize without its rescaling of tiny and huge vectors: for a grid whose every vector has an
/// ordinary_length (checked first, per grid), the same bits for half normalize's divisions.
inline Vec3 normalize_ordinary(const Vec3& v) noexcept {
    const float l = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    return {v.x / l, v.y / l, v.z / l};
}

}  // namespace mortar::render::stage::lane
