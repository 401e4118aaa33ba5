// Golden images: each standard shader on both objects, rendered in-process, written through the
// same image code as slrender and compared with OpenImageIO against tests/render/golden/ (made by
// make_goldens.sh after looking at them). Tolerance: 2/255 per channel, for other compilers' libm.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>

#include "compiler/frontend.h"
#include "runtime/render/image_io.h"
#include "runtime/render/shadow_map.h"
#include "tests/test_util.h"

using namespace mortar;

namespace {

render::ShaderInstance compile(const std::string& name) {
    FrontEnd fe;
    render::ShaderInstance s;
    EXPECT_TRUE(fe.run_file(std::string(MORTAR_SOURCE_DIR) + "/shaders/" + name + ".sl", {}) && fe.generate(s.program))
        << fe.report();
    return s;
}

}  // namespace

TEST(Golden, StandardShadersOnBothObjects) {
    // slrender's default rig: ambientlight at 0.2 and a distant key light from (-1, 1.5, -2).
    render::ShaderInstance ambient = compile("ambientlight"), key = compile("distantlight");
    ambient.params = {{"intensity", {0.2f}}};
    key.params = {{"from", {-1, 1.5f, -2}}, {"to", {0, 0, 0}}};
    std::vector<render::ShaderInstance> lights{ambient, key};
    // The mapped shaders read small committed maps (tests/render/golden/maps/): a checker for
    // paintedplastic and a sky gradient (lat-long) for shinymetal.
    const std::string maps = std::string(MORTAR_SOURCE_DIR) + "/tests/render/golden/maps/";
    auto textures = render::make_texture_source();
    test::TempDir dir;
    for (const char* object : {"plane", "sphere"}) {
        for (const char* shader : {"brick", "plastic", "matte", "metal", "constant", "defaultsurface", "paintedplastic", "shinymetal"}) {
            SCOPED_TRACE(std::string(shader) + " on a " + object);
            render::ShaderInstance s = compile(shader);
            if (std::string(shader) == "paintedplastic") s.string_params = {{"texturename", maps + "checker.png"}};
            if (std::string(shader) == "shinymetal") s.string_params = {{"texturename", maps + "sky.exr"}};
            render::RenderOptions opt;
            opt.width = opt.height = 64;
            opt.spp = 4;
            opt.object = std::string(object) == "plane" ? render::Object::Plane : render::Object::Sphere;
            opt.textures = textures.get();
            render::Image img;
            render::RenderStats stats;
            std::string err;
            ASSERT_TRUE(render::render(s, lights, opt, img, stats, err)) << err;
            EXPECT_TRUE(stats.warnings.empty()) << stats.warnings.front();
            std::string mine = dir.file(std::string(shader) + "_" + object + ".png");  // unique: OIIO caches by name
            ASSERT_TRUE(render::write_image(mine, img, err)) << err;
            OIIO::ImageBuf a(mine), b(std::string(MORTAR_SOURCE_DIR) + "/tests/render/golden/" + shader + "_" + object + ".png");
            auto cmp = OIIO::ImageBufAlgo::compare(a, b, 2.0f / 255.0f, 2.0f / 255.0f);
            EXPECT_FALSE(cmp.error) << a.geterror() << b.geterror();
            EXPECT_EQ(cmp.nfail, 0u) << "max difference " << cmp.maxerror << " at " << cmp.maxx << "," << cmp.maxy;
        }
    }
}

TEST(Golden, StandardLightsOnMatte) {
    // matte lit by each standard light alone, placed in world space (the sphere at the origin,
    // the camera at (0, 0, -4.7)): ambient, distant, point and spot.
    struct Rig {
        const char* light;
        std::vector<std::pair<std::string, std::vector<float>>> params;
    } rigs[] = {{"ambientlight", {{"intensity", {0.5f}}}},
                {"distantlight", {{"from", {1, 1, -1}}, {"to", {0, 0, 0}}}},
                {"pointlight", {{"from", {-1.5f, 1.5f, -2.5f}}, {"intensity", {8}}}},
                {"spotlight", {{"from", {0, 2, -3}}, {"to", {0, 0, 0}}, {"intensity", {12}}, {"coneangle", {0.3f}}}}};
    test::TempDir dir;
    for (const Rig& rig : rigs) {
        SCOPED_TRACE(rig.light);
        render::ShaderInstance l = compile(rig.light);
        l.params = rig.params;
        render::RenderOptions opt;
        opt.width = opt.height = 64;
        opt.spp = 4;
        render::Image img;
        render::RenderStats stats;
        std::string err;
        ASSERT_TRUE(render::render(compile("matte"), {l}, opt, img, stats, err)) << err;
        std::string mine = dir.file(std::string("matte_") + rig.light + ".png");
        ASSERT_TRUE(render::write_image(mine, img, err)) << err;
        OIIO::ImageBuf a(mine), b(std::string(MORTAR_SOURCE_DIR) + "/tests/render/golden/matte_" + rig.light + ".png");
        auto cmp = OIIO::ImageBufAlgo::compare(a, b, 2.0f / 255.0f, 2.0f / 255.0f);
        EXPECT_FALSE(cmp.error) << a.geterror() << b.geterror();
        EXPECT_EQ(cmp.nfail, 0u) << "max difference " << cmp.maxerror << " at " << cmp.maxx << "," << cmp.maxy;
    }
}

TEST(Golden, DisplacementSkyboxAndProjections) {
    // What docs/mapping.md shows, small: brick under brickbump on both objects (the default rig),
    // the three sphere parametrisations of `projected`, and shinymetal reflecting the committed
    // sky as a skybox, smooth and under the classic bumpy displacement.
    render::ShaderInstance ambient = compile("ambientlight"), key = compile("distantlight");
    ambient.params = {{"intensity", {0.2f}}};
    key.params = {{"from", {-1, 1.5f, -2}}, {"to", {0, 0, 0}}};
    std::vector<render::ShaderInstance> lights{ambient, key};
    const std::string sky = std::string(MORTAR_SOURCE_DIR) + "/tests/render/golden/maps/sky.exr";
    auto textures = render::make_texture_source();
    render::ShaderInstance brickbump = compile("brickbump"), bumpy;
    {
        FrontEnd fe;
        ASSERT_TRUE(fe.run_file(std::string(MORTAR_SOURCE_DIR) + "/shaders/classic/bumpy.sl", {}) && fe.generate(bumpy.program))
            << fe.report();
        bumpy.params = {{"Km", {0.03f}}};
    }
    struct Scene {
        std::string golden, shader;
        render::Object object;
        const render::ShaderInstance* displacement;
        std::string projection;
        bool skybox;
    } scenes[] = {
        {"brickbump_plane", "brick", render::Object::Plane, &brickbump, "", false},
        {"brickbump_sphere", "brick", render::Object::Sphere, &brickbump, "", false},
        {"projected_planar", "projected", render::Object::Sphere, nullptr, "planar", false},
        {"projected_spherical", "projected", render::Object::Sphere, nullptr, "spherical", false},
        {"projected_cylindrical", "projected", render::Object::Sphere, nullptr, "cylindrical", false},
        {"skybox_shinymetal", "shinymetal", render::Object::Sphere, nullptr, "", true},
        {"skybox_bumpy", "shinymetal", render::Object::Sphere, &bumpy, "", true},
    };
    test::TempDir dir;
    for (const Scene& scene : scenes) {
        SCOPED_TRACE(scene.golden);
        render::ShaderInstance s = compile(scene.shader);
        render::RenderOptions opt;
        opt.width = opt.height = 64;
        opt.spp = 4;
        opt.object = scene.object;
        opt.textures = textures.get();
        opt.displacement = scene.displacement;
        if (!scene.projection.empty()) {
            s.string_params = {{"projection", scene.projection}};
            const float cam[3] = {1.2f, 2.0f, -3.9f};
            std::copy(cam, cam + 3, opt.camera.position);
        }
        if (scene.skybox) {
            s.string_params = {{"texturename", sky}};
            opt.environment = sky;
            opt.camera.position[1] = 0.8f;
        }
        render::Image img;
        render::RenderStats stats;
        std::string err;
        ASSERT_TRUE(render::render(s, lights, opt, img, stats, err)) << err;
        EXPECT_TRUE(stats.warnings.empty()) << stats.warnings.front();
        std::string mine = dir.file(scene.golden + ".png");
        ASSERT_TRUE(render::write_image(mine, img, err)) << err;
        OIIO::ImageBuf a(mine), b(std::string(MORTAR_SOURCE_DIR) + "/tests/render/golden/" + scene.golden + ".png");
        auto cmp = OIIO::ImageBufAlgo::compare(a, b, 2.0f / 255.0f, 2.0f / 255.0f);
        EXPECT_FALSE(cmp.error) << a.geterror() << b.geterror();
        EXPECT_EQ(cmp.nfail, 0u) << "max difference " << cmp.maxerror << " at " << cmp.maxx << "," << cmp.maxy;
    }
}

TEST(Golden, ShadowspotOnTheSphereAndTheGround) {
    // matte on sphere+plane seen from above and in front, lit by shadowspot: shadowed by a ray
    // ("raytrace"), and by a shadow map rendered from the light (filtered with a little blur).
    const float from[3] = {2.5f, 5, -1.5f};
    render::ShadowCamera cam;
    cam.from = rsl::Vec3(from[0], from[1], from[2]);
    cam.to = rsl::Vec3(0, -1, 0);
    cam.fov = 2 * 0.7f * 180 / 3.14159265f;
    DepthMap map;
    std::string err;
    ASSERT_TRUE(render::render_depth_map(render::Object::SpherePlane, cam, 256, 256, map, err)) << err;
    test::TempDir dir;
    const std::string map_file = dir.file("spot.tex");
    ASSERT_TRUE(render::write_depth_map(map_file, map, err)) << err;
    auto textures = render::make_texture_source();
    render::ShaderInstance ambient = compile("ambientlight");
    ambient.params = {{"intensity", {0.1f}}};
    for (const char* kind : {"raytrace", "map"}) {
        SCOPED_TRACE(kind);
        render::ShaderInstance spot = compile("shadowspot");
        spot.params = {{"from", {from[0], from[1], from[2]}}, {"to", {0, -1, 0}}, {"intensity", {35}}, {"coneangle", {0.7f}}};
        spot.string_params = {{"shadowname", std::string(kind) == "raytrace" ? "raytrace" : map_file}};
        if (std::string(kind) == "map") spot.params.push_back({"blur", {0.01f}});
        render::RenderOptions opt;
        opt.width = opt.height = 64;
        opt.spp = 4;
        opt.object = render::Object::SpherePlane;
        opt.textures = textures.get();
        const float eye[3] = {0, 2.5f, -6}, at[3] = {0, -0.4f, 0};
        std::copy(eye, eye + 3, opt.camera.position);
        std::copy(at, at + 3, opt.camera.look_at);
        opt.camera.fov = 40;
        render::Image img;
        render::RenderStats stats;
        ASSERT_TRUE(render::render(compile("matte"), {ambient, spot}, opt, img, stats, err)) << err;
        EXPECT_TRUE(stats.warnings.empty()) << stats.warnings.front();
        std::string mine = dir.file(std::string("shadowspot_") + kind + ".png");
        ASSERT_TRUE(render::write_image(mine, img, err)) << err;
        OIIO::ImageBuf a(mine), b(std::string(MORTAR_SOURCE_DIR) + "/tests/render/golden/shadowspot_" + kind + ".png");
        auto cmp = OIIO::ImageBufAlgo::compare(a, b, 2.0f / 255.0f, 2.0f / 255.0f);
        EXPECT_FALSE(cmp.error) << a.geterror() << b.geterror();
        EXPECT_EQ(cmp.nfail, 0u) << "max difference " << cmp.maxerror << " at " << cmp.maxx << "," << cmp.maxy;
    }
}
