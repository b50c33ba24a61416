// The distance of a world point from the eye along the viewing axis (phong/render.h's viewDepth), inline for
// the loops that write it for every pixel (render/surface_geometry.cpp): the one formula, which viewDepth
// itself calls.
#pragma once

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "phong/render.h"

namespace phong::render {

inline double viewDepthOf(const CameraMatrices& camera, const glm::vec3& pWorld) {
  // In double: the difference of two nearby floats and the dot product keep their 24 bits.
  return -glm::dot(glm::dvec3(pWorld) - glm::dvec3(camera.eyeWorld), glm::dvec3(camera.backwardWorld));
}

}  // namespace phong::render
