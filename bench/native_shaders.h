// Native C++ versions of the shipped procedural shaders, written with the VM's own builtin library
// (runtime/rsl_math.h, noise.h, lighting.h): the yardstick for the VM's speed and its correctness.
#pragma once

#include "runtime/rsl_math.h"

namespace mortar::native {

using rsl::Vec3;

/// The lecture's brick pattern (shaders/brick.sl without lighting) at one point; the constants
/// are the shader's macros evaluated in float, as the compiler folds them.
inline Vec3 brick_pattern(float s, float t, Vec3 Cbrick = Vec3(0.5f, 0.15f, 0.14f),
                          Vec3 Cmortar = Vec3(0.5f, 0.5f, 0.5f)) {
    constexpr float kBrickWidth = 0.25f, kBrickHeight = 0.08f, kMortar = 0.01f;
    const float bmwidth = kBrickWidth + kMortar;
    const float bmheight = kBrickHeight + kMortar;
    const float mwf = rsl::safe_div(kMortar * 0.5f, bmwidth);
    const float mhf = rsl::safe_div(kMortar * 0.5f, bmheight);
    float ss = rsl::safe_div(s, bmwidth);
    float tt = rsl::safe_div(t, bmheight);
    if (rsl::mod(tt * 0.5f, 1.0f) > 0.5f) ss += 0.5f;
    float sbrick = rsl::floor(ss);
    float tbrick = rsl::floor(tt);
    ss -= sbrick;
    tt -= tbrick;
    float w = rsl::step(mwf, ss) - rsl::step(1.0f - mwf, ss);
    float h = rsl::step(mhf, tt) - rsl::step(1.0f - mhf, tt);
    return rsl::mix(Cmortar, Cbrick, w * h);
}

}  // namespace mortar::native

#include <algorithm>
#include <cmath>
#include <string_view>
#include <type_traits>

#include "runtime/lighting.h"
#include "runtime/noise.h"
#include "runtime/render/render.h"

namespace mortar::native {

// --- what every surface here shares ------------------------------------------------------------

/// Lane i of a varying triple in the VM's layout.
inline Vec3 lane3(const float* p, int i) { return Vec3(p[i], p[i + kGridSize], p[i + 2 * kGridSize]); }
inline void store3(float* p, int i, const Vec3& v) {
    p[i] = v.x;
    p[i + kGridSize] = v.y;
    p[i + 2 * kGridSize] = v.z;
}

/// The matrix transform(to, p) applies to a point in "current" space, found as the VM's transform
/// kernel finds it (current-to-current times the inverse of to-to-current).
inline rsl::Mat4 current_to(ShadingServices& services, std::string_view to) {
    float a[16], b[16];
    services.space_to_current("current", a);
    services.space_to_current(to, b);
    return rsl::mul(rsl::matrix_from_rsl(a), rsl::inverse(rsl::matrix_from_rsl(b)));
}

/// Os * Ct * (Ka * ambient() + Kd * diffuse(Nf)) with Os = 1, the ending of most shaders here.
inline Vec3 diffuse_lit(const std::vector<LightValues>& lights, int i, const Vec3& Ct, const Vec3& Nf, float Ka, float Kd) {
    Vec3 amb = light_integral<Integral::Ambient>(lights, i, Vec3(0.0f), Vec3(0.0f), 0.0f);
    Vec3 dif = light_integral<Integral::Diffuse>(lights, i, rsl::normalize(Nf), Vec3(0.0f), 0.0f);
    return (Vec3(1.0f) * Ct) * (amb * Ka + dif * Kd);
}

/// Writes Ci and Oi = Os = 1 at lane i.
inline void shade(render::NativeGrid& g, int i, const Vec3& Ci) {
    store3(g.Ci, i, Ci);
    store3(g.Oi, i, Vec3(1.0f));
}

// --- derivatives over the grid -------------------------------------------------------------------

/// Du, Dv and filter widths at the lanes of a grid, computed as the VM's kernels compute them
/// (runtime/kernels.cpp, "derivatives"): screen differences between neighbouring lanes (central
/// where both neighbours run, else one-sided, else none), turned into d/du and d/dv by the chain
/// rule through the differences of u and v, with u unwrapped across the sphere's seam. The values
/// differentiated are whole-grid arrays, so a shader computes them for every lane first.
class GridDerivatives {
public:
    explicit GridDerivatives(const render::NativeGrid& g)
        : m_g(g), m_wraps(g.services && g.services->u_wraps()) {}

    struct Screen {
        float dx = 0, dy = 0;
        bool hx = false, hy = false;
    };
    /// How u and v change across the grid at one lane (the Jacobian the chain rule inverts).
    struct Chain {
        Screen su, sv;
        float det = 0;
        bool ok = false;
    };

    Chain chain(int i) const {
        Chain c;
        if (!m_g.u || !m_g.v) return c;
        c.su = screen(i, m_g.u, m_wraps);
        c.sv = screen(i, m_g.v, false);
        c.det = c.su.dx * c.sv.dy - c.su.dy * c.sv.dx;
        c.ok = true;
        return c;
    }

    /// d/du and d/dv at lane i of the varying float whose lanes are p[0..n).
    void param(const Chain& c, int i, const float* p, float& ddu, float& ddv) const {
        ddu = ddv = 0;
        if (!c.ok) return;
        Screen sf = screen(i, p, false);
        if (std::fabs(c.det) > 1e-20f) {
            ddu = rsl::safe_div(sf.dx * c.sv.dy - sf.dy * c.sv.dx, c.det);
            ddv = rsl::safe_div(sf.dy * c.su.dx - sf.dx * c.su.dy, c.det);
            return;
        }
        // The VM's one-direction rule (kernels.cpp, param_derivs): each axis serves the parameter
        // that changes more along it.
        const bool x_u = c.su.hx && c.su.dx != 0 && std::fabs(c.su.dx) >= std::fabs(c.sv.dx);
        const bool y_v = c.sv.hy && c.sv.dy != 0 && std::fabs(c.sv.dy) >= std::fabs(c.su.dy);
        if (x_u) ddu = rsl::safe_div(sf.dx, c.su.dx);
        else if (c.su.hy && c.su.dy != 0 && !y_v) ddu = rsl::safe_div(sf.dy, c.su.dy);
        if (y_v) ddv = rsl::safe_div(sf.dy, c.sv.dy);
        else if (c.sv.hx && c.sv.dx != 0 && !x_u) ddv = rsl::safe_div(sf.dx, c.sv.dx);
    }

    /// filterwidth(p) at lane i: with the renderer's footprint, the length of p's change across it
    /// along the image's two axes; without, |Du(p) du| + |Dv(p) dv|.
    float width(const Chain& c, int i, const float* p) const {
        float fu, fv;
        param(c, i, p, fu, fv);
        if (const Footprint* f = footprint())
            return rsl::length(Vec3(fu * f->ux[i] + fv * f->vx[i], fu * f->uy[i] + fv * f->vy[i], 0.0f));
        return std::fabs(fu * (m_g.du ? m_g.du[i] : 0.0f)) + std::fabs(fv * (m_g.dv ? m_g.dv[i] : 0.0f));
    }

    /// filtercenter(p) at lane i: p moved along its derivatives to the centre of the sample's cell.
    float center(const Chain& c, int i, const float* p) const {
        float fu, fv;
        param(c, i, p, fu, fv);
        const Footprint* f = footprint();
        if (!f || !f->cx || !f->cy) return p[i];
        return p[i] + (fu * f->ux[i] + fv * f->vx[i]) * f->cx[i] + (fu * f->uy[i] + fv * f->vy[i]) * f->cy[i];
    }

    /// filterwidth of the varying point p (component-major, kGridSize lanes) at lane i: the square
    /// root of the area it sweeps over the footprint (without one, over a grid step,
    /// sqrt(|Du(p) du x Dv(p) dv|)).
    float point_width(const Chain& c, int i, const float* p) const {
        Vec3 pu, pv;
        for (int k = 0; k < 3; ++k) param(c, i, p + k * kGridSize, pu[k], pv[k]);
        if (const Footprint* f = footprint())
            return rsl::sqrt(rsl::length(rsl::cross(pu * f->ux[i] + pv * f->vx[i], pu * f->uy[i] + pv * f->vy[i])));
        float dui = m_g.du ? m_g.du[i] : 0.0f, dvi = m_g.dv ? m_g.dv[i] : 0.0f;
        return rsl::sqrt(rsl::length(rsl::cross(pu * dui, pv * dvi)));
    }

private:
    const Footprint* footprint() const {
        const Footprint* f = m_g.services ? m_g.services->footprint() : nullptr;
        return f && f->ux && f->vx && f->uy && f->vy ? f : nullptr;
    }

    Screen screen(int i, const float* p, bool wraps) const {
        auto unwrap = [wraps](float d) { return !wraps ? d : d > 0.5f ? d - 1.0f : d < -0.5f ? d + 1.0f : d; };
        const uint8_t* mask = m_g.mask;
        int w = m_g.width, col = i % w, row = i / w;
        bool right = col + 1 < w && mask[i + 1], left = col > 0 && mask[i - 1];
        bool down = row + 1 < m_g.height && i + w < m_g.n && mask[i + w], up = row > 0 && mask[i - w];
        Screen s;
        if (right && left) s.dx = unwrap(p[i + 1] - p[i - 1]) * 0.5f;
        else if (right) s.dx = unwrap(p[i + 1] - p[i]);
        else if (left) s.dx = unwrap(p[i] - p[i - 1]);
        if (down && up) s.dy = unwrap(p[i + w] - p[i - w]) * 0.5f;
        else if (down) s.dy = unwrap(p[i + w] - p[i]);
        else if (up) s.dy = unwrap(p[i] - p[i - w]);
        s.hx = right || left;
        s.hy = down || up;
        return s;
    }

    const render::NativeGrid& m_g;
    bool m_wraps;
};

// --- brick ---------------------------------------------------------------------------------------

/// The whole of shaders/brick.sl, lighting included, over one grid of the renderer.
inline void brick_surface(render::NativeGrid& g, float Ka = 1.0f, float Kd = 1.0f) {
    const std::vector<LightValues>& lights = g.lights();
    for (int i = 0; i < g.n; ++i) {
        if (!g.mask[i]) continue;
        Vec3 Nf = rsl::normalize(rsl::faceforward(lane3(g.N, i), lane3(g.I, i), lane3(g.Ng, i)));
        shade(g, i, diffuse_lit(lights, i, brick_pattern(g.s[i], g.t[i]), Nf, Ka, Kd));
    }
}

/// shaders/brick_aa.sl: the brick pattern filtered over each sample's footprint with the pixel
/// filter's shape (a box, or a gaussian with option("PixelFilter") "gaussian").
inline void brick_aa_surface(render::NativeGrid& g, float Ka = 1.0f, float Kd = 1.0f, Vec3 Cbrick = Vec3(0.5f, 0.15f, 0.14f),
                             Vec3 Cmortar = Vec3(0.5f, 0.5f, 0.5f)) {
    constexpr float kBrickWidth = 0.25f, kBrickHeight = 0.08f, kMortar = 0.01f;
    const float bmwidth = kBrickWidth + kMortar, bmheight = kBrickHeight + kMortar;
    const float mwf = rsl::safe_div(kMortar * 0.5f, bmwidth), mhf = rsl::safe_div(kMortar * 0.5f, bmheight);
    bool gaussian = false;
    if (g.services) {
        NamedValue v;
        gaussian = g.services->info("option", "PixelFilter", v) && v.kind == bc::RegKind::String && v.text && *v.text == "gaussian";
    }
    const rsl::StepFilter filter = gaussian ? rsl::StepFilter::Gaussian : rsl::StepFilter::Box;
    // The shader's brickrow, brickintegral and brickfiltered, operation for operation.
    auto row = [&](float lo, float hi, float m) {
        float r = 0.0f;
        for (float k = -2.0f; k <= 2.0f; k += 1.0f)
            r += rsl::filtered_step(filter, k + m, lo, hi) - rsl::filtered_step(filter, k + 1.0f - m, lo, hi);
        return r;
    };
    auto integral = [](float x, float m) {
        return rsl::floor(x) * (1.0f - 2.0f * m) + rsl::max(0.0f, x - rsl::floor(x) - m) - rsl::max(0.0f, x - rsl::floor(x) - (1.0f - m));
    };
    auto filtered = [&](float x, float w, float m) {
        float r;
        if (gaussian) {
            float sigma = w * 0.288675135f;
            r = sigma < 0.6f ? row(x - 2.0f * sigma, x + 2.0f * sigma, m) : 1.0f - 2.0f * m;
        } else {
            r = w < 2.0f ? rsl::filteredpulse(m - 1.0f, -m, x, w) + rsl::filteredpulse(m, 1.0f - m, x, w) +
                               rsl::filteredpulse(1.0f + m, 2.0f - m, x, w)
                         : rsl::safe_div(integral(x + 0.5f * w, m) - integral(x - 0.5f * w, m), w);
        }
        return rsl::clamp(r, 0.0f, 1.0f);
    };
    float ss[kGridSize], tt[kGridSize];
    for (int i = 0; i < g.n; ++i) {
        if (!g.mask[i]) continue;
        ss[i] = rsl::safe_div(g.s[i], bmwidth);
        tt[i] = rsl::safe_div(g.t[i], bmheight);
    }
    const std::vector<LightValues>& lights = g.lights();
    GridDerivatives d(g);
    for (int i = 0; i < g.n; ++i) {
        if (!g.mask[i]) continue;
        GridDerivatives::Chain c = d.chain(i);
        float swidth = d.width(c, i, ss);
        float twidth = d.width(c, i, tt);
        float sx = d.center(c, i, ss), tx = d.center(c, i, tt);
        if (rsl::mod(tx * 0.5f, 1.0f) > 0.5f) sx += 0.5f;
        float w = filtered(sx - rsl::floor(sx), swidth, mwf);
        float h = filtered(tx - rsl::floor(tx), twidth, mhf);
        Vec3 Ct = rsl::mix(Cmortar, Cbrick, w * h);
        Vec3 Nf = rsl::faceforward(rsl::normalize(lane3(g.N, i)), lane3(g.I, i), lane3(g.Ng, i));
        shade(g, i, diffuse_lit(lights, i, Ct, Nf, Ka, Kd));
    }
}

// --- the woods -----------------------------------------------------------------------------------

/// The parameters the four wood shaders share, with their defaults; wood_noise's differ
/// (wood_noise_params).
struct WoodParams {
    float Ka = 1.0f, Kd = 0.8f, ringwidth = 0.1f;
    float c = 0.03f, k = 7.0f, m = 4.0f, freq = 4.0f;
    Vec3 lightwood = Vec3(0.69f, 0.44f, 0.25f), darkwood = Vec3(0.35f, 0.22f, 0.08f);
};

inline WoodParams wood_noise_params() {
    WoodParams p;
    p.c = 0.08f;
    p.freq = 3.0f;
    return p;
}

enum class Wood { Plain, Trig, Z, Noise };

/// The signed noise the shaders build from noise(): their macro snoise(p) = 2 * noise(p) - 1, with
/// RSL's noise() the [0, 1] form of variant V. In float exactly as the VM's kernel evaluates it;
/// in double with the library's double overloads.
template <noise::Variant V> inline float shader_snoise(float x, float y, float z) {
    const float p[3] = {x, y, z};
    return 2.0f * noise::to_unit(noise::evaluate<V, 3>(p)) - 1.0f;
}
template <noise::Variant V> inline double shader_snoise(double x, double y, double z) {
    const double p[3] = {x, y, z};
    double s = noise::evaluate<V, 3>(p);
    return 2.0 * std::min(std::max(0.5 + 0.5 * s, 0.0), 1.0) - 1.0;
}

/// shaders/wood.sl, wood_trig.sl, wood_z.sl or wood_noise.sl (with noise variant V, its pattern in
/// precision T) over one grid.
template <Wood K, noise::Variant V = noise::Variant::Gradient, class T = float>
inline void wood_surface(render::NativeGrid& g, const WoodParams& p) {
    const rsl::Mat4 to_shader = current_to(*g.services, "shader");
    const std::vector<LightValues>& lights = g.lights();
    for (int i = 0; i < g.n; ++i) {
        if (!g.mask[i]) continue;
        Vec3 Pshad = rsl::transform_point(to_shader, lane3(g.P, i));
        float x = Pshad.x, y = Pshad.y, z = Pshad.z;
        float r;
        if constexpr (K == Wood::Plain) {
            r = rsl::sqrt(x * x + y * y);
        } else if constexpr (K == Wood::Noise) {
            if constexpr (std::is_same_v<T, float>) {
                Vec3 q = Pshad * p.freq;
                r = rsl::sqrt(x * x + y * y) + p.c * shader_snoise<V>(q.x, q.y, q.z);
            } else {
                double f = p.freq;
                double dx = x, dy = y, dz = z;
                r = static_cast<float>(std::sqrt(dx * dx + dy * dy) + p.c * shader_snoise<V>(dx * f, dy * f, dz * f));
            }
        } else {
            float rho = rsl::sqrt(x * x + y * y);
            float alpha = rsl::acos(rsl::safe_div(x, rho));
            float angle = p.k * alpha;
            if constexpr (K == Wood::Z) angle = angle + p.m * z;
            r = rho + p.c * rsl::cos(angle);
        }
        float rings = rsl::safe_div(r, p.ringwidth);
        Vec3 Ct = rings - rsl::floor(rings) <= 0.5f ? p.lightwood : p.darkwood;
        Vec3 Nf = rsl::faceforward(rsl::normalize(lane3(g.N, i)), lane3(g.I, i), lane3(g.Ng, i));
        shade(g, i, diffuse_lit(lights, i, Ct, Nf, p.Ka, p.Kd));
    }
}

// --- fractal sum and marble ----------------------------------------------------------------------

namespace detail {
inline float safe_div(float a, float b) { return rsl::safe_div(a, b); }
inline double safe_div(double a, double b) { return b == 0.0 ? 0.0 : a / b; }
inline float clamp(float x, float lo, float hi) { return rsl::clamp(x, lo, hi); }
inline double clamp(double x, double lo, double hi) { return std::min(std::max(x, lo), hi); }
}  // namespace detail

/// The sum over octaves f = fmin, 2 fmin, ... fmax of (1/f) snoise(f p), or of (1/f) |snoise(f p)|
/// (Abs: marble's turbulence), cut at what a footprint fw wide can show when clamp is set, the last
/// octave faded: fractal_sum() of shaders/fractalsum.sl and turbulence() of marble.sl.
template <bool Abs, noise::Variant V, class T>
inline T octave_sum(T px, T py, T pz, T fmin, T fmax, T fw, bool clamp) {
    T cutoff = T(2) * fmax;
    if (clamp) cutoff = std::min(cutoff, detail::safe_div(T(0.5), std::max(fw, T(1e-9))));
    T f = fmin, sum = 0;
    auto octave = [&](T f) {
        T n = shader_snoise<V>(px * f, py * f, pz * f);
        return Abs ? std::fabs(n) : n;
    };
    for (; f <= fmax && f < T(0.5) * cutoff; f *= T(2)) sum += detail::safe_div(octave(f), f);
    if (f <= fmax) sum += detail::safe_div(detail::clamp(detail::safe_div(T(2) * (cutoff - f), cutoff), T(0), T(1)) * octave(f), f);
    return sum;
}

struct FractalParams {
    float Ka = 1.0f, Kd = 0.8f, fmin = 1.0f, fmax = 64.0f, scale = 2.0f;
    bool clampoctaves = true;
};

struct MarbleParams {
    float Ka = 1.0f, Kd = 0.8f, Ks = 0.4f, roughness = 0.1f;
    float fmin = 1.0f, fmax = 128.0f, veinfreq = 3.0f, scale = 2.0f;
    bool clampoctaves = true;
    Vec3 stone = Vec3(0.85f, 0.83f, 0.78f), vein = Vec3(0.18f, 0.2f, 0.28f);
};

/// Pshad = transform("shader", P) * scale at every running lane (component-major), for
/// filterwidth(Pshad) to difference.
inline void shader_points(const render::NativeGrid& g, float scale, float* out) {
    const rsl::Mat4 to_shader = current_to(*g.services, "shader");
    for (int i = 0; i < g.n; ++i)
        if (g.mask[i]) store3(out, i, rsl::transform_point(to_shader, lane3(g.P, i)) * scale);
}

/// shaders/fractalsum.sl over one grid, its octave sum in precision T with noise variant V.
template <noise::Variant V, class T = float>
inline void fractalsum_surface(render::NativeGrid& g, const FractalParams& p) {
    float P[3 * kGridSize];
    shader_points(g, p.scale, P);
    const std::vector<LightValues>& lights = g.lights();
    GridDerivatives d(g);
    for (int i = 0; i < g.n; ++i) {
        if (!g.mask[i]) continue;
        float fw = d.point_width(d.chain(i), i, P);
        Vec3 q = lane3(P, i);
        float sum = static_cast<float>(octave_sum<false, V, T>(q.x, q.y, q.z, p.fmin, p.fmax, fw, p.clampoctaves));
        Vec3 Ct(0.5f + 0.5f * sum);
        Vec3 Nf = rsl::faceforward(rsl::normalize(lane3(g.N, i)), lane3(g.I, i), lane3(g.Ng, i));
        shade(g, i, diffuse_lit(lights, i, Ct, Nf, p.Ka, p.Kd));
    }
}

/// shaders/marble.sl over one grid, its turbulence and veins in precision T with noise variant V.
template <noise::Variant V, class T = float>
inline void marble_surface(render::NativeGrid& g, const MarbleParams& p) {
    float P[3 * kGridSize];
    shader_points(g, p.scale, P);
    const std::vector<LightValues>& lights = g.lights();
    GridDerivatives d(g);
    for (int i = 0; i < g.n; ++i) {
        if (!g.mask[i]) continue;
        float fw = d.point_width(d.chain(i), i, P);
        Vec3 q = lane3(P, i);
        T turb = octave_sum<true, V, T>(q.x, q.y, q.z, p.fmin, p.fmax, fw, p.clampoctaves);
        float grain;
        if constexpr (std::is_same_v<T, float>) {
            float veins = 0.5f + 0.5f * rsl::sin(p.veinfreq * (q.x + 4.0f * turb));
            grain = rsl::pow(veins, 0.4f);
        } else {
            double veins = 0.5 + 0.5 * std::sin(static_cast<double>(p.veinfreq) * (q.x + 4.0 * turb));
            grain = static_cast<float>(std::pow(std::max(veins, 0.0), 0.4));
        }
        Vec3 Ct = rsl::mix(p.vein, p.stone, grain);
        Vec3 Nf = rsl::faceforward(rsl::normalize(lane3(g.N, i)), lane3(g.I, i), lane3(g.Ng, i));
        Vec3 V_ = -rsl::normalize(lane3(g.I, i));
        Vec3 amb = light_integral<Integral::Ambient>(lights, i, Vec3(0.0f), Vec3(0.0f), 0.0f);
        Vec3 dif = light_integral<Integral::Diffuse>(lights, i, rsl::normalize(Nf), Vec3(0.0f), 0.0f);
        Vec3 spec = light_integral<Integral::Specular>(lights, i, rsl::normalize(Nf), rsl::normalize(V_), p.roughness);
        shade(g, i, Vec3(1.0f) * (Ct * (amb * p.Ka + dif * p.Kd) + spec * p.Ks));
    }
}

/// Calls fn(std::integral_constant<noise::Variant, V>{}) for the variant v, so a noise-using
/// surface picks its noise once per grid (as the VM picks its noise kernels once per program).
template <class Fn> inline void with_variant(noise::Variant v, Fn&& fn) {
    using noise::Variant;
    switch (v) {
    case Variant::Value: return fn(std::integral_constant<Variant, Variant::Value>{});
    case Variant::Improved: return fn(std::integral_constant<Variant, Variant::Improved>{});
    case Variant::Simplex: return fn(std::integral_constant<Variant, Variant::Simplex>{});
    case Variant::Gradient: break;
    }
    fn(std::integral_constant<Variant, Variant::Gradient>{});
}

/// The variant the renderer asks for (RenderOptions::noise).
inline noise::Variant variant_of(const render::NativeGrid& g) {
    return g.services ? g.services->noise_variant() : noise::Variant::Gradient;
}

/// How a native surface is evaluated beyond the shader's defaults.
struct NativeOptions {
    bool clampoctaves = true;  // fractalsum and marble's parameter of that name
    bool use_double = false;   // the noise patterns (wood_noise, fractalsum, marble) in double
};

/// The native version of the shipped shader `name` (brick, brick_aa, wood, wood_trig, wood_z,
/// wood_noise, fractalsum, marble) with its default parameters and the globals it reads (what the
/// compiler binds for the shader: GridDerivatives' u, v, du and dv where it takes filter widths),
/// or an empty one for any other name. The noise variant is the renderer's.
inline render::NativeSurface surface_for(std::string_view name, const NativeOptions& o = {}) {
    using G = render::NativeGrid;
    const std::vector<std::string> lit = {"N", "I", "Ng"};  // faceforward's
    const auto with = [&](std::vector<std::string> more) {
        more.insert(more.end(), lit.begin(), lit.end());
        return more;
    };
    if (name == "brick") return {[](G& g) { brick_surface(g); }, with({"s", "t"})};
    if (name == "brick_aa") return {[](G& g) { brick_aa_surface(g); }, with({"s", "t", "u", "v", "du", "dv"})};
    if (name == "wood") return {[](G& g) { wood_surface<Wood::Plain>(g, WoodParams{}); }, with({"P"})};
    if (name == "wood_trig") return {[](G& g) { wood_surface<Wood::Trig>(g, WoodParams{}); }, with({"P"})};
    if (name == "wood_z") return {[](G& g) { wood_surface<Wood::Z>(g, WoodParams{}); }, with({"P"})};
    if (name == "wood_noise") {
        WoodParams p = wood_noise_params();
        if (o.use_double)
            return {[p](G& g) { with_variant(variant_of(g), [&](auto v) { wood_surface<Wood::Noise, decltype(v)::value, double>(g, p); }); },
                    with({"P"})};
        return {[p](G& g) { with_variant(variant_of(g), [&](auto v) { wood_surface<Wood::Noise, decltype(v)::value, float>(g, p); }); },
                with({"P"})};
    }
    const std::vector<std::string> filtered = with({"P", "u", "v", "du", "dv"});  // filterwidth(Pshad)
    if (name == "fractalsum") {
        FractalParams p;
        p.clampoctaves = o.clampoctaves;
        if (o.use_double)
            return {[p](G& g) { with_variant(variant_of(g), [&](auto v) { fractalsum_surface<decltype(v)::value, double>(g, p); }); },
                    filtered};
        return {[p](G& g) { with_variant(variant_of(g), [&](auto v) { fractalsum_surface<decltype(v)::value, float>(g, p); }); },
                filtered};
    }
    if (name == "marble") {
        MarbleParams p;
        p.clampoctaves = o.clampoctaves;
        if (o.use_double)
            return {[p](G& g) { with_variant(variant_of(g), [&](auto v) { marble_surface<decltype(v)::value, double>(g, p); }); },
                    filtered};
        return {[p](G& g) { with_variant(variant_of(g), [&](auto v) { marble_surface<decltype(v)::value, float>(g, p); }); },
                filtered};
    }
    return {};
}

}  // namespace mortar::native
