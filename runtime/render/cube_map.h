// Cube-map environments: six square faces in the RenderMan / OpenGL orientation, mip-mapped and
// sampled by direction with a filter footprint (OpenImageIO's environment() reads only lat-long).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "runtime/vm.h"

namespace mortar::render {

/// The faces in RenderMan's and OpenGL's order: +x, -x, +y, -y, +z, -z.
constexpr int kCubeFaces = 6;
/// What replaces "%s" in a six-file pattern, face by face ("sky_%s.png": sky_px.png, ...).
constexpr const char* kCubeFaceSuffix[kCubeFaces] = {"px", "nx", "py", "ny", "pz", "nz"};

/// How a single image holds the six faces: none (a lat-long map), a horizontal cross four faces
/// wide and three high, or a vertical cross three wide and four high.
enum class CrossLayout { None, Horizontal, Vertical };

/// The layout of a width x height image, by its aspect ratio. An image within 1% of 4:3 or 3:4
/// whose sides are not exactly 4n x 3n (or 3n x 4n) is malformed: None, with `error` set.
CrossLayout cross_layout(int width, int height, std::string& error);

/// Cuts the six faces (each n x n texels, `channels` interleaved, row 0 at the top) out of a cross
/// image in `layout`, in kCubeFaceSuffix order. The vertical cross keeps -z below -y turned by
/// 180 degrees, so that its edges meet the faces they touch.
std::array<std::vector<float>, kCubeFaces> split_cross(CrossLayout layout, const float* pixels, int width, int height,
                                                       int channels);

class CubeMap {
public:
    /// Six faces of size x size texels with `channels` interleaved (row 0 at the top), in
    /// kCubeFaceSuffix order; builds their mip levels (2x2 box averages down to one texel).
    CubeMap(std::array<std::vector<float>, kCubeFaces> faces, int size, int channels);

    int size() const { return m_size; }
    int channels() const { return m_channels; }

    /// The filtered value of `channels` channels (from o.first_channel) seen in direction at.R,
    /// with the footprint at.dRdx, at.dRdy scaled by o.swidth, o.twidth and widened by o.blur.
    /// Channels the map lacks, and every channel for a zero or non-finite direction, get o.fill.
    void lookup(const TextureOptions& o, int channels, const TextureLookup& at, float* out) const;

    /// The face direction d points into and its coordinates there, u and v in [-1, 1] (u to the
    /// right, v down the face image). Ties go to x, then y.
    static int project(const float d[3], float& u, float& v);
    /// The direction (not normalised) through point (u, v) of the plane of `face`.
    static void direction(int face, float u, float v, float d[3]);

private:
    struct Level {
        int size = 0;
        std::vector<float> texels;  // size * size * channels
    };
    const float* texel(int face, int level, int i, int j) const;
    void bilinear(int face, float u, float v, int level, float weight, float* acc) const;

    int m_size = 0, m_channels = 0;
    std::array<std::vector<Level>, kCubeFaces> m_levels;
};

}  // namespace mortar::render
