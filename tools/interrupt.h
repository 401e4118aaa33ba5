// A clean stop on SIGINT and SIGTERM: the handlers only set a flag that long work reads, and wake
// whoever waits (Event, wait_for); the program then removes what it had half written, says so and
// ends as the signal would have ended it.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <string>

namespace mortar::tools {

/// Installs handlers for SIGINT and SIGTERM that set interrupted(). A second signal ends the
/// process at once, as if no handler were installed.
void catch_interrupts();

/// True once SIGINT or SIGTERM has arrived (pass it to render::RenderOptions::cancel).
const std::atomic<bool>& interrupted();

/// A flag one thread sets and another waits for; the wait (wait_for) also ends on SIGINT or SIGTERM
/// once catch_interrupts() is installed, so nothing polls: both wake the waiter through a pipe.
class Event {
public:
    Event();
    ~Event();
    Event(const Event&) = delete;
    Event& operator=(const Event&) = delete;
    /// Sets the flag and wakes the waiter (any thread; not from a signal handler).
    void set();
    bool is_set() const { return m_set.load(std::memory_order_acquire); }
    int fd() const { return m_pipe[0]; }

private:
    std::atomic<bool> m_set{false};
    int m_pipe[2] = {-1, -1};
};

/// Waits until `event` (may be null) is set, an interrupt arrives, or `timeout` passes, whichever
/// is first. True if the event was set.
bool wait_for(const Event* event, std::chrono::milliseconds timeout);

/// Prints "PROGRAM: stopped by SIGINT; DETAIL" (or SIGTERM) on stderr, then ends the process by
/// that signal (so a shell reports 130 or 143, and a script running the program stops as well).
[[noreturn]] void stop_for_interrupt(const std::string& program, const std::string& detail);

/// Writes `path` through `write`, which is handed a path of the same name inside a private folder
/// beside `path` (any temporary files of its own go there too), then renames the result into place.
/// If an interrupt comes first, even while `write` is still running, the folder is removed with
/// everything in it and the process stops (stop_for_interrupt): `path` is never touched.
/// False with `error` if `write` fails or the file cannot be moved into place.
bool write_unless_interrupted(const std::string& path,
                              const std::function<bool(const std::string& file, std::string& error)>& write,
                              const std::string& program, const std::string& detail, std::string& error);

}  // namespace mortar::tools
