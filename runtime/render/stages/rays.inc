// rays: the camera ray of each lane (included once per SIMD target by stages/lanes.cpp).

void camera_rays(const RayFrame& f, int x0, int y0, int tw, int th, int sample, Rays& out) {
    const int stx = sample % f.sx, sty = sample / f.sx;
    const int lanes = tw * th;
    out.lanes = lanes;
    // The place in the stratum: its centre, or hashed from the pixel and the sample.
    if (f.jitter) {
        for (int l = 0; l < lanes; ++l) {
            const uint32_t pix = static_cast<uint32_t>((y0 + l / tw) * f.width + x0 + l % tw);
            out.jx[l] = hash_unit(hash3(f.seed, pix, static_cast<uint32_t>(sample) * 2));
            out.jy[l] = hash_unit(hash3(f.seed, pix, static_cast<uint32_t>(sample) * 2 + 1));
        }
    } else {
        for (int l = 0; l < lanes; ++l) out.jx[l] = out.jy[l] = 0.5f;
    }
    const float fsx = static_cast<float>(f.sx), fsy = static_cast<float>(f.sy);
    const float fw = static_cast<float>(f.width), fh = static_cast<float>(f.height);
    const float sxf = static_cast<float>(stx), syf = static_cast<float>(sty);
    for (int j = 0; j < th; ++j) {
        const float py = static_cast<float>(y0 + j);
        for (int i = 0; i < tw; ++i) {
            const int l = j * tw + i;
            out.film_x[l] = static_cast<float>(x0 + i) + (sxf + out.jx[l]) / fsx;
            out.film_y[l] = py + (syf + out.jy[l]) / fsy;
        }
    }
    // The image-plane point through the film position, then the normalised direction to it (in
    // normalize's short form when every lane's length is ordinary, as it is but for absurd frames).
    int odd = 0;
    for (int l = 0; l < lanes; ++l) {
        const float fx = out.film_x[l] / fw, fy = out.film_y[l] / fh;
        const float cx = (2 * fx - 1) * f.scale * f.ax;
        const float cy = (1 - 2 * fy) * f.scale / f.ay;
        const Vec3 q = f.forward + f.right * cx + f.up * cy;
        out.d[0][l] = q.x;
        out.d[1][l] = q.y;
        out.d[2][l] = q.z;
        odd |= lane::ordinary_length(q) ? 0 : 1;
    }
    const auto unit = [&](auto&& normalize) {
        for (int l = 0; l < lanes; ++l) {
            const Vec3 dir = normalize(Vec3(out.d[0][l], out.d[1][l], out.d[2][l]));
            out.d[0][l] = dir.x;
            out.d[1][l] = dir.y;
            out.d[2][l] = dir.z;
        }
    };
    if (odd) unit([](const Vec3& q) { return lane::normalize(q); });
    else unit([](const Vec3& q) { return lane::normalize_ordinary(q); });
}
