// environment() on cube maps: six face files and the two crosses, written at test time from one
// analytic sky, must agree with the lat-long map of the same sky (read by OpenImageIO) and with the
// sky itself, across faces, edges and corners; six labelled faces check the orientation table;
// wide footprints filter instead of aliasing; broken cube maps warn once and give the fill value.
#include <climits>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include <unistd.h>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "compiler/frontend.h"
#include "runtime/grid.h"
#include "runtime/render/cube_map.h"
#include "runtime/render/image_io.h"

using namespace mortar;

namespace {

struct Dir {
    double x, y, z;
};

Dir normalized(Dir d) {
    double l = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    return {d.x / l, d.y / l, d.z / l};
}

// The analytic sky: a gradient from the horizon to the zenith plus four coloured lobes, one on a
// face centre, one over a cube edge, one over a corner and one near the pole.
void sky(Dir d, float rgb[3]) {
    d = normalized(d);
    double r = 0.35 + 0.15 * d.y + 0.05 * d.x, g = 0.45 + 0.25 * d.y - 0.05 * d.z, b = 0.6 + 0.3 * d.y * d.y;
    struct Lobe {
        Dir c;
        double r, g, b;
    };
    static const Lobe lobes[] = {{{0, 0, -1}, 0.8, 0.1, 0.1},
                                 {{0.7071, 0, 0.7071}, 0.1, 0.7, 0.2},
                                 {{0.5774, 0.5774, 0.5774}, 0.6, 0.5, 0.0},
                                 {{0.2, -0.98, 0.0}, 0.2, 0.2, 0.9}};
    for (const Lobe& l : lobes) {
        Dir c = normalized(l.c);
        double w = std::exp((d.x * c.x + d.y * c.y + d.z * c.z - 1.0) / 0.08);
        r += l.r * w;
        g += l.g * w;
        b += l.b * w;
    }
    rgb[0] = static_cast<float>(r);
    rgb[1] = static_cast<float>(g);
    rgb[2] = static_cast<float>(b);
}

// The RenderMan / OpenGL face table, written out face by face: the direction through (u, v) of a
// face, u to the right and v down its image, both in [-1, 1].
Dir face_direction(int face, double u, double v) {
    switch (face) {
    case 0: return {1, -v, -u};   // +x
    case 1: return {-1, -v, u};   // -x
    case 2: return {u, 1, v};     // +y
    case 3: return {u, -1, -v};   // -y
    case 4: return {u, -v, 1};    // +z
    default: return {-u, -v, -1};  // -z
    }
}

const char* const kSuffix[6] = {"px", "nx", "py", "ny", "pz", "nz"};

void write(const std::string& path, int w, int h, int channels, const std::vector<float>& px, OIIO::TypeDesc type) {
    auto out = OIIO::ImageOutput::create(path);
    ASSERT_TRUE(out) << path;
    OIIO::ImageSpec spec(w, h, channels, type);
    ASSERT_TRUE(out->open(path, spec) && out->write_image(OIIO::TypeDesc::FLOAT, px.data()) && out->close()) << path;
}

using Face = std::vector<float>;  // n x n x 3

// Horizontal cross (4 x 3 faces): +y over +z; -x, +z, +x, -z across the middle; -y under +z.
// Vertical cross (3 x 4): the same top three rows, then -z under -y, turned by 180 degrees.
std::vector<float> cross(const std::vector<Face>& faces, int n, bool vertical, int& w, int& h) {
    w = vertical ? 3 * n : 4 * n;
    h = vertical ? 4 * n : 3 * n;
    std::vector<float> px(static_cast<size_t>(w * h * 3), 0.0f);
    struct Cell {
        int face, col, row;
        bool turned;
    };
    std::vector<Cell> cells = {{2, 1, 0, false}, {1, 0, 1, false}, {4, 1, 1, false}, {0, 2, 1, false}, {3, 1, 2, false}};
    cells.push_back(vertical ? Cell{5, 1, 3, true} : Cell{5, 3, 1, false});
    for (const Cell& c : cells)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                int fi = c.turned ? n - 1 - i : i, fj = c.turned ? n - 1 - j : j;
                for (int k = 0; k < 3; ++k)
                    px[static_cast<size_t>(((c.row * n + j) * w + c.col * n + i) * 3 + k)] =
                        faces[static_cast<size_t>(c.face)][static_cast<size_t>((fj * n + fi) * 3 + k)];
            }
    return px;
}

// The maps, all made from one function of direction: a lat-long map (OpenImageIO's convention,
// +y up: s = atan2(-x, z) / 2pi + 1/2, t = 1/2 - elevation / pi), six faces and both crosses.
struct Maps {
    std::filesystem::path dir = std::filesystem::temp_directory_path() / ("mortar_cube_" + std::to_string(::getpid()));
    std::string latlong, faces, hcross, vcross;
    static constexpr int kFace = 128, kLatW = 512, kLatH = 256;

    template <class F> Maps(F value, const std::string& name, OIIO::TypeDesc type, const std::string& ext) {
        std::filesystem::create_directories(dir);
        latlong = (dir / (name + "_latlong" + ext)).string();
        faces = (dir / (name + "_%s" + ext)).string();
        hcross = (dir / (name + "_hcross" + ext)).string();
        vcross = (dir / (name + "_vcross" + ext)).string();
        std::vector<float> ll(static_cast<size_t>(kLatW * kLatH * 3));
        for (int j = 0; j < kLatH; ++j)
            for (int i = 0; i < kLatW; ++i) {
                double phi = ((i + 0.5) / kLatW - 0.5) * 2 * M_PI, elev = (0.5 - (j + 0.5) / kLatH) * M_PI;
                value(Dir{-std::cos(elev) * std::sin(phi), std::sin(elev), std::cos(elev) * std::cos(phi)},
                      &ll[static_cast<size_t>((j * kLatW + i) * 3)]);
            }
        write(latlong, kLatW, kLatH, 3, ll, type);
        std::vector<Face> fs(6, Face(static_cast<size_t>(kFace * kFace * 3)));
        for (int f = 0; f < 6; ++f) {
            for (int j = 0; j < kFace; ++j)
                for (int i = 0; i < kFace; ++i)
                    value(face_direction(f, 2 * (i + 0.5) / kFace - 1, 2 * (j + 0.5) / kFace - 1),
                          &fs[static_cast<size_t>(f)][static_cast<size_t>((j * kFace + i) * 3)]);
            write((dir / (name + "_" + kSuffix[f] + ext)).string(), kFace, kFace, 3, fs[static_cast<size_t>(f)], type);
        }
        int w, h;
        std::vector<float> c = cross(fs, kFace, false, w, h);
        write(hcross, w, h, 3, c, type);
        c = cross(fs, kFace, true, w, h);
        write(vcross, w, h, 3, c, type);
    }
    ~Maps() {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
    }
};

struct WithTextures : ShadingServices {
    std::unique_ptr<TextureSource> source = render::make_texture_source();
    const TextureSource* textures() const override { return source.get(); }
};

// environment(map, dir) through a shader, 256 directions per grid, with no footprint (the four-
// direction form with four equal directions), so the lookups are point samples.
std::vector<float> look_up(const std::string& map, const std::vector<Dir>& dirs, std::vector<std::string>* warnings = nullptr) {
    FrontEnd fe;
    bc::Program prog;
    EXPECT_TRUE(fe.run_text("cube.sl",
                            "surface cube(string sky = \"\"; varying vector dir = 0) {\n"
                            "    Ci = color environment(sky, dir, dir, dir, dir);\n}\n", {}) &&
                fe.generate(prog))
        << fe.report();
    std::vector<float> out;
    WithTextures services;
    for (size_t first = 0; first < dirs.size(); first += kGridSize) {
        std::vector<float> d(3 * kGridSize, 0.0f);
        for (size_t k = 0; k < kGridSize; ++k) {
            Dir v = dirs[std::min(first + k, dirs.size() - 1)];
            d[k] = static_cast<float>(v.x);
            d[k + kGridSize] = static_cast<float>(v.y);
            d[k + 2 * kGridSize] = static_cast<float>(v.z);
        }
        GridOptions opt;
        opt.width = opt.height = 16;
        opt.capture = {"Ci"};
        opt.params = {{"dir", d}};
        opt.string_params = {{"sky", map}};
        GridResult r;
        std::string err;
        EXPECT_TRUE(run_grid(prog, opt, r, err, &services)) << err;
        if (warnings) warnings->insert(warnings->end(), r.warnings.begin(), r.warnings.end());
        const std::vector<float>& ci = r.values[0].second;
        for (size_t k = 0; k < kGridSize && first + k < dirs.size(); ++k) out.insert(out.end(), &ci[k * 3], &ci[k * 3 + 3]);
    }
    return out;
}

// Directions everywhere: random over the sphere, along all twelve cube edges (on them, and a
// fraction of a texel to either side) and at the eight corners.
std::vector<Dir> test_directions() {
    std::vector<Dir> dirs;
    std::mt19937 rng(9);
    std::normal_distribution<double> g;
    for (int k = 0; k < 1500; ++k) dirs.push_back(normalized({g(rng), g(rng), g(rng)}));
    const double offsets[] = {0, 1e-4, -1e-4, 0.004, -0.004, 0.012, -0.012};
    for (int a = 0; a < 3; ++a)
        for (int sb : {-1, 1})
            for (int sc : {-1, 1})
                for (int k = 0; k <= 12; ++k)
                    for (double o : offsets) {
                        double along = -0.96 + 1.92 * k / 12.0;
                        double p[3];
                        p[a] = along;
                        p[(a + 1) % 3] = sb * (1 + o);
                        p[(a + 2) % 3] = sc;
                        dirs.push_back(normalized({p[0], p[1], p[2]}));
                    }
    for (int c = 0; c < 8; ++c)
        for (double o : offsets)
            dirs.push_back(normalized({(c & 1 ? 1 : -1) * (1 + o), (c & 2 ? 1 : -1) * (1 - o), (c & 4 ? 1 : -1) * 1.0}));
    return dirs;
}

float max_diff(const std::vector<float>& a, const std::vector<float>& b) {
    float m = 0;
    for (size_t k = 0; k < a.size() && k < b.size(); ++k) m = std::max(m, std::fabs(a[k] - b[k]));
    return m;
}

}  // namespace

TEST(CubeMap, FacesAndCrossesAgreeWithTheLatLongMapAndTheSky) {
    Maps maps(sky, "sky", OIIO::TypeDesc::FLOAT, ".exr");
    const std::vector<Dir> dirs = test_directions();
    std::vector<float> truth;
    for (const Dir& d : dirs) {
        float rgb[3];
        sky(d, rgb);
        truth.insert(truth.end(), rgb, rgb + 3);
    }
    std::vector<std::string> warnings;
    std::vector<float> ll = look_up(maps.latlong, dirs, &warnings);
    std::vector<float> faces = look_up(maps.faces, dirs, &warnings);
    std::vector<float> hcross = look_up(maps.hcross, dirs, &warnings);
    std::vector<float> vcross = look_up(maps.vcross, dirs, &warnings);
    EXPECT_TRUE(warnings.empty()) << warnings[0];
    ASSERT_EQ(ll.size(), truth.size());
    ASSERT_EQ(faces.size(), truth.size());
    // Point samples of a sky whose lobes span about 0.4 radians, on 128-texel faces and a
    // 512x256 lat-long map (both about 0.012 radians a texel): interpolation errors stay below 0.01
    // of values near 1.
    const float kToSky = 0.01f, kToLatLong = 0.01f;
    std::printf("max |error| against the sky: lat-long %.5f, faces %.5f, horizontal cross %.5f, vertical cross %.5f\n",
                max_diff(ll, truth), max_diff(faces, truth), max_diff(hcross, truth), max_diff(vcross, truth));
    std::printf("max |cube - lat-long|: faces %.5f, horizontal cross %.5f, vertical cross %.5f (%zu directions)\n",
                max_diff(faces, ll), max_diff(hcross, ll), max_diff(vcross, ll), dirs.size());
    EXPECT_LT(max_diff(ll, truth), kToSky);
    EXPECT_LT(max_diff(faces, truth), kToSky);
    EXPECT_LT(max_diff(faces, ll), kToLatLong);
    // The crosses hold the very texels of the six files: the same lookups, bit for bit.
    EXPECT_EQ(hcross, faces);
    EXPECT_EQ(vcross, faces);
}

TEST(CubeMap, FootprintsFilterLikeTheLatLongMap) {
    // The same sky through the texture source directly, with footprints from a tenth of a texel to
    // a few degrees: the cube map and OpenImageIO's lat-long lookup blur the same smooth sky alike.
    Maps maps(sky, "sky", OIIO::TypeDesc::FLOAT, ".exr");
    auto source = render::make_texture_source();
    std::vector<TextureLookup> at;
    std::mt19937 rng(3);
    std::normal_distribution<double> g;
    for (float width : {0.001f, 0.01f, 0.03f, 0.06f})
        for (int k = 0; k < 300; ++k) {
            Dir d = normalized({g(rng), g(rng), g(rng)});
            Dir e = normalized({g(rng), g(rng), g(rng)});
            // Two directions across R (Gram-Schmidt against R, then a cross product).
            double dot = e.x * d.x + e.y * d.y + e.z * d.z;
            Dir t = normalized({e.x - dot * d.x, e.y - dot * d.y, e.z - dot * d.z});
            Dir b = {d.y * t.z - d.z * t.y, d.z * t.x - d.x * t.z, d.x * t.y - d.y * t.x};
            TextureLookup l;
            double R[3] = {d.x, d.y, d.z}, T[3] = {t.x, t.y, t.z}, B[3] = {b.x, b.y, b.z};
            for (int c = 0; c < 3; ++c) {
                l.R[c] = static_cast<float>(R[c]);
                l.dRdx[c] = static_cast<float>(width * T[c]);
                l.dRdy[c] = static_cast<float>(0.5 * width * B[c]);
            }
            at.push_back(l);
        }
    TextureOptions o;
    std::vector<float> ll(at.size() * 3), cube(at.size() * 3);
    std::string error;
    ASSERT_TRUE(source->environment(maps.latlong, o, 3, static_cast<int>(at.size()), at.data(), ll.data(), error)) << error;
    ASSERT_TRUE(source->environment(maps.faces, o, 3, static_cast<int>(at.size()), at.data(), cube.data(), error)) << error;
    float worst = max_diff(ll, cube);
    std::printf("max |cube - lat-long| with footprints up to 0.06 radians: %.5f\n", worst);
    EXPECT_LT(worst, 0.03f);
}

TEST(CubeMap, AWideFootprintAveragesAFineCheckerInsteadOfAliasing) {
    // A checker of 4-texel squares on every face (32 per side). A point sample sees 0 or 1; a
    // footprint many squares wide, round or long and thin, on a face or across an edge or corner,
    // sees their mean, one half.
    auto checker = [](Dir d, float rgb[3]) {
        double ax = std::fabs(d.x), ay = std::fabs(d.y), az = std::fabs(d.z), m = std::max(ax, std::max(ay, az));
        double p = std::floor((d.x / m + 1) * 16) + std::floor((d.y / m + 1) * 16) + std::floor((d.z / m + 1) * 16);
        rgb[0] = rgb[1] = rgb[2] = std::fmod(p, 2.0) == 0 ? 1.0f : 0.0f;
    };
    Maps maps(checker, "checker", OIIO::TypeDesc::FLOAT, ".exr");
    auto source = render::make_texture_source();
    // R, and a direction across it that the footprint's long axis follows.
    std::vector<std::pair<Dir, Dir>> cases;
    for (Dir r : {Dir{0.1, 0.2, 1}, Dir{1, 0.3, -0.2}, Dir{0.3, -1, 0.4}, Dir{1, 0.05, 1.0}, Dir{1, 1, 0.98}})
        for (Dir a : {Dir{1, 0, 0}, Dir{0, 1, 0}, Dir{0, 0, 1}}) {
            r = normalized(r);
            double d = a.x * r.x + a.y * r.y + a.z * r.z;
            if (std::fabs(d) > 0.9) continue;
            cases.emplace_back(r, normalized({a.x - d * r.x, a.y - d * r.y, a.z - d * r.z}));
        }
    TextureOptions o;
    float worst_wide = 0, worst_thin = 0, extremes = 0;
    for (const auto& [r, t] : cases) {
        const Dir b = {r.y * t.z - r.z * t.y, r.z * t.x - r.x * t.z, r.x * t.y - r.y * t.x};
        auto lookup = [&, r = r, t = t](double along, double across) {
            TextureLookup l;
            const double R[3] = {r.x, r.y, r.z}, T[3] = {t.x, t.y, t.z}, B[3] = {b.x, b.y, b.z};
            for (int c = 0; c < 3; ++c) {
                l.R[c] = static_cast<float>(R[c]);
                l.dRdx[c] = static_cast<float>(along * T[c]);
                l.dRdy[c] = static_cast<float>(across * B[c]);
            }
            float rgb[3] = {};
            std::string error;
            EXPECT_TRUE(source->environment(maps.faces, o, 3, 1, &l, rgb, error)) << error;
            return rgb[0];
        };
        extremes = std::max(extremes, std::fabs(lookup(0, 0) - 0.5f));
        // Round: 0.3 radians both ways (near a face's centre about 20 texels, five squares).
        worst_wide = std::max(worst_wide, std::fabs(lookup(0.3, 0.3) - 0.5f));
        // Thin: 0.5 radians along, a hundredth across.
        worst_thin = std::max(worst_thin, std::fabs(lookup(0.5, 0.01) - 0.5f));
    }
    std::printf("checker: point samples within %.3f of 0/1; wide footprints within %.4f of 0.5, thin ones %.4f\n",
                0.5f - extremes, worst_wide, worst_thin);
    EXPECT_GT(extremes, 0.45f);
    EXPECT_LT(worst_wide, 0.08f);
    EXPECT_LT(worst_thin, 0.12f);
}

TEST(CubeMap, EachAxisLandsOnItsFaceTheRightWayUp) {
    // Six 32x32 PNG faces labelled by colour: red is the face's index / 5, green the column
    // (s, 0 at the left) and blue the row (t, 0 at the top) of the texel.
    Maps maps(
        [](Dir d, float rgb[3]) {
            // Recover the face and (u, v) of a texel centre from the table the maps were made with.
            double ax = std::fabs(d.x), ay = std::fabs(d.y), az = std::fabs(d.z);
            int f = ax >= ay && ax >= az ? (d.x > 0 ? 0 : 1) : ay >= az ? (d.y > 0 ? 2 : 3) : (d.z > 0 ? 4 : 5);
            double m = std::max(ax, std::max(ay, az));
            Dir n{d.x / m, d.y / m, d.z / m};
            double u, v;
            switch (f) {
            case 0: u = -n.z, v = -n.y; break;
            case 1: u = n.z, v = -n.y; break;
            case 2: u = n.x, v = n.z; break;
            case 3: u = n.x, v = -n.z; break;
            case 4: u = n.x, v = -n.y; break;
            default: u = -n.x, v = -n.y; break;
            }
            rgb[0] = static_cast<float>(f) / 5.0f;
            rgb[1] = static_cast<float>((u + 1) / 2);
            rgb[2] = static_cast<float>((v + 1) / 2);
        },
        "label", OIIO::TypeDesc::UINT8, ".png");
    // Per face: its axis, the direction to the right in its image and the direction down, as
    // RenderMan and OpenGL lay them out.
    struct Expect {
        Dir axis, right, down;
    };
    const Expect faces[6] = {{{1, 0, 0}, {0, 0, -1}, {0, -1, 0}},  {{-1, 0, 0}, {0, 0, 1}, {0, -1, 0}},
                             {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}},    {{0, -1, 0}, {1, 0, 0}, {0, 0, -1}},
                             {{0, 0, 1}, {1, 0, 0}, {0, -1, 0}},   {{0, 0, -1}, {-1, 0, 0}, {0, -1, 0}}};
    std::vector<Dir> dirs;
    for (const Expect& e : faces) {
        dirs.push_back(e.axis);
        dirs.push_back({e.axis.x + 0.5 * e.right.x, e.axis.y + 0.5 * e.right.y, e.axis.z + 0.5 * e.right.z});
        dirs.push_back({e.axis.x + 0.5 * e.down.x, e.axis.y + 0.5 * e.down.y, e.axis.z + 0.5 * e.down.z});
    }
    for (const std::string& map : {maps.faces, maps.hcross, maps.vcross}) {
        std::vector<float> got = look_up(map, dirs);
        ASSERT_EQ(got.size(), dirs.size() * 3);
        for (int f = 0; f < 6; ++f) {
            const float* centre = &got[static_cast<size_t>(f * 9)];
            const float* right = centre + 3;
            const float* down = centre + 6;
            const std::string where = map + " face " + kSuffix[f];
            for (const float* p : {centre, right, down}) EXPECT_NEAR(p[0], f / 5.0f, 0.01f) << where;
            EXPECT_NEAR(centre[1], 0.5f, 0.01f) << where;
            EXPECT_NEAR(centre[2], 0.5f, 0.01f) << where;
            EXPECT_NEAR(right[1], 0.75f, 0.01f) << where << " (right)";
            EXPECT_NEAR(right[2], 0.5f, 0.01f) << where << " (right)";
            EXPECT_NEAR(down[1], 0.5f, 0.01f) << where << " (down)";
            EXPECT_NEAR(down[2], 0.75f, 0.01f) << where << " (down)";
        }
    }
}

TEST(CubeMap, ABrokenCubeMapWarnsOnceAndGivesTheFillValue) {
    std::filesystem::path dir = std::filesystem::temp_directory_path() / ("mortar_badcube_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::vector<float> grey(16 * 16 * 3, 0.5f);
    // Five faces of six.
    for (int f = 0; f < 5; ++f) write((dir / (std::string("five_") + kSuffix[f] + ".png")).string(), 16, 16, 3, grey, OIIO::TypeDesc::UINT8);
    // Faces of two sizes.
    std::vector<float> small(8 * 8 * 3, 0.5f);
    for (int f = 0; f < 6; ++f)
        write((dir / (std::string("mixed_") + kSuffix[f] + ".png")).string(), f == 3 ? 8 : 16, f == 3 ? 8 : 16, 3,
              f == 3 ? small : grey, OIIO::TypeDesc::UINT8);
    // Nearly 4:3, but not 4n x 3n.
    std::vector<float> odd(130 * 97 * 3, 0.5f);
    write((dir / "odd_cross.png").string(), 130, 97, 3, odd, OIIO::TypeDesc::UINT8);

    struct Case {
        std::string map, names;  // the file the warning must name, and words of its reason
        std::string reason;
    };
    const Case cases[] = {{(dir / "five_%s.png").string(), "five_nz.png", "does not exist"},
                          {(dir / "mixed_%s.png").string(), "mixed_ny.png", "8x8"},
                          {(dir / "odd_cross.png").string(), "odd_cross.png", "not 4n x 3n"}};
    FrontEnd fe;
    bc::Program prog;
    ASSERT_TRUE(fe.run_text("cube.sl", "surface cube(string sky = \"\") {\n"
                                       "    Ci = color environment(sky, vector(0, 0, -1), \"fill\", 0.25);\n}\n", {}) &&
                fe.generate(prog))
        << fe.report();
    for (const Case& c : cases) {
        GridOptions opt;
        opt.width = opt.height = 32;  // four grids of one shader
        opt.capture = {"Ci"};
        opt.string_params = {{"sky", c.map}};
        GridResult r;
        std::string err;
        WithTextures services;
        ASSERT_TRUE(run_grid(prog, opt, r, err, &services)) << err;
        ASSERT_EQ(r.tiles, 4);
        for (float v : r.values[0].second) ASSERT_EQ(v, 0.25f) << c.map;
        const std::vector<std::string>& warnings = r.warnings;
        ASSERT_EQ(warnings.size(), 1u) << c.map;
        EXPECT_NE(warnings[0].find(c.names), std::string::npos) << warnings[0];
        EXPECT_NE(warnings[0].find(c.reason), std::string::npos) << warnings[0];
        EXPECT_NE(warnings[0].find("cube.sl:2"), std::string::npos) << warnings[0];
        std::printf("%s\n", warnings[0].c_str());
    }
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
}

TEST(CubeMap, AFaceTooLargeForMemoryIsRefusedNotAllocated) {
    // A header that claims 20000 x 20000 texels (400 million floats) and holds none of them: the
    // face must be refused from its header, not allocated on a render thread (bad_alloc).
    std::filesystem::path dir = std::filesystem::temp_directory_path() / ("mortar_hugecube_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    for (int f = 0; f < 6; ++f) {
        std::FILE* out = std::fopen((dir / (std::string("huge_") + kSuffix[f] + ".pgm")).string().c_str(), "wb");
        ASSERT_NE(out, nullptr);
        std::fputs("P5\n20000 20000\n255\n", out);
        std::fclose(out);
    }
    FrontEnd fe;
    bc::Program prog;
    ASSERT_TRUE(fe.run_text("cube.sl", "surface cube(string sky = \"\") {\n"
                                       "    Ci = color environment(sky, vector(0, 0, -1), \"fill\", 0.25);\n}\n", {}) &&
                fe.generate(prog))
        << fe.report();
    GridOptions opt;
    opt.width = opt.height = 16;
    opt.capture = {"Ci"};
    opt.string_params = {{"sky", (dir / "huge_%s.pgm").string()}};
    GridResult r;
    std::string err;
    WithTextures services;
    ASSERT_TRUE(run_grid(prog, opt, r, err, &services)) << err;
    for (float v : r.values[0].second) ASSERT_EQ(v, 0.25f);
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_NE(r.warnings[0].find("huge_px.pgm"), std::string::npos) << r.warnings[0];
    EXPECT_NE(r.warnings[0].find("20000x20000"), std::string::npos) << r.warnings[0];
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
}

TEST(CubeMap, AnyFirstChannelGivesTheFillValueOutsideTheMap) {
    // "__channel" comes from the shader: huge or negative, it must select nothing (no int overflow).
    std::array<std::vector<float>, render::kCubeFaces> faces;
    for (auto& f : faces) f.assign(4 * 4 * 3, 0.5f);
    render::CubeMap cube(std::move(faces), 4, 3);
    TextureLookup at;
    at.R[0] = 0.2f;
    at.R[1] = 0.1f;
    at.R[2] = 1.0f;
    for (int first : {0, 1, 2, 3, -1, INT_MAX, INT_MAX - 1, INT_MIN}) {
        TextureOptions o;
        o.fill = -7.0f;
        o.first_channel = first;
        float out[3];
        cube.lookup(o, 3, at, out);
        for (int c = 0; c < 3; ++c) {
            const bool inside = first >= 0 && first <= 2 - c;
            EXPECT_EQ(out[c], inside ? 0.5f : -7.0f) << "first channel " << first << ", channel " << c;
        }
    }
}
