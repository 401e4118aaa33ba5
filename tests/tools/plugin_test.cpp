// slrender and the OpenImageIO plugin (runtime/render/image_io_plugin.h): OpenImageIO is loaded
// only for a texture map or a format beyond PNG and OpenEXR, and a missing or broken plugin is
// reported, naming the file, only when something needs it.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/test_util.h"

using mortar::test::run;
using mortar::test::TempDir;

namespace {

const std::string kBin = MORTAR_BIN_DIR;

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The shared objects the dynamic loader opened while slrender ran with `args` (LD_DEBUG=files
// reports each one on stderr).
std::string loaded_by(const std::string& slrender, const std::string& args, int& status) {
    std::string out, err;
    status = run("LD_DEBUG=files " + slrender + " " + args, &out, &err);
    return err;
}

// A shader that reads the texture map `name`.
const char* kTextured = "surface textured(string name = \"\") { Ci = color texture(name, s, t); }\n";

}  // namespace

TEST(Plugin, SlrenderLinksNoOpenImageIo) {
    std::string out, err;
    ASSERT_EQ(run("readelf -d " + kBin + "/slrender", &out, &err), 0) << err;
    EXPECT_TRUE(has(out, "libpng")) << out;
    EXPECT_TRUE(has(out, "libOpenEXR")) << out;
    EXPECT_FALSE(has(out, "OpenImageIO")) << out;
}

TEST(Plugin, OpenImageIoLoadsOnlyForTexturesAndOtherFormats) {
    TempDir dir;
    const std::string slrender = kBin + "/slrender";
    int status = 0;
    for (const char* name : {"plain.png", "plain.exr"}) {
        std::string log = loaded_by(slrender, "--res 16 16 -o " + dir.file(name), status);
        EXPECT_EQ(status, 0) << log;
        EXPECT_FALSE(has(log, "OpenImageIO")) << name;
        EXPECT_FALSE(has(log, "libmortar_oiio.so")) << name;
    }
    EXPECT_FALSE(has(loaded_by(slrender, "--version", status), "OpenImageIO"));
    std::string log = loaded_by(slrender, "--res 16 16 -o " + dir.file("plain.tif"), status);
    EXPECT_EQ(status, 0) << log;
    EXPECT_TRUE(has(log, "libmortar_oiio.so"));
    EXPECT_TRUE(has(log, "libOpenImageIO"));
    std::string sl = dir.write("textured.sl", kTextured);
    log = loaded_by(slrender, sl + " --res 16 16 --param name=\\\"" + dir.file("plain.png") + "\\\" -o " + dir.file("t.png"),
                    status);
    EXPECT_EQ(status, 0) << log;
    EXPECT_TRUE(has(log, "libOpenImageIO"));
}

TEST(Plugin, AMissingOrBrokenPluginIsReportedWhenNeededOnly) {
    // A copy of slrender in a folder of its own finds no plugin beside it (nor in ../lib).
    TempDir dir;
    std::filesystem::create_directories(dir.path / "bin");
    const std::string slrender = (dir.path / "bin" / "slrender").string();
    std::filesystem::copy_file(kBin + "/slrender", slrender);
    std::string out, err;
    // Nothing needs OpenImageIO: all is as usual.
    EXPECT_EQ(run(slrender + " --version", &out, &err), 0) << err;
    EXPECT_EQ(run(slrender + " --res 16 16 -o " + dir.file("a.png"), &out, &err), 0) << err;
    EXPECT_EQ(run(slrender + " --res 16 16 -o " + dir.file("a.exr"), &out, &err), 0) << err;
    // A TIFF needs it: a usage error before rendering, naming the file looked for, no image.
    EXPECT_EQ(run(slrender + " --res 16 16 -o " + dir.file("a.tif"), &out, &err), 2);
    EXPECT_TRUE(has(err, "'.tif' files are written through OpenImageIO")) << err;
    EXPECT_TRUE(has(err, "libmortar_oiio.so is not installed")) << err;
    EXPECT_TRUE(has(err, (dir.path / "bin" / "libmortar_oiio.so").string())) << err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("a.tif")));
    // A texture needs it: the render goes on with the fill value and a warning says why.
    std::string sl = dir.write("textured.sl", kTextured);
    EXPECT_EQ(run(slrender + " " + sl + " --res 16 16 --param name=\\\"" + dir.file("a.png") + "\\\" -o " + dir.file("t.png"),
                  &out, &err),
              0)
        << err;
    EXPECT_TRUE(has(err, "texture maps are read through OpenImageIO")) << err;
    EXPECT_TRUE(has(err, "libmortar_oiio.so is not installed")) << err;
    // A file of that name that is no shared library: dlopen's reason, with the file's name.
    const std::string fake = (dir.path / "bin" / "libmortar_oiio.so").string();
    dir.write("bin/libmortar_oiio.so", "not a shared library\n");
    EXPECT_EQ(run(slrender + " --res 16 16 -o " + dir.file("a.tif"), &out, &err), 2);
    EXPECT_TRUE(has(err, "cannot load the OpenImageIO plugin '" + fake + "': " + fake)) << err;
    EXPECT_TRUE(has(err, "file too short") || has(err, "invalid ELF header")) << err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("a.tif")));
}

// The preview's HTTP server (cpp-httplib, and with it OpenSSL and brotli) is libmortar_http.so,
// opened only by --serve; OpenEXR files need only OpenEXR's core library, not its C++ ones.
TEST(Plugin, OnlyThePreviewLoadsTheHttpServerAndOpenSsl) {
    TempDir dir;
    const std::string slrender = kBin + "/slrender";
    std::string out, err;
    ASSERT_EQ(run("readelf -d " + slrender, &out, &err), 0) << err;
    for (const char* lib : {"httplib", "libssl", "libcrypto", "brotli", "libOpenEXR-", "libImath", "libIex", "libIlmThread"})
        EXPECT_FALSE(has(out, lib)) << lib << " in\n" << out;
    EXPECT_TRUE(has(out, "libOpenEXRCore")) << out;
    int status = 0;
    for (const std::string& args : {std::string("--version"), "--res 16 16 -o " + dir.file("a.exr")}) {
        std::string log = loaded_by(slrender, args, status);
        EXPECT_EQ(status, 0) << log;
        EXPECT_FALSE(has(log, "libmortar_http.so")) << args;
        EXPECT_FALSE(has(log, "libssl")) << args;
    }
    // Without the plugin, --serve says which file it looked for; nothing else changes.
    std::filesystem::create_directories(dir.path / "bin");
    const std::string copy = (dir.path / "bin" / "slrender").string();
    std::filesystem::copy_file(slrender, copy);
    EXPECT_EQ(run(copy + " --serve 0", &out, &err), 1);
    EXPECT_TRUE(has(err, "the preview's HTTP server is a plugin, and libmortar_http.so is not installed")) << err;
    EXPECT_TRUE(has(err, (dir.path / "bin" / "libmortar_http.so").string())) << err;
    EXPECT_EQ(run(copy + " --res 16 16 -o " + dir.file("b.png"), &out, &err), 0) << err;
}
