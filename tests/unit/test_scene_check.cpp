// Scenes and meshes built in code (the Python module's): checkScene refuses what the parser refuses, with
// the parser's JSON path; checkMesh finds non-finite vertices, indices out of range and bad normals.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "phong/error.h"
#include "phong/mesh.h"
#include "phong/scene_io.h"

namespace phong {
namespace {

TEST(CheckScene, RefusesWhatTheParserRefusesWithItsPath) {
  Scene s = demoScene();
  EXPECT_NO_THROW(checkScene(s));
  auto whereOf = [](const Scene& bad) -> std::string {
    try {
      checkScene(bad);
    } catch (const Error& e) {
      return e.where();
    }
    return "(no error)";
  };
  Scene a = s;
  a.image.width = 0;
  EXPECT_EQ(whereOf(a), "image.width");
  Scene b = s;
  b.camera.specified = true;
  b.camera.fovy = std::nanf("");
  EXPECT_EQ(whereOf(b), "camera.fovy");
  Scene c = s;
  c.lights.push_back(Light{});
  c.lights.back().spotCutoff = 100;
  c.lights.back().type = LightType::Spot;
  EXPECT_EQ(whereOf(c), "lights[" + std::to_string(c.lights.size() - 1) + "].spotCutoff");
  Scene d = s;
  d.objects[0].where.clear();
  d.objects[0].parts[0].material = 99;
  EXPECT_EQ(whereOf(d), "objects[0].parts[0].material");
  Scene e = s;
  e.objects[0].where.clear();
  e.objects[0].transform.matrix = glm::mat4(0.0f);
  EXPECT_EQ(whereOf(e), "objects[0].transform");
}

TEST(CheckMesh, FindsNonFiniteVerticesBadIndicesAndNormals) {
  auto whereOf = [](Mesh m) -> std::string {
    try {
      checkMesh(m, "m");
    } catch (const Error& e) {
      return e.where();
    }
    return "(no error)";
  };
  Mesh good;
  good.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  good.indices = {0, 1, 2};
  EXPECT_EQ(whereOf(good), "(no error)");
  Mesh a = good;
  a.positions[2].y = INFINITY;
  EXPECT_EQ(whereOf(a), "vertices[2]");
  Mesh b = good;
  b.indices = {0, 1, 2, 2, 1, 3};
  EXPECT_EQ(whereOf(b), "faces[1]");
  Mesh c = good;
  c.normals = {{0, 0, 2}, {0, 0, 1}, {0, 0, 0}};
  EXPECT_EQ(whereOf(c), "normals[2]");
  Mesh d = good;
  d.normals = {{0, 0, 2}, {0, 0, 1}, {0, 3, 0}};
  checkMesh(d, "d");
  EXPECT_EQ(d.normals[0], glm::vec3(0, 0, 1));
  EXPECT_EQ(d.normals[2], glm::vec3(0, 1, 0));
  Mesh e = good;
  e.uvs = {{0, 0}, {1, 0}};
  EXPECT_EQ(whereOf(e), "uvs");
  e.uvs.push_back({NAN, 0});
  EXPECT_EQ(whereOf(e), "uvs[2]");
  e.uvs[2] = {-3, 7};  // outside [0, 1] is what wrap modes are for
  EXPECT_EQ(whereOf(e), "(no error)");
}

}  // namespace
}  // namespace phong
