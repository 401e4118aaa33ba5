// Mortar::mortar_image (include/mortar/image.h): the embedding API's image files, through the
// renderer's OpenImageIO writer.
#include "mortar/image.h"

#include "runtime/render/image_io.h"

namespace mortar {

bool write_image(const std::string& path, const Image& image, std::string* error) {
    std::string why;
    if (image.width < 1 || image.height < 1 ||
        image.rgb.size() != static_cast<size_t>(image.width) * static_cast<size_t>(image.height) * 3) {
        if (error) *error = "the image is empty or its pixels do not match its size";
        return false;
    }
    render::Image out;
    out.width = out.full_width = image.width;
    out.height = out.full_height = image.height;
    out.rgb.assign(image.rgb.begin(), image.rgb.end());
    if (!render::write_image(path, out, why)) {
        if (error) *error = why;
        return false;
    }
    return true;
}

bool render_to_file(const ShadingSystem& system, const Shader& surface, const RenderSettings& settings,
                    const std::string& path, std::string* error) {
    std::string why;
    if (!render::can_write(path, why)) {
        if (error) *error = path + ": " + why;
        return false;
    }
    Image image;
    if (!system.render(surface, settings, image, error)) return false;
    return write_image(path, image, error);
}

}  // namespace mortar
