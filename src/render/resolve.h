// The resolve of a multisampled pixel (render.samples > 1), for both rasterizers: each sample holds the
// byte the pixel shows for the triangle (or the background) that covers that sample — the triangle shaded
// once, at the pixel centre — and the pixel is their mean. Under linear the integer mean rounded half up;
// under srgb the samples are decoded to linear light, averaged and encoded again, as OpenGL resolves an
// sRGB multisample buffer with GL_FRAMEBUFFER_SRGB enabled (OpenGL 4.6 section 18.3.2, BlitFramebuffer).
// A pixel whose samples all hold one byte resolves to that byte in both spaces (encode(decode(b)) = b:
// texture/color_space.h's thresholds bracket each byte's decode), so interiors are as with one sample.
#pragma once

#include <cstddef>
#include <cstdint>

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

}  // namespace phong::render
