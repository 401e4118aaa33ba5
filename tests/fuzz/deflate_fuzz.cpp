// libFuzzer target: FastDeflate on arbitrary bytes with distances taken from the input's first
// bytes; every stream must inflate (zlib's uncompress) to the input, and the size limit must hold.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <zlib.h>

#include "runtime/render/fast_deflate.h"

namespace {

[[noreturn]] void fail(const char* what, size_t size) {
    std::fprintf(stderr, "deflate_fuzz: %s (%zu bytes of data)\n", what, size);
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    // Byte 0: how many distances (0-4, and 5 gives an out-of-range one); then two bytes each.
    if (size < 1) return 0;
    std::vector<size_t> distances;
    size_t at = 1;
    const unsigned count = data[0] % 6;
    for (unsigned k = 0; k < count && at + 2 <= size; ++k, at += 2) {
        const size_t d = static_cast<size_t>(data[at]) | static_cast<size_t>(data[at + 1]) << 8;
        distances.push_back(k == 4 ? d + 32768 : d % 32768 + 1);
    }
    const unsigned char* in = data + at;
    const size_t n = size - at;

    static mortar::render::FastDeflate deflate;
    std::vector<unsigned char> stream;
    const size_t length = deflate.zlib_compress(in, n, distances, SIZE_MAX, stream);
    if (length == 0 || stream.size() != length) fail("no stream without a limit", n);
    std::vector<unsigned char> back(n + 1);
    uLongf out = back.size();
    if (uncompress(back.data(), &out, stream.data(), stream.size()) != Z_OK) fail("zlib cannot inflate the stream", n);
    if (out != n || !std::equal(in, in + n, back.begin())) fail("the stream inflates to other bytes", n);
    // The size is counted before writing: a limit of exactly that is refused.
    if (deflate.zlib_compress(in, n, distances, length, stream) != 0) fail("a stream as large as the limit", n);
    if (deflate.zlib_compress(in, n, distances, length + 1, stream) != length) fail("another size under a limit", n);
    return 0;
}
