// The SIMD kernels on every target this machine has: bit for bit the scalar library's results
// (runtime/noise.cpp), for whole and partial vectors, through the VM too, masked and unmasked.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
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
#include "runtime/simd_noise.h"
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

// The rest of the family's arguments: coordinates() plus whole numbers (the lattice planes, where
// a fraction is 0 and floor's correction must not fire) and their neighbours a float step away.
std::vector<float> family_coordinates(size_t n, uint32_t seed) {
    std::vector<float> v = coordinates(n, seed);
    std::mt19937 rng(seed * 7u + 1u);
    std::uniform_int_distribution<int> whole(-600, 600);
    std::uniform_int_distribution<int> kind(0, 3);
    for (size_t i = 0; i < v.size(); i += 3) {
        const float w = static_cast<float>(whole(rng));
        switch (kind(rng)) {
        case 0: v[i] = w; break;
        case 1: v[i] = std::nextafter(w, -1e9f); break;
        case 2: v[i] = std::nextafter(w, 1e9f); break;
        default: v[i] = w + 0.5f; break;
        }
    }
    return v;
}

// Periods as pnoise receives them: 0 and below (which count as 1), 1, odd and even whole numbers,
// fractions (floored), the table's 256 and beyond it, the exact range's edge, huge and non-finite.
std::vector<float> periods(size_t n, uint32_t seed) {
    const float special[] = {0.0f, -0.0f, 1.0f, 3.0f, 5.0f, 7.0f, 2.0f, 4.0f, 255.0f, 256.0f, 257.0f, 1000.0f,
                             0.5f, 1.5f, 3.99f, -3.0f, -0.5f, 2097151.0f, 2097152.0f, 4194303.0f, 8388609.0f,
                             1e20f, std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN()};
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> pick(0, static_cast<int>(std::size(special)) + 3);
    std::uniform_int_distribution<int> odd(0, 50);
    std::vector<float> v(n);
    for (float& p : v) {
        const int k = pick(rng);
        p = k < static_cast<int>(std::size(special)) ? special[k] : static_cast<float>(2 * odd(rng) + 1);
    }
    return v;
}

template <int D> float family_reference(mortar::simd::NoiseKind kind, const float* p, const float* period) {
    using mortar::simd::NoiseKind;
    switch (kind) {
    case NoiseKind::Gradient: return mortar::noise::gradient<D>(p, period);
    case NoiseKind::Value: return mortar::noise::value<D>(p, period);
    case NoiseKind::Improved: return mortar::noise::improved<D>(p, period);
    case NoiseKind::Simplex: return mortar::noise::simplex<D>(p);
    case NoiseKind::Cell: return mortar::noise::cell<D>(p);
    }
    return 0;
}

// The scalar library at lane i of `at`, as lattice_noise's contract states it.
float family_scalar(mortar::simd::NoiseKind kind, int dims, const Coords& at, int i, bool unit) {
    float p[4], q[4];
    for (int k = 0; k < dims; ++k) {
        p[k] = at.varying[k] ? at.p[k][i] : at.p[k][0];
        if (at.add_offset) p[k] += at.offset[k];
        if (at.period[0]) q[k] = at.period_varying[k] ? at.period[k][i] : at.period[k][0];
    }
    const float* per = at.period[0] ? q : nullptr;
    float s = 0;
    switch (dims) {
    case 1: s = family_reference<1>(kind, p, per); break;
    case 2: s = family_reference<2>(kind, p, per); break;
    case 3: s = family_reference<3>(kind, p, per); break;
    default: s = family_reference<4>(kind, p, per); break;
    }
    return unit && kind != mortar::simd::NoiseKind::Cell ? mortar::noise::to_unit(s) : s;
}

// Coordinates at the edges of the gradient noise's vector paths: lattice planes (fraction 0, where
// floor must not step down) and their float neighbours, -0, the cells whose corners straddle the
// table's period (255, 256, 511, 512 and their negatives), the edge of float's fractions (2^23)
// and of int32 (2^31, beyond which the index is 0), huge values and non-finite ones, then a dense
// run over [-600, 600) that reaches every table entry the hash tree can index.
std::vector<float> lattice_edge_coordinates(uint32_t seed) {
    std::vector<float> v;
    for (float w : {0.0f, 1.0f, 2.0f, 254.0f, 255.0f, 256.0f, 257.0f, 510.0f, 511.0f, 512.0f, 513.0f, 1023.0f, 65535.0f,
                    65536.0f, 8388607.0f, 8388608.0f, 16777216.0f, 2147483520.0f, 2147483648.0f, 4294967296.0f, 1e20f}) {
        for (float s : {w, -w}) {
            v.push_back(s);
            v.push_back(std::nextafter(s, -std::numeric_limits<float>::infinity()));
            v.push_back(std::nextafter(s, std::numeric_limits<float>::infinity()));
            v.push_back(s + 0.5f);
        }
    }
    for (float s : {-0.0f, std::numeric_limits<float>::denorm_min(), -std::numeric_limits<float>::denorm_min(),
                    std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(), std::numeric_limits<float>::infinity(),
                    -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN(),
                    -std::numeric_limits<float>::quiet_NaN()})
        v.push_back(s);
    for (int i = 0; i < 4800; ++i) v.push_back(-600.0f + 0.25f * static_cast<float>(i) + 0.0625f);
    std::mt19937 rng(seed);
    std::shuffle(v.begin(), v.end(), rng);
    return v;
}

// Restores the byte permutes to their default when a test that switches them leaves.
struct BytePermutesScope {
    ~BytePermutesScope() { mortar::simd::use_byte_permutes(mortar::simd::byte_permutes_available()); }
};

// The avx512 target reads the permutation with byte permutes where the CPU has AVX-512 VBMI and
// with gathers of packed neighbour pairs where it has not; both, and every other target, give
// the scalar library's bits, plain and periodic.
TEST(Simd, GradientNoiseGivesTheScalarBitsWithBytePermutesAndWithGathers) {
    using mortar::simd::NoiseKind;
    TargetScope restore;
    BytePermutesScope restore_permutes;
    const bool vbmi = mortar::simd::byte_permutes_available();
    EXPECT_EQ(mortar::simd::use_byte_permutes(true), vbmi);
    EXPECT_EQ(mortar::simd::byte_permutes_in_use(), vbmi);
    EXPECT_TRUE(mortar::simd::use_byte_permutes(false));
    EXPECT_FALSE(mortar::simd::byte_permutes_in_use());
    std::vector<float> axis[4];
    for (int k = 0; k < 4; ++k) axis[k] = lattice_edge_coordinates(5u + static_cast<uint32_t>(k));
    const int n = static_cast<int>(axis[0].size());
    const float period_values[4] = {5.0f, 256.0f, 1.0f, 7.0f};
    std::vector<float> out(static_cast<size_t>(n));
    int runs = 0, permuted_runs = 0;
    for (const std::string& target : mortar::simd::available_targets()) {
        std::string error;
        ASSERT_TRUE(mortar::simd::use_target(target, error)) << error;
        for (bool permutes : {false, true}) {
            if (permutes && !vbmi) continue;
            ASSERT_TRUE(mortar::simd::use_byte_permutes(permutes));
            ++runs;
            if (permutes && target == "avx512") ++permuted_runs;
            for (int dims = 1; dims <= 4; ++dims) {
                for (bool periodic : {false, true}) {
                    Coords at;
                    at.add_offset = false;
                    for (int k = 0; k < dims; ++k) {
                        at.p[k] = axis[k].data();
                        at.varying[k] = true;
                        if (periodic) at.period[k] = &period_values[k];
                    }
                    std::fill(out.begin(), out.end(), -7.0f);
                    if (periodic) mortar::simd::lattice_noise(NoiseKind::Gradient, dims, at, n, false, out.data());
                    else mortar::simd::gradient_noise(dims, at, n, false, out.data());
                    int wrong = 0;
                    for (int i = 0; i < n; ++i) {
                        const float want = family_scalar(NoiseKind::Gradient, dims, at, i, false);
                        if (bits(out[static_cast<size_t>(i)]) != bits(want) && wrong++ < 3) {
                            ADD_FAILURE() << fmt::format("{} permutes={} D={} periodic={} lane {} at {:a}: got {:a}, want {:a}", target,
                                                         permutes, dims, periodic, i, axis[0][static_cast<size_t>(i)],
                                                         out[static_cast<size_t>(i)], want);
                        }
                    }
                    EXPECT_EQ(wrong, 0) << target << " permutes=" << permutes << " D=" << dims << " periodic=" << periodic;
                }
            }
        }
    }
    EXPECT_GE(runs, 1);
    if (vbmi) {
        EXPECT_EQ(permuted_runs, 1);
    } else {
        std::printf("note: this CPU has no AVX-512 VBMI; only the gather path was checked\n");
    }
}

TEST(Simd, TheWholeNoiseFamilyEqualsTheScalarLibraryBitForBitOnEveryTarget) {
    using mortar::simd::NoiseKind;
    TargetScope restore;
    const int kPoints = 4099;
    std::vector<float> axis[4], period[4];
    for (int k = 0; k < 4; ++k) {
        axis[k] = family_coordinates(kPoints, 31u + static_cast<uint32_t>(k));
        period[k] = periods(kPoints, 71u + static_cast<uint32_t>(k));
    }
    // A uniform period per axis for the shapes that take one: 1, 3 (odd), 0 (counts as 1), 256.
    const float uniform_period[4] = {1.0f, 3.0f, 0.0f, 256.0f};
    struct Case {
        NoiseKind kind;
        bool periodic;
    };
    const Case cases[] = {{NoiseKind::Gradient, true}, {NoiseKind::Value, false}, {NoiseKind::Value, true},
                          {NoiseKind::Improved, false}, {NoiseKind::Improved, true}, {NoiseKind::Simplex, false},
                          {NoiseKind::Cell, false}};
    const char* names[] = {"gradient", "value", "improved", "simplex", "cell"};
    std::vector<float> out(kPoints);
    int checked = 0;
    for (const std::string& target : mortar::simd::available_targets()) {
        std::string error;
        ASSERT_TRUE(mortar::simd::use_target(target, error)) << error;
        for (const Case& cs : cases) {
            for (int dims = 1; dims <= 4; ++dims) {
                for (int shape = 0; shape < 4; ++shape) {
                    // 0: every axis varying, read as is; 1: the last axis (and period) uniform; 2: varying
                    // with a triple's offsets added; 3: coordinates one by one in [-300, 300), as a shader's.
                    Coords at;
                    at.add_offset = shape == 2;
                    std::vector<float> dense[4];
                    for (int k = 0; k < dims; ++k) {
                        if (shape == 3) {
                            dense[k].resize(kPoints);
                            for (int i = 0; i < kPoints; ++i)
                                dense[k][static_cast<size_t>(i)] = -300.0f + 0.1463f * static_cast<float>(i) + 0.37f * static_cast<float>(k);
                        }
                        at.p[k] = shape == 3 ? dense[k].data() : axis[k].data();
                        at.varying[k] = !(shape == 1 && k == dims - 1);
                        at.offset[k] = mortar::noise::kComponentOffset[2][k];
                        if (cs.periodic) {
                            at.period_varying[k] = shape != 1;
                            at.period[k] = at.period_varying[k] ? period[k].data() : &uniform_period[k];
                        }
                    }
                    for (bool unit : {false, true}) {
                        for (int n : {1, 3, 17, 256, kPoints}) {
                            std::fill(out.begin(), out.end(), -7.0f);
                            mortar::simd::lattice_noise(cs.kind, dims, at, n, unit, out.data());
                            int wrong = 0;
                            for (int i = 0; i < n; ++i) {
                                const float want = family_scalar(cs.kind, dims, at, i, unit);
                                ++checked;
                                if (bits(out[static_cast<size_t>(i)]) != bits(want) && wrong++ < 3) {
                                    ADD_FAILURE() << fmt::format("{} {}{} D={} unit={} shape={} n={} lane {}: got {:a}, want {:a}",
                                                                 target, names[static_cast<int>(cs.kind)], cs.periodic ? " periodic" : "",
                                                                 dims, unit, shape, n, i, out[static_cast<size_t>(i)], want);
                                }
                            }
                            EXPECT_EQ(wrong, 0) << target << " " << names[static_cast<int>(cs.kind)] << " D=" << dims;
                            if (n < kPoints) {
                                EXPECT_EQ(out[static_cast<size_t>(n)], -7.0f) << target << " n=" << n;
                            }
                        }
                    }
                }
            }
        }
    }
    EXPECT_GT(checked, 0);
}

// The family in a shader on each target: the same bits as on the scalar target, which are the
// library's at sampled points; varying and masked, float and triple, periodic too.
TEST(Simd, TheNoiseFamilyInAShaderGivesTheSameBitsOnEveryTarget) {
    TargetScope restore;
    const std::string source = R"(
surface t() {
    point Q = point(u * 7.3 - 2, v * 5.1 + 0.25, u * v * 3);
    float a = valuenoise(u * 11 - 3) + improvednoise(u * 9, v * 4 - 1) + simplexnoise(Q) + cellnoise(Q * 4, v);
    float b = pnoise(Q * 3, point(3, 5, 1)) + pnoise(u * 20, v * 3, 7, 2);
    color c = color valuenoise(Q) + color improvednoise(Q, u) + color cellnoise(u * 40);
    if (u > 0.4) {
        a += simplexnoise(Q * 2.5, v);
        c += color pnoise(Q * 3, u, point(4, 3, 5), 3);
    }
    Ci = c + color(a, 0, 0);
    Oi = color(b);
}
)";
    mortar::FrontEnd fe;
    ASSERT_TRUE(fe.run_text("t.sl", source, {})) << fe.report();
    mortar::bc::Program prog;
    ASSERT_TRUE(fe.generate(prog)) << fe.report();
    mortar::GridOptions opt;
    opt.width = 37;
    opt.height = 23;
    opt.capture = {"Ci", "u", "v", "Oi"};
    std::vector<float> reference, reference_oi;
    for (const std::string& target : mortar::simd::available_targets()) {
        std::string error;
        ASSERT_TRUE(mortar::simd::use_target(target, error)) << error;
        mortar::GridResult r;
        ASSERT_TRUE(mortar::run_grid(prog, opt, r, error)) << error;
        const std::vector<float>& ci = r.values[0].second;
        const std::vector<float>& oi = r.values[3].second;
        if (reference.empty()) {
            reference = ci;
            reference_oi = oi;
            namespace nz = mortar::noise;
            for (int i : {0, 5, 36 + 37 * 11, 37 * 22 + 30}) {
                const float u = r.values[1].second[static_cast<size_t>(i)], v = r.values[2].second[static_cast<size_t>(i)];
                const float q[3] = {u * 7.3f - 2.0f, v * 5.1f + 0.25f, u * v * 3.0f};
                const float x1 = u * 11.0f - 3.0f, st[2] = {u * 9.0f, v * 4.0f - 1.0f};
                const float q4[4] = {q[0] * 4.0f, q[1] * 4.0f, q[2] * 4.0f, v};
                float a = nz::to_unit(nz::value<1>(&x1)) + nz::to_unit(nz::improved<2>(st)) + nz::to_unit(nz::simplex<3>(q)) + nz::cell<4>(q4);
                const float q3[3] = {q[0] * 3.0f, q[1] * 3.0f, q[2] * 3.0f}, per3[3] = {3, 5, 1};
                const float uv[2] = {u * 20.0f, v * 3.0f}, per2[2] = {7, 2};
                const float b = nz::to_unit(nz::gradient<3>(q3, per3)) + nz::to_unit(nz::gradient<2>(uv, per2));
                // c's first component: each triple noise's component 0 is at offset 0, added.
                float q0[3], q40[4], x40 = u * 40.0f + 0.0f;
                for (int k = 0; k < 3; ++k) q0[k] = q[k] + 0.0f;
                for (int k = 0; k < 3; ++k) q40[k] = q[k] + 0.0f;
                q40[3] = u + 0.0f;
                float c0 = nz::to_unit(nz::value<3>(q0)) + nz::to_unit(nz::improved<4>(q40)) + nz::cell<1>(&x40);
                if (u > 0.4f) {
                    const float s4[4] = {q[0] * 2.5f, q[1] * 2.5f, q[2] * 2.5f, v};
                    a += nz::to_unit(nz::simplex<4>(s4));
                    const float p4[4] = {q[0] * 3.0f + 0.0f, q[1] * 3.0f + 0.0f, q[2] * 3.0f + 0.0f, u + 0.0f}, pp4[4] = {4, 3, 5, 3};
                    c0 += nz::to_unit(nz::gradient<4>(p4, pp4));
                }
                EXPECT_EQ(bits(ci[static_cast<size_t>(3 * i)]), bits(c0 + a)) << "point " << i;
                EXPECT_EQ(bits(oi[static_cast<size_t>(3 * i)]), bits(b)) << "point " << i;
            }
            continue;
        }
        ASSERT_EQ(ci.size(), reference.size());
        ASSERT_EQ(oi.size(), reference_oi.size());
        int wrong = 0;
        for (size_t i = 0; i < ci.size(); ++i) wrong += bits(ci[i]) != bits(reference[i]);
        for (size_t i = 0; i < oi.size(); ++i) wrong += bits(oi[i]) != bits(reference_oi[i]);
        EXPECT_EQ(wrong, 0) << target << " differs from scalar in " << wrong << " values";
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
