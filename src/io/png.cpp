// PNG output and input through stb_image_write / stb_image (include/phong/image.h).
//
// Both are compiled here, with internal linkage (STB_IMAGE_STATIC, STB_IMAGE_WRITE_STATIC): the library
// links no stb library of its own, so its static form's users need none either, and a program that has its
// own copy of stb links with phong without two definitions of stbi_load.
//
// Output is atomic: encode to memory, write a temporary file in the destination's folder, flush it to the
// disk, then rename it over the destination (rename(2) is atomic within a file system). Whatever fails,
// the destination is either the complete new image or untouched.
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

// stb's code is not ours to warn about (the functions this file does not call are unused statics; the
// build includes stb as a system header too).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
// Only the formats phong reads (docs/scene-format.md): stb's other decoders are attack surface with no use
// here — fuzz_texture found a signed overflow in 2.27's PNM header parser (stbi__pnm_getinteger).
// PNG and JPEG are not among them: libpng and libjpeg-turbo decode those (io/png_decode.cpp and
// io/jpeg_decode.cpp say why).
#define STBI_ONLY_TGA
#define STBI_ONLY_BMP
#include <stb_image.h>
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>
#pragma GCC diagnostic pop

#include "io/image_decode.h"
#include "phong/error.h"
#include "phong/image.h"
#include "phong/scene_io.h"  // kMaxImageSideCeiling

namespace phong {

namespace {

void appendBytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<unsigned char>*>(context);
  const auto* bytes = static_cast<const unsigned char*>(data);
  out->insert(out->end(), bytes, bytes + size);
}

std::string errnoText() { return std::strerror(errno); }

}  // namespace

void writePng(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3)
    throw Error(ErrorCode::Output, path, "", "internal: image has no pixels or a wrong buffer size");

  std::vector<unsigned char> png;
  if (!stbi_write_png_to_func(appendBytes, &png, image.width, image.height, 3, image.rgb.data(),
                              image.width * 3))
    throw Error(ErrorCode::Output, path, "", "PNG encoding failed");
  writeFileAtomic(path, png);
}

void checkOutputPath(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (fs::is_directory(target, ec)) throw Error(ErrorCode::Output, path, "", "is a directory");
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(folder, ec))
    throw Error(ErrorCode::Output, path, "", "the folder " + folder.string() + " does not exist");
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    throw Error(ErrorCode::Output, path, "", "the folder " + folder.string() + " is not writable: " + errnoText());
}

void writeFileAtomic(const std::string& path, const std::vector<std::uint8_t>& bytes, bool sync) {
  const std::vector<std::uint8_t>& png = bytes;
  namespace fs = std::filesystem;
  checkOutputPath(path);
  const fs::path target(path);
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");

  std::string name = ".";
  name += target.filename().string();
  name += ".tmp-XXXXXX";
  std::string tmpl = (folder / name).string();
  const int fd = mkstemp(tmpl.data());
  if (fd < 0) throw Error(ErrorCode::Output, path, "", "cannot create a temporary file: " + errnoText());

  auto fail = [&](const std::string& what) {
    const std::string reason = what + ": " + errnoText();
    ::close(fd);
    ::unlink(tmpl.c_str());
    throw Error(ErrorCode::Output, path, "", reason);
  };
  std::size_t written = 0;
  while (written < png.size()) {
    const ssize_t n = ::write(fd, png.data() + written, png.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write failed");
    }
    written += static_cast<std::size_t>(n);
  }
  // The default mkstemp mode is 0600; an image is an ordinary file (0666 minus the umask).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  if (::fchmod(fd, 0666 & ~mask) != 0) fail("chmod failed");
  if (sync && ::fsync(fd) != 0) fail("fsync failed");
  if (::close(fd) != 0) {
    ::unlink(tmpl.c_str());
    throw Error(ErrorCode::Output, path, "", "close failed: " + errnoText());
  }
  if (std::rename(tmpl.c_str(), path.c_str()) != 0) {
    const std::string reason = errnoText();
    ::unlink(tmpl.c_str());
    throw Error(ErrorCode::Output, path, "", "cannot rename the temporary file into place: " + reason);
  }
}

Image readPng(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(ErrorCode::FileNotFound, path, "", "no such file");
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (!in.good() && !in.eof()) throw Error(ErrorCode::FileUnreadable, path, "", "cannot be read");
  if (!io::isPng(bytes)) throw Error(ErrorCode::FileUnreadable, path, "", "not a readable image: not a PNG");
  const io::DecodedImage decoded = io::decodePng(bytes, path, kMaxImageSideCeiling);
  Image image;
  image.resize(decoded.width, decoded.height);
  for (std::size_t i = 0; i < decoded.rgba.size(); ++i)
    for (int c = 0; c < 3; ++c) image.rgb[3 * i + c] = static_cast<std::uint8_t>(decoded.rgba[i] >> (8 * c));
  return image;
}

namespace io {

void throwTooLarge(const std::string& name, int width, int height, int maxSide) {
  throw Error(ErrorCode::FileUnreadable, name, "",
              "image is " + std::to_string(width) + "×" + std::to_string(height) + ", larger than the limit of " +
                  std::to_string(maxSide) + " on a side");
}

DecodedImage decodeImage(std::span<const std::uint8_t> bytes, const std::string& name, int maxSide) {
  if (bytes.size() > static_cast<std::size_t>(INT32_MAX))
    throw Error(ErrorCode::FileUnreadable, name, "", "image file too large (" + std::to_string(bytes.size()) + " bytes)");
  if (isJpeg(bytes)) return decodeJpeg(bytes, name, maxSide);
  if (isPng(bytes)) return decodePng(bytes, name, maxSide);
  const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
  const int size = static_cast<int>(bytes.size());
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(data, size, &w, &h, &channels))
    throw Error(ErrorCode::FileUnreadable, name, "",
                std::string("not a readable image (PNG, JPEG, TGA or BMP): ") + stbi_failure_reason());
  if (w <= 0 || h <= 0 || w > maxSide || h > maxSide) throwTooLarge(name, w, h, maxSide);
  unsigned char* pixels = stbi_load_from_memory(data, size, &w, &h, &channels, 4);
  if (!pixels)
    throw Error(ErrorCode::FileUnreadable, name, "", std::string("cannot decode the image: ") + stbi_failure_reason());
  DecodedImage image;
  image.width = w;
  image.height = h;
  image.rgba.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  std::memcpy(image.rgba.data(), pixels, image.rgba.size() * 4);  // bytes r, g, b, a = little-endian words
  stbi_image_free(pixels);
  return image;
}

}  // namespace io

}  // namespace phong
