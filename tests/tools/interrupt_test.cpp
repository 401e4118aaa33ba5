// tools/interrupt.h: a write that an interrupt stops leaves the target as it was and nothing else.
#include "tools/interrupt.h"

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "tests/test_util.h"

using mortar::test::TempDir;
namespace tools = mortar::tools;

namespace {

size_t entries(const TempDir& dir) {
    size_t n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path)) ++n;
    return n;
}

}  // namespace

TEST(WriteUnlessInterrupted, WritesInAPrivateFolderThenMovesTheFileIntoPlace) {
    TempDir dir;
    std::string target = dir.write("frame.png", "earlier"), error, seen;
    bool ok = tools::write_unless_interrupted(
        target,
        [&](const std::string& file, std::string&) {
            seen = file;
            std::ofstream(file, std::ios::binary) << "new image";
            return true;
        },
        "test", "nothing written", error);
    ASSERT_TRUE(ok) << error;
    std::filesystem::path p(seen);
    EXPECT_EQ(p.filename(), "frame.png");
    EXPECT_EQ(p.parent_path().parent_path(), dir.path);
    EXPECT_EQ(mortar::test::slurp(target), "new image");
    EXPECT_EQ(entries(dir), 1u);
}

TEST(WriteUnlessInterrupted, AFailedWriteLeavesTheTargetAndNothingElse) {
    TempDir dir;
    std::string target = dir.write("frame.png", "earlier"), error;
    bool ok = tools::write_unless_interrupted(
        target,
        [](const std::string& file, std::string& e) {
            std::ofstream(file + ".part", std::ios::binary) << "half";
            e = "disk full";
            return false;
        },
        "test", "nothing written", error);
    EXPECT_FALSE(ok);
    EXPECT_EQ(error, "disk full");
    EXPECT_EQ(mortar::test::slurp(target), "earlier");
    EXPECT_EQ(entries(dir), 1u);
}

// The writer here never looks at the flag, as OpenImageIO does not: the process must still stop
// within moments, with the writer's half-written files gone and the target untouched.
TEST(WriteUnlessInterruptedDeathTest, AnInterruptDuringTheWriteStopsTheProcessAndCleansUp) {
    TempDir dir;
    std::string target = dir.write("frame.png", "earlier");
    EXPECT_EXIT(
        {
            tools::catch_interrupts();
            std::string error;
            tools::write_unless_interrupted(
                target,
                [](const std::string& file, std::string&) {
                    std::ofstream(file, std::ios::binary) << "half an image";
                    std::raise(SIGTERM);
                    std::this_thread::sleep_for(std::chrono::seconds(30));
                    return true;
                },
                "test", "nothing written", error);
            std::exit(0);
        },
        testing::KilledBySignal(SIGTERM), "^test: stopped by SIGTERM; nothing written\n$");
    EXPECT_EQ(mortar::test::slurp(target), "earlier");
    EXPECT_EQ(entries(dir), 1u);
}
