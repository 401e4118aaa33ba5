// What the tests of the SIMD targets share: a float's bits, the best target restored when a
// test that switches targets leaves, and a run over every target.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>

#include <gtest/gtest.h>

#include "runtime/simd.h"

namespace mortar::test {

inline uint32_t bits(float f) {
    uint32_t b;
    std::memcpy(&b, &f, sizeof b);
    return b;
}

struct TargetScope {
    ~TargetScope() {
        std::string error;
        mortar::simd::use_target("best", error);
    }
};

/// Runs fn() once on each SIMD target the machine has, under a trace of the target's name, and
/// leaves the best target in use after. An ASSERT in fn ends that target's run.
template <class Fn> void on_every_target(Fn&& fn) {
    TargetScope restore;
    for (const std::string& target : mortar::simd::available_targets()) {
        std::string error;
        ASSERT_TRUE(mortar::simd::use_target(target, error)) << error;
        SCOPED_TRACE(target);
        fn();
    }
}

}  // namespace mortar::test
