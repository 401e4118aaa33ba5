// The noise family's tables and lattice sums.
#include "runtime/noise.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

#include "runtime/hash.h"

namespace mortar::noise {

const char* variant_name(Variant v) noexcept {
    switch (v) {
    case Variant::Gradient: return "gradient";
    case Variant::Value: return "value";
    case Variant::Improved: return "improved";
    case Variant::Simplex: return "simplex";
    }
    return "gradient";
}

bool variant_from_name(std::string_view name, Variant& out) noexcept {
    for (Variant v : kVariants)
        if (name == variant_name(v)) {
            out = v;
            return true;
        }
    return false;
}

namespace {

constexpr int kSize = 256;

// A small deterministic generator, so the tables are the same on every machine and build.
struct Rng {
    uint32_t state;
    uint32_t next() {
        state = state * 1664525u + 1013904223u;
        return hash3(state, 0x5bd1e995u, 0x27d4eb2fu);
    }
    float uniform() { return hash_unit(next()); }  // [0, 1)
};

// The reference permutation of Perlin's 2002 paper.
constexpr int kPerlinPermutation[256] = {
    151, 160, 137, 91,  90,  15,  131, 13,  201, 95,  96,  53,  194, 233, 7,   225, 140, 36,  103, 30,  69,  142,
    8,   99,  37,  240, 21,  10,  23,  190, 6,   148, 247, 120, 234, 75,  0,   26,  197, 62,  94,  252, 219, 203,
    117, 35,  11,  32,  57,  177, 33,  88,  237, 149, 56,  87,  174, 20,  125, 136, 171, 168, 68,  175, 74,  165,
    71,  134, 139, 48,  27,  166, 77,  146, 158, 231, 83,  111, 229, 122, 60,  211, 133, 230, 220, 105, 92,  41,
    55,  46,  245, 40,  244, 102, 143, 54,  65,  25,  63,  161, 1,   216, 80,  73,  209, 76,  132, 187, 208, 89,
    18,  169, 200, 196, 135, 130, 116, 188, 159, 86,  164, 100, 109, 198, 173, 186, 3,   64,  52,  217, 226, 250,
    124, 123, 5,   202, 38,  147, 118, 126, 255, 82,  85,  212, 207, 206, 59,  227, 47,  16,  58,  17,  182, 189,
    28,  42,  223, 183, 170, 213, 119, 248, 152, 2,   44,  154, 163, 70,  221, 153, 101, 155, 167, 43,  172, 9,
    129, 22,  39,  253, 19,  98,  108, 110, 79,  113, 224, 232, 178, 185, 112, 104, 218, 246, 97,  228, 251, 34,
    242, 193, 238, 210, 144, 12,  191, 179, 162, 241, 81,  51,  145, 235, 249, 14,  239, 107, 49,  192, 214, 31,
    181, 199, 106, 157, 184, 84,  204, 176, 115, 121, 50,  45,  127, 4,   150, 254, 138, 236, 205, 93,  222, 114,
    67,  29,  24,  72,  243, 141, 128, 195, 78,  66,  215, 61,  156, 180};

struct Tables {
    std::array<int, 2 * kSize> perm;                      // P, doubled
    std::array<int, 2 * kSize> perlin;                    // Perlin's reference permutation, doubled
    std::array<std::array<float, 4>, 2 * kSize> grad[4];  // G for D = 1..4, doubled
    std::array<float, 2 * kSize> values;                   // value noise's lattice values, doubled

    Tables() {
        Rng rng{20200107u};  // the lecture's date
        for (int i = 0; i < kSize; ++i) perm[static_cast<size_t>(i)] = i;
        for (int i = kSize - 1; i > 0; --i) {
            int j = static_cast<int>(rng.next() % static_cast<uint32_t>(i + 1));
            std::swap(perm[static_cast<size_t>(i)], perm[static_cast<size_t>(j)]);
        }
        for (int i = 0; i < kSize; ++i) {
            perm[static_cast<size_t>(i + kSize)] = perm[static_cast<size_t>(i)];
            perlin[static_cast<size_t>(i)] = perlin[static_cast<size_t>(i + kSize)] = kPerlinPermutation[i];
        }
        for (int i = 0; i < kSize; ++i) {
            // Uniform in [-0.5, 0.5]: Catmull-Rom's weights along an axis sum to at most 1.25 in
            // magnitude, so in up to 3 dimensions the noise stays within 0.5 * 1.25^3 < 1.
            values[static_cast<size_t>(i)] = rng.uniform() - 0.5f;
            values[static_cast<size_t>(i + kSize)] = values[static_cast<size_t>(i)];
        }
        for (int d = 1; d <= 4; ++d) {
            for (int i = 0; i < kSize; ++i) {
                // Unit gradients, uniform over the sphere by rejection from the cube (in 1D: +-1
                // scaled into [0.25, 1] so no gradient is near zero).
                std::array<float, 4> g{};
                if (d == 1) {
                    float v = 0.25f + 0.75f * rng.uniform();
                    g[0] = rng.uniform() < 0.5f ? -v : v;
                } else {
                    float len2 = 0;
                    do {
                        len2 = 0;
                        for (int k = 0; k < d; ++k) {
                            g[static_cast<size_t>(k)] = 2.0f * rng.uniform() - 1.0f;
                            len2 += g[static_cast<size_t>(k)] * g[static_cast<size_t>(k)];
                        }
                    } while (len2 > 1.0f || len2 < 1e-4f);
                    float inv = 1.0f / std::sqrt(len2);
                    for (int k = 0; k < d; ++k) g[static_cast<size_t>(k)] *= inv;
                }
                grad[d - 1][static_cast<size_t>(i)] = g;
                grad[d - 1][static_cast<size_t>(i + kSize)] = g;
            }
        }
    }
};

const Tables& tables() {
    static const Tables t;
    return t;
}

template <class T> inline T finite_or_zero(T x) noexcept { return std::isfinite(x) ? x : T(0); }

// floor without a library call: below 2^62 through a 64-bit integer (exact, and past 2^52 every
// double and past 2^23 every float is a whole number anyway), above that x itself.
template <class T> inline T lattice_floor(T x) noexcept {
    const bool small = std::fabs(x) < T(4.0e18);
    const T t = static_cast<T>(static_cast<int64_t>(small ? x : T(0)));
    return small ? t - (t > x ? T(1) : T(0)) : x;
}

// omega(t) = 2|t|^3 - 3|t|^2 + 1 on [-1, 1].
template <class T> inline T omega(T t) noexcept {
    T a = std::fabs(t);
    return a >= T(1) ? T(0) : (T(2) * a - T(3)) * a * a + T(1);
}

// A lattice coordinate (a whole number held in T) reduced modulo m, exactly, in [0, m).
template <class T> inline T lattice_mod(T i, T m) noexcept {
    T r = std::fmod(i, m);
    return r < T(0) ? r + m : r;
}

// A lattice coordinate reduced modulo the table size to an index. Below 2^62 an integer
// conversion is exact (two's complement & 255 is the mod for either sign); above, fmod is.
template <class T> inline int wrap256(T i) noexcept {
    if (std::fabs(i) < T(4.0e18)) return static_cast<int>(static_cast<int64_t>(i) & (kSize - 1));
    if (!std::isfinite(i)) return 0;
    return static_cast<int>(lattice_mod(i, T(kSize)));
}

// Along one axis: the table indices of the two lattice planes around x (the second one step up,
// or back to 0 at a period's end) and x's fraction of the way between them.
template <class T> inline T cell_ends(T x, const T* period, int d, int out[2]) noexcept {
    x = finite_or_zero(x);
    T b = lattice_floor(x);
    if (period) {
        T P = std::fmax(T(1), std::floor(period[d]));
        T l0 = lattice_mod(b, P), l1 = l0 + T(1);
        if (l1 >= P) l1 = T(0);
        out[0] = wrap256(l0);
        out[1] = wrap256(l1);
    } else {
        out[0] = wrap256(b);
        out[1] = (out[0] + 1) & (kSize - 1);
    }
    return x - b;
}

// --- gradient noise ------------------------------------------------------------------------------

// The hashes of the 2^D corners of a cell: perm[i + perm[j + perm[k ...]]], the last axis
// innermost, built as a tree (2 + 4 + ... + 2^D lookups instead of D 2^D). Corner c has bit d set
// when it is the far end along axis d.
template <int D> inline void corner_hashes(const std::array<int, 2 * kSize>& perm, const int (*idx)[2], int* out) noexcept {
    out[0] = 0;
    int count = 1;
    for (int d = D - 1; d >= 0; --d) {
        for (int c = count - 1; c >= 0; --c) {
            const int h = out[c];
            out[2 * c + 1] = perm[static_cast<size_t>(idx[d][1] + h)];
            out[2 * c] = perm[static_cast<size_t>(idx[d][0] + h)];
        }
        count *= 2;
    }
}

// Corner c's bit for axis d, under corner_hashes' numbering: the tree puts axis 0 lowest.
constexpr int corner_bit(int c, int d) noexcept { return (c >> d) & 1; }

template <class T, int D> T gradient_t(const T* p, const T* period) noexcept {
    const Tables& t = tables();
    int idx[D][2];
    T w[D][2], off[D][2];
    for (int d = 0; d < D; ++d) {
        T f = cell_ends(p[d], period, d, idx[d]);
        off[d][0] = f;
        off[d][1] = f - T(1);
        w[d][0] = omega(f);
        w[d][1] = omega(f - T(1));
    }
    int hash[1 << D];
    corner_hashes<D>(t.perm, idx, hash);
    T sum = 0;
    for (int c = 0; c < (1 << D); ++c) {
        const float* g = t.grad[D - 1][static_cast<size_t>(hash[c])].data();
        T weight = 1, dot = 0;
        for (int d = 0; d < D; ++d) {
            weight *= w[d][corner_bit(c, d)];
            dot += static_cast<T>(g[d]) * off[d][corner_bit(c, d)];
        }
        sum += weight * dot;
    }
    return sum;
}

// --- value noise ---------------------------------------------------------------------------------

// The Catmull-Rom segment between v1 (t = 0) and v2 (t = 1).
template <class T> inline T catmull_rom(T v0, T v1, T v2, T v3, T t) noexcept {
    return T(0.5) * ((T(2) * v1) + (v2 - v0) * t + (T(2) * v0 - T(5) * v1 + T(4) * v2 - v3) * t * t +
                     (T(3) * v1 - v0 - T(3) * v2 + v3) * t * t * t);
}

template <class T, int D> T value_t(const T* p, const T* period) noexcept {
    const Tables& t = tables();
    int idx[D][4];
    T frac[D];
    for (int d = 0; d < D; ++d) {
        T x = finite_or_zero(p[d]);
        T b = lattice_floor(x);
        frac[d] = x - b;
        T P = period ? std::fmax(T(1), std::floor(period[d])) : T(0);
        for (int k = 0; k < 4; ++k) {
            T l = b + T(k - 1);
            if (period) l = lattice_mod(l, P);
            idx[d][k] = wrap256(l);
        }
    }
    // The 4^D lattice values around p, hashed as lattice_value does (the last axis innermost) and
    // built as a tree; axis d is base-4 digit d of a value's position.
    constexpr int kCount = 1 << (2 * D);
    int hash[kCount];
    hash[0] = 0;
    int count = 1;
    for (int d = D - 1; d >= 0; --d) {
        for (int c = count - 1; c >= 0; --c) {
            const int h = hash[c];
            for (int k = 3; k >= 0; --k) hash[4 * c + k] = t.perm[static_cast<size_t>(idx[d][k] + h)];
        }
        count *= 4;
    }
    T v[kCount];
    for (int c = 0; c < kCount; ++c) v[c] = static_cast<T>(t.values[static_cast<size_t>(hash[c])]);
    // Catmull-Rom along axis 0 (the lowest digit), then 1, ...
    for (int d = 0; d < D; ++d) {
        count /= 4;
        for (int c = 0; c < count; ++c) v[c] = catmull_rom(v[4 * c], v[4 * c + 1], v[4 * c + 2], v[4 * c + 3], frac[d]);
    }
    return v[0];
}

// --- improved noise ------------------------------------------------------------------------------

template <class T> inline T fade(T t) noexcept { return t * t * t * (t * (t * T(6) - T(15)) + T(10)); }

// Perlin's choice among the 12 cube edges (four repeated to make 16) by the hash's low bits.
template <class T> inline T edge_grad3(int hash, T x, T y, T z) noexcept {
    int h = hash & 15;
    T u = h < 8 ? x : y;
    T v = h < 4 ? y : (h == 12 || h == 14 ? x : z);
    return ((h & 1) ? -u : u) + ((h & 2) ? -v : v);
}

template <class T, int D> inline T improved_grad(int h, const T* o) noexcept {
    if constexpr (D == 1) {
        T g = T(0.5) + static_cast<T>((h >> 1) & 7) * T(0.5 / 7.0);
        return ((h & 1) ? -g : g) * o[0];
    } else if constexpr (D == 2) {
        const T s = T(0.70710678118654752);
        switch (h & 7) {
        case 0: return o[0];
        case 1: return -o[0];
        case 2: return o[1];
        case 3: return -o[1];
        case 4: return s * (o[0] + o[1]);
        case 5: return s * (o[1] - o[0]);
        case 6: return s * (o[0] - o[1]);
        default: return -s * (o[0] + o[1]);
        }
    } else if constexpr (D == 3) {
        return edge_grad3(h, o[0], o[1], o[2]);
    } else {
        // Tesseract edge: coordinate (h >> 3) & 3 is zero, the other three take the signs of bits 0..2.
        int zero = (h >> 3) & 3, bit = 0;
        T sum = 0;
        for (int d = 0; d < 4; ++d) {
            if (d == zero) continue;
            sum += ((h >> bit++) & 1) ? -o[d] : o[d];
        }
        return sum;
    }
}

template <class T, int D> T improved_t(const T* p, const T* period) noexcept {
    const Tables& t = tables();
    int idx[D][2];
    T f[D], u[D];
    for (int d = 0; d < D; ++d) {
        f[d] = cell_ends(p[d], period, d, idx[d]);
        u[d] = fade(f[d]);
    }
    // Perlin's hash, P[P[P[X] + Y] + Z] (the first axis innermost), built as a tree: axis d is
    // bit D-1-d of a corner's number.
    int hash[1 << D];
    hash[0] = 0;
    int count = 1;
    for (int d = 0; d < D; ++d) {
        for (int c = count - 1; c >= 0; --c) {
            const int h = hash[c];
            hash[2 * c + 1] = t.perlin[static_cast<size_t>(h + idx[d][1])];
            hash[2 * c] = t.perlin[static_cast<size_t>(h + idx[d][0])];
        }
        count *= 2;
    }
    T v[1 << D];
    for (int c = 0; c < (1 << D); ++c) {
        T o[D];
        for (int d = 0; d < D; ++d) o[d] = f[d] - static_cast<T>((c >> (D - 1 - d)) & 1);
        v[c] = improved_grad<T, D>(hash[c], o);
    }
    // Nested lerps, x innermost, as the reference computes them.
    for (int d = 0; d < D; ++d) {
        const int half = 1 << (D - d - 1);
        for (int c = 0; c < half; ++c) v[c] = v[c] + u[d] * (v[c + half] - v[c]);
    }
    // 4D's edges are longer against the cell (sqrt 3 in a 4-cube): scaled to about [-1, 1] like 3D.
    return D == 4 ? T(0.85) * v[0] : v[0];
}

// --- simplex noise -------------------------------------------------------------------------------

// The 12 cube edges (2D uses their first two coordinates).
constexpr float kEdge3[12][3] = {{1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}, {1, 0, 1},  {-1, 0, 1},
                                 {1, 0, -1}, {-1, 0, -1}, {0, 1, 1}, {0, -1, 1}, {0, 1, -1}, {0, -1, -1}};

// Scale factors that bring each dimension's sum to about [-1, 1] (measured: docs/noise.md).
template <class T, int D> constexpr T kSimplexScale = D == 1 ? T(0.395) : D == 2 ? T(70) : D == 3 ? T(76) : T(62);
// The squared radius of a corner's kernel: 0.5 keeps the sum continuous (a corner's kernel ends
// before the simplices that do not contain it); in 1D the kernel spans the whole cell.
template <int D> constexpr double kSimplexRadius2 = D == 1 ? 1.0 : 0.5;

template <class T, int D> inline T simplex_corner(int h, const T* x) noexcept {
    T r2 = T(kSimplexRadius2<D>);
    for (int d = 0; d < D; ++d) r2 -= x[d] * x[d];
    if (r2 <= T(0)) return T(0);
    T g;
    if constexpr (D == 1) {
        T s = static_cast<T>(1 + (h & 7));
        g = ((h & 8) ? -s : s) * x[0];
    } else if constexpr (D == 2 || D == 3) {
        const float* e = kEdge3[h % 12];
        g = 0;
        for (int d = 0; d < D; ++d) g += static_cast<T>(e[d]) * x[d];
    } else {
        g = improved_grad<T, 4>(h, x);
    }
    r2 *= r2;
    return r2 * r2 * g;
}

template <class T, int D> T simplex_t(const T* p) noexcept {
    const Tables& t = tables();
    T x[D];
    for (int d = 0; d < D; ++d) x[d] = finite_or_zero(p[d]);
    if constexpr (D == 1) {
        T b = std::floor(x[0]);
        int i = wrap256(b);
        T x0[1] = {x[0] - b}, x1[1] = {x[0] - b - T(1)};
        T n = simplex_corner<T, 1>(t.perlin[static_cast<size_t>(i)], x0) +
              simplex_corner<T, 1>(t.perlin[static_cast<size_t>(i + 1)], x1);
        return kSimplexScale<T, 1> * n;
    } else {
        // Skew to the lattice of hypercubes split into simplices, find the cell, unskew.
        const T n1 = static_cast<T>(D + 1);
        const T F = (std::sqrt(n1) - T(1)) / static_cast<T>(D);
        const T G = (T(1) - T(1) / std::sqrt(n1)) / static_cast<T>(D);
        T s = 0;
        for (int d = 0; d < D; ++d) s += x[d];
        s *= F;
        T cellc[D], x0[D], back = 0;
        for (int d = 0; d < D; ++d) {
            cellc[d] = std::floor(x[d] + s);
            back += cellc[d];
        }
        back *= G;
        for (int d = 0; d < D; ++d) x0[d] = x[d] - (cellc[d] - back);
        // The simplex: walk from the cell's origin along the axes in decreasing order of x0.
        // rank[d] is how many other coordinates x0[d] exceeds (ties to the earlier axis).
        int rank[D] = {};
        for (int a = 0; a < D; ++a)
            for (int b = a + 1; b < D; ++b) {
                if (x0[a] >= x0[b]) ++rank[a];
                else ++rank[b];
            }
        int base[D];
        for (int d = 0; d < D; ++d) base[d] = wrap256(cellc[d]);
        T sum = 0;
        for (int k = 0; k <= D; ++k) {
            // Corner k has offset 1 along the k axes of highest rank.
            int h = 0;
            T xk[D];
            for (int d = D - 1; d >= 0; --d) {
                int step = rank[d] >= D - k ? 1 : 0;
                h = t.perlin[static_cast<size_t>(base[d] + step + h)];
                xk[d] = x0[d] - static_cast<T>(step) + static_cast<T>(k) * G;
            }
            sum += simplex_corner<T, D>(h, xk);
        }
        T r = kSimplexScale<T, D> * sum;
        return std::isfinite(r) ? r : T(0);  // a coordinate near the float limit overflows the skew
    }
}

}  // namespace

const Lattice& lattice() noexcept {
    static const struct Built {
        std::array<float, 4 * 2 * kSize> grad_of_perm[4];
        std::array<float, 2 * kSize> value_of_perm;
        std::array<float, 4 * kSize> simplex_edge;
        Lattice lattice;
        Built() {
            const Tables& t = tables();
            for (size_t i = 0; i < 2 * kSize; ++i) value_of_perm[i] = t.values[static_cast<size_t>(t.perm[i])];
            for (size_t h = 0; h < kSize; ++h)
                for (size_t k = 0; k < 4; ++k) simplex_edge[4 * h + k] = k < 3 ? kEdge3[h % 12][k] : 0.0f;
            lattice.perlin = t.perlin.data();
            lattice.value_of_perm = value_of_perm.data();
            lattice.simplex_edge = simplex_edge.data();
            for (int d = 0; d < 4; ++d) {
                for (size_t i = 0; i < 2 * kSize; ++i)
                    for (size_t k = 0; k < 4; ++k)
                        grad_of_perm[d][4 * i + k] = t.grad[d][static_cast<size_t>(t.perm[i])][k];
                lattice.grad_of_perm[d] = grad_of_perm[d].data();
            }
            lattice.perm = t.perm.data();
        }
    } built;
    return built.lattice;
}

template <int D> const float* lattice_gradient(const int* index) noexcept {
    const Tables& t = tables();
    int h = 0;
    for (int d = D - 1; d >= 0; --d) h = t.perm[static_cast<size_t>((index[d] & (kSize - 1)) + h)];
    return t.grad[D - 1][static_cast<size_t>(h)].data();
}

template <int D> float lattice_value(const int* index) noexcept {
    const Tables& t = tables();
    int h = 0;
    for (int d = D - 1; d >= 0; --d) h = t.perm[static_cast<size_t>((index[d] & (kSize - 1)) + h)];
    return t.values[static_cast<size_t>(h)];
}

template <int D> float gradient(const float* p, const float* period) noexcept { return gradient_t<float, D>(p, period); }
template <int D> double gradient(const double* p, const double* period) noexcept { return gradient_t<double, D>(p, period); }
template <int D> float value(const float* p, const float* period) noexcept { return value_t<float, D>(p, period); }
template <int D> double value(const double* p, const double* period) noexcept { return value_t<double, D>(p, period); }
template <int D> float improved(const float* p, const float* period) noexcept { return improved_t<float, D>(p, period); }
template <int D> double improved(const double* p, const double* period) noexcept { return improved_t<double, D>(p, period); }
template <int D> float simplex(const float* p) noexcept { return simplex_t<float, D>(p); }
template <int D> double simplex(const double* p) noexcept { return simplex_t<double, D>(p); }

template <int D> float cell(const float* p) noexcept {
    uint32_t h = 0x9747b28cu;
    for (int d = 0; d < D; ++d) {
        float x = std::isfinite(p[d]) ? rsl::floor(p[d]) : 0.0f;
        // Reduce by 2^24 while a float, so every cell below that period has its own value.
        uint32_t i = static_cast<uint32_t>(lattice_mod(x, 16777216.0f));
        h = hash3(h, i, static_cast<uint32_t>(d));
    }
    return hash_unit(h);
}

// Perlin's reference, kept in its own shape (not the generic form above) so that the test against
// his published values checks an independent transcription.
namespace {
inline int pp(int i) { return kPerlinPermutation[i & 255]; }
inline double lerp(double t, double a, double b) { return a + t * (b - a); }
}  // namespace

double improved(double x, double y, double z) noexcept {
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return 0.0;
    double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
    int X = wrap256(fx), Y = wrap256(fy), Z = wrap256(fz);
    x -= fx;
    y -= fy;
    z -= fz;
    double u = fade(x), v = fade(y), w = fade(z);
    int A = pp(X) + Y, AA = pp(A) + Z, AB = pp(A + 1) + Z;
    int B = pp(X + 1) + Y, BA = pp(B) + Z, BB = pp(B + 1) + Z;
    return lerp(w,
                lerp(v, lerp(u, edge_grad3(pp(AA), x, y, z), edge_grad3(pp(BA), x - 1, y, z)),
                     lerp(u, edge_grad3(pp(AB), x, y - 1, z), edge_grad3(pp(BB), x - 1, y - 1, z))),
                lerp(v, lerp(u, edge_grad3(pp(AA + 1), x, y, z - 1), edge_grad3(pp(BA + 1), x - 1, y, z - 1)),
                     lerp(u, edge_grad3(pp(AB + 1), x, y - 1, z - 1), edge_grad3(pp(BB + 1), x - 1, y - 1, z - 1))));
}

#define MORTAR_NOISE_DIM(D)                                                        \
    template const float* lattice_gradient<D>(const int*) noexcept;                \
    template float lattice_value<D>(const int*) noexcept;                          \
    template float gradient<D>(const float*, const float*) noexcept;               \
    template double gradient<D>(const double*, const double*) noexcept;            \
    template float value<D>(const float*, const float*) noexcept;                  \
    template double value<D>(const double*, const double*) noexcept;               \
    template float improved<D>(const float*, const float*) noexcept;               \
    template double improved<D>(const double*, const double*) noexcept;            \
    template float simplex<D>(const float*) noexcept;                              \
    template double simplex<D>(const double*) noexcept;                            \
    template float cell<D>(const float*) noexcept;
MORTAR_NOISE_DIM(1)
MORTAR_NOISE_DIM(2)
MORTAR_NOISE_DIM(3)
MORTAR_NOISE_DIM(4)
#undef MORTAR_NOISE_DIM

}  // namespace mortar::noise
