// Every shipped shader renders the same image, bit for bit, on every SIMD target this machine has
// (runtime/simd.h): the scalar target is the reference the others must equal.
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "runtime/render/render.h"
#include "runtime/simd.h"
#include "tests/render/render_util.h"
#include "tests/runtime/simd_test_util.h"

using namespace mortar;

namespace {

const std::string kShaders = std::string(MORTAR_SOURCE_DIR) + "/shaders";

using mortar::test::TargetScope;

// The shipped surface shaders, classic ones included.
std::vector<std::string> surface_shaders() {
    std::vector<std::string> paths;
    for (const char* dir : {"", "/classic"})
        for (const auto& e : std::filesystem::directory_iterator(kShaders + dir))
            if (e.path().extension() == ".sl") paths.push_back(e.path().string());
    std::sort(paths.begin(), paths.end());
    return paths;
}

}  // namespace

TEST(SimdRender, EveryShippedShaderGivesTheSameImageOnEveryTarget) {
    TargetScope restore;
    const std::vector<std::string> targets = simd::available_targets();
    ASSERT_FALSE(targets.empty());
    // Lit shaders see both a key light and an ambient one.
    std::vector<render::ShaderInstance> lights{test::compile_file(kShaders + "/distantlight.sl"),
                                               test::compile_file(kShaders + "/ambientlight.sl")};
    int rendered = 0;
    for (const std::string& path : surface_shaders()) {
        render::ShaderInstance s = test::compile_file(path);
        if (s.program.kind != bc::ShaderKind::Surface) continue;
        SCOPED_TRACE(path);
        for (render::Object object : {render::Object::Sphere, render::Object::Plane}) {
            render::RenderOptions opt;
            opt.width = opt.height = 40;
            opt.spp = 2;
            opt.object = object;
            std::vector<float> reference;
            for (const std::string& target : targets) {
                std::string error;
                ASSERT_TRUE(simd::use_target(target, error)) << error;
                render::Image img;
                render::RenderStats stats;
                ASSERT_TRUE(render::render(s, lights, opt, img, stats, error)) << target << ": " << error;
                if (reference.empty()) {
                    reference = img.rgb;
                    continue;
                }
                ASSERT_EQ(img.rgb.size(), reference.size());
                EXPECT_EQ(std::memcmp(img.rgb.data(), reference.data(), reference.size() * sizeof(float)), 0)
                    << target << " differs from scalar";
            }
        }
        ++rendered;
    }
    EXPECT_GE(rendered, 20);
}
