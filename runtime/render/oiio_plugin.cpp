// libmortar_oiio.so: everything that needs OpenImageIO, behind the table of image_io_plugin.h.
// image_io opens it with dlopen when a shader reads a texture or an environment map, or when an
// image is written in a format other than PNG and OpenEXR.
#include <cmath>
#include <filesystem>
#include <mutex>
#include <unordered_map>

#include <OpenImageIO/Imath.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>
#include <fmt/format.h>

#include "runtime/render/cube_map.h"
#include "runtime/render/image_io_plugin.h"

namespace mortar::render {

namespace {

// `path` opened for reading, or null with OpenImageIO's reason in `error`.
OIIO::ImageInput::unique_ptr open_input(const std::string& path, std::string& error) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        error = OIIO::geterror();
        if (error.empty()) error = "cannot open it";
    }
    return in;
}

// A face (or cross) image's pixels as floats, as the texture system returns them: 8-bit values
// scaled to [0, 1], no colour conversion, so a cube map and a lat-long map made from the same
// file type read alike.
bool read_pixels(const std::string& path, int& width, int& height, int& channels, std::vector<float>& pixels,
                 std::string& error) {
    auto in = open_input(path, error);
    if (!in) return false;
    const OIIO::ImageSpec& spec = in->spec();
    width = spec.width;
    height = spec.height;
    channels = spec.nchannels;
    if (width <= 0 || height <= 0 || channels <= 0) {
        error = "it holds no pixels";
        return false;
    }
    // The file's header says how large it is: a size beyond this would end the render with an
    // exception on a render thread (bad_alloc) rather than with this error.
    constexpr uint64_t kMaxFloats = uint64_t{1} << 28;  // 1 GiB
    if (static_cast<uint64_t>(width) * static_cast<uint64_t>(height) * static_cast<uint64_t>(channels) > kMaxFloats) {
        error = fmt::format("it is {}x{} with {} channels, more than a cube map may hold in memory (1 GiB of floats)",
                            width, height, channels);
        return false;
    }
    pixels.resize(static_cast<size_t>(width) * static_cast<size_t>(height) * static_cast<size_t>(channels));
    if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, pixels.data())) {
        error = in->geterror();
        if (error.empty()) error = "cannot read its pixels";
        return false;
    }
    return true;
}

// A shadow map: one channel of depths and the light's two matrices.
bool read_depth_map(const std::string& path, DepthMap& out, std::string& error) {
    auto in = open_input(path, error);
    if (!in) return false;
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) {
        error = "it holds no pixels";
        return false;
    }
    if (static_cast<uint64_t>(spec.width) * static_cast<uint64_t>(spec.height) > (uint64_t{1} << 28)) {
        error = fmt::format("it is {}x{}, more than a shadow map may hold in memory (1 GiB of floats)", spec.width, spec.height);
        return false;
    }
    for (const char* key : {"worldtocamera", "worldtoscreen"}) {
        Imath::M44f m;
        if (!spec.getattribute(key, OIIO::TypeMatrix, &m)) {
            error = fmt::format("it has no '{}' matrix, so it is not a shadow map", key);
            return false;
        }
        std::copy(&m[0][0], &m[0][0] + 16, std::string_view(key) == "worldtocamera" ? out.world_to_camera : out.world_to_screen);
    }
    out.width = spec.width;
    out.height = spec.height;
    out.z.resize(static_cast<size_t>(spec.width) * static_cast<size_t>(spec.height));
    if (!in->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, out.z.data())) {
        error = in->geterror();
        if (error.empty()) error = "cannot read its depths";
        return false;
    }
    return true;
}

// Shadow maps are TIFF files whatever their extension (PRMan's .tex and .shad are too): float
// depths, the matrices in PRMan's TIFF tags, and "textureformat" saying what it is.
bool write_depth_map(const std::string& path, const DepthMap& map, std::string& error) {
    auto out = OIIO::ImageOutput::create("tiff");
    if (!out) {
        error = "OpenImageIO has no TIFF writer";
        return false;
    }
    OIIO::ImageSpec spec(map.width, map.height, 1, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"z"};
    spec.attribute("textureformat", "Shadow");
    Imath::M44f w2c, w2s;
    std::copy(map.world_to_camera, map.world_to_camera + 16, &w2c[0][0]);
    std::copy(map.world_to_screen, map.world_to_screen + 16, &w2s[0][0]);
    spec.attribute("worldtocamera", OIIO::TypeMatrix, &w2c);
    spec.attribute("worldtoscreen", OIIO::TypeMatrix, &w2s);
    spec.attribute("compression", "zip");
    bool ok = map.z.size() == static_cast<size_t>(map.width) * static_cast<size_t>(map.height) && out->open(path, spec) &&
              out->write_image(OIIO::TypeDesc::FLOAT, map.z.data()) && out->close();
    if (!ok) {
        error = out->geterror();
        if (error.empty()) error = "OpenImageIO could not write it";
    }
    return ok;
}

bool is_face_pattern(std::string_view file) { return file.find("%s") != std::string_view::npos; }

// The six files of a pattern, read, checked (square, all the same size and channels) and made
// into a cube map; null with `error` naming the file at fault.
std::unique_ptr<CubeMap> load_faces(const std::string& pattern, std::string& error) {
    std::array<std::vector<float>, kCubeFaces> faces;
    int size = 0, channels = 0;
    const size_t at = pattern.find("%s");
    for (int f = 0; f < kCubeFaces; ++f) {
        std::string path = pattern;
        path.replace(at, 2, kCubeFaceSuffix[f]);
        int w = 0, h = 0, c = 0;
        std::string why;
        std::error_code ec;
        if (!std::filesystem::exists(path, ec)) {
            error = fmt::format("cube face '{}' does not exist", path);
            return nullptr;
        }
        if (!read_pixels(path, w, h, c, faces[f], why)) {
            error = fmt::format("cube face '{}' cannot be read: {}", path, why);
            return nullptr;
        }
        if (w != h) {
            error = fmt::format("cube face '{}' is {}x{}, not square", path, w, h);
            return nullptr;
        }
        if (f == 0) {
            size = w;
            channels = c;
        } else if (w != size || c != channels) {
            error = fmt::format("cube face '{}' is {}x{} with {} channels, but '{}' is {}x{} with {}", path, w, h, c,
                                std::string(pattern).replace(at, 2, kCubeFaceSuffix[0]), size, size, channels);
            return nullptr;
        }
    }
    return std::make_unique<CubeMap>(std::move(faces), size, channels);
}

// OpenImageIO's texture system behind the VM's texture() and environment(). Plain images are
// mip-mapped when first read ("automip"), so maketx-prepared and plain files both work. The
// system is thread-safe; one instance serves every render thread.
//
// Cube maps (a "%s" pattern of six files, or one image shaped as a cross) are read once, on first
// use, into a CubeMap that this class samples itself: OpenImageIO's environment() reads only
// lat-long maps.
class OiioTextures : public TextureSource {
public:
    // The process-wide shared texture system: OpenImageIO owns it (its destroy() trips
    // AddressSanitizer's new/delete size check inside the library, so it is never destroyed here).
    OiioTextures() : m_ts(OIIO::TextureSystem::create(true)) { m_ts->attribute("automip", 1); }

    bool texture(std::string_view file, const TextureOptions& o, int channels, int n, const TextureLookup* at, float* out,
                 std::string& error) const override {
        return each(file, o, channels, n, at, out, error, [&](OIIO::TextureSystem::TextureHandle* h, OIIO::TextureOpt& opt, const TextureLookup& l, float* r) {
            return m_ts->texture(h, nullptr, opt, l.s, l.t, l.dsdx, l.dtdx, l.dsdy, l.dtdy, channels, r);
        });
    }

    bool environment(std::string_view file, const TextureOptions& o, int channels, int n, const TextureLookup* at, float* out,
                     std::string& error) const override {
        const Environment& env = environment_map(file);
        if (!env.error.empty()) {
            error = env.error;
            return false;
        }
        if (env.cube) {
            for (int k = 0; k < n; ++k) env.cube->lookup(o, channels, at[k], out + static_cast<size_t>(k) * static_cast<size_t>(channels));
            return true;
        }
        return each(file, o, channels, n, at, out, error, [&](OIIO::TextureSystem::TextureHandle* h, OIIO::TextureOpt& opt, const TextureLookup& l, float* r) {
            Imath::V3f R(l.R[0], l.R[1], l.R[2]), dx(l.dRdx[0], l.dRdx[1], l.dRdx[2]), dy(l.dRdy[0], l.dRdy[1], l.dRdy[2]);
            return m_ts->environment(h, nullptr, opt, R, dx, dy, channels, r);
        });
    }

    bool depth_map(std::string_view file, DepthMap& out, std::string& error) const override {
        return read_depth_map(std::string(file), out, error);
    }

    bool info(std::string_view file, std::string_view name, TextureInfo& out) const override {
        if (is_face_pattern(file)) {
            const Environment& env = environment_map(file);
            if (!env.cube) return false;
            return answer(name, env.cube->size(), env.cube->size(), env.cube->channels(), "environment", out);
        }
        OIIO::ustring path(file);
        OIIO::ImageSpec spec;
        if (!m_ts->get_imagespec(path, 0, spec)) {
            (void)m_ts->geterror();  // asking is not an error: drop the message
            return false;
        }
        if (name == "viewingmatrix" || name == "projectionmatrix") {
            // maketx and shadow-map writers store the camera they saw through.
            Imath::M44f m;
            OIIO::ustring key(name == "viewingmatrix" ? "worldtocamera" : "worldtoscreen");
            if (!m_ts->get_texture_info(path, 0, key, OIIO::TypeMatrix, &m)) {
                (void)m_ts->geterror();
                return false;
            }
            out.kind = bc::RegKind::Matrix;
            out.numbers.assign(&m[0][0], &m[0][0] + 16);
            return true;
        }
        // The kind comes from what the file says (maketx's "textureformat"); a plain image says
        // nothing and is a texture, whatever it is later used as.
        OIIO::ustring format;
        std::string type = "texture";
        if (m_ts->get_texture_info(path, 0, OIIO::ustring("textureformat"), OIIO::TypeString, &format)) {
            std::string_view f = format.string();
            if (f.find("Shadow") != std::string_view::npos) type = "shadow";
            else if (f.find("Environment") != std::string_view::npos) type = "environment";
        } else {
            (void)m_ts->geterror();
        }
        return answer(name, spec.width, spec.height, spec.nchannels, type, out);
    }

private:
    // What environment() reads a file as: a cube map, or (cube null, no error) a lat-long map for
    // OpenImageIO; a malformed cube map keeps its reason, reported on every call (the VM warns
    // once per file and shader line).
    struct Environment {
        std::unique_ptr<CubeMap> cube;
        std::string error;
    };

    const Environment& environment_map(std::string_view file) const {
        std::lock_guard<std::mutex> lock(m_mutex);
        std::string key(file);
        auto it = m_environments.find(key);
        if (it != m_environments.end()) return it->second;
        Environment env;
        if (is_face_pattern(file)) {
            env.cube = load_faces(key, env.error);
        } else {
            OIIO::ImageSpec spec;
            if (!m_ts->get_imagespec(OIIO::ustring(file), 0, spec)) {
                // Unreadable: OpenImageIO's own lookup reports why, and may succeed later.
                (void)m_ts->geterror();
                static const Environment latlong;
                return latlong;
            }
            std::string why;
            CrossLayout layout = cross_layout(spec.width, spec.height, why);
            if (!why.empty()) {
                env.error = why;
            } else if (layout != CrossLayout::None) {
                int w = 0, h = 0, c = 0;
                std::vector<float> pixels;
                // The layout again from what was read: the file may have changed since its header was.
                if (!read_pixels(key, w, h, c, pixels, why)) env.error = why;
                else if ((layout = cross_layout(w, h, why)) == CrossLayout::None) env.error = why.empty() ? "it is no longer a cube cross" : why;
                else env.cube = std::make_unique<CubeMap>(split_cross(layout, pixels.data(), w, h, c), w / (layout == CrossLayout::Horizontal ? 4 : 3), c);
            }
        }
        return m_environments.emplace(std::move(key), std::move(env)).first->second;
    }

    static bool answer(std::string_view name, int width, int height, int channels, const std::string& type, TextureInfo& out) {
        if (name == "resolution") {
            out.kind = bc::RegKind::Float;
            out.numbers = {static_cast<float>(width), static_cast<float>(height)};
        } else if (name == "channels") {
            out.kind = bc::RegKind::Float;
            out.numbers = {static_cast<float>(channels)};
        } else if (name == "type") {
            out.kind = bc::RegKind::String;
            out.text = type;
        } else {
            return false;
        }
        return true;
    }

    // The file is found once per call (a handle), then looked up point by point.
    template <class Lookup>
    bool each(std::string_view file, const TextureOptions& o, int channels, int n, const TextureLookup* at, float* out,
              std::string& error, Lookup lookup) const {
        OIIO::TextureOpt opt = options(o);
        OIIO::TextureSystem::TextureHandle* handle = m_ts->get_texture_handle(OIIO::ustring(file));
        for (int k = 0; k < n; ++k)
            if (!handle || !lookup(handle, opt, at[k], out + static_cast<size_t>(k) * static_cast<size_t>(channels))) {
                error = m_ts->geterror();
                if (error.empty()) error = "cannot open it";
                return false;
            }
        return true;
    }

    static OIIO::TextureOpt options(const TextureOptions& o) {
        OIIO::TextureOpt opt;
        opt.firstchannel = o.first_channel;
        opt.sblur = opt.tblur = o.blur;
        opt.swidth = o.swidth;
        opt.twidth = o.twidth;
        opt.fill = o.fill;
        if (o.filter == "box" || o.filter == "closest") opt.interpmode = OIIO::TextureOpt::InterpBilinear;
        return opt;
    }

    OIIO::TextureSystem* m_ts;
    mutable std::mutex m_mutex;
    // Entries are never removed, so references to them stay valid without the lock.
    mutable std::unordered_map<std::string, Environment> m_environments;
};


// --- image files -------------------------------------------------------------------------------

bool can_write(const std::string& path) { return OIIO::ImageOutput::create(path) != nullptr; }

bool write_image(const std::string& path, const Image& image, std::string& error) {
    auto out = OIIO::ImageOutput::create(path);
    if (!out) {
        error = OIIO::geterror();
        if (error.empty()) error = fmt::format("no image format writes '{}' files", extension(path));
        return false;
    }
    const bool linear = is_float_format(extension(path));
    OIIO::ImageSpec spec(image.width, image.height, 3, linear ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", linear ? "Linear" : "sRGB");
    // A crop keeps its place in the full frame (the display window), as RenderMan's CropWindow.
    spec.x = image.x;
    spec.y = image.y;
    spec.full_x = 0;
    spec.full_y = 0;
    spec.full_width = image.full_width ? image.full_width : image.width;
    spec.full_height = image.full_height ? image.full_height : image.height;
    // Row by row, so writing needs no second copy of the image.
    bool ok = out->open(path, spec);
    const size_t w = static_cast<size_t>(image.width);
    std::vector<float> row(w * 3);
    for (int y = 0; ok && y < image.height; ++y) {
        const float* from = image.rgb.data() + static_cast<size_t>(y) * w * 3;
        for (size_t k = 0; k < w * 3; ++k) row[k] = linear ? from[k] : srgb_encode(from[k]);
        ok = out->write_scanline(image.y + y, 0, OIIO::TypeDesc::FLOAT, row.data());
    }
    ok = ok && out->close();
    if (!ok) {
        error = out->geterror();
        if (error.empty()) error = "OpenImageIO could not write it";
    }
    return ok;
}

TextureSource* make_texture_source() { return new OiioTextures(); }

}  // namespace
}  // namespace mortar::render

extern "C" __attribute__((visibility("default"))) const mortar::render::OiioPlugin* mortar_oiio_plugin() {
    static const mortar::render::OiioPlugin table{mortar::render::kOiioPluginVersion,
                                                  &mortar::render::make_texture_source, &mortar::render::can_write,
                                                  &mortar::render::write_image, &mortar::render::write_depth_map};
    return &table;
}
