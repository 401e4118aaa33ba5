// Lexer tests: token kinds, spellings and positions, and the errors for malformed text.
#include <gtest/gtest.h>

#include "compiler/diagnostics.h"
#include "compiler/token.h"

using namespace mortar;

namespace {

struct Lexed {
    SourceManager sm;
    Diagnostics diags;
    std::vector<Token> tokens;
};

std::unique_ptr<Lexed> lex(std::string text) {
    auto l = std::make_unique<Lexed>();
    uint32_t f = l->sm.add_file("t.sl", std::move(text));
    lex_file(l->sm, f, l->diags, l->tokens);
    return l;
}

std::string kinds(const std::vector<Token>& ts) {
    std::string out;
    for (const Token& t : ts) {
        if (!out.empty()) out += ' ';
        out += t.kind == TokKind::Identifier ? "id" : t.kind == TokKind::Number ? "num"
             : t.kind == TokKind::String ? "str" : std::string(tok_kind_name(t.kind));
    }
    return out;
}

}  // namespace

TEST(Lexer, PunctuatorsTakeTheLongestMatch) {
    auto l = lex("a+=b==c<=d>=e!=f&&g||h++--##");
    EXPECT_EQ(kinds(l->tokens),
              "id += id == id <= id >= id != id && id || id ++ -- ## end of file");
    EXPECT_EQ(l->diags.error_count(), 0u);
}

TEST(Lexer, NumbersInEveryForm) {
    auto l = lex("1 1.5 .5 1. 1e3 2.5E-2 7e+1");
    ASSERT_EQ(l->tokens.size(), 8u);
    const char* want[] = {"1", "1.5", ".5", "1.", "1e3", "2.5E-2", "7e+1"};
    for (int i = 0; i < 7; ++i) {
        EXPECT_EQ(l->tokens[i].kind, TokKind::Number);
        EXPECT_EQ(l->tokens[i].text, want[i]);
    }
}

TEST(Lexer, FloatSuffixIsPartOfTheNumber) {
    // C's float suffix, which shaders ported from C carry (Aqsis reads it too).
    auto l = lex("0.0f 1.5F 2.f 1e1f .25f");
    ASSERT_EQ(l->tokens.size(), 6u);
    const char* want[] = {"0.0f", "1.5F", "2.f", "1e1f", ".25f"};
    for (int i = 0; i < 5; ++i) {
        EXPECT_EQ(l->tokens[i].kind, TokKind::Number);
        EXPECT_EQ(l->tokens[i].text, want[i]);
    }
    EXPECT_EQ(l->diags.error_count(), 0u);
}

TEST(Lexer, DotBetweenNamesIsAnOperator) {
    auto l = lex("L.N x.5");
    // `L.N` is a dot product; `x.5` is an identifier followed by the number .5.
    EXPECT_EQ(kinds(l->tokens), "id . id id num end of file");
}

TEST(Lexer, KeywordsAreIdentifiersForThePreprocessor) {
    auto l = lex("surface float if");
    EXPECT_EQ(kinds(l->tokens), "id id id end of file");
}

TEST(Lexer, LinesAndColumnsAreOneBased) {
    auto l = lex("a\n  bc\n\tdef");
    ASSERT_EQ(l->tokens.size(), 4u);
    EXPECT_EQ(l->tokens[0].loc.line, 1u);
    EXPECT_EQ(l->tokens[0].loc.column, 1u);
    EXPECT_EQ(l->tokens[1].loc.line, 2u);
    EXPECT_EQ(l->tokens[1].loc.column, 3u);
    EXPECT_EQ(l->tokens[2].loc.line, 3u);
    EXPECT_EQ(l->tokens[2].loc.column, 2u);  // a tab is one byte
    EXPECT_TRUE(l->tokens[1].at_line_start);
    EXPECT_TRUE(l->tokens[1].space_before);
}

TEST(Lexer, CommentsAreSkippedAndCountLines) {
    auto l = lex("a /* one\ntwo */ b // three\nc");
    ASSERT_EQ(kinds(l->tokens), "id id id end of file");
    EXPECT_EQ(l->tokens[1].loc.line, 2u);
    EXPECT_EQ(l->tokens[1].loc.column, 8u);
    EXPECT_FALSE(l->tokens[1].at_line_start);
    EXPECT_EQ(l->tokens[2].loc.line, 3u);
    EXPECT_TRUE(l->tokens[2].at_line_start);
}

TEST(Lexer, LineSpliceJoinsLines) {
    auto l = lex("a \\\nb\nc");
    ASSERT_EQ(l->tokens.size(), 4u);
    EXPECT_FALSE(l->tokens[1].at_line_start);  // b continues a's line for the preprocessor
    EXPECT_EQ(l->tokens[1].loc.line, 2u);
    EXPECT_TRUE(l->tokens[2].at_line_start);
}

TEST(Lexer, StringsKeepTheirEscapes) {
    auto l = lex(R"("a\"b" "")");
    ASSERT_EQ(l->tokens.size(), 3u);
    EXPECT_EQ(l->tokens[0].text, R"("a\"b")");
    EXPECT_EQ(l->tokens[1].text, R"("")");
    EXPECT_EQ(l->diags.error_count(), 0u);
}

TEST(Lexer, UnterminatedStringIsReportedAtItsQuote) {
    auto l = lex("x = \"abc\ny");
    ASSERT_EQ(l->diags.error_count(), 1u);
    EXPECT_EQ(l->diags.all()[0].message, "missing terminating '\"' character");
    EXPECT_EQ(l->diags.all()[0].loc.line, 1u);
    EXPECT_EQ(l->diags.all()[0].loc.column, 5u);
    EXPECT_EQ(l->tokens.back().kind, TokKind::End);
    EXPECT_EQ(l->tokens[l->tokens.size() - 2].text, "y");  // lexing goes on on the next line
}

TEST(Lexer, UnterminatedCommentIsReportedAtItsStart) {
    auto l = lex("a\n  /* never closed\n\n");
    ASSERT_EQ(l->diags.error_count(), 1u);
    EXPECT_EQ(l->diags.all()[0].message, "unterminated '/*' comment");
    EXPECT_EQ(l->diags.all()[0].loc.line, 2u);
    EXPECT_EQ(l->diags.all()[0].loc.column, 3u);
}

TEST(Lexer, StrayCharactersAreEachReported) {
    auto l = lex("a @ b $");
    EXPECT_EQ(kinds(l->tokens), "id id end of file");
    ASSERT_EQ(l->diags.error_count(), 2u);
    EXPECT_EQ(l->diags.all()[0].message, "unexpected character '@'");
    EXPECT_EQ(l->diags.all()[0].loc.column, 3u);
    EXPECT_EQ(l->diags.all()[1].message, "unexpected character '$'");
}

TEST(Lexer, NulAndControlBytesAreErrors) {
    std::string text = "a";
    text.push_back('\0');
    text += "b\x01";
    auto l = lex(text);
    EXPECT_EQ(kinds(l->tokens), "id id end of file");
    ASSERT_EQ(l->diags.error_count(), 2u);
    EXPECT_EQ(l->diags.all()[0].message, "null character in source");
    EXPECT_EQ(l->diags.all()[1].message, "unexpected control character 0x01");
}

TEST(Lexer, Utf8IsNamedAndBadBytesAreShownInHex) {
    // U+00E9 is C3 A9 in UTF-8: one error for the whole character. A lone FF is not UTF-8.
    auto l = lex("a \xC3\xA9 \xFF b");
    ASSERT_EQ(l->diags.error_count(), 2u);
    EXPECT_EQ(l->diags.all()[0].message, "unexpected character U+00E9 in source");
    EXPECT_EQ(l->diags.all()[1].message, "invalid byte 0xFF in source (not UTF-8)");
    EXPECT_EQ(kinds(l->tokens), "id id end of file");
}

TEST(Lexer, OverlongUtf8IsRejected) {
    // C0 80 would be an overlong NUL: two invalid bytes, not a character.
    auto l = lex("\xC0\x80");
    EXPECT_EQ(l->diags.error_count(), 2u);
}

TEST(Lexer, LexOneAcceptsExactlyOneToken) {
    Token t;
    EXPECT_TRUE(lex_one("ab", t));
    EXPECT_EQ(t.kind, TokKind::Identifier);
    EXPECT_TRUE(lex_one("+=", t));
    EXPECT_EQ(t.kind, TokKind::PLUS_ASSIGN);
    EXPECT_FALSE(lex_one("a b", t));
    EXPECT_FALSE(lex_one("", t));
    EXPECT_FALSE(lex_one("@", t));
    EXPECT_FALSE(lex_one("+-", t));
}
