// The cameras of a job's views (phong/batch.h), and how cameras.json describes them.
#pragma once

#include <nlohmann/json.hpp>

#include "phong/batch.h"
#include "phong/render.h"

namespace phong::batch {

// View `view` of `job` for its loaded `scene`: the job's camera, a point of its orbit (which needs the
// scene's bounds, sceneBounds(scene): the second form takes them computed once for all the job's views), or
// the scene's own camera.
CameraSettings viewCamera(const Job& job, int view, const Scene& scene);
CameraSettings viewCamera(const Job& job, int view, const Scene& scene, const Bounds& bounds);

// One view in cameras.json: the pinhole K (pixels; a point K projects to (u, v) has its pixel centre at
// (u, v), as OpenCV's), worldFromCamera in OpenCV's axes (x right, y down, z forward), width, height, near,
// far; for an orthographic camera "K" is null and "orthographic" gives the height seen.
nlohmann::json cameraRecord(const CameraSettings& camera, const CameraMatrices& matrices, int width, int height);

}  // namespace phong::batch
