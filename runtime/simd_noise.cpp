// The noise family as SIMD kernels: the lecture's gradient noise over whole vectors of lanes, its
// tables read with gathers. Compiled once per target by Highway (foreach_target.h); each step is
// the scalar function's (runtime/noise.cpp) in the same order, with no fused multiply-add, so every
// target gives the scalar function's bits.
// Every target, the portable scalar one too, less SSSE3: the ones simd_internal.h's tables name.
#ifndef HWY_COMPILE_ALL_ATTAINABLE
#define HWY_COMPILE_ALL_ATTAINABLE
#endif
#define HWY_DISABLED_TARGETS HWY_SSSE3
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "runtime/simd_noise.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <algorithm>
#include <cstring>

#include "runtime/noise.h"
#include "runtime/simd.h"
#include "runtime/simd_internal.h"

HWY_BEFORE_NAMESPACE();
namespace mortar::simd::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;

// omega(t) = 2|t|^3 - 3|t|^2 + 1 on [-1, 1], 0 outside, as ((2a - 3) a) a + 1.
HWY_INLINE VF omega(DF d, VF t) {
    const VF a = hn::Abs(t);
    const VF r = hn::Add(hn::Mul(hn::Mul(hn::Sub(hn::Mul(hn::Set(d, 2.0f), a), hn::Set(d, 3.0f)), a), a), hn::Set(d, 1.0f));
    return hn::IfThenElseZero(hn::Lt(a, hn::Set(d, 1.0f)), r);
}

// One axis of a cell: x made finite (NaN and infinities count as 0), its lattice floor, the
// table index of that plane (the lattice wraps every 256).
//  - floor: below 2^23 through int32 truncation (exact); above, every float is whole already.
//    This is the scalar lattice_floor's result, with its sign of zero (floor(-0) is +0 there).
//  - index: the low 8 bits of the whole number. Below 2^31 an int32's; at or above 2^31 a float
//    is a multiple of 2^8, so 0, which is what the scalar int64 and fmod paths give as well.
struct Axis {
    VF frac;
    VI lo;
};
HWY_INLINE Axis axis(DF d, DI di, VF x) {
    x = hn::IfThenElseZero(hn::IsFinite(x), x);
    const auto small = hn::Lt(hn::Abs(x), hn::Set(d, 8388608.0f));  // 2^23
    VF t = hn::ConvertTo(d, hn::ConvertTo(di, hn::IfThenElseZero(small, x)));
    t = hn::Sub(t, hn::IfThenElseZero(hn::Gt(t, x), hn::Set(d, 1.0f)));
    const VF b = hn::IfThenElse(small, t, x);
    const auto in_int = hn::Lt(hn::Abs(b), hn::Set(d, 2147483648.0f));  // 2^31
    const VI mask255 = hn::Set(di, 255);
    Axis a;
    a.lo = hn::And(hn::ConvertTo(di, hn::IfThenElseZero(in_int, b)), mask255);
    a.frac = hn::Sub(x, b);
    return a;
}

#if HWY_TARGET != HWY_SCALAR
// Four vectors whose 128-bit block j holds the 4-float gradient row of lane 4j + 0, 1, 2, 3 (one
// vector each) into D vectors of one component, lanes in order.
template <int D> HWY_INLINE void transpose_rows(DF d, VF a, VF b, VF c, VF e, VF* g) {
    const hn::Repartition<double, DF> dd;
    const auto lo_ab = hn::BitCast(dd, hn::InterleaveLower(d, a, b)), lo_ce = hn::BitCast(dd, hn::InterleaveLower(d, c, e));
    g[0] = hn::BitCast(d, hn::InterleaveLower(dd, lo_ab, lo_ce));
    if constexpr (D > 1) g[1] = hn::BitCast(d, hn::InterleaveUpper(dd, lo_ab, lo_ce));
    if constexpr (D > 2) {
        const auto hi_ab = hn::BitCast(dd, hn::InterleaveUpper(d, a, b)), hi_ce = hn::BitCast(dd, hn::InterleaveUpper(d, c, e));
        g[2] = hn::BitCast(d, hn::InterleaveLower(dd, hi_ab, hi_ce));
        if constexpr (D > 3) g[3] = hn::BitCast(d, hn::InterleaveUpper(dd, hi_ab, hi_ce));
    }
}
#endif

// The gradients of D components at table rows `ix[lane]` (float offsets of 4-float rows), one
// vector per component. Each lane's row is one 128-bit load; the rows are then transposed block by
// block (four lanes a block), which is cheaper than a gather per component on the machines measured.
template <int D> HWY_INLINE void fetch_gradients(DF d, const float* grad, const int32_t* ix, VF* g) {
#if HWY_TARGET == HWY_SCALAR
    // One lane, and no shuffles.
    for (int k = 0; k < D; ++k) g[k] = hn::Set(d, grad[ix[0] + k]);
#else
    const hn::CappedTag<float, 4> d4;
    auto row = [&](int lane) { return hn::LoadU(d4, grad + ix[lane]); };
    // Vector `which` holds, in block j, the row of lane 4j + which.
    auto rows = [&](int which) -> VF {
        constexpr size_t kLanes = HWY_MAX_BYTES / sizeof(float);
        if constexpr (kLanes <= 4) {
            return row(which);
        } else if constexpr (kLanes == 8) {
            return hn::Combine(d, row(4 + which), row(which));
        } else {
            const hn::Half<DF> d8;
            return hn::Combine(d, hn::Combine(d8, row(12 + which), row(8 + which)), hn::Combine(d8, row(4 + which), row(which)));
        }
    };
    transpose_rows<D>(d, rows(0), rows(1), rows(2), rows(3), g);
#endif
}

// The gradients of two corners that differ on axis 0 only: rows `ix[lane]` and the next row, 8
// floats in a row. On AVX-512 and AVX2 each lane's pair is one 256-bit load, and the 128-bit
// blocks are sorted into the two corners' row vectors with one shuffle each: half the loads of
// fetching the corners one by one, which the other targets do.
template <int D> HWY_INLINE void fetch_gradient_pair(DF d, const float* grad, const int32_t* ix, VF* g0, VF* g1) {
#if HWY_TARGET == HWY_AVX3
    auto pair = [&](int lane) { return _mm256_loadu_ps(grad + ix[lane]); };
    VF first[4], second[4];
    for (int w = 0; w < 4; ++w) {
        // a = [lane w: row, next row | lane 4 + w: row, next row], b the same for lanes 8 + w, 12 + w.
        const __m512 a = _mm512_insertf32x8(_mm512_castps256_ps512(pair(w)), pair(4 + w), 1);
        const __m512 b = _mm512_insertf32x8(_mm512_castps256_ps512(pair(8 + w)), pair(12 + w), 1);
        first[w] = VF{_mm512_shuffle_f32x4(a, b, _MM_SHUFFLE(2, 0, 2, 0))};
        second[w] = VF{_mm512_shuffle_f32x4(a, b, _MM_SHUFFLE(3, 1, 3, 1))};
    }
    transpose_rows<D>(d, first[0], first[1], first[2], first[3], g0);
    transpose_rows<D>(d, second[0], second[1], second[2], second[3], g1);
#elif HWY_TARGET == HWY_AVX2
    VF first[4], second[4];
    for (int w = 0; w < 4; ++w) {
        // a = [lane w: row, next row], b the same for lane 4 + w.
        const __m256 a = _mm256_loadu_ps(grad + ix[w]), b = _mm256_loadu_ps(grad + ix[4 + w]);
        first[w] = VF{_mm256_permute2f128_ps(a, b, 0x20)};
        second[w] = VF{_mm256_permute2f128_ps(a, b, 0x31)};
    }
    transpose_rows<D>(d, first[0], first[1], first[2], first[3], g0);
    transpose_rows<D>(d, second[0], second[1], second[2], second[3], g1);
#else
    fetch_gradients<D>(d, grad, ix, g0);
    fetch_gradients<D>(d, grad + 4, ix, g1);
#endif
}

// Signed gradient noise of D dimensions at the points x[0..D-1].
template <int D> HWY_INLINE VF gradient(DF d, DI di, const VF* x, const noise::Lattice& t) {
    Axis ax[D];
    VF off[D][2], w[D][2];
    for (int k = 0; k < D; ++k) {
        ax[k] = axis(d, di, x[k]);
        off[k][0] = ax[k].frac;
        off[k][1] = hn::Sub(ax[k].frac, hn::Set(d, 1.0f));
        w[k][0] = omega(d, off[k][0]);
        w[k][1] = omega(d, off[k][1]);
    }
    // The corner hashes perm[i0 + perm[i1 + perm[i2 ...]]], the last axis innermost, as a tree
    // down to axis 1 (noise.cpp's corner_hashes), one gather per table read; axis 0's lookup is
    // fused with the gradient's. The far index is lo + 1, not wrapped: both tables are doubled
    // (512 entries), so entry 256 + j is entry j, which is what the wrapped index would read.
    // The row offsets are stored before any row is fetched: fetching right after the store
    // stalls on store forwarding.
    constexpr int kHigh = 1 << (D - 1);
    VI h[kHigh];
    h[0] = hn::Zero(di);
    int count = 1;
    for (int k = D - 1; k >= 1; --k) {
        const VI lo = ax[k].lo, hi = hn::Add(ax[k].lo, hn::Set(di, 1));
        for (int c = count - 1; c >= 0; --c) {
            const VI hc = h[c];
            h[2 * c + 1] = hn::GatherIndex(di, t.perm, hn::Add(hi, hc));
            h[2 * c] = hn::GatherIndex(di, t.perm, hn::Add(lo, hc));
        }
        count *= 2;
    }
    constexpr size_t kMax = HWY_MAX_BYTES / sizeof(float);
    // Corners 2j and 2j + 1 differ on axis 0 only, so their rows are neighbours in the table
    // (i0 + h and i0 + 1 + h): one stored offset serves both.
    HWY_ALIGN int32_t rows[kHigh][kMax];
    for (int high = 0; high < kHigh; ++high) hn::Store(hn::ShiftLeft<2>(hn::Add(ax[0].lo, h[high])), di, rows[high]);
    const float* grad = t.grad_of_perm[D - 1];
    VF sum = hn::Zero(d);
    for (int high = 0; high < kHigh; ++high) {
        VF g[2][D];
        fetch_gradient_pair<D>(d, grad, rows[high], g[0], g[1]);
        for (int bit0 = 0; bit0 < 2; ++bit0) {
            const int c = 2 * high + bit0;  // corner c has bit k set when it is the far end on axis k
            VF weight = hn::Set(d, 1.0f), dot = hn::Zero(d);
            for (int k = 0; k < D; ++k) {
                const int b = (c >> k) & 1;
                weight = hn::Mul(weight, w[k][b]);
                dot = hn::Add(dot, hn::Mul(g[bit0][k], off[k][b]));
            }
            sum = hn::Add(sum, hn::Mul(weight, dot));
        }
    }
    return sum;
}

template <int D> void gradient_lanes(const Coords& at, int n, bool unit, float* out) {
    const DF d;
    const DI di;
    const noise::Lattice& t = noise::lattice();
    const int L = static_cast<int>(hn::Lanes(d));
    auto finish = [&](VF s) {
        if (!unit) return s;
        // noise::to_unit: clamp(0.5 + 0.5 s, 0, 1).
        const VF r = hn::Add(hn::Set(d, 0.5f), hn::Mul(hn::Set(d, 0.5f), s));
        return hn::Min(hn::Max(r, hn::Zero(d)), hn::Set(d, 1.0f));
    };
    auto coord = [&](int k, const float* lanes) {
        return hn::Add(lanes ? hn::LoadU(d, lanes) : hn::Set(d, at.p[k][0]), hn::Set(d, at.offset[k]));
    };
    int i = 0;
    for (; i + L <= n; i += L) {
        VF x[D];
        for (int k = 0; k < D; ++k) x[k] = coord(k, at.varying[k] ? at.p[k] + i : nullptr);
        hn::StoreU(finish(gradient<D>(d, di, x, t)), d, out + i);
    }
    if (i < n) {
        // The last, partial vector through a padded copy, so nothing past lane n is read or written.
        constexpr size_t kMax = HWY_MAX_BYTES / sizeof(float);
        HWY_ALIGN float in[4][kMax];
        HWY_ALIGN float res[kMax];
        const int rest = n - i;
        VF x[D];
        for (int k = 0; k < D; ++k) {
            std::fill(in[k], in[k] + L, 0.0f);
            if (at.varying[k]) std::memcpy(in[k], at.p[k] + i, static_cast<size_t>(rest) * sizeof(float));
            x[k] = coord(k, at.varying[k] ? in[k] : nullptr);
        }
        hn::Store(finish(gradient<D>(d, di, x, t)), d, res);
        std::memcpy(out + i, res, static_cast<size_t>(rest) * sizeof(float));
    }
}

void GradientNoise(int dims, const Coords& at, int n, bool unit, float* out) {
    switch (dims) {
    case 1: gradient_lanes<1>(at, n, unit, out); break;
    case 2: gradient_lanes<2>(at, n, unit, out); break;
    case 3: gradient_lanes<3>(at, n, unit, out); break;
    default: gradient_lanes<4>(at, n, unit, out); break;
    }
}

}  // namespace mortar::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace mortar::simd {

void gradient_noise(int dims, const Coords& at, int n, bool unit, float* out) {
    using Fn = void (*)(int, const Coords&, int, bool, float*);
    static constexpr Fn kTable[kTargets] = MORTAR_SIMD_TABLE(GradientNoise);
    if (n > 0) kTable[target_index()](dims, at, n, unit, out);
}

}  // namespace mortar::simd
#endif
