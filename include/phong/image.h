// phong/image.h — 8-bit RGB images and PNG output.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace phong {

// Pixels someone else owns: `height` rows of `width` RGB8 pixels, row 0 the top row, rows `rowBytes` apart
// (at least 3·width). What a renderer draws into (Renderer::renderInto).
struct ImageView {
  std::uint8_t* rgb = nullptr;
  int width = 0;
  int height = 0;
  std::size_t rowBytes = 0;

  std::uint8_t* pixel(int x, int y) const {
    return rgb + static_cast<std::size_t>(y) * rowBytes + static_cast<std::size_t>(x) * 3;
  }
};

// Row 0 is the top row; 3 bytes per pixel, rows packed without padding.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;

  void resize(int w, int h) {
    width = w;
    height = h;
    rgb.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3, 0);
  }
  std::uint8_t* pixel(int x, int y) { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
  const std::uint8_t* pixel(int x, int y) const {
    return &rgb[(static_cast<std::size_t>(y) * width + x) * 3];
  }
  ImageView view() { return {rgb.data(), width, height, static_cast<std::size_t>(width) * 3}; }
};

// Writes `image` as an RGB8 PNG, atomically: the PNG goes to a temporary file in the same folder, which is
// renamed over `path` only once complete, so a failure never leaves a partial file nor destroys an existing
// one. Throws phong::Error(ErrorCode::Output) naming `path`.
void writePng(const std::string& path, const Image& image);

// Writes `bytes` to `path` the same atomic way (a temporary file in the same folder, renamed into place).
// `sync`: flushed to the disk before the rename, so that a power loss cannot leave a renamed but empty
// file; without it the rename is still atomic for every process (a killed writer leaves the old file or
// the new one), which is what a caller that verifies its files afterwards needs (phong batch's hashes).
// Throws phong::Error(ErrorCode::Output) naming `path`.
void writeFileAtomic(const std::string& path, const std::vector<std::uint8_t>& bytes, bool sync = true);

// Throws what writing `path` would throw before anything is written (the path is a directory, its folder
// is missing or not writable): a command with several outputs checks them all first, so that one bad path
// writes none of them.
void checkOutputPath(const std::string& path);

// Reads an 8-bit PNG (any channel count, converted to RGB). Throws phong::Error. Used by tests and tools.
Image readPng(const std::string& path);

}  // namespace phong
