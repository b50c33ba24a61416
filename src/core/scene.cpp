// Scene helpers (include/phong/scene.h): the transform's matrix and the default material.
#include "phong/scene.h"

#include <glm/gtc/matrix_transform.hpp>

namespace phong {

glm::mat4 Transform::worldFromObject() const {
  if (matrix) return *matrix;
  // Applied to a point in this order: scale, rotate X, rotate Y, rotate Z, translate.
  glm::mat4 m = glm::translate(glm::mat4(1.0f), translate);
  m = glm::rotate(m, glm::radians(rotateDegrees.z), glm::vec3(0, 0, 1));
  m = glm::rotate(m, glm::radians(rotateDegrees.y), glm::vec3(0, 1, 0));
  m = glm::rotate(m, glm::radians(rotateDegrees.x), glm::vec3(1, 0, 0));
  return glm::scale(m, scale);
}

Material defaultMaterial() {
  Material m;
  m.name = "default";
  return m;
}

}  // namespace phong
