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
            render::Pixels reference;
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

TEST(SimdRender, TheRenderersStagesGiveTheSameImageForEveryTargetThreadCountCropAndFilter) {
    // One reference per configuration (scalar, 1 thread); every target and 1, 2 or 3 threads must
    // give it bit for bit, with and without a crop (a crop's pixels are the full frame's).
    TargetScope restore;
    const std::vector<std::string> targets = simd::available_targets();
    render::ShaderInstance plastic = test::compile_file(kShaders + "/plastic.sl");
    render::ShaderInstance shadowed = test::compile_file(kShaders + "/shadowdistant.sl");
    shadowed.params = {{"from", {-1, 2, -1}}, {"to", {0, 0, 0}}};
    shadowed.string_params = {{"shadowname", "raytrace"}};
    std::vector<render::ShaderInstance> lights{shadowed, test::compile_file(kShaders + "/ambientlight.sl")};
    int configurations = 0;
    for (render::Object object : {render::Object::Sphere, render::Object::Plane, render::Object::SpherePlane})
        for (int spp : {1, 4})
            for (render::Filter filter : {render::Filter::Box, render::Filter::Gaussian}) {
                render::RenderOptions opt;
                opt.width = 37;
                opt.height = 29;
                opt.spp = spp;
                opt.jitter = true;
                opt.filter = filter;
                opt.object = object;
                SCOPED_TRACE(::testing::Message() << "object " << static_cast<int>(object) << ", spp " << spp << ", filter "
                                                  << static_cast<int>(filter));
                std::string error;
                ASSERT_TRUE(simd::use_target("scalar", error)) << error;
                render::Image full;
                render::RenderStats stats;
                ASSERT_TRUE(render::render(plastic, lights, opt, full, stats, error)) << error;
                for (const std::string& target : targets)
                    for (int threads : {1, 2, 3})
                        for (bool crop : {false, true}) {
                            ASSERT_TRUE(simd::use_target(target, error)) << error;
                            render::RenderOptions o = opt;
                            o.threads = threads;
                            if (crop) {
                                const float window[4] = {0.2f, 0.7f, 0.3f, 0.9f};
                                std::copy(window, window + 4, o.crop);
                            }
                            render::Image img;
                            ASSERT_TRUE(render::render(plastic, lights, o, img, stats, error)) << error;
                            for (int y = 0; y < img.height; ++y)
                                for (int x = 0; x < img.width; ++x)
                                    for (int c = 0; c < 3; ++c) {
                                        const size_t at = (static_cast<size_t>(y) * img.width + x) * 3 + c;
                                        const size_t ref = (static_cast<size_t>(y + img.y) * full.width + x + img.x) * 3 + c;
                                        ASSERT_EQ(std::memcmp(&img.rgb[at], &full.rgb[ref], sizeof(float)), 0)
                                            << target << ", " << threads << " threads" << (crop ? ", cropped" : "") << ": pixel ("
                                            << x + img.x << ", " << y + img.y << ")";
                                    }
                        }
                ++configurations;
            }
    EXPECT_EQ(configurations, 12);
}
