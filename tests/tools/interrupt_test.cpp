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

TEST(Event, AWaitEndsWhenAnotherThreadSetsTheEvent) {
    tools::Event done;
    EXPECT_FALSE(done.is_set());
    std::thread setter([&] { done.set(); });
    EXPECT_TRUE(tools::wait_for(&done, mortar::test::kHangGuard));
    setter.join();
    EXPECT_TRUE(done.is_set());
    EXPECT_TRUE(tools::wait_for(&done, std::chrono::milliseconds(0)));  // set stays set
}

TEST(Event, AWaitForAnEventNobodySetsEndsAtItsTimeout) {
    tools::Event never;
    EXPECT_FALSE(tools::wait_for(&never, std::chrono::milliseconds(1)));
    EXPECT_FALSE(tools::wait_for(nullptr, std::chrono::milliseconds(1)));
}

// The signal arrives on another thread, whose handler writes the wake-up byte: the waiting thread
// must return false (not the event) well before its hang guard, and every later wait at once.
TEST(EventDeathTest, AnInterruptOnAnotherThreadEndsTheWait) {
    EXPECT_EXIT(
        {
            tools::catch_interrupts();
            tools::Event never;
            std::thread signaller([] { std::raise(SIGINT); });
            auto start = std::chrono::steady_clock::now();
            bool set = tools::wait_for(&never, mortar::test::kHangGuard);
            bool woke = std::chrono::steady_clock::now() - start < mortar::test::kHangGuard;
            signaller.join();
            bool later = tools::wait_for(&never, mortar::test::kHangGuard);
            std::exit(!set && woke && !later && tools::interrupted() ? 3 : 1);
        },
        testing::ExitedWithCode(3), "");
}

// The writer finishing is what ends write_unless_interrupted's wait: a writer that takes no time
// and one that finishes only after the wait has begun both end in a moved file.
TEST(WriteUnlessInterrupted, TheWaitEndsWhenTheWriterFinishes) {
    TempDir dir;
    std::string target = dir.file("late.png"), error;
    bool ok = tools::write_unless_interrupted(
        target,
        [&](const std::string& file, std::string&) {
            std::this_thread::sleep_for(std::chrono::milliseconds(30));
            std::ofstream(file, std::ios::binary) << "late image";
            return true;
        },
        "test", "nothing written", error);
    ASSERT_TRUE(ok) << error;
    EXPECT_EQ(mortar::test::slurp(target), "late image");
    EXPECT_EQ(entries(dir), 1u);
}
