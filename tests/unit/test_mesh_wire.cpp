// The importer child's answer (src/io/mesh_wire.h): a MeshFile with every field set to a value of its own
// comes back field for field, bit for bit; an error answer comes back as the Error it was; bytes that are
// not a whole answer are a MeshLoad error, never a read beyond them.
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/mesh_wire.h"
#include "phong/error.h"
#include "phong/mesh_io.h"

namespace {

using phong::Error;
using phong::ErrorCode;
using phong::Material;
using phong::Mesh;
using phong::MeshFile;

Material material(const std::string& name, float base) {
  Material m;
  m.name = name;
  m.ambient = {base, base + 0.01f, base + 0.02f};
  m.diffuse = {base + 0.1f, base + 0.11f, base + 0.12f};
  m.specular = {base + 0.2f, base + 0.21f, base + 0.22f};
  m.emission = {base + 0.3f, base + 0.31f, base + 0.32f};
  m.shininess = 37.5f + base;
  return m;
}

std::shared_ptr<const std::vector<std::uint8_t>> bytes(std::initializer_list<std::uint8_t> b) {
  return std::make_shared<const std::vector<std::uint8_t>>(b);
}

// Two materials (one name with a NUL byte and UTF-8), every stat distinct, a mesh with normals and a
// material, one without either, and values a careless encoding would lose: -0, a denormal, the largest
// float, an index above 2^31.
MeshFile everyField() {
  MeshFile f;
  f.materials = {material("brass", 0.25f), material(std::string("gl\0ss \xC3\xA9", 8), 0.5f)};
  // Maps: a file path, an embedded image with a zero byte, an empty embedded image; wrap and filter not
  // their defaults.
  f.materials[0].diffuseMap.path = "/models/brass diffuse.png";
  f.materials[0].emissionMap = {"model.glb#texture1", nullptr, bytes({0x89, 'P', 'N', 'G', 0x00, 0xFF})};
  f.materials[0].textureWrap = phong::TextureWrap::Mirror;
  f.materials[0].textureFilter = phong::TextureFilter::Nearest;
  f.materials[1].ambientMap.path = "a.tga";
  f.materials[1].specularMap = {"model.glb#texture0", nullptr, bytes({})};
  f.materials[1].textureWrap = phong::TextureWrap::Clamp;
  f.materials[1].textureFilter = phong::TextureFilter::Bilinear;
  f.stats = {11, 22, 33, 44, 55, 66};
  Mesh a;
  a.name = "hull";
  a.positions = {{-0.0f, std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::max()},
                 {1.0f, 2.0f, 3.0f},
                 {4.0f, 5.0f, 6.0f}};
  a.normals = {{0.0f, 0.0f, 1.0f}, {0.0f, 1.0f, 0.0f}, {1.0f, 0.0f, 0.0f}};
  a.uvs = {{-0.0f, 1.5f}, {std::numeric_limits<float>::denorm_min(), -2.0f}, {0.25f, 1e30f}};
  a.indices = {0, 1, 2, 2, 1, 0x80000001u};
  a.materialIndex = 1;
  Mesh b;
  b.name = "";
  b.positions = {{7.0f, 8.0f, 9.0f}, {10.0f, 11.0f, 12.0f}, {13.0f, 14.0f, 15.0f}};
  b.indices = {2, 1, 0};
  b.materialIndex = -1;
  f.meshes = {a, b};
  return f;
}

// Bit for bit: -0 and 0 differ, as they would in the mesh.
void expectSameBits(const glm::vec3& a, const glm::vec3& b, const std::string& what) {
  for (int i = 0; i < 3; ++i) EXPECT_EQ(std::signbit(a[i]), std::signbit(b[i])) << what << "[" << i << "]";
  EXPECT_EQ(a, b) << what;
}

}  // namespace

TEST(MeshWire, AMeshFileWithEveryFieldRoundTrips) {
  const MeshFile sent = everyField();
  const MeshFile got = phong::io::decodeMeshAnswer(phong::io::encodeMeshAnswer(sent), "model.glb");

  ASSERT_EQ(got.materials.size(), sent.materials.size());
  for (std::size_t i = 0; i < sent.materials.size(); ++i) {
    const Material &s = sent.materials[i], &g = got.materials[i];
    EXPECT_EQ(g.name, s.name);
    expectSameBits(g.ambient, s.ambient, "ambient");
    expectSameBits(g.diffuse, s.diffuse, "diffuse");
    expectSameBits(g.specular, s.specular, "specular");
    expectSameBits(g.emission, s.emission, "emission");
    EXPECT_EQ(g.shininess, s.shininess);
    EXPECT_EQ(g.textureWrap, s.textureWrap);
    EXPECT_EQ(g.textureFilter, s.textureFilter);
    for (auto map : {&Material::diffuseMap, &Material::ambientMap, &Material::specularMap, &Material::emissionMap}) {
      EXPECT_EQ((g.*map).path, (s.*map).path);
      EXPECT_EQ((g.*map).texture, nullptr);
      ASSERT_EQ((g.*map).embedded == nullptr, (s.*map).embedded == nullptr) << (s.*map).path;
      if ((s.*map).embedded) EXPECT_EQ(*(g.*map).embedded, *(s.*map).embedded) << (s.*map).path;
    }
  }
  EXPECT_EQ(got.materials[1].name.size(), 8u);  // the NUL byte travelled

  EXPECT_EQ(got.stats.trianglesLoaded, 11u);
  EXPECT_EQ(got.stats.degenerateDropped, 22u);
  EXPECT_EQ(got.stats.nonTriangleSkipped, 33u);
  EXPECT_EQ(got.stats.duplicateTriangles, 44u);
  EXPECT_EQ(got.stats.normalsRepaired, 55u);
  EXPECT_EQ(got.stats.uvsMissing, 66u);

  ASSERT_EQ(got.meshes.size(), sent.meshes.size());
  for (std::size_t m = 0; m < sent.meshes.size(); ++m) {
    const Mesh &s = sent.meshes[m], &g = got.meshes[m];
    EXPECT_EQ(g.name, s.name);
    EXPECT_EQ(g.materialIndex, s.materialIndex);
    EXPECT_EQ(g.indices, s.indices);
    ASSERT_EQ(g.positions.size(), s.positions.size());
    for (std::size_t v = 0; v < s.positions.size(); ++v) expectSameBits(g.positions[v], s.positions[v], "position");
    ASSERT_EQ(g.normals.size(), s.normals.size());
    for (std::size_t v = 0; v < s.normals.size(); ++v) expectSameBits(g.normals[v], s.normals[v], "normal");
    ASSERT_EQ(g.uvs.size(), s.uvs.size());
    for (std::size_t v = 0; v < s.uvs.size(); ++v) {
      EXPECT_EQ(std::signbit(g.uvs[v].x), std::signbit(s.uvs[v].x));
      EXPECT_EQ(g.uvs[v], s.uvs[v]);
    }
  }
  EXPECT_FALSE(got.meshes[1].hasNormals());
  EXPECT_FALSE(got.meshes[1].hasUvs());
  EXPECT_TRUE(got.materials[1].specularMap.embedded->empty());
}

TEST(MeshWire, MapsOfTheSameEmbeddedImageShareOneCopy) {
  MeshFile sent;
  sent.materials.resize(2);
  const auto image = bytes({1, 2, 3});
  sent.materials[0].diffuseMap = {"m.glb#texture0", nullptr, image};
  sent.materials[1].emissionMap = {"m.glb#texture0", nullptr, image};
  sent.materials[1].diffuseMap = {"m.glb#texture1", nullptr, bytes({1, 2, 3})};
  const MeshFile got = phong::io::decodeMeshAnswer(phong::io::encodeMeshAnswer(sent), "m.glb");
  EXPECT_EQ(got.materials[0].diffuseMap.embedded, got.materials[1].emissionMap.embedded);  // the same pointer
  EXPECT_NE(got.materials[0].diffuseMap.embedded, got.materials[1].diffuseMap.embedded);  // another image
  EXPECT_EQ(*got.materials[1].diffuseMap.embedded, *image);
}

TEST(MeshWire, AnEmptyMeshFileRoundTrips) {
  const MeshFile got = phong::io::decodeMeshAnswer(phong::io::encodeMeshAnswer(MeshFile{}), "x.glb");
  EXPECT_TRUE(got.meshes.empty());
  EXPECT_TRUE(got.materials.empty());
  EXPECT_EQ(got.stats.trianglesLoaded, 0u);
}

TEST(MeshWire, AnErrorAnswerIsThrownWithItsCodeAndMessageNamingThePath) {
  const std::string answer = phong::io::encodeMeshError(ErrorCode::FileUnreadable, "cannot open the file");
  try {
    phong::io::decodeMeshAnswer(answer, "model.glb");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileUnreadable);
    EXPECT_EQ(e.file(), "model.glb");
    EXPECT_EQ(e.message(), "cannot open the file");
  }
}

// Every proper prefix of an answer, and the answer with a byte more, is refused as malformed.
TEST(MeshWire, BytesThatAreNotAWholeAnswerAreAMeshLoadError) {
  for (const std::string& answer : {phong::io::encodeMeshAnswer(everyField()),
                                    phong::io::encodeMeshError(ErrorCode::MeshLoad, "no triangles")}) {
    for (const std::string& bytes : {answer.substr(0, 0), answer.substr(0, 1), answer.substr(0, answer.size() / 2),
                                     answer.substr(0, answer.size() - 1), answer + '\0'}) {
      try {
        phong::io::decodeMeshAnswer(bytes, "model.glb");
        FAIL() << bytes.size() << " of " << answer.size() << " bytes accepted";
      } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::MeshLoad);
        EXPECT_EQ(e.file(), "model.glb");
        EXPECT_NE(e.message().find("malformed"), std::string::npos) << e.what();
      }
    }
    for (std::size_t n = 0; n < answer.size(); ++n)
      EXPECT_THROW(phong::io::decodeMeshAnswer(answer.substr(0, n), "model.glb"), Error) << n;
  }
}
