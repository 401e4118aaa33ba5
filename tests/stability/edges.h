// The arithmetic-edge cases of docs/language.md's table as data: each a small expression, its
// rule evaluated in double, and the inputs at its edges; run on the grid runner in four forms
// (literal, uniform, varying, masked). Shared by arithmetic_edges_test.cpp and stability_report.
#pragma once

#include <cfloat>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "tests/stability/measure.h"

namespace mortar::stability::edges {

inline constexpr double kMax = FLT_MAX;

// Saturation: beyond the largest float is the largest float.
inline double saturate(double x) { return x > kMax ? kMax : x < -kMax ? -kMax : x; }

struct Case {
    const char* name;
    const char* expr;  // in A and B
    std::function<double(double, double)> rule;
    std::vector<std::pair<float, float>> inputs;
    const char* known_bug = nullptr;  // why the rule does not hold today, if it does not
};

inline std::vector<Case> cases() {
    return {
        {"acos outside [-1, 1] is acos of the clamped argument", "acos(A)",
         [](double a, double) { return std::acos(std::fmin(std::fmax(a, -1.0), 1.0)); },
         {{-3, 0}, {-1.0000001f, 0}, {1.0000001f, 0}, {2, 0}, {1e30f, 0}, {-FLT_MAX, 0}, {0.5f, 0}}},
        {"asin outside [-1, 1] is asin of the clamped argument", "asin(A)",
         [](double a, double) { return std::asin(std::fmin(std::fmax(a, -1.0), 1.0)); },
         {{-3, 0}, {-1.0000001f, 0}, {1.0000001f, 0}, {7, 0}, {FLT_MAX, 0}, {-0.25f, 0}}},
        {"sqrt of a negative is 0", "sqrt(A)", [](double a, double) { return a < 0 ? 0.0 : std::sqrt(a); },
         {{-1, 0}, {-1e-30f, 0}, {-FLT_MAX, 0}, {-0.0f, 0}, {4, 0}}},
        {"inversesqrt of x <= 0 is 0", "inversesqrt(A)", [](double a, double) { return a <= 0 ? 0.0 : 1 / std::sqrt(a); },
         {{0, 0}, {-0.0f, 0}, {-4, 0}, {4, 0}}},
        {"log of x <= 0 is minus the largest float", "log(A)", [](double a, double) { return a <= 0 ? -kMax : std::log(a); },
         {{0, 0}, {-0.0f, 0}, {-1, 0}, {-FLT_MAX, 0}, {1e-45f, 0}, {10, 0}}},
        {"log with base <= 0 or 1 is 0; of x <= 0 the limit at 0+", "log(A, B)",
         [](double a, double b) {
             if (!(b > 0) || b == 1) return 0.0;
             if (!(a > 0)) return b > 1 ? -kMax : kMax;
             return saturate(std::log(a) / std::log(b));
         },
         {{8, 0}, {8, -2}, {8, 1}, {0, 2}, {-3, 2}, {0, 0.5f}, {8, 2}, {2, 1.0000001f}}},
        {"pow of a negative to a non-integer is 0; overflow saturates", "pow(A, B)",
         [](double a, double b) {
             if (a < 0 && std::floor(b) != b) return 0.0;
             return saturate(std::pow(a, b));
         },
         {{-2, 0.5f}, {-8, 1.0f / 3}, {-2, 3}, {-2, 2}, {0, -1}, {10, 40}, {-10, 39}, {2, 0.5f}, {0, 0}}},
        {"exp overflows to the largest float", "exp(A)", [](double a, double) { return saturate(std::exp(a)); },
         {{100, 0}, {89, 0}, {-1000, 0}, {1, 0}}},
        {"x / 0 is 0", "A / B", [](double a, double b) { return b == 0 ? 0.0 : saturate(a / b); },
         {{1, 0}, {-1, 0}, {0, 0}, {FLT_MAX, 0}, {1, -0.0f}, {1e30f, 1e-30f}, {-1e30f, 1e-30f}, {6, 3}}},
        {"a color divided by 0 is 0", "comp(color (A, 2 * A, -A) / B, 2)", [](double a, double b) { return b == 0 ? 0.0 : -a / b; },
         {{1, 0}, {-3, -0.0f}, {4, 2}}},
        {"mod(x, 0) is 0", "mod(A, B)",
         [](double a, double b) { return b == 0 ? 0.0 : a - b * std::floor(a / b); },
         {{1, 0}, {-1, 0}, {0, 0}, {5.5f, -0.0f}, {-1, 3}, {1, -3}, {7.5f, 2}, {-7.5f, 2}}},
        {"normalize of the zero vector is the zero vector", "xcomp(normalize(vector (A, B, 0)))",
         [](double a, double b) {
             const double l = std::sqrt(a * a + b * b);
             return l == 0 ? 0.0 : a / l;
         },
         {{0, 0}, {-0.0f, 0}, {1e-30f, 0}, {1e-45f, 0}, {3e38f, 3e38f}, {3, 4}}},
        {"length without overflow", "length(vector (A, B, 0))", [](double a, double b) { return saturate(std::sqrt(a * a + b * b)); },
         {{1e30f, 1e30f}, {3e38f, 3e38f}, {1e-30f, 1e-30f}, {0, 0}, {3, 4}}},
        {"atan(0, 0) is 0", "atan(A, B)", [](double a, double b) { return a == 0 && b == 0 ? 0.0 : std::atan2(a, b); },
         {{0, 0}, {-0.0f, 0}, {0, -0.0f}, {-0.0f, -0.0f}, {1, -1}}},
        {"floor and ceil at integers of either sign, round halves away from zero", "floor(A) + 10 * ceil(A) + 100 * round(A)",
         [](double a, double) { return std::floor(a) + 10 * std::ceil(a) + 100 * std::round(a); },
         {{-1, 0}, {-0.5f, 0}, {0.5f, 0}, {2.5f, 0}, {-2.5f, 0}, {-3, 0}}},
        {"sign(0) is 0, step(e, e) is 1", "sign(A) + 10 * step(A, B)",
         [](double a, double b) { return (a > 0 ? 1.0 : a < 0 ? -1.0 : 0.0) + 10 * (b < a ? 0.0 : 1.0); },
         {{0, 0}, {-0.0f, -0.0f}, {2, 2}, {-2, -3}}},
        {"smoothstep with a >= b is x < a ? 0 : 1", "smoothstep(A, B, 0.5)",
         [](double a, double b) {
             const double x = 0.5;
             if (!(a < b)) return x < a ? 0.0 : 1.0;
             if (x < a) return 0.0;
             if (x >= b) return 1.0;
             const double t = (x - a) / (b - a);
             return t * t * (3 - 2 * t);
         },
         {{1, 1}, {0.5f, 0.5f}, {0.7f, 0.2f}, {0.2f, 0.7f}, {0.3f, 0.3f}}},
        {"a component index out of range is clamped", "comp(color (10, 20, 30), A)",
         [](double a, double) { return a < 1 ? 10.0 : a >= 2 ? 30.0 : 20.0; }, {{-1, 0}, {5, 0}, {1e30f, 0}, {1.5f, 0}}},
        {"the inverse of a singular matrix is the zero matrix", "comp(matrix (A) / matrix (B), 0, 0)",
         [](double a, double b) { return b == 0 ? 0.0 : a / b; }, {{1, 0}, {3, 0}, {1, 2}}},
        {"spline clamps t to [0, 1]", "spline(A, 0, 1, 2, 3)",
         [](double a, double) {
             // Catmull-Rom through 0, 1, 2, 3 is the line 1 + t between the middle knots.
             return 1 + std::fmin(std::fmax(a, 0.0), 1.0);
         },
         {{-5, 0}, {5, 0}, {1e30f, 0}, {0.25f, 0}}},
        // +, - and * follow IEEE arithmetic (docs/language.md, below the table): an overflowing
        // product is an infinity and inf - inf a NaN, computed here in float as the rule says.
        {"+ and * overflow to an infinity (IEEE)", "A * B + A",
         [](double a, double b) {
             const float p = static_cast<float>(a) * static_cast<float>(b);
             return static_cast<double>(p + static_cast<float>(a));
         },
         {{1e30f, 1e30f}, {-1e30f, 1e30f}, {FLT_MAX, 2}, {3, 4}}},
        {"inf - inf is a NaN (IEEE)", "A * A - B * B",
         [](double a, double b) {
             const float fa = static_cast<float>(a), fb = static_cast<float>(b);
             return static_cast<double>(fa * fa - fb * fb);
         },
         {{1e30f, 1e30f}, {1e30f, 2}, {3, 2}}},
        {"division saturates", "(A * B) / B",
         [](double a, double b) {
             const float p = static_cast<float>(a) * static_cast<float>(b);
             return saturate(static_cast<double>(p) / b);
         },
         {{1e30f, 1e30f}, {-1e30f, 1e30f}, {3, 4}}},
        {"a negative zero literal is negative", "atan(A, -1) + pow(A, B)",
         [](double a, double b) { return std::atan2(a, -1.0) + saturate(std::pow(a, b)); }, {{-0.0f, -1}, {0.0f, -1}}},
    };
}

// A literal for `x` that the lexer reads back to the same float: its exact decimal value (the
// shorter 9-digit form of FLT_MAX is refused, see TheLargestFloatIsAValidLiteral).
inline std::string literal(float x) {
    if (x == 0) return std::signbit(x) ? "(-0.0)" : "0.0";
    std::string s = fmt::format("{:.17g}", static_cast<double>(x));
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    return x < 0 ? "(" + s + ")" : s;
}

inline std::string shader(const Case& c, float a, float b) {
    return fmt::format(R"(#define EXPR(A, B) ({})
surface edge(uniform float ua = 0; uniform float ub = 0; varying float va = 0; varying float vb = 0;
             output uniform float r_literal = 0; output uniform float r_uniform = 0;
             output varying float r_varying = 0; output varying float r_masked = 0;)
{{
    r_literal = EXPR({}, {});
    r_uniform = EXPR(ua, ub);
    r_varying = EXPR(va, vb);
    r_masked = 7;
    if (u > 0.5)
        r_masked = EXPR(va, vb);
    Ci = 0;
}}
)",
                       c.expr, literal(a), literal(b));
}

// The result as the rule gives it, rounded to float: equal to the VM's within float rounding of
// the operations involved (a few ulps), exactly when the rule's result is a special value (0,
// +-FLT_MAX, or for IEEE arithmetic an infinity or a NaN).
inline bool agrees(float got, double want) {
    if (std::isnan(want)) return std::isnan(got);
    if (std::isinf(want)) return got == static_cast<float>(want);
    if (!std::isfinite(got)) return false;
    if (std::fabs(want) >= kMax || want == 0) return got == static_cast<float>(want);
    return std::fabs(got - want) <= 4e-6 * std::fmax(1.0, std::fabs(want));
}

// Runs case `c` for each of its inputs in all four forms; returns what disagreed with the rule.
inline std::vector<std::string> run_case(const Case& c) {
    std::vector<std::string> failures;
    // Lanes take the inputs in turn, so neighbouring lanes compute different edge cases.
    std::vector<float> va(kGridSize), vb(kGridSize);
    for (size_t l = 0; l < kGridSize; ++l) {
        va[l] = c.inputs[l % c.inputs.size()].first;
        vb[l] = c.inputs[l % c.inputs.size()].second;
    }
    for (const auto& [a, b] : c.inputs) {
        bc::Program prog;
        std::string err;
        if (!compile_text("edge.sl", shader(c, a, b), prog, err)) {
            failures.push_back(fmt::format("A = {:g}, B = {:g} does not compile:\n{}", a, b, err));
            continue;
        }
        GridOptions opt;
        opt.width = opt.height = 16;
        opt.params = {{"ua", {a}}, {"ub", {b}}, {"va", va}, {"vb", vb}};
        opt.capture = {"r_literal", "r_uniform", "r_varying", "r_masked"};
        GridResult r;
        if (!run_grid(prog, opt, r, err)) {
            failures.push_back(fmt::format("A = {:g}, B = {:g} does not run: {}", a, b, err));
            continue;
        }
        const double want = c.rule(a, b);
        const char* forms[2] = {"literal", "uniform"};
        for (size_t f = 0; f < 2; ++f)
            if (!agrees(r.values[f].second[0], want))
                failures.push_back(fmt::format("{} with A = {:g}, B = {:g}: {} (rule {:g})", forms[f], a, b, r.values[f].second[0], want));
        for (size_t l = 0; l < kGridSize; ++l) {
            const double lane_want = c.rule(va[l], vb[l]);
            const float u = static_cast<float>(l % 16) * (1.0f / 15.0f);
            const float got = r.values[2].second[l], masked = r.values[3].second[l];
            if (!agrees(got, lane_want))
                failures.push_back(fmt::format("varying lane {} with A = {:g}, B = {:g}: {} (rule {:g})", l, va[l], vb[l], got, lane_want));
            if (u > 0.5f && !agrees(masked, lane_want))
                failures.push_back(fmt::format("masked lane {} with A = {:g}, B = {:g}: {} (rule {:g})", l, va[l], vb[l], masked, lane_want));
            if (!(u > 0.5f) && masked != 7.0f) failures.push_back(fmt::format("lane {} outside the mask changed to {}", l, masked));
        }
    }
    return failures;
}

inline std::string first_few(const std::vector<std::string>& failures) {
    std::string s;
    for (size_t k = 0; k < failures.size() && k < 4; ++k) s += "\n  " + failures[k];
    if (failures.size() > 4) s += fmt::format("\n  ... {} in all", failures.size());
    return s;
}

}  // namespace mortar::stability::edges
