// coverage: the cells' coverage by the object's outline and the blend by it (included once per SIMD
// target by stages/coverage.cpp). In double, with one order of operations, so every build gives
// the same bits; only the cells an edge crosses are clipped.

// The box |x| <= hx, |y| <= hy (about the cell's centre) clipped by the half-planes
// s + a x + b y >= 0 (line[i] = {a, b, s}): the covered fraction and the part's centroid.
double clip_cell(const double (*line)[3], int n, double hx, double hy, double centroid[2]) {
    // A convex polygon clipped by n lines has at most 4 + n corners.
    double px[12] = {-hx, hx, hx, -hx}, py[12] = {-hy, -hy, hy, hy};
    double qx[12], qy[12];
    int m = 4;
    for (int i = 0; i < n && m > 0; ++i) {
        const double a = line[i][0], b = line[i][1], s = line[i][2];
        int k = 0;
        for (int j = 0; j < m; ++j) {
            const int j1 = j + 1 == m ? 0 : j + 1;
            const double e0 = s + a * px[j] + b * py[j], e1 = s + a * px[j1] + b * py[j1];
            if (e0 >= 0) {
                qx[k] = px[j];
                qy[k] = py[j];
                ++k;
            }
            if ((e0 >= 0) != (e1 >= 0)) {
                const double t = e0 / (e0 - e1);
                qx[k] = px[j] + (px[j1] - px[j]) * t;
                qy[k] = py[j] + (py[j1] - py[j]) * t;
                ++k;
            }
        }
        m = k;
        for (int j = 0; j < m; ++j) {
            px[j] = qx[j];
            py[j] = qy[j];
        }
    }
    // The shoelace area and the centroid of the polygon left.
    double twice = 0, cx = 0, cy = 0;
    for (int j = 0; j < m; ++j) {
        const int j1 = j + 1 == m ? 0 : j + 1;
        const double w = px[j] * py[j1] - px[j1] * py[j];
        twice += w;
        cx += (px[j] + px[j1]) * w;
        cy += (py[j] + py[j1]) * w;
    }
    const bool some = twice > 0;
    centroid[0] = some ? cx / (3 * twice) : 0.0;
    centroid[1] = some ? cy / (3 * twice) : 0.0;
    const double f = some ? 0.5 * twice / (4 * hx * hy) : 0.0;
    return f < 1 ? f : 1.0;
}

void coverage(const Outline& o, const RayFrame& f, int x0, int y0, int tw, int sample, Rays& rays, float* cover) {
    const int lanes = rays.lanes;
    if (o.kind == Outline::Kind::None) {
        for (int l = 0; l < lanes; ++l) cover[l] = 1.0f;
        return;
    }
    const double hx = o.half_x, hy = o.half_y;
    const int stx = sample % f.sx, sty = sample / f.sx;
    const double fw = f.width, fh = f.height, fsx = f.sx, fsy = f.sy;
    for (int l = 0; l < lanes; ++l) {
        // The centre of the lane's stratum on the image plane (camera_rays' mapping).
        const double film_x = (x0 + l % tw) + (stx + 0.5) / fsx, film_y = (y0 + l / tw) + (sty + 0.5) / fsy;
        const double bx = (2 * film_x / fw - 1) * f.scale * f.ax, by = (1 - 2 * film_y / fh) * f.scale / f.ay;
        double lines[4][3];
        int n = 0;
        bool inside = true, outside = false;
        if (o.kind == Outline::Kind::Square) {
            for (int i = 0; i < 4; ++i) {
                const double a = o.line[i][0], b = o.line[i][1];
                const double s = a * bx + b * by + o.line[i][2];
                const double reach = std::fabs(a) * hx + std::fabs(b) * hy;
                outside = outside || s <= -reach;
                if (s < reach) {
                    inside = false;
                    lines[n][0] = a;
                    lines[n][1] = b;
                    lines[n][2] = s;
                    ++n;
                }
            }
        } else {
            // The rays d = (x, y, 1) that meet the sphere: (d . c)^2 - |d|^2 k >= 0 with d . c > 0.
            // Near the silhouette that cone is, to first order, the line g(p) + grad g . (q - p) = 0
            // for g = (d . c)^2 - |d|^2 k, whose value over |grad g| is the distance from the line.
            const double* c = o.centre;
            const double dc = bx * c[0] + by * c[1] + c[2];
            const double g = dc * dc - (bx * bx + by * by + 1) * o.k;
            const double gx = 2 * dc * c[0] - 2 * o.k * bx, gy = 2 * dc * c[1] - 2 * o.k * by;
            const double len = std::sqrt(gx * gx + gy * gy);
            const double a = len > 0 ? gx / len : 1.0, b = len > 0 ? gy / len : 0.0;
            const double s = len > 0 ? g / len : (g >= 0 ? 1e30 : -1e30);
            const double reach = std::fabs(a) * hx + std::fabs(b) * hy;
            inside = dc > 0 && s >= reach;
            outside = dc <= 0 || s <= -reach;
            lines[0][0] = a;
            lines[0][1] = b;
            lines[0][2] = s;
            n = 1;
        }
        if (outside || inside) {
            cover[l] = outside ? 0.0f : 1.0f;
            continue;
        }
        double centroid[2];
        const double part = clip_cell(lines, n, hx, hy, centroid);
        cover[l] = static_cast<float>(part);
        if (!(part > 0)) continue;
        // Shaded where the covered part's centre of area lies.
        const float cx = static_cast<float>(bx + centroid[0]), cy = static_cast<float>(by + centroid[1]);
        const Vec3 dir = rsl::normalize(f.forward + f.right * cx + f.up * cy);
        rays.d[0][l] = dir.x;
        rays.d[1][l] = dir.y;
        rays.d[2][l] = dir.z;
    }
}

void blend_coverage(const float* cover, int lanes, const float (*behind)[kLanes], Samples& s) {
    for (int l = 0; l < lanes; ++l) {
        const float k = cover[l];
        const bool part = k < 1.0f;
        for (int c = 0; c < 3; ++c) s.rgb[c][l] = part ? k * s.rgb[c][l] + (1.0f - k) * behind[c][l] : s.rgb[c][l];
        s.alpha[l] = part ? k * s.alpha[l] : s.alpha[l];
    }
}
