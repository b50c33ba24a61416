// The files of a batch view, encoded in memory (src/batch/run.cpp writes them): PNG (8-bit RGB, 16-bit grey)
// by png_writer.h, PFM, NumPy .npy, and SHA-256 (OpenSSL) for the manifest.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace phong::batch {

using Bytes = std::vector<std::uint8_t>;

// The batch's PNGs: png_writer.h's (the Sub filter, literals and runs; docs/batch.md measures it).
Bytes encodePngRgb8(const std::uint8_t* rgb, int width, int height);
Bytes encodePngGrey16(const std::uint16_t* grey, int width, int height);

// The same images through libpng (zlib at `level`, the Sub filter): the reference png_writer.h is tested
// against, and what it replaced.
Bytes encodePngRgb8Libpng(const std::uint8_t* rgb, int width, int height, int level = 1);
Bytes encodePngGrey16Libpng(const std::uint16_t* grey, int width, int height, int level = 1);

// Portable Float Map: `channels` 1 ("Pf") or 3 ("PF"), little-endian; `values` row-major, row 0 the top
// (the file's rows go bottom to top).
Bytes encodePfm(const float* values, int width, int height, int channels);
// The same into `out`, whose capacity is kept (a batch worker's buffers serve every view).
void encodePfm(const float* values, int width, int height, int channels, Bytes& out);

// NumPy's .npy format 1.0: a C-order array of shape (height, width) or (height, width, channels); `descr`
// is "<f4" or "<i4" (4-byte elements).
Bytes encodeNpy(const void* values, const char* descr, int width, int height, int channels);
void encodeNpy(const void* values, const char* descr, int width, int height, int channels, Bytes& out);

std::string sha256Hex(const Bytes& bytes);

}  // namespace phong::batch
