// The preview page's files (tools/serve/), compiled into slrender by tools/embed_assets.cmake.
#pragma once

#include <cstddef>
#include <string_view>

namespace mortar::tools {

struct ServeAsset {
    std::string_view path;  // relative to tools/serve/, with '/' separators ("index.html")
    const unsigned char* data;
    size_t size;
};

/// The embedded file at `path`, or null.
const ServeAsset* find_serve_asset(std::string_view path);

}  // namespace mortar::tools
