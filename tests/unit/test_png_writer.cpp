// phong batch's PNG writer (src/batch/png_writer.h): its files decoded by libpng and its zlib streams by zlib
// give back the bytes written — images of every kind the writer treats differently (runs longer than a match,
// no runs at all, one pixel, 16-bit samples), and a stream whose byte frequencies would make Huffman codes
// longer than deflate's 15 bits. The reference, libpng's writer (encode.h's *Libpng), decodes to the same.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <png.h>
#include <zlib.h>

#include "batch/encode.h"
#include "batch/png_writer.h"

using namespace phong::batch;

namespace {

// The pixels libpng decodes from `file` (8-bit RGB, or 16-bit grey in the machine's order), with its size.
std::vector<std::uint8_t> decode(const Bytes& file, bool grey16, int& width, int& height) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_memory(&image, file.data(), file.size())) << image.message;
  image.format = grey16 ? PNG_FORMAT_LINEAR_Y : PNG_FORMAT_RGB;
  std::vector<std::uint8_t> pixels(PNG_IMAGE_SIZE(image));
  EXPECT_TRUE(png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr)) << image.message;
  width = static_cast<int>(image.width);
  height = static_cast<int>(image.height);
  return pixels;
}

void expectRgbRoundTrip(const std::vector<std::uint8_t>& rgb, int width, int height) {
  for (const Bytes& file : {encodePngRgb8(rgb.data(), width, height), encodePngRgb8Libpng(rgb.data(), width, height)}) {
    int w = 0, h = 0;
    const std::vector<std::uint8_t> back = decode(file, false, w, h);
    EXPECT_EQ(w, width);
    EXPECT_EQ(h, height);
    EXPECT_TRUE(back == rgb) << width << "x" << height;
  }
}

}  // namespace

TEST(PngWriter, RgbImagesDecodeToTheirPixels) {
  std::mt19937 random(20);
  // Noise: no runs, every byte a literal.
  std::vector<std::uint8_t> noise(97 * 31 * 3);
  for (auto& b : noise) b = static_cast<std::uint8_t>(random());
  expectRgbRoundTrip(noise, 97, 31);
  // A rendered view's kind: background, a flat block, a gradient; rows 700 pixels wide, so that the
  // background's runs are longer than a match (258) and end in one or two bytes.
  const int w = 700, h = 40;
  std::vector<std::uint8_t> scene(static_cast<std::size_t>(w) * h * 3, 0);
  for (int y = 10; y < 30; ++y)
    for (int x = 100; x < 400; ++x) {
      std::uint8_t* p = &scene[(static_cast<std::size_t>(y) * w + x) * 3];
      p[0] = x < 250 ? 200 : static_cast<std::uint8_t>(x);
      p[1] = x < 250 ? 30 : static_cast<std::uint8_t>(y * 5);
      p[2] = static_cast<std::uint8_t>(random() % 3);
    }
  expectRgbRoundTrip(scene, w, h);
  expectRgbRoundTrip(std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 3, 0), w, h);  // background only
  expectRgbRoundTrip({1, 2, 3}, 1, 1);
  expectRgbRoundTrip({9, 9, 9, 9, 9, 9}, 1, 2);
}

TEST(PngWriter, Grey16ImagesDecodeToTheirSamples) {
  const int w = 300, h = 20;
  std::vector<std::uint16_t> ids(static_cast<std::size_t>(w) * h, 0);
  for (int y = 5; y < 15; ++y)
    for (int x = 0; x < w; ++x) ids[static_cast<std::size_t>(y) * w + x] = x < 100 ? 1 : x < 200 ? 258 : 65535;
  for (const Bytes& file : {encodePngGrey16(ids.data(), w, h), encodePngGrey16Libpng(ids.data(), w, h)}) {
    int dw = 0, dh = 0;
    const std::vector<std::uint8_t> back = decode(file, true, dw, dh);
    ASSERT_EQ(back.size(), ids.size() * 2);
    std::vector<std::uint16_t> samples(ids.size());
    std::memcpy(samples.data(), back.data(), back.size());
    EXPECT_EQ(dw, w);
    EXPECT_EQ(dh, h);
    EXPECT_TRUE(samples == ids);
  }
}

// Byte k occurring fib(k) times: an optimal Huffman code would give the rarest bytes codes of 20 and more
// bits; the writer's are limited to 15 and must still form a complete code that zlib accepts.
TEST(PngWriter, SkewedFrequenciesStillMakeAValidStream) {
  std::vector<std::uint8_t> data;
  for (std::uint64_t k = 0, a = 1, b = 1; k < 24; ++k, b = a + b, a = b - a) data.insert(data.end(), a, static_cast<std::uint8_t>(k));
  std::shuffle(data.begin(), data.end(), std::mt19937(7));
  for (const std::size_t size : {data.size(), std::size_t{1}, std::size_t{2}, std::size_t{5}}) {
    const std::vector<std::uint8_t> stream = zlibRle(data.data(), size);
    std::vector<std::uint8_t> back(size + 1);
    uLongf backSize = back.size();
    ASSERT_EQ(uncompress(back.data(), &backSize, stream.data(), stream.size()), Z_OK) << size;
    back.resize(backSize);
    EXPECT_TRUE(std::equal(back.begin(), back.end(), data.begin(), data.begin() + static_cast<std::ptrdiff_t>(size)))
        << size;
    EXPECT_EQ(backSize, size);
  }
}

// Runs of every length from 1 to 600 (a match is 3 to 258 long), starting anywhere in the writer's 8-byte
// words, of few byte values (so that neighbouring runs often repeat a value), cut at every end.
TEST(PngWriter, RunsOfEveryLengthAndPlaceRoundTrip) {
  std::mt19937 random(3);
  std::vector<std::uint8_t> data;
  while (data.size() < 40000) {
    const std::size_t length = 1 + random() % (random() % 4 == 0 ? 600 : 6);
    data.insert(data.end(), length, static_cast<std::uint8_t>(random() % 3));
  }
  for (std::size_t size = 1; size <= data.size(); size += size < 64 ? 1 : 997) {
    const std::vector<std::uint8_t> stream = zlibRle(data.data(), size);
    std::vector<std::uint8_t> back(size + 1);
    uLongf backSize = back.size();
    ASSERT_EQ(uncompress(back.data(), &backSize, stream.data(), stream.size()), Z_OK) << size;
    ASSERT_EQ(backSize, size);
    EXPECT_TRUE(std::equal(data.begin(), data.begin() + static_cast<std::ptrdiff_t>(size), back.begin())) << size;
  }
}
