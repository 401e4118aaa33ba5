// Every shader shipped in shaders/ and shaders/classic/, compiled and rendered by its kind: a
// surface with the default lights, a light on matte, a displacement under plastic, a volume as
// plastic's atmosphere, an imager over plastic. No sample may come out NaN or infinite, and each
// render must shade the object.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "runtime/render/render.h"
#include "tests/render/render_util.h"

using namespace mortar;

namespace {

const std::string kShaders = std::string(MORTAR_SOURCE_DIR) + "/shaders/";

// The object every shipped shader is rendered on.
constexpr render::Object kShippedObject = render::Object::SpherePlane;  // the sphere on the ground plane

std::vector<std::string> shipped_shaders() {
    std::vector<std::string> paths;
    for (const std::string& dir : {kShaders, kShaders + "classic/"})
        for (const auto& e : std::filesystem::directory_iterator(dir))
            if (e.is_regular_file() && e.path().extension() == ".sl") paths.push_back(e.path().string());
    std::sort(paths.begin(), paths.end());
    return paths;
}

render::ShaderInstance shipped(const std::string& name) { return test::compile_file(kShaders + name + ".sl"); }

}  // namespace

TEST(ShippedShaders, EveryShaderRendersByItsKindWithoutNaN) {
    const std::vector<std::string> paths = shipped_shaders();
    const render::ShaderInstance matte = shipped("matte"), plastic = shipped("plastic");
    const std::vector<render::ShaderInstance> rig{shipped("ambientlight"), shipped("distantlight")};
    std::vector<int> kinds(6, 0);
    for (const std::string& path : paths) {
        SCOPED_TRACE(path);
        render::ShaderInstance s = test::compile_file(path);
        ASSERT_FALSE(s.program.code.empty());
        render::RenderOptions opt;
        opt.width = opt.height = 48;
        opt.spp = 2;
        opt.object = kShippedObject;
        opt.check_nonfinite = true;
        const render::ShaderInstance* surface = &plastic;
        std::vector<render::ShaderInstance> lights = rig;
        switch (s.program.kind) {
        case bc::ShaderKind::Surface: surface = &s; break;
        case bc::ShaderKind::Light:
            // Point-like lights default to the origin, inside the sphere: move them to the camera's
            // upper left (their shader space is the world).
            for (const char* name : {"from", "lightpos", "position"})
                for (const bc::Param& p : s.program.params)
                    if (s.program.str(p.name) == name && p.type == 'p') s.params.push_back({name, {-2.0f, 2.0f, -3.0f}});
            surface = &matte;
            lights = {s};
            break;
        case bc::ShaderKind::Displacement: opt.displacement = &s; break;
        case bc::ShaderKind::Volume: opt.atmosphere = &s; break;
        case bc::ShaderKind::Imager: opt.imager = &s; break;
        }
        ++kinds[static_cast<size_t>(s.program.kind)];
        render::Image img;
        render::RenderStats stats;
        std::string error;
        ASSERT_TRUE(render::render(*surface, lights, opt, img, stats, error)) << error;
        EXPECT_EQ(stats.nonfinite_samples, 0u) << stats.first_nonfinite;
        EXPECT_EQ(stats.first_nonfinite, "");
        EXPECT_GT(stats.samples, 0u);
        for (float v : img.rgb) ASSERT_TRUE(std::isfinite(v));
        for (float v : img.alpha) ASSERT_TRUE(std::isfinite(v));
    }
    EXPECT_GE(kinds[static_cast<size_t>(bc::ShaderKind::Surface)], 20);
    EXPECT_GE(kinds[static_cast<size_t>(bc::ShaderKind::Light)], 5);
    EXPECT_GE(kinds[static_cast<size_t>(bc::ShaderKind::Displacement)], 1);
    EXPECT_GE(kinds[static_cast<size_t>(bc::ShaderKind::Volume)], 2);
    EXPECT_GE(kinds[static_cast<size_t>(bc::ShaderKind::Imager)], 2);
}
