// phong batch's PNG writer (PNG 1.2, RFC 1950/1951): one IDAT, its zlib stream made by a DEFLATE encoder of
// its own that codes only literals and runs — a byte repeated, matches at distance 1 — with one dynamic Huffman
// block per image. A rendered view is mostly background and flat regions, which the Sub filter turns into long
// runs of one byte: those cost a few bits per 258 bytes here, where zlib and libdeflate hash every byte of them
// looking for matches (docs/performance.md, "Datasets", measures the alternatives). The checksums (CRC-32,
// Adler-32) are libdeflate's. encode.cpp's libpng writer is the reference the tests hold it to.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace phong::batch {

// A zlib stream (RFC 1950) of data[0, size): deflate (RFC 1951) with literals and distance-1 matches only.
// Deterministic: the same bytes for the same input.
std::vector<std::uint8_t> zlibRle(const std::uint8_t* data, std::size_t size);

// A PNG of `height` rows of `rowBytes` bytes each, `rows` row-major: bit depth 8 with colorType 2 (RGB) or
// bit depth 16 with colorType 0 (grey, the samples in the machine's byte order; PNG's are big-endian). Every
// row is filtered with Sub (bytesPerPixel apart), as encode.cpp's libpng writer does.
std::vector<std::uint8_t> writePng(const std::uint8_t* rows, int width, int height, int bitDepth, int colorType);

}  // namespace phong::batch
