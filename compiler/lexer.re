// The lexer: one re2c scanner that turns source text into tokens for the preprocessor.
#include <cstdint>
#include <cstring>
#include <string>

#include <fmt/format.h>

#include "compiler/diagnostics.h"
#include "compiler/token.h"

namespace mortar {

std::string_view tok_kind_name(TokKind k) {
    switch (k) {
    case TokKind::End: return "end of file";
    case TokKind::Identifier: return "identifier";
    case TokKind::Number: return "number";
    case TokKind::String: return "string";
#define MORTAR_TOK_NAME(name, text) case TokKind::name: return text;
    MORTAR_PUNCTUATORS(MORTAR_TOK_NAME) MORTAR_KEYWORDS(MORTAR_TOK_NAME)
#undef MORTAR_TOK_NAME
    }
    return "token";
}

namespace {

// Decodes one UTF-8 sequence at p (limit excluded); returns its length, or 0 if it is invalid.
size_t utf8_length(const unsigned char* p, const unsigned char* limit, uint32_t& cp) {
    size_t n = p[0] >= 0xF0 ? 4 : p[0] >= 0xE0 ? 3 : p[0] >= 0xC0 ? 2 : 0;
    if (n == 0 || p[0] > 0xF4 || static_cast<size_t>(limit - p) < n) return 0;
    cp = p[0] & (0x7F >> n);
    for (size_t i = 1; i < n; ++i) {
        if ((p[i] & 0xC0) != 0x80) return 0;
        cp = (cp << 6) | (p[i] & 0x3F);
    }
    static constexpr uint32_t kMin[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < kMin[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
    return n;
}

class Scanner {
public:
    Scanner(std::string_view text, uint32_t file, Diagnostics* diags)
        : m_begin(reinterpret_cast<const unsigned char*>(text.data())),
          m_cur(m_begin), m_limit(m_begin + text.size()), m_line_start(m_begin),
          m_file(file), m_diags(diags) {}

    // Scans the next token into `t`; false at the end of the text.
    bool next(Token& t);
    bool at_end() const { return m_cur >= m_limit; }
    bool failed() const { return m_failed; }

private:
    SourceLoc loc_at(const unsigned char* p) const {
        return SourceLoc{m_file, m_line, static_cast<uint32_t>(p - m_line_start + 1), 0};
    }
    void newline(const unsigned char* after) {
        ++m_line;
        m_line_start = after;
        m_at_line_start = true;
    }
    void error(const unsigned char* at, std::string message) {
        m_failed = true;
        if (m_diags) m_diags->error(loc_at(at), std::move(message));
    }
    void emit(Token& t, TokKind k, const unsigned char* start) {
        t.kind = k;
        t.text.assign(reinterpret_cast<const char*>(start), static_cast<size_t>(m_cur - start));
        t.loc = loc_at(start);
        t.at_line_start = m_at_line_start;
        t.space_before = m_space;
        t.hideset = 0;
        m_at_line_start = false;
        m_space = false;
    }
    void skip_block_comment(const unsigned char* start);
    bool scan_string(const unsigned char* start);

    const unsigned char* m_begin;
    const unsigned char* m_cur;
    const unsigned char* m_limit;
    const unsigned char* m_line_start;
    uint32_t m_file;
    uint32_t m_line = 1;
    Diagnostics* m_diags;
    bool m_at_line_start = true;
    bool m_space = false;
    bool m_failed = false;
};

// A comment counts as one space: a newline inside it does not start a new line for directives.
void Scanner::skip_block_comment(const unsigned char* start) {
    SourceLoc at = loc_at(start);
    while (m_cur < m_limit) {
        if (m_cur[0] == '*' && m_cur + 1 < m_limit && m_cur[1] == '/') {
            m_cur += 2;
            return;
        }
        if (*m_cur++ == '\n') {
            ++m_line;
            m_line_start = m_cur;
        }
    }
    m_failed = true;
    if (m_diags) m_diags->error(at, "unterminated '/*' comment");
}

// Scans past the closing quote; an unterminated string stops at the end of its line.
bool Scanner::scan_string(const unsigned char* start) {
    while (m_cur < m_limit && *m_cur != '\n') {
        unsigned char c = *m_cur++;
        if (c == '"') return true;
        if (c == '\\' && m_cur < m_limit && *m_cur != '\n') ++m_cur;
    }
    error(start, "missing terminating '\"' character");
    return false;
}

bool Scanner::next(Token& t) {
    for (;;) {
        const unsigned char* start = m_cur;
        const unsigned char* YYMARKER = nullptr;
        (void)YYMARKER;
        /*!re2c
            re2c:api:style = free-form;
            re2c:define:YYCTYPE = "unsigned char";
            re2c:define:YYCURSOR = m_cur;
            re2c:yyfill:enable = 0;

            digit     = [0-9];
            ident     = [a-zA-Z_][a-zA-Z_0-9]*;
            exponent  = [eE] [+-]? digit+;
            float_lit = (digit+ ("." digit*)? | "." digit+) exponent? [fF]?;  // C's float suffix, as Aqsis reads it
            space     = [ \t\v\f\r]+;

            "\x00" {
                if (start >= m_limit) { m_cur = m_limit; return false; }
                error(start, "null character in source");
                m_space = true;
                continue;
            }
            space           { m_space = true; continue; }
            "\n"            { newline(m_cur); m_space = true; continue; }
            "\\" "\r"? "\n" { ++m_line; m_line_start = m_cur; m_space = true; continue; }
            "//" [^\n\x00]* { m_space = true; continue; }
            "/*"            { skip_block_comment(start); m_space = true; continue; }

            ident     { emit(t, TokKind::Identifier, start); return true; }
            float_lit { emit(t, TokKind::Number, start); return true; }
            ["]       { scan_string(start); emit(t, TokKind::String, start); return true; }

            "("  { emit(t, TokKind::LPAREN, start); return true; }
            ")"  { emit(t, TokKind::RPAREN, start); return true; }
            "{"  { emit(t, TokKind::LBRACE, start); return true; }
            "}"  { emit(t, TokKind::RBRACE, start); return true; }
            "["  { emit(t, TokKind::LBRACKET, start); return true; }
            "]"  { emit(t, TokKind::RBRACKET, start); return true; }
            ";"  { emit(t, TokKind::SEMI, start); return true; }
            ","  { emit(t, TokKind::COMMA, start); return true; }
            "."  { emit(t, TokKind::DOT, start); return true; }
            "^"  { emit(t, TokKind::CARET, start); return true; }
            "+"  { emit(t, TokKind::PLUS, start); return true; }
            "-"  { emit(t, TokKind::MINUS, start); return true; }
            "*"  { emit(t, TokKind::STAR, start); return true; }
            "/"  { emit(t, TokKind::SLASH, start); return true; }
            "="  { emit(t, TokKind::ASSIGN, start); return true; }
            "+=" { emit(t, TokKind::PLUS_ASSIGN, start); return true; }
            "-=" { emit(t, TokKind::MINUS_ASSIGN, start); return true; }
            "*=" { emit(t, TokKind::STAR_ASSIGN, start); return true; }
            "/=" { emit(t, TokKind::SLASH_ASSIGN, start); return true; }
            "==" { emit(t, TokKind::EQ, start); return true; }
            "!=" { emit(t, TokKind::NE, start); return true; }
            "<"  { emit(t, TokKind::LT, start); return true; }
            ">"  { emit(t, TokKind::GT, start); return true; }
            "<=" { emit(t, TokKind::LE, start); return true; }
            ">=" { emit(t, TokKind::GE, start); return true; }
            "&&" { emit(t, TokKind::AND, start); return true; }
            "||" { emit(t, TokKind::OR, start); return true; }
            "!"  { emit(t, TokKind::NOT, start); return true; }
            "?"  { emit(t, TokKind::QUESTION, start); return true; }
            ":"  { emit(t, TokKind::COLON, start); return true; }
            "++" { emit(t, TokKind::INC, start); return true; }
            "--" { emit(t, TokKind::DEC, start); return true; }
            "#"  { emit(t, TokKind::HASH, start); return true; }
            "##" { emit(t, TokKind::HASHHASH, start); return true; }

            [\x80-\xff] {
                uint32_t cp = 0;
                size_t n = utf8_length(start, m_limit, cp);
                if (n == 0) {
                    error(start, fmt::format("invalid byte 0x{:02X} in source (not UTF-8)", *start));
                } else {
                    m_cur = start + n;
                    error(start, fmt::format("unexpected character U+{:04X} in source", cp));
                }
                m_space = true;
                continue;
            }
            * {
                unsigned char c = *start;
                if (c >= 0x20 && c < 0x7F)
                    error(start, fmt::format("unexpected character '{}'", static_cast<char>(c)));
                else
                    error(start, fmt::format("unexpected control character 0x{:02X}", c));
                m_space = true;
                continue;
            }
        */
    }
}

}  // namespace

void lex_file(const SourceManager& sm, uint32_t file, Diagnostics& diags, std::vector<Token>& out) {
    const SourceFile& f = sm.file(file);
    Scanner s(f.text, file, &diags);
    out.reserve(out.size() + f.text.size() / 4 + 1);
    Token t;
    while (!diags.saturated() && s.next(t)) out.push_back(std::move(t));
    Token end;
    end.kind = TokKind::End;
    end.at_line_start = true;
    SourceLoc last{file, static_cast<uint32_t>(f.line_starts.size()), 1, 0};
    last.column = static_cast<uint32_t>(sm.line_text(file, last.line).size() + 1);
    end.loc = last;
    out.push_back(end);
}

bool lex_one(std::string_view text, Token& out) {
    std::string copy(text);  // the scanner reads up to a NUL sentinel
    Scanner s(copy, 0, nullptr);
    Token t;
    if (!s.next(t) || s.failed()) return false;
    Token extra;
    if (s.next(extra) || s.failed()) return false;
    out.kind = t.kind;
    out.text = t.text;
    return true;
}

}  // namespace mortar
