// Where the reflection model is evaluated: the one function the three shading modes call.
//
// flat:    once per triangle, at its centroid, with its geometric normal;
// gouraud: once per vertex, with the vertex normal; the clamped colours are interpolated;
// phong:   once per pixel, with the interpolated normal renormalised and the interpolated position.
// All three call shadePoint, which calls lighting::evaluate: the model itself is written only once.
#pragma once

#include <span>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "lighting/lighting.h"
#include "phong/scene.h"
#include "texture/sampling.h"

namespace phong::render {

struct ShadeContext {
  std::span<const lighting::LightSource> lights;
  lighting::SurfaceMaterial material;
  glm::vec3 Ga{0.2f};
  LightingModel model = LightingModel::Phong;
  Viewer viewer = Viewer::Local;
  glm::vec3 eyeWorld{0.0f};
  glm::vec3 backwardWorld{0.0f, 0.0f, 1.0f};
  texture::MaterialMaps maps;  // the material's maps; none: the equation as without textures
};

inline lighting::Vec3<float> toLighting(const glm::vec3& v) { return {v.x, v.y, v.z}; }

// E: toward the eye (local viewer), or the camera's backward axis (infinite viewer, OpenGL's (0,0,1) in
// eye coordinates).
inline glm::vec3 eyeDirection(const ShadeContext& c, const glm::vec3& pWorld) {
  return c.viewer == Viewer::Local ? glm::normalize(c.eyeWorld - pWorld) : c.backwardWorld;
}

// The equation's terms at world point P with unit world normal N, and the clamped colour there. Not inline,
// on purpose: the reference renderer, explain and the AOVs run this one compiled copy, so they agree to
// the last bit (compiled inline into different callers, floating-point contraction may round differently).
lighting::Reflection<float> reflectionAt(const ShadeContext& c, const glm::vec3& pWorld, const glm::vec3& nWorld);
glm::vec3 shadePoint(const ShadeContext& c, const glm::vec3& pWorld, const glm::vec3& nWorld);
// The same with the material's texels at the point (Phong shading with maps).
glm::vec3 shadePoint(const ShadeContext& c, const glm::vec3& pWorld, const glm::vec3& nWorld, const texture::Texels& k);

// Gouraud and flat shading with maps light without the texels and apply them per pixel, as OpenGL's
// GL_MODULATE with GL_SEPARATE_SPECULAR_COLOR: the primary colour P = Ga·Ma + Σ att·spot·(La·Ma + Ld·Md·N·L)
// and the secondary S = Σ att·spot·Ls·Ms·f, each clamped where lit (vertex or centroid); the pixel is
// clamp(Me·ke + kd·P + ks·S). An ambient map cannot be told apart from the diffuse one inside P: kd
// scales all of it (docs/lighting.md).
struct SeparateColors {
  glm::vec3 primary{0.0f}, secondary{0.0f};
};
SeparateColors separateColorsAt(const ShadeContext& c, const glm::vec3& pWorld, const glm::vec3& nWorld);
glm::vec3 modulateSeparate(const ShadeContext& c, const texture::Texels& k, const glm::vec3& primary,
                           const glm::vec3& secondary);

// The byte written for a clamped colour channel: round(255·c), or its sRGB encoding under srgb.
std::uint8_t outputByte(float c, ColorSpace space);

// Whether a normal of squared length len2 can be normalised: not where it vanishes (interpolated normals
// that cancel, a degenerate face) nor where its square overflows. For float and for a SIMD batch: every
// renderer decides its fallbacks here. Always inlined: in the shading loops GCC kept it a call per batch
// (docs/performance.md).
inline constexpr float kMaxNormalLength2 = 3.0e38f;
template <class T>
[[gnu::always_inline]] inline auto normalizable(const T& len2) {
  return len2 > T(0.0f) && len2 < T(kMaxNormalLength2);
}

// The centroid of the triangle (a, b, c) and its unit geometric normal (counter-clockwise winding;
// (0, 0, 1) when degenerate), world space. Not inline, for the same reason.
glm::vec3 centroidWorld(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c);
glm::vec3 faceNormalWorld(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c);

// Where flat shading evaluates the model for the triangle (a, b, c) of world-space vertices: at its
// centroid, with its unit geometric normal, negated (normalSign −1) for a back face lit from behind. The
// renderers' flat colour, explain's and the AOVs' flat terms are all computed here.
struct FlatPoint {
  glm::vec3 pWorld, nWorld;
};
inline FlatPoint flatPoint(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, float normalSign = 1.0f) {
  return {centroidWorld(a, b, c), normalSign * faceNormalWorld(a, b, c)};
}

}  // namespace phong::render
