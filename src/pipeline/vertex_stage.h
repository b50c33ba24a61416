// The vertex stage: object space to world space (for lighting) and to clip space (for rasterization).
//
// Normals are transformed with the inverse transpose of the model matrix, so non-uniform scale keeps them
// perpendicular to the surface (the mistake of tinyrenderer's issue #155 is transforming them with the
// model matrix itself), then renormalised.
#pragma once

#include <span>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace phong::pipeline {

// What the rasterizer interpolates across a triangle (in this order, as floats): the world position, the
// world normal and the Gouraud colour. Flat and Phong shading leave `color` unused.
struct Varyings {
  glm::vec3 pWorld;
  glm::vec3 nWorld;
  glm::vec3 color;
};
inline constexpr int kVaryingFloats = 9;
static_assert(sizeof(Varyings) == kVaryingFloats * sizeof(float));

struct ClipVertex {
  glm::vec4 pClip;  // clip space (OpenGL): inside the view volume when −w <= x, y, z <= w
  Varyings v;
};

// glm::mat3(transpose(inverse(worldFromObject))): the matrix that maps object normals to world normals.
glm::mat3 normalWorldFromObject(const glm::mat4& worldFromObject);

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

// Varyings form a vector space: the rasterizer and the clipper interpolate them with these.
inline Varyings operator+(const Varyings& a, const Varyings& b) {
  return {a.pWorld + b.pWorld, a.nWorld + b.nWorld, a.color + b.color};
}
inline Varyings operator-(const Varyings& a, const Varyings& b) {
  return {a.pWorld - b.pWorld, a.nWorld - b.nWorld, a.color - b.color};
}
inline Varyings operator*(const Varyings& a, float s) { return {a.pWorld * s, a.nWorld * s, a.color * s}; }
inline Varyings lerp(const Varyings& a, const Varyings& b, float t) { return a + (b - a) * t; }

}  // namespace phong::pipeline
