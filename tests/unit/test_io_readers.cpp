// phong's own mesh readers (src/io/obj_reader.cpp, ply_reader.cpp, stl_reader.cpp) on bytes written here,
// each with its expected answer, and regression tests for what the fuzzers of tests/fuzz/ found. The
// readers take bytes, so most tests need no file; loadMeshFile's dispatch is tested on temporary files.
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "io/mesh_readers.h"
#include "phong/error.h"
#include "phong/mesh_io.h"
#include "phong/scene_io.h"

namespace {

using phong::MeshFile;

std::size_t triangles(const MeshFile& f) {
  std::size_t n = 0;
  for (const auto& m : f.meshes) n += m.triangleCount();
  return n;
}

MeshFile obj(const std::string& text, const std::string& mtl = "") {
  return phong::io::readObj(text, "t.obj", [&](const std::string&) -> std::optional<std::string> {
    if (mtl.empty()) return std::nullopt;
    return mtl;
  });
}

std::string errorOf(auto&& read) {
  try {
    read();
  } catch (const phong::Error& e) {
    return e.what();
  }
  return "(no error)";
}

template <class T>
void put(std::string& s, T v, bool bigEndian = false) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof v);
  if (bigEndian) std::reverse(b, b + sizeof(T));
  s.append(b, sizeof b);
}

// Signed area's sign of triangle t seen from +Z.
float facing(const phong::Mesh& m, std::size_t t) {
  const auto& P = m.positions;
  const auto* i = &m.indices[3 * t];
  return glm::cross(P[i[1]] - P[i[0]], P[i[2]] - P[i[0]]).z;
}

}  // namespace

// ---- OBJ -------------------------------------------------------------------------------------------------

TEST(ObjReader, BomCommentsAndInlineComments) {
  const MeshFile f = obj("\xEF\xBB\xBF# a comment\nv 0 0 0 # origin\nv 1 0 0\nv 0 1 0\n\n  \nf 1 2 3 # one\n");
  EXPECT_EQ(triangles(f), 1u);
}

TEST(ObjReader, OneMeshPerMaterialInOrderOfFirstUse) {
  const MeshFile f = obj("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                         "o first\nusemtl b\nf 1 2 3\ng second\nusemtl a\nf 2 4 3\nusemtl b\nf 1 2 4\n",
                         "newmtl a\nKd 1 0 0\nnewmtl b\nKd 0 0 1\nNs 10\n");
  ASSERT_EQ(f.meshes.size(), 2u);
  EXPECT_EQ(f.materials.size(), 2u);
  EXPECT_EQ(f.meshes[0].name, "first");
  EXPECT_EQ(f.materials[f.meshes[0].materialIndex].name, "b");
  EXPECT_EQ(f.meshes[0].triangleCount(), 2u);  // both `usemtl b` runs
  EXPECT_EQ(f.materials[f.meshes[1].materialIndex].name, "a");
  EXPECT_EQ(f.materials[1].shininess, 10.0f);
}

TEST(ObjReader, UnknownMaterialMeansNone) {
  const MeshFile f = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl nowhere\nf 1 2 3\n");
  ASSERT_EQ(f.meshes.size(), 1u);
  EXPECT_EQ(f.meshes[0].materialIndex, -1);
}

TEST(ObjReader, MtlGreyAndDefaults) {
  const MeshFile f = obj("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl g\nf 1 2 3\n",
                         "newmtl g\nKd 0.5\nNs -3\n");
  ASSERT_EQ(f.materials.size(), 1u);
  EXPECT_EQ(f.materials[0].diffuse, glm::vec3(0.5f));  // one number is a grey
  EXPECT_EQ(f.materials[0].ambient, glm::vec3(0.2f));  // OpenGL's default where the MTL is silent
  EXPECT_EQ(f.materials[0].shininess, 0.0f);           // a negative exponent is clamped
}

TEST(ObjReader, SeamsSplitVerticesOnlyWhereNormalsDiffer) {
  // Two triangles share the edge 1-3; vertex 1 has the same normal in both, vertex 3 does not.
  const MeshFile f = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 0\nvn 0 0 1\nvn 0 1 1\n"
                         "f 1//1 2//1 3//1\nf 1//1 3//2 4//1\n");
  ASSERT_EQ(f.meshes.size(), 1u);
  EXPECT_EQ(f.meshes[0].positions.size(), 5u);  // 4 positions, vertex 3 twice
  ASSERT_TRUE(f.meshes[0].hasNormals());
  for (const auto& n : f.meshes[0].normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-6f);
}

TEST(ObjReader, MissingNormalInAMeshWithNormalsIsRepairedAndCounted) {
  const MeshFile f = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2 3//1\n");
  ASSERT_EQ(f.meshes.size(), 1u);
  EXPECT_EQ(f.stats.normalsRepaired, 1u);
  for (const auto& n : f.meshes[0].normals) EXPECT_LT(glm::distance(n, glm::vec3(0, 0, 1)), 1e-6f);
}

TEST(ObjReader, MsvcNanAndOverflowAreDataNotErrors) {
  // 1e39 overflows float: +inf, so the triangle using it is dropped, not the file.
  const MeshFile f = obj("v 1.#IND 0 0\nv 1e39 0 0\nv 0 1 0\nv 1 0 0\nv 0 0 0\nf 1 3 4\nf 2 3 4\nf 5 4 3\n");
  EXPECT_EQ(triangles(f), 1u);
  EXPECT_EQ(f.stats.degenerateDropped, 2u);
}

TEST(ObjReader, DuplicateTrianglesCountedAndKept) {
  // (1 2 3) twice and once rotated (2 3 1): two duplicates; (1 3 2) is the other side, not a duplicate.
  const MeshFile f = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 3\nf 2 3 1\nf 1 3 2\n");
  EXPECT_EQ(triangles(f), 4u);
  EXPECT_EQ(f.stats.duplicateTriangles, 2u);
}

TEST(ObjReader, ErrorsNameTheLine) {
  EXPECT_EQ(errorOf([] { obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n"); }),
            "t.obj:4: vertex index -4 out of range (3 vertices so far)");
  EXPECT_EQ(errorOf([] { obj("v 0 0\n"); }), "t.obj:1: v needs 3 numbers");
  EXPECT_EQ(errorOf([] { obj("vn 0 0 x\n"); }), "t.obj:1: expected a number in vn, got 'x'");
}

// ---- PLY -------------------------------------------------------------------------------------------------

namespace {

std::string binaryPly(bool bigEndian, const char* countType, const char* indexType, std::uint8_t n = 4) {
  std::string s = std::string("ply\nformat ") + (bigEndian ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
                  "property uchar alpha\nelement face 1\nproperty list " + countType + " " + indexType +
                  " vertex_indices\nelement edge 0\nproperty int vertex1\nend_header\n";
  const double v[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (const auto& p : v) {
    for (double c : p) put(s, c, bigEndian);
    put<std::uint8_t>(s, 255);
  }
  if (std::string(countType) == "uchar") put<std::uint8_t>(s, n); else put<std::uint16_t>(s, n, bigEndian);
  for (std::uint8_t i = 0; i < n; ++i) {
    if (std::string(indexType) == "int") put<std::int32_t>(s, i, bigEndian); else put<std::uint16_t>(s, i, bigEndian);
  }
  return s;
}

}  // namespace

TEST(PlyReader, BinaryLittleAndBigEndianAnyIntTypes) {
  for (bool be : {false, true})
    for (const char* ct : {"uchar", "ushort"})
      for (const char* it : {"int", "ushort"}) {
        SCOPED_TRACE(std::string(be ? "BE " : "LE ") + ct + " " + it);
        const MeshFile f = phong::io::readPly(binaryPly(be, ct, it), "t.ply");
        ASSERT_EQ(triangles(f), 2u);  // the quad, fanned
        EXPECT_GT(facing(f.meshes[0], 0), 0.0f);
        EXPECT_GT(facing(f.meshes[0], 1), 0.0f);
      }
}

TEST(PlyReader, TriangleStripsRestartAndKeepWinding) {
  // Strip 0 1 2 3 (two triangles, the second flipped back to counter-clockwise), -1, then 1 2 3 again.
  const std::string s = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                        "property float z\nelement tristrips 1\nproperty list int int vertex_indices\nend_header\n"
                        "0 0 0\n1 0 0\n0 1 0\n1 1 0\n8 0 1 2 3 -1 1 3 2\n";
  const MeshFile f = phong::io::readPly(s, "t.ply");
  ASSERT_EQ(triangles(f), 3u);
  for (std::size_t t = 0; t < 3; ++t) EXPECT_GT(facing(f.meshes[0], t), 0.0f) << t;
}

TEST(PlyReader, CrlfHeaderNormalsAndExtraProperties) {
  const std::string s = "ply\r\nformat ascii 1.0\r\ncomment x\r\nelement vertex 3\r\nproperty float x\r\n"
                        "property float y\r\nproperty float z\r\nproperty float nx\r\nproperty float ny\r\n"
                        "property float nz\r\nproperty uchar red\r\nelement face 1\r\nproperty uchar flags\r\n"
                        "property list uchar uint vertex_index\r\nend_header\r\n"
                        "0 0 0 0 0 2 1\r\n1 0 0 0 0 0 2\r\n0 1 0 0 0 1 3\r\n7 3 0 1 2\r\n";
  const MeshFile f = phong::io::readPly(s, "t.ply");
  ASSERT_EQ(triangles(f), 1u);
  ASSERT_TRUE(f.meshes[0].hasNormals());
  EXPECT_EQ(f.stats.normalsRepaired, 1u);  // the zero normal of vertex 1
  for (const auto& n : f.meshes[0].normals) EXPECT_LT(glm::distance(n, glm::vec3(0, 0, 1)), 1e-6f);
}

TEST(PlyReader, HugeClaimsRefusedBeforeAllocation) {
  // 2^63 vertices of 12 bytes: refused from the header alone (an allocation would throw bad_alloc).
  const std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex 9223372036854775807\n"
                        "property float x\nproperty float y\nproperty float z\nend_header\n";
  EXPECT_NE(errorOf([&] { phong::io::readPly(s, "t.ply"); }).find("claims 9223372036854775807 entries"), std::string::npos);
  // An element without properties takes no bytes however many it claims: skipped at once, not looped
  // over 2^64 times (no triangles; loadMeshFile reports that).
  const std::string empty = "ply\nformat ascii 1.0\nelement nothing 18446744073709551615\nend_header\n";
  EXPECT_TRUE(phong::io::readPly(empty, "t.ply").meshes.empty());
}

// ---- STL -------------------------------------------------------------------------------------------------

TEST(StlReader, BinaryWhoseHeaderSaysSolid) {
  std::string s = std::string("solid pretending to be ASCII").append(80 - 28, ' ');
  put<std::uint32_t>(s, 1);
  for (float c : {0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(s, c);
  put<std::uint16_t>(s, 0);
  const MeshFile f = phong::io::readStl(s, "t.stl");
  EXPECT_EQ(triangles(f), 1u);
  ASSERT_TRUE(f.meshes[0].hasNormals());
}

TEST(StlReader, AsciiSolidsBecomeMeshesAndPolygonsAreFanned) {
  const std::string s = "solid a b\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\n"
                        "vertex 0 1 0\nendloop\nendfacet\nendsolid a b\nsolid c\nfacet normal 0 0 0\nouter loop\n"
                        "vertex 0 0 1\nvertex 1 0 1\nvertex 0 1 1\nendloop\nendfacet\nendsolid\n";
  const MeshFile f = phong::io::readStl(s, "t.stl");
  ASSERT_EQ(f.meshes.size(), 2u);
  EXPECT_EQ(f.meshes[0].name, "a b");
  EXPECT_EQ(f.meshes[0].triangleCount(), 2u);
  EXPECT_EQ(f.stats.normalsRepaired, 3u);  // the zero facet normal, on its three corners
}

TEST(StlReader, TriangleCountChecked) {
  std::string s(80, ' ');
  put<std::uint32_t>(s, 0xFFFFFFFFu);
  EXPECT_NE(errorOf([&] { phong::io::readStl(s, "t.stl"); }).find("claims 4294967295 triangles"), std::string::npos);
}

// ---- dispatch and warnings -------------------------------------------------------------------------------

TEST(MeshDispatch, PlyRecognisedByContentAndWarningsAreOneLine) {
  const auto dir = std::filesystem::temp_directory_path() / ("phong-io-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string p = (dir / "mesh.dat").string();
  std::ofstream(p) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                      "element face 3\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
                      "3 0 1 2\n3 0 1 2\n2 0 1\n";
  const phong::Scene scene = phong::sceneForMeshFile(p);
  ASSERT_EQ(scene.warnings.size(), 1u);
  EXPECT_EQ(scene.warnings[0], p + ": 1 point and line primitives skipped; 1 duplicate triangles (kept)");
  std::filesystem::remove_all(dir);
}
