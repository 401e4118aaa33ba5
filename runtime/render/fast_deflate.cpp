// FastDeflate: zlib streams of one dynamic-Huffman deflate block, matches only at fixed distances.
// The format's facts (symbols, extra bits, the code-length alphabet and its order, canonical codes,
// the zlib header and Adler-32 trailer) are RFC 1951's and RFC 1950's.
#include "runtime/render/fast_deflate.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include <libdeflate.h>

namespace mortar::render {

namespace {

constexpr int kLitLenSymbols = 286;  // 0-255 literals, 256 end of block, 257-285 lengths
constexpr int kEndOfBlock = 256;
constexpr int kMaxBits = 15;          // longest literal/length or distance code
constexpr int kMaxCodeLengthBits = 7;  // longest code of the code-length alphabet
constexpr uint32_t kMinMatch = 4;      // shorter runs cost about what their literals do
constexpr uint32_t kMaxMatch = 258;
constexpr size_t kMaxDistance = 32768;

// Length symbols 257..285: the shortest length each stands for and its extra bits (RFC 1951 3.2.5).
constexpr std::array<uint16_t, 29> kLengthBase{3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                               31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
constexpr std::array<uint8_t, 29> kLengthExtra{0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                               2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
// The order in which the code-length alphabet's own lengths are sent.
constexpr std::array<uint8_t, 19> kCodeLengthOrder{16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};

// Length 3..258 -> (symbol index 0..28). Built once.
struct LengthTable {
    std::array<uint8_t, kMaxMatch + 1> index{};
    LengthTable() {
        for (int s = 0; s < 29; ++s) {
            const int last = s == 28 ? 258 : std::min(257, kLengthBase[s] + (1 << kLengthExtra[s]) - 1);
            for (int l = kLengthBase[s]; l <= last; ++l) index[static_cast<size_t>(l)] = static_cast<uint8_t>(s);
        }
    }
};
const LengthTable kLengths;

// The distance code for distance d (1..32768) and its extra bits and base (RFC 1951 3.2.5).
struct DistanceCode {
    int code;
    int extra;
    uint32_t base;
};
DistanceCode distance_code(size_t d) {
    for (int c = 0; c < 30; ++c) {
        const int extra = c < 4 ? 0 : (c - 2) / 2;
        const uint32_t base = c < 4 ? static_cast<uint32_t>(c + 1) : ((2u + (c & 1u)) << extra) + 1u;
        if (d < base + (1u << extra)) return {c, extra, base};
    }
    return {29, 13, 24577};
}

[[noreturn]] void broken(const char* what) {
    std::fprintf(stderr, "mortar: internal error in fast_deflate: %s\n", what);
    std::abort();
}

// Lengths of an optimal prefix code for freq[0, n) whose codes are at most max_bits long: a
// Huffman tree's depths (two queues over the symbols sorted by frequency), then the lengths over
// max_bits folded back as JPEG's annex K.3 does, which keeps the code complete. Unused symbols get
// 0. A lone used symbol gets a partner (so the code is complete for every inflater).
void code_lengths(const uint32_t* freq, int n, int max_bits, uint8_t* lengths) {
    std::array<uint16_t, kLitLenSymbols> sorted;
    int m = 0;
    for (int s = 0; s < n; ++s) {
        lengths[s] = 0;
        if (freq[s]) sorted[static_cast<size_t>(m++)] = static_cast<uint16_t>(s);
    }
    if (m == 0) return;
    if (m == 1) {
        lengths[sorted[0]] = 1;
        lengths[sorted[0] == 0 ? 1 : 0] = 1;
        return;
    }
    std::sort(sorted.begin(), sorted.begin() + m,
              [&](uint16_t a, uint16_t b) { return freq[a] != freq[b] ? freq[a] < freq[b] : a < b; });
    // Nodes 0..m-1 are the leaves in that order, m..2m-2 the internal nodes in the order they are
    // made, which is also the order of their weights.
    std::array<uint64_t, 2 * kLitLenSymbols> weight;
    std::array<uint16_t, 2 * kLitLenSymbols> parent;
    for (int k = 0; k < m; ++k) weight[static_cast<size_t>(k)] = freq[sorted[static_cast<size_t>(k)]];
    int leaf = 0, inner = m, made = m;
    auto smallest = [&] {
        if (leaf < m && (inner >= made || weight[static_cast<size_t>(leaf)] <= weight[static_cast<size_t>(inner)]))
            return leaf++;
        return inner++;
    };
    while (made < 2 * m - 1) {
        const int a = smallest(), b = smallest();
        weight[static_cast<size_t>(made)] = weight[static_cast<size_t>(a)] + weight[static_cast<size_t>(b)];
        parent[static_cast<size_t>(a)] = parent[static_cast<size_t>(b)] = static_cast<uint16_t>(made);
        ++made;
    }
    // Depths from the root down (a parent is always made after its children).
    std::array<uint16_t, 2 * kLitLenSymbols> depth;
    depth[static_cast<size_t>(2 * m - 2)] = 0;
    std::array<int, 2 * kLitLenSymbols> count{};  // leaves per depth
    int deepest = 0;
    for (int k = 2 * m - 3; k >= 0; --k) {
        depth[static_cast<size_t>(k)] = static_cast<uint16_t>(depth[parent[static_cast<size_t>(k)]] + 1);
        if (k < m) {
            ++count[depth[static_cast<size_t>(k)]];
            deepest = std::max(deepest, static_cast<int>(depth[static_cast<size_t>(k)]));
        }
    }
    // Two leaves at depth i go up: one to i - 1 (taking their parent's place) and one beside a leaf
    // at the deepest depth j < i - 1, which goes down to j + 1 with it. The Kraft sum stays 1.
    for (int i = deepest; i > max_bits; --i)
        while (count[static_cast<size_t>(i)] > 0) {
            int j = i - 2;
            while (j > 0 && count[static_cast<size_t>(j)] == 0) --j;
            if (j == 0) broken("no leaf to lengthen");
            count[static_cast<size_t>(i)] -= 2;
            count[static_cast<size_t>(i - 1)] += 1;
            count[static_cast<size_t>(j + 1)] += 2;
            count[static_cast<size_t>(j)] -= 1;
        }
    // The rarest symbols get the longest codes.
    int k = 0;
    for (int bits = std::min(deepest, max_bits); bits >= 1; --bits)
        for (int c = 0; c < count[static_cast<size_t>(bits)]; ++c)
            lengths[sorted[static_cast<size_t>(k++)]] = static_cast<uint8_t>(bits);
    if (k != m) broken("code lengths do not cover the symbols");
}

// Canonical codes for the lengths (RFC 1951 3.2.2), bit-reversed: deflate sends a code's first
// bit first and our writer fills from the low bit.
void canonical_codes(const uint8_t* lengths, int n, uint16_t* codes) {
    std::array<uint32_t, kMaxBits + 2> count{}, next{};
    for (int s = 0; s < n; ++s) ++count[lengths[s]];
    count[0] = 0;
    uint32_t code = 0;
    for (int bits = 1; bits <= kMaxBits; ++bits) {
        code = (code + count[static_cast<size_t>(bits - 1)]) << 1;
        next[static_cast<size_t>(bits)] = code;
    }
    for (int s = 0; s < n; ++s) {
        const int len = lengths[s];
        if (!len) {
            codes[s] = 0;
            continue;
        }
        uint32_t c = next[static_cast<size_t>(len)]++, reversed = 0;
        for (int b = 0; b < len; ++b, c >>= 1) reversed = (reversed << 1) | (c & 1u);
        codes[s] = static_cast<uint16_t>(reversed);
    }
}

// A token of the code-length alphabet: a length 0-15, or 16 (repeat the last 3-6 times), 17 (3-10
// zeros) or 18 (11-138 zeros) with its extra bits' value.
struct CodeLengthToken {
    uint8_t symbol;
    uint8_t extra;
};

int code_length_extra_bits(int symbol) { return symbol == 16 ? 2 : symbol == 17 ? 3 : symbol == 18 ? 7 : 0; }

std::vector<CodeLengthToken> run_length_code(const uint8_t* lengths, int n) {
    std::vector<CodeLengthToken> out;
    for (int i = 0; i < n;) {
        const uint8_t v = lengths[i];
        int run = 1;
        while (i + run < n && lengths[i + run] == v) ++run;
        i += run;
        if (v == 0) {
            while (run >= 11) {
                const int r = std::min(run, 138);
                out.push_back({18, static_cast<uint8_t>(r - 11)});
                run -= r;
            }
            if (run >= 3) {
                out.push_back({17, static_cast<uint8_t>(run - 3)});
                run = 0;
            }
        } else {
            out.push_back({v, 0});
            --run;
            while (run >= 3) {
                const int r = std::min(run, 6);
                out.push_back({16, static_cast<uint8_t>(r - 3)});
                run -= r;
            }
        }
        for (; run > 0; --run) out.push_back({v, 0});
    }
    return out;
}

inline uint64_t load64(const unsigned char* p) {
    uint64_t v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

// True if some byte of x is zero.
inline bool has_zero_byte(uint64_t x) { return ((x - 0x0101010101010101ull) & ~x & 0x8080808080808080ull) != 0; }

// How many bytes from `at` repeat those `distance` back (at most kMaxMatch, not past n).
inline uint32_t run_length(const unsigned char* in, size_t n, size_t at, size_t distance) {
    const size_t end = std::min(n, at + kMaxMatch);
    size_t k = at;
    for (; k + 8 <= end; k += 8) {
        const uint64_t x = load64(in + k) ^ load64(in + k - distance);
        if (x) return static_cast<uint32_t>(k - at) + static_cast<uint32_t>(std::countr_zero(x) / 8);
    }
    while (k < end && in[k] == in[k - distance]) ++k;
    return static_cast<uint32_t>(k - at);
}

// Bits into bytes from the low bit up. put() adds at most 64 - 8 bits between flushes; flush()
// stores 8 bytes at once, so the buffer has 8 bytes to spare at its end.
struct BitWriter {
    unsigned char* p;
    uint64_t bits = 0;
    unsigned count = 0;
    void put(uint32_t value, unsigned n) {
        bits |= static_cast<uint64_t>(value) << count;
        count += n;
    }
    void flush() {
        std::memcpy(p, &bits, sizeof bits);
        p += count >> 3;
        bits = (count & ~7u) == 64 ? 0 : bits >> (count & ~7u);
        count &= 7u;
    }
    void finish() {
        std::memcpy(p, &bits, sizeof bits);
        p += (count + 7) >> 3;
        bits = 0;
        count = 0;
    }
};

}  // namespace

size_t FastDeflate::zlib_compress(const unsigned char* in, size_t n, std::span<const size_t> distances, size_t limit,
                                  std::vector<unsigned char>& out) {
    if (n >= UINT32_MAX) return 0;  // the counts are 32-bit (an image chunk is far smaller)
    // The distances looked at, each once.
    std::array<size_t, kMaxDistances> dist{};
    std::array<DistanceCode, kMaxDistances> dcode{};
    size_t nd = 0;
    for (size_t d : distances)
        if (d >= 1 && d <= kMaxDistance && nd < kMaxDistances && std::find(dist.begin(), dist.begin() + nd, d) == dist.begin() + nd) {
            dcode[nd] = distance_code(d);
            dist[nd++] = d;
        }

    // Parse: runs at those distances, literals elsewhere, counted as they go. Eight bytes that
    // differ from those at every distance back cannot start a run, and are counted in bulk.
    m_matches.clear();
    std::array<std::array<uint32_t, 256>, 4> hist{};
    std::array<uint32_t, kLitLenSymbols> freq{};
    std::array<uint32_t, 30> dist_freq{};
    uint64_t extra_bits = 0;
    size_t i = 0;
    while (i < n) {
        if (i + 8 <= n) {
            const uint64_t v = load64(in + i);
            bool maybe = false;
            for (size_t k = 0; k < nd; ++k)
                maybe |= i >= dist[k] ? has_zero_byte(v ^ load64(in + i - dist[k])) : i + 8 > dist[k];
            if (!maybe) {
                ++hist[0][in[i]];
                ++hist[1][in[i + 1]];
                ++hist[2][in[i + 2]];
                ++hist[3][in[i + 3]];
                ++hist[0][in[i + 4]];
                ++hist[1][in[i + 5]];
                ++hist[2][in[i + 6]];
                ++hist[3][in[i + 7]];
                i += 8;
                continue;
            }
        }
        uint32_t best = 0;
        size_t which = 0;
        for (size_t k = 0; k < nd; ++k)
            if (i >= dist[k]) {
                const uint32_t run = run_length(in, n, i, dist[k]);
                if (run > best) {
                    best = run;
                    which = k;
                }
            }
        if (best >= kMinMatch) {
            m_matches.push_back({i, best, static_cast<uint32_t>(which)});
            const uint8_t s = kLengths.index[best];
            ++freq[static_cast<size_t>(257 + s)];
            ++dist_freq[static_cast<size_t>(dcode[which].code)];
            extra_bits += kLengthExtra[s] + static_cast<unsigned>(dcode[which].extra);
            i += best;
        } else {
            ++freq[in[i]];
            ++i;
        }
    }
    for (int b = 0; b < 256; ++b)
        freq[static_cast<size_t>(b)] += hist[0][static_cast<size_t>(b)] + hist[1][static_cast<size_t>(b)] +
                                        hist[2][static_cast<size_t>(b)] + hist[3][static_cast<size_t>(b)];
    freq[kEndOfBlock] = 1;

    // The codes, from the counts. With no matches the distance code is two unused one-bit codes,
    // so that it is complete for every inflater.
    std::array<uint8_t, kLitLenSymbols> lit_len;
    std::array<uint16_t, kLitLenSymbols> lit_code;
    code_lengths(freq.data(), kLitLenSymbols, kMaxBits, lit_len.data());
    canonical_codes(lit_len.data(), kLitLenSymbols, lit_code.data());
    std::array<uint8_t, 30> dist_len{};
    code_lengths(dist_freq.data(), 30, kMaxBits, dist_len.data());
    if (m_matches.empty()) dist_len[0] = dist_len[1] = 1;
    std::array<uint16_t, 30> dist_code;
    canonical_codes(dist_len.data(), 30, dist_code.data());
    int hlit = kLitLenSymbols;
    while (hlit > 257 && lit_len[static_cast<size_t>(hlit - 1)] == 0) --hlit;
    int hdist = 30;
    while (hdist > 1 && dist_len[static_cast<size_t>(hdist - 1)] == 0) --hdist;

    // The code lengths, run-length coded, and the code for that.
    std::array<uint8_t, kLitLenSymbols + 30> all_lengths;
    std::copy(lit_len.begin(), lit_len.begin() + hlit, all_lengths.begin());
    std::copy(dist_len.begin(), dist_len.begin() + hdist, all_lengths.begin() + hlit);
    const std::vector<CodeLengthToken> tokens = run_length_code(all_lengths.data(), hlit + hdist);
    std::array<uint32_t, 19> cl_freq{};
    for (const CodeLengthToken& t : tokens) ++cl_freq[t.symbol];
    std::array<uint8_t, 19> cl_len;
    std::array<uint16_t, 19> cl_code;
    code_lengths(cl_freq.data(), 19, kMaxCodeLengthBits, cl_len.data());
    canonical_codes(cl_len.data(), 19, cl_code.data());
    int hclen = 19;
    while (hclen > 4 && cl_len[kCodeLengthOrder[static_cast<size_t>(hclen - 1)]] == 0) --hclen;

    // The stream's exact size, before writing any of it.
    uint64_t bits = 3 + 5 + 5 + 4 + 3 * static_cast<uint64_t>(hclen);
    for (const CodeLengthToken& t : tokens)
        bits += static_cast<uint64_t>(cl_len[t.symbol]) + static_cast<uint64_t>(code_length_extra_bits(t.symbol));
    for (int s = 0; s < kLitLenSymbols; ++s)
        bits += static_cast<uint64_t>(freq[static_cast<size_t>(s)]) * lit_len[static_cast<size_t>(s)];
    for (int c = 0; c < 30; ++c)
        bits += static_cast<uint64_t>(dist_freq[static_cast<size_t>(c)]) * dist_len[static_cast<size_t>(c)];
    bits += extra_bits;
    const size_t size = 2 + static_cast<size_t>((bits + 7) / 8) + 4;
    if (size >= limit) return 0;

    out.resize(size + 8);
    out[0] = 0x78;  // deflate, 32 KB window
    out[1] = 0x01;  // fastest-compression flag, and (0x78 * 256 + 0x01) % 31 == 0
    BitWriter w{out.data() + 2};
    w.put(1, 1);  // the last block
    w.put(2, 2);  // dynamic Huffman codes
    w.put(static_cast<uint32_t>(hlit - 257), 5);
    w.put(static_cast<uint32_t>(hdist - 1), 5);
    w.put(static_cast<uint32_t>(hclen - 4), 4);
    w.flush();
    for (int k = 0; k < hclen; ++k) {
        w.put(cl_len[kCodeLengthOrder[static_cast<size_t>(k)]], 3);
        w.flush();
    }
    for (const CodeLengthToken& t : tokens) {
        w.put(cl_code[t.symbol], cl_len[t.symbol]);
        w.put(t.extra, static_cast<unsigned>(code_length_extra_bits(t.symbol)));
        w.flush();
    }
    // Literals three at a time (3 * 15 bits and 7 left over fit in the 64), then each match.
    std::array<uint32_t, 256> literal;  // code | length << 16
    for (int b = 0; b < 256; ++b)
        literal[static_cast<size_t>(b)] = lit_code[static_cast<size_t>(b)] | static_cast<uint32_t>(lit_len[static_cast<size_t>(b)]) << 16;
    auto put_literal = [&](unsigned char b) {
        const uint32_t e = literal[b];
        w.put(e & 0xFFFFu, e >> 16);
    };
    auto literals = [&](size_t from, size_t to) {
        for (; from + 3 <= to; from += 3) {
            put_literal(in[from]);
            put_literal(in[from + 1]);
            put_literal(in[from + 2]);
            w.flush();
        }
        for (; from < to; ++from) {
            put_literal(in[from]);
            w.flush();
        }
    };
    size_t at = 0;
    for (const Match& m : m_matches) {
        literals(at, m.at);
        const uint8_t s = kLengths.index[m.length];
        w.put(lit_code[static_cast<size_t>(257 + s)], lit_len[static_cast<size_t>(257 + s)]);
        w.put(m.length - kLengthBase[s], kLengthExtra[s]);
        const DistanceCode& d = dcode[m.which];
        w.put(dist_code[static_cast<size_t>(d.code)], dist_len[static_cast<size_t>(d.code)]);
        w.put(static_cast<uint32_t>(dist[m.which]) - d.base, static_cast<unsigned>(d.extra));
        w.flush();
        at = m.at + m.length;
    }
    literals(at, n);
    w.put(lit_code[kEndOfBlock], lit_len[kEndOfBlock]);
    w.finish();
    if (static_cast<size_t>(w.p - out.data()) != size - 4) broken("the stream is not the size it was counted at");
    const uint32_t adler = libdeflate_adler32(1, in, n);
    unsigned char* tail = w.p;
    tail[0] = static_cast<unsigned char>(adler >> 24);
    tail[1] = static_cast<unsigned char>(adler >> 16);
    tail[2] = static_cast<unsigned char>(adler >> 8);
    tail[3] = static_cast<unsigned char>(adler);
    out.resize(size);
    return size;
}

}  // namespace mortar::render
