// The parser's token source (preprocessed tokens to bison symbols), node builders and driver.
#include "compiler/parse.h"

#include <cmath>
#include <cstdlib>
#include <string_view>
#include <unordered_map>

#include <fmt/format.h>

#include "parser.hpp"

namespace mortar {

using yy::Parser;

namespace {

TokKind keyword(std::string_view s) {
    static const std::unordered_map<std::string_view, TokKind> table = {
#define MORTAR_KW_ROW(name, text) {text, TokKind::name},
        MORTAR_KEYWORDS(MORTAR_KW_ROW)
#undef MORTAR_KW_ROW
    };
    auto it = table.find(s);
    return it == table.end() ? TokKind::Identifier : it->second;
}

// The end of a token on its line, for the location's end.
SourceRange range_of(const Token& t) {
    SourceRange r{t.loc, t.loc};
    r.end.column += static_cast<uint32_t>(t.text.size());
    return r;
}

// Decodes a string literal's escapes; the literal keeps its quotes in the token.
std::string decode_string(const Token& t, Diagnostics& diags) {
    std::string_view s = t.text;
    if (s.size() >= 2 && s.back() == '"') s = s.substr(1, s.size() - 2);
    else if (!s.empty()) s = s.substr(1);
    std::string out;
    for (size_t i = 0; i < s.size(); ++i) {
        char c = s[i];
        if (c != '\\' || i + 1 == s.size()) {
            out.push_back(c);
            continue;
        }
        char e = s[++i];
        switch (e) {
        case 'n': out.push_back('\n'); break;
        case 't': out.push_back('\t'); break;
        case 'r': out.push_back('\r'); break;
        case 'a': out.push_back('\a'); break;
        case 'b': out.push_back('\b'); break;
        case 'f': out.push_back('\f'); break;
        case 'v': out.push_back('\v'); break;
        case '\\': out.push_back('\\'); break;
        case '"': out.push_back('"'); break;
        case '\'': out.push_back('\''); break;
        case 'x': {
            unsigned v = 0;
            size_t n = 0;
            while (n < 2 && i + 1 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1]))) {
                char h = s[++i];
                v = v * 16 + static_cast<unsigned>(std::isdigit(static_cast<unsigned char>(h)) ? h - '0' : (h | 0x20) - 'a' + 10);
                ++n;
            }
            if (n == 0) diags.warning(t.loc, "'\\x' used with no following hex digits");
            out.push_back(static_cast<char>(v));
            break;
        }
        default:
            if (e >= '0' && e <= '7') {
                unsigned v = static_cast<unsigned>(e - '0');
                for (int n = 0; n < 2 && i + 1 < s.size() && s[i + 1] >= '0' && s[i + 1] <= '7'; ++n)
                    v = v * 8 + static_cast<unsigned>(s[++i] - '0');
                out.push_back(static_cast<char>(v & 0xFF));
            } else {
                diags.warning(t.loc, fmt::format("unknown escape sequence '\\{}'", e));
                out.push_back(e);
            }
        }
    }
    return out;
}

bool is_shader_kind(TokKind k) {
    return k == TokKind::SURFACE || k == TokKind::DISPLACEMENT || k == TokKind::LIGHT ||
           k == TokKind::VOLUME || k == TokKind::IMAGER;
}

bool is_type_word(const Token& t) {
    if (t.kind != TokKind::Identifier) return false;
    switch (keyword(t.text)) {
    case TokKind::FLOAT: case TokKind::COLOR: case TokKind::POINT: case TokKind::VECTOR:
    case TokKind::NORMAL: case TokKind::MATRIX: case TokKind::STRING: case TokKind::VOID: return true;
    default: return false;
    }
}

// Classic shaders name variables and functions after shader kinds (`color light = ...`, `float
// surface`), so a shader-kind word (the token just handed out) is a keyword only where a shader can
// start: before a name and its '(', or outside every bracket and not after a type. Elsewhere it is
// a name, the message-passing calls surface() and displacement() among them.
bool starts_shader(const ParseContext& ctx) {
    size_t at = ctx.pos;  // the token after the keyword
    if (at + 1 < ctx.tokens.size()) {
        const Token& name = ctx.tokens[at];
        if (name.kind == TokKind::Identifier && keyword(name.text) == TokKind::Identifier &&
            ctx.tokens[at + 1].kind == TokKind::LPAREN)
            return true;
    }
    return ctx.bracket_depth == 0 && (at < 2 || !is_type_word(ctx.tokens[at - 2]));
}

}  // namespace

namespace yy {

Parser::symbol_type yylex(ParseContext& ctx) {
    if (ctx.fatal || ctx.pos >= ctx.tokens.size()) return Parser::make_END(SourceRange{});
    const Token& t = ctx.tokens[ctx.pos++];
    ctx.last = &t;
    SourceRange loc = range_of(t);
    switch (t.kind) {
    case TokKind::End: return Parser::make_END(loc);
    case TokKind::Identifier: {
        TokKind k = keyword(t.text);
        if (k == TokKind::Identifier || (is_shader_kind(k) && !starts_shader(ctx))) return Parser::make_IDENT(t.text, loc);
        switch (k) {
#define MORTAR_KW_CASE(name, text) \
    case TokKind::name: return Parser::symbol_type(Parser::token::TOK_##name, loc);
            MORTAR_KEYWORDS(MORTAR_KW_CASE)
#undef MORTAR_KW_CASE
        default: break;
        }
        return Parser::make_IDENT(t.text, loc);
    }
    case TokKind::Number: {
        // Too large is what rounds to infinity as a float (at or beyond FLT_MAX plus half an ulp),
        // so FLT_MAX as <float.h> writes it, 3.40282347e+38, is a valid literal.
        double v = std::strtod(t.text.c_str(), nullptr);
        if (std::isinf(std::strtof(t.text.c_str(), nullptr)) || std::isinf(v))
            ctx.diags.error(t.loc, fmt::format("number '{}' is too large for a float", t.text));
        return Parser::make_NUMBER(v, loc);
    }
    case TokKind::String: return Parser::make_STRING_LIT(decode_string(t, ctx.diags), loc);
    case TokKind::LPAREN:
    case TokKind::LBRACKET:
    case TokKind::LBRACE:
        if (++ctx.bracket_depth > ParseLimits::kMaxBracketDepth) {
            ctx.diags.error(t.loc, fmt::format("brackets nested more than {} deep",
                                               ParseLimits::kMaxBracketDepth));
            ctx.fatal = true;
            return Parser::make_END(loc);
        }
        break;
    case TokKind::RPAREN:
    case TokKind::RBRACKET:
    case TokKind::RBRACE:
        if (ctx.bracket_depth > 0) --ctx.bracket_depth;
        break;
    default: break;
    }
    switch (t.kind) {
#define MORTAR_PUNCT_CASE(name, text) \
    case TokKind::name: return Parser::symbol_type(Parser::token::TOK_##name, loc);
        MORTAR_PUNCTUATORS(MORTAR_PUNCT_CASE)
#undef MORTAR_PUNCT_CASE
    default: break;
    }
    return Parser::make_END(loc);
}

}  // namespace yy

bool ParseContext::check_depth(int depth, SourceLoc loc) {
    if (depth <= ParseLimits::kMaxTreeDepth) return true;
    if (!fatal)
        diags.error(loc, fmt::format("expression or statement nested more than {} deep",
                                     ParseLimits::kMaxTreeDepth));
    fatal = true;
    return false;
}

ExprPtr make_expr(ExprKind kind, SourceLoc loc) {
    auto e = std::make_unique<Expr>();
    e->kind = kind;
    e->loc = loc;
    return e;
}

ExprPtr make_unary(ExprKind kind, TokKind op, SourceLoc loc, ExprPtr a) {
    auto e = make_expr(kind, loc);
    e->op = op;
    e->depth = a->depth + 1;
    e->args.push_back(std::move(a));
    return e;
}

ExprPtr make_binary(ExprKind kind, TokKind op, SourceLoc loc, ExprPtr a, ExprPtr b) {
    auto e = make_expr(kind, loc);
    e->op = op;
    e->depth = std::max(a->depth, b->depth) + 1;
    e->args.push_back(std::move(a));
    e->args.push_back(std::move(b));
    return e;
}

StmtPtr make_stmt(StmtKind kind, SourceLoc loc) {
    auto s = std::make_unique<Stmt>();
    s->kind = kind;
    s->loc = loc;
    return s;
}

int depth_over(const std::vector<ExprPtr>& es) {
    int d = 0;
    for (const auto& e : es) d = std::max(d, e->depth);
    return d;
}

int depth_over(const std::vector<StmtPtr>& ss) {
    int d = 0;
    for (const auto& s : ss) d = std::max(d, s->depth);
    return d;
}

std::vector<VarDecl> resolve_formals(std::vector<FormalItem> items, Diagnostics& diags) {
    std::vector<VarDecl> out;
    TypeSpec current;
    bool have = false;
    for (auto& item : items) {
        if (item.has_type) {
            current = item.spec;
            have = true;
        } else if (!have || item.after_semicolon) {
            diags.error(item.decl.loc, fmt::format("expected a type before parameter '{}'", item.decl.name));
            have = true;
        }
        item.decl.spec = current;
        out.push_back(std::move(item.decl));
    }
    return out;
}

void parse_program(ParseContext& ctx) {
    Parser parser(ctx);
    parser.parse();
}

}  // namespace mortar
