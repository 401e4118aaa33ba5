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
#include <cmath>
#include <cstdint>
#include <cstring>

#include "runtime/noise.h"
#include "runtime/simd.h"
#include "runtime/simd_internal.h"
#include "runtime/simd_noise.h"

#ifndef MORTAR_SIMD_NOISE_DETAIL
#define MORTAR_SIMD_NOISE_DETAIL
namespace mortar::simd::detail {
/// perm[i] | perm[i + 1] << 16 for i in 0..511 (noise::lattice().perm, doubled; entry 511's
/// neighbour is entry 0, which no lookup reaches).
const int32_t* perm_pairs() noexcept;
/// The permutation's 256 entries as bytes, 64-byte aligned.
const uint8_t* perm_bytes() noexcept;
/// Whether the avx512 target reads the permutation with byte permutes (use_byte_permutes).
bool byte_permutes_on() noexcept;
}  // namespace mortar::simd::detail
#endif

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
//  - floor: the scalar lattice_floor's result. On x86 the rounding instruction's floor, exact for
//    every float; it keeps -0 where lattice_floor gives +0, which only flips the sign of a zero
//    fraction, and no result can see that: the weights take |t|, and each dot product starts
//    from +0, to which a signed zero adds nothing. Elsewhere (the portable target) through int32
//    truncation below 2^23; above it every float is whole already.
//  - index: the low 8 bits of the whole number. Below 2^31 an int32's; at or above 2^31 a float
//    is a multiple of 2^8, so 0, which is what the scalar int64 and fmod paths give as well (x86's
//    truncation gives 0x80000000 out of range, whose low 8 bits are that 0).
struct Axis {
    VF frac;
    VI lo;
};
HWY_INLINE Axis axis(DF d, DI di, VF x) {
    x = hn::IfThenElseZero(hn::IsFinite(x), x);
    const VI mask255 = hn::Set(di, 255);
    Axis a;
#if HWY_TARGET != HWY_SSE4 && HWY_TARGET != HWY_AVX2 && HWY_TARGET != HWY_AVX3
    const auto small = hn::Lt(hn::Abs(x), hn::Set(d, 8388608.0f));  // 2^23
    VF t = hn::ConvertTo(d, hn::ConvertTo(di, hn::IfThenElseZero(small, x)));
    t = hn::Sub(t, hn::IfThenElseZero(hn::Gt(t, x), hn::Set(d, 1.0f)));
    const VF b = hn::IfThenElse(small, t, x);
    const auto in_int = hn::Lt(hn::Abs(b), hn::Set(d, 2147483648.0f));  // 2^31
    a.lo = hn::And(hn::ConvertTo(di, hn::IfThenElseZero(in_int, b)), mask255);
#else
    const VF b = hn::Floor(x);
#if HWY_TARGET == HWY_AVX3
    const VI whole = VI{_mm512_cvttps_epi32(b.raw)};
#elif HWY_TARGET == HWY_AVX2
    const VI whole = VI{_mm256_cvttps_epi32(b.raw)};
#else
    const VI whole = VI{_mm_cvttps_epi32(b.raw)};
#endif
    a.lo = hn::And(whole, mask255);
#endif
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

// The permutation read a vector of indices at a time: perm[i] for table indices i in 0..511 (the
// doubled table), and the neighbouring pair perm[i], perm[i + 1] that a corner and its neighbour
// along an axis hash through.
//  - PermGathers: gathers. A pair is one gather from a table that packs perm[i] and perm[i + 1]
//    into one int32 (16 bits each), so a tree level costs half the gathers of reading one by one.
//  - PermBytes (the avx512 target, where the CPU has AVX-512 VBMI): the 256 entries held as bytes
//    in four registers and read with byte permutes, no memory access at all. Byte 0 of each int32
//    lane is its index modulo 256, which is the doubled table's entry; vpermi2b picks from 128
//    bytes by the low 7 bits, and bit 7 chooses between the two halves.
struct PermGathers {
    const int32_t* perm;
    const int32_t* pairs;
    HWY_INLINE VI one(DI di, VI i) const { return hn::GatherIndex(di, perm, i); }
    HWY_INLINE void two(DI di, VI i, VI& first, VI& second) const {
        const VI v = hn::GatherIndex(di, pairs, i);
        first = hn::And(v, hn::Set(di, 0xFFFF));
        second = hn::ShiftRight<16>(v);
    }
};

#if HWY_TARGET == HWY_AVX3
struct PermBytes {
    __m512i q[4];  // entries 64j .. 64j + 63 in q[j]
    explicit PermBytes(const uint8_t* bytes) {
        for (int j = 0; j < 4; ++j) q[j] = _mm512_load_si512(bytes + 64 * j);
    }
    HWY_INLINE VI one(DI, VI i) const {
        // The instruction is written out because the avx512 target is compiled without VBMI (it
        // must run where there is none); this runs only where the CPU has it.
        __m512i low = i.raw, high = i.raw;
        asm("vpermi2b %2, %1, %0" : "+v"(low) : "v"(q[0]), "v"(q[1]));
        asm("vpermi2b %2, %1, %0" : "+v"(high) : "v"(q[2]), "v"(q[3]));
        const __m512i r = _mm512_mask_blend_epi8(_mm512_movepi8_mask(i.raw), low, high);
        return VI{_mm512_and_si512(r, _mm512_set1_epi32(255))};
    }
    HWY_INLINE void two(DI di, VI i, VI& first, VI& second) const {
        first = one(di, i);
        second = one(di, hn::Add(i, hn::Set(di, 1)));
    }
};
#endif

// The sum over a cell's 2^D corners (noise.cpp's gradient_t from its corner hashes on), given
// each axis' near and far table index, offsets and weights. Plain (kWrapped false): the far index
// is the near one + 1, not wrapped, so each tree level reads its pairs of neighbours at once and
// corners 2j and 2j + 1 (which differ on axis 0 only) have neighbouring gradient rows (i0 + h and
// i0 + 1 + h) that one load fetches. Periodic (kWrapped): the far index is its own, read alone.
// Both tables are doubled (512 entries), so entry 256 + j is entry j, which is what a wrapped
// index would read.
template <int D, bool kWrapped, class Perm>
HWY_INLINE VF gradient_sum(DF d, DI di, const Perm& perm, const float* grad, const VI (*idx)[2], const VF (*off)[2], const VF (*w)[2]) {
    // The corner hashes perm[i0 + perm[i1 + perm[i2 ...]]], the last axis innermost, as a tree
    // down to axis 1 (noise.cpp's corner_hashes); axis 0's lookup is fused with the gradient's.
    constexpr int kHigh = 1 << (D - 1);
    VI h[kHigh];
    h[0] = hn::Zero(di);
    int count = 1;
    for (int k = D - 1; k >= 1; --k) {
        for (int c = count - 1; c >= 0; --c) {
            const VI hc = h[c];
            if constexpr (kWrapped) {
                h[2 * c + 1] = perm.one(di, hn::Add(idx[k][1], hc));
                h[2 * c] = perm.one(di, hn::Add(idx[k][0], hc));
            } else {
                perm.two(di, hn::Add(idx[k][0], hc), h[2 * c], h[2 * c + 1]);
            }
        }
        count *= 2;
    }
    // The corners' weights w0 w1 ... in the scalar order (1 * w0 is w0 exactly), each product of
    // the first k axes shared by the corners that agree on them.
    VF weight[1 << D];
    weight[0] = w[0][0];
    weight[1] = w[0][1];
    for (int k = 1; k < D; ++k)
        for (int c = (1 << k) - 1; c >= 0; --c) {
            weight[c + (1 << k)] = hn::Mul(weight[c], w[k][1]);
            weight[c] = hn::Mul(weight[c], w[k][0]);
        }
    // The row offsets are stored before any row is fetched: fetching right after the store
    // stalls on store forwarding.
    constexpr size_t kMax = HWY_MAX_BYTES / sizeof(float);
    constexpr int kRows = kWrapped ? 2 : 1;
    HWY_ALIGN int32_t rows[kHigh][kRows][kMax];
    for (int high = 0; high < kHigh; ++high)
        for (int r = 0; r < kRows; ++r) hn::Store(hn::ShiftLeft<2>(hn::Add(idx[0][r], h[high])), di, rows[high][r]);
    VF sum = hn::Zero(d);
    for (int high = 0; high < kHigh; ++high) {
        VF g[2][D];
        if constexpr (kWrapped) {
            fetch_gradients<D>(d, grad, rows[high][0], g[0]);
            fetch_gradients<D>(d, grad, rows[high][1], g[1]);
        } else {
            fetch_gradient_pair<D>(d, grad, rows[high][0], g[0], g[1]);
        }
        for (int bit0 = 0; bit0 < 2; ++bit0) {
            const int c = 2 * high + bit0;  // corner c has bit k set when it is the far end on axis k
            VF dot = hn::Zero(d);
            for (int k = 0; k < D; ++k) dot = hn::Add(dot, hn::Mul(g[bit0][k], off[k][(c >> k) & 1]));
            sum = hn::Add(sum, hn::Mul(weight[c], dot));
        }
    }
    return sum;
}

// Signed gradient noise of D dimensions at the points x[0..D-1].
template <int D, class Perm> HWY_INLINE VF gradient(DF d, DI di, const VF* x, const Perm& perm, const float* grad) {
    VI idx[D][2];
    VF off[D][2], w[D][2];
    for (int k = 0; k < D; ++k) {
        const Axis ax = axis(d, di, x[k]);
        idx[k][0] = ax.lo;
        off[k][0] = ax.frac;
        off[k][1] = hn::Sub(ax.frac, hn::Set(d, 1.0f));
        w[k][0] = omega(d, off[k][0]);
        w[k][1] = omega(d, off[k][1]);
    }
    return gradient_sum<D, false>(d, di, perm, grad, idx, off, w);
}

template <int D, class Perm> HWY_INLINE void gradient_run(const Coords& at, int n, bool unit, float* out, const Perm& perm) {
    const DF d;
    const DI di;
    const float* grad = noise::lattice().grad_of_perm[D - 1];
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
        hn::StoreU(finish(gradient<D>(d, di, x, perm, grad)), d, out + i);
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
        hn::Store(finish(gradient<D>(d, di, x, perm, grad)), d, res);
        std::memcpy(out + i, res, static_cast<size_t>(rest) * sizeof(float));
    }
}

template <int D> void gradient_lanes(const Coords& at, int n, bool unit, float* out) {
#if HWY_TARGET == HWY_AVX3
    if (detail::byte_permutes_on()) {
        gradient_run<D>(at, n, unit, out, PermBytes(detail::perm_bytes()));
        return;
    }
#endif
    gradient_run<D>(at, n, unit, out, PermGathers{noise::lattice().perm, detail::perm_pairs()});
}

void GradientNoise(int dims, const Coords& at, int n, bool unit, float* out) {
    switch (dims) {
    case 1: gradient_lanes<1>(at, n, unit, out); break;
    case 2: gradient_lanes<2>(at, n, unit, out); break;
    case 3: gradient_lanes<3>(at, n, unit, out); break;
    default: gradient_lanes<4>(at, n, unit, out); break;
    }
}

// --- the rest of the family: periodic gradient, value, improved, simplex and cellular noise ----------
// Each is noise.cpp's function step by step over whole vectors, for coordinates (and periods) of
// magnitude below kExact: there the lattice arithmetic is exact in float and int32 (a floor through
// an int32 truncation, a whole number's residue through one float division and one correction, a
// table index from the low 8 bits), and the scalar function's float, int64 and fmod paths agree
// with it. A vector holding anything else (larger magnitudes, NaN, infinities) is handed to the
// scalar function lane by lane, so every input gives the scalar bits.

// Simplex noise skews its coordinates by up to (sqrt(D + 1) - 1) |x| < 1.24 |x|, which must stay
// inside int32 truncation's exact floor: 2^21 leaves room; periodic residues need 2^22.
constexpr float kExact = 2097152.0f;  // 2^21

// floor(x) for |x| < 2^31, +0 for -0, as noise.cpp's lattice_floor.
HWY_INLINE VF floor_small(DF d, DI di, VF x) {
    const VF t = hn::ConvertTo(d, hn::ConvertTo(di, x));
    return hn::Sub(t, hn::IfThenElseZero(hn::Gt(t, x), hn::Set(d, 1.0f)));
}
// std::floor's result (-0 for -0), for |x| < 2^31.
HWY_INLINE VF floor_std(DF d, DI di, VF x) { return hn::IfThenElse(hn::Eq(x, hn::Zero(d)), x, floor_small(d, di, x)); }

// A period as the scalar code takes it, max(1, floor(period)), for |period| < kExact.
HWY_INLINE VF period_of(DF d, DI di, VF period) { return hn::Max(hn::Set(d, 1.0f), floor_small(d, di, period)); }

// b mod P in [0, P) for whole b and P, |b| < 2^22, 1 <= P < 2^22: the rounded quotient's floor is
// at most one off, b - qP is exact (all below 2^24), and one step corrects it. This is fmod's
// exact residue, moved into [0, P) as lattice_mod does.
HWY_INLINE VF mod_whole(DF d, DI di, VF b, VF P) {
    const VF q = floor_small(d, di, hn::Div(b, P));
    VF r = hn::Sub(b, hn::Mul(q, P));
    r = hn::IfThenElse(hn::Lt(r, hn::Zero(d)), hn::Add(r, P), r);
    return hn::IfThenElse(hn::Ge(r, P), hn::Sub(r, P), r);
}

HWY_INLINE VI low8(DI di, VF d_whole) { return hn::And(hn::ConvertTo(di, d_whole), hn::Set(di, 255)); }

// One axis as cell_ends gives it: the table indices of the two lattice planes around x and x's
// fraction between them. Not periodic, the far index is lo + 1 unwrapped (the tables are doubled).
HWY_INLINE VF cell_ends(DF d, DI di, VF x, const VF* period, VI& lo, VI& hi) {
    const VF b = floor_small(d, di, x);
    if (!period) {
        lo = low8(di, b);
        hi = hn::Add(lo, hn::Set(di, 1));
    } else {
        const VF P = period_of(d, di, *period);
        const VF l0 = mod_whole(d, di, b, P);
        VF l1 = hn::Add(l0, hn::Set(d, 1.0f));
        l1 = hn::IfThenZeroElse(hn::Ge(l1, P), l1);
        lo = low8(di, l0);
        hi = low8(di, l1);
    }
    return hn::Sub(x, b);
}

HWY_INLINE hn::Mask<DF> bit_set(DF d, DI di, VI h, int bit) {
    return hn::RebindMask(d, hn::TestBit(h, hn::Set(di, 1 << bit)));
}
HWY_INLINE VF negate_if(hn::Mask<DF> m, VF v) { return hn::IfThenElse(m, hn::Neg(v), v); }

// Periodic gradient noise: gradient_t with cell_ends' periodic indices, through the plain
// noise's corner sum. The far index is wrapped here, so it is read on its own, and the two
// corners along axis 0 are not neighbouring rows: each corner's row is fetched alone.
template <int D> HWY_INLINE VF gradient_periodic(DF d, DI di, const VF* x, const VF* period, const noise::Lattice& t) {
    VI idx[D][2];
    VF off[D][2], w[D][2];
    for (int k = 0; k < D; ++k) {
        const VF f = cell_ends(d, di, x[k], &period[k], idx[k][0], idx[k][1]);
        off[k][0] = f;
        off[k][1] = hn::Sub(f, hn::Set(d, 1.0f));
        w[k][0] = omega(d, off[k][0]);
        w[k][1] = omega(d, off[k][1]);
    }
    return gradient_sum<D, true>(d, di, PermGathers{t.perm, detail::perm_pairs()}, t.grad_of_perm[D - 1], idx, off, w);
}

// Catmull-Rom between v1 and v2, in noise.cpp's order of operations.
HWY_INLINE VF catmull_rom(DF d, VF v0, VF v1, VF v2, VF v3, VF t) {
    const VF two = hn::Set(d, 2.0f), three = hn::Set(d, 3.0f);
    const VF a = hn::Mul(two, v1);
    const VF b = hn::Mul(hn::Sub(v2, v0), t);
    VF c = hn::Sub(hn::Add(hn::Sub(hn::Mul(two, v0), hn::Mul(hn::Set(d, 5.0f), v1)), hn::Mul(hn::Set(d, 4.0f), v2)), v3);
    c = hn::Mul(hn::Mul(c, t), t);
    VF e = hn::Add(hn::Sub(hn::Sub(hn::Mul(three, v1), v0), hn::Mul(three, v2)), v3);
    e = hn::Mul(hn::Mul(hn::Mul(e, t), t), t);
    return hn::Mul(hn::Set(d, 0.5f), hn::Add(hn::Add(hn::Add(a, b), c), e));
}

// Value noise: the 4^D lattice values around x (hashed with the last axis innermost, the last
// lookup fused with the value's) and Catmull-Rom along axis 0, then 1, ...
template <int D> HWY_INLINE VF value(DF d, DI di, const VF* x, const VF* period, const noise::Lattice& t) {
    VI idx[D][4];
    VF frac[D];
    for (int k = 0; k < D; ++k) {
        const VF b = floor_small(d, di, x[k]);
        frac[k] = hn::Sub(x[k], b);
        if (!period) {
            const VI base = hn::ConvertTo(di, b);
            for (int j = 0; j < 4; ++j) idx[k][j] = hn::And(hn::Add(base, hn::Set(di, j - 1)), hn::Set(di, 255));
        } else {
            // lattice_mod(b + j - 1, P) for j = 0..3: the first residue, then one up each, back to 0 at P.
            const VF P = period_of(d, di, period[k]);
            VF l = mod_whole(d, di, hn::Sub(b, hn::Set(d, 1.0f)), P);
            for (int j = 0; j < 4; ++j) {
                idx[k][j] = low8(di, l);
                l = hn::Add(l, hn::Set(d, 1.0f));
                l = hn::IfThenZeroElse(hn::Ge(l, P), l);
            }
        }
    }
    constexpr int kCount = 1 << (2 * D);
    VI h[kCount / 4];
    h[0] = hn::Zero(di);
    int count = 1;
    for (int k = D - 1; k >= 1; --k) {
        for (int c = count - 1; c >= 0; --c) {
            const VI hc = h[c];
            for (int j = 3; j >= 0; --j) h[4 * c + j] = hn::GatherIndex(di, t.perm, hn::Add(idx[k][j], hc));
        }
        count *= 4;
    }
    VF v[kCount];
    for (int c = 0; c < count; ++c)
        for (int j = 0; j < 4; ++j) v[4 * c + j] = hn::GatherIndex(d, t.value_of_perm, hn::Add(idx[0][j], h[c]));
    count *= 4;
    for (int k = 0; k < D; ++k) {
        count /= 4;
        for (int c = 0; c < count; ++c) v[c] = catmull_rom(d, v[4 * c], v[4 * c + 1], v[4 * c + 2], v[4 * c + 3], frac[k]);
    }
    return v[0];
}

HWY_INLINE VF fade(DF d, VF t) {
    const VF inner = hn::Add(hn::Mul(t, hn::Sub(hn::Mul(t, hn::Set(d, 6.0f)), hn::Set(d, 15.0f))), hn::Set(d, 10.0f));
    return hn::Mul(hn::Mul(hn::Mul(t, t), t), inner);
}

// improved_grad: the gradient picked by the hash's low bits, dotted with o, as selects.
template <int D> HWY_INLINE VF improved_grad(DF d, DI di, VI h, const VF* o) {
    if constexpr (D == 1) {
        const VF step = hn::ConvertTo(d, hn::And(hn::ShiftRight<1>(h), hn::Set(di, 7)));
        const VF g = hn::Add(hn::Set(d, 0.5f), hn::Mul(step, hn::Set(d, static_cast<float>(0.5 / 7.0))));
        return hn::Mul(negate_if(bit_set(d, di, h, 0), g), o[0]);
    } else if constexpr (D == 2) {
        const VF s = hn::Set(d, static_cast<float>(0.70710678118654752));
        const VF sum = hn::Mul(s, hn::Add(o[0], o[1]));
        const auto b0 = bit_set(d, di, h, 0), b1 = bit_set(d, di, h, 1), b2 = bit_set(d, di, h, 2);
        // h & 7: 0 o0, 1 -o0, 2 o1, 3 -o1, 4 s(o0 + o1), 5 s(o1 - o0), 6 s(o0 - o1), 7 -s(o0 + o1).
        const VF axis = negate_if(b0, hn::IfThenElse(b1, o[1], o[0]));
        const VF diag = hn::IfThenElse(b1, hn::IfThenElse(b0, hn::Neg(sum), hn::Mul(s, hn::Sub(o[0], o[1]))),
                                       hn::IfThenElse(b0, hn::Mul(s, hn::Sub(o[1], o[0])), sum));
        return hn::IfThenElse(b2, diag, axis);
    } else if constexpr (D == 3) {
        const VI low = hn::And(h, hn::Set(di, 15));
        const auto lt8 = hn::RebindMask(d, hn::Lt(low, hn::Set(di, 8)));
        const auto lt4 = hn::RebindMask(d, hn::Lt(low, hn::Set(di, 4)));
        const auto x_again = hn::RebindMask(d, hn::Or(hn::Eq(low, hn::Set(di, 12)), hn::Eq(low, hn::Set(di, 14))));
        const VF u = hn::IfThenElse(lt8, o[0], o[1]);
        const VF v = hn::IfThenElse(lt4, o[1], hn::IfThenElse(x_again, o[0], o[2]));
        return hn::Add(negate_if(bit_set(d, di, h, 0), u), negate_if(bit_set(d, di, h, 1), v));
    } else {
        // Coordinate (h >> 3) & 3 is left out; the other three, in order, take bits 0, 1 and 2 as signs.
        const VI zero = hn::And(hn::ShiftRight<3>(h), hn::Set(di, 3));
        const auto z0 = hn::RebindMask(d, hn::Eq(zero, hn::Zero(di)));
        const auto z_le1 = hn::RebindMask(d, hn::Lt(zero, hn::Set(di, 2)));
        const auto z_le2 = hn::RebindMask(d, hn::Lt(zero, hn::Set(di, 3)));
        const VF t0 = hn::IfThenElse(z0, o[1], o[0]);
        const VF t1 = hn::IfThenElse(z_le1, o[2], o[1]);
        const VF t2 = hn::IfThenElse(z_le2, o[3], o[2]);
        VF sum = hn::Add(hn::Zero(d), negate_if(bit_set(d, di, h, 0), t0));
        sum = hn::Add(sum, negate_if(bit_set(d, di, h, 1), t1));
        return hn::Add(sum, negate_if(bit_set(d, di, h, 2), t2));
    }
}

// Improved noise: Perlin's hash (the first axis innermost) and nested lerps, x innermost.
template <int D> HWY_INLINE VF improved(DF d, DI di, const VF* x, const VF* period, const noise::Lattice& t) {
    VI idx[D][2];
    VF f[D], u[D];
    for (int k = 0; k < D; ++k) {
        f[k] = cell_ends(d, di, x[k], period ? &period[k] : nullptr, idx[k][0], idx[k][1]);
        u[k] = fade(d, f[k]);
    }
    VI h[1 << D];
    h[0] = hn::Zero(di);
    int count = 1;
    for (int k = 0; k < D; ++k) {
        for (int c = count - 1; c >= 0; --c) {
            const VI hc = h[c];
            h[2 * c + 1] = hn::GatherIndex(di, t.perlin, hn::Add(hc, idx[k][1]));
            h[2 * c] = hn::GatherIndex(di, t.perlin, hn::Add(hc, idx[k][0]));
        }
        count *= 2;
    }
    VF v[1 << D];
    for (int c = 0; c < (1 << D); ++c) {
        VF o[D];
        for (int k = 0; k < D; ++k) o[k] = ((c >> (D - 1 - k)) & 1) ? hn::Sub(f[k], hn::Set(d, 1.0f)) : hn::Sub(f[k], hn::Zero(d));
        v[c] = improved_grad<D>(d, di, h[c], o);
    }
    for (int k = 0; k < D; ++k) {
        const int half = 1 << (D - k - 1);
        for (int c = 0; c < half; ++c) v[c] = hn::Add(v[c], hn::Mul(u[k], hn::Sub(v[c + half], v[c])));
    }
    return D == 4 ? hn::Mul(hn::Set(d, static_cast<float>(0.85)), v[0]) : v[0];
}

// One simplex corner's kernel (r^2 - |x|^2)^4 <g, x>, 0 outside its radius.
template <int D> HWY_INLINE VF simplex_corner(DF d, DI di, VI h, const VF* x, const noise::Lattice& t) {
    VF r2 = hn::Set(d, D == 1 ? 1.0f : 0.5f);
    for (int k = 0; k < D; ++k) r2 = hn::Sub(r2, hn::Mul(x[k], x[k]));
    VF g;
    if constexpr (D == 1) {
        const VF s = hn::ConvertTo(d, hn::Add(hn::Set(di, 1), hn::And(h, hn::Set(di, 7))));
        g = hn::Mul(negate_if(bit_set(d, di, h, 3), s), x[0]);
    } else if constexpr (D == 2 || D == 3) {
        const VI row = hn::ShiftLeft<2>(h);
        g = hn::Zero(d);
        for (int k = 0; k < D; ++k) g = hn::Add(g, hn::Mul(hn::GatherIndex(d, t.simplex_edge + k, row), x[k]));
    } else {
        g = improved_grad<4>(d, di, h, x);
    }
    const auto outside = hn::Le(r2, hn::Zero(d));
    r2 = hn::Mul(r2, r2);
    return hn::IfThenZeroElse(outside, hn::Mul(hn::Mul(r2, r2), g));
}

template <int D> HWY_INLINE VF simplex(DF d, DI di, const VF* x, const VF*, const noise::Lattice& t) {
    constexpr float kScale = static_cast<float>(D == 1 ? 0.395 : D == 2 ? 70.0 : D == 3 ? 76.0 : 62.0);
    if constexpr (D == 1) {
        const VF b = floor_std(d, di, x[0]);
        const VI i = low8(di, b);
        const VF x0[1] = {hn::Sub(x[0], b)};
        const VF x1[1] = {hn::Sub(hn::Sub(x[0], b), hn::Set(d, 1.0f))};
        const VF n = hn::Add(simplex_corner<1>(d, di, hn::GatherIndex(di, t.perlin, i), x0, t),
                             simplex_corner<1>(d, di, hn::GatherIndex(di, t.perlin, hn::Add(i, hn::Set(di, 1))), x1, t));
        return hn::Mul(hn::Set(d, kScale), n);
    } else {
        // The skew factors exactly as simplex_t computes them, in float.
        const float n1 = static_cast<float>(D + 1);
        const float F = (std::sqrt(n1) - 1.0f) / static_cast<float>(D);
        const float G = (1.0f - 1.0f / std::sqrt(n1)) / static_cast<float>(D);
        VF s = hn::Zero(d);
        for (int k = 0; k < D; ++k) s = hn::Add(s, x[k]);
        s = hn::Mul(s, hn::Set(d, F));
        VF cellc[D], x0[D], back = hn::Zero(d);
        for (int k = 0; k < D; ++k) {
            cellc[k] = floor_std(d, di, hn::Add(x[k], s));
            back = hn::Add(back, cellc[k]);
        }
        back = hn::Mul(back, hn::Set(d, G));
        for (int k = 0; k < D; ++k) x0[k] = hn::Sub(x[k], hn::Sub(cellc[k], back));
        VI rank[D];
        for (int k = 0; k < D; ++k) rank[k] = hn::Zero(di);
        const VI one = hn::Set(di, 1);
        for (int a = 0; a < D; ++a)
            for (int b = a + 1; b < D; ++b) {
                const auto ge = hn::RebindMask(di, hn::Ge(x0[a], x0[b]));
                rank[a] = hn::Add(rank[a], hn::IfThenElseZero(ge, one));
                rank[b] = hn::Add(rank[b], hn::IfThenZeroElse(ge, one));
            }
        VI base[D];
        for (int k = 0; k < D; ++k) base[k] = low8(di, cellc[k]);
        VF sum = hn::Zero(d);
        for (int c = 0; c <= D; ++c) {
            VI h = hn::Zero(di);
            VF xk[D];
            const VF cg = hn::Set(d, static_cast<float>(c) * G);
            for (int k = D - 1; k >= 0; --k) {
                const auto step = hn::Gt(rank[k], hn::Set(di, D - c - 1));  // rank >= D - c
                const VI stepi = hn::IfThenElseZero(step, one);
                h = hn::GatherIndex(di, t.perlin, hn::Add(hn::Add(base[k], stepi), h));
                xk[k] = hn::Add(hn::Sub(x0[k], hn::IfThenElseZero(hn::RebindMask(d, step), hn::Set(d, 1.0f))), cg);
            }
            sum = hn::Add(sum, simplex_corner<D>(d, di, h, xk, t));
        }
        const VF r = hn::Mul(hn::Set(d, kScale), sum);
        return hn::IfThenElseZero(hn::IsFinite(r), r);
    }
}

// Cellular noise: hash3 over the cell's lattice coordinates (each reduced by 2^24), as a float in [0, 1).
template <int D> HWY_INLINE VF cell(DF d, DI di, const VF* x, const VF*, const noise::Lattice&) {
    const hn::RebindToUnsigned<DF> du;
    using VU = hn::Vec<decltype(du)>;
    auto hash3 = [&](VU a, VU b, uint32_t c) {
        VU h = hn::Xor(hn::Xor(hn::Mul(a, hn::Set(du, 0x9E3779B1u)), hn::Mul(hn::Add(b, hn::Set(du, 0x7F4A7C15u)), hn::Set(du, 0x85EBCA77u))),
                       hn::Set(du, (c + 0x165667B1u) * 0xC2B2AE3Du));
        h = hn::Xor(h, hn::ShiftRight<16>(h));
        h = hn::Mul(h, hn::Set(du, 0x7FEB352Du));
        h = hn::Xor(h, hn::ShiftRight<15>(h));
        h = hn::Mul(h, hn::Set(du, 0x846CA68Bu));
        return hn::Xor(h, hn::ShiftRight<16>(h));
    };
    VU h = hn::Set(du, 0x9747b28cu);
    for (int k = 0; k < D; ++k) {
        const VU i = hn::BitCast(du, hn::And(hn::ConvertTo(di, floor_small(d, di, x[k])), hn::Set(di, 0xFFFFFF)));
        h = hash3(h, i, static_cast<uint32_t>(k));
    }
    return hn::Mul(hn::ConvertTo(d, hn::BitCast(di, hn::ShiftRight<8>(h))), hn::Set(d, 1.0f / 16777216.0f));
}

// The scalar function of a kind, for the lanes outside the exact range.
template <NoiseKind K, int D> float reference(const float* p, const float* period) {
    if constexpr (K == NoiseKind::Gradient) return noise::gradient<D>(p, period);
    else if constexpr (K == NoiseKind::Value) return noise::value<D>(p, period);
    else if constexpr (K == NoiseKind::Improved) return noise::improved<D>(p, period);
    else if constexpr (K == NoiseKind::Simplex) return noise::simplex<D>(p);
    else return noise::cell<D>(p);
}

template <NoiseKind K, int D> HWY_INLINE VF evaluate(DF d, DI di, const VF* x, const VF* period, const noise::Lattice& t) {
    if constexpr (K == NoiseKind::Gradient) return gradient_periodic<D>(d, di, x, period, t);
    else if constexpr (K == NoiseKind::Value) return value<D>(d, di, x, period, t);
    else if constexpr (K == NoiseKind::Improved) return improved<D>(d, di, x, period, t);
    else if constexpr (K == NoiseKind::Simplex) return simplex<D>(d, di, x, period, t);
    else return cell<D>(d, di, x, period, t);
}

template <NoiseKind K, int D> void family_lanes(const Coords& at, int n, bool unit, float* out) {
    const DF d;
    const DI di;
    const noise::Lattice& t = noise::lattice();
    const int L = static_cast<int>(hn::Lanes(d));
    constexpr size_t kMax = HWY_MAX_BYTES / sizeof(float);
    const bool periodic = at.period[0] != nullptr;
    unit = unit && K != NoiseKind::Cell;
    // The vector of lanes i.. (all L of them read from `src` when it is not null, else from `at`).
    auto run = [&](int i, const float (*src)[kMax], const float (*psrc)[kMax], float* dst) {
        VF x[D], per[D];
        auto all_exact = hn::FirstN(d, static_cast<size_t>(L));
        for (int k = 0; k < D; ++k) {
            x[k] = at.varying[k] ? hn::LoadU(d, src ? src[k] : at.p[k] + i) : hn::Set(d, at.p[k][0]);
            if (at.add_offset) x[k] = hn::Add(x[k], hn::Set(d, at.offset[k]));
            all_exact = hn::And(all_exact, hn::Lt(hn::Abs(x[k]), hn::Set(d, kExact)));
            if (periodic) {
                per[k] = at.period_varying[k] ? hn::LoadU(d, psrc ? psrc[k] : at.period[k] + i) : hn::Set(d, at.period[k][0]);
                all_exact = hn::And(all_exact, hn::Lt(hn::Abs(per[k]), hn::Set(d, kExact)));
            }
        }
        VF s;
        if (hn::AllTrue(d, all_exact)) {
            s = evaluate<K, D>(d, di, x, periodic ? per : nullptr, t);
        } else {
            HWY_ALIGN float px[D][kMax], pp[D][kMax], r[kMax];
            for (int k = 0; k < D; ++k) {
                hn::Store(x[k], d, px[k]);
                if (periodic) hn::Store(per[k], d, pp[k]);
            }
            for (int lane = 0; lane < L; ++lane) {
                float p[D], q[D];
                for (int k = 0; k < D; ++k) {
                    p[k] = px[k][lane];
                    q[k] = periodic ? pp[k][lane] : 0.0f;
                }
                r[lane] = reference<K, D>(p, periodic ? q : nullptr);
            }
            s = hn::Load(d, r);
        }
        if (unit) {
            const VF u = hn::Add(hn::Set(d, 0.5f), hn::Mul(hn::Set(d, 0.5f), s));
            s = hn::Min(hn::Max(u, hn::Zero(d)), hn::Set(d, 1.0f));
        }
        hn::StoreU(s, d, dst);
    };
    int i = 0;
    for (; i + L <= n; i += L) run(i, nullptr, nullptr, out + i);
    if (i < n) {
        // The last, partial vector through padded copies, so nothing past lane n is read or written.
        HWY_ALIGN float in[D][kMax] = {}, pin[D][kMax] = {}, res[kMax];
        const size_t rest = static_cast<size_t>(n - i);
        for (int k = 0; k < D; ++k) {
            if (at.varying[k]) std::memcpy(in[k], at.p[k] + i, rest * sizeof(float));
            if (periodic && at.period_varying[k]) std::memcpy(pin[k], at.period[k] + i, rest * sizeof(float));
        }
        run(i, in, pin, res);
        std::memcpy(out + i, res, rest * sizeof(float));
    }
}

template <NoiseKind K> void family_dims(int dims, const Coords& at, int n, bool unit, float* out) {
    switch (dims) {
    case 1: family_lanes<K, 1>(at, n, unit, out); break;
    case 2: family_lanes<K, 2>(at, n, unit, out); break;
    case 3: family_lanes<K, 3>(at, n, unit, out); break;
    default: family_lanes<K, 4>(at, n, unit, out); break;
    }
}

void LatticeNoise(NoiseKind kind, int dims, const Coords& at, int n, bool unit, float* out) {
    switch (kind) {
    case NoiseKind::Gradient:
        if (!at.period[0]) {
            // Not periodic: the kernel above, exact over every float. Its coordinates always take
            // the offset; a float-valued call's are added with 0, which the noise cannot tell apart.
            GradientNoise(dims, at, n, unit, out);
            break;
        }
        family_dims<NoiseKind::Gradient>(dims, at, n, unit, out);
        break;
    case NoiseKind::Value: family_dims<NoiseKind::Value>(dims, at, n, unit, out); break;
    case NoiseKind::Improved: family_dims<NoiseKind::Improved>(dims, at, n, unit, out); break;
    case NoiseKind::Simplex: family_dims<NoiseKind::Simplex>(dims, at, n, unit, out); break;
    case NoiseKind::Cell: family_dims<NoiseKind::Cell>(dims, at, n, false, out); break;
    }
}


}  // namespace mortar::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <atomic>

namespace mortar::simd {

namespace detail {

const int32_t* perm_pairs() noexcept {
    static const struct Pairs {
        int32_t v[512];
        Pairs() {
            const int32_t* perm = noise::lattice().perm;
            for (int i = 0; i < 512; ++i) v[i] = perm[i] | (perm[(i + 1) & 511] << 16);
        }
    } pairs;
    return pairs.v;
}

const uint8_t* perm_bytes() noexcept {
    static const struct Bytes {
        alignas(64) uint8_t v[256];
        Bytes() {
            const int32_t* perm = noise::lattice().perm;
            for (int i = 0; i < 256; ++i) v[i] = static_cast<uint8_t>(perm[i]);
        }
    } bytes;
    return bytes.v;
}

namespace {
std::atomic<bool>& byte_permutes_flag() {
    static std::atomic<bool> on{byte_permutes_available()};
    return on;
}
}  // namespace

bool byte_permutes_on() noexcept { return byte_permutes_flag().load(std::memory_order_relaxed); }

}  // namespace detail

bool byte_permutes_available() noexcept {
#if defined(__x86_64__) || defined(__i386__)
    return __builtin_cpu_supports("avx512vbmi");
#else
    return false;
#endif
}

bool use_byte_permutes(bool on) noexcept {
    if (on && !byte_permutes_available()) return false;
    detail::byte_permutes_flag().store(on, std::memory_order_relaxed);
    return true;
}

bool byte_permutes_in_use() noexcept { return detail::byte_permutes_on(); }

void gradient_noise(int dims, const Coords& at, int n, bool unit, float* out) {
    using Fn = void (*)(int, const Coords&, int, bool, float*);
    static constexpr Fn kTable[kTargets] = MORTAR_SIMD_TABLE(GradientNoise);
    if (n > 0) kTable[target_index()](dims, at, n, unit, out);
}

void lattice_noise(NoiseKind kind, int dims, const Coords& at, int n, bool unit, float* out) {
    using Fn = void (*)(NoiseKind, int, const Coords&, int, bool, float*);
    static constexpr Fn kTable[kTargets] = MORTAR_SIMD_TABLE(LatticeNoise);
    if (n > 0) kTable[target_index()](kind, dims, at, n, unit, out);
}

}  // namespace mortar::simd
#endif
