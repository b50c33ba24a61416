// The scalar evaluation of the model for the reference renderer and the tools (render/shading.h).
#include "render/shading.h"

#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "texture/color_space.h"

namespace phong::render {

lighting::Reflection<float> reflectionAt(const ShadeContext& c, const glm::vec3& pWorld, const glm::vec3& nWorld) {
  const glm::vec3 E = eyeDirection(c, pWorld);
  return lighting::evaluate<float>(c.model, c.lights, c.material, c.Ga, toLighting(pWorld), toLighting(nWorld),
                                   toLighting(E));
}

glm::vec3 shadePoint(const ShadeContext& c, const glm::vec3& pWorld, const glm::vec3& nWorld) {
  const lighting::Vec3<float> I = lighting::clampColor(reflectionAt(c, pWorld, nWorld).total());
  return {I.x, I.y, I.z};
}

glm::vec3 shadePoint(const ShadeContext& c, const glm::vec3& pWorld, const glm::vec3& nWorld, const texture::Texels& k) {
  const lighting::Reflection<float> r = reflectionAt(c, pWorld, nWorld);
  const lighting::Vec3<float> I =
      lighting::clampColor(r.modulated(toLighting(k.ke), toLighting(k.ka), toLighting(k.kd), toLighting(k.ks)));
  return {I.x, I.y, I.z};
}

SeparateColors separateColorsAt(const ShadeContext& c, const glm::vec3& pWorld, const glm::vec3& nWorld) {
  const lighting::Reflection<float> r = reflectionAt(c, pWorld, nWorld);
  const lighting::Vec3<float> P = lighting::clampColor(r.primary()), S = lighting::clampColor(r.specular);
  return {{P.x, P.y, P.z}, {S.x, S.y, S.z}};
}

glm::vec3 modulateSeparate(const ShadeContext& c, const texture::Texels& k, const glm::vec3& primary,
                           const glm::vec3& secondary) {
  return glm::clamp(c.material.Me * k.ke + k.kd * primary + k.ks * secondary, 0.0f, 1.0f);
}

std::uint8_t outputByte(float c, ColorSpace space) {
  return space == ColorSpace::Srgb ? srgbEncoder().encode(c) : lighting::quantize(c);
}

glm::vec3 centroidWorld(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) { return (a + b + c) / 3.0f; }

glm::vec3 faceNormalWorld(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  const glm::vec3 n = glm::cross(b - a, c - a);
  const float len2 = glm::dot(n, n);
  return normalizable(len2) ? n / std::sqrt(len2) : glm::vec3(0.0f, 0.0f, 1.0f);
}

}  // namespace phong::render
