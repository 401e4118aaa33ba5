// Checker tests: conversions, result types, overloads, uniform/varying, scopes, functions, shader kinds.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "compiler/builtins.h"
#include "compiler/frontend.h"

namespace mortar {
namespace {

using testing::HasSubstr;

std::unique_ptr<FrontEnd> check(const std::string& text) {
    auto fe = std::make_unique<FrontEnd>();
    fe->run_text("t.sl", text, {});
    return fe;
}

std::vector<Diagnostic> of_severity(const FrontEnd& fe, Severity s) {
    std::vector<Diagnostic> out;
    for (const auto& d : fe.diags.all())
        if (d.severity == s) out.push_back(d);
    return out;
}

// A surface shader with one uniform parameter, Ka, around `body`; the body starts on line 2.
std::string surface(const std::string& body) {
    return "surface t(float Ka = 1) {\n" + body + "\n}\n";
}

std::unique_ptr<FrontEnd> expect_clean(const std::string& text) {
    auto fe = check(text);
    EXPECT_TRUE(fe->diags.all().empty()) << text << "\n" << fe->report();
    return fe;
}

// Expects exactly one error, with each of `words` in its message, and returns it.
Diagnostic expect_error(const std::string& text, std::initializer_list<const char*> words) {
    auto fe = check(text);
    auto errors = of_severity(*fe, Severity::Error);
    EXPECT_EQ(errors.size(), 1u) << text << "\n" << fe->report();
    if (errors.empty()) return Diagnostic{};
    for (const char* w : words) EXPECT_THAT(errors[0].message, HasSubstr(w)) << text;
    return errors[0];
}

void expect_at(const Diagnostic& d, uint32_t line, uint32_t column) {
    EXPECT_EQ(d.loc.line, line) << d.message;
    EXPECT_EQ(d.loc.column, column) << d.message;
}

void expect_at(const Note& n, uint32_t line, uint32_t column) {
    EXPECT_EQ(n.loc.line, line) << n.message;
    EXPECT_EQ(n.loc.column, column) << n.message;
}

// The type of the shader body's last statement, an expression statement.
Type last_expr_type(const FrontEnd& fe) {
    const auto& body = fe.program.shader->body->body;
    if (body.empty() || body.back()->kind != StmtKind::Expr) return Type{};
    return body.back()->expr->type;
}

// The type that `expr`, written as a statement after `setup`, takes in a clean surface shader.
BaseType type_of(const std::string& expr, const std::string& setup = "") {
    auto fe = expect_clean(surface(setup + "\n" + expr + ";"));
    return last_expr_type(*fe).base;
}

// The symbol of the variable declared by the shader body's statement `i`.
const Symbol* declared(const FrontEnd& fe, size_t i) {
    const auto& body = fe.program.shader->body->body;
    if (i >= body.size() || body[i]->kind != StmtKind::Decl) return nullptr;
    return body[i]->decls.at(0).symbol;
}

TEST(Typecheck, ShippedShadersCheckClean) {
    namespace fs = std::filesystem;
    fs::path dir = fs::path(MORTAR_SOURCE_DIR) / "shaders";
    size_t n = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        if (entry.path().extension() != ".sl") continue;
        ++n;
        FrontEnd fe;
        EXPECT_TRUE(fe.run_file(entry.path().string(), {})) << entry.path();
        EXPECT_TRUE(fe.diags.all().empty()) << entry.path() << "\n" << fe.report();
        EXPECT_NE(fe.program.shader, nullptr) << entry.path();
    }
    EXPECT_GT(n, 0u);
}

TEST(Typecheck, FloatPromotes) {
    expect_clean(surface("color c = 1; point p = 2; vector v = 3; normal n = 4; matrix m = 1;\n"
                         "float f = 0.5; c = f; p = f; v = f; n = f; m = f;"));
}

TEST(Typecheck, PointVectorNormalInterconvert) {
    expect_clean(surface("point p = P; vector v = p; normal n = v;\np = n; v = n; n = p; p = v;"));
}

TEST(Typecheck, ColorAndPointDoNotConvert) {
    Diagnostic d = expect_error(surface("color c = 0;\nc = P;"), {"cannot assign 'point' to 'color' variable 'c'"});
    expect_at(d, 3, 3);
    expect_error(surface("point p = 0; p = Cs;"), {"cannot assign 'color' to 'point' variable 'p'"});
    expect_error(surface("color c = N;"), {"'color'", "'c'", "'normal'"});
    expect_error(surface("vector v = Cs;"), {"'vector'", "'v'", "'color'"});
}

TEST(Typecheck, StringsOnlyToStrings) {
    expect_clean(surface("string n = \"a\"; n = \"b\"; string m = n;"));
    expect_error(surface("string n = 1;"), {"'string'", "'n'", "'float'"});
    expect_error(surface("float f = \"a\";"), {"'float'", "'f'", "'string'"});
    expect_error(surface("string n = \"a\"; color c = 0; c = n;"), {"cannot assign 'string' to 'color' variable 'c'"});
    expect_error(surface("string n = \"a\"; n = 1;"), {"cannot assign 'float' to 'string' variable 'n'"});
}

TEST(Typecheck, ArithmeticResultTypes) {
    EXPECT_EQ(type_of("P - P"), BaseType::Vector);
    EXPECT_EQ(type_of("P + v", "vector v = 1;"), BaseType::Point);
    EXPECT_EQ(type_of("v + P", "vector v = 1;"), BaseType::Point);
    EXPECT_EQ(type_of("P - v", "vector v = 1;"), BaseType::Point);
    EXPECT_EQ(type_of("v + v", "vector v = 1;"), BaseType::Vector);
    EXPECT_EQ(type_of("2 * Cs"), BaseType::Color);
    EXPECT_EQ(type_of("Cs * 2"), BaseType::Color);
    EXPECT_EQ(type_of("Cs / 2"), BaseType::Color);
    EXPECT_EQ(type_of("Cs * Os"), BaseType::Color);
    EXPECT_EQ(type_of("P . N"), BaseType::Float);
    EXPECT_EQ(type_of("Cs . Os"), BaseType::Float);
    EXPECT_EQ(type_of("P ^ N"), BaseType::Vector);
    EXPECT_EQ(type_of("s * t + 1"), BaseType::Float);
    EXPECT_EQ(type_of("Cs == Os"), BaseType::Float);
    EXPECT_EQ(type_of("P != P"), BaseType::Float);
}

TEST(Typecheck, PointAndColorDoNotMix) {
    Diagnostic d = expect_error(surface("Cs + P;"), {"'+'", "'color'", "'point'"});
    expect_at(d, 2, 4);
    expect_error(surface("P * Cs;"), {"'*'", "'point'", "'color'"});
    expect_error(surface("Cs == P;"), {"'=='", "'color'", "'point'"});
    expect_error(surface("Cs ^ Os;"), {"'^'", "'color'"});
}

TEST(Typecheck, NoiseResultFollowsContext) {
    auto c = expect_clean(surface("color c = noise(P);"));
    const Expr& ci = *c->program.shader->body->body.at(0)->decls.at(0).init;
    EXPECT_EQ(ci.kind, ExprKind::Call);
    EXPECT_EQ(ci.type.base, BaseType::Color);

    auto f = expect_clean(surface("float f = noise(P);"));
    EXPECT_EQ(f->program.shader->body->body.at(0)->decls.at(0).init->type.base, BaseType::Float);

    auto cast = expect_clean(surface("Ci = color noise(P);"));
    const Expr& assign = *cast->program.shader->body->body.at(0)->expr;
    const Expr& cast_expr = *assign.args.at(1);
    ASSERT_EQ(cast_expr.kind, ExprKind::Cast);
    EXPECT_EQ(cast_expr.type.base, BaseType::Color);
    EXPECT_EQ(cast_expr.args.at(0)->type.base, BaseType::Color);

    auto assigned = expect_clean(surface("Ci = noise(P);"));
    EXPECT_EQ(assigned->program.shader->body->body.at(0)->expr->args.at(1)->type.base, BaseType::Color);

    auto vec = expect_clean(surface("vector v = noise(P);"));
    EXPECT_EQ(vec->program.shader->body->body.at(0)->decls.at(0).init->type.base, BaseType::Vector);

    EXPECT_EQ(type_of("noise(P)"), BaseType::Float);
}

TEST(Typecheck, NoMatchingBuiltinListsCandidates) {
    auto fe = check(surface("sin(\"x\");"));
    auto errors = of_severity(*fe, Severity::Error);
    ASSERT_EQ(errors.size(), 1u) << fe->report();
    EXPECT_THAT(errors[0].message, HasSubstr("no version"));
    EXPECT_THAT(errors[0].message, HasSubstr("'sin'"));
    EXPECT_THAT(errors[0].message, HasSubstr("string"));
    expect_at(errors[0], 2, 1);
    ASSERT_FALSE(errors[0].notes.empty());
    for (const Note& n : errors[0].notes) EXPECT_THAT(n.message, HasSubstr("candidate"));
    EXPECT_THAT(errors[0].notes[0].message, HasSubstr("sin(float)"));
}

TEST(Typecheck, ShaderParametersAreUniform) {
    auto fe = expect_clean("surface t(float Ka = 1; varying float Kv = 1; string map = \"\") { }");
    const auto& params = fe->program.shader->params;
    ASSERT_EQ(params.size(), 3u);
    ASSERT_NE(params[0].symbol, nullptr);
    EXPECT_FALSE(params[0].symbol->varying);
    EXPECT_TRUE(params[1].symbol->varying);
    EXPECT_FALSE(params[2].symbol->varying);
}

TEST(Typecheck, LocalsDefaultToVaryingStringsAreUniform) {
    auto fe = expect_clean(surface("float x = 1;\nuniform float y = 1;\nstring n = \"a\";\ncolor c = 1;"));
    ASSERT_NE(declared(*fe, 0), nullptr);
    EXPECT_TRUE(declared(*fe, 0)->varying);
    EXPECT_FALSE(declared(*fe, 1)->varying);
    EXPECT_FALSE(declared(*fe, 2)->varying);
    EXPECT_TRUE(declared(*fe, 3)->varying);

    // A string comparison is a uniform condition.
    expect_clean(surface("uniform float x = 0; string n = \"a\";\nif (n == \"a\") x = 1;"));
}

TEST(Typecheck, VaryingValueIntoUniform) {
    Diagnostic d = expect_error(surface("uniform float x = s;"), {"uniform", "'x'", "varying"});
    expect_at(d, 2, 19);
    expect_error(surface("uniform float x = 0;\nx = s * 2;"), {"varying", "uniform", "'x'"});
    expect_error(surface("uniform float x = s > 0.5 ? 1 : 0;"), {"uniform", "'x'"});
    expect_clean(surface("uniform float x = Ka * 2;\nuniform float y = sin(x);\nfloat z = x;"));
}

TEST(Typecheck, UniformAssignedUnderVaryingConditionIsAccepted) {
    // PRMan's and BMRT's rule (Aqsis's VM): the assignment runs once whenever any point runs it.
    expect_clean(surface("uniform float x;\nif (s > 0.5) x = 1;"));
    expect_clean(surface("uniform float x;\nif (s > 0.5) ; else x = 2;"));
    expect_clean(surface("uniform float x = 0;\nwhile (x < s) x += 1;"));
    expect_clean(surface("uniform float i, amp = 1;\nfloat fw = s;\n"
                         "for (i = 0; i < 4 && fw < 1; i += 1) { amp *= 0.5; fw *= 2; }"));
    expect_clean(surface("uniform float n = 0;\nilluminance(P) { n += 1; }"));
    expect_clean(surface("uniform float x;\nif (Ka > 0.5) x = 1;"));
    // The value itself must still be uniform.
    Diagnostic d = expect_error(surface("uniform float x;\nif (s > 0.5) x = s;"), {"varying value", "uniform variable 'x'"});
    expect_at(d, 3, 16);
}

TEST(Typecheck, MessagePassingFillsUniformVariables) {
    // The source decides at run time: a uniform parameter fills the variable, a varying one answers 0.
    expect_clean(surface("uniform float k; uniform color c;\nilluminance(P) { lightsource(\"intensity\", k); lightsource(\"lightcolor\", c); }"));
    expect_clean("light l() {\n  uniform float kd = 0; uniform string name = \"\";\n  surface(\"Kd\", kd); surface(\"name\", name);\n"
                 "  solar() Cl = kd;\n}\n");
    expect_clean(surface("uniform float f; uniform float a[2];\noption(\"Format\", a); attribute(\"x\", f);"));
    // The call's result still varies (inside illuminance it is per light and point).
    expect_error(surface("uniform float k, r;\nilluminance(P) { r = lightsource(\"intensity\", k); }"), {"varying value", "'r'"});
}

TEST(Typecheck, RandomGoingIntoAUniformIsUniform) {
    auto call_of = [](const FrontEnd& fe, size_t i) -> std::string {
        const Symbol* s = declared(fe, i);
        const auto& d = fe.program.shader->body->body.at(i)->decls.at(0);
        return s && d.init && d.init->builtin ? d.init->builtin->name : "";
    };
    auto fe = expect_clean(surface("uniform float r = random();\nfloat v = random();\nuniform color c = random();"));
    EXPECT_EQ(call_of(*fe, 0), "__uniformrandom");
    EXPECT_FALSE(fe->program.shader->body->body.at(0)->decls.at(0).init->varying);
    EXPECT_EQ(call_of(*fe, 1), "random");
    EXPECT_EQ(call_of(*fe, 2), "__uniformrandom");
    EXPECT_EQ(type_of("c", "uniform color c = random();"), BaseType::Color);
    expect_clean(surface("uniform float h = 0.5 + 0.5 * random();\nuniform float x;\nx = random();\nx += random();"));
    // A varying operand still makes the value varying.
    expect_error(surface("uniform float r = s + random();"), {"varying value", "'r'"});
}

TEST(Typecheck, BareTripleTakesTheTypeItsContextAsksFor) {
    EXPECT_EQ(type_of("Cs * (1, .8, .2)"), BaseType::Color);
    EXPECT_EQ(type_of("(1, .8, .2) * Cs"), BaseType::Color);
    EXPECT_EQ(type_of("N + (0, 1, 0)"), BaseType::Normal);
    EXPECT_EQ(type_of("mix((1, 0, 0), Cs, 0.5)"), BaseType::Color);
    EXPECT_EQ(type_of("(1, 2, 3)"), BaseType::Point);
    EXPECT_EQ(type_of("Cs == (1, 1, 1)"), BaseType::Float);
    expect_clean(surface("color c = (1, 0, 0) * 0.5;\nc = mix((1, 0, 0), (0, 1, 0), 0.5);\nCi += (0.1, 0.1, 0.1);"));
    expect_clean("color half(color c) { return c * 0.5; }\nsurface t() { Ci = half((1, 1, 0)); }\n");
    // A bare triple beside a point is a point, which a color does not take.
    expect_error(surface("color c = P + (1, 0, 0);"), {"cannot initialize", "'c'"});
}

TEST(Typecheck, ClassicExtensions) {
    EXPECT_EQ(type_of("pow(Cs, 2)"), BaseType::Color);
    EXPECT_EQ(type_of("pow(2, 0.5)"), BaseType::Float);
    expect_error(surface("point p = pow(P, 2);"), {"no version of builtin 'pow'"});
    auto fe = expect_clean(surface("uniform float l = raylevel(), sh = isshadowray();"));
    EXPECT_FALSE(declared(*fe, 0)->varying);
    EXPECT_EQ(type_of("raylevel() + isshadowray()"), BaseType::Float);
    expect_clean(surface("color light = 1; float surface = 0.5f;\nCi = light * surface;"));
}

TEST(Typecheck, UndeclaredVariableSuggestion) {
    auto fe = check("surface t() {\n  float width = 1;\n  Ci = widht;\n}\n");
    auto errors = of_severity(*fe, Severity::Error);
    ASSERT_EQ(errors.size(), 1u) << fe->report();
    EXPECT_THAT(errors[0].message, HasSubstr("undeclared variable 'widht'"));
    EXPECT_THAT(errors[0].message, HasSubstr("did you mean 'width'"));
    expect_at(errors[0], 3, 8);
    ASSERT_EQ(errors[0].notes.size(), 1u);
    expect_at(errors[0].notes[0], 2, 9);

    Diagnostic none = expect_error(surface("Ci = zzzqqq;"), {"undeclared variable 'zzzqqq'"});
    EXPECT_THAT(none.message, testing::Not(HasSubstr("did you mean")));
}

TEST(Typecheck, UnknownFunctionSuggestion) {
    Diagnostic d = expect_error(surface("float x = sine(s);"), {"unknown function 'sine'", "did you mean 'sin'"});
    expect_at(d, 2, 11);
}

TEST(Typecheck, UseBeforeAssignmentWarns) {
    auto fe = check(surface("float x;\nCi = x;"));
    EXPECT_EQ(fe->diags.error_count(), 0u) << fe->report();
    auto warnings = of_severity(*fe, Severity::Warning);
    ASSERT_EQ(warnings.size(), 1u) << fe->report();
    EXPECT_THAT(warnings[0].message, HasSubstr("'x'"));
    EXPECT_THAT(warnings[0].message, HasSubstr("before it is assigned"));
    expect_at(warnings[0], 3, 6);

    expect_clean(surface("float x;\nx = 1;\nCi = x;"));
}

TEST(Typecheck, RedefinitionAndShadowing) {
    auto fe = check("surface t() {\n  float x = 1;\n  float x = 2;\n}\n");
    auto errors = of_severity(*fe, Severity::Error);
    ASSERT_EQ(errors.size(), 1u) << fe->report();
    EXPECT_THAT(errors[0].message, HasSubstr("redefinition of 'x'"));
    expect_at(errors[0], 3, 9);
    ASSERT_EQ(errors[0].notes.size(), 1u);
    expect_at(errors[0].notes[0], 2, 9);

    expect_error(surface("float x = 1, x = 2;"), {"redefinition of 'x'"});
    expect_error("float f(float a) { float a = 1; return a; }\nsurface t() { Ci = f(1); }", {"redefinition of 'a'"});
    expect_error(surface("float Ka = 2;"), {"redefinition of 'Ka'"});
    expect_clean(surface("float x = 1;\n{ float x = 2; Ci = x; }\nif (x > 0) { color x = 1; Ci = x; }\nOi = x;"));
}

TEST(Typecheck, FunctionMustReturn) {
    std::string text = "float f(float a) {\n  if (a > 0) return 1;\n}\nsurface t() { Ci = f(s); }\n";
    Diagnostic d = expect_error(text, {"'f'", "without returning"});
    // The error points at the closing brace, 3:1, as clang's -Wreturn-type does.
    expect_at(d, 3, 1);
    expect_clean("float f(float a) {\n  if (a > 0) return 1; else return 2;\n}\nsurface t() { Ci = f(s); }\n");
    expect_clean("float f(float a) {\n  if (a > 0) return 1;\n  return 0;\n}\nsurface t() { Ci = f(s); }\n");
}

TEST(Typecheck, VoidFunctionReturnsNoValue) {
    expect_error("void g() { return 1; }\nsurface t() { g(); }", {"void", "'g'", "return"});
    expect_clean("void g() { return; }\nsurface t() { g(); }");
}

TEST(Typecheck, RecursionIsAnError) {
    Diagnostic d = expect_error("float f(float a) {\n  return f(a);\n}\nsurface t() { Ci = f(1); }", {"'f'", "recurse"});
    expect_at(d, 2, 10);
    expect_error("surface t() { float g(float a) { return g(a); } Ci = g(1); }", {"'g'", "recurse"});
}

TEST(Typecheck, FunctionsAreVisibleAfterTheirDefinition) {
    Diagnostic d = expect_error("surface t() {\n  Ci = g(1);\n}\nfloat g(float a) { return a; }\n", {"unknown function 'g'"});
    expect_at(d, 2, 8);
    expect_error("float f() { return g(); }\nfloat g() { return 1; }\nsurface t() { Ci = f(); }",
                 {"unknown function 'g'"});
    expect_clean("float g(float a) { return a; }\nsurface t() { Ci = g(1); }");
}

TEST(Typecheck, OutputFormals) {
    std::string g = "void g(output float a) { a = 1; }\n";
    Diagnostic d = expect_error(g + "surface t() { g(1); }", {"output", "variable"});
    expect_at(d, 2, 17);
    expect_error(g + "surface t() { g(s + 1); }", {"output"});
    expect_clean(g + "surface t() { float x = 0; g(x); Ci = x; }");
    expect_error("float f(float a) { a = 1; return a; }\nsurface t() { Ci = f(1); }",
                 {"'a'", "not declared 'output'"});
}

TEST(Typecheck, NestedFunctionNeedsExtern) {
    Diagnostic d = expect_error("surface t() {\n  float x = 1;\n  float g() { return x; }\n  Ci = g();\n}\n",
                                {"'x'", "extern"});
    expect_at(d, 3, 22);
    expect_error("surface t() { float x = 1; void g() { x = 2; } g(); }", {"'x'", "extern"});
    expect_error("surface t(float Ka = 1) { float g() { return Ka; } Ci = g(); }", {"'Ka'", "extern"});
    expect_clean("surface t() {\n  float x = 1;\n  float g() { extern float x; return x; }\n  Ci = g();\n}\n");
    expect_clean("surface t() {\n  float x = 1;\n  void g() { extern float x; x = 2; }\n  g();\n  Ci = x;\n}\n");
    expect_clean("surface t() {\n  float g(float a) { return a * 2; }\n  Ci = g(s);\n}\n");
}

TEST(Typecheck, IlluminanceOnlyInSurfaces) {
    expect_error("light l() { illuminance(P) { } }", {"'illuminance'", "surface"});
    expect_error("displacement d() { illuminance(P) { } }", {"'illuminance'", "surface"});
    expect_clean("surface t() { illuminance(P, N, 1.5) { Ci += Cl * (normalize(L) . N); } }");
    expect_clean("surface t() { illuminance(\"skin\", P) { Ci += Cl; } }");
}

TEST(Typecheck, IlluminateAndSolarOnlyInLights) {
    expect_error("surface t() { illuminate(P) { } }", {"'illuminate'", "light"});
    expect_error("surface t() { solar() { } }", {"'solar'", "light"});
    expect_clean("light l() { illuminate(P) { Cl = 1; } }");
    expect_clean("light l() { solar(vector (0,0,1), 0) { Cl = 1; } }");
}

TEST(Typecheck, LightVariablesOnlyInsideIlluminance) {
    Diagnostic d = expect_error(surface("Ci = Cl;"), {"'Cl'", "illuminance"});
    expect_at(d, 2, 6);
    expect_error(surface("vector l = L;"), {"'L'", "illuminance"});
    expect_clean(surface("illuminance(P) { vector l = L; Ci += Cl; }"));
}

TEST(Typecheck, GlobalsFollowTheShaderKind) {
    Diagnostic d = expect_error("light l() {\n  Ci = 1;\n}\n", {"'Ci'", "not available", "light"});
    expect_at(d, 2, 3);
    expect_error(surface("s = 1;"), {"'s'", "read-only"});
    expect_error(surface("Cs = 1;"), {"'Cs'", "read-only"});
    expect_error("displacement d() { Ci = 1; }", {"'Ci'", "not available"});
    expect_clean("displacement d() { P += N * 0.1; N = calculatenormal(P); }");
}

TEST(Typecheck, BreakAndContinue) {
    expect_error(surface("break;"), {"'break'", "outside"});
    expect_error(surface("continue;"), {"'continue'", "outside"});
    expect_error(surface("while (1) { while (1) { break 3; } }"), {"break 3"});
    expect_error(surface("for (;;) { continue 2; }"), {"continue 2"});
    expect_clean(surface("while (1) { while (1) { break 2; } }"));
    expect_clean(surface("for (;;) { if (s > 0.5) continue; break; }"));
}

TEST(Typecheck, ShaderParametersNeedDefaults) {
    Diagnostic d = expect_error("surface t(float Ka) { }", {"'Ka'", "default"});
    expect_at(d, 1, 17);
    expect_clean("surface t(float Ka = 1; color c = 0) { }");
}

TEST(Typecheck, PrintfArguments) {
    expect_clean(surface("printf(\"%f %c\\n\", 1, Cs);"));
    expect_clean(surface("printf(\"%p %s %m %%\\n\", P, \"x\", matrix 1);"));
    expect_error(surface("printf(\"%f\\n\", Cs);"), {"'%f'", "float", "'color'"});
    expect_error(surface("printf(\"%c\\n\", 1);"), {"'%c'", "color", "'float'"});
    expect_error(surface("printf(\"%f %f\\n\", 1);"), {"more conversions"});
}

}  // namespace
}  // namespace mortar
