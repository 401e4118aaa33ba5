// The VM's lane loops (runtime/lane_loops.inc), built once per SIMD target: every target gives,
// lane for lane and bit for bit, what the scalar library function gives, over special values
// (signed zeros, denormals, the float limits, infinities, NaN), on a whole grid and a partial one,
// with every lane running and under a varying condition (masked lanes keep their values).
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "compiler/frontend.h"
#include "runtime/grid.h"
#include "runtime/rsl_math.h"
#include "runtime/simd.h"
#include "runtime/vm.h"
#include "tests/runtime/simd_test_util.h"

namespace {

using mortar::test::bits;
using mortar::test::TargetScope;

namespace rsl = mortar::rsl;
using mortar::kGridSize;
using Vec3 = rsl::Vec3;

// Per-lane operands: special values first, then random magnitudes of both signs.
std::vector<float> operands(uint32_t seed) {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    const float special[] = {0.0f, -0.0f, 1.0f, -1.0f, 0.5f, -0.5f, 2.0f, 3.0f, -3.0f, 1e-3f, 7.25f, 1e20f, -1e20f,
                             8388608.0f, -8388609.0f, std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(),
                             std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::min(), kInf, -kInf,
                             std::numeric_limits<float>::quiet_NaN(), std::nextafter(1.0f, 0.0f), 100.0f, -0.75f};
    std::mt19937 rng(seed);
    std::vector<float> v(special, special + sizeof special / sizeof special[0]);
    std::shuffle(v.begin(), v.end(), rng);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    std::uniform_int_distribution<int> scale(-6, 8);
    while (v.size() < static_cast<size_t>(kGridSize)) v.push_back(unit(rng) * std::ldexp(1.0f, scale(rng)));
    return v;
}

struct Case {
    const char* expr;  // RSL, of the float operands a, b, c
    std::function<float(float, float, float)> expected;
};

// Each expression beside the library function that defines it (runtime/rsl_math.h).
const std::vector<Case>& cases() {
    static const std::vector<Case> k = {
        {"a + b", [](float a, float b, float) { return a + b; }},
        {"a - b", [](float a, float b, float) { return a - b; }},
        {"a * b", [](float a, float b, float) { return a * b; }},
        {"a / b", [](float a, float b, float) { return rsl::safe_div(a, b); }},
        {"-a", [](float a, float, float) { return -a; }},
        {"a < b", [](float a, float b, float) { return a < b ? 1.0f : 0.0f; }},
        {"a >= b", [](float a, float b, float) { return a >= b ? 1.0f : 0.0f; }},
        {"a == b", [](float a, float b, float) { return a == b ? 1.0f : 0.0f; }},
        {"a != b", [](float a, float b, float) { return a != b ? 1.0f : 0.0f; }},
        {"(a > b) ? a : c", [](float a, float b, float c) { return a > b ? a : c; }},
        {"abs(a)", [](float a, float, float) { return rsl::abs(a); }},
        {"floor(a)", [](float a, float, float) { return rsl::floor(a); }},
        {"ceil(a)", [](float a, float, float) { return rsl::ceil(a); }},
        {"round(a)", [](float a, float, float) { return rsl::round(a); }},
        {"sign(a)", [](float a, float, float) { return rsl::sign(a); }},
        {"mod(a, b)", [](float a, float b, float) { return rsl::mod(a, b); }},
        {"min(a, b)", [](float a, float b, float) { return rsl::min(a, b); }},
        {"max(a, b)", [](float a, float b, float) { return rsl::max(a, b); }},
        {"clamp(a, b, c)", [](float a, float b, float c) { return rsl::clamp(a, b, c); }},
        {"step(a, b)", [](float a, float b, float) { return rsl::step(a, b); }},
        {"smoothstep(a, b, c)", [](float a, float b, float c) { return rsl::smoothstep(a, b, c); }},
        {"mix(a, b, c)", [](float a, float b, float c) { return rsl::mix(a, b, c); }},
        {"sqrt(a)", [](float a, float, float) { return rsl::sqrt(a); }},
        {"inversesqrt(a)", [](float a, float, float) { return rsl::inversesqrt(a); }},
        {"pow(a, b)", [](float a, float b, float) { return rsl::pow(a, b); }},
        {"exp(a)", [](float a, float, float) { return rsl::exp(a); }},
        {"log(a)", [](float a, float, float) { return rsl::log(a); }},
        {"sin(a)", [](float a, float, float) { return rsl::sin(a); }},
        {"cos(a)", [](float a, float, float) { return rsl::cos(a); }},
        {"tan(a)", [](float a, float, float) { return rsl::tan(a); }},
        {"pow(abs(a), 0.4)", [](float a, float, float) { return rsl::pow(rsl::abs(a), 0.4f); }},
        {"asin(a)", [](float a, float, float) { return rsl::asin(a); }},
        {"acos(a)", [](float a, float, float) { return rsl::acos(a); }},
        {"atan(a)", [](float a, float, float) { return rsl::atan(a); }},
        {"atan(a, b)", [](float a, float b, float) { return rsl::atan(a, b); }},
        {"radians(a)", [](float a, float, float) { return rsl::radians(a); }},
        {"filteredpulse(a, b, c, 0.25)", [](float a, float b, float c) { return rsl::filteredpulse(a, b, c, 0.25f); }},
        {"length(vector(a, b, c))", [](float a, float b, float c) { return rsl::length(Vec3(a, b, c)); }},
        {"xcomp(normalize(vector(a, b, c)))", [](float a, float b, float c) { return rsl::normalize(Vec3(a, b, c)).x; }},
        {"zcomp(vector(a, b, 1) / c)", [](float a, float b, float c) { return rsl::safe_div(Vec3(a, b, 1.0f), c).z; }},
        {"ycomp(vector(a, b, c) ^ vector(c, a, b))",
         [](float a, float b, float c) { return rsl::cross(Vec3(a, b, c), Vec3(c, a, b)).y; }},
        {"vector(a, b, c) . vector(b, c, a)", [](float a, float b, float c) { return rsl::dot(Vec3(a, b, c), Vec3(b, c, a)); }},
        {"comp(mix(color(a, b, c), color(c, b, a), b), 1)",
         [](float a, float b, float c) { return rsl::mix(Vec3(a, b, c), Vec3(c, b, a), b).y; }},
    };
    return k;
}

mortar::bc::Program compile(const std::string& source) {
    mortar::FrontEnd fe;
    EXPECT_TRUE(fe.run_text("lanes.sl", source, {})) << fe.report();
    mortar::bc::Program prog;
    EXPECT_TRUE(fe.generate(prog)) << fe.report();
    return prog;
}

// r = EXPR at every lane, then (masked) r = EXPR of the operands rotated where b > a; the result
// checked against the library function, lane by lane, on each target and a whole and a ragged grid.
TEST(LaneLoops, EveryTargetGivesTheLibraryFunctionsBitsLaneForLane) {
    TargetScope restore;
    const std::vector<float> A = operands(1), B = operands(2), C = operands(3);
    for (const Case& k : cases()) {
        const std::string src = fmt::format(R"(
surface t(varying float a = 0; varying float b = 0; varying float c = 0;
          output varying float r = 0; output varying float m = 0;) {{
    float x = a, y = b, z = c;
    r = {0};
    m = c;
    if (b > a) {{
        a = y; b = z; c = x;
        m = {0};
    }}
}}
)", k.expr);
        const mortar::bc::Program prog = compile(src);
        for (const std::string& target : mortar::simd::available_targets()) {
            std::string error;
            ASSERT_TRUE(mortar::simd::use_target(target, error)) << error;
            auto vm = mortar::Vm::create(prog, error);
            ASSERT_TRUE(vm) << error;
            for (auto [w, h] : {std::pair{16, 16}, std::pair{13, 11}}) {
                ASSERT_TRUE(vm->set_param("a", A.data(), A.size()));
                ASSERT_TRUE(vm->set_param("b", B.data(), B.size()));
                ASSERT_TRUE(vm->set_param("c", C.data(), C.size()));
                ASSERT_TRUE(vm->run(w, h, error)) << error;
                const float* r = vm->param("r");
                const float* m = vm->param("m");
                int wrong = 0;
                for (int i = 0; i < w * h; ++i) {
                    const float a = A[static_cast<size_t>(i)], b = B[static_cast<size_t>(i)], c = C[static_cast<size_t>(i)];
                    const float want_r = k.expected(a, b, c);
                    const float want_m = b > a ? k.expected(b, c, a) : c;
                    if (bits(r[i]) != bits(want_r) || bits(m[i]) != bits(want_m)) {
                        if (++wrong <= 3)
                            ADD_FAILURE() << k.expr << " on " << target << " (" << w << "x" << h << ") lane " << i << ": a=" << a
                                          << " b=" << b << " c=" << c << ": r=" << r[i] << " want " << want_r << ", m=" << m[i]
                                          << " want " << want_m;
                    }
                }
                EXPECT_EQ(wrong, 0) << k.expr << " on " << target;
            }
        }
    }
}

// A uniform argument beside a varying one (pow(k, a), atan(a, k), ...): the loops that spread the
// uniform over a run of lanes give the library's bits too, for uniforms that reach every special
// case (signed zeros, +-1, whole and fractional, the limits, infinities, NaN), masked and not.
TEST(LaneLoops, AUniformBesideAVaryingArgumentGivesTheLibrarysBitsOnEveryTarget) {
    TargetScope restore;
    constexpr float kInf = std::numeric_limits<float>::infinity();
    const float uniforms[] = {0.0f, -0.0f, 1.0f, -1.0f, 2.0f, 0.5f, -2.5f, 3.0f, 1e-3f, 100.0f, 16777216.0f,
                              std::numeric_limits<float>::max(), kInf, -kInf, std::numeric_limits<float>::quiet_NaN()};
    const Case cases[] = {
        {"pow(k, a)", [](float a, float k, float) { return rsl::pow(k, a); }},
        {"pow(a, k)", [](float a, float k, float) { return rsl::pow(a, k); }},
        {"atan(a, k)", [](float a, float k, float) { return rsl::atan(a, k); }},
        {"atan(k, a)", [](float a, float k, float) { return rsl::atan(k, a); }},
        {"log(a, k)", [](float a, float k, float) { return rsl::log(a, k); }},
        {"log(k, a)", [](float a, float k, float) { return rsl::log(k, a); }},
    };
    const std::vector<float> A = operands(5), B = operands(6);
    for (const Case& cs : cases) {
        const std::string src = fmt::format(R"(
surface t(varying float a = 0; varying float b = 0; uniform float k = 0;
          output varying float r = 0; output varying float m = 0;) {{
    r = {0};
    m = b;
    if (b > a) {{
        m = {0};
    }}
}}
)", cs.expr);
        const mortar::bc::Program prog = compile(src);
        for (const std::string& target : mortar::simd::available_targets()) {
            std::string error;
            ASSERT_TRUE(mortar::simd::use_target(target, error)) << error;
            auto vm = mortar::Vm::create(prog, error);
            ASSERT_TRUE(vm) << error;
            for (float k : uniforms) {
                for (auto [w, h] : {std::pair{16, 16}, std::pair{13, 11}}) {
                    ASSERT_TRUE(vm->set_param("a", A.data(), A.size()));
                    ASSERT_TRUE(vm->set_param("b", B.data(), B.size()));
                    ASSERT_TRUE(vm->set_param("k", &k, 1));
                    ASSERT_TRUE(vm->run(w, h, error)) << error;
                    const float* r = vm->param("r");
                    const float* m = vm->param("m");
                    int wrong = 0;
                    for (int i = 0; i < w * h; ++i) {
                        const float a = A[static_cast<size_t>(i)], b = B[static_cast<size_t>(i)];
                        const float want = cs.expected(a, k, 0.0f);
                        const float want_m = b > a ? want : b;
                        if ((bits(r[i]) != bits(want) || bits(m[i]) != bits(want_m)) && ++wrong <= 3)
                            ADD_FAILURE() << cs.expr << " on " << target << " k=" << k << " (" << w << "x" << h << ") lane " << i
                                          << ": a=" << a << " r=" << r[i] << " m=" << m[i] << " want " << want;
                    }
                    EXPECT_EQ(wrong, 0) << cs.expr << " on " << target << " k=" << k;
                }
            }
        }
    }
}

}  // namespace

// The grid-wide derivative loops (runtime/grid_loops.inc): Du, Dv, Deriv, filterwidth, area and
// calculatenormal of quadratics in u and v on a bare grid (u = i/(W-1), v = j/(H-1)), against their
// closed forms where both neighbours run (central differences are exact for quadratics), on a
// whole and a masked branch; and every target's bits equal the scalar target's at every lane.
TEST(GridLoops, DerivativesMatchTheirClosedFormsAndTheSameBitsOnEveryTarget) {
    TargetScope restore;
    const mortar::bc::Program prog = compile(R"(
surface t(output varying color r = 0; output varying color m = 0; output varying color k = 0;) {
    float f = 3 * u * u + u * v;
    point Q = point(u * 2, v * v, u * v);
    r = color(Du(f), Dv(f), filterwidth(f));
    m = color(area(Q), xcomp(calculatenormal(Q)), Deriv(f, u));
    k = color(-1, -1, -1);
    if (u > 0.5) {
        k = color(Du(f), zcomp(calculatenormal(Q)), filterwidth(Q));
    }
}
)");
    mortar::GridOptions opt;
    opt.width = 37;  // 16x16 tiles and ragged ones
    opt.height = 23;
    opt.capture = {"r", "m", "k", "u", "v"};
    const float du = 1.0f / 36.0f, dv = 1.0f / 22.0f;
    std::vector<std::vector<float>> reference;
    for (const std::string& target : mortar::simd::available_targets()) {
        std::string error;
        ASSERT_TRUE(mortar::simd::use_target(target, error)) << error;
        mortar::GridResult res;
        ASSERT_TRUE(mortar::run_grid(prog, opt, res, error)) << error;
        if (reference.empty()) {
            for (int k = 0; k < 3; ++k) reference.push_back(res.values[static_cast<size_t>(k)].second);
            int checked = 0;
            for (int j = 0; j < opt.height; ++j)
                for (int i = 0; i < opt.width; ++i) {
                    // Central differences only away from the tiles' edges.
                    const int ti = i % 16, tj = j % 16, tw = std::min(16, opt.width - (i - ti)), th = std::min(16, opt.height - (j - tj));
                    if (ti == 0 || ti == tw - 1 || tj == 0 || tj == th - 1) continue;
                    const size_t p = static_cast<size_t>(j * opt.width + i);
                    const float u = res.values[3].second[p], v = res.values[4].second[p];
                    const float* r = &res.values[0].second[3 * p];
                    const float* m = &res.values[1].second[3 * p];
                    const float* kk = &res.values[2].second[3 * p];
                    const double fu = 6.0 * u + v, fv = u;  // d/du and d/dv of 3u^2 + uv
                    EXPECT_NEAR(r[0], fu, 1e-4) << i << "," << j;
                    EXPECT_NEAR(r[1], fv, 1e-4) << i << "," << j;
                    EXPECT_NEAR(r[2], std::fabs(fu * du) + std::fabs(fv * dv), 1e-5) << i << "," << j;
                    // Du(Q) = (2, 0, v), Dv(Q) = (0, 2v, u): their cross product (-2v^2, -2u, 4v).
                    const double area = du * dv * std::sqrt(4.0 * v * v * v * v + 4.0 * u * u + 16.0 * v * v);
                    EXPECT_NEAR(m[0], area, 1e-6) << i << "," << j;
                    EXPECT_NEAR(m[1], -2.0 * v * v, 1e-4) << i << "," << j;
                    EXPECT_NEAR(m[2], fu / 1.0 + 0.0, 1e-4) << i << "," << j;  // Dv(u) = 0 counts as 0
                    const float u_left = res.values[3].second[p - 1];
                    if (u > 0.5f && u_left > 0.5f) {
                        EXPECT_NEAR(kk[0], fu, 1e-4) << i << "," << j;
                        EXPECT_NEAR(kk[1], 4.0 * v, 1e-4) << i << "," << j;
                        EXPECT_NEAR(kk[2], std::sqrt(area), 1e-5) << i << "," << j;
                    } else if (u > 0.5f) {
                        // The left neighbour does not run: the forward difference, (f(u + du) - f(u))/du.
                        EXPECT_NEAR(kk[0], fu + 3.0 * du, 1e-4) << i << "," << j;
                    } else {
                        EXPECT_EQ(kk[0], -1.0f);  // masked lanes keep their value
                    }
                    ++checked;
                }
            EXPECT_GT(checked, 400);
            continue;
        }
        for (int k = 0; k < 3; ++k) {
            const std::vector<float>& got = res.values[static_cast<size_t>(k)].second;
            int wrong = 0;
            for (size_t i = 0; i < got.size(); ++i) wrong += bits(got[i]) != bits(reference[static_cast<size_t>(k)][i]);
            EXPECT_EQ(wrong, 0) << opt.capture[static_cast<size_t>(k)] << " on " << target;
        }
    }
}
