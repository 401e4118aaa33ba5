// The equal-work shaders (bench/shaders/equal_work/*.sl) in native C++, as batched loops over one
// grid's lanes: the same library functions (rsl_math.h) in the order the compiled shader applies
// them, and the same noise kernel (simd::gradient_noise). Included by vm_bench.cpp once per SIMD
// target inside a namespace and a target region of its own, like the VM's lane loops, so each
// target's native code is what the VM is measured against. No include guard, no includes.
//
// Each writes both outputs the shader has and its caller reads, Ci and Oi (`Oi = 1` is a store
// of 3 floats a point, which the VM's shaders pay too), and nothing else.

// Oi = 1 at the n points.
inline void opaque(int n, float* oi) {
    for (int c = 0; c < 3; ++c)
        for (int i = 0; i < n; ++i) oi[i + c * kGrid] = 1.0f;
}

inline void flat(const float* u, const float* v, int n, float* ci, float* oi) {
    for (int i = 0; i < n; ++i) {
        ci[i] = u[i];
        ci[i + kGrid] = v[i];
        ci[i + 2 * kGrid] = 0.5f;
    }
    opaque(n, oi);
}

inline void brick(const float* u, const float* v, int n, float* ci, float* oi) {
    const float scale = 4.0f, bmw = 0.25f + 0.01f, bmh = 0.08f + 0.01f;
    const float mwf = 0.01f * 0.5f / bmw, mhf = 0.01f * 0.5f / bmh;
    const float brick[3] = {0.5f, 0.15f, 0.14f}, mortar_c[3] = {0.5f, 0.5f, 0.5f};
    for (int i = 0; i < n; ++i) {
        float ss = rsl::safe_div(u[i] * scale, bmw), tt = rsl::safe_div(v[i] * scale, bmh);
        ss = rsl::mod(tt * 0.5f, 1.0f) > 0.5f ? ss + 0.5f : ss;
        ss = ss - rsl::floor(ss);
        tt = tt - rsl::floor(tt);
        const float w = rsl::step(mwf, ss) - rsl::step(1.0f - mwf, ss);
        const float h = rsl::step(mhf, tt) - rsl::step(1.0f - mhf, tt);
        const float t = w * h;
        for (int c = 0; c < 3; ++c) ci[i + c * kGrid] = rsl::mix(mortar_c[c], brick[c], t);
    }
    opaque(n, oi);
}

inline void wood(const float* u, const float* v, int n, float* ci, float* oi) {
    const float light[3] = {0.8f, 0.6f, 0.3f}, dark[3] = {0.5f, 0.3f, 0.1f};
    alignas(64) float x[kGrid], y[kGrid], nz[kGrid];
    for (int i = 0; i < n; ++i) {
        x[i] = u[i] * 4.0f;
        y[i] = v[i] * 4.0f;
    }
    simd::Coords at;
    at.p[0] = x;
    at.p[1] = y;
    const float z = 4.0f;
    at.p[2] = &z;
    at.varying[0] = at.varying[1] = true;
    simd::gradient_noise(3, at, n, true, nz);
    for (int i = 0; i < n; ++i) {
        float r = rsl::sqrt(u[i] * u[i] + v[i] * v[i]);
        r = r + 0.1f * (2.0f * nz[i] - 1.0f);
        const float ring = rsl::mod(rsl::safe_div(r, 0.1f), 1.0f);
        for (int c = 0; c < 3; ++c) ci[i + c * kGrid] = ring <= 0.5f ? light[c] : dark[c];
    }
    opaque(n, oi);
}

inline void marble(const float* u, const float* v, int n, float* ci, float* oi) {
    const float base[3] = {0.9f, 0.9f, 0.9f}, vein[3] = {0.2f, 0.2f, 0.35f};
    alignas(64) float x[kGrid], y[kGrid], turb[kGrid], nz[kGrid];
    for (int i = 0; i < n; ++i) turb[i] = 0.0f;
    float f = 1.0f;
    for (int octave = 0; octave < 8; ++octave) {
        for (int i = 0; i < n; ++i) {
            x[i] = u[i] * f;
            y[i] = v[i] * f;
        }
        simd::Coords at;
        at.p[0] = x;
        at.p[1] = y;
        const float z = 1.0f * f;
        at.p[2] = &z;
        at.varying[0] = at.varying[1] = true;
        simd::gradient_noise(3, at, n, true, nz);
        for (int i = 0; i < n; ++i) turb[i] = turb[i] + rsl::safe_div(rsl::abs(2.0f * nz[i] - 1.0f), f);
        f = f * 2.0f;
    }
    for (int i = 0; i < n; ++i) {
        const float t = rsl::smoothstep(0.0f, 1.0f, 0.5f + 0.5f * rsl::sin(u[i] * 6.0f + turb[i] * 5.0f));
        for (int c = 0; c < 3; ++c) ci[i + c * kGrid] = rsl::mix(base[c], vein[c], t);
    }
    opaque(n, oi);
}
