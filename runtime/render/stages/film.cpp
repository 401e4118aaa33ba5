// film: the gaussian's weights and its scatter of each sample over the pixels around it, and the
// tile's write-out into the image (the composite and the box's sums are lane loops: film.inc).
#include <algorithm>
#include <cmath>

#include "runtime/render/pipeline.h"

namespace mortar::render::stage {

float FilterShape::gaussian(float d2) {
    static const float tail = std::exp(-kAlpha * kRadius * kRadius);
    return std::exp(-kAlpha * d2) - tail;
}

Film::Film(size_t n) : naov(n) {
    const size_t pixels = static_cast<size_t>(kTile) * kTile;
    for (auto* v : {&r, &g, &b, &alpha, &weight}) v->assign(pixels, 0.0f);
    aov.assign(pixels * naov, 0.0f);
}

void Film::begin(int x, int y, int w, int h) {
    cx0 = x;
    cy0 = y;
    cw = w;
    ch = h;
    const size_t pixels = static_cast<size_t>(w) * static_cast<size_t>(h);
    for (auto* v : {&r, &g, &b, &alpha, &weight}) std::fill_n(v->begin(), pixels, 0.0f);
    std::fill_n(aov.begin(), pixels * naov, 0.0f);
}

namespace {

// The 25 weights of a sample at (fx, fy) on the film around pixel (px, py): offsets -2..2 down
// the rows and across, -1 beyond the radius.
void weights_around(float fx, float fy, int px, int py, float out[25]) {
    constexpr float r2 = FilterShape::kRadius * FilterShape::kRadius;
    for (int oy = -2; oy <= 2; ++oy)
        for (int ox = -2; ox <= 2; ++ox) {
            const float dx = fx - (static_cast<float>(px + ox) + 0.5f), dy = fy - (static_cast<float>(py + oy) + 0.5f);
            const float d2 = dx * dx + dy * dy;
            out[(oy + 2) * 5 + ox + 2] = d2 >= r2 ? -1.0f : FilterShape::gaussian(d2);
        }
}

// True if px + offset is exact in float for every pixel px of a frame `size` pixels across: the
// offset has k bits after the binary point and size + 3 < 2^(24 - k).
bool exact_offset(float offset, int size) {
    for (int k = 0; k <= 20; ++k) {
        const float scaled = std::ldexp(offset, k);
        if (scaled == std::floor(scaled)) return static_cast<double>(size + 3) < std::ldexp(1.0, 24 - k);
    }
    return false;
}

}  // namespace

GaussianWeights::GaussianWeights(const RayFrame& f, int spp) {
    // Without jitter every sample sits at its stratum's centre: its place within the pixel, and so
    // its distance to each pixel around it, is the stratum's, whatever the pixel, when the film's
    // floats hold the pixel plus the offset exactly (then dx below equals the per-pixel one).
    if (f.jitter) return;
    m_table.assign(static_cast<size_t>(spp) * 25, 0.0f);
    for (int sample = 0; sample < spp; ++sample) {
        const float ox = (static_cast<float>(sample % f.sx) + 0.5f) / static_cast<float>(f.sx);
        const float oy = (static_cast<float>(sample / f.sx) + 0.5f) / static_cast<float>(f.sy);
        if (!exact_offset(ox, f.width) || !exact_offset(oy, f.height)) {
            m_table.clear();
            return;
        }
        weights_around(0.0f + ox, 0.0f + oy, 0, 0, m_table.data() + static_cast<size_t>(sample) * 25);
    }
    m_tabled = true;
}

const float* GaussianWeights::at(const Rays& rays, int sample, int px, int py, int l, float scratch[25]) const {
    if (m_tabled) return m_table.data() + static_cast<size_t>(sample) * 25;
    weights_around(rays.film_x[l], rays.film_y[l], px, py, scratch);
    return scratch;
}

void accumulate_gaussian(const GaussianWeights& weights, const Rays& rays, int sample, int x0, int y0, int tw, int lanes,
                         const Samples& s, const float* aov, Film& film) {
    const size_t naov = film.naov;
    float scratch[25];
    for (int l = 0; l < lanes; ++l) {
        const int px = x0 + l % tw, py = y0 + l / tw;
        const float* w = weights.at(rays, sample, px, py, l, scratch);
        const float c0 = s.rgb[0][l], c1 = s.rgb[1][l], c2 = s.rgb[2][l], a = s.alpha[l];
        for (int qy = std::max(film.cy0, py - 2); qy <= std::min(film.cy0 + film.ch - 1, py + 2); ++qy)
            for (int qx = std::max(film.cx0, px - 2); qx <= std::min(film.cx0 + film.cw - 1, px + 2); ++qx) {
                const float wgt = w[(qy - py + 2) * 5 + (qx - px + 2)];
                if (wgt < 0) continue;
                const size_t q = static_cast<size_t>((qy - film.cy0) * film.cw + (qx - film.cx0));
                film.r[q] += c0 * wgt;
                film.g[q] += c1 * wgt;
                film.b[q] += c2 * wgt;
                film.alpha[q] += a * wgt;
                film.weight[q] += wgt;
                for (size_t k = 0; k < naov; ++k) film.aov[q * naov + k] += aov[static_cast<size_t>(l) * naov + k] * wgt;
            }
    }
}

void write_tile(const Film& film, Filter filter, int spp, const Vec3& background, Image& out) {
    const bool gaussian = filter == Filter::Gaussian;
    const float inv = 1.0f / static_cast<float>(spp);
    const size_t naov = film.naov;
    const int x0 = std::max(film.cx0, out.x), x1 = std::min(film.cx0 + film.cw, out.x + out.width);
    const int y0 = std::max(film.cy0, out.y), y1 = std::min(film.cy0 + film.ch, out.y + out.height);
    const bool with_alpha = !out.alpha.empty();  // RenderOptions::alpha
    if (!gaussian && naov == 0) {
        // The box without AOVs, row by row in loops the compiler vectorises (the same products).
        const int w = x1 - x0;
        for (int py = y0; py < y1; ++py) {
            const size_t q = static_cast<size_t>((py - film.cy0) * film.cw + (x0 - film.cx0));
            const size_t pixel = static_cast<size_t>(py - out.y) * static_cast<size_t>(out.width) + static_cast<size_t>(x0 - out.x);
            const float *r = film.r.data() + q, *g = film.g.data() + q, *b = film.b.data() + q, *a = film.alpha.data() + q;
            float* rgb = out.rgb.data() + 3 * pixel;
            for (int i = 0; i < w; ++i) {
                rgb[3 * i] = r[i] * inv;
                rgb[3 * i + 1] = g[i] * inv;
                rgb[3 * i + 2] = b[i] * inv;
            }
            if (!with_alpha) continue;
            float* alpha = out.alpha.data() + pixel;
            for (int i = 0; i < w; ++i) alpha[i] = a[i] * inv;
        }
        return;
    }
    for (int py = y0; py < y1; ++py)
        for (int px = x0; px < x1; ++px) {
            const size_t q = static_cast<size_t>((py - film.cy0) * film.cw + (px - film.cx0));
            const size_t pixel = static_cast<size_t>(py - out.y) * static_cast<size_t>(out.width) + static_cast<size_t>(px - out.x);
            const float w = film.weight[q];
            if (!gaussian) {
                out.rgb[3 * pixel] = film.r[q] * inv;
                out.rgb[3 * pixel + 1] = film.g[q] * inv;
                out.rgb[3 * pixel + 2] = film.b[q] * inv;
                if (with_alpha) out.alpha[pixel] = film.alpha[q] * inv;
                for (size_t k = 0; k < naov; ++k) out.aov[pixel * naov + k] = film.aov[q * naov + k] * inv;
            } else if (w > 0) {
                out.rgb[3 * pixel] = film.r[q] / w;
                out.rgb[3 * pixel + 1] = film.g[q] / w;
                out.rgb[3 * pixel + 2] = film.b[q] / w;
                if (with_alpha) out.alpha[pixel] = film.alpha[q] / w;
                for (size_t k = 0; k < naov; ++k) out.aov[pixel * naov + k] = film.aov[q * naov + k] / w;
            } else {
                for (int c = 0; c < 3; ++c) out.rgb[3 * pixel + static_cast<size_t>(c)] = background[c];
                if (with_alpha) out.alpha[pixel] = 0.0f;
                for (size_t k = 0; k < naov; ++k) out.aov[pixel * naov + k] = 0.0f;
            }
        }
}

}  // namespace mortar::render::stage
