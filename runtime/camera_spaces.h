// RenderMan's camera-derived coordinate systems, "screen", "NDC" and "raster", as matrices to and
// from camera space, built once per render (or per slrun grid) and looked up by name.
#pragma once

#include <string_view>

#include "runtime/rsl_math.h"

namespace mortar {

/// The spaces a camera defines beyond "camera" itself (RI 3.2 section 4.1.1 and the Camera
/// section): screen is camera space after the projection, with the screen window spanning
/// [-a, a] x [-1, 1] for an image a times as wide as it is high ([-1, 1] x [-1/a, 1/a] for a tall
/// one); NDC runs from (0, 0) at the frame's top left to (1, 1) at its bottom right; raster is
/// NDC times the frame's size in pixels, so a pixel's centre is at (x + 0.5, y + 0.5). Every
/// space keeps screen's z. Matrices are RSL's (row vectors, p' = p * M).
class CameraSpaces {
public:
    /// A perspective camera looking down +z of camera space, `fov_degrees` across the frame's
    /// shorter side. Screen z is 0 at the near clipping plane and 1 at the far one.
    static CameraSpaces perspective(int width, int height, float fov_degrees, float near_plane, float far_plane);
    /// slrun's grid, which has no camera: the grid is the frame seen straight on, so NDC is P
    /// itself (u, v across the grid), raster is P times the grid's size and screen maps NDC onto
    /// the screen window (y up).
    static CameraSpaces grid(int width, int height);

    /// The matrix taking points of space `name` ("screen", "NDC" or "raster") to camera space;
    /// false for any other name.
    bool camera_from(std::string_view name, rsl::Mat4& out) const;
    const rsl::Mat4& screen_from_camera() const { return m_screen_from_camera; }
    const rsl::Mat4& raster_from_camera() const { return m_raster_from_camera; }

private:
    void finish(int width, int height, float aspect);
    rsl::Mat4 m_screen_from_camera{1.0f}, m_raster_from_camera{1.0f};
    rsl::Mat4 m_camera_from_screen{1.0f}, m_camera_from_ndc{1.0f}, m_camera_from_raster{1.0f};
};

}  // namespace mortar
