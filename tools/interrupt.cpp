// The SIGINT/SIGTERM handlers and the interruptible write of tools/interrupt.h.
#include "tools/interrupt.h"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <thread>

#include <fmt/format.h>

namespace mortar::tools {

namespace {

std::atomic<bool> g_interrupted{false};
volatile std::sig_atomic_t g_signal = 0;
static_assert(std::atomic<bool>::is_always_lock_free, "the handler may only touch lock-free atomics");

// The self-pipe: the handler writes a byte that wakes every wait_for (it is never read, so later
// waits return at once too). Made before the handlers are installed, never closed.
int g_wake[2] = {-1, -1};

extern "C" void on_interrupt(int sig) {
    if (g_interrupted.load()) {
        // The second one: the user insists.
        std::signal(sig, SIG_DFL);
        std::raise(sig);
        return;
    }
    g_signal = sig;
    g_interrupted.store(true);
    if (g_wake[1] >= 0) {
        int saved = errno;
        [[maybe_unused]] ssize_t n = ::write(g_wake[1], "!", 1);
        errno = saved;
    }
}

}  // namespace

Event::Event() {
    if (::pipe2(m_pipe, O_CLOEXEC | O_NONBLOCK) != 0) m_pipe[0] = m_pipe[1] = -1;
}

Event::~Event() {
    for (int fd : m_pipe)
        if (fd >= 0) ::close(fd);
}

void Event::set() {
    m_set.store(true, std::memory_order_release);
    if (m_pipe[1] >= 0) [[maybe_unused]] ssize_t n = ::write(m_pipe[1], "!", 1);
}

bool wait_for(const Event* event, std::chrono::milliseconds timeout) {
    using clock = std::chrono::steady_clock;
    const auto end = clock::now() + timeout;
    for (;;) {
        if (event && event->is_set()) return true;
        if (g_interrupted.load()) return false;
        auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - clock::now());
        if (left.count() <= 0) return false;
        pollfd fds[2];
        nfds_t n = 0;
        if (event && event->fd() >= 0) fds[n++] = {event->fd(), POLLIN, 0};
        if (g_wake[0] >= 0) fds[n++] = {g_wake[0], POLLIN, 0};
        // Only if the event has no pipe (pipe2 failed) is there nothing to wake on: then look every 10 ms.
        const long long cap = event && event->fd() < 0 ? 10 : 1 << 30;
        ::poll(fds, n, static_cast<int>(std::min<long long>(left.count() + 1, cap)));
        // A wake-up, EINTR or the time: the loop looks at the flags again.
    }
}

void catch_interrupts() {
    if (g_wake[0] < 0 && ::pipe2(g_wake, O_CLOEXEC | O_NONBLOCK) != 0) g_wake[0] = g_wake[1] = -1;
    struct sigaction action {};
    action.sa_handler = on_interrupt;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;  // file writes in progress carry on rather than fail with EINTR
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

const std::atomic<bool>& interrupted() { return g_interrupted; }

void stop_for_interrupt(const std::string& program, const std::string& detail) {
    int sig = g_signal ? static_cast<int>(g_signal) : SIGINT;
    std::fprintf(stderr, "%s: stopped by %s; %s\n", program.c_str(), sig == SIGTERM ? "SIGTERM" : "SIGINT", detail.c_str());
    std::fflush(stderr);
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    std::_Exit(128 + sig);  // only if the signal is blocked in this thread
}

bool write_unless_interrupted(const std::string& path,
                              const std::function<bool(const std::string& file, std::string& error)>& write,
                              const std::string& program, const std::string& detail, std::string& error) {
    namespace fs = std::filesystem;
    fs::path target(path);
    fs::path folder = target.parent_path() / fmt::format(".{}.partial{}", target.filename().string(), ::getpid());
    fs::path file = folder / target.filename();
    std::error_code ec;
    fs::remove_all(folder, ec);  // left by a killed run that had the same process id
    if (!fs::create_directory(folder, ec)) {
        error = fmt::format("cannot create a temporary folder beside it: {}", ec.message());
        return false;
    }
    auto remove_folder = [&] {
        // A writer still running may create a file between remove_all's listing and its rmdir.
        for (int tries = 0; tries < 100 && fs::exists(folder, ec); ++tries) fs::remove_all(folder, ec);
    };
    // The writer runs on its own thread so that an interrupt is seen while it works; it owns its
    // state, since the process may end before it does.
    struct Job {
        Event done;
        bool ok = false;
        std::string error;
    };
    auto job = std::make_shared<Job>();
    std::thread writer([job, write, name = file.string()] {
        job->ok = write(name, job->error);
        job->done.set();
    });
    while (!wait_for(&job->done, std::chrono::hours(24))) {
        if (g_interrupted.load()) {
            remove_folder();
            stop_for_interrupt(program, detail);
        }
    }
    writer.join();
    if (g_interrupted.load()) {
        remove_folder();
        stop_for_interrupt(program, detail);
    }
    if (!job->ok) {
        error = job->error;
        remove_folder();
        return false;
    }
    fs::rename(file, target, ec);
    if (ec) {
        error = fmt::format("cannot move the file into place: {}", ec.message());
        remove_folder();
        return false;
    }
    remove_folder();
    return true;
}

}  // namespace mortar::tools
