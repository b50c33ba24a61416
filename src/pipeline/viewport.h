// The perspective divide and the viewport transform: clip space to raster space, snapped to the
// sub-pixel grid that coverage is decided on.
//
// Raster space: x to the right, y DOWN (row 0 is the top row of the image), pixel (x, y) covers
// [x, x+1) × [y, y+1) and its centre is (x + 0.5, y + 0.5). Window depth is OpenGL's: NDC z in [−1, 1]
// mapped to [0, 1]. Positions are snapped to 1/256 pixel (8 sub-pixel bits, as Mesa llvmpipe), and coverage
// and facing are decided on the snapped integers only, so they are exact and identical wherever they are
// computed.
#pragma once

#include <cmath>
#include <cstdint>

#include "pipeline/vertex_stage.h"

namespace phong::pipeline {

inline constexpr int kSubpixelBits = 8;
inline constexpr std::int64_t kSubpixelScale = 1 << kSubpixelBits;  // 256 steps per pixel
inline constexpr std::int64_t kHalfPixel = kSubpixelScale / 2;

// The guard band (clip.h) for an image of this size: window coordinates stay within ±2^20 pixels, so
// differences of snapped coordinates fit 30 bits and their products (edge functions) 61 bits of an int64.
inline float guardBandFor(int width, int height) {
  const int larger = width > height ? width : height;
  return static_cast<float>((1 << 20) / (larger > 0 ? larger : 1));
}

struct ScreenVertex {
  std::int64_t X, Y;  // raster space, fixed point: units of 1/256 pixel
  float x, y;         // raster space, pixels (X/256, Y/256: the snapped position as floats)
  float z;            // window depth in [0, 1]
  float invW;         // 1/w_clip, for perspective-correct interpolation
  Varyings v;
};

// A vertex's raster position alone (16 bytes): what a renderer that projects every vertex in advance
// keeps per vertex (the varyings stay in the ClipVertex). |X|, |Y| < 2^29: see project().
struct ScreenPosition {
  std::int32_t X, Y;  // as ScreenVertex
  float z, invW;
};

// The position kept for a vertex outside the view volume (which is not projected): X and Y are never
// this for a projected one.
inline constexpr ScreenPosition kNotProjected{INT32_MIN, INT32_MIN, 0.0f, 0.0f};

inline ScreenPosition project(const glm::vec4& pClip, int width, int height) {
  ScreenPosition s;
  s.invW = 1.0f / pClip.w;
  const float xNdc = pClip.x * s.invW, yNdc = pClip.y * s.invW, zNdc = pClip.z * s.invW;
  // Clipping keeps |x|, |y| <= g·w (the guard band: |raster| < 2^20 pixels), but a w that rounds to 0 (a
  // vertex at the eye under a degenerate camera) makes x/w infinite or NaN: clamp to just past the guard
  // band (NaN to its low end) so the conversion below is defined and edge functions cannot overflow.
  auto bounded = [](double v) {
    constexpr double kLimit = double(1 << 21);
    return v >= -kLimit ? (v <= kLimit ? v : kLimit) : -kLimit;
  };
  const double xRaster = bounded((static_cast<double>(xNdc) + 1.0) * 0.5 * width);
  const double yRaster = bounded((1.0 - static_cast<double>(yNdc)) * 0.5 * height);  // flip: row 0 is the top
  // Round to the nearest 1/256 pixel, ties upward: floor(v + ½) inlines to one instruction where llround is
  // a library call (this runs for every vertex). |v·256| <= 2^29: the value fits in 32 bits.
  s.X = static_cast<std::int32_t>(std::floor(xRaster * kSubpixelScale + 0.5));
  s.Y = static_cast<std::int32_t>(std::floor(yRaster * kSubpixelScale + 0.5));
  s.z = zNdc * 0.5f + 0.5f;
  return s;
}

inline ScreenVertex screenVertex(const ScreenPosition& p, const Varyings& v) {
  ScreenVertex s;
  s.X = p.X;
  s.Y = p.Y;
  s.x = static_cast<float>(static_cast<double>(p.X) / kSubpixelScale);
  s.y = static_cast<float>(static_cast<double>(p.Y) / kSubpixelScale);
  s.z = p.z;
  s.invW = p.invW;
  s.v = v;
  return s;
}

inline ScreenVertex toScreen(const ClipVertex& c, int width, int height) {
  return screenVertex(project(c.pClip, width, height), c.v);
}

// The facing of a triangle drawn without clipping, from its snapped window-space area (OpenGL 2.1 section
// 3.5.1, equation 3.6; raster y is down, so front faces have negative area): +1 front (counter-clockwise),
// −1 back, 0 when the snapped area is 0.
inline int snappedFacing(const ScreenPosition& a, const ScreenPosition& b, const ScreenPosition& c) {
  const std::int64_t area2 = (std::int64_t{b.X} - a.X) * (std::int64_t{c.Y} - a.Y) -
                             (std::int64_t{c.X} - a.X) * (std::int64_t{b.Y} - a.Y);
  return area2 < 0 ? 1 : (area2 > 0 ? -1 : 0);
}

// Twice the signed area of the snapped triangle in raster space (y down): negative for triangles that are
// counter-clockwise in OpenGL's window space (y up), i.e. front faces under glFrontFace(GL_CCW).
inline std::int64_t signedArea2(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c) {
  return (b.X - a.X) * (c.Y - a.Y) - (c.X - a.X) * (b.Y - a.Y);
}

// The facing of a whole triangle from its clip-space vertices, before clipping: the sign of
// det[x y w] (Olano and Greer 1997, "Triangle scan conversion using 2D homogeneous coordinates"), which is
// the sign of its window-space area wherever it is visible. +1 front (counter-clockwise), −1 back, 0 when
// degenerate.
inline int clipSpaceFacing(const glm::vec4& a, const glm::vec4& b, const glm::vec4& c) {
  const double det = static_cast<double>(a.x) * (static_cast<double>(b.y) * c.w - static_cast<double>(c.y) * b.w) -
                     static_cast<double>(b.x) * (static_cast<double>(a.y) * c.w - static_cast<double>(c.y) * a.w) +
                     static_cast<double>(c.x) * (static_cast<double>(a.y) * b.w - static_cast<double>(b.y) * a.w);
  return det > 0.0 ? 1 : (det < 0.0 ? -1 : 0);
}

}  // namespace phong::pipeline
