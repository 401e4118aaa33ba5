// Cube-map environments: face projection, cross layouts, mip levels and filtered lookups.
#include "runtime/render/cube_map.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace mortar::render {

namespace {

// Each face as three axes of its plane (OpenGL's cube-map table, which follows RenderMan's):
// for a direction R, sc = a.R, tc = b.R and ma = c.R (the major axis), and the face coordinates
// are u = sc / ma, v = tc / ma. Since a, b and c are orthonormal, c + u a + v b points back
// through (u, v).
struct FaceAxes {
    float a[3], b[3], c[3];
};
constexpr FaceAxes kAxes[kCubeFaces] = {
    {{0, 0, -1}, {0, -1, 0}, {1, 0, 0}},   // +x: right is -z, down is -y
    {{0, 0, 1}, {0, -1, 0}, {-1, 0, 0}},   // -x: right is +z, down is -y
    {{1, 0, 0}, {0, 0, 1}, {0, 1, 0}},     // +y: right is +x, down is +z
    {{1, 0, 0}, {0, 0, -1}, {0, -1, 0}},   // -y: right is +x, down is -z
    {{1, 0, 0}, {0, -1, 0}, {0, 0, 1}},    // +z: right is +x, down is -y
    {{-1, 0, 0}, {0, -1, 0}, {0, 0, -1}},  // -z: right is -x, down is -y
};

float dot(const float* p, const float* q) { return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]; }

// Where each face sits in a cross, in face-sized cells (column, row), and whether it is stored
// turned by 180 degrees.
struct Cell {
    int col, row;
    bool turned;
};
constexpr Cell kHorizontal[kCubeFaces] = {{2, 1, false}, {0, 1, false}, {1, 0, false},
                                          {1, 2, false}, {1, 1, false}, {3, 1, false}};
constexpr Cell kVertical[kCubeFaces] = {{2, 1, false}, {0, 1, false}, {1, 0, false},
                                        {1, 2, false}, {1, 1, false}, {1, 3, true}};

// Anisotropic footprints are covered by at most this many trilinear probes along the long axis.
constexpr int kMaxProbes = 8;

}  // namespace

CrossLayout cross_layout(int width, int height, std::string& error) {
    if (width <= 0 || height <= 0) return CrossLayout::None;
    const double aspect = static_cast<double>(width) / height;
    auto near = [&](double want) { return std::fabs(aspect / want - 1.0) < 0.01; };
    if (near(4.0 / 3.0)) {
        if (width % 4 == 0 && width / 4 * 3 == height) return CrossLayout::Horizontal;
        error = fmt::format("a {}x{} image looks like a horizontal cube cross, but its sides are not 4n x 3n", width, height);
    } else if (near(3.0 / 4.0)) {
        if (width % 3 == 0 && width / 3 * 4 == height) return CrossLayout::Vertical;
        error = fmt::format("a {}x{} image looks like a vertical cube cross, but its sides are not 3n x 4n", width, height);
    }
    return CrossLayout::None;
}

std::array<std::vector<float>, kCubeFaces> split_cross(CrossLayout layout, const float* pixels, int width, int height,
                                                       int channels) {
    std::array<std::vector<float>, kCubeFaces> faces;
    if (layout == CrossLayout::None) return faces;
    const int n = layout == CrossLayout::Horizontal ? width / 4 : width / 3;
    const Cell* cells = layout == CrossLayout::Horizontal ? kHorizontal : kVertical;
    const size_t ch = static_cast<size_t>(channels);
    for (int f = 0; f < kCubeFaces; ++f) {
        faces[f].resize(static_cast<size_t>(n) * static_cast<size_t>(n) * ch);
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const int si = cells[f].turned ? n - 1 - i : i, sj = cells[f].turned ? n - 1 - j : j;
                const int x = cells[f].col * n + si, y = cells[f].row * n + sj;
                if (x >= width || y >= height) continue;
                const float* src = pixels + (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * ch;
                std::copy(src, src + ch, faces[f].begin() + static_cast<std::ptrdiff_t>((static_cast<size_t>(j) * n + i) * ch));
            }
    }
    return faces;
}

CubeMap::CubeMap(std::array<std::vector<float>, kCubeFaces> faces, int size, int channels)
    : m_size(size), m_channels(channels) {
    const size_t ch = static_cast<size_t>(channels);
    for (int f = 0; f < kCubeFaces; ++f) {
        std::vector<Level>& levels = m_levels[f];
        levels.push_back(Level{size, std::move(faces[f])});
        while (levels.back().size > 1) {
            const Level& fine = levels.back();
            Level coarse;
            coarse.size = fine.size / 2;
            coarse.texels.resize(static_cast<size_t>(coarse.size) * static_cast<size_t>(coarse.size) * ch);
            auto at = [&](int i, int j) {
                i = std::min(i, fine.size - 1);
                j = std::min(j, fine.size - 1);
                return &fine.texels[(static_cast<size_t>(j) * static_cast<size_t>(fine.size) + static_cast<size_t>(i)) * ch];
            };
            for (int j = 0; j < coarse.size; ++j)
                for (int i = 0; i < coarse.size; ++i)
                    for (size_t c = 0; c < ch; ++c)
                        coarse.texels[(static_cast<size_t>(j) * static_cast<size_t>(coarse.size) + static_cast<size_t>(i)) * ch + c] =
                            0.25f * (at(2 * i, 2 * j)[c] + at(2 * i + 1, 2 * j)[c] + at(2 * i, 2 * j + 1)[c] +
                                     at(2 * i + 1, 2 * j + 1)[c]);
            levels.push_back(std::move(coarse));
        }
    }
}

int CubeMap::project(const float d[3], float& u, float& v) {
    const float ax = std::fabs(d[0]), ay = std::fabs(d[1]), az = std::fabs(d[2]);
    int face;
    if (ax >= ay && ax >= az) face = d[0] >= 0 ? 0 : 1;
    else if (ay >= az) face = d[1] >= 0 ? 2 : 3;
    else face = d[2] >= 0 ? 4 : 5;
    const FaceAxes& f = kAxes[face];
    const float ma = dot(f.c, d);
    u = ma > 0 ? dot(f.a, d) / ma : 0.0f;
    v = ma > 0 ? dot(f.b, d) / ma : 0.0f;
    return face;
}

void CubeMap::direction(int face, float u, float v, float d[3]) {
    const FaceAxes& f = kAxes[face];
    for (int k = 0; k < 3; ++k) d[k] = f.c[k] + u * f.a[k] + v * f.b[k];
}

// Texel (i, j) of a face's level; indices off the face continue onto the neighbouring face (the
// texel whose centre the extended plane's texel centre points at), so bilinear filtering and wide
// footprints cross edges and corners seamlessly.
const float* CubeMap::texel(int face, int level, int i, int j) const {
    const Level* l = &m_levels[face][static_cast<size_t>(level)];
    const int n = l->size;
    if (i < 0 || j < 0 || i >= n || j >= n) {
        float d[3], u, v;
        direction(face, 2.0f * (static_cast<float>(i) + 0.5f) / static_cast<float>(n) - 1.0f,
                  2.0f * (static_cast<float>(j) + 0.5f) / static_cast<float>(n) - 1.0f, d);
        face = project(d, u, v);
        l = &m_levels[face][static_cast<size_t>(level)];
        i = std::clamp(static_cast<int>(std::floor((u + 1.0f) * 0.5f * static_cast<float>(n))), 0, n - 1);
        j = std::clamp(static_cast<int>(std::floor((v + 1.0f) * 0.5f * static_cast<float>(n))), 0, n - 1);
    }
    return &l->texels[(static_cast<size_t>(j) * static_cast<size_t>(n) + static_cast<size_t>(i)) * static_cast<size_t>(m_channels)];
}

// Adds weight times the bilinear value at (u, v) of the face's level to acc (every channel).
void CubeMap::bilinear(int face, float u, float v, int level, float weight, float* acc) const {
    const float n = static_cast<float>(m_levels[face][static_cast<size_t>(level)].size);
    const float x = std::clamp((u + 1.0f) * 0.5f * n - 0.5f, -1.0f, n), y = std::clamp((v + 1.0f) * 0.5f * n - 0.5f, -1.0f, n);
    const float fx = std::floor(x), fy = std::floor(y);
    const int i = static_cast<int>(fx), j = static_cast<int>(fy);
    const float tx = x - fx, ty = y - fy;
    const float w[4] = {(1 - tx) * (1 - ty), tx * (1 - ty), (1 - tx) * ty, tx * ty};
    const float* t[4] = {texel(face, level, i, j), texel(face, level, i + 1, j), texel(face, level, i, j + 1),
                         texel(face, level, i + 1, j + 1)};
    for (int c = 0; c < m_channels; ++c) acc[c] += weight * (w[0] * t[0][c] + w[1] * t[1][c] + w[2] * t[2][c] + w[3] * t[3][c]);
}

void CubeMap::lookup(const TextureOptions& o, int channels, const TextureLookup& at, float* out) const {
    for (int c = 0; c < channels; ++c) out[c] = o.fill;
    const float* R = at.R;
    if (!std::isfinite(R[0]) || !std::isfinite(R[1]) || !std::isfinite(R[2]) || dot(R, R) <= 0.0f) return;
    float u, v;
    const int face = project(R, u, v);
    const FaceAxes& f = kAxes[face];
    const float ma = dot(f.c, R);
    // How (u, v) change across the footprint: the derivative of (a.R / c.R, b.R / c.R).
    auto change = [&](const float* dR, float scale, float& du, float& dv) {
        const float dc = dot(f.c, dR);
        du = scale * (dot(f.a, dR) - u * dc) / ma;
        dv = scale * (dot(f.b, dR) - v * dc) / ma;
        if (!std::isfinite(du) || !std::isfinite(dv)) du = dv = 0;
    };
    float xu, xv, yu, yv;
    change(at.dRdx, o.swidth, xu, xv);
    change(at.dRdy, o.twidth, yu, yv);
    const float lx = std::hypot(xu, xv), ly = std::hypot(yu, yv);
    const float axis_u = lx >= ly ? xu : yu, axis_v = lx >= ly ? xv : yv;
    // "blur" is a fraction of the map's width, as for a lat-long map: of a full turn, which
    // near a face's centre is 2 pi face units.
    const float blur = std::isfinite(o.blur) && o.blur > 0 ? o.blur * 6.2831853f : 0.0f;
    const float major = std::max(lx, ly) + blur, minor = std::min(lx, ly) + blur;
    const float texels_per_unit = 0.5f * static_cast<float>(m_size);
    int probes = 1;
    if (major * texels_per_unit > 1.0f)
        probes = minor > 0 ? static_cast<int>(std::min<float>(kMaxProbes, std::ceil(major / minor))) : kMaxProbes;
    // Each probe covers the minor width, or its share of the major axis when probes run out.
    const float width = std::max(minor, major / static_cast<float>(probes)) * texels_per_unit;
    const int top = static_cast<int>(m_levels[0].size()) - 1;
    const float lod = width > 1.0f ? std::min(std::log2(width), static_cast<float>(top)) : 0.0f;
    const int l0 = static_cast<int>(lod), l1 = std::min(l0 + 1, top);
    const float t = lod - static_cast<float>(l0);

    float small[16] = {};
    std::vector<float> large;
    float* acc = small;
    if (m_channels > 16) {
        large.assign(static_cast<size_t>(m_channels), 0.0f);
        acc = large.data();
    }
    const float share = 1.0f / static_cast<float>(probes);
    for (int k = 0; k < probes; ++k) {
        const float s = probes > 1 ? (static_cast<float>(k) + 0.5f) * share - 0.5f : 0.0f;
        int pf = face;
        float pu = u + s * axis_u, pv = v + s * axis_v;
        if (probes > 1) {
            float d[3];
            direction(face, pu, pv, d);
            pf = project(d, pu, pv);
        }
        bilinear(pf, pu, pv, l0, share * (1 - t), acc);
        if (t > 0) bilinear(pf, pu, pv, l1, share * t, acc);
    }
    // first_channel comes from the shader ("__channel"): compared, never added to, so that any
    // int stays defined.
    for (int c = 0; c < channels; ++c)
        if (o.first_channel >= 0 && o.first_channel < m_channels - c) out[c] = acc[o.first_channel + c];
}

}  // namespace mortar::render
