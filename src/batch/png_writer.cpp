// phong batch's PNG writer (png_writer.h).
#include "batch/png_writer.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

#include <libdeflate.h>

namespace phong::batch {

namespace {

// RFC 1951 3.2.5: the length codes 257..285, their base lengths and extra bits.
constexpr std::array<std::uint16_t, 29> kLengthBase = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                                       31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
constexpr std::array<std::uint8_t, 29> kLengthExtra = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                                       2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
// RFC 1951 3.2.7: the order in which the code length code's lengths are sent.
constexpr std::array<std::uint8_t, 19> kCodeLengthOrder = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};

constexpr int kLitLenSymbols = 286;
constexpr int kEndOfBlock = 256;
constexpr std::size_t kMaxMatch = 258;

// Per match length 3..258, its code (index into kLengthBase) — 258 has code 285 of its own.
struct LengthCodes {
  std::array<std::uint8_t, kMaxMatch + 1> code{};
  constexpr LengthCodes() {
    for (std::size_t l = 3; l <= kMaxMatch; ++l) {
      int k = 0;
      while (k + 1 < 29 && kLengthBase[k + 1] <= l) ++k;
      code[l] = static_cast<std::uint8_t>(k);
    }
  }
};
constexpr LengthCodes kLengthCodes;

// Huffman code lengths for the symbols' frequencies (0: unused), none longer than maxBits, and a complete code
// (the Kraft sum exactly 1: zlib's inflate rejects an incomplete one but for a lone distance code). At least two
// symbols get a code: a symbol that is never used may be given one.
std::vector<std::uint8_t> huffmanLengths(std::vector<std::uint32_t> freq, int maxBits) {
  const int n = static_cast<int>(freq.size());
  for (int s = 0, used = static_cast<int>(std::count_if(freq.begin(), freq.end(), [](auto f) { return f > 0; }));
       used < 2 && s < n; ++s)
    if (freq[s] == 0) freq[s] = 1, ++used;
  std::vector<int> symbols;  // the used symbols, least frequent first (ties by symbol: deterministic)
  for (int s = 0; s < n; ++s)
    if (freq[s] > 0) symbols.push_back(s);
  std::stable_sort(symbols.begin(), symbols.end(), [&](int a, int b) { return freq[a] < freq[b]; });
  const int m = static_cast<int>(symbols.size());

  // The tree by the two-queue method (the leaves sorted, the internal nodes made in increasing weight).
  std::vector<std::uint64_t> weight(2 * m - 1);
  std::vector<int> parent(2 * m - 1, -1);
  for (int i = 0; i < m; ++i) weight[i] = freq[symbols[i]];
  int leaf = 0, inner = m;
  auto smallest = [&](int next) { return leaf < m && (inner >= next || weight[leaf] <= weight[inner]) ? leaf++ : inner++; };
  for (int next = m; next < 2 * m - 1; ++next) {
    const int a = smallest(next), b = smallest(next);
    weight[next] = weight[a] + weight[b];
    parent[a] = parent[b] = next;
  }
  std::vector<int> depth(2 * m - 1, 0);
  std::vector<int> count(2 * m + 1, 0);  // leaves per depth
  for (int i = 2 * m - 3; i >= 0; --i) depth[i] = depth[parent[i]] + 1;
  for (int i = 0; i < m; ++i) ++count[depth[i]];

  // Lengths over maxBits: every such leaf moved up to maxBits, then codes split until the Kraft sum is 1 again
  // (each step takes one code off maxBits and moves one shorter code a level down; miniz's method).
  std::vector<int> perLength(maxBits + 1, 0);
  for (int d = 1; d < static_cast<int>(count.size()); ++d) perLength[std::min(d, maxBits)] += count[d];
  std::uint64_t kraft = 0;
  for (int d = 1; d <= maxBits; ++d) kraft += static_cast<std::uint64_t>(perLength[d]) << (maxBits - d);
  while (kraft > (std::uint64_t{1} << maxBits)) {
    --perLength[maxBits];
    for (int d = maxBits - 1; d > 0; --d)
      if (perLength[d] > 0) {
        --perLength[d];
        perLength[d + 1] += 2;
        break;
      }
    --kraft;
  }
  // The longest codes to the least frequent symbols.
  std::vector<std::uint8_t> lengths(n, 0);
  int i = 0;
  for (int d = maxBits; d > 0; --d)
    for (int k = 0; k < perLength[d]; ++k) lengths[symbols[i++]] = static_cast<std::uint8_t>(d);
  return lengths;
}

// The canonical codes of RFC 1951 3.2.2 for the lengths, bit-reversed: deflate sends a code's first bit first,
// and the writer fills its bytes from the least significant bit.
std::vector<std::uint16_t> canonicalCodes(const std::vector<std::uint8_t>& lengths) {
  std::array<int, 16> perLength{};
  for (const auto l : lengths) ++perLength[l];
  perLength[0] = 0;
  std::array<int, 16> next{};
  for (int bits = 1, code = 0; bits < 16; ++bits) next[bits] = code = (code + perLength[bits - 1]) << 1;
  std::vector<std::uint16_t> codes(lengths.size(), 0);
  for (std::size_t s = 0; s < lengths.size(); ++s) {
    const int l = lengths[s];
    if (l == 0) continue;
    const unsigned code = static_cast<unsigned>(next[l]++);
    unsigned reversed = 0;
    for (int b = 0; b < l; ++b) reversed |= ((code >> b) & 1u) << (l - 1 - b);
    codes[s] = static_cast<std::uint16_t>(reversed);
  }
  return codes;
}

// Bits into a buffer with at least 8 bytes of room past what has been written.
class BitWriter {
 public:
  explicit BitWriter(std::uint8_t* out) : out_(out) {}
  // value's low `bits` bits (at most 32 − 7 at a time between flushes, with flush after each put of that many).
  void put(std::uint32_t value, int bits) {
    buffer_ |= static_cast<std::uint64_t>(value) << count_;
    count_ += bits;
  }
  void flush() {
    std::memcpy(out_ + pos_, &buffer_, 8);
    pos_ += count_ >> 3;
    buffer_ = count_ >= 64 ? 0 : buffer_ >> (count_ & ~7);
    count_ &= 7;
  }
  // Flushed, with the last partial byte counted: the bytes written.
  std::size_t finish() {
    flush();
    return pos_ + (count_ > 0 ? 1 : 0);
  }

 private:
  std::uint8_t* out_;
  std::size_t pos_ = 0;
  std::uint64_t buffer_ = 0;
  int count_ = 0;
};

// Where the run of `b` that starts at data[i] ends: the first index ≥ i whose byte is not b (or size).
std::size_t runEnd(const std::uint8_t* data, std::size_t i, std::size_t size, std::uint8_t b) {
  const std::uint64_t pattern = 0x0101010101010101ull * b;
  for (; i + 8 <= size; i += 8) {
    std::uint64_t word;
    std::memcpy(&word, data + i, 8);
    if (const std::uint64_t diff = word ^ pattern) return i + static_cast<std::size_t>(std::countr_zero(diff) / 8);
  }
  while (i < size && data[i] == b) ++i;
  return i;
}

std::uint64_t load64(const std::uint8_t* p) {
  std::uint64_t word;
  std::memcpy(&word, p, 8);
  return word;
}

// The first p ≥ i (i ≥ 1) where a match can start: data[p − 1, p + 3) one byte repeated (a run of at least 3
// after the byte before it); size if there is none. Eight positions at a time: byte k of x is 0 where the
// four bytes from p − 1 + k are equal, and the lowest zero byte of x is the lowest byte that the borrow
// trick flags (flags above it may be wrong, never below).
std::size_t nextRun(const std::uint8_t* data, std::size_t i, std::size_t size) {
  constexpr std::uint64_t kOnes = 0x0101010101010101ull, kHighs = 0x8080808080808080ull;
  for (; i + 10 <= size; i += 8) {
    const std::uint64_t a = load64(data + i - 1), b = load64(data + i), c = load64(data + i + 1), d = load64(data + i + 2);
    const std::uint64_t x = (a ^ b) | (b ^ c) | (c ^ d);
    if (const std::uint64_t zero = (x - kOnes) & ~x & kHighs) return i + static_cast<std::size_t>(std::countr_zero(zero) / 8);
  }
  for (; i + 2 < size; ++i)
    if (data[i - 1] == data[i] && data[i] == data[i + 1] && data[i + 1] == data[i + 2]) return i;
  return size;
}

// A stretch of the stream: `literals` bytes as they are, then a run of `run` more copies of the last of them
// (0: none), cut into matches of at most 258 and a remainder of 1 or 2 literals.
struct Segment {
  std::uint32_t literals, run;
};

// The matches and literals a run of `length` is sent as: f(l) per match of length l, then the literals left.
template <class Match>
std::size_t forEachMatch(std::size_t length, Match&& f) {
  for (; length >= 3; length -= std::min(length, kMaxMatch)) f(std::min(length, kMaxMatch));
  return length;
}

void appendBigEndian(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
}

void appendChunk(std::vector<std::uint8_t>& out, const char type[4], const std::uint8_t* data, std::size_t size) {
  appendBigEndian(out, static_cast<std::uint32_t>(size));
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data, data + size);
  appendBigEndian(out, libdeflate_crc32(0, out.data() + start, size + 4));
}

}  // namespace

std::vector<std::uint8_t> zlibRle(const std::uint8_t* data, std::size_t size) {
  // The stream cut into segments, with the literal/length symbols' frequencies.
  std::vector<Segment> segments;
  std::vector<std::uint32_t> freq(kLitLenSymbols, 0);
  for (std::size_t i = 0; i < size;) {
    const std::size_t p = nextRun(data, std::max<std::size_t>(i, 1), size);
    for (std::size_t j = i; j < p; ++j) ++freq[data[j]];
    if (p == size) {
      segments.push_back({static_cast<std::uint32_t>(p - i), 0});
      break;
    }
    const std::uint8_t b = data[p - 1];
    const std::size_t end = runEnd(data, p, size, b);
    segments.push_back({static_cast<std::uint32_t>(p - i), static_cast<std::uint32_t>(end - p)});
    freq[b] += static_cast<std::uint32_t>(forEachMatch(end - p, [&](std::size_t l) { ++freq[257 + kLengthCodes.code[l]]; }));
    i = end;
  }
  freq[kEndOfBlock] = 1;

  const std::vector<std::uint8_t> litLengths = huffmanLengths(freq, 15);
  const std::vector<std::uint16_t> litCodes = canonicalCodes(litLengths);
  int hlit = kLitLenSymbols;
  while (hlit > 257 && litLengths[hlit - 1] == 0) --hlit;
  // One distance code, 0 (distance 1), of one bit: RFC 1951 3.2.7's rule for a lone distance code.
  std::vector<std::uint8_t> sequence(litLengths.begin(), litLengths.begin() + hlit);
  sequence.push_back(1);
  std::vector<std::uint32_t> clFreq(19, 0);
  for (const auto l : sequence) ++clFreq[l];
  const std::vector<std::uint8_t> clLengths = huffmanLengths(clFreq, 7);
  const std::vector<std::uint16_t> clCodes = canonicalCodes(clLengths);
  int hclen = 19;
  while (hclen > 4 && clLengths[kCodeLengthOrder[hclen - 1]] == 0) --hclen;

  // Room for the worst: every byte a 15-bit literal, the header, the checksum and the writer's 8 bytes (a
  // rendered view's stream is a tenth of this). The buffer is the thread's, kept from one image to the next
  // (zeroed only when it grows): allocated per image, its pages were faulted in again every time (the
  // kernel's share of a batch's encoding, docs/batch.md).
  const std::size_t capacity = 2 + size * 2 + 512 + 4 + 8;
  thread_local std::vector<std::uint8_t> buffer;
  if (buffer.size() < capacity) buffer.resize(capacity);
  std::uint8_t* const out = buffer.data();
  out[0] = 0x78;  // deflate, 32 KiB window
  out[1] = 0x01;  // the fastest level's flag; (0x78·256 + 0x01) is a multiple of 31
  BitWriter bits(out + 2);
  bits.put(1, 1);  // BFINAL
  bits.put(2, 2);  // dynamic Huffman codes
  bits.put(static_cast<std::uint32_t>(hlit - 257), 5);
  bits.put(0, 5);  // HDIST − 1
  bits.put(static_cast<std::uint32_t>(hclen - 4), 4);
  bits.flush();
  for (int i = 0; i < hclen; ++i) {
    bits.put(clLengths[kCodeLengthOrder[i]], 3);
    bits.flush();
  }
  for (const auto l : sequence) {
    bits.put(clCodes[l], clLengths[l]);
    bits.flush();
  }
  auto literal = [&](std::uint8_t b) { bits.put(litCodes[b], litLengths[b]); };
  const std::uint8_t* next = data;
  for (const Segment& segment : segments) {
    const std::uint8_t* const end = next + segment.literals;
    for (; next + 3 <= end; next += 3) {  // three codes of at most 15 bits fit the writer between flushes
      literal(next[0]);
      literal(next[1]);
      literal(next[2]);
      bits.flush();
    }
    for (; next < end; ++next) literal(*next);
    bits.flush();
    if (segment.run == 0) continue;
    const std::uint8_t b = next[-1];
    const std::size_t left = forEachMatch(segment.run, [&](std::size_t l) {
      const int code = kLengthCodes.code[l];
      bits.put(litCodes[257 + code], litLengths[257 + code]);
      bits.put(static_cast<std::uint32_t>(l - kLengthBase[code]), kLengthExtra[code]);
      bits.put(0, 1);  // distance code 0
      bits.flush();
    });
    for (std::size_t k = 0; k < left; ++k) literal(b);
    bits.flush();
    next += segment.run;
  }
  bits.put(litCodes[kEndOfBlock], litLengths[kEndOfBlock]);
  std::size_t n = 2 + bits.finish();
  const std::uint32_t adler = libdeflate_adler32(1, data, size);
  for (int shift = 24; shift >= 0; shift -= 8) out[n++] = static_cast<std::uint8_t>(adler >> shift);
  return std::vector<std::uint8_t>(out, out + n);
}

std::vector<std::uint8_t> writePng(const std::uint8_t* rows, int width, int height, int bitDepth, int colorType) {
  const std::size_t channels = colorType == 2 ? 3 : 1;
  const std::size_t bpp = channels * static_cast<std::size_t>(bitDepth / 8);  // bytes per pixel: Sub's distance
  const std::size_t rowBytes = static_cast<std::size_t>(width) * bpp;
  const std::size_t filteredSize = static_cast<std::size_t>(height) * (rowBytes + 1);
  // The thread's, kept from one image to the next (as zlibRle's); every byte is written below.
  thread_local std::vector<std::uint8_t> filtered;
  if (filtered.size() < filteredSize) filtered.resize(filteredSize);
  std::vector<std::uint8_t> bigEndian(bitDepth == 16 ? rowBytes : 0);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = rows + static_cast<std::size_t>(y) * rowBytes;
    if (bitDepth == 16) {  // PNG's samples are big-endian
      for (std::size_t x = 0; x < rowBytes; x += 2) {
        bigEndian[x] = row[x + 1];
        bigEndian[x + 1] = row[x];
      }
      row = bigEndian.data();
    }
    std::uint8_t* out = filtered.data() + static_cast<std::size_t>(y) * (rowBytes + 1);
    out[0] = 1;  // Sub: each byte less the byte bpp to its left (0 left of the row)
    for (std::size_t x = 0; x < std::min(bpp, rowBytes); ++x) out[1 + x] = row[x];
    for (std::size_t x = bpp; x < rowBytes; ++x) out[1 + x] = static_cast<std::uint8_t>(row[x] - row[x - bpp]);
  }
  const std::vector<std::uint8_t> idat = zlibRle(filtered.data(), filteredSize);

  std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  png.reserve(8 + 25 + idat.size() + 12 + 12);
  std::uint8_t ihdr[13];
  for (int i = 0; i < 4; ++i) {
    ihdr[i] = static_cast<std::uint8_t>(static_cast<std::uint32_t>(width) >> (24 - 8 * i));
    ihdr[4 + i] = static_cast<std::uint8_t>(static_cast<std::uint32_t>(height) >> (24 - 8 * i));
  }
  ihdr[8] = static_cast<std::uint8_t>(bitDepth);
  ihdr[9] = static_cast<std::uint8_t>(colorType);
  ihdr[10] = ihdr[11] = ihdr[12] = 0;  // deflate, adaptive filtering (the five filters), no interlace
  appendChunk(png, "IHDR", ihdr, sizeof ihdr);
  appendChunk(png, "IDAT", idat.data(), idat.size());
  appendChunk(png, "IEND", nullptr, 0);
  return png;
}

}  // namespace phong::batch
