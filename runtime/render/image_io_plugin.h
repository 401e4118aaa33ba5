// The interface between image_io and libmortar_oiio.so, the plugin that holds everything needing
// OpenImageIO (texture maps, image formats beyond PNG and OpenEXR). image_io opens it with dlopen
// the first time one of those is asked for, so a render that needs neither never loads OpenImageIO.
#pragma once

#include <cctype>
#include <cmath>
#include <filesystem>
#include <string>

#include "runtime/render/render.h"

namespace mortar::render {

/// The plugin's file name; image_io looks for it beside the program (or library) it is part of,
/// then in the library folder relative to a program's (../lib, as installed and in the build tree).
inline constexpr const char* kOiioPluginFile = "libmortar_oiio.so";
/// The plugin's one exported symbol, a function returning the OiioPlugin table.
inline constexpr const char* kOiioPluginEntry = "mortar_oiio_plugin";
/// Raised whenever the table or the types it passes change: a plugin from another build is refused.
inline constexpr int kOiioPluginVersion = 2;

/// What the plugin offers. The plugin is built with the same compiler and from the same headers
/// as the code that loads it (it is installed with it), so the table may pass C++ types.
struct OiioPlugin {
    int version = kOiioPluginVersion;
    /// OpenImageIO's texture system behind texture(), environment() and textureinfo(), with cube
    /// maps sampled by cube_map.cpp. Deleting it through TextureSource is fine (virtual destructor).
    TextureSource* (*make_texture_source)() = nullptr;
    /// True if OpenImageIO has a writer for the path's extension.
    bool (*can_write)(const std::string& path) = nullptr;
    /// Writes the three colour channels of `image` to `path` as it is (no temporary file: the
    /// caller names one), row by row: sRGB-encoded for 8-bit formats, linear float for .hdr and .pfm.
    bool (*write_image)(const std::string& path, const Image& image, std::string& error) = nullptr;
    /// Writes a shadow map to `path` as a TIFF (float depths, "worldtocamera" and "worldtoscreen").
    bool (*write_depth_map)(const std::string& path, const DepthMap& map, std::string& error) = nullptr;
};

/// sRGB's encoding of a linear value, clamped to [0, 1] (NaN gives 0).
inline float srgb_encode(float x) {
    x = x > 0 ? (x < 1 ? x : 1) : 0;
    return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

/// A file name's extension, lower-case, with its dot ("" when it has none).
inline std::string extension(const std::string& path) {
    std::string e = std::filesystem::path(path).extension().string();
    for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return e;
}

/// True for the formats written as linear floats; the others are 8-bit sRGB. `ext` is lower-case
/// with its dot.
inline bool is_float_format(const std::string& ext) { return ext == ".exr" || ext == ".hdr" || ext == ".pfm"; }

}  // namespace mortar::render

extern "C" {
/// The plugin's entry point (kOiioPluginEntry).
using MortarOiioPluginEntry = const mortar::render::OiioPlugin* (*)();
}
