// The atmosphere and imager stages, RenderMan's Atmosphere and Imager calls: a volume shader that
// changes Ci and Oi along each eye ray after the surface shader, and an imager shader run on every
// pixel of the filtered image.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "runtime/render/render.h"
#include "runtime/rsl_math.h"

namespace mortar::render {

/// Sets a stage VM's parameter values, as the renderer does for every shader (apply_params).
using ParamSetup = std::function<bool(Vm&, std::string&)>;

/// False (with `error`) unless `s` is null or a shader of `kind`; `what` names the option.
bool check_stage_kind(const ShaderInstance* s, bc::ShaderKind kind, const char* what, std::string& error);

/// One worker's atmosphere: a volume VM run on the hits of each grid after the surface. Its
/// globals are the surface point P, the eye ray I (camera to P; the eye E is camera space's
/// origin) and the surface's Ci and Oi; `illuminance` gathers the grid's lights, computed at P
/// once per grid and shared with the surface. "shader" space is the world's: an atmosphere is
/// declared in the world, not on the object.
class Atmosphere {
public:
    static std::unique_ptr<Atmosphere> create(const ShaderInstance& s, ShadingServices& surface,
                                              const ParamSetup& setup, std::string& error);
    ~Atmosphere();

    Vm& vm();
    /// Runs the volume shader on the lanes of `mask`. The caller has bound P, I and E (the same
    /// slots as the surface's); `ci` and `oi` are the surface's results (null: black, opaque).
    bool run(int width, int height, const uint8_t* mask, const float* ci, const float* oi, uint32_t seed,
             std::string& error);
    /// Ci and Oi after the run: the volume's, or `surface_*` when the shader has no such global.
    const float* ci(const float* surface_ci);
    const float* oi(const float* surface_oi);

private:
    struct Impl;
    explicit Atmosphere(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> m_impl;
};

/// What the imager stage needs from the renderer: per-thread services for its VMs (spaces and
/// maps; no lights), how to set its parameters, and the render's options (threads, budget,
/// printf limits, NaN checking).
struct ImagerContext {
    std::function<std::unique_ptr<ShadingServices>()> services;
    ParamSetup setup;
};

/// Runs `imager` on every pixel of `image` (a crop's pixels only), 16x16 pixels per grid: P is the
/// pixel centre in raster space (z = 0), Ci the filtered colour, alpha the filtered coverage and
/// Oi alpha in each component; Ci and alpha are written back. A pixel that comes out NaN or
/// infinite is made black and transparent and counted in stats.nonfinite_samples.
bool run_imager(const ShaderInstance& imager, const ImagerContext& context, const RenderOptions& options, Image& image,
                RenderStats& stats, std::string& error);

}  // namespace mortar::render
