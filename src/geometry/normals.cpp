// Vertex normals from face normals, and the removal of degenerate triangles (include/phong/mesh.h).
//
// Average follows Gouraud 1971, "Continuous shading of curved surfaces" (the mean of the unit normals of the
// faces around a vertex); Area weights each face by its area (the unnormalised cross product); Angle follows
// Thürmer and Wüthrich 1998, "Computing vertex normals from polygonal facets" (weight = corner angle).
// Vertices are welded by exact position first, so copies of one position made by a UV or normal seam get
// one shared normal. Everything is O(vertices + triangles).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <unordered_map>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "phong/mesh.h"

namespace phong {
namespace {

struct PositionKey {
  std::uint32_t x, y, z;
  bool operator==(const PositionKey&) const = default;
};

std::uint32_t floatBits(float f) {
  if (f == 0.0f) f = 0.0f;  // -0.0 and 0.0 are the same position
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

struct PositionKeyHash {
  std::size_t operator()(const PositionKey& k) const {
    // 64-bit mix of the three bit patterns (splitmix64 finaliser): neighbouring grid coordinates differ
    // only in low mantissa bits, which a plain XOR would collide.
    std::uint64_t h = (std::uint64_t{k.x} * 0x9E3779B97F4A7C15ull) ^ (std::uint64_t{k.y} << 21) ^
                      (std::uint64_t{k.z} * 0xC2B2AE3D27D4EB4Full);
    h ^= h >> 30;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 27;
    h *= 0x94D049BB133111EBull;
    h ^= h >> 31;
    return static_cast<std::size_t>(h);
  }
};

// For each position, the index of the first position with exactly the same coordinates.
std::vector<std::uint32_t> weldByPosition(const std::vector<glm::vec3>& positions) {
  std::vector<std::uint32_t> rep(positions.size());
  std::unordered_map<PositionKey, std::uint32_t, PositionKeyHash> first;
  first.reserve(positions.size());
  for (std::uint32_t i = 0; i < positions.size(); ++i) {
    const glm::vec3& p = positions[i];
    auto [it, inserted] = first.try_emplace(PositionKey{floatBits(p.x), floatBits(p.y), floatBits(p.z)}, i);
    rep[i] = it->second;
  }
  return rep;
}

bool isFinite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The angle between two edge vectors; atan2 of |cross| and dot stays accurate for angles near 0 and π,
// where acos of a normalised dot product loses most of its digits.
double cornerAngle(const glm::dvec3& e1, const glm::dvec3& e2) {
  return std::atan2(glm::length(glm::cross(e1, e2)), glm::dot(e1, e2));
}

}  // namespace

std::vector<glm::vec3> generateVertexNormals(const Mesh& mesh, NormalWeighting weighting) {
  const std::size_t n = mesh.positions.size();
  const std::vector<std::uint32_t> rep = weldByPosition(mesh.positions);

  // Accumulated in double: a vertex of a dense mesh sums many nearly parallel contributions.
  std::vector<glm::dvec3> sum(n, glm::dvec3(0.0));
  std::vector<double> weightTotal(n, 0.0);
  constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  std::vector<std::uint32_t> firstFace(n, kNone);  // per welded vertex: first face with a usable normal
  std::vector<glm::vec3> faceNormals;
  faceNormals.reserve(mesh.indices.size() / 3);

  const std::size_t triangles = mesh.indices.size() / 3;
  for (std::size_t t = 0; t < triangles; ++t) {
    const std::uint32_t i[3] = {mesh.indices[3 * t], mesh.indices[3 * t + 1], mesh.indices[3 * t + 2]};
    if (i[0] >= n || i[1] >= n || i[2] >= n) continue;
    const glm::dvec3 p[3] = {glm::dvec3(mesh.positions[i[0]]), glm::dvec3(mesh.positions[i[1]]),
                             glm::dvec3(mesh.positions[i[2]])};
    const glm::dvec3 c = glm::cross(p[1] - p[0], p[2] - p[0]);
    const double len = glm::length(c);
    // Zero-area and non-finite faces have no direction: they contribute nothing, not even a fallback.
    if (!(len > 0.0) || !std::isfinite(len)) continue;
    const glm::dvec3 unit = c / len;
    const auto faceId = static_cast<std::uint32_t>(faceNormals.size());
    faceNormals.push_back(glm::vec3(unit));

    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = rep[i[k]];
      if (firstFace[v] == kNone) firstFace[v] = faceId;
      switch (weighting) {
        case NormalWeighting::Average:
          sum[v] += unit;
          weightTotal[v] += 1.0;
          break;
        case NormalWeighting::Area:
          sum[v] += c;
          weightTotal[v] += len;
          break;
        case NormalWeighting::Angle: {
          const double a = cornerAngle(p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
          sum[v] += a * unit;
          weightTotal[v] += a;
          break;
        }
      }
    }
  }

  std::vector<glm::vec3> normals(n);
  for (std::size_t v = 0; v < n; ++v) {
    const std::uint32_t r = rep[v];
    if (r != v) {
      normals[v] = normals[r];  // rep[v] <= v, so the representative is already done
      continue;
    }
    const double len = glm::length(sum[v]);
    // "Vanishes" is relative to what went in: faces that cancel leave rounding noise, not an exact zero.
    if (len > 1e-6 * weightTotal[v] && len > 0.0)
      normals[v] = glm::vec3(sum[v] / len);
    else if (firstFace[v] != kNone)
      normals[v] = faceNormals[firstFace[v]];
    else
      normals[v] = glm::vec3(0.0f, 0.0f, 1.0f);
  }
  return normals;
}

std::size_t dropDegenerateTriangles(Mesh& mesh) {
  const std::size_t n = mesh.positions.size();
  const std::size_t triangles = mesh.indices.size() / 3;
  std::size_t kept = 0;
  for (std::size_t t = 0; t < triangles; ++t) {
    const std::uint32_t a = mesh.indices[3 * t], b = mesh.indices[3 * t + 1], c = mesh.indices[3 * t + 2];
    if (a == b || b == c || a == c) continue;
    if (a >= n || b >= n || c >= n) continue;
    const glm::vec3 &pa = mesh.positions[a], &pb = mesh.positions[b], &pc = mesh.positions[c];
    if (!isFinite(pa) || !isFinite(pb) || !isFinite(pc)) continue;
    // Exactly zero in float, as the rasteriser will see it; an overflowing (infinite) cross product goes too.
    const glm::vec3 cr = glm::cross(pb - pa, pc - pa);
    if (!isFinite(cr) || (cr.x == 0.0f && cr.y == 0.0f && cr.z == 0.0f)) continue;
    mesh.indices[3 * kept] = a;
    mesh.indices[3 * kept + 1] = b;
    mesh.indices[3 * kept + 2] = c;
    ++kept;
  }
  // A trailing partial triangle (indices.size() not a multiple of 3) is malformed too and counts as dropped.
  const std::size_t partial = mesh.indices.size() % 3 != 0 ? 1 : 0;
  mesh.indices.resize(3 * kept);
  return triangles - kept + partial;
}

}  // namespace phong
