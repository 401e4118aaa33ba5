// Image files: PNG through libpng and OpenEXR through OpenEXR, directly; texture maps and the other
// formats through the OpenImageIO plugin (image_io_plugin.h), opened only when first needed.
#include "runtime/render/image_io.h"

#include <dlfcn.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>
#include <ctime>
#include <filesystem>
#include <limits>
#include <mutex>
#include <random>
#include <thread>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <ImfThreading.h>
#include <fmt/format.h>
#include <png.h>

#include "runtime/render/image_io_plugin.h"

namespace mortar::render {

namespace {

// --- the OpenImageIO plugin ---------------------------------------------------------------------

// The files the plugin may be: beside the file this code was linked into (slrender, a test, or
// libmortar_image.so) and in the library folder relative to it (../lib from bin/), then the same
// for the running program.
std::vector<std::filesystem::path> plugin_candidates() {
    namespace fs = std::filesystem;
    std::vector<fs::path> dirs;
    Dl_info info{};
    if (dladdr(reinterpret_cast<void*>(&plugin_candidates), &info) && info.dli_fname && info.dli_fname[0] == '/')
        dirs.push_back(fs::path(info.dli_fname).parent_path());
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) dirs.push_back(exe.parent_path());
    std::vector<fs::path> files;
    for (const fs::path& d : dirs)
        for (const fs::path& f : {d / kOiioPluginFile, d / MORTAR_LIB_FROM_BIN / kOiioPluginFile})
            if (std::find(files.begin(), files.end(), f.lexically_normal()) == files.end())
                files.push_back(f.lexically_normal());
    return files;
}

// The plugin's table, opened once per process (never closed: OpenImageIO's texture system lives
// as long as the process); null with `error` saying which file and why.
const OiioPlugin* oiio_plugin(std::string& error) {
    static std::once_flag once;
    static const OiioPlugin* plugin = nullptr;
    static std::string why;
    std::call_once(once, [] {
        std::vector<std::filesystem::path> files = plugin_candidates();
        std::error_code ec;
        auto found = std::find_if(files.begin(), files.end(), [&](const auto& f) { return std::filesystem::exists(f, ec); });
        if (found == files.end()) {
            std::string looked;
            for (const auto& f : files) looked += (looked.empty() ? "'" : ", '") + f.string() + "'";
            why = fmt::format("the OpenImageIO plugin {} is not installed (looked for {})", kOiioPluginFile, looked);
            return;
        }
        const std::string file = found->string();
        void* lib = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!lib) {
            const char* e = dlerror();
            why = fmt::format("cannot load the OpenImageIO plugin '{}': {}", file, e ? e : "unknown error");
            return;
        }
        auto entry = reinterpret_cast<MortarOiioPluginEntry>(dlsym(lib, kOiioPluginEntry));
        if (!entry) {
            const char* e = dlerror();
            why = fmt::format("'{}' is not an OpenImageIO plugin of Mortar (no {}: {})", file, kOiioPluginEntry,
                              e ? e : "not found");
            dlclose(lib);
            return;
        }
        const OiioPlugin* table = entry();
        if (!table || table->version != kOiioPluginVersion) {
            why = fmt::format("'{}' is not an OpenImageIO plugin of this build of Mortar (version {}, expected {})", file,
                              table ? table->version : 0, kOiioPluginVersion);
            dlclose(lib);
            return;
        }
        plugin = table;
    });
    if (!plugin) error = why;
    return plugin;
}

// The texture source of make_texture_source(): it opens the plugin on the first lookup, so a
// render that reads no map never loads OpenImageIO.
class PluginTextures : public TextureSource {
public:
    bool texture(std::string_view file, const TextureOptions& o, int channels, int n, const TextureLookup* at, float* out,
                 std::string& error) const override {
        const TextureSource* s = source(error);
        return s && s->texture(file, o, channels, n, at, out, error);
    }
    bool environment(std::string_view file, const TextureOptions& o, int channels, int n, const TextureLookup* at,
                     float* out, std::string& error) const override {
        const TextureSource* s = source(error);
        return s && s->environment(file, o, channels, n, at, out, error);
    }
    bool info(std::string_view file, std::string_view name, TextureInfo& out) const override {
        std::string error;
        const TextureSource* s = source(error);
        return s && s->info(file, name, out);
    }
    bool depth_map(std::string_view file, DepthMap& out, std::string& error) const override {
        const TextureSource* s = source(error);
        return s && s->depth_map(file, out, error);
    }

private:
    const TextureSource* source(std::string& error) const {
        std::call_once(m_once, [&] {
            if (const OiioPlugin* p = oiio_plugin(m_error)) m_source.reset(p->make_texture_source());
        });
        if (!m_source) error = "texture maps are read through OpenImageIO, and " + m_error;
        return m_source.get();
    }

    mutable std::once_flag m_once;
    mutable std::unique_ptr<TextureSource> m_source;
    mutable std::string m_error;
};

// --- 8-bit sRGB -----------------------------------------------------------------------------------

// lround(255 * srgb_encode(v)) without a pow per value: the code is the number of thresholds at
// or below v, where threshold k is the smallest float whose code is k (found once by bisection
// over the float's bits with srgb_encode itself, so the codes are the formula's, exactly). A table
// indexed by the top 16 bits of v gives the code at the start of v's bucket; one threshold test
// finishes it. One test is enough: a bucket is 1/128 of an octave, over which the code changes by
// at most 255 * 1.055 / 2.4 / 128 < 1 (the curve's slope times v is largest at v = 1), so no
// bucket holds two thresholds.
class Srgb8 {
public:
    Srgb8() {
        auto code = [](float v) { return static_cast<int>(std::lround(srgb_encode(v) * 255.0f)); };
        const uint32_t one = std::bit_cast<uint32_t>(1.0f);
        for (int k = 1; k <= 255; ++k) {
            uint32_t lo = 0, hi = one;  // code(lo) < k <= code(hi)
            while (hi - lo > 1) {
                uint32_t mid = lo + (hi - lo) / 2;
                (code(std::bit_cast<float>(mid)) >= k ? hi : lo) = mid;
            }
            m_threshold[k] = std::bit_cast<float>(hi);
        }
        m_threshold[0] = 0.0f;
        m_threshold[256] = std::numeric_limits<float>::infinity();
        for (uint32_t i = 0; i < kBuckets; ++i) m_start[i] = static_cast<uint8_t>(code(std::bit_cast<float>(i << kShift)));
    }

    uint8_t operator()(float v) const {
        if (!(v > 0.0f)) return 0;
        if (v >= 1.0f) return 255;
        uint32_t k = m_start[std::bit_cast<uint32_t>(v) >> kShift];
        return static_cast<uint8_t>(k + (v >= m_threshold[k + 1] ? 1 : 0));
    }

private:
    static constexpr uint32_t kShift = 16;
    static constexpr uint32_t kBuckets = (0x3F800000u >> kShift) + 1;
    float m_threshold[257];
    uint8_t m_start[kBuckets];
};

const Srgb8& srgb8() {
    static const Srgb8 table;
    return table;
}

// --- PNG --------------------------------------------------------------------------------------

// zlib's fastest level with the Up filter. Measured on the brick and the marble at 1024x1024
// against level 6 with adaptive filters (what OpenImageIO wrote): a seventh (marble) to a quarter
// (brick) of the time, files 1.15 to 1.9 times as large. Up is smaller and faster there than Sub
// or Paeth; adaptive filtering at level 1 doubles the time for at most 5% smaller files.
constexpr int kPngLevel = 1;

struct PngSink {
    FILE* file = nullptr;
    std::vector<unsigned char>* memory = nullptr;
    std::string error;  // libpng's message, if it gave up
};

void png_error_fn(png_structp png, png_const_charp message) {
    auto* sink = static_cast<PngSink*>(png_get_error_ptr(png));
    sink->error = message;
    png_longjmp(png, 1);
}
void png_warning_fn(png_structp, png_const_charp) {}
void png_write_memory(png_structp png, png_bytep data, png_size_t size) {
    auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
    // No exception may cross libpng's C frames: running out of memory is a libpng error instead.
    try {
        sink->memory->insert(sink->memory->end(), data, data + size);
    } catch (const std::bad_alloc&) {
        png_error(png, "out of memory");
    }
}
void png_flush_memory(png_structp) {}

// Writes the colour of `image` as 8-bit sRGB RGB, one row at a time, into the sink, with the chunks
// OpenImageIO wrote: sRGB (and the gAMA and cHRM it implies), the crop's origin in the frame
// (oFFs) and the colour space as text.
bool write_png(PngSink& sink, const Image& image) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, png_error_fn, png_warning_fn);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!info) {
        png_destroy_write_struct(&png, nullptr);
        sink.error = "out of memory";
        return false;
    }
    const Srgb8& encode = srgb8();
    const size_t w = static_cast<size_t>(image.width);
    std::vector<png_byte> row(w * 3);
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return false;
    }
    if (sink.file) png_init_io(png, sink.file);
    else png_set_write_fn(png, &sink, png_write_memory, png_flush_memory);
    png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_ABSOLUTE);
    png_set_oFFs(png, info, image.x, image.y, PNG_OFFSET_PIXEL);
    char key[] = "oiio:ColorSpace", value[] = "sRGB";
    png_text text{};
    text.compression = PNG_TEXT_COMPRESSION_NONE;
    text.key = key;
    text.text = value;
    png_set_text(png, info, &text, 1);
    png_set_compression_level(png, kPngLevel);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
    png_write_info(png, info);
    for (int y = 0; y < image.height; ++y) {
        const float* from = image.rgb.data() + static_cast<size_t>(y) * w * 3;
        for (size_t k = 0; k < w * 3; ++k) row[k] = encode(from[k]);
        png_write_row(png, row.data());
    }
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return true;
}

bool write_png_file(const std::string& path, const Image& image, std::string& error) {
    PngSink sink;
    sink.file = std::fopen(path.c_str(), "wb");
    if (!sink.file) {
        error = fmt::format("cannot create it: {}", std::strerror(errno));
        return false;
    }
    bool ok = write_png(sink, image);
    if (std::fclose(sink.file) != 0 && ok) {
        ok = false;
        sink.error = std::strerror(errno);
    }
    if (!ok) error = fmt::format("cannot write the PNG: {}", sink.error);
    return ok;
}

// --- OpenEXR ----------------------------------------------------------------------------------

// Linear float channels, ZIP-compressed in 16-line chunks, with the data window at the crop, the
// display window at the full frame and the time of writing (capDate), as OpenImageIO wrote them.
// OpenEXR reads the pixels straight from the image (no copy) and compresses the chunks on its
// thread pool.
bool write_exr(const std::string& path, const Image& image, std::string& error) {
    namespace Imf = OPENEXR_IMF_NAMESPACE;
    const int full_w = image.full_width ? image.full_width : image.width;
    const int full_h = image.full_height ? image.full_height : image.height;
    const IMATH_NAMESPACE::Box2i display({0, 0}, {full_w - 1, full_h - 1});
    const IMATH_NAMESPACE::Box2i data({image.x, image.y}, {image.x + image.width - 1, image.y + image.height - 1});
    Imf::Header header(display, data);
    header.compression() = Imf::ZIP_COMPRESSION;
    // zlib's fastest level: on rendered floats the file is 0.2% larger than at OpenEXR's default
    // (4), and the compression, most of the write, takes a fifth less time.
    header.zipCompressionLevel() = 1;
    std::time_t now = std::time(nullptr);
    std::tm local{};
    char date[32];
    if (localtime_r(&now, &local) && std::strftime(date, sizeof date, "%Y:%m:%d %H:%M:%S", &local))
        header.insert("capDate", Imf::StringAttribute(date));
    Imf::FrameBuffer frame;
    const size_t w = static_cast<size_t>(image.width), naov = image.aov_names.size();
    const char* names[3] = {"R", "G", "B"};
    for (size_t c = 0; c < 3; ++c) {
        header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
        frame.insert(names[c], Imf::Slice::Make(Imf::FLOAT, image.rgb.data() + c, data, 3 * sizeof(float),
                                                 3 * sizeof(float) * w));
    }
    for (size_t a = 0; a < naov; ++a) {
        header.channels().insert(image.aov_names[a], Imf::Channel(Imf::FLOAT));
        frame.insert(image.aov_names[a], Imf::Slice::Make(Imf::FLOAT, image.aov.data() + a, data, naov * sizeof(float),
                                                           naov * sizeof(float) * w));
    }
    // The pool is the process's: set it once, unless the host already did.
    static std::once_flag pool;
    std::call_once(pool, [] {
        if (Imf::globalThreadCount() == 0) Imf::setGlobalThreadCount(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
    });
    try {
        Imf::OutputFile out(path.c_str(), header);
        out.setFrameBuffer(frame);
        out.writePixels(image.height);
    } catch (const std::exception& e) {
        error = fmt::format("cannot write the OpenEXR file: {}", e.what());
        return false;
    }
    return true;
}

}  // namespace

bool can_write(const std::string& path, std::string& error) {
    std::string ext = extension(path);
    if (ext.empty()) {
        error = fmt::format("'{}' has no extension to choose an image format by (try .png or .exr)", path);
        return false;
    }
    std::filesystem::path parent = std::filesystem::path(path).parent_path();
    if (ext != ".png" && ext != ".exr") {
        std::string why;
        const OiioPlugin* plugin = oiio_plugin(why);
        if (!plugin) {
            error = fmt::format("'{}' files are written through OpenImageIO (only .png and .exr are built in), and {}",
                                ext, why);
            return false;
        }
        if (!plugin->can_write(path)) {
            error = fmt::format("no image format writes '{}' files (try .png, .jpg, .tif or .exr)", ext);
            return false;
        }
    }
    if (!parent.empty() && !std::filesystem::is_directory(parent)) {
        error = fmt::format("the folder '{}' does not exist", parent.string());
        return false;
    }
    return true;
}

bool write_image(const std::string& path, const Image& image, std::string& error) {
    if (!can_write(path, error)) return false;
    std::string ext = extension(path);
    if (!image.aov_names.empty() && ext != ".exr") {
        error = "extra channels (--aov) need an OpenEXR file (.exr)";
        return false;
    }
    std::filesystem::path target(path);
    std::filesystem::path tmp = target.parent_path() /
                                fmt::format(".{}.tmp{}{}", target.stem().string(), std::random_device{}(), ext);
    bool ok = ext == ".png"   ? write_png_file(tmp.string(), image, error)
              : ext == ".exr" ? write_exr(tmp.string(), image, error)
                              : oiio_plugin(error)->write_image(tmp.string(), image, error);
    std::error_code ec;
    if (!ok) {
        std::filesystem::remove(tmp, ec);
        return false;
    }
    std::filesystem::rename(tmp, target, ec);
    if (ec) {
        error = fmt::format("cannot move the image into place: {}", ec.message());
        std::filesystem::remove(tmp, ec);
        return false;
    }
    return true;
}

bool write_depth_map(const std::string& path, const DepthMap& map, std::string& error) {
    std::filesystem::path target(path);
    std::filesystem::path parent = target.parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent)) {
        error = fmt::format("the folder '{}' does not exist", parent.string());
        return false;
    }
    std::string why;
    const OiioPlugin* plugin = oiio_plugin(why);
    if (!plugin) {
        error = "shadow maps are written through OpenImageIO, and " + why;
        return false;
    }
    std::filesystem::path tmp = parent / fmt::format(".{}.tmp{}.tif", target.stem().string(), std::random_device{}());
    std::error_code ec;
    if (!plugin->write_depth_map(tmp.string(), map, error)) {
        std::filesystem::remove(tmp, ec);
        return false;
    }
    std::filesystem::rename(tmp, target, ec);
    if (ec) {
        error = fmt::format("cannot move the shadow map into place: {}", ec.message());
        std::filesystem::remove(tmp, ec);
        return false;
    }
    return true;
}

bool encode_png(const Image& image, std::vector<unsigned char>& out, std::string& error) {
    out.clear();
    PngSink sink;
    sink.memory = &out;
    if (!write_png(sink, image)) {
        error = fmt::format("cannot encode the PNG: {}", sink.error);
        return false;
    }
    return true;
}

std::unique_ptr<TextureSource> make_texture_source() { return std::make_unique<PluginTextures>(); }

}  // namespace mortar::render
