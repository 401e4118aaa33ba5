// The builtin table (builtins.def) as data both sides read: rows, flags and parsed signatures.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

namespace mortar {

enum BuiltinFlag : unsigned {
    kBuiltinVarying = 1,      // result varying even for uniform arguments
    kBuiltinDeriv = 2,        // needs neighbouring points
    kBuiltinLighting = 4,     // loops over the lights
    kBuiltinTexture = 8,      // texture-style: channel selector and name/value options
    kBuiltinSurfaceOnly = 16, // only in surface shaders
    kBuiltinMessage = 32,     // message passing: the output may be uniform (a varying source then answers 0)
};

struct BuiltinRow {
    const char* name;
    const char* signature;
    unsigned flags;
};

#define MORTAR_B_VARYING ::mortar::kBuiltinVarying
#define MORTAR_B_DERIV ::mortar::kBuiltinDeriv
#define MORTAR_B_LIGHTING ::mortar::kBuiltinLighting
#define MORTAR_B_TEXTURE ::mortar::kBuiltinTexture
#define MORTAR_B_SURFACE_ONLY ::mortar::kBuiltinSurfaceOnly
#define MORTAR_B_MESSAGE ::mortar::kBuiltinMessage
inline constexpr BuiltinRow kBuiltinRows[] = {
#define MORTAR_BUILTIN(name, sig, flags) {#name, sig, static_cast<unsigned>(flags)},
#include "runtime/builtins.def"
#undef MORTAR_BUILTIN
};
#undef MORTAR_B_VARYING
#undef MORTAR_B_DERIV
#undef MORTAR_B_LIGHTING
#undef MORTAR_B_TEXTURE
#undef MORTAR_B_SURFACE_ONLY
#undef MORTAR_B_MESSAGE
inline constexpr uint32_t kBuiltinRowCount = sizeof(kBuiltinRows) / sizeof(kBuiltinRows[0]);

/// One argument or result slot of a builtin signature.
struct BuiltinSlot {
    char code = 'f';  // f c p v n m s x, or g / t for the generic types
    bool array = false;
    bool output = false;
};

/// How extra arguments matched by `...` are checked.
enum class Extras : unsigned char { None, Options, Any, SameAsLast };

struct ParsedSignature {
    BuiltinSlot ret;
    std::vector<BuiltinSlot> args;
    Extras extras = Extras::None;
};

inline BuiltinSlot parse_builtin_slot(std::string_view s) {
    BuiltinSlot slot;
    if (!s.empty() && s.front() == '&') {
        slot.output = true;
        s.remove_prefix(1);
    }
    slot.code = s.empty() ? 'x' : s.front();
    slot.array = s.size() >= 3 && s.substr(s.size() - 2) == "[]";
    return slot;
}

/// Parses "R(A,B,...)". Trailing options (texture family, filterstep), free arguments (printf,
/// format) and repeats of the last argument (min, max, spline, concat) are told apart by name.
inline ParsedSignature parse_builtin_signature(const BuiltinRow& row) {
    ParsedSignature p;
    std::string_view sig = row.signature, name = row.name;
    size_t open = sig.find('(');
    p.ret = parse_builtin_slot(sig.substr(0, open));
    std::string_view inner = sig.substr(open + 1, sig.size() - open - 2);
    while (!inner.empty()) {
        size_t comma = inner.find(',');
        std::string_view item = inner.substr(0, comma);
        if (item == "...") {
            if ((row.flags & kBuiltinTexture) || name == "filterstep" || name == "occlusion" || name == "indirectdiffuse")
                p.extras = Extras::Options;
            else if (name == "printf" || name == "format")
                p.extras = Extras::Any;
            else
                p.extras = Extras::SameAsLast;
        } else {
            p.args.push_back(parse_builtin_slot(item));
        }
        if (comma == std::string_view::npos) break;
        inner.remove_prefix(comma + 1);
    }
    return p;
}

}  // namespace mortar
