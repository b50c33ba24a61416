// The vertex stage: object space to world space (for lighting) and to clip space (for rasterization).
//
// Normals are transformed with the inverse transpose of the model matrix, so non-uniform scale keeps them
// perpendicular to the surface (the mistake of tinyrenderer's issue #155 is transforming them with the
// model matrix itself), then renormalised.
#pragma once

#include <cmath>
#include <span>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace phong::pipeline {

// What the rasterizer interpolates across a triangle (in this order, as floats): the world position, the
// world normal, the Gouraud colour, the secondary (specular) colour of Gouraud with maps, and the texture
// coordinates. Flat and Phong shading leave `color` unused; untextured parts leave `secondary` and `uv` 0.
struct Varyings {
  glm::vec3 pWorld;
  glm::vec3 nWorld;
  glm::vec3 color;
  glm::vec3 secondary;
  glm::vec2 uv;
};
inline constexpr int kVaryingFloats = 14;
static_assert(sizeof(Varyings) == kVaryingFloats * sizeof(float));

struct ClipVertex {
  glm::vec4 pClip;  // clip space (OpenGL): inside the view volume when −w <= x, y, z <= w
  Varyings v;
};

// glm::mat3(transpose(inverse(worldFromObject))): the matrix that maps object normals to world normals.
glm::mat3 normalWorldFromObject(const glm::mat4& worldFromObject);

// The three matrices of the vertex stage, column-major as glm's.
struct VertexTransform {
  glm::mat4 worldFromObject;
  glm::mat4 clipFromWorld;
  glm::mat3 nWorldFromObject;  // normalWorldFromObject(worldFromObject)
};

inline VertexTransform makeVertexTransform(const glm::mat4& worldFromObject, const glm::mat4& clipFromWorld) {
  return {worldFromObject, clipFromWorld, normalWorldFromObject(worldFromObject)};
}

// One vertex. Every product and sum is spelled out as a fused multiply-add (or a plain product where a sum
// starts), in this order, so that the result does not depend on how a compiler contracts a·b + c: the
// tiled renderer's SIMD vertex stage (pipeline/vertex_batch.h) performs exactly these operations on 16
// vertices at once and must produce the same bits.
//   pWorld = M·(p, 1) = ((M3 + M0·px) + M1·py) + M2·pz        (per row; M3 the translation column)
//   pClip  = C·pWorld = ((C0·wx + C1·wy) + C2·wz) + C3·ww
//   nWorld = N·n / |N·n|, |v| = √((vx·vx + vy·vy) + vz·vz), n left as it is when its length is 0 (or NaN)
inline ClipVertex transformVertex(const VertexTransform& t, const glm::vec3& p, const glm::vec3& n) {
  const glm::mat4 &M = t.worldFromObject, &C = t.clipFromWorld;
  const glm::mat3& N = t.nWorldFromObject;
  glm::vec4 w;
  for (int r = 0; r < 4; ++r) w[r] = std::fma(M[2][r], p.z, std::fma(M[1][r], p.y, std::fma(M[0][r], p.x, M[3][r])));
  ClipVertex out;
  for (int r = 0; r < 4; ++r)
    out.pClip[r] = std::fma(C[3][r], w.w, std::fma(C[2][r], w.z, std::fma(C[1][r], w.y, C[0][r] * w.x)));
  glm::vec3 nw;
  for (int r = 0; r < 3; ++r) nw[r] = std::fma(N[2][r], n.z, std::fma(N[1][r], n.y, N[0][r] * n.x));
  const float len = std::sqrt(std::fma(nw.z, nw.z, std::fma(nw.y, nw.y, nw.x * nw.x)));
  const float d = len > 0.0f ? len : 1.0f;  // x/1 = x: the normal unchanged
  out.v = Varyings{glm::vec3(w), glm::vec3(nw.x / d, nw.y / d, nw.z / d), glm::vec3(0.0f), glm::vec3(0.0f), glm::vec2(0.0f)};
  return out;
}

// Transforms every vertex. `normalsObject` has one unit normal per position. `out` is resized (its capacity
// is reused across frames); `color` is set to zero.
void transformVertices(std::span<const glm::vec3> positionsObject, std::span<const glm::vec3> normalsObject,
                       const glm::mat4& worldFromObject, const glm::mat4& clipFromWorld,
                       std::vector<ClipVertex>& out);

// The same into `out`, which has one element per position (for transforming a range in parallel).
void transformVertices(std::span<const glm::vec3> positionsObject, std::span<const glm::vec3> normalsObject,
                       const glm::mat4& worldFromObject, const glm::mat4& clipFromWorld,
                       std::span<ClipVertex> out);

}  // namespace phong::pipeline

namespace phong::pipeline {

// Varyings form a vector space: the rasterizer and the clipper interpolate them with these (lerp also any part
// of them with the same operations: raster/scanline's walk of fewer attributes).
inline Varyings operator+(const Varyings& a, const Varyings& b) {
  return {a.pWorld + b.pWorld, a.nWorld + b.nWorld, a.color + b.color, a.secondary + b.secondary, a.uv + b.uv};
}
inline Varyings operator-(const Varyings& a, const Varyings& b) {
  return {a.pWorld - b.pWorld, a.nWorld - b.nWorld, a.color - b.color, a.secondary - b.secondary, a.uv - b.uv};
}
inline Varyings operator*(const Varyings& a, float s) {
  return {a.pWorld * s, a.nWorld * s, a.color * s, a.secondary * s, a.uv * s};
}
template <class V>
V lerp(const V& a, const V& b, float t) {
  return a + (b - a) * t;
}

}  // namespace phong::pipeline
