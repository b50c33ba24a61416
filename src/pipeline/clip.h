// Homogeneous clipping of triangles (Sutherland and Hodgman 1974, in clip space as Blinn and Newell 1978).
//
// A triangle is clipped against the near and far planes (−w <= z <= w), which also guarantees w > 0 for
// everything that reaches the perspective divide, and against a guard band in x and y (|x|, |y| <= g·w),
// which bounds window coordinates so the rasterizer's fixed-point arithmetic cannot overflow. The guard band
// is far outside the image, so it never cuts visible pixels; the rasterizer clips to the image itself.
// Attributes are interpolated linearly in clip space, which is exact for attributes that are linear there
// (all of ours).
#pragma once

#include <cmath>

#include "pipeline/vertex_stage.h"

namespace phong::pipeline {

// 3 vertices, and each of the 6 planes can add at most one.
inline constexpr int kMaxClipVertices = 9;

enum class ClipResult { Inside, Clipped, Outside };

struct ClippedPolygon {
  ClipVertex v[kMaxClipVertices];
  int count = 0;  // a convex polygon, to be drawn as the fan (v0, v[i], v[i+1])
};

// Whether a clip-space position is inside all six planes (finite, −w <= z <= w, |x|, |y| <= g·w): exactly
// the test clipTriangle applies, so a triangle of three such vertices comes back Inside and unchanged.
inline bool insideClipVolume(const glm::vec4& p, float g) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(p.w)) return false;
  return p.z + p.w >= 0.0f && p.w - p.z >= 0.0f && std::fma(g, p.w, p.x) >= 0.0f &&
         std::fma(g, p.w, -p.x) >= 0.0f && std::fma(g, p.w, p.y) >= 0.0f && std::fma(g, p.w, -p.y) >= 0.0f;
}

// Clips triangle (a, b, c) with guard band factor `guardBand` (g above). When Inside, `out` is the triangle
// unchanged; when Outside, out.count is 0.
ClipResult clipTriangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, float guardBand,
                        ClippedPolygon& out);

}  // namespace phong::pipeline
