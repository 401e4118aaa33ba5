// Image files: PNG through libpng and OpenEXR through OpenEXR, directly; texture maps and the other
// formats through the OpenImageIO plugin (image_io_plugin.h), opened only when first needed.
#include "runtime/render/image_io.h"

#include <dlfcn.h>

#include <algorithm>
#include <bit>
#include <condition_variable>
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
#include <system_error>
#include <thread>

#include <fmt/format.h>
#include <openexr.h>
#include <png.h>

#include "runtime/render/fast_deflate.h"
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
// The file is laid out by OpenEXR's core library (header, chunk table, chunks in order); the chunks
// are packed and compressed here, on `threads` workers, with FastDeflate (fast_deflate.h) instead of
// a general deflate: after OpenEXR's predictor most bytes of rendered floats are noise that an LZ
// search finds little in, so Huffman codes per chunk and runs at two distances keep most of the
// ratio at a fifth of libdeflate level 1's time (measured at 4096x4096, one thread's CPU time:
// marble 0.225 s against 1.11 s, 104.9 MB against 99.8; the brick 97.0 MB against 73.6).

constexpr int kExrLinesPerChunk = 16;  // what ZIP compression means in OpenEXR (ZIPS is 1 line)

// One chunk of a ZIP-compressed scanline part: its lines packed as the file stores them (line by
// line, each channel's run of floats in the channel list's order), the bytes split into even and odd
// halves, each byte replaced by its difference from the previous one plus 128, and that deflated in
// a zlib stream (OpenEXR's ImfZip). A chunk the compression would not shrink is stored packed, which
// readers recognise by its size.
class ExrChunkCoder {
public:
    // Encodes lines [y0, y0 + lines) of an image `width` pixels wide into `out`: channel c's first
    // value is at sources[c], its values strides[c] floats apart (so a line is width * strides[c]).
    void encode(const std::vector<const float*>& sources, const std::vector<size_t>& strides, size_t width, int y0,
                int lines, std::vector<unsigned char>& out) {
        const size_t values = static_cast<size_t>(lines) * sources.size() * width, n = values * sizeof(float);
        // The split straight from the floats: bytes 0 and 2 of the k-th value are the even half's
        // 2k and 2k + 1, bytes 1 and 3 the odd half's (so each half is a run of 16-bit words).
        m_split.resize(n);
        m_delta.resize(n);
        uint16_t* even = reinterpret_cast<uint16_t*>(m_split.data());
        uint16_t* odd = even + values;
        size_t k = 0;
        for_each_line(sources, strides, width, y0, lines, [&](const float* from, size_t stride) {
            for (size_t x = 0; x < width; ++x, ++k) {
                const uint32_t u = std::bit_cast<uint32_t>(from[x * stride]);
                even[k] = static_cast<uint16_t>((u & 0xFFu) | ((u >> 8) & 0xFF00u));
                odd[k] = static_cast<uint16_t>(((u >> 8) & 0xFFu) | ((u >> 16) & 0xFF00u));
            }
        });
        const unsigned char* split = m_split.data();
        unsigned char* delta = m_delta.data();
        delta[0] = split[0];
        for (size_t i = 1; i < n; ++i) delta[i] = static_cast<unsigned char>(split[i] - split[i - 1] + 128);
        // A stream no smaller than the lines themselves is not worth it. The runs looked for are
        // the bytes 2 back (a constant channel) and a line above (in the half the byte is in).
        const size_t distances[2] = {2, sources.size() * width * 2};
        if (m_deflate.zlib_compress(delta, n, distances, n, out) > 0) return;
        out.resize(n);
        unsigned char* to = out.data();
        for_each_line(sources, strides, width, y0, lines, [&](const float* from, size_t stride) {
            for (size_t x = 0; x < width; ++x, to += sizeof(float)) std::memcpy(to, from + x * stride, sizeof(float));
        });
    }

private:
    // Calls f(first value, stride) for each channel of each line, in the file's order.
    template <typename F>
    static void for_each_line(const std::vector<const float*>& sources, const std::vector<size_t>& strides, size_t width,
                              int y0, int lines, F&& f) {
        for (int y = y0; y < y0 + lines; ++y)
            for (size_t c = 0; c < sources.size(); ++c)
                f(sources[c] + static_cast<size_t>(y) * width * strides[c], strides[c]);
    }

    FastDeflate m_deflate;
    std::vector<unsigned char> m_split, m_delta;
};

// OpenEXR's core library reports errors through a callback; the context carries where to put them.
void exr_error_to_string(exr_const_context_t ctx, exr_result_t code, const char* message) {
    void* user = nullptr;
    if (exr_get_user_data(ctx, &user) == EXR_ERR_SUCCESS && user) {
        auto* error = static_cast<std::string*>(user);
        if (error->empty()) *error = message ? message : exr_get_default_error_message(code);
    }
}

bool write_exr(const std::string& path, const Image& image, int threads, std::string& error) {
    static_assert(std::endian::native == std::endian::little, "OpenEXR stores little-endian floats");
    const int full_w = image.full_width ? image.full_width : image.width;
    const int full_h = image.full_height ? image.full_height : image.height;
    std::string why;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = exr_error_to_string;
    init.user_data = &why;
    exr_context_t ctx = nullptr;
    auto fail = [&](const char* what) {
        error = fmt::format("cannot write the OpenEXR file: {}{}", what, why.empty() ? "" : ": " + why);
        if (ctx) exr_finish(&ctx);  // EXR_WRITE_FILE_DIRECTLY: removes the half-written file
        return false;
    };
    if (exr_start_write(&ctx, path.c_str(), EXR_WRITE_FILE_DIRECTLY, &init) != EXR_ERR_SUCCESS) {
        ctx = nullptr;
        return fail("cannot create it");
    }
    int part = 0;
    exr_attr_box2i_t display{}, data{};
    display.min.x = 0;
    display.min.y = 0;
    display.max.x = full_w - 1;
    display.max.y = full_h - 1;
    data.min.x = image.x;
    data.min.y = image.y;
    data.max.x = image.x + image.width - 1;
    data.max.y = image.y + image.height - 1;
    exr_attr_v2f_t centre{};
    centre.x = 0.0f;
    centre.y = 0.0f;
    if (exr_add_part(ctx, "", EXR_STORAGE_SCANLINE, &part) != EXR_ERR_SUCCESS ||
        exr_initialize_required_attr(ctx, part, &display, &data, 1.0f, &centre, 1.0f, EXR_LINEORDER_INCREASING_Y,
                                     EXR_COMPRESSION_ZIP) != EXR_ERR_SUCCESS)
        return fail("header");
    const size_t w = static_cast<size_t>(image.width), naov = image.aov_names.size();
    // Each channel's first value and its stride; the file lists channels sorted by name.
    struct Source {
        std::string name;
        const float* first;
        size_t stride;
    };
    std::vector<Source> channels;
    const char* names[3] = {"R", "G", "B"};
    for (size_t c = 0; c < 3; ++c) channels.push_back({names[c], image.rgb.data() + c, 3});
    for (size_t a = 0; a < naov; ++a) channels.push_back({image.aov_names[a], image.aov.data() + a, naov});
    for (const Source& s : channels)
        if (exr_add_channel(ctx, part, s.name.c_str(), EXR_PIXEL_FLOAT, EXR_PERCEPTUALLY_LINEAR, 1, 1) != EXR_ERR_SUCCESS)
            return fail("channel list");
    const exr_attr_chlist_t* listed = nullptr;
    if (exr_get_channels(ctx, part, &listed) != EXR_ERR_SUCCESS || static_cast<size_t>(listed->num_channels) != channels.size())
        return fail("channel list");
    std::vector<const float*> sources;
    std::vector<size_t> strides;
    for (int k = 0; k < listed->num_channels; ++k) {
        std::string_view name(listed->entries[k].name.str, static_cast<size_t>(listed->entries[k].name.length));
        auto it = std::find_if(channels.begin(), channels.end(), [&](const Source& s) { return s.name == name; });
        if (it == channels.end()) return fail("channel list");
        sources.push_back(it->first);
        strides.push_back(it->stride);
    }
    std::time_t now = std::time(nullptr);
    std::tm local{};
    char date[32];
    if (localtime_r(&now, &local) && std::strftime(date, sizeof date, "%Y:%m:%d %H:%M:%S", &local) &&
        exr_attr_set_string(ctx, part, "capDate", date) != EXR_ERR_SUCCESS)
        return fail("header");
    if (exr_write_header(ctx) != EXR_ERR_SUCCESS) return fail("header");

    // Chunks are compressed on the workers into a ring of slots, two per worker, and written in
    // order by this thread as each one's turn comes, so memory holds a few chunks, not a copy.
    const int chunks = (image.height + kExrLinesPerChunk - 1) / kExrLinesPerChunk;
    if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const int workers = std::clamp(threads, 1, std::max(1, chunks));
    auto encode_chunk = [&](ExrChunkCoder& coder, int chunk, std::vector<unsigned char>& out) {
        const int y0 = chunk * kExrLinesPerChunk;
        coder.encode(sources, strides, w, y0, std::min(kExrLinesPerChunk, image.height - y0), out);
    };
    bool ok = true;
    auto write_chunk = [&](int chunk, const std::vector<unsigned char>& bytes) {
        if (exr_write_scanline_chunk(ctx, part, image.y + chunk * kExrLinesPerChunk, bytes.data(), bytes.size()) !=
            EXR_ERR_SUCCESS)
            ok = false;
        return ok;
    };
    if (workers == 1) {
        ExrChunkCoder coder;
        std::vector<unsigned char> out;
        try {
            for (int c = 0; c < chunks && ok; ++c) {
                encode_chunk(coder, c, out);
                write_chunk(c, out);
            }
        } catch (const std::bad_alloc&) {
            return fail("out of memory");
        }
    } else {
        const int slots = 2 * workers;
        struct Slot {
            std::vector<unsigned char> bytes;
            int chunk = -1;  // the chunk it holds, once compressed
        };
        std::vector<Slot> ring(static_cast<size_t>(slots));
        std::mutex lock;
        std::condition_variable filled, emptied;
        int next = 0, written = 0;
        bool stop = false, no_memory = false;
        auto work = [&] {
            ExrChunkCoder coder;
            std::unique_lock<std::mutex> held(lock);
            for (;;) {
                if (stop || next >= chunks) return;
                const int c = next++;
                emptied.wait(held, [&] { return stop || c < written + slots; });
                if (stop) return;
                Slot& slot = ring[static_cast<size_t>(c % slots)];
                std::vector<unsigned char> bytes = std::move(slot.bytes);
                held.unlock();
                bool encoded = true;
                try {
                    encode_chunk(coder, c, bytes);
                } catch (const std::bad_alloc&) {
                    encoded = false;
                }
                held.lock();
                if (!encoded) {
                    no_memory = stop = true;
                    filled.notify_all();
                    emptied.notify_all();
                    return;
                }
                slot.bytes = std::move(bytes);
                slot.chunk = c;
                filled.notify_all();
            }
        };
        std::vector<std::thread> pool;
        try {
            for (int k = 0; k < workers; ++k) pool.emplace_back(work);
        } catch (const std::system_error&) {
            // The threads that did start finish the file.
        }
        if (pool.empty()) return fail("cannot start a thread to compress it");
        {
            std::unique_lock<std::mutex> held(lock);
            for (int c = 0; c < chunks && ok; ++c) {
                Slot& slot = ring[static_cast<size_t>(c % slots)];
                filled.wait(held, [&] { return stop || slot.chunk == c; });
                if (stop) break;
                std::vector<unsigned char> bytes = std::move(slot.bytes);
                held.unlock();
                write_chunk(c, bytes);
                held.lock();
                slot.bytes = std::move(bytes);
                slot.chunk = -1;
                written = c + 1;
                emptied.notify_all();
            }
            stop = true;
            emptied.notify_all();
        }
        for (std::thread& t : pool) t.join();
        if (no_memory) return fail("out of memory");
    }
    if (!ok) return fail("chunk");
    exr_result_t done = exr_finish(&ctx);
    ctx = nullptr;
    if (done != EXR_ERR_SUCCESS) return fail("finishing it");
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

bool write_image(const std::string& path, const Image& image, std::string& error, int threads) {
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
              : ext == ".exr" ? write_exr(tmp.string(), image, threads, error)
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
