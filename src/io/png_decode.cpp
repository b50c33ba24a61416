// PNG decoding with libpng (decodePng, io/image_decode.h).
//
// Why not stb_image, which still decodes TGA and BMP: fuzz_texture found a 101-byte PNG whose IDAT chunk
// claims 1.2 GB, which makes stb 2.27 reserve 2 GB before it reads a byte of it (tests/fuzz/README.md).
// libpng streams the image data through zlib and never trusts a length it has not read; it is the
// reference implementation and fuzzed upstream (OSS-Fuzz).
//
// The transformations give what stb gave, so that textures keep their bytes: palette and low-bit grey
// expanded, 16-bit samples cut to their high byte (png_set_strip_16, as stb's 16-to-8 conversion), grey
// to RGB, an opaque alpha added where the file has none; no gamma correction (a gAMA chunk is ignored,
// as stb and OpenGL's texture upload ignore it).
//
// libpng reports a fatal error through the error function, which must not return: it longjmps back to
// the setjmp in decodeInto, whose frame holds nothing with a destructor (the pixels go into the caller's
// vector).
#include <csetjmp>
#include <cstring>
#include <png.h>

#include "io/image_decode.h"
#include "phong/error.h"

namespace phong::io {

namespace {

struct Reader {
  const std::uint8_t* data;
  std::size_t size, at;
  char message[256];
};

void readBytes(png_structp png, png_bytep out, png_size_t n) {
  auto* r = static_cast<Reader*>(png_get_io_ptr(png));
  if (n > r->size - r->at) png_error(png, "the file ends before the image does");
  std::memcpy(out, r->data + r->at, n);
  r->at += n;
}

[[noreturn]] void onError(png_structp png, png_const_charp message) {
  auto* r = static_cast<Reader*>(png_get_error_ptr(png));
  std::snprintf(r->message, sizeof r->message, "%s", message);
  png_longjmp(png, 1);
}

void onWarning(png_structp, png_const_charp) {}  // nothing on stderr: the library never prints

enum class Outcome { Decoded, TooLarge, Failed };

Outcome decodeInto(Reader& r, int maxSide, int& width, int& height, std::vector<std::uint32_t>& rgba) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &r, onError, onWarning);
  if (!png) return Outcome::Failed;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return Outcome::Failed;
  }
  png_set_read_fn(png, &r, readBytes);
  png_read_info(png, info);
  width = static_cast<int>(png_get_image_width(png, info));
  height = static_cast<int>(png_get_image_height(png, info));
  if (png_get_image_width(png, info) > static_cast<png_uint_32>(maxSide) ||
      png_get_image_height(png, info) > static_cast<png_uint_32>(maxSide)) {
    png_destroy_read_struct(&png, &info, nullptr);
    return Outcome::TooLarge;
  }
  const int colorType = png_get_color_type(png, info);
  png_set_expand(png);  // palette → RGB, grey below 8 bits → 8, tRNS → alpha
  png_set_strip_16(png);
  if (colorType == PNG_COLOR_TYPE_GRAY || colorType == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);  // no effect where the file has alpha
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  rgba.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
  for (int pass = 0; pass < passes; ++pass)
    for (int y = 0; y < height; ++y)
      png_read_row(png, reinterpret_cast<png_bytep>(rgba.data() + static_cast<std::size_t>(y) * width), nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return Outcome::Decoded;
}

}  // namespace

bool isPng(std::span<const std::uint8_t> bytes) {
  return bytes.size() >= 8 && png_sig_cmp(bytes.data(), 0, 8) == 0;
}

DecodedImage decodePng(std::span<const std::uint8_t> bytes, const std::string& name, int maxSide) {
  DecodedImage image;
  Reader r{bytes.data(), bytes.size(), 0, {}};
  switch (decodeInto(r, maxSide, image.width, image.height, image.rgba)) {
    case Outcome::TooLarge: throwTooLarge(name, image.width, image.height, maxSide);
    case Outcome::Failed:
      throw Error(ErrorCode::FileUnreadable, name, "", std::string("cannot decode the PNG: ") + r.message);
    case Outcome::Decoded: break;
  }
  return image;
}

}  // namespace phong::io
