// FastDeflate's zlib streams, decoded by zlib's uncompress and by libdeflate, on inputs chosen to
// break it: empty, one byte, one value, every value, noise, skewed counts that push a Huffman tree
// past 15 bits, runs at each distance, more than 64 KB; and its sizes against Shannon's bound.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <libdeflate.h>
#include <zlib.h>

#include "runtime/render/fast_deflate.h"

namespace {

using mortar::render::FastDeflate;
using Bytes = std::vector<unsigned char>;

// Compresses with no size limit, decodes with both inflaters and checks the bytes came back; returns
// the stream's size.
size_t round_trip(const Bytes& in, std::vector<size_t> distances = {2}) {
    FastDeflate deflate;
    Bytes stream;
    const size_t size = deflate.zlib_compress(in.data(), in.size(), distances, SIZE_MAX, stream);
    EXPECT_GT(size, 0u);
    EXPECT_EQ(stream.size(), size);
    if (size == 0) return 0;
    // The zlib header: deflate with a 32 KB window, no dictionary, a header check that divides by 31.
    EXPECT_EQ(stream[0] & 0x0F, 8);
    EXPECT_LE(stream[0] >> 4, 7);
    EXPECT_EQ(((stream[0] << 8) | stream[1]) % 31, 0);
    EXPECT_EQ(stream[1] & 0x20, 0);

    Bytes back(in.size() + 1);
    uLongf length = back.size();
    EXPECT_EQ(uncompress(back.data(), &length, stream.data(), stream.size()), Z_OK) << in.size() << " bytes";
    EXPECT_EQ(length, in.size());
    back.resize(std::min<size_t>(length, back.size()));
    EXPECT_TRUE(back == in) << "zlib decoded other bytes";

    libdeflate_decompressor* inflater = libdeflate_alloc_decompressor();
    Bytes again(in.size() + 1);
    size_t actual = 0;
    EXPECT_EQ(libdeflate_zlib_decompress(inflater, stream.data(), stream.size(), again.data(), again.size(), &actual),
              LIBDEFLATE_SUCCESS);
    libdeflate_free_decompressor(inflater);
    again.resize(std::min(actual, again.size()));
    EXPECT_TRUE(again == in) << "libdeflate decoded other bytes";
    return size;
}

// Bits per byte that no prefix code of the bytes' counts can beat (the order-0 entropy).
double entropy_bits(const Bytes& in) {
    std::vector<double> count(256, 0.0);
    for (unsigned char b : in) count[b] += 1;
    double bits = 0;
    for (double c : count)
        if (c > 0) bits -= c * std::log2(c / static_cast<double>(in.size()));
    return bits;
}

Bytes noise(size_t n, uint32_t seed) {
    std::mt19937 rng(seed);
    Bytes b(n);
    for (auto& v : b) v = static_cast<unsigned char>(rng());
    return b;
}

TEST(FastDeflate, EmptyAndOneByteInputsAreValidStreams) {
    round_trip({});
    round_trip({0});
    round_trip({255});
    round_trip({7, 7});
    round_trip({1, 2, 1, 2, 1});
}

TEST(FastDeflate, OneValueBecomesRunsAndEveryValueStaysLiterals) {
    // 1 MB of one byte: the first two literals, then runs of 258 at distance 2 (about 4000 matches
    // of a few bits each).
    Bytes same(1 << 20, 0x80);
    EXPECT_LT(round_trip(same), same.size() / 500);
    // Every value once, then the 256 values cycled (no byte equals the one 2 back).
    Bytes all(256);
    std::iota(all.begin(), all.end(), 0);
    round_trip(all);
    Bytes cycled;
    for (int k = 0; k < 300; ++k) cycled.insert(cycled.end(), all.begin(), all.end());
    // Eight bits each: a code of 256 equally common symbols cannot do better.
    const size_t size = round_trip(cycled);
    EXPECT_GE(size, cycled.size());
    EXPECT_LE(size, cycled.size() + 200);
}

TEST(FastDeflate, NoiseIsNotWorthItAndTheLimitIsExact) {
    const Bytes in = noise(200000, 5);
    FastDeflate deflate;
    Bytes out;
    const size_t size = deflate.zlib_compress(in.data(), in.size(), std::vector<size_t>{2}, SIZE_MAX, out);
    ASSERT_GT(size, in.size());  // 8 bits a byte and the header: no gain
    round_trip(in);
    // The limit is on the size counted before writing: size + 1 passes, size does not.
    EXPECT_EQ(deflate.zlib_compress(in.data(), in.size(), std::vector<size_t>{2}, size + 1, out), size);
    EXPECT_EQ(deflate.zlib_compress(in.data(), in.size(), std::vector<size_t>{2}, size, out), 0u);
    EXPECT_EQ(deflate.zlib_compress(in.data(), in.size(), std::vector<size_t>{2}, in.size(), out), 0u);
}

TEST(FastDeflate, SkewedCountsAreCodedInFifteenBitsNearTheirEntropy) {
    // Byte k appears fib(k + 1) times (k < 27): an unlimited Huffman code would be 26 bits deep.
    // With no distance to look at, every byte is a literal.
    std::vector<uint32_t> fib{1, 1};
    while (fib.size() < 27) fib.push_back(fib[fib.size() - 1] + fib[fib.size() - 2]);
    Bytes in;
    for (size_t k = 0; k < fib.size(); ++k) in.insert(in.end(), fib[k], static_cast<unsigned char>(k));
    std::mt19937 rng(9);
    std::shuffle(in.begin(), in.end(), rng);
    const double bound = entropy_bits(in) / 8;
    const size_t size = round_trip(in, {});
    EXPECT_GE(static_cast<double>(size), bound);
    // A Huffman code is within a bit a byte of the entropy; the 15-bit limit costs a little more.
    EXPECT_LE(static_cast<double>(size), bound + static_cast<double>(in.size()) * 0.15 + 200) << "entropy " << bound;
}

TEST(FastDeflate, RunsAtEachDistanceAreFound) {
    // A line of noise repeated: with its length among the distances, each copy is runs; without, noise.
    const size_t line = 3000;
    const Bytes one = noise(line, 3);
    Bytes in;
    for (int k = 0; k < 40; ++k) in.insert(in.end(), one.begin(), one.end());
    const size_t with_row = round_trip(in, {2, line});
    const size_t without = round_trip(in, {2});
    // The first line as literals and 39 lines of 258-byte runs (about 15 bits each) against
    // literals alone, which no prefix code brings under the bytes' entropy.
    EXPECT_LT(with_row, line + 39 * line / 258 * 2 + 300);
    EXPECT_GE(static_cast<double>(without), entropy_bits(in) / 8);
    // Distances at the format's ends, repeated and out of range (ignored), and none at all.
    round_trip(in, {1});
    round_trip(in, {32768, 32768, 2, 40000, 0});
    EXPECT_EQ(round_trip(in, {}), without);
    Bytes far = noise(32768, 4);
    far.insert(far.end(), far.begin(), far.begin() + 20000);
    EXPECT_LT(round_trip(far, {32768}), 32768 + 1000);
    // Runs that end at the last byte, and ones 1 to 9 bytes long between noise.
    Bytes tail = noise(1000, 6);
    tail.insert(tail.end(), 777, tail.back());
    round_trip(tail, {1, 2});
    Bytes shorts;
    std::mt19937 rng(8);
    for (int k = 0; k < 5000; ++k) {
        const unsigned char a = static_cast<unsigned char>(rng()), b = static_cast<unsigned char>(rng());
        for (unsigned r = 0, len = 1 + rng() % 9; r < len; ++r) shorts.push_back(r % 2 ? b : a);
    }
    round_trip(shorts, {2, 4, 6, 1});
}

TEST(FastDeflate, ChunksLargerThanTheWindowDecode) {
    // 3 MB of bytes like a predicted image's: mostly near 128, some noise, long flat stretches.
    std::mt19937 rng(12);
    std::normal_distribution<double> near(128.0, 6.0);
    Bytes in;
    while (in.size() < 3u << 20) {
        if (rng() % 2 == 0) in.insert(in.end(), 1 + rng() % 5000, 128);
        for (unsigned k = 0, len = 1 + rng() % 20000; k < len; ++k)
            in.push_back(static_cast<unsigned char>(std::clamp(near(rng), 0.0, 255.0)));
    }
    const size_t size = round_trip(in, {2, 24576});
    EXPECT_LT(static_cast<double>(size), entropy_bits(in) / 8);  // the flat stretches cost less than literals would
}

}  // namespace
