// A fast zlib encoder for image chunks: one dynamic-Huffman deflate block, matches only at fixed
// distances the data's layout gives (no match search), so it runs at a few cycles a byte.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace mortar::render {

/// Compresses data into zlib streams (RFC 1950) holding one deflate block (RFC 1951) with Huffman
/// codes made for that data. The only back-references are runs that repeat the bytes a given
/// distance back (for an image's chunk: 2, a constant channel, and a line, the line above). On
/// OpenEXR's predicted float bytes, mostly noise to an LZ search, it takes a fifth of libdeflate
/// level 1's time for files 5% (the marble) to 32% (the smooth brick) larger; a constant image
/// still shrinks a few hundredfold through the runs. Any inflater decodes the streams. One object
/// per thread: it keeps its scratch space between calls.
class FastDeflate {
public:
    static constexpr size_t kMaxDistances = 4;

    /// The stream's size and the stream in `out`, or 0 (and `out` unspecified) if the stream would
    /// take `limit` bytes or more, or `n` is 4 GB or more. Runs are looked for at the first
    /// kMaxDistances `distances` (each 1 to 32768; others are ignored).
    size_t zlib_compress(const unsigned char* in, size_t n, std::span<const size_t> distances, size_t limit,
                         std::vector<unsigned char>& out);

private:
    struct Match {
        size_t at;
        uint32_t length;
        uint32_t which;  // the distance's place in the list
    };
    std::vector<Match> m_matches;
};

}  // namespace mortar::render
