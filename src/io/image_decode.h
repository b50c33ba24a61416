// Decoding image files to RGBA8: textures (readPng, for PNGs only, is in src/io/png.cpp).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace phong::io {

struct DecodedImage {
  int width = 0, height = 0;
  std::vector<std::uint32_t> rgba;  // r in the low byte, row 0 the top row
};

// Decodes PNG (libpng, src/io/png_decode.cpp), JPEG (libjpeg-turbo, src/io/jpeg_decode.cpp), TGA and BMP
// (stb_image, src/io/png.cpp) from memory, told apart by their first bytes. The header's size is checked against maxSide before any pixel is
// decoded. Throws phong::Error(FileUnreadable) naming `name`.
DecodedImage decodeImage(std::span<const std::uint8_t> bytes, const std::string& name, int maxSide);

// The JPEG part of decodeImage: a file starting with SOI and a marker (FF D8 FF).
bool isJpeg(std::span<const std::uint8_t> bytes);
DecodedImage decodeJpeg(std::span<const std::uint8_t> bytes, const std::string& name, int maxSide);

// The PNG part: a file starting with PNG's 8-byte signature.
bool isPng(std::span<const std::uint8_t> bytes);
DecodedImage decodePng(std::span<const std::uint8_t> bytes, const std::string& name, int maxSide);

// The error both decoders give for an image of zero size or over maxSide on a side.
[[noreturn]] void throwTooLarge(const std::string& name, int width, int height, int maxSide);

}  // namespace phong::io
