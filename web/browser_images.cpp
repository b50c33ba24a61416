// PNG and JPEG textures in the web build, decoded by the browser (docs/web.md, "Textures"): the native library
// decodes them with libpng and libjpeg-turbo (src/io/png_decode.cpp, jpeg_decode.cpp), which the web build
// leaves out (CMakeLists.txt's PHONG_WEB block) rather than compile two image decoders to WebAssembly that
// every browser already has. These are the same functions of src/io/image_decode.h: the page decodes each
// image file a scene names (createImageBitmap, then through a WebGL 2 texture, which keeps the colour of
// transparent texels that a 2D canvas would premultiply: web/phong-api.js) and hands the
// RGBA bytes to registerImage with the file's bytes; decodePng and decodeJpeg then return the pixels of the
// file whose bytes they are given. TGA and BMP are decoded by the library itself (stb_image, src/io/png.cpp).
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "io/image_decode.h"
#include "phong/error.h"

namespace phong::io {

namespace {

// The worker's module (parse-worker.js) checks scene files but cannot decode images (no registerImage there):
// with this set, an image the page has not decoded is taken as one opaque white texel, so that the rest of the
// scene is checked; the page's own parse then decodes it, or says it cannot.
bool& acceptUndecoded() {
  static bool accept = false;
  return accept;
}

// By the encoded file's bytes: the same image under any path.
std::map<std::string, DecodedImage>& decoded() {
  static std::map<std::string, DecodedImage> images;
  return images;
}

DecodedImage lookUp(std::span<const std::uint8_t> bytes, const std::string& name, int maxSide, const char* format) {
  const auto it = decoded().find(std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  if (it == decoded().end() && acceptUndecoded()) {
    DecodedImage placeholder;
    placeholder.width = placeholder.height = 1;
    placeholder.rgba = {0xFFFFFFFFu};
    return placeholder;
  }
  if (it == decoded().end())
    throw Error(ErrorCode::FileUnreadable, name, "",
                std::string("this build decodes ") + format + " images in the browser, and the page has not decoded this one");
  const DecodedImage& image = it->second;
  if (image.width > maxSide || image.height > maxSide) throwTooLarge(name, image.width, image.height, maxSide);
  return image;
}

// The page's side: `file` the image file's bytes, `rgba` its width × height pixels as the browser decoded them.
void registerImage(const std::string& file, int width, int height, const std::string& rgba) {
  if (width <= 0 || height <= 0 || rgba.size() != static_cast<std::size_t>(width) * height * 4) return;
  DecodedImage image;
  image.width = width;
  image.height = height;
  image.rgba.resize(static_cast<std::size_t>(width) * height);
  std::memcpy(image.rgba.data(), rgba.data(), rgba.size());  // r in the low byte: little-endian words
  decoded()[file] = std::move(image);
}

}  // namespace

bool isPng(std::span<const std::uint8_t> bytes) {
  static constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  return bytes.size() >= 8 && std::memcmp(bytes.data(), kSignature, 8) == 0;
}

bool isJpeg(std::span<const std::uint8_t> bytes) {
  return bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF;
}

DecodedImage decodePng(std::span<const std::uint8_t> bytes, const std::string& name, int maxSide) {
  return lookUp(bytes, name, maxSide, "PNG");
}

DecodedImage decodeJpeg(std::span<const std::uint8_t> bytes, const std::string& name, int maxSide) {
  return lookUp(bytes, name, maxSide, "JPEG");
}

}  // namespace phong::io

EMSCRIPTEN_BINDINGS(phong_browser_images) {
  emscripten::function("registerImage", &phong::io::registerImage);
  emscripten::function("acceptUndecodedImages", emscripten::optional_override([] { phong::io::acceptUndecoded() = true; }));
}
