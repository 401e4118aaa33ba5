// Choosing the instruction set of the SIMD kernels. The kernels are compiled for every target by
// Highway's foreach_target.h; which one runs is decided here, from the processor's features, and
// kept in one process-wide index that each kernel's own table is indexed by (simd_internal.h). This
// keeps Highway's run-time library (and its start-up work) out of the programs.
#include "runtime/simd.h"

#include <cpuid.h>

#include <atomic>
#include <cstdlib>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "runtime/simd_internal.h"

namespace mortar::simd {

namespace {

// By the names the tools take, in the order of the kernels' tables (simd_internal.h), best last.
constexpr const char* kNames[kTargets] = {"scalar", "sse4", "avx2", "avx512"};

// What each target's code may use, as Highway compiles it (its HWY_TARGET_STR per target).
bool machine_has(int target) {
    __builtin_cpu_init();
    switch (target) {
    case 0: return true;
    case 1:
        return __builtin_cpu_supports("ssse3") && __builtin_cpu_supports("sse4.1") && __builtin_cpu_supports("sse4.2") &&
               __builtin_cpu_supports("pclmul") && __builtin_cpu_supports("aes");
    case 2: {
        unsigned a = 0, b = 0, c = 0, d = 0;
        const bool f16c = __get_cpuid(1, &a, &b, &c, &d) && (c & bit_F16C);
        return machine_has(1) && f16c && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("bmi") &&
               __builtin_cpu_supports("bmi2") && __builtin_cpu_supports("fma");
    }
    default:
        return machine_has(2) && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
               __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw");
    }
}

int best_target() {
    static const int best = [] {
        int b = 0;
        for (int t = 1; t < kTargets; ++t)
            if (machine_has(t)) b = t;
        return b;
    }();
    return best;
}

std::atomic<int> g_target{-1};  // -1: not chosen yet, so the default

// Before any use_target(): MORTAR_SIMD's target when it names one this machine runs (so a test
// binary runs whole on a chosen target), else the best. The tools check the variable themselves
// and refuse a bad value (use_target_from_environment).
int default_target() {
    static const int chosen = [] {
        const char* env = std::getenv("MORTAR_SIMD");
        if (env)
            for (int t = 0; t < kTargets; ++t)
                if (std::string_view(env) == kNames[t] && machine_has(t)) return t;
        return best_target();
    }();
    return chosen;
}

}  // namespace

int target_index() noexcept {
    int t = g_target.load(std::memory_order_relaxed);
    return t >= 0 ? t : default_target();
}

std::vector<std::string> available_targets() {
    std::vector<std::string> names;
    for (int t = 0; t <= best_target(); ++t)
        if (machine_has(t)) names.push_back(kNames[t]);
    return names;
}

std::string current_target() { return kNames[target_index()]; }

bool use_target(std::string_view name, std::string& error) {
    if (name == "best") {
        g_target.store(best_target());
        return true;
    }
    for (int t = 0; t < kTargets; ++t) {
        if (name != kNames[t]) continue;
        if (!machine_has(t)) {
            error = fmt::format("this machine cannot run the '{}' SIMD target (it has: {})", name,
                                fmt::join(available_targets(), ", "));
            return false;
        }
        g_target.store(t);
        return true;
    }
    error = fmt::format("unknown SIMD target '{}' (scalar, sse4, avx2, avx512 or best)", name);
    return false;
}

bool use_target_from_environment(std::string& error) {
    const char* env = std::getenv("MORTAR_SIMD");
    if (!env || !*env) return use_target("best", error);
    if (use_target(env, error)) return true;
    error = "MORTAR_SIMD: " + error;
    return false;
}

}  // namespace mortar::simd
