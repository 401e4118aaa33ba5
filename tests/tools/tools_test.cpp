// The command-line programs end to end: slc writes .slo files (whole or not at all), slinfo
// describes them, slrun runs them, and each says what is wrong with bad input.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <regex>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tests/test_util.h"

using mortar::test::run;
using mortar::test::Child;
using mortar::test::TempDir;

namespace {

const std::string kBin = MORTAR_BIN_DIR;
const std::string kSrc = MORTAR_SOURCE_DIR;

std::string slc(const std::string& a) { return kBin + "/slc " + a; }
std::string slinfo(const std::string& a) { return kBin + "/slinfo " + a; }
std::string slrun(const std::string& a) { return kBin + "/slrun " + a; }

}  // namespace

TEST(Tools, SlcWritesASloThatSlinfoDescribes) {
    TempDir dir;
    std::string slo = dir.file("brick.slo"), out, err;
    ASSERT_EQ(run(slc(kSrc + "/shaders/brick.sl -o " + slo), &out, &err), 0) << err;
    EXPECT_TRUE(std::filesystem::exists(slo));
    ASSERT_EQ(run(slinfo(slo), &out, &err), 0) << err;
    // The brick's parameters as the lecture declares them.
    EXPECT_EQ(out,
              "surface brick\n"
              "    uniform float Ka = 1\n"
              "    uniform float Kd = 1\n"
              "    uniform color Cbrick = [0.5 0.15 0.14]\n"
              "    uniform color Cmortar = [0.5 0.5 0.5]\n");
}

TEST(Tools, SlinfoEvaluatesDefaultExpressionsAndReadsSource) {
    std::string out, err;
    ASSERT_EQ(run(slinfo(kSrc + "/shaders/spotlight.sl"), &out, &err), 0) << err;
    // radians(30) = 0.523599 and radians(5) = 0.0872665 to slinfo's six significant digits.
    EXPECT_NE(out.find("    uniform float coneangle = 0.523599\n"), std::string::npos) << out;
    EXPECT_NE(out.find("    uniform float conedeltaangle = 0.0872665\n"), std::string::npos) << out;
    EXPECT_NE(out.find("    uniform point from = [0 0 0]\n"), std::string::npos) << out;
}

TEST(Tools, SlinfoShowsTheDeclaredDefaultsNotWhatTheBodyDoes) {
    // The body doubles Kd and then never ends: slinfo runs only the default code, so it prints
    // the declared 0.5 (not 1) and does not spend the body's instruction budget.
    TempDir dir;
    std::string sl = dir.write("q.sl", "surface q(float Kd = 0.5) { Kd *= 2; while (1) Ci = Kd; }\n"), out, err;
    ASSERT_EQ(run(slinfo(sl), &out, &err), 0) << err;
    EXPECT_EQ(out, "surface q\n    uniform float Kd = 0.5\n");
}

TEST(Tools, SlcWithoutOutputNamesTheFileAfterTheShader) {
    TempDir dir;
    std::string out, err;
    ASSERT_EQ(run("cd " + dir.path.string() + " && " + slc(kSrc + "/shaders/matte.sl"), &out, &err), 0) << err;
    EXPECT_TRUE(std::filesystem::exists(dir.path / "matte.slo"));
}

TEST(Tools, SlcAssemblyListing) {
    std::string out, err;
    ASSERT_EQ(run(slc("-S " + kSrc + "/shaders/constant.sl"), &out, &err), 0) << err;
    EXPECT_NE(out.find("surface constant\n"), std::string::npos) << out;
    EXPECT_NE(out.find("Ci = Os * Cs;"), std::string::npos) << out;
    EXPECT_NE(out.find(" MUL "), std::string::npos) << out;
}

TEST(Tools, SlcBandlimitListsWhatThePassMadeOfEachLine) {
    // The brick's lines as the pass treats them: the row test is a comparison of mod(tt * 0.5, 1)
    // (a periodic ramp), the if blends, ss -= sbrick completes the fract idiom, the steps are pulse
    // trains; sqrt stays point-sampled with its reason; and the listing uses the __bl_ builtins.
    std::string out, err;
    ASSERT_EQ(run(slc("-S --bandlimit " + kSrc + "/shaders/brick.sl -o /dev/null"), &out, &err), 0) << err;
    EXPECT_NE(out.find("brick.sl:17: comparison of a periodic ramp smoothed as its pulse train\n"), std::string::npos) << out;
    EXPECT_NE(out.find("brick.sl:17: if blended by its smoothed condition\n"), std::string::npos) << out;
    EXPECT_NE(out.find("brick.sl:21: x - floor(x) kept exact"), std::string::npos) << out;
    EXPECT_NE(out.find("brick.sl:23: step of a periodic ramp smoothed as its pulse train\n"), std::string::npos) << out;
    EXPECT_NE(out.find("__bl_stepfract"), std::string::npos) << out;
    ASSERT_EQ(run(slc("-S --bandlimit " + kSrc + "/shaders/wood.sl -o /dev/null"), &out, &err), 0) << err;
    EXPECT_NE(out.find("wood.sl:9: sqrt left point-sampled: no rule for it\n"), std::string::npos) << out;
    // Without the flag there is no such listing and no smoothed builtin.
    ASSERT_EQ(run(slc("-S " + kSrc + "/shaders/brick.sl -o /dev/null"), &out, &err), 0) << err;
    EXPECT_EQ(out.find("--bandlimit"), std::string::npos);
    EXPECT_EQ(out.find("__bl_"), std::string::npos);
}

TEST(Tools, BandlimitNeedsTheSourceNotASlo) {
    TempDir dir;
    std::string slo = dir.file("brick.slo"), out, err;
    ASSERT_EQ(run(slc(kSrc + "/shaders/brick.sl -o " + slo), &out, &err), 0) << err;
    EXPECT_EQ(run(slrun("--bandlimit " + slo), &out, &err), 1);
    EXPECT_NE(err.find("brick.slo: --bandlimit needs the shader's source (.sl)"), std::string::npos) << err;
}

TEST(Tools, AFailedWriteLeavesNothingBehind) {
    TempDir dir;
    std::string out, err;
    EXPECT_EQ(run(slc(kSrc + "/shaders/brick.sl -o " + dir.file("missing/folder/brick.slo")), &out, &err), 1);
    EXPECT_NE(err.find("cannot create the file"), std::string::npos) << err;
    // A shader with errors does not replace an existing output.
    std::string slo = dir.write("keep.slo", "old contents");
    std::string bad = dir.write("bad.sl", "surface b() { Ci = ; }\n");
    EXPECT_EQ(run(slc(bad + " -o " + slo), &out, &err), 1);
    std::ifstream in(slo);
    std::string kept((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(kept, "old contents");
    for (const auto& e : std::filesystem::directory_iterator(dir.path))
        EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(Tools, CorruptSloFilesGetAMessageAndExitOne) {
    TempDir dir;
    std::string out, err;
    std::string slo = dir.file("brick.slo");
    ASSERT_EQ(run(slc(kSrc + "/shaders/brick.sl -o " + slo)), 0);
    std::string bytes;
    {
        std::ifstream in(slo, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    std::string cut = dir.write("cut.slo", bytes.substr(0, bytes.size() / 2));
    EXPECT_EQ(run(slinfo(cut), &out, &err), 1);
    EXPECT_EQ(err.rfind("error: " + cut + ": ", 0), 0u) << err;
    std::string junk = dir.write("junk.slo", "this is not bytecode");
    EXPECT_EQ(run(slinfo(junk), &out, &err), 1);
    EXPECT_NE(err.find("not a compiled shader (bad magic number)"), std::string::npos) << err;
    EXPECT_EQ(run(slrun(junk), &out, &err), 1);
    EXPECT_EQ(run(slinfo(dir.file("absent.slo")), &out, &err), 1);
    EXPECT_NE(err.find("no such file or directory"), std::string::npos) << err;
}

TEST(Tools, SlrunPrintsWhatTheShaderPrintsInLaneOrder) {
    TempDir dir;
    std::string sl = dir.write("p.sl", "surface p(float k = 1;) { printf(\"%.2f\\n\", u * k); }\n");
    std::string out, err;
    ASSERT_EQ(run(slrun(sl + " --grid 3 2"), &out, &err), 0) << err;
    EXPECT_EQ(out, "0.00\n0.50\n1.00\n0.00\n0.50\n1.00\n");
    ASSERT_EQ(run(slrun(sl + " --grid 3 1 -p k=2"), &out, &err), 0) << err;
    EXPECT_EQ(out, "0.00\n1.00\n2.00\n");
    EXPECT_EQ(run(slrun(sl + " -p k"), &out, &err), 2);
    EXPECT_NE(err.find("'k': expected NAME=VALUE"), std::string::npos) << err;
    EXPECT_EQ(run(slrun(sl + " -p nothere=1"), &out, &err), 2);
    EXPECT_NE(err.find("has no parameter 'nothere' (its parameters: k)"), std::string::npos) << err;
}

TEST(Tools, SlrunSavesAnImage) {
    TempDir dir;
    std::string ppm = dir.file("ci.ppm"), out, err;
    ASSERT_EQ(run(slrun(kSrc + "/shaders/constant.sl --grid 4 3 --image Ci " + ppm), &out, &err), 0) << err;
    // P6 header, then 4*3 white pixels (Cs = Os = 1 on the grid).
    std::ifstream in(ppm, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::string header = "P6\n4 3\n255\n";
    ASSERT_EQ(bytes.size(), header.size() + 36);
    EXPECT_EQ(bytes.substr(0, header.size()), header);
    EXPECT_EQ(bytes.substr(header.size()), std::string(36, '\xff'));
}

TEST(Tools, EveryToolHasHelpAndVersion) {
    for (const char* tool : {"slc", "slinfo", "slrun"}) {
        std::string out, err;
        EXPECT_EQ(run(kBin + "/" + tool + " --help", &out, &err), 0) << tool;
        EXPECT_NE(out.find("Exit status"), std::string::npos) << tool << out;
        EXPECT_EQ(run(kBin + "/" + tool + " --version", &out, &err), 0) << tool;
        EXPECT_NE(out.find("0.1.0"), std::string::npos) << tool << out;
        EXPECT_EQ(run(kBin + "/" + tool + " --bogus", &out, &err), 2) << tool;
    }
}

namespace {

std::string slrender(const std::string& a) { return kBin + "/slrender " + a; }

bool only_files(const TempDir& dir, std::initializer_list<std::string> names) {
    size_t n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir.path)) {
        ++n;
        bool expected = false;
        for (const auto& name : names) expected |= e.path().filename() == name;
        if (!expected) return false;
    }
    return n == names.size();
}

}  // namespace

TEST(Slrender, RendersTheDefaultAndSaysWhereItWrote) {
    TempDir dir;
    std::string out, err, png = dir.file("brick.png");
    ASSERT_EQ(run(slrender("--res 64 64 -o " + png), &out, &err), 0) << err;
    EXPECT_NE(out.find("wrote " + png + " (64x64, 1 spp, brick on a sphere"), std::string::npos) << out;
    EXPECT_TRUE(only_files(dir, {"brick.png"}));
}

TEST(Slrender, StatsGiveTheStagesTimesInMicrosecondsAndTheSamplesShaded) {
    // The square [-1,1]^2 from 4.7 away with a 30-degree field: pixel x of 64 is hit where
    // |2 (x + 0.5) / 64 - 1| * 4.7 * tan(15 deg) <= 1, i.e. |x + 0.5 - 32| <= 25.40 (the nearest
    // centres are 24.5 and 25.5 away): x = 7 .. 56, 50 pixels each way.
    TempDir dir;
    std::string out, err;
    std::string sl = dir.write("flat.sl", "surface flat() { Ci = color(u, v, 0.5); Oi = 1; }\n");
    ASSERT_EQ(run(slrender(sl + " --object plane --res 64 64 --stats -o " + dir.file("f.png")), &out, &err), 0) << err;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(out, m, std::regex(R"(compile \d+\.\d{6} s, shade (\d+\.\d{6}) s, write \d+\.\d{6} s; (\d+) samples shaded)")))
        << out;
    EXPECT_GT(std::stod(m[1]), 0.0) << out;
    EXPECT_EQ(m[2], "2500") << out;
}

TEST(Slrender, BandlimitShadesTheOutlinesCellsByTheirCoverage) {
    // The same square as above: its edges cross pixels 6 and 57 at 0.40 of their width, so with
    // the coverage stage those cells are shaded too (52 x 52 samples), and point-sampled they
    // are not (50 x 50). --bandlimit turns the stage on; --point-outline turns it off again.
    TempDir dir;
    std::string sl = dir.write("flat.sl", "surface flat() { Ci = color(u, v, 0.5); Oi = 1; }\n");
    const auto shaded = [&](const std::string& flags) {
        std::string out, err;
        EXPECT_EQ(run(slrender(sl + " --object plane --res 64 64 --stats " + flags + " -o " + dir.file("f.png")), &out, &err), 0)
            << err;
        std::smatch m;
        return std::regex_search(out, m, std::regex(R"((\d+) samples shaded)")) ? m[1].str() : out;
    };
    EXPECT_EQ(shaded("--bandlimit"), "2704");
    EXPECT_EQ(shaded("--coverage"), "2704");
    EXPECT_EQ(shaded("--bandlimit --point-outline"), "2500");
    EXPECT_EQ(shaded(""), "2500");
    std::string out, err;
    EXPECT_EQ(run(slrender(sl + " --coverage --point-outline -o " + dir.file("g.png")), &out, &err), 2);
    EXPECT_NE(err.find("--coverage excludes --point-outline"), std::string::npos) << err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("g.png")));
}

TEST(Slrender, BadInputGetsAMessageAndLeavesNoFile) {
    TempDir dir;
    std::string bad = dir.write("bad.sl", "surface bad() { Ci = nosuch; }\n");
    std::string sl = dir.write("ok.sl", "surface ok(float Kd = 1; color tint = 1;) { Ci = Kd * tint; }\n");
    struct Case {
        std::string args;
        int status;
        std::string message;
    } cases[] = {
        {dir.file("absent.sl"), 1, "no such file or directory"},
        {bad + " -o " + dir.file("x.png"), 1, "undeclared variable 'nosuch'"},
        {"--no-such-flag", 2, "--no-such-flag"},
        {"--spp many", 2, "many"},
        {"--res 0 0", 2, "--res 0 0: each side must be between 1 and 16384 pixels"},
        {"--res 1000000 1000000", 2, "each side must be between 1 and 16384 pixels"},
        {"-o " + dir.file("nofolder/x.png"), 2, "does not exist"},
        {"-o " + dir.file("x.unknownformat"), 2, "no image format writes '.unknownformat' files"},
        {sl + " -o " + sl, 2, "would overwrite the shader itself"},
        {sl + " --param roughness=1 -o " + dir.file("x.png"), 2, "has no parameter 'roughness' (its parameters: Kd, tint)"},
        {sl + " --param Kd=1,2 -o " + dir.file("x.png"), 2, "parameter 'Kd' is a float: give 1 number (got 2)"},
        {sl + " --param tint=red -o " + dir.file("x.png"), 2, "parameter 'tint' is a color: 'red' is not a number"},
        {sl + " --light matte -o " + dir.file("x.png"), 2, "'matte' is a surface shader, not a light"},
        {"spotlight -o " + dir.file("x.png"), 1, "slrender renders surface shaders; this is a light shader"},
        {sl + " --atmosphere plastic -o " + dir.file("x.png"), 2, "--atmosphere plastic: 'plastic' is a surface shader, not a volume shader"},
        {sl + " --imager fog -o " + dir.file("x.png"), 2, "--imager fog: 'fog' is a volume shader, not an imager shader"},
        {sl + " --atmosphere fog:distance=red -o " + dir.file("x.png"), 2, "parameter 'distance' is a float: 'red' is not a number"},
        {sl + " --imager background --environment sky.exr -o " + dir.file("x.png"), 2, "cannot be combined with --environment"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.args);
        std::string out, err;
        EXPECT_EQ(run(slrender(c.args), &out, &err), c.status) << err;
        EXPECT_NE(err.find(c.message), std::string::npos) << err;
        EXPECT_TRUE(only_files(dir, {"bad.sl", "ok.sl"}));
    }
}

TEST(Slrender, ParametersAndLightsFromTheCommandLine) {
    TempDir dir;
    std::string sl = dir.write("ok.sl", "surface ok(float Kd = 1; color tint = 1;) { Ci = Kd * tint * ambient(); }\n");
    std::string exr = dir.file("ok.exr"), out, err;
    ASSERT_EQ(run(slrender(sl + " --res 16 16 --param Kd=0.5 --param tint=1,0,0.25 --light ambientlight:intensity=2 -o " + exr),
                  &out, &err),
              0)
        << err;
    EXPECT_TRUE(std::filesystem::exists(exr));
}

TEST(Slrender, AtmosphereAndImagerFromTheCommandLine) {
    // The shipped fog and background, with parameters, write an image.
    TempDir dir;
    std::string png = dir.file("staged.png"), out, err;
    ASSERT_EQ(run(slrender("plastic --res 16 16 --atmosphere fog:distance=2,background=1,1,1 --imager "
                           "background:background=0,0,1 -o " + png),
                  &out, &err),
              0)
        << err;
    EXPECT_TRUE(std::filesystem::exists(png));
    EXPECT_EQ(err, "");
}

namespace {

// Starts slrender with `args` (no shell in between, so the signal reaches slrender itself), its
// standard output and error going to `out` and `err`.
pid_t start_slrender(const std::vector<std::string>& args, const std::string& out, const std::string& err) {
    std::vector<std::string> all{kBin + "/slrender"};
    all.insert(all.end(), args.begin(), args.end());
    return mortar::test::spawn(all, out, err);
}

}  // namespace

TEST(Slrender, AnInterruptStopsTheRenderAndKeepsTheEarlierImage) {
    using Clock = std::chrono::steady_clock;
    for (int sig : {SIGINT, SIGTERM}) {
        const std::string sig_name = sig == SIGINT ? "SIGINT" : "SIGTERM";
        SCOPED_TRACE(sig_name);
        TempDir dir, logs;
        const std::string earlier = "an earlier render, to be kept byte for byte";
        std::string png = dir.write("frame.png", earlier);
        std::string out = logs.file("out"), err = logs.file("err");
        // Minutes of work on two threads; the progress bar appears once it has rendered for 0.5 s.
        Child child;
        child.pid = start_slrender({"--res", "2048", "2048", "--spp", "256", "--threads", "2", "--progress", "-o", png},
                                   out, err);
        ASSERT_GT(child.pid, 0);
        for (auto start = Clock::now(); mortar::test::slurp(err).find('[') == std::string::npos;) {
            ASSERT_FALSE(child.ended()) << "slrender ended before the signal: " << mortar::test::slurp(err);
            ASSERT_LT(Clock::now() - start, mortar::test::kHangGuard) << "no progress bar: " << mortar::test::slurp(err);
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        ASSERT_EQ(kill(child.pid, sig), 0);
        auto sent = Clock::now();
        while (!child.ended()) {
            ASSERT_LT(Clock::now() - sent, mortar::test::kHangGuard) << "slrender hung after " << sig_name;
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        // Ended by the signal itself, as a program without a handler would be (the shell says 130 or 143).
        EXPECT_TRUE(WIFSIGNALED(child.status) && WTERMSIG(child.status) == sig) << "wait status " << child.status;
        EXPECT_TRUE(only_files(dir, {"frame.png"}));
        EXPECT_EQ(mortar::test::slurp(png), earlier);
        std::string message = mortar::test::slurp(err);
        message = message.substr(message.rfind('\n', message.size() - 2) + 1);
        EXPECT_EQ(message, "slrender: stopped by " + sig_name + "; no image written, " + png + " left as it was\n");
        EXPECT_EQ(mortar::test::slurp(out), "");
    }
}
