// slrender --watch: runs a render again each time the shader, or a file it includes, changes.
#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace mortar::tools {

/// True if `shader` names something --watch can watch: a shader source file that exists (not a
/// shipped shader's name, not a compiled .slo). Otherwise false with the reason in `error`.
bool watchable(const std::string& shader, std::string& error);

/// One compile, render and write. Returns the exit status it would end a one-shot run with (0, 1 for
/// a shader, render or output error it has reported, 2 for a usage error) and sets `sources` to the
/// files its compile read (the shader first, then what it #included), also when the compile failed.
using WatchedRun = std::function<int(std::vector<std::string>& sources)>;

struct WatchOptions {
    std::chrono::milliseconds poll{200};   // how often the files are looked at
    std::chrono::milliseconds settle{40};  // a change counts once the files stay the same this long
    std::string program = "slrender";      // names the program in messages
};

/// Calls `run`, then calls it again each time one of the files it read changes (its modification
/// time, size or inode), until interrupted(). A file that disappears (an editor saving by rename) is
/// reported once on stderr and watched until it is back. After a failed run the files of the last
/// good one stay watched too, so restoring a header that went missing is seen. Returns 2 if the first
/// run is a usage error, otherwise 0 once interrupted() is set (the caller then stops the process
/// with stop_for_interrupt). A render that an interrupt cancels ends the process inside `run`.
int watch(const std::string& shader, const WatchedRun& run, const WatchOptions& options = {});

}  // namespace mortar::tools
