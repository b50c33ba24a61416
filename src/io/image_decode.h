// Decoding image files to RGBA8 (stb_image, compiled in src/io/png.cpp): textures and readPng.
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

// Decodes PNG, JPEG, TGA, BMP (what stb_image reads) from memory. The header's size is checked against
// maxSide before any pixel is decoded. Throws phong::Error(FileUnreadable) naming `name`.
DecodedImage decodeImage(std::span<const std::uint8_t> bytes, const std::string& name, int maxSide);

}  // namespace phong::io
