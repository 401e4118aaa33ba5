// slrender --serve: the live preview, a small HTTP server on 127.0.0.1 whose page edits a shader
// and shows it rendered, with a control per parameter and the compiler's diagnostics at their lines.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/render/render.h"

namespace mortar::tools {

/// What the preview refuses, so that no request can crash it, hang it or exhaust its memory.
struct ServeLimits {
    static constexpr int kDefaultPort = 8731;
    static constexpr size_t kMaxBodyBytes = 1u << 20;  // larger requests get 413
    static constexpr int kMinSide = 8, kMaxSide = 1024;  // pixels, each side of the image
    static constexpr int kMaxSpp = 64;
    static constexpr size_t kMaxParams = 1024;          // entries of a request's "params"
    static constexpr size_t kMaxParamValues = 4096;     // numbers in one parameter's value
    static constexpr uint64_t kInstructionBudget = 1'000'000;  // VM dispatches per grid
    static constexpr double kTimeLimitSeconds = 10.0;   // per render; it is stopped after that
    static constexpr size_t kMaxPrintBytes = 64u << 10;  // shader printf output returned per render
    static constexpr size_t kTokenBytes = 16;           // the access token's randomness: 128 bits, 32 hex digits
};

struct ServeOptions {
    /// The shader the editor starts with: a .sl file, a shipped shader's name, or empty (brick).
    std::string shader;
    /// #include search path for the edited source (the starting file's folder is searched first).
    std::vector<std::string> includes;
    /// The port as given after --serve: empty for kDefaultPort, "0" for any free port.
    std::string port;
    /// Render threads; 0: one per core.
    int threads = 0;
    /// The scene from slrender's flags. Lights already loaded (--light); empty: slrender's
    /// default rig.
    std::vector<render::ShaderInstance> lights;
    std::optional<render::ShaderInstance> displacement;  // --displacement
    std::string environment;                              // --environment, a file the owner named
    render::Camera camera;                                // --camera, --look-at, --fov
    std::optional<std::array<float, 3>> background;       // --background
};

/// Whether a float parameter whose default is 0 or 1 is an on/off switch, and so gets a checkbox
/// rather than a slider: its name's first word is use, do, enable, enabled, disable, show, hide,
/// is, has, no, invert, flip or toggle, or its last word is on, off, flag, enabled or switch.
/// Words split at '_' and where a lower-case letter or a digit meets an upper-case one (useBump,
/// shadows_on, ShadowsOn); case does not matter.
bool is_switch_name(std::string_view name);

/// Serves the preview until SIGINT or SIGTERM, which end the process as the signal would
/// (tools/interrupt.h). Prints "slrender: preview at http://127.0.0.1:PORT/?token=TOKEN" on stdout
/// once it listens; TOKEN is new at each start and every /api/ request must carry it. Returns 2
/// for a bad port, 1 if the starting shader or the lights do not load, no random token can be
/// made or the port cannot be bound.
int serve(const ServeOptions& options);

}  // namespace mortar::tools
