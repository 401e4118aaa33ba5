// shaders/projected.sl: the lecture's three parametrisations of the sphere. Under an ambient light
// of 1 with Kd = 0 the shader's colour is its pattern, so every pixel can be predicted from the
// ray: hit the unit sphere, turn the point into object space, apply the projection's formula
// (docs/mapping.md) and read the checker cell.
#include <cmath>

#include <gtest/gtest.h>

#include "compiler/frontend.h"
#include "runtime/render/render.h"
#include "tests/render/render_util.h"

using namespace mortar;
using mortar::test::compile_file;
using mortar::test::compile_text;

namespace {

const std::string kShaders = std::string(MORTAR_SOURCE_DIR) + "/shaders/";

}  // namespace

TEST(Projections, EachProjectionPutsTheCheckerWhereItsFormulaSays) {
    const double pi = 3.14159265358979323846;
    render::ShaderInstance lamp = compile_file(kShaders + "ambientlight.sl");
    const double cam[3] = {1.2, 2.0, -3.9};  // above the equator, so a pole is in view
    for (const char* projection : {"planar", "spherical", "cylindrical"}) {
        SCOPED_TRACE(projection);
        render::ShaderInstance shader = compile_file(kShaders + "projected.sl");
        shader.string_params = {{"projection", projection}};
        shader.params = {{"Kd", {0.0f}}, {"frequency", {8.0f}}};
        render::RenderOptions opt;
        opt.width = opt.height = 96;
        for (int c = 0; c < 3; ++c) opt.camera.position[c] = static_cast<float>(cam[c]);
        render::Image img;
        render::RenderStats stats;
        std::string err;
        ASSERT_TRUE(render::render(shader, {lamp}, opt, img, stats, err)) << err;
        // The camera frame as the renderer documents it (left-handed: right = up x forward).
        double len = std::sqrt(cam[0] * cam[0] + cam[1] * cam[1] + cam[2] * cam[2]);
        double f[3] = {-cam[0] / len, -cam[1] / len, -cam[2] / len};
        double r[3] = {f[2], 0, -f[0]};  // (0, 1, 0) x f
        double rl = std::hypot(r[0], r[2]);
        r[0] /= rl;
        r[2] /= rl;
        double u[3] = {f[1] * r[2] - f[2] * r[1], f[2] * r[0] - f[0] * r[2], f[0] * r[1] - f[1] * r[0]};
        const double tan_half = std::tan(15.0 * pi / 180.0);
        int checked = 0, a_cells = 0, b_cells = 0;
        for (int y = 0; y < 96; ++y)
            for (int x = 0; x < 96; ++x) {
                double cx = (2 * (x + 0.5) / 96 - 1) * tan_half, cy = (1 - 2 * (y + 0.5) / 96) * tan_half;
                double d[3];
                for (int c = 0; c < 3; ++c) d[c] = f[c] + r[c] * cx + u[c] * cy;
                double dl = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
                for (double& c : d) c /= dl;
                double b = cam[0] * d[0] + cam[1] * d[1] + cam[2] * d[2];
                double disc = b * b - (len * len - 1);
                if (disc < 0.05) continue;  // a miss, or too near the silhouette
                double t = -b - std::sqrt(disc);
                double w[3] = {cam[0] + t * d[0], cam[1] + t * d[1], cam[2] + t * d[2]};
                double ox = w[0], oy = -w[2], oz = w[1];  // object: pole axis z = world y, +y toward -z
                double ss, tt;
                double lon = 0.75 - std::atan2(oy, ox) / (2 * pi);
                lon -= std::floor(lon);
                if (std::string(projection) == "planar") {
                    ss = (ox + 1) / 2;
                    tt = (1 - oz) / 2;
                } else if (std::string(projection) == "spherical") {
                    ss = lon;
                    tt = std::acos(std::clamp(oz, -1.0, 1.0)) / pi;
                } else {
                    ss = lon;
                    tt = (1 - oz) / 2;
                }
                double fs = ss * 8, ft = tt * 4;
                // Keep away from cell edges and grid lines (a pixel moves s by up to ~0.01).
                auto frac = [](double v) { return v - std::floor(v); };
                if (frac(fs) < 0.12 || frac(fs) > 0.9 || frac(ft) < 0.12 || frac(ft) > 0.9) continue;
                if (std::fabs(lon) < 0.02 || std::fabs(lon - 1) < 0.02) continue;  // the seam
                bool a = std::fmod(std::floor(fs) + std::floor(ft), 2.0) == 0;
                const float* p = &img.rgb[static_cast<size_t>((y * 96 + x) * 3)];
                // Ca = (0.9, 0.85, 0.7), Cb = (0.2, 0.35, 0.6), times the ambient light's 1.
                EXPECT_NEAR(p[0], a ? 0.9f : 0.2f, 1e-4f) << x << "," << y << " s " << ss << " t " << tt;
                EXPECT_NEAR(p[2], a ? 0.7f : 0.6f, 1e-4f) << x << "," << y;
                ++checked;
                (a ? a_cells : b_cells)++;
            }
        EXPECT_GT(checked, 1500);
        EXPECT_GT(a_cells, 300);
        EXPECT_GT(b_cells, 300);
    }
}
