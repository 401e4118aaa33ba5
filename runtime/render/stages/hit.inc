// hit: the rays against the object, the parametrisation, dPdu and dPdv, and the footprints
// (included once per SIMD target by stages/lanes.cpp).

enum : uint8_t { kMiss = 0, kSphere = 1, kSquare = 2, kGround = 3 };

// Where each ray meets the square (object space is the world's), or kMiss.
void meet_square(const Vec3& o, const Rays& rays, uint8_t* shape, float (*po)[kLanes]) {
    const int n = rays.lanes;
    for (int l = 0; l < n; ++l) {
        const float dx = rays.d[0][l], dy = rays.d[1][l], dz = rays.d[2][l];
        const float t = -o.z / dz;
        const float x = o.x + dx * t, y = o.y + dy * t, z = o.z + dz * t;
        const bool in = !(std::fabs(dz) < 1e-12f) & !(t <= 0) & !((x < -1) | (x > 1) | (y < -1) | (y > 1));
        shape[l] = in ? kSquare : kMiss;
        po[0][l] = x;
        po[1][l] = y;
        po[2][l] = z;
    }
}

// Where each ray meets the unit sphere first (t > 0), or kMiss; with the ground, Scene::nearest's
// choice between the two. Object space: world (x, y, z) is object (x, -z, y).
template <bool kWithGround>
void meet_sphere(const Vec3& o, const Rays& rays, uint8_t* shape, float (*po)[kLanes]) {
    const int n = rays.lanes;
    const float c = lane::dot(o, o) - 1.0f;
    for (int l = 0; l < n; ++l) {
        const Vec3 d(rays.d[0][l], rays.d[1][l], rays.d[2][l]);
        // |o + t d|^2 = 1, nearest t > 0 (d is a unit vector).
        const float b = lane::dot(o, d);
        const float disc = b * b - c;
        const float root = std::sqrt(disc < 0 ? 0.0f : disc);
        const float t0 = -b - root;
        const float t = t0 <= 0 ? -b + root : t0;
        bool sphere = !(disc < 0) & !(t <= 0);
        float x = o.x + d.x * t, y = o.y + d.y * t, z = o.z + d.z * t;
        if constexpr (kWithGround) {
            // Scene::nearest: the sphere's roots with d . d, then the ground if it is nearer.
            const float a = lane::dot(d, d);
            const float ndisc = b * b - a * c;
            const float r = std::sqrt(ndisc < 0 ? 0.0f : ndisc);
            const float r0 = (-b - r) / a, r1 = (-b + r) / a;
            const bool ok = (ndisc >= 0) & (a > 0);
            const bool near0 = ok & (r0 > 0) & (r0 < __builtin_inff());
            const bool near1 = ok & !near0 & (r1 > 0) & (r1 < __builtin_inff());
            const float best = near0 ? r0 : near1 ? r1 : __builtin_inff();
            const float gt = (Scene::kGroundY - o.y) / d.y;
            const float gx = o.x + d.x * gt, gy = o.y + d.y * gt, gz = o.z + d.z * gt;
            const bool inside_x = std::fabs(gx) <= Scene::kGroundHalf, inside_z = std::fabs(gz) <= Scene::kGroundHalf;
            const bool ground = (d.y != 0.0f) & (gt > 0) & (gt < best) & inside_x & inside_z;
            sphere = sphere & !ground & (near0 | near1);
            x = ground ? gx : x;
            y = ground ? gy : y;
            z = ground ? gz : z;
            shape[l] = sphere ? kSphere : ground ? kGround : kMiss;
        } else {
            shape[l] = sphere ? kSphere : kMiss;
        }
        po[0][l] = x;
        po[1][l] = -z;
        po[2][l] = y;
    }
}

// The sphere's parametrisation at the object-space points of the lanes whose shape is the sphere
// (1): u = phi / 2pi from the longitude phi in [0, 2pi), v = (theta + pi/2) / pi from the latitude
// theta; zeros on the other lanes. The angles are the library's asin and atan (rsl_math.h, in
// double, which the lane loops vectorise).
void sphere_uv(int n, const uint8_t* shape, const float (*po)[kLanes], float* u, float* v) {
    // One function a loop, so that each vectorises.
    alignas(64) float theta[kLanes], phi[kLanes];
    for (int l = 0; l < n; ++l) theta[l] = rsl::asin(rsl::clamp(po[2][l], -1.0f, 1.0f));  // latitude, -pi/2 at v = 0
    for (int l = 0; l < n; ++l) {
        const float p = rsl::atan(po[1][l], po[0][l]);
        phi[l] = p < 0 ? p + 2 * kPi : p;
    }
    for (int l = 0; l < n; ++l) {
        const bool round = shape[l] == 1;
        u[l] = round ? phi[l] / (2 * kPi) : 0.0f;
        v[l] = round ? (theta[l] + kPi / 2) / kPi : 0.0f;
    }
}

// The cosines and sines of the sphere's latitude and longitude (zeros off the sphere), which only
// dPdu and dPdv take: from the point itself, in float: sin(asin z) = z and cos(asin z) =
// sqrt((1 - z)(1 + z)) (1 - z is exact from 0.5 up, so no cancellation near the poles; within
// 1.5 ulp), and (cos phi, sin phi) = (x, y) / |(x, y)|, taken after dividing by the larger of |x|
// and |y| so that no square underflows near the pole (within 2.5 ulp); (1, 0) at the pole itself,
// where phi = atan(0, 0) = 0.
void sphere_trig(int n, const uint8_t* shape, const float (*po)[kLanes], float* ct, float* st, float* cp, float* sp) {
    for (int l = 0; l < n; ++l) {
        const float z = rsl::clamp(po[2][l], -1.0f, 1.0f);
        const bool round = shape[l] == 1;
        st[l] = round ? z : 0.0f;
        ct[l] = round ? std::sqrt((1.0f - z) * (1.0f + z)) : 0.0f;
    }
    for (int l = 0; l < n; ++l) {
        const float x = po[0][l], y = po[1][l];
        const float ax = std::fabs(x), ay = std::fabs(y);
        const float m = ax < ay ? ay : ax;
        const bool pole = !(m > 0.0f);
        const float k = pole ? 1.0f : m;
        const float xs = x / k, ys = y / k;
        const float r = std::sqrt(xs * xs + ys * ys);  // in [1, sqrt 2] off the pole
        const float rk = pole ? 1.0f : r;
        const float s = ys / rk, c = xs / rk;
        const bool round = shape[l] == 1;
        sp[l] = (round & !pole) ? s : 0.0f;
        cp[l] = round ? (pole ? 1.0f : c) : 0.0f;
    }
}

// What the flat shapes (the square, or the ground beside the sphere) have the same over the grid:
// their tangents and normal, in camera space.
struct FlatFrame {
    Vec3 dpdu, dpdv, n;
};
FlatFrame flat_frame(const View& view, bool square) {
    const float g = Scene::kGroundHalf;
    const Mat4& cfo = view.camera_from_object;
    return {lane::transform_vector(cfo, square ? Vec3(2, 0, 0) : Vec3(2 * g, 0, 0)),
            lane::transform_vector(cfo, square ? Vec3(0, -2, 0) : Vec3(0, 2 * g, 0)),
            lane::normalize(lane::transform_normal_by_inverse(view.object_from_camera, square ? Vec3(0, 0, -1) : Vec3(0, 0, 1)))};
}

// Zeros on the lanes that met nothing, in c components of `a` (a grid where every lane met keeps it).
void zero_misses(const Hits& h, int n, int comps, float (*a)[kLanes]) {
    if (h.all_met) return;
    for (int c = 0; c < comps; ++c)
        for (int l = 0; l < n; ++l) a[c][l] = h.shape[l] != kMiss ? a[c][l] : 0.0f;
}

// The mask and P of a grid where some lane met a shape.
void hit_points(const View& view, int n, Hits& out) {
    const uint8_t* shape = out.shape;
    const float (*po)[kLanes] = out.po;
    // With the last column (0, 0, 0, 1), the homogeneous w is 1 (or 0 from a NaN), and
    // transform_point's division leaves x, y and z as they are: the affine form is exact.
    const Mat4& cfo = view.camera_from_object;
    const bool affine = cfo[0][3] == 0.0f && cfo[1][3] == 0.0f && cfo[2][3] == 0.0f && cfo[3][3] == 1.0f;
    if (affine) {
        for (int c = 0; c < 3; ++c) {
            const float m0 = cfo[0][c], m1 = cfo[1][c], m2 = cfo[2][c], m3 = cfo[3][c];
            float* to = out.P[c];
            for (int l = 0; l < n; ++l) to[l] = lane::saturate(po[0][l] * m0 + po[1][l] * m1 + po[2][l] * m2 + m3);
        }
    } else {
        for (int l = 0; l < n; ++l) {
            const Vec3 P = rsl::transform_point(cfo, Vec3(po[0][l], po[1][l], po[2][l]));
            out.P[0][l] = P.x;
            out.P[1][l] = P.y;
            out.P[2][l] = P.z;
        }
    }
    zero_misses(out, n, 3, out.P);
    out.zeroed = false;
    if (out.all_met) {
        // Every lane met the object: nothing to mask.
        out.any = n > 0;
        std::fill_n(out.mask, n, uint8_t{1});
        return;
    }
    int hits = 0;
    for (int l = 0; l < n; ++l) {
        const bool in = shape[l] != kMiss;
        hits += in ? 1 : 0;
        out.mask[l] = in ? 1 : 0;
    }
    out.any = hits > 0;
}

// u and v: the square's and the ground's from the point, the sphere's from its angles.
void hit_uv(int n, Hits& out) {
    const bool square = out.object == Object::Plane;
    const float g = Scene::kGroundHalf;
    const float (*po)[kLanes] = out.po;
    for (int l = 0; l < n; ++l) {
        const float x = po[0][l], y = po[1][l];
        out.u[l] = square ? (x + 1) * 0.5f : (x + g) / (2 * g);
        out.v[l] = square ? (1 - y) * 0.5f : (y + g) / (2 * g);
    }
    if (!square && out.round) {
        alignas(64) float su[kLanes], sv[kLanes];
        sphere_uv(n, out.shape, po, su, sv);
        for (int l = 0; l < n; ++l) {
            const bool round = out.shape[l] == kSphere;
            out.u[l] = round ? su[l] : out.u[l];
            out.v[l] = round ? sv[l] : out.v[l];
        }
    }
    zero_misses(out, n, 1, &out.u);
    zero_misses(out, n, 1, &out.v);
}

// N and Ng: the flat shapes' normal, and the sphere's from its points. Both normalisations in
// normalize's short form when every lane's length is ordinary (the same bits; checked per grid,
// since a miss's point may be anything).
void hit_normals(const View& view, int n, Hits& out) {
    const bool square = out.object == Object::Plane;
    const Vec3 flat_n = flat_frame(view, square).n;
    const uint8_t* shape = out.shape;
    const float (*po)[kLanes] = out.po;
    if (square || !out.round) {
        for (int c = 0; c < 3; ++c) std::fill_n(out.N[c], n, flat_n[c]);
    } else {
        const Mat4& ofc = view.object_from_camera;
        alignas(64) float nrm[3][kLanes];
        int odd = 0;
        for (int l = 0; l < n; ++l) odd |= lane::ordinary_length(Vec3(po[0][l], po[1][l], po[2][l])) ? 0 : 1;
        const auto unit_points = [&](auto&& normalize) {
            for (int l = 0; l < n; ++l) {
                const Vec3 p = normalize(Vec3(po[0][l], po[1][l], po[2][l]));
                nrm[0][l] = p.x;
                nrm[1][l] = p.y;
                nrm[2][l] = p.z;
            }
        };
        if (odd) unit_points([](const Vec3& v) { return lane::normalize(v); });
        else unit_points([](const Vec3& v) { return lane::normalize_ordinary(v); });
        odd = 0;
        for (int l = 0; l < n; ++l) {
            const Vec3 q = lane::transform_normal_by_inverse(ofc, Vec3(nrm[0][l], nrm[1][l], nrm[2][l]));
            nrm[0][l] = q.x;
            nrm[1][l] = q.y;
            nrm[2][l] = q.z;
            odd |= lane::ordinary_length(q) ? 0 : 1;
        }
        const auto unit_normals = [&](auto&& normalize) {
            for (int l = 0; l < n; ++l) {
                const bool round = shape[l] == kSphere;
                const Vec3 N = normalize(Vec3(nrm[0][l], nrm[1][l], nrm[2][l]));
                out.N[0][l] = round ? N.x : flat_n.x;
                out.N[1][l] = round ? N.y : flat_n.y;
                out.N[2][l] = round ? N.z : flat_n.z;
            }
        };
        if (odd) unit_normals([](const Vec3& v) { return lane::normalize(v); });
        else unit_normals([](const Vec3& v) { return lane::normalize_ordinary(v); });
    }
    zero_misses(out, n, 3, out.N);
    for (int c = 0; c < 3; ++c) std::copy_n(out.N[c], n, out.Ng[c]);
}

// dPdu and dPdv: the flat shapes' constant tangents, and the sphere's from its angles' sines and
// cosines.
void hit_tangents(const View& view, int n, Hits& out) {
    const bool square = out.object == Object::Plane;
    const FlatFrame flat = flat_frame(view, square);
    if (square || !out.round) {
        for (int c = 0; c < 3; ++c) {
            std::fill_n(out.dPdu[c], n, flat.dpdu[c]);
            std::fill_n(out.dPdv[c], n, flat.dpdv[c]);
        }
    } else {
        const Mat4& cfo = view.camera_from_object;
        const uint8_t* shape = out.shape;
        alignas(64) float ct[kLanes], st[kLanes], cp[kLanes], sp[kLanes];
        sphere_trig(n, shape, out.po, ct, st, cp, sp);
        for (int l = 0; l < n; ++l) {
            const bool round = shape[l] == kSphere;
            const Vec3 dpdu = lane::transform_vector(cfo, Vec3(-ct[l] * sp[l], ct[l] * cp[l], 0.0f) * (2 * kPi));
            out.dPdu[0][l] = round ? dpdu.x : flat.dpdu.x;
            out.dPdu[1][l] = round ? dpdu.y : flat.dpdu.y;
            out.dPdu[2][l] = round ? dpdu.z : flat.dpdu.z;
        }
        for (int l = 0; l < n; ++l) {
            const bool round = shape[l] == kSphere;
            const Vec3 dpdv = lane::transform_vector(cfo, Vec3(-st[l] * cp[l], -st[l] * sp[l], ct[l]) * kPi);
            out.dPdv[0][l] = round ? dpdv.x : flat.dpdv.x;
            out.dPdv[1][l] = round ? dpdv.y : flat.dpdv.y;
            out.dPdv[2][l] = round ? dpdv.z : flat.dpdv.z;
        }
    }
    zero_misses(out, n, 3, out.dPdu);
    zero_misses(out, n, 3, out.dPdv);
}

// A grid that meets nothing: mask 0 and zeros in every global, written only when the grid before
// left something else (so a run of empty grids beside the object costs one clearing). Nothing
// shades it; its footprint, if ever asked for, comes from those zeros as a miss's does.
void clear_hits(int n, Hits& out) {
    out.any = false;
    out.have = kPartsBeyondFootprint;
    if (out.zeroed && out.zeroed_lanes >= n) return;
    std::fill_n(out.mask, n, uint8_t{0});
    for (float (*a)[kLanes] : {out.P, out.N, out.Ng, out.dPdu, out.dPdv})
        for (int c = 0; c < 3; ++c) std::fill_n(a[c], n, 0.0f);
    std::fill_n(out.u, n, 0.0f);
    std::fill_n(out.v, n, 0.0f);
    out.zeroed = true;
    out.zeroed_lanes = n;
}

// How many lanes met anything, and how many the sphere.
void count_shapes(int n, const uint8_t* shape, int& met, int& round) {
    int m = 0, r = 0;
    for (int l = 0; l < n; ++l) {
        m += shape[l] != kMiss ? 1 : 0;
        r += shape[l] == kSphere ? 1 : 0;
    }
    met = m;
    round = r;
}

void footprint(const Rays& rays, float cell_x, float cell_y, Hits& h);  // below

// stage::complete (a name of its own: the stage's, found by argument-dependent lookup, would be
// as near as this target's).
void add_parts(const View& view, const Rays& rays, float cell_x, float cell_y, unsigned parts, Hits& out) {
    unsigned want = parts & ~out.have;
    if (want & kPartFootprint) want |= (kPartNormals | kPartTangents) & ~out.have;
    if (want == 0) return;
    const int n = rays.lanes;
    if (want & kPartUV) hit_uv(n, out);
    if (want & kPartNormals) hit_normals(view, n, out);
    if (want & kPartTangents) hit_tangents(view, n, out);
    if (want & kPartFootprint) footprint(rays, cell_x, cell_y, out);
    out.have |= want;
}

void hit(const View& view, Object object, const Rays& rays, Hits& out, unsigned parts) {
    const int n = rays.lanes;
    out.object = object;
    // Met into local arrays (which the vectoriser knows alias nothing, as the Hits' own might the
    // rays for all it can tell), then kept in the hits for the parts worked out later.
    alignas(64) uint8_t shape[kLanes];
    alignas(64) float po[3][kLanes];
    if (object == Object::Plane) meet_square(view.pos, rays, shape, po);
    else if (object == Object::SpherePlane) meet_sphere<true>(view.pos, rays, shape, po);
    else meet_sphere<false>(view.pos, rays, shape, po);
    int met = 0, round = 0;
    count_shapes(n, shape, met, round);
    if (met == 0) return clear_hits(n, out);
    std::copy_n(shape, n, out.shape);
    for (int c = 0; c < 3; ++c) std::copy_n(po[c], n, out.po[c]);
    out.round = round > 0;
    out.all_met = met == n;
    out.have = 0;
    hit_points(view, n, out);
    add_parts(view, rays, 0.0f, 0.0f, parts & ~kPartFootprint, out);
}

// How u and v change across a sample's share of the image (its cell: `cell_x` by `cell_y`
// image-plane units, the pixel divided among the strata), from the ray differentials of the hit
// (Igehy 1999): in camera space the eye is at the origin and the ray through image-plane point
// (cx, cy) runs along d = (cx, cy, 1), so P = P.z d, and moving the image point by e moves the hit,
// within its tangent plane, by P.z (e - d (Ng . e) / (Ng . d)). That motion is then written in
// dPdu and dPdv (least squares). A change beyond the whole parameter range (at the pole, where
// dPdu vanishes, and edge-on, where Ng . d does) is taken as the whole range, 1.
void footprint(const Rays& rays, float cell_x, float cell_y, Hits& h) {
    const int n = rays.lanes;
    // Finite: clamped to the whole range; not finite: the whole range.
    const auto bound = [](float x) {
        const float c = x < -1.0f ? -1.0f : (1.0f < x ? 1.0f : x);
        return std::fabs(x) <= FLT_MAX ? c : 1.0f;
    };
    const Vec3 ex(cell_x, 0.0f, 0.0f), ey(0.0f, cell_y, 0.0f);
    for (int l = 0; l < n; ++l) {
        const Vec3 P(h.P[0][l], h.P[1][l], h.P[2][l]);
        const Vec3 Ng(h.Ng[0][l], h.Ng[1][l], h.Ng[2][l]);
        const Vec3 dPdu(h.dPdu[0][l], h.dPdu[1][l], h.dPdu[2][l]);
        const Vec3 dPdv(h.dPdv[0][l], h.dPdv[1][l], h.dPdv[2][l]);
        const Vec3 d = P * lane::safe_div(1.0f, P.z);
        const float nd = lane::dot(Ng, d);
        const float a = lane::dot(dPdu, dPdu), b = lane::dot(dPdu, dPdv), c = lane::dot(dPdv, dPdv);
        const float det = a * c - b * b;
        const bool solvable = det > 1e-12f * a * c;
        const Vec3 dPx = (ex - d * lane::safe_div(lane::dot(Ng, ex), nd)) * P.z;
        const Vec3 dPy = (ey - d * lane::safe_div(lane::dot(Ng, ey), nd)) * P.z;
        const float pux = lane::dot(dPdu, dPx), pvx = lane::dot(dPdv, dPx);
        const float puy = lane::dot(dPdu, dPy), pvy = lane::dot(dPdv, dPy);
        const float ux = bound(solvable ? (c * pux - b * pvx) / det : a > 0 ? pux / a : 1.0f);
        const float vx = bound(solvable ? (a * pvx - b * pux) / det : c > 0 ? pvx / c : 1.0f);
        const float uy = bound(solvable ? (c * puy - b * pvy) / det : a > 0 ? puy / a : 1.0f);
        const float vy = bound(solvable ? (a * pvy - b * puy) / det : c > 0 ? pvy / c : 1.0f);
        h.foot[0][l] = ux;
        h.foot[1][l] = vx;
        h.foot[2][l] = uy;
        h.foot[3][l] = vy;
        h.foot[4][l] = 0.5f - rays.jx[l];
        h.foot[5][l] = 0.5f - rays.jy[l];
        // du, dv: how far u and v reach across the sample's footprint (the length of their change
        // along the image's two axes, so filterwidth(u) == du).
        h.du[l] = std::sqrt(ux * ux + uy * uy);
        h.dv[l] = std::sqrt(vx * vx + vy * vy);
    }
}
