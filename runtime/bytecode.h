// The bytecode format: the program the compiler emits and the runtime loads, its .slo encoding,
// the verifier that checks a program before anything runs, and the disassembler.
// This header (with builtins.def, globals.def and opcodes.def) is where compiler and runtime meet.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace mortar::bc {

constexpr uint32_t kMagic = 0x4F4C534D;  // "MSLO" little-endian
constexpr uint32_t kVersion = 2;

enum class Op : uint16_t {
#define MORTAR_OP(name, sig, meaning) name,
#include "runtime/opcodes.def"
#undef MORTAR_OP
    Count
};

struct OpInfo {
    const char* name;
    const char* signature;
    const char* meaning;
};
const OpInfo& op_info(Op op);

enum class RegKind : uint8_t { Float, Triple, Matrix, String };

/// Floats per element: 1, 3 or 16 (strings have none: they live in their own table).
inline int components(RegKind k) {
    return k == RegKind::Float ? 1 : k == RegKind::Triple ? 3 : k == RegKind::Matrix ? 16 : 0;
}
const char* kind_name(RegKind k);

struct Register {
    RegKind kind = RegKind::Float;
    bool varying = false;
    uint32_t length = 1;        // array elements (1: not an array)
    uint32_t name = UINT32_MAX;  // string index of the variable's name, for traces
};

struct Instr {
    Op op = Op::END;
    uint16_t reserved = 0;
    uint32_t a = 0, b = 0, c = 0, d = 0;
};

/// The initial value of a uniform numeric register (constants, and every default that folded).
struct NumberInit {
    uint32_t reg;
    std::vector<float> values;  // components() * length of them
};

/// The initial value of a string register (string index per element).
struct StringInit {
    uint32_t reg;
    std::vector<uint32_t> strings;
};

/// A shader parameter. Its default is computed by code [default_begin, default_end), which the
/// program skips (PARAMDEF) when the host sets the parameter.
struct Param {
    uint32_t name;
    uint32_t reg;
    char type;  // f c p v n m s, as in builtins.def
    bool varying = false;
    bool output = false;
    uint32_t default_begin = 0, default_end = 0;
};

/// The type a Param::type letter names ("float", "color", ...), or "?".
const char* param_type_name(char type);

/// A predefined variable the shader uses, bound by name (runtime/globals.def).
struct Global {
    uint32_t name;
    uint32_t reg;
    bool written = false;
};

struct LineEntry {
    uint32_t pc;    // first instruction of the run
    uint32_t file;  // string index of the file's path
    uint32_t line;
};

enum class ShaderKind : uint8_t { Surface = 1, Displacement, Light, Volume, Imager };
const char* shader_kind_name(ShaderKind k);

struct Program {
    ShaderKind kind = ShaderKind::Surface;
    uint32_t name = 0;  // string index
    std::vector<std::string> strings;
    std::vector<Register> regs;
    std::vector<Instr> code;
    std::vector<uint32_t> args;  // argument lists for CALL and MAKEM
    std::vector<NumberInit> numbers;
    std::vector<StringInit> string_inits;
    std::vector<Param> params;
    std::vector<Global> globals;
    std::vector<LineEntry> lines;

    const std::string& str(uint32_t i) const { return strings[i]; }
    /// The source line of instruction `pc` (file index and line), or {UINT32_MAX, 0}.
    std::pair<uint32_t, uint32_t> line_of(uint32_t pc) const;
};

/// Limits the verifier enforces, so a hostile file cannot ask for unbounded memory.
struct Limits {
    static constexpr uint32_t kMaxRegisters = 1u << 20;
    static constexpr uint64_t kMaxFloatsPerLane = 1u << 22;  // summed over registers
    static constexpr uint32_t kMaxCode = 1u << 24;
    static constexpr uint32_t kMaxStrings = 1u << 20;
    static constexpr uint32_t kMaxStringBytes = 1u << 24;
    /// Points per grid the VM sizes varying registers for (vm.h's kGridSize must not exceed it).
    static constexpr uint32_t kLanes = 256;
    /// Register storage of one VM (varying registers times kLanes, uniform ones once).
    static constexpr uint64_t kMaxVmBytes = uint64_t{256} << 20;
};

/// A fingerprint of runtime/builtins.def (names, signatures, order): builtin ids in a .slo are
/// rows of that table, so a file from a different table is rejected.
uint32_t builtin_table_fingerprint();
uint32_t builtin_count();

std::vector<uint8_t> serialize(const Program& p);
/// Decodes and verifies; on failure `error` says what is wrong (and where in the file).
bool deserialize(const uint8_t* data, size_t size, Program& out, std::string& error);
bool verify(const Program& p, std::string& error);

/// The program cut after its parameters' default code, with END appended: one run computes the
/// defaults without the body (which may assign a parameter, or run long). The whole program if
/// the cut does not verify. For hosts that show defaults (slinfo, the API, the live preview).
Program defaults_only(const Program& p);

/// Readable assembly. `source_line(file, line)` may return the source text to print above the
/// instructions that came from it (or an empty string).
std::string disassemble(const Program& p,
                        const std::function<std::string(const std::string& file, uint32_t line)>& source_line = {});

}  // namespace mortar::bc
