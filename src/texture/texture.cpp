// Textures (phong/texture.h): the mip chains, built once per colour space.
#include "phong/texture.h"

#include <array>
#include <stdexcept>

#include "texture/color_space.h"

namespace phong {

namespace {

std::uint32_t channel(std::uint32_t texel, int c) { return (texel >> (8 * c)) & 0xffu; }

// The next level of `src`: the box filter of phong/texture.h. Under srgb the four texels are averaged in
// linear light (the exact decode, in double) and the mean encoded again; under linear the 8-bit values
// are averaged and rounded to nearest (ties up), which is (sum + 2) / 4.
MipLevel halve(const MipLevel& src, ColorSpace space) {
  static const std::array<double, 256> decoded = [] {
    std::array<double, 256> d{};
    for (std::uint32_t b = 0; b < 256; ++b) d[b] = srgbToLinear(b);
    return d;
  }();
  MipLevel dst;
  dst.width = std::max(1, src.width / 2);
  dst.height = std::max(1, src.height / 2);
  dst.texels.resize(static_cast<std::size_t>(dst.width) * dst.height);
  const int sx = src.width > 1 ? 2 : 1, sy = src.height > 1 ? 2 : 1;
  for (int y = 0; y < dst.height; ++y)
    for (int x = 0; x < dst.width; ++x) {
      std::uint32_t out = 0;
      for (int c = 0; c < 4; ++c) {
        const bool srgb = space == ColorSpace::Srgb && c < 3;  // alpha stays linear
        std::uint32_t sum = 0;
        double linear = 0.0;
        for (int j = 0; j < sy; ++j)
          for (int i = 0; i < sx; ++i) {
            const std::uint32_t v = channel(src.at(sx * x + i, sy * y + j), c);
            sum += v;
            if (srgb) linear += decoded[v];
          }
        const int n = sx * sy;
        std::uint32_t mean = (sum + static_cast<std::uint32_t>(n / 2)) / static_cast<std::uint32_t>(n);
        if (srgb) mean = linearToSrgb8(linear / n);
        out |= mean << (8 * c);
      }
      dst.texels[static_cast<std::size_t>(y) * dst.width + x] = out;
    }
  return dst;
}

}  // namespace

Texture::Texture(std::string name, int width, int height, std::vector<std::uint32_t> rgba) : name_(std::move(name)) {
  if (width <= 0 || height <= 0 || rgba.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw std::invalid_argument("Texture: " + std::to_string(rgba.size()) + " texels for a " + std::to_string(width) +
                                "×" + std::to_string(height) + " image");
  // Room for every level (16384² has 15): building a chain never moves level 0, which image() returns.
  for (auto& chain : levels_) chain.reserve(32);
  levels_[0].push_back(MipLevel{width, height, std::move(rgba)});
}

const std::vector<MipLevel>& Texture::levels(ColorSpace space) const {
  const auto s = static_cast<std::size_t>(space);
  std::call_once(built_[s], [&] {
    std::vector<MipLevel>& chain = levels_[s];
    if (chain.empty()) chain.push_back(levels_[0][0]);  // srgb's level 0 is the image, copied when first asked for
    while (chain.back().width > 1 || chain.back().height > 1) chain.push_back(halve(chain.back(), space));
  });
  return levels_[s];
}

}  // namespace phong
