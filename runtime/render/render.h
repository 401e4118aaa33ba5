// The renderer: one analytic object (a plane or a sphere), a perspective camera and RSL lights,
// shaded in screen-space grids by the VM. Images leave through image_io.h (OpenImageIO).
#pragma once

#include <atomic>
#include <functional>
#include <cstddef>
#include <memory>
#include <new>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "runtime/bytecode.h"
#include "runtime/vm.h"

namespace mortar::render {

/// What the camera sees: the square [-1,1]^2 facing it, the unit sphere, or the sphere resting on
/// a ground square (8 units across, at y = -1) that shadows and occlusion fall on.
enum class Object { Plane, Sphere, SpherePlane };

/// Pixel reconstruction: a box over the pixel, or a gaussian (exp(-2 d^2), d in pixels, cut at
/// 1.5 pixels and lowered to zero there) over the samples around it.
enum class Filter { Box, Gaussian };

/// A shader with the parameter values the user gave it.
struct ShaderInstance {
    bc::Program program;
    std::vector<std::pair<std::string, std::vector<float>>> params;
    std::vector<std::pair<std::string, std::string>> string_params;
};

struct Camera {
    float position[3] = {0.0f, 0.0f, -4.7f};  // world space; the object sits at the origin
    float look_at[3] = {0.0f, 0.0f, 0.0f};
    float fov = 30.0f;                         // degrees, across the shorter image side
};

struct RenderOptions {
    int width = 512, height = 512;
    int spp = 1;                 // samples per pixel, stratified
    bool jitter = true;          // jitter within strata (never with one sample: it sits at the centre)
    /// Each sample weighted by how much of its cell the object covers (stages/coverage.h), shaded
    /// inside the covered part: outlines without stair steps at any sample count. Off: a sample
    /// counts as covered when its ray hits (what the goldens and the per-pixel tests assume).
    bool coverage = false;
    Filter filter = Filter::Box;
    /// Fill Image::alpha. Off (and no imager, which reads it), Image::alpha stays empty: image
    /// files carry the colour only, so a program that only writes a file needs none, and the
    /// image's memory, which the tiles touch first, is a quarter smaller.
    bool alpha = true;
    uint32_t seed = 1;
    int threads = 1;
    Object object = Object::Sphere;
    Camera camera;
    float background[3] = {0.08f, 0.08f, 0.1f};
    /// RenderMan's CropWindow: xmin, xmax, ymin, ymax in [0, 1] of the full frame. Pixels x with
    /// ceil(width * xmin) <= x < ceil(width * xmax) are rendered (likewise y), exactly as the full
    /// frame renders them, so crops that tile the frame assemble into it bit for bit.
    float crop[4] = {0.0f, 1.0f, 0.0f, 1.0f};
    uint64_t instruction_budget = 50'000'000;
    /// Texture and environment maps for texture() and environment() (image_io.h's
    /// make_texture_source() reads them with OpenImageIO); null: lookups give their fill value.
    const TextureSource* textures = nullptr;
    /// A skybox: an environment map (read through `textures`) drawn behind the object, indexed by
    /// world-space direction. Shaders see it as the map "raytrace" (environment("raytrace", R)
    /// and trace()): with one convex object, a reflected ray can only reach the sky. Empty: the
    /// background colour, which "raytrace" then returns.
    std::string environment;
    /// A displacement shader run on each grid before the surface: the P and N it leaves are what
    /// the surface and the lights see. Rays still hit the undisplaced object, so on this renderer
    /// displacement acts as bump mapping (the silhouette does not move).
    const ShaderInstance* displacement = nullptr;
    /// RenderMan's Atmosphere: a volume shader run after the surface on every hit, changing Ci and
    /// Oi along the eye ray (fog, depthcue); it may gather the lights with `illuminance`.
    const ShaderInstance* atmosphere = nullptr;
    /// RenderMan's Imager: an imager shader run on every pixel after filtering, with Ci and alpha
    /// writable (runtime/render/stages.h). With one, what lies behind the object is black and
    /// transparent (Ci = 0, alpha = 0 where nothing was hit): the background is the imager's job,
    /// so `background` is not drawn and `environment` may not be set.
    const ShaderInstance* imager = nullptr;
    /// Where shadow() reads its maps from (TextureSource::depth_map); null: `textures`.
    const TextureSource* shadow_maps = nullptr;
    /// The most memory the image may take (colour and AOVs, in bytes); 0: half the machine's.
    uint64_t max_image_bytes = 0;
    /// Where the shaders' printf output goes, grid by grid (null: standard output). At most
    /// print_limit bytes are passed on; the rest is counted in RenderStats::print_dropped.
    std::function<void(std::string_view)> print;
    uint64_t print_limit = 1 << 20;
    /// Trace the first NaN or infinity to the instruction that made it (RenderStats::first_nonfinite).
    /// Without it, non-finite samples are still counted and shaded black.
    bool check_nonfinite = false;
    /// The noise behind the shaders' noise(), snoise() and pnoise() (surface and lights).
    noise::Variant noise = noise::Variant::Gradient;
    /// Profile the surface shader per instruction (RenderStats::profile, merged over the threads).
    bool profile = false;
    /// Output varying parameters of the surface to write beside the colour, filtered like it.
    std::vector<std::string> aovs;
    /// Called after each finished tile with (tiles done, tiles in all), from worker threads.
    std::function<void(int, int)> progress;
    /// If set, the render stops once *cancel is true (each thread within one grid of it) and
    /// fails with the error "cancelled".
    const std::atomic<bool>* cancel = nullptr;
};

struct RenderStats {
    double shade_seconds = 0;
    uint64_t samples = 0;        // shaded (hit the object)
    uint64_t instructions = 0;   // VM dispatches of the surface shader, summed over grids
    uint64_t grids = 0;
    /// CPU time inside the surface shader (the VM's runs, or the native function), summed over
    /// the threads; the light shaders it triggers are not counted. Each grid is timed on the
    /// steady clock and each thread's sum scaled by its share of the CPU over the render (read on
    /// its CPU clock at its start and end); with RenderOptions::profile, on the CPU clock per grid.
    double surface_seconds = 0;
    /// The shaders' warnings (a texture that cannot be read: once per file and shader line).
    std::vector<std::string> warnings;
    /// printf output beyond RenderOptions::print_limit, in bytes, not passed on.
    uint64_t print_dropped = 0;
    /// CPU time inside the displacement shader, summed over the threads.
    double displacement_seconds = 0;
    /// CPU time inside the atmosphere (volume) and imager shaders, summed over the threads.
    double atmosphere_seconds = 0, imager_seconds = 0;
    /// Samples whose colour came out NaN or infinite (they are shaded black instead).
    uint64_t nonfinite_samples = 0;
    /// With RenderOptions::check_nonfinite: the first instruction that wrote a NaN or an infinity
    /// (pixel, shader, source line, operands); empty if none did.
    std::string first_nonfinite;
    /// With RenderOptions::profile: the surface shader's VMs' profiles, summed over the threads.
    VmProfile profile;
};

/// An allocator that leaves new floats uninitialised on resize (value-initialisation is kept for
/// resize(n, v) and assign): the renderer writes every pixel of its image, so zero-filling it first
/// only costs a pass over memory and its page faults in the calling thread.
/// Large blocks (from 2 MB) are aligned to 2 MB and offered to the kernel's transparent huge pages,
/// so that the tiles' first writes fault in a few large pages rather than thousands of small ones.
void* allocate_pixels(std::size_t bytes);
void free_pixels(void* p) noexcept;
template <class T>
struct UninitAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = UninitAllocator<U>;
    };
    UninitAllocator() noexcept = default;
    template <class U>
    UninitAllocator(const UninitAllocator<U>&) noexcept {}
    T* allocate(std::size_t n) {
        if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
        return static_cast<T*>(allocate_pixels(n * sizeof(T)));
    }
    void deallocate(T* p, std::size_t) noexcept { free_pixels(p); }
    template <class U>
    void construct(U* p) noexcept {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... A>
    void construct(U* p, A&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<A>(args)...);
    }
};
/// An image's channel values: a vector of floats whose resize(n) does not fill.
using Pixels = std::vector<float, UninitAllocator<float>>;

/// A linear RGB image, rows top to bottom: the pixels of a window at (x, y) of a full frame.
struct Image {
    int width = 0, height = 0;          // the window's
    int x = 0, y = 0;                   // its origin in the full frame
    int full_width = 0, full_height = 0;
    Pixels rgb;
    /// Coverage times opacity (the mean of Oi's components), filtered like the colour, one per
    /// pixel; after an imager, what it left in alpha. Image files carry the colour only. Empty
    /// when RenderOptions::alpha was off.
    Pixels alpha;
    /// Extra channels (RenderOptions::aovs): names ("coverage", or "N.x" "N.y" "N.z" for triples)
    /// and their values, aov_names.size() per pixel.
    std::vector<std::string> aov_names;
    Pixels aov;
};

/// One grid as a native C++ surface shader sees it: the globals in the VM's layout (varying,
/// component-major, kGridSize lanes), the lanes that run, and the grid's lights on demand.
struct NativeGrid {
    int n = 0;
    const uint8_t* mask = nullptr;
    const float *P = nullptr, *N = nullptr, *Ng = nullptr, *I = nullptr, *s = nullptr, *t = nullptr;
    float *Ci = nullptr, *Oi = nullptr;
    std::function<const std::vector<LightValues>&()> lights;
    // What derivatives need, as the VM's kernels see it: the grid's layout (lane = row * width +
    // column, n = width * height), u and v (what Du and Dv differentiate against), du and dv (the
    // parametric step to the neighbouring pixel), and the services that answer for coordinate
    // systems, u's wrapping at the sphere's seam and the noise variant.
    int width = 0, height = 0;
    const float *u = nullptr, *v = nullptr, *du = nullptr, *dv = nullptr;
    ShadingServices* services = nullptr;
};
/// A native C++ surface shader: its function over a grid, and the globals it reads, by their RSL
/// names (of P, N, Ng, I, s, t, u, v, du and dv). The renderer binds those alone (the others are
/// null in its NativeGrid; Ci and Oi are always there) and works out what they need, as it does
/// for a VM's globals, so that the two do the same work around the shading. Empty: all of them.
struct NativeSurface {
    std::function<void(NativeGrid&)> shade;
    std::vector<std::string> reads;
    explicit operator bool() const noexcept { return static_cast<bool>(shade); }
};

/// Renders with a native surface shader instead of the VM, everything else the same: the
/// benchmarks' yardstick.
bool render_native(const NativeSurface& surface, const std::vector<ShaderInstance>& lights, const RenderOptions& options,
                   Image& out, RenderStats& stats, std::string& error);

/// Renders `surface` lit by `lights`. Deterministic: the same image, bit for bit, for any thread
/// count. False with `error` on a shader run error.
bool render(const ShaderInstance& surface, const std::vector<ShaderInstance>& lights, const RenderOptions& options,
            Image& out, RenderStats& stats, std::string& error);

}  // namespace mortar::render
