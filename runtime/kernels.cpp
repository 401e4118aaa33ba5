// The builtin library as batch kernels: one call per CALL instruction per grid, the lane loop
// inside, built from the scalar functions of rsl_math.h (which native shaders call too).
#include <regex.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <unordered_map>

#include <fmt/format.h>

#include "runtime/bandlimit_kernels.h"
#include "runtime/builtin_rows.h"
#include "runtime/hash.h"
#include "runtime/lighting.h"
#include "runtime/noise.h"
#include "runtime/simd.h"
#include "runtime/vm_internal.h"

namespace mortar::vmi {

namespace {

using bc::RegKind;
using Selector = Kernel (*)(const PInstr& in, const SelectContext& c);


RegKind kind_at(const PInstr& in, const SelectContext& c, int i) { return c.program.regs[in.regs[i]].kind; }

// --- scalar wrappers (one name per overload, so a function pointer picks it) ---------------------

float min_f(float a, float b) { return rsl::min(a, b); }
float max_f(float a, float b) { return rsl::max(a, b); }
Vec3 min_t(Vec3 a, Vec3 b) { return rsl::min(a, b); }
Vec3 max_t(Vec3 a, Vec3 b) { return rsl::max(a, b); }
float clamp_f(float x, float a, float b) { return rsl::clamp(x, a, b); }
Vec3 clamp_t(Vec3 x, Vec3 a, Vec3 b) { return rsl::clamp(x, a, b); }
float mix_f(float a, float b, float t) { return rsl::mix(a, b, t); }
Vec3 mix_t(Vec3 a, Vec3 b, float t) { return rsl::mix(a, b, t); }
Vec3 pow_cf(Vec3 c, float e) { return Vec3(rsl::pow(c.x, e), rsl::pow(c.y, e), rsl::pow(c.z, e)); }
float atan1(float y) { return rsl::atan(y); }
float atan2(float y, float x) { return rsl::atan(y, x); }
float log1(float x) { return rsl::log(x); }
float log2(float x, float b) { return rsl::log(x, b); }
float length_v(Vec3 v) { return rsl::length(v); }
float distance_p(Vec3 a, Vec3 b) { return rsl::distance(a, b); }
Vec3 normalize_v(Vec3 v) { return rsl::normalize(v); }
Vec3 faceforward3(Vec3 n, Vec3 i, Vec3 nref) { return rsl::faceforward(n, i, nref); }
Vec3 reflect_v(Vec3 i, Vec3 n) { return rsl::reflect(i, n); }
Vec3 refract_v(Vec3 i, Vec3 n, float eta) { return rsl::refract(i, n, eta); }
float determinant_m(Mat4 m) { return rsl::determinant(m); }
Mat4 translate_m(Mat4 m, Vec3 t) { return rsl::translate(m, t); }
Mat4 rotate_m(Mat4 m, float a, Vec3 axis) { return rsl::rotate(m, a, axis); }
Mat4 scale_m(Mat4 m, Vec3 s) { return rsl::scale(m, s); }
Vec3 transform_mp(Mat4 m, Vec3 p) { return rsl::transform_point(m, p); }
Vec3 transform_mv(Mat4 m, Vec3 v) { return rsl::transform_vector(m, v); }
Vec3 transform_mn(Mat4 m, Vec3 n) { return rsl::transform_normal(m, n); }

// Distance from q to the segment p0-p1.
float ptlined_p(Vec3 p0, Vec3 p1, Vec3 q) {
    Vec3 d = p1 - p0;
    float len2 = rsl::dot(d, d);
    float t = len2 > 0.0f ? rsl::clamp(rsl::dot(q - p0, d) / len2, 0.0f, 1.0f) : 0.0f;
    return rsl::length(q - (p0 + d * t));
}

// q rotated by `angle` radians about the line through p0 and p1.
Vec3 rotate_p(Vec3 q, float angle, Vec3 p0, Vec3 p1) {
    Mat4 m = rsl::translate(Mat4(1.0f), -p0);
    m = rsl::mul(m, rsl::rotate(Mat4(1.0f), angle, p1 - p0));
    m = rsl::mul(m, rsl::translate(Mat4(1.0f), p0));
    return rsl::transform_point(m, q);
}

Vec3 specularbrdf_v(Vec3 L, Vec3 N, Vec3 V, float roughness) {
    Vec3 H = rsl::normalize(rsl::normalize(L) + V);
    float ndoth = rsl::max(0.0f, rsl::dot(N, H));
    // The same exponent as specular() (lighting.h), so an illuminance loop summing
    // Cl * specularbrdf(...) reproduces specular().
    return Vec3(rsl::pow(ndoth, rsl::safe_div(8.0f, roughness)));
}

// The noise family in RSL's forms: float or triple, 1D (x), 2D (s, t), 3D (P) and 4D (P, time),
// in [0, 1] (noise, pnoise) or signed (snoise), for each variant; cellnoise likewise. The variant
// is fixed when the VM prepares the program, so a run pays nothing to choose it.
template <noise::Variant V, int D, bool Signed> float nz(const float* p, const float* period) {
    float s = noise::evaluate<V, D>(p, period);
    return Signed ? s : noise::to_unit(s);
}
template <int D> float rsl_cell(const float* p, const float*) { return noise::cell<D>(p); }
template <float (*F)(const float*, const float*), int D> Vec3 as_triple(const float* p, const float* period) {
    Vec3 r;
    for (int c = 0; c < 3; ++c) {
        float q[D];
        for (int d = 0; d < D; ++d) q[d] = p[d] + noise::kComponentOffset[c][d];
        r[c] = F(q, period);
    }
    return r;
}
template <class R, R (*F)(const float*, const float*)> R n1(float x) { const float p[1] = {x}; return F(p, nullptr); }
template <class R, R (*F)(const float*, const float*)> R n2(float s, float t) { const float p[2] = {s, t}; return F(p, nullptr); }
template <class R, R (*F)(const float*, const float*)> R n3(Vec3 v) { const float p[3] = {v.x, v.y, v.z}; return F(p, nullptr); }
template <class R, R (*F)(const float*, const float*)> R n4(Vec3 v, float t) { const float p[4] = {v.x, v.y, v.z, t}; return F(p, nullptr); }
template <class R, R (*F)(const float*, const float*)> R p1(float x, float px) { const float p[1] = {x}, q[1] = {px}; return F(p, q); }
template <class R, R (*F)(const float*, const float*)> R p2(float s, float t, float ps, float pt) {
    const float p[2] = {s, t}, q[2] = {ps, pt};
    return F(p, q);
}
template <class R, R (*F)(const float*, const float*)> R p3(Vec3 v, Vec3 pv) {
    const float p[3] = {v.x, v.y, v.z}, q[3] = {pv.x, pv.y, pv.z};
    return F(p, q);
}
template <class R, R (*F)(const float*, const float*)> R p4(Vec3 v, float t, Vec3 pv, float pt) {
    const float p[4] = {v.x, v.y, v.z, t}, q[4] = {pv.x, pv.y, pv.z, pt};
    return F(p, q);
}

// The lane kernel of lattice function F (float-valued, D dimensions) in one argument shape.
template <class R, R (*F)(const float*, const float*), int D, bool Periodic> Kernel shaped(const PInstr& in) {
    if constexpr (Periodic) {
        if constexpr (D == 1) return lanes<&p1<R, F>>(in);
        else if constexpr (D == 2) return lanes<&p2<R, F>>(in);
        else if constexpr (D == 3) return lanes<&p3<R, F>>(in);
        else return lanes<&p4<R, F>>(in);
    } else {
        if constexpr (D == 1) return lanes<&n1<R, F>>(in);
        else if constexpr (D == 2) return lanes<&n2<R, F>>(in);
        else if constexpr (D == 3) return lanes<&n3<R, F>>(in);
        else return lanes<&n4<R, F>>(in);
    }
}
template <float (*F)(const float*, const float*), int D, bool Periodic, bool Triple> Kernel lattice_kernel(const PInstr& in) {
    if constexpr (Triple) return shaped<Vec3, &as_triple<F, D>, D, Periodic>(in);
    else return shaped<float, F, D, Periodic>(in);
}
// The noise family through the SIMD kernels (runtime/simd_noise.cpp), for a varying result: each
// component into a scratch run of lanes, then into the destination (only the running lanes when
// the grid is masked). The kernels' bits are the scalar functions'.
// Operands from `first` on hold D axes: x; s, t; P; or P, time. A uniform triple's components are
// adjacent, a varying one's N apart.
template <int D> void read_axes(const PInstr& in, int first, const float** p, bool* varying) {
    constexpr int kFromFirst = D == 2 ? 1 : D < 3 ? D : 3;  // axes read from operand `first`
    for (int k = 0; k < kFromFirst; ++k) {
        varying[k] = in.varying[first];
        p[k] = in.p[first] + (in.varying[first] ? k * N : k);
    }
    if constexpr (D == 2 || D == 4) {
        varying[D - 1] = in.varying[first + 1];
        p[D - 1] = in.p[first + 1];
    }
}
template <simd::NoiseKind K, int D, bool Signed, bool Periodic, bool Triple> void k_noise_simd(Exec& x, const PInstr& in) {
    simd::Coords at;
    read_axes<D>(in, 1, at.p, at.varying);
    if constexpr (Periodic) read_axes<D>(in, D == 1 || D == 3 ? 2 : 3, at.period, at.period_varying);
    // A float-valued noise reads its coordinates as they are; a triple's components are the noise at
    // offset points, the first one at offset 0 added (as_triple above).
    at.add_offset = Triple;
    // A float result lane depends on the same lane of the inputs only, so an unmasked one may be
    // written in place; a triple's first component must not overwrite a point it still reads.
    constexpr int kComponents = Triple ? 3 : 1;
    alignas(64) float lanes[kComponents][N];
    const bool direct = x.full && !Triple;
    for (int c = 0; c < kComponents; ++c) {
        for (int k = 0; k < D; ++k) at.offset[k] = noise::kComponentOffset[c][k];
        simd::lattice_noise(K, D, at, x.n, !Signed, direct ? in.p[0] : lanes[c]);
    }
    if (direct) return;
    for (int c = 0; c < kComponents; ++c) {
        float* d = in.p[0] + c * N;
        if (x.full) std::memcpy(d, lanes[c], static_cast<size_t>(x.n) * sizeof(float));
        else
            for (int i = 0; i < x.n; ++i) d[i] = x.mask[i] ? lanes[c][i] : d[i];
    }
}

template <int D, bool Signed, bool Periodic, bool Triple> Kernel noise_kernel(noise::Variant v, const PInstr& in) {
    using noise::Variant;
    using simd::NoiseKind;
    if (in.varying[0]) {
        switch (v) {
        case Variant::Value: return &k_noise_simd<NoiseKind::Value, D, Signed, Periodic, Triple>;
        case Variant::Improved: return &k_noise_simd<NoiseKind::Improved, D, Signed, Periodic, Triple>;
        case Variant::Simplex:
            // Periodic simplex noise is periodic gradient noise (noise::evaluate).
            return &k_noise_simd<Periodic ? NoiseKind::Gradient : NoiseKind::Simplex, D, Signed, Periodic, Triple>;
        case Variant::Gradient: break;
        }
        return &k_noise_simd<NoiseKind::Gradient, D, Signed, Periodic, Triple>;
    }
    switch (v) {
    case Variant::Value: return lattice_kernel<&nz<Variant::Value, D, Signed>, D, Periodic, Triple>(in);
    case Variant::Improved: return lattice_kernel<&nz<Variant::Improved, D, Signed>, D, Periodic, Triple>(in);
    case Variant::Simplex: return lattice_kernel<&nz<Variant::Simplex, D, Signed>, D, Periodic, Triple>(in);
    case Variant::Gradient: break;
    }
    return lattice_kernel<&nz<Variant::Gradient, D, Signed>, D, Periodic, Triple>(in);
}

// --- kernels that read strings or write several results ---------------------------------------------

const std::string& str_arg(Exec& x, const PInstr& in, int i) { return string_reg(x, in.regs[i]); }

// A matrix taking points from space `from` to space `to` (row vectors).
bool space_matrix(Exec& x, const std::string& from, const std::string& to, Mat4& out) {
    float a[16], b[16];
    if (!services(x).space_to_current(from, a)) {
        x.error = fmt::format("unknown coordinate system '{}'", from);
        return false;
    }
    if (!services(x).space_to_current(to, b)) {
        x.error = fmt::format("unknown coordinate system '{}'", to);
        return false;
    }
    out = rsl::mul(rsl::matrix_from_rsl(a), rsl::inverse(rsl::matrix_from_rsl(b)));
    return true;
}

enum class XformKind { Point, Vector, Normal };

Vec3 apply(XformKind k, const Mat4& m, const Vec3& v) {
    switch (k) {
    case XformKind::Point: return rsl::transform_point(m, v);
    case XformKind::Vector: return rsl::transform_vector(m, v);
    case XformKind::Normal: return rsl::transform_normal_by_inverse(m, v);  // m is the inverse here
    }
    return v;
}

// __spacematrix(from, to): the matrix taking points from space `from` to space `to`, for the
// compiler's `matrix "space" ...` constructors.
void k_spacematrix(Exec& x, const PInstr& in) {
    Mat4 m;
    if (!space_matrix(x, str_arg(x, in, 1), str_arg(x, in, 2), m)) return;
    float* d = in.p[0];
    if (!in.varying[0]) {
        store_uniform(d, m);
        return;
    }
    for_active(x, [&](int i) { Lane<Mat4>::store(d, i, m); });
}

// transform(to, p), transform(from, to, p) and transform(from, m, p): the spaces are uniform, so
// the matrix is found once per grid and applied lane by lane.
template <XformKind K, int Form>
void k_transform(Exec& x, const PInstr& in) {
    Mat4 m;
    int value = 2;
    if (Form == 1) {
        if (!space_matrix(x, "current", str_arg(x, in, 1), m)) return;
    } else if (Form == 2) {
        if (!space_matrix(x, str_arg(x, in, 1), str_arg(x, in, 2), m)) return;
        value = 3;
    } else {
        Mat4 from;
        if (!space_matrix(x, str_arg(x, in, 1), "current", from)) return;
        if (in.varying[2]) {
            x.error = "a varying matrix in transform(space, matrix, p) is not supported";
            return;
        }
        m = rsl::mul(from, Lane<Mat4>::load<false>(in.p[2], 0));
        value = 3;
    }
    // A normal goes by the inverse transpose: the inverse is taken once per grid, not per lane.
    if (K == XformKind::Normal) m = rsl::inverse(m);
    float* d = in.p[0];
    const float* s = in.p[value];
    if (!in.varying[0]) {
        store_uniform(d, apply(K, m, Lane<Vec3>::load<false>(s, 0)));
        return;
    }
    if (!in.varying[value]) {
        const Vec3 r = apply(K, m, Lane<Vec3>::load<false>(s, 0));
        for_active(x, [&](int i) { Lane<Vec3>::store(d, i, r); });
        return;
    }
    const int n = x.n;
    if (x.full) {
        for (int i = 0; i < n; ++i) Lane<Vec3>::store(d, i, apply(K, m, Lane<Vec3>::load<true>(s, i)));
    } else {
        const uint8_t* mask = x.mask;
        for (int i = 0; i < n; ++i) Lane<Vec3>::store_masked(d, i, apply(K, m, Lane<Vec3>::load<true>(s, i)), mask[i]);
    }
}

template <int Form> void k_ctransform(Exec& x, const PInstr& in) {
    auto from = rsl::ColorSpace::Rgb, to = rsl::ColorSpace::Rgb;
    int value = 2;
    auto parse = [&](const std::string& name, rsl::ColorSpace& out) {
        auto s = rsl::parse_color_space(name);
        if (!s) {
            x.error = fmt::format("unknown color space '{}'", name);
            return false;
        }
        out = *s;
        return true;
    };
    if (Form == 1) {
        // ctransform(to, c): c is rgb; the result is in space `to`.
        if (!parse(str_arg(x, in, 1), to)) return;
    } else {
        if (!parse(str_arg(x, in, 1), from) || !parse(str_arg(x, in, 2), to)) return;
        value = 3;
    }
    float* d = in.p[0];
    const float* s = in.p[value];
    if (!in.varying[0]) {
        store_uniform(d, rsl::ctransform(from, to, Lane<Vec3>::load<false>(s, 0)));
        return;
    }
    bool sv = in.varying[value];
    for_active(x, [&](int i) {
        Vec3 c = sv ? Lane<Vec3>::load<true>(s, i) : Lane<Vec3>::load<false>(s, 0);
        Lane<Vec3>::store(d, i, rsl::ctransform(from, to, c));
    });
}

// fresnel(I, N, eta, Kr, Kt [, R, T]): writes its output arguments.
template <bool Directions> void k_fresnel(Exec& x, const PInstr& in) {
    auto get = [&](int a, int i) { return in.varying[a] ? Lane<Vec3>::load<true>(in.p[a], i) : Lane<Vec3>::load<false>(in.p[a], 0); };
    auto getf = [&](int a, int i) { return in.varying[a] ? in.p[a][i] : in.p[a][0]; };
    auto lane = [&](int i, bool uniform) {
        float kr, kt;
        Vec3 R, T;
        rsl::fresnel(get(0, i), get(1, i), getf(2, i), kr, kt, R, T);
        int j = uniform ? 0 : i;
        auto putf = [&](int a, float v) { in.p[a][in.varying[a] ? j : 0] = v; };
        auto putv = [&](int a, const Vec3& v) {
            if (in.varying[a]) Lane<Vec3>::store(in.p[a], j, v); else store_uniform(in.p[a], v);
        };
        putf(3, kr);
        putf(4, kt);
        if (Directions) {
            putv(5, R);
            putv(6, T);
        }
    };
    bool any_varying = in.varying[0] || in.varying[1] || in.varying[2] || in.varying[3] || in.varying[4] ||
                       (Directions && (in.varying[5] || in.varying[6]));
    if (!any_varying) {
        lane(0, true);
        return;
    }
    for_active(x, [&](int i) { lane(i, false); });
}

// Reads register `r` at lane i as float, triple or matrix components, for the generic kernels.
struct Operand {
    const float* p;
    bool varying;
    float at(int i, int comp) const { return varying ? p[i + comp * N] : p[comp]; }
};

Operand operand(Exec& x, uint32_t reg) { return Operand{reg_ptr(x, reg), reg_varying(x, reg)}; }

uint32_t arg_reg(Exec& x, const PInstr& in, uint32_t k) { return program(x).args[in.first_arg + k]; }

// spline([basis,] t, k0, k1, ...) and spline([basis,] t, array): knots gathered per lane.
template <bool Basis, bool Array> void k_spline(Exec& x, const PInstr& in) {
    uint32_t k = 1;
    rsl::SplineBasis basis = rsl::SplineBasis::CatmullRom;
    if (Basis) {
        const std::string& name = string_reg(x, arg_reg(x, in, k++));
        auto b = rsl::parse_spline_basis(name);
        if (!b) {
            x.error = fmt::format("unknown spline basis '{}'", name);
            return;
        }
        basis = *b;
    }
    uint32_t dest = arg_reg(x, in, 0);
    const bc::Register& dr = program(x).regs[dest];
    int comps = bc::components(dr.kind);
    Operand t = operand(x, arg_reg(x, in, k++));
    std::vector<Operand> knots;
    std::vector<int> element;  // array forms: the element index within one register
    if (Array) {
        uint32_t r = arg_reg(x, in, k);
        const bc::Register& ar = program(x).regs[r];
        size_t stride = static_cast<size_t>(comps) * (ar.varying ? N : 1);
        for (uint32_t e = 0; e < ar.length; ++e) knots.push_back(Operand{reg_ptr(x, r) + e * stride, ar.varying});
    } else {
        for (; k < in.nargs; ++k) knots.push_back(operand(x, arg_reg(x, in, k)));
    }
    float* d = reg_ptr(x, dest);
    std::vector<float> kf(knots.size());
    std::vector<Vec3> kv(knots.size());
    auto lane = [&](int i, bool uniform) {
        int n = static_cast<int>(knots.size());
        float tv = t.at(i, 0);
        if (comps == 1) {
            for (int j = 0; j < n; ++j) kf[static_cast<size_t>(j)] = knots[static_cast<size_t>(j)].at(i, 0);
            float r = rsl::spline(basis, tv, kf.data(), n);
            d[uniform ? 0 : i] = r;
        } else {
            for (int j = 0; j < n; ++j) {
                const Operand& o = knots[static_cast<size_t>(j)];
                kv[static_cast<size_t>(j)] = Vec3(o.at(i, 0), o.at(i, 1), o.at(i, 2));
            }
            Vec3 r = rsl::spline(basis, tv, kv.data(), n);
            if (uniform) store_uniform(d, r); else Lane<Vec3>::store(d, i, r);
        }
    };
    if (!dr.varying) {
        lane(0, true);
        return;
    }
    for_active(x, [&](int i) { lane(i, false); });
}

// printf/format: %f (also %g %e %d %i) a float, %c a color, %p a point/vector/normal, %m a matrix,
// %s any value; flags, width and precision apply to each number. One line of output per lane.
std::string format_lane(Exec& x, const PInstr& in, uint32_t first, int lane) {
    const std::string& f = string_reg(x, arg_reg(x, in, first));
    std::string out;
    uint32_t arg = first + 1;
    auto number = [&](const std::string& spec, char conv, float v) {
        char buf[128];
        std::string s = spec;
        if (conv == 'd' || conv == 'i') {
            s += "d";
            std::snprintf(buf, sizeof buf, s.c_str(), static_cast<int>(rsl::clamp(v, -2147483520.0f, 2147483520.0f)));
        } else {
            s.push_back(conv);
            std::snprintf(buf, sizeof buf, s.c_str(), static_cast<double>(v));
        }
        return std::string(buf);
    };
    for (size_t i = 0; i < f.size(); ++i) {
        if (f[i] != '%') {
            out.push_back(f[i]);
            continue;
        }
        size_t j = i + 1;
        while (j < f.size() && std::string_view("0123456789.-+ #").find(f[j]) != std::string_view::npos) ++j;
        if (j >= f.size()) break;
        std::string spec = f.substr(i, j - i);
        char conv = f[j];
        i = j;
        if (conv == '%') {
            out.push_back('%');
            continue;
        }
        if (arg >= in.nargs) break;
        uint32_t r = arg_reg(x, in, arg++);
        const bc::Register& reg = program(x).regs[r];
        if (reg.kind == RegKind::String) {
            out += string_reg(x, r);
            continue;
        }
        Operand o = operand(x, r);
        char numconv = conv == 'f' || conv == 'g' || conv == 'e' || conv == 'd' || conv == 'i' ? conv : 'g';
        if (conv == 's' && reg.kind == RegKind::Float) numconv = 'g';
        int comps = bc::components(reg.kind);
        for (int c = 0; c < comps; ++c) {
            if (c) out.push_back(' ');
            out += number(spec, numconv == 'g' && conv != 's' && conv != 'g' ? 'f' : numconv, o.at(lane, c));
        }
    }
    return out;
}

// printf keeps at most kOutputCap bytes between the host's take_output() calls; past that the
// text is dropped (a shader printing at every sample of a large image would otherwise fill memory).
constexpr size_t kOutputCap = size_t{16} << 20;

void k_printf(Exec& x, const PInstr& in) {
    bool varying = false;
    for (uint32_t k = 1; k < in.nargs; ++k) varying |= reg_varying(x, arg_reg(x, in, k));
    std::string& out = output(x);
    if (out.size() >= kOutputCap) return;
    if (!varying) {
        out += format_lane(x, in, 0, 0);
        return;
    }
    for_active(x, [&](int i) {
        if (out.size() < kOutputCap) out += format_lane(x, in, 0, i);
    });
}

// format() gives a string, and strings are uniform: varying arguments are read at the first
// running lane.
void k_format(Exec& x, const PInstr& in) {
    int lane = 0;
    while (lane < x.n && !x.mask[lane]) ++lane;
    string_reg(x, arg_reg(x, in, 0)) = format_lane(x, in, 1, lane < x.n ? lane : 0);
}

void k_concat(Exec& x, const PInstr& in) {
    std::string s;
    for (uint32_t k = 1; k < in.nargs; ++k) s += string_reg(x, arg_reg(x, in, k));
    string_reg(x, arg_reg(x, in, 0)) = s;
}

// match(pattern, subject): RSL's patterns are POSIX regular expressions (RI 3.2 15.5); extended
// syntax, which reads the same as basic for the common patterns. A pattern that does not compile
// matches nothing. Strings are uniform, so this runs once per grid.
bool match_regex(const std::string& pattern, const std::string& subject) {
    regex_t re;
    if (regcomp(&re, pattern.c_str(), REG_EXTENDED | REG_NOSUB) != 0) return false;
    bool found = regexec(&re, subject.c_str(), 0, nullptr, 0) == 0;
    regfree(&re);
    return found;
}

void k_match(Exec& x, const PInstr& in) {
    float v = match_regex(str_arg(x, in, 1), str_arg(x, in, 2)) ? 1.0f : 0.0f;
    float* d = in.p[0];
    if (!in.varying[0]) {
        d[0] = v;
        return;
    }
    for_active(x, [&](int i) { d[i] = v; });
}

// --- message passing and information --------------------------------------------------------------
//
// name(string, output): 1 and the value if the source has it with the output's type, else 0 and
// the output untouched (RI 3.2 15.9). Sources: the light being gathered (lightsource, inside
// illuminance), the surface being lit (surface, in a light shader), the renderer (attribute,
// option, rendererinfo). No atmosphere, displacement or volume shader is bound to this renderer's
// objects, so atmosphere, displacement, incident and opposite find nothing.
enum class Source { Light, Surface, Displacement, Attribute, Option, Renderer, None };

const LightValues* gathered_light(Exec& x) {
    for (auto f = x.frames.rbegin(); f != x.frames.rend(); ++f)
        if (f->kind == FrameKind::Loop && f->light >= 0) {
            const auto& lights = grid_lights(x);
            return static_cast<size_t>(f->light) < lights.size() ? &lights[static_cast<size_t>(f->light)] : nullptr;
        }
    return nullptr;
}

bool renderer_info(std::string_view name, NamedValue& out, std::vector<float>& numbers, std::string& text) {
    if (name == "renderer" || name == "versionstring") {
        text = name == "renderer" ? "Mortar" : "0.2.0";
        out.kind = RegKind::String;
        out.text = &text;
        return true;
    }
    if (name == "version") {
        numbers = {0, 2, 0, 0};
        out.kind = RegKind::Float;
        out.length = 4;
        out.data = numbers.data();
        return true;
    }
    return false;
}

void answer(Exec& x, const PInstr& in, uint32_t out_arg, bool found, const NamedValue& v);

template <Source S> void k_message(Exec& x, const PInstr& in) {
    const std::string& name = str_arg(x, in, 1);
    NamedValue v;
    std::vector<float> numbers;
    std::string text;
    bool found = false;
    if constexpr (S == Source::Light) {
        const LightValues* l = gathered_light(x);
        found = l && l->shader && l->shader->param_value(name, v);
    } else if constexpr (S == Source::Surface) {
        const Vm* s = services(x).surface_shader();
        found = s && s->param_value(name, v);
    } else if constexpr (S == Source::Displacement) {
        const Vm* d = services(x).displacement_shader();
        found = d && d->param_value(name, v);
    } else if constexpr (S == Source::Attribute || S == Source::Option) {
        found = services(x).info(S == Source::Attribute ? "attribute" : "option", name, v);
    } else if constexpr (S == Source::Renderer) {
        found = renderer_info(name, v, numbers, text);
    }
    answer(x, in, 2, found, v);
}

// A query's result: when `found` and v has the type of output argument `out_arg`, the value goes
// there and the call's result is 1; else the output is left alone and the result is 0.
void answer(Exec& x, const PInstr& in, uint32_t out_arg, bool found, const NamedValue& v) {
    const uint32_t out_reg = arg_reg(x, in, out_arg);
    const bc::Register& out = program(x).regs[out_reg];
    // The types must agree; an array output takes the leading elements of a longer value. A
    // uniform output takes only a uniform value: a varying one has no single value to give it.
    if (found && (v.kind != out.kind || (out.length > 1 ? v.length < out.length : v.length != 1))) found = false;
    if (found && v.varying && !out.varying && v.kind != RegKind::String) found = false;
    if (found && v.kind == RegKind::String) {
        if (v.text) string_reg(x, out_reg) = *v.text;
    } else if (found) {
        const int floats = bc::components(out.kind) * static_cast<int>(out.length);
        float* d = in.p[out_arg];
        auto src = [&](int k, int i) { return v.varying ? v.data[k * N + i] : v.data[k]; };
        if (out.varying) {
            for_active(x, [&](int i) {
                for (int k = 0; k < floats; ++k) d[k * N + i] = src(k, i);
            });
        } else {
            for (int k = 0; k < floats; ++k) d[k] = src(k, 0);
        }
    }
    float* r = in.p[0];
    if (!in.varying[0]) {
        r[0] = found ? 1.0f : 0.0f;
        return;
    }
    for_active(x, [&](int i) { r[i] = found ? 1.0f : 0.0f; });
}

// depth(P): P's distance along the view (its z in camera space, which is "current") mapped so the
// near clipping plane is 0 and the far one 1.
void k_depth(Exec& x, const PInstr& in) {
    float near = 0, far = 1;
    services(x).clipping(near, far);
    float* d = in.p[0];
    const float* p = in.p[1];
    auto at = [&](int i) { return rsl::safe_div(p[in.varying[1] ? 2 * N + i : 2] - near, far - near); };
    if (!in.varying[0]) {
        d[0] = at(0);
        return;
    }
    for_active(x, [&](int i) { d[i] = at(i); });
}

// trace(P, R): the light arriving along direction R, which a host answers as the environment map
// "raytrace" (the renderer: its sky, all a ray leaving one convex object can reach). A host that
// traces nothing gives 0, as RI 3.2 15.6 allows. A point sample: trace() has no filter options.
void k_trace(Exec& x, const PInstr& in) {
    float* d = in.p[0];
    const bool varying = in.varying[0];
    std::vector<int> lanes;
    std::vector<TextureLookup> at;
    auto add = [&](int i) {
        TextureLookup l;
        const uint32_t r = arg_reg(x, in, 2);
        for (int c = 0; c < 3; ++c) l.R[c] = reg_varying(x, r) ? reg_ptr(x, r)[c * N + i] : reg_ptr(x, r)[c];
        lanes.push_back(i);
        at.push_back(l);
    };
    if (varying) for_active(x, add);
    else add(0);
    std::vector<float> out(at.size() * 3, 0.0f);
    const TextureSource* src = services(x).textures();
    std::string error;
    if (!src || !src->environment("raytrace", TextureOptions{}, 3, static_cast<int>(at.size()), at.data(), out.data(), error))
        std::fill(out.begin(), out.end(), 0.0f);
    for (size_t k = 0; k < lanes.size(); ++k)
        for (int c = 0; c < 3; ++c) d[varying ? c * N + lanes[k] : c] = out[k * 3 + static_cast<size_t>(c)];
}

// random(): a hash of the grid's seed, the lane and how many random() calls ran before, so the
// values do not depend on thread count or tile order.
// In a uniform context (__uniformrandom) one value serves the grid: the stream of lane N, which no
// point uses.
template <int Comps> void k_random(Exec& x, const PInstr& in) {
    uint32_t call = x.random_calls++;
    float* d = in.p[0];
    if (!in.varying[0]) {
        for (int c = 0; c < Comps; ++c)
            d[c] = hash_unit(hash3(x.seed, static_cast<uint32_t>(N), call * 3u + static_cast<uint32_t>(c)));
        return;
    }
    for_active(x, [&](int i) {
        for (int c = 0; c < Comps; ++c)
            d[i + c * N] = hash_unit(hash3(x.seed, static_cast<uint32_t>(i), call * 3u + static_cast<uint32_t>(c)));
    });
}

// raylevel() and isshadowray(): this renderer shades camera rays only, at level 0 and never for a
// shadow ray.
void k_camera_ray(Exec& x, const PInstr& in) {
    float* d = in.p[0];
    if (!in.varying[0]) {
        d[0] = 0.0f;
        return;
    }
    for_active(x, [&](int i) { d[i] = 0.0f; });
}

// min/max of three or more: folded pairwise, left to right.
template <bool Max> void k_minmax_n(Exec& x, const PInstr& in) {
    uint32_t dest = arg_reg(x, in, 0);
    int comps = bc::components(program(x).regs[dest].kind);
    std::vector<Operand> ops;
    for (uint32_t k = 1; k < in.nargs; ++k) ops.push_back(operand(x, arg_reg(x, in, k)));
    float* d = reg_ptr(x, dest);
    auto lane = [&](int i, int at) {
        for (int c = 0; c < comps; ++c) {
            float v = ops[0].at(i, c);
            for (size_t k = 1; k < ops.size(); ++k) v = Max ? rsl::max(v, ops[k].at(i, c)) : rsl::min(v, ops[k].at(i, c));
            d[at + c * (reg_varying(x, dest) ? N : 1)] = v;
        }
    };
    if (!reg_varying(x, dest)) {
        lane(0, 0);
        return;
    }
    for_active(x, [&](int i) { lane(i, i); });
}

/// A value spread over the grid with room on either side: at(i +- 1) and at(i +- w) stay inside
/// the buffer for every lane i, so the loops load neighbours without a bounds test (the padding is
/// zero and is never selected).
struct Padded {
    alignas(64) float buf[3 * N];
    int pad = 0;
    void fill(const float* p, int n, int w) {
        pad = w;
        std::fill(buf, buf + pad, 0.0f);
        std::memcpy(buf + pad, p, static_cast<size_t>(n) * sizeof(float));
        std::fill(buf + pad + n, buf + 2 * pad + n, 0.0f);
    }
    const float* at() const { return buf + pad; }
};

struct GridDerivs {
    int n = 0, w = 0;
    bool ok = false;  // u and v are bound
    alignas(64) uint8_t right[N], left[N], down[N], up[N];  // the neighbour counts (screen_diff)
    alignas(64) float udx[N], udy[N], vdx[N], vdy[N], det[N];
};

// The grid-wide loops (runtime/grid_loops.inc) once per instruction set, as the lane loops are
// (vm_internal.h); grid_loop(...) calls the build for the target in use.
#define MORTAR_PER_TARGET_FILE "runtime/grid_loops.inc"
#define MORTAR_PER_TARGET_PREFIX grid
#include "runtime/per_target.h"
#ifdef MORTAR_LANES_X86
#define MORTAR_GRID_LOOP(CALL)                    \
    switch (simd::target_index()) {               \
    case 1: grid_sse4::CALL; break;               \
    case 2: grid_avx2::CALL; break;               \
    case 3: grid_avx512::CALL; break;             \
    default: grid_scalar::CALL; break;            \
    }
#else
#define MORTAR_GRID_LOOP(CALL) grid_scalar::CALL
#endif

// Writes lanes [0, n) of `comps` components from `from` into `to` where they run.
void store_running(const Exec& x, const float* from, float* to, int comps) {
    const int n = x.n;
    for (int c = 0; c < comps; ++c) {
        const float* f = from + c * N;
        float* t = to + c * N;
        if (x.full) {
            std::memcpy(t, f, static_cast<size_t>(n) * sizeof(float));
        } else {
            const uint8_t* m = x.mask;
            for (int i = 0; i < n; ++i) t[i] = m[i] ? f[i] : t[i];
        }
    }
}

// The lighting builtins: light_integral (runtime/lighting.h) at every lane, light by light over
// the whole grid (light_lane's selects, no branches, so the loop vectorises), stored where the
// lanes run. Each lane adds the same terms in the same order as light_integral.
template <Integral K> void k_light(Exec& x, const PInstr& in) {
    const auto& lights = grid_lights(x);
    const int n = x.n;
    static const float kZeros[3 * N] = {};
    constexpr bool kView = K == Integral::Specular || K == Integral::Phong;
    alignas(64) float sum[3 * N] = {};
    alignas(64) float Nn[3 * N], V[3 * N], e[N];
    // A unit vector at every lane from operand a (uniform: the same at each).
    auto unit = [&](int a, float* to) {
        if (in.varying[a]) {
            MORTAR_GRID_LOOP(normalize_loop(n, in.p[a], to));
        } else {
            const Vec3 v = rsl::normalize(Lane<Vec3>::load<false>(in.p[a], 0));
            for (int i = 0; i < n; ++i) Lane<Vec3>::store(to, i, v);
        }
    };
    if constexpr (K != Integral::Ambient) unit(1, Nn);
    if constexpr (kView) {
        unit(2, V);
        if (in.varying[3]) {
            for (int i = 0; i < n; ++i) e[i] = light_exponent<K>(in.p[3][i]);
        } else {
            std::fill(e, e + n, light_exponent<K>(in.p[3][0]));
        }
    }
    for (const LightValues& l : lights) {
        // A null L is an ambient light, which only ambient() adds (light_lane's select would
        // leave the sum as it is).
        if (K != Integral::Ambient && !l.L) continue;
        const float* L = l.L ? l.L : kZeros;
        const float* Cl = l.Cl ? l.Cl : kZeros;
        if constexpr (K == Integral::Ambient) {
            MORTAR_GRID_LOOP(light_loop<K>(n, sum, L, Cl, nullptr, nullptr, nullptr));
        } else if constexpr (K == Integral::Diffuse) {
            MORTAR_GRID_LOOP(light_loop<K>(n, sum, L, Cl, Nn, nullptr, nullptr));
        } else {
            MORTAR_GRID_LOOP(light_loop<K>(n, sum, L, Cl, Nn, V, e));
        }
    }
    store_running(x, sum, in.p[0], 3);
}

// --- derivatives ---------------------------------------------------------------------------------
//
// A grid keeps its 2D layout (lanes in rows of x.width), so a derivative is a difference between
// neighbours: along the row and down the column, forward where the neighbour runs, else backward,
// else none. The chain rule turns those screen differences into d/du and d/dv with the differences
// of u and v themselves (so it holds whether grid rows follow u, as on a plane, or not, as on a
// sphere seen at an angle); across the seam where u wraps from 1 to 0 the difference is unwrapped.

struct Screen {
    float dx, dy;
    bool hx, hy;  // a neighbour exists along x / along y
};

// Screen differences of value(lane) at lane i, per grid step: central where both neighbours
// run (exact for quadratics: Du(u*u) == 2u), one-sided at a grid's edge or a silhouette. Where u
// wraps (a sphere's seam, `seam_u` non-null), a neighbour across the seam (its u more than 0.5
// away) does not count either: every quantity, not only u, jumps there, so the difference is
// taken on the point's own side.
template <class Fn> Screen screen_diff(const Exec& x, int i, Fn value, const float* seam_u) {
    Screen s{0, 0, false, false};
    auto near = [&](int k) { return x.mask[k] && (!seam_u || std::fabs(seam_u[k] - seam_u[i]) <= 0.5f); };
    int w = x.width, col = i % w, row = i / w;
    bool right = col + 1 < w && near(i + 1), left = col > 0 && near(i - 1);
    bool down = row + 1 < x.height && i + w < x.n && near(i + w), up = row > 0 && near(i - w);
    if (right && left) s.dx = (value(i + 1) - value(i - 1)) * 0.5f;
    else if (right) s.dx = value(i + 1) - value(i);
    else if (left) s.dx = value(i) - value(i - 1);
    if (down && up) s.dy = (value(i + w) - value(i - w)) * 0.5f;
    else if (down) s.dy = value(i + w) - value(i);
    else if (up) s.dy = value(i) - value(i - w);
    s.hx = right || left;
    s.hy = down || up;
    return s;
}

// How u and v change across the grid at one lane: the Jacobian that the chain rule inverts.
// Computed once per lane and shared by every component (and operand) differentiated there.
struct Chain {
    Screen su, sv;
    float det = 0;
    bool ok = false;  // u and v are bound
    const float* seam_u = nullptr;  // u, where it wraps
};

Chain chain_at(Exec& x, int i) {
    Chain c;
    const float* u = deriv_global(x, 0);
    const float* v = deriv_global(x, 1);
    if (!u || !v) return c;
    c.seam_u = services(x).u_wraps() ? u : nullptr;
    c.su = screen_diff(x, i, [&](int k) { return u[k]; }, c.seam_u);
    c.sv = screen_diff(x, i, [&](int k) { return v[k]; }, c.seam_u);
    c.det = c.su.dx * c.sv.dy - c.su.dy * c.sv.dx;
    c.ok = true;
    return c;
}

// d/du and d/dv of operand p (one component, kGridSize lanes) at lane i.
void param_derivs(Exec& x, const Chain& c, int i, const float* p, bool varying, float& ddu, float& ddv) {
    ddu = ddv = 0;
    if (!varying || !c.ok) return;
    Screen sf = screen_diff(x, i, [&](int k) { return p[k]; }, c.seam_u);
    const Screen &su = c.su, &sv = c.sv;
    if (std::fabs(c.det) > 1e-20f) {
        ddu = rsl::safe_div(sf.dx * sv.dy - sf.dy * sv.dx, c.det);
        ddv = rsl::safe_div(sf.dy * su.dx - sf.dx * su.dy, c.det);
        return;
    }
    // One row or one column: each direction tells the rate of the parameter that changes more
    // along it (the other's change there is rounding, not a rate); the other parameter's stays 0.
    const bool x_u = su.hx && su.dx != 0 && std::fabs(su.dx) >= std::fabs(sv.dx);
    const bool y_v = sv.hy && sv.dy != 0 && std::fabs(sv.dy) >= std::fabs(su.dy);
    if (x_u) ddu = rsl::safe_div(sf.dx, su.dx);
    else if (su.hy && su.dy != 0 && !y_v) ddu = rsl::safe_div(sf.dy, su.dy);
    if (y_v) ddv = rsl::safe_div(sf.dy, sv.dy);
    else if (sv.hx && sv.dx != 0 && !x_u) ddv = rsl::safe_div(sf.dx, sv.dx);
}

// The renderer's footprint of lane i's sample (ShadingServices::footprint): how u and v change
// across it along the image's x and y axes; false for a host that gives none.
bool footprint_at(Exec& x, int i, float& ux, float& vx, float& uy, float& vy) {
    const Footprint* f = services(x).footprint();
    if (!f || !f->ux || !f->vx || !f->uy || !f->vy) return false;
    ux = f->ux[i];
    vx = f->vx[i];
    uy = f->uy[i];
    vy = f->vy[i];
    return true;
}

// filterwidth of a float with d/du fu and d/dv fv at lane i. With a footprint: the length of its
// change across the footprint along the image's two axes, sqrt(ex^2 + ey^2), the width of the
// box with the variance it has over the sample's cell (its extent, where it changes along one
// axis). Without: |Du(x) du| + |Dv(x) dv|, its change across one grid step.
float filter_width(Exec& x, int i, float fu, float fv, const float* du, const float* dv) {
    float ux, vx, uy, vy;
    if (footprint_at(x, i, ux, vx, uy, vy)) return rsl::length(Vec3(fu * ux + fv * vx, fu * uy + fv * vy, 0.0f));
    return std::fabs(fu * (du ? du[i] : 0.0f)) + std::fabs(fv * (dv ? dv[i] : 0.0f));
}

// x at the centre of lane i's footprint (filtercenter): x moved along its derivatives from the
// sample to its cell's centre; x itself without a footprint or a centre.
float filter_center(Exec& x, int i, float value, float fu, float fv) {
    float ux, vx, uy, vy;
    const Footprint* f = services(x).footprint();
    if (!footprint_at(x, i, ux, vx, uy, vy) || !f->cx || !f->cy) return value;
    return value + (fu * ux + fv * vx) * f->cx[i] + (fu * uy + fv * vy) * f->cy[i];
}

enum class DerivKind { Du, Dv, Deriv, Area, CalcNormal, FilterWidth, FilterWidthP, FilterCenter };

// Where a derivative's result goes into the register it differentiates (x = filtercenter(x)),
// the lanes are written to `scratch` first and copied once all are computed: a lane written
// early would otherwise be its neighbours' difference.
float* unaliased(const PInstr& in, int operands, float* scratch) {
    for (int k = 1; k <= operands; ++k)
        if (in.varying[k] && in.p[k] == in.p[0]) return scratch;
    return in.p[0];
}

void copy_active(Exec& x, const float* from, float* to, int comps) {
    if (from == to) return;
    for_active(x, [&](int i) {
        for (int c = 0; c < comps; ++c) to[i + c * N] = from[i + c * N];
    });
}

// --- derivatives over the whole grid ---------------------------------------------------------------
//
// The same rules and arithmetic as screen_diff / chain_at / param_derivs above, computed for every
// lane of the grid at once in straight-line loops (selects, no branches) that the compiler
// vectorises: which neighbours count is settled once per instruction for every operand, and the
// differences of u and v once for every component. Lanes that do not run are computed too (never
// stored); the values are then bit for bit what the per-lane helpers give.

void grid_derivs(Exec& x, GridDerivs& g) {
    const int n = x.n, w = x.width, h = x.height;
    g.n = n;
    g.w = w;
    const float* u = deriv_global(x, 0);
    const float* v = deriv_global(x, 1);
    g.ok = u && v;
    const bool seam = g.ok && services(x).u_wraps();
    static const float kNoU[N] = {};
    Padded pu;
    pu.fill(u ? u : kNoU, n, w);
    alignas(64) uint8_t pm_buf[3 * N] = {};
    uint8_t* pm = pm_buf + w;
    std::memcpy(pm, x.mask, static_cast<size_t>(n));
    const float* su = pu.at();
    for (int row = 0; row < h; ++row)
        for (int col = 0; col < w; ++col) {
            const int i = row * w + col;
            // near(k): k runs and, where u wraps, lies on i's side of the seam.
            auto near = [&](int k) { return (pm[k] != 0) & (!seam | (std::fabs(su[k] - su[i]) <= 0.5f)); };
            g.right[i] = (col + 1 < w) & near(i + 1);
            g.left[i] = (col > 0) & near(i - 1);
            g.down[i] = (row + 1 < h) & near(i + w);
            g.up[i] = (row > 0) & near(i - w);
        }
    if (!g.ok) return;
    Padded pv;
    pv.fill(v, n, w);
    MORTAR_GRID_LOOP(screen_diff_loop(g, pu.at(), g.udx, g.udy));
    MORTAR_GRID_LOOP(screen_diff_loop(g, pv.at(), g.vdx, g.vdy));
    for (int i = 0; i < n; ++i) g.det[i] = g.udx[i] * g.vdy[i] - g.udy[i] * g.vdx[i];
}

// d/du and d/dv of one component (N lanes) at every lane: param_derivs' formula.
void grid_param_derivs(const GridDerivs& g, const float* p, bool varying, float* ddu, float* ddv) {
    const int n = g.n;
    if (!varying || !g.ok) {
        std::fill(ddu, ddu + n, 0.0f);
        std::fill(ddv, ddv + n, 0.0f);
        return;
    }
    Padded pp;
    pp.fill(p, n, g.w);
    alignas(64) float fdx[N], fdy[N];
    MORTAR_GRID_LOOP(screen_diff_loop(g, pp.at(), fdx, fdy));
    MORTAR_GRID_LOOP(chain_rule_loop(g, fdx, fdy, ddu, ddv));
}

// The footprint's arrays when the host gives them all, else null.
const Footprint* grid_footprint(Exec& x) {
    const Footprint* f = services(x).footprint();
    return f && f->ux && f->vx && f->uy && f->vy ? f : nullptr;
}

template <DerivKind K> void k_deriv(Exec& x, const PInstr& in) {
    uint32_t dest = arg_reg(x, in, 0);
    const int comps = bc::components(program(x).regs[dest].kind);
    const int n = x.n;
    GridDerivs g;
    grid_derivs(x, g);
    const float* a = in.p[1];
    const bool av = in.varying[1];
    // Unbound du and dv read as zeros (a pointer test inside the loops would keep them scalar).
    static const float kZeros[N] = {};
    const float* du = deriv_global(x, 2) ? deriv_global(x, 2) : kZeros;
    const float* dv = deriv_global(x, 3) ? deriv_global(x, 3) : kZeros;
    const Footprint* f = grid_footprint(x);
    alignas(64) float out[3 * N];
    if (K == DerivKind::FilterWidth || K == DerivKind::FilterCenter) {
        alignas(64) float fu[N], fv[N];
        grid_param_derivs(g, a, av, fu, fv);
        if (K == DerivKind::FilterWidth) {
            // filter_width: with a footprint the length of the change along the image's two axes,
            // else |Du(x) du| + |Dv(x) dv|.
            if (f) {
                for (int i = 0; i < n; ++i)
                    out[i] = rsl::length(Vec3(fu[i] * f->ux[i] + fv[i] * f->vx[i], fu[i] * f->uy[i] + fv[i] * f->vy[i], 0.0f));
            } else {
                for (int i = 0; i < n; ++i)
                    out[i] = std::fabs(fu[i] * du[i]) + std::fabs(fv[i] * dv[i]);
            }
        } else {
            // filter_center: moved along the derivatives to the cell's centre.
            if (av) std::memcpy(out, a, static_cast<size_t>(n) * sizeof(float));
            else std::fill(out, out + n, a[0]);
            if (f && f->cx && f->cy)
                for (int i = 0; i < n; ++i)
                    out[i] = out[i] + (fu[i] * f->ux[i] + fv[i] * f->vx[i]) * f->cx[i] + (fu[i] * f->uy[i] + fv[i] * f->vy[i]) * f->cy[i];
        }
        store_running(x, out, in.p[0], 1);
        return;
    }
    if (K == DerivKind::Du || K == DerivKind::Dv || K == DerivKind::Deriv) {
        alignas(64) float den_u[N], den_v[N];
        if (K == DerivKind::Deriv) grid_param_derivs(g, in.p[2], in.varying[2], den_u, den_v);
        for (int c = 0; c < comps; ++c) {
            alignas(64) float fu[N], fv[N];
            grid_param_derivs(g, av ? a + c * N : a, av, fu, fv);
            float* o = out + c * N;
            if (K == DerivKind::Du) std::memcpy(o, fu, static_cast<size_t>(n) * sizeof(float));
            else if (K == DerivKind::Dv) std::memcpy(o, fv, static_cast<size_t>(n) * sizeof(float));
            else
                for (int i = 0; i < n; ++i) o[i] = rsl::safe_div(fu[i], den_u[i]) + rsl::safe_div(fv[i], den_v[i]);
        }
        store_running(x, out, in.p[0], comps);
        return;
    }
    alignas(64) float pu[3][N], pv[3][N];
    for (int c = 0; c < 3; ++c) grid_param_derivs(g, av ? a + c * N : a, av, pu[c], pv[c]);
    if (K == DerivKind::CalcNormal) {
        for (int i = 0; i < n; ++i)
            Lane<Vec3>::store(out, i, rsl::cross(Vec3(pu[0][i], pu[1][i], pu[2][i]), Vec3(pv[0][i], pv[1][i], pv[2][i])));
        store_running(x, out, in.p[0], 3);
        return;
    }
    // The area P sweeps over the footprint (the parallelogram of its changes along the image's
    // axes), or without one over a grid step, |Du(P) du x Dv(P) dv|.
    if (f) {
        for (int i = 0; i < n; ++i) {
            const Vec3 U(pu[0][i], pu[1][i], pu[2][i]), V(pv[0][i], pv[1][i], pv[2][i]);
            const float a2 = rsl::length(rsl::cross(U * f->ux[i] + V * f->vx[i], U * f->uy[i] + V * f->vy[i]));
            out[i] = K == DerivKind::FilterWidthP ? rsl::sqrt(a2) : a2;
        }
    } else {
        for (int i = 0; i < n; ++i) {
            const Vec3 U(pu[0][i], pu[1][i], pu[2][i]), V(pv[0][i], pv[1][i], pv[2][i]);
            const float a2 = rsl::length(rsl::cross(U * du[i], V * dv[i]));
            out[i] = K == DerivKind::FilterWidthP ? rsl::sqrt(a2) : a2;
        }
    }
    store_running(x, out, in.p[0], 1);
}

// The value of register `reg` at lane i (component c).
float reg_at(Exec& x, uint32_t reg, int i, int c = 0) {
    const float* p = reg_ptr(x, reg);
    return reg_varying(x, reg) ? p[c * N + i] : p[c];
}

// filterstep(edge, x): step(edge, x) filtered over filterwidth(x) around filtercenter(x), the
// sample's cell; filterstep(edge, x0,
// x1): over [x0, x1]. Options: "filter" "box" (the default), "triangle" or "gaussian" (rsl_math.h's
// filtered_step), and "width" w, which scales the interval about its centre.
template <bool Range> void k_filterstep(Exec& x, const PInstr& in) {
    const float* du = deriv_global(x, 2);
    const float* dv = deriv_global(x, 3);
    float* d = in.p[0];
    auto val = [&](int a, int i) { return in.varying[a] ? in.p[a][i] : in.p[a][0]; };
    rsl::StepFilter filter = rsl::StepFilter::Box;
    uint32_t width_reg = 0;
    bool scaled = false;
    for (uint32_t k = Range ? 4 : 3; k + 1 < in.nargs; k += 2) {
        const std::string& opt = string_reg(x, arg_reg(x, in, k));
        const uint32_t v = arg_reg(x, in, k + 1);
        if (opt == "width" && program(x).regs[v].kind == bc::RegKind::Float) {
            width_reg = v;
            scaled = true;
        } else if (opt == "filter" && program(x).regs[v].kind == bc::RegKind::String) {
            const std::string& name = string_reg(x, v);
            if (name == "box") filter = rsl::StepFilter::Box;
            else if (name == "triangle") filter = rsl::StepFilter::Triangle;
            else if (name == "gaussian") filter = rsl::StepFilter::Gaussian;
            else warn_once(x, "filter " + name, fmt::format("filterstep() has no filter \"{}\" (box, triangle, gaussian); using a box", name));
        } else {
            warn_once(x, "option " + opt, fmt::format("filterstep() ignores the option \"{}\"", opt));
        }
    }
    auto lane = [&](int i) {
        float edge = val(1, i), lo, hi;
        if (Range) {
            lo = val(2, i);
            hi = val(3, i);
        } else {
            float fu, fv;
            param_derivs(x, chain_at(x, i), i, in.p[2], in.varying[2], fu, fv);
            float w = filter_width(x, i, fu, fv, du, dv);
            float c = filter_center(x, i, val(2, i), fu, fv);
            lo = c - 0.5f * w;
            hi = c + 0.5f * w;
        }
        if (scaled) {
            float s = reg_at(x, width_reg, i), c = lo + 0.5f * (hi - lo), h = 0.5f * (hi - lo) * s;
            lo = c - h;
            hi = c + h;
        }
        return rsl::filtered_step(filter, edge, lo, hi);
    };
    if (!in.varying[0]) {
        d[0] = lane(0);
        return;
    }
    float scratch[N];
    float* out = Range ? d : unaliased(in, 2, scratch);
    for_active(x, [&](int i) { out[i] = lane(i); });
    copy_active(x, out, d, 1);
}

// --- texture and environment maps ----------------------------------------------------------------
//
// The host's TextureSource reads the files (the renderer's is OpenImageIO's texture system). The
// footprint of each point is how its coordinates change to the neighbouring pixels (the grid's
// screen differences); a file that cannot be read gives one warning (per file and shader line)
// and the "fill" value.
enum class MapKind { Texture, Texture4, Environment, Environment4 };


template <MapKind K, int Channels> void k_map(Exec& x, const PInstr& in) {
    constexpr bool env = K == MapKind::Environment || K == MapKind::Environment4;
    constexpr uint32_t fixed = K == MapKind::Texture ? 4 : K == MapKind::Texture4 ? 10 : K == MapKind::Environment ? 3 : 6;
    const std::string& file = string_reg(x, arg_reg(x, in, 1));
    TextureOptions o;
    for (uint32_t k = fixed; k + 1 < in.nargs; k += 2) {
        const std::string& opt = string_reg(x, arg_reg(x, in, k));
        const uint32_t v = arg_reg(x, in, k + 1);
        if (opt == "filter") {
            o.filter = string_reg(x, v);
            continue;
        }
        const float f = reg_at(x, v, 0);
        if (opt == "blur" || opt == "sblur" || opt == "tblur") o.blur = f;
        else if (opt == "width") o.swidth = o.twidth = f;
        else if (opt == "swidth") o.swidth = f;
        else if (opt == "twidth") o.twidth = f;
        else if (opt == "fill") o.fill = f;
        else if (opt == "__channel") o.first_channel = f >= 0 && f < 1024 ? static_cast<int>(f) : 1024;  // NaN or huge: past every channel
        else warn_once(x, "option " + opt, fmt::format("{}() ignores the unknown option \"{}\"", env ? "environment" : "texture", opt));
    }
    const float* u = services(x).u_wraps() ? deriv_global(x, 0) : nullptr;
    std::vector<int> lanes;
    std::vector<TextureLookup> at;
    auto add = [&](int i) {
        TextureLookup l;
        auto diff = [&](uint32_t reg, int c, float& dx, float& dy) {
            if (!reg_varying(x, reg)) return;
            Screen s = screen_diff(x, i, [&](int k) { return reg_at(x, reg, k, c); }, u);
            dx = s.dx;
            dy = s.dy;
        };
        if constexpr (K == MapKind::Texture) {
            const uint32_t s = arg_reg(x, in, 2), t = arg_reg(x, in, 3);
            l.s = reg_at(x, s, i);
            l.t = reg_at(x, t, i);
            diff(s, 0, l.dsdx, l.dsdy);
            diff(t, 0, l.dtdx, l.dtdy);
        } else if constexpr (K == MapKind::Texture4) {
            float c[8];
            for (int k = 0; k < 8; ++k) c[k] = reg_at(x, arg_reg(x, in, 2 + static_cast<uint32_t>(k)), i);
            l.s = 0.25f * (c[0] + c[2] + c[4] + c[6]);
            l.t = 0.25f * (c[1] + c[3] + c[5] + c[7]);
            l.dsdx = c[2] - c[0];
            l.dtdx = c[3] - c[1];
            l.dsdy = c[4] - c[0];
            l.dtdy = c[5] - c[1];
        } else if constexpr (K == MapKind::Environment) {
            const uint32_t r = arg_reg(x, in, 2);
            for (int c = 0; c < 3; ++c) {
                l.R[c] = reg_at(x, r, i, c);
                diff(r, c, l.dRdx[c], l.dRdy[c]);
            }
        } else {
            for (int c = 0; c < 3; ++c) {
                float r[4];
                for (int k = 0; k < 4; ++k) r[k] = reg_at(x, arg_reg(x, in, 2 + static_cast<uint32_t>(k)), i, c);
                l.R[c] = 0.25f * (r[0] + r[1] + r[2] + r[3]);
                l.dRdx[c] = r[1] - r[0];
                l.dRdy[c] = r[2] - r[0];
            }
        }
        lanes.push_back(i);
        at.push_back(l);
    };
    const bool varying = in.varying[0];
    if (varying) for_active(x, add);
    else add(0);
    std::vector<float> out(at.size() * Channels, o.fill);
    const TextureSource* src = services(x).textures();
    std::string error = "this host reads no texture files";
    bool ok = src && (env ? src->environment(file, o, Channels, static_cast<int>(at.size()), at.data(), out.data(), error)
                          : src->texture(file, o, Channels, static_cast<int>(at.size()), at.data(), out.data(), error));
    if (!ok) {
        std::fill(out.begin(), out.end(), o.fill);
        warn_once(x, "file " + file, fmt::format("cannot read {} '{}' ({}); using the fill value {}", env ? "environment map" : "texture",
                                                 file, error, o.fill));
    }
    float* d = in.p[0];
    for (size_t k = 0; k < lanes.size(); ++k) {
        const int i = varying ? lanes[k] : 0;
        for (int c = 0; c < Channels; ++c) d[varying ? c * N + i : c] = out[k * Channels + static_cast<size_t>(c)];
    }
}

// shadow(name, P, ...) and shadow(name, P1, P2, P3, P4, ...): the fraction of the light blocked
// at P (RI 3.2 15.8). An empty name means no map: unshadowed, 0. "raytrace" asks the host to cast
// a ray toward the light, which in a light's illuminate body sits at Ps - L and in a solar body
// infinitely far along -L (the __lightform the compiler puts at the top of each says which); the
// host's shadow maps are filtered over P's footprint. A map that cannot be read gives one warning
// (per file and shader line) and 0.
template <bool Four> void k_shadow(Exec& x, const PInstr& in) {
    constexpr uint32_t fixed = Four ? 6 : 3;
    const std::string& file = string_reg(x, arg_reg(x, in, 1));
    float* d = in.p[0];
    const bool varying = in.varying[0];
    if (file.empty()) {
        if (varying) for_active(x, [&](int i) { d[i] = 0.0f; });
        else d[0] = 0.0f;
        return;
    }
    ShadowOptions o;
    for (uint32_t k = fixed; k + 1 < in.nargs; k += 2) {
        const std::string& opt = string_reg(x, arg_reg(x, in, k));
        const float f = reg_at(x, arg_reg(x, in, k + 1), 0);
        if (opt == "blur") o.blur = f;
        else if (opt == "samples") o.samples = f;
        else if (opt == "bias") o.bias = f >= 0 ? f : __builtin_nanf("");  // negative: the host's default
        else if (opt == "width") o.swidth = o.twidth = f;
        else if (opt == "swidth") o.swidth = f;
        else if (opt == "twidth") o.twidth = f;
        else warn_once(x, "option " + opt, fmt::format("shadow() ignores the unknown option \"{}\"", opt));
    }
    // Where the light is: only a light shader inside illuminate or solar knows.
    bool Lv = false, Pv = false;
    const float* L = program(x).kind == bc::ShaderKind::Light && x.light_form >= 0 ? global_data(x, "L", Lv) : nullptr;
    const float* Ps = L && x.light_form == 0 ? global_data(x, "Ps", Pv) : nullptr;
    std::vector<ShadowLookup> at;
    std::vector<int> lanes;
    auto add = [&](int i) {
        ShadowLookup l;
        if constexpr (Four) {
            for (int c = 0; c < 3; ++c) {
                float q[4];
                for (int k = 0; k < 4; ++k) q[k] = reg_at(x, arg_reg(x, in, 2 + static_cast<uint32_t>(k)), i, c);
                l.P[c] = 0.25f * (q[0] + q[1] + q[2] + q[3]);
                l.dPdx[c] = q[1] - q[0];
                l.dPdy[c] = q[2] - q[0];
            }
        } else {
            const uint32_t p = arg_reg(x, in, 2);
            for (int c = 0; c < 3; ++c) l.P[c] = reg_at(x, p, i, c);
            if (reg_varying(x, p)) {
                // The footprint: of the one-sided differences to the running neighbours along
                // each axis, the shorter, so that a neighbour across a silhouette (a point on the
                // other object, far behind) does not widen the filter over the whole map.
                auto side = [&](int k, float* d, float& best) {
                    float v[3], len = 0;
                    for (int c = 0; c < 3; ++c) {
                        v[c] = k > i ? reg_at(x, p, k, c) - l.P[c] : l.P[c] - reg_at(x, p, k, c);
                        len += v[c] * v[c];
                    }
                    if (len < best) {
                        best = len;
                        std::copy(v, v + 3, d);
                    }
                };
                const int w = x.width, col = i % w, row = i / w;
                float bx = __builtin_inff(), by = __builtin_inff();
                if (col + 1 < w && x.mask[i + 1]) side(i + 1, l.dPdx, bx);
                if (col > 0 && x.mask[i - 1]) side(i - 1, l.dPdx, bx);
                if (row + 1 < x.height && i + w < x.n && x.mask[i + w]) side(i + w, l.dPdy, by);
                if (row > 0 && x.mask[i - w]) side(i - w, l.dPdy, by);
            }
        }
        if (L) {
            l.has_light = true;
            l.light_at_infinity = x.light_form == 1;
            for (int c = 0; c < 3; ++c) {
                float lc = L[Lv ? c * N + i : c];
                l.light[c] = l.light_at_infinity ? -lc : (Ps ? Ps[Pv ? c * N + i : c] : 0.0f) - lc;
            }
        }
        lanes.push_back(i);
        at.push_back(l);
    };
    if (varying) for_active(x, add);
    else add(0);
    std::vector<float> out(at.size(), 0.0f);
    std::string error;
    if (!services(x).shadow(file, o, static_cast<int>(at.size()), at.data(), out.data(), error)) {
        std::fill(out.begin(), out.end(), 0.0f);
        warn_once(x, "file " + file, fmt::format("cannot read shadow map '{}' ({}); the light is unshadowed", file, error));
    }
    for (size_t k = 0; k < lanes.size(); ++k) d[varying ? lanes[k] : 0] = out[k];
}

// __lightform(solar): entering an illuminate (0) or solar (1) body.
void k_lightform(Exec& x, const PInstr& in) { x.light_form = reg_at(x, arg_reg(x, in, 0), 0) != 0 ? 1 : 0; }

// occlusion(P, N[, samples], ...) and indirectdiffuse(P, N[, samples], ...): the host casts the
// rays. Options "samples", "maxdist", "coneangle"; N is normalised here.
template <bool Indirect, bool CountArg> void k_occlusion(Exec& x, const PInstr& in) {
    constexpr uint32_t fixed = CountArg ? 4 : 3;
    OcclusionOptions o;
    auto count = [](float f) { return f >= 1 ? (f < 4096 ? static_cast<int>(f) : 4096) : 1; };
    if constexpr (CountArg) o.samples = count(reg_at(x, arg_reg(x, in, 3), 0));
    for (uint32_t k = fixed; k + 1 < in.nargs; k += 2) {
        const std::string& opt = string_reg(x, arg_reg(x, in, k));
        const uint32_t v = arg_reg(x, in, k + 1);
        if (program(x).regs[v].kind == bc::RegKind::String) {
            // PRMan's string options ("distribution", "subset", ...): the defaults are the only ones here.
            warn_once(x, "option " + opt, fmt::format("{}() ignores the option \"{}\"", Indirect ? "indirectdiffuse" : "occlusion", opt));
            continue;
        }
        const float f = reg_at(x, v, 0);
        if (opt == "samples") o.samples = count(f);
        else if (opt == "maxdist") o.maxdist = f > 0 ? f : __builtin_inff();
        else if (opt == "coneangle") o.coneangle = f > 0 ? std::min(f, 1.57079633f) : 0.0f;
        else warn_once(x, "option " + opt, fmt::format("{}() ignores the unknown option \"{}\"", Indirect ? "indirectdiffuse" : "occlusion", opt));
    }
    const uint32_t p = arg_reg(x, in, 1), nr = arg_reg(x, in, 2);
    std::vector<int> lanes;
    std::vector<float> P, Nn;
    auto add = [&](int i) {
        rsl::Vec3 n(reg_at(x, nr, i, 0), reg_at(x, nr, i, 1), reg_at(x, nr, i, 2));
        n = rsl::normalize(n);
        for (int c = 0; c < 3; ++c) {
            P.push_back(reg_at(x, p, i, c));
            Nn.push_back(n[c]);
        }
        lanes.push_back(i);
    };
    const bool varying = in.varying[0];
    if (varying) for_active(x, add);
    else add(0);
    const int n = static_cast<int>(lanes.size());
    std::vector<float> occ(static_cast<size_t>(n)), light(Indirect ? 3 * static_cast<size_t>(n) : 0);
    services(x).occlusion(o, n, P.data(), Nn.data(), occ.data(), Indirect ? light.data() : nullptr);
    float* d = in.p[0];
    for (int k = 0; k < n; ++k) {
        const int i = varying ? lanes[static_cast<size_t>(k)] : 0;
        if constexpr (Indirect) {
            for (int c = 0; c < 3; ++c) d[varying ? c * N + i : c] = light[static_cast<size_t>(3 * k + c)];
        } else {
            d[i] = occ[static_cast<size_t>(k)];
        }
    }
}

// textureinfo(file, name, output): what the host's texture source says about the map (RI 3.2
// 15.7), with message passing's rule: 1 and the value when its type is the output's, else 0.
// Asking is not an error, so a file that cannot be read gives 0 and no warning.
void k_textureinfo(Exec& x, const PInstr& in) {
    const TextureSource* src = services(x).textures();
    TextureInfo info;
    bool found = src && src->info(str_arg(x, in, 1), str_arg(x, in, 2), info);
    NamedValue v;
    v.kind = info.kind;
    if (info.kind == RegKind::String) {
        v.text = &info.text;
    } else {
        const size_t per = static_cast<size_t>(bc::components(info.kind));
        v.length = static_cast<uint32_t>(info.numbers.size() / per);
        v.data = info.numbers.data();
        found = found && v.length > 0 && info.numbers.size() % per == 0;
    }
    answer(x, in, 3, found, v);
}

// --- the registry ----------------------------------------------------------------------------------

Kernel fixed(Kernel k) { return k; }

// The noise family's rows: 8 argument shapes (float or triple result; x, (s, t), P, (P, time)) per
// name. Fixed < 0 follows the variant the VM was prepared with; else it names one.
using Table = std::unordered_map<std::string, Selector>;

template <int D, bool Signed, bool Periodic, bool Triple, int Fixed> Kernel select_noise(const PInstr& in, const SelectContext& c) {
    return noise_kernel<D, Signed, Periodic, Triple>(Fixed < 0 ? c.noise : static_cast<noise::Variant>(Fixed), in);
}
template <int D, bool Triple> Kernel select_cell(const PInstr& in, const SelectContext&) {
    if (in.varying[0]) return &k_noise_simd<simd::NoiseKind::Cell, D, false, false, Triple>;
    return lattice_kernel<&rsl_cell<D>, D, false, Triple>(in);
}

template <int D, bool Signed, bool Periodic, int Fixed> void add_noise_dim(Table& t, const std::string& name, const char* args) {
    t[name + " f" + args] = &select_noise<D, Signed, Periodic, false, Fixed>;
    t[name + " t" + args] = &select_noise<D, Signed, Periodic, true, Fixed>;
}
template <bool Signed, bool Periodic, int Fixed> void add_noise_rows(Table& t, const std::string& name) {
    add_noise_dim<1, Signed, Periodic, Fixed>(t, name, Periodic ? "(f,f)" : "(f)");
    add_noise_dim<2, Signed, Periodic, Fixed>(t, name, Periodic ? "(f,f,f,f)" : "(f,f)");
    add_noise_dim<3, Signed, Periodic, Fixed>(t, name, Periodic ? "(p,p)" : "(p)");
    add_noise_dim<4, Signed, Periodic, Fixed>(t, name, Periodic ? "(p,f,p,f)" : "(p,f)");
}
void add_noise_family(Table& t) {
    add_noise_rows<false, false, -1>(t, "noise");
    add_noise_rows<true, false, -1>(t, "snoise");
    add_noise_rows<false, true, -1>(t, "pnoise");
    add_noise_rows<false, false, static_cast<int>(noise::Variant::Gradient)>(t, "gradientnoise");
    add_noise_rows<false, false, static_cast<int>(noise::Variant::Value)>(t, "valuenoise");
    add_noise_rows<false, false, static_cast<int>(noise::Variant::Improved)>(t, "improvednoise");
    add_noise_rows<false, false, static_cast<int>(noise::Variant::Simplex)>(t, "simplexnoise");
    t["cellnoise f(f)"] = &select_cell<1, false>;
    t["cellnoise t(f)"] = &select_cell<1, true>;
    t["cellnoise f(f,f)"] = &select_cell<2, false>;
    t["cellnoise t(f,f)"] = &select_cell<2, true>;
    t["cellnoise f(p)"] = &select_cell<3, false>;
    t["cellnoise t(p)"] = &select_cell<3, true>;
    t["cellnoise f(p,f)"] = &select_cell<4, false>;
    t["cellnoise t(p,f)"] = &select_cell<4, true>;
}

const Table& registry() {
    static const Table table = [] {
    Table table = {
        {"radians f(f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::radians>(in); }},
        {"degrees f(f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::degrees>(in); }},
        {"sin f(f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::sin>(in); }},
        {"asin f(f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::asin>(in); }},
        {"cos f(f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::cos>(in); }},
        {"acos f(f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::acos>(in); }},
        {"tan f(f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::tan>(in); }},
        {"atan f(f)", [](const PInstr& in, const SelectContext&) { return lanes<&atan1>(in); }},
        {"atan f(f,f)", [](const PInstr& in, const SelectContext&) { return lanes<&atan2>(in); }},
        {"pow f(f,f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::pow>(in); }},
        {"exp f(f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::exp>(in); }},
        {"sqrt f(f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::sqrt>(in); }},
        {"inversesqrt f(f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::inversesqrt>(in); }},
        {"log f(f)", [](const PInstr& in, const SelectContext&) { return lanes<&log1>(in); }},
        {"log f(f,f)", [](const PInstr& in, const SelectContext&) { return lanes<&log2>(in); }},
        {"mod f(f,f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::mod>(in); }},
        {"abs f(f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::abs>(in); }},
        {"sign f(f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::sign>(in); }},
        {"floor f(f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::floor>(in); }},
        {"ceil f(f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::ceil>(in); }},
        {"round f(f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::round>(in); }},
        {"min g(g,g)", [](const PInstr& in, const SelectContext& p) { return kind_at(in, p, 0) == RegKind::Float ? lanes<&min_f>(in) : lanes<&min_t>(in); }},
        {"max g(g,g)", [](const PInstr& in, const SelectContext& p) { return kind_at(in, p, 0) == RegKind::Float ? lanes<&max_f>(in) : lanes<&max_t>(in); }},
        {"min g(g,g,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_minmax_n<false>); }},
        {"max g(g,g,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_minmax_n<true>); }},
        {"clamp g(g,g,g)", [](const PInstr& in, const SelectContext& p) { return kind_at(in, p, 0) == RegKind::Float ? lanes<&clamp_f>(in) : lanes<&clamp_t>(in); }},
        {"mix g(g,g,f)", [](const PInstr& in, const SelectContext& p) { return kind_at(in, p, 0) == RegKind::Float ? lanes<&mix_f>(in) : lanes<&mix_t>(in); }},
        {"step f(f,f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::step>(in); }},
        {"smoothstep f(f,f,f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::smoothstep>(in); }},
        {"spline g(f,g,g,g,g,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_spline<false, false>); }},
        {"spline g(s,f,g,g,g,g,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_spline<true, false>); }},
        {"spline f(f,f[])", [](const PInstr&, const SelectContext&) { return fixed(&k_spline<false, true>); }},
        {"spline f(s,f,f[])", [](const PInstr&, const SelectContext&) { return fixed(&k_spline<true, true>); }},
        {"spline t(f,t[])", [](const PInstr&, const SelectContext&) { return fixed(&k_spline<false, true>); }},
        {"spline t(s,f,t[])", [](const PInstr&, const SelectContext&) { return fixed(&k_spline<true, true>); }},
        {"Du g(g)", [](const PInstr&, const SelectContext&) { return fixed(&k_deriv<DerivKind::Du>); }},
        {"Dv g(g)", [](const PInstr&, const SelectContext&) { return fixed(&k_deriv<DerivKind::Dv>); }},
        {"Deriv g(g,f)", [](const PInstr&, const SelectContext&) { return fixed(&k_deriv<DerivKind::Deriv>); }},
        {"area f(p)", [](const PInstr&, const SelectContext&) { return fixed(&k_deriv<DerivKind::Area>); }},
        {"calculatenormal n(p)", [](const PInstr&, const SelectContext&) { return fixed(&k_deriv<DerivKind::CalcNormal>); }},
        {"filterstep f(f,f,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_filterstep<false>); }},
        {"filterstep f(f,f,f,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_filterstep<true>); }},
        {"random f()", [](const PInstr&, const SelectContext&) { return fixed(&k_random<1>); }},
        {"random t()", [](const PInstr&, const SelectContext&) { return fixed(&k_random<3>); }},
        {"length f(v)", [](const PInstr& in, const SelectContext&) { return lanes<&length_v>(in); }},
        {"normalize v(v)", [](const PInstr& in, const SelectContext&) { return lanes<&normalize_v>(in); }},
        {"distance f(p,p)", [](const PInstr& in, const SelectContext&) { return lanes<&distance_p>(in); }},
        {"ptlined f(p,p,p)", [](const PInstr& in, const SelectContext&) { return lanes<&ptlined_p>(in); }},
        {"rotate p(p,f,p,p)", [](const PInstr& in, const SelectContext&) { return lanes<&rotate_p>(in); }},
        {"faceforward v(v,v,v)", [](const PInstr& in, const SelectContext&) { return lanes<&faceforward3>(in); }},
        {"reflect v(v,n)", [](const PInstr& in, const SelectContext&) { return lanes<&reflect_v>(in); }},
        {"refract v(v,n,f)", [](const PInstr& in, const SelectContext&) { return lanes<&refract_v>(in); }},
        {"fresnel x(v,n,f,&f,&f)", [](const PInstr&, const SelectContext&) { return fixed(&k_fresnel<false>); }},
        {"fresnel x(v,n,f,&f,&f,&v,&v)", [](const PInstr&, const SelectContext&) { return fixed(&k_fresnel<true>); }},
        {"transform p(s,p)", [](const PInstr&, const SelectContext&) { return fixed(&k_transform<XformKind::Point, 1>); }},
        {"transform p(s,s,p)", [](const PInstr&, const SelectContext&) { return fixed(&k_transform<XformKind::Point, 2>); }},
        {"transform p(m,p)", [](const PInstr& in, const SelectContext&) { return lanes<&transform_mp>(in); }},
        {"transform p(s,m,p)", [](const PInstr&, const SelectContext&) { return fixed(&k_transform<XformKind::Point, 3>); }},
        {"vtransform v(s,v)", [](const PInstr&, const SelectContext&) { return fixed(&k_transform<XformKind::Vector, 1>); }},
        {"vtransform v(s,s,v)", [](const PInstr&, const SelectContext&) { return fixed(&k_transform<XformKind::Vector, 2>); }},
        {"vtransform v(m,v)", [](const PInstr& in, const SelectContext&) { return lanes<&transform_mv>(in); }},
        {"vtransform v(s,m,v)", [](const PInstr&, const SelectContext&) { return fixed(&k_transform<XformKind::Vector, 3>); }},
        {"ntransform n(s,n)", [](const PInstr&, const SelectContext&) { return fixed(&k_transform<XformKind::Normal, 1>); }},
        {"ntransform n(s,s,n)", [](const PInstr&, const SelectContext&) { return fixed(&k_transform<XformKind::Normal, 2>); }},
        {"ntransform n(m,n)", [](const PInstr& in, const SelectContext&) { return lanes<&transform_mn>(in); }},
        {"ntransform n(s,m,n)", [](const PInstr&, const SelectContext&) { return fixed(&k_transform<XformKind::Normal, 3>); }},
        {"ctransform c(s,c)", [](const PInstr&, const SelectContext&) { return fixed(&k_ctransform<1>); }},
        {"ctransform c(s,s,c)", [](const PInstr&, const SelectContext&) { return fixed(&k_ctransform<2>); }},
{"atmosphere f(s,&f)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::None>); }},
        {"atmosphere f(s,&c)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::None>); }},
        {"atmosphere f(s,&p)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::None>); }},
        {"atmosphere f(s,&v)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::None>); }},
        {"atmosphere f(s,&n)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::None>); }},
        {"atmosphere f(s,&s)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::None>); }},
        {"atmosphere f(s,&m)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::None>); }},
        {"displacement f(s,&f)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Displacement>); }},
        {"displacement f(s,&c)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Displacement>); }},
        {"displacement f(s,&p)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Displacement>); }},
        {"displacement f(s,&v)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Displacement>); }},
        {"displacement f(s,&n)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Displacement>); }},
        {"displacement f(s,&s)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Displacement>); }},
        {"displacement f(s,&m)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Displacement>); }},
        {"incident f(s,&f)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::None>); }},
        {"incident f(s,&c)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::None>); }},
        {"incident f(s,&p)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::None>); }},
        {"incident f(s,&v)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::None>); }},
        {"incident f(s,&n)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::None>); }},
        {"incident f(s,&s)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::None>); }},
        {"incident f(s,&m)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::None>); }},
        {"opposite f(s,&f)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::None>); }},
        {"opposite f(s,&c)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::None>); }},
        {"opposite f(s,&p)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::None>); }},
        {"opposite f(s,&v)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::None>); }},
        {"opposite f(s,&n)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::None>); }},
        {"opposite f(s,&s)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::None>); }},
        {"opposite f(s,&m)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::None>); }},
        {"lightsource f(s,&f)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Light>); }},
        {"lightsource f(s,&c)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Light>); }},
        {"lightsource f(s,&p)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Light>); }},
        {"lightsource f(s,&v)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Light>); }},
        {"lightsource f(s,&n)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Light>); }},
        {"lightsource f(s,&s)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Light>); }},
        {"lightsource f(s,&m)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Light>); }},
        {"surface f(s,&f)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Surface>); }},
        {"surface f(s,&c)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Surface>); }},
        {"surface f(s,&p)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Surface>); }},
        {"surface f(s,&v)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Surface>); }},
        {"surface f(s,&n)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Surface>); }},
        {"surface f(s,&s)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Surface>); }},
        {"surface f(s,&m)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Surface>); }},
        {"attribute f(s,&f)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Attribute>); }},
        {"attribute f(s,&f[])", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Attribute>); }},
        {"attribute f(s,&s)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Attribute>); }},
        {"attribute f(s,&c)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Attribute>); }},
        {"attribute f(s,&p)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Attribute>); }},
        {"attribute f(s,&v)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Attribute>); }},
        {"attribute f(s,&n)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Attribute>); }},
        {"attribute f(s,&m)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Attribute>); }},
        {"option f(s,&f)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Option>); }},
        {"option f(s,&f[])", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Option>); }},
        {"option f(s,&s)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Option>); }},
        {"option f(s,&c)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Option>); }},
        {"option f(s,&p)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Option>); }},
        {"option f(s,&v)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Option>); }},
        {"option f(s,&n)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Option>); }},
        {"option f(s,&m)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Option>); }},
        {"rendererinfo f(s,&f)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Renderer>); }},
        {"rendererinfo f(s,&f[])", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Renderer>); }},
        {"rendererinfo f(s,&s)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Renderer>); }},
        {"rendererinfo f(s,&c)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Renderer>); }},
        {"rendererinfo f(s,&p)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Renderer>); }},
        {"rendererinfo f(s,&v)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Renderer>); }},
        {"rendererinfo f(s,&n)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Renderer>); }},
        {"rendererinfo f(s,&m)", [](const PInstr&, const SelectContext&) { return fixed(&k_message<Source::Renderer>); }},
        {"depth f(p)", [](const PInstr&, const SelectContext&) { return fixed(&k_depth); }},
        {"trace c(p,v)", [](const PInstr&, const SelectContext&) { return fixed(&k_trace); }},
        {"trace c(p,p)", [](const PInstr&, const SelectContext&) { return fixed(&k_trace); }},
        {"texture f(s,f,f,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_map<MapKind::Texture, 1>); }},
        {"texture c(s,f,f,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_map<MapKind::Texture, 3>); }},
        {"texture f(s,f,f,f,f,f,f,f,f,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_map<MapKind::Texture4, 1>); }},
        {"texture c(s,f,f,f,f,f,f,f,f,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_map<MapKind::Texture4, 3>); }},
        {"environment f(s,v,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_map<MapKind::Environment, 1>); }},
        {"environment c(s,v,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_map<MapKind::Environment, 3>); }},
        {"environment f(s,v,v,v,v,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_map<MapKind::Environment4, 1>); }},
        {"environment c(s,v,v,v,v,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_map<MapKind::Environment4, 3>); }},
        {"shadow f(s,p,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_shadow<false>); }},
        {"shadow f(s,p,p,p,p,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_shadow<true>); }},
        {"__lightform x(f)", [](const PInstr&, const SelectContext&) { return fixed(&k_lightform); }},
        {"occlusion f(p,n,f,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_occlusion<false, true>); }},
        {"occlusion f(p,n,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_occlusion<false, false>); }},
        {"indirectdiffuse c(p,n,f,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_occlusion<true, true>); }},
        {"indirectdiffuse c(p,n,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_occlusion<true, false>); }},
        {"textureinfo f(s,s,&f)", [](const PInstr&, const SelectContext&) { return fixed(&k_textureinfo); }},
        {"textureinfo f(s,s,&f[])", [](const PInstr&, const SelectContext&) { return fixed(&k_textureinfo); }},
        {"textureinfo f(s,s,&s)", [](const PInstr&, const SelectContext&) { return fixed(&k_textureinfo); }},
        {"textureinfo f(s,s,&m)", [](const PInstr&, const SelectContext&) { return fixed(&k_textureinfo); }},
        {"__spacematrix m(s,s)", [](const PInstr&, const SelectContext&) { return fixed(&k_spacematrix); }},
        {"__uniformrandom f()", [](const PInstr&, const SelectContext&) { return fixed(&k_random<1>); }},
        {"__uniformrandom t()", [](const PInstr&, const SelectContext&) { return fixed(&k_random<3>); }},
        {"raylevel f()", [](const PInstr&, const SelectContext&) { return fixed(&k_camera_ray); }},
        {"isshadowray f()", [](const PInstr&, const SelectContext&) { return fixed(&k_camera_ray); }},
        {"pow c(c,f)", [](const PInstr& in, const SelectContext&) { return lanes<&pow_cf>(in); }},
        {"determinant f(m)", [](const PInstr& in, const SelectContext&) { return lanes<&determinant_m>(in); }},
        {"translate m(m,v)", [](const PInstr& in, const SelectContext&) { return lanes<&translate_m>(in); }},
        {"rotate m(m,f,v)", [](const PInstr& in, const SelectContext&) { return lanes<&rotate_m>(in); }},
        {"scale m(m,p)", [](const PInstr& in, const SelectContext&) { return lanes<&scale_m>(in); }},
        {"concat s(s,s,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_concat); }},
        {"printf x(s,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_printf); }},
        {"format s(s,...)", [](const PInstr&, const SelectContext&) { return fixed(&k_format); }},
        {"match f(s,s)", [](const PInstr&, const SelectContext&) { return fixed(&k_match); }},
        {"ambient c()", [](const PInstr&, const SelectContext&) { return fixed(&k_light<Integral::Ambient>); }},
        {"diffuse c(n)", [](const PInstr&, const SelectContext&) { return fixed(&k_light<Integral::Diffuse>); }},
        {"specular c(n,v,f)", [](const PInstr&, const SelectContext&) { return fixed(&k_light<Integral::Specular>); }},
        {"phong c(n,v,f)", [](const PInstr&, const SelectContext&) { return fixed(&k_light<Integral::Phong>); }},
        {"specularbrdf c(v,n,v,f)", [](const PInstr& in, const SelectContext&) { return lanes<&specularbrdf_v>(in); }},
        {"filterwidth f(f)", [](const PInstr&, const SelectContext&) { return fixed(&k_deriv<DerivKind::FilterWidth>); }},
        {"filterwidth f(p)", [](const PInstr&, const SelectContext&) { return fixed(&k_deriv<DerivKind::FilterWidthP>); }},
        {"filtercenter f(f)", [](const PInstr&, const SelectContext&) { return fixed(&k_deriv<DerivKind::FilterCenter>); }},
        {"pulse f(f,f,f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::pulse>(in); }},
        {"pulsetrain f(f,f,f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::pulsetrain>(in); }},
        {"filteredstep f(f,f,f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::filteredstep>(in); }},
        {"filteredpulse f(f,f,f,f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::filteredpulse>(in); }},
        {"filteredpulsetrain f(f,f,f,f)", [](const PInstr& in, const SelectContext&) { return lanes<&rsl::filteredpulsetrain>(in); }},
    };
    add_noise_family(table);
    return table;
    }();
    return table;
}

}  // namespace

Kernel select_builtin(uint32_t row, const PInstr& in, const SelectContext& c) {
    if (row >= kBuiltinRowCount) return nullptr;
    const BuiltinRow& r = kBuiltinRows[row];
    auto it = registry().find(std::string(r.name) + " " + r.signature);
    if (it == registry().end()) return select_bandlimit_builtin(std::string(r.name) + " " + r.signature, in);
    return it->second(in, c);
}

}  // namespace mortar::vmi
