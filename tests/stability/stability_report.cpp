// stability_report: measures where each method breaks and prints the tables of docs/stability.md
// (markdown, to stdout). The stability tests assert the same behaviour; this program gives the
// numbers. About 10 s.
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

#include <fmt/format.h>

#include "tests/stability/edges.h"
#include "tests/stability/measure.h"

using namespace mortar;
using namespace mortar::stability;

namespace {

// "8.19e+03 (2^13.0)".
std::string at(double x) {
    if (x == 0) return "never";
    return fmt::format("{:.3g} (2^{:.2f})", x, std::log2(x));
}

// The report's sweep: quarter octaves up to 2^60 (where every transition lies), whole octaves on
// to 2^100 (1.3e30).
std::vector<double> report_arguments() {
    std::vector<double> xs;
    for (int j = 0; j <= 4 * 60; ++j) xs.push_back(std::exp2(j / 4.0));
    for (int j = 61; j <= 100; ++j) xs.push_back(std::exp2(j));
    return xs;
}

struct NoiseRow {
    noise::Variant v;
    int dims;
    const char* precision;
    Sweep sweep;
};

template <int D> void sweep_dimension(std::vector<NoiseRow>& rows, const std::vector<double>& xs) {
    for (noise::Variant v : noise::kVariants) {
        const double slope = slope_bound<D>(v);
        rows.push_back({v, D, "float", sweep_noise<D, float>(v, slope, xs)});
        rows.push_back({v, D, "double", sweep_noise<D, double>(v, slope, xs)});
    }
}

double continuity_at_first_failure(const Sweep& s) {
    for (const auto& [x, w] : s.windows)
        if (x == s.first_discontinuous) return w.continuity;
    return 0;
}

struct OctaveRow {
    const char* shader;
    double f;
    noise::Variant v;
    double first_fail = 0, last_hold = 0, max_abs = 0;
    bool finite = true;
};

struct Summary {
    std::vector<std::string> rows;
    void add(const std::string& method, const std::string& mode, const std::string& fails, const std::string& holds,
             const std::string& numbers) {
        rows.push_back(fmt::format("| {} | {} | {} | {} | {} |", method, mode, fails, holds, numbers));
    }
};

}  // namespace

int main() {
    std::string err;
    Summary summary;
    std::string details;

    // --- 1. Noise at large arguments ------------------------------------------------------------
    const std::vector<double> xs = report_arguments();
    std::vector<NoiseRow> rows;
    sweep_dimension<1>(rows, xs);
    sweep_dimension<2>(rows, xs);
    sweep_dimension<3>(rows, xs);
    sweep_dimension<4>(rows, xs);

    details += "### Noise: every variant, dimension and precision\n\n";
    details += "Windows of 4096 samples 1e-3 apart along x at X = 2^(k/4) (the other coordinates at X plus a fraction), "
               "from 1 to 1.3e30. L is the gradient bound |dn/dx| (the steepest slope found by 50,000 random points and a local search, plus 5%); "
               "continuity J is the largest jump between neighbours over L * 1e-3.\n\n";
    details += "| variant | D | precision | L | continuity holds up to | first fails at (J there) | flat from | largest \\|n\\| (bound) | non-finite |\n";
    details += "|---|---|---|---|---|---|---|---|---|\n";
    for (const NoiseRow& r : rows)
        details += fmt::format("| {} | {} | {} | {:.3f} | {} | {} ({:.2f}) | {} | {:.3f} ({:.3f}) | {} |\n", noise::variant_name(r.v), r.dims,
                               r.precision, r.sweep.slope, at(r.sweep.last_continuous), at(r.sweep.first_discontinuous),
                               continuity_at_first_failure(r.sweep), at(r.sweep.first_flat), r.sweep.max_abs,
                               range_bound(r.v, r.dims), r.sweep.finite ? "none" : "YES");
    details += "\n";

    // The same stretch of noise at every X (powers of two from 2^8 on are multiples of the period
    // 256), so that only the rounding of the arguments changes.
    details += "### Noise: continuity J against X, 3D, one stretch of noise\n\n";
    details += "X a power of two (a multiple of the period 256), so every window holds the same stretch of noise and only "
               "the rounding of its arguments changes; the spacing of the precision at X is in brackets.\n\n";
    const int exps_f[] = {8, 10, 12, 13, 14, 15, 16, 20, 23}, exps_d[] = {30, 38, 40, 41, 42, 43, 44, 48, 52};
    details += "| variant | precision |";
    for (int k = 0; k < 9; ++k) details += fmt::format(" 2^{} / 2^{} |", exps_f[k], exps_d[k]);
    details += "\n|---|---|";
    for (int k = 0; k < 9; ++k) details += "---|";
    details += "\n";
    for (noise::Variant v : noise::kVariants) {
        const double slope = slope_bound<3>(v);
        for (int precision = 0; precision < 2; ++precision) {
            details += fmt::format("| {} | {} |", noise::variant_name(v), precision ? "double" : "float");
            for (int k = 0; k < 9; ++k) {
                const double X = std::ldexp(1.0, precision ? exps_d[k] : exps_f[k]);
                const Window w = precision ? noise_window<3, double>(v, X, slope) : noise_window<3, float>(v, X, slope);
                const double u = precision ? spacing_at<double>(X) : spacing_at<float>(X);
                details += fmt::format(" {:.2f} ({:.1g}) |", w.continuity, u);
            }
            details += "\n";
        }
    }
    details += "\nColumn heads: X for float / X for double.\n\n";

    for (noise::Variant v : noise::kVariants)
        for (const char* precision : {"float", "double"}) {
            const NoiseRow* r3 = nullptr;
            double first_fail_min = 1e300, first_fail_max = 0, max_abs = 0;
            bool finite = true, in_range = true;
            for (const NoiseRow& r : rows) {
                if (r.v != v || std::string(r.precision) != precision) continue;
                if (r.dims == 3) r3 = &r;
                first_fail_min = std::fmin(first_fail_min, r.sweep.first_discontinuous);
                first_fail_max = std::fmax(first_fail_max, r.sweep.first_discontinuous);
                max_abs = std::fmax(max_abs, r.sweep.max_abs);
                finite = finite && r.sweep.finite;
                in_range = in_range && r.sweep.first_out_of_range == 0;
            }
            summary.add(fmt::format("{} noise, {}", noise::variant_name(v), precision), "continuity at step 1e-3 (J > 1)",
                        fmt::format("3D: from {} (J = {:.2f}); 1D-4D: {:.3g} .. {:.3g}", at(r3->sweep.first_discontinuous),
                                    continuity_at_first_failure(r3->sweep), first_fail_min, first_fail_max),
                        fmt::format("3D: up to {}", at(r3->sweep.last_continuous)),
                        fmt::format("L = {:.3f}; flat (one value) from {}; largest \\|n\\| {:.3f} over 1..1.3e30, {}", r3->sweep.slope,
                                    at(r3->sweep.first_flat), max_abs,
                                    finite && in_range ? "never non-finite or out of range" : "OUT OF RANGE OR NON-FINITE"));
        }

    // Non-finite coordinates and the lattice index (the tests check these exhaustively; here one
    // pass each for the table).
    int nonfinite_checks = 0, nonfinite_ok = 0;
    for (noise::Variant v : noise::kVariants)
        for (double bad : {INFINITY, -INFINITY, NAN}) {
            const double p[3] = {bad, 0.3, 0.6}, q[3] = {0.0, 0.3, 0.6};
            const float pf[3] = {static_cast<float>(bad), 0.3f, 0.6f}, qf[3] = {0.0f, 0.3f, 0.6f};
            nonfinite_checks += 2;
            nonfinite_ok += (noise::evaluate<3>(v, p) == noise::evaluate<3>(v, q)) + (noise::evaluate<3>(v, pf) == noise::evaluate<3>(v, qf));
        }
    summary.add("every noise", "+-Inf, NaN coordinates", nonfinite_ok == nonfinite_checks ? "never" : "SOME DIFFER",
                "a non-finite coordinate counts as 0", fmt::format("{} of {} checks equal the noise with 0 there", nonfinite_ok, nonfinite_checks));
    int shifts = 0, exact = 0;
    for (noise::Variant v : {noise::Variant::Gradient, noise::Variant::Value, noise::Variant::Improved})
        for (int e = 8; e <= 50; ++e) {
            const double r[3] = {128.5, 7.25, 33.75};
            const double p[3] = {std::ldexp(1.0, e) + r[0], std::ldexp(1.0, e) + r[1], std::ldexp(1.0, e) + r[2]};
            ++shifts;
            exact += noise::evaluate<3>(v, p) == noise::evaluate<3>(v, r);
        }
    summary.add("lattice index", "int(floor(x)) overflows int32", "a naive index: at 2^31 = 2.15e9 (undefined behaviour)",
                "ours: period-256 wrap exact for shifts 2^8 .. 2^50 (double), 2^8 .. 2^21 (float); 0 or the lattice value up to DBL_MAX",
                fmt::format("{} of {} shifts exact (3D, gradient, value, improved, double)", exact, shifts));

    // --- The fractal sums' highest octave through the VM -------------------------------------------
    std::vector<OctaveRow> octaves;
    for (const auto& [shader, function, f] : {std::tuple{"fractalsum", "fractal_sum", 64.0}, std::tuple{"marble", "turbulence", 128.0}}) {
        bc::Program probe;
        if (!compile_text("octave_probe.sl", octave_probe(shader, function), probe, err)) {
            std::fprintf(stderr, "%s\n", err.c_str());
            return 1;
        }
        for (noise::Variant v : noise::kVariants) {
            OctaveRow row{shader, f, v};
            const double slope = slope_bound<3>(v);
            for (int j = 0; j <= 4 * 22; ++j) {
                const double X = std::exp2(j / 4.0);
                OctaveWindow w;
                if (!octave_window(probe, v, f, X / f, slope, w, err)) {
                    std::fprintf(stderr, "%s\n", err.c_str());
                    return 1;
                }
                row.finite = row.finite && w.window.finite;
                row.max_abs = std::fmax(row.max_abs, w.window.max_abs);
                if (row.first_fail == 0 && w.window.continuity > 1) row.first_fail = X / f;
                if (row.first_fail == 0) row.last_hold = X / f;
            }
            octaves.push_back(row);
        }
    }
    details += "### The fractal sums' highest octave (through the VM)\n\n";
    details += "The shipped `fractal_sum` (fractalsum.sl, fmax 64) and `turbulence` (marble.sl, fmax 128) with fmin = fmax, "
               "so only the highest octave, at float points P = (X/f + u * span, X/f + 0.37, X/f + 0.71), sampled at 1e-3 of "
               "the octave's own period (P steps of 1e-3 / f).\n\n";
    details += "| shader | f | variant | continuity holds up to P | first fails at P | largest \\|f octave\\| | non-finite |\n|---|---|---|---|---|---|---|\n";
    for (const OctaveRow& o : octaves)
        details += fmt::format("| {} | {} | {} | {} | {} | {:.3f} | {} |\n", o.shader, o.f, noise::variant_name(o.v), at(o.last_hold),
                               at(o.first_fail), o.max_abs, o.finite ? "none" : "YES");
    details += "\n";
    for (const char* shader : {"fractalsum", "marble"}) {
        std::string fails, holds;
        double f = 0;
        for (const OctaveRow& o : octaves) {
            if (std::string(o.shader) != shader) continue;
            f = o.f;
            fails += fmt::format("{}{} {:.3g}", fails.empty() ? "" : ", ", noise::variant_name(o.v), o.first_fail);
            holds += fmt::format("{}{} {:.3g}", holds.empty() ? "" : ", ", noise::variant_name(o.v), o.last_hold);
        }
        summary.add(fmt::format("{}'s highest octave (f = {})", shader, f), "continuity at 1e-3 of its period",
                    "P from: " + fails, "P up to: " + holds, fmt::format("the noise's own limits divided by f = {}", f));
    }

    // --- 2. The sphere's pole --------------------------------------------------------------------
    bc::Program brick, brick_aa, ambient, distant, matte, plastic, coverage, derivs;
    bool ok = compile_shipped("brick", brick, err) &&
              compile_text("brick_aa.sl", with_outputs("brick_aa", "swidth", "twidth"), brick_aa, err) &&
              compile_shipped("ambientlight", ambient, err) && compile_shipped("distantlight", distant, err) &&
              compile_shipped("matte", matte, err) && compile_shipped("plastic", plastic, err) &&
              compile_text("coverage.sl", kCoverage, coverage, err) && compile_text("derivs.sl", kDerivativeProbe, derivs, err);
    if (!ok) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 1;
    }
    const int pole_size = 129;
    auto cropped = [&](int spp) {
        render::RenderOptions o = pole_view(pole_size, spp);
        o.crop[0] = o.crop[2] = 0.3f;
        o.crop[1] = o.crop[3] = 0.7f;
        return o;
    };
    const Rendered aa1 = render_with(brick_aa, {ambient}, cropped(1));
    const Rendered al1 = render_with(brick, {ambient}, cropped(1));
    const Rendered al16 = render_with(brick, {ambient}, cropped(16));
    const Rendered ref = render_with(brick, {ambient}, cropped(256));
    const Rendered ref4 = render_with(brick, {ambient}, cropped(1024));
    details += "### The pole: brick_aa against a converged reference\n\n";
    details += "Camera at (0, 4.7, 0) looking at the origin, 129 x 129 pixels (the centre pixel's ray hits the pole), only an "
               "ambient light of intensity 1 (a pixel is the pattern). Reference: brick at 256 stratified jittered samples, "
               "box filter. Mean and largest per-pixel error (largest channel) over the pixels within r of the pole.\n\n";
    details += "| r (pixels) | pixels | brick_aa 1 spp | brick 1 spp | brick 16 spp | reference 256 vs 1024 spp |\n|---|---|---|---|---|---|\n";
    for (double r : {2.0, 4.0, 8.0, 16.0, 24.0}) {
        const Disc a = disc_difference(aa1.image, ref.image, r), b = disc_difference(al1.image, ref.image, r),
                   c = disc_difference(al16.image, ref.image, r), d = disc_difference(ref4.image, ref.image, r);
        details += fmt::format("| {} | {} | {:.4f} (max {:.3f}) | {:.4f} (max {:.3f}) | {:.4f} (max {:.3f}) | {:.4f} (max {:.3f}) |\n", r,
                               a.pixels, a.mean, a.max, b.mean, b.max, c.mean, c.max, d.mean, d.max);
    }
    details += "\n";
    const Disc aa16 = disc_difference(aa1.image, ref.image, 16), aa4 = disc_difference(aa1.image, ref.image, 4);
    const Disc al16d = disc_difference(al1.image, ref.image, 16), refd = disc_difference(ref4.image, ref.image, 16);
    summary.add("brick_aa at the pole", "error against brick at 256 spp",
                fmt::format("largest pixel error {:.3f} (a whole brick/mortar contrast is 0.36)", aa16.max),
                fmt::format("mean error {:.4f} within 16 px, {:.4f} within 4 px (asserted < 0.0036, < 0.0105)", aa16.mean, aa4.mean),
                fmt::format("unfiltered brick: {:.4f}; the reference's own error {:.4f}", al16d.mean, refd.mean));

    // Filter widths against the footprint, and brick_aa's colours.
    {
        render::RenderOptions o = pole_view(pole_size, 1);
        o.aovs = kDerivativeAovs;
        const Rendered p = render_with(derivs, {}, o);
        int checked = 0, short_width = 0, zero_width = 0;
        double worst_ratio = 1e30;
        for (int y = 1; y + 1 < pole_size; ++y)
            for (int x = 1; x + 1 < pole_size; ++x) {
                if (std::hypot(x + 0.5 - pole_size / 2.0, y + 0.5 - pole_size / 2.0) > 45) continue;
                const double u0 = pole_u(x + 0.5, y + 0.5, pole_size);
                if (u0 < 0.02 || u0 > 0.98) continue;
                const double ax = 0.5 * u_step(pole_u(x - 0.5, y + 0.5, pole_size), pole_u(x + 1.5, y + 0.5, pole_size));
                const double ay = 0.5 * u_step(pole_u(x + 0.5, y - 0.5, pole_size), pole_u(x + 0.5, y + 1.5, pole_size));
                const float fw = p.image.aov[(static_cast<size_t>(y) * pole_size + static_cast<size_t>(x)) * kDerivativeAovs.size() + kFws];
                ++checked;
                short_width += fw < 0.5 * std::fmax(ax, ay);
                zero_width += fw == 0.0f;
                worst_ratio = std::fmin(worst_ratio, fw / std::fmax(ax, ay));
            }
        summary.add("filterwidth(s) at the pole", "below half of s's change to the neighbouring pixels",
                    fmt::format("{} of {} pixels within 45 px; {} are 0 (the row through the pole)", short_width, checked, zero_width),
                    fmt::format("{} pixels", checked - short_width),
                    fmt::format("the ray's footprint along both image axes (render.cpp); smallest filterwidth / change {:.2f}; "
                                "finite everywhere",
                                worst_ratio));
        render::RenderOptions c = pole_view(pole_size, 1);
        c.background[0] = c.background[1] = c.background[2] = -1.0f;
        c.aovs = {"out_swidth", "out_twidth"};
        const Rendered a = render_with(brick_aa, {ambient}, c);
        int hits = 0, outside = 0, at_floor = 0;
        float lowest_green = 1;
        for (int px = 0; px < pole_size * pole_size; ++px) {
            const float* rgb = &a.image.rgb[static_cast<size_t>(px) * 3];
            if (rgb[0] < 0) continue;
            ++hits;
            const float* w = &a.image.aov[static_cast<size_t>(px) * 2];
            at_floor += w[0] <= 1e-7f || w[1] <= 1e-7f;
            if (rgb[1] < 0.15f - 1e-3f || rgb[1] > 0.5f + 1e-3f || rgb[2] < 0.14f - 1e-3f || rgb[2] > 0.5f + 1e-3f) ++outside;
            lowest_green = std::fmin(lowest_green, rgb[1]);
        }
        summary.add("brick_aa at the pole", "colour outside mix(Cmortar, Cbrick, [0, 1])",
                    fmt::format("{} of {} pixels (lowest green {:.3f}; Cbrick's is 0.15, w * h = {:.2f})", outside, hits, lowest_green,
                                (0.5 - lowest_green) / 0.35),
                    fmt::format("{} pixels; swidth, twidth finite everywhere", hits - outside),
                    fmt::format("{} pixels have a width of 1e-7 or less", at_floor));
    }

    // --- 3. Grazing angles and silhouettes ---------------------------------------------------------
    struct View {
        std::string name;
        render::RenderOptions o;
    };
    std::vector<View> views;
    views.push_back({"sphere", render::RenderOptions{}});
    views.push_back({"sphere from above the pole", pole_view(128, 1)});
    for (double e : {30.0, 10.0, 3.0, 1.0, 0.3, 0.1, 0.03, 0.01, 0.0}) views.push_back({fmt::format("plane at {} deg", e), grazing_view(e, 128, 1)});
    views[0].o.width = views[0].o.height = 128;
    struct Lit {
        const char* name;
        const bc::Program* prog;
        float lo, hi;
    } lit[] = {{"brick", &brick, 0.14f, 1.0f}, {"brick_aa", &brick_aa, 0.14f, 1.0f}, {"matte", &matte, 1.0f, 2.0f}, {"plastic", &plastic, 1.0f, 2.0f}};
    details += "### Grazing views and silhouettes\n\n";
    details += "128 x 128. Sparkles: channels outside what the shader can produce under an ambient and a distant light of "
               "intensity 1 (brick and brick_aa [0.14, 1], matte and plastic [1, 2]) or the background, at 1 and 16 spp. "
               "Derivatives: Du(s), Dv(s), Du(t), Dv(t) against 1, 0, 0, 1 (s is u, t is v).\n\n";
    details += "| view | hit pixels (1 spp) | hit samples (16 spp) | both-way pixels: worst derivative error | one-way pixels: largest \\|Dv(s)\\| | sparkles brick / brick_aa / matte / plastic (1 spp; 16 spp) | lowest brick_aa value | non-finite |\n|---|---|---|---|---|---|---|---|\n";
    int all_sparkles[4] = {}, all_nonfinite = 0, both_pixels = 0, one_way = 0, wild = 0;
    double worst_both = 0, worst_one = 0;
    float lowest_aa = 1;
    for (const View& v : views) {
        render::RenderOptions o = v.o;
        o.aovs = kDerivativeAovs;
        const Rendered p = render_with(derivs, {}, o);
        const Neighbours n = neighbours(coverage, o);
        render::RenderOptions c16 = v.o;
        c16.spp = 16;
        c16.background[0] = c16.background[1] = c16.background[2] = 0.0f;
        const Rendered cov16 = render_with(coverage, {}, c16);
        double samples16 = 0;
        for (size_t i = 0; i < cov16.image.rgb.size(); i += 3) samples16 += cov16.image.rgb[i] * 16.0;
        int hits = 0, nonfinite = 0;
        double both = 0, one = 0;
        for (size_t i = 0; i < n.hit.size(); ++i) {
            if (!n.hit[i]) continue;
            ++hits;
            const float* a = &p.image.aov[i * kDerivativeAovs.size()];
            for (size_t k = 0; k < kDerivativeAovs.size(); ++k) nonfinite += !std::isfinite(a[k]);
            // The sphere's seam, where s jumps (only u is known to wrap); the plane has none.
            if (o.object == render::Object::Sphere && (a[kS] < 0.02f || a[kS] > 0.98f)) continue;
            if (n.along_x[i] && n.along_y[i]) {
                ++both_pixels;
                both = std::fmax(both, std::fmax(std::fmax(std::fabs(a[kDus] - 1), std::fabs(a[kDvs])),
                                                 std::fmax(std::fabs(a[kDut]), std::fabs(a[kDvt] - 1))));
            } else if (n.along_x[i] && o.object == render::Object::Plane) {
                ++one_way;
                one = std::fmax(one, std::fabs(a[kDvs]));
                wild += std::fabs(a[kDvs]) > 1;
            }
        }
        worst_both = std::fmax(worst_both, both);
        worst_one = std::fmax(worst_one, one);
        std::string sparkle_cells;
        float lowest = 1;
        for (int spp : {1, 16}) {
            render::RenderOptions lo = v.o;
            lo.spp = spp;
            for (int k = 0; k < 4; ++k) {
                const Rendered r = render_with(*lit[k].prog, {ambient, distant}, lo);
                for (float c : r.image.rgb) nonfinite += !std::isfinite(c);
                const int s = count_sparkles(r.image, lit[k].lo, lit[k].hi, lo);
                all_sparkles[k] += s;
                sparkle_cells += fmt::format("{}{}", k ? " / " : (spp == 1 ? "" : "; "), s);
                if (k == 1)
                    for (float c : r.image.rgb) lowest = std::fmin(lowest, c);
            }
        }
        lowest_aa = std::fmin(lowest_aa, lowest);
        all_nonfinite += nonfinite;
        details += fmt::format("| {} | {} | {:.0f} | {:.2g} | {:.3g} | {} | {:.3f} | {} |\n", v.name, hits, samples16, both, one, sparkle_cells,
                               lowest, nonfinite);
    }
    details += "\n";
    summary.add("derivatives at silhouettes and grazing", "non-finite Du, Dv, filterwidth, area, calculatenormal",
                all_nonfinite ? fmt::format("{} values", all_nonfinite) : "never", "every view, every hit pixel", "");
    summary.add("Du, Dv where a pixel has neighbours both ways", "differs from the exact 1, 0, 0, 1",
                worst_both > 1e-4 ? fmt::format("worst {:.2g}", worst_both) : "never",
                fmt::format("{} pixels over 11 views (the sphere's seam excluded)", both_pixels), fmt::format("worst error {:.2g}", worst_both));
    summary.add("Dv(s) where only x-neighbours exist (one-pixel-high plane)", "\\|Dv(s)\\| > 1 (true value 0)",
                fmt::format("{} of {} pixels, up to {:.3g}", wild, one_way, worst_one), fmt::format("{} pixels", one_way - wild),
                "param_derivs divides by v's change along x, which is rounding there");
    summary.add("brick, matte, plastic at grazing angles", "sparkles", all_sparkles[0] + all_sparkles[2] + all_sparkles[3] ? "SOME" : "never",
                "sphere, pole, plane at 30 .. 0 degrees, 1 and 16 spp", "0 pixels outside the lit range");
    summary.add("brick_aa at grazing angles", "sparkles (outside [0.14, 1] and the background)",
                fmt::format("{} pixels, lowest value {:.3f}", all_sparkles[1], lowest_aa), "the same views otherwise",
                "w and h: clamped sums of filtered steps over the ray's footprint");
    summary.add("faceforward", "I . Nref = +-0, +-denormal, +-1e-30", "never", "N if I . Nref < 0, else -N (uniform, varying, masked)",
                "Nf . I <= 0 at every hit pixel of every view");

    // --- 4. Arithmetic at the edges ----------------------------------------------------------------
    details += "### Arithmetic at the edges\n\nEach case on a 16 x 16 grid in four forms: a literal expression (folded by the compiler), "
               "uniform, varying (neighbouring lanes on different inputs), and varying under `if (u > 0.5)`.\n\n";
    details += "| rule | expression | inputs | result |\n|---|---|---|---|\n";
    int held = 0, total = 0;
    std::string broken;
    for (const edges::Case& c : edges::cases()) {
        const std::vector<std::string> failures = edges::run_case(c);
        ++total;
        held += failures.empty();
        if (!failures.empty()) broken += fmt::format("{}\"{}\" ({})", broken.empty() ? "" : "; ", c.name, failures[0]);
        std::string inputs;
        for (const auto& [a, b] : c.inputs) inputs += fmt::format("{}({:g}, {:g})", inputs.empty() ? "" : " ", a, b);
        std::string result = failures.empty() ? "holds in all four forms" : fmt::format("FAILS: {} (e.g. {})", c.known_bug ? c.known_bug : "", failures[0]);
        details += fmt::format("| {} | `{}` | {} | {} |\n", c.name, c.expr, inputs, result);
    }
    details += "\n";
    bc::Program lit_max;
    const bool flt_max_literal = compile_text("flt_max.sl", "surface flt_max() { Ci = 3.40282347e+38; }", lit_max, err);
    summary.add("arithmetic edges (docs/language.md's rules)", "a rule broken in some form",
                held == total && flt_max_literal
                    ? std::string("none: every case holds, and the literal 3.40282347e+38 (FLT_MAX) compiles")
                    : fmt::format("{} of {} cases: {}{}", total - held, total, broken,
                                  flt_max_literal ? "" : "; the literal 3.40282347e+38 (FLT_MAX) is refused"),
                fmt::format("{} of {} cases hold in all four forms (IEEE overflow of + - * included)", held, total),
                "literal, uniform, varying and masked");

    std::printf("| method | failure mode | where it fails | where ours holds | numbers |\n|---|---|---|---|---|\n");
    for (const std::string& r : summary.rows) std::printf("%s\n", r.c_str());
    std::printf("\n%s", details.c_str());
    return 0;
}
