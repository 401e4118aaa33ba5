// slrender --watch end to end: a shader and its header rewritten under a running slrender.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "tests/test_util.h"


namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using Rgb = std::array<int, 3>;
using mortar::test::Child;
using mortar::test::slurp;
using mortar::test::spawn;
using mortar::test::TempDir;

const std::string kBin = MORTAR_BIN_DIR;
// Generous: the suite runs beside other tests on a loaded two-core machine.
constexpr auto kTimeout = mortar::test::kHangGuard;

// The centre pixel of an 8-bit image (on the sphere), or nothing while the file is not there.
bool centre(const std::string& path, Rgb& out) {
    std::error_code ec;
    if (!fs::exists(path, ec)) return false;
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        (void)OIIO::geterror();
        return false;
    }
    const OIIO::ImageSpec& spec = in->spec();
    std::vector<unsigned char> px(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
    if (spec.nchannels < 3 || !in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, px.data())) return false;
    size_t at = (static_cast<size_t>(spec.height / 2) * spec.width + spec.width / 2) * spec.nchannels;
    out = {px[at], px[at + 1], px[at + 2]};
    return true;
}

// Writes a file in place and moves its modification time on by a second each time, so the change is
// seen on any file system's timestamp granularity.
void rewrite(const std::string& path, const std::string& text) {
    static int step = 0;
    std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
    fs::last_write_time(path, fs::file_time_type::clock::now() + std::chrono::seconds(++step));
}

}  // namespace

TEST(SlrenderWatch, RendersAgainOnEachChangeAndKeepsTheLastGoodImage) {
    TempDir dir, logs;
    std::string sl = dir.write("k.sl", "surface k() {\n    Ci = color(1, 0, 0);\n}\n");
    std::string header = dir.file("tint.h"), png = dir.file("k.png");
    std::string out = logs.file("out"), err = logs.file("err");
    Child child;
    child.pid = spawn({kBin + "/slrender", sl, "--watch", "-o", png, "--res", "32", "32"}, out, err);
    ASSERT_GT(child.pid, 0);

    // Polls until `done` holds; fails (and the child is killed) after kTimeout or if slrender ends.
    auto wait_for = [&](const std::string& what, const std::function<bool()>& done) {
        for (auto start = Clock::now(); !done();) {
            if (child.ended()) return testing::AssertionFailure() << "slrender ended while waiting for " << what
                                                                  << "; stderr:\n" << slurp(err);
            if (Clock::now() - start > kTimeout)
                return testing::AssertionFailure() << "no " << what << " before the hang guard; stderr:\n" << slurp(err);
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        return testing::AssertionSuccess();
    };
    auto wait_for_colour = [&](const Rgb& want) {
        Rgb got{};
        return wait_for("image of " + testing::PrintToString(want), [&] { return centre(png, got) && got == want; });
    };

    ASSERT_TRUE(wait_for_colour({255, 0, 0}));
    rewrite(sl, "surface k() {\n    Ci = color(0, 1, 0);\n}\n");
    ASSERT_TRUE(wait_for_colour({0, 255, 0}));

    // A broken shader: its diagnostic, with the right line, and the green image stays byte for byte.
    const std::string green = slurp(png);
    rewrite(sl, "surface k() {\n    float x = 1;\n    Ci = nosuch * x;\n}\n");
    ASSERT_TRUE(wait_for("the diagnostic", [&] { return slurp(err).find("k.sl:3:10: error:") != std::string::npos; }));
    EXPECT_NE(slurp(err).find("'nosuch'"), std::string::npos) << slurp(err);
    EXPECT_EQ(slurp(png), green);

    // Good again, through a header; then only the header changes.
    std::ofstream(header) << "#define TINT color(0, 0, 1)\n";
    rewrite(sl, "#include \"tint.h\"\nsurface k() {\n    Ci = TINT;\n}\n");
    ASSERT_TRUE(wait_for_colour({0, 0, 255}));
    rewrite(header, "#define TINT color(1, 1, 0)\n");
    ASSERT_TRUE(wait_for_colour({255, 255, 0}));

    // An editor that saves by rename leaves the file missing for a moment: said once, then rendered.
    fs::remove(sl);
    ASSERT_TRUE(wait_for("the note that it is gone", [&] { return slurp(err).find("k.sl is gone") != std::string::npos; }));
    rewrite(sl, "#include \"tint.h\"\nsurface k() {\n    Ci = TINT * color(1, 0, 1);\n}\n");
    ASSERT_TRUE(wait_for_colour({255, 0, 0}));
    std::string log = slurp(err);
    EXPECT_EQ(log.find("k.sl is gone"), log.rfind("k.sl is gone")) << log;

    // One line on stdout per image, with its timing (printed just after the image is renamed
    // into place, so it may trail the image by a moment).
    auto wrote = [&] {
        std::string lines = slurp(out);
        size_t n = 0;
        for (size_t at = lines.find("slrender: wrote " + png + " (32x32, 1 spp, k on a sphere, "); at != std::string::npos;
             at = lines.find("slrender: wrote", at + 1))
            ++n;
        return n;
    };
    EXPECT_TRUE(wait_for("five lines on stdout", [&] { return wrote() >= 5; })) << slurp(out);

    ASSERT_EQ(kill(child.pid, SIGINT), 0);
    for (auto sent = Clock::now(); !child.ended();) {
        ASSERT_LT(Clock::now() - sent, kTimeout) << "slrender hung after SIGINT";
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    EXPECT_TRUE(WIFSIGNALED(child.status) && WTERMSIG(child.status) == SIGINT) << "wait status " << child.status;
    EXPECT_NE(slurp(err).find("slrender: stopped by SIGINT; stopped watching; " + png + " holds the last good render\n"),
              std::string::npos)
        << slurp(err);
    std::vector<std::string> left;
    for (const auto& e : fs::directory_iterator(dir.path)) left.push_back(e.path().filename().string());
    std::sort(left.begin(), left.end());
    EXPECT_EQ(left, (std::vector<std::string>{"k.png", "k.sl", "tint.h"}));
    Rgb last{};
    EXPECT_TRUE(centre(png, last) && last == (Rgb{255, 0, 0}));
}

TEST(SlrenderWatch, NeedsAShaderSourceFile) {
    TempDir dir;
    std::string slo = dir.write("k.slo", "not really bytecode");
    struct Case {
        std::string args, message;
    };
    for (const Case& c : {Case{"--watch", "built in"}, Case{"brick --watch", "'brick' is a shipped shader"},
                          Case{slo + " --watch", "compiled bytecode"}, Case{dir.file("none.sl") + " --watch", "no such file"},
                          Case{"--watch --serve 0", "excludes"}}) {
        SCOPED_TRACE(c.args);
        std::string o, e;
        EXPECT_EQ(mortar::test::run(kBin + "/slrender " + c.args + " -o " + dir.file("x.png"), &o, &e), 2);
        EXPECT_NE(e.find(c.message), std::string::npos) << e;
        EXPECT_EQ(o, "");
    }
    EXPECT_FALSE(fs::exists(dir.file("x.png")));
}
