// The .slo encoding, the verifier and the disassembler.
#include "runtime/bytecode.h"

#include <algorithm>
#include <cstring>

#include <fmt/format.h>

#include "runtime/builtin_rows.h"

namespace mortar::bc {

namespace {

constexpr OpInfo kOps[] = {
#define MORTAR_OP(name, sig, meaning) {#name, sig, meaning},
#include "runtime/opcodes.def"
#undef MORTAR_OP
};

// --- encoding ------------------------------------------------------------------------------------

class Writer {
public:
    void u8(uint8_t v) { m_out.push_back(v); }
    void u32(uint32_t v) {
        for (int i = 0; i < 4; ++i) m_out.push_back(static_cast<uint8_t>(v >> (8 * i)));
    }
    void f32(float f) {
        uint32_t v;
        std::memcpy(&v, &f, 4);
        u32(v);
    }
    void str(const std::string& s) {
        u32(static_cast<uint32_t>(s.size()));
        m_out.insert(m_out.end(), s.begin(), s.end());
    }
    std::vector<uint8_t> take() { return std::move(m_out); }

private:
    std::vector<uint8_t> m_out;
};

// Reads with bounds checks; the first failure is kept and every later read returns zero.
class Reader {
public:
    Reader(const uint8_t* data, size_t size) : m_data(data), m_size(size) {}

    bool ok() const { return m_error.empty(); }
    const std::string& error() const { return m_error; }
    size_t offset() const { return m_pos; }
    bool at_end() const { return m_pos == m_size; }

    void fail(std::string what) {
        if (m_error.empty()) m_error = fmt::format("{} (at byte {})", what, m_pos);
    }
    uint8_t u8() {
        if (!need(1, "a byte")) return 0;
        return m_data[m_pos++];
    }
    uint32_t u32() {
        if (!need(4, "a 32-bit value")) return 0;
        uint32_t v = 0;
        for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(m_data[m_pos + i]) << (8 * i);
        m_pos += 4;
        return v;
    }
    float f32() {
        uint32_t v = u32();
        float f;
        std::memcpy(&f, &v, 4);
        return f;
    }
    std::string str() {
        uint32_t n = u32();
        if (n > Limits::kMaxStringBytes) {
            fail(fmt::format("string of {} bytes is over the limit", n));
            return {};
        }
        if (!need(n, "string bytes")) return {};
        std::string s(reinterpret_cast<const char*>(m_data + m_pos), n);
        m_pos += n;
        return s;
    }
    /// A count of items at least `min_bytes` each: rejects counts the rest of the file cannot hold.
    uint32_t count(const char* what, size_t min_bytes, uint32_t limit) {
        uint32_t n = u32();
        if (!ok()) return 0;
        if (n > limit || static_cast<uint64_t>(n) * min_bytes > m_size - m_pos) {
            fail(fmt::format("{} count {} is larger than the file allows", what, n));
            return 0;
        }
        return n;
    }

private:
    bool need(size_t n, const char* what) {
        if (!ok()) return false;
        if (m_size - m_pos < n) {
            fail(fmt::format("file ends in the middle of {}", what));
            return false;
        }
        return true;
    }

    const uint8_t* m_data;
    size_t m_size;
    size_t m_pos = 0;
    std::string m_error;
};

}  // namespace

const OpInfo& op_info(Op op) { return kOps[static_cast<size_t>(op)]; }

const char* kind_name(RegKind k) {
    switch (k) {
    case RegKind::Float: return "float";
    case RegKind::Triple: return "triple";
    case RegKind::Matrix: return "matrix";
    case RegKind::String: return "string";
    }
    return "?";
}

const char* param_type_name(char type) {
    switch (type) {
    case 'f': return "float";
    case 'c': return "color";
    case 'p': return "point";
    case 'v': return "vector";
    case 'n': return "normal";
    case 'm': return "matrix";
    case 's': return "string";
    }
    return "?";
}

const char* shader_kind_name(ShaderKind k) {
    switch (k) {
    case ShaderKind::Surface: return "surface";
    case ShaderKind::Displacement: return "displacement";
    case ShaderKind::Light: return "light";
    case ShaderKind::Volume: return "volume";
    case ShaderKind::Imager: return "imager";
    }
    return "?";
}

std::pair<uint32_t, uint32_t> Program::line_of(uint32_t pc) const {
    std::pair<uint32_t, uint32_t> found{UINT32_MAX, 0};
    for (const LineEntry& e : lines) {
        if (e.pc > pc) break;
        found = {e.file, e.line};
    }
    return found;
}

uint32_t builtin_count() { return kBuiltinRowCount; }

uint32_t builtin_table_fingerprint() {
    uint32_t h = 2166136261u;  // FNV-1a over "name signature;" for every row
    auto mix = [&](const char* s) {
        for (; *s; ++s) h = (h ^ static_cast<uint8_t>(*s)) * 16777619u;
        h = (h ^ ';') * 16777619u;
    };
    for (const BuiltinRow& r : kBuiltinRows) {
        mix(r.name);
        mix(r.signature);
    }
    return h;
}

std::vector<uint8_t> serialize(const Program& p) {
    Writer w;
    w.u32(kMagic);
    w.u32(kVersion);
    w.u32(builtin_table_fingerprint());
    w.u8(static_cast<uint8_t>(p.kind));
    w.u32(p.name);
    w.u32(static_cast<uint32_t>(p.strings.size()));
    for (const auto& s : p.strings) w.str(s);
    w.u32(static_cast<uint32_t>(p.regs.size()));
    for (const auto& r : p.regs) {
        w.u8(static_cast<uint8_t>(r.kind));
        w.u8(r.varying);
        w.u32(r.length);
        w.u32(r.name);
    }
    w.u32(static_cast<uint32_t>(p.code.size()));
    for (const auto& i : p.code) {
        w.u32(static_cast<uint32_t>(i.op));
        w.u32(i.a);
        w.u32(i.b);
        w.u32(i.c);
        w.u32(i.d);
    }
    w.u32(static_cast<uint32_t>(p.args.size()));
    for (uint32_t a : p.args) w.u32(a);
    w.u32(static_cast<uint32_t>(p.numbers.size()));
    for (const auto& n : p.numbers) {
        w.u32(n.reg);
        w.u32(static_cast<uint32_t>(n.values.size()));
        for (float f : n.values) w.f32(f);
    }
    w.u32(static_cast<uint32_t>(p.string_inits.size()));
    for (const auto& s : p.string_inits) {
        w.u32(s.reg);
        w.u32(static_cast<uint32_t>(s.strings.size()));
        for (uint32_t i : s.strings) w.u32(i);
    }
    w.u32(static_cast<uint32_t>(p.params.size()));
    for (const auto& q : p.params) {
        w.u32(q.name);
        w.u32(q.reg);
        w.u8(static_cast<uint8_t>(q.type));
        w.u8(q.varying);
        w.u8(q.output);
        w.u32(q.default_begin);
        w.u32(q.default_end);
    }
    w.u32(static_cast<uint32_t>(p.globals.size()));
    for (const auto& g : p.globals) {
        w.u32(g.name);
        w.u32(g.reg);
        w.u8(g.written);
    }
    w.u32(static_cast<uint32_t>(p.lines.size()));
    for (const auto& l : p.lines) {
        w.u32(l.pc);
        w.u32(l.file);
        w.u32(l.line);
    }
    return w.take();
}

bool deserialize(const uint8_t* data, size_t size, Program& p, std::string& error) {
    Reader r(data, size);
    p = Program{};
    if (r.u32() != kMagic) {
        error = size < 4 ? "file is too short to be a compiled shader" : "not a compiled shader (bad magic number)";
        return false;
    }
    uint32_t version = r.u32();
    if (r.ok() && version != kVersion) {
        error = fmt::format("compiled with format version {}, but this runtime reads version {}; recompile it with slc", version, kVersion);
        return false;
    }
    uint32_t fingerprint = r.u32();
    if (r.ok() && fingerprint != builtin_table_fingerprint()) {
        error = "compiled against a different builtin table; recompile it with slc";
        return false;
    }
    uint8_t kind = r.u8();
    if (r.ok() && (kind < 1 || kind > 5)) r.fail(fmt::format("unknown shader kind {}", kind));
    p.kind = static_cast<ShaderKind>(kind);
    p.name = r.u32();
    uint32_t n = r.count("string", 4, Limits::kMaxStrings);
    for (uint32_t i = 0; i < n && r.ok(); ++i) p.strings.push_back(r.str());
    n = r.count("register", 10, Limits::kMaxRegisters);
    for (uint32_t i = 0; i < n && r.ok(); ++i) {
        Register reg;
        uint8_t k = r.u8();
        if (k > 3) r.fail(fmt::format("register {} has unknown kind {}", i, k));
        reg.kind = static_cast<RegKind>(k);
        uint8_t v = r.u8();
        if (v > 1) r.fail(fmt::format("register {} has a bad varying flag", i));
        reg.varying = v;
        reg.length = r.u32();
        reg.name = r.u32();
        p.regs.push_back(reg);
    }
    n = r.count("instruction", 20, Limits::kMaxCode);
    for (uint32_t i = 0; i < n && r.ok(); ++i) {
        Instr in;
        uint32_t op = r.u32();
        if (op >= static_cast<uint32_t>(Op::Count)) r.fail(fmt::format("instruction {} has unknown opcode {}", i, op));
        in.op = static_cast<Op>(op);
        in.a = r.u32();
        in.b = r.u32();
        in.c = r.u32();
        in.d = r.u32();
        p.code.push_back(in);
    }
    n = r.count("argument", 4, Limits::kMaxCode);
    for (uint32_t i = 0; i < n && r.ok(); ++i) p.args.push_back(r.u32());
    n = r.count("constant", 8, Limits::kMaxRegisters);
    for (uint32_t i = 0; i < n && r.ok(); ++i) {
        NumberInit init;
        init.reg = r.u32();
        uint32_t m = r.count("constant value", 4, Limits::kMaxFloatsPerLane);
        for (uint32_t k = 0; k < m && r.ok(); ++k) init.values.push_back(r.f32());
        p.numbers.push_back(std::move(init));
    }
    n = r.count("string constant", 8, Limits::kMaxRegisters);
    for (uint32_t i = 0; i < n && r.ok(); ++i) {
        StringInit init;
        init.reg = r.u32();
        uint32_t m = r.count("string constant element", 4, Limits::kMaxRegisters);
        for (uint32_t k = 0; k < m && r.ok(); ++k) init.strings.push_back(r.u32());
        p.string_inits.push_back(std::move(init));
    }
    n = r.count("parameter", 19, Limits::kMaxRegisters);
    for (uint32_t i = 0; i < n && r.ok(); ++i) {
        Param q;
        q.name = r.u32();
        q.reg = r.u32();
        q.type = static_cast<char>(r.u8());
        uint8_t v = r.u8(), o = r.u8();
        if (v > 1 || o > 1) r.fail(fmt::format("parameter {} has bad flags", i));
        q.varying = v;
        q.output = o;
        q.default_begin = r.u32();
        q.default_end = r.u32();
        p.params.push_back(q);
    }
    n = r.count("global", 9, Limits::kMaxRegisters);
    for (uint32_t i = 0; i < n && r.ok(); ++i) {
        Global g;
        g.name = r.u32();
        g.reg = r.u32();
        uint8_t w = r.u8();
        if (w > 1) r.fail(fmt::format("global {} has a bad flag", i));
        g.written = w;
        p.globals.push_back(g);
    }
    n = r.count("line entry", 12, Limits::kMaxCode);
    for (uint32_t i = 0; i < n && r.ok(); ++i) {
        LineEntry l;
        l.pc = r.u32();
        l.file = r.u32();
        l.line = r.u32();
        p.lines.push_back(l);
    }
    if (r.ok() && !r.at_end()) r.fail("unexpected bytes after the end of the program");
    if (!r.ok()) {
        error = r.error();
        return false;
    }
    return verify(p, error);
}

// --- verification --------------------------------------------------------------------------------

namespace {

class Verifier {
public:
    Verifier(const Program& p, std::string& error) : m_p(p), m_error(error) {}

    bool run();

private:
    bool fail(std::string what) {
        if (m_error.empty()) m_error = std::move(what);
        return false;
    }
    bool reg_ok(uint32_t r, const std::string& where) {
        if (r >= m_p.regs.size()) return fail(fmt::format("{}: register {} does not exist ({} registers)", where, r, m_p.regs.size()));
        return true;
    }
    bool str_ok(uint32_t s, const std::string& where) {
        if (s >= m_p.strings.size()) return fail(fmt::format("{}: string {} does not exist", where, s));
        return true;
    }
    bool check_instr(uint32_t pc);
    bool check_global(size_t index);
    bool check_call(uint32_t pc, const Instr& in);
    bool kind_is(uint32_t reg, char letter, RegKind* generic, bool* generic_set);

    const Program& m_p;
    std::string& m_error;
};

bool Verifier::kind_is(uint32_t reg, char letter, RegKind* generic, bool* generic_set) {
    RegKind k = m_p.regs[reg].kind;
    switch (letter) {
    case 'f': return k == RegKind::Float;
    case 't': return k == RegKind::Triple;
    case 'm': return k == RegKind::Matrix;
    case 's': return k == RegKind::String;
    case 'g':
        if (k != RegKind::Float && k != RegKind::Triple) return false;
        [[fallthrough]];
    case 'x':
        if (!*generic_set) {
            *generic = k;
            *generic_set = true;
            return true;
        }
        return *generic == k;
    default: return false;
    }
}

bool Verifier::check_instr(uint32_t pc) {
    const Instr& in = m_p.code[pc];
    const OpInfo& info = op_info(in.op);
    std::string where = fmt::format("instruction {} ({})", pc, info.name);
    const uint32_t ops[4] = {in.a, in.b, in.c, in.d};
    RegKind generic = RegKind::Float;
    bool generic_set = false;
    bool any_varying_source = false;
    int dest = -1;
    std::string_view sig = info.signature;
    for (size_t i = 0; i < sig.size(); ++i) {
        char c = sig[i];
        char lower = static_cast<char>(c | 0x20);
        uint32_t v = ops[i];
        switch (lower) {
        case 'j':
            if (v >= m_p.code.size()) return fail(fmt::format("{}: jump target {} is outside the code", where, v));
            break;
        case 'i': break;
        case 'b': break;
        case 'l': break;
        default:
            if (!reg_ok(v, where)) return false;
            if (!kind_is(v, lower, &generic, &generic_set))
                return fail(fmt::format("{}: operand {} is a {} register, which the opcode does not take", where,
                                        "abcd"[i], kind_name(m_p.regs[v].kind)));
            if (c != lower)
                dest = static_cast<int>(i);
            else
                any_varying_source |= m_p.regs[v].varying;
        }
    }
    if (dest >= 0 && !m_p.regs[ops[dest]].varying && any_varying_source)
        return fail(fmt::format("{}: writes a varying value into uniform register {}", where, ops[dest]));
    switch (in.op) {
    case Op::MOV:
        if (m_p.regs[in.a].length != m_p.regs[in.b].length)
            return fail(fmt::format("{}: copies arrays of different lengths", where));
        break;
    case Op::AGET:
        if (m_p.regs[in.a].length != 1) return fail(fmt::format("{}: destination is an array", where));
        break;
    case Op::ASET:
        if (m_p.regs[in.c].length != 1) return fail(fmt::format("{}: value is an array", where));
        if (!m_p.regs[in.a].varying && (m_p.regs[in.b].varying || m_p.regs[in.c].varying))
            return fail(fmt::format("{}: writes a varying value into uniform register {}", where, in.a));
        break;
    case Op::MAKEM:
        if (in.c != 16 || static_cast<uint64_t>(in.b) + 16 > m_p.args.size())
            return fail(fmt::format("{}: needs 16 floats from the argument table", where));
        for (uint32_t k = 0; k < 16; ++k) {
            uint32_t r = m_p.args[in.b + k];
            if (!reg_ok(r, where)) return false;
            if (m_p.regs[r].kind != RegKind::Float) return fail(fmt::format("{}: a matrix element is not a float", where));
            if (m_p.regs[r].varying && !m_p.regs[in.a].varying)
                return fail(fmt::format("{}: writes a varying value into uniform register {}", where, in.a));
        }
        break;
    case Op::CALL: return check_call(pc, in);
    case Op::PARAMDEF:
        if (in.a >= m_p.params.size()) return fail(fmt::format("{}: parameter {} does not exist", where, in.a));
        break;
    case Op::ILLUMNEXT:
        if (in.a == 0 || m_p.code[in.a - 1].op != Op::ILLUMV)
            return fail(fmt::format("{}: does not return to the instruction after an ILLUMV", where));
        break;
    case Op::BREAKV:
    case Op::CONTV:
        if (in.a < 1 || in.a > 1000) return fail(fmt::format("{}: bad loop count {}", where, in.a));
        break;
    default: break;
    }
    return true;
}

bool Verifier::check_call(uint32_t pc, const Instr& in) {
    std::string where = fmt::format("instruction {} (CALL)", pc);
    if (in.a >= kBuiltinRowCount) return fail(fmt::format("{}: builtin {} does not exist", where, in.a));
    if (static_cast<uint64_t>(in.b) + in.c > m_p.args.size())
        return fail(fmt::format("{}: argument list runs past the argument table", where));
    const BuiltinRow& row = kBuiltinRows[in.a];
    ParsedSignature sig = parse_builtin_signature(row);
    bool has_result = sig.ret.code != 'x';
    size_t fixed = sig.args.size() + (has_result ? 1 : 0);
    if (in.c < fixed || (sig.extras == Extras::None && in.c != fixed))
        return fail(fmt::format("{}: '{}' takes {} operands, not {}", where, row.name, fixed, in.c));
    bool any_varying = (row.flags & kBuiltinVarying) != 0;
    for (uint32_t k = 0; k < in.c; ++k)
        if (!reg_ok(m_p.args[in.b + k], where)) return false;
    RegKind generic = RegKind::Float;
    bool generic_set = false;
    auto slot_ok = [&](uint32_t reg, const BuiltinSlot& s) {
        char c = s.code;
        char letter = c == 'c' || c == 'p' || c == 'v' || c == 'n' ? 't' : c == 't' ? 'x' : c;
        if (c == 't' && m_p.regs[reg].kind != RegKind::Triple) return false;
        if (!s.array && m_p.regs[reg].length != 1) return false;
        return kind_is(reg, letter, &generic, &generic_set);
    };
    std::vector<const BuiltinSlot*> slots;
    if (has_result) slots.push_back(&sig.ret);
    for (const auto& s : sig.args) slots.push_back(&s);
    for (size_t k = 0; k < slots.size(); ++k) {
        uint32_t reg = m_p.args[in.b + k];
        if (!slot_ok(reg, *slots[k]))
            return fail(fmt::format("{}: operand {} of '{}' has the wrong kind ({})", where, k, row.name,
                                    kind_name(m_p.regs[reg].kind)));
        bool is_output = k > 0 || !has_result ? slots[k]->output : false;
        if (k >= (has_result ? 1u : 0u) && !is_output) any_varying |= m_p.regs[reg].varying;
    }
    for (uint32_t k = static_cast<uint32_t>(slots.size()); k < in.c; ++k)
        any_varying |= m_p.regs[m_p.args[in.b + k]].varying;
    auto write_ok = [&](uint32_t reg) { return m_p.regs[reg].varying || !any_varying; };
    if (has_result && !write_ok(m_p.args[in.b]))
        return fail(fmt::format("{}: writes a varying result of '{}' into uniform register {}", where, row.name, m_p.args[in.b]));
    for (size_t k = 0; k < slots.size(); ++k) {
        bool result_slot = has_result && k == 0;
        // A message-passing output may be uniform: the kernel fills it only from a uniform source.
        bool message = (row.flags & kBuiltinMessage) != 0;
        if (!result_slot && slots[k]->output && !message && !write_ok(m_p.args[in.b + k]))
            return fail(fmt::format("{}: writes a varying output of '{}' into uniform register {}", where, row.name,
                                    m_p.args[in.b + k]));
    }
    return true;
}

// A predefined variable must be one globals.def names, in a register of its type and detail: the
// host writes the grid's values straight into that register.
bool Verifier::check_global(size_t index) {
    struct Known {
        const char* name;
        char type, detail;
    };
    static constexpr Known kKnown[] = {
#define MORTAR_GLOBAL(name, type, detail, s, d, l, v, i) {#name, #type[0], #detail[0]},
#include "runtime/globals.def"
#undef MORTAR_GLOBAL
    };
    const Global& g = m_p.globals[index];
    std::string where = fmt::format("global {}", index);
    if (!str_ok(g.name, where) || !reg_ok(g.reg, where)) return false;
    const std::string& name = m_p.str(g.name);
    const Known* known = nullptr;
    for (const Known& k : kKnown)
        if (name == k.name) known = &k;
    if (!known) return fail(fmt::format("{}: '{}' is not a predefined variable", where, name));
    for (size_t j = 0; j < index; ++j)
        if (m_p.str(m_p.globals[j].name) == name) return fail(fmt::format("{}: '{}' is listed twice", where, name));
    const Register& r = m_p.regs[g.reg];
    RegKind kind = known->type == 'f' ? RegKind::Float : RegKind::Triple;
    if (r.kind != kind || r.length != 1)
        return fail(fmt::format("{}: '{}' is in a {} register{}, not a {}", where, name, kind_name(r.kind),
                                r.length != 1 ? " array" : "", kind_name(kind)));
    if (r.varying != (known->detail == 'V'))
        return fail(fmt::format("{}: '{}' is {} but its register is {}", where, name,
                                known->detail == 'V' ? "varying" : "uniform", r.varying ? "varying" : "uniform"));
    return true;
}

bool Verifier::run() {
    const Program& p = m_p;
    if (!str_ok(p.name, "shader name")) return false;
    uint64_t floats = 0, vm_floats = 0;
    for (size_t i = 0; i < p.regs.size(); ++i) {
        const Register& r = p.regs[i];
        if (r.length == 0 || r.length > (1u << 20)) return fail(fmt::format("register {} has bad array length {}", i, r.length));
        if (r.kind == RegKind::String && r.varying) return fail(fmt::format("register {} is a varying string", i));
        if (r.name != UINT32_MAX && !str_ok(r.name, fmt::format("register {}", i))) return false;
        floats += static_cast<uint64_t>(components(r.kind)) * r.length;
        if (floats > Limits::kMaxFloatsPerLane) return fail("the registers need more memory than the limit");
        vm_floats += static_cast<uint64_t>(components(r.kind)) * r.length * (r.varying ? Limits::kLanes : 1);
        if (vm_floats * sizeof(float) > Limits::kMaxVmBytes)
            return fail(fmt::format("the registers need more than {} MiB per shader instance", Limits::kMaxVmBytes >> 20));
    }
    if (p.code.empty() || p.code.back().op != Op::END) return fail("the code does not end with END");
    for (uint32_t pc = 0; pc < p.code.size(); ++pc)
        if (!check_instr(pc)) return false;
    for (const NumberInit& n : p.numbers) {
        if (!reg_ok(n.reg, "constant")) return false;
        const Register& r = p.regs[n.reg];
        if (r.varying || r.kind == RegKind::String ||
            n.values.size() != static_cast<size_t>(components(r.kind)) * r.length)
            return fail(fmt::format("constant for register {} does not fit it", n.reg));
    }
    for (const StringInit& s : p.string_inits) {
        if (!reg_ok(s.reg, "string constant")) return false;
        if (p.regs[s.reg].kind != RegKind::String || s.strings.size() != p.regs[s.reg].length)
            return fail(fmt::format("string constant for register {} does not fit it", s.reg));
        for (uint32_t i : s.strings)
            if (!str_ok(i, "string constant")) return false;
    }
    for (size_t i = 0; i < p.params.size(); ++i) {
        const Param& q = p.params[i];
        std::string where = fmt::format("parameter {}", i);
        if (!str_ok(q.name, where) || !reg_ok(q.reg, where)) return false;
        if (std::string_view("fcpvnms").find(q.type) == std::string_view::npos)
            return fail(fmt::format("{}: unknown type '{}'", where, q.type));
        if (q.default_begin > q.default_end || q.default_end > p.code.size())
            return fail(fmt::format("{}: default code range is outside the code", where));
    }
    for (size_t i = 0; i < p.globals.size(); ++i)
        if (!check_global(i)) return false;
    uint32_t last = 0;
    for (const LineEntry& l : p.lines) {
        if (l.pc >= p.code.size() || l.pc < last) return fail("the line table is out of order or outside the code");
        if (!str_ok(l.file, "line table")) return false;
        last = l.pc;
    }
    return true;
}

}  // namespace

bool verify(const Program& p, std::string& error) {
    error.clear();
    Verifier v(p, error);
    return v.run();
}

Program defaults_only(const Program& p) {
    uint32_t end = 0;
    for (const Param& q : p.params) end = std::max(end, q.default_end);
    Program cut = p;
    cut.code.resize(std::min(static_cast<size_t>(end), cut.code.size()));
    cut.code.push_back(Instr{});  // END
    cut.lines.erase(std::remove_if(cut.lines.begin(), cut.lines.end(), [&](const LineEntry& l) { return l.pc >= cut.code.size(); }),
                    cut.lines.end());
    std::string why;
    return verify(cut, why) ? cut : p;
}

// --- disassembly ---------------------------------------------------------------------------------

std::string disassemble(const Program& p,
                        const std::function<std::string(const std::string& file, uint32_t line)>& source_line) {
    std::string out = fmt::format("{} {}\n", shader_kind_name(p.kind), p.str(p.name));
    auto reg = [&](uint32_t r) {
        if (r >= p.regs.size()) return fmt::format("r{}?", r);
        const Register& g = p.regs[r];
        std::string name = g.name != UINT32_MAX && g.name < p.strings.size() ? ":" + p.strings[g.name] : "";
        return fmt::format("{}{}{}", g.varying ? 'v' : 'u', r, name);
    };
    for (const Param& q : p.params)
        out += fmt::format("  param {} {} {}\n", q.type, p.str(q.name), reg(q.reg));
    for (const Global& g : p.globals)
        out += fmt::format("  global {} {}{}\n", p.str(g.name), reg(g.reg), g.written ? " (written)" : "");
    for (const NumberInit& n : p.numbers) {
        std::string vals;
        for (size_t i = 0; i < n.values.size() && i < 16; ++i) vals += fmt::format("{}{}", i ? " " : "", n.values[i]);
        out += fmt::format("  const {} = {}\n", reg(n.reg), vals);
    }
    auto quoted = [](const std::string& s) {
        std::string q = "\"";
        for (char c : s) {
            if (c == '\n') q += "\\n";
            else if (c == '\t') q += "\\t";
            else if (c == '"' || c == '\\') q += std::string("\\") + c;
            else if (static_cast<unsigned char>(c) < 0x20) q += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
            else q.push_back(c);
        }
        return q + "\"";
    };
    for (const StringInit& s : p.string_inits)
        out += fmt::format("  const {} = {}\n", reg(s.reg), s.strings.empty() ? "\"\"" : quoted(p.str(s.strings[0])));
    size_t li = 0;
    for (uint32_t pc = 0; pc < p.code.size(); ++pc) {
        while (li < p.lines.size() && p.lines[li].pc == pc) {
            const LineEntry& l = p.lines[li++];
            std::string text = source_line ? source_line(p.str(l.file), l.line) : std::string();
            out += fmt::format("{}:{}: {}\n", p.str(l.file), l.line, text);
        }
        const Instr& in = p.code[pc];
        const OpInfo& info = op_info(in.op);
        std::string line = fmt::format("  {:4} {:<9}", pc, info.name);
        const uint32_t ops[4] = {in.a, in.b, in.c, in.d};
        std::string_view sig = info.signature;
        for (size_t i = 0; i < sig.size(); ++i) {
            char c = sig[i], lower = static_cast<char>(c | 0x20);
            std::string text;
            switch (lower) {
            case 'j': text = fmt::format("@{}", ops[i]); break;
            case 'i': text = fmt::format("{}", ops[i]); break;
            case 'b': text = ops[i] < kBuiltinRowCount ? fmt::format("{}:{}", kBuiltinRows[ops[i]].name, kBuiltinRows[ops[i]].signature) : "?"; break;
            case 'l': {
                if (in.op == Op::CALL || in.op == Op::MAKEM) {
                    uint32_t count = in.op == Op::CALL ? in.c : 16;
                    for (uint32_t k = 0; k < count && ops[i] + k < p.args.size(); ++k)
                        text += (k ? " " : "") + reg(p.args[ops[i] + k]);
                    text = "(" + text + ")";
                }
                break;
            }
            default: text = reg(ops[i]) + (c != lower ? "<-" : "");
            }
            if (in.op == Op::CALL && lower == 'i') continue;
            line += " " + text;
        }
        out += line + "\n";
    }
    return out;
}

}  // namespace mortar::bc
