// The vertex stage (see vertex_stage.h).
#include "pipeline/vertex_stage.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace phong::pipeline {

glm::mat3 normalWorldFromObject(const glm::mat4& worldFromObject) {
  return glm::transpose(glm::inverse(glm::mat3(worldFromObject)));
}

void transformVertices(std::span<const glm::vec3> positionsObject, std::span<const glm::vec3> normalsObject,
                       const glm::mat4& worldFromObject, const glm::mat4& clipFromWorld,
                       std::vector<ClipVertex>& out) {
  out.resize(positionsObject.size());
  transformVertices(positionsObject, normalsObject, worldFromObject, clipFromWorld, std::span<ClipVertex>(out));
}

void transformVertices(std::span<const glm::vec3> positionsObject, std::span<const glm::vec3> normalsObject,
                       const glm::mat4& worldFromObject, const glm::mat4& clipFromWorld,
                       std::span<ClipVertex> out) {
  const glm::mat3 nWorldFromObject = normalWorldFromObject(worldFromObject);
  for (std::size_t i = 0; i < positionsObject.size(); ++i) {
    const glm::vec4 pWorld = worldFromObject * glm::vec4(positionsObject[i], 1.0f);
    glm::vec3 nWorld = nWorldFromObject * normalsObject[i];
    const float len = glm::length(nWorld);
    nWorld = len > 0.0f ? nWorld / len : nWorld;
    out[i].pClip = clipFromWorld * pWorld;
    out[i].v = Varyings{glm::vec3(pWorld), nWorld, glm::vec3(0.0f)};
  }
}

}  // namespace phong::pipeline
