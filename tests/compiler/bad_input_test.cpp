// Hostile and malformed input: every case ends in diagnostics and exit status 1, never a crash,
// a hang or unbounded memory. Front-end cases run in-process; exit statuses through slc itself.
#include <random>

#include <gtest/gtest.h>

#include "compiler/frontend.h"
#include "tests/test_util.h"

using namespace mortar;

namespace {

struct Result {
    bool ok;
    size_t errors;
    std::string report;
};

Result check(const std::string& text) {
    FrontEnd fe;
    bool ok = fe.run_text("bad.sl", text, {});
    return {ok, fe.diags.error_count(), fe.report()};
}

bool mentions(const Result& r, const std::string& what) { return r.report.find(what) != std::string::npos; }

using test::TempDir;

// Runs slc with `args`; returns its exit status and what it wrote to stderr.
int run_slc(const std::string& args, std::string* err = nullptr) {
    return test::run(std::string(MORTAR_SLC) + " " + args, nullptr, err);
}

}  // namespace

TEST(BadInput, UnterminatedCommentAndString) {
    Result a = check("surface s() { /* never closed");
    EXPECT_FALSE(a.ok);
    EXPECT_TRUE(mentions(a, "bad.sl:1:15: error: unterminated '/*' comment"));
    Result b = check("surface s() { printf(\"abc); }\n");
    EXPECT_FALSE(b.ok);
    EXPECT_TRUE(mentions(b, "bad.sl:1:22: error: missing terminating '\"' character"));
}

TEST(BadInput, BinaryGarbageIsBoundedAndDoesNotCrash) {
    std::mt19937 rng(12345);
    for (int round = 0; round < 20; ++round) {
        std::string text(4096, '\0');
        for (char& c : text) c = static_cast<char>(rng() & 0xFF);
        Result r = check(text);
        EXPECT_FALSE(r.ok);
        EXPECT_LE(r.errors, Diagnostics::kMaxErrors);
    }
}

TEST(BadInput, InvalidUtf8InsideAShader) {
    Result r = check("surface s() { Ci = \xFF\xFE; }");
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(mentions(r, "invalid byte 0xFF"));
}

TEST(BadInput, UnbalancedBraces) {
    Result open = check("surface s() { if (1 > 0) { Ci = 1; }\n");
    EXPECT_FALSE(open.ok);
    EXPECT_TRUE(mentions(open, "end of file"));
    Result close = check("surface s() { Ci = 1; } }\n");
    EXPECT_FALSE(close.ok);
    EXPECT_EQ(close.errors, 1u);
}

TEST(BadInput, AMegabyteLineCompiles) {
    std::string body;
    while (body.size() < (1u << 20)) body += "x = x + 1; ";
    Result r = check("surface s() { float x = 0; " + body + "Ci = x; }");
    EXPECT_TRUE(r.ok) << r.report.substr(0, 500);
}

TEST(BadInput, AMegabyteExpressionHitsTheDepthLimit) {
    std::string chain = "1";
    while (chain.size() < (1u << 20)) chain += "+1";
    Result r = check("surface s() { float x = " + chain + "; }");
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.errors, 1u);
    EXPECT_TRUE(mentions(r, "nested more than 500 deep"));
}

TEST(BadInput, HundredThousandNestedParenthesesAndBlocks) {
    std::string parens = "surface s() { Ci = " + std::string(100000, '(') + "1" + std::string(100000, ')') + "; }";
    Result a = check(parens);
    EXPECT_FALSE(a.ok);
    EXPECT_EQ(a.errors, 1u);
    EXPECT_TRUE(mentions(a, "brackets nested more than 256 deep"));
    std::string blocks = "surface s() " + std::string(100000, '{') + std::string(100000, '}');
    Result b = check(blocks);
    EXPECT_FALSE(b.ok);
    EXPECT_EQ(b.errors, 1u);
    std::string ifs = "surface s() { ";
    for (int i = 0; i < 100000; ++i) ifs += "if (1 > 0) ";
    Result c = check(ifs + "Ci = 1; }");
    EXPECT_FALSE(c.ok);
    EXPECT_EQ(c.errors, 1u);
}

TEST(BadInput, IncludeCyclesAndMissingFiles) {
    TempDir dir;
    dir.write("a.h", "#include \"b.h\"\n");
    dir.write("b.h", "#include \"a.h\"\n");
    std::string main = dir.write("main.sl", "#include \"a.h\"\nsurface s() {}\n");
    FrontEnd fe;
    EXPECT_FALSE(fe.run_file(main, {}));
    EXPECT_NE(fe.report().find("#include cycle"), std::string::npos) << fe.report();
    std::string missing = dir.write("missing.sl", "#include \"nowhere.h\"\nsurface s() {}\n");
    FrontEnd fe2;
    EXPECT_FALSE(fe2.run_file(missing, {}));
    EXPECT_NE(fe2.report().find("missing.sl:1:10: error: 'nowhere.h' file not found"), std::string::npos)
        << fe2.report();
}

TEST(BadInput, RecursiveMacrosTerminate) {
    Result self = check("surface s() { float z = 0;\n#define z z + 1\nCi = z; }");
    EXPECT_TRUE(self.ok) << self.report;  // `z` expands once to `z + 1`, as C specifies
    Result mutual = check("#define A B\n#define B A\nsurface s() { Ci = A; }");
    EXPECT_FALSE(mutual.ok);
    EXPECT_TRUE(mentions(mutual, "undeclared variable 'A'"));
    std::string bomb;
    for (int i = 1; i <= 40; ++i) bomb += "#define M" + std::to_string(i) + " M" + std::to_string(i - 1) + " M" + std::to_string(i - 1) + "\n";
    Result blowup = check(bomb + "surface s() { Ci = M40; }");
    EXPECT_FALSE(blowup.ok);
    EXPECT_TRUE(mentions(blowup, "macro expansion produced more than"));
}

TEST(BadInput, Redefinitions) {
    Result macro = check("#define W 1\n#define W 2\nsurface s() {}");
    EXPECT_FALSE(macro.ok);
    EXPECT_TRUE(mentions(macro, "bad.sl:2:9: error: 'W' macro redefined"));
    EXPECT_TRUE(mentions(macro, "bad.sl:1:9: note: previous definition is here"));
    Result var = check("surface s() { float a; color a; }");
    EXPECT_FALSE(var.ok);
    EXPECT_TRUE(mentions(var, "bad.sl:1:30: error: redefinition of 'a'"));
    Result shader = check("surface s() {}\nsurface t() {}");
    EXPECT_FALSE(shader.ok);
    EXPECT_TRUE(mentions(shader, "only one shader"));
}

TEST(BadInput, WrongArgumentCounts) {
    Result macro = check("#define F(a, b) a + b\nsurface s() { Ci = F(1); }");
    EXPECT_FALSE(macro.ok);
    EXPECT_TRUE(mentions(macro, "macro 'F' requires 2 arguments, but only 1 given"));
    Result builtin = check("surface s() { Ci = mix(1, 2); }");
    EXPECT_FALSE(builtin.ok);
    EXPECT_TRUE(mentions(builtin, "no version of builtin 'mix' takes (float, float)"));
    Result user = check("float f(float a) { return a; }\nsurface s() { Ci = f(1, 2); }");
    EXPECT_FALSE(user.ok);
    EXPECT_TRUE(mentions(user, "no version of 'f' takes (float, float)"));
}

TEST(BadInput, EveryKindOfTypeErrorIsReportedOnce) {
    struct Case {
        const char* body;
        const char* message;
    } cases[] = {
        {"color c = P;", "cannot initialize 'color' variable 'c' with a value of type 'point'"},
        {"string x = 1;", "cannot initialize 'string' variable 'x' with a value of type 'float'"},
        {"float x = Cs;", "cannot initialize 'float' variable 'x' with a value of type 'color'"},
        {"Ci = Cs + P;", "cannot apply '+' to 'color' and 'point'"},
        {"float x = P < N;", "cannot apply '<' to 'point' and 'normal'"},
        {"float a[3]; a = 1;", "cannot assign 'float' to 'float[3]' variable 'a'"},
        {"float x = s[0];", "cannot index a value of type 'float'"},
        {"if (Cs) Ci = 1;", "must be a float or a comparison, not 'color'"},
        {"uniform float x = s;", "cannot initialize uniform variable 'x' with a varying value"},
        {"uniform float x = 0; if (s > 0) x = s;", "cannot assign a varying value to uniform variable 'x'"},
        {"s = 1;", "cannot assign to 's': it is read-only in a surface shader"},
        {"float x = sqrt(\"a\");", "no version of builtin 'sqrt' takes (string)"},
        {"Ci = foo(1);", "unknown function 'foo'"},
        {"Ci = color \"lab\" (1, 0, 0);", "unknown color space 'lab'"},
        {"Ci = (1, 2);", "a tuple has 3 components (a triple) or 16 (a matrix), not 2"},
        {"break;", "'break' outside a loop"},
        {"return 1;", "a shader's 'return' cannot return a value"},
        {"Ci = Cl;", "'Cl' is only available inside an 'illuminance' statement"},
        {"void x;", "variable 'x' declared 'void'"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.body);
        Result r = check(std::string("surface sh() {\n") + c.body + "\n}\n");
        EXPECT_FALSE(r.ok);
        EXPECT_EQ(r.errors, 1u) << r.report;
        EXPECT_TRUE(mentions(r, c.message)) << r.report;
    }
}

TEST(BadInput, SlcExitStatuses) {
    TempDir dir;
    std::string good = dir.write("good.sl", "surface s() { Ci = Cs; }\n");
    std::string bad = dir.write("bad.sl", "surface s() { Ci = ; }\n");
    std::string err;
    EXPECT_EQ(run_slc("--check " + good, &err), 0) << err;
    EXPECT_EQ(err, "");
    EXPECT_EQ(run_slc("--check " + bad, &err), 1);
    EXPECT_NE(err.find("bad.sl:1:20: error:"), std::string::npos) << err;
    EXPECT_NE(err.find("1 error generated."), std::string::npos) << err;
    EXPECT_EQ(run_slc("--check " + (dir.path / "absent.sl").string(), &err), 1);
    EXPECT_NE(err.find("no such file or directory"), std::string::npos) << err;
    EXPECT_EQ(run_slc("--check " + dir.path.string(), &err), 1);
    EXPECT_NE(err.find("is a directory"), std::string::npos) << err;
    EXPECT_EQ(run_slc("--no-such-flag " + good, &err), 2);
    EXPECT_EQ(run_slc("", &err), 2);
    EXPECT_EQ(run_slc("--help", &err), 0);
    EXPECT_EQ(run_slc("--check -D 1bad " + good, &err), 1);
    EXPECT_NE(err.find("macro name must be an identifier"), std::string::npos) << err;
}
