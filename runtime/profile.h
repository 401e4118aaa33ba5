// The per-line cost profile: what the VM counts per instruction while profiling (VmProfile), its
// cheap clock, and the table by source line that slrender --profile and slrun --profile print.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "runtime/bytecode.h"

#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#else
#include <chrono>
#endif

namespace mortar {

/// The profile's clock: the time-stamp counter where there is one (about 20 ns to read, against
/// 50 for steady_clock here), else steady_clock in nanoseconds.
inline uint64_t profile_ticks() {
#if defined(__x86_64__) || defined(__i386__)
    return __rdtsc();
#else
    return static_cast<uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
}
/// Nanoseconds per profile_ticks() step, measured once per process against steady_clock (a 2 ms
/// wait the first time).
double profile_ns_per_tick();
/// The calling thread's CPU time in nanoseconds (CLOCK_THREAD_CPUTIME_ID: a system call, about
/// 3 us in a VM, so it is read per run, not per instruction).
int64_t thread_cpu_ns();

/// What the VM measured for one instruction, summed over the runs profiled.
struct InstrCost {
    uint64_t dispatches = 0;  // times it was reached, as Vm::executed() counts them
    uint64_t lanes = 0;       // the active lanes each time it ran, summed (0 for a skipped one)
    double seconds = 0;       // CPU time in its kernel (a call's light shaders left out)
};

/// A VM's profile, per instruction of its program (VMs of one program, one per thread, merge).
struct VmProfile {
    std::vector<InstrCost> code;  // indexed by pc
    double overhead_seconds = 0;  // each run's entry and exit outside any instruction
    uint64_t runs = 0;
    /// Adds `other` (a profile of the same program) into this one.
    void merge(const VmProfile& other);
    double seconds() const;
    uint64_t dispatches() const;
};

/// One builtin's part of a line.
struct BuiltinCost {
    std::string name;
    double seconds = 0;
    uint64_t lanes = 0;
};

/// One source line's cost.
struct LineCost {
    std::string file;  // the path the compiler recorded; empty (with line 0) for code without one
    uint32_t line = 0;
    bool entry_exit = false;  // the row of the VM's own entry and exit (no instructions)
    double seconds = 0;
    double share = 0;  // of the profile's seconds, 0..1
    uint64_t instructions = 0;  // dispatches
    uint64_t lanes = 0;         // instructions x lanes executed
    std::vector<BuiltinCost> builtins;  // the CALLs on the line by builtin name, most expensive first
};

struct LineProfile {
    std::string shader;
    std::vector<LineCost> lines;  // most expensive first
    double seconds = 0;
    uint64_t instructions = 0, lanes = 0, runs = 0;
};

/// The profile by source line (file and line, so an include's lines are its own), sorted by
/// time, then by instructions x lanes, then by file and line. Lines that never ran are left out.
LineProfile profile_by_line(const bc::Program& program, const VmProfile& profile);

/// The table the tools print. `source_line(file, line)` may return the line's text to show
/// (or an empty string); `max_lines` (0: all) keeps the most expensive lines.
std::string format_profile(const LineProfile& profile,
                           const std::function<std::string(const std::string& file, uint32_t line)>& source_line = {},
                           size_t max_lines = 0);

}  // namespace mortar
