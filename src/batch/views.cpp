// Orbits and camera records (src/batch/views.h).
#include "batch/views.h"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace phong::batch {

CameraSettings viewCamera(const Job& job, int view, const Scene& scene) {
  return viewCamera(job, view, scene, job.orbit ? sceneBounds(scene) : Bounds{});
}

CameraSettings viewCamera(const Job& job, int view, const Scene& scene, const Bounds& bounds) {
  if (!job.orbit) return job.views.empty() ? scene.camera : job.views[static_cast<std::size_t>(view)];
  const Orbit& o = *job.orbit;
  const double t = o.count > 1 ? static_cast<double>(view) / (o.count - 1) : 0.0;
  const double elevation = glm::radians(o.elevationMin + t * (o.elevationMax - o.elevationMin));
  const double azimuth = glm::radians(o.azimuth + 360.0 * view / o.count);
  // Azimuth 0 looks from +Z (the default framing's side), 90° from +X.
  const glm::vec3 direction(static_cast<float>(std::cos(elevation) * std::sin(azimuth)),
                            static_cast<float>(std::sin(elevation)),
                            static_cast<float>(std::cos(elevation) * std::cos(azimuth)));
  const float aspect = static_cast<float>(scene.image.width) / static_cast<float>(scene.image.height);
  return framingCamera(bounds, direction, o.fovy, aspect, o.distance);
}

nlohmann::json cameraRecord(const CameraSettings& camera, const CameraMatrices& m, int width, int height) {
  // OpenCV's camera axes are OpenGL's view axes with y and z reversed.
  const glm::dmat4 worldFromView = glm::inverse(glm::dmat4(m.viewFromWorld));
  const glm::dmat4 worldFromCamera = worldFromView * glm::dmat4(glm::dvec4(1, 0, 0, 0), glm::dvec4(0, -1, 0, 0),
                                                                 glm::dvec4(0, 0, -1, 0), glm::dvec4(0, 0, 0, 1));
  nlohmann::json pose = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < 4; ++c) row.push_back(worldFromCamera[c][r]);  // glm is column-major
    pose.push_back(row);
  }
  nlohmann::json j;
  j["width"] = width;
  j["height"] = height;
  j["convention"] = "opencv";
  j["worldFromCamera"] = pose;
  j["near"] = m.near;
  j["far"] = m.far;
  const glm::dmat4 P(m.clipFromView);
  if (camera.projection == Projection::Orthographic && !camera.intrinsics) {
    j["K"] = nullptr;
    j["orthographic"] = {{"height", camera.height}};
  } else {
    // A view point (x, y, z), z < 0, lands on raster x = (P00·x/(−z) − P20 + 1)·W/2 (pixels from the left
    // edge) and raster y = (1 − P11·y/(−z) + P21)·H/2 (from the top); in OpenCV's axes X = x, Y = −y,
    // Z = −z, and the pixel centre of (u, v) is raster (u + 0.5, v + 0.5).
    const double fx = P[0][0] * width / 2, fy = P[1][1] * height / 2;
    const double cx = (1 - P[2][0]) * width / 2 - 0.5, cy = (1 + P[2][1]) * height / 2 - 0.5;
    j["K"] = {{fx, 0.0, cx}, {0.0, fy, cy}, {0.0, 0.0, 1.0}};
  }
  return j;
}

}  // namespace phong::batch
