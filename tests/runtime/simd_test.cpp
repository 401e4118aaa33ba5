// The SIMD kernels on every target this machine has: bit for bit the scalar library's results
// (runtime/noise.cpp), for whole and partial vectors, through the VM too, masked and unmasked.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "compiler/frontend.h"
#include "runtime/grid.h"
#include "runtime/noise.h"
#include "runtime/simd.h"
#include "tests/runtime/simd_test_util.h"

namespace {

using mortar::test::bits;
using mortar::test::TargetScope;

using mortar::simd::Coords;

// Coordinates that reach every path of the lattice arithmetic: small and large magnitudes, both
// signs, whole numbers and their neighbours, signed zeros, the float limits, NaN and infinities.
std::vector<float> coordinates(size_t n, uint32_t seed) {
    std::mt19937 rng(seed);
    std::vector<float> v;
    const float special[] = {0.0f, -0.0f, 1.0f, -1.0f, 0.5f, -0.5f, 255.0f, 256.0f, -256.0f, 8388607.5f, 8388608.0f,
                             -8388609.0f, 2147483520.0f, 2147483648.0f, -2147483648.0f, 4294967296.0f, 1e18f, -4e18f,
                             1e30f, std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(),
                             std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::infinity(),
                             -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN(),
                             std::nextafter(1.0f, 0.0f), std::nextafter(-3.0f, 0.0f)};
    for (float s : special) v.push_back(s);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    std::uniform_int_distribution<int> scale(-4, 24);
    while (v.size() < n) v.push_back(unit(rng) * std::ldexp(1.0f, scale(rng)));
    std::shuffle(v.begin(), v.end(), rng);
    return v;
}

// The scalar library at lane i of `at`, as the kernel's contract states it.
float scalar_noise(int dims, const Coords& at, int i, bool unit) {
    float p[4];
    for (int k = 0; k < dims; ++k) p[k] = (at.varying[k] ? at.p[k][i] : at.p[k][0]) + at.offset[k];
    float s = 0;
    switch (dims) {
    case 1: s = mortar::noise::gradient<1>(p); break;
    case 2: s = mortar::noise::gradient<2>(p); break;
    case 3: s = mortar::noise::gradient<3>(p); break;
    default: s = mortar::noise::gradient<4>(p); break;
    }
    return unit ? mortar::noise::to_unit(s) : s;
}

TEST(Simd, TheMachineHasTheScalarTargetAndBestIsTheLastListed) {
    TargetScope restore;
    std::vector<std::string> targets = mortar::simd::available_targets();
    ASSERT_FALSE(targets.empty());
    EXPECT_EQ(targets.front(), "scalar");
    std::string error;
    ASSERT_TRUE(mortar::simd::use_target("best", error)) << error;
    EXPECT_EQ(mortar::simd::current_target(), targets.back());
    for (const std::string& t : targets) {
        ASSERT_TRUE(mortar::simd::use_target(t, error)) << error;
        EXPECT_EQ(mortar::simd::current_target(), t);
    }
}

// A process that never calls use_target() runs on MORTAR_SIMD's target when it names one the machine
// has, else on the best (ctest runs each test in a process of its own; tests/CMakeLists.txt also
// runs this one with MORTAR_SIMD=sse4, and the conformance and stability suites on each target).
TEST(Simd, TheDefaultTargetIsMortarSimdsOrTheBest) {
    const std::vector<std::string> targets = mortar::simd::available_targets();
    const char* env = std::getenv("MORTAR_SIMD");
    std::string expected = targets.back();
    if (env && std::find(targets.begin(), targets.end(), std::string(env)) != targets.end()) expected = env;
    EXPECT_EQ(mortar::simd::current_target(), expected);
}

TEST(Simd, AnUnknownOrUnavailableTargetIsRefusedWithWhatTheMachineHas) {
    TargetScope restore;
    std::string error;
    EXPECT_FALSE(mortar::simd::use_target("avx9000", error));
    EXPECT_EQ(error, "unknown SIMD target 'avx9000' (scalar, sse4, avx2, avx512 or best)");
    std::vector<std::string> have = mortar::simd::available_targets();
    for (const char* t : {"sse4", "avx2", "avx512"}) {
        if (std::find(have.begin(), have.end(), t) != have.end()) continue;
        error.clear();
        EXPECT_FALSE(mortar::simd::use_target(t, error));
        EXPECT_NE(error.find("this machine cannot run the '" + std::string(t) + "' SIMD target (it has: scalar"),
                  std::string::npos)
            << error;
    }
}

TEST(Simd, GradientNoiseEqualsTheScalarLibraryBitForBitOnEveryTarget) {
    TargetScope restore;
    const int kPoints = 4099;  // not a multiple of any vector length: the partial vector is tested too
    std::vector<float> axis[4];
    for (int k = 0; k < 4; ++k) axis[k] = coordinates(kPoints, 17u + static_cast<uint32_t>(k));
    std::vector<float> out(kPoints);
    for (const std::string& target : mortar::simd::available_targets()) {
        std::string error;
        ASSERT_TRUE(mortar::simd::use_target(target, error)) << error;
        for (int dims = 1; dims <= 4; ++dims) {
            for (bool unit : {false, true}) {
                for (int shape = 0; shape < 3; ++shape) {
                    // 0: every axis varying; 1: the last axis uniform; 2: varying with offsets.
                    Coords at;
                    for (int k = 0; k < dims; ++k) {
                        at.p[k] = axis[k].data();
                        at.varying[k] = !(shape == 1 && k == dims - 1);
                        at.offset[k] = shape == 2 ? mortar::noise::kComponentOffset[2][k] : 0.0f;
                    }
                    for (int n : {1, 3, 8, 17, 256, kPoints}) {
                        std::fill(out.begin(), out.end(), -7.0f);
                        mortar::simd::gradient_noise(dims, at, n, unit, out.data());
                        int wrong = 0;
                        for (int i = 0; i < n; ++i) {
                            const float want = scalar_noise(dims, at, i, unit);
                            if (bits(out[i]) != bits(want) && wrong++ < 3) {
                                ADD_FAILURE() << fmt::format("{} D={} unit={} shape={} n={} lane {}: got {:a}, want {:a}",
                                                             target, dims, unit, shape, n, i, out[i], want);
                            }
                        }
                        EXPECT_EQ(wrong, 0) << target << " D=" << dims;
                        // Nothing past lane n is written.
                        if (n < kPoints) {
                            EXPECT_EQ(out[static_cast<size_t>(n)], -7.0f) << target << " n=" << n;
                        }
                    }
                }
            }
        }
    }
}

// Every form of the lecture's noise in a shader, varying and masked, on each target: the same bits
// as on the scalar target, and those bits are the scalar library's.
TEST(Simd, NoiseInAShaderGivesTheSameBitsOnEveryTarget) {
    TargetScope restore;
    const std::string source = R"(
surface t() {
    point Q = point(u * 7.3 - 2, v * 5.1 + 0.25, u * v * 3);
    float a = noise(u * 11 - 3);
    float b = snoise(u * 9, v * 4 - 1);
    color c = color noise(Q);
    vector e = vector snoise(Q, v * 2);
    if (u > 0.4) {
        a += noise(Q * 2.5);
        c += color noise(Q * 3, u);
    }
    Ci = c + color(a, b, xcomp(e)) + color(0, ycomp(e), zcomp(e));
}
)";
    mortar::FrontEnd fe;
    ASSERT_TRUE(fe.run_text("t.sl", source, {})) << fe.report();
    mortar::bc::Program prog;
    ASSERT_TRUE(fe.generate(prog)) << fe.report();
    mortar::GridOptions opt;
    opt.width = 37;  // tiles of 16x16 and ragged ones
    opt.height = 23;
    opt.capture = {"Ci", "u", "v"};
    std::vector<float> reference;
    for (const std::string& target : mortar::simd::available_targets()) {
        std::string error;
        ASSERT_TRUE(mortar::simd::use_target(target, error)) << error;
        mortar::GridResult r;
        ASSERT_TRUE(mortar::run_grid(prog, opt, r, error)) << error;
        const std::vector<float>& ci = r.values[0].second;
        if (reference.empty()) {
            reference = ci;
            // The scalar target against the scalar library, at one point of each half of the mask.
            for (int i : {0, 36 + 37 * 11}) {
                const float u = r.values[1].second[static_cast<size_t>(i)], v = r.values[2].second[static_cast<size_t>(i)];
                const float q[3] = {u * 7.3f - 2.0f, v * 5.1f + 0.25f, u * v * 3.0f};
                const float x1 = u * 11.0f - 3.0f;
                float a = mortar::noise::to_unit(mortar::noise::gradient<1>(&x1));
                const float q2[3] = {q[0] * 2.5f, q[1] * 2.5f, q[2] * 2.5f};
                float c0 = mortar::noise::to_unit(mortar::noise::gradient<3>(q));
                if (u > 0.4f) {
                    a += mortar::noise::to_unit(mortar::noise::gradient<3>(q2));
                    const float q4[4] = {q[0] * 3.0f, q[1] * 3.0f, q[2] * 3.0f, u};
                    c0 += mortar::noise::to_unit(mortar::noise::gradient<4>(q4));
                }
                // Ci's first component is c's plus a plus 0.
                EXPECT_EQ(bits(ci[static_cast<size_t>(3 * i)]), bits(c0 + a + 0.0f)) << "point " << i;
            }
            continue;
        }
        ASSERT_EQ(ci.size(), reference.size());
        int wrong = 0;
        for (size_t i = 0; i < ci.size(); ++i) wrong += bits(ci[i]) != bits(reference[i]);
        EXPECT_EQ(wrong, 0) << target << " differs from scalar in " << wrong << " values";
    }
}

}  // namespace
