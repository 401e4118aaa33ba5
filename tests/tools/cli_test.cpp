// The command-line conventions every program in tools/ keeps: --help and --version print to
// standard output and exit 0; a usage error exits 2 and a shader error 1, each with a message on
// standard error and nothing on standard output.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/test_util.h"

using mortar::test::run;
using mortar::test::TempDir;

namespace {

const std::string kBin = MORTAR_BIN_DIR;
const std::vector<std::string> kAllTools = {"slc", "slinfo", "slrun", "slrender", "builtin_coverage"};
const std::vector<std::string> kShaderTools = {"slc", "slinfo", "slrun", "slrender"};

}  // namespace

TEST(CommandLine, HelpGoesToStdoutAndExitsZero) {
    for (const std::string& tool : kAllTools) {
        std::string out, err;
        EXPECT_EQ(run(kBin + "/" + tool + " --help", &out, &err), 0) << tool;
        EXPECT_NE(out.find(tool + ":"), std::string::npos) << tool << "\n" << out;
        EXPECT_NE(out.find("Exit status: 0 success, 1 "), std::string::npos) << tool << "\n" << out;
        EXPECT_NE(out.find("2 a usage error"), std::string::npos) << tool << "\n" << out;
        EXPECT_EQ(err, "") << tool;
    }
}

TEST(CommandLine, VersionGoesToStdoutAndExitsZero) {
    for (const std::string& tool : kAllTools) {
        std::string out, err;
        EXPECT_EQ(run(kBin + "/" + tool + " --version", &out, &err), 0) << tool;
        EXPECT_EQ(out, tool + " (Mortar) 0.1.0\n") << tool;
        EXPECT_EQ(err, "") << tool;
    }
}

TEST(CommandLine, UsageErrorsExitTwoWithAMessageOnStderr) {
    TempDir dir;
    std::string shader = dir.write("ok.sl", "surface ok() { Ci = 1; }\n");
    for (const std::string& tool : kAllTools) {
        for (const std::string& args : {std::string("--no-such-option"), shader + " extra1 extra2 extra3"}) {
            std::string out, err;
            // Run inside the scratch folder: a tool that wrongly went ahead must not litter the tree.
            EXPECT_EQ(run("cd " + dir.path.string() + " && " + kBin + "/" + tool + " " + args, &out, &err), 2)
                << tool << " " << args;
            EXPECT_EQ(out, "") << tool << " " << args;
            EXPECT_NE(err, "") << tool << " " << args;
        }
    }
    // A required input left out, and an option's value out of range.
    for (const char* tool : {"slc", "slinfo", "slrun"}) {
        std::string out, err;
        EXPECT_EQ(run(kBin + "/" + std::string(tool), &out, &err), 2) << tool;
        EXPECT_EQ(out, "") << tool;
        EXPECT_NE(err.find("file is required"), std::string::npos) << tool << err;
        // An unknown option is named, even with the input missing as well.
        EXPECT_EQ(run(kBin + "/" + std::string(tool) + " --bogus", &out, &err), 2) << tool;
        EXPECT_NE(err.find("--bogus"), std::string::npos) << tool << err;
    }
    std::string out, err;
    EXPECT_EQ(run(kBin + "/slrender " + shader + " --spp 0 -o " + dir.file("x.png"), &out, &err), 2);
    EXPECT_EQ(out, "");
    EXPECT_NE(err, "");
}

// --simd and MORTAR_SIMD: a name that is no target is a usage error; every target gives the
// same numbers (slrun prints them to 9 digits).
TEST(CommandLine, TheSimdTargetIsChosenByOptionOrEnvironmentAndGivesTheSameResults) {
    TempDir dir;
    std::string shader = dir.write("n.sl", "surface n() { Ci = color noise(point(u * 9, v * 7, 0.5)); }\n");
    for (const std::string& tool : {std::string("slrun"), "slrender -o " + dir.file("x.png")}) {
        std::string out, err;
        EXPECT_EQ(run(kBin + "/" + tool + " " + shader + " --simd mmx", &out, &err), 2) << tool;
        EXPECT_NE(err.find("--simd"), std::string::npos) << tool << err;
        EXPECT_EQ(run("MORTAR_SIMD=mmx " + kBin + "/" + tool + " " + shader, &out, &err), 2) << tool;
        EXPECT_EQ(err, "error: MORTAR_SIMD: unknown SIMD target 'mmx' (scalar, sse4, avx2, avx512 or best)\n") << tool;
    }
    std::string scalar, best, env, err;
    const std::string args = " " + shader + " --grid 19 11 --print Ci";
    ASSERT_EQ(run(kBin + "/slrun" + args + " --simd scalar", &scalar, &err), 0) << err;
    ASSERT_EQ(run(kBin + "/slrun" + args + " --simd best", &best, &err), 0) << err;
    ASSERT_EQ(run("MORTAR_SIMD=scalar " + kBin + "/slrun" + args, &env, &err), 0) << err;
    EXPECT_GT(scalar.size(), 19u * 11u * 3u);
    EXPECT_EQ(best, scalar);
    EXPECT_EQ(env, scalar);
}

TEST(CommandLine, ShaderErrorsExitOneWithDiagnosticsOnStderr) {
    TempDir dir;
    std::string bad = dir.write("bad.sl", "surface bad() { Ci = nope; }\n");
    for (const std::string& tool : kShaderTools) {
        for (const std::string& input : {bad, dir.file("missing.sl")}) {
            std::string out, err;
            std::string extra = tool == "slrender" ? " -o " + dir.file("bad.png") : "";
            EXPECT_EQ(run("cd " + dir.path.string() + " && " + kBin + "/" + tool + " " + input + extra, &out, &err), 1)
                << tool << " " << input;
            EXPECT_EQ(out, "") << tool << " " << input;
            EXPECT_NE(err.find("error:"), std::string::npos) << tool << " " << input << "\n" << err;
        }
    }
    EXPECT_FALSE(std::filesystem::exists(dir.file("bad.png")));
    EXPECT_FALSE(std::filesystem::exists(dir.file("bad.slo")));
}

TEST(CommandLine, ResultsGoToStdout) {
    TempDir dir;
    std::string ok = dir.write("ok.sl", "surface ok(float k = 2) { Ci = k; printf(\"%g\\n\", k); }\n");
    std::string out, err;
    EXPECT_EQ(run(kBin + "/slinfo " + ok, &out, &err), 0) << err;
    EXPECT_EQ(out, "surface ok\n    uniform float k = 2\n");
    EXPECT_EQ(err, "");
    EXPECT_EQ(run(kBin + "/slc -S " + ok, &out, &err), 0) << err;
    EXPECT_NE(out, "");
    EXPECT_EQ(err, "");
    EXPECT_EQ(run(kBin + "/slrun " + ok, &out, &err), 0) << err;
    EXPECT_EQ(out, "2\n");
    EXPECT_EQ(err, "");
    EXPECT_EQ(run(kBin + "/slrender " + ok + " --res 8 8 -o " + dir.file("ok.png"), &out, &err), 0) << err;
    EXPECT_NE(out.find("slrender: wrote"), std::string::npos) << out;
    EXPECT_EQ(run(kBin + "/builtin_coverage", &out, &err), 0) << err;
    EXPECT_NE(out.find("|"), std::string::npos);
    EXPECT_EQ(err, "");
}
