// The resolve of a multisampled pixel (render.samples > 1), for both rasterizers: each sample holds the
// byte the pixel shows for the triangle (or the background) that covers that sample — the triangle shaded
// once, at the pixel centre — and the pixel is their mean. Under linear the integer mean rounded half up;
// under srgb the samples are decoded to linear light, averaged and encoded again, as OpenGL resolves an
// sRGB multisample buffer with GL_FRAMEBUFFER_SRGB enabled (OpenGL 4.6 section 18.3.2, BlitFramebuffer).
// A pixel whose samples all hold one byte resolves to that byte in both spaces (encode(decode(b)) = b:
// texture/color_space.h's thresholds bracket each byte's decode), so interiors are as with one sample.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "phong/scene.h"
#include "texture/color_space.h"

namespace phong::render {

// One channel from the bytes of n samples, bytes[0], bytes[stride], …, in sample order.
inline std::uint8_t resolveChannel(const std::uint8_t* bytes, std::size_t stride, int n, ColorSpace space) {
  if (space == ColorSpace::Srgb) {
    const auto& decode = texelValues().value[1];
    float sum = 0.0f;
    for (int s = 0; s < n; ++s) sum += decode[bytes[s * stride]];
    return srgbEncoder().encode(sum / static_cast<float>(n));
  }
  unsigned sum = 0;
  for (int s = 0; s < n; ++s) sum += bytes[s * stride];
  // n is a power of two: the division is a shift.
  return static_cast<std::uint8_t>((sum + static_cast<unsigned>(n) / 2) >> __builtin_ctz(static_cast<unsigned>(n)));
}

// A whole pixel: its n samples' bytes at bytes + 3·slot[s] (RGB8 each), the channels into out[0..2].
// Under linear the three sums are taken at once, red and blue in the 16-bit halves of one word and green
// in another (n·255 < 2^16), with resolveChannel's rounding; reads one byte past the last sample's three.
inline void resolvePixel(const std::uint8_t* bytes, const std::uint32_t* slot, int n, ColorSpace space,
                         std::uint8_t* out) {
  if (space == ColorSpace::Linear && std::endian::native == std::endian::little) {
    std::uint32_t redBlue = 0, green = 0;
    for (int s = 0; s < n; ++s) {
      std::uint32_t word;
      std::memcpy(&word, bytes + 3 * std::size_t{slot[s]}, 4);
      redBlue += word & 0x00FF00FFu;
      green += (word >> 8) & 0xFFu;
    }
    const unsigned half = static_cast<unsigned>(n) / 2, shift = static_cast<unsigned>(__builtin_ctz(static_cast<unsigned>(n)));
    out[0] = static_cast<std::uint8_t>(((redBlue & 0xFFFFu) + half) >> shift);
    out[1] = static_cast<std::uint8_t>((green + half) >> shift);
    out[2] = static_cast<std::uint8_t>(((redBlue >> 16) + half) >> shift);
    return;
  }
  for (int c = 0; c < 3; ++c) {
    std::uint8_t sampleBytes[16];
    for (int s = 0; s < n; ++s) sampleBytes[s] = bytes[3 * std::size_t{slot[s]} + static_cast<std::size_t>(c)];
    out[c] = resolveChannel(sampleBytes, 1, n, space);
  }
}

}  // namespace phong::render
