// Writing Mortar's images to files (PNG, JPEG, TIFF, OpenEXR, ...) through OpenImageIO. This is
// the separate library Mortar::mortar_image, so that a host which only shades points, or keeps
// images in memory, never loads OpenImageIO; see docs/embedding.md.
#pragma once

#include <string>

#include "mortar/mortar.h"

namespace mortar {

/// Writes `image`, the format following the extension: 8-bit formats (PNG, JPEG) are sRGB
/// encoded, float formats (EXR, HDR) stay linear. The file is written beside `path` under a
/// temporary name and renamed, so a failed write leaves no partial file.
MORTAR_API bool write_image(const std::string& path, const Image& image, std::string* error = nullptr);

/// Renders `surface` (ShadingSystem::render) and writes the image to `path`. The path is checked
/// before rendering, so an unknown extension fails at once.
MORTAR_API bool render_to_file(const ShadingSystem& system, const Shader& surface, const RenderSettings& settings,
                               const std::string& path, std::string* error = nullptr);

}  // namespace mortar
