// The embedding API (include/mortar/mortar.h) as a host uses it, linked as the shared library.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "mortar/image.h"
#include "mortar/mortar.h"
#include "tests/test_util.h"

namespace {

const std::string kSrc = MORTAR_SOURCE_DIR;

mortar::Shader compile(const mortar::ShadingSystem& sys, const std::string& text) {
    mortar::CompileResult r = sys.compile_string(text, "test.sl");
    EXPECT_TRUE(r.ok()) << r.text;
    return r.shader;
}

}  // namespace

TEST(ShadingSystem, DiagnosticsComeBackAsData) {
    mortar::ShadingSystem sys;
    mortar::CompileResult r = sys.compile_string("surface s() {\n    float h;\n    th = 1;\n}\n", "lecture.sl");
    EXPECT_FALSE(r.ok());
    ASSERT_GE(r.messages.size(), 2u);
    EXPECT_EQ(r.messages[0].severity, mortar::MessageSeverity::Error);
    EXPECT_EQ(r.messages[0].file, "lecture.sl");
    EXPECT_EQ(r.messages[0].line, 3);
    EXPECT_EQ(r.messages[0].column, 5);
    EXPECT_EQ(r.messages[0].message, "undeclared variable 'th'; did you mean 'h'?");
    // The note that goes with it, at the declaration.
    EXPECT_EQ(r.messages[1].severity, mortar::MessageSeverity::Note);
    EXPECT_EQ(r.messages[1].line, 2);
    EXPECT_EQ(r.messages[1].column, 11);
    EXPECT_NE(r.text.find("lecture.sl:3:5: error: undeclared variable 'th'"), std::string::npos) << r.text;
}

TEST(ShadingSystem, MacroMessagesPointAtTheUseAndTheDefinition) {
    mortar::ShadingSystem sys;
    sys.define("GAIN", "missing");
    mortar::CompileResult r = sys.compile_string("surface s() {\n    Ci = GAIN;\n}\n", "m.sl");
    ASSERT_FALSE(r.ok());
    ASSERT_GE(r.messages.size(), 2u);
    EXPECT_EQ(r.messages[0].line, 2);
    EXPECT_EQ(r.messages[1].severity, mortar::MessageSeverity::Note);
    EXPECT_EQ(r.messages[1].message, "expanded from macro 'GAIN'");
}

TEST(ShadingSystem, MissingFileAndUnknownShippedShader) {
    mortar::ShadingSystem sys;
    mortar::CompileResult r = sys.compile_file("/nonexistent/x.sl");
    EXPECT_FALSE(r.ok());
    ASSERT_FALSE(r.messages.empty());
    EXPECT_EQ(r.messages[0].severity, mortar::MessageSeverity::Error);
    r = sys.compile_file("/nonexistent/x.slo");
    EXPECT_FALSE(r.ok());
    ASSERT_EQ(r.messages.size(), 1u);
    r = sys.compile_shipped("no_such_shader");
    EXPECT_FALSE(r.ok());
    ASSERT_EQ(r.messages.size(), 1u);
    EXPECT_NE(r.messages[0].message.find("brick"), std::string::npos) << r.messages[0].message;
}

TEST(ShadingSystem, IncludeDirsAndFilesOnDisk) {
    mortar::test::TempDir dir;
    std::filesystem::create_directories(dir.path / "inc");
    dir.write("inc/gain.h", "#define GAIN 0.5\n");
    std::string path = dir.write("g.sl", "#include \"gain.h\"\nsurface g() { Ci = GAIN; }\n");
    mortar::ShadingSystem sys;
    EXPECT_FALSE(sys.compile_file(path).ok());
    sys.add_include_dir((dir.path / "inc").string());
    mortar::CompileResult r = sys.compile_file(path);
    ASSERT_TRUE(r.ok()) << r.text;
    // The bytecode round-trips through a .slo file.
    std::vector<uint8_t> bytes = r.shader.bytecode();
    std::ofstream(dir.file("g.slo"), std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                                            static_cast<std::streamsize>(bytes.size()));
    mortar::CompileResult again = sys.compile_file(dir.file("g.slo"));
    ASSERT_TRUE(again.ok()) << again.text;
    EXPECT_EQ(again.shader.name(), "g");
    EXPECT_EQ(again.shader.type(), mortar::ShaderType::Surface);
}

TEST(Shader, ParametersWithTheirDefaults) {
    mortar::ShadingSystem sys;
    mortar::CompileResult r = sys.compile_shipped("spotlight");
    ASSERT_TRUE(r.ok()) << r.text;
    EXPECT_EQ(r.shader.type(), mortar::ShaderType::Light);
    const mortar::ParamInfo* cone = r.shader.find_param("coneangle");
    ASSERT_NE(cone, nullptr);
    EXPECT_EQ(cone->type, mortar::ParamType::Float);
    ASSERT_EQ(cone->default_value.size(), 1u);
    EXPECT_NEAR(cone->default_value[0], 30.0 * M_PI / 180.0, 1e-6);  // radians(30)
    const mortar::ParamInfo* from = r.shader.find_param("from");
    ASSERT_NE(from, nullptr);
    EXPECT_EQ(from->type, mortar::ParamType::Point);
    EXPECT_EQ(from->components(), 3);

    mortar::Shader s = compile(sys, "surface p(string name = \"brick\"; float k[3] = {1, 2, 3};"
                                    " output varying color glow = 0; matrix m = 1) { glow = k[1]; }");
    ASSERT_EQ(s.params().size(), 4u);
    EXPECT_EQ(s.params()[0].type, mortar::ParamType::String);
    EXPECT_EQ(s.params()[0].default_string, "brick");
    EXPECT_EQ(s.params()[1].array_length, 3);
    EXPECT_EQ(s.params()[1].default_value, (std::vector<float>{1, 2, 3}));
    EXPECT_TRUE(s.params()[2].output);
    EXPECT_TRUE(s.params()[2].varying);
    EXPECT_EQ(s.params()[3].default_value.size(), 16u);
    EXPECT_EQ(s.params()[3].default_value[5], 1.0f);
    EXPECT_EQ(s.params()[3].default_value[1], 0.0f);
}

TEST(Shader, SettingParametersChecksNamesAndCounts) {
    mortar::ShadingSystem sys;
    mortar::Shader s = compile(sys, "surface p(color c = 1; float k[2] = {0, 0}; string tag = \"\") { Ci = c; }");
    std::string error;
    EXPECT_FALSE(s.set_param("nope", 1.0f, &error));
    EXPECT_NE(error.find("has no parameter 'nope' (its parameters: c, k, tag)"), std::string::npos) << error;
    EXPECT_FALSE(s.set_param("k", {1, 2, 3}, &error));
    EXPECT_NE(error.find("give 2 values (got 3)"), std::string::npos) << error;
    EXPECT_FALSE(s.set_param("tag", 1.0f, &error));
    EXPECT_FALSE(s.set_param_string("c", "x", &error));
    EXPECT_TRUE(s.set_param("c", 0.5f));  // one value for the three components
    EXPECT_TRUE(s.set_param_string("tag", "t"));

    // Copies are independent instances of one compiled shader.
    mortar::Shader other = s;
    other.set_param("c", {0.0f, 1.0f, 0.0f});
    float one = 1.0f;
    mortar::Batch b;
    b.size = 1;
    b.set("s", &one);
    mortar::BatchResult ra, rb;
    ASSERT_TRUE(sys.run(s, b, ra, &error)) << error;
    ASSERT_TRUE(sys.run(other, b, rb, &error)) << error;
    EXPECT_EQ(*ra.find("Ci"), (std::vector<float>{0.5f, 0.5f, 0.5f}));
    EXPECT_EQ(*rb.find("Ci"), (std::vector<float>{0.0f, 1.0f, 0.0f}));
    s.clear_params();
    ASSERT_TRUE(sys.run(s, b, ra, &error)) << error;
    EXPECT_EQ(*ra.find("Ci"), (std::vector<float>{1.0f, 1.0f, 1.0f}));
}

TEST(ShadingSystem, RunsBatchesOfAnyLength) {
    mortar::ShadingSystem sys;
    mortar::Shader s = compile(sys, "surface st(output varying float sum = 0) { Ci = color(s, t, 0); sum = s + t; }");
    for (size_t n : {size_t{0}, size_t{1}, size_t{255}, size_t{256}, size_t{257}, size_t{5000}}) {
        std::vector<float> sv(n), tv(n);
        for (size_t i = 0; i < n; ++i) {
            sv[i] = static_cast<float>(i) * 0.25f;
            tv[i] = -static_cast<float>(i);
        }
        mortar::Batch b;
        b.size = n;
        b.set("s", sv.data()).set("t", tv.data());
        b.outputs = {"Ci", "sum", "Oi"};
        mortar::BatchResult r;
        std::string error;
        ASSERT_TRUE(sys.run(s, b, r, &error)) << error;
        const std::vector<float>& ci = *r.find("Ci");
        const std::vector<float>& sum = *r.find("sum");
        ASSERT_EQ(ci.size(), 3 * n);
        ASSERT_EQ(sum.size(), n);
        for (size_t i = 0; i < n; ++i) {
            ASSERT_EQ(ci[3 * i], sv[i]) << n << " " << i;
            ASSERT_EQ(ci[3 * i + 1], tv[i]);
            ASSERT_EQ(ci[3 * i + 2], 0.0f);
            ASSERT_EQ(sum[i], sv[i] + tv[i]);
        }
        // Oi was not written: it keeps its default (zero).
        for (float o : *r.find("Oi")) ASSERT_EQ(o, 0.0f);
    }
}

TEST(ShadingSystem, BatchRowsGiveDerivativesInBothDirections) {
    mortar::ShadingSystem sys;
    mortar::Shader s = compile(sys, "surface d(output varying float du_ = 0, dv_ = 0) {"
                                    " float x = 3 * u + 5 * v; du_ = Du(x); dv_ = Dv(x); }");
    const int w = 10, h = 30;  // 300 points: a chunk of 25 rows, then one of 5
    std::vector<float> u(w * h), v(w * h), du(w * h, 1.0f / (w - 1)), dv(w * h, 1.0f / (h - 1));
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            u[static_cast<size_t>(j * w + i)] = static_cast<float>(i) / (w - 1);
            v[static_cast<size_t>(j * w + i)] = static_cast<float>(j) / (h - 1);
        }
    mortar::Batch b;
    b.size = w * h;
    b.row_length = w;
    b.set("u", u.data()).set("v", v.data()).set("du", du.data()).set("dv", dv.data());
    b.outputs = {"du_", "dv_"};
    mortar::BatchResult r;
    std::string error;
    ASSERT_TRUE(sys.run(s, b, r, &error)) << error;
    for (size_t i = 0; i < b.size; ++i) {
        ASSERT_NEAR((*r.find("du_"))[i], 3.0f, 1e-3) << i;
        ASSERT_NEAR((*r.find("dv_"))[i], 5.0f, 1e-3) << i;
    }
    b.row_length = 7;  // 300 is not a multiple of 7
    EXPECT_FALSE(sys.run(s, b, r, &error));
}

TEST(ShadingSystem, SetBandlimitCompilesTheSmoothedShader) {
    // step(0.5, u) over rows of 41 points, u = i / 40, du = 1 / 40: without a renderer's footprint
    // filterwidth(u) is |Du(u) du| = du, so the smoothed step is Phi((u - 0.5) / (du / sqrt(12))).
    mortar::ShadingSystem sys;
    sys.set_bandlimit(true);
    mortar::Shader s = compile(sys, "surface b(output varying float o = 0) { o = step(0.5, u); }");
    const int w = 41, h = 3;
    std::vector<float> u(w * h), v(w * h), du(w * h, 1.0f / (w - 1)), dv(w * h, 0.5f);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            u[static_cast<size_t>(j * w + i)] = static_cast<float>(i) / (w - 1);
            v[static_cast<size_t>(j * w + i)] = static_cast<float>(j) / (h - 1);
        }
    mortar::Batch b;
    b.size = w * h;
    b.row_length = w;
    b.set("u", u.data()).set("v", v.data()).set("du", du.data()).set("dv", dv.data());
    b.outputs = {"o"};
    mortar::BatchResult r;
    std::string error;
    ASSERT_TRUE(sys.run(s, b, r, &error)) << error;
    const double sigma = 1.0 / (w - 1) / std::sqrt(12.0);
    for (size_t i = 0; i < b.size; ++i) {
        const double want = 0.5 * std::erfc(-(u[i] - 0.5) / sigma / std::sqrt(2.0));
        ASSERT_NEAR((*r.find("o"))[i], want, 1e-5) << i;
    }
    EXPECT_NEAR((*r.find("o"))[20], 0.5, 1e-6);  // on the edge: half
    EXPECT_GT((*r.find("o"))[21], 0.99);          // a step away: sqrt(12) sigmas
    // A compiled .slo has no source to smooth: a message, no shader.
    mortar::test::TempDir dir;
    mortar::ShadingSystem plain;
    mortar::CompileResult c = plain.compile_string("surface q() { Ci = step(0.5, u); }", "q.sl");
    ASSERT_TRUE(c.ok());
    std::vector<uint8_t> bytes = c.shader.bytecode();
    std::string slo = dir.write("q.slo", std::string(bytes.begin(), bytes.end()));
    mortar::CompileResult again = sys.compile_file(slo);
    EXPECT_FALSE(again.ok());
    EXPECT_NE(again.text.find("set_bandlimit needs the shader's source"), std::string::npos) << again.text;
}

TEST(ShadingSystem, VaryingParametersFromTheBatchAndPrintf) {
    mortar::ShadingSystem sys;
    mortar::Shader s = compile(sys, "surface v(varying float k = 0; uniform float g = 2) {"
                                    " Ci = k * g; printf(\"%g \", k); }");
    std::vector<float> k = {1, 2, 3};
    mortar::Batch b;
    b.size = 3;
    b.set("k", k.data());
    mortar::BatchResult r;
    std::string error;
    ASSERT_TRUE(sys.run(s, b, r, &error)) << error;
    EXPECT_EQ(*r.find("Ci"), (std::vector<float>{2, 2, 2, 4, 4, 4, 6, 6, 6}));
    EXPECT_EQ(r.printed, "1 2 3 ");
    // A uniform parameter, a name that is neither global nor parameter, an output nobody has.
    mortar::Batch bad = b;
    bad.inputs = {{"g", k.data()}};
    EXPECT_FALSE(sys.run(s, bad, r, &error));
    EXPECT_NE(error.find("uniform: set it with Shader::set_param"), std::string::npos) << error;
    bad.inputs = {{"st", k.data()}};
    EXPECT_FALSE(sys.run(s, bad, r, &error));
    EXPECT_NE(error.find("'st' is neither"), std::string::npos) << error;
    bad = b;
    bad.outputs = {"nonsense"};
    EXPECT_FALSE(sys.run(s, bad, r, &error));
}

TEST(ShadingSystem, ARunawayShaderStopsAtTheBudget) {
    mortar::ShadingSystem sys;
    sys.set_instruction_budget(10000);
    mortar::Shader s = compile(sys, "surface loop() { float x = 0; while (1 > 0) { x += 1; } Ci = x; }");
    mortar::Batch b;
    b.size = 10;
    mortar::BatchResult r;
    std::string error;
    EXPECT_FALSE(sys.run(s, b, r, &error));
    EXPECT_NE(error.find("instruction budget"), std::string::npos) << error;
}

TEST(ShadingSystem, RendersIntoMemory) {
    mortar::ShadingSystem sys;
    mortar::Shader flat = compile(sys, "surface flat(color c = 1) { Ci = c; Oi = 1; }");
    flat.set_param("c", {0.25f, 0.5f, 0.75f});
    mortar::RenderSettings rs;
    rs.width = 40;
    rs.height = 20;
    rs.object = mortar::Object::Plane;
    rs.background[0] = 0.0f;
    rs.background[1] = 0.125f;
    rs.background[2] = 1.0f;
    mortar::Image img;
    std::string error;
    ASSERT_TRUE(sys.render(flat, rs, img, &error)) << error;
    ASSERT_EQ(img.width, 40);
    ASSERT_EQ(img.height, 20);
    ASSERT_EQ(img.rgb.size(), 40u * 20u * 3u);
    EXPECT_EQ(img.pixel(20, 10)[0], 0.25f);
    EXPECT_EQ(img.pixel(20, 10)[2], 0.75f);
    EXPECT_EQ(img.pixel(0, 0)[1], 0.125f);

    // Lit: matte under the default rig is brighter on the side the key light comes from
    // (upper left); with no lights at all it is black.
    mortar::Shader matte = sys.compile_shipped("matte").shader;
    rs.object = mortar::Object::Sphere;
    rs.width = rs.height = 32;
    ASSERT_TRUE(sys.render(matte, rs, img, &error)) << error;
    EXPECT_GT(img.pixel(10, 12)[0], img.pixel(22, 20)[0]);
    rs.default_lights = false;
    ASSERT_TRUE(sys.render(matte, rs, img, &error)) << error;
    EXPECT_EQ(img.pixel(16, 16)[0], 0.0f);

    rs.width = 0;
    EXPECT_FALSE(sys.render(matte, rs, img, &error));
    rs.width = 32;
    rs.lights = {matte};
    EXPECT_FALSE(sys.render(matte, rs, img, &error));
    EXPECT_NE(error.find("not a light"), std::string::npos) << error;
    mortar::Shader light = sys.compile_shipped("distantlight").shader;
    rs.lights = {};
    EXPECT_FALSE(sys.render(light, rs, img, &error));
}

TEST(ShadingSystem, ImagesToFiles) {
    mortar::test::TempDir dir;
    mortar::ShadingSystem sys;
    mortar::Shader brick = sys.compile_shipped("brick").shader;
    mortar::RenderSettings rs;
    rs.width = rs.height = 16;
    std::string error;
    ASSERT_TRUE(mortar::render_to_file(sys, brick, rs, dir.file("b.png"), &error)) << error;
    EXPECT_GT(std::filesystem::file_size(dir.file("b.png")), 8u);
    EXPECT_FALSE(mortar::render_to_file(sys, brick, rs, dir.file("b.unknownformat"), &error));
    EXPECT_FALSE(std::filesystem::exists(dir.file("b.unknownformat")));
    mortar::Image empty;
    EXPECT_FALSE(mortar::write_image(dir.file("e.png"), empty, &error));
}

TEST(ShadingSystem, VersionAndChunkSize) {
    EXPECT_STREQ(mortar::version(), "0.1.0");
    EXPECT_EQ(mortar::chunk_size(), 256);
    EXPECT_FALSE(mortar::ShadingSystem::shipped_shaders().empty());
}

TEST(Shader, DefaultsAreTheDeclaredValuesNotWhatTheBodyAssigns) {
    mortar::ShadingSystem sys;
    // The body assigns both parameters: their defaults are still the declarations'.
    mortar::Shader s = compile(sys, "surface p(float Kd = 0.5; output varying color glow = 0) {\n"
                                    "    Kd = Kd * 2; glow = color(1, 0, 0); Ci = Kd; Oi = 1;\n}\n");
    ASSERT_EQ(s.params().size(), 2u);
    EXPECT_EQ(s.params()[0].default_value, (std::vector<float>{0.5f}));
    EXPECT_EQ(s.params()[1].default_value, (std::vector<float>{0, 0, 0}));
    // A body that never ends at the zero point does not lose the defaults (nor run to its budget).
    mortar::Shader loop = compile(sys, "surface loop(float k = 3; color c = color(1, 2, 3)) {\n"
                                       "    float x = 0; while (1 > 0) { x += 1; } Ci = x * k * c;\n}\n");
    ASSERT_EQ(loop.params().size(), 2u);
    EXPECT_EQ(loop.params()[0].default_value, (std::vector<float>{3.0f}));
    EXPECT_EQ(loop.params()[1].default_value, (std::vector<float>{1, 2, 3}));
}

TEST(ShadingSystem, ABatchSizeWhoseOutputsOverflowIsAnError) {
    mortar::ShadingSystem sys;
    mortar::Shader s = compile(sys, "surface flat() { Ci = 1; Oi = 1; }");
    mortar::Batch b;
    b.size = SIZE_MAX / 3 + 2;  // times the 3 floats of Ci wraps to 5 floats
    mortar::BatchResult r;
    std::string error;
    EXPECT_FALSE(sys.run(s, b, r, &error));
    EXPECT_NE(error.find("too large"), std::string::npos) << error;
}
