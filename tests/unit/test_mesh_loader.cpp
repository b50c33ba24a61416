// Tests of loadMeshFile (src/io/mesh_loader.cpp) on Debian's assimp-testmodels, on tiny OBJ files written
// into a temporary directory, and on the team's third-party data in ../shared/data (skipped when absent).
// Expected triangle counts come from small parsers in this file that read the files independently of
// Assimp, or from /work/shared/data/README.md where a comment says so.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <functional>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "phong/error.h"
#include "phong/mesh_io.h"

namespace {

namespace fs = std::filesystem;
using phong::ErrorCode;
using phong::MeshFile;

const std::string kModels = PHONG_ASSIMP_MODELS;
const std::string kShared = PHONG_SHARED_DATA;

// ---- independent readers -------------------------------------------------------------------------------

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Sum of n-2 over `f` records with n >= 3 corners (fan triangulation, as the data README counts).
std::size_t objTriangles(const std::string& path) {
  std::istringstream in(readAll(path));
  std::string line;
  std::size_t tris = 0;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag, corner;
    if (!(ls >> tag) || tag != "f") continue;
    std::size_t n = 0;
    while (ls >> corner) ++n;
    if (n >= 3) tris += n - 2;
  }
  return tris;
}

// Kd per material name in a .mtl file.
std::map<std::string, glm::vec3> mtlDiffuse(const std::string& path) {
  std::istringstream in(readAll(path));
  std::string line, current;
  std::map<std::string, glm::vec3> kd;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag)) continue;
    if (tag == "newmtl") ls >> current;
    if (tag == "Kd") {
      glm::vec3 c;
      ls >> c.x >> c.y >> c.z;
      kd[current] = c;
    }
  }
  return kd;
}

struct PlyHeader {
  bool binary = false;
  std::size_t vertices = 0, faces = 0, vertexBytes = 0;
  std::size_t dataStart = 0;
};

// Only the subset the test files use: float vertex properties, then `list uchar int` faces.
PlyHeader plyHeader(const std::string& data) {
  PlyHeader h;
  const std::size_t end = data.find("end_header");
  std::istringstream in(data.substr(0, end));
  std::string line, element;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "format") {
      std::string f;
      ls >> f;
      h.binary = f != "ascii";
    } else if (tag == "element") {
      std::size_t n;
      ls >> element >> n;
      (element == "vertex" ? h.vertices : h.faces) = n;
    } else if (tag == "property" && element == "vertex") {
      h.vertexBytes += 4;
    }
  }
  h.dataStart = data.find('\n', end) + 1;
  return h;
}

std::size_t plyTriangles(const std::string& path) {
  const std::string data = readAll(path);
  const PlyHeader h = plyHeader(data);
  std::size_t tris = 0;
  if (!h.binary) {
    std::istringstream in(data.substr(h.dataStart));
    std::string line;
    for (std::size_t v = 0; v < h.vertices; ++v) std::getline(in, line);
    for (std::size_t f = 0; f < h.faces; ++f) {
      std::size_t n = 0;
      in >> n;
      std::getline(in, line);
      if (n >= 3) tris += n - 2;
    }
    return tris;
  }
  std::size_t at = h.dataStart + h.vertices * h.vertexBytes;
  for (std::size_t f = 0; f < h.faces; ++f) {
    const auto n = static_cast<unsigned char>(data.at(at));
    at += 1 + 4 * std::size_t{n};
    if (n >= 3) tris += n - 2;
  }
  return tris;
}

std::size_t stlTriangles(const std::string& path) {
  const std::string data = readAll(path);
  std::size_t facets = 0;
  if (data.rfind("solid", 0) == 0 && data.find("facet") != std::string::npos) {
    for (std::size_t at = data.find("facet normal"); at != std::string::npos; at = data.find("facet normal", at + 1))
      ++facets;
    return facets;
  }
  std::uint32_t n;
  std::memcpy(&n, data.data() + 80, 4);  // binary STL: 80-byte header, then the little-endian count
  return n;
}

std::size_t gltfMeshTriangles(const nlohmann::json& g, int mesh) {
  std::size_t tris = 0;
  for (const auto& prim : g["meshes"][mesh]["primitives"]) {
    const int mode = prim.value("mode", 4);
    const int acc = prim.contains("indices") ? prim["indices"].get<int>() : prim["attributes"]["POSITION"].get<int>();
    const std::size_t count = g["accessors"][acc]["count"].get<std::size_t>();
    if (mode == 4) tris += count / 3;
    if ((mode == 5 || mode == 6) && count >= 3) tris += count - 2;
  }
  return tris;
}

// Triangles of every mesh instance reachable from the default scene's nodes, or (perInstance false) of
// every mesh once.
std::size_t gltfTriangles(const nlohmann::json& g, bool perInstance = true) {
  std::size_t tris = 0;
  if (!perInstance) {
    for (std::size_t m = 0; m < g["meshes"].size(); ++m) tris += gltfMeshTriangles(g, static_cast<int>(m));
    return tris;
  }
  auto visit = [&](auto&& self, int node) -> void {
    const auto& n = g["nodes"][node];
    if (n.contains("mesh")) tris += gltfMeshTriangles(g, n["mesh"].get<int>());
    if (n.contains("children"))
      for (const auto& c : n["children"]) self(self, c.get<int>());
  };
  for (const auto& root : g["scenes"][g.value("scene", 0)]["nodes"]) visit(visit, root.get<int>());
  return tris;
}

nlohmann::json gltfJson(const std::string& path) {
  const std::string data = readAll(path);
  if (data.rfind("glTF", 0) != 0) return nlohmann::json::parse(data);
  // GLB: 12-byte header, then the JSON chunk (length, type "JSON", bytes).
  std::uint32_t length;
  std::memcpy(&length, data.data() + 12, 4);
  return nlohmann::json::parse(data.substr(20, length));
}

std::vector<unsigned char> base64Decode(const std::string& s) {
  std::vector<unsigned char> out;
  unsigned bits = 0;
  int have = 0;
  for (char c : s) {
    int v;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+') v = 62;
    else if (c == '/') v = 63;
    else continue;
    bits = (bits << 6) | static_cast<unsigned>(v);
    have += 6;
    if (have >= 8) {
      have -= 8;
      out.push_back(static_cast<unsigned char>((bits >> have) & 0xFF));
    }
  }
  return out;
}

// docs/lighting.md, "Materials from glTF files" (defined below, with the other glTF helpers).
void expectPhongFromPbr(const phong::Material& mat, glm::vec3 base, float metallic, float roughness);
glm::vec3 baseColorOf(const nlohmann::json& material);

// ---- helpers ---------------------------------------------------------------------------------------------

std::size_t triangles(const MeshFile& f) {
  std::size_t n = 0;
  for (const auto& m : f.meshes) n += m.triangleCount();
  return n;
}

class TempDir {
 public:
  TempDir() {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("phong_mesh_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string write(const std::string& name, const std::string& content) const {
    const std::string p = (path_ / name).string();
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }
  std::string path() const { return path_.string(); }

 private:
  fs::path path_;
};

bool exists(const std::string& p) { return fs::exists(p); }

#define REQUIRE_FILE(p)                                                    \
  do {                                                                     \
    if (!exists(p)) GTEST_SKIP() << "test data not present: " << (p);      \
  } while (0)

// Expects loadMeshFile(path) to throw phong::Error with `code`, naming the path in what().
void expectError(const std::string& path, ErrorCode code, const std::string& messagePart = "") {
  try {
    phong::loadMeshFile(path);
    ADD_FAILURE() << "no error for " << path;
  } catch (const phong::Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    if (!messagePart.empty()) {
      EXPECT_NE(std::string(e.what()).find(messagePart), std::string::npos) << e.what();
    }
  }
}

void expectUnitNormals(const MeshFile& f) {
  for (const auto& m : f.meshes) {
    ASSERT_TRUE(m.hasNormals());
    for (const auto& n : m.normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
  }
}

void expectValidIndices(const MeshFile& f) {
  for (const auto& m : f.meshes) {
    ASSERT_EQ(m.indices.size() % 3, 0u);
    for (auto i : m.indices) ASSERT_LT(i, m.positions.size());
    EXPECT_TRUE(m.materialIndex >= -1 && m.materialIndex < static_cast<int>(f.materials.size()));
  }
}

// ---- Assimp's test models ---------------------------------------------------------------------------------

TEST(MeshLoader, AssimpObjBox) {
  const std::string p = kModels + "/OBJ/box.obj";
  REQUIRE_FILE(p);
  const MeshFile f = phong::loadMeshFile(p);
  EXPECT_EQ(objTriangles(p), 12u);  // 6 quads
  EXPECT_EQ(triangles(f), objTriangles(p));
  EXPECT_EQ(f.stats.trianglesLoaded, 12u);
  EXPECT_EQ(f.stats.degenerateDropped, 0u);
  expectValidIndices(f);
  for (const auto& m : f.meshes) EXPECT_FALSE(m.hasNormals());
}

TEST(MeshLoader, AssimpPlyAscii) {
  const std::string p = kModels + "/PLY/cube.ply";
  REQUIRE_FILE(p);
  const MeshFile f = phong::loadMeshFile(p);
  EXPECT_EQ(triangles(f), plyTriangles(p));
  EXPECT_EQ(f.stats.trianglesLoaded, 12u);
  expectValidIndices(f);
}

TEST(MeshLoader, AssimpPlyBinary) {
  const std::string p = kModels + "/PLY/cube_binary.ply";
  REQUIRE_FILE(p);
  const MeshFile f = phong::loadMeshFile(p);
  EXPECT_EQ(plyTriangles(p), 12u);
  EXPECT_EQ(triangles(f), 12u);
  expectValidIndices(f);
}

TEST(MeshLoader, AssimpStlAscii) {
  const std::string p = kModels + "/STL/triangle.stl";
  REQUIRE_FILE(p);
  const MeshFile f = phong::loadMeshFile(p);
  EXPECT_EQ(stlTriangles(p), 1u);
  EXPECT_EQ(triangles(f), 1u);
}

TEST(MeshLoader, AssimpStlBinaryWithDegenerates) {
  const std::string p = kModels + "/STL/Spider_binary.stl";
  REQUIRE_FILE(p);
  const MeshFile f = phong::loadMeshFile(p);
  // Every facet is either loaded or dropped as degenerate (the README lists 56 zero-normal facets).
  EXPECT_EQ(stlTriangles(p), 1368u);
  EXPECT_EQ(f.stats.trianglesLoaded + f.stats.degenerateDropped, 1368u);
  EXPECT_EQ(f.stats.trianglesLoaded, triangles(f));
  EXPECT_GT(f.stats.degenerateDropped, 0u);
  EXPECT_LE(f.stats.degenerateDropped, 56u);
  expectValidIndices(f);
}

TEST(MeshLoader, AssimpGltfSeparateBin) {
  const std::string p = kModels + "/glTF2/BoxTextured-glTF/BoxTextured.gltf";
  REQUIRE_FILE(p);
  const MeshFile f = phong::loadMeshFile(p);
  EXPECT_EQ(gltfTriangles(gltfJson(p)), 12u);
  EXPECT_EQ(triangles(f), 12u);
  expectUnitNormals(f);
  expectValidIndices(f);
}

TEST(MeshLoader, AssimpGlb) {
  const std::string p = kModels + "/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";
  REQUIRE_FILE(p);
  const MeshFile f = phong::loadMeshFile(p);
  EXPECT_EQ(gltfTriangles(gltfJson(p)), 12u);
  EXPECT_EQ(triangles(f), 12u);
  expectUnitNormals(f);
}

TEST(MeshLoader, AssimpGlbNodeHierarchy) {
  const std::string p = kModels + "/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";
  REQUIRE_FILE(p);
  const MeshFile f = phong::loadMeshFile(p);
  // The data README counts each primitive once: 75 730 triangles, 10 413 with repeated indices and 6 with
  // zero area. Several meshes are instanced by more than one node, and every instance is loaded.
  const nlohmann::json g = gltfJson(p);
  EXPECT_EQ(gltfTriangles(g, false), 75730u);
  const std::size_t expected = gltfTriangles(g);
  EXPECT_EQ(expected, 121496u);
  EXPECT_EQ(f.stats.trianglesLoaded + f.stats.degenerateDropped, expected);
  EXPECT_EQ(f.stats.trianglesLoaded, triangles(f));
  // Per instance, counted by a separate script over the decoded buffer: 11 154 repeated-index triangles
  // and 6 zero-area ones.
  EXPECT_EQ(f.stats.degenerateDropped, 11154u + 6u);
  EXPECT_EQ(f.stats.nonTriangleSkipped, 0u);
  EXPECT_GT(f.meshes.size(), 1u);
  expectValidIndices(f);
}

TEST(MeshLoader, AssimpObjPointsAndLinesSkipped) {
  const std::string p = kModels + "/OBJ/testmixed.obj";
  REQUIRE_FILE(p);
  const MeshFile f = phong::loadMeshFile(p);
  EXPECT_EQ(triangles(f), 12u);  // 6 `f` quads
  // 6 `p` records of 4 points each, and 6 `l` polylines of 4 points (3 segments each).
  EXPECT_EQ(f.stats.nonTriangleSkipped, 6u * 4u + 6u * 3u);
}

TEST(MeshLoader, AssimpObjWithMtl) {
  const std::string p = kModels + "/OBJ/spider.obj";
  REQUIRE_FILE(p);
  const MeshFile f = phong::loadMeshFile(p);
  EXPECT_EQ(f.stats.trianglesLoaded + f.stats.degenerateDropped, objTriangles(p));
  const auto kd = mtlDiffuse(kModels + "/OBJ/spider.mtl");
  ASSERT_EQ(kd.size(), 5u);
  std::size_t matched = 0;
  for (const auto& m : f.materials) {
    auto it = kd.find(m.name);
    if (it == kd.end()) continue;
    ++matched;
    EXPECT_FLOAT_EQ(m.diffuse.x, it->second.x) << m.name;
    EXPECT_FLOAT_EQ(m.diffuse.y, it->second.y) << m.name;
    EXPECT_FLOAT_EQ(m.diffuse.z, it->second.z) << m.name;
    EXPECT_FLOAT_EQ(m.ambient.x, 0.2f) << m.name;  // every material of spider.mtl has Ka 0.2
  }
  EXPECT_EQ(matched, 5u);
  for (const auto& m : f.meshes) EXPECT_GE(m.materialIndex, 0);
  expectValidIndices(f);
  expectUnitNormals(f);
}

// ---- tiny OBJ files ----------------------------------------------------------------------------------------

TEST(MeshLoader, ObjQuadsAndNgonsTriangulated) {
  TempDir dir;
  const std::string p = dir.write("ngons.obj",
                                  "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"      // a square
                                  "v 3 0 0\nv 4 0 0\nv 4.5 1 0\nv 3.5 2 0\nv 2.5 1 0\n"  // a convex pentagon
                                  "v 6 0 0\nv 7 0 0\nv 7.5 1 0\nv 7 2 0\nv 6 2 0\nv 5.5 1 0\n"  // a hexagon
                                  "f 1 2 3 4\nf 5 6 7 8 9\nf 10 11 12 13 14 15\n");
  const MeshFile f = phong::loadMeshFile(p);
  EXPECT_EQ(triangles(f), 2u + 3u + 4u);
  EXPECT_EQ(f.stats.degenerateDropped, 0u);
  // Triangulation keeps the winding: every triangle faces +Z like its polygon.
  for (const auto& m : f.meshes)
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
      const auto& P = m.positions;
      const auto* i = &m.indices[3 * t];
      EXPECT_GT(glm::cross(P[i[1]] - P[i[0]], P[i[2]] - P[i[0]]).z, 0.0f);
    }
}

TEST(MeshLoader, ObjNegativeIndicesAndCrlf) {
  TempDir dir;
  const std::string p = dir.write("neg.obj",
                                  "# relative indices\r\n"
                                  "v 0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\nv 0 1 0\r\n"
                                  "f -4 -3 -2 -1\r\n"
                                  "v 0 0 1\r\nv 1 0 1\r\nv 1 1 1\r\n"
                                  "f -3 -2 -1\r\n");
  const MeshFile f = phong::loadMeshFile(p);
  EXPECT_EQ(triangles(f), 3u);
  std::set<float> zs;
  for (const auto& m : f.meshes)
    for (auto i : m.indices) zs.insert(m.positions[i].z);
  EXPECT_EQ(zs, (std::set<float>{0.0f, 1.0f}));  // the second face uses the second block of vertices
}

TEST(MeshLoader, ObjDegenerateTriangleDroppedAndCounted) {
  TempDir dir;
  const std::string p = dir.write("degenerate.obj",
                                  "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\n"
                                  "f 1 2 3\n"   // fine
                                  "f 1 2 4\n"   // collinear: zero area
                                  "f 1 1 3\n");  // repeated index
  const MeshFile f = phong::loadMeshFile(p);
  EXPECT_EQ(triangles(f), 1u);
  EXPECT_EQ(f.stats.trianglesLoaded, 1u);
  EXPECT_EQ(f.stats.degenerateDropped, 2u);
  // The vertex only the dropped triangle used is gone too.
  for (const auto& m : f.meshes) EXPECT_EQ(m.positions.size(), 3u);
}

TEST(MeshLoader, ObjNormalsMissing) {
  TempDir dir;
  const std::string p = dir.write("plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const MeshFile f = phong::loadMeshFile(p);
  ASSERT_EQ(f.meshes.size(), 1u);
  EXPECT_FALSE(f.meshes[0].hasNormals());
  EXPECT_TRUE(f.meshes[0].normals.empty());
}

TEST(MeshLoader, ObjNormalsKeptAndUnit) {
  TempDir dir;
  // Deliberately not the face's normal and not unit length: the file's direction is kept, renormalised.
  const std::string p = dir.write("normals.obj",
                                  "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                  "vn 0 0 2\nvn 0 3 4\nvn 1 0 0\n"
                                  "f 1//1 2//2 3//3\n");
  const MeshFile f = phong::loadMeshFile(p);
  ASSERT_EQ(f.meshes.size(), 1u);
  const auto& m = f.meshes[0];
  ASSERT_TRUE(m.hasNormals());
  std::map<std::tuple<float, float, float>, glm::vec3> byPosition;
  for (std::size_t v = 0; v < m.positions.size(); ++v)
    byPosition[{m.positions[v].x, m.positions[v].y, m.positions[v].z}] = m.normals[v];
  auto near = [](glm::vec3 a, glm::vec3 b) { return glm::distance(a, b) < 1e-6f; };
  EXPECT_TRUE(near(byPosition.at({0, 0, 0}), {0, 0, 1}));
  EXPECT_TRUE(near(byPosition.at({1, 0, 0}), {0, 0.6f, 0.8f}));
  EXPECT_TRUE(near(byPosition.at({0, 1, 0}), {1, 0, 0}));
}

TEST(MeshLoader, ObjZeroNormalRepaired) {
  TempDir dir;
  // The file's zero normal has no direction: it gets the generated one (the face's +Z), the others stay.
  const std::string p = dir.write("zero.obj",
                                  "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                  "vn 0 0 0\nvn 0 1 0\nvn 1 0 0\n"
                                  "f 1//1 2//2 3//3\n");
  const MeshFile f = phong::loadMeshFile(p);
  ASSERT_EQ(f.meshes.size(), 1u);
  const auto& m = f.meshes[0];
  ASSERT_TRUE(m.hasNormals());
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    const glm::vec3 q = m.positions[v];
    const glm::vec3 want = q == glm::vec3(0, 0, 0) ? glm::vec3(0, 0, 1) : q == glm::vec3(1, 0, 0) ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    EXPECT_LT(glm::distance(m.normals[v], want), 1e-6f) << v;
  }
}

TEST(MeshLoader, AssimpGlbBadNormalsRenormalised) {
  const std::string p = kModels + "/glTF2/BoxBadNormals-glTF-Binary/BoxBadNormals.glb";
  REQUIRE_FILE(p);
  const MeshFile f = phong::loadMeshFile(p);
  EXPECT_EQ(triangles(f), gltfTriangles(gltfJson(p)));
  expectUnitNormals(f);
}

TEST(MeshLoader, GltfMirroringNodeKeepsFrontFaces) {
  TempDir dir;
  // One counter-clockwise triangle (0,0,0), (1,0,0), (0,1,0) facing +Z, under a node that mirrors X.
  // The mirror image still faces +Z, which needs two corners swapped once the transform is applied.
  const std::string p = dir.write("mirror.gltf", R"({
    "asset": {"version": "2.0"},
    "scene": 0, "scenes": [{"nodes": [0]}],
    "nodes": [{"mesh": 0, "scale": [-1, 1, 1]}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                   "min": [0, 0, 0], "max": [1, 1, 0]}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "buffers": [{"byteLength": 36,
                 "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}]
  })");
  const MeshFile f = phong::loadMeshFile(p);
  ASSERT_EQ(triangles(f), 1u);
  const auto& m = f.meshes[0];
  const auto& P = m.positions;
  float minX = 0.0f;
  for (const auto& q : P) minX = std::min(minX, q.x);
  EXPECT_EQ(minX, -1.0f);  // the mirror was applied
  EXPECT_GT(glm::cross(P[m.indices[1]] - P[m.indices[0]], P[m.indices[2]] - P[m.indices[0]]).z, 0.0f);
}

TEST(MeshLoader, ObjMaterialsExact) {
  TempDir dir;
  dir.write("m.mtl",
            "newmtl first\nKa 0.1 0.2 0.3\nKd 0.4 0.5 0.6\nKs 0.7 0.8 0.9\nNs 42\nKe 1 2 3\n"
            "newmtl second\nKa 0 0 0\nKd 0.25 0.5 0.75\nKs 0 0 0\nNs 7\n");
  const std::string p = dir.write("m.obj",
                                  "mtllib m.mtl\n"
                                  "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                  "usemtl second\nf 1 2 3\n"
                                  "usemtl first\nf 2 4 3\n");
  const MeshFile f = phong::loadMeshFile(p);
  std::map<std::string, const phong::Material*> byName;
  for (const auto& m : f.materials) byName[m.name] = &m;
  ASSERT_TRUE(byName.count("first"));
  ASSERT_TRUE(byName.count("second"));
  const phong::Material& a = *byName["first"];
  EXPECT_EQ(a.ambient, glm::vec3(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(a.diffuse, glm::vec3(0.4f, 0.5f, 0.6f));
  EXPECT_EQ(a.specular, glm::vec3(0.7f, 0.8f, 0.9f));
  EXPECT_EQ(a.emission, glm::vec3(1.0f, 2.0f, 3.0f));
  EXPECT_EQ(a.shininess, 42.0f);
  EXPECT_EQ(byName["second"]->diffuse, glm::vec3(0.25f, 0.5f, 0.75f));
  EXPECT_EQ(byName["second"]->shininess, 7.0f);
  // Each mesh's materialIndex points at the material its `usemtl` named.
  ASSERT_EQ(f.meshes.size(), 2u);
  for (const auto& m : f.meshes) {
    ASSERT_GE(m.materialIndex, 0);
    const auto& mat = f.materials[static_cast<std::size_t>(m.materialIndex)];
    // Only triangle (2,4,3) has the vertex (1,1,0).
    bool hasCorner = false;
    for (const auto& p : m.positions) hasCorner |= p == glm::vec3(1, 1, 0);
    EXPECT_EQ(mat.name, hasCorner ? "first" : "second");
  }
}

// ---- errors --------------------------------------------------------------------------------------------------

TEST(MeshLoader, ErrorMissingFile) {
  TempDir dir;
  expectError(dir.path() + "/does_not_exist.obj", ErrorCode::FileNotFound);
}

TEST(MeshLoader, ErrorDirectory) {
  TempDir dir;
  fs::create_directories(dir.path() + "/sub.obj");
  expectError(dir.path() + "/sub.obj", ErrorCode::FileUnreadable);
}

TEST(MeshLoader, ErrorUnreadable) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: file permissions do not stop reads";
  TempDir dir;
  const std::string p = dir.write("locked.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  fs::permissions(p, fs::perms::none);
  expectError(p, ErrorCode::FileUnreadable);
}

TEST(MeshLoader, ErrorNotARegularFile) {
  TempDir dir;
  const std::string p = dir.path() + "/pipe.obj";
  ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
  expectError(p, ErrorCode::FileUnreadable);  // and must not block waiting for a writer
}

TEST(MeshLoader, ErrorEmptyFile) {
  TempDir dir;
  expectError(dir.write("empty.obj", ""), ErrorCode::MeshLoad, "empty file");
  expectError(dir.write("empty.ply", ""), ErrorCode::MeshLoad, "empty file");
}

TEST(MeshLoader, ErrorGarbage) {
  TempDir dir;
  expectError(dir.write("garbage.obj", "this is not a mesh file at all\nnor is this line\n"), ErrorCode::MeshLoad);
  expectError(dir.write("garbage.xyzzy", "\x01\x02\x03 binary junk \xff\xfe"), ErrorCode::MeshLoad);
  expectError(dir.write("garbage.stl", "solid x\nendsolid x\n"), ErrorCode::MeshLoad);
}

TEST(MeshLoader, ErrorNoTriangles) {
  TempDir dir;
  expectError(dir.write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\np 1 2 3\nl 1 2\n"), ErrorCode::MeshLoad);
  expectError(dir.write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"), ErrorCode::MeshLoad, "no triangles");
}

TEST(MeshLoader, ErrorGzip) {
  TempDir dir;
  expectError(dir.write("mesh.ply.gz", std::string("\x1f\x8b\x08\x00\x00\x00\x00\x00", 8)), ErrorCode::MeshLoad, "gzip");
  // Recognised by content as well as by name.
  expectError(dir.write("disguised.ply", std::string("\x1f\x8b\x08\x00\x00\x00\x00\x00", 8)), ErrorCode::MeshLoad, "gzip");
}

TEST(MeshLoader, ErrorObjIndexOutOfRange) {
  // Assimp's invalid/malformed.obj: indices 12, -1, 0 on an 8-vertex cube. Our reader names the line of the
  // first bad one (Assimp said "Invalid face index", without a place).
  const std::string p = kShared + "/meshes/06_nasty/obj/assimp_malformed_out_of_range.obj";
  REQUIRE_FILE(p);
  expectError(p, ErrorCode::MeshLoad, ":23: vertex index 12 out of range (8 vertices so far)");
}

// ---- the team's shared data ------------------------------------------------------------------------------

TEST(MeshLoader, SharedBoxGltfRootRotation) {
  const std::string p = kShared + "/meshes/01_tiny/Box.gltf";
  REQUIRE_FILE(p);
  const MeshFile f = phong::loadMeshFile(p);
  EXPECT_EQ(triangles(f), 12u);
  ASSERT_EQ(f.meshes.size(), 1u);
  const auto& m = f.meshes[0];
  expectUnitNormals(f);

  glm::vec3 lo(1e9f), hi(-1e9f);
  for (const auto& q : m.positions) lo = glm::min(lo, q), hi = glm::max(hi, q);
  EXPECT_EQ(lo, glm::vec3(-0.5f));
  EXPECT_EQ(hi, glm::vec3(0.5f));

  // A cube's box, and even its set of (position, normal) pairs, is the same after any quarter turn, so
  // check corner by corner against the raw buffer (Assimp keeps the triangle order): the root matrix maps
  // (x, y, z) to (x, z, -y), for positions and normals alike.
  const nlohmann::json g = gltfJson(p);
  const std::string uri = g["buffers"][0]["uri"].get<std::string>();
  const auto bytes = base64Decode(uri.substr(uri.find(',') + 1));
  auto where = [&](int accessor) {
    const auto& a = g["accessors"][accessor];
    const auto& view = g["bufferViews"][a["bufferView"].get<int>()];
    return view.value("byteOffset", std::size_t{0}) + a.value("byteOffset", std::size_t{0});
  };
  auto vec3s = [&](int accessor) {  // tightly packed float VEC3 (the file has no byteStride)
    std::vector<glm::vec3> out(g["accessors"][accessor]["count"].get<std::size_t>());
    std::memcpy(out.data(), bytes.data() + where(accessor), 12 * out.size());
    return out;
  };
  const auto& prim = g["meshes"][0]["primitives"][0];
  ASSERT_EQ(g["accessors"][prim["indices"].get<int>()]["componentType"].get<int>(), 5123);  // uint16
  std::vector<std::uint16_t> rawIndices(g["accessors"][prim["indices"].get<int>()]["count"].get<std::size_t>());
  std::memcpy(rawIndices.data(), bytes.data() + where(prim["indices"].get<int>()), 2 * rawIndices.size());
  const auto rawP = vec3s(prim["attributes"]["POSITION"].get<int>());
  const auto rawN = vec3s(prim["attributes"]["NORMAL"].get<int>());
  auto rotate = [](glm::vec3 v) { return glm::vec3(v.x, v.z, -v.y); };
  ASSERT_EQ(m.indices.size(), rawIndices.size());
  for (std::size_t c = 0; c < rawIndices.size(); ++c) {
    const glm::vec3 q = m.positions[m.indices[c]], n = m.normals[m.indices[c]];
    EXPECT_LT(glm::distance(q, rotate(rawP[rawIndices[c]])), 1e-6f) << "corner " << c;
    EXPECT_LT(glm::distance(n, rotate(rawN[rawIndices[c]])), 1e-6f) << "corner " << c;
    EXPECT_NEAR(glm::dot(q, n), 0.5f, 1e-5f);  // every normal points out of its own face
  }

  // glTF material: metallic-roughness as Phong (docs/lighting.md): the file gives only baseColorFactor,
  // so metallic and roughness are glTF's defaults, 1 and 1: all of the base colour is specular. OpenGL's
  // ambient.
  ASSERT_GE(m.materialIndex, 0);
  const auto& mat = f.materials[static_cast<std::size_t>(m.materialIndex)];
  const auto& pbr = g["materials"][0]["pbrMetallicRoughness"];
  ASSERT_FALSE(pbr.contains("metallicFactor"));
  ASSERT_FALSE(pbr.contains("roughnessFactor"));
  expectPhongFromPbr(mat, baseColorOf(g["materials"][0]), 1.0f, 1.0f);
  EXPECT_EQ(mat.ambient, glm::vec3(0.2f));
  EXPECT_FALSE(mat.textured());
  EXPECT_TRUE(m.uvs.empty());  // the file has no TEXCOORD_0
}

TEST(MeshLoader, SharedTinyObjCubeMaterials) {
  const std::string p = kShared + "/meshes/01_tiny/cube_tinyobj/cube.obj";
  REQUIRE_FILE(p);
  const MeshFile f = phong::loadMeshFile(p);
  EXPECT_EQ(triangles(f), 12u);
  EXPECT_EQ(objTriangles(p), 12u);
  std::map<std::string, std::size_t> trianglesPerMaterial;
  for (const auto& m : f.meshes) {
    ASSERT_GE(m.materialIndex, 0);
    const auto& mat = f.materials[static_cast<std::size_t>(m.materialIndex)];
    trianglesPerMaterial[mat.name] += m.triangleCount();
    if (mat.name == "white") {
      EXPECT_EQ(mat.diffuse, glm::vec3(1, 1, 1));
    }
    if (mat.name == "red") {
      EXPECT_EQ(mat.diffuse, glm::vec3(1, 0, 0));
    }
    if (mat.name == "green") {
      EXPECT_EQ(mat.diffuse, glm::vec3(0, 1, 0));
    }
  }
  // 4 white faces (the "back" face inherits white), 1 red, 1 green.
  EXPECT_EQ(trianglesPerMaterial, (std::map<std::string, std::size_t>{{"white", 8}, {"red", 2}, {"green", 2}}));
}

TEST(MeshLoader, SharedStanfordBunny) {
  const std::string p = kShared + "/meshes/03_medium/stanford-bunny.obj";
  REQUIRE_FILE(p);
  const auto t0 = std::chrono::steady_clock::now();
  const MeshFile f = phong::loadMeshFile(p);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "[ timing   ] loadMeshFile(stanford-bunny.obj): " << ms << " ms\n";
  EXPECT_EQ(triangles(f), 69451u);  // the data README's count; objTriangles agrees
  EXPECT_EQ(objTriangles(p), 69451u);
  EXPECT_EQ(f.stats.degenerateDropped, 0u);
  for (const auto& m : f.meshes) EXPECT_FALSE(m.hasNormals());
  expectValidIndices(f);
}

TEST(MeshLoader, SharedSuzanne) {
  const std::string p = kShared + "/meshes/02_small/suzanne.obj";
  REQUIRE_FILE(p);
  const MeshFile f = phong::loadMeshFile(p);
  EXPECT_EQ(triangles(f), 968u);  // 468 quads + 32 triangles (README); objTriangles agrees
  EXPECT_EQ(objTriangles(p), 968u);
  expectUnitNormals(f);
}

TEST(MeshLoader, SharedCornellBoxCrlfNegativeIndices) {
  const std::string p = kShared + "/meshes/05_scenes/CornellBox_McGuire/CornellBox-Original.obj";
  REQUIRE_FILE(p);
  ASSERT_NE(readAll(p).find("\r\n"), std::string::npos);
  const MeshFile f = phong::loadMeshFile(p);
  EXPECT_EQ(triangles(f), 36u);  // 18 quads (README)
  EXPECT_EQ(objTriangles(p), 36u);
  expectValidIndices(f);
  std::map<std::string, const phong::Material*> byName;
  for (const auto& m : f.materials) byName[m.name] = &m;
  ASSERT_TRUE(byName.count("light"));
  EXPECT_EQ(byName["light"]->emission, glm::vec3(17, 12, 4));
  ASSERT_TRUE(byName.count("leftWall"));
  EXPECT_EQ(byName["leftWall"]->diffuse, glm::vec3(1.0f, 0.065f, 0.05f));
  // The scene is 2 units across (McGuire's boxes are about [-1,1] wide, 0..2 high).
  glm::vec3 lo(1e9f), hi(-1e9f);
  for (const auto& m : f.meshes)
    for (const auto& q : m.positions) lo = glm::min(lo, q), hi = glm::max(hi, q);
  EXPECT_NEAR(hi.y - lo.y, 2.0f, 0.1f);
}

// A program that cannot fork (the Python module) names a helper, started with posix_spawn: the same
// meshes come back, and a helper that fails is an error, not a hang.
TEST(MeshLoader, AssimpInASpawnedHelper) {
  const std::string p = kModels + "/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";
  REQUIRE_FILE(p);
  const MeshFile forked = phong::loadMeshFile(p);
  struct Restore {
    ~Restore() { phong::setAssimpHelper({}); }
  } restore;
  phong::setAssimpHelper({PHONG_ASSIMP_HELPER});
  MeshFile spawned;
  try {
    spawned = phong::loadMeshFile(p);
  } catch (const phong::Error& e) {
    // Under a user-mode emulator (the aarch64 build's qemu) the helper cannot be executed directly.
    if (std::string(e.what()).find("cannot start the importer") != std::string::npos) GTEST_SKIP() << e.what();
    throw;
  }
  ASSERT_EQ(spawned.meshes.size(), forked.meshes.size());
  for (std::size_t i = 0; i < forked.meshes.size(); ++i) {
    EXPECT_EQ(spawned.meshes[i].positions, forked.meshes[i].positions);
    EXPECT_EQ(spawned.meshes[i].indices, forked.meshes[i].indices);
  }
  phong::setAssimpHelper({"/bin/sh", "-c", "exit 3", "sh"});
  try {
    phong::loadMeshFile(p);
    ADD_FAILURE() << "a failing helper gave a mesh";
  } catch (const phong::Error& e) {
    EXPECT_NE(std::string(e.what()).find("failed without an answer"), std::string::npos) << e.what();
  }
  phong::setAssimpHelper({"/nonexistent/helper"});
  EXPECT_THROW(phong::loadMeshFile(p), phong::Error);
}

}  // namespace

// ---- texture coordinates and maps ------------------------------------------------------------------------

namespace {

// A glTF file's JSON and buffers, read here without Assimp: a GLB's BIN chunk, data URIs, or files beside it.
struct GltfRaw {
  nlohmann::json json;
  std::vector<std::vector<unsigned char>> buffers;
};

GltfRaw gltfRaw(const std::string& path) {
  GltfRaw g;
  g.json = gltfJson(path);
  const std::string data = readAll(path);
  for (const auto& b : g.json["buffers"]) {
    if (!b.contains("uri")) {  // a GLB's binary chunk: after the JSON chunk, padded to 4 bytes
      std::uint32_t jsonLength, binLength;
      std::memcpy(&jsonLength, data.data() + 12, 4);
      const std::size_t at = 20 + jsonLength;
      std::memcpy(&binLength, data.data() + at, 4);
      g.buffers.emplace_back(data.begin() + static_cast<std::ptrdiff_t>(at + 8),
                             data.begin() + static_cast<std::ptrdiff_t>(at + 8 + binLength));
      continue;
    }
    const std::string uri = b["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0) {
      g.buffers.push_back(base64Decode(uri.substr(uri.find(',') + 1)));
    } else {
      const std::string bytes = readAll((fs::path(path).parent_path() / uri).string());
      g.buffers.emplace_back(bytes.begin(), bytes.end());
    }
  }
  return g;
}

// The bytes of a buffer view.
std::vector<unsigned char> viewBytes(const GltfRaw& g, int view) {
  const auto& v = g.json["bufferViews"][view];
  const auto& buffer = g.buffers[v["buffer"].get<std::size_t>()];
  const std::size_t at = v.value("byteOffset", std::size_t{0}), n = v["byteLength"].get<std::size_t>();
  return {buffer.begin() + static_cast<std::ptrdiff_t>(at), buffer.begin() + static_cast<std::ptrdiff_t>(at + n)};
}

// A float accessor's elements, `components` floats each, honouring byteStride.
std::vector<float> accessorFloats(const GltfRaw& g, int accessor, int components) {
  const auto& a = g.json["accessors"][accessor];
  EXPECT_EQ(a["componentType"].get<int>(), 5126);
  const auto& v = g.json["bufferViews"][a["bufferView"].get<int>()];
  const auto& buffer = g.buffers[v["buffer"].get<std::size_t>()];
  const std::size_t stride = v.value("byteStride", std::size_t{4} * components);
  const std::size_t at = v.value("byteOffset", std::size_t{0}) + a.value("byteOffset", std::size_t{0});
  std::vector<float> out(a["count"].get<std::size_t>() * components);
  for (std::size_t i = 0; i < a["count"].get<std::size_t>(); ++i)
    std::memcpy(&out[i * components], buffer.data() + at + i * stride, 4 * components);
  return out;
}

std::vector<std::uint32_t> accessorIndices(const GltfRaw& g, int accessor) {
  const auto& a = g.json["accessors"][accessor];
  const auto& v = g.json["bufferViews"][a["bufferView"].get<int>()];
  const auto& buffer = g.buffers[v["buffer"].get<std::size_t>()];
  const std::size_t at = v.value("byteOffset", std::size_t{0}) + a.value("byteOffset", std::size_t{0});
  const int type = a["componentType"].get<int>();
  const std::size_t size = type == 5121 ? 1 : type == 5123 ? 2 : 4;
  std::vector<std::uint32_t> out(a["count"].get<std::size_t>());
  for (std::size_t i = 0; i < out.size(); ++i) {
    std::uint32_t x = 0;
    std::memcpy(&x, buffer.data() + at + i * size, size);  // little-endian, as glTF
    out[i] = x;
  }
  return out;
}

// The world matrix of the node that instances mesh 0 (a node's column-major `matrix`, or its translation ·
// rotation · scale), found by walking the scene's hierarchy.
glm::mat4 meshWorld(const nlohmann::json& g) {
  std::function<bool(int, const glm::mat4&, glm::mat4&)> walk = [&](int node, const glm::mat4& parent, glm::mat4& out) {
    const auto& n = g["nodes"][node];
    glm::mat4 m(1.0f);
    if (n.contains("matrix")) {
      for (int k = 0; k < 16; ++k) m[k / 4][k % 4] = n["matrix"][k].get<float>();
    } else {
      const auto t = n.value("translation", nlohmann::json::array({0.0, 0.0, 0.0}));
      const auto r = n.value("rotation", nlohmann::json::array({0.0, 0.0, 0.0, 1.0}));  // x y z w
      const auto s = n.value("scale", nlohmann::json::array({1.0, 1.0, 1.0}));
      const glm::quat q(r[3].get<float>(), r[0].get<float>(), r[1].get<float>(), r[2].get<float>());
      m = glm::translate(glm::mat4(1.0f), glm::vec3(t[0].get<float>(), t[1].get<float>(), t[2].get<float>())) *
          glm::mat4_cast(q) * glm::scale(glm::mat4(1.0f), glm::vec3(s[0].get<float>(), s[1].get<float>(), s[2].get<float>()));
    }
    const glm::mat4 world = parent * m;
    if (n.value("mesh", -1) == 0) {
      out = world;
      return true;
    }
    for (const auto& c : n.value("children", nlohmann::json::array()))
      if (walk(c.get<int>(), world, out)) return true;
    return false;
  };
  glm::mat4 out(1.0f);
  for (const auto& root : g["scenes"][g.value("scene", 0)]["nodes"])
    if (walk(root.get<int>(), glm::mat4(1.0f), out)) break;
  return out;
}

// docs/lighting.md, "Materials from glTF files", restated: Md = base·(1 − m), Ms = mix(0.04, base, m),
// Msh = clamp(2/α² − 2, 1, 1000) with α = r².
void expectPhongFromPbr(const phong::Material& mat, glm::vec3 base, float metallic, float roughness) {
  const float alpha = roughness * roughness;
  const float shininess = std::clamp(2.0f / (alpha * alpha) - 2.0f, 1.0f, 1000.0f);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(mat.diffuse[k], base[k] * (1.0f - metallic), 1e-6f) << mat.name << " " << k;
    EXPECT_NEAR(mat.specular[k], 0.04f * (1.0f - metallic) + base[k] * metallic, 1e-6f) << mat.name << " " << k;
  }
  EXPECT_NEAR(mat.shininess, shininess, 1e-3f * shininess) << mat.name;
}

glm::vec3 baseColorOf(const nlohmann::json& material) {
  const auto pbr = material.value("pbrMetallicRoughness", nlohmann::json::object());
  const auto c = pbr.value("baseColorFactor", nlohmann::json::array({1.0, 1.0, 1.0, 1.0}));
  return {c[0].get<float>(), c[1].get<float>(), c[2].get<float>()};
}

// Every loaded corner against the file's own TEXCOORD_0 (Assimp keeps the triangle order of a primitive):
// the same position (through the node's matrix) and the same (u, v) — glTF's v already points down.
void expectGltfUvsPerCorner(const GltfRaw& g, const phong::Mesh& m, const nlohmann::json& primitive) {
  const auto rawIndices = accessorIndices(g, primitive["indices"].get<int>());
  const auto rawP = accessorFloats(g, primitive["attributes"]["POSITION"].get<int>(), 3);
  const auto rawUv = accessorFloats(g, primitive["attributes"]["TEXCOORD_0"].get<int>(), 2);
  const glm::mat4 world = meshWorld(g.json);
  ASSERT_TRUE(m.hasUvs());
  ASSERT_EQ(m.indices.size(), rawIndices.size());
  for (std::size_t c = 0; c < rawIndices.size(); ++c) {
    const std::uint32_t r = rawIndices[c], v = m.indices[c];
    const glm::vec3 p = glm::vec3(world * glm::vec4(rawP[3 * r], rawP[3 * r + 1], rawP[3 * r + 2], 1.0f));
    ASSERT_LT(glm::distance(m.positions[v], p), 1e-5f) << "corner " << c;
    // Assimp's vertex joining (aiProcess_JoinIdenticalVertices) merges vertices whose attributes differ by
    // less than its epsilon, 1e-5: a corner may carry a neighbour's nearly equal uv.
    ASSERT_NEAR(m.uvs[v].x, rawUv[2 * r], 1e-5f) << "corner " << c;
    ASSERT_NEAR(m.uvs[v].y, rawUv[2 * r + 1], 1e-5f) << "corner " << c;
  }
}

phong::TextureWrap wrapOf(int glWrap) {
  return glWrap == 33071 ? phong::TextureWrap::Clamp : glWrap == 33648 ? phong::TextureWrap::Mirror : phong::TextureWrap::Repeat;
}

}  // namespace

TEST(MeshLoader, SharedBoxTexturedGlbUvsAndEmbeddedImage) {
  const std::string p = kShared + "/meshes/01_tiny/BoxTextured.glb";
  REQUIRE_FILE(p);
  const MeshFile f = phong::loadMeshFile(p);
  const GltfRaw g = gltfRaw(p);
  ASSERT_EQ(f.meshes.size(), 1u);
  expectGltfUvsPerCorner(g, f.meshes[0], g.json["meshes"][0]["primitives"][0]);

  // Its material: the base colour texture, the PNG inside the GLB, byte for byte; the sampler's wrapS.
  const auto& jm = g.json["materials"][0];
  const int texture = jm["pbrMetallicRoughness"]["baseColorTexture"]["index"].get<int>();
  const int image = g.json["textures"][texture]["source"].get<int>();
  const auto& mat = f.materials.at(static_cast<std::size_t>(f.meshes[0].materialIndex));
  ASSERT_NE(mat.diffuseMap.embedded, nullptr);
  EXPECT_EQ(*mat.diffuseMap.embedded, viewBytes(g, g.json["images"][image]["bufferView"].get<int>()));
  EXPECT_EQ(mat.diffuseMap.path, p + "#texture0");
  EXPECT_EQ(mat.diffuseMap.texture, nullptr);
  EXPECT_FALSE(mat.emissionMap.present());
  EXPECT_EQ(mat.textureWrap, wrapOf(g.json["samplers"][g.json["textures"][texture]["sampler"].get<int>()]["wrapS"].get<int>()));
  const auto pbr = jm["pbrMetallicRoughness"];
  expectPhongFromPbr(mat, baseColorOf(jm), pbr.value("metallicFactor", 1.0f), pbr.value("roughnessFactor", 1.0f));
}

TEST(MeshLoader, SharedDamagedHelmetUvsAndExternalMaps) {
  const std::string p = kShared + "/meshes/03_medium/DamagedHelmet/DamagedHelmet.gltf";
  REQUIRE_FILE(p);
  const MeshFile f = phong::loadMeshFile(p);
  const GltfRaw g = gltfRaw(p);
  ASSERT_EQ(f.meshes.size(), 1u);
  expectGltfUvsPerCorner(g, f.meshes[0], g.json["meshes"][0]["primitives"][0]);
  const auto& jm = g.json["materials"][0];
  auto imageOf = [&](const nlohmann::json& textureRef) {
    const int image = g.json["textures"][textureRef["index"].get<int>()]["source"].get<int>();
    return (fs::path(p).parent_path() / g.json["images"][image]["uri"].get<std::string>()).lexically_normal().string();
  };
  const auto& mat = f.materials.at(static_cast<std::size_t>(f.meshes[0].materialIndex));
  EXPECT_EQ(mat.diffuseMap.path, imageOf(jm["pbrMetallicRoughness"]["baseColorTexture"]));
  EXPECT_EQ(mat.emissionMap.path, imageOf(jm["emissiveTexture"]));
  EXPECT_TRUE(fs::exists(mat.diffuseMap.path));
  EXPECT_EQ(mat.diffuseMap.embedded, nullptr);
  const auto& e = jm["emissiveFactor"];
  EXPECT_EQ(mat.emission, glm::vec3(e[0].get<float>(), e[1].get<float>(), e[2].get<float>()));
  EXPECT_FALSE(mat.ambientMap.present());
  EXPECT_FALSE(mat.specularMap.present());
}

namespace {

std::string base64Encode(const std::string& bytes) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t n = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) n |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) n |= static_cast<unsigned char>(bytes[i + 2]);
    out += kDigits[(n >> 18) & 63];
    out += kDigits[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[n & 63] : '=';
  }
  return out;
}

// A 2×1 uncompressed 24-bit TGA (b g r per texel).
std::string tga2x1(std::array<unsigned char, 3> bgr0, std::array<unsigned char, 3> bgr1) {
  std::string s(18, '\0');
  s[2] = 2;
  s[12] = 2;
  s[14] = 1;
  s[16] = 24;
  for (unsigned char c : bgr0) s += static_cast<char>(c);
  for (unsigned char c : bgr1) s += static_cast<char>(c);
  return s;
}

}  // namespace

TEST(MeshLoader, GltfSamplersDataUrisEscapedUrisAndTheMetallicRoughnessTexture) {
  TempDir dir;
  // One triangle, twice (two primitives, two materials); positions then uvs in one base64 buffer.
  const float P[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const float T[6] = {0.25f, 0.125f, 0.75f, 0.5f, 1.0f, 0.875f};
  std::string buffer(reinterpret_cast<const char*>(P), sizeof P);
  buffer.append(reinterpret_cast<const char*>(T), sizeof T);
  const std::string png = std::string("\x89PNG not really\0 an image", 25);  // passed on, never decoded here
  // The metallic-roughness texture: green (roughness) 255 and 51, blue (metalness) 0 and 204.
  dir.write("mr.tga", tga2x1({0, 255, 0}, {204, 51, 0}));
  const float meanRoughness = (255.0f + 51.0f) / (2 * 255.0f), meanMetalness = 204.0f / (2 * 255.0f);
  nlohmann::json g = {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"buffers", {{{"byteLength", buffer.size()}, {"uri", "data:application/octet-stream;base64," + base64Encode(buffer)}}}},
      {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}}, {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 24}}}},
      {"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}, {"min", {0, 0, 0}}, {"max", {1, 1, 0}}},
                     {{"bufferView", 1}, {"componentType", 5126}, {"count", 3}, {"type", "VEC2"}}}},
      {"images", {{{"uri", "data:image/png;base64," + base64Encode(png)}}, {{"uri", "tex%20dir/glow%20map.png"}}, {{"uri", "mr.tga"}}}},
      {"samplers", {{{"wrapS", 33071}, {"wrapT", 10497}}, {{"wrapS", 33648}, {"wrapT", 33071}}}},
      {"textures", {{{"source", 0}, {"sampler", 0}}, {{"source", 1}, {"sampler", 1}}, {{"source", 2}}}},
      {"materials",
       {{{"name", "clamped"},
         {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"baseColorFactor", {0.5, 0.25, 1.0, 1.0}},
                                   {"metallicFactor", 0.25}, {"roughnessFactor", 0.5}}},
         {"emissiveTexture", {{"index", 1}}},
         {"emissiveFactor", {0.125, 0.25, 0.5}}},
        {{"name", "mirrored"},
         {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 1}}}, {"metallicFactor", 0.5},
                                   {"metallicRoughnessTexture", {{"index", 2}}}}}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}}, {"material", 0}},
                                   {{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}}, {"material", 1}}}}}}}};
  const std::string path = dir.write("t.gltf", g.dump());
  const MeshFile f = phong::loadMeshFile(path);
  ASSERT_EQ(f.meshes.size(), 2u);
  std::map<std::string, const phong::Material*> byName;
  for (const auto& m : f.meshes) {
    ASSERT_TRUE(m.hasUvs());
    ASSERT_EQ(m.indices.size(), 3u);
    for (std::size_t c = 0; c < 3; ++c) {
      EXPECT_EQ(m.positions[m.indices[c]], glm::vec3(P[3 * c], P[3 * c + 1], P[3 * c + 2]));
      EXPECT_NEAR(m.uvs[m.indices[c]].x, T[2 * c], 1e-6f);
      EXPECT_NEAR(m.uvs[m.indices[c]].y, T[2 * c + 1], 1e-6f);
    }
    const auto& mat = f.materials.at(static_cast<std::size_t>(m.materialIndex));
    byName[mat.name] = &mat;
  }
  ASSERT_EQ(byName.size(), 2u);
  const phong::Material& clamped = *byName.at("clamped");
  ASSERT_NE(clamped.diffuseMap.embedded, nullptr);
  EXPECT_EQ(std::string(clamped.diffuseMap.embedded->begin(), clamped.diffuseMap.embedded->end()), png);
  EXPECT_EQ(clamped.diffuseMap.path.rfind(path + "#texture", 0), 0u) << clamped.diffuseMap.path;
  const std::string glow = (fs::path(dir.path()) / "tex dir" / "glow map.png").string();
  EXPECT_EQ(clamped.emissionMap.path, glow);
  EXPECT_EQ(clamped.emissionMap.embedded, nullptr);
  EXPECT_EQ(clamped.emission, glm::vec3(0.125f, 0.25f, 0.5f));
  EXPECT_EQ(clamped.textureWrap, phong::TextureWrap::Clamp);
  expectPhongFromPbr(clamped, {0.5f, 0.25f, 1.0f}, 0.25f, 0.5f);

  const phong::Material& mirrored = *byName.at("mirrored");
  EXPECT_EQ(mirrored.diffuseMap.path, glow);
  EXPECT_EQ(mirrored.textureWrap, phong::TextureWrap::Mirror);
  EXPECT_FALSE(mirrored.emissionMap.present());
  // The factors times the texture's means (roughness factor absent: 1).
  expectPhongFromPbr(mirrored, glm::vec3(1.0f), 0.5f * meanMetalness, meanRoughness);
}

// OBJ files with vt: every corner of the file, parsed here, is a corner of the loaded mesh with (u, 1 − v).
TEST(MeshLoader, SharedObjTexcoordsAsTheFileSays) {
  for (const char* name : {"/meshes/02_small/african_head/african_head.obj", "/meshes/02_small/spot/spot_triangulated.obj",
                           "/meshes/02_small/spot/spot_quadrangulated.obj"}) {
    const std::string p = kShared + name;
    REQUIRE_FILE(p);
    SCOPED_TRACE(p);
    std::vector<glm::vec3> v;
    std::vector<glm::vec2> vt;
    std::set<std::tuple<float, float, float, float, float>> expected;
    std::istringstream in(readAll(p));
    std::string line;
    while (std::getline(in, line)) {
      std::istringstream ls(line);
      std::string tag;
      ls >> tag;
      if (tag == "v") {
        glm::vec3 q;
        ls >> q.x >> q.y >> q.z;
        v.push_back(q);
      } else if (tag == "vt") {
        glm::vec2 t;
        ls >> t.x >> t.y;
        vt.push_back(t);
      } else if (tag == "f") {
        std::string corner;
        while (ls >> corner) {
          const int iv = std::stoi(corner), it = std::stoi(corner.substr(corner.find('/') + 1));
          const glm::vec3 q = v[static_cast<std::size_t>(iv - 1)];
          const glm::vec2 t = vt[static_cast<std::size_t>(it - 1)];
          expected.insert({q.x, q.y, q.z, t.x, 1.0f - t.y});
        }
      }
    }
    const MeshFile f = phong::loadMeshFile(p);
    EXPECT_EQ(f.stats.uvsMissing, 0u);
    std::set<std::tuple<float, float, float, float, float>> loaded;
    for (const auto& m : f.meshes) {
      ASSERT_TRUE(m.hasUvs());
      for (std::uint32_t i : m.indices) loaded.insert({m.positions[i].x, m.positions[i].y, m.positions[i].z, m.uvs[i].x, m.uvs[i].y});
    }
    EXPECT_GT(expected.size(), 1000u);
    EXPECT_EQ(loaded, expected);
  }
}

TEST(MeshLoader, SharedSpiderMtlBackslashMapsResolved) {
  const std::string p = kShared + "/meshes/05_scenes/spider/spider.obj";
  REQUIRE_FILE(p);
  // The MTL's map_Kd lines, read here: each names a file beside the MTL, Windows-style.
  std::map<std::string, std::string> expected;
  std::istringstream in(readAll(kShared + "/meshes/05_scenes/spider/spider.mtl"));
  std::string line, current;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "newmtl") ls >> current;
    if (tag == "map_Kd") {
      std::string file;
      std::getline(ls >> std::ws, file);
      std::replace(file.begin(), file.end(), '\\', '/');
      expected[current] = (fs::path(p).parent_path() / file).lexically_normal().string();
    }
  }
  ASSERT_FALSE(expected.empty());
  const MeshFile f = phong::loadMeshFile(p);
  for (const auto& [name, path] : expected) {
    const std::string& wanted = name;  // (clang 14 cannot capture a structured binding)
    const auto it = std::find_if(f.materials.begin(), f.materials.end(), [&](const auto& m) { return m.name == wanted; });
    ASSERT_NE(it, f.materials.end()) << name;
    EXPECT_EQ(it->diffuseMap.path, path);
    EXPECT_TRUE(fs::exists(path)) << path;
  }
}

// ---- preloaded mesh files (the web page's worker hands them over: docs/web.md, "Files") --------------------

TEST(MeshLoader, PreloadedFileIsReturnedWithoutReadingAndForgotten) {
  const std::string path = (fs::temp_directory_path() / "phong-preloaded-does-not-exist" / "mesh.obj").string();
  MeshFile given;
  given.meshes.resize(1);
  given.meshes[0].name = "given";
  given.meshes[0].positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  given.meshes[0].indices = {0, 1, 2};
  given.stats.trianglesLoaded = 1;
  phong::preloadMeshFile(path, given);
  // Found by its normalised path too; no file exists at either.
  const std::string unnormalised = (fs::temp_directory_path() / "phong-preloaded-does-not-exist" / "." / "mesh.obj").string();
  for (const std::string& p : {path, unnormalised}) {
    const MeshFile got = phong::loadMeshFile(p);
    ASSERT_EQ(got.meshes.size(), 1u);
    EXPECT_EQ(got.meshes[0].name, "given");
    EXPECT_EQ(got.meshes[0].indices, given.meshes[0].indices);
    EXPECT_EQ(got.stats.trianglesLoaded, 1u);
  }
  phong::forgetPreloadedMeshFile(path);
  try {
    phong::loadMeshFile(path);
    FAIL() << "a forgotten preloaded file was still returned";
  } catch (const phong::Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileNotFound);
  }
}
