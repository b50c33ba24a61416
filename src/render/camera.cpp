// The camera's matrices and the scene's bounds and default lights (include/phong/render.h).
//
// Clip space and depth follow OpenGL: gluPerspective / glOrtho projections, a right-handed view space
// looking down −Z, NDC depth in [−1, 1] mapped to window depth [0, 1].
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "phong/render.h"
#include "render/view_depth.h"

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

glm::mat4 clipFromViewOfIntrinsics(const CameraIntrinsics& K, int width, int height, float near, float far) {
  // The projection takes view space (OpenGL axes: y up, looking down −Z, d = −z the distance along the
  // axis) to clip space so that after the divide by w = d, raster x = u + 0.5 and raster y = v + 0.5 with
  // u = fx·x/d + cx, v = −fy·y/d + cy (K's pixel coordinates put pixel centres on integers, raster space at
  // half-integers: src/pipeline/viewport.h). Solving NDC x = 2(u + 0.5)/W − 1 and NDC y = 1 − 2(v + 0.5)/H
  // for the rows gives the off-centre terms in the third column; depth is gluPerspective's.
  const double W = width, H = height, n = near, f = far;
  glm::dmat4 m(0.0);
  m[0][0] = 2.0 * K.fx / W;
  m[2][0] = (W - 2.0 * K.cx - 1.0) / W;
  m[1][1] = 2.0 * K.fy / H;
  m[2][1] = (2.0 * K.cy + 1.0 - H) / H;
  m[2][2] = -(f + n) / (f - n);
  m[3][2] = -2.0 * f * n / (f - n);
  m[2][3] = -1.0;
  return glm::mat4(m);
}

glm::mat4 viewFromWorldOfPose(const glm::mat4& worldFromCamera, CameraConvention convention) {
  // OpenCV's camera space is OpenGL's turned half a turn about x: y and z flip.
  const glm::dmat4 viewFromCamera =
      convention == CameraConvention::OpenCV ? glm::dmat4(glm::dvec4(1, 0, 0, 0), glm::dvec4(0, -1, 0, 0),
                                                           glm::dvec4(0, 0, -1, 0), glm::dvec4(0, 0, 0, 1))
                                             : glm::dmat4(1.0);
  return glm::mat4(viewFromCamera * glm::inverse(glm::dmat4(worldFromCamera)));
}

CameraSettings framingCamera(const Bounds& b, const glm::vec3& direction, float fovy, float aspect,
                             std::optional<float> distance) {
  // The distance at which the bounding sphere fits the narrower of the vertical and horizontal fields of
  // view, with a small margin.
  CameraSettings cam;
  cam.specified = true;
  cam.fovy = fovy;
  if (b.empty()) return cam;
  const glm::vec3 centre = 0.5f * (b.min + b.max);
  const float radius = std::max(0.5f * glm::length(b.max - b.min), 1e-6f);
  const float halfFovy = glm::radians(fovy) * 0.5f;
  const float halfFovx = std::atan(std::tan(halfFovy) * aspect);
  const float d = distance ? *distance : 1.08f * radius / std::sin(std::min(halfFovy, halfFovx));
  cam.target = centre;
  cam.position = centre + d * direction;
  cam.near = std::max(d - 1.5f * radius, 0.01f * d);
  cam.far = d + 1.5f * radius;
  cam.height = 2.16f * radius;
  return cam;
}

CameraMatrices resolveCamera(const Scene& scene) {
  CameraSettings cam = scene.camera;
  const float aspect = static_cast<float>(scene.image.width) / static_cast<float>(scene.image.height);

  if (!cam.specified) cam = framingCamera(sceneBounds(scene), glm::vec3(0.0f, 0.0f, 1.0f), 45.0f, aspect);

  CameraMatrices m;
  m.near = cam.near;
  m.far = cam.far;
  if (cam.worldFromCamera) {
    m.viewFromWorld = viewFromWorldOfPose(*cam.worldFromCamera, cam.convention);
    const glm::dmat4 worldFromView = glm::inverse(glm::dmat4(m.viewFromWorld));
    m.eyeWorld = glm::vec3(worldFromView[3]);
    m.backwardWorld = glm::vec3(glm::normalize(glm::dvec3(worldFromView[2])));  // view space's +Z
  } else {
    m.eyeWorld = cam.position;
    m.backwardWorld = glm::normalize(cam.position - cam.target);
    m.viewFromWorld = glm::lookAt(cam.position, cam.target, cam.up);
  }
  if (cam.intrinsics) {
    m.clipFromView =
        clipFromViewOfIntrinsics(*cam.intrinsics, scene.image.width, scene.image.height, cam.near, cam.far);
  } else if (cam.projection == Projection::Perspective) {
    m.clipFromView = glm::perspective(glm::radians(cam.fovy), aspect, cam.near, cam.far);
  } else {
    const float halfH = 0.5f * cam.height, halfW = halfH * aspect;
    m.clipFromView = glm::ortho(-halfW, halfW, -halfH, halfH, cam.near, cam.far);
  }
  m.clipFromWorld = m.clipFromView * m.viewFromWorld;
  return m;
}

double viewDepth(const CameraMatrices& camera, const glm::vec3& pWorld) { return render::viewDepthOf(camera, pWorld); }

std::vector<Light> resolveLights(const Scene& scene, const CameraMatrices& camera) {
  if (!scene.lights.empty()) return scene.lights;
  Light headlight;  // white, unattenuated, at the eye
  headlight.type = LightType::Point;
  headlight.position = camera.eyeWorld;
  return {headlight};
}

}  // namespace phong
