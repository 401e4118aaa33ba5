// Arithmetic at the edges (docs/language.md): each rule of its table, and its IEEE rule for + - *,
// on the grid runner in four forms: a literal expression (which the compiler folds), a uniform one,
// a varying one, and a varying one under a mask that only some lanes take. The expected values
// are the documented rule evaluated here (in double, or in float for IEEE arithmetic), never the
// VM's own output.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "tests/stability/edges.h"

using namespace mortar;
using namespace mortar::stability;
using namespace mortar::stability::edges;

TEST(ArithmeticEdges, EveryDocumentedRuleHoldsLiteralUniformVaryingAndMasked) {
    int inputs = 0;
    for (const Case& c : cases()) {
        if (c.known_bug) continue;
        const std::vector<std::string> failures = run_case(c);
        EXPECT_TRUE(failures.empty()) << c.name << ": " << c.expr << first_few(failures);
        inputs += static_cast<int>(c.inputs.size());
    }
    RecordProperty("inputs", inputs);
}

TEST(ArithmeticEdges, KnownBugsInFoldingLiterals) {
    // The cases whose rule does not hold today, each with the reason (none at the moment: the
    // constant pool's -0.0 and NaN bugs are fixed, and those cases run in the test above).
    std::string report;
    for (const Case& c : cases()) {
        if (!c.known_bug) continue;
        const std::vector<std::string> failures = run_case(c);
        if (!failures.empty()) report += fmt::format("\n{} ({}): {}{}", c.name, c.expr, c.known_bug, first_few(failures));
    }
    if (!report.empty()) GTEST_SKIP() << "known bugs:" << report;
}

TEST(ArithmeticEdges, TheLargestFloatIsAValidLiteral) {
    // 3.40282347e+38 is how <float.h> writes FLT_MAX (nine digits, enough to round-trip any
    // float): as a decimal it is a little above FLT_MAX, but it rounds to FLT_MAX, not to
    // infinity. Only a literal at or beyond FLT_MAX + half an ulp (2^128 - 2^103, about
    // 3.40282357e+38) is too large for a float.
    bc::Program prog;
    std::string err;
    EXPECT_TRUE(compile_text("exact.sl", "surface exact() { Ci = 3.4028234663852886e+38; }", prog, err)) << err;
    EXPECT_FALSE(compile_text("over.sl", "surface over() { Ci = 3.40282357e+38; }", prog, err));
    EXPECT_TRUE(compile_text("flt_max.sl", "surface flt_max() { Ci = 3.40282347e+38; }", prog, err)) << err;
    EXPECT_FALSE(compile_text("neg_over.sl", "surface neg_over() { Ci = -3.40282357e+38; }", prog, err));
}
