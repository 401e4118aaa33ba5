// The batched VM: runs a verified program over a grid of shading points, one instruction at a
// time for the whole grid, under an execution mask.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/bytecode.h"
#include "runtime/noise.h"
#include "runtime/profile.h"

namespace mortar {

class Vm;

/// The most points one grid holds. Registers are sized for it.
constexpr int kGridSize = 256;
static_assert(kGridSize <= static_cast<int>(bc::Limits::kLanes), "the verifier bounds VM memory for kLanes points");

/// How texture() and environment() filter (their "name", value options).
struct TextureOptions {
    int first_channel = 0;
    float blur = 0, swidth = 1, twidth = 1;  // blur in s, t units; widths multiply the footprint
    float fill = 0;                          // the value of channels the file lacks (and of a failed lookup)
    std::string_view filter;                 // "box", "gaussian", ... ("" : the host's default)
};

/// One point of a lookup: the coordinates and their change across one pixel (x) and one row (y).
struct TextureLookup {
    float s = 0, t = 0, dsdx = 0, dtdx = 0, dsdy = 0, dtdy = 0;  // texture()
    float R[3] = {}, dRdx[3] = {}, dRdy[3] = {};                  // environment(): a direction
};

/// One answer of textureinfo(): numbers of `kind` (a matrix is 16 floats in RSL order; an array
/// holds several values one after another), or text for kind String.
struct TextureInfo {
    bc::RegKind kind = bc::RegKind::Float;
    std::vector<float> numbers;
    std::string text;
};

/// A shadow map (PRMan's convention): a depth per texel, the camera-space z of the nearest surface
/// seen from the light (rows top to bottom), and the light's world-to-camera and world-to-screen
/// matrices (16 floats each in RSL order, points as row vectors), as the file's "worldtocamera"
/// and "worldtoscreen" metadata hold them.
struct DepthMap {
    int width = 0, height = 0;
    std::vector<float> z;
    float world_to_camera[16] = {};
    float world_to_screen[16] = {};
};

/// Reads texture and environment maps for the VM (the renderer's is OpenImageIO's texture system;
/// the VM itself links no image library).
class TextureSource {
public:
    virtual ~TextureSource() = default;
    /// `channels` (1 or 3) values per point into out (point-major), for the n points; false, with
    /// `error`, if the file cannot be read (out is then left to the caller).
    virtual bool texture(std::string_view file, const TextureOptions& o, int channels, int n, const TextureLookup* at,
                         float* out, std::string& error) const = 0;
    virtual bool environment(std::string_view file, const TextureOptions& o, int channels, int n, const TextureLookup* at,
                             float* out, std::string& error) const = 0;
    /// The whole shadow map `file`, for shadow(); false, with `error`, if it cannot be read or is
    /// not a single-channel map with both matrices.
    virtual bool depth_map(std::string_view file, DepthMap& out, std::string& error) const {
        (void)file;
        (void)out;
        error = "this host reads no shadow maps";
        return false;
    }
    /// textureinfo(): what the map `file` says about `name` ("resolution", "type", "channels",
    /// "viewingmatrix", "projectionmatrix"); false if the file cannot be read or does not say.
    virtual bool info(std::string_view file, std::string_view name, TextureInfo& out) const {
        (void)file;
        (void)name;
        (void)out;
        return false;
    }
};

/// shadow()'s options ("blur", "samples", "bias", "width"/"swidth"/"twidth"). `bias` is NaN when
/// the shader gave none (the host's default then applies).
struct ShadowOptions {
    float blur = 0, swidth = 1, twidth = 1;
    float samples = 16;
    float bias = __builtin_nanf("");
};

/// One point of a shadow() query, in "current" space: the point, its change to the next pixel and
/// the next row (the filter's footprint), and for "raytrace" where the light is: a position, or
/// with `light_at_infinity` the direction toward it.
struct ShadowLookup {
    float P[3] = {}, dPdx[3] = {}, dPdy[3] = {};
    float light[3] = {};
    bool light_at_infinity = false;
    bool has_light = false;  // false: the call is not inside a light's illuminate or solar
};

/// occlusion()'s and indirectdiffuse()'s options.
struct OcclusionOptions {
    int samples = 16;
    float maxdist = __builtin_inff();
    float coneangle = 1.57079633f;  // the hemisphere
};

/// What the VM asks of its host (the renderer, or a test's grid runner): coordinate systems,
/// lights and the like. The default answers suit a bare grid: every space is "current", no lights.
/// One light's contribution at every point of the grid being shaded, component-major like the
/// VM's varying triples (x lanes, then y, then z).
struct LightValues {
    const float* L = nullptr;   // from the surface point toward the light; zero (or null) for an ambient light
    const float* Cl = nullptr;  // null: black
    std::string_view category;  // the light's __category: comma-separated names, or empty
    const Vm* shader = nullptr;  // the light shader that computed it, for lightsource()
};

/// A value a shader can ask for by name (a parameter of another shader, an attribute, an option):
/// RegKind components times `length` floats, once or (varying) per lane, component-major; or text.
struct NamedValue {
    bc::RegKind kind = bc::RegKind::Float;
    uint32_t length = 1;
    bool varying = false;
    const float* data = nullptr;
    const std::string* text = nullptr;  // kind String
};

/// Whether a light of `light_category` (comma-separated names) takes part in an illuminance loop
/// asking for `wanted`: empty asks for every light, "name" for the lights with that name among
/// theirs, "-name" for the lights without it (RI 3.2 13.3).
bool light_in_category(std::string_view light_category, std::string_view wanted);

/// The footprint of each lane's sample on the surface: how u and v change across the part of
/// the image the sample stands for (its cell: its pixel divided among the pixel's strata), along
/// the image's x axis (ux, vx) and its y axis (uy, vy); and where the cell's centre lies from the
/// sample, in those two steps (cx, cy in [-0.5, 0.5]: a jittered sample is off its cell's centre;
/// null: at the sample). Arrays of kGridSize lanes.
struct Footprint {
    const float *ux = nullptr, *vx = nullptr, *uy = nullptr, *vy = nullptr;
    const float *cx = nullptr, *cy = nullptr;
};

class ShadingServices {
public:
    virtual ~ShadingServices() = default;
    /// The matrix taking points from space `from` to "current" (RSL convention, row vectors, 16
    /// floats in RSL order); false if the space is unknown.
    virtual bool space_to_current(std::string_view from, float out[16]);
    /// The lights at the points of the grid being shaded. The VM asks at most once per run, the
    /// first time the shader needs light, so unlit shaders never run light shaders.
    virtual const std::vector<LightValues>& lights();
    /// True when u is periodic (a sphere's seam, where u steps from 1 back to 0): derivatives then
    /// take a difference near +-1 in u as the small step it is.
    virtual bool u_wraps() const { return false; }
    /// The noise behind noise(), snoise() and pnoise(), fixed when the VM prepares the program.
    virtual noise::Variant noise_variant() const { return noise::Variant::Gradient; }
    /// The surface shader of the point being lit, for a light shader's surface(); null if none.
    virtual const Vm* surface_shader() const { return nullptr; }
    /// The displacement shader that ran on this grid before the surface, for displacement()
    /// message passing (its output parameters); null if none did.
    virtual const Vm* displacement_shader() const { return nullptr; }
    /// attribute(name) (kind "attribute") or option(name) (kind "option"); false if unknown.
    virtual bool info(std::string_view kind, std::string_view name, NamedValue& out) const {
        (void)kind;
        (void)name;
        (void)out;
        return false;
    }
    /// The samples' footprints (the renderer's), from which filterwidth, area and filterstep
    /// take their widths; null: those use |Du(x) du| + |Dv(x) dv| and the grid's du and dv.
    virtual const Footprint* footprint() const { return nullptr; }
    /// Texture and environment maps; null: none can be read (lookups give their fill value).
    virtual const TextureSource* textures() const { return nullptr; }
    /// shadow(name, P, ...): for each of the n points the fraction of the light blocked (0 lit, 1 in
    /// shadow) into out. `name` is a shadow map's file or "raytrace" (a ray against the scene).
    /// False, with `error`, if the map cannot be read (the VM then warns once and gives 0).
    /// The default host has no scene and no maps: "raytrace" is never blocked, files cannot be read.
    virtual bool shadow(std::string_view name, const ShadowOptions& o, int n, const ShadowLookup* at, float* out,
                        std::string& error);
    /// occlusion() and indirectdiffuse() at n points (P, N point-major, current space, N unit):
    /// the cosine-weighted fraction of the cone around N that the scene hides, into `occlusion`,
    /// and, if `indirect` is not null, the light arriving from the rest (3 floats per point). The
    /// default host has no scene: nothing is hidden and nothing arrives.
    virtual void occlusion(const OcclusionOptions& o, int n, const float* P, const float* N, float* occlusion,
                           float* indirect);
    /// The clipping planes' distances along the camera's view, for depth(); defaults 0.1 and 1000.
    virtual void clipping(float& near, float& far) const {
        near = 0.1f;
        far = 1000.0f;
    }
};

class Vm {
public:
    /// Prepares a verified program. Fails (with `error`) only if the program calls a builtin that
    /// this runtime does not implement.
    static std::unique_ptr<Vm> create(const bc::Program& program, std::string& error,
                                      ShadingServices* services = nullptr);
    ~Vm();

    const bc::Program& program() const;

    /// The storage of global `name` ("P", "Ci", ...), or null if the shader does not use it.
    /// Varying: components * kGridSize floats, component-major (x lanes, then y, then z). Uniform:
    /// components floats.
    float* global(std::string_view name);
    bool global_is_varying(std::string_view name) const;
    /// True when every path through the shader writes global `name` at every running lane before
    /// anything reads it (worked out once, when the program is prepared): the value a host puts
    /// there before a run is never seen, so the host need not fill it (`Ci = ...; Oi = 1;`).
    bool global_overwritten(std::string_view name) const;

    /// Sets a parameter (its default code is then skipped). `values` holds components * length
    /// floats, once (uniform, or a varying parameter with the same value at every lane) or per
    /// lane in the layout above (varying). False if unknown or the count is wrong.
    bool set_param(std::string_view name, const float* values, size_t count);
    bool set_param_string(std::string_view name, const std::string& value);
    void clear_params();
    /// A parameter's storage after a run (output parameters), or null.
    const float* param(std::string_view name) const;
    /// A string parameter's value (its default, or what set_param_string gave), or null.
    const std::string* param_string(std::string_view name) const;
    /// Any parameter, with its type and layout, as another shader's message passing reads it.
    bool param_value(std::string_view name, NamedValue& out) const;

    /// Runs one grid of width*height points (at most kGridSize), lanes in row order. `active`, if
    /// given, says which lanes run (0 or 1 each). `seed` feeds random(). False on a runtime error
    /// (`error` names the shader and the source line), such as an exhausted instruction budget.
    bool run(int width, int height, std::string& error, const uint8_t* active = nullptr, uint32_t seed = 0);

    /// Instructions one grid may execute before the run stops (default 50 million).
    void set_instruction_budget(uint64_t budget);
    /// Instructions the last run executed (dispatches, not per lane).
    uint64_t executed() const;

    /// The first instruction that wrote a NaN or an infinity into a running lane, when checking
    /// is on: where, and the operands' values at that lane.
    struct NonFinite {
        uint32_t pc = 0;
        int lane = 0;
        std::string where;         // "file:line" of the instruction's source, or empty
        std::string instruction;   // the opcode (or builtin) and its operands
        std::string values;        // each operand at that lane: "name = value"
    };
    /// Checks every written register after each instruction (off by default: it costs a scan of
    /// the destination per instruction). The first finding is kept until clear_nonfinite().
    void set_check_nonfinite(bool on);
    const NonFinite* first_nonfinite() const;
    void clear_nonfinite();

    /// Counts each instruction's dispatches, active lanes and CPU time, per pc, over the runs
    /// that follow (off by default; off, the run loop has no profiling code at all). On, each
    /// run reads the time-stamp counter once per instruction and the thread's CPU time four
    /// times; time the thread spent descheduled, and the light shaders a lighting call runs,
    /// are left out. Switching it on clears the counts.
    void set_profiling(bool on);
    bool profiling() const;
    const VmProfile& profile() const;

    /// Warnings from the last runs (a texture that cannot be read, once per file and shader
    /// line), cleared by take_warnings.
    std::vector<std::string> take_warnings();

    /// What printf wrote during the last runs (cleared by take_output).
    std::string take_output();
    /// Whether take_output or take_warnings has anything to give: a host that passes them on grid
    /// by grid asks first, and a grid without printf or warnings pays for no string or vector.
    bool has_output() const;
    bool has_warnings() const;

    /// The storage of register `id` (tests and the disassembler's trace).
    float* reg_data(uint32_t id);
    /// The value of string register `id` (empty for other registers).
    std::string reg_string(uint32_t id) const;

    struct Impl;

private:
    explicit Vm(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> m_impl;
};

}  // namespace mortar
