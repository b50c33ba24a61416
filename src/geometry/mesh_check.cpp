// Checking a mesh built in code (include/phong/mesh.h, checkMesh): what a mesh file's reader checks of
// the file, for arrays handed over directly.
#include <cmath>
#include <string>

#include "phong/error.h"
#include "phong/mesh.h"

namespace phong {

namespace {

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string text(const glm::vec3& v) {
  return "(" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) + ")";
}

}  // namespace

void checkMesh(Mesh& mesh, const std::string& name) {
  auto fail = [&](const char* array, std::size_t i, const std::string& message) {
    throw Error(ErrorCode::InvalidValue, name, std::string(array) + "[" + std::to_string(i) + "]", message);
  };
  for (std::size_t i = 0; i < mesh.positions.size(); ++i)
    if (!finite(mesh.positions[i])) fail("vertices", i, "not finite: " + text(mesh.positions[i]));
  if (mesh.indices.size() % 3 != 0)
    throw Error(ErrorCode::InvalidValue, name, "faces", "the index count is not a multiple of 3");
  for (std::size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= mesh.positions.size())
      fail("faces", i / 3,
           "index " + std::to_string(mesh.indices[i]) + " out of range (" + std::to_string(mesh.positions.size()) +
               " vertices)");
  if (!mesh.uvs.empty() && mesh.uvs.size() != mesh.positions.size())
    throw Error(ErrorCode::InvalidValue, name, "uvs",
                std::to_string(mesh.uvs.size()) + " texture coordinates for " + std::to_string(mesh.positions.size()) +
                    " vertices (one per vertex, or none)");
  for (std::size_t i = 0; i < mesh.uvs.size(); ++i)
    if (!std::isfinite(mesh.uvs[i].x) || !std::isfinite(mesh.uvs[i].y))
      fail("uvs", i, "not finite: (" + std::to_string(mesh.uvs[i].x) + ", " + std::to_string(mesh.uvs[i].y) + ")");
  if (mesh.normals.empty()) return;
  if (mesh.normals.size() != mesh.positions.size())
    throw Error(ErrorCode::InvalidValue, name, "normals",
                std::to_string(mesh.normals.size()) + " normals for " + std::to_string(mesh.positions.size()) +
                    " vertices (one per vertex, or none)");
  for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
    glm::vec3& n = mesh.normals[i];
    const float length = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
    if (!finite(n) || !(length > 0) || !std::isfinite(length)) fail("normals", i, "zero or not finite: " + text(n));
    n /= length;
  }
}

}  // namespace phong
