// The scalar evaluation of the model for the reference renderer and the tools (render/shading.h).
#include "render/shading.h"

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

}  // namespace phong::render
