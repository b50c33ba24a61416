// The camera's matrices and the scene's bounds and default lights (include/phong/render.h).
//
// Clip space and depth follow OpenGL: gluPerspective / glOrtho projections, a right-handed view space
// looking down −Z, NDC depth in [−1, 1] mapped to window depth [0, 1].
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "phong/render.h"

namespace phong {

Bounds sceneBounds(const Scene& scene) {
  Bounds b;
  for (const Object& object : scene.objects) {
    const glm::mat4 worldFromObject = object.transform.worldFromObject();
    for (const MeshPart& part : object.parts) {
      for (const glm::vec3& pObject : part.mesh->positions) {
        const glm::vec3 pWorld = glm::vec3(worldFromObject * glm::vec4(pObject, 1.0f));
        if (!std::isfinite(pWorld.x) || !std::isfinite(pWorld.y) || !std::isfinite(pWorld.z)) continue;
        b.min = glm::min(b.min, pWorld);
        b.max = glm::max(b.max, pWorld);
      }
    }
  }
  return b;
}

CameraMatrices resolveCamera(const Scene& scene) {
  CameraSettings cam = scene.camera;
  const float aspect = static_cast<float>(scene.image.width) / static_cast<float>(scene.image.height);

  if (!cam.specified) {
    // Frame the bounding sphere of the scene from +Z: the distance at which the sphere fits the narrower
    // of the vertical and horizontal fields of view, with a small margin.
    const Bounds b = sceneBounds(scene);
    cam = CameraSettings{};
    if (!b.empty()) {
      const glm::vec3 centre = 0.5f * (b.min + b.max);
      const float radius = std::max(0.5f * glm::length(b.max - b.min), 1e-6f);
      const float halfFovy = glm::radians(cam.fovy) * 0.5f;
      const float halfFovx = std::atan(std::tan(halfFovy) * aspect);
      const float distance = 1.08f * radius / std::sin(std::min(halfFovy, halfFovx));
      cam.target = centre;
      cam.position = centre + glm::vec3(0.0f, 0.0f, distance);
      cam.near = std::max(distance - 1.5f * radius, 0.01f * distance);
      cam.far = distance + 1.5f * radius;
      cam.height = 2.16f * radius;
    }
  }

  CameraMatrices m;
  m.eyeWorld = cam.position;
  m.backwardWorld = glm::normalize(cam.position - cam.target);
  m.near = cam.near;
  m.far = cam.far;
  m.viewFromWorld = glm::lookAt(cam.position, cam.target, cam.up);
  if (cam.projection == Projection::Perspective) {
    m.clipFromView = glm::perspective(glm::radians(cam.fovy), aspect, cam.near, cam.far);
  } else {
    const float halfH = 0.5f * cam.height, halfW = halfH * aspect;
    m.clipFromView = glm::ortho(-halfW, halfW, -halfH, halfH, cam.near, cam.far);
  }
  m.clipFromWorld = m.clipFromView * m.viewFromWorld;
  return m;
}

std::vector<Light> resolveLights(const Scene& scene, const CameraMatrices& camera) {
  if (!scene.lights.empty()) return scene.lights;
  Light headlight;  // white, unattenuated, at the eye
  headlight.type = LightType::Point;
  headlight.position = camera.eyeWorld;
  return {headlight};
}

}  // namespace phong
