// phong's own mesh readers (src/io/obj_reader.cpp, ply_reader.cpp, stl_reader.cpp) on bytes written here,
// each with its expected answer, and regression tests for what the fuzzers of tests/fuzz/ found. The
// readers take bytes, so most tests need no file; loadMeshFile's dispatch is tested on temporary files.
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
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

// ---- OBJ texture coordinates and MTL maps ----------------------------------------------------------------

namespace {

// The (position, uv) of each corner of each triangle, in the mesh's order.
std::vector<std::pair<glm::vec3, glm::vec2>> cornersWithUvs(const phong::Mesh& m) {
  std::vector<std::pair<glm::vec3, glm::vec2>> out;
  for (std::uint32_t i : m.indices) out.emplace_back(m.positions[i], m.uvs[i]);
  return out;
}

}  // namespace

TEST(ObjReader, TexcoordsFlippedAndPerCorner) {
  // A quad split by hand: corner (position p, vt q) must come out as p with (u_q, 1 - v_q).
  const glm::vec3 P[4] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const glm::vec2 T[3] = {{0.25f, 0.125f}, {0.75f, 0.5f}, {1.0f, 0.875f}};
  std::ostringstream text;
  for (const auto& p : P) text << "v " << p.x << " " << p.y << " " << p.z << "\n";
  for (const auto& t : T) text << "vt " << t.x << " " << t.y << " 0\n";
  const int faces[2][3][2] = {{{1, 1}, {2, 2}, {3, 3}}, {{1, 1}, {3, 2}, {4, 3}}};  // (v, vt) per corner
  for (const auto& f : faces) {
    text << "f";
    for (const auto& c : f) text << " " << c[0] << "/" << c[1];
    text << "\n";
  }
  const MeshFile file = obj(text.str());
  ASSERT_EQ(file.meshes.size(), 1u);
  const phong::Mesh& m = file.meshes[0];
  ASSERT_TRUE(m.hasUvs());
  EXPECT_FALSE(m.hasNormals());
  EXPECT_EQ(file.stats.uvsMissing, 0u);
  // Position 3 appears with vt 3 and vt 2: two vertices. Position 1 twice with vt 1: one.
  EXPECT_EQ(m.positions.size(), 5u);
  const auto corners = cornersWithUvs(m);
  ASSERT_EQ(corners.size(), 6u);
  for (int t = 0; t < 2; ++t)
    for (int k = 0; k < 3; ++k) {
      const glm::vec3 p = P[faces[t][k][0] - 1];
      const glm::vec2 q = T[faces[t][k][1] - 1];
      EXPECT_EQ(corners[3 * t + k].first, p) << t << " " << k;
      EXPECT_NEAR(corners[3 * t + k].second.x, q.x, 1e-6f) << t << " " << k;
      EXPECT_NEAR(corners[3 * t + k].second.y, 1.0f - q.y, 1e-6f) << t << " " << k;
    }
}

TEST(ObjReader, VertexKeyIsPositionTexcoordAndNormal) {
  // Position 1 with (vt 1, vn 1), (vt 2, vn 1), (vt 1, vn 2), and (vt 1, vn 1) again: three vertices for it.
  const MeshFile f = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 0\nv 0 -1 0\nvt 0 0\nvt 1 1\nvn 0 0 1\nvn 0 0.1 1\n"
                         "f 1/1/1 2/1/1 3/1/1\nf 1/2/1 3/1/1 4/1/1\nf 1/1/2 4/1/1 5/1/1\nf 1/1/1 5/1/1 2/1/1\n");
  ASSERT_EQ(f.meshes.size(), 1u);
  const phong::Mesh& m = f.meshes[0];
  EXPECT_EQ(m.positions.size(), 4u + 3u);
  EXPECT_EQ(m.indices[0], m.indices[9]);   // the repeated (1, 1, 1) corner is the same vertex
  EXPECT_NE(m.indices[0], m.indices[3]);   // another vt
  EXPECT_NE(m.indices[0], m.indices[6]);   // another vn
  EXPECT_NE(m.indices[3], m.indices[6]);
  EXPECT_EQ(m.uvs[m.indices[3]], glm::vec2(1.0f, 0.0f));  // vt 1 1 flipped
  EXPECT_EQ(m.uvs[m.indices[0]], glm::vec2(0.0f, 1.0f));  // vt 0 0 flipped
}

TEST(ObjReader, WithoutVtTheFileLoadsAsBefore) {
  // vt indices in a file without vt lines index nothing and were always ignored; a vt line whose faces do
  // not use it changes nothing either. Each must load exactly as the same file without any vt.
  const std::string plain = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvn 0 1 1\nf 1//1 2//1 3//2\nf 1//2 3//2 4//1\n";
  const std::string indexed = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvn 0 1 1\nf 1/7/1 2/7/1 3/9/2\nf 1/1/2 3/1/2 4/5/1\n";
  const std::string unused = "vt 0.5 0.5\n" + plain;
  const MeshFile a = obj(plain);
  for (const std::string& other : {indexed, unused}) {
    const MeshFile b = obj(other);
    ASSERT_EQ(a.meshes.size(), b.meshes.size());
    for (std::size_t k = 0; k < a.meshes.size(); ++k) {
      EXPECT_EQ(a.meshes[k].positions, b.meshes[k].positions);
      EXPECT_EQ(a.meshes[k].normals, b.meshes[k].normals);
      EXPECT_EQ(a.meshes[k].indices, b.meshes[k].indices);
      EXPECT_TRUE(b.meshes[k].uvs.empty());
    }
    EXPECT_EQ(b.stats.uvsMissing, 0u);
  }
}

TEST(ObjReader, CornersWithoutVtAmongOthersGetZeroAndAreCounted) {
  // The quad's 4 corners have no vt (counted as written, not per fanned triangle); the triangle's have.
  const MeshFile f = obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nvt 0.5 0.25\n"
                         "f 1 2 3 4\nf 2/1 5/1 3/1\n");
  ASSERT_EQ(f.meshes.size(), 1u);
  const phong::Mesh& m = f.meshes[0];
  ASSERT_TRUE(m.hasUvs());
  EXPECT_EQ(f.stats.uvsMissing, 4u);
  for (std::size_t c = 0; c < 6; ++c) EXPECT_EQ(m.uvs[m.indices[c]], glm::vec2(0.0f)) << c;
  for (std::size_t c = 6; c < 9; ++c) EXPECT_EQ(m.uvs[m.indices[c]], glm::vec2(0.5f, 0.75f)) << c;
  EXPECT_NE(m.indices[1], m.indices[6]);  // position 2 without and with vt: two vertices
  // Another material's mesh without any vt has no uvs and adds nothing to the count.
  const MeshFile g = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\nusemtl other\nf 1 3 2\n");
  ASSERT_EQ(g.meshes.size(), 2u);
  EXPECT_TRUE(g.meshes[0].hasUvs());
  EXPECT_TRUE(g.meshes[1].uvs.empty());
  EXPECT_EQ(g.stats.uvsMissing, 0u);
}

TEST(ObjReader, VtWithOneNumberAndErrors) {
  const MeshFile f = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.5\nvt -1 2 0.5\nf 1/1 2/2 3/-1\n");
  const phong::Mesh& m = f.meshes[0];
  EXPECT_EQ(m.uvs[m.indices[0]], glm::vec2(0.5f, 1.0f));   // v defaults to 0: the bottom row
  EXPECT_EQ(m.uvs[m.indices[1]], glm::vec2(-1.0f, -1.0f));  // outside [0, 1] is data (wrap modes)
  EXPECT_EQ(m.uvs[m.indices[2]], glm::vec2(-1.0f, -1.0f));  // -1: the last vt
  EXPECT_EQ(errorOf([] { obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n"); }),
            "t.obj:5: texture coordinate index 2 out of range (1 texture coordinate so far)");
  EXPECT_EQ(errorOf([] { obj("vt\n"); }), "t.obj:1: vt needs 1 to 3 numbers");
  EXPECT_EQ(errorOf([] { obj("vt 0 y\n"); }), "t.obj:1: expected a number in vt, got 'y'");
  EXPECT_EQ(errorOf([] { obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/0 2/1 3/1\n"); }),
            "t.obj:5: texture coordinate index 0 is invalid (OBJ indices start at 1)");
}

TEST(ObjReader, MtlMapsResolvedAgainstTheMtlFolderWithOptionsSkipped) {
  const std::string objText = "mtllib mats/m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n";
  const std::string mtl =
      "newmtl a\n"
      "map_Kd -blendu on -blendv off -bm 0.5 -boost 2 -cc on -imfchan r -mm 0 1 -o 0.5 -s 1 2 3 -t 0.1 0.2 "
      "-texres 512 tex\\my diffuse.png\n"
      "map_Ka ..\\shared\\ambient.tga\n"
      "map_Ks -o 1 spec.jpg\n"
      "map_Ke /abs/glow.png\n"
      "newmtl b\nmap_Kd -clamp on b.png\n"
      "newmtl c\nmap_Kd -clamp off c.png\nKd 0.5 0.5 0.5\n";
  std::vector<std::string> asked;
  const MeshFile f = phong::io::readObj(objText, "models/t.obj", [&](const std::string& name) -> std::optional<std::string> {
    asked.push_back(name);
    return mtl;
  });
  ASSERT_EQ(asked, std::vector<std::string>{"mats/m.mtl"});
  ASSERT_EQ(f.materials.size(), 3u);
  const phong::Material& a = f.materials[0];
  EXPECT_EQ(a.diffuseMap.path, "models/mats/tex/my diffuse.png");
  EXPECT_EQ(a.ambientMap.path, "models/shared/ambient.tga");
  EXPECT_EQ(a.specularMap.path, "models/mats/spec.jpg");
  EXPECT_EQ(a.emissionMap.path, "/abs/glow.png");
  for (const phong::TextureMap* m : {&a.diffuseMap, &a.ambientMap, &a.specularMap, &a.emissionMap}) {
    EXPECT_EQ(m->texture, nullptr);  // decoded by the scene loader, once per file
    EXPECT_EQ(m->embedded, nullptr);
  }
  EXPECT_EQ(a.textureWrap, phong::TextureWrap::Repeat);
  EXPECT_EQ(f.materials[1].textureWrap, phong::TextureWrap::Clamp);
  EXPECT_EQ(f.materials[1].diffuseMap.path, "models/mats/b.png");
  EXPECT_EQ(f.materials[2].textureWrap, phong::TextureWrap::Repeat);
  EXPECT_EQ(f.materials[2].diffuse, glm::vec3(0.5f));
  EXPECT_TRUE(f.materials[2].textured());
}

TEST(ObjReader, MtlMapErrorsNameTheMtlLine) {
  auto withMtl = [](const std::string& mtl) {
    return errorOf([&] { obj("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", mtl); });
  };
  EXPECT_EQ(withMtl("newmtl a\nmap_Kd\n"), "m.mtl:2: map_Kd needs a file name");
  EXPECT_EQ(withMtl("newmtl a\nmap_Kd -o 1 2 3\n"), "m.mtl:2: map_Kd needs a file name");
  EXPECT_EQ(withMtl("newmtl a\nmap_Ka -blendu yes a.png\n"), "m.mtl:2: -blendu in map_Ka needs 'on' or 'off'");
  EXPECT_EQ(withMtl("newmtl a\n\nmap_Ks -mm 1 a.png\n"), "m.mtl:3: -mm in map_Ks needs 2 numbers");
  EXPECT_EQ(withMtl("newmtl a\nmap_Ke -shadow on a.png\n"), "m.mtl:2: unknown option '-shadow' in map_Ke");
  EXPECT_EQ(withMtl("newmtl a\nmap_Kd -imfchan q a.png\n"), "m.mtl:2: -imfchan in map_Kd needs one of r, g, b, m, l, z");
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

TEST(PlyReader, TexcoordsUnderEveryNameAndTypeFlipped) {
  // One triangle, its texture coordinates under each naming, as float, double, uchar and ushort, ascii and
  // binary: phong's (u, 1 - v) of what the file says.
  const double U[3] = {0.0, 1.0, 0.25}, V[3] = {0.0, 0.5, 1.0};
  const std::pair<const char*, const char*> names[] = {{"s", "t"}, {"u", "v"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}};
  for (const auto& [un, vn] : names)
    for (const char* type : {"float", "double", "uchar", "ushort"})
      for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
        SCOPED_TRACE(std::string(un) + " " + type + " " + format);
        const bool integer = std::string(type) == "uchar" || std::string(type) == "ushort";
        const bool big = std::string(format) == "binary_big_endian", ascii = std::string(format) == "ascii";
        std::string s = std::string("ply\nformat ") + format + " 1.0\nelement vertex 3\nproperty float x\n" +
                        "property " + type + " " + un + "\nproperty float y\nproperty float z\nproperty " + type +
                        " " + vn + "\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
        const float P[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
        // Integers can only say 0 or 1: scale the fractions to whole numbers 0..4, the expectation alike.
        const double scale = integer ? 4.0 : 1.0;
        for (int k = 0; k < 3; ++k) {
          const double u = U[k] * scale, v = V[k] * scale;
          auto number = [&](double d) {
            if (ascii) {
              s += std::to_string(d) + " ";
            } else if (std::string(type) == "float") {
              put(s, static_cast<float>(d), big);
            } else if (std::string(type) == "double") {
              put(s, d, big);
            } else if (std::string(type) == "uchar") {
              put(s, static_cast<std::uint8_t>(d), big);
            } else {
              put(s, static_cast<std::uint16_t>(d), big);
            }
          };
          auto coordinate = [&](float c) {
            if (ascii) s += std::to_string(c) + " "; else put(s, c, big);
          };
          coordinate(P[k][0]);
          number(u);
          coordinate(P[k][1]);
          coordinate(P[k][2]);
          number(v);
          if (ascii) s += "\n";
        }
        if (ascii) {
          s += "3 0 1 2\n";
        } else {
          put<std::uint8_t>(s, 3);
          for (std::int32_t i = 0; i < 3; ++i) put(s, i, big);
        }
        const MeshFile f = phong::io::readPly(s, "t.ply");
        ASSERT_EQ(f.meshes.size(), 1u);
        const phong::Mesh& m = f.meshes[0];
        ASSERT_TRUE(m.hasUvs());
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t i = m.indices[static_cast<std::size_t>(k)];
          EXPECT_EQ(m.positions[i], glm::vec3(P[k][0], P[k][1], P[k][2]));
          EXPECT_FLOAT_EQ(m.uvs[i].x, static_cast<float>(U[k] * scale));
          EXPECT_FLOAT_EQ(m.uvs[i].y, static_cast<float>(1.0 - V[k] * scale));
        }
      }
}

TEST(PlyReader, WithoutTexcoordsNothingChanges) {
  // Only one of a pair, or a pair of lists, is not a texture coordinate: the mesh has no uvs and the rest
  // reads exactly as the file without those properties.
  const std::string plain = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                            "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                            "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string half = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                           "property float z\nproperty float s\nproperty float v\nelement face 1\n"
                           "property list uchar int vertex_indices\nend_header\n"
                           "0 0 0 0.5 0.5\n1 0 0 0.5 0.5\n0 1 0 0.5 0.5\n3 0 1 2\n";
  const MeshFile a = phong::io::readPly(plain, "t.ply"), b = phong::io::readPly(half, "t.ply");
  ASSERT_EQ(a.meshes.size(), 1u);
  ASSERT_EQ(b.meshes.size(), 1u);
  EXPECT_EQ(a.meshes[0].positions, b.meshes[0].positions);
  EXPECT_EQ(a.meshes[0].indices, b.meshes[0].indices);
  EXPECT_TRUE(a.meshes[0].uvs.empty());
  EXPECT_TRUE(b.meshes[0].uvs.empty());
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
