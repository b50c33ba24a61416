// JPEG decoding with libjpeg-turbo (decodeJpeg, io/image_decode.h).
//
// Why not stb_image, which decodes the other formats: Debian 12's stb 2.27 reads out of bounds on crafted
// JPEGs in two places fuzz_texture found (Huffman table sizes, stbi__build_huffman; symbol ids,
// stbi__jpeg_huff_decode — tests/fuzz/README.md), and JPEG is the format textures most often come in.
// libjpeg-turbo is the reference implementation's maintained descendant and is fuzzed upstream (OSS-Fuzz).
//
// libjpeg reports a fatal error through error_exit, which must not return: it longjmps back to the setjmp
// in decodeInto. Nothing with a destructor lives in that function's frame between the two (the pixels go
// into the caller's vector), so the jump skips no C++ cleanup; jpeg_destroy_decompress frees libjpeg's own.
#include <bit>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <jpeglib.h>
#include <jerror.h>  // the message codes (JWRN_JPEG_EOF)

#include "io/image_decode.h"
#include "phong/error.h"

namespace phong::io {

namespace {

struct ErrorManager {
  jpeg_error_mgr base;  // first: libjpeg sees a jpeg_error_mgr*
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
  bool truncated;  // the image's data ended early: the rest would be grey fill
  bool scanning;   // past jpeg_start_decompress (which reads every scan of a progressive file)
};

[[noreturn]] void errorExit(j_common_ptr cinfo) {
  auto* err = reinterpret_cast<ErrorManager*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, err->message);
  std::longjmp(err->jump, 1);
}

// Warnings (level -1) and trace messages: nothing on stderr. A file whose data ends inside the image is
// remembered and refused after decoding: the Huffman decoder ran out of bits (JWRN_HIT_MARKER), or the file
// ended while jpeg_start_decompress read a multi-scan file's scans. A file that lacks only its end-of-image
// marker (the decoder's look-ahead meets the end: JWRN_JPEG_EOF while scanning) and the other warnings
// (extraneous bytes before a marker, as some cameras write) lose nothing: every viewer tolerates them.
void emitMessage(j_common_ptr cinfo, int level) {
  auto* err = reinterpret_cast<ErrorManager*>(cinfo->err);
  if (level >= 0) return;
  const int code = cinfo->err->msg_code;
  if (code == JWRN_HIT_MARKER || (code == JWRN_JPEG_EOF && !err->scanning)) err->truncated = true;
}

enum class Outcome { Decoded, TooLarge, Failed };

// Decodes to RGBA8 in `rgba` (resized here); width and height are set from the header, before any pixel is
// decoded, so that a size over maxSide is refused without allocating it.
Outcome decodeInto(const std::uint8_t* data, std::size_t size, int maxSide, int& width, int& height,
                   std::vector<std::uint32_t>& rgba, ErrorManager& err) {
  jpeg_decompress_struct cinfo;
  cinfo.err = jpeg_std_error(&err.base);
  err.base.error_exit = errorExit;
  err.base.emit_message = emitMessage;
  err.message[0] = '\0';
  err.truncated = false;
  err.scanning = false;
  if (setjmp(err.jump)) {
    jpeg_destroy_decompress(&cinfo);
    return Outcome::Failed;
  }
  jpeg_create_decompress(&cinfo);
  jpeg_mem_src(&cinfo, data, static_cast<unsigned long>(size));
  jpeg_read_header(&cinfo, TRUE);
  width = static_cast<int>(cinfo.image_width);
  height = static_cast<int>(cinfo.image_height);
  if (cinfo.image_width == 0 || cinfo.image_height == 0 || cinfo.image_width > static_cast<unsigned>(maxSide) ||
      cinfo.image_height > static_cast<unsigned>(maxSide)) {
    jpeg_destroy_decompress(&cinfo);
    return Outcome::TooLarge;
  }
  // libjpeg-turbo's extended colour space writes r, g, b, 255 per pixel — the word layout of DecodedImage
  // on a little-endian machine — from YCbCr, RGB and greyscale files; CMYK files are an error.
  cinfo.out_color_space = JCS_EXT_RGBA;
  jpeg_start_decompress(&cinfo);
  err.scanning = true;
  rgba.resize(static_cast<std::size_t>(cinfo.output_width) * cinfo.output_height);
  while (cinfo.output_scanline < cinfo.output_height) {
    JSAMPROW row = reinterpret_cast<JSAMPROW>(rgba.data() + static_cast<std::size_t>(cinfo.output_scanline) *
                                                                cinfo.output_width);
    jpeg_read_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_decompress(&cinfo);
  jpeg_destroy_decompress(&cinfo);
  return Outcome::Decoded;
}

}  // namespace

bool isJpeg(std::span<const std::uint8_t> bytes) {
  return bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF;
}

DecodedImage decodeJpeg(std::span<const std::uint8_t> bytes, const std::string& name, int maxSide) {
  static_assert(std::endian::native == std::endian::little, "DecodedImage words are r in the low byte");
  DecodedImage image;
  ErrorManager err;
  switch (decodeInto(bytes.data(), bytes.size(), maxSide, image.width, image.height, image.rgba, err)) {
    case Outcome::TooLarge:
      throwTooLarge(name, image.width, image.height, maxSide);
    case Outcome::Failed:
      throw Error(ErrorCode::FileUnreadable, name, "", std::string("cannot decode the JPEG: ") + err.message);
    case Outcome::Decoded:
      break;
  }
  if (err.truncated)
    throw Error(ErrorCode::FileUnreadable, name, "", "cannot decode the JPEG: the file ends before the image does");
  return image;
}

}  // namespace phong::io
