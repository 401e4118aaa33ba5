// textureinfo() (RI 3.2 15.7) on maps the test writes, so every answer is known before the lookup:
// a plain PNG, a one-channel EXR carrying camera matrices, maketx-made environment and shadow
// maps, a six-file cube map, a missing file; wrong output types and unknown names give 0.
#include <filesystem>

#include <unistd.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "compiler/frontend.h"
#include "runtime/grid.h"
#include "runtime/render/image_io.h"

using namespace mortar;

namespace {

struct Files {
    std::filesystem::path dir = std::filesystem::temp_directory_path() / ("mortar_texinfo_" + std::to_string(::getpid()));
    std::string plain, camera, latlong, shadow, cube;

    Files() {
        std::filesystem::create_directories(dir);
        plain = (dir / "plain.png").string();
        camera = (dir / "camera.exr").string();
        latlong = (dir / "latlong.tx").string();
        shadow = (dir / "shadow.tx").string();
        cube = (dir / "cube_%s.png").string();
        write(plain, OIIO::ImageSpec(48, 20, 3, OIIO::TypeDesc::UINT8));
        // A depth-like one-channel map with the camera it was seen through.
        OIIO::ImageSpec spec(16, 8, 1, OIIO::TypeDesc::FLOAT);
        const float view[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 3, 4, 5, 1};
        const float proj[16] = {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1, 1, 0, 0, -0.5f, 0};
        spec.attribute("worldtocamera", OIIO::TypeMatrix, view);
        spec.attribute("worldtoscreen", OIIO::TypeMatrix, proj);
        write(camera, spec);
        // maketx's environment and shadow modes record what the file is.
        OIIO::ImageBuf env(OIIO::ImageSpec(64, 32, 3, OIIO::TypeDesc::FLOAT));
        OIIO::ImageBufAlgo::fill(env, {0.2f, 0.4f, 0.6f});
        EXPECT_TRUE(OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxEnvLatl, env, latlong, OIIO::ImageSpec()));
        OIIO::ImageBuf depth(OIIO::ImageSpec(32, 32, 1, OIIO::TypeDesc::FLOAT));
        OIIO::ImageBufAlgo::fill(depth, {3.0f});
        EXPECT_TRUE(OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxShadow, depth, shadow, OIIO::ImageSpec()));
        for (const char* f : {"px", "nx", "py", "ny", "pz", "nz"})
            write((dir / (std::string("cube_") + f + ".png")).string(), OIIO::ImageSpec(24, 24, 3, OIIO::TypeDesc::UINT8));
    }
    ~Files() {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
    }
    static void write(const std::string& path, const OIIO::ImageSpec& spec) {
        std::vector<float> px(static_cast<size_t>(spec.width * spec.height * spec.nchannels), 0.5f);
        auto out = OIIO::ImageOutput::create(path);
        ASSERT_TRUE(out) << path;
        ASSERT_TRUE(out->open(path, spec) && out->write_image(OIIO::TypeDesc::FLOAT, px.data()) && out->close()) << path;
    }
};

struct WithTextures : ShadingServices {
    std::unique_ptr<TextureSource> source = render::make_texture_source();
    const TextureSource* textures() const override { return source.get(); }
};

// Every query of the shader below on `map`, printed on one line: each call's result, then what it
// wrote (the outputs start at -1, "none" and the matrix 2, which a query that fails leaves alone).
std::string ask(const std::string& map, std::vector<std::string>* warnings = nullptr) {
    FrontEnd fe;
    bc::Program prog;
    EXPECT_TRUE(fe.run_text("info.sl", R"(surface info(string map = "") {
    float res[2] = {-1, -1};
    float channels = -1, wrong = -1;
    string kind = "none";
    matrix view = 2, proj = 2;
    float a = textureinfo(map, "resolution", res);
    float b = textureinfo(map, "channels", channels);
    float c = textureinfo(map, "type", kind);
    float d = textureinfo(map, "viewingmatrix", view);
    float e = textureinfo(map, "projectionmatrix", proj);
    float f = textureinfo(map, "resolution", wrong);
    float g = textureinfo(map, "type", wrong);
    float h = textureinfo(map, "no such name", wrong);
    printf("res %g %g %g | channels %g %g | type %g %s | view %g %g %g %g %g | proj %g %g %g %g | wrong %g %g %g %g\n",
           a, res[0], res[1], b, channels, c, kind, d, comp(view, 0, 0), comp(view, 3, 0), comp(view, 3, 1), comp(view, 3, 2),
           e, comp(proj, 0, 0), comp(proj, 2, 3), comp(proj, 3, 2), f, g, h, wrong);
    Ci = 0;
})", {}) && fe.generate(prog))
        << fe.report();
    GridOptions opt;
    opt.string_params = {{"map", map}};
    GridResult r;
    std::string err;
    WithTextures services;
    EXPECT_TRUE(run_grid(prog, opt, r, err, &services)) << err;
    if (warnings) *warnings = r.warnings;
    return r.output;
}

const char* const kNoCamera = "view 0 2 0 0 0 | proj 0 2 0 0";
const char* const kWrong = "wrong 0 0 0 -1";

}  // namespace

TEST(TextureInfo, APlainImageGivesItsSizeChannelsAndTexture) {
    Files files;
    EXPECT_EQ(ask(files.plain), std::string("res 1 48 20 | channels 1 3 | type 1 texture | ") + kNoCamera + " | " + kWrong + "\n");
}

TEST(TextureInfo, TheCameraMatricesComeFromTheFile) {
    Files files;
    EXPECT_EQ(ask(files.camera),
              std::string("res 1 16 8 | channels 1 1 | type 1 texture | view 1 1 3 4 5 | proj 1 2 1 -0.5 | ") + kWrong + "\n");
}

TEST(TextureInfo, MaketxEnvironmentAndShadowMapsSayWhatTheyAre) {
    Files files;
    EXPECT_EQ(ask(files.latlong), std::string("res 1 64 32 | channels 1 3 | type 1 environment | ") + kNoCamera + " | " + kWrong + "\n");
    std::string shadow = ask(files.shadow);
    EXPECT_EQ(shadow.substr(0, shadow.find(" | view")), "res 1 32 32 | channels 1 1 | type 1 shadow") << shadow;
}

TEST(TextureInfo, ASixFileCubeMapIsAnEnvironmentOfItsFaceSize) {
    Files files;
    EXPECT_EQ(ask(files.cube), std::string("res 1 24 24 | channels 1 3 | type 1 environment | ") + kNoCamera + " | " + kWrong + "\n");
}

TEST(TextureInfo, AMissingFileAnswersZeroAndWarnsNothing) {
    std::vector<std::string> warnings;
    EXPECT_EQ(ask("/no/such/map.tx", &warnings),
              std::string("res 0 -1 -1 | channels 0 -1 | type 0 none | ") + kNoCamera + " | " + kWrong + "\n");
    EXPECT_TRUE(warnings.empty());
    EXPECT_EQ(ask("/no/such/sky_%s.png", &warnings),
              std::string("res 0 -1 -1 | channels 0 -1 | type 0 none | ") + kNoCamera + " | " + kWrong + "\n");
    EXPECT_TRUE(warnings.empty());
}
