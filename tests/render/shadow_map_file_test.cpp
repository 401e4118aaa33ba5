// Shadow map files: written through the OpenImageIO plugin as TIFF with PRMan's matrices, read
// back by OpenImageIO itself and by the renderer's texture source.
#include <filesystem>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "runtime/render/image_io.h"
#include "runtime/render/shadow_map.h"

using namespace mortar;

TEST(ShadowMapFile, CarriesTheDepthsAndBothMatricesThroughOpenImageIO) {
    render::ShadowCamera cam;
    cam.from = rsl::Vec3(0, 4, 0);
    cam.to = rsl::Vec3(0, 0, 0);
    cam.fov = 60;
    DepthMap map;
    std::string err;
    ASSERT_TRUE(render::render_depth_map(render::Object::SpherePlane, cam, 33, 33, map, err)) << err;
    const std::string path = (std::filesystem::temp_directory_path() / "mortar_shadow_map_test.tex").string();
    ASSERT_TRUE(render::write_depth_map(path, map, err)) << err;

    // OpenImageIO sees a one-channel float TIFF with the matrices PRMan's readers look for.
    auto in = OIIO::ImageInput::open(path);
    ASSERT_TRUE(in) << OIIO::geterror();
    EXPECT_EQ(in->format_name(), std::string("tiff"));
    EXPECT_EQ(in->spec().nchannels, 1);
    EXPECT_EQ(in->spec().get_string_attribute("textureformat"), "Shadow");
    float w2c[16], w2s[16];
    ASSERT_TRUE(in->spec().getattribute("worldtocamera", OIIO::TypeMatrix, w2c));
    ASSERT_TRUE(in->spec().getattribute("worldtoscreen", OIIO::TypeMatrix, w2s));
    for (int k = 0; k < 16; ++k) {
        EXPECT_EQ(w2c[k], map.world_to_camera[k]) << k;
        EXPECT_EQ(w2s[k], map.world_to_screen[k]) << k;
    }
    // The world-to-camera matrix of a light at (0, 4, 0) looking down: camera z is 4 - y.
    EXPECT_FLOAT_EQ(w2c[1 * 4 + 2], -1.0f);
    EXPECT_FLOAT_EQ(w2c[3 * 4 + 2], 4.0f);
    std::vector<float> z(33 * 33);
    ASSERT_TRUE(in->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, z.data()));
    EXPECT_EQ(z, map.z);
    EXPECT_NEAR(z[16 * 33 + 16], 3.0f, 1e-5f);  // the sphere's top, 3 below the light
    in->close();

    // The renderer's reader gives back the same map.
    auto source = render::make_texture_source();
    DepthMap back;
    ASSERT_TRUE(source->depth_map(path, back, err)) << err;
    EXPECT_EQ(back.width, 33);
    EXPECT_EQ(back.z, map.z);
    for (int k = 0; k < 16; ++k) EXPECT_EQ(back.world_to_screen[k], map.world_to_screen[k]);
    std::filesystem::remove(path);
}

TEST(ShadowMapFile, AnImageWithoutTheMatricesIsNotAShadowMap) {
    const std::string path = (std::filesystem::temp_directory_path() / "mortar_not_a_shadow_map.tif").string();
    {
        auto out = OIIO::ImageOutput::create(path);
        ASSERT_TRUE(out);
        OIIO::ImageSpec spec(4, 4, 1, OIIO::TypeDesc::FLOAT);
        std::vector<float> px(16, 1.0f);
        ASSERT_TRUE(out->open(path, spec) && out->write_image(OIIO::TypeDesc::FLOAT, px.data()) && out->close());
    }
    auto source = render::make_texture_source();
    DepthMap back;
    std::string err;
    EXPECT_FALSE(source->depth_map(path, back, err));
    EXPECT_NE(err.find("worldtocamera"), std::string::npos) << err;
    EXPECT_FALSE(source->depth_map(path + ".missing", back, err));
    std::filesystem::remove(path);
}
