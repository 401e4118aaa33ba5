// Choosing the instruction set of the SIMD kernels (Highway's run-time dispatch, narrowed to the
// target a user names).
#include "runtime/simd.h"

#include <cstdlib>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <hwy/targets.h>

namespace mortar::simd {

namespace {

struct Named {
    const char* name;
    int64_t target;
};
// Best last. "scalar" is Highway's portable emulation, compiled from the same source.
constexpr Named kTargets[] = {{"scalar", HWY_EMU128}, {"sse4", HWY_SSE4}, {"avx2", HWY_AVX2}, {"avx512", HWY_AVX3}};

// What the machine can run, whatever target is in use now.
int64_t machine_targets() {
    static const int64_t all = [] {
        hwy::SetSupportedTargetsForTest(0);
        return hwy::SupportedTargets();
    }();
    return all;
}

}  // namespace

std::vector<std::string> available_targets() {
    std::vector<std::string> names;
    for (const Named& t : kTargets)
        if (machine_targets() & t.target) names.push_back(t.name);
    return names;
}

std::string current_target() {
    const int64_t now = hwy::SupportedTargets();
    std::string best = "scalar";
    for (const Named& t : kTargets)
        if (now & t.target) best = t.name;
    return best;
}

bool use_target(std::string_view name, std::string& error) {
    const int64_t all = machine_targets();
    int64_t chosen = 0;
    if (name == "best") {
        chosen = all;
    } else {
        for (const Named& t : kTargets)
            if (name == t.name) chosen = t.target;
        if (!chosen) {
            error = fmt::format("unknown SIMD target '{}' (scalar, sse4, avx2, avx512 or best)", name);
            return false;
        }
        if (!(all & chosen)) {
            error = fmt::format("this machine cannot run the '{}' SIMD target (it has: {})", name,
                                fmt::join(available_targets(), ", "));
            return false;
        }
    }
    // Highway then dispatches to the best of the targets it is told the machine has.
    hwy::SetSupportedTargetsForTest(chosen == all ? 0 : chosen);
    hwy::GetChosenTarget().Update(hwy::SupportedTargets());
    return true;
}

bool use_target_from_environment(std::string& error) {
    const char* env = std::getenv("MORTAR_SIMD");
    if (!env || !*env) return use_target("best", error);
    if (use_target(env, error)) return true;
    error = "MORTAR_SIMD: " + error;
    return false;
}

}  // namespace mortar::simd
