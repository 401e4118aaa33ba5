// The grid-wide loops of the lighting and derivative kernels (kernels.cpp), included once per
// instruction set by kernels.cpp inside a namespace of its own and a region compiled for that set,
// as runtime/lane_loops.inc is (no include guard, no includes). The per-lane functions they call
// (light_lane, safe_div, normalize) are defined outside, for the baseline, and inlined here, so
// every set computes the same bits.

/// One light's terms added into `sum` at lanes [0, n): light_lane at each (component-major
/// arrays of kGridSize lanes a component; e one float a lane).
template <Integral K>
[[gnu::flatten]] void light_loop(int n, float* sum, const float* L, const float* Cl, const float* Nn, const float* V, const float* e) {
    for (int i = 0; i < n; ++i) {
        const Vec3 s0 = Lane<Vec3>::load<true>(sum, i), Li = Lane<Vec3>::load<true>(L, i), Ci = Lane<Vec3>::load<true>(Cl, i);
        Vec3 s;
        if constexpr (K == Integral::Ambient) s = light_lane<K>(s0, Li, Ci, Vec3(0.0f), Vec3(0.0f), 0.0f);
        else if constexpr (K == Integral::Diffuse) s = light_lane<K>(s0, Li, Ci, Lane<Vec3>::load<true>(Nn, i), Vec3(0.0f), 0.0f);
        else s = light_lane<K>(s0, Li, Ci, Lane<Vec3>::load<true>(Nn, i), Lane<Vec3>::load<true>(V, i), e[i]);
        Lane<Vec3>::store(sum, i, s);
    }
}

/// Unit vectors of lanes [0, n) of p into `to`.
inline void normalize_loop(int n, const float* p, float* to) {
    for (int i = 0; i < n; ++i) Lane<Vec3>::store(to, i, rsl::normalize(Lane<Vec3>::load<true>(p, i)));
}

/// Screen differences of a padded value p at every lane (screen_diff's formula): central where both
/// neighbours count, else one-sided, else 0.
inline void screen_diff_loop(const GridDerivs& g, const float* p, float* dx, float* dy) {
    const int n = g.n, w = g.w;
    for (int i = 0; i < n; ++i) {
        const bool R = g.right[i], L = g.left[i], D = g.down[i], U = g.up[i];
        const float pc = p[i], pr = p[i + 1], pl = p[i - 1], pd = p[i + w], pu = p[i - w];
        const float cx = (pr - pl) * 0.5f, rx = pr - pc, lx = pc - pl;
        const float cy = (pd - pu) * 0.5f, dy1 = pd - pc, uy = pc - pu;
        dx[i] = (R & L) ? cx : (R ? rx : (L ? lx : 0.0f));
        dy[i] = (D & U) ? cy : (D ? dy1 : (U ? uy : 0.0f));
    }
}

/// d/du and d/dv at every lane from a value's screen differences (param_derivs' formula): the chain
/// rule through u's and v's differences, or along one row or column each direction on its own.
inline void chain_rule_loop(const GridDerivs& g, const float* fdx, const float* fdy, float* ddu, float* ddv) {
    const int n = g.n;
    for (int i = 0; i < n; ++i) {
        const float sdx = fdx[i], sdy = fdy[i];
        const float udx = g.udx[i], udy = g.udy[i], vdx = g.vdx[i], vdy = g.vdy[i], det = g.det[i];
        const bool hx = g.right[i] | g.left[i], hy = g.down[i] | g.up[i];
        const float u2 = rsl::safe_div(sdx * vdy - sdy * vdx, det);
        const float v2 = rsl::safe_div(sdy * udx - sdx * udy, det);
        // param_derivs' one-direction rule: each axis serves the parameter that changes more along it.
        const bool x_u = hx & (udx != 0.0f) & (std::fabs(udx) >= std::fabs(vdx));
        const bool y_v = hy & (vdy != 0.0f) & (std::fabs(vdy) >= std::fabs(udy));
        const float u1 = x_u ? rsl::safe_div(sdx, udx) : ((hy & (udy != 0.0f) & !y_v) ? rsl::safe_div(sdy, udy) : 0.0f);
        const float v1 = y_v ? rsl::safe_div(sdy, vdy) : ((hx & (vdx != 0.0f) & !x_u) ? rsl::safe_div(sdx, vdx) : 0.0f);
        const bool solve = std::fabs(det) > 1e-20f;
        ddu[i] = solve ? u2 : u1;
        ddv[i] = solve ? v2 : v1;
    }
}
