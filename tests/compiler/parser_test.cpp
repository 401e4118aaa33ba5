// Parser tests: tree shapes (precedence, casts, declarations, statements, shader dialect) and syntax errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "compiler/parse.h"
#include "compiler/preprocess.h"

namespace mortar {
namespace {

using testing::HasSubstr;

// A parse only (no checker), so the trees need not be well typed.
struct Parsed {
    SourceManager sources;
    Diagnostics diags;
    std::vector<Token> tokens;
    Program program;

    std::string report() const { return diags.render(sources); }
    const Stmt& body() const { return *program.shader->body; }
    const Stmt& stmt(size_t i) const { return *body().body.at(i); }
};

std::unique_ptr<Parsed> parse(const std::string& text) {
    auto p = std::make_unique<Parsed>();
    preprocess_text("t.sl", text, {}, p->sources, p->diags, p->tokens);
    ParseContext ctx(p->tokens, p->sources, p->diags);
    parse_program(ctx);
    p->program = std::move(ctx.program);
    return p;
}

// Parses and expects no diagnostics and a shader.
std::unique_ptr<Parsed> parse_clean(const std::string& text) {
    auto p = parse(text);
    EXPECT_TRUE(p->diags.all().empty()) << text << "\n" << p->report();
    EXPECT_NE(p->program.shader, nullptr) << text;
    return p;
}

// An expression tree as an S-expression: `(+ a (* b c))`, `(cast point "shader" (tuple 1 2 3))`.
void print(const Expr& e, std::ostream& out) {
    auto children = [&](size_t from) {
        for (size_t i = from; i < e.args.size(); ++i) {
            out << ' ';
            print(*e.args[i], out);
        }
        out << ')';
    };
    switch (e.kind) {
    case ExprKind::Number: out << e.number; return;
    case ExprKind::String: out << '"' << e.name << '"'; return;
    case ExprKind::Ident: out << e.name; return;
    case ExprKind::Index: out << "([]"; children(0); return;
    case ExprKind::Call: out << "(call " << e.name; children(0); return;
    case ExprKind::Cast:
        out << "(cast " << base_type_name(e.cast_type);
        if (e.space) out << " \"" << e.space->name << '"';
        children(0);
        return;
    case ExprKind::Tuple: out << "(tuple"; children(0); return;
    case ExprKind::Unary:
    case ExprKind::Binary:
    case ExprKind::Assign: out << '(' << tok_kind_name(e.op); children(0); return;
    case ExprKind::Postfix: out << "(post" << tok_kind_name(e.op); children(0); return;
    case ExprKind::Ternary: out << "(?"; children(0); return;
    }
}

std::string tree(const Expr& e) {
    std::ostringstream out;
    print(e, out);
    return out.str();
}

// The tree of `text` written as an expression statement in a shader body.
std::string expr_tree(const std::string& text) {
    auto p = parse("surface s() { " + text + "; }");
    if (!p->diags.all().empty()) return "<" + p->report() + ">";
    const Stmt& s = p->stmt(0);
    if (s.kind != StmtKind::Expr || p->body().body.size() != 1) return "<not one expression statement>";
    return tree(*s.expr);
}

// A shader whose body is `body`, for statement shapes.
std::unique_ptr<Parsed> parse_body(const std::string& body) {
    return parse_clean("surface s() {\n" + body + "\n}\n");
}

void expect_at(const Diagnostic& d, uint32_t line, uint32_t column) {
    EXPECT_EQ(d.loc.line, line) << d.message;
    EXPECT_EQ(d.loc.column, column) << d.message;
}

TEST(Parser, BinaryPrecedence) {
    EXPECT_EQ(expr_tree("a + b * c"), "(+ a (* b c))");
    EXPECT_EQ(expr_tree("a * b + c"), "(+ (* a b) c)");
    EXPECT_EQ(expr_tree("a . b * c"), "(* (. a b) c)");
    EXPECT_EQ(expr_tree("a * b . c"), "(* a (. b c))");
    EXPECT_EQ(expr_tree("a / b . c"), "(/ a (. b c))");
    EXPECT_EQ(expr_tree("a ^ b + c"), "(+ (^ a b) c)");
    EXPECT_EQ(expr_tree("a - b ^ c"), "(- a (^ b c))");
    EXPECT_EQ(expr_tree("a * b ^ c"), "(^ (* a b) c)");
    EXPECT_EQ(expr_tree("a ^ b / c"), "(^ a (/ b c))");
    EXPECT_EQ(expr_tree("a < b + c"), "(< a (+ b c))");
    EXPECT_EQ(expr_tree("a >= b ^ c"), "(>= a (^ b c))");
    EXPECT_EQ(expr_tree("a == b < c"), "(== a (< b c))");
    EXPECT_EQ(expr_tree("a != b <= c"), "(!= a (<= b c))");
    EXPECT_EQ(expr_tree("a && b == c"), "(&& a (== b c))");
    EXPECT_EQ(expr_tree("a || b && c"), "(|| a (&& b c))");
    EXPECT_EQ(expr_tree("a && b || c"), "(|| (&& a b) c)");
    EXPECT_EQ(expr_tree("a || b ? c : d"), "(? (|| a b) c d)");
    EXPECT_EQ(expr_tree("x = a ? b : c"), "(= x (? a b c))");
    EXPECT_EQ(expr_tree("x += a + b"), "(+= x (+ a b))");
    EXPECT_EQ(expr_tree("(a + b) * c"), "(* (+ a b) c)");
}

TEST(Parser, FloatSuffixKeepsTheValue) {
    EXPECT_EQ(expr_tree("x = 1.5f + 0.25F"), "(= x (+ 1.5 0.25))");
    EXPECT_EQ(expr_tree("x = 2.f * 1e1f"), "(= x (* 2 10))");
}

TEST(Parser, ShaderKindWordsAreNamesOutsideAShaderHead) {
    // Classic shaders name variables `light` and `surface`: a kind word starts a shader only
    // before a name and its '(' (or at the top level, not after a type).
    auto p = parse_clean("float light(float x) { return x; }\n"
                         "surface s() {\n  color light = 1;\n  float surface = 2, volume, imager;\n"
                         "  float displacement = light(surface);\n}\n");
    EXPECT_EQ(p->program.shader->kind, ShaderKind::Surface);
    EXPECT_EQ(p->program.functions.size(), 2u);
    EXPECT_EQ(p->stmt(0).decls.at(0).name, "light");
    EXPECT_EQ(p->stmt(1).decls.at(0).name, "surface");
    EXPECT_EQ(tree(*p->stmt(2).decls.at(0).init), "(call light surface)");

    auto l = parse_clean("light l(float surface = 1) {\n  float kd;\n  surface(\"Kd\", kd);\n}\n");
    EXPECT_EQ(l->program.shader->kind, ShaderKind::Light);
    EXPECT_EQ(tree(*l->stmt(1).expr), "(call surface \"Kd\" kd)");

    for (const char* kind : {"displacement d() {}", "volume v() {}", "imager i() {}"})
        EXPECT_NE(parse_clean(kind)->program.shader, nullptr) << kind;
}

TEST(Parser, UnaryBindsTighterThanDot) {
    EXPECT_EQ(expr_tree("-a . b"), "(. (- a) b)");
    EXPECT_EQ(expr_tree("-a * b"), "(* (- a) b)");
    EXPECT_EQ(expr_tree("a - -b"), "(- a (- b))");
    EXPECT_EQ(expr_tree("!a && b"), "(&& (! a) b)");
    EXPECT_EQ(expr_tree("!a == b"), "(== (! a) b)");
    EXPECT_EQ(expr_tree("c = color a * b"), "(= c (* (cast color a) b))");
    EXPECT_EQ(expr_tree("f = float a . b"), "(= f (. (cast float a) b))");
    EXPECT_EQ(expr_tree("-a[1]"), "(- ([] a 1))");
    EXPECT_EQ(expr_tree("c = color a[1]"), "(= c (cast color ([] a 1)))");
}

TEST(Parser, Associativity) {
    EXPECT_EQ(expr_tree("a - b - c"), "(- (- a b) c)");
    EXPECT_EQ(expr_tree("a / b * c"), "(* (/ a b) c)");
    EXPECT_EQ(expr_tree("a ^ b ^ c"), "(^ (^ a b) c)");
    EXPECT_EQ(expr_tree("a . b . c"), "(. (. a b) c)");
    EXPECT_EQ(expr_tree("a < b < c"), "(< (< a b) c)");
    EXPECT_EQ(expr_tree("a ? b : c ? d : e"), "(? a b (? c d e))");
    EXPECT_EQ(expr_tree("a ? b ? c : d : e"), "(? a (? b c d) e)");
    EXPECT_EQ(expr_tree("a = b = c"), "(= a (= b c))");
    EXPECT_EQ(expr_tree("a += b -= c"), "(+= a (-= b c))");
    EXPECT_EQ(expr_tree("a *= b /= c"), "(*= a (/= b c))");
}

TEST(Parser, Typecasts) {
    EXPECT_EQ(expr_tree("c = color noise(P)"), "(= c (cast color (call noise P)))");
    EXPECT_EQ(expr_tree("p = point \"shader\" (1,2,3)"), "(= p (cast point \"shader\" (tuple 1 2 3)))");
    EXPECT_EQ(expr_tree("c = color \"hsv\" (h, s, v)"), "(= c (cast color \"hsv\" (tuple h s v)))");
    EXPECT_EQ(expr_tree("v = vector \"world\" N"), "(= v (cast vector \"world\" N))");
    EXPECT_EQ(expr_tree("m = matrix \"shader\" 1"), "(= m (cast matrix \"shader\" 1))");
    EXPECT_EQ(expr_tree("c = color (1, 0.5, 0)"), "(= c (cast color (tuple 1 0.5 0)))");
    EXPECT_EQ(expr_tree("f = float (a)"), "(= f (cast float a))");
    EXPECT_EQ(expr_tree("c = color \"rgb\" (1, 0, 0) * Cs"), "(= c (* (cast color \"rgb\" (tuple 1 0 0)) Cs))");
    EXPECT_EQ(expr_tree("p = point \"shader\" -x"), "(= p (cast point \"shader\" (- x)))");
}

TEST(Parser, Tuples) {
    EXPECT_EQ(expr_tree("p = (1,2,3)"), "(= p (tuple 1 2 3))");
    EXPECT_EQ(expr_tree("p = (a + 1, -b, c * 2)"), "(= p (tuple (+ a 1) (- b) (* c 2)))");
    EXPECT_EQ(expr_tree("p = (a)"), "(= p a)");
    EXPECT_EQ(expr_tree("m = (1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1)"),
              "(= m (tuple 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1))");
}

TEST(Parser, CallsIndexingAndPostfix) {
    EXPECT_EQ(expr_tree("Ci = texture(\"name\"[1], s, t)"), "(= Ci (call texture ([] \"name\" 1) s t))");
    EXPECT_EQ(expr_tree("x = a[i + 1] * 2"), "(= x (* ([] a (+ i 1)) 2))");
    EXPECT_EQ(expr_tree("f(g(), h(1, 2))"), "(call f (call g) (call h 1 2))");
    EXPECT_EQ(expr_tree("i++"), "(post++ i)");
    EXPECT_EQ(expr_tree("--i"), "(-- i)");
}

TEST(Parser, Declarations) {
    auto p = parse_body("float x = 1, y;\nuniform color c = 1;\nvarying point q;\nfloat z;");
    ASSERT_EQ(p->body().body.size(), 4u);

    const Stmt& two = p->stmt(0);
    ASSERT_EQ(two.kind, StmtKind::Decl);
    ASSERT_EQ(two.decls.size(), 2u);
    EXPECT_EQ(two.decls[0].name, "x");
    EXPECT_EQ(two.decls[0].spec.base, BaseType::Float);
    ASSERT_NE(two.decls[0].init, nullptr);
    EXPECT_EQ(tree(*two.decls[0].init), "1");
    EXPECT_EQ(two.decls[1].name, "y");
    EXPECT_EQ(two.decls[1].spec.base, BaseType::Float);
    EXPECT_EQ(two.decls[1].init, nullptr);

    const Stmt& c = p->stmt(1);
    ASSERT_EQ(c.kind, StmtKind::Decl);
    EXPECT_EQ(c.decls.at(0).spec.base, BaseType::Color);
    EXPECT_EQ(c.decls.at(0).spec.detail, Detail::Uniform);
    EXPECT_EQ(p->stmt(2).decls.at(0).spec.detail, Detail::Varying);
    EXPECT_EQ(p->stmt(2).decls.at(0).spec.base, BaseType::Point);

    // At the start of a statement `float z` declares; it is not a cast of `z`.
    const Stmt& z = p->stmt(3);
    EXPECT_EQ(z.kind, StmtKind::Decl);
    ASSERT_EQ(z.decls.size(), 1u);
    EXPECT_EQ(z.decls[0].name, "z");
}

TEST(Parser, Arrays) {
    auto p = parse_body("float a[3] = {1, 2, 3};\ncolor b[2];\nfloat c[] = {4, 5};");
    const VarDecl& a = p->stmt(0).decls.at(0);
    ASSERT_NE(a.array_len_expr, nullptr);
    EXPECT_EQ(tree(*a.array_len_expr), "3");
    EXPECT_TRUE(a.has_list_init);
    ASSERT_EQ(a.list_init.size(), 3u);
    EXPECT_EQ(tree(*a.list_init[2]), "3");

    const VarDecl& b = p->stmt(1).decls.at(0);
    EXPECT_EQ(b.spec.base, BaseType::Color);
    ASSERT_NE(b.array_len_expr, nullptr);
    EXPECT_EQ(tree(*b.array_len_expr), "2");
    EXPECT_FALSE(b.has_list_init);

    const VarDecl& c = p->stmt(2).decls.at(0);
    EXPECT_EQ(c.array_len, -1);
    EXPECT_EQ(c.list_init.size(), 2u);

    auto f = parse_clean("float sum(float v[]) { return v[0]; }\nsurface s() {}");
    ASSERT_EQ(f->program.functions.size(), 2u);
    EXPECT_EQ(f->program.functions[0]->params.at(0).array_len, -1);
}

TEST(Parser, Comments) {
    auto p = parse_clean("// a line comment\nsurface s() { /* a block\n comment */ x = 1; // trailing\n}\n");
    ASSERT_EQ(p->body().body.size(), 1u);
    EXPECT_EQ(tree(*p->stmt(0).expr), "(= x 1)");
}

TEST(Parser, ShaderParameterLists) {
    auto one = parse_clean("surface s(float Ka = 1;) {}");
    ASSERT_EQ(one->program.shader->params.size(), 1u);
    EXPECT_EQ(one->program.shader->params[0].name, "Ka");

    auto brick = parse_clean("surface brick(uniform float Ka = 1;    uniform float Kd = 1;\n"
                             "  uniform color Cbrick = color (0.5, 0.15, 0.14);) {}");
    const auto& params = brick->program.shader->params;
    ASSERT_EQ(params.size(), 3u);
    EXPECT_EQ(params[1].name, "Kd");
    EXPECT_EQ(params[2].spec.base, BaseType::Color);
    EXPECT_EQ(params[2].spec.detail, Detail::Uniform);
    EXPECT_EQ(tree(*params[2].init), "(cast color (tuple 0.5 0.15 0.14))");

    auto grouped = parse_clean("surface s(float a = 1, b = 2; color c = 0) {}");
    const auto& g = grouped->program.shader->params;
    ASSERT_EQ(g.size(), 3u);
    EXPECT_EQ(g[1].name, "b");
    EXPECT_EQ(g[1].spec.base, BaseType::Float);
    ASSERT_NE(g[1].init, nullptr);
    EXPECT_EQ(tree(*g[1].init), "2");
    EXPECT_EQ(g[2].spec.base, BaseType::Color);

    auto kinds = parse_clean("light l(float intensity = 1) {}");
    EXPECT_EQ(kinds->program.shader->kind, ShaderKind::Light);
    EXPECT_EQ(kinds->program.shader->name, "l");
}

TEST(Parser, FormalsGroupedBySemicolon) {
    auto p = parse_clean("float f(float a, b; color c) { return a; }\n"
                         "void g(output float x, y) { x = 1; }\n"
                         "surface s() {}");
    ASSERT_EQ(p->program.functions.size(), 3u);
    const Function& f = *p->program.functions[0];
    EXPECT_EQ(f.name, "f");
    EXPECT_EQ(f.ret.base, BaseType::Float);
    ASSERT_EQ(f.params.size(), 3u);
    EXPECT_EQ(f.params[0].name, "a");
    EXPECT_EQ(f.params[1].name, "b");
    EXPECT_EQ(f.params[1].spec.base, BaseType::Float);
    EXPECT_EQ(f.params[2].name, "c");
    EXPECT_EQ(f.params[2].spec.base, BaseType::Color);

    const Function& g = *p->program.functions[1];
    ASSERT_EQ(g.params.size(), 2u);
    EXPECT_TRUE(g.params[1].spec.output);
    EXPECT_EQ(g.ret.base, BaseType::Void);
}

TEST(Parser, NestedFunctionDefinition) {
    auto p = parse_body("float half(float a) { return a / 2; }\nCi = half(1);");
    ASSERT_EQ(p->body().body.size(), 2u);
    const Stmt& def = p->stmt(0);
    ASSERT_EQ(def.kind, StmtKind::Function);
    ASSERT_NE(def.function, nullptr);
    EXPECT_EQ(def.function->name, "half");
    EXPECT_EQ(def.function->params.size(), 1u);
    EXPECT_EQ(p->stmt(1).kind, StmtKind::Expr);
}

TEST(Parser, IfElse) {
    auto p = parse_body("if (a) x = 1; else x = 2;\nif (a) if (b) x = 1; else x = 2;\nif (a) { x = 1; }");
    const Stmt& full = p->stmt(0);
    ASSERT_EQ(full.kind, StmtKind::If);
    EXPECT_EQ(tree(*full.cond), "a");
    ASSERT_EQ(full.body.size(), 2u);
    EXPECT_EQ(tree(*full.body[1]->expr), "(= x 2)");

    // The dangling else belongs to the nearest if.
    const Stmt& outer = p->stmt(1);
    ASSERT_EQ(outer.kind, StmtKind::If);
    ASSERT_EQ(outer.body.size(), 1u);
    const Stmt& inner = *outer.body[0];
    ASSERT_EQ(inner.kind, StmtKind::If);
    EXPECT_EQ(tree(*inner.cond), "b");
    EXPECT_EQ(inner.body.size(), 2u);

    EXPECT_EQ(p->stmt(2).body.at(0)->kind, StmtKind::Block);
}

TEST(Parser, Loops) {
    auto p = parse_body("while (i < 3) i += 1;\n"
                        "for (;;) break;\n"
                        "for (i = 0; i < 3; i += 1) { continue; }\n"
                        "while (1) { while (1) { break 2; continue 2; } }");
    const Stmt& w = p->stmt(0);
    ASSERT_EQ(w.kind, StmtKind::While);
    EXPECT_EQ(tree(*w.cond), "(< i 3)");
    EXPECT_EQ(w.body.at(0)->kind, StmtKind::Expr);

    const Stmt& empty = p->stmt(1);
    ASSERT_EQ(empty.kind, StmtKind::For);
    EXPECT_EQ(empty.init, nullptr);
    EXPECT_EQ(empty.cond, nullptr);
    EXPECT_EQ(empty.step, nullptr);
    EXPECT_EQ(empty.body.at(0)->kind, StmtKind::Break);
    EXPECT_EQ(empty.body.at(0)->level, 1);

    const Stmt& full = p->stmt(2);
    ASSERT_EQ(full.kind, StmtKind::For);
    EXPECT_EQ(tree(*full.init), "(= i 0)");
    EXPECT_EQ(tree(*full.cond), "(< i 3)");
    EXPECT_EQ(tree(*full.step), "(+= i 1)");

    const Stmt& inner = *p->stmt(3).body.at(0)->body.at(0)->body.at(0);
    ASSERT_EQ(inner.kind, StmtKind::Block);
    ASSERT_EQ(inner.body.size(), 2u);
    EXPECT_EQ(inner.body[0]->kind, StmtKind::Break);
    EXPECT_EQ(inner.body[0]->level, 2);
    EXPECT_EQ(inner.body[1]->kind, StmtKind::Continue);
    EXPECT_EQ(inner.body[1]->level, 2);
}

TEST(Parser, Return) {
    auto p = parse_clean("float f() { return 1; }\nvoid g() { return; }\nsurface s() {}");
    const Stmt& r = *p->program.functions.at(0)->body->body.at(0);
    ASSERT_EQ(r.kind, StmtKind::Return);
    ASSERT_NE(r.expr, nullptr);
    EXPECT_EQ(tree(*r.expr), "1");
    const Stmt& v = *p->program.functions.at(1)->body->body.at(0);
    ASSERT_EQ(v.kind, StmtKind::Return);
    EXPECT_EQ(v.expr, nullptr);
}

TEST(Parser, Illuminance) {
    auto p = parse_body("illuminance(P) { }\n"
                        "illuminance(\"skin\", P) { }\n"
                        "illuminance(P, N, 1.5) Ci += Cl;\n"
                        "illuminance(\"skin\", P, N, 1.5) { }");
    const size_t counts[] = {1, 2, 3, 4};
    for (size_t i = 0; i < 4; ++i) {
        const Stmt& s = p->stmt(i);
        EXPECT_EQ(s.kind, StmtKind::Illuminance) << i;
        EXPECT_EQ(s.args.size(), counts[i]) << i;
        EXPECT_EQ(s.body.size(), 1u) << i;
    }
    EXPECT_EQ(tree(*p->stmt(1).args[0]), "\"skin\"");
    EXPECT_EQ(p->stmt(2).body.at(0)->kind, StmtKind::Expr);
}

TEST(Parser, IlluminateAndSolar) {
    auto p = parse_clean("light l() {\n"
                         "illuminate(P) { }\n"
                         "illuminate(P, N, 0.5) { Cl = 1; }\n"
                         "solar() { }\n"
                         "solar(N, 0) Cl = 1;\n"
                         "}\n");
    EXPECT_EQ(p->stmt(0).kind, StmtKind::Illuminate);
    EXPECT_EQ(p->stmt(0).args.size(), 1u);
    EXPECT_EQ(p->stmt(1).kind, StmtKind::Illuminate);
    EXPECT_EQ(p->stmt(1).args.size(), 3u);
    EXPECT_EQ(p->stmt(2).kind, StmtKind::Solar);
    EXPECT_EQ(p->stmt(2).args.size(), 0u);
    EXPECT_EQ(p->stmt(3).kind, StmtKind::Solar);
    EXPECT_EQ(p->stmt(3).args.size(), 2u);
    EXPECT_EQ(tree(*p->stmt(3).body.at(0)->expr), "(= Cl 1)");
}

TEST(Parser, MissingSemicolonInDeclaration) {
    auto p = parse("surface s() {\n  float x = 1\n  Ci = x;\n  Oi = 1;\n}\n");
    ASSERT_EQ(p->diags.error_count(), 1u) << p->report();
    const Diagnostic& d = p->diags.all()[0];
    expect_at(d, 3, 3);
    EXPECT_THAT(d.message, HasSubstr("expected"));
    EXPECT_THAT(d.message, HasSubstr("found identifier 'Ci'"));
    // Expected tokens are quoted like the found one: "expected ';' or ','".
    EXPECT_THAT(d.message, HasSubstr("';'"));
}

TEST(Parser, MissingSemicolonAfterExpression) {
    auto p = parse("surface s() {\n  Oi = 1\n  Ci = Oi;\n}\n");
    ASSERT_EQ(p->diags.error_count(), 1u) << p->report();
    expect_at(p->diags.all()[0], 3, 3);
    EXPECT_THAT(p->diags.all()[0].message, HasSubstr("identifier 'Ci'"));

    auto brace = parse("surface s() {\n  Ci = 1\n}\n");
    ASSERT_EQ(brace->diags.error_count(), 1u) << brace->report();
    expect_at(brace->diags.all()[0], 3, 1);
    EXPECT_THAT(brace->diags.all()[0].message, HasSubstr("'}'"));

    // A missing ';' is reported as expected ';' versus found (C11 6.8.3: an expression statement
    // ends in ';'), even where many other tokens could also follow.
    EXPECT_THAT(p->diags.all()[0].message, HasSubstr("expected ';'"));
    EXPECT_THAT(brace->diags.all()[0].message, HasSubstr("expected ';'"));
}

TEST(Parser, TwoMistakesTwoErrors) {
    auto p = parse("surface s() {\n  float x = 1\n  Ci = x;\n  float y = 2\n  Oi = y;\n}\n");
    ASSERT_EQ(p->diags.error_count(), 2u) << p->report();
    expect_at(p->diags.all()[0], 3, 3);
    expect_at(p->diags.all()[1], 5, 3);
}

TEST(Parser, MistakesInAdjacentStatementsTwoErrors) {
    auto p = parse("surface s() {\n  float x = 1\n  Ci = x;\n  x 2;\n  Oi = 1;\n}\n");
    // Each faulty statement gets its own error: recovery at the ';' resumes reporting at once.
    ASSERT_EQ(p->diags.error_count(), 2u) << p->report();
    expect_at(p->diags.all()[0], 3, 3);
    expect_at(p->diags.all()[1], 4, 5);
}

TEST(Parser, ExpectedVersusFound) {
    auto p = parse("surface s() {\n  if x > 0 { }\n}\n");
    ASSERT_EQ(p->diags.error_count(), 1u) << p->report();
    // Expected punctuators are quoted.
    EXPECT_EQ(p->diags.all()[0].message, "expected '(' but found identifier 'x'");
    expect_at(p->diags.all()[0], 2, 6);

    auto q = parse("surface 1() {}");
    ASSERT_EQ(q->diags.error_count(), 1u) << q->report();
    EXPECT_EQ(q->diags.all()[0].message, "expected identifier but found number '1'");
    expect_at(q->diags.all()[0], 1, 9);

    auto r = parse("surface s() {\n  Ci = 1;\n");
    ASSERT_EQ(r->diags.error_count(), 1u) << r->report();
    EXPECT_THAT(r->diags.all()[0].message, HasSubstr("end of file"));
}

TEST(Parser, FormalListMustStartWithAType) {
    auto p = parse("float f(float a; b) { return a; }\nsurface s() {}");
    ASSERT_EQ(p->diags.error_count(), 1u) << p->report();
    EXPECT_THAT(p->diags.all()[0].message, HasSubstr("expected a type before parameter 'b'"));
    expect_at(p->diags.all()[0], 1, 18);
}

}  // namespace
}  // namespace mortar
