// film: one grid's samples composited and added to the tile's sums by the box filter (included
// once per SIMD target by stages/lanes.cpp; the gaussian's scatter is in film.cpp).

void composite(const uint8_t* mask, int lanes, const float* ci, const float* oi, const float (*behind)[kLanes],
               Samples& out, uint64_t& shaded, uint64_t& nonfinite) {
    static const float kZeros[3 * kLanes] = {};
    static const float kOnes[3 * kLanes] = {
#define MORTAR_ONE8 1, 1, 1, 1, 1, 1, 1, 1
#define MORTAR_ONE64 MORTAR_ONE8, MORTAR_ONE8, MORTAR_ONE8, MORTAR_ONE8, MORTAR_ONE8, MORTAR_ONE8, MORTAR_ONE8, MORTAR_ONE8
        MORTAR_ONE64, MORTAR_ONE64, MORTAR_ONE64, MORTAR_ONE64, MORTAR_ONE64, MORTAR_ONE64, MORTAR_ONE64, MORTAR_ONE64,
        MORTAR_ONE64, MORTAR_ONE64, MORTAR_ONE64, MORTAR_ONE64,
#undef MORTAR_ONE64
#undef MORTAR_ONE8
    };
    static_assert(kLanes == 256, "kOnes holds 3 x 256 ones");
    const float* col = ci ? ci : kZeros;
    const float* op = oi ? oi : kOnes;
    uint64_t hit = 0, bad = 0;
    for (int l = 0; l < lanes; ++l) {
        const bool in = mask[l] != 0;
        const float o0 = op[l], o1 = op[l + kLanes], o2 = op[l + 2 * kLanes];
        const float c0 = col[l] + (1.0f - o0) * behind[0][l];
        const float c1 = col[l + kLanes] + (1.0f - o1) * behind[1][l];
        const float c2 = col[l + 2 * kLanes] + (1.0f - o2) * behind[2][l];
        const float a = (o0 + o1 + o2) / 3.0f;
        const bool f0 = std::fabs(c0) <= FLT_MAX, f1 = std::fabs(c1) <= FLT_MAX, f2 = std::fabs(c2) <= FLT_MAX,
                   fa = std::fabs(a) <= FLT_MAX;
        const bool finite = f0 & f1 & f2 & fa;
        // A non-finite sample is counted and reported, never carried into the image.
        out.rgb[0][l] = in ? (finite ? c0 : 0.0f) : behind[0][l];
        out.rgb[1][l] = in ? (finite ? c1 : 0.0f) : behind[1][l];
        out.rgb[2][l] = in ? (finite ? c2 : 0.0f) : behind[2][l];
        out.alpha[l] = (in & finite) ? a : 0.0f;
        hit += in ? 1 : 0;
        bad += (in & !finite) ? 1 : 0;
    }
    shaded += hit;
    nonfinite += bad;
}

void accumulate_box(int lanes, const Samples& s, const float* aov, Film& film) {
    float* r = film.r.data();
    float* g = film.g.data();
    float* b = film.b.data();
    float* alpha = film.alpha.data();
    for (int l = 0; l < lanes; ++l) {
        r[l] += s.rgb[0][l];
        g[l] += s.rgb[1][l];
        b[l] += s.rgb[2][l];
        alpha[l] += s.alpha[l];
    }
    if (aov) {
        const size_t n = static_cast<size_t>(lanes) * film.naov;
        for (size_t k = 0; k < n; ++k) film.aov[k] += aov[k];
    }
}
