// Cameras as calibration tools give them (issue 17): K's projection with an off-centre principal point, a
// pose in OpenCV or OpenGL axes, the distance along the viewing axis, and the scene-file keys for them.
#include <cmath>
#include <optional>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "phong/error.h"
#include "phong/render.h"
#include "phong/scene_io.h"
#include "phong/scene_writer.h"

namespace phong {
namespace {

constexpr int W = 160, H = 120;
const CameraIntrinsics K{150.0f, 140.0f, 61.0f, 47.5f};

// A rigid pose that is neither the identity nor axis-aligned (camera space → world).
glm::mat4 pose() {
  glm::mat4 T = glm::translate(glm::mat4(1.0f), glm::vec3(0.4f, -0.3f, 1.2f));
  T = glm::rotate(T, glm::radians(25.0f), glm::vec3(0, 1, 0));
  return glm::rotate(T, glm::radians(-10.0f), glm::vec3(1, 0, 0));
}

// Raster position (pixels, y down) of a world point under the camera's matrices, as the viewport maps it.
glm::dvec2 raster(const CameraMatrices& m, const glm::vec3& pWorld) {
  const glm::dvec4 c = glm::dmat4(m.clipFromWorld) * glm::dvec4(glm::dvec3(pWorld), 1.0);
  return {(c.x / c.w + 1.0) * 0.5 * W, (1.0 - c.y / c.w) * 0.5 * H};
}

Scene sceneWith(const CameraSettings& camera) {
  Scene s;
  s.image.width = W;
  s.image.height = H;
  s.camera = camera;
  return s;
}

TEST(CameraIntrinsics, PointsLandWhereKProjectsThemInBothConventions) {
  const glm::vec3 pointsCv[] = {{-0.9f, -0.6f, 3.0f}, {0.7f, 0.4f, 2.5f}, {0.0f, 0.0f, 3.5f}, {1.1f, -0.2f, 9.0f}};
  for (CameraConvention convention : {CameraConvention::OpenCV, CameraConvention::OpenGL}) {
    SCOPED_TRACE(convention == CameraConvention::OpenCV ? "opencv" : "opengl");
    CameraSettings c;
    c.specified = true;
    c.intrinsics = K;
    c.convention = convention;
    // The same physical camera: OpenGL's axes are OpenCV's with y and z flipped.
    const glm::mat4 cvFromGl = glm::scale(glm::mat4(1.0f), glm::vec3(1, -1, -1));
    c.worldFromCamera = convention == CameraConvention::OpenCV ? pose() : pose() * cvFromGl;
    const CameraMatrices m = resolveCamera(sceneWith(c));
    for (const glm::vec3& p : pointsCv) {
      const glm::vec3 pWorld = glm::vec3(pose() * glm::vec4(p, 1.0f));
      // K's pixel coordinates put pixel centres on integers; raster space at half-integers.
      const double u = K.fx * p.x / p.z + K.cx, v = K.fy * p.y / p.z + K.cy;
      const glm::dvec2 r = raster(m, pWorld);
      EXPECT_NEAR(r.x - 0.5, u, 1e-4);
      EXPECT_NEAR(r.y - 0.5, v, 1e-4);
      EXPECT_NEAR(viewDepth(m, pWorld), p.z, 1e-5 * p.z);
    }
  }
}

TEST(CameraIntrinsics, CentredKIsGluPerspective) {
  // fy = (H/2) / tan(fovy/2) and a centred principal point give gluPerspective's matrix.
  const float fovy = 45.0f, fy = 0.5f * H / std::tan(glm::radians(fovy) * 0.5f);
  const glm::mat4 a = clipFromViewOfIntrinsics({fy, fy, 0.5f * (W - 1), 0.5f * (H - 1)}, W, H, 0.1f, 100.0f);
  const glm::mat4 b = glm::perspective(glm::radians(fovy), float(W) / H, 0.1f, 100.0f);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(a[i][j], b[i][j], 1e-5f) << i << "," << j;
}

TEST(CameraIntrinsics, ViewDepthOfALookAtCameraIsTheDistanceAlongItsAxis) {
  CameraSettings c;
  c.specified = true;
  c.position = {1, 2, 3};
  c.target = {1, 2, -7};
  const CameraMatrices m = resolveCamera(sceneWith(c));
  EXPECT_DOUBLE_EQ(viewDepth(m, {5.0f, -1.0f, -0.75f}), 3.75);  // any point of the plane z = −0.75
}

TEST(CameraIntrinsics, SceneFileKeysRoundTrip) {
  const std::string text = R"({"image": {"width": 160, "height": 120}, "camera": {
      "intrinsics": {"fx": 150, "fy": 140, "cx": 61, "cy": 47.5},
      "worldFromCamera": [1, 0, 0, 0.5,  0, 0, -1, 0,  0, 1, 0, 2,  0, 0, 0, 1], "convention": "opencv"},
      "objects": [{"mesh": {"primitive": "cube"}, "transform": {"matrix": [2, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}}]})";
  const Scene s = parseScene(text, "k.json");
  ASSERT_TRUE(s.camera.intrinsics && s.camera.worldFromCamera);
  EXPECT_EQ(s.camera.intrinsics->cy, 47.5f);
  EXPECT_EQ((*s.camera.worldFromCamera)[3][0], 0.5f);  // row-major in the file: column 3 is the translation
  EXPECT_EQ((*s.camera.worldFromCamera)[1][2], 1.0f);  // row 2, column 1
  EXPECT_EQ(s.camera.convention, CameraConvention::OpenCV);
  ASSERT_TRUE(s.objects[0].transform.matrix);
  EXPECT_EQ(s.objects[0].transform.worldFromObject()[3][0], 1.0f);
  const Scene again = parseScene(sceneToJson(s, "k.json"), "k.json");
  EXPECT_TRUE(again.camera == s.camera);
  EXPECT_TRUE(again.objects[0].transform == s.objects[0].transform);
}

std::optional<Error> parseError(const std::string& text) {
  try {
    parseScene(text, "k.json");
  } catch (const Error& e) {
    return e;
  }
  return std::nullopt;
}

TEST(CameraIntrinsics, BadKeysAreRefusedAtTheirPath) {
  const std::string pose = R"("worldFromCamera": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1])";
  const std::pair<std::string, std::string> cases[] = {
      {R"({"camera": {"intrinsics": {"fx": 0, "fy": 1, "cx": 0, "cy": 0}}})", "camera.intrinsics.fx"},
      {R"({"camera": {"intrinsics": {"fx": 1, "fy": 1, "cx": 0}}})", "camera.intrinsics.cy"},
      {R"({"camera": {"intrinsics": {"fx": 1, "fy": 1, "cx": 0, "cy": 0}, "fovy": 30}})", "camera.fovy"},
      {R"({"camera": {"intrinsics": {"fx": 1, "fy": 1, "cx": 0, "cy": 0}, "projection": "orthographic"}})",
       "camera.projection"},
      {"{\"camera\": {" + pose + ", \"position\": [0, 0, 1]}}", "camera.position"},
      {R"({"camera": {"worldFromCamera": [2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}})", "camera.worldFromCamera"},
      {R"({"camera": {"worldFromCamera": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,1,1]}})", "camera.worldFromCamera"},
      {R"({"camera": {"worldFromCamera": [1,0,0]}})", "camera.worldFromCamera"},
      {R"({"camera": {"convention": "opencv"}})", "camera.convention"},
      {"{\"camera\": {" + pose + ", \"convention\": \"vulkan\"}}", "camera.convention"},
      {R"({"objects": [{"mesh": {"primitive": "cube"}, "transform": {"matrix": [0,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,1]}}]})",
       "objects[0].transform.matrix"},
      {R"({"objects": [{"mesh": {"primitive": "cube"}, "transform": {"scale": 2, "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}}]})",
       "objects[0].transform.scale"},
  };
  for (const auto& [text, where] : cases) {
    SCOPED_TRACE(text);
    const std::optional<Error> e = parseError(text);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->where(), where) << e->what();
  }
}

}  // namespace
}  // namespace phong
