// image_io's writers, each file read back with OpenImageIO and compared with the float image it
// came from: PNG (8-bit sRGB, codes from the formula), OpenEXR (linear floats bit for bit, AOV
// channels, the crop's data and display windows, the same image for any thread count, chunks laid
// out as OpenEXR's own reader expects them), and TIFF, JPEG and HDR through the plugin.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <set>

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <openexr.h>

#include "runtime/render/image_io.h"
#include "tests/test_util.h"

namespace {

using namespace mortar;
using mortar::test::TempDir;

// sRGB's encoding as its standard writes it (IEC 61966-2-1), then rounded to 8 bits.
int srgb_code(float v) {
    float x = v > 0 ? (v < 1 ? v : 1) : 0;
    float e = x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
    return static_cast<int>(std::lround(e * 255.0f));
}

render::Image image_of(int w, int h, const std::vector<float>& rgb) {
    render::Image img;
    img.width = img.full_width = w;
    img.height = img.full_height = h;
    img.rgb.assign(rgb.begin(), rgb.end());
    return img;
}

// A smooth colour ramp with values below 0 and above 1 at its ends.
render::Image ramp(int w, int h) {
    std::vector<float> rgb;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            rgb.push_back(-0.1f + 1.2f * static_cast<float>(x) / static_cast<float>(w - 1));
            rgb.push_back(static_cast<float>(y) / static_cast<float>(h - 1));
            rgb.push_back(0.25f * static_cast<float>(x + y) / static_cast<float>(w + h));
        }
    return image_of(w, h, rgb);
}

struct Read {
    OIIO::ImageSpec spec;
    std::vector<float> pixels;  // as floats (8-bit codes are scaled to [0, 1])
    std::vector<uint8_t> codes;
};

Read read_back(const std::string& path, bool eight_bit) {
    Read r;
    auto in = OIIO::ImageInput::open(path);
    EXPECT_TRUE(in) << path << ": " << OIIO::geterror();
    if (!in) return r;
    r.spec = in->spec();
    const size_t n = static_cast<size_t>(r.spec.width) * static_cast<size_t>(r.spec.height) *
                     static_cast<size_t>(r.spec.nchannels);
    if (eight_bit) {
        r.codes.resize(n);
        EXPECT_TRUE(in->read_image(0, 0, 0, r.spec.nchannels, OIIO::TypeDesc::UINT8, r.codes.data())) << in->geterror();
    } else {
        r.pixels.resize(n);
        EXPECT_TRUE(in->read_image(0, 0, 0, r.spec.nchannels, OIIO::TypeDesc::FLOAT, r.pixels.data())) << in->geterror();
    }
    return r;
}

std::vector<std::string> files_in(const TempDir& dir) {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir.path)) names.push_back(e.path().filename().string());
    return names;
}

TEST(ImageIo, PngHoldsTheSrgbCodesOfTheFormula) {
    TempDir dir;
    // Every 97th float in [0, 1], and around each value whose code is a half-way point (k + 0.5)
    // 64 floats either side, where a table that rounds differently from the formula would show.
    std::vector<float> values;
    for (uint32_t bits = 0; bits <= std::bit_cast<uint32_t>(1.0f); bits += 97) values.push_back(std::bit_cast<float>(bits));
    for (int k = 0; k < 255; ++k) {
        double e = (k + 0.5) / 255.0;
        double lin = e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
        uint32_t mid = std::bit_cast<uint32_t>(static_cast<float>(lin));
        for (uint32_t b = mid - 64; b <= mid + 64; ++b) values.push_back(std::bit_cast<float>(b));
    }
    for (float v : {-1.0f, -0.0f, 0.0f, 1.0f, 1.5f, 1e30f, std::nanf("")}) values.push_back(v);
    const int w = 1024, h = static_cast<int>((values.size() + 3 * w - 1) / (3 * w));
    values.resize(static_cast<size_t>(w) * static_cast<size_t>(h) * 3, 0.5f);
    render::Image img = image_of(w, h, values);
    std::string path = dir.file("codes.png"), error;
    ASSERT_TRUE(render::write_image(path, img, error)) << error;
    Read r = read_back(path, true);
    ASSERT_EQ(r.spec.width, w);
    ASSERT_EQ(r.spec.height, h);
    ASSERT_EQ(r.spec.nchannels, 3);
    EXPECT_EQ(r.spec.format, OIIO::TypeDesc::UINT8);
    EXPECT_EQ(r.spec.get_string_attribute("oiio:ColorSpace"), "sRGB");
    size_t wrong = 0;
    for (size_t k = 0; k < values.size(); ++k)
        if (r.codes[k] != srgb_code(values[k]) && wrong++ < 10)
            ADD_FAILURE() << "value " << values[k] << " (bits " << std::bit_cast<uint32_t>(values[k]) << "): code "
                          << int(r.codes[k]) << ", the formula says " << srgb_code(values[k]);
    EXPECT_EQ(wrong, 0u);
}

TEST(ImageIo, EncodedPngIsTheSameImageAsTheFile) {
    TempDir dir;
    render::Image img = ramp(37, 23);
    img.x = 5;  // a crop keeps its origin in the frame (PNG has no display window)
    img.y = 9;
    img.full_width = 50;
    img.full_height = 40;
    std::vector<unsigned char> png;
    std::string error, path = dir.file("ramp.png");
    ASSERT_TRUE(render::encode_png(img, png, error)) << error;
    ASSERT_TRUE(render::write_image(path, img, error)) << error;
    std::ofstream(dir.file("memory.png"), std::ios::binary).write(reinterpret_cast<const char*>(png.data()),
                                                                  static_cast<std::streamsize>(png.size()));
    Read a = read_back(path, true), b = read_back(dir.file("memory.png"), true);
    EXPECT_EQ(a.spec.x, 5);
    EXPECT_EQ(a.spec.y, 9);
    EXPECT_EQ(a.spec.get_string_attribute("oiio:ColorSpace"), "sRGB");
    ASSERT_EQ(a.codes.size(), img.rgb.size());
    EXPECT_EQ(a.codes, b.codes);
    for (size_t k = 0; k < img.rgb.size(); ++k) ASSERT_EQ(a.codes[k], srgb_code(img.rgb[k])) << k;
}

// The PNG's chunks in order, each with its contents (IDAT's left out).
std::vector<std::pair<std::string, std::string>> png_chunks(const std::string& bytes) {
    std::vector<std::pair<std::string, std::string>> chunks;
    for (size_t at = 8; at + 12 <= bytes.size();) {
        auto byte = [&](size_t k) { return static_cast<uint32_t>(static_cast<unsigned char>(bytes[at + k])); };
        uint32_t n = byte(0) << 24 | byte(1) << 16 | byte(2) << 8 | byte(3);
        std::string type = bytes.substr(at + 4, 4);
        if (type != "IDAT") chunks.emplace_back(type, bytes.substr(at + 8, n));
        at += 12 + n;
    }
    return chunks;
}

TEST(ImageIo, PngSaysSrgbAndTheCropsOrigin) {
    TempDir dir;
    render::Image img = ramp(16, 8);
    img.x = 3;
    img.y = 258;
    std::string path = dir.file("c.png"), error;
    ASSERT_TRUE(render::write_image(path, img, error)) << error;
    auto chunks = png_chunks(mortar::test::slurp(path));
    using namespace std::string_literals;
    // The sRGB chunk (absolute colorimetric, as OpenImageIO wrote it) with the gAMA (1/2.2 as
    // 45455) and cHRM (D65 white, the Rec. 709 primaries, times 100000) that PNG's specification
    // pairs with it; oFFs in pixels; the colour space as text.
    std::vector<std::pair<std::string, std::string>> want{
        {"IHDR", "\0\0\0\x10\0\0\0\x08\x08\x02\0\0\0"s},
        {"gAMA", "\0\0\xb1\x8f"s},
        {"sRGB", "\x03"s},
        {"cHRM", "\0\0\x7a\x26\0\0\x80\x84\0\0\xfa\0\0\0\x80\xe8\0\0\x75\x30\0\0\xea\x60\0\0\x3a\x98\0\0\x17\x70"s},
        {"oFFs", "\0\0\0\x03\0\0\x01\x02\0"s},
        {"tEXt", "oiio:ColorSpace\0sRGB"s},
        {"IEND", ""},
    };
    EXPECT_EQ(chunks, want);
}

TEST(ImageIo, ExrKeepsLinearFloatsAovsAndTheCropsWindows) {
    TempDir dir;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> any(-2.0f, 40.0f);
    render::Image img;
    img.width = 300;  // more rows than OpenEXR's chunks and threads, and a width no chunk divides
    img.height = 77;
    img.x = 41;
    img.y = 13;
    img.full_width = 400;
    img.full_height = 120;
    img.aov_names = {"coverage", "N.x", "N.y", "N.z"};
    for (int k = 0; k < img.width * img.height * 3; ++k) img.rgb.push_back(any(rng));
    for (int k = 0; k < img.width * img.height * 4; ++k) img.aov.push_back(any(rng));
    img.rgb[5] = 0.0f;
    img.rgb[6] = -0.0f;
    img.rgb[7] = 1e-40f;  // a denormal survives as it is
    std::string path = dir.file("crop.exr"), error;
    ASSERT_TRUE(render::write_image(path, img, error)) << error;
    EXPECT_EQ(files_in(dir), std::vector<std::string>{"crop.exr"});
    Read r = read_back(path, false);
    EXPECT_EQ(r.spec.format, OIIO::TypeDesc::FLOAT);
    EXPECT_EQ(r.spec.x, 41);
    EXPECT_EQ(r.spec.y, 13);
    EXPECT_EQ(r.spec.width, 300);
    EXPECT_EQ(r.spec.height, 77);
    EXPECT_EQ(r.spec.full_x, 0);
    EXPECT_EQ(r.spec.full_y, 0);
    EXPECT_EQ(r.spec.full_width, 400);
    EXPECT_EQ(r.spec.full_height, 120);
    EXPECT_EQ(r.spec.get_string_attribute("compression"), "zip");
    EXPECT_EQ(r.spec.get_string_attribute("oiio:ColorSpace"), "Linear");
    EXPECT_EQ(r.spec.get_string_attribute("DateTime").size(), 19u);  // "YYYY:MM:DD HH:MM:SS" (capDate)
    ASSERT_EQ(r.spec.nchannels, 7);
    // Every channel by name, whatever order the reader lists them in.
    const std::vector<std::string> wrote{"R", "G", "B", "coverage", "N.x", "N.y", "N.z"};
    std::vector<std::string> names(r.spec.channelnames.begin(), r.spec.channelnames.end());
    EXPECT_EQ(std::set<std::string>(names.begin(), names.end()), std::set<std::string>(wrote.begin(), wrote.end()));
    for (size_t c = 0; c < 7; ++c) {
        const size_t k = static_cast<size_t>(std::find(wrote.begin(), wrote.end(), names[c]) - wrote.begin());
        ASSERT_LT(k, wrote.size()) << names[c];
        for (size_t p = 0; p < static_cast<size_t>(img.width * img.height); ++p) {
            float want = k < 3 ? img.rgb[p * 3 + k] : img.aov[p * 4 + k - 3];
            ASSERT_EQ(std::bit_cast<uint32_t>(r.pixels[p * 7 + c]), std::bit_cast<uint32_t>(want))
                << "pixel " << p << " channel " << names[c];
        }
    }
}

TEST(ImageIo, ALargeExrIsWrittenWholeOnEveryRow) {
    // Enough rows that OpenEXR's threads each take several chunks, in whatever order they finish.
    TempDir dir;
    render::Image img = ramp(64, 1500);
    for (size_t k = 0; k < img.rgb.size(); ++k) img.rgb[k] += static_cast<float>(k % 1000) * 1e-3f;
    std::string path = dir.file("tall.exr"), error;
    ASSERT_TRUE(render::write_image(path, img, error)) << error;
    Read r = read_back(path, false);
    ASSERT_EQ(r.pixels.size(), img.rgb.size());
    for (size_t k = 0; k < img.rgb.size(); ++k) ASSERT_EQ(r.pixels[k], img.rgb[k]) << k;
}

// The sizes OpenEXR's own reader sees for each chunk of a one-part scanline file: the bytes stored
// and the bytes they unpack to (equal for a chunk stored uncompressed).
struct ExrChunks {
    int lines_per_chunk = 0;
    std::vector<std::pair<uint64_t, uint64_t>> sizes;
};

ExrChunks exr_chunks(const std::string& path) {
    ExrChunks out;
    exr_context_t ctx = nullptr;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    if (exr_start_read(&ctx, path.c_str(), &init) != EXR_ERR_SUCCESS) {
        ADD_FAILURE() << "OpenEXR cannot open " << path;
        return out;
    }
    int32_t count = 0;
    exr_attr_box2i_t data{};
    EXPECT_EQ(exr_get_scanlines_per_chunk(ctx, 0, &out.lines_per_chunk), EXR_ERR_SUCCESS);
    EXPECT_EQ(exr_get_chunk_count(ctx, 0, &count), EXR_ERR_SUCCESS);
    EXPECT_EQ(exr_get_data_window(ctx, 0, &data), EXR_ERR_SUCCESS);
    for (int32_t c = 0; c < count; ++c) {
        exr_chunk_info_t info{};
        EXPECT_EQ(exr_read_scanline_chunk_info(ctx, 0, data.min.y + c * out.lines_per_chunk, &info), EXR_ERR_SUCCESS);
        out.sizes.emplace_back(info.packed_size, info.unpacked_size);
    }
    exr_finish(&ctx);
    return out;
}

TEST(ImageIo, ExrChunksAreTheSameImageOnAnyThreadCount) {
    // 16-line chunks over 213 lines: 13 whole chunks and one of 5 lines. Chunks 0-3 are one colour
    // (they compress), 4-7 random bits (they do not, and are stored as they are), the rest a ramp.
    // Channels whose names sort between and around R, G and B, so the file's order is not ours.
    TempDir dir;
    std::mt19937 rng(11);
    render::Image img;
    img.width = 97;
    img.height = 213;
    img.x = 3;
    img.y = 30;
    img.full_width = 120;
    img.full_height = 250;
    img.aov_names = {"Z", "A", "Ga"};
    const size_t pixels = static_cast<size_t>(img.width * img.height);
    img.rgb.resize(pixels * 3);
    img.aov.resize(pixels * 3);
    for (size_t p = 0; p < pixels; ++p) {
        const size_t line = p / static_cast<size_t>(img.width);
        for (size_t c = 0; c < 3; ++c) {
            float rgb, aov;
            if (line < 64) {
                rgb = 0.25f * static_cast<float>(c + 1);
                aov = -1.5f;
            } else if (line < 128) {
                rgb = std::bit_cast<float>(static_cast<uint32_t>(rng()) & 0xBFFFFFFFu);  // finite, any sign
                aov = std::bit_cast<float>(static_cast<uint32_t>(rng()) & 0xBFFFFFFFu);
            } else {
                rgb = static_cast<float>(p % 1000) * 1e-3f + static_cast<float>(c);
                aov = static_cast<float>(line) - static_cast<float>(c);
            }
            img.rgb[p * 3 + c] = rgb;
            img.aov[p * 3 + c] = aov;
        }
    }
    const std::vector<std::string> wrote{"R", "G", "B", "Z", "A", "Ga"};
    for (int threads : {1, 2, 3, 16, 0}) {
        SCOPED_TRACE("threads " + std::to_string(threads));
        std::string path = dir.file("t" + std::to_string(threads) + ".exr"), error;
        ASSERT_TRUE(render::write_image(path, img, error, threads)) << error;
        Read r = read_back(path, false);
        EXPECT_EQ(r.spec.x, 3);
        EXPECT_EQ(r.spec.y, 30);
        EXPECT_EQ(r.spec.width, 97);
        EXPECT_EQ(r.spec.height, 213);
        EXPECT_EQ(r.spec.full_width, 120);
        EXPECT_EQ(r.spec.full_height, 250);
        EXPECT_EQ(r.spec.get_string_attribute("compression"), "zip");
        EXPECT_EQ(r.spec.get_string_attribute("DateTime").size(), 19u);
        ASSERT_EQ(r.spec.nchannels, 6);
        std::vector<std::string> names(r.spec.channelnames.begin(), r.spec.channelnames.end());
        EXPECT_EQ(std::set<std::string>(names.begin(), names.end()), std::set<std::string>(wrote.begin(), wrote.end()));
        size_t wrong = 0;
        for (size_t c = 0; c < 6; ++c) {
            const size_t k = static_cast<size_t>(std::find(wrote.begin(), wrote.end(), names[c]) - wrote.begin());
            ASSERT_LT(k, wrote.size()) << names[c];
            for (size_t p = 0; p < pixels; ++p) {
                float want = k < 3 ? img.rgb[p * 3 + k] : img.aov[p * 3 + k - 3];
                if (std::bit_cast<uint32_t>(r.pixels[p * 6 + c]) != std::bit_cast<uint32_t>(want) && wrong++ < 5)
                    ADD_FAILURE() << "pixel " << p << " channel " << names[c];
            }
        }
        EXPECT_EQ(wrong, 0u);
        ExrChunks chunks = exr_chunks(path);
        EXPECT_EQ(chunks.lines_per_chunk, 16);
        ASSERT_EQ(chunks.sizes.size(), 14u);
        for (size_t c = 0; c < 14; ++c) {
            const uint64_t lines = c < 13 ? 16 : 5;
            EXPECT_EQ(chunks.sizes[c].second, lines * 97 * 6 * 4) << "chunk " << c;
            if (c < 4) EXPECT_LT(chunks.sizes[c].first * 50, chunks.sizes[c].second) << "chunk " << c;
            else if (c < 8) EXPECT_EQ(chunks.sizes[c].first, chunks.sizes[c].second) << "chunk " << c;
            else EXPECT_LT(chunks.sizes[c].first, chunks.sizes[c].second) << "chunk " << c;
        }
    }
    EXPECT_EQ(files_in(dir).size(), 5u);
}

TEST(ImageIo, AOneLineExrAndAOnePixelExr) {
    TempDir dir;
    for (auto [w, h] : {std::pair{1, 1}, std::pair{700, 1}, std::pair{1, 40}}) {
        render::Image img = ramp(std::max(w, 2), std::max(h, 2));
        img = image_of(w, h, std::vector<float>(img.rgb.begin(), img.rgb.begin() + 3 * w * h));
        std::string path = dir.file(fmt::format("{}x{}.exr", w, h)), error;
        ASSERT_TRUE(render::write_image(path, img, error, 2)) << error;
        Read r = read_back(path, false);
        ASSERT_EQ(r.pixels.size(), img.rgb.size());
        for (size_t k = 0; k < img.rgb.size(); ++k) ASSERT_EQ(r.pixels[k], img.rgb[k]) << w << "x" << h << " " << k;
    }
}

// Every channel of a one-part scanline file through OpenEXR's own decoder (its core library's
// decoding pipeline, chunk by chunk), as the floats' bits by channel name; empty if it fails.
std::map<std::string, std::vector<uint32_t>> exr_decode(const std::string& path) {
    std::map<std::string, std::vector<uint32_t>> out;
    exr_context_t ctx = nullptr;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    if (exr_start_read(&ctx, path.c_str(), &init) != EXR_ERR_SUCCESS) {
        ADD_FAILURE() << "OpenEXR cannot open " << path;
        return out;
    }
    exr_attr_box2i_t data{};
    int lines = 0, count = 0;
    const exr_attr_chlist_t* channels = nullptr;
    EXPECT_EQ(exr_get_data_window(ctx, 0, &data), EXR_ERR_SUCCESS);
    EXPECT_EQ(exr_get_scanlines_per_chunk(ctx, 0, &lines), EXR_ERR_SUCCESS);
    EXPECT_EQ(exr_get_chunk_count(ctx, 0, &count), EXR_ERR_SUCCESS);
    EXPECT_EQ(exr_get_channels(ctx, 0, &channels), EXR_ERR_SUCCESS);
    const int w = data.max.x - data.min.x + 1, h = data.max.y - data.min.y + 1;
    for (int c = 0; c < channels->num_channels; ++c)
        out[channels->entries[c].name.str].assign(static_cast<size_t>(w) * static_cast<size_t>(h), 0);
    exr_decode_pipeline_t decoder{};  // all zero, as EXR_DECODE_PIPELINE_INITIALIZER is (which clang flags for its missing fields)
    bool ok = true;
    for (int k = 0; k < count && ok; ++k) {
        exr_chunk_info_t info{};
        ok = exr_read_scanline_chunk_info(ctx, 0, data.min.y + k * lines, &info) == EXR_ERR_SUCCESS;
        if (!ok) break;
        ok = (k == 0 ? exr_decoding_initialize(ctx, 0, &info, &decoder) : exr_decoding_update(ctx, 0, &info, &decoder)) ==
             EXR_ERR_SUCCESS;
        if (!ok) break;
        const size_t first = static_cast<size_t>(info.start_y - data.min.y) * static_cast<size_t>(w);
        for (int c = 0; c < decoder.channel_count; ++c) {
            exr_coding_channel_info_t& ch = decoder.channels[c];
            ch.decode_to_ptr = reinterpret_cast<uint8_t*>(out[ch.channel_name].data() + first);
            ch.user_pixel_stride = 4;
            ch.user_line_stride = 4 * w;
            ch.user_bytes_per_element = 4;
            ch.user_data_type = EXR_PIXEL_FLOAT;
        }
        if (k == 0) ok = exr_decoding_choose_default_routines(ctx, 0, &decoder) == EXR_ERR_SUCCESS;
        ok = ok && exr_decoding_run(ctx, 0, &decoder) == EXR_ERR_SUCCESS;
    }
    EXPECT_TRUE(ok) << "OpenEXR cannot decode " << path;
    exr_decoding_destroy(ctx, &decoder);
    exr_finish(&ctx);
    if (!ok) out.clear();
    return out;
}

TEST(ImageIo, EveryKindOfExrReadsBackTheSameThroughOpenImageIoAndOpenExr) {
    // Images that stress the chunks' compression: one colour (runs), random bits (nothing to
    // gain: stored), NaNs and infinities in a ramp, a line and a pixel, lines whose halves are too
    // long for a run a line back (32 KB), a crop with extra channels; 1, 2, 3 and 16 threads.
    struct Case {
        std::string name;
        render::Image image;
    };
    std::vector<Case> cases;
    std::mt19937 rng(21);
    auto fill = [&](int w, int h, int naov, auto&& value) {
        render::Image img;
        img.width = img.full_width = w;
        img.height = img.full_height = h;
        for (int a = 0; a < naov; ++a) img.aov_names.push_back(fmt::format("aov{}", a));
        for (int k = 0; k < w * h * 3; ++k) img.rgb.push_back(value(k));
        for (int k = 0; k < w * h * naov; ++k) img.aov.push_back(value(k + 7));
        return img;
    };
    cases.push_back({"constant", fill(1000, 40, 1, [](int k) { return k % 3 == 0 ? 0.18f : k % 3 == 1 ? 0.5f : 2.0f; })});
    std::fill(cases.back().image.aov.begin(), cases.back().image.aov.end(), -1.0f);
    cases.push_back({"random bits", fill(333, 50, 2, [&](int) { return std::bit_cast<float>(static_cast<uint32_t>(rng())); })});
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    cases.push_back({"nan and inf", fill(257, 35, 0, [&](int k) {
                         const float specials[] = {nan, -nan, inf, -inf, std::bit_cast<float>(0x7F800001u), -0.0f, 1e-45f};
                         return k % 5 == 0 ? specials[static_cast<size_t>(k / 5) % 7] : static_cast<float>(k % 640) / 64.0f;
                     })});
    cases.push_back({"one line", fill(4096, 1, 0, [](int k) { return static_cast<float>(k / 3) / 4096.0f; })});
    cases.push_back({"one pixel", fill(1, 1, 3, [](int k) { return static_cast<float>(k) - 3.5f; })});
    cases.push_back({"wide lines", fill(2800, 20, 3, [](int k) { return std::floor(static_cast<float>(k) / 512.0f); })});
    render::Image crop = ramp(150, 90);
    crop.x = 10;
    crop.y = 21;
    crop.full_width = 200;
    crop.full_height = 140;
    crop.aov_names = {"Z"};
    for (int k = 0; k < 150 * 90; ++k) crop.aov.push_back(k < 4000 ? 1.0f : static_cast<float>(k % 97));
    cases.push_back({"crop", crop});

    TempDir dir;
    for (const Case& c : cases)
        for (int threads : {1, 2, 3, 16}) {
            SCOPED_TRACE(fmt::format("{}, {} threads", c.name, threads));
            const render::Image& img = c.image;
            std::string path = dir.file("image.exr"), error;
            ASSERT_TRUE(render::write_image(path, img, error, threads)) << error;
            const size_t pixels = static_cast<size_t>(img.width) * static_cast<size_t>(img.height);
            const size_t naov = img.aov_names.size();
            // What each channel must hold, as bits.
            std::map<std::string, std::vector<uint32_t>> want;
            const char* rgb[3] = {"R", "G", "B"};
            for (size_t p = 0; p < pixels; ++p) {
                for (size_t k = 0; k < 3; ++k) want[rgb[k]].push_back(std::bit_cast<uint32_t>(img.rgb[p * 3 + k]));
                for (size_t a = 0; a < naov; ++a)
                    want[img.aov_names[a]].push_back(std::bit_cast<uint32_t>(img.aov[p * naov + a]));
            }
            EXPECT_TRUE(exr_decode(path) == want) << "OpenEXR's decoder read other bits";
            Read r = read_back(path, false);
            ASSERT_EQ(static_cast<size_t>(r.spec.nchannels), 3 + naov);
            EXPECT_EQ(r.spec.x, img.x);
            EXPECT_EQ(r.spec.y, img.y);
            EXPECT_EQ(r.spec.full_width, img.full_width);
            size_t wrong = 0;
            for (int ch = 0; ch < r.spec.nchannels; ++ch) {
                const std::vector<uint32_t>& bits = want[r.spec.channelnames[static_cast<size_t>(ch)]];
                ASSERT_EQ(bits.size(), pixels) << r.spec.channelnames[static_cast<size_t>(ch)];
                for (size_t p = 0; p < pixels; ++p)
                    wrong += std::bit_cast<uint32_t>(r.pixels[p * static_cast<size_t>(r.spec.nchannels) + static_cast<size_t>(ch)]) != bits[p];
            }
            EXPECT_EQ(wrong, 0u) << "OpenImageIO read other bits";
            if (c.name == "constant") {
                // Runs: each 16-line chunk of 4 channels (256 KB) in under 1 KB.
                ExrChunks chunks = exr_chunks(path);
                for (const auto& [stored, unpacked] : chunks.sizes) EXPECT_LT(stored * 250, unpacked);
            }
            if (c.name == "random bits") {
                ExrChunks chunks = exr_chunks(path);
                for (const auto& [stored, unpacked] : chunks.sizes) EXPECT_EQ(stored, unpacked);
            }
        }
}

TEST(ImageIo, TiffJpegAndHdrGoThroughOpenImageIo) {
    TempDir dir;
    render::Image img = ramp(48, 32);
    img.x = 4;
    img.y = 2;
    img.full_width = 60;
    img.full_height = 40;
    std::string error;
    // TIFF: 8-bit sRGB codes and the crop's origin, as PNG.
    ASSERT_TRUE(render::write_image(dir.file("a.tif"), img, error)) << error;
    Read tif = read_back(dir.file("a.tif"), true);
    EXPECT_EQ(tif.spec.format, OIIO::TypeDesc::UINT8);
    EXPECT_EQ(tif.spec.x, 4);
    EXPECT_EQ(tif.spec.full_width, 60);
    ASSERT_EQ(tif.codes.size(), img.rgb.size());
    for (size_t k = 0; k < img.rgb.size(); ++k) ASSERT_NEAR(tif.codes[k], srgb_code(img.rgb[k]), 1) << k;
    // JPEG: lossy, so close on average.
    ASSERT_TRUE(render::write_image(dir.file("a.jpg"), img, error)) << error;
    Read jpg = read_back(dir.file("a.jpg"), true);
    ASSERT_EQ(jpg.codes.size(), img.rgb.size());
    double err = 0;
    for (size_t k = 0; k < img.rgb.size(); ++k) err += std::abs(jpg.codes[k] - srgb_code(img.rgb[k]));
    EXPECT_LT(err / static_cast<double>(img.rgb.size()), 3.0);
    // Radiance HDR: linear, in RGBE's 8-bit mantissas under the pixel's largest channel's exponent
    // (steps of 1/256 of that power of two).
    render::Image bright = ramp(16, 8);
    for (float& v : bright.rgb) v = 0.5f + 4.0f * std::abs(v);
    ASSERT_TRUE(render::write_image(dir.file("a.hdr"), bright, error)) << error;
    Read hdr = read_back(dir.file("a.hdr"), false);
    ASSERT_EQ(hdr.pixels.size(), bright.rgb.size());
    for (size_t k = 0; k < bright.rgb.size(); ++k) {
        const float* px = &bright.rgb[k / 3 * 3];
        const float step = std::exp2(std::ceil(std::log2(std::max({px[0], px[1], px[2]})))) / 256.0f;
        ASSERT_NEAR(hdr.pixels[k], bright.rgb[k], step) << k;
    }
    EXPECT_EQ(files_in(dir).size(), 3u);
}

TEST(ImageIo, BadPathsGetAReasonAndLeaveNoFile) {
    TempDir dir;
    render::Image img = ramp(8, 8);
    struct Case {
        std::string path, message;
    } cases[] = {
        {dir.file("noext"), "has no extension"},
        {dir.file("x.unknownformat"), "no image format writes '.unknownformat' files"},
        {dir.file("missing/x.png"), "does not exist"},
        {dir.file("missing/x.exr"), "does not exist"},
    };
    for (const Case& c : cases) {
        std::string error;
        EXPECT_FALSE(render::write_image(c.path, img, error)) << c.path;
        EXPECT_NE(error.find(c.message), std::string::npos) << error;
    }
    // A target that is a folder: the temporary file is written, the rename fails, nothing is left.
    for (const char* name : {"folder.png", "folder.exr", "folder.tif"}) {
        std::filesystem::create_directory(dir.file(name));
        std::string error;
        EXPECT_FALSE(render::write_image(dir.file(name), img, error)) << name;
        EXPECT_NE(error.find("cannot move the image into place"), std::string::npos) << error;
    }
    // AOVs need OpenEXR.
    img.aov_names = {"coverage"};
    img.aov.assign(64, 1.0f);
    std::string error;
    EXPECT_FALSE(render::write_image(dir.file("aov.png"), img, error));
    EXPECT_NE(error.find("need an OpenEXR file"), std::string::npos) << error;
    std::set<std::string> left;
    for (const std::string& f : files_in(dir)) left.insert(f);
    EXPECT_EQ(left, (std::set<std::string>{"folder.png", "folder.exr", "folder.tif"}));
}

}  // namespace
