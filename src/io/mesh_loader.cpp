// Reading mesh files through Assimp (include/phong/mesh_io.h): the file checks before Assimp sees a file,
// the node-hierarchy walk that bakes transforms into positions and normals, the mapping of Assimp's
// materials to glMaterial parameters, and the dropping and counting of degenerate triangles.
//
// Assimp post-processing is limited to triangulation, vertex joining, primitive-type sorting and validation.
// Normals are never generated here (the renderer generates its own when asked), and
// aiProcess_FindDegenerates is not used because it turns zero-area triangles into lines and points;
// dropDegenerateTriangles removes and counts them instead.
//
// Debian's Assimp 5.2.5 can crash on some hostile (fuzzed) files, PLY in particular; isolating Assimp
// from such input is handled separately, not in this file.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>

#include "phong/error.h"
#include "phong/mesh.h"
#include "phong/mesh_io.h"

namespace phong {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(ErrorCode code, const std::string& path, const std::string& message) {
  throw Error(code, path, "", message);
}

std::string lowercase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The checks Assimp would do badly or not at all: existence, type, readability, emptiness, compression.
void checkFile(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found) fail(ErrorCode::FileNotFound, path, "no such file");
  if (ec) fail(ErrorCode::FileUnreadable, path, "cannot access the file: " + ec.message());
  if (st.type() == fs::file_type::directory) fail(ErrorCode::FileUnreadable, path, "is a directory, not a mesh file");
  if (st.type() != fs::file_type::regular) fail(ErrorCode::FileUnreadable, path, "not a regular file");

  std::ifstream in(path, std::ios::binary);
  if (!in) fail(ErrorCode::FileUnreadable, path, "cannot open the file for reading");
  std::array<unsigned char, 2> magic{};
  in.read(reinterpret_cast<char*>(magic.data()), magic.size());
  const std::streamsize got = in.gcount();
  if (got == 0 && in.bad()) fail(ErrorCode::FileUnreadable, path, "cannot read the file");
  if (got == 0) fail(ErrorCode::MeshLoad, path, "empty file");

  const bool gzName = lowercase(fs::path(path).extension().string()) == ".gz";
  const bool gzMagic = got == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
  if (gzName || gzMagic)
    fail(ErrorCode::MeshLoad, path, "gzip-compressed mesh files are not supported; decompress it first");
}

// Assimp's matrices are row-major (a1..a4 is the first row); glm's are column-major.
glm::mat4 toGlm(const aiMatrix4x4& m) {
  return glm::mat4(m.a1, m.b1, m.c1, m.d1,   // column 0
                   m.a2, m.b2, m.c2, m.d2,   // column 1
                   m.a3, m.b3, m.c3, m.d3,   // column 2
                   m.a4, m.b4, m.c4, m.d4);  // column 3
}

bool getColor(const aiMaterial& m, const char* key, unsigned type, unsigned index, glm::vec3& out) {
  aiColor4D c;
  if (m.Get(key, type, index, c) != aiReturn_SUCCESS) return false;
  out = glm::vec3(c.r, c.g, c.b);
  return true;
}

Material convertMaterial(const aiMaterial& am, std::size_t index, bool gltf) {
  Material m;  // OpenGL's defaults where the file says nothing: Ka 0.2, Kd 0.8, Ks 0, Ke 0, shininess 0
  aiString name;
  if (am.Get(AI_MATKEY_NAME, name) == aiReturn_SUCCESS && name.length > 0)
    m.name = name.C_Str();
  else
    m.name = "material " + std::to_string(index);

  getColor(am, AI_MATKEY_COLOR_AMBIENT, m.ambient);
  glm::vec3 diffuse;
  // glTF's base colour is the closest thing it has to Kd; Assimp copies it into the diffuse key too, but
  // reading the base colour first keeps working if a later Assimp stops doing so.
  if (gltf && getColor(am, AI_MATKEY_BASE_COLOR, diffuse))
    m.diffuse = diffuse;
  else if (getColor(am, AI_MATKEY_COLOR_DIFFUSE, diffuse))
    m.diffuse = diffuse;
  getColor(am, AI_MATKEY_COLOR_SPECULAR, m.specular);
  getColor(am, AI_MATKEY_COLOR_EMISSIVE, m.emission);
  float shininess;
  if (am.Get(AI_MATKEY_SHININESS, shininess) == aiReturn_SUCCESS && std::isfinite(shininess))
    m.shininess = std::max(shininess, 0.0f);
  return m;
}

bool isGltf(const aiScene& scene, const std::string& path) {
  if (scene.mMetaData) {
    aiString format;
    if (scene.mMetaData->Get("SourceAsset_Format", format)) return std::string(format.C_Str()).find("glTF") != std::string::npos;
  }
  const std::string ext = lowercase(fs::path(path).extension().string());
  return ext == ".gltf" || ext == ".glb";
}

// Removes vertices no triangle uses (the ones only dropped triangles used, NaN positions among them), so
// bounding boxes computed from positions see only drawn geometry.
void compactVertices(Mesh& mesh) {
  constexpr std::uint32_t kUnused = 0xFFFFFFFFu;
  std::vector<std::uint32_t> remap(mesh.positions.size(), kUnused);
  std::uint32_t next = 0;
  for (std::uint32_t& i : mesh.indices) {
    if (remap[i] == kUnused) remap[i] = next++;
    i = remap[i];
  }
  if (next == mesh.positions.size()) {
    bool identity = true;
    for (std::uint32_t v = 0; v < remap.size() && identity; ++v) identity = remap[v] == v;
    if (identity) return;
  }
  std::vector<glm::vec3> positions(next), normals(mesh.hasNormals() ? next : 0);
  for (std::size_t v = 0; v < remap.size(); ++v) {
    if (remap[v] == kUnused) continue;
    positions[remap[v]] = mesh.positions[v];
    if (!normals.empty()) normals[remap[v]] = mesh.normals[v];
  }
  mesh.positions = std::move(positions);
  mesh.normals = std::move(normals);
}

struct Walker {
  const aiScene& scene;
  MeshFile& out;

  void visit(const aiNode& node, const glm::mat4& parent) {
    const glm::mat4 world = parent * toGlm(node.mTransformation);
    for (unsigned k = 0; k < node.mNumMeshes; ++k) {
      const unsigned mi = node.mMeshes[k];
      if (mi < scene.mNumMeshes && scene.mMeshes[mi]) addMesh(*scene.mMeshes[mi], node, world);
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c)
      if (node.mChildren[c]) visit(*node.mChildren[c], world);
  }

  void addMesh(const aiMesh& am, const aiNode& node, const glm::mat4& world) {
    Mesh mesh;
    mesh.name = am.mName.length > 0 ? am.mName.C_Str() : node.mName.C_Str();
    mesh.materialIndex = am.mMaterialIndex < out.materials.size() ? static_cast<int>(am.mMaterialIndex) : -1;
    // Assimp's OBJ reader invents a material named AI_DEFAULT_MATERIAL_NAME for faces without `usemtl`;
    // the file gave none, so the scene's rules for "no material" apply.
    if (mesh.materialIndex >= 0 && out.materials[mesh.materialIndex].name == AI_DEFAULT_MATERIAL_NAME)
      mesh.materialIndex = -1;

    std::size_t nonTriangles = 0;
    mesh.indices.reserve(3 * static_cast<std::size_t>(am.mNumFaces));
    for (unsigned f = 0; f < am.mNumFaces; ++f) {
      const aiFace& face = am.mFaces[f];
      if (face.mNumIndices < 3) {
        ++nonTriangles;
        continue;
      }
      // Triangulate has already run; a fan here only guards against an importer that slipped a polygon past.
      for (unsigned j = 1; j + 1 < face.mNumIndices; ++j) {
        mesh.indices.push_back(face.mIndices[0]);
        mesh.indices.push_back(face.mIndices[j]);
        mesh.indices.push_back(face.mIndices[j + 1]);
      }
    }
    out.stats.nonTriangleSkipped += nonTriangles;
    if (mesh.indices.empty()) return;

    const glm::mat3 linear(world);
    const glm::mat3 normalMatrix = glm::transpose(glm::inverse(linear));
    mesh.positions.resize(am.mNumVertices);
    for (unsigned v = 0; v < am.mNumVertices; ++v) {
      const aiVector3D& p = am.mVertices[v];
      mesh.positions[v] = glm::vec3(world * glm::vec4(p.x, p.y, p.z, 1.0f));
    }
    std::vector<std::uint32_t> badNormals;
    if (am.HasNormals()) {
      mesh.normals.resize(am.mNumVertices);
      for (unsigned v = 0; v < am.mNumVertices; ++v) {
        const aiVector3D& n = am.mNormals[v];
        const glm::vec3 t = normalMatrix * glm::vec3(n.x, n.y, n.z);
        const float len = glm::length(t);
        if (len > 0.0f && std::isfinite(len))
          mesh.normals[v] = t / len;
        else
          badNormals.push_back(v);
      }
    }
    // A mirroring transform turns counter-clockwise into clockwise; swap two corners to keep front faces.
    if (glm::determinant(linear) < 0.0f)
      for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);

    out.stats.degenerateDropped += dropDegenerateTriangles(mesh);
    if (mesh.indices.empty()) return;
    if (!badNormals.empty()) {
      // A zero or non-finite normal in the file has no direction to keep: only those few get a generated
      // normal (after the degenerate faces are gone, so they cannot vote), the file's others stay.
      const std::vector<glm::vec3> generated = generateVertexNormals(mesh, NormalWeighting::Angle);
      for (std::uint32_t v : badNormals) mesh.normals[v] = generated[v];
    }
    compactVertices(mesh);
    out.stats.trianglesLoaded += mesh.triangleCount();
    out.meshes.push_back(std::move(mesh));
  }
};

}  // namespace

MeshFile loadMeshFile(const std::string& path) {
  checkFile(path);

  Assimp::Importer importer;
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                         aiProcess_ValidateDataStructure;
  const aiScene* scene = importer.ReadFile(path, flags);
  if (!scene) {
    std::string why = importer.GetErrorString();
    fail(ErrorCode::MeshLoad, path, why.empty() ? "Assimp could not read the file" : why);
  }
  if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) fail(ErrorCode::MeshLoad, path, "the file's scene is incomplete");

  MeshFile out;
  const bool gltf = isGltf(*scene, path);
  // Every material, in Assimp's order, so aiMesh::mMaterialIndex indexes our vector unchanged (including
  // the default material Assimp's OBJ reader puts first).
  out.materials.reserve(scene->mNumMaterials);
  for (unsigned m = 0; m < scene->mNumMaterials; ++m)
    out.materials.push_back(scene->mMaterials[m] ? convertMaterial(*scene->mMaterials[m], m, gltf) : Material{});

  Walker walker{*scene, out};
  if (scene->mRootNode) {
    walker.visit(*scene->mRootNode, glm::mat4(1.0f));
  } else {
    // Without a hierarchy every mesh appears once, untransformed.
    aiNode none;
    for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi)
      if (scene->mMeshes[mi]) walker.addMesh(*scene->mMeshes[mi], none, glm::mat4(1.0f));
  }
  if (out.meshes.empty()) fail(ErrorCode::MeshLoad, path, "no triangles");
  return out;
}

}  // namespace phong
