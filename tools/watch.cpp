// The polling loop of slrender --watch (tools/watch.h).
#include "tools/watch.h"

#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <thread>

#include <fmt/format.h>

#include "tools/embedded_shaders.h"
#include "tools/interrupt.h"

namespace mortar::tools {

namespace {

// What polling compares. The inode catches a save by rename that keeps the size and lands within
// the file system's timestamp granularity.
struct Stamp {
    bool exists = false;
    dev_t device = 0;
    ino_t inode = 0;
    off_t size = 0;
    long long mtime_sec = 0;
    long mtime_nsec = 0;
    friend bool operator==(const Stamp&, const Stamp&) = default;

    std::chrono::system_clock::time_point modified() const {
        return std::chrono::system_clock::time_point(
            std::chrono::duration_cast<std::chrono::system_clock::duration>(std::chrono::seconds(mtime_sec) +
                                                                            std::chrono::nanoseconds(mtime_nsec)));
    }
};

Stamp stamp(const std::string& path) {
    struct stat st {};
    Stamp s;
    if (::stat(path.c_str(), &st) != 0) return s;
    s.exists = true;
    s.device = st.st_dev;
    s.inode = st.st_ino;
    s.size = st.st_size;
    s.mtime_sec = static_cast<long long>(st.st_mtim.tv_sec);
    s.mtime_nsec = st.st_mtim.tv_nsec;
    return s;
}

using Stamps = std::map<std::string, Stamp>;

Stamps stamp_all(const std::vector<std::string>& files) {
    Stamps out;
    for (const auto& f : files) out[f] = stamp(f);
    return out;
}

// Sleeps for `d`, or less if an interrupt wakes it; false if one came.
bool nap(std::chrono::milliseconds d) {
    wait_for(nullptr, d);
    return !interrupted();
}

void add_unique(std::vector<std::string>& to, const std::vector<std::string>& from) {
    for (const auto& f : from)
        if (std::find(to.begin(), to.end(), f) == to.end()) to.push_back(f);
}

}  // namespace

bool watchable(const std::string& shader, std::string& error) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (shader.empty()) {
        error = "needs the path of a shader source file to watch (the default shader is built in)";
        return false;
    }
    if (fs::path(shader).extension() == ".slo") {
        error = fmt::format("'{}' is compiled bytecode; watch the .sl file it was compiled from", shader);
        return false;
    }
    if (!fs::is_regular_file(shader, ec)) {
        bool shipped = embedded_shader(shader) && shader.find('/') == std::string::npos &&
                       shader.find('.') == std::string::npos;
        error = shipped ? fmt::format("'{}' is a shipped shader, not a file; copy its source to a file and watch that",
                                      shader)
                        : fmt::format("'{}': no such file", shader);
        return false;
    }
    return true;
}

int watch(const std::string& shader, const WatchedRun& run, const WatchOptions& options) {
    // The files already watched are stamped before the run that reads them, so a save during a
    // compile is seen by the next poll rather than taken as the state the image shows.
    // A file the run was the first to read can only be stamped after it; if it was modified after
    // the run began (less a margin for the kernel's coarse file clock), it may have changed since it
    // was read, and its stamp is left unknown so that the next poll runs again.
    constexpr auto kClockMargin = std::chrono::milliseconds(100);
    std::vector<std::string> watched{shader}, sources;
    Stamps seen = stamp_all(watched);
    auto started = std::chrono::system_clock::now();
    int status = run(sources);
    if (status == 2) return 2;
    for (;;) {
        std::vector<std::string> next{shader};
        add_unique(next, sources);
        if (status != 0) add_unique(next, watched);
        watched = std::move(next);
        Stamps kept;
        for (const auto& f : watched) {
            if (seen.count(f)) {
                kept[f] = seen[f];
                continue;
            }
            Stamp now = stamp(f);
            kept[f] = now.exists && now.modified() >= started - kClockMargin ? Stamp{} : now;
        }
        seen = std::move(kept);
        // Wait for a change to a file that exists; one that went away is reported once.
        bool changed = false;
        while (!changed) {
            if (!nap(options.poll)) return 0;
            Stamps now = stamp_all(watched);
            for (const auto& f : watched) {
                if (now[f] == seen[f]) continue;
                if (now[f].exists) changed = true;
                else std::fprintf(stderr, "%s: %s is gone; still watching for it\n", options.program.c_str(), f.c_str());
            }
            seen = std::move(now);
        }
        // An editor may write a file in several steps: render once it holds still.
        for (int tries = 0; tries < 25; ++tries) {
            if (!nap(options.settle)) return 0;
            Stamps now = stamp_all(watched);
            if (now == seen) break;
            seen = std::move(now);
        }
        started = std::chrono::system_clock::now();
        status = run(sources);
    }
}

}  // namespace mortar::tools
