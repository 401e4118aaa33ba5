// Mortar's embedding API: compile RenderMan shading language shaders, read and set their
// parameters, run them over batches of points the host supplies, and render them on a sphere or
// a plane. Link Mortar::mortar (CMake: find_package(Mortar)); see docs/embedding.md.
//
// A minimal host:
//
//     mortar::ShadingSystem sys;
//     mortar::CompileResult r = sys.compile_string(
//         "surface flat(color c = 1) { Ci = c; Oi = 1; }", "flat.sl");
//     if (!r.ok()) { std::fputs(r.text.c_str(), stderr); return 1; }
//     r.shader.set_param("c", {0.25f, 0.5f, 0.75f});
//     std::vector<float> s(1000), t(1000);          // one float per point
//     mortar::Batch batch;
//     batch.size = 1000;
//     batch.set("s", s.data()).set("t", t.data());
//     mortar::BatchResult out;
//     std::string error;
//     if (!sys.run(r.shader, batch, out, &error)) ...
//     const std::vector<float>& ci = *out.find("Ci");   // 3 floats per point
//
// Nothing here exposes the compiler's or the VM's types, or OpenImageIO: writing image files is
// the separate Mortar::mortar_image library (mortar/image.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

// The library is built with hidden symbols; these are the ones it exports.
#define MORTAR_API __attribute__((visibility("default")))

namespace mortar {

/// The library's version, "MAJOR.MINOR.PATCH" (the same as the tools' --version).
MORTAR_API const char* version();

/// How many points the VM shades in one go. Batches of any length are cut into chunks of at most
/// this many points; nothing about the result depends on it except derivatives (see Batch).
MORTAR_API int chunk_size();

// ---- Compiling ---------------------------------------------------------------------------------

enum class MessageSeverity { Note, Warning, Error };

/// One compiler message as data. Locations follow macro expansions back to the line the user
/// wrote; the notes that belong to an error ("'h' declared here", "expanded from macro 'M'")
/// follow it as separate messages of severity Note.
struct CompileMessage {
    MessageSeverity severity = MessageSeverity::Error;
    std::string file;  // as given to compile_file, or the name given to compile_string
    int line = 0;      // 1-based; 0 when the message belongs to no position (a missing file)
    int column = 0;    // 1-based, in bytes
    std::string message;
};

enum class ShaderType { Surface, Displacement, Light, Volume, Imager };
enum class ParamType { Float, Color, Point, Vector, Normal, Matrix, String };

/// "surface", "light", ... and "float", "color", ... as RSL spells them.
MORTAR_API const char* shader_type_name(ShaderType type);
MORTAR_API const char* param_type_name(ParamType type);

/// One shader parameter as declared.
struct ParamInfo {
    std::string name;
    ParamType type = ParamType::Float;
    int array_length = 1;  // elements; 1 for a plain (non-array) parameter
    bool varying = false;  // declared (or inferred) varying rather than uniform
    bool output = false;
    /// The default, components() * array_length floats (empty for a string). A default that is an
    /// expression is evaluated once, at a point whose globals are all zero.
    std::vector<float> default_value;
    std::string default_string;  // for a string parameter

    /// Floats per element: 1 (float), 3 (colour, point, vector, normal), 16 (matrix), 0 (string).
    MORTAR_API int components() const;
};

/// A compiled shader and the parameter values this copy of it carries. Copies are cheap (the
/// bytecode is shared) and independent: setting a parameter on one leaves the others alone, so
/// one compiled shader can serve as many instances as the host wants. An empty Shader (the result
/// of a failed compile) is not valid().
class Shader {
public:
    MORTAR_API Shader();
    MORTAR_API ~Shader();
    MORTAR_API Shader(const Shader&);
    MORTAR_API Shader& operator=(const Shader&);
    MORTAR_API Shader(Shader&&) noexcept;
    MORTAR_API Shader& operator=(Shader&&) noexcept;

    MORTAR_API bool valid() const;
    explicit operator bool() const { return valid(); }

    /// The name after the shader keyword (`surface brick(...)` is "brick"), and its type.
    MORTAR_API std::string name() const;
    MORTAR_API ShaderType type() const;

    MORTAR_API const std::vector<ParamInfo>& params() const;
    /// The parameter called `name`, or null.
    MORTAR_API const ParamInfo* find_param(std::string_view name) const;

    /// Sets a numeric parameter: components() * array_length values, element by element (a
    /// colour is r g b; a matrix is its 16 entries row by row). A colour, point, vector or normal
    /// also takes one value for all three components. Points, vectors and normals are in the
    /// shader's space (the object's, when rendering; for run() every space is the same). False,
    /// with `error`, for an unknown name, a string parameter or a wrong count.
    MORTAR_API bool set_param(std::string_view name, const std::vector<float>& values, std::string* error = nullptr);
    MORTAR_API bool set_param(std::string_view name, float value, std::string* error = nullptr);
    MORTAR_API bool set_param_string(std::string_view name, std::string value, std::string* error = nullptr);
    /// Forgets every value set: the defaults apply again.
    MORTAR_API void clear_params();

    /// The compiled shader in Mortar's .slo format (what slc writes; compile_file reads it back).
    MORTAR_API std::vector<uint8_t> bytecode() const;

    struct Impl;

private:
    friend class ShadingSystem;
    std::unique_ptr<Impl> m_impl;
};

struct CompileResult {
    Shader shader;  // valid() only if the compile succeeded
    std::vector<CompileMessage> messages;
    /// The same messages in clang's layout (file:line:col, the source line and a caret), as slc
    /// prints them; empty when there were none.
    std::string text;
    bool ok() const { return shader.valid(); }
};

// ---- Running over a batch of points ------------------------------------------------------------

/// One array of values the host supplies: a global variable ("P", "N", "s", ...) or a varying
/// parameter of the shader, components floats per point (1 for a float, 3 for a triple), point
/// after point. The host keeps the array alive until run() returns.
struct BatchInput {
    std::string name;
    const float* data = nullptr;
};

/// Points to shade, as many as the host likes. Globals that are not given take these values:
/// Cs = Os = (1,1,1), ncomps = 3, alpha = 1, everything else 0 (so N and I are zero: give them
/// when the shader lights or faces anything). Uniform globals (E, time, dtime, ncomps) take the
/// first point's value.
///
/// Derivatives (Du, Dv, Deriv, area, calculatenormal) difference a point with its neighbours in
/// the grid layout. With row_length = 0 the batch is one long row, cut every chunk_size() points;
/// with row_length = W it is rows of W points (size must then be a multiple of W), and each chunk
/// holds whole rows, so differences across rows (Dv) work too.
struct Batch {
    size_t size = 0;
    int row_length = 0;
    std::vector<BatchInput> inputs;
    /// What to read back after shading: globals (Ci, Oi, P, N, ...) and parameters (output or
    /// not). Uniform values are repeated at every point; a global the shader never uses comes
    /// back as it went in.
    std::vector<std::string> outputs = {"Ci", "Oi"};

    Batch& set(std::string name, const float* data) {
        inputs.push_back(BatchInput{std::move(name), data});
        return *this;
    }
};

struct BatchResult {
    /// One entry per Batch::outputs name, in that order: components floats per point, point after
    /// point.
    std::vector<std::pair<std::string, std::vector<float>>> values;
    std::string printed;                // what the shader's printf wrote, chunk by chunk, lane by lane
    std::vector<std::string> warnings;  // the shader's (e.g. a texture it cannot read), each once
    uint64_t instructions = 0;          // VM dispatches, summed over the chunks

    /// The values read back for `name`, or null if it was not asked for.
    MORTAR_API const std::vector<float>* find(std::string_view name) const;
};

// ---- Rendering ---------------------------------------------------------------------------------

enum class Object { Sphere, Plane };

/// The scene of slrender: one object at the origin (a unit sphere, or the square [-1,1]^2 facing
/// the camera), a perspective camera and RSL light shaders.
struct RenderSettings {
    int width = 256, height = 256;  // 1 to 16384 each
    int samples = 1;                // per pixel, stratified and jittered (1 to 4096)
    Object object = Object::Sphere;
    int threads = 1;                // the image is the same, bit for bit, for any count (1 to 256)
    uint32_t seed = 1;              // the jitter's and random()'s
    float camera[3] = {0.0f, 0.0f, -4.7f};  // world space
    float look_at[3] = {0.0f, 0.0f, 0.0f};
    float fov = 30.0f;              // degrees, across the shorter side
    float background[3] = {0.08f, 0.08f, 0.1f};  // linear
    /// Light shaders with their parameters (points in world space). With none and
    /// default_lights set, slrender's rig lights the scene: an ambient light of 0.2 and a distant
    /// light from (-1, 1.5, -2) toward the origin.
    std::vector<Shader> lights;
    bool default_lights = true;
};

/// A linear RGB image, rows top to bottom, three floats per pixel.
struct Image {
    int width = 0, height = 0;
    std::vector<float> rgb;
    const float* pixel(int x, int y) const { return &rgb[(static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 3]; }
};

// ---- The shading system ------------------------------------------------------------------------

/// Compiles shaders and runs them. Compile settings (include folders, macros) belong to the
/// system; parameter values belong to each Shader. The const members may be called from several
/// threads at once (each call makes its own VMs); the setters may not run alongside them.
class ShadingSystem {
public:
    MORTAR_API ShadingSystem();
    MORTAR_API ~ShadingSystem();
    ShadingSystem(const ShadingSystem&) = delete;
    ShadingSystem& operator=(const ShadingSystem&) = delete;
    MORTAR_API ShadingSystem(ShadingSystem&&) noexcept;
    MORTAR_API ShadingSystem& operator=(ShadingSystem&&) noexcept;

    /// A folder searched for #include "..." after the including file's own (slc's -I).
    MORTAR_API void add_include_dir(std::string dir);
    /// A macro defined before every compile (slc's -D NAME=VALUE).
    MORTAR_API void define(std::string name, std::string value = "1");
    /// Instructions one chunk may execute before a run stops with an error (default 50 million),
    /// so a runaway shader cannot hang the host.
    MORTAR_API void set_instruction_budget(uint64_t budget);
    /// Compile each shader's bandlimited version from here on (slc's --bandlimit): every nonlinear
    /// operation on a varying value becomes its average over the sample's footprint (a gaussian of
    /// the footprint's variance). Source only: compile_file of a .slo then fails.
    MORTAR_API void set_bandlimit(bool on);

    /// Compiles the .sl file at `path`, or loads and verifies a .slo file (by its extension).
    MORTAR_API CompileResult compile_file(const std::string& path) const;
    /// Compiles source held in memory; `name` is the file name that messages show and the
    /// folder #include looks in first.
    MORTAR_API CompileResult compile_string(std::string_view source, const std::string& name = "<string>.sl") const;
    /// One of the shaders that ship with Mortar, by name ("brick", "plastic", "distantlight",
    /// ...), compiled from the copy built into the library. Their sources are also installed in
    /// share/mortar/shaders.
    MORTAR_API CompileResult compile_shipped(const std::string& name) const;
    MORTAR_API static std::vector<std::string> shipped_shaders();

    /// Runs `shader` over every point of `batch` and reads back batch.outputs. No lights are
    /// present (illuminance loops do not run; diffuse() and friends give black). False, with
    /// `error`, for an invalid shader, an unknown input or output name, or a run-time error
    /// (which names the shader and its source line).
    MORTAR_API bool run(const Shader& shader, const Batch& batch, BatchResult& out, std::string* error = nullptr) const;

    /// Renders a surface shader into `out`. False, with `error`, for settings out of range, a
    /// shader of the wrong kind, or a run-time error.
    MORTAR_API bool render(const Shader& surface, const RenderSettings& settings, Image& out,
                           std::string* error = nullptr) const;

    struct Impl;

private:
    std::unique_ptr<Impl> m_impl;
};

}  // namespace mortar
