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
  const VertexTransform t = makeVertexTransform(worldFromObject, clipFromWorld);
  for (std::size_t i = 0; i < positionsObject.size(); ++i) out[i] = transformVertex(t, positionsObject[i], normalsObject[i]);
}

}  // namespace phong::pipeline
