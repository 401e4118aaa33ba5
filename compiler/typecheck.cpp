// The checker: resolves names, types every expression, picks builtin overloads (by arguments and
// by the type the context asks for), and enforces RSL's uniform/varying and statement rules.
#include "compiler/typecheck.h"

#include <algorithm>
#include <array>
#include <unordered_map>

#include <fmt/format.h>

#include "compiler/builtins.h"

namespace mortar {

size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
        }
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

namespace {

BaseType base_of_code(char c) {
    switch (c) {
    case 'f': return BaseType::Float;
    case 'c': return BaseType::Color;
    case 'p': return BaseType::Point;
    case 'v': return BaseType::Vector;
    case 'n': return BaseType::Normal;
    case 'm': return BaseType::Matrix;
    case 's': return BaseType::String;
    default: return BaseType::Error;
    }
}

struct GlobalRow {
    const char* name;
    char type;
    char detail;
    std::array<char, 5> access;  // surface, displacement, light, volume, imager
};

constexpr GlobalRow kGlobals[] = {
#define MORTAR_GLOBAL(name, type, detail, s, d, l, v, i) {#name, #type[0], #detail[0], {#s[0], #d[0], #l[0], #v[0], #i[0]}},
#include "runtime/globals.def"
#undef MORTAR_GLOBAL
};

// A global's access in a shader of kind `k`; in a plain function (kind None), the most any shader
// kind allows, since the caller's kind is not known yet.
char global_access(const GlobalRow& g, ShaderKind k) {
    if (k == ShaderKind::None) {
        char best = '-';
        for (char a : g.access) {
            if (a == 'w') return 'w';
            if (a == 'r' || a == 'i') best = 'r';
        }
        return best;
    }
    return g.access[static_cast<size_t>(k) - 1];
}

struct Scope {
    std::unordered_map<std::string, Symbol*> vars;
    std::unordered_map<std::string, std::vector<Function*>> funcs;
    std::vector<Symbol*> order;
    Function* owner = nullptr;
};

bool is_lvalue(const Expr& e) {
    if (e.kind == ExprKind::Ident) return true;
    if (e.kind == ExprKind::Index) return e.args[0]->kind == ExprKind::Ident;
    return false;
}

// `(a, b, c)`: a triple whose type comes from its context.
bool is_bare_triple(const Expr& e) { return e.kind == ExprKind::Tuple && e.args.size() == 3; }

// The cost of passing `a` where `want` is expected: a bare triple becomes any triple type, at no
// cost where that is the type the call's context asks for (`color c = mix((1,0,0), Cs, t)`).
int argument_cost(const Expr& a, Type want, Type hint = {}) {
    if (is_bare_triple(a) && !a.type.is_error() && is_triple(want.base) && !want.is_array())
        return a.type.base == want.base || want.base == hint.base ? 0 : 1;
    return conversion_cost(a.type, want);
}

// After overload resolution: a bare triple argument takes its parameter's type.
void settle_bare_triple(Expr& a, Type want) {
    if (is_bare_triple(a) && !a.type.is_error() && is_triple(want.base) && !want.is_array()) a.type = want;
}

Symbol* lvalue_symbol(const Expr& e) {
    if (e.kind == ExprKind::Ident) return e.symbol;
    if (e.kind == ExprKind::Index && e.args[0]->kind == ExprKind::Ident) return e.args[0]->symbol;
    return nullptr;
}

const char* op_text(TokKind k) { return tok_kind_name(k).data(); }

// Sets a flag for one nested check and restores it after, so values inside values keep the
// outermost context.
class UniformValue {
public:
    UniformValue(bool& flag, bool on) : m_flag(flag), m_saved(flag) { m_flag = m_flag || on; }
    ~UniformValue() { m_flag = m_saved; }
    UniformValue(const UniformValue&) = delete;
    UniformValue& operator=(const UniformValue&) = delete;

private:
    bool& m_flag;
    bool m_saved;
};

class Checker {
public:
    Checker(Program& p, Diagnostics& d) : m_prog(p), m_diags(d) {}

    void run();

private:
    // Scopes and symbols.
    Symbol* new_symbol(const std::string& name, SourceLoc loc, SymbolKind kind, Type type);
    void push_scope(Function* owner) { m_scopes.push_back(Scope{{}, {}, {}, owner}); }
    void pop_scope() { m_scopes.pop_back(); }
    bool declare(Symbol* sym);
    Symbol* lookup(const std::string& name, bool& crossed);
    std::vector<Function*> lookup_functions(const std::string& name);
    const Symbol* suggest_variable(const std::string& name, bool for_assignment) const;
    std::string suggest_function(const std::string& name) const;

    // Declarations.
    void check_function(Function& f);
    void declare_globals(ShaderKind k);
    void declare_var(VarDecl& d, SymbolKind kind);
    int array_length(VarDecl& d);
    void check_initializer(VarDecl& d, Symbol* sym);

    // Statements.
    void check_stmt(Stmt& s);
    void check_condition(Expr& e, const char* what);
    bool always_returns(const Stmt& s) const;
    void check_light_args(Stmt& s);

    // Expressions.
    void check_expr(Expr& e, Type hint = {});
    void check_ident(Expr& e);
    void check_call(Expr& e, Type hint);
    void check_builtin_call(Expr& e, Type hint, const std::vector<const BuiltinOverload*>& rows);
    void check_call_args(Expr& e, bool texture, const std::vector<bool>& maybe_output);
    bool check_user_call(Expr& e, const std::vector<Function*>& fns, bool report);
    void check_printf_format(Expr& e);
    void check_cast(Expr& e);
    void check_tuple(Expr& e, Type hint);
    void check_unary(Expr& e);
    void check_binary(Expr& e, Type hint);
    Type arithmetic_type(TokKind op, Type a, Type b, SourceLoc loc);
    void check_assign(Expr& e);
    void check_ternary(Expr& e, Type hint);
    void require_writable(Expr& target, SourceLoc loc, bool varying_value);
    void note_assigned(Expr& target);
    void mark_reads_varying();

    void error_type(Expr& e) {
        e.type = Type{BaseType::Error, 0};
        e.varying = false;
    }

    Program& m_prog;
    Diagnostics& m_diags;
    std::vector<Scope> m_scopes;
    Function* m_func = nullptr;
    std::vector<Function*> m_func_stack;
    ShaderKind m_kind = ShaderKind::None;
    int m_loop_depth = 0;
    bool m_in_illuminance = false;
    bool m_in_illuminate = false;
    bool m_assign_target = false;  // checking the left side of an assignment
    bool m_uniform_value = false;  // checking a value that goes into a uniform variable
};

Symbol* Checker::new_symbol(const std::string& name, SourceLoc loc, SymbolKind kind, Type type) {
    auto sym = std::make_unique<Symbol>();
    sym->name = name;
    sym->loc = loc;
    sym->kind = kind;
    sym->type = type;
    sym->owner = m_func;
    m_prog.symbols.push_back(std::move(sym));
    return m_prog.symbols.back().get();
}

bool Checker::declare(Symbol* sym) {
    Scope& scope = m_scopes.back();
    auto it = scope.vars.find(sym->name);
    if (it != scope.vars.end()) {
        auto& d = m_diags.error(sym->loc, fmt::format("redefinition of '{}'", sym->name));
        d.notes.push_back({it->second->loc, "previous definition is here"});
        return false;
    }
    scope.vars[sym->name] = sym;
    scope.order.push_back(sym);
    return true;
}

Symbol* Checker::lookup(const std::string& name, bool& crossed) {
    crossed = false;
    for (auto it = m_scopes.rbegin(); it != m_scopes.rend(); ++it) {
        auto f = it->vars.find(name);
        if (f != it->vars.end()) {
            Symbol* s = f->second;
            crossed = s->kind != SymbolKind::Global && s->owner != m_func;
            return s;
        }
    }
    return nullptr;
}

std::vector<Function*> Checker::lookup_functions(const std::string& name) {
    std::vector<Function*> out;
    for (auto it = m_scopes.rbegin(); it != m_scopes.rend(); ++it) {
        auto f = it->funcs.find(name);
        if (f != it->funcs.end()) out.insert(out.end(), f->second.begin(), f->second.end());
    }
    return out;
}

// The closest visible variable within a small edit distance. Ties go to a variable that suits the
// use: for an assignment one not yet assigned (a declared-but-unset name is the likely target),
// for a read one already assigned; then to the innermost scope.
const Symbol* Checker::suggest_variable(const std::string& name, bool for_assignment) const {
    size_t limit = name.size() <= 3 ? 1 : name.size() <= 6 ? 2 : 3;
    const Symbol* best = nullptr;
    size_t best_d = limit + 1;
    int best_fit = -1;
    for (auto it = m_scopes.rbegin(); it != m_scopes.rend(); ++it) {
        for (const Symbol* s : it->order) {
            if (s->kind == SymbolKind::Global && s->access == '-') continue;
            size_t d = edit_distance(name, s->name);
            if (d > limit || d >= name.size() + s->name.size()) continue;
            int fit = (s->kind != SymbolKind::Global ? 2 : 0) + (for_assignment ? !s->assigned : s->assigned);
            if (d < best_d || (d == best_d && fit > best_fit)) {
                best = s;
                best_d = d;
                best_fit = fit;
            }
        }
    }
    return best;
}

std::string Checker::suggest_function(const std::string& name) const {
    size_t limit = name.size() <= 3 ? 1 : name.size() <= 6 ? 2 : 3;
    std::string best;
    size_t best_d = limit + 1;
    auto consider = [&](const std::string& cand) {
        size_t d = edit_distance(name, cand);
        if (d < best_d && d < name.size()) {
            best_d = d;
            best = cand;
        }
    };
    for (auto it = m_scopes.rbegin(); it != m_scopes.rend(); ++it)
        for (const auto& [n, fs] : it->funcs) consider(n);
    for (const auto& n : builtin_names()) consider(n);
    return best;
}

// --- declarations --------------------------------------------------------------------------------

int Checker::array_length(VarDecl& d) {
    if (!d.array_len_expr) return d.array_len;
    Expr& e = *d.array_len_expr;
    double v = -1;
    if (e.kind == ExprKind::Number) v = e.number;
    if (v < 1 || v != static_cast<double>(static_cast<int>(v)) || v > 1e6) {
        m_diags.error(e.loc, fmt::format("array '{}' needs a positive whole-number constant size", d.name));
        return 1;
    }
    return static_cast<int>(v);
}

void Checker::declare_var(VarDecl& d, SymbolKind kind) {
    if (d.spec.base == BaseType::Void) {
        m_diags.error(d.loc, fmt::format("variable '{}' declared 'void'", d.name));
        d.spec.base = BaseType::Error;
    }
    Type type{d.spec.base, array_length(d)};
    if (type.array < 0 && kind != SymbolKind::Formal) {
        m_diags.error(d.loc, fmt::format("array '{}' needs a size", d.name));
        type.array = d.has_list_init ? static_cast<int>(d.list_init.size()) : 1;
    }
    Symbol* sym = new_symbol(d.name, d.loc, kind, type);
    sym->output = d.spec.output;
    sym->detail = d.spec.detail;
    switch (kind) {
    case SymbolKind::Param: sym->varying = d.spec.detail == Detail::Varying; break;
    case SymbolKind::Formal: sym->varying = d.spec.detail != Detail::Uniform; break;
    default: sym->varying = d.spec.detail != Detail::Uniform; break;
    }
    if (type.base == BaseType::String) {
        if (d.spec.detail == Detail::Varying)
            m_diags.error(d.loc, fmt::format("string '{}' cannot be varying", d.name));
        sym->varying = false;
    }
    if (kind == SymbolKind::Formal) {
        sym->writable = d.spec.output;
        sym->assigned = true;
    }
    if (kind == SymbolKind::Param) sym->assigned = true;
    if (d.spec.is_extern) {
        m_diags.error(d.loc, "'extern' declares a variable of an enclosing function, not a parameter");
    }
    d.symbol = sym;
    declare(sym);
}

void Checker::check_initializer(VarDecl& d, Symbol* sym) {
    if (d.has_list_init) {
        if (!sym->type.is_array()) {
            m_diags.error(d.loc, fmt::format("'{}' is not an array; it cannot take a '{{...}}' initializer", d.name));
            return;
        }
        if (sym->type.array > 0 && static_cast<int>(d.list_init.size()) != sym->type.array)
            m_diags.error(d.loc, fmt::format("array '{}' has {} elements but its initializer has {}",
                                             d.name, sym->type.array, d.list_init.size()));
        Type elem{sym->type.base, 0};
        bool varying = false;
        UniformValue scope(m_uniform_value, !sym->varying);
        for (auto& e : d.list_init) {
            check_expr(*e, elem);
            varying |= e->varying;
            if (conversion_cost(e->type, elem) < 0)
                m_diags.error(e->loc, fmt::format("cannot initialize an element of '{}' array '{}' with a value of type '{}'",
                                                  base_type_name(elem.base), d.name, type_name(e->type)));
        }
        if (varying && !sym->varying)
            m_diags.error(d.loc, fmt::format("cannot initialize uniform variable '{}' with a varying value", d.name));
        sym->assigned = true;
        return;
    }
    if (!d.init) return;
    {
        UniformValue scope(m_uniform_value, !sym->varying);
        check_expr(*d.init, sym->type);
    }
    if (conversion_cost(d.init->type, sym->type) < 0) {
        m_diags.error(d.init->loc, fmt::format("cannot initialize '{}' variable '{}' with a value of type '{}'",
                                               type_name(sym->type), d.name, type_name(d.init->type)));
    } else if (d.init->varying && !sym->varying) {
        auto& diag = m_diags.error(d.init->loc, fmt::format("cannot initialize uniform variable '{}' with a varying value", d.name));
        diag.notes.push_back({d.loc, fmt::format("'{}' is uniform", d.name)});
    }
    sym->assigned = true;
}

void Checker::check_function(Function& f) {
    Function* saved_func = m_func;
    ShaderKind saved_kind = m_kind;
    int saved_loops = m_loop_depth;
    m_loop_depth = 0;
    f.enclosing = m_func;
    m_func = &f;
    m_kind = f.kind;
    m_func_stack.push_back(&f);
    push_scope(&f);

    bool shader = f.kind != ShaderKind::None;
    if (!shader && (f.ret.output || f.ret.is_extern))
        m_diags.error(f.loc, fmt::format("function '{}' cannot have an 'output' or 'extern' return type", f.name));
    for (auto& p : f.params) {
        declare_var(p, shader ? SymbolKind::Param : SymbolKind::Formal);
        if (shader) {
            if (!p.init && !p.has_list_init)
                m_diags.error(p.loc, fmt::format("shader parameter '{}' needs a default value", p.name));
            else
                check_initializer(p, p.symbol);
        } else if (p.init || p.has_list_init) {
            m_diags.error(p.loc, fmt::format("function parameter '{}' cannot have a default value", p.name));
        }
    }
    // The body shares the formals' scope, as in C: redeclaring a formal is an error.
    for (auto& s : f.body->body) check_stmt(*s);
    if (!shader && f.ret.base != BaseType::Void && f.ret.base != BaseType::Error &&
        !always_returns(*f.body)) {
        m_diags.error(f.end_loc.valid() ? f.end_loc : f.loc,
                      fmt::format("function '{}' can reach its end without returning a '{}'", f.name,
                                  base_type_name(f.ret.base)));
    }

    pop_scope();
    m_func_stack.pop_back();
    m_func = saved_func;
    m_kind = saved_kind;
    m_loop_depth = saved_loops;
}

// --- statements ----------------------------------------------------------------------------------

bool Checker::always_returns(const Stmt& s) const {
    switch (s.kind) {
    case StmtKind::Return: return true;
    case StmtKind::Block:
        for (const auto& b : s.body)
            if (always_returns(*b)) return true;
        return false;
    case StmtKind::If: return s.body.size() == 2 && always_returns(*s.body[0]) && always_returns(*s.body[1]);
    default: return false;
    }
}

void Checker::check_condition(Expr& e, const char* what) {
    check_expr(e, Type{BaseType::Float, 0});
    if (!e.type.is_error() && (e.type.base != BaseType::Float || e.type.is_array()))
        m_diags.error(e.loc, fmt::format("{} must be a float or a comparison, not '{}'", what, type_name(e.type)));
}

void Checker::check_light_args(Stmt& s) {
    // illuminance([category,] position [, axis, angle]); illuminate(position [, axis, angle]);
    // solar([axis, angle])
    std::vector<ExprPtr>& a = s.args;
    for (auto& e : a) check_expr(*e);
    size_t i = 0;
    const char* name = s.kind == StmtKind::Illuminance ? "illuminance"
                       : s.kind == StmtKind::Illuminate ? "illuminate" : "solar";
    if (s.kind == StmtKind::Illuminance && !a.empty() && a[0]->type.base == BaseType::String) ++i;
    size_t rest = a.size() - i;
    bool has_pos = s.kind != StmtKind::Solar;
    size_t want_short = has_pos ? 1 : 0, want_long = want_short + 2;
    if (rest != want_short && rest != want_long) {
        m_diags.error(s.loc, fmt::format("'{}' takes {}; {} given", name,
                                         s.kind == StmtKind::Illuminance ? "an optional category, a position, and optionally an axis and an angle"
                                         : s.kind == StmtKind::Illuminate ? "a position, and optionally an axis and an angle"
                                                                          : "no arguments, or an axis and an angle",
                                         a.size()));
        return;
    }
    auto expect = [&](Expr& e, BaseType t, const char* what) {
        if (conversion_cost(e.type, Type{t, 0}) < 0)
            m_diags.error(e.loc, fmt::format("'{}' {} must be a '{}', not '{}'", name, what, base_type_name(t), type_name(e.type)));
    };
    if (has_pos) expect(*a[i++], BaseType::Point, "position");
    if (i < a.size()) {
        expect(*a[i++], BaseType::Vector, "axis");
        expect(*a[i++], BaseType::Float, "angle");
    }
}

void Checker::check_stmt(Stmt& s) {
    switch (s.kind) {
    case StmtKind::Empty: return;
    case StmtKind::Block:
        push_scope(m_func);
        for (auto& b : s.body) check_stmt(*b);
        pop_scope();
        return;
    case StmtKind::Expr: check_expr(*s.expr); return;
    case StmtKind::Decl:
        for (auto& d : s.decls) {
            if (d.spec.output) {
                m_diags.error(d.loc, fmt::format("local variable '{}' cannot be 'output'", d.name));
            }
            if (d.spec.is_extern) {
                bool crossed = false;
                Symbol* outer = lookup(d.name, crossed);
                if (!outer) {
                    m_diags.error(d.loc, fmt::format("'extern' variable '{}' is not declared in an enclosing scope", d.name));
                    continue;
                }
                Type want{d.spec.base, d.array_len_expr ? array_length(d) : 0};
                if (outer->type != want) {
                    auto& diag = m_diags.error(d.loc, fmt::format("'extern' declaration of '{}' as '{}' does not match its type '{}'",
                                                                  d.name, type_name(want), type_name(outer->type)));
                    diag.notes.push_back({outer->loc, fmt::format("'{}' declared here", d.name)});
                }
                Symbol* sym = new_symbol(d.name, d.loc, outer->kind, outer->type);
                sym->outer = outer;
                sym->varying = outer->varying;
                sym->writable = outer->writable;
                sym->access = outer->access;
                sym->output = outer->output;
                sym->assigned = true;
                d.symbol = sym;
                declare(sym);
                continue;
            }
            // The initializer sees the enclosing scope's names, then the new variable is declared.
            Type t{d.spec.base, 0};
            if (d.spec.base == BaseType::Void) {
                m_diags.error(d.loc, fmt::format("variable '{}' declared 'void'", d.name));
                t.base = BaseType::Error;
            }
            t.array = array_length(d);
            if (t.array < 0) {
                if (d.has_list_init) {
                    t.array = static_cast<int>(d.list_init.size());
                } else {
                    m_diags.error(d.loc, fmt::format("array '{}' needs a size", d.name));
                    t.array = 1;
                }
            }
            Symbol* sym = new_symbol(d.name, d.loc, SymbolKind::Local, t);
            sym->detail = d.spec.detail;
            sym->varying = d.spec.detail != Detail::Uniform && t.base != BaseType::String;
            if (t.base == BaseType::String && d.spec.detail == Detail::Varying)
                m_diags.error(d.loc, fmt::format("string '{}' cannot be varying", d.name));
            d.symbol = sym;
            check_initializer(d, sym);
            declare(sym);
        }
        return;
    case StmtKind::Function: {
        Function& f = *s.function;
        if (f.kind == ShaderKind::None) {
            m_scopes.back().funcs[f.name].push_back(&f);
            check_function(f);
        }
        return;
    }
    case StmtKind::If: {
        check_condition(*s.cond, "an 'if' condition");
        for (auto& b : s.body) check_stmt(*b);
        return;
    }
    case StmtKind::While:
    case StmtKind::For: {
        if (s.init) check_expr(*s.init);
        if (s.cond)
            check_condition(*s.cond, s.kind == StmtKind::While ? "a 'while' condition" : "a 'for' condition");
        ++m_loop_depth;
        check_stmt(*s.body[0]);
        if (s.step) check_expr(*s.step);
        --m_loop_depth;
        return;
    }
    case StmtKind::Break:
    case StmtKind::Continue: {
        const char* what = s.kind == StmtKind::Break ? "break" : "continue";
        if (m_loop_depth == 0)
            m_diags.error(s.loc, fmt::format("'{}' outside a loop", what));
        else if (s.level < 1)
            m_diags.error(s.loc, fmt::format("'{}' needs a positive whole number of loops", what));
        else if (s.level > m_loop_depth)
            m_diags.error(s.loc, fmt::format("'{} {}' leaves more loops than the {} it is inside", what, s.level, m_loop_depth));
        return;
    }
    case StmtKind::Return: {
        Function& f = *m_func;
        if (f.kind != ShaderKind::None) {
            if (s.expr) {
                check_expr(*s.expr);
                m_diags.error(s.loc, fmt::format("a shader's 'return' cannot return a value"));
            }
            return;
        }
        Type want{f.ret.base, 0};
        if (!s.expr) {
            if (f.ret.base != BaseType::Void)
                m_diags.error(s.loc, fmt::format("function '{}' must return a '{}' value", f.name, base_type_name(f.ret.base)));
            return;
        }
        check_expr(*s.expr, want);
        if (f.ret.base == BaseType::Void) {
            m_diags.error(s.expr->loc, fmt::format("void function '{}' cannot return a value", f.name));
        } else if (conversion_cost(s.expr->type, want) < 0) {
            m_diags.error(s.expr->loc, fmt::format("cannot return a '{}' from function '{}' returning '{}'",
                                                   type_name(s.expr->type), f.name, base_type_name(f.ret.base)));
        }
        return;
    }
    case StmtKind::Illuminance: {
        check_light_args(s);
        // RI 3.2 section 15.3: volume (atmosphere) shaders gather light along the ray as surfaces do.
        if (m_kind != ShaderKind::Surface && m_kind != ShaderKind::Volume && m_kind != ShaderKind::None)
            m_diags.error(s.loc, fmt::format("'illuminance' is only allowed in surface and volume shaders, not in a {} shader",
                                             shader_kind_name(m_kind)));
        if (m_in_illuminance) m_diags.error(s.loc, "'illuminance' statements cannot be nested");
        bool saved = m_in_illuminance;
        m_in_illuminance = true;
        ++m_loop_depth;
        check_stmt(*s.body[0]);
        --m_loop_depth;
        m_in_illuminance = saved;
        return;
    }
    case StmtKind::Illuminate:
    case StmtKind::Solar: {
        const char* name = s.kind == StmtKind::Illuminate ? "illuminate" : "solar";
        check_light_args(s);
        if (m_kind != ShaderKind::Light && m_kind != ShaderKind::None)
            m_diags.error(s.loc, fmt::format("'{}' is only allowed in light shaders, not in a {} shader", name, shader_kind_name(m_kind)));
        if (m_in_illuminate) m_diags.error(s.loc, fmt::format("'{}' cannot be inside another 'illuminate' or 'solar'", name));
        bool saved = m_in_illuminate;
        m_in_illuminate = true;
        check_stmt(*s.body[0]);
        m_in_illuminate = saved;
        return;
    }
    }
}

// --- expressions ---------------------------------------------------------------------------------

void Checker::mark_reads_varying() {
    if (m_func && m_func->kind == ShaderKind::None) m_func->reads_varying = true;
}

void Checker::check_expr(Expr& e, Type hint) {
    bool target = m_assign_target;
    m_assign_target = false;
    switch (e.kind) {
    case ExprKind::Number:
        e.type = Type{BaseType::Float, 0};
        e.varying = false;
        return;
    case ExprKind::String:
        e.type = Type{BaseType::String, 0};
        e.varying = false;
        return;
    case ExprKind::Ident:
        m_assign_target = target;
        check_ident(e);
        m_assign_target = false;
        return;
    case ExprKind::Index: {
        m_assign_target = target;
        check_expr(*e.args[0]);
        m_assign_target = false;
        check_expr(*e.args[1], Type{BaseType::Float, 0});
        Type base = e.args[0]->type, idx = e.args[1]->type;
        e.varying = e.args[0]->varying || e.args[1]->varying;
        if (!idx.is_error() && (idx.base != BaseType::Float || idx.is_array()))
            m_diags.error(e.args[1]->loc, fmt::format("array index must be a float, not '{}'", type_name(idx)));
        if (base.is_error()) return error_type(e);
        if (!base.is_array()) {
            m_diags.error(e.loc, fmt::format("cannot index a value of type '{}': it is not an array", type_name(base)));
            return error_type(e);
        }
        if (e.args[1]->kind == ExprKind::Number && base.array > 0) {
            double i = e.args[1]->number;
            if (i < 0 || i >= base.array)
                m_diags.error(e.args[1]->loc, fmt::format("index {} is outside array '{}' of {} elements", i,
                                                          e.args[0]->name, base.array));
        }
        e.type = Type{base.base, 0};
        return;
    }
    case ExprKind::Call: check_call(e, hint); return;
    case ExprKind::Cast: check_cast(e); return;
    case ExprKind::Tuple: check_tuple(e, hint); return;
    case ExprKind::Unary:
    case ExprKind::Postfix: check_unary(e); return;
    case ExprKind::Binary: check_binary(e, hint); return;
    case ExprKind::Assign: check_assign(e); return;
    case ExprKind::Ternary: check_ternary(e, hint); return;
    }
}

void Checker::check_ident(Expr& e) {
    bool crossed = false;
    Symbol* s = lookup(e.name, crossed);
    if (!s && e.name == "PI") {
        // RSL's one predefined constant; a variable of that name would shadow it.
        e.kind = ExprKind::Number;
        e.number = 3.14159265358979323846;
        e.type = Type{BaseType::Float, 0};
        e.varying = false;
        return;
    }
    if (!s) {
        if (!lookup_functions(e.name).empty() || is_builtin(e.name)) {
            m_diags.error(e.loc, fmt::format("'{}' is a function; call it as '{}(...)'", e.name, e.name));
            return error_type(e);
        }
        const Symbol* near = suggest_variable(e.name, m_assign_target);
        if (near) {
            auto& d = m_diags.error(e.loc, fmt::format("undeclared variable '{}'; did you mean '{}'?", e.name, near->name));
            if (near->loc.valid()) d.notes.push_back({near->loc, fmt::format("'{}' declared here", near->name)});
            // The misspelt assignment was meant for `near`: do not also warn that it is unassigned.
            if (m_assign_target) const_cast<Symbol*>(near)->warned_unassigned = true;
        } else {
            m_diags.error(e.loc, fmt::format("undeclared variable '{}'", e.name));
        }
        return error_type(e);
    }
    if (crossed) {
        auto& d = m_diags.error(e.loc, fmt::format("'{}' belongs to the enclosing function '{}'; declare it 'extern' here to use it",
                                                   e.name, s->owner ? s->owner->name : "?"));
        d.notes.push_back({s->loc, fmt::format("'{}' declared here", e.name)});
        return error_type(e);
    }
    Symbol* target = s->outer ? s->outer : s;
    e.symbol = s;
    e.type = s->type;
    e.varying = s->varying;
    if (target->kind == SymbolKind::Global) {
        char access = target->access;
        if (access == '-') {
            m_diags.error(e.loc, fmt::format("'{}' is not available in a {} shader", e.name, shader_kind_name(m_kind)));
            return error_type(e);
        }
        if (access == 'i' && !m_in_illuminance) {
            m_diags.error(e.loc, fmt::format("'{}' is only available inside an 'illuminance' statement", e.name));
            return error_type(e);
        }
        if (e.varying) mark_reads_varying();
    } else if (s->outer && e.varying) {
        mark_reads_varying();
    }
    if (!m_assign_target && !target->assigned && !target->warned_unassigned &&
        target->kind == SymbolKind::Local) {
        target->warned_unassigned = true;
        auto& d = m_diags.warning(e.loc, fmt::format("variable '{}' is used before it is assigned", e.name));
        d.notes.push_back({target->loc, fmt::format("'{}' declared here", e.name)});
    }
}

void Checker::check_call(Expr& e, Type hint) {
    auto fns = lookup_functions(e.name);
    auto rows = builtin_rows(e.name);
    bool crossed = false;
    if (fns.empty() && rows.empty()) {
        for (auto& a : e.args) check_expr(*a);
        if (Symbol* s = lookup(e.name, crossed)) {
            m_diags.error(e.loc, fmt::format("'{}' is a variable of type '{}', not a function", e.name, type_name(s->type)));
            return error_type(e);
        }
        std::string near = suggest_function(e.name);
        if (!near.empty())
            m_diags.error(e.loc, fmt::format("unknown function '{}'; did you mean '{}'?", e.name, near));
        else
            m_diags.error(e.loc, fmt::format("unknown function '{}'", e.name));
        return error_type(e);
    }
    for (Function* f : m_func_stack) {
        if (f->name == e.name && f->kind == ShaderKind::None &&
            std::find(fns.begin(), fns.end(), f) != fns.end()) {
            for (auto& a : e.args) check_expr(*a);
            auto& d = m_diags.error(e.loc, fmt::format("'{}' calls itself; shading-language functions cannot recurse", e.name));
            d.notes.push_back({f->loc, fmt::format("'{}' defined here", f->name)});
            return error_type(e);
        }
    }
    // An argument that some version takes as an output is written, not read: check it as a target.
    std::vector<bool> maybe_output(e.args.size(), false);
    for (const auto* r : rows)
        for (size_t i = 0; i < r->args.size() && i < e.args.size(); ++i) maybe_output[i] = maybe_output[i] || r->args[i].output;
    for (const Function* f : fns)
        for (size_t i = 0; i < f->params.size() && i < e.args.size(); ++i)
            maybe_output[i] = maybe_output[i] || f->params[i].spec.output;
    check_call_args(e, !rows.empty() && (rows.front()->flags & kBuiltinTexture), maybe_output);
    for (auto& a : e.args)
        if (a->type.is_error()) return error_type(e);
    if (!fns.empty() && (check_user_call(e, fns, rows.empty()) || rows.empty())) return;
    check_builtin_call(e, hint, rows);
}

void Checker::check_call_args(Expr& e, bool texture, const std::vector<bool>& maybe_output) {
    // A texture name may select a channel: texture("map"[1], ...).
    if (texture && !e.args.empty() && e.args[0]->kind == ExprKind::Index) {
        Expr& sel = *e.args[0];
        check_expr(*sel.args[0]);
        if (sel.args[0]->type.base == BaseType::String) {
            check_expr(*sel.args[1]);
            if (!sel.args[1]->type.is_error() && sel.args[1]->type.base != BaseType::Float)
                m_diags.error(sel.args[1]->loc, "a texture channel must be a float");
            sel.type = Type{BaseType::String, 0};
            sel.varying = false;
        } else {
            sel.args[0]->type = Type{};
            check_expr(sel);
        }
    }
    for (size_t i = 0; i < e.args.size(); ++i) {
        if (texture && i == 0 && e.args[0]->kind == ExprKind::Index) continue;
        m_assign_target = maybe_output[i] && is_lvalue(*e.args[i]);
        check_expr(*e.args[i]);
        m_assign_target = false;
    }
}

bool Checker::check_user_call(Expr& e, const std::vector<Function*>& fns, bool report) {
    Function* best = nullptr;
    int best_cost = 1 << 30;
    for (Function* f : fns) {
        if (f->params.size() != e.args.size()) continue;
        int cost = 0;
        for (size_t i = 0; i < e.args.size() && cost >= 0; ++i) {
            Type want = f->params[i].symbol ? f->params[i].symbol->type : Type{f->params[i].spec.base, 0};
            int c = argument_cost(*e.args[i], want);
            if (f->params[i].spec.output && c != 0 && !e.args[i]->type.is_error()) c = -1;
            cost = c < 0 ? -1 : cost + c;
        }
        if (cost >= 0 && cost < best_cost) {
            best = f;
            best_cost = cost;
        }
    }
    if (!best) {
        if (!report) return false;
        std::string got;
        for (size_t i = 0; i < e.args.size(); ++i) got += (i ? ", " : "") + type_name(e.args[i]->type);
        auto& d = m_diags.error(e.loc, fmt::format("no version of '{}' takes ({})", e.name, got));
        for (Function* f : fns) {
            std::string params;
            for (size_t i = 0; i < f->params.size(); ++i)
                params += fmt::format("{}{}{} {}", i ? ", " : "", f->params[i].spec.output ? "output " : "",
                                      base_type_name(f->params[i].spec.base), f->params[i].name);
            d.notes.push_back({f->loc, fmt::format("candidate: {} {}({})", base_type_name(f->ret.base), f->name, params)});
        }
        error_type(e);
        return true;
    }
    e.function = best;
    for (size_t i = 0; i < e.args.size(); ++i)
        settle_bare_triple(*e.args[i], best->params[i].symbol ? best->params[i].symbol->type : Type{best->params[i].spec.base, 0});
    e.type = Type{best->ret.base, 0};
    bool varying = best->reads_varying;
    for (auto& a : e.args) varying |= a->varying;
    if (best->reads_varying) mark_reads_varying();
    e.varying = varying && best->ret.base != BaseType::String;
    for (size_t i = 0; i < e.args.size(); ++i) {
        if (!best->params[i].spec.output) continue;
        Expr& a = *e.args[i];
        if (!is_lvalue(a)) {
            m_diags.error(a.loc, fmt::format("argument {} of '{}' is an output and needs a variable", i + 1, e.name));
            continue;
        }
        bool formal_varying = best->params[i].spec.detail == Detail::Varying ||
                              (best->params[i].spec.detail == Detail::Default && varying);
        require_writable(a, a.loc, formal_varying);
        note_assigned(a);
    }
    return true;
}

void Checker::check_builtin_call(Expr& e, Type hint, const std::vector<const BuiltinOverload*>& rows) {
    static constexpr BaseType kGeneric[] = {BaseType::Float, BaseType::Color, BaseType::Point,
                                            BaseType::Vector, BaseType::Normal};
    const BuiltinOverload* best = nullptr;
    BaseType best_binding = BaseType::Error;
    int best_cost = 1 << 30;
    bool best_hinted = false;
    for (const BuiltinOverload* row : rows) {
        size_t fixed = row->args.size();
        if (e.args.size() < fixed || (row->extras == Extras::None && e.args.size() != fixed)) continue;
        bool generic = row->ret.code == 'g' || row->ret.code == 't';
        for (const auto& s : row->args) generic |= s.code == 'g' || s.code == 't';
        char gen_code = row->ret.code == 't' ? 't' : 'g';
        for (const auto& s : row->args)
            if (s.code == 't') gen_code = 't';
        for (BaseType binding : kGeneric) {
            if (!generic && binding != BaseType::Float) break;
            if (generic && gen_code == 't' && binding == BaseType::Float) continue;
            int cost = 0;
            for (size_t i = 0; i < fixed && cost >= 0; ++i) {
                Type want = slot_type(row->args[i], binding);
                int c = argument_cost(*e.args[i], want, hint);
                if (row->args[i].output && c != 0) c = -1;
                if (row->args[i].array && !e.args[i]->type.is_array()) c = -1;
                cost = c < 0 ? -1 : cost + c;
            }
            if (cost < 0) continue;
            size_t extra = e.args.size() - fixed;
            if (row->extras == Extras::Options) {
                if (extra % 2 != 0) continue;
                bool ok = true;
                for (size_t i = fixed; i < e.args.size(); i += 2) ok &= e.args[i]->type.base == BaseType::String;
                if (!ok) continue;
            } else if (row->extras == Extras::SameAsLast && fixed > 0) {
                Type want = slot_type(row->args[fixed - 1], binding);
                for (size_t i = fixed; i < e.args.size() && cost >= 0; ++i) {
                    int c = argument_cost(*e.args[i], want, hint);
                    cost = c < 0 ? -1 : cost + c;
                }
                if (cost < 0) continue;
            }
            Type ret = slot_type(row->ret, binding);
            bool hinted = !hint.is_error() && ret.base == hint.base;
            if (cost < best_cost || (cost == best_cost && hinted && !best_hinted)) {
                best = row;
                best_binding = binding;
                best_cost = cost;
                best_hinted = hinted;
            }
        }
    }
    if (!best) {
        std::string got;
        for (size_t i = 0; i < e.args.size(); ++i) got += (i ? ", " : "") + type_name(e.args[i]->type);
        auto& d = m_diags.error(e.loc, fmt::format("no version of builtin '{}' takes ({})", e.name, got));
        size_t shown = 0;
        for (const BuiltinOverload* row : rows) {
            if (shown++ == 6) break;
            d.notes.push_back({SourceLoc{}, fmt::format("candidate: {}", row->describe())});
        }
        return error_type(e);
    }
    // random() whose value goes into a uniform variable draws one number for the grid (PRMan's
    // and BMRT's uniform random()), not one per point.
    if (m_uniform_value && best->name == "random") {
        for (const BuiltinOverload* row : builtin_rows("__uniformrandom"))
            if (row->ret.code == best->ret.code) best = row;
    }
    for (size_t i = 0; i < e.args.size(); ++i) {
        if (i < best->args.size()) settle_bare_triple(*e.args[i], slot_type(best->args[i], best_binding));
        else if (best->extras == Extras::SameAsLast && !best->args.empty())
            settle_bare_triple(*e.args[i], slot_type(best->args.back(), best_binding));
    }
    e.builtin = best;
    e.binding = best_binding;
    e.type = slot_type(best->ret, best_binding);
    e.type.array = 0;
    bool varying = (best->flags & kBuiltinVarying) != 0;
    for (size_t i = 0; i < e.args.size(); ++i)
        if (i >= best->args.size() || !best->args[i].output) varying |= e.args[i]->varying;
    if (best->flags & kBuiltinVarying) mark_reads_varying();
    e.varying = varying && e.type.base != BaseType::String;
    if ((best->flags & kBuiltinSurfaceOnly) && m_kind != ShaderKind::Surface && m_kind != ShaderKind::None)
        m_diags.error(e.loc, fmt::format("'{}' is only available in surface shaders, not in a {} shader", e.name, shader_kind_name(m_kind)));
    for (size_t i = 0; i < best->args.size(); ++i) {
        if (!best->args[i].output) continue;
        Expr& a = *e.args[i];
        if (!is_lvalue(a)) {
            m_diags.error(a.loc, fmt::format("argument {} of '{}' is an output and needs a variable", i + 1, e.name));
            continue;
        }
        // Message passing fills a uniform variable only from a uniform source (decided when it
        // runs), so its output is not a varying value to refuse here.
        require_writable(a, a.loc, varying && !(best->flags & kBuiltinMessage));
        note_assigned(a);
    }
    if (e.name == "printf" || e.name == "format") check_printf_format(e);
}

// printf/format: %f float, %c color, %p point/vector/normal, %m matrix, %s string; %% a percent.
void Checker::check_printf_format(Expr& e) {
    if (e.args.empty() || e.args[0]->kind != ExprKind::String) return;
    const std::string& f = e.args[0]->name;
    size_t arg = 1;
    for (size_t i = 0; i < f.size(); ++i) {
        if (f[i] != '%') continue;
        size_t j = i + 1;
        while (j < f.size() && (std::isdigit(static_cast<unsigned char>(f[j])) || f[j] == '.' || f[j] == '-' || f[j] == '+' || f[j] == ' ' || f[j] == '#'))
            ++j;
        if (j >= f.size()) {
            m_diags.error(e.args[0]->loc, "format string ends in an incomplete '%' conversion");
            return;
        }
        char c = f[j];
        i = j;
        if (c == '%') continue;
        const char* want = nullptr;
        auto ok = [&](BaseType b) -> bool {
            switch (c) {
            case 'f': case 'g': case 'e': case 'd': case 'i': want = "float"; return b == BaseType::Float;
            case 'c': want = "color"; return b == BaseType::Color;
            case 'p': case 'v': case 'n': want = "point, vector or normal"; return is_spatial(b);
            case 'm': want = "matrix"; return b == BaseType::Matrix;
            case 's': want = "any value"; return true;
            default: return false;
            }
        };
        if (arg >= e.args.size()) {
            m_diags.error(e.args[0]->loc, fmt::format("format string has more conversions than the {} argument{} given",
                                                      e.args.size() - 1, e.args.size() == 2 ? "" : "s"));
            return;
        }
        Expr& a = *e.args[arg++];
        if (!ok(a.type.base)) {
            if (!want)
                m_diags.error(e.args[0]->loc, fmt::format("unknown format conversion '%{}'", c));
            else
                m_diags.error(a.loc, fmt::format("'%{}' expects a {} but the argument is a '{}'", c, want, type_name(a.type)));
        }
    }
    if (arg < e.args.size())
        m_diags.warning(e.args[arg]->loc, "more arguments than the format string uses");
}

void Checker::check_cast(Expr& e) {
    BaseType to = e.cast_type;
    if (e.space) {
        check_expr(*e.space);
        if (!is_triple(to) && to != BaseType::Matrix) {
            m_diags.error(e.loc, fmt::format("a space name can only qualify a color, point, vector, normal or matrix, not a '{}'",
                                             base_type_name(to)));
        } else if (to == BaseType::Color && e.space->kind == ExprKind::String) {
            static const char* kSpaces[] = {"rgb", "hsv", "hsl", "xyz", "XYZ", "xyY", "YIQ"};
            bool known = false;
            for (const char* s : kSpaces) known |= e.space->name == s;
            if (!known)
                m_diags.error(e.space->loc, fmt::format("unknown color space '{}' (known: rgb, hsv, hsl, xyz, xyY, YIQ)", e.space->name));
        }
    }
    Expr& a = *e.args[0];
    check_expr(a, Type{to, 0});
    e.type = Type{to, 0};
    e.varying = a.varying;
    if (a.type.is_error()) return error_type(e);
    if (to == BaseType::Void) {
        m_diags.error(e.loc, "cannot cast to 'void'");
        return error_type(e);
    }
    Type from = a.type;
    bool ok = conversion_cost(from, e.type) >= 0 || (is_triple(from.base) && is_triple(to) && !from.is_array());
    if (!ok) {
        m_diags.error(e.loc, fmt::format("cannot convert '{}' to '{}'", type_name(from), base_type_name(to)));
        return error_type(e);
    }
}

void Checker::check_tuple(Expr& e, Type hint) {
    bool varying = false;
    for (auto& a : e.args) {
        check_expr(*a, Type{BaseType::Float, 0});
        varying |= a->varying;
        if (!a->type.is_error() && (a->type.base != BaseType::Float || a->type.is_array()))
            m_diags.error(a->loc, fmt::format("a tuple's components must be floats, not '{}'", type_name(a->type)));
    }
    e.varying = varying;
    if (e.args.size() == 3) {
        e.type = Type{is_triple(hint.base) && !hint.is_array() ? hint.base : BaseType::Point, 0};
    } else if (e.args.size() == 16) {
        e.type = Type{BaseType::Matrix, 0};
    } else {
        m_diags.error(e.loc, fmt::format("a tuple has 3 components (a triple) or 16 (a matrix), not {}", e.args.size()));
        error_type(e);
    }
}

void Checker::check_unary(Expr& e) {
    Expr& a = *e.args[0];
    bool incdec = e.op == TokKind::INC || e.op == TokKind::DEC;
    if (incdec) m_assign_target = true;
    check_expr(a);
    m_assign_target = false;
    e.varying = a.varying;
    if (a.type.is_error()) return error_type(e);
    if (incdec) {
        if (a.type.base != BaseType::Float || a.type.is_array()) {
            m_diags.error(e.loc, fmt::format("'{}' needs a float variable, not '{}'", op_text(e.op), type_name(a.type)));
            return error_type(e);
        }
        if (!is_lvalue(a)) {
            m_diags.error(e.loc, fmt::format("'{}' needs a variable", op_text(e.op)));
            return error_type(e);
        }
        require_writable(a, e.loc, a.varying);
        if (Symbol* s = lvalue_symbol(a); s && !(s->outer ? s->outer : s)->assigned && !s->warned_unassigned) {
            s->warned_unassigned = true;
            m_diags.warning(a.loc, fmt::format("variable '{}' is used before it is assigned", s->name));
        }
        note_assigned(a);
        e.type = a.type;
        return;
    }
    if (a.type.is_array() || a.type.base == BaseType::String ||
        (e.op == TokKind::NOT && a.type.base != BaseType::Float)) {
        m_diags.error(e.loc, fmt::format("cannot apply '{}' to a '{}'", op_text(e.op), type_name(a.type)));
        return error_type(e);
    }
    e.type = e.op == TokKind::NOT ? Type{BaseType::Float, 0} : a.type;
}

Type Checker::arithmetic_type(TokKind op, Type a, Type b, SourceLoc loc) {
    auto fail = [&]() {
        m_diags.error(loc, fmt::format("cannot apply '{}' to '{}' and '{}'", op_text(op), type_name(a), type_name(b)));
        return Type{BaseType::Error, 0};
    };
    if (a.is_array() || b.is_array() || a.base == BaseType::String || b.base == BaseType::String ||
        a.base == BaseType::Void || b.base == BaseType::Void)
        return fail();
    BaseType x = a.base, y = b.base;
    if (x == BaseType::Matrix || y == BaseType::Matrix) {
        bool mul = op == TokKind::STAR || op == TokKind::SLASH;
        if (mul && (x == y || x == BaseType::Float || y == BaseType::Float)) return Type{BaseType::Matrix, 0};
        if ((op == TokKind::PLUS || op == TokKind::MINUS) && x == y) return Type{BaseType::Matrix, 0};
        return fail();
    }
    if (x == BaseType::Float) return b;
    if (y == BaseType::Float) return a;
    if (x == y) {
        if (x == BaseType::Point && op == TokKind::MINUS) return Type{BaseType::Vector, 0};
        return a;
    }
    if (is_spatial(x) && is_spatial(y)) {
        if (x == BaseType::Point || y == BaseType::Point) return Type{BaseType::Point, 0};
        return Type{BaseType::Vector, 0};
    }
    return fail();
}

void Checker::check_binary(Expr& e, Type hint) {
    Expr& a = *e.args[0];
    Expr& b = *e.args[1];
    // A bare triple takes the other operand's triple type (`Cs * (1, .8, .2)` is a color), or,
    // beside a float, the type the context asks for: then the result has that type.
    auto tuple_hint = [&](const Expr& other) {
        if (is_triple(other.type.base) && !other.type.is_array()) return Type{other.type.base, 0};
        bool arithmetic = e.op == TokKind::PLUS || e.op == TokKind::MINUS || e.op == TokKind::STAR || e.op == TokKind::SLASH;
        return arithmetic && is_triple(hint.base) && !hint.is_array() ? hint : Type{};
    };
    if (is_bare_triple(a) && !is_bare_triple(b)) {
        check_expr(b);
        check_expr(a, tuple_hint(b));
    } else if (is_bare_triple(b)) {
        check_expr(a);
        check_expr(b, tuple_hint(a));
    } else {
        check_expr(a);
        check_expr(b);
    }
    e.varying = a.varying || b.varying;
    if (a.type.is_error() || b.type.is_error()) return error_type(e);
    Type ta = a.type, tb = b.type;
    auto fail = [&]() {
        m_diags.error(e.loc, fmt::format("cannot apply '{}' to '{}' and '{}'", op_text(e.op), type_name(ta), type_name(tb)));
        error_type(e);
    };
    switch (e.op) {
    case TokKind::PLUS:
    case TokKind::MINUS:
    case TokKind::STAR:
    case TokKind::SLASH: e.type = arithmetic_type(e.op, ta, tb, e.loc); return;
    case TokKind::DOT:
        if (ta.is_array() || tb.is_array() || !is_spatial(ta.base) || !is_spatial(tb.base)) {
            if (ta.base == BaseType::Color && tb.base == BaseType::Color && !ta.is_array() && !tb.is_array()) {
                e.type = Type{BaseType::Float, 0};
                return;
            }
            return fail();
        }
        e.type = Type{BaseType::Float, 0};
        return;
    case TokKind::CARET:
        if (ta.is_array() || tb.is_array() || !is_spatial(ta.base) || !is_spatial(tb.base)) return fail();
        e.type = Type{BaseType::Vector, 0};
        return;
    case TokKind::LT:
    case TokKind::GT:
    case TokKind::LE:
    case TokKind::GE:
        if (ta != Type{BaseType::Float, 0} || tb != Type{BaseType::Float, 0}) return fail();
        e.type = Type{BaseType::Float, 0};
        return;
    case TokKind::EQ:
    case TokKind::NE:
        if (ta.is_array() || tb.is_array() || ta.base == BaseType::Void ||
            (conversion_cost(ta, tb) < 0 && conversion_cost(tb, ta) < 0))
            return fail();
        e.type = Type{BaseType::Float, 0};
        return;
    case TokKind::AND:
    case TokKind::OR:
        if (ta != Type{BaseType::Float, 0} || tb != Type{BaseType::Float, 0}) return fail();
        e.type = Type{BaseType::Float, 0};
        return;
    default: return fail();
    }
}

void Checker::require_writable(Expr& target, SourceLoc loc, bool varying_value) {
    Symbol* s = lvalue_symbol(target);
    if (!s) return;
    Symbol* real = s->outer ? s->outer : s;
    if (real->kind == SymbolKind::Global && real->access != 'w') {
        m_diags.error(loc, fmt::format("cannot assign to '{}': it is read-only in a {} shader", s->name,
                                       shader_kind_name(m_kind)));
        return;
    }
    if (real->kind == SymbolKind::Formal && !real->writable) {
        auto& d = m_diags.error(loc, fmt::format("cannot assign to parameter '{}': it is not declared 'output'", s->name));
        d.notes.push_back({real->loc, fmt::format("'{}' declared here", s->name)});
        return;
    }
    // Under a varying condition a uniform variable is still assigned, once, whenever any point
    // runs the assignment (PRMan's, BMRT's and Aqsis's rule; docs/language.md): only a varying
    // value is refused, since it has no one value to give.
    if (!real->varying && varying_value) {
        auto& d = m_diags.error(loc, fmt::format("cannot assign a varying value to uniform variable '{}'", s->name));
        d.notes.push_back({real->loc, fmt::format("'{}' declared uniform here", s->name)});
    }
}

void Checker::note_assigned(Expr& target) {
    if (Symbol* s = lvalue_symbol(target)) (s->outer ? s->outer : s)->assigned = true;
}

void Checker::check_assign(Expr& e) {
    Expr& lhs = *e.args[0];
    Expr& rhs = *e.args[1];
    m_assign_target = e.op == TokKind::ASSIGN;
    check_expr(lhs);
    m_assign_target = false;
    {
        const Symbol* target = lvalue_symbol(lhs);
        if (target && target->outer) target = target->outer;
        UniformValue scope(m_uniform_value, target && !target->varying);
        check_expr(rhs, lhs.type);
    }
    e.type = lhs.type;
    e.varying = lhs.varying;
    // Even a failed assignment was meant to set the variable: no "used before assigned" later.
    if (e.op == TokKind::ASSIGN && is_lvalue(lhs)) note_assigned(lhs);
    if (lhs.type.is_error() || rhs.type.is_error()) return error_type(e);
    if (!is_lvalue(lhs)) {
        m_diags.error(e.loc, fmt::format("the left side of '{}' must be a variable or an array element", op_text(e.op)));
        return error_type(e);
    }
    Type value = rhs.type;
    if (e.op != TokKind::ASSIGN) {
        static const std::unordered_map<TokKind, TokKind> kOp = {
            {TokKind::PLUS_ASSIGN, TokKind::PLUS}, {TokKind::MINUS_ASSIGN, TokKind::MINUS},
            {TokKind::STAR_ASSIGN, TokKind::STAR}, {TokKind::SLASH_ASSIGN, TokKind::SLASH}};
        value = arithmetic_type(kOp.at(e.op), lhs.type, rhs.type, e.loc);
        if (value.is_error()) return error_type(e);
    }
    Symbol* s = lvalue_symbol(lhs);
    if (lhs.type.is_array() && e.op != TokKind::ASSIGN) {
        m_diags.error(e.loc, "compound assignment to a whole array");
        return error_type(e);
    }
    if (conversion_cost(value, lhs.type) < 0) {
        m_diags.error(e.loc, fmt::format("cannot assign '{}' to '{}' variable '{}'", type_name(value), type_name(lhs.type),
                                         s ? s->name : lhs.name));
        return error_type(e);
    }
    require_writable(lhs, e.loc, rhs.varying || (lhs.kind == ExprKind::Index && lhs.args[1]->varying));
    note_assigned(lhs);
}

void Checker::check_ternary(Expr& e, Type hint) {
    check_condition(*e.args[0], "a '?:' condition");
    check_expr(*e.args[1], hint);
    check_expr(*e.args[2], hint);
    Type a = e.args[1]->type, b = e.args[2]->type;
    e.varying = e.args[0]->varying || e.args[1]->varying || e.args[2]->varying;
    if (a.is_error() || b.is_error() || e.args[0]->type.is_error()) return error_type(e);
    if (a == b) {
        e.type = a;
    } else if (conversion_cost(a, b) > 0 && conversion_cost(b, a) < 0) {
        e.type = b;
    } else if (conversion_cost(b, a) > 0 && conversion_cost(a, b) < 0) {
        e.type = a;
    } else if (is_spatial(a.base) && is_spatial(b.base) && !a.is_array() && !b.is_array()) {
        e.type = !hint.is_error() && is_spatial(hint.base) ? hint : Type{BaseType::Vector, 0};
    } else {
        m_diags.error(e.loc, fmt::format("the branches of '?:' have incompatible types '{}' and '{}'", type_name(a), type_name(b)));
        return error_type(e);
    }
    if (e.type.base == BaseType::String && e.args[0]->varying) {
        m_diags.error(e.loc, "a string '?:' needs a uniform condition: strings are always uniform");
        e.varying = false;
    }
    if (e.type.base == BaseType::String) e.varying = false;
}

// --- driver --------------------------------------------------------------------------------------

// Declares the predefined variables in the current scope, with what a shader of kind `k` (or,
// for None, any function) may do with them.
void Checker::declare_globals(ShaderKind k) {
    for (const GlobalRow& g : kGlobals) {
        Symbol* s = new_symbol(g.name, SourceLoc{}, SymbolKind::Global, Type{base_of_code(g.type), 0});
        s->owner = nullptr;
        s->varying = g.detail == 'V';
        s->detail = s->varying ? Detail::Varying : Detail::Uniform;
        s->access = global_access(g, k);
        s->writable = s->access == 'w';
        s->assigned = true;
        declare(s);
    }
}

void Checker::run() {
    // The file scope holds the functions and the globals as functions see them; the shader gets
    // a scope of its own with its kind's access rules.
    push_scope(nullptr);
    declare_globals(ShaderKind::None);
    // Top-level functions are visible from their definition on, so a function cannot call one
    // defined after it, and recursion shows as a call to a function still being checked.
    for (auto& fp : m_prog.functions) {
        Function& f = *fp;
        if (f.kind != ShaderKind::None) {
            push_scope(nullptr);
            declare_globals(f.kind);
            check_function(f);
            pop_scope();
            continue;
        }
        // Declared before its body is checked, so a call to itself is found and reported.
        m_scopes.front().funcs[f.name].push_back(&f);
        check_function(f);
    }
    if (!m_prog.shader && !m_diags.has_errors()) {
        SourceLoc end;
        m_diags.error(end, "no shader is defined (expected 'surface', 'displacement', 'light', 'volume' or 'imager')");
    }
}

}  // namespace

bool check_program(Program& program, Diagnostics& diags) {
    size_t before = diags.error_count();
    Checker c(program, diags);
    c.run();
    return diags.error_count() == before;
}

}  // namespace mortar
