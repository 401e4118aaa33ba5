// The preprocessor: #define/#undef/#include/#if..., and macro expansion with hide sets (Prosser's
// algorithm), so self-referential and mutually recursive macros stop as C specifies.
#include "compiler/preprocess.h"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

#include <fmt/format.h>

namespace mortar {

bool read_file(const std::string& path, std::string& text, std::string& error) {
    std::error_code ec;
    auto status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status)) {
        error = "no such file or directory";
        return false;
    }
    if (std::filesystem::is_directory(status)) {
        error = "is a directory";
        return false;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        error = "cannot open file";
        return false;
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) {
        error = "read error";
        return false;
    }
    text = std::move(ss).str();
    if (text.size() > PreprocessLimits::kMaxFileBytes) {
        error = fmt::format("file is too large ({} bytes; the limit is {})", text.size(),
                            PreprocessLimits::kMaxFileBytes);
        return false;
    }
    return true;
}

namespace {

struct Macro {
    std::string name;
    bool function_like = false;
    bool variadic = false;
    std::vector<std::string> params;  // a variadic macro's last parameter is __VA_ARGS__
    std::vector<Token> body;
    SourceLoc def_loc;

    int param_index(const Token& t) const {
        if (t.kind != TokKind::Identifier) return -1;
        for (size_t i = 0; i < params.size(); ++i)
            if (params[i] == t.text) return static_cast<int>(i);
        return -1;
    }
};

struct Conditional {
    SourceLoc loc;
    bool parent_active;
    bool active;     // this group's tokens are kept
    bool taken;      // some group of this #if chain was kept
    bool seen_else;
};

struct FileFrame {
    uint32_t file;
    std::vector<Token> tokens;
    size_t pos = 0;
    size_t cond_base = 0;
    std::string dir;
    std::string canonical;
};

// Where expansion reads its tokens: pushed-back expansion output first, then (for the main
// stream) the current file.
struct Stream {
    std::vector<Token> pending;  // a stack: back() is the next token
    bool file_backed = false;
};

class Preprocessor {
public:
    Preprocessor(const PreprocessOptions& options, SourceManager& sm, Diagnostics& diags)
        : m_options(options), m_sm(sm), m_diags(diags) {
        m_hidesets.emplace_back();
        m_hideset_ids[{}] = 0;
    }

    void run(uint32_t main_file, std::vector<Token>& out);

private:
    // Token sources.
    bool next(Stream& s, Token& t, const Token& owner);
    bool peek_lparen(const Stream& s) const;
    void push_front(Stream& s, std::vector<Token>& tokens);

    // Expansion.
    bool try_expand(const Token& t, Stream& s);
    std::vector<Token> substitute(const Macro& m, const std::vector<std::vector<Token>>& args,
                                  uint32_t hs, SourceLoc use_site);
    std::vector<Token> expand_list(const std::vector<Token>& tokens);
    Token stringize(const std::vector<Token>& arg, SourceLoc loc) const;
    void paste(std::vector<Token>& res, const Token& rhs, SourceLoc where);

    // Hide sets: interned sorted lists of macro-name ids.
    uint32_t name_id(const std::string& name);
    uint32_t intern(std::vector<uint32_t> set);
    bool hs_contains(uint32_t hs, uint32_t id) const;
    uint32_t hs_add(uint32_t hs, uint32_t id);
    uint32_t hs_union(uint32_t a, uint32_t b);
    uint32_t hs_intersect(uint32_t a, uint32_t b);

    // Directives.
    void directive(const Token& hash);
    void do_define(const std::vector<Token>& line);
    void do_undef(const std::vector<Token>& line);
    void do_include(const std::vector<Token>& line);
    void do_if(const std::vector<Token>& line, const std::string& kind);
    bool eval_condition(const std::vector<Token>& line);
    bool push_file(const std::string& path, const std::string& canonical, SourceLoc from);
    void end_of_file();
    bool active() const { return m_conds.empty() || m_conds.back().active; }
    void too_many_tokens(SourceLoc loc);

    const PreprocessOptions& m_options;
    SourceManager& m_sm;
    Diagnostics& m_diags;
    std::unordered_map<std::string, Macro> m_macros;
    std::unordered_map<std::string, uint32_t> m_name_ids;
    std::vector<std::vector<uint32_t>> m_hidesets;
    std::map<std::vector<uint32_t>, uint32_t> m_hideset_ids;
    std::vector<FileFrame> m_frames;
    std::vector<Conditional> m_conds;
    std::set<std::string> m_pragma_once;
    Stream m_main{{}, true};
    size_t m_arg_depth = 0;
    size_t m_expanded = 0;
    bool m_stop = false;
};

// --- hide sets -----------------------------------------------------------------------------------

uint32_t Preprocessor::name_id(const std::string& name) {
    auto [it, added] = m_name_ids.try_emplace(name, static_cast<uint32_t>(m_name_ids.size()));
    return it->second;
}

uint32_t Preprocessor::intern(std::vector<uint32_t> set) {
    auto it = m_hideset_ids.find(set);
    if (it != m_hideset_ids.end()) return it->second;
    uint32_t id = static_cast<uint32_t>(m_hidesets.size());
    m_hidesets.push_back(set);
    m_hideset_ids.emplace(std::move(set), id);
    return id;
}

bool Preprocessor::hs_contains(uint32_t hs, uint32_t id) const {
    const auto& s = m_hidesets[hs];
    return std::binary_search(s.begin(), s.end(), id);
}

uint32_t Preprocessor::hs_add(uint32_t hs, uint32_t id) {
    if (hs_contains(hs, id)) return hs;
    std::vector<uint32_t> s = m_hidesets[hs];
    s.insert(std::lower_bound(s.begin(), s.end(), id), id);
    return intern(std::move(s));
}

uint32_t Preprocessor::hs_union(uint32_t a, uint32_t b) {
    if (a == 0 || a == b) return b;
    if (b == 0) return a;
    std::vector<uint32_t> s;
    std::set_union(m_hidesets[a].begin(), m_hidesets[a].end(), m_hidesets[b].begin(),
                   m_hidesets[b].end(), std::back_inserter(s));
    return intern(std::move(s));
}

uint32_t Preprocessor::hs_intersect(uint32_t a, uint32_t b) {
    if (a == b) return a;
    if (a == 0 || b == 0) return 0;
    std::vector<uint32_t> s;
    std::set_intersection(m_hidesets[a].begin(), m_hidesets[a].end(), m_hidesets[b].begin(),
                          m_hidesets[b].end(), std::back_inserter(s));
    return intern(std::move(s));
}

// --- token sources -------------------------------------------------------------------------------

// Reads the next token of a macro call's argument list; a file end or a directive line ends it.
bool Preprocessor::next(Stream& s, Token& t, const Token& owner) {
    if (!s.pending.empty()) {
        t = std::move(s.pending.back());
        s.pending.pop_back();
        return true;
    }
    if (!s.file_backed) return false;
    FileFrame& f = m_frames.back();
    const Token& ft = f.tokens[f.pos];
    if (ft.kind == TokKind::End) return false;
    if (ft.kind == TokKind::HASH && ft.at_line_start) {
        m_diags.error(ft.loc, fmt::format("preprocessing directive inside the arguments of macro '{}'",
                                          owner.text));
        return false;
    }
    t = ft;
    ++f.pos;
    return true;
}

bool Preprocessor::peek_lparen(const Stream& s) const {
    if (!s.pending.empty()) return s.pending.back().kind == TokKind::LPAREN;
    if (!s.file_backed) return false;
    const FileFrame& f = m_frames.back();
    return f.tokens[f.pos].kind == TokKind::LPAREN;
}

void Preprocessor::push_front(Stream& s, std::vector<Token>& tokens) {
    for (auto it = tokens.rbegin(); it != tokens.rend(); ++it) s.pending.push_back(std::move(*it));
}

void Preprocessor::too_many_tokens(SourceLoc loc) {
    if (m_stop) return;
    m_diags.error(loc, fmt::format("macro expansion produced more than {} tokens; stopping",
                                   PreprocessLimits::kMaxExpandedTokens));
    m_stop = true;
}

// --- expansion -----------------------------------------------------------------------------------

bool Preprocessor::try_expand(const Token& t, Stream& s) {
    if (m_stop) return false;
    if (t.text == "__LINE__" || t.text == "__FILE__") {
        SourceLoc u = m_sm.user_loc(t.loc);
        Token r = t;
        if (t.text == "__LINE__") {
            r.kind = TokKind::Number;
            r.text = std::to_string(u.line);
        } else {
            r.kind = TokKind::String;
            std::string path = m_sm.file(u.file).path, quoted = "\"";
            for (char c : path) {
                if (c == '"' || c == '\\') quoted.push_back('\\');
                quoted.push_back(c);
            }
            r.text = quoted + "\"";
        }
        r.hideset = hs_add(t.hideset, name_id(t.text));
        s.pending.push_back(std::move(r));
        return true;
    }
    auto it = m_macros.find(t.text);
    if (it == m_macros.end()) return false;
    const Macro& m = it->second;
    uint32_t id = name_id(m.name);
    if (hs_contains(t.hideset, id)) return false;

    std::vector<Token> result;
    if (!m.function_like) {
        result = substitute(m, {}, hs_add(t.hideset, id), t.loc);
    } else {
        if (!peek_lparen(s)) return false;
        Token tok;
        next(s, tok, t);  // the '('
        std::vector<std::vector<Token>> args(1);
        int depth = 0;
        Token rparen;
        bool closed = false;
        while (next(s, tok, t)) {
            if (depth == 0 && tok.kind == TokKind::RPAREN) {
                rparen = tok;
                closed = true;
                break;
            }
            if (depth == 0 && tok.kind == TokKind::COMMA &&
                !(m.variadic && args.size() == m.params.size())) {
                args.emplace_back();
                continue;
            }
            if (tok.kind == TokKind::LPAREN) ++depth;
            if (tok.kind == TokKind::RPAREN) --depth;
            args.back().push_back(std::move(tok));
        }
        if (!closed) {
            auto& d = m_diags.error(t.loc, fmt::format("unterminated argument list invoking macro '{}'", m.name));
            d.notes.push_back({m.def_loc, fmt::format("macro '{}' defined here", m.name)});
            return true;
        }
        size_t want = m.params.size();
        if (want == 0 && args.size() == 1 && args[0].empty()) args.clear();
        if (m.variadic && args.size() + 1 == want) args.emplace_back();
        if (args.size() != want) {
            std::string msg =
                args.size() < want
                    ? fmt::format("macro '{}' requires {} argument{}, but only {} given", m.name,
                                  want, want == 1 ? "" : "s", args.size())
                    : fmt::format("macro '{}' passed {} arguments, but takes just {}", m.name,
                                  args.size(), want);
            auto& d = m_diags.error(t.loc, msg);
            d.notes.push_back({m.def_loc, fmt::format("macro '{}' defined here", m.name)});
            return true;
        }
        result = substitute(m, args, hs_add(hs_intersect(t.hideset, rparen.hideset), id), t.loc);
    }
    m_expanded += result.size();
    if (m_expanded > PreprocessLimits::kMaxExpandedTokens ||
        s.pending.size() > PreprocessLimits::kMaxExpandedTokens) {
        too_many_tokens(t.loc);
        return true;
    }
    push_front(s, result);
    return true;
}

Token Preprocessor::stringize(const std::vector<Token>& arg, SourceLoc loc) const {
    std::string text = "\"";
    for (size_t i = 0; i < arg.size(); ++i) {
        if (i > 0 && arg[i].space_before) text.push_back(' ');
        if (arg[i].kind == TokKind::String) {
            for (char c : arg[i].text) {
                if (c == '"' || c == '\\') text.push_back('\\');
                text.push_back(c);
            }
        } else {
            text += arg[i].text;
        }
    }
    text.push_back('"');
    Token t;
    t.kind = TokKind::String;
    t.text = std::move(text);
    t.loc = loc;
    return t;
}

void Preprocessor::paste(std::vector<Token>& res, const Token& rhs, SourceLoc where) {
    Token& lhs = res.back();
    Token made;
    std::string joined = lhs.text + rhs.text;
    if (!lex_one(joined, made)) {
        m_diags.error(where, fmt::format("pasting '{}' and '{}' does not give a valid token",
                                         lhs.text, rhs.text));
        res.push_back(rhs);
        return;
    }
    lhs.kind = made.kind;
    lhs.text = std::move(joined);
}

// An empty argument next to '##' stands as a placemarker (C11 6.10.3.3): pasting it to a token
// gives that token, two of them give another placemarker, and the leftovers are removed at the end.
static bool is_placemarker(const Token& t) { return t.kind == TokKind::End; }

std::vector<Token> Preprocessor::substitute(const Macro& m,
                                            const std::vector<std::vector<Token>>& args,
                                            uint32_t hs, SourceLoc use_site) {
    uint32_t exp = m_sm.add_expansion(m.name, use_site);
    auto in_expansion = [exp](Token t) {
        t.loc.expansion = exp;
        return t;
    };
    std::vector<Token> res;
    const auto& body = m.body;
    for (size_t i = 0; i < body.size(); ++i) {
        const Token& b = body[i];
        if (m.function_like && b.kind == TokKind::HASH && i + 1 < body.size() &&
            m.param_index(body[i + 1]) >= 0) {
            Token s = stringize(args[m.param_index(body[i + 1])], in_expansion(b).loc);
            s.space_before = b.space_before;
            res.push_back(std::move(s));
            ++i;
            continue;
        }
        if (b.kind == TokKind::HASHHASH && !res.empty() && i + 1 < body.size()) {
            const Token& r = body[++i];
            int p = m.param_index(r);
            std::vector<Token> rhs = p >= 0 ? args[p] : std::vector<Token>{in_expansion(r)};
            if (rhs.empty()) continue;  // pasting a placemarker leaves the left side as it is
            if (is_placemarker(res.back()))
                res.back() = rhs[0];
            else
                paste(res, rhs[0], in_expansion(b).loc);
            res.insert(res.end(), rhs.begin() + 1, rhs.end());
            continue;
        }
        int p = m.param_index(b);
        if (p >= 0) {
            bool next_is_paste = i + 1 < body.size() && body[i + 1].kind == TokKind::HASHHASH;
            std::vector<Token> value = next_is_paste ? args[p] : expand_list(args[p]);
            if (value.empty()) {
                if (next_is_paste) res.push_back(Token{});
                continue;
            }
            value[0].space_before = b.space_before;
            res.insert(res.end(), std::make_move_iterator(value.begin()),
                       std::make_move_iterator(value.end()));
            continue;
        }
        res.push_back(in_expansion(b));
    }
    std::erase_if(res, is_placemarker);
    for (Token& t : res) {
        t.hideset = hs_union(t.hideset, hs);
        t.at_line_start = false;
    }
    return res;
}

std::vector<Token> Preprocessor::expand_list(const std::vector<Token>& tokens) {
    std::vector<Token> out;
    if (m_arg_depth >= PreprocessLimits::kMaxArgNesting) {
        if (!tokens.empty() && !m_stop) {
            m_diags.error(tokens[0].loc, fmt::format("macro calls nested more than {} deep in arguments",
                                                     PreprocessLimits::kMaxArgNesting));
            m_stop = true;
        }
        return tokens;
    }
    ++m_arg_depth;
    Stream s;
    s.pending.assign(tokens.rbegin(), tokens.rend());
    Token t;
    while (!m_stop && next(s, t, t)) {
        if (t.kind == TokKind::Identifier && try_expand(t, s)) continue;
        out.push_back(std::move(t));
    }
    --m_arg_depth;
    return out;
}

// --- directives ----------------------------------------------------------------------------------

void Preprocessor::directive(const Token& hash) {
    FileFrame& f = m_frames.back();
    std::vector<Token> line;
    while (f.tokens[f.pos].kind != TokKind::End && !f.tokens[f.pos].at_line_start)
        line.push_back(f.tokens[f.pos++]);
    if (line.empty()) return;  // the null directive
    const Token& name = line[0];
    const std::string& d = name.text;
    if (name.kind == TokKind::Identifier &&
        (d == "if" || d == "ifdef" || d == "ifndef" || d == "elif" || d == "else" || d == "endif")) {
        do_if(line, d);
        return;
    }
    if (!active()) return;
    if (name.kind != TokKind::Identifier) {
        m_diags.error(name.loc, "invalid preprocessing directive");
        return;
    }
    if (d == "define") {
        do_define(line);
    } else if (d == "undef") {
        do_undef(line);
    } else if (d == "include") {
        do_include(line);
    } else if (d == "error" || d == "warning") {
        std::string msg;
        for (size_t i = 1; i < line.size(); ++i) {
            if (i > 1 && line[i].space_before) msg.push_back(' ');
            msg += line[i].text;
        }
        if (d == "error")
            m_diags.error(hash.loc, "#error " + msg);
        else
            m_diags.warning(hash.loc, "#warning " + msg);
    } else if (d == "pragma") {
        if (line.size() >= 2 && line[1].text == "once") m_pragma_once.insert(m_frames.back().canonical);
    } else if (d == "line") {
        // Accepted and ignored: diagnostics keep the physical line.
    } else {
        m_diags.error(name.loc, fmt::format("invalid preprocessing directive '#{}'", d));
    }
}

bool same_body(const Macro& a, const Macro& b) {
    if (a.function_like != b.function_like || a.variadic != b.variadic || a.params != b.params ||
        a.body.size() != b.body.size())
        return false;
    for (size_t i = 0; i < a.body.size(); ++i) {
        if (a.body[i].kind != b.body[i].kind || a.body[i].text != b.body[i].text) return false;
        if (i > 0 && a.body[i].space_before != b.body[i].space_before) return false;
    }
    return true;
}

void Preprocessor::do_define(const std::vector<Token>& line) {
    if (line.size() < 2 || line[1].kind != TokKind::Identifier) {
        m_diags.error(line.size() < 2 ? line[0].loc : line[1].loc,
                      line.size() < 2 ? "macro name missing" : "macro name must be an identifier");
        return;
    }
    Macro m;
    m.name = line[1].text;
    m.def_loc = line[1].loc;
    if (m.name == "defined" || m.name == "__LINE__" || m.name == "__FILE__") {
        m_diags.error(line[1].loc, fmt::format("'{}' cannot be used as a macro name", m.name));
        return;
    }
    size_t i = 2;
    if (i < line.size() && line[i].kind == TokKind::LPAREN && !line[i].space_before) {
        m.function_like = true;
        ++i;
        bool closed = false;
        if (i < line.size() && line[i].kind == TokKind::RPAREN) {
            closed = true;
            ++i;
        }
        while (!closed && i < line.size()) {
            if (i + 2 < line.size() && line[i].kind == TokKind::DOT &&
                line[i + 1].kind == TokKind::DOT && line[i + 2].kind == TokKind::DOT) {
                m.variadic = true;
                m.params.push_back("__VA_ARGS__");
                i += 3;
                if (i < line.size() && line[i].kind == TokKind::RPAREN) {
                    closed = true;
                    ++i;
                }
                break;
            }
            if (line[i].kind != TokKind::Identifier) {
                m_diags.error(line[i].loc, "invalid token in macro parameter list");
                return;
            }
            if (m.param_index(line[i]) >= 0) {
                m_diags.error(line[i].loc, fmt::format("duplicate macro parameter '{}'", line[i].text));
                return;
            }
            m.params.push_back(line[i].text);
            ++i;
            if (i < line.size() && line[i].kind == TokKind::RPAREN) {
                closed = true;
                ++i;
            } else if (i < line.size() && line[i].kind == TokKind::COMMA) {
                ++i;
            } else {
                break;
            }
        }
        if (!closed) {
            m_diags.error(i < line.size() ? line[i].loc : line.back().loc,
                          "missing ')' in macro parameter list");
            return;
        }
    }
    m.body.assign(line.begin() + static_cast<long>(i), line.end());
    for (Token& t : m.body) t.at_line_start = false;
    if (!m.body.empty() && (m.body.front().kind == TokKind::HASHHASH ||
                            m.body.back().kind == TokKind::HASHHASH)) {
        const Token& bad = m.body.front().kind == TokKind::HASHHASH ? m.body.front() : m.body.back();
        m_diags.error(bad.loc, "'##' cannot appear at either end of a macro expansion");
        return;
    }
    if (m.function_like) {
        for (size_t k = 0; k < m.body.size(); ++k) {
            if (m.body[k].kind == TokKind::HASH &&
                (k + 1 >= m.body.size() || m.param_index(m.body[k + 1]) < 0)) {
                m_diags.error(m.body[k].loc, "'#' is not followed by a macro parameter");
                return;
            }
        }
    }
    auto it = m_macros.find(m.name);
    if (it != m_macros.end()) {
        if (same_body(it->second, m)) return;
        auto& d = m_diags.error(m.def_loc, fmt::format("'{}' macro redefined", m.name));
        d.notes.push_back({it->second.def_loc, "previous definition is here"});
        return;
    }
    std::string name = m.name;
    m_macros.emplace(std::move(name), std::move(m));
}

void Preprocessor::do_undef(const std::vector<Token>& line) {
    if (line.size() < 2 || line[1].kind != TokKind::Identifier) {
        m_diags.error(line.size() < 2 ? line[0].loc : line[1].loc, "macro name missing");
        return;
    }
    m_macros.erase(line[1].text);
}

void Preprocessor::do_include(const std::vector<Token>& raw) {
    std::vector<Token> line(raw.begin() + 1, raw.end());
    if (!line.empty() && line[0].kind == TokKind::Identifier) line = expand_list(line);
    std::string name;
    bool angled = false;
    SourceLoc where = line.empty() ? raw[0].loc : line[0].loc;
    if (!line.empty() && line[0].kind == TokKind::String && line[0].text.size() >= 2 &&
        line[0].text.back() == '"') {
        name = line[0].text.substr(1, line[0].text.size() - 2);
    } else if (!line.empty() && line[0].kind == TokKind::LT) {
        angled = true;
        size_t i = 1;
        for (; i < line.size() && line[i].kind != TokKind::GT; ++i) {
            if (i > 1 && line[i].space_before) name.push_back(' ');
            name += line[i].text;
        }
        if (i == line.size()) name.clear();
    }
    if (name.empty()) {
        m_diags.error(where, "expected \"FILENAME\" or <FILENAME> after '#include'");
        return;
    }
    namespace fs = std::filesystem;
    std::vector<std::string> candidates;
    if (fs::path(name).is_absolute()) {
        candidates.push_back(name);
    } else {
        if (!angled) candidates.push_back((fs::path(m_frames.back().dir) / name).string());
        for (const auto& d : m_options.include_dirs) candidates.push_back((fs::path(d) / name).string());
    }
    std::error_code ec;
    std::string refused;
    for (const auto& c : candidates) {
        if (m_options.include_policy) {
            std::string why = m_options.include_policy(name, c);
            if (!why.empty()) {
                if (refused.empty()) refused = std::move(why);
                continue;
            }
        }
        if (!fs::is_regular_file(c, ec)) continue;
        std::string canonical = fs::weakly_canonical(c, ec).string();
        if (m_pragma_once.count(canonical)) return;
        if (m_frames.size() >= PreprocessLimits::kMaxIncludeDepth) {
            m_diags.error(where, fmt::format("#include nested more than {} deep",
                                             PreprocessLimits::kMaxIncludeDepth));
            m_stop = true;
            return;
        }
        push_file(c, canonical, where);
        return;
    }
    if (!refused.empty()) {
        m_diags.error(where, fmt::format("#include \"{}\": {}", name, refused));
        return;
    }
    m_diags.error(where, fmt::format("'{}' file not found", name));
}

bool Preprocessor::push_file(const std::string& path, const std::string& canonical, SourceLoc from) {
    std::string text, why;
    if (!read_file(path, text, why)) {
        m_diags.error(from, fmt::format("cannot read '{}': {}", path, why));
        return false;
    }
    uint32_t file = m_sm.add_file(path, std::move(text), true);
    FileFrame frame;
    frame.file = file;
    frame.dir = std::filesystem::path(path).parent_path().string();
    frame.canonical = canonical;
    frame.cond_base = m_conds.size();
    lex_file(m_sm, file, m_diags, frame.tokens);
    bool on_stack = false;
    for (const auto& f : m_frames) on_stack |= f.canonical == canonical && !canonical.empty();
    if (on_stack) {
        // Re-entering a file is harmless only if an include guard that is already defined will
        // skip all of it.
        const auto& t = frame.tokens;
        bool guarded = t.size() > 3 && t[0].kind == TokKind::HASH && t[1].text == "ifndef" &&
                       m_macros.count(t[2].text);
        if (!guarded) {
            m_diags.error(from, fmt::format("#include cycle: '{}' includes itself", path));
            return false;
        }
    }
    m_frames.push_back(std::move(frame));
    return true;
}

void Preprocessor::end_of_file() {
    FileFrame& f = m_frames.back();
    while (m_conds.size() > f.cond_base) {
        m_diags.error(m_conds.back().loc, "unterminated conditional directive");
        m_conds.pop_back();
    }
    m_frames.pop_back();
}

void Preprocessor::do_if(const std::vector<Token>& line, const std::string& kind) {
    const Token& name = line[0];
    size_t base = m_frames.back().cond_base;
    if (kind == "if" || kind == "ifdef" || kind == "ifndef") {
        bool parent = active();
        bool value = false;
        if (parent) {
            if (kind == "if") {
                value = eval_condition(line);
            } else if (line.size() < 2 || line[1].kind != TokKind::Identifier) {
                m_diags.error(line.size() < 2 ? name.loc : line[1].loc, "macro name missing");
            } else {
                bool defined = m_macros.count(line[1].text) || line[1].text == "__LINE__" ||
                               line[1].text == "__FILE__";
                value = kind == "ifdef" ? defined : !defined;
            }
        }
        m_conds.push_back({name.loc, parent, parent && value, value, false});
        return;
    }
    if (m_conds.size() <= base) {
        m_diags.error(name.loc, fmt::format("#{} without #if", kind));
        return;
    }
    Conditional& c = m_conds.back();
    if (kind == "endif") {
        m_conds.pop_back();
        return;
    }
    if (c.seen_else) {
        m_diags.error(name.loc, fmt::format("#{} after #else", kind));
        return;
    }
    if (kind == "else") {
        c.active = c.parent_active && !c.taken;
        c.taken = true;
        c.seen_else = true;
        return;
    }
    // #elif
    if (c.parent_active && !c.taken) {
        bool value = eval_condition(line);
        c.active = value;
        c.taken = value;
    } else {
        c.active = false;
    }
}

// Integer expression of #if/#elif, by recursive descent over the expanded tokens.
class ConditionParser {
public:
    ConditionParser(const std::vector<Token>& toks, Diagnostics& diags, SourceLoc at)
        : m_toks(toks), m_diags(diags), m_at(at) {}

    bool parse(int64_t& value) {
        value = ternary(0);
        if (!m_failed && m_pos < m_toks.size())
            fail(m_toks[m_pos].loc, fmt::format("unexpected '{}' in preprocessor expression", m_toks[m_pos].text));
        return !m_failed;
    }

private:
    static constexpr int kMaxDepth = 256;

    void fail(SourceLoc loc, std::string msg) {
        if (!m_failed) m_diags.error(loc, std::move(msg));
        m_failed = true;
    }
    bool accept(TokKind k) {
        if (m_pos < m_toks.size() && m_toks[m_pos].kind == k) {
            ++m_pos;
            return true;
        }
        return false;
    }
    SourceLoc here() const { return m_pos < m_toks.size() ? m_toks[m_pos].loc : m_at; }

    static int64_t wrap(uint64_t v) { return static_cast<int64_t>(v); }

    int64_t ternary(int depth) {
        int64_t c = binary(0, depth);
        if (accept(TokKind::QUESTION)) {
            m_unevaluated += c ? 0 : 1;
            int64_t a = ternary(depth + 1);
            m_unevaluated -= c ? 0 : 1;
            if (!accept(TokKind::COLON)) fail(here(), "expected ':' in preprocessor expression");
            m_unevaluated += c ? 1 : 0;
            int64_t b = ternary(depth + 1);
            m_unevaluated -= c ? 1 : 0;
            return c ? a : b;
        }
        return c;
    }

    static int precedence(TokKind k) {
        switch (k) {
        case TokKind::OR: return 1;
        case TokKind::AND: return 2;
        case TokKind::EQ: case TokKind::NE: return 3;
        case TokKind::LT: case TokKind::GT: case TokKind::LE: case TokKind::GE: return 4;
        case TokKind::PLUS: case TokKind::MINUS: return 5;
        case TokKind::STAR: case TokKind::SLASH: return 6;
        default: return 0;
        }
    }

    int64_t binary(int min_prec, int depth) {
        int64_t lhs = unary(depth);
        while (!m_failed && m_pos < m_toks.size()) {
            TokKind op = m_toks[m_pos].kind;
            int prec = precedence(op);
            if (prec == 0 || prec <= min_prec) break;
            SourceLoc oploc = m_toks[m_pos].loc;
            ++m_pos;
            // The right side of a decided && or || is not evaluated (C11 6.5.13, 6.5.14).
            int skip = (op == TokKind::AND && !lhs) || (op == TokKind::OR && lhs) ? 1 : 0;
            m_unevaluated += skip;
            int64_t rhs = binary(prec, depth + 1);
            m_unevaluated -= skip;
            lhs = apply(op, lhs, rhs, oploc);
        }
        return lhs;
    }

    int64_t apply(TokKind op, int64_t a, int64_t b, SourceLoc loc) {
        uint64_t ua = static_cast<uint64_t>(a), ub = static_cast<uint64_t>(b);
        switch (op) {
        case TokKind::OR: return a || b;
        case TokKind::AND: return a && b;
        case TokKind::EQ: return a == b;
        case TokKind::NE: return a != b;
        case TokKind::LT: return a < b;
        case TokKind::GT: return a > b;
        case TokKind::LE: return a <= b;
        case TokKind::GE: return a >= b;
        case TokKind::PLUS: return wrap(ua + ub);
        case TokKind::MINUS: return wrap(ua - ub);
        case TokKind::STAR: return wrap(ua * ub);
        case TokKind::SLASH:
            if (b == 0) {
                if (m_unevaluated == 0) fail(loc, "division by zero in preprocessor expression");
                return 0;
            }
            if (b == -1) return wrap(0 - ua);
            return a / b;
        default: return 0;
        }
    }

    int64_t unary(int depth) {
        if (depth > kMaxDepth) {
            fail(here(), "preprocessor expression nested too deeply");
            return 0;
        }
        if (m_pos >= m_toks.size()) {
            fail(here(), "expected value in preprocessor expression");
            return 0;
        }
        const Token& t = m_toks[m_pos++];
        switch (t.kind) {
        case TokKind::NOT: return !unary(depth + 1);
        case TokKind::MINUS: return wrap(0 - static_cast<uint64_t>(unary(depth + 1)));
        case TokKind::PLUS: return unary(depth + 1);
        case TokKind::LPAREN: {
            int64_t v = ternary(depth + 1);
            if (!accept(TokKind::RPAREN)) fail(here(), "expected ')' in preprocessor expression");
            return v;
        }
        case TokKind::Identifier: return 0;  // an identifier that is not a macro counts as 0
        case TokKind::Number: {
            if (t.text.find_first_not_of("0123456789") != std::string::npos) {
                fail(t.loc, fmt::format("'{}' is not an integer; preprocessor expressions take integers",
                                        t.text));
                return 0;
            }
            uint64_t v = 0;
            for (char c : t.text) v = v * 10 + static_cast<uint64_t>(c - '0');
            return wrap(v);
        }
        default:
            fail(t.loc, fmt::format("unexpected '{}' in preprocessor expression", t.text));
            return 0;
        }
    }

    const std::vector<Token>& m_toks;
    Diagnostics& m_diags;
    SourceLoc m_at;
    size_t m_pos = 0;
    int m_unevaluated = 0;  // inside operands that C does not evaluate
    bool m_failed = false;
};

bool Preprocessor::eval_condition(const std::vector<Token>& line) {
    std::vector<Token> toks;
    for (size_t i = 1; i < line.size(); ++i) {
        if (line[i].kind == TokKind::Identifier && line[i].text == "defined") {
            size_t j = i + 1;
            bool paren = j < line.size() && line[j].kind == TokKind::LPAREN;
            if (paren) ++j;
            if (j >= line.size() || line[j].kind != TokKind::Identifier) {
                m_diags.error(line[i].loc, "expected a macro name after 'defined'");
                return false;
            }
            const std::string& n = line[j].text;
            Token v = line[i];
            v.kind = TokKind::Number;
            v.text = m_macros.count(n) || n == "__LINE__" || n == "__FILE__" ? "1" : "0";
            if (paren) {
                if (j + 1 >= line.size() || line[j + 1].kind != TokKind::RPAREN) {
                    m_diags.error(line[j].loc, "missing ')' after 'defined'");
                    return false;
                }
                ++j;
            }
            toks.push_back(std::move(v));
            i = j;
            continue;
        }
        toks.push_back(line[i]);
    }
    if (toks.empty()) {
        m_diags.error(line[0].loc, fmt::format("#{} with no expression", line[0].text));
        return false;
    }
    std::vector<Token> expanded = expand_list(toks);
    int64_t value = 0;
    ConditionParser p(expanded, m_diags, line[0].loc);
    return p.parse(value) && value != 0;
}

// --- driver --------------------------------------------------------------------------------------

void Preprocessor::run(uint32_t main_file, std::vector<Token>& out) {
    FileFrame main;
    main.file = main_file;
    main.dir = std::filesystem::path(m_sm.file(main_file).path).parent_path().string();
    std::error_code ec;
    main.canonical = std::filesystem::weakly_canonical(m_sm.file(main_file).path, ec).string();
    lex_file(m_sm, main_file, m_diags, main.tokens);
    Token end = main.tokens.back();
    m_frames.push_back(std::move(main));

    if (!m_options.defines.empty()) {
        std::string text;
        for (const auto& [name, value] : m_options.defines)
            text += fmt::format("#define {} {}\n", name, value.empty() ? "1" : value);
        FileFrame cmd;
        cmd.file = m_sm.add_file("<command line>", std::move(text));
        lex_file(m_sm, cmd.file, m_diags, cmd.tokens);
        m_frames.push_back(std::move(cmd));
    }

    while (!m_stop && !m_frames.empty() && !m_diags.saturated()) {
        Token t;
        if (!m_main.pending.empty()) {
            t = std::move(m_main.pending.back());
            m_main.pending.pop_back();
        } else {
            FileFrame& f = m_frames.back();
            if (f.tokens[f.pos].kind == TokKind::End) {
                end_of_file();
                continue;
            }
            t = std::move(f.tokens[f.pos++]);  // a consumed file token is never read again
            if (t.kind == TokKind::HASH && t.at_line_start) {
                directive(t);
                continue;
            }
            if (!active()) continue;
        }
        if (t.kind == TokKind::Identifier && try_expand(t, m_main)) continue;
        out.push_back(std::move(t));
    }
    end.at_line_start = true;
    out.push_back(end);
}

}  // namespace

void preprocess_text(const std::string& path, std::string text, const PreprocessOptions& options,
                     SourceManager& sm, Diagnostics& diags, std::vector<Token>& out) {
    uint32_t file = sm.add_file(path, std::move(text));
    Preprocessor pp(options, sm, diags);
    pp.run(file, out);
}

void preprocess_file(const std::string& path, const PreprocessOptions& options, SourceManager& sm,
                     Diagnostics& diags, std::vector<Token>& out) {
    std::string text, why;
    if (!read_file(path, text, why)) {
        diags.error(SourceLoc{}, fmt::format("cannot read '{}': {}", path, why));
        Token end;
        out.push_back(end);
        return;
    }
    uint32_t file = sm.add_file(path, std::move(text), true);
    Preprocessor pp(options, sm, diags);
    pp.run(file, out);
}

}  // namespace mortar
