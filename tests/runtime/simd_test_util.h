// What the tests of the SIMD targets share: a float's bits, and the best target restored when a
// test that switches targets leaves.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>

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

}  // namespace mortar::test
