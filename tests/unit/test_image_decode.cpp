// Decoding texture images (src/io/png.cpp, src/io/jpeg_decode.cpp): JPEG through libjpeg-turbo, with its
// failures as errors naming the file. The expected pixels are what the test itself encoded: a JPEG written
// here with libjpeg's encoder at quality 100, 4:4:4, decodes to within a few levels of its source (the DCT's
// and YCbCr's rounding), and a greyscale one to r = g = b.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <jpeglib.h>

#include <gtest/gtest.h>

#include "phong/error.h"
#include "phong/texture.h"

using namespace phong;

namespace {

// A JPEG of a width × height image (components 3: RGB, 1: grey), quality 100, no chroma subsampling.
std::vector<std::uint8_t> encodeJpeg(int width, int height, int components, const std::vector<std::uint8_t>& pixels) {
  jpeg_compress_struct cinfo;
  jpeg_error_mgr jerr;
  cinfo.err = jpeg_std_error(&jerr);
  jpeg_create_compress(&cinfo);
  unsigned char* out = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&cinfo, &out, &size);
  cinfo.image_width = static_cast<JDIMENSION>(width);
  cinfo.image_height = static_cast<JDIMENSION>(height);
  cinfo.input_components = components;
  cinfo.in_color_space = components == 3 ? JCS_RGB : JCS_GRAYSCALE;
  jpeg_set_defaults(&cinfo);
  jpeg_set_quality(&cinfo, 100, TRUE);
  for (int c = 0; c < cinfo.num_components; ++c) cinfo.comp_info[c].h_samp_factor = cinfo.comp_info[c].v_samp_factor = 1;
  jpeg_start_compress(&cinfo, TRUE);
  while (cinfo.next_scanline < cinfo.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(pixels.data() + static_cast<std::size_t>(cinfo.next_scanline) * width * components);
    jpeg_write_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_compress(&cinfo);
  jpeg_destroy_compress(&cinfo);
  std::vector<std::uint8_t> bytes(out, out + size);
  std::free(out);
  return bytes;
}

// A smooth image (JPEG's case): r grows to the right, g downwards, b along the diagonal.
std::vector<std::uint8_t> gradient(int w, int h) {
  std::vector<std::uint8_t> p;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      p.push_back(static_cast<std::uint8_t>(255 * x / (w - 1)));
      p.push_back(static_cast<std::uint8_t>(255 * y / (h - 1)));
      p.push_back(static_cast<std::uint8_t>(255 * (x + y) / (w + h - 2)));
    }
  return p;
}

int channel(std::uint32_t t, int c) { return static_cast<int>((t >> (8 * c)) & 0xffu); }

std::string decodeError(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  try {
    decodeTexture(bytes, name);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileUnreadable) << e.what();
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    return e.message();
  }
  ADD_FAILURE() << name << ": decoded without an error";
  return {};
}

}  // namespace

TEST(ImageDecode, JpegDecodesToTheImageItWasMadeFrom) {
  const int w = 37, h = 21;  // not multiples of the 8×8 block: the edge blocks are partial
  const std::vector<std::uint8_t> source = gradient(w, h);
  const auto texture = decodeTexture(encodeJpeg(w, h, 3, source), "gradient.jpg");
  ASSERT_EQ(texture->width(), w);
  ASSERT_EQ(texture->height(), h);
  const MipLevel& image = texture->image();
  int worst = 0;
  for (int i = 0; i < w * h; ++i) {
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(channel(image.texels[i], c) - source[3 * i + c]));
    EXPECT_EQ(channel(image.texels[i], 3), 255) << "alpha of texel " << i;
  }
  EXPECT_LE(worst, 3) << "quality 100 without subsampling loses only rounding";
}

TEST(ImageDecode, GreyscaleJpegGivesEqualChannels) {
  const int w = 16, h = 9;
  std::vector<std::uint8_t> source;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) source.push_back(static_cast<std::uint8_t>(16 * x + y));
  const auto texture = decodeTexture(encodeJpeg(w, h, 1, source), "grey.jpg");
  const MipLevel& image = texture->image();
  for (int i = 0; i < w * h; ++i) {
    EXPECT_EQ(channel(image.texels[i], 0), channel(image.texels[i], 1)) << i;
    EXPECT_EQ(channel(image.texels[i], 0), channel(image.texels[i], 2)) << i;
    EXPECT_NEAR(channel(image.texels[i], 0), source[i], 2) << i;
  }
}

// A file cut inside its image data is refused (libjpeg would fill the rest with grey and only warn); one
// that lacks only its end-of-image marker has lost nothing and decodes to the same pixels.
TEST(ImageDecode, TruncatedJpegIsAnErrorButAMissingEndMarkerIsNot) {
  const int w = 64, h = 64;
  const std::vector<std::uint8_t> jpeg = encodeJpeg(w, h, 3, gradient(w, h));
  ASSERT_EQ(jpeg[jpeg.size() - 2], 0xFF);
  ASSERT_EQ(jpeg[jpeg.size() - 1], 0xD9);
  const auto whole = decodeTexture(jpeg, "whole.jpg");
  const std::vector<std::uint8_t> noEnd(jpeg.begin(), jpeg.end() - 2);
  EXPECT_EQ(decodeTexture(noEnd, "no-end.jpg")->image().texels, whole->image().texels);
  for (const double keep : {0.5, 0.9}) {
    const std::vector<std::uint8_t> cut(jpeg.begin(), jpeg.begin() + static_cast<std::ptrdiff_t>(keep * jpeg.size()));
    EXPECT_NE(decodeError(cut, "cut.jpg").find("ends before the image does"), std::string::npos) << keep;
  }
}

TEST(ImageDecode, OversizedJpegIsRefusedBeforeDecoding) {
  // The frame header's height and width (SOF0: FF C0, length, precision, height, width) rewritten to 60000.
  std::vector<std::uint8_t> jpeg = encodeJpeg(8, 8, 3, gradient(8, 8));
  std::size_t sof = 2;
  while (!(jpeg[sof] == 0xFF && jpeg[sof + 1] == 0xC0)) ++sof;
  for (std::size_t at : {sof + 5, sof + 7}) {
    jpeg[at] = 60000 >> 8;
    jpeg[at + 1] = 60000 & 0xff;
  }
  EXPECT_NE(decodeError(jpeg, "huge.jpg").find("60000×60000, larger than the limit"), std::string::npos);
}

// Corrupt JPEGs that Debian 12's stb_image 2.27 (which decoded JPEG before) read or wrote out of bounds on:
// each is now an error from libjpeg-turbo.
TEST(ImageDecode, CorruptJpegsAreErrors) {
  // A Huffman table claiming 16·255 = 4080 codes, more than the standard's 256 (ITU-T T.81 B.2.4.2).
  std::vector<std::uint8_t> huffman = {0xFF, 0xD8, 0xFF, 0xC4};
  const std::size_t length = 2 + 17 + 4080;
  huffman.push_back(static_cast<std::uint8_t>(length >> 8));
  huffman.push_back(static_cast<std::uint8_t>(length & 0xff));
  huffman.push_back(0x00);  // class 0 (DC), table 0
  for (int k = 0; k < 16; ++k) huffman.push_back(255);
  huffman.insert(huffman.end(), 4080, 0x01);
  huffman.insert(huffman.end(), {0xFF, 0xD9});
  EXPECT_NE(decodeError(huffman, "huffman.jpg").find("cannot decode the JPEG"), std::string::npos);

  // fuzz_texture's find (tests/fuzz/README.md): a Huffman code decoding to a symbol id past the table.
  const std::filesystem::path found =
      std::filesystem::path(PHONG_SOURCE_DIR) / "tests/fuzz/corpus/texture/jpeg-huffman-symbol-out-of-bounds.jpg";
  std::ifstream in(found, std::ios::binary);
  ASSERT_TRUE(in) << found;
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_NE(decodeError(bytes, "symbol.jpg").find("cannot decode the JPEG"), std::string::npos);
}
