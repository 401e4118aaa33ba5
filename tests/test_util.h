// Helpers shared by tests: a scratch folder, reading a file, and running one of the built
// programs (through the shell, or as a child process that signals reach directly).
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

extern char** environ;

namespace mortar::test {

/// How long a test waits for a child process before it calls it hung. Tests assert behaviour,
/// never speed: this only keeps a hang from stalling the suite, so it is generous enough for a
/// sanitized build on a loaded machine (timings belong in bench/).
inline constexpr std::chrono::seconds kHangGuard{120};

/// A fresh folder under the system's temporary folder, removed with everything in it at the end.
struct TempDir {
    std::filesystem::path path;
    TempDir() {
        path = std::filesystem::temp_directory_path() /
               ("mortar-test-" + std::to_string(::getpid()) + "-" + std::to_string(std::random_device{}()));
        std::filesystem::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
    std::string write(const std::string& name, const std::string& text) const {
        std::ofstream(path / name, std::ios::binary) << text;
        return (path / name).string();
    }
    std::string file(const std::string& name) const { return (path / name).string(); }
};

/// A file's whole contents (empty if it cannot be read).
inline std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Runs a shell command; returns its exit status, with its standard output and error captured.
inline int run(const std::string& command, std::string* out = nullptr, std::string* err = nullptr) {
    TempDir dir;
    std::string o = dir.file("out"), e = dir.file("err");
    int status = std::system((command + " >" + o + " 2>" + e + " </dev/null").c_str());
    if (out) *out = slurp(o);
    if (err) *err = slurp(e);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// Starts `args[0]` with the rest as arguments, no shell in between (so a signal reaches the
/// program itself), standard input from /dev/null and its output and errors into the files
/// `out` and `err`. The process id, or -1.
inline pid_t spawn(std::vector<std::string> args, const std::string& out, const std::string& err) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&files, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&files, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = -1;
    if (posix_spawn(&pid, argv[0], &files, nullptr, argv.data(), environ) != 0) pid = -1;
    posix_spawn_file_actions_destroy(&files);
    return pid;
}

/// A child process, killed and reaped if the test leaves before it has ended.
struct Child {
    pid_t pid = -1;
    int status = 0;  // waitpid's, once ended() has seen it end
    bool ended() {
        if (pid <= 0) return true;
        if (waitpid(pid, &status, WNOHANG) != pid) return false;
        pid = -1;
        return true;
    }
    ~Child() {
        if (pid <= 0) return;
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
    }
};

}  // namespace mortar::test
