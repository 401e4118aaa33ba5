// Shadow maps: rendering a depth map from a light's camera (PRMan's conventions), the render's
// cache of maps read through the texture source, and percentage-closer filtering.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

#include "runtime/render/render.h"
#include "runtime/rsl_math.h"
#include "runtime/vm.h"

namespace mortar::render {

/// shadow()'s bias when the shader gives none: a depth difference, in world units, below which a
/// surface does not shadow itself: a tenth of the sphere's radius, which keeps a 256-texel map of
/// the sphere from shadowing its own lit side where it slopes away from the light.
inline constexpr float kDefaultShadowBias = 0.1f;
/// The depth a texel holds where the light sees nothing.
inline constexpr float kNoDepth = 1e30f;

/// The camera a shadow map is rendered from: at `from` looking at `to` (world space), with the
/// world's y as up (z when looking straight along y). Perspective over `fov` degrees across the
/// map, or with ortho_half > 0 orthographic over [-ortho_half, ortho_half] in x and y.
struct ShadowCamera {
    rsl::Vec3 from{0.0f, 0.0f, 0.0f}, to{0.0f, 0.0f, 1.0f};
    float fov = 90.0f;
    float ortho_half = 0.0f;
};

/// Reads slrender --shadowmap's camera: "from=X,Y,Z,to=X,Y,Z" with "fov=DEGREES" (default 90),
/// "coneangle=RADIANS" (a spotlight's half-angle: fov is twice it) or "ortho=HALF" (orthographic,
/// HALF units each side of the axis, for a distant light). A leading "SHADER:" (a --light spec's)
/// is allowed and ignored. False with `error` naming the bad part.
bool parse_shadow_camera(std::string_view spec, ShadowCamera& out, std::string& error);

/// The camera's world-to-camera matrix and its world-to-screen matrix, with the screen [-1, 1]
/// across both sides of the map (the clipping planes at 0.1 and 1000 give screen z).
void shadow_camera_matrices(const ShadowCamera& cam, int width, int height, rsl::Mat4& world_to_camera,
                            rsl::Mat4& world_to_screen);

/// Renders the depth map of `object`'s scene from `cam`: each texel the camera-space z of the
/// nearest surface along the ray through its centre, kNoDepth where there is none.
bool render_depth_map(Object object, const ShadowCamera& cam, int width, int height, DepthMap& out, std::string& error);

/// A map ready for lookups: its depths and its matrices.
struct LoadedShadowMap {
    DepthMap map;
    rsl::Mat4 world_to_camera{1.0f}, world_to_screen{1.0f};
};

/// Makes a LoadedShadowMap of a DepthMap (checks its size); false with `error` if it is unusable.
bool load_shadow_map(DepthMap map, LoadedShadowMap& out, std::string& error);

/// Percentage-closer filtering (Reeves, Salesin and Cook 1987, as RI 3.2's shadow() describes it):
/// the footprint of P (world space, its change dPdx, dPdy to the next pixel and row) projected
/// into the map, widened by "width" and "blur", sampled on a stratified jittered grid of about
/// "samples" points; the result is the fraction of samples whose texel is nearer the light than
/// P's depth less the bias. Points outside the map or behind the light are lit (0).
float filter_shadow(const LoadedShadowMap& m, const rsl::Vec3& P, const rsl::Vec3& dPdx, const rsl::Vec3& dPdy,
                    const ShadowOptions& o);

/// The shadow maps one render reads, each read once through `files` (TextureSource::depth_map)
/// and kept; a map that cannot be read is remembered with its reason. Thread-safe.
class ShadowMaps {
public:
    explicit ShadowMaps(const TextureSource* files) : m_files(files) {}
    /// The map, or null with `error`.
    const LoadedShadowMap* get(std::string_view name, std::string& error);

private:
    const TextureSource* m_files;
    std::mutex m_mutex;
    std::map<std::string, std::unique_ptr<LoadedShadowMap>, std::less<>> m_maps;
    std::map<std::string, std::string, std::less<>> m_failed;
};

}  // namespace mortar::render
