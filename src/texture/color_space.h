// sRGB's transfer functions (IEC 61966-2-1), as OpenGL uses them for SRGB8_ALPHA8 textures and
// GL_FRAMEBUFFER_SRGB (OpenGL 4.6 sections 8.24 and 17.3.7): decode a stored byte to linear light, and
// encode a linear colour to the byte written.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "phong/texture.h"

namespace phong {

// The exact decode of an 8-bit sRGB value to linear light.
inline double srgbToLinear(std::uint32_t byte) {
  const double c = byte / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

inline double linearToSrgb(double linear) {
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

// The 8-bit sRGB value nearest to the encoding of `linear` (clamped to [0, 1]).
inline std::uint32_t linearToSrgb8(double linear) {
  return static_cast<std::uint32_t>(std::lround(255.0 * linearToSrgb(std::clamp(linear, 0.0, 1.0))));
}

// byte·(1/255) in float: the linear value of a texel channel. A product, not the quotient b/255 (at most
// one unit in the last place apart), so that SIMD code gets the same value with a multiplication.
inline constexpr float kInverse255 = 1.0f / 255.0f;

// A texel channel's value in the equation: byte·(1/255) under linear, its sRGB decode under srgb (OpenGL
// converts before filtering), as float. Indexed [space][byte].
struct TexelValues {
  std::array<std::array<float, 256>, 2> value;
  TexelValues() {
    for (std::uint32_t b = 0; b < 256; ++b) {
      value[0][b] = static_cast<float>(b) * kInverse255;
      value[1][b] = static_cast<float>(srgbToLinear(b));
    }
  }
};
inline const TexelValues& texelValues() {
  static const TexelValues values;
  return values;
}

// Encoding the written colour under srgb: byte b is written for a linear colour c (clamped to [0, 1])
// when threshold[b] <= c < threshold[b + 1], threshold[b] the decode of (b − 0.5)/255 — exactly the byte
// nearest to the exact encoding of c, with no pow per pixel (the reference and the fast renderer share it).
struct SrgbEncoder {
  std::array<float, 256> threshold{};  // threshold[0] = −inf
  SrgbEncoder() {
    threshold[0] = -INFINITY;
    for (int b = 1; b < 256; ++b) {
      const double edge = (b - 0.5) / 255.0;  // the encoded value halfway between b − 1 and b
      const double linear = edge <= 0.04045 ? edge / 12.92 : std::pow((edge + 0.055) / 1.055, 2.4);
      // The smallest float whose exact encoding rounds to b (ties go up, as lround).
      float t = static_cast<float>(linear);
      while (t > 0.0f && linearToSrgb(std::nextafter(t, 0.0f)) * 255.0 >= b - 0.5) t = std::nextafter(t, 0.0f);
      while (linearToSrgb(t) * 255.0 < b - 0.5) t = std::nextafter(t, 1.0f);
      threshold[static_cast<std::size_t>(b)] = t;
    }
  }
  std::uint8_t encode(float c) const {
    if (!(c > 0.0f)) return 0;  // and NaN, as lighting::quantize
    // The number of thresholds at or below c, less one: a binary search over 255 floats.
    const auto it = std::upper_bound(threshold.begin() + 1, threshold.end(), c);
    return static_cast<std::uint8_t>(it - threshold.begin() - 1);
  }
};
inline const SrgbEncoder& srgbEncoder() {
  static const SrgbEncoder encoder;
  return encoder;
}

}  // namespace phong
