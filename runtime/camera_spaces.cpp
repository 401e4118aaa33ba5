// The screen, NDC and raster matrices of runtime/camera_spaces.h.
#include "runtime/camera_spaces.h"

#include <cmath>

namespace mortar {

using rsl::Mat4;

CameraSpaces CameraSpaces::perspective(int width, int height, float fov_degrees, float near_plane, float far_plane) {
    CameraSpaces c;
    // x_s = x / (z tan(fov/2)), y_s likewise; z_s = f (z - n) / (z (f - n)); the divide by z is
    // the fourth column (w = z).
    const float t = std::tan(fov_degrees * 0.5f * 3.14159265358979f / 180.0f);
    const float range = far_plane - near_plane;
    Mat4 m(0.0f);
    m[0][0] = 1.0f / t;
    m[1][1] = 1.0f / t;
    m[2][2] = far_plane / range;
    m[2][3] = 1.0f;
    m[3][2] = -far_plane * near_plane / range;
    c.m_screen_from_camera = m;
    c.finish(width, height, static_cast<float>(width) / static_cast<float>(height));
    return c;
}

CameraSpaces CameraSpaces::grid(int width, int height) {
    CameraSpaces c;
    const float aspect = static_cast<float>(width) / static_cast<float>(height);
    const float half_w = aspect >= 1 ? aspect : 1.0f, half_h = aspect >= 1 ? 1.0f : 1.0f / aspect;
    // Camera space is NDC here: x_s = (2 x - 1) half_w, y_s = (1 - 2 y) half_h.
    Mat4 m(1.0f);
    m[0][0] = 2 * half_w;
    m[1][1] = -2 * half_h;
    m[3][0] = -half_w;
    m[3][1] = half_h;
    c.m_screen_from_camera = m;
    c.finish(width, height, aspect);
    return c;
}

void CameraSpaces::finish(int width, int height, float aspect) {
    // The screen window (RI's default for the frame's aspect ratio) onto [0, 1]^2, y down.
    const float half_w = aspect >= 1 ? aspect : 1.0f, half_h = aspect >= 1 ? 1.0f : 1.0f / aspect;
    Mat4 ndc_from_screen(1.0f);
    ndc_from_screen[0][0] = 1.0f / (2 * half_w);
    ndc_from_screen[1][1] = -1.0f / (2 * half_h);
    ndc_from_screen[3][0] = 0.5f;
    ndc_from_screen[3][1] = 0.5f;
    Mat4 raster_from_ndc(1.0f);
    raster_from_ndc[0][0] = static_cast<float>(width);
    raster_from_ndc[1][1] = static_cast<float>(height);
    const Mat4 ndc_from_camera = rsl::mul(m_screen_from_camera, ndc_from_screen);
    m_raster_from_camera = rsl::mul(ndc_from_camera, raster_from_ndc);
    m_camera_from_screen = rsl::inverse(m_screen_from_camera);
    m_camera_from_ndc = rsl::inverse(ndc_from_camera);
    m_camera_from_raster = rsl::inverse(m_raster_from_camera);
}

bool CameraSpaces::camera_from(std::string_view name, Mat4& out) const {
    if (name == "screen") out = m_camera_from_screen;
    else if (name == "NDC") out = m_camera_from_ndc;
    else if (name == "raster") out = m_camera_from_raster;
    else return false;
    return true;
}

}  // namespace mortar
