// Orbit, pan, zoom and framing of the scene's camera (camera_control.h).
#include "camera_control.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

namespace phong::view {
namespace {

// Keeps the view direction at least this far from `up` (degrees), so lookAt stays defined.
constexpr float kPoleMarginDegrees = 1.0f;

glm::vec3 rotate(glm::vec3 v, float degrees, glm::vec3 axis) {
  return glm::vec3(glm::rotate(glm::mat4(1.0f), glm::radians(degrees), axis) * glm::vec4(v, 0.0f));
}

}  // namespace

CameraSettings explicitCamera(const Scene& scene, const CameraMatrices& camera) {
  if (scene.camera.specified) return scene.camera;
  CameraSettings c;  // the automatic framing's fixed choices: fovy 45, up +Y (render.h, resolveCamera)
  c.specified = true;
  c.position = camera.eyeWorld;
  const Bounds bounds = sceneBounds(scene);
  c.target = bounds.empty() ? camera.eyeWorld - camera.backwardWorld : 0.5f * (bounds.min + bounds.max);
  c.near = camera.near;
  c.far = camera.far;
  // The height seen at the target, so that switching to orthographic keeps the framing.
  c.height = 2.0f * glm::length(c.position - c.target) * std::tan(glm::radians(c.fovy) * 0.5f);
  return c;
}

void orbit(CameraSettings& camera, float dxPixels, float dyPixels) {
  const glm::vec3 up = glm::normalize(camera.up);
  glm::vec3 offset = camera.position - camera.target;  // from the target to the eye
  offset = rotate(offset, -dxPixels * kOrbitDegreesPerPixel, up);

  // Pitch about the right axis, clamped so that the angle between the offset and `up` stays in
  // [margin, 180° − margin].
  const float distance = glm::length(offset);
  const float polar = glm::degrees(std::acos(std::clamp(glm::dot(offset / distance, up), -1.0f, 1.0f)));
  // A positive turn about up × offset moves the eye away from `up` (the polar angle grows).
  const float lowest = kPoleMarginDegrees - polar, highest = 180.0f - kPoleMarginDegrees - polar;
  const float pitch = lowest <= highest ? std::clamp(-dyPixels * kOrbitDegreesPerPixel, lowest, highest) : 0.0f;
  const glm::vec3 right = glm::cross(up, offset);
  if (glm::length(right) > 0) offset = rotate(offset, pitch, glm::normalize(right));
  camera.position = camera.target + offset;
}

void pan(CameraSettings& camera, float dxPixels, float dyPixels, int viewHeight) {
  const glm::vec3 forward = glm::normalize(camera.target - camera.position);
  const glm::vec3 right = glm::normalize(glm::cross(forward, camera.up));
  const glm::vec3 up = glm::cross(right, forward);
  // World units per pixel at the target's depth.
  const float visibleHeight = camera.projection == Projection::Orthographic
                                  ? camera.height
                                  : 2.0f * glm::length(camera.target - camera.position) *
                                        std::tan(glm::radians(camera.fovy) * 0.5f);
  const float unitsPerPixel = visibleHeight / static_cast<float>(std::max(viewHeight, 1));
  const glm::vec3 move = (-dxPixels * right + dyPixels * up) * unitsPerPixel;
  camera.position += move;
  camera.target += move;
}

void zoom(CameraSettings& camera, float steps) {
  const float factor = std::pow(0.9f, steps);
  if (camera.projection == Projection::Orthographic) {
    camera.height = std::max(camera.height * factor, 1e-6f);
    return;
  }
  const glm::vec3 offset = camera.position - camera.target;
  const float distance = std::max(glm::length(offset) * factor, 1e-4f);
  camera.position = camera.target + glm::normalize(offset) * distance;
}

void frameAll(CameraSettings& camera, const Bounds& bounds, float aspect) {
  if (bounds.empty()) return;
  const glm::vec3 centre = 0.5f * (bounds.min + bounds.max);
  const float radius = std::max(0.5f * glm::length(bounds.max - bounds.min), 1e-6f);
  const float halfFovy = glm::radians(camera.fovy) * 0.5f;
  const float halfFovx = std::atan(std::tan(halfFovy) * aspect);
  const float distance = 1.08f * radius / std::sin(std::min(halfFovy, halfFovx));
  glm::vec3 direction = camera.position - camera.target;
  direction = glm::length(direction) > 0 ? glm::normalize(direction) : glm::vec3(0, 0, 1);
  camera.target = centre;
  camera.position = centre + direction * distance;
  camera.near = std::max(distance - 1.5f * radius, 0.01f * distance);
  camera.far = distance + 1.5f * radius;
  camera.height = 2.16f * radius * std::max(1.0f, 1.0f / aspect);
}

}  // namespace phong::view
