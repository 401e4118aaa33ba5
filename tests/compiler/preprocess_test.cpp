// Preprocessor tests: macro expansion, directives, includes, locations and limits, checked against C11 6.10.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>

#include "compiler/diagnostics.h"
#include "compiler/frontend.h"
#include "compiler/preprocess.h"
#include "compiler/token.h"

using namespace mortar;
namespace fs = std::filesystem;

namespace {

struct Result {
    SourceManager sm;
    Diagnostics diags;
    std::vector<Token> out;

    // The output token spellings joined by single spaces, without the End token.
    std::string text() const {
        std::string s;
        for (const Token& t : out) {
            if (t.kind == TokKind::End) break;
            if (!s.empty()) s += ' ';
            s += t.text;
        }
        return s;
    }
    std::string rendered() const { return diags.render(sm); }
    const Diagnostic& first() const { return diags.all().at(0); }
};

std::unique_ptr<Result> pp(std::string text, const PreprocessOptions& opts = {},
                           const std::string& path = "t.sl") {
    auto r = std::make_unique<Result>();
    preprocess_text(path, std::move(text), opts, r->sm, r->diags, r->out);
    return r;
}

std::unique_ptr<Result> pp_file(const fs::path& path, const PreprocessOptions& opts = {}) {
    auto r = std::make_unique<Result>();
    preprocess_file(path.string(), opts, r->sm, r->diags, r->out);
    return r;
}

// True if `word` occurs in `s` with no identifier character touching either end.
bool has_word(const std::string& s, const std::string& word) {
    auto ident = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    for (size_t at = s.find(word); at != std::string::npos; at = s.find(word, at + 1)) {
        bool left = at == 0 || !ident(s[at - 1]);
        bool right = at + word.size() == s.size() || !ident(s[at + word.size()]);
        if (left && right) return true;
    }
    return false;
}

// A fresh folder under the system's temporary directory, removed with everything in it.
struct TempDir {
    fs::path root;

    TempDir() {
        std::random_device rd;
        do {
            root = fs::temp_directory_path() /
                   ("mortar_pp_test_" + std::to_string(rd()) + "_" + std::to_string(rd()));
        } while (fs::exists(root));
        fs::create_directories(root);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(root, ec);
    }
    fs::path write(const std::string& rel, const std::string& text) const {
        fs::path p = root / rel;
        fs::create_directories(p.parent_path());
        std::ofstream(p, std::ios::binary) << text;
        return p;
    }
};

}  // namespace

// --- macro expansion -----------------------------------------------------------------------------

TEST(Preprocess, ObjectLikeMacros) {
    // C11 6.10.3.5 EXAMPLE 1.
    auto r = pp("#define TABSIZE 100\n"
                "int table[TABSIZE];\n"
                "#define EMPTY\n"
                "a EMPTY b\n");
    EXPECT_EQ(r->text(), "int table [ 100 ] ; a b");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, FunctionLikeMacros) {
    // C11 6.10.3.5 EXAMPLE 2; the name alone is not a call (6.10.3p10), and the '(' may follow a
    // newline (6.10.3p10: new-line is white space here).
    auto r = pp("#define max(a, b) ((a) > (b) ? (a) : (b))\n"
                "max(x, y+1);\n"
                "max;\n"
                "max\n"
                "(1, 2)\n"
                "#define p() int\n"
                "p() i;\n");
    EXPECT_EQ(r->text(),
              "( ( x ) > ( y + 1 ) ? ( x ) : ( y + 1 ) ) ; max ; ( ( 1 ) > ( 2 ) ? ( 1 ) : ( 2 ) ) "
              "int i ;");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, ArgumentsSplitAtTopLevelCommasOnly) {
    // 6.10.3p11: commas inside inner parentheses do not separate arguments; an empty argument is
    // an argument.
    auto r = pp("#define ONE(a) [a]\n"
                "ONE((x, y)) ONE() ONE(())\n");
    EXPECT_EQ(r->text(), "[ ( x , y ) ] [ ] [ ( ) ]");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, NestedExpansion) {
    auto r = pp("#define A B + 1\n"
                "#define B C * 2\n"
                "#define C 3\n"
                "A\n"
                "#define SQ(x) ((x) * (x))\n"
                "#define TWICE(x) SQ(x) + SQ(x)\n"
                "TWICE(A)\n");
    EXPECT_EQ(r->text(),
              "3 * 2 + 1 ( ( 3 * 2 + 1 ) * ( 3 * 2 + 1 ) ) + ( ( 3 * 2 + 1 ) * ( 3 * 2 + 1 ) )");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, RescanningFindsCallsFormedBySubstitution) {
    // 6.10.3.4p1: the replacement is rescanned for more macro names; a parameter substituted
    // before "(x)" forms a call.
    auto r = pp("#define f(x) [x]\n"
                "#define APPLY(m, x) m(x)\n"
                "APPLY(f, 3)\n"
                "#define LPAREN (\n"
                "f LPAREN 1)\n");
    // "f LPAREN": the next token after f is not '(', so f is not invoked (6.10.3p10).
    EXPECT_EQ(r->text(), "[ 3 ] f ( 1 )");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, ExpansionEndingInFunctionLikeNameTakesArgumentsFromTheSource) {
    // 6.10.3.4p1: rescanning continues "along with all subsequent preprocessing tokens of the
    // source file", so a trailing function-like name takes its arguments from after the use.
    auto r = pp("#define g(a) [a]\n"
                "#define f(a) a*g\n"
                "f(2)(9)\n"
                "#define G g\n"
                "G(3)\n"
                "#define id(x) x\n"
                "id(g)(4)\n");
    EXPECT_EQ(r->text(), "2 * [ 9 ] [ 3 ] [ 4 ]");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, ExpandedTextIsNotADirective) {
    // 6.10.3.4p3: a macro-replaced sequence that resembles a directive is not processed as one.
    auto r = pp("#define EMPTY\n"
                "EMPTY # define foo 1\n"
                "foo\n");
    EXPECT_EQ(r->text(), "# define foo 1 foo");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, StandardExample3) {
    // C11 6.10.3.5 EXAMPLE 3, with '%' written '/', '|' written '||', '&' written '&&' and '~'
    // written '!' (this lexer has no % | & ~).
    auto r = pp("#define x 3\n"
                "#define f(a) f(x * (a))\n"
                "#undef x\n"
                "#define x 2\n"
                "#define g f\n"
                "#define z z[0]\n"
                "#define h g(!\n"
                "#define m(a) a(w)\n"
                "#define w 0,1\n"
                "#define t(a) a\n"
                "#define p() int\n"
                "#define q(x) x\n"
                "#define r(x,y) x ## y\n"
                "#define str(x) # x\n"
                "f(y+1) + f(f(z)) / t(t(g)(0) + t)(1);\n"
                "g(x+(3,4)-w) || h 5) && m\n"
                "(f)^m(m);\n"
                "p() i[q()] = { q(1), r(2,3), r(4,), r(,5), r(,) };\n"
                "char c[2][6] = { str(hello), str() };\n");
    EXPECT_EQ(r->text(),
              "f ( 2 * ( y + 1 ) ) + f ( 2 * ( f ( 2 * ( z [ 0 ] ) ) ) ) / f ( 2 * ( 0 ) ) + t ( 1 ) ; "
              "f ( 2 * ( 2 + ( 3 , 4 ) - 0 , 1 ) ) || f ( 2 * ( ! 5 ) ) && f ( 2 * ( 0 , 1 ) ) ^ "
              "m ( 0 , 1 ) ; "
              "int i [ ] = { 1 , 23 , 4 , 5 , } ; "
              "char c [ 2 ] [ 6 ] = { \"hello\" , \"\" } ;");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

// --- # and ## ------------------------------------------------------------------------------------

TEST(Preprocess, StringizingNormalisesSpacing) {
    // 6.10.3.2p2: leading and trailing white space is deleted, each run of white space between
    // tokens (new-lines and comments included) becomes one space, no space where there was none.
    auto r = pp("#define str(x) # x\n"
                "str(  a   +   b  )\n"
                "str(a+b)\n"
                "str(( x ))\n"
                "str(a\n"
                "    b)\n"
                "str(a/* comment */b)\n"
                "str()\n");
    EXPECT_EQ(r->text(), R"pp("a + b" "a+b" "( x )" "a b" "a b" "")pp");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, StringizingEscapesQuotesAndBackslashesInStrings) {
    // 6.10.3.2p2: a \ is inserted before each " and \ of a string literal in the argument.
    auto r = pp("#define str(x) # x\n"
                R"(str("x\"y" "\\"))" "\n"
                R"(str("a\n"))" "\n");
    EXPECT_EQ(r->text(), R"("\"x\\\"y\" \"\\\\\"" "\"a\\n\"")");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, StandardExample4) {
    // C11 6.10.3.5 EXAMPLE 4 (without the character constant and the '@', which this lexer lacks;
    // the #include line is in IncludeNameFromMacros). No string concatenation: that is phase 6.
    auto r = pp("#define str(s) # s\n"
                "#define xstr(s) str(s)\n"
                "#define debug(s, t) printf(\"x\" # s \"= %d, x\" # t \"= %s\", \\\n"
                "    x ## s, x ## t)\n"
                "#define glue(a, b) a ## b\n"
                "#define xglue(a, b) glue(a, b)\n"
                "#define HIGHLOW \"hello\"\n"
                "#define LOW LOW \", world\"\n"
                "debug(1, 2);\n"
                R"(fputs(str(strncmp("abc\0d", "abc") // this goes away)" "\n"
                "    == 0), s);\n"
                "glue(HIGH, LOW);\n"
                "xglue(HIGH, LOW)\n");
    EXPECT_EQ(r->text(),
              R"(printf ( "x" "1" "= %d, x" "2" "= %s" , x1 , x2 ) ; )"
              R"(fputs ( "strncmp(\"abc\\0d\", \"abc\") == 0" , s ) ; )"
              R"("hello" ; "hello" ", world")");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, HashHashFromAMacroIsNotAnOperator) {
    // C11 6.10.3.3p4 EXAMPLE: a ## made by pasting # and # is an ordinary token afterwards.
    auto r = pp("#define hash_hash # ## #\n"
                "#define mkstr(a) # a\n"
                "#define in_between(a) mkstr(a)\n"
                "#define join(c, d) in_between(c hash_hash d)\n"
                "char p[] = join(x, y);\n");
    EXPECT_EQ(r->text(), R"(char p [ ] = "x ## y" ;)");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, TokenPasting) {
    // 6.10.3.3p3: ## joins the last token of its left operand with the first of its right one; the
    // result is rescanned (so xy, once defined, expands).
    auto r = pp("#define cat(a, b) a ## b\n"
                "cat(x, y) cat(x, 1) cat(1, 5) cat(+, =) cat(=, =) cat(-, -)\n"
                "cat(a b, c d)\n"
                "#define SUFFIX(x) x ## _s\n"
                "#define PREFIX(x) p_ ## x\n"
                "#define OBJ a ## b\n"
                "SUFFIX(name) PREFIX(name) OBJ\n"
                "#define xy 7\n"
                "cat(x, y)\n");
    EXPECT_EQ(r->text(), "xy x1 15 += == -- a bc d name_s p_name ab 7");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, PastingEmptyArgumentsUsesPlacemarkers) {
    // 6.10.3.3p2: an empty argument next to ## becomes a placemarker; placemarker ## token is the
    // token, and placemarker ## placemarker is a placemarker, which is then removed.
    auto r = pp("#define cat(a, b) a ## b\n"
                "[cat(, y)] [cat(x, )] [cat(,)] [cat(, a b)]\n");
    EXPECT_EQ(r->text(), "[ y ] [ x ] [ ] [ a b ]");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, StandardExample5Placemarkers) {
    // C11 6.10.3.5 EXAMPLE 5 gives "int j[] = { 123, 45, 67, 89, 10, 11, 12, };": in t(,,12) and
    // t(,,) the first ## joins two placemarkers into one (6.10.3.3p3), which the second joins to z.
    auto r = pp("#define t(x,y,z) x ## y ## z\n"
                "int j[] = { t(1,2,3), t(,4,5), t(6,,7), t(8,9,),\n"
                "    t(10,,), t(,11,), t(,,12), t(,,) };\n");
    EXPECT_EQ(r->text(), "int j [ ] = { 123 , 45 , 67 , 89 , 10 , 11 , 12 , } ;");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, PlacemarkerChainAfterOtherTokens) {
    // As in StandardExample5Placemarkers, x ## y ## z with x and y empty is z (C11 6.10.3.3p3),
    // also when a token precedes the chain.
    auto r = pp("#define u(x,y,z) [ x ## y ## z ]\n"
                "u(,,1) u(,,)\n");
    EXPECT_EQ(r->text(), "[ 1 ] [ ]");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, PasteFormingAnInvalidTokenIsAnError) {
    auto r = pp("#define cat(a, b) a ## b\n"
                "cat(x, +)\n");
    ASSERT_EQ(r->diags.error_count(), 1u) << r->rendered();
    EXPECT_TRUE(has_word(r->first().message, "x")) << r->first().message;
    EXPECT_NE(r->first().message.find('+'), std::string::npos) << r->first().message;
}

TEST(Preprocess, ArgumentsAreExpandedExceptNextToHashOrHashHash) {
    // 6.10.3.1p1: a parameter is replaced by its fully expanded argument unless it is preceded
    // by # or ## or followed by ##.
    auto r = pp("#define N 42\n"
                "#define str(x) # x\n"
                "#define xstr(x) str(x)\n"
                "#define cat(a, b) a ## b\n"
                "#define xcat(a, b) cat(a, b)\n"
                "#define both(a) # a a\n"
                "#define paste_and_plain(a) a ## _x a\n"
                "str(N) xstr(N) cat(N, 1) xcat(N, 1) both(N) paste_and_plain(N)\n");
    EXPECT_EQ(r->text(), R"("N" "42" N1 421 "N" 42 N_x 42)");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

// --- recursion -----------------------------------------------------------------------------------

TEST(Preprocess, SelfReferentialMacrosStop) {
    // 6.10.3.4p2: the name of the macro being replaced is not replaced again during the rescan.
    auto r = pp("#define foo foo\n"
                "foo\n"
                "#define bar a bar b\n"
                "bar\n"
                "#define paren (4 + paren)\n"
                "paren\n");
    EXPECT_EQ(r->text(), "foo a bar b ( 4 + paren )");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, MutuallyRecursiveMacrosStop) {
    // 6.10.3.4p2: "if any nested replacements encounter the name of the macro being replaced, it
    // is not replaced"; that holds inside arguments expanded during the rescan, too.
    auto r = pp("#define x (4 + y)\n"
                "#define y (2 * x)\n"
                "x y\n"
                "#define fa(v) fb(v)\n"
                "#define fb(v) fa(v)\n"
                "fa(1)\n"
                "#define id(v) v\n"
                "#define self id(self)\n"
                "self\n");
    EXPECT_EQ(r->text(), "( 4 + ( 2 * x ) ) ( 2 * ( 4 + y ) ) fa ( 1 ) self");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, NestedCallsOfTheSameMacroInArguments) {
    // The argument is expanded before the macro's own replacement, so f is not yet hidden there.
    auto r = pp("#define f(a) [a]\n"
                "f(f(f(1)))\n");
    EXPECT_EQ(r->text(), "[ [ [ 1 ] ] ]");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

// --- variadic macros -----------------------------------------------------------------------------

TEST(Preprocess, StandardExample7Variadic) {
    // C11 6.10.3.5 EXAMPLE 7.
    auto r = pp("#define debug(...) fprintf(stderr, __VA_ARGS__)\n"
                "#define showlist(...) puts(#__VA_ARGS__)\n"
                "#define report(test, ...) ((test)?puts(#test):\\\n"
                "    printf(__VA_ARGS__))\n"
                "debug(\"Flag\");\n"
                "debug(\"X = %d\\n\", x);\n"
                "showlist(The first, second, and third items.);\n"
                "report(x>y, \"x is %d but y is %d\", x, y);\n");
    EXPECT_EQ(r->text(),
              R"(fprintf ( stderr , "Flag" ) ; )"
              R"(fprintf ( stderr , "X = %d\n" , x ) ; )"
              R"(puts ( "The first, second, and third items." ) ; )"
              R"(( ( x > y ) ? puts ( "x>y" ) : printf ( "x is %d but y is %d" , x , y ) ) ;)");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, VariadicArguments) {
    auto r = pp("#define V(a, ...) a : __VA_ARGS__\n"
                "#define W(...) [__VA_ARGS__]\n"
                "#define N 5\n"
                "V(1, 2, 3) ; V(1,) ; W() ; W((a, b), c) ; W(N, N)\n");
    EXPECT_EQ(r->text(), "1 : 2 , 3 ; 1 : ; [ ] ; [ ( a , b ) , c ] ; [ 5 , 5 ]");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

// --- #define and #undef --------------------------------------------------------------------------

TEST(Preprocess, Undef) {
    // 6.10.3.5p2: #undef of a name that is not a macro is ignored.
    auto r = pp("#define X 1\n"
                "X\n"
                "#undef X\n"
                "X\n"
                "#undef NEVER_DEFINED\n"
                "#define X 2\n"
                "X\n");
    EXPECT_EQ(r->text(), "1 X 2");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, IdenticalRedefinitionIsAccepted) {
    // C11 6.10.3.5 EXAMPLE 6, the valid part: comments and line splices are white space.
    auto r = pp("#define OBJ_LIKE (1-1)\n"
                "#define OBJ_LIKE /* white space */ (1-1) /* other */\n"
                "#define FUNC_LIKE(a) ( a )\n"
                "#define FUNC_LIKE( a )( /* note the white space */ \\\n"
                "    a /* other stuff on this line\n"
                "    */ )\n"
                "OBJ_LIKE FUNC_LIKE(z)\n");
    EXPECT_EQ(r->text(), "( 1 - 1 ) ( z )");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, DifferentRedefinitionIsAnError) {
    // C11 6.10.3.5 EXAMPLE 6, the invalid part (6.10.3p2).
    auto r = pp("#define OBJ_LIKE (1-1)\n"
                "#define FUNC_LIKE(a) ( a )\n"
                "#define OBJ_LIKE (0)\n"
                "#define OBJ_LIKE (1 - 1)\n"
                "#define FUNC_LIKE(b) ( a )\n"
                "#define FUNC_LIKE(b) ( b )\n");
    ASSERT_EQ(r->diags.error_count(), 4u) << r->rendered();
    const auto& all = r->diags.all();
    const char* names[] = {"OBJ_LIKE", "OBJ_LIKE", "FUNC_LIKE", "FUNC_LIKE"};
    uint32_t previous_line[] = {1, 1, 2, 2};
    for (size_t i = 0; i < 4; ++i) {
        EXPECT_TRUE(has_word(all[i].message, names[i])) << all[i].message;
        EXPECT_EQ(all[i].loc.line, i + 3) << all[i].message;
        ASSERT_EQ(all[i].notes.size(), 1u) << all[i].message;
        EXPECT_EQ(all[i].notes[0].loc.line, previous_line[i]) << all[i].notes[0].message;
    }
}

// --- bad calls -----------------------------------------------------------------------------------

TEST(Preprocess, WrongArgumentCountIsAnError) {
    // 6.10.3p4: the number of arguments shall equal the number of parameters.
    auto r = pp("#define F(a, b) a b\n"
                "F(1)\n"
                "F(1, 2, 3)\n"
                "#define Z() z\n"
                "Z(1)\n");
    ASSERT_EQ(r->diags.error_count(), 3u) << r->rendered();
    struct Want {
        const char* name;
        const char* given;
        const char* wanted;
        uint32_t line, def_line;
    } want[] = {{"F", "1", "2", 2, 1}, {"F", "3", "2", 3, 1}, {"Z", "1", "0", 5, 4}};
    for (size_t i = 0; i < 3; ++i) {
        const Diagnostic& d = r->diags.all()[i];
        EXPECT_TRUE(has_word(d.message, want[i].name)) << d.message;
        EXPECT_TRUE(has_word(d.message, want[i].given)) << d.message;
        EXPECT_TRUE(has_word(d.message, want[i].wanted)) << d.message;
        EXPECT_EQ(d.loc.line, want[i].line) << d.message;
        ASSERT_EQ(d.notes.size(), 1u) << d.message;
        EXPECT_EQ(d.notes[0].loc.line, want[i].def_line) << d.notes[0].message;
    }
}

TEST(Preprocess, UnterminatedArgumentListIsAnError) {
    auto r = pp("#define F(a) a\n"
                "x F(1, (2)\n");
    ASSERT_EQ(r->diags.error_count(), 1u) << r->rendered();
    EXPECT_TRUE(has_word(r->first().message, "F")) << r->first().message;
    EXPECT_TRUE(has_word(r->first().message, "unterminated")) << r->first().message;
    EXPECT_EQ(r->first().loc.line, 2u);
}

// --- conditional inclusion -----------------------------------------------------------------------

TEST(Preprocess, ConditionalNesting) {
    auto r = pp("#if 1\n"
                "a\n"
                "# if 0\n"
                "b\n"
                "# elif 1\n"
                "c\n"
                "#  if 1\n"
                "d\n"
                "#  endif\n"
                "# elif 1\n"
                "e\n"
                "# else\n"
                "f\n"
                "# endif\n"
                "#else\n"
                "g\n"
                "# if 1\n"
                "h\n"
                "# else\n"
                "i\n"
                "# endif\n"
                "#endif\n"
                "#if 0\n"
                "#elif 0\n"
                "j\n"
                "#elif 2\n"
                "k\n"
                "#else\n"
                "l\n"
                "#endif\n");
    EXPECT_EQ(r->text(), "a c d k");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, IfdefIfndefAndDefined) {
    auto r = pp("#define X\n"
                "#ifdef X\n"
                "x_defined\n"
                "#endif\n"
                "#ifndef X\n"
                "wrong1\n"
                "#endif\n"
                "#ifndef Y\n"
                "y_undefined\n"
                "#else\n"
                "wrong2\n"
                "#endif\n"
                "#if defined X && defined(X) && !defined Y && !defined(Y)\n"
                "defined_ok\n"
                "#endif\n"
                "#if 0\n"
                "#define SKIPPED\n"
                "#endif\n"
                "#ifdef SKIPPED\n"
                "wrong3\n"
                "#endif\n");
    EXPECT_EQ(r->text(), "x_defined y_undefined defined_ok");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, IfArithmetic) {
    // 6.10.1p4: integer arithmetic in intmax_t with C's precedence; each true check emits a token.
    auto r = pp("#define TWO 2\n"
                "#define SQ(x) ((x) * (x))\n"
                "#if 1 + 2 * 3 == 7\n p1\n#endif\n"
                "#if (1 + 2) * 3 == 9\n p2\n#endif\n"
                "#if 10 - 3 - 2 == 5\n p3\n#endif\n"
                "#if 100 / 10 / 5 == 2\n p4\n#endif\n"
                "#if 7 / 2 == 3 && -7 / 2 == -3\n p5\n#endif\n"
                "#if -1 < 0 && 2 - -3 == 5 && -2 * -3 == 6 && - - 3 == 3\n p6\n#endif\n"
                "#if 1 < 2 == 1 && (2 < 3) + (3 < 2) == 1\n p7\n#endif\n"
                "#if 0 || 1 && 0\n wrong1\n#else\n p8\n#endif\n"
                "#if (1 ? 2 : 0 ? 3 : 4) == 2 && (0 || 1 ? 5 : 6) == 5\n p9\n#endif\n"
                "#if !0 && !!5 && !(1 - 1) == 1 && !1 == 0\n p10\n#endif\n"
                "#if 3 >= 3 && 3 <= 3 && 4 > 3 && !(3 > 4) && 3 != 4\n p11\n#endif\n"
                "#if UNDEFINED == 0 && !UNDEFINED\n p12\n#endif\n"
                "#if UNDEFINED\n wrong2\n#endif\n"
                "#if TWO * TWO == 4 && SQ(3) == 9\n p13\n#endif\n"
                "#if 2147483647 + 1 > 0\n p14\n#endif\n"
                "#if 0\n wrong3\n#endif\n");
    EXPECT_EQ(r->text(), "p1 p2 p3 p4 p5 p6 p7 p8 p9 p10 p11 p12 p13 p14");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, IfDivisionByZeroIsAnError) {
    auto r = pp("#if 1 / 0\n"
                "wrong\n"
                "#endif\n"
                "after\n");
    EXPECT_EQ(r->text(), "after");
    ASSERT_EQ(r->diags.error_count(), 1u) << r->rendered();
    EXPECT_TRUE(has_word(r->first().message, "zero")) << r->first().message;
}

TEST(Preprocess, IfDoesNotEvaluateSkippedOperands) {
    // The right operand of && is not evaluated when the left is 0 (C11 6.5.13p4), nor that of ||
    // when the left is non-zero (6.5.14p4), nor the unchosen arm of ?: (6.5.15p4); 6.6p3 lets an
    // unevaluated subexpression hold what a constant expression may not, so 1 / 0 there is fine.
    auto r = pp("#if 0 && 1 / 0\n"
                "wrong1\n"
                "#endif\n"
                "#if 1 || 1 / 0\n"
                "p1\n"
                "#endif\n"
                "#if 0 ? 1 / 0 : 1\n"
                "p2\n"
                "#endif\n");
    EXPECT_EQ(r->text(), "p1 p2");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, IfFloatIsAnError) {
    // 6.10.1p1: the controlling expression shall be an integer constant expression.
    auto r = pp("#if 1.5\n"
                "wrong\n"
                "#endif\n");
    EXPECT_EQ(r->text(), "");
    ASSERT_EQ(r->diags.error_count(), 1u) << r->rendered();
    EXPECT_NE(r->first().message.find("1.5"), std::string::npos) << r->first().message;
}

TEST(Preprocess, SkippedGroupsIgnoreTheirDirectives) {
    // 6.10.1p6: in a skipped group directives are processed only through their name; a taken
    // group's later #elif conditions are not evaluated.
    auto r = pp("#if 0\n"
                "#frobnicate\n"
                "#error not reached\n"
                "#include \"no_such_file.h\"\n"
                "#define\n"
                "#if 1 / 0\n"
                "#endif\n"
                "#else\n"
                "kept\n"
                "#endif\n"
                "#if 1\n"
                "taken\n"
                "#elif 1 / 0\n"
                "#endif\n");
    EXPECT_EQ(r->text(), "kept taken");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, ElifAfterElseIsAnError) {
    auto r = pp("#if 0\n"
                "#else\n"
                "#elif 1\n"
                "#endif\n");
    ASSERT_EQ(r->diags.error_count(), 1u) << r->rendered();
    EXPECT_TRUE(has_word(r->first().message, "elif")) << r->first().message;
    EXPECT_TRUE(has_word(r->first().message, "else")) << r->first().message;
    EXPECT_EQ(r->first().loc.line, 3u);
}

TEST(Preprocess, EndifWithoutIfIsAnError) {
    auto r = pp("a\n"
                "#endif\n"
                "b\n");
    EXPECT_EQ(r->text(), "a b");
    ASSERT_EQ(r->diags.error_count(), 1u) << r->rendered();
    EXPECT_TRUE(has_word(r->first().message, "endif")) << r->first().message;
    EXPECT_EQ(r->first().loc.line, 2u);
}

TEST(Preprocess, UnterminatedIfIsAnError) {
    auto r = pp("#if 1\n"
                "a\n");
    EXPECT_EQ(r->text(), "a");
    ASSERT_EQ(r->diags.error_count(), 1u) << r->rendered();
    EXPECT_TRUE(has_word(r->first().message, "unterminated")) << r->first().message;
    EXPECT_EQ(r->first().loc.line, 1u);
}

// --- #include ------------------------------------------------------------------------------------

TEST(Preprocess, IncludeRelativeToTheIncludingFile) {
    TempDir dir;
    dir.write("b.h", "root_b\n");
    dir.write("sub/a.h", "a_begin\n#include \"b.h\"\na_end\n");
    dir.write("sub/b.h", "sub_b\n");
    auto main = dir.write("main.sl", "#include \"sub/a.h\"\nmain_end\n");
    auto r = pp_file(main);
    EXPECT_EQ(r->text(), "a_begin sub_b a_end main_end");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

// What a watcher (slrender --watch) polls: every file read from disk, once each, the main one first;
// not the -D text, and still the files read so far when a later #include fails.
TEST(Preprocess, TheFrontEndListsTheFilesItRead) {
    TempDir dir;
    dir.write("a.h", "#ifndef A_H\n#define A_H\n#include \"b.h\"\n#endif\n");
    dir.write("b.h", "#define B 1\n");
    auto main = dir.write("main.sl", "#include \"a.h\"\n#include \"a.h\"\nsurface s() { Ci = B; }\n");
    PreprocessOptions opts;
    opts.defines.push_back({"X", "2"});
    FrontEnd fe;
    ASSERT_TRUE(fe.run_file(main.string(), opts)) << fe.report();
    std::vector<std::string> expect{main.string(), (dir.root / "a.h").string(), (dir.root / "b.h").string()};
    EXPECT_EQ(fe.files_read(), expect);

    auto broken = dir.write("broken.sl", "#include \"b.h\"\n#include \"gone.h\"\nsurface s() {}\n");
    FrontEnd failed;
    EXPECT_FALSE(failed.run_file(broken.string(), {}));
    expect = {broken.string(), (dir.root / "b.h").string()};
    EXPECT_EQ(failed.files_read(), expect);

    FrontEnd text;
    ASSERT_TRUE(text.run_text("memory.sl", "surface s() {}\n", {})) << text.report();
    EXPECT_TRUE(text.files_read().empty());
}

TEST(Preprocess, IncludeThroughIncludeDirs) {
    TempDir dir;
    dir.write("inc/lib.h", "lib_h\n");
    auto main = dir.write("main.sl", "#include \"lib.h\"\n#include <lib.h>\n");
    PreprocessOptions opts;
    opts.include_dirs.push_back((dir.root / "inc").string());
    auto r = pp_file(main, opts);
    EXPECT_EQ(r->text(), "lib_h lib_h");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();

    auto without = pp_file(main);
    EXPECT_EQ(without->diags.error_count(), 2u) << without->rendered();
}

TEST(Preprocess, IncludeNameFromMacros) {
    // C11 6.10.3.5 EXAMPLE 4: "#include xstr(INCFILE(2).h)" includes "vers2.h" (6.10.2p4).
    TempDir dir;
    dir.write("vers2.h", "vers2_included\n");
    auto main = dir.write("main.sl",
                          "#define str(s) # s\n"
                          "#define xstr(s) str(s)\n"
                          "#define INCFILE(n) vers ## n\n"
                          "#include xstr(INCFILE(2).h)\n");
    auto r = pp_file(main);
    EXPECT_EQ(r->text(), "vers2_included");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, MissingIncludeIsAnError) {
    auto r = pp("#include \"no_such_file_here.h\"\n");
    ASSERT_EQ(r->diags.error_count(), 1u) << r->rendered();
    EXPECT_NE(r->first().message.find("no_such_file_here.h"), std::string::npos)
        << r->first().message;
    EXPECT_EQ(r->first().loc.line, 1u);
}

TEST(Preprocess, IncludeCycleIsAnError) {
    TempDir dir;
    dir.write("c1.h", "c1\n#include \"c2.h\"\n");
    dir.write("c2.h", "c2\n#include \"c1.h\"\n");
    auto main = dir.write("main.sl", "#include \"c1.h\"\nafter\n");
    auto r = pp_file(main);
    ASSERT_EQ(r->diags.error_count(), 1u) << r->rendered();
    EXPECT_NE(r->first().message.find("c1.h"), std::string::npos) << r->first().message;
}

TEST(Preprocess, IncludeGuardsAndPragmaOnce) {
    // Each file also includes itself: the guard (or #pragma once) makes that a no-op as well.
    TempDir dir;
    dir.write("guard.h",
              "#ifndef GUARD_H\n#define GUARD_H\nguarded\n#include \"guard.h\"\n#endif\n");
    dir.write("once.h", "#pragma once\nonce_body\n#include \"once.h\"\n");
    auto main = dir.write("main.sl",
                          "#include \"guard.h\"\n#include \"guard.h\"\n"
                          "#include \"once.h\"\n#include \"once.h\"\nend\n");
    auto r = pp_file(main);
    EXPECT_EQ(r->text(), "guarded once_body end");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

// --- command line and predefined macros ----------------------------------------------------------

TEST(Preprocess, CommandLineDefines) {
    PreprocessOptions opts;
    opts.defines = {{"FLAG", ""}, {"SIZE", "42"}};
    auto r = pp("FLAG SIZE\n"
                "#ifdef FLAG\nyes\n#endif\n"
                "#if SIZE == 42\nforty_two\n#endif\n",
                opts);
    EXPECT_EQ(r->text(), "1 42 yes forty_two");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, LineMacro) {
    // 6.10.8.1: __LINE__ is the current source line; in a macro, the line of the macro's use.
    auto r = pp("a __LINE__\n"
                "#define L __LINE__\n"
                "\n"
                "b L\n"
                "#define ID(x) x\n"
                "ID(__LINE__) __LINE__\n");
    EXPECT_EQ(r->text(), "a 1 b 4 6 6");
    EXPECT_EQ(r->diags.error_count(), 0u) << r->rendered();
}

TEST(Preprocess, FileMacro) {
    // 6.10.8.1: __FILE__ is a string literal of the file's name, escaped to be a valid literal.
    auto r = pp("__FILE__\n#define F __FILE__\nF\n");
    EXPECT_EQ(r->text(), R"("t.sl" "t.sl")");
    auto odd = pp("__FILE__\n", {}, R"(we"ird\x.sl)");
    EXPECT_EQ(odd->text(), R"("we\"ird\\x.sl")");
}

// --- #error and unknown directives ---------------------------------------------------------------

TEST(Preprocess, ErrorDirective) {
    auto r = pp("a\n#error this is bad\nb\n");
    EXPECT_EQ(r->text(), "a b");
    ASSERT_EQ(r->diags.error_count(), 1u) << r->rendered();
    EXPECT_NE(r->first().message.find("this is bad"), std::string::npos) << r->first().message;
    EXPECT_EQ(r->first().loc.line, 2u);
}

TEST(Preprocess, UnknownDirectiveIsAnError) {
    // A lone # is the null directive (6.10.7) and is fine.
    auto r = pp("#\n#frobnicate now\nok\n");
    EXPECT_EQ(r->text(), "ok");
    ASSERT_EQ(r->diags.error_count(), 1u) << r->rendered();
    EXPECT_TRUE(has_word(r->first().message, "frobnicate")) << r->first().message;
    EXPECT_EQ(r->first().loc.line, 2u);
}

// --- locations -----------------------------------------------------------------------------------

TEST(Preprocess, LocationsThroughExpansions) {
    auto r = pp("#define BODY   alpha beta\n"  // alpha at column 16, beta at 22
                "x BODY\n"                     // BODY used at column 3
                "#define ID(a) [ a ]\n"        // [ at column 15, ] at 19
                "  ID(gamma)\n"                // ID at column 3, gamma at 6
                "#define OUTER INNER\n"        // INNER at column 15
                "#define INNER deep\n"         // deep at column 15
                "OUTER\n");
    ASSERT_EQ(r->text(), "x alpha beta [ gamma ] deep");
    const auto& out = r->out;
    const SourceManager& sm = r->sm;
    auto at = [](const SourceLoc& l, uint32_t line, uint32_t col) {
        return l.line == line && l.column == col;
    };

    EXPECT_TRUE(at(out[0].loc, 2, 1));
    EXPECT_EQ(out[0].loc.expansion, 0u);

    // Body tokens: spelled in the #define, expanded from BODY, used at 2:3.
    for (size_t i = 1; i <= 2; ++i) {
        ASSERT_NE(out[i].loc.expansion, 0u);
        EXPECT_EQ(sm.expansion(out[i].loc.expansion).name, "BODY");
        EXPECT_TRUE(at(sm.user_loc(out[i].loc), 2, 3));
        EXPECT_EQ(sm.user_loc(out[i].loc).file, out[0].loc.file);
        EXPECT_EQ(sm.user_loc(out[i].loc).expansion, 0u);
    }
    EXPECT_TRUE(at(out[1].loc, 1, 16));
    EXPECT_TRUE(at(out[2].loc, 1, 22));

    // A function-like body's tokens come from ID; the argument keeps its own place at the use.
    ASSERT_NE(out[3].loc.expansion, 0u);
    EXPECT_EQ(sm.expansion(out[3].loc.expansion).name, "ID");
    EXPECT_TRUE(at(out[3].loc, 3, 15));
    EXPECT_TRUE(at(sm.user_loc(out[3].loc), 4, 3));
    EXPECT_EQ(out[4].loc.expansion, 0u);
    EXPECT_TRUE(at(out[4].loc, 4, 6));
    EXPECT_TRUE(at(out[5].loc, 3, 19));

    // Nested: deep comes from INNER, used inside OUTER's body, which was used at 7:1.
    ASSERT_NE(out[6].loc.expansion, 0u);
    const Expansion& inner = sm.expansion(out[6].loc.expansion);
    EXPECT_EQ(inner.name, "INNER");
    EXPECT_TRUE(at(out[6].loc, 6, 15));
    EXPECT_TRUE(at(inner.use_site, 5, 15));
    ASSERT_NE(inner.use_site.expansion, 0u);
    EXPECT_EQ(sm.expansion(inner.use_site.expansion).name, "OUTER");
    EXPECT_TRUE(at(sm.user_loc(out[6].loc), 7, 1));
}

// --- limits --------------------------------------------------------------------------------------

TEST(Preprocess, ExponentialExpansionStops) {
    // A30 would expand to 2^31 tokens; the preprocessor must stop with an error instead.
    std::string text = "#define A0 x x\n";
    for (int i = 1; i <= 30; ++i)
        text += "#define A" + std::to_string(i) + " A" + std::to_string(i - 1) + " A" +
                std::to_string(i - 1) + "\n";
    text += "A30\n";
    auto r = pp(text);
    ASSERT_EQ(r->diags.error_count(), 1u) << r->rendered();
    EXPECT_TRUE(has_word(r->first().message, "tokens")) << r->first().message;
    EXPECT_LE(r->out.size(), PreprocessLimits::kMaxExpandedTokens + 1);
}

TEST(Preprocess, DeeplyNestedCallsStop) {
    std::string text = "#define F(x) x\n";
    for (int i = 0; i < 300; ++i) text += "F(";
    text += "1";
    for (int i = 0; i < 300; ++i) text += ")";
    text += "\n";
    auto r = pp(text);
    ASSERT_EQ(r->diags.error_count(), 1u) << r->rendered();
    EXPECT_TRUE(has_word(r->first().message, "nested")) << r->first().message;
}
