// Encoders of src/batch/encode.h.
#include "batch/encode.h"

#include <bit>
#include <csetjmp>
#include <cstring>
#include <stdexcept>

#include <openssl/evp.h>
#include <png.h>

#include "batch/png_writer.h"

namespace phong::batch {

namespace {

static_assert(std::endian::native == std::endian::little, "PFM and .npy are written little-endian as in memory");

void appendBytes(png_structp png, png_bytep data, png_size_t size) {
  auto* out = static_cast<Bytes*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + size);
}

// libpng reports errors by longjmp to the setjmp below; nothing with a destructor lives in this frame
// between them (the output vector is the caller's). The only errors possible here are out-of-memory and
// a bad size, which the callers rule out.
bool encodePng(Bytes& out, const std::uint8_t* rows, int width, int height, int bitDepth, int colorType,
               std::size_t rowBytes, int level, bool swap16) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, &out, appendBytes, nullptr);
  png_set_compression_level(png, level);
  // One filter, Sub, as png_writer.h's.
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), bitDepth, colorType,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  if (swap16) png_set_swap(png);  // PNG's samples are big-endian; ours are the machine's
  for (int y = 0; y < height; ++y)
    png_write_row(png, const_cast<png_bytep>(rows + static_cast<std::size_t>(y) * rowBytes));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

Bytes encodePngRgb8(const std::uint8_t* rgb, int width, int height) {
  return writePng(rgb, width, height, 8, PNG_COLOR_TYPE_RGB);
}

Bytes encodePngGrey16(const std::uint16_t* grey, int width, int height) {
  return writePng(reinterpret_cast<const std::uint8_t*>(grey), width, height, 16, PNG_COLOR_TYPE_GRAY);
}

Bytes encodePngRgb8Libpng(const std::uint8_t* rgb, int width, int height, int level) {
  Bytes out;
  if (!encodePng(out, rgb, width, height, 8, PNG_COLOR_TYPE_RGB, static_cast<std::size_t>(width) * 3, level, false))
    throw std::bad_alloc();
  return out;
}

Bytes encodePngGrey16Libpng(const std::uint16_t* grey, int width, int height, int level) {
  Bytes out;
  if (!encodePng(out, reinterpret_cast<const std::uint8_t*>(grey), width, height, 16, PNG_COLOR_TYPE_GRAY,
                 static_cast<std::size_t>(width) * 2, level, true))
    throw std::bad_alloc();
  return out;
}

void encodePfm(const float* values, int width, int height, int channels, Bytes& out) {
  const std::string header = std::string(channels == 1 ? "Pf" : "PF") + "\n" + std::to_string(width) + " " +
                             std::to_string(height) + "\n-1.0\n";  // −1: little-endian
  const std::size_t row = static_cast<std::size_t>(width) * channels * 4;
  out.clear();
  out.reserve(header.size() + row * height);  // appended, not zeroed first: a depth map is a megabyte
  out.insert(out.end(), header.begin(), header.end());
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(values);
  for (int y = height - 1; y >= 0; --y)  // the file's first row is the image's bottom one
    out.insert(out.end(), bytes + static_cast<std::size_t>(y) * row, bytes + static_cast<std::size_t>(y + 1) * row);
}

Bytes encodePfm(const float* values, int width, int height, int channels) {
  Bytes out;
  encodePfm(values, width, height, channels, out);
  return out;
}

void encodeNpy(const void* values, const char* descr, int width, int height, int channels, Bytes& out) {
  std::string header = std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': (" +
                       std::to_string(height) + ", " + std::to_string(width) +
                       (channels > 1 ? ", " + std::to_string(channels) : std::string()) + "), }";
  // Magic, version 1.0, the header's length (little-endian uint16), the header padded with spaces and
  // ended by a newline so that the data starts on a multiple of 64 bytes.
  const std::size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  const std::size_t data = static_cast<std::size_t>(width) * height * channels * 4;
  out.resize(10 + header.size() + data);  // every byte written below
  const std::uint8_t magic[10] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0, static_cast<std::uint8_t>(header.size() & 0xff),
                                  static_cast<std::uint8_t>(header.size() >> 8)};
  std::memcpy(out.data(), magic, 10);
  std::memcpy(out.data() + 10, header.data(), header.size());
  std::memcpy(out.data() + 10 + header.size(), values, data);
}

Bytes encodeNpy(const void* values, const char* descr, int width, int height, int channels) {
  Bytes out;
  encodeNpy(values, descr, width, height, channels, out);
  return out;
}

std::string sha256Hex(const Bytes& bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (!EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr))
    throw std::runtime_error("SHA-256 failed");
  static const char* const hex = "0123456789abcdef";
  std::string s;
  for (unsigned int i = 0; i < length; ++i) {
    s.push_back(hex[digest[i] >> 4]);
    s.push_back(hex[digest[i] & 15]);
  }
  return s;
}

}  // namespace phong::batch
