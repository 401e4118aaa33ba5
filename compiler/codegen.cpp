// Code generation: infers what can stay uniform, then walks the checked tree emitting bytecode.
// User functions are inlined (RSL has no recursion), so a function's formals alias its arguments.
#include "compiler/codegen.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <unordered_map>
#include <unordered_set>

#include <fmt/format.h>

#include "compiler/builtins.h"
#include "runtime/rsl_math.h"

namespace mortar {

namespace {

using bc::Op;
using bc::RegKind;

RegKind kind_of(BaseType b) {
    switch (b) {
    case BaseType::Color:
    case BaseType::Point:
    case BaseType::Vector:
    case BaseType::Normal: return RegKind::Triple;
    case BaseType::Matrix: return RegKind::Matrix;
    case BaseType::String: return RegKind::String;
    default: return RegKind::Float;
    }
}

char type_letter(BaseType b) {
    switch (b) {
    case BaseType::Color: return 'c';
    case BaseType::Point: return 'p';
    case BaseType::Vector: return 'v';
    case BaseType::Normal: return 'n';
    case BaseType::Matrix: return 'm';
    case BaseType::String: return 's';
    default: return 'f';
    }
}

struct Reg {
    uint32_t id = UINT32_MAX;
    RegKind kind = RegKind::Float;
    bool varying = false;
    uint32_t length = 1;
    bool valid() const { return id != UINT32_MAX; }
};

bool is_mask_op(Op op) {
    switch (op) {
    case Op::IFV: case Op::ELSEV: case Op::ENDIFV: case Op::LOOPV: case Op::LOOPTEST: case Op::BREAKV:
    case Op::CONTV: case Op::CONTPOINT: case Op::ENDLOOPV: case Op::FUNCV: case Op::RETV: case Op::ENDFUNCV:
    case Op::PARAMDEF: case Op::ILLUMV: case Op::ILLUMNEXT:
        return true;
    default: return false;
    }
}

const Symbol* root(const Symbol* s) {
    while (s && s->outer) s = s->outer;
    return s;
}

// A loop being generated: where break and continue go.
struct LoopInfo {
    bool varying_form = false;
    std::vector<uint32_t> break_jumps;
    std::vector<uint32_t> continue_jumps;
};

// An inlined function call being generated.
struct InlineInfo {
    const Function* function = nullptr;
    Reg result;
    bool varying_form = false;
    std::vector<uint32_t> return_jumps;
    size_t loop_base = 0;
};

class Codegen {
public:
    Codegen(const Program& prog, const SourceManager& sm, Diagnostics& diags, const CodegenOptions& opts,
            bc::Program& out)
        : m_prog(prog), m_sm(sm), m_diags(diags), m_opts(opts), m_out(out) {}

    bool run();

private:
    // --- uniform/varying inference ---
    void infer();
    bool vary(const Expr& e);
    bool sym_vary(const Symbol* s) {
        auto it = m_vary.find(root(s));
        return it != m_vary.end() && it->second;
    }
    void mark(const Symbol* s, bool v);
    void infer_expr(const Expr& e, int depth);
    void infer_stmt(const Stmt& s, int depth);
    void infer_function(const Function& f);
    bool has_varying_exit(const Stmt& loop);

    // --- registers and constants ---
    Reg new_reg(RegKind kind, bool varying, uint32_t length = 1, const std::string& name = "");
    Reg temp(RegKind kind, bool varying);
    void free_temps_to(size_t mark);
    Reg const_numbers(RegKind kind, const std::vector<float>& values);
    Reg const_float(float v) { return const_numbers(RegKind::Float, {v}); }
    Reg const_string(const std::string& s);
    uint32_t str(const std::string& s);
    const std::vector<float>* const_value(Reg r) const {
        auto it = m_consts.find(r.id);
        return it == m_consts.end() ? nullptr : &it->second;
    }

    // --- emission ---
    uint32_t emit(Op op, uint32_t a = 0, uint32_t b = 0, uint32_t c = 0, uint32_t d = 0);
    uint32_t here() const { return static_cast<uint32_t>(m_out.code.size()); }
    void set_line(SourceLoc loc);

    // --- expressions ---
    Reg gen(const Expr& e, Reg want = {});
    void gen_into(const Expr& e, Reg dest);
    Reg convert(Reg r, RegKind to, Reg want = {});
    Reg move_into(Reg value, Reg dest);
    Reg dest_for(Reg want, RegKind kind, bool varying);
    Reg var_reg(const Symbol* s);
    Reg global_reg(const Symbol* s);
    Reg global_reg(const std::string& name, BaseType type, bool varying);
    static uint32_t row_of(const char* name, const char* signature);
    Reg gen_binary(const Expr& e, Reg want) { return binary_op(e.op, gen(*e.args[0]), gen(*e.args[1]), want); }
    Reg binary_op(TokKind op, Reg a, Reg b, Reg want);
    Reg gen_call(const Expr& e, Reg want);
    Reg gen_builtin(const Expr& e, Reg want);
    Reg gen_inline(const Expr& e, Reg want);
    Reg gen_cast(const Expr& e, Reg want);
    Reg gen_assign(const Expr& e, Reg want);
    void store(const Expr& target, Reg value);
    Reg emit_call(uint32_t row, Reg dest, const std::vector<Reg>& args);
    std::optional<std::vector<float>> fold(TokKind op, const std::vector<float>& a, const std::vector<float>& b,
                                           RegKind ka, RegKind kb, RegKind& kout);
    std::optional<float> fold_builtin(const std::string& name, const std::vector<float>& a);

    // --- statements ---
    void gen_stmt(const Stmt& s);
    void gen_decl(const VarDecl& d, bool assigned_next);
    bool assigned_before_use(const Symbol* sym, const std::vector<StmtPtr>& block, size_t from) const;
    void gen_if(const Stmt& s);
    void gen_loop(const Stmt& s);
    void gen_light_statement(const Stmt& s);
    void gen_illuminance(const Stmt& s);

    // --- bandlimiting (--bandlimit) ---
    void note(SourceLoc loc, const std::string& what);
    Reg smoothed_call(const Expr& e, Reg want);
    Reg smooth1(const char* rule, const char* sig, Reg x, std::vector<Reg> before, std::vector<Reg> after, Reg want,
                const Expr* source = nullptr);
    bool smoothable_cond(const Expr& c);
    Reg cond_weight(const Expr& c);
    bool blendable(const Stmt& s, std::vector<const Symbol*>& assigned, std::unordered_set<const Symbol*>& declared);
    bool blendable_expr(const Expr& e, std::vector<const Symbol*>& assigned);
    bool gen_if_blended(const Stmt& s);
    bool fract_source(const Expr& y, Reg& centre, Reg& width, Reg& period);
    Reg bl_fract_assign(const Expr& e);
    void bl_forget(const Symbol* written);
    void bl_moments(const Expr* source, Reg x, Reg& width, Reg& centre);
    bool bl_var_moments(const Expr& v, Reg& width, Reg& centre);
    bool bl_sym_moments(const Symbol* sym, Reg& width, Reg& centre);
    bool bl_shifted_moments(const Expr& e, std::pair<Reg, Reg>& moments);
    Reg gen_assign_plain(const Expr& e);

    // --- optimisation ---
    void remove_dead_code();
    void remove_overwritten_stores(std::vector<bool>& dead);

    const Program& m_prog;
    const SourceManager& m_sm;
    Diagnostics& m_diags;
    const CodegenOptions& m_opts;
    bc::Program& m_out;

    std::unordered_map<const Symbol*, bool> m_vary;
    std::unordered_map<const Symbol*, int> m_decl_depth;
    std::unordered_map<const Function*, bool> m_ret_vary;
    std::unordered_map<const Function*, bool> m_body_vary;                 // a varying return inside
    std::unordered_map<const Function*, std::vector<const Symbol*>> m_extern_writes;
    std::vector<const Function*> m_infer_funcs;
    bool m_changed = false;

    std::vector<std::unordered_map<const Symbol*, Reg>> m_frames;  // variables per inlined instance
    std::unordered_map<std::string, Reg> m_globals;
    std::unordered_map<uint32_t, std::vector<float>> m_consts;
    // Keyed by the values' bits, so -0.0 and 0.0 stay two constants and a NaN is itself (a
    // float comparison would merge the first pair and is no ordering at all for NaN).
    std::map<std::pair<int, std::vector<uint32_t>>, Reg> m_const_pool;
    std::unordered_map<std::string, uint32_t> m_strings;
    std::unordered_map<std::string, Reg> m_string_consts;
    std::vector<Reg> m_temps_in_use;
    std::vector<Reg> m_free_temps;
    std::vector<LoopInfo> m_loops;
    std::vector<InlineInfo> m_inlines;
    int m_varying_depth = 0;  // varying constructs open around the code being generated
    // --bandlimit: a variable's footprint width and centre, taken once for all the operations on
    // it in straight-line code (forgotten when it is written, and at every branch, loop and call).
    std::unordered_map<const Symbol*, std::pair<Reg, Reg>> m_bl_moments;
    // --bandlimit's fract idiom over straight-line code: v = floor(x) (v -> x), then x -= v makes x
    // the exact fract of its old value, whose footprint centre and width are kept here, so steps
    // and comparisons on it are filtered as the pulse train they are.
    std::unordered_map<const Symbol*, const Symbol*> m_bl_floor_of;
    std::unordered_map<const Symbol*, std::pair<Reg, Reg>> m_bl_fract;
    uint32_t m_line_file = UINT32_MAX, m_line = 0;
    bool m_shader_frame = false;  // the shader's body runs in a function frame (a varying return)
};

// --- inference ---------------------------------------------------------------------------------

void Codegen::mark(const Symbol* s, bool v) {
    s = root(s);
    if (!s || !v) return;
    if (s->kind == SymbolKind::Global || s->kind == SymbolKind::Param) return;  // fixed by declaration
    if (s->detail == Detail::Uniform || s->type.base == BaseType::String) return;
    bool& cur = m_vary[s];
    if (!cur) {
        cur = true;
        m_changed = true;
    }
}

bool Codegen::vary(const Expr& e) {
    switch (e.kind) {
    case ExprKind::Number:
    case ExprKind::String: return false;
    case ExprKind::Ident: return e.symbol && sym_vary(e.symbol);
    case ExprKind::Call: {
        if (e.type.base == BaseType::String) return false;
        bool v = false;
        if (e.builtin) {
            v = (e.builtin->flags & kBuiltinVarying) != 0;
            for (size_t i = 0; i < e.args.size(); ++i) {
                bool out = i < e.builtin->args.size() && e.builtin->args[i].output;
                if (!out) v |= vary(*e.args[i]);
            }
        } else if (e.function) {
            v = m_ret_vary[e.function];
            for (const auto& a : e.args) v |= vary(*a);
        }
        return v;
    }
    case ExprKind::Assign:
        return vary(*e.args[0]);
    default: {
        if (e.type.base == BaseType::String) return false;
        bool v = false;
        for (const auto& a : e.args) v |= vary(*a);
        if (e.space) v |= vary(*e.space);
        return v;
    }
    }
}

void Codegen::infer_expr(const Expr& e, int depth) {
    for (const auto& a : e.args) infer_expr(*a, depth);
    if (e.space) infer_expr(*e.space, depth);
    auto assigned = [&](const Expr& target, bool value_varying) {
        const Expr* base = target.kind == ExprKind::Index ? target.args[0].get() : &target;
        if (base->kind != ExprKind::Ident || !base->symbol) return;
        const Symbol* s = root(base->symbol);
        bool v = value_varying || (target.kind == ExprKind::Index && vary(*target.args[1]));
        auto it = m_decl_depth.find(s);
        int decl = it == m_decl_depth.end() ? 0 : it->second;
        mark(s, v || depth > decl);
    };
    switch (e.kind) {
    case ExprKind::Assign: assigned(*e.args[0], vary(*e.args[1])); break;
    case ExprKind::Unary:
    case ExprKind::Postfix:
        if (e.op == TokKind::INC || e.op == TokKind::DEC) assigned(*e.args[0], false);
        break;
    case ExprKind::Call:
        if (e.function) {
            const Function& f = *e.function;
            for (size_t i = 0; i < e.args.size() && i < f.params.size(); ++i) {
                const Symbol* formal = f.params[i].symbol;
                mark(formal, vary(*e.args[i]));
                if (f.params[i].spec.output) assigned(*e.args[i], sym_vary(formal));
            }
            for (const Symbol* s : m_extern_writes[&f]) {
                auto it = m_decl_depth.find(s);
                int decl = it == m_decl_depth.end() ? 0 : it->second;
                mark(s, depth > decl);
            }
        } else if (e.builtin) {
            bool v = vary(e);
            for (size_t i = 0; i < e.builtin->args.size() && i < e.args.size(); ++i)
                if (e.builtin->args[i].output) assigned(*e.args[i], v);
        }
        break;
    default: break;
    }
}

// Does a break, continue (or, in a function, a return) inside this loop run under a condition
// that is varying relative to the loop? Then its iterations differ between lanes.
bool Codegen::has_varying_exit(const Stmt& loop) {
    bool found = false;
    std::function<void(const Stmt&, bool)> walk = [&](const Stmt& s, bool under) {
        switch (s.kind) {
        case StmtKind::Break:
        case StmtKind::Continue:
        case StmtKind::Return: found |= under; return;
        case StmtKind::If:
            for (const auto& b : s.body) walk(*b, under || vary(*s.cond));
            return;
        case StmtKind::While:
        case StmtKind::For:
            for (const auto& b : s.body) walk(*b, under || (s.cond && vary(*s.cond)));
            return;
        case StmtKind::Illuminance:
            for (const auto& b : s.body) walk(*b, true);
            return;
        case StmtKind::Function: return;
        default:
            for (const auto& b : s.body) walk(*b, under);
        }
    };
    walk(*loop.body[0], false);
    return found;
}

void Codegen::infer_stmt(const Stmt& s, int depth) {
    switch (s.kind) {
    case StmtKind::Decl:
        for (const auto& d : s.decls) {
            if (!d.symbol) continue;
            m_decl_depth[root(d.symbol)] = depth;
            if (d.init) {
                infer_expr(*d.init, depth);
                mark(d.symbol, vary(*d.init));
            }
            for (const auto& e : d.list_init) {
                infer_expr(*e, depth);
                mark(d.symbol, vary(*e));
            }
        }
        return;
    case StmtKind::Expr: infer_expr(*s.expr, depth); return;
    case StmtKind::If: {
        infer_expr(*s.cond, depth);
        int inner = depth + (vary(*s.cond) ? 1 : 0);
        for (const auto& b : s.body) infer_stmt(*b, inner);
        return;
    }
    case StmtKind::While:
    case StmtKind::For: {
        if (s.init) infer_expr(*s.init, depth);
        if (s.cond) infer_expr(*s.cond, depth);
        int inner = depth + ((s.cond && vary(*s.cond)) || has_varying_exit(s) ? 1 : 0);
        infer_stmt(*s.body[0], inner);
        if (s.step) infer_expr(*s.step, inner);
        if (s.cond) infer_expr(*s.cond, inner);
        return;
    }
    case StmtKind::Return:
        if (s.expr) infer_expr(*s.expr, depth);
        if (!m_infer_funcs.empty()) {
            const Function* f = m_infer_funcs.back();
            if (f->kind == ShaderKind::None) {
                bool v = (s.expr && vary(*s.expr)) || depth > 0;
                if (v && !m_ret_vary[f]) {
                    m_ret_vary[f] = true;
                    m_changed = true;
                }
            }
            if (depth > 0 && !m_body_vary[f]) {
                m_body_vary[f] = true;
                m_changed = true;
            }
        }
        return;
    case StmtKind::Illuminance:
    case StmtKind::Illuminate:
    case StmtKind::Solar:
        for (const auto& a : s.args) infer_expr(*a, depth);
        infer_stmt(*s.body[0], depth + 1);
        return;
    case StmtKind::Function: infer_function(*s.function); return;
    case StmtKind::Block:
        for (const auto& b : s.body) infer_stmt(*b, depth);
        return;
    default: return;
    }
}

void Codegen::infer_function(const Function& f) {
    m_infer_funcs.push_back(&f);
    for (const auto& p : f.params) {
        if (!p.symbol) continue;
        m_decl_depth[root(p.symbol)] = 0;
        if (p.init) infer_expr(*p.init, 0);
    }
    int depth = m_body_vary[&f] ? 1 : 0;
    infer_stmt(*f.body, depth);
    // The outer variables this function writes through `extern` are written at each call site.
    std::vector<const Symbol*> writes;
    std::function<void(const Expr&)> scan = [&](const Expr& e) {
        for (const auto& a : e.args) scan(*a);
        if (e.kind == ExprKind::Assign) {
            const Expr* b = e.args[0]->kind == ExprKind::Index ? e.args[0]->args[0].get() : e.args[0].get();
            if (b->kind == ExprKind::Ident && b->symbol && b->symbol->outer) writes.push_back(root(b->symbol));
        }
    };
    std::function<void(const Stmt&)> walk = [&](const Stmt& s) {
        if (s.expr) scan(*s.expr);
        for (const auto& b : s.body) walk(*b);
    };
    walk(*f.body);
    if (writes.size() != m_extern_writes[&f].size()) {
        m_extern_writes[&f] = writes;
        m_changed = true;
    }
    m_infer_funcs.pop_back();
}

void Codegen::infer() {
    for (const auto& sp : m_prog.symbols) {
        const Symbol* s = sp.get();
        if (s->outer) continue;
        bool v = s->type.base != BaseType::String &&
                 (s->kind == SymbolKind::Global || s->kind == SymbolKind::Param ? s->varying
                                                                                 : s->detail == Detail::Varying);
        m_vary[s] = v;
    }
    for (int round = 0; round < 64; ++round) {
        m_changed = false;
        for (const auto& f : m_prog.functions) infer_function(*f);
        if (!m_changed) break;
    }
}

// --- registers ---------------------------------------------------------------------------------

uint32_t Codegen::str(const std::string& s) {
    auto it = m_strings.find(s);
    if (it != m_strings.end()) return it->second;
    uint32_t id = static_cast<uint32_t>(m_out.strings.size());
    m_out.strings.push_back(s);
    m_strings.emplace(s, id);
    return id;
}

Reg Codegen::new_reg(RegKind kind, bool varying, uint32_t length, const std::string& name) {
    Reg r;
    r.id = static_cast<uint32_t>(m_out.regs.size());
    r.kind = kind;
    r.varying = varying && kind != RegKind::String;
    r.length = length;
    bc::Register reg;
    reg.kind = kind;
    reg.varying = r.varying;
    reg.length = length;
    if (!name.empty()) reg.name = str(name);
    m_out.regs.push_back(reg);
    return r;
}

Reg Codegen::temp(RegKind kind, bool varying) {
    varying = varying && kind != RegKind::String;
    for (size_t i = 0; i < m_free_temps.size(); ++i) {
        if (m_free_temps[i].kind == kind && m_free_temps[i].varying == varying) {
            Reg r = m_free_temps[i];
            m_free_temps.erase(m_free_temps.begin() + static_cast<long>(i));
            m_temps_in_use.push_back(r);
            return r;
        }
    }
    Reg r = new_reg(kind, varying);
    m_temps_in_use.push_back(r);
    return r;
}

void Codegen::free_temps_to(size_t mark) {
    while (m_temps_in_use.size() > mark) {
        m_free_temps.push_back(m_temps_in_use.back());
        m_temps_in_use.pop_back();
    }
}

Reg Codegen::const_numbers(RegKind kind, const std::vector<float>& values) {
    std::vector<uint32_t> bits(values.size());
    std::memcpy(bits.data(), values.data(), values.size() * sizeof(float));
    auto key = std::make_pair(static_cast<int>(kind), std::move(bits));
    auto it = m_const_pool.find(key);
    if (it != m_const_pool.end()) return it->second;
    uint32_t length = static_cast<uint32_t>(values.size() / static_cast<size_t>(bc::components(kind)));
    Reg r = new_reg(kind, false, length);
    m_out.numbers.push_back(bc::NumberInit{r.id, values});
    m_consts[r.id] = values;
    m_const_pool.emplace(key, r);
    return r;
}

Reg Codegen::const_string(const std::string& s) {
    auto it = m_string_consts.find(s);
    if (it != m_string_consts.end()) return it->second;
    Reg r = new_reg(RegKind::String, false);
    m_out.string_inits.push_back(bc::StringInit{r.id, {str(s)}});
    m_string_consts.emplace(s, r);
    return r;
}

Reg Codegen::global_reg(const Symbol* s) { return global_reg(s->name, s->type.base, s->varying); }

// A predefined variable's register, created (and listed for the host to bind) on first use.
Reg Codegen::global_reg(const std::string& name, BaseType type, bool varying) {
    auto it = m_globals.find(name);
    if (it != m_globals.end()) return it->second;
    Reg r = new_reg(kind_of(type), varying, 1, name);
    m_out.globals.push_back(bc::Global{str(name), r.id, false});
    m_globals.emplace(name, r);
    return r;
}

// The builtins.def row of `name` with exactly this signature (the caller knows it exists).
uint32_t Codegen::row_of(const char* name, const char* signature) {
    for (auto* r : builtin_rows(name))
        if (r->signature == signature) return static_cast<uint32_t>(r->index);
    // An invariant, not a user error: codegen asks only for rows builtins.def has.
    std::fprintf(stderr, "internal error: builtins.def has no row %s %s\n", name, signature);
    std::abort();
}

Reg Codegen::var_reg(const Symbol* s) {
    const Symbol* r = root(s);
    if (r->kind == SymbolKind::Global) return global_reg(r);
    for (auto it = m_frames.rbegin(); it != m_frames.rend(); ++it) {
        auto f = it->find(r);
        if (f != it->end()) return f->second;
    }
    // A variable seen before its declaration was generated (cannot happen in checked code).
    Reg reg = new_reg(kind_of(r->type.base), sym_vary(r), r->type.array > 0 ? static_cast<uint32_t>(r->type.array) : 1,
                      r->name);
    m_frames.back()[r] = reg;
    return reg;
}

// --- emission ----------------------------------------------------------------------------------

uint32_t Codegen::emit(Op op, uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
    bc::Instr in;
    in.op = op;
    in.a = a;
    in.b = b;
    in.c = c;
    in.d = d;
    m_out.code.push_back(in);
    return here() - 1;
}

void Codegen::set_line(SourceLoc loc) {
    SourceLoc u = m_sm.user_loc(loc);
    if (!u.valid()) return;
    uint32_t file = str(m_sm.file(u.file).path);
    if (file == m_line_file && u.line == m_line) return;
    m_line_file = file;
    m_line = u.line;
    if (!m_out.lines.empty() && m_out.lines.back().pc == here()) {
        m_out.lines.back().file = file;
        m_out.lines.back().line = u.line;
    } else {
        m_out.lines.push_back(bc::LineEntry{here(), file, u.line});
    }
}

// --- expressions -------------------------------------------------------------------------------

// A destination for a result of `kind`: the wanted register if it fits, else a new temporary.
Reg Codegen::dest_for(Reg want, RegKind kind, bool varying) {
    if (want.valid() && want.kind == kind && want.length == 1 && (want.varying || !varying)) return want;
    return temp(kind, varying);
}

Reg Codegen::move_into(Reg value, Reg dest) {
    if (!dest.valid() || value.id == dest.id) return value;
    if (value.kind != dest.kind) value = convert(value, dest.kind, dest);
    if (value.id != dest.id) emit(Op::MOV, dest.id, value.id);
    return dest;
}

Reg Codegen::convert(Reg r, RegKind to, Reg want) {
    if (r.kind == to) return r;
    if (r.kind == RegKind::Float && (to == RegKind::Triple || to == RegKind::Matrix)) {
        if (const auto* c = const_value(r)) {
            float v = (*c)[0];
            if (to == RegKind::Triple) return const_numbers(to, {v, v, v});
            std::vector<float> m(16, 0.0f);
            m[0] = m[5] = m[10] = m[15] = v;
            return const_numbers(to, m);
        }
        Reg d = dest_for(want, to, r.varying);
        emit(to == RegKind::Triple ? Op::F2T : Op::F2M, d.id, r.id);
        return d;
    }
    return r;  // the checker allows nothing else
}

void Codegen::gen_into(const Expr& e, Reg dest) {
    Reg r = gen(e, dest);
    move_into(r, dest);
}

std::optional<std::vector<float>> Codegen::fold(TokKind op, const std::vector<float>& a, const std::vector<float>& b,
                                                RegKind ka, RegKind kb, RegKind& kout) {
    if (ka == RegKind::Matrix || kb == RegKind::Matrix || ka == RegKind::String || kb == RegKind::String)
        return std::nullopt;
    size_t n = std::max(a.size(), b.size());
    auto at = [](const std::vector<float>& v, size_t i) { return v.size() == 1 ? v[0] : v[i]; };
    std::vector<float> r;
    kout = n == 3 ? RegKind::Triple : RegKind::Float;
    switch (op) {
    case TokKind::PLUS: for (size_t i = 0; i < n; ++i) r.push_back(at(a, i) + at(b, i)); return r;
    case TokKind::MINUS: for (size_t i = 0; i < n; ++i) r.push_back(at(a, i) - at(b, i)); return r;
    case TokKind::STAR: for (size_t i = 0; i < n; ++i) r.push_back(at(a, i) * at(b, i)); return r;
    case TokKind::SLASH: for (size_t i = 0; i < n; ++i) r.push_back(rsl::safe_div(at(a, i), at(b, i))); return r;
    default: break;
    }
    if (n != 1) return std::nullopt;
    kout = RegKind::Float;
    float x = a[0], y = b[0];
    switch (op) {
    case TokKind::LT: return std::vector<float>{x < y ? 1.0f : 0.0f};
    case TokKind::GT: return std::vector<float>{x > y ? 1.0f : 0.0f};
    case TokKind::LE: return std::vector<float>{x <= y ? 1.0f : 0.0f};
    case TokKind::GE: return std::vector<float>{x >= y ? 1.0f : 0.0f};
    case TokKind::EQ: return std::vector<float>{x == y ? 1.0f : 0.0f};
    case TokKind::NE: return std::vector<float>{x != y ? 1.0f : 0.0f};
    case TokKind::AND: return std::vector<float>{x != 0 && y != 0 ? 1.0f : 0.0f};
    case TokKind::OR: return std::vector<float>{x != 0 || y != 0 ? 1.0f : 0.0f};
    default: return std::nullopt;
    }
}

// Builtins folded when every argument is a constant float: the runtime's own scalar functions.
std::optional<float> Codegen::fold_builtin(const std::string& name, const std::vector<float>& a) {
    static const std::unordered_map<std::string, float (*)(float)> one = {
        {"radians", rsl::radians}, {"degrees", rsl::degrees}, {"sin", rsl::sin},     {"cos", rsl::cos},
        {"tan", rsl::tan},         {"asin", rsl::asin},       {"acos", rsl::acos},   {"sqrt", rsl::sqrt},
        {"abs", rsl::abs},         {"floor", rsl::floor},     {"ceil", rsl::ceil},   {"round", rsl::round},
        {"sign", rsl::sign},       {"exp", rsl::exp},         {"inversesqrt", rsl::inversesqrt},
    };
    static const std::unordered_map<std::string, float (*)(float, float)> two = {
        {"mod", rsl::mod}, {"min", rsl::min}, {"max", rsl::max}, {"pow", rsl::pow}, {"step", rsl::step},
    };
    if (a.size() == 1) {
        auto it = one.find(name);
        if (it != one.end()) return it->second(a[0]);
    }
    if (a.size() == 2) {
        auto it = two.find(name);
        if (it != two.end()) return it->second(a[0], a[1]);
    }
    if (a.size() == 3 && name == "clamp") return rsl::clamp(a[0], a[1], a[2]);
    if (a.size() == 3 && name == "mix") return rsl::mix(a[0], a[1], a[2]);
    if (a.size() == 3 && name == "smoothstep") return rsl::smoothstep(a[0], a[1], a[2]);
    return std::nullopt;
}

Reg Codegen::gen(const Expr& e, Reg want) {
    switch (e.kind) {
    case ExprKind::Number: return const_float(static_cast<float>(e.number));
    case ExprKind::String: return const_string(e.name);
    case ExprKind::Ident: return var_reg(e.symbol);
    case ExprKind::Index: {
        Reg arr = var_reg(e.args[0]->symbol);
        Reg idx = gen(*e.args[1]);
        Reg d = dest_for(want, arr.kind, arr.varying || idx.varying);
        emit(Op::AGET, d.id, arr.id, idx.id);
        return d;
    }
    case ExprKind::Call: return gen_call(e, want);
    case ExprKind::Cast: return gen_cast(e, want);
    case ExprKind::Tuple: {
        std::vector<Reg> parts;
        bool v = false;
        bool all_const = true;
        for (const auto& a : e.args) {
            parts.push_back(gen(*a));
            v |= parts.back().varying;
            all_const &= const_value(parts.back()) != nullptr;
        }
        RegKind k = parts.size() == 16 ? RegKind::Matrix : RegKind::Triple;
        if (all_const) {
            std::vector<float> vals;
            for (const Reg& p : parts) vals.push_back((*const_value(p))[0]);
            return const_numbers(k, vals);
        }
        Reg d = dest_for(want, k, v);
        if (k == RegKind::Triple) {
            emit(Op::MAKET, d.id, parts[0].id, parts[1].id, parts[2].id);
        } else {
            uint32_t at = static_cast<uint32_t>(m_out.args.size());
            for (const Reg& p : parts) m_out.args.push_back(p.id);
            emit(Op::MAKEM, d.id, at, 16);
        }
        return d;
    }
    case ExprKind::Unary: {
        if (e.op == TokKind::INC || e.op == TokKind::DEC) {
            m_bl_moments.clear();
            Reg var = gen(*e.args[0]);
            Reg one = const_float(1.0f);
            if (e.args[0]->kind == ExprKind::Index) {
                Reg t = temp(var.kind, var.varying);
                emit(e.op == TokKind::INC ? Op::ADD : Op::SUB, t.id, var.id, one.id);
                store(*e.args[0], t);
                return t;
            }
            emit(e.op == TokKind::INC ? Op::ADD : Op::SUB, var.id, var.id, one.id);
            return var;
        }
        Reg a = gen(*e.args[0]);
        if (e.op == TokKind::PLUS) return a;
        if (const auto* c = const_value(a)) {
            std::vector<float> v = *c;
            for (float& x : v) x = e.op == TokKind::NOT ? (x == 0 ? 1.0f : 0.0f) : -x;
            return const_numbers(e.op == TokKind::NOT ? RegKind::Float : a.kind, v);
        }
        if (e.op == TokKind::NOT) {
            Reg d = dest_for(want, RegKind::Float, a.varying);
            emit(Op::NOT, d.id, a.id);
            return d;
        }
        Reg d = dest_for(want, a.kind, a.varying);
        emit(a.kind == RegKind::Matrix ? Op::MNEG : Op::NEG, d.id, a.id);
        return d;
    }
    case ExprKind::Postfix: {
        m_bl_moments.clear();
        Reg var = gen(*e.args[0]);
        Reg old = temp(var.kind, var.varying);
        emit(Op::MOV, old.id, var.id);
        Reg one = const_float(1.0f);
        if (e.args[0]->kind == ExprKind::Index) {
            Reg t = temp(var.kind, var.varying);
            emit(e.op == TokKind::INC ? Op::ADD : Op::SUB, t.id, old.id, one.id);
            store(*e.args[0], t);
        } else {
            emit(e.op == TokKind::INC ? Op::ADD : Op::SUB, var.id, var.id, one.id);
        }
        return old;
    }
    case ExprKind::Binary: return gen_binary(e, want);
    case ExprKind::Assign: return gen_assign(e, want);
    case ExprKind::Ternary: {
        RegKind k = kind_of(e.type.base);
        if (m_opts.bandlimit && vary(*e.args[0]) && smoothable_cond(*e.args[0]) &&
            (k == RegKind::Float || k == RegKind::Triple)) {
            // --bandlimit: a varying comparison selects by its smoothed weight, mix(b, a, w).
            Reg w = cond_weight(*e.args[0]);
            Reg a = convert(gen(*e.args[1]), k);
            Reg b = convert(gen(*e.args[2]), k);
            note(e.loc, "?: blended by its smoothed condition");
            return emit_call(row_of("mix", "g(g,g,f)"), dest_for(want, k, true), {b, a, w});
        }
        Reg c = gen(*e.args[0]);
        if (const auto* cv = const_value(c)) {
            Reg r = gen(*e.args[(*cv)[0] != 0 ? 1 : 2], want);
            return convert(r, k, want);
        }
        Reg a = convert(gen(*e.args[1]), k);
        Reg b = convert(gen(*e.args[2]), k);
        Reg d = dest_for(want, k, c.varying || a.varying || b.varying);
        emit(Op::SELECT, d.id, c.id, a.id, b.id);
        return d;
    }
    }
    return const_float(0);
}

Reg Codegen::binary_op(TokKind op, Reg a, Reg b, Reg want) {
    bool v = a.varying || b.varying;
    const auto* ca = const_value(a);
    const auto* cb = const_value(b);
    if (ca && cb && m_opts.optimize) {
        RegKind k;
        if (auto r = fold(op, *ca, *cb, a.kind, b.kind, k)) return const_numbers(k, *r);
    }
    switch (op) {
    case TokKind::PLUS:
    case TokKind::MINUS:
    case TokKind::STAR:
    case TokKind::SLASH: {
        if (a.kind == RegKind::Matrix || b.kind == RegKind::Matrix) {
            a = convert(a, RegKind::Matrix);
            b = convert(b, RegKind::Matrix);
            Reg d = dest_for(want, RegKind::Matrix, v);
            Op mop = op == TokKind::PLUS ? Op::MADD : op == TokKind::MINUS ? Op::MSUB
                  : op == TokKind::STAR ? Op::MMUL : Op::MDIV;
            emit(mop, d.id, a.id, b.id);
            return d;
        }
        // A triple times or over a float needs no promotion.
        if (a.kind == RegKind::Triple && b.kind == RegKind::Float && (op == TokKind::STAR || op == TokKind::SLASH)) {
            Reg d = dest_for(want, RegKind::Triple, v);
            emit(op == TokKind::STAR ? Op::MULTF : Op::DIVTF, d.id, a.id, b.id);
            return d;
        }
        if (a.kind == RegKind::Float && b.kind == RegKind::Triple && op == TokKind::STAR) {
            Reg d = dest_for(want, RegKind::Triple, v);
            emit(Op::MULTF, d.id, b.id, a.id);
            return d;
        }
        RegKind k = a.kind == RegKind::Triple || b.kind == RegKind::Triple ? RegKind::Triple : RegKind::Float;
        a = convert(a, k);
        b = convert(b, k);
        Reg d = dest_for(want, k, v);
        Op aop = op == TokKind::PLUS ? Op::ADD : op == TokKind::MINUS ? Op::SUB : op == TokKind::STAR ? Op::MUL : Op::DIV;
        emit(aop, d.id, a.id, b.id);
        return d;
    }
    case TokKind::DOT: {
        Reg d = dest_for(want, RegKind::Float, v);
        emit(Op::DOT, d.id, a.id, b.id);
        return d;
    }
    case TokKind::CARET: {
        Reg d = dest_for(want, RegKind::Triple, v);
        emit(Op::CROSS, d.id, a.id, b.id);
        return d;
    }
    case TokKind::EQ:
    case TokKind::NE: {
        if (a.kind != b.kind) {
            RegKind k = a.kind == RegKind::Float ? b.kind : a.kind;
            a = convert(a, k);
            b = convert(b, k);
        }
        Reg d = dest_for(want, RegKind::Float, v);
        emit(op == TokKind::EQ ? Op::EQ : Op::NE, d.id, a.id, b.id);
        return d;
    }
    default: {
        Op cop = op == TokKind::LT ? Op::LT : op == TokKind::LE ? Op::LE : op == TokKind::GT ? Op::GT
               : op == TokKind::GE ? Op::GE : op == TokKind::AND ? Op::AND : Op::OR;
        Reg d = dest_for(want, RegKind::Float, v);
        emit(cop, d.id, a.id, b.id);
        return d;
    }
    }
}

Reg Codegen::gen_cast(const Expr& e, Reg want) {
    RegKind to = kind_of(e.cast_type);
    if (e.space) {
        const Expr& sp = *e.space;
        if (e.cast_type == BaseType::Matrix) {
            // RI 3.2 11.4: matrix "space" x is the current-to-space transformation, then x
            // (matrix "shader" 1 transforms points as transform("shader", ...) does).
            Reg x = convert(gen(*e.args[0]), RegKind::Matrix);
            Reg to_space = temp(RegKind::Matrix, false);
            emit_call(row_of("__spacematrix", "m(s,s)"), to_space, {const_string("current"), gen(sp)});
            Reg d = dest_for(want, RegKind::Matrix, x.varying);
            emit(Op::MMUL, d.id, to_space.id, x.id);
            return d;
        }
        Reg value = convert(gen(*e.args[0]), RegKind::Triple);
        Reg space = gen(sp);
        if (e.cast_type == BaseType::Color) {
            if (sp.kind == ExprKind::String && sp.name == "rgb") return move_into(value, want.valid() && want.kind == to ? want : Reg{});
            // color "space" (a, b, c) names a color in that space: convert it to rgb.
            Reg d = dest_for(want, RegKind::Triple, value.varying);
            return emit_call(row_of("ctransform", "c(s,s,c)"), d, {space, const_string("rgb"), value});
        }
        const char* fn = e.cast_type == BaseType::Point ? "transform" : e.cast_type == BaseType::Vector ? "vtransform" : "ntransform";
        std::string sig = fmt::format("{}(s,s,{})", type_letter(e.cast_type), type_letter(e.cast_type));
        Reg d = dest_for(want, RegKind::Triple, value.varying);
        return emit_call(row_of(fn, sig.c_str()), d, {space, const_string("current"), value});
    }
    Reg a = gen(*e.args[0], want.valid() && want.kind == to ? want : Reg{});
    return convert(a, to, want);
}

Reg Codegen::emit_call(uint32_t row, Reg dest, const std::vector<Reg>& args) {
    uint32_t at = static_cast<uint32_t>(m_out.args.size());
    uint32_t count = 0;
    if (dest.valid()) {
        m_out.args.push_back(dest.id);
        ++count;
    }
    for (const Reg& r : args) {
        m_out.args.push_back(r.id);
        ++count;
    }
    emit(Op::CALL, row, at, count);
    return dest;
}

Reg Codegen::gen_call(const Expr& e, Reg want) {
    if (e.function) return gen_inline(e, want);
    return gen_builtin(e, want);
}

Reg Codegen::gen_builtin(const Expr& e, Reg want) {
    const BuiltinOverload& b = *e.builtin;
    const std::string& name = b.name;
    if (m_opts.bandlimit)
        if (Reg r = smoothed_call(e, want); r.valid()) return r;
    // Component access compiles to opcodes, not calls.
    auto comp_index = [&](const std::string& n) { return n == "xcomp" ? 0.0f : n == "ycomp" ? 1.0f : 2.0f; };
    if ((name == "xcomp" || name == "ycomp" || name == "zcomp") && e.args.size() == 1) {
        Reg v = gen(*e.args[0]);
        Reg d = dest_for(want, RegKind::Float, v.varying);
        emit(Op::COMP, d.id, v.id, const_float(comp_index(name)).id);
        return d;
    }
    if ((name == "setxcomp" || name == "setycomp" || name == "setzcomp") && e.args.size() == 2 &&
        e.args[0]->kind == ExprKind::Ident) {
        Reg v = gen(*e.args[0]);
        Reg x = gen(*e.args[1]);
        emit(Op::SETCOMP, v.id, const_float(comp_index(name.substr(3))).id, x.id);
        return {};
    }
    if (name == "comp" && e.args.size() == 2) {
        Reg v = gen(*e.args[0]);
        Reg i = gen(*e.args[1]);
        Reg d = dest_for(want, RegKind::Float, v.varying || i.varying);
        emit(Op::COMP, d.id, v.id, i.id);
        return d;
    }
    if (name == "comp" && e.args.size() == 3) {
        Reg m = gen(*e.args[0]);
        Reg r = gen(*e.args[1]);
        Reg c = gen(*e.args[2]);
        Reg d = dest_for(want, RegKind::Float, m.varying || r.varying || c.varying);
        emit(Op::MCOMP, d.id, m.id, r.id, c.id);
        return d;
    }
    if (name == "setcomp" && e.args.size() == 3 && e.args[0]->kind == ExprKind::Ident) {
        Reg v = gen(*e.args[0]);
        emit(Op::SETCOMP, v.id, gen(*e.args[1]).id, gen(*e.args[2]).id);
        return {};
    }
    if (name == "setcomp" && e.args.size() == 4 && e.args[0]->kind == ExprKind::Ident) {
        Reg m = gen(*e.args[0]);
        emit(Op::MSETCOMP, m.id, gen(*e.args[1]).id, gen(*e.args[2]).id, gen(*e.args[3]).id);
        return {};
    }
    if (name == "faceforward" && e.args.size() == 2) {
        // The two-argument form compares against the geometric normal: call the three-argument one.
        Reg n = convert(gen(*e.args[0]), RegKind::Triple);
        Reg i = convert(gen(*e.args[1]), RegKind::Triple);
        return emit_call(row_of("faceforward", "v(v,v,v)"), dest_for(want, RegKind::Triple, true),
                         {n, i, global_reg("Ng", BaseType::Normal, true)});
    }
    if ((name == "texture" || name == "environment") && !e.args.empty()) {
        // texture(name[channel], ...) passes the channel as the option "__channel", and the form
        // without coordinates, texture(name, ...), calls the (name, s, t, ...) form with s and t.
        const Expr* file = e.args[0].get();
        Reg channel;
        if (file->kind == ExprKind::Index) {
            channel = convert(gen(*file->args[1]), RegKind::Float);
            file = file->args[0].get();
        }
        std::vector<Reg> args{gen(*file)};
        size_t fixed = b.args.size();
        uint32_t row = static_cast<uint32_t>(b.index);
        if (name == "texture" && fixed == 1) {
            args.push_back(global_reg("s", BaseType::Float, true));
            args.push_back(global_reg("t", BaseType::Float, true));
            row = row_of("texture", b.ret.code == 'c' ? "c(s,f,f,...)" : "f(s,f,f,...)");
        }
        for (size_t i = 1; i < e.args.size(); ++i) {
            Reg r = gen(*e.args[i]);
            if (i < fixed) r = convert(r, b.args[i].code == 'v' ? RegKind::Triple : RegKind::Float);
            args.push_back(r);
        }
        if (channel.valid()) {
            args.push_back(const_string("__channel"));
            args.push_back(channel);
        }
        bool varying = false;  // as the checker decided: varying when an argument is
        for (const Reg& r : args) varying |= r.varying;
        return emit_call(row, dest_for(want, kind_of(e.type.base), varying), args);
    }
    std::vector<Reg> args;
    std::vector<std::pair<size_t, const Expr*>> writebacks;  // output arguments that are array elements
    bool all_const = m_opts.optimize;
    for (size_t i = 0; i < e.args.size(); ++i) {
        const Expr& a = *e.args[i];
        const BuiltinSlot* slot = i < b.args.size() ? &b.args[i]
                                : b.extras == Extras::SameAsLast && !b.args.empty() ? &b.args.back() : nullptr;
        if (slot && slot->output) {
            m_bl_moments.clear();
            all_const = false;
            if (a.kind == ExprKind::Index) {
                Reg t = temp(kind_of(slot_type(*slot, e.binding).base), true);
                args.push_back(t);
                writebacks.emplace_back(i, &a);
            } else {
                args.push_back(var_reg(a.symbol));
            }
            continue;
        }
        Reg r = gen(a);
        if (slot && !slot->array) r = convert(r, kind_of(slot_type(*slot, e.binding).base));
        all_const &= r.kind == RegKind::Float && const_value(r) != nullptr;
        args.push_back(r);
    }
    if (all_const && e.type.base == BaseType::Float && !(b.flags & kBuiltinVarying)) {
        std::vector<float> vals;
        for (const Reg& r : args) vals.push_back((*const_value(r))[0]);
        if (auto f = fold_builtin(name, vals)) return const_float(*f);
    }
    if (b.flags & kBuiltinDeriv) {
        // Derivatives are taken against u and v, and filter widths use du and dv: bind them.
        for (const char* g : {"u", "v", "du", "dv"}) global_reg(g, BaseType::Float, true);
    }
    bool varying = (b.flags & kBuiltinVarying) != 0;
    for (size_t i = 0; i < args.size(); ++i) {
        bool out = i < b.args.size() && b.args[i].output;
        if (!out) varying |= args[i].varying;
    }
    Reg d;
    if (b.ret.code != 'x') d = dest_for(want, kind_of(e.type.base), varying);
    emit_call(static_cast<uint32_t>(b.index), d, args);
    for (auto& [i, target] : writebacks) store(*target, args[i]);
    return d;
}

// Inlines a user function: formals alias the argument registers (non-output formals cannot be
// assigned, so aliasing is safe); the body's locals get fresh registers for this instance.
Reg Codegen::gen_inline(const Expr& e, Reg want) {
    m_bl_floor_of.clear();  // --bandlimit's fract idiom is followed within straight-line code only
    m_bl_fract.clear();
    m_bl_moments.clear();  // nor do its moments hold across the body, which may write any variable
    struct ForgetAfter {
        Codegen& cg;
        ~ForgetAfter() { cg.m_bl_moments.clear(); }
    } forget_after{*this};
    (void)want;  // the result gets its own register: returns write it under partial masks
    const Function& f = *e.function;
    std::unordered_map<const Symbol*, Reg> frame;
    std::vector<std::pair<Reg, const Expr*>> writebacks;
    for (size_t i = 0; i < e.args.size(); ++i) {
        const VarDecl& p = f.params[i];
        const Expr& a = *e.args[i];
        RegKind k = kind_of(p.spec.base);
        Reg r;
        if (p.spec.output) {
            if (a.kind == ExprKind::Index) {
                Reg arr = var_reg(a.args[0]->symbol);
                r = temp(arr.kind, true);
                gen_into(a, r);
                writebacks.emplace_back(r, &a);
            } else {
                r = var_reg(a.symbol);
            }
        } else {
            r = gen(a);
            if (r.length == 1) r = convert(r, k);
        }
        frame[root(p.symbol)] = r;
    }
    InlineInfo info;
    info.function = &f;
    info.loop_base = m_loops.size();
    info.varying_form = m_body_vary[&f];
    if (f.ret.base != BaseType::Void) {
        bool v = m_ret_vary[&f];
        for (const auto& a : e.args) v |= vary(*a);
        info.result = new_reg(kind_of(f.ret.base), v, 1, f.name);
    }
    m_frames.push_back(std::move(frame));
    m_inlines.push_back(info);
    if (info.varying_form) {
        emit(Op::FUNCV);
        ++m_varying_depth;
    }
    auto saved_loops = std::move(m_loops);
    m_loops.clear();
    gen_stmt(*f.body);
    m_loops = std::move(saved_loops);
    set_line(e.loc);  // what follows the body (copying the result out) is the call's line
    InlineInfo done = std::move(m_inlines.back());
    m_inlines.pop_back();
    for (uint32_t j : done.return_jumps) m_out.code[j].a = here();
    if (done.varying_form) {
        emit(Op::ENDFUNCV);
        --m_varying_depth;
    }
    m_frames.pop_back();
    for (auto& [r, target] : writebacks) store(*target, r);
    if (!done.result.valid()) return {};
    return done.result;
}

void Codegen::store(const Expr& target, Reg value) {
    if (target.kind == ExprKind::Index) {
        Reg arr = var_reg(target.args[0]->symbol);
        Reg idx = gen(*target.args[1]);
        value = convert(value, arr.kind);
        emit(Op::ASET, arr.id, idx.id, value.id);
        return;
    }
    move_into(value, var_reg(target.symbol));
}

Reg Codegen::gen_assign(const Expr& e, Reg want) {
    (void)want;
    // --bandlimit: x += k, x -= k, x *= k, x /= k and x = x op k (k a constant; any uniform for + and
    // -) move x's footprint by the chain rule, so its moments are kept rather than taken anew.
    std::pair<Reg, Reg> shifted;
    const bool keep = m_opts.bandlimit && bl_shifted_moments(e, shifted);
    Reg r = gen_assign_plain(e);
    if (keep) m_bl_moments[root(e.args[0]->symbol)] = shifted;
    return r;
}

Reg Codegen::gen_assign_plain(const Expr& e) {
    const Expr& lhs = *e.args[0];
    const Expr& rhs = *e.args[1];
    if (m_opts.bandlimit && lhs.kind == ExprKind::Ident && lhs.symbol) {
        if (Reg r = bl_fract_assign(e); r.valid()) return r;  // (it reads x's moments, then forgets them)
    }
    // The variable it writes has new moments (a part of one: the whole is forgotten).
    if (lhs.kind == ExprKind::Ident && lhs.symbol) m_bl_moments.erase(root(lhs.symbol));
    else m_bl_moments.clear();
    if (m_opts.bandlimit && lhs.kind == ExprKind::Ident && lhs.symbol) {
        const Symbol* target = root(lhs.symbol);
        bl_forget(target);
        if (e.op == TokKind::ASSIGN && rhs.kind == ExprKind::Call && rhs.builtin && rhs.builtin->name == "floor" &&
            rhs.args.size() == 1 && rhs.args[0]->kind == ExprKind::Ident && rhs.args[0]->symbol &&
            root(rhs.args[0]->symbol) != target && vary(*rhs.args[0])) {
            Reg dest = var_reg(lhs.symbol);
            gen_into(rhs, dest);
            m_bl_floor_of[target] = root(rhs.args[0]->symbol);
            return dest;
        }
    }
    if (e.op == TokKind::ASSIGN) {
        if (lhs.kind == ExprKind::Ident) {
            Reg dest = var_reg(lhs.symbol);
            if (dest.length > 1) {
                move_into(gen(rhs), dest);
                return dest;
            }
            gen_into(rhs, dest);
            return dest;
        }
        Reg v = gen(rhs);
        store(lhs, v);
        return v;
    }
    TokKind op = e.op == TokKind::PLUS_ASSIGN ? TokKind::PLUS : e.op == TokKind::MINUS_ASSIGN ? TokKind::MINUS
               : e.op == TokKind::STAR_ASSIGN ? TokKind::STAR : TokKind::SLASH;
    if (lhs.kind == ExprKind::Ident) {
        Reg dest = var_reg(lhs.symbol);
        Reg rhs_reg = gen(rhs);
        return move_into(binary_op(op, dest, rhs_reg, dest), dest);
    }
    Reg current = gen(lhs);
    Reg result = binary_op(op, current, gen(rhs), Reg{});
    store(lhs, result);
    return result;
}

// --- statements --------------------------------------------------------------------------------

// Does the block, from statement `from` on, assign `sym` outright before anything else touches it?
// Then its declaration needs no zero initialisation.
bool Codegen::assigned_before_use(const Symbol* sym, const std::vector<StmtPtr>& block, size_t from) const {
    std::function<bool(const Expr&)> mentions = [&](const Expr& e) {
        if (e.kind == ExprKind::Ident && root(e.symbol) == sym) return true;
        for (const auto& a : e.args)
            if (mentions(*a)) return true;
        return e.space && mentions(*e.space);
    };
    std::function<bool(const Stmt&)> stmt_mentions = [&](const Stmt& st) {
        for (const Expr* e : {st.cond.get(), st.init.get(), st.step.get(), st.expr.get()})
            if (e && mentions(*e)) return true;
        for (const auto& a : st.args)
            if (mentions(*a)) return true;
        for (const auto& d : st.decls) {
            if (d.init && mentions(*d.init)) return true;
            for (const auto& e : d.list_init)
                if (mentions(*e)) return true;
        }
        for (const auto& b : st.body)
            if (stmt_mentions(*b)) return true;
        return st.function != nullptr;  // a nested function may reach it through extern
    };
    for (size_t i = from; i < block.size(); ++i) {
        const Stmt& st = *block[i];
        if (st.kind == StmtKind::Expr && st.expr->kind == ExprKind::Assign && st.expr->op == TokKind::ASSIGN &&
            st.expr->args[0]->kind == ExprKind::Ident && root(st.expr->args[0]->symbol) == sym)
            return !mentions(*st.expr->args[1]);
        if (stmt_mentions(st)) return false;
    }
    return false;
}

void Codegen::gen_decl(const VarDecl& d, bool assigned_next) {
    const Symbol* s = root(d.symbol);
    RegKind k = kind_of(s->type.base);
    uint32_t len = s->type.array > 0 ? static_cast<uint32_t>(s->type.array) : 1;
    Reg r = new_reg(k, sym_vary(s), len, s->name);
    m_frames.back()[s] = r;
    if (d.has_list_init) {
        for (size_t i = 0; i < d.list_init.size() && i < len; ++i) {
            Reg v = convert(gen(*d.list_init[i]), k);
            emit(Op::ASET, r.id, const_float(static_cast<float>(i)).id, v.id);
        }
        return;
    }
    if (d.init) {
        gen_into(*d.init, r);
        if (m_opts.bandlimit && d.symbol) {
            // float v = floor(x): the first half of the fract idiom (see gen_assign).
            const Expr& in = *d.init;
            const Symbol* v = root(d.symbol);
            bl_forget(v);
            if (in.kind == ExprKind::Call && in.builtin && in.builtin->name == "floor" && in.args.size() == 1 &&
                in.args[0]->kind == ExprKind::Ident && in.args[0]->symbol && vary(*in.args[0]))
                m_bl_floor_of[v] = root(in.args[0]->symbol);
        }
        return;
    }
    // Locals start at zero (an empty string): a grid never sees values left by the previous one.
    if (assigned_next) return;
    if (k == RegKind::String) {
        emit(Op::MOV, r.id, const_string("").id);
    } else {
        std::vector<float> zeros(static_cast<size_t>(bc::components(k)) * len, 0.0f);
        emit(Op::MOV, r.id, const_numbers(k, zeros).id);
    }
}

void Codegen::gen_if(const Stmt& s) {
    m_bl_floor_of.clear();
    m_bl_fract.clear();
    struct Forget {  // nor does anything learnt inside a branch hold after it
        Codegen& cg;
        bool moments = false;
        ~Forget() {
            cg.m_bl_floor_of.clear();
            cg.m_bl_fract.clear();
            if (moments) cg.m_bl_moments.clear();
        }
    } forget{*this};
    if (m_opts.bandlimit && gen_if_blended(s)) return;
    // Branches under a mask: moments taken in them hold only on their lanes.
    m_bl_moments.clear();
    forget.moments = true;
    Reg c = gen(*s.cond);
    if (const auto* cv = const_value(c); cv && m_opts.optimize) {
        if ((*cv)[0] != 0)
            gen_stmt(*s.body[0]);
        else if (s.body.size() > 1)
            gen_stmt(*s.body[1]);
        return;
    }
    if (!c.varying) {
        uint32_t br = emit(Op::BRF, c.id, 0);
        gen_stmt(*s.body[0]);
        if (s.body.size() > 1) {
            set_line(s.loc);  // the jump over the else branch is the if statement's
            uint32_t skip = emit(Op::JMP, 0);
            m_out.code[br].b = here();
            gen_stmt(*s.body[1]);
            m_out.code[skip].a = here();
        } else {
            m_out.code[br].b = here();
        }
        return;
    }
    uint32_t ifv = emit(Op::IFV, c.id, 0);
    ++m_varying_depth;
    gen_stmt(*s.body[0]);
    if (s.body.size() > 1) {
        set_line(s.loc);  // the mask operations are the if statement's, not a branch's last line
        uint32_t elsev = emit(Op::ELSEV, 0);
        m_out.code[ifv].b = elsev;
        gen_stmt(*s.body[1]);
        m_out.code[elsev].a = here();
    } else {
        m_out.code[ifv].b = here();
    }
    set_line(s.loc);
    emit(Op::ENDIFV);
    --m_varying_depth;
}

void Codegen::gen_loop(const Stmt& s) {
    m_bl_floor_of.clear();
    m_bl_fract.clear();
    struct Forget {
        Codegen& cg;
        ~Forget() {
            cg.m_bl_floor_of.clear();
            cg.m_bl_fract.clear();
        }
    } forget{*this};
    if (m_opts.bandlimit && s.cond && vary(*s.cond))
        note(s.loc, "loop runs as written: its varying condition is point-sampled, its body smoothed");
    if (s.init) gen(*s.init);
    bool varying = (s.cond && vary(*s.cond)) || has_varying_exit(s);
    LoopInfo loop;
    loop.varying_form = varying;
    if (varying) {
        emit(Op::LOOPV);
        ++m_varying_depth;
    }
    uint32_t top = here();
    uint32_t test = UINT32_MAX;
    size_t mark = m_temps_in_use.size();
    if (s.cond) {
        Reg c = gen(*s.cond);
        if (const auto* cv = const_value(c); cv && (*cv)[0] != 0) {
            // while (1): no test
        } else {
            test = emit(varying ? Op::LOOPTEST : Op::BRF, c.id, 0);
        }
    }
    free_temps_to(mark);
    m_loops.push_back(std::move(loop));
    gen_stmt(*s.body[0]);
    LoopInfo done = std::move(m_loops.back());
    m_loops.pop_back();
    set_line(s.loc);  // the step and the jump back are the loop statement's, not its body's last line
    uint32_t cont = here();
    if (varying) emit(Op::CONTPOINT);
    for (uint32_t j : done.continue_jumps) m_out.code[j].a = cont;
    if (s.step) {
        size_t m2 = m_temps_in_use.size();
        gen(*s.step);
        free_temps_to(m2);
    }
    emit(Op::JMP, top);
    uint32_t exit = here();
    if (test != UINT32_MAX) m_out.code[test].b = exit;
    for (uint32_t j : done.break_jumps) m_out.code[j].a = exit;
    if (varying) {
        emit(Op::ENDLOOPV);
        --m_varying_depth;
    }
}

// illuminate/solar in a light shader: set L, narrow the mask to the cone, run the body.
void Codegen::gen_light_statement(const Stmt& s) {
    Reg L = global_reg("L", BaseType::Vector, true);
    size_t argi = 0;
    // Tells the VM where the light is for shadow("raytrace", ...): at Ps - L, or far along -L.
    emit_call(row_of("__lightform", "x(f)"), Reg{}, {const_float(s.kind == StmtKind::Solar ? 1.0f : 0.0f)});
    if (s.kind == StmtKind::Illuminate) {
        Reg from = convert(gen(*s.args[argi++]), RegKind::Triple);
        emit(Op::SUB, L.id, global_reg("Ps", BaseType::Point, true).id, from.id);
    } else if (s.args.empty()) {
        // solar() casts light from every direction; each point takes it along its own normal
        // (L = -N toward the surface), the direction an illuminance cone around N gathers fully.
        emit(Op::NEG, L.id, global_reg("N", BaseType::Normal, true).id);
        gen_stmt(*s.body[0]);
        return;
    }
    bool cone = argi + 2 <= s.args.size();
    if (s.kind == StmtKind::Solar) {
        Reg axis = gen(*s.args[0]);
        emit(Op::MOV, L.id, axis.id);
    }
    if (cone && s.kind == StmtKind::Illuminate) {
        Reg axis = gen(*s.args[argi]);
        Reg angle = gen(*s.args[argi + 1]);
        Reg nl = temp(RegKind::Triple, true), na = temp(RegKind::Triple, axis.varying);
        emit_call(row_of("normalize", "v(v)"), nl, {L});
        emit_call(row_of("normalize", "v(v)"), na, {axis});
        Reg cosang = temp(RegKind::Float, angle.varying);
        emit_call(row_of("cos", "f(f)"), cosang, {angle});
        Reg d = temp(RegKind::Float, true);
        emit(Op::DOT, d.id, nl.id, na.id);
        Reg inside = temp(RegKind::Float, true);
        emit(Op::GE, inside.id, d.id, cosang.id);
        emit(Op::IFV, inside.id, 0);
        uint32_t ifv = here() - 1;
        ++m_varying_depth;
        gen_stmt(*s.body[0]);
        m_out.code[ifv].b = here();
        emit(Op::ENDIFV);
        --m_varying_depth;
        return;
    }
    gen_stmt(*s.body[0]);
}

// illuminance([category,] position [, axis, angle]) body: a loop over the grid's lights in the
// category (the VM matches it against each light's __category). The position is the shaded point,
// whose lights the renderer computed.
void Codegen::gen_illuminance(const Stmt& s) {
    size_t i = 0;
    Reg category = !s.args.empty() && s.args[0]->type.base == BaseType::String ? gen(*s.args[i++]) : const_string("");
    gen(*s.args[i++]);
    Reg axis = i < s.args.size() ? convert(gen(*s.args[i]), RegKind::Triple) : const_numbers(RegKind::Triple, {0, 0, 0});
    Reg angle = i + 1 < s.args.size() ? gen(*s.args[i + 1]) : const_float(3.14159265f);
    global_reg("L", BaseType::Vector, true);
    global_reg("Cl", BaseType::Color, true);
    uint32_t head = emit(Op::ILLUMV, axis.id, angle.id, 0, category.id);
    ++m_varying_depth;
    uint32_t body = here();
    LoopInfo loop;
    loop.varying_form = true;
    m_loops.push_back(std::move(loop));
    gen_stmt(*s.body[0]);
    m_loops.pop_back();
    emit(Op::CONTPOINT);
    emit(Op::ILLUMNEXT, body);
    m_out.code[head].c = here();
    emit(Op::ENDLOOPV);
    --m_varying_depth;
}

void Codegen::gen_stmt(const Stmt& s) {
    if (m_diags.saturated()) return;
    // --bandlimit's moments hold over straight-line code only.
    // (gen_if forgets them itself unless it blends both branches on every lane.)
    const bool straight = s.kind == StmtKind::Block || s.kind == StmtKind::Expr || s.kind == StmtKind::Decl ||
                          s.kind == StmtKind::Empty || s.kind == StmtKind::If;
    if (!straight) m_bl_moments.clear();
    struct ForgetAfter {
        Codegen& cg;
        bool forget;
        ~ForgetAfter() {
            if (forget) cg.m_bl_moments.clear();
        }
    } forget_after{*this, !straight};
    set_line(s.loc);
    size_t mark = m_temps_in_use.size();
    switch (s.kind) {
    case StmtKind::Empty:
    case StmtKind::Function: break;
    case StmtKind::Block:
        for (size_t i = 0; i < s.body.size(); ++i) {
            const Stmt& b = *s.body[i];
            if (b.kind != StmtKind::Decl) {
                gen_stmt(b);
                continue;
            }
            set_line(b.loc);
            size_t decl_mark = m_temps_in_use.size();
            for (const auto& d : b.decls) {
                if (d.spec.is_extern) continue;  // an alias of an outer variable: nothing to allocate
                gen_decl(d, !d.init && !d.has_list_init && d.symbol && assigned_before_use(root(d.symbol), s.body, i + 1));
            }
            free_temps_to(decl_mark);
        }
        break;
    case StmtKind::Expr: gen(*s.expr); break;
    case StmtKind::Decl:
        for (const auto& d : s.decls) {
            if (d.spec.is_extern) continue;
            gen_decl(d, false);
        }
        break;
    case StmtKind::If: gen_if(s); break;
    case StmtKind::While:
    case StmtKind::For: gen_loop(s); break;
    case StmtKind::Break:
    case StmtKind::Continue: {
        bool brk = s.kind == StmtKind::Break;
        size_t n = static_cast<size_t>(s.level);
        if (n > m_loops.size()) break;
        LoopInfo& target = m_loops[m_loops.size() - n];
        if (target.varying_form) {
            emit(brk ? Op::BREAKV : Op::CONTV, static_cast<uint32_t>(n));
        } else {
            uint32_t j = emit(Op::JMP, 0);
            (brk ? target.break_jumps : target.continue_jumps).push_back(j);
        }
        break;
    }
    case StmtKind::Return: {
        if (m_inlines.empty()) {
            // A shader's return: stop (or, under a varying condition, end these lanes).
            emit(m_shader_frame ? Op::RETV : Op::END);
            break;
        }
        // By index: generating the returned expression may inline a call, and its push_back can
        // move m_inlines (a reference taken before would dangle).
        const size_t at = m_inlines.size() - 1;
        if (s.expr && m_inlines[at].result.valid()) gen_into(*s.expr, m_inlines[at].result);
        if (m_inlines[at].varying_form) {
            emit(Op::RETV);
        } else {
            uint32_t j = emit(Op::JMP, 0);
            m_inlines[at].return_jumps.push_back(j);
        }
        break;
    }
    case StmtKind::Illuminance: gen_illuminance(s); break;
    case StmtKind::Illuminate:
    case StmtKind::Solar: gen_light_statement(s); break;
    }
    free_temps_to(mark);
}

// --- dead code ---------------------------------------------------------------------------------

// Removes instructions whose results nothing reads, repeatedly, then closes the gaps.
void Codegen::remove_dead_code() {
    auto& code = m_out.code;
    std::vector<bool> dead(code.size(), false);
    remove_overwritten_stores(dead);
    std::unordered_set<uint32_t> roots;
    for (const auto& g : m_out.globals) roots.insert(g.reg);
    for (const auto& p : m_out.params) roots.insert(p.reg);
    auto written = [&](const bc::Instr& in) -> int64_t {
        const char* sig = bc::op_info(in.op).signature;
        const uint32_t ops[4] = {in.a, in.b, in.c, in.d};
        for (int i = 0; sig[i]; ++i)
            if (sig[i] >= 'A' && sig[i] <= 'Z') return ops[i];
        if (in.op == Op::CALL) {
            ParsedSignature ps = parse_builtin_signature(kBuiltinRows[in.a]);
            bool has_out = false;
            for (const auto& s : ps.args) has_out |= s.output;
            std::string_view nm = kBuiltinRows[in.a].name;
            if (ps.ret.code == 'x' || has_out || nm == "printf") return -1;
            return m_out.args[in.b];
        }
        return -1;
    };
    for (bool changed = true; changed;) {
        changed = false;
        std::unordered_set<uint32_t> read;
        for (size_t pc = 0; pc < code.size(); ++pc) {
            if (dead[pc]) continue;
            const bc::Instr& in = code[pc];
            const char* sig = bc::op_info(in.op).signature;
            const uint32_t ops[4] = {in.a, in.b, in.c, in.d};
            int64_t w = written(in);
            for (int i = 0; sig[i]; ++i) {
                char c = sig[i];
                if (c >= 'a' && c <= 'z' && c != 'j' && c != 'i' && c != 'b' && c != 'l') read.insert(ops[i]);
                if (c == 'l' || (in.op == Op::CALL && c == 'l')) {
                    uint32_t count = in.op == Op::CALL ? in.c : 16;
                    for (uint32_t k = 0; k < count; ++k) {
                        uint32_t r = m_out.args[in.b + k];
                        if (in.op == Op::CALL && k == 0 && w >= 0) continue;
                        read.insert(r);
                    }
                }
            }
            // Partial writes read the rest of their register.
            if (in.op == Op::SETCOMP || in.op == Op::MSETCOMP || in.op == Op::ASET) read.insert(in.a);
        }
        for (size_t pc = 0; pc < code.size(); ++pc) {
            if (dead[pc]) continue;
            int64_t w = written(code[pc]);
            if (w < 0 || roots.count(static_cast<uint32_t>(w)) || read.count(static_cast<uint32_t>(w))) continue;
            // A partial write keeps its register "read" only through itself: drop it if nothing else reads it.
            dead[pc] = true;
            changed = true;
        }
        // Registers read only by their own partial writers are dead too.
        for (size_t pc = 0; pc < code.size(); ++pc) {
            const bc::Instr& in = code[pc];
            if (dead[pc] || !(in.op == Op::SETCOMP || in.op == Op::MSETCOMP || in.op == Op::ASET)) continue;
            if (roots.count(in.a)) continue;
            bool other = false;
            for (size_t q = 0; q < code.size() && !other; ++q) {
                if (dead[q] || q == pc) continue;
                const bc::Instr& o = code[q];
                bool partial = (o.op == Op::SETCOMP || o.op == Op::MSETCOMP || o.op == Op::ASET) && o.a == in.a;
                if (partial) continue;
                const char* sig = bc::op_info(o.op).signature;
                const uint32_t ops[4] = {o.a, o.b, o.c, o.d};
                for (int i = 0; sig[i] && !other; ++i)
                    if (sig[i] >= 'a' && sig[i] <= 'z' && sig[i] != 'j' && sig[i] != 'i' && sig[i] != 'b' && sig[i] != 'l')
                        other = ops[i] == in.a;
                if (o.op == Op::CALL || o.op == Op::MAKEM) {
                    uint32_t count = o.op == Op::CALL ? o.c : 16;
                    for (uint32_t k = 0; k < count && !other; ++k) other = m_out.args[o.b + k] == in.a;
                }
                if (o.op == Op::MOV && o.a == in.a) other = false;
            }
            if (!other) {
                dead[pc] = true;
                changed = true;
            }
        }
    }
    std::vector<uint32_t> remap(code.size() + 1);
    uint32_t next = 0;
    for (size_t pc = 0; pc < code.size(); ++pc) {
        remap[pc] = next;
        if (!dead[pc]) ++next;
    }
    remap[code.size()] = next;
    std::vector<bc::Instr> kept;
    for (size_t pc = 0; pc < code.size(); ++pc) {
        if (dead[pc]) continue;
        bc::Instr in = code[pc];
        const char* sig = bc::op_info(in.op).signature;
        uint32_t* ops[4] = {&in.a, &in.b, &in.c, &in.d};
        for (int i = 0; sig[i]; ++i)
            if (sig[i] == 'j') *ops[i] = remap[*ops[i]];
        kept.push_back(in);
    }
    code = std::move(kept);
    std::vector<bc::LineEntry> lines;
    for (bc::LineEntry l : m_out.lines) {
        l.pc = remap[l.pc];
        if (l.pc >= code.size()) continue;
        if (!lines.empty() && lines.back().pc == l.pc)
            lines.back() = l;
        else
            lines.push_back(l);
    }
    m_out.lines = std::move(lines);
    for (auto& p : m_out.params) {
        p.default_begin = remap[p.default_begin];
        p.default_end = remap[p.default_end];
    }
}

// A full write of a register that a later write in the same straight-line run replaces, with no
// read in between, is dead: typically a local's zero initialisation followed by its assignment.
// The run ends at any control instruction or jump target (the mask may differ beyond them).
void Codegen::remove_overwritten_stores(std::vector<bool>& dead) {
    const auto& code = m_out.code;
    std::vector<bool> target(code.size() + 1, false);
    for (const auto& in : code) {
        const char* sig = bc::op_info(in.op).signature;
        const uint32_t ops[4] = {in.a, in.b, in.c, in.d};
        for (int i = 0; sig[i]; ++i)
            if (sig[i] == 'j') target[ops[i]] = true;
    }
    auto has_result = [&](const bc::Instr& in) {
        return in.op == Op::CALL && parse_builtin_signature(kBuiltinRows[in.a]).ret.code != 'x';
    };
    auto full_write = [&](const bc::Instr& in) -> int64_t {
        switch (in.op) {
        case Op::SETCOMP: case Op::MSETCOMP: case Op::ASET: return -1;
        case Op::CALL: return has_result(in) ? static_cast<int64_t>(m_out.args[in.b]) : -1;
        default: break;
        }
        const char* sig = bc::op_info(in.op).signature;
        if (sig[0] >= 'A' && sig[0] <= 'Z') return in.a;
        return -1;
    };
    auto reads = [&](const bc::Instr& in, uint32_t r) {
        const char* sig = bc::op_info(in.op).signature;
        const uint32_t ops[4] = {in.a, in.b, in.c, in.d};
        for (int i = 0; sig[i]; ++i)
            if (sig[i] >= 'a' && sig[i] <= 'z' && sig[i] != 'j' && sig[i] != 'i' && sig[i] != 'b' && sig[i] != 'l' && ops[i] == r)
                return true;
        if (in.op == Op::SETCOMP || in.op == Op::MSETCOMP || in.op == Op::ASET) return in.a == r;
        if (in.op == Op::CALL || in.op == Op::MAKEM) {
            uint32_t count = in.op == Op::CALL ? in.c : 16;
            for (uint32_t k = has_result(in) ? 1 : 0; k < count; ++k)
                if (m_out.args[in.b + k] == r) return true;
        }
        return false;
    };
    for (size_t pc = 0; pc < code.size(); ++pc) {
        int64_t w = full_write(code[pc]);
        if (w < 0 || m_out.regs[static_cast<size_t>(w)].length != 1) continue;
        for (size_t q = pc + 1; q < code.size(); ++q) {
            const bc::Instr& in = code[q];
            if (target[q] || in.op == Op::JMP || in.op == Op::BRF || in.op == Op::END || is_mask_op(in.op)) break;
            if (reads(in, static_cast<uint32_t>(w))) break;
            if (full_write(in) == w) {
                dead[pc] = true;
                break;
            }
        }
    }
}

// --- driver ------------------------------------------------------------------------------------

bool Codegen::run() {
    const Function& shader = *m_prog.shader;
    infer();
    m_out = bc::Program{};
    switch (shader.kind) {
    case ShaderKind::Surface: m_out.kind = bc::ShaderKind::Surface; break;
    case ShaderKind::Displacement: m_out.kind = bc::ShaderKind::Displacement; break;
    case ShaderKind::Light: m_out.kind = bc::ShaderKind::Light; break;
    case ShaderKind::Volume: m_out.kind = bc::ShaderKind::Volume; break;
    case ShaderKind::Imager: m_out.kind = bc::ShaderKind::Imager; break;
    case ShaderKind::None: break;
    }
    m_out.name = str(shader.name);
    m_frames.emplace_back();
    // Parameters: registers first, then each default's code behind a PARAMDEF.
    for (const auto& p : shader.params) {
        const Symbol* s = root(p.symbol);
        uint32_t len = s->type.array > 0 ? static_cast<uint32_t>(s->type.array) : 1;
        Reg r = new_reg(kind_of(s->type.base), s->varying, len, s->name);
        m_frames.back()[s] = r;
        bc::Param param;
        param.name = str(s->name);
        param.reg = r.id;
        param.type = type_letter(s->type.base);
        param.varying = s->varying;
        param.output = s->output;
        m_out.params.push_back(param);
    }
    for (size_t i = 0; i < shader.params.size(); ++i) {
        const VarDecl& p = shader.params[i];
        Reg r = m_frames.back()[root(p.symbol)];
        set_line(p.loc);
        uint32_t begin = emit(Op::PARAMDEF, static_cast<uint32_t>(i), 0);
        size_t mark = m_temps_in_use.size();
        if (p.has_list_init) {
            for (size_t k = 0; k < p.list_init.size() && k < r.length; ++k) {
                Reg v = convert(gen(*p.list_init[k]), r.kind);
                emit(Op::ASET, r.id, const_float(static_cast<float>(k)).id, v.id);
            }
        } else if (p.init) {
            gen_into(*p.init, r);
        }
        free_temps_to(mark);
        m_out.code[begin].b = here();
        m_out.params[i].default_begin = begin;
        m_out.params[i].default_end = here();
    }
    // A return under a varying condition ends only the lanes that take it: the body then runs as a
    // function frame (RETV removes those lanes; the others go on to the end).
    m_shader_frame = m_body_vary[&shader];
    if (m_shader_frame) {
        emit(Op::FUNCV);
        ++m_varying_depth;
    }
    gen_stmt(*shader.body);
    if (m_shader_frame) {
        emit(Op::ENDFUNCV);
        --m_varying_depth;
    }
    emit(Op::END);
    for (auto& g : m_out.globals) {
        for (const auto& in : m_out.code) {
            const char* sig = bc::op_info(in.op).signature;
            const uint32_t ops[4] = {in.a, in.b, in.c, in.d};
            for (int i = 0; sig[i]; ++i)
                if (sig[i] >= 'A' && sig[i] <= 'Z' && ops[i] == g.reg) g.written = true;
            if (in.op == Op::CALL)
                for (uint32_t k = 0; k < in.c; ++k)
                    if (m_out.args[in.b + k] == g.reg) {
                        ParsedSignature ps = parse_builtin_signature(kBuiltinRows[in.a]);
                        bool has_ret = ps.ret.code != 'x';
                        size_t slot = k - (has_ret ? 1 : 0);
                        if ((has_ret && k == 0) || (slot < ps.args.size() && ps.args[slot].output)) g.written = true;
                    }
        }
    }
    if (m_opts.optimize) remove_dead_code();
    std::string error;
    if (!bc::verify(m_out, error)) {
        m_diags.error(shader.loc, fmt::format("internal error: generated code does not verify: {}", error));
        return false;
    }
    return true;
}

}  // namespace

// --- bandlimiting ------------------------------------------------------------------------------
//
// --bandlimit (issue 19; Yang and Barnes 2018): a varying float x going into a nonlinear operation
// is read as a gaussian whose mean is x at the footprint's centre (filtercenter) and whose standard
// deviation is its footprint width over sqrt(12) (filterwidth: the box's spread over the sample's
// cell); the operation becomes its mean under that gaussian (a __bl_* builtin,
// runtime/bandlimit_kernels.h). Sums, products and mix are linear in each operand, so for
// independent operands their means are already the smoothed values and they stay as written. A
// varying comparison becomes the smoothed step of its difference, and ?: and `if` blend their two
// sides by it. What cannot be smoothed is left point-sampled, and the notes say so.

// Two expressions that compute the same value: the same pure tree over the same variables.
bool same_value(const Expr& a, const Expr& b) {
    if (a.kind != b.kind || a.op != b.op || a.args.size() != b.args.size()) return false;
    switch (a.kind) {
    case ExprKind::Number: return a.number == b.number;
    case ExprKind::Ident: return a.symbol && root(a.symbol) == root(b.symbol);
    case ExprKind::Binary:
    case ExprKind::Unary: break;
    case ExprKind::Call:
        if (a.function || !a.builtin || a.builtin != b.builtin || (a.builtin->flags & (kBuiltinVarying | kBuiltinLighting)))
            return false;
        break;
    default: return false;
    }
    if (a.kind == ExprKind::Unary && (a.op == TokKind::INC || a.op == TokKind::DEC)) return false;
    for (size_t i = 0; i < a.args.size(); ++i)
        if (!same_value(*a.args[i], *b.args[i])) return false;
    return true;
}

void Codegen::bl_forget(const Symbol* written) {
    m_bl_moments.erase(written);
    m_bl_fract.erase(written);
    m_bl_floor_of.erase(written);
    for (auto it = m_bl_floor_of.begin(); it != m_bl_floor_of.end();)
        it = it->second == written ? m_bl_floor_of.erase(it) : std::next(it);
}

// x -= v or x = x - v, where v = floor(x) came just before: x becomes its exact fract (floor
// point-sampled), and its old centre and width are kept for the steps on it.
Reg Codegen::bl_fract_assign(const Expr& e) {
    const Expr& lhs = *e.args[0];
    const Expr& rhs = *e.args[1];
    const Symbol* x = root(lhs.symbol);
    const Expr* v = nullptr;
    if (e.op == TokKind::MINUS_ASSIGN) v = &rhs;
    else if (e.op == TokKind::ASSIGN && rhs.kind == ExprKind::Binary && rhs.op == TokKind::MINUS &&
             rhs.args[0]->kind == ExprKind::Ident && rhs.args[0]->symbol && root(rhs.args[0]->symbol) == x)
        v = rhs.args[1].get();
    if (!v || v->kind != ExprKind::Ident || !v->symbol) return {};
    auto it = m_bl_floor_of.find(root(v->symbol));
    if (it == m_bl_floor_of.end() || it->second != x || lhs.type.base != BaseType::Float) return {};
    Reg xr = var_reg(lhs.symbol);
    Reg width, centre;
    bl_var_moments(lhs, width, centre);  // kept in registers of their own: they outlive x's old value
    Reg whole = emit_call(row_of("floor", "f(f)"), temp(RegKind::Float, true), {xr});
    emit(Op::SUB, xr.id, xr.id, whole.id);
    bl_forget(x);
    m_bl_fract[x] = {centre, width};
    note(e.loc, "x - floor(x) kept exact (floor point-sampled there); steps and comparisons on it filtered as a pulse train");
    return xr;
}

// y as a periodic ramp of a smooth value a: x - floor(x) after the idiom above, a - floor(a),
// or mod(a, p) with p uniform. Gives a's centre and width, and the period.
bool Codegen::fract_source(const Expr& y, Reg& centre, Reg& width, Reg& period) {
    if (y.kind == ExprKind::Ident && y.symbol) {
        auto it = m_bl_fract.find(root(y.symbol));
        if (it == m_bl_fract.end()) return false;
        centre = it->second.first;
        width = it->second.second;
        period = const_float(1);
        return true;
    }
    const Expr* a = nullptr;
    if (y.kind == ExprKind::Binary && y.op == TokKind::MINUS && y.args[1]->kind == ExprKind::Call && y.args[1]->builtin &&
        y.args[1]->builtin->name == "floor" && y.args[1]->args.size() == 1 && same_value(*y.args[0], *y.args[1]->args[0])) {
        a = y.args[0].get();
        period = const_float(1);
    } else if (y.kind == ExprKind::Call && y.builtin && y.builtin->name == "mod" && y.args.size() == 2 &&
               y.type.base == BaseType::Float && !vary(*y.args[1])) {
        a = y.args[0].get();
        period = convert(gen(*y.args[1]), RegKind::Float);
    }
    if (!a || a->type.base != BaseType::Float || !vary(*a)) return false;
    Reg ar = convert(gen(*a), RegKind::Float);
    bl_moments(a, ar, width, centre);
    return true;
}

void Codegen::note(SourceLoc loc, const std::string& what) {
    if (!m_opts.bandlimit_notes) return;
    SourceLoc u = m_sm.user_loc(loc);
    std::string where = u.valid() ? fmt::format("{}:{}", m_sm.file(u.file).path, u.line) : std::string("<builtin>");
    std::string line = fmt::format("{}: {}", where, what);
    auto& notes = *m_opts.bandlimit_notes;
    if (std::find(notes.begin(), notes.end(), line) == notes.end()) notes.push_back(line);
}

// A varying float variable's footprint width and centre: taken once (filterwidth and filtercenter,
// into registers of their own) and reused until the variable is written. False for anything else.
bool Codegen::bl_var_moments(const Expr& v, Reg& width, Reg& centre) {
    if (v.kind != ExprKind::Ident || !v.symbol || v.type.base != BaseType::Float || v.type.is_array() || !vary(v)) return false;
    return bl_sym_moments(v.symbol, width, centre);
}

// x op= k or x = x op k / k op x, k a uniform (a constant for * and /), with x's moments known or
// taken now: the moments x has after it (width |k| w or w / |k|, centre the same map of x's), in
// registers of their own. False for any other assignment.
bool Codegen::bl_shifted_moments(const Expr& e, std::pair<Reg, Reg>& moments) {
    const Expr& lhs = *e.args[0];
    const Expr& rhs = *e.args[1];
    if (lhs.kind != ExprKind::Ident || !lhs.symbol || lhs.type.base != BaseType::Float || lhs.type.is_array() || !vary(lhs))
        return false;
    const Symbol* x = root(lhs.symbol);
    if (m_bl_floor_of.count(x) || m_bl_fract.count(x)) return false;  // the fract idiom's, not this
    TokKind op = e.op == TokKind::PLUS_ASSIGN ? TokKind::PLUS : e.op == TokKind::MINUS_ASSIGN ? TokKind::MINUS
               : e.op == TokKind::STAR_ASSIGN ? TokKind::STAR : e.op == TokKind::SLASH_ASSIGN ? TokKind::SLASH : TokKind::End;
    const Expr* k = &rhs;
    bool x_left = true;
    if (e.op == TokKind::ASSIGN) {
        if (rhs.kind != ExprKind::Binary || rhs.args.size() != 2) return false;
        op = rhs.op;
        auto is_x = [&](const Expr& a) { return a.kind == ExprKind::Ident && a.symbol && root(a.symbol) == x; };
        if (is_x(*rhs.args[0])) k = rhs.args[1].get();
        else if (is_x(*rhs.args[1])) {
            k = rhs.args[0].get();
            x_left = false;
        } else return false;
    }
    if (op != TokKind::PLUS && op != TokKind::MINUS && op != TokKind::STAR && op != TokKind::SLASH) return false;
    if (op == TokKind::SLASH && !x_left) return false;  // k / x is not affine in x
    if (k->type.base != BaseType::Float || k->type.is_array() || vary(*k) || !same_value(*k, *k)) return false;
    Reg kr = convert(gen(*k), RegKind::Float);
    const std::vector<float>* kv = const_value(kr);
    const bool scales = op == TokKind::STAR || op == TokKind::SLASH;
    if (scales && (!kv || kv->size() != 1 || !std::isfinite((*kv)[0]) || (*kv)[0] == 0)) return false;
    Reg w, c;
    if (!bl_sym_moments(lhs.symbol, w, c)) return false;
    // A shift keeps the width's register itself (moment registers are never written again).
    Reg nw = w, nc = new_reg(RegKind::Float, true);
    if (scales) {
        nw = new_reg(RegKind::Float, true);
        binary_op(op, w, const_float(std::fabs((*kv)[0])), nw);
    }
    binary_op(op, x_left ? c : kr, x_left ? kr : c, nc);
    moments = {nw, nc};
    return true;
}

bool Codegen::bl_sym_moments(const Symbol* sym, Reg& width, Reg& centre) {
    if (!sym || sym->type.base != BaseType::Float || sym->type.is_array() || !sym_vary(sym)) return false;
    const Symbol* var = root(sym);
    auto it = m_bl_moments.find(var);
    if (it == m_bl_moments.end()) {
        for (const char* g : {"u", "v", "du", "dv"}) global_reg(g, BaseType::Float, true);
        Reg value = var_reg(sym);
        Reg w = emit_call(row_of("filterwidth", "f(f)"), new_reg(RegKind::Float, true), {value});
        Reg c = emit_call(row_of("filtercenter", "f(f)"), new_reg(RegKind::Float, true), {value});
        it = m_bl_moments.emplace(var, std::make_pair(w, c)).first;
    }
    width = it->second.first;
    centre = it->second.second;
    return true;
}

// The footprint width and centre of x, the value of `source` (null: unknown). A variable's are
// shared (bl_var_moments); for k v, v k, v / k, v + k, k + v, v - k and k - v with k a constant,
// they follow from v's by the chain rule (width |k| w or w / |k|, centre the same affine map of
// v's), with no derivative pass of their own. Anything else takes filterwidth and filtercenter.
void Codegen::bl_moments(const Expr* source, Reg x, Reg& width, Reg& centre) {
    if (source && bl_var_moments(*source, width, centre)) return;
    if (source && source->kind == ExprKind::Binary && source->type.base == BaseType::Float && source->args.size() == 2) {
        const TokKind op = source->op;
        const bool affine = op == TokKind::STAR || op == TokKind::SLASH || op == TokKind::PLUS || op == TokKind::MINUS;
        for (int side = 0; affine && side < 2; ++side) {
            const Expr& v = *source->args[side];
            const Expr& k = *source->args[1 - side];
            if (op == TokKind::SLASH && side == 1) break;  // k / v is not affine in v
            if (k.type.base != BaseType::Float || vary(k) || !same_value(k, k)) continue;
            Reg kr = gen(k);
            const std::vector<float>* kv = const_value(kr);
            Reg vw, vc;
            if (!kv || kv->size() != 1 || !bl_var_moments(v, vw, vc)) continue;
            const float kf = (*kv)[0];
            if (op == TokKind::STAR) width = binary_op(TokKind::STAR, vw, const_float(std::fabs(kf)), {});
            else if (op == TokKind::SLASH) width = binary_op(TokKind::SLASH, vw, const_float(std::fabs(kf)), {});
            else width = vw;
            centre = side == 0 ? binary_op(op, vc, kr, {}) : binary_op(op, kr, vc, {});
            return;
        }
    }
    for (const char* g : {"u", "v", "du", "dv"}) global_reg(g, BaseType::Float, true);
    width = emit_call(row_of("filterwidth", "f(f)"), temp(RegKind::Float, true), {x});
    centre = emit_call(row_of("filtercenter", "f(f)"), temp(RegKind::Float, true), {x});
}

// rule(before..., centre(x), width(x), after...) into a float.
Reg Codegen::smooth1(const char* rule, const char* sig, Reg x, std::vector<Reg> before, std::vector<Reg> after, Reg want,
                     const Expr* source) {
    Reg width, centre;
    bl_moments(source, x, width, centre);
    before.push_back(centre);
    before.push_back(width);
    before.insert(before.end(), after.begin(), after.end());
    return emit_call(row_of(rule, sig), dest_for(want, RegKind::Float, true), before);
}

Reg Codegen::smoothed_call(const Expr& e, Reg want) {
    const BuiltinOverload& b = *e.builtin;
    const std::string& name = b.name;
    const size_t n = e.args.size();
    auto is_float = [&](size_t i) { return i < n && e.args[i]->type.base == BaseType::Float && !e.args[i]->type.is_array(); };
    auto varies = [&](size_t i) { return i < n && vary(*e.args[i]); };
    const bool float_result = e.type.base == BaseType::Float;
    auto fl = [&](size_t i) { return convert(gen(*e.args[i]), RegKind::Float); };

    if (name == "sin" || name == "cos" || name == "floor" || name == "ceil" || name == "abs") {
        if (n != 1 || !float_result || !varies(0)) return {};
        note(e.loc, name + " smoothed");
        std::string rule = "__bl_" + name;
        return smooth1(rule.c_str(), "f(f,f)", fl(0), {}, {}, want, e.args[0].get());
    }
    if (name == "step") {
        if (n != 2 || (!varies(1) && !varies(0))) return {};
        if (!varies(0)) {
            Reg c, w, p;
            if (fract_source(*e.args[1], c, w, p)) {
                note(e.loc, "step of a periodic ramp smoothed as its pulse train");
                return emit_call(row_of("__bl_stepfract", "f(f,f,f,f)"), dest_for(want, RegKind::Float, true), {fl(0), c, w, p});
            }
        }
        note(e.loc, "step smoothed (the gaussian's CDF)");
        Reg edge = fl(0), x = fl(1);
        if (edge.varying) {  // step(edge, x) = step(0, x - edge)
            x = binary_op(TokKind::MINUS, x, edge, {});
            edge = const_float(0);
        }
        return smooth1("__bl_step", "f(f,f,f)", x, {edge}, {}, want, varies(0) ? nullptr : e.args[1].get());
    }
    if (name == "mod") {
        if (n != 2 || !float_result || !varies(0)) return {};
        if (varies(1)) {
            note(e.loc, "mod left point-sampled: its period varies");
            return {};
        }
        note(e.loc, "mod smoothed");
        Reg x = fl(0), p = fl(1);
        return smooth1("__bl_mod", "f(f,f,f)", x, {}, {p}, want, e.args[0].get());
    }
    if ((name == "min" || name == "max") && n == 2 && float_result && is_float(0) && is_float(1)) {
        if (!varies(0) && !varies(1)) return {};
        const std::string rule = "__bl_" + name;
        if (varies(0) && varies(1)) {
            // The difference's spread, from its derivatives, is not bounded by the operands' ranges
            // (two bounded values can give a mean far outside them): left as written.
            note(e.loc, name + " left point-sampled: both operands vary");
            return {};
        }
        note(e.loc, name + " smoothed");
        Reg a = fl(0), bb = fl(1);
        Reg x = varies(0) ? a : bb, c = varies(0) ? bb : a;
        return smooth1(rule.c_str(), "f(f,f,f)", x, {}, {c}, want, e.args[varies(0) ? 0 : 1].get());
    }
    if (name == "clamp" && n == 3 && float_result) {
        if (!varies(0)) return {};
        if (varies(1) || varies(2)) {
            note(e.loc, "clamp left point-sampled: its bounds vary");
            return {};
        }
        note(e.loc, "clamp smoothed");
        Reg x = fl(0), lo = fl(1), hi = fl(2);
        return smooth1("__bl_clamp", "f(f,f,f,f)", x, {}, {lo, hi}, want, e.args[0].get());
    }
    if (name == "smoothstep" && n == 3) {
        if (!varies(2)) return {};
        if (varies(0) || varies(1)) {
            note(e.loc, "smoothstep left point-sampled: its edges vary");
            return {};
        }
        note(e.loc, "smoothstep smoothed");
        Reg e0 = fl(0), e1 = fl(1), x = fl(2);
        return smooth1("__bl_smoothstep", "f(f,f,f,f)", x, {e0, e1}, {}, want, e.args[2].get());
    }
    if ((name == "noise" || name == "snoise") && n == 1 && varies(0)) {
        const BaseType arg = e.args[0]->type.base;
        const bool point_arg = arg == BaseType::Point || arg == BaseType::Vector || arg == BaseType::Normal;
        if (!(point_arg || arg == BaseType::Float)) return {};
        note(e.loc, name + " smoothed: pulled to its mean as the footprint outgrows its lattice");
        Reg x = gen(*e.args[0]);
        if (point_arg) x = convert(x, RegKind::Triple);
        Reg value = temp(kind_of(e.type.base), true);
        emit_call(static_cast<uint32_t>(b.index), value, {x});
        for (const char* g : {"u", "v", "du", "dv"}) global_reg(g, BaseType::Float, true);
        Reg width = emit_call(row_of("filterwidth", point_arg ? "f(p)" : "f(f)"), temp(RegKind::Float, true), {x});
        Reg centre = const_float(name == "noise" ? 0.5f : 0.0f);
        const bool triple = kind_of(e.type.base) == RegKind::Triple;
        return emit_call(row_of("__bl_noise", triple ? "t(t,f,f)" : "f(f,f,f)"),
                         dest_for(want, kind_of(e.type.base), true), {value, width, centre});
    }
    static const char* const kPointSampled[] = {"pow", "sqrt", "exp", "log", "tan", "asin", "acos", "atan",
                                                "sign", "round", "pulse", "pulsetrain", "cellnoise", "pnoise",
                                                "spline", "noise", "snoise", "inversesqrt"};
    for (const char* p : kPointSampled)
        if (name == p) {
            bool any = false;
            for (size_t i = 0; i < n; ++i) any |= varies(i);
            if (any) note(e.loc, name + " left point-sampled: no rule for it");
            break;
        }
    if (name == "texture" || name == "environment" || name == "shadow")
        note(e.loc, name + " filtered by the texture system over the footprint (as without --bandlimit)");
    return {};
}

// Conditions the pass can weigh: comparisons (not == or !=) of floats, and &&, || and ! of them.
bool Codegen::smoothable_cond(const Expr& c) {
    if (c.kind == ExprKind::Unary && c.op == TokKind::NOT) return smoothable_cond(*c.args[0]);
    if (c.kind != ExprKind::Binary) return false;
    if (c.op == TokKind::AND || c.op == TokKind::OR) return smoothable_cond(*c.args[0]) && smoothable_cond(*c.args[1]);
    if (c.op != TokKind::LT && c.op != TokKind::LE && c.op != TokKind::GT && c.op != TokKind::GE) return false;
    return c.args[0]->type.base == BaseType::Float && c.args[1]->type.base == BaseType::Float;
}

// The weight in [0, 1] of a condition smoothable_cond accepts: a < b is step(0, b - a) smoothed;
// && multiplies (independent), || is a + b - a b, ! is 1 - a.
Reg Codegen::cond_weight(const Expr& c) {
    if (c.kind == ExprKind::Unary) return binary_op(TokKind::MINUS, const_float(1), cond_weight(*c.args[0]), {});
    if (c.op == TokKind::AND || c.op == TokKind::OR) {
        Reg a = cond_weight(*c.args[0]), b = cond_weight(*c.args[1]);
        Reg ab = binary_op(TokKind::STAR, a, b, {});
        if (c.op == TokKind::AND) return ab;
        return binary_op(TokKind::MINUS, binary_op(TokKind::PLUS, a, b, {}), ab, {});
    }
    for (int side = 0; side < 2; ++side) {
        // A periodic ramp against a uniform edge: the share of the footprint on the edge's upper side.
        const Expr& y = *c.args[side];
        const Expr& edge = *c.args[1 - side];
        Reg centre, width, period;
        if (vary(edge) || !fract_source(y, centre, width, period)) continue;
        Reg above = emit_call(row_of("__bl_stepfract", "f(f,f,f,f)"), temp(RegKind::Float, true),
                              {convert(gen(edge), RegKind::Float), centre, width, period});
        note(c.loc, "comparison of a periodic ramp smoothed as its pulse train");
        const bool y_above = (c.op == TokKind::GT || c.op == TokKind::GE) == (side == 0);
        return y_above ? above : binary_op(TokKind::MINUS, const_float(1), above, {});
    }
    Reg a = gen(*c.args[0]), b = gen(*c.args[1]);
    Reg d = c.op == TokKind::GT || c.op == TokKind::GE ? binary_op(TokKind::MINUS, a, b, {}) : binary_op(TokKind::MINUS, b, a, {});
    if (!d.varying) {  // a uniform side of && or ||: exactly 0 or 1
        Reg zero = const_float(0);
        return binary_op(c.op == TokKind::GT || c.op == TokKind::LT ? TokKind::GT : TokKind::GE, d, zero, {});
    }
    note(c.loc, "comparison smoothed (the gaussian's CDF of its difference)");
    return smooth1("__bl_step", "f(f,f,f)", d, {const_float(0)}, {}, {});
}

// Expressions whose only effects are assignments to whole float or triple variables.
bool Codegen::blendable_expr(const Expr& e, std::vector<const Symbol*>& assigned) {
    auto target = [&](const Expr& t) {
        if (t.kind != ExprKind::Ident || !t.symbol || t.type.is_array()) return false;
        RegKind k = kind_of(t.type.base);
        if (k != RegKind::Float && k != RegKind::Triple) return false;
        const Symbol* r = root(t.symbol);
        if (std::find(assigned.begin(), assigned.end(), r) == assigned.end()) assigned.push_back(r);
        return true;
    };
    if (e.kind == ExprKind::Assign && !target(*e.args[0])) return false;
    if ((e.kind == ExprKind::Unary || e.kind == ExprKind::Postfix) && (e.op == TokKind::INC || e.op == TokKind::DEC) &&
        !target(*e.args[0]))
        return false;
    if (e.kind == ExprKind::Call) {
        if (e.function || !e.builtin) return false;
        const BuiltinOverload& b = *e.builtin;
        if (b.flags & (kBuiltinLighting | kBuiltinMessage) || b.name == "printf" || b.name == "random") return false;
        for (const auto& slot : b.args)
            if (slot.output) return false;
    }
    for (const auto& a : e.args)
        if (a && !blendable_expr(*a, assigned)) return false;
    return true;
}

bool Codegen::blendable(const Stmt& s, std::vector<const Symbol*>& assigned, std::unordered_set<const Symbol*>& declared) {
    switch (s.kind) {
    case StmtKind::Empty: return true;
    case StmtKind::Expr: return blendable_expr(*s.expr, assigned);
    case StmtKind::Block:
        for (const auto& b : s.body)
            if (!blendable(*b, assigned, declared)) return false;
        return true;
    case StmtKind::Decl:
        for (const auto& d : s.decls) {
            if (d.spec.is_extern || d.has_list_init) return false;
            if (d.symbol) declared.insert(d.symbol);
            if (d.init && !blendable_expr(*d.init, assigned)) return false;
        }
        return true;
    case StmtKind::If:
        if (!blendable_expr(*s.cond, assigned)) return false;
        for (const auto& b : s.body)
            if (!blendable(*b, assigned, declared)) return false;
        return true;
    default: return false;
    }
}

// `if` on a varying smoothable condition whose branches only assign variables: both branches run
// on every lane, from the same starting values, and each variable they assign ends as
// mix(else value, then value, w). Returns false (nothing emitted) when the statement is not of
// that form; it is then generated as written, point-sampled.
bool Codegen::gen_if_blended(const Stmt& s) {
    if (!vary(*s.cond)) return false;
    if (!smoothable_cond(*s.cond)) {
        note(s.loc, "if left point-sampled: its condition is not a comparison");
        return false;
    }
    std::vector<const Symbol*> assigned;
    std::unordered_set<const Symbol*> declared;
    for (const auto& b : s.body)
        if (!blendable(*b, assigned, declared)) {
            note(s.loc, "if left point-sampled: a branch does more than assign variables");
            return false;
        }
    std::vector<Reg> vars, start;
    for (const Symbol* v : assigned) {
        if (declared.count(v)) continue;
        vars.push_back(var_reg(v));
    }
    Reg w = cond_weight(*s.cond);
    for (const Reg& r : vars) start.push_back(move_into(r, temp(r.kind, true)));
    // Every lane runs both branches, so the moments of what they do not assign hold throughout.
    // Those of what they assign are taken as each branch leaves them (kept where a branch only
    // shifts or scales a variable, as in brick's `ss += 0.5`) and blended by the weight like the
    // values; a variable whose moments a branch loses has none after the if. Taking them afresh
    // after the blend would difference its neighbours across the blend, where a partly shifted
    // row next to an unshifted one reads as a footprint many times too wide.
    std::vector<const Symbol*> floats;
    for (const Symbol* v : assigned)
        if (!declared.count(v) && v->type.base == BaseType::Float && !v->type.is_array() && sym_vary(v)) floats.push_back(v);
    std::unordered_map<const Symbol*, std::pair<Reg, Reg>> before, after_then;
    for (const Symbol* v : floats) {
        Reg vw, vc;
        if (bl_sym_moments(v, vw, vc)) before[v] = {vw, vc};
    }
    const auto take_assigned = [&](std::unordered_map<const Symbol*, std::pair<Reg, Reg>>* into) {
        for (const Symbol* v : assigned) {
            auto it = m_bl_moments.find(v);
            if (into && it != m_bl_moments.end()) (*into)[v] = it->second;
            if (it != m_bl_moments.end()) m_bl_moments.erase(it);
        }
    };
    gen_stmt(*s.body[0]);
    take_assigned(&after_then);
    for (const auto& [v, m] : before) m_bl_moments[v] = m;
    std::vector<Reg> then_values;
    for (size_t i = 0; i < vars.size(); ++i) {
        then_values.push_back(move_into(vars[i], temp(vars[i].kind, true)));
        move_into(start[i], vars[i]);
    }
    if (s.body.size() > 1) gen_stmt(*s.body[1]);
    std::unordered_map<const Symbol*, std::pair<Reg, Reg>> after_else;
    take_assigned(&after_else);
    set_line(s.loc);
    for (size_t i = 0; i < vars.size(); ++i) emit_call(row_of("mix", "g(g,g,f)"), vars[i], {vars[i], then_values[i], w});
    for (const Symbol* v : floats) {
        auto t = after_then.find(v), e = after_else.find(v);
        if (t == after_then.end() || e == after_else.end()) continue;
        auto blend = [&](Reg a, Reg b) {
            if (a.id == b.id) return a;
            Reg r = new_reg(RegKind::Float, true);
            emit_call(row_of("mix", "g(g,g,f)"), r, {a, b, w});
            return r;
        };
        Reg bw = blend(e->second.first, t->second.first), bc = blend(e->second.second, t->second.second);
        m_bl_moments[v] = {bw, bc};
    }
    note(s.loc, "if blended by its smoothed condition");
    return true;
}

bool generate_code(const Program& program, const SourceManager& sm, Diagnostics& diags,
                   const CodegenOptions& options, bc::Program& out) {
    if (!program.shader) return false;
    Codegen cg(program, sm, diags, options, out);
    return cg.run();
}

}  // namespace mortar
