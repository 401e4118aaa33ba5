// Image files and texture maps: PNG and OpenEXR written directly (libpng, OpenEXR); texture maps
// and other formats through OpenImageIO, in a plugin loaded only when one is needed.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "runtime/render/render.h"

namespace mortar::render {

/// True if files with this path's extension can be written (and its folder exists): .png and .exr
/// always, others if OpenImageIO writes them (this loads the plugin); false with a reason if not.
bool can_write(const std::string& path, std::string& error);

/// Writes the image, format from the extension: 8-bit formats get sRGB encoding, float formats
/// (EXR, HDR, TIFF as float) stay linear. Written to a temporary file beside `path` and renamed, so
/// a failed write never leaves a partial image. OpenEXR files are compressed on `threads` threads
/// (0: one per core).
bool write_image(const std::string& path, const Image& image, std::string& error, int threads = 0);

/// Writes a shadow map (render_depth_map's) as a TIFF through OpenImageIO, whatever the extension,
/// with the light's matrices as "worldtocamera" and "worldtoscreen"; through a temporary file.
bool write_depth_map(const std::string& path, const DepthMap& map, std::string& error);

/// Encodes the image as an 8-bit sRGB PNG in memory (slrender --serve's answers).
bool encode_png(const Image& image, std::vector<unsigned char>& out, std::string& error);

/// The texture and environment maps of texture() and environment(), read through OpenImageIO's
/// texture system (plain images are mip-mapped when first read). For RenderOptions::textures.
/// OpenImageIO is loaded on the first lookup; if it cannot be, each lookup fails saying why.
std::unique_ptr<TextureSource> make_texture_source();

}  // namespace mortar::render
