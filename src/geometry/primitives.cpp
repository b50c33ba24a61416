// The built-in primitives (include/phong/mesh.h): sphere, cube, plane and torus, each with exact analytic
// normals and counter-clockwise front faces seen from outside.
//
// Angles are laid out so that, seen from outside, the first parameter (longitude / major angle) grows to
// the right and the rows are ordered so that each quad (a, b, c, d) below is counter-clockwise. The closed
// primitives share vertices across their wrap-around seams (there are no texture coordinates that would
// need a split), so they are watertight as built.
#include <cmath>
#include <cstdint>

#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>

#include "phong/mesh.h"

namespace phong {
namespace {

void addTriangle(Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  m.indices.push_back(a);
  m.indices.push_back(b);
  m.indices.push_back(c);
}

// Two triangles for the counter-clockwise quad a, b, c, d.
void addQuad(Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
  addTriangle(m, a, b, c);
  addTriangle(m, a, c, d);
}

}  // namespace

// UV sphere: one vertex at each pole, rings-1 latitude rows of `segments` vertices in between.
// Vertices 2 + (rings-1)·segments, triangles 2·segments·(rings-1). The pole rows are fans of single
// triangles, so no triangle has two corners at a pole.
Mesh makeSphere(float radius, int segments, int rings) {
  Mesh m;
  m.name = "sphere";
  const float pi = glm::pi<float>();
  const auto seg = static_cast<std::uint32_t>(segments);
  const auto rows = static_cast<std::uint32_t>(rings - 1);
  m.positions.reserve(2 + rows * seg);
  m.normals.reserve(2 + rows * seg);

  auto addVertex = [&](glm::vec3 n) {
    m.normals.push_back(n);
    m.positions.push_back(radius * n);
  };
  addVertex({0.0f, 1.0f, 0.0f});  // 0: north pole
  for (std::uint32_t i = 1; i <= rows; ++i) {
    const float phi = pi * static_cast<float>(i) / static_cast<float>(rings);  // from +Y
    const float s = std::sin(phi), c = std::cos(phi);
    for (std::uint32_t j = 0; j < seg; ++j) {
      // Longitude 0 is +Z and grows toward +X: to the right seen from outside.
      const float lambda = 2.0f * pi * static_cast<float>(j) / static_cast<float>(segments);
      glm::vec3 n{s * std::sin(lambda), c, s * std::cos(lambda)};
      addVertex(glm::normalize(n));
    }
  }
  const auto south = static_cast<std::uint32_t>(m.positions.size());
  addVertex({0.0f, -1.0f, 0.0f});

  auto ring = [&](std::uint32_t i, std::uint32_t j) { return 1 + (i - 1) * seg + j % seg; };
  m.indices.reserve(6 * seg * rows);
  for (std::uint32_t j = 0; j < seg; ++j) addTriangle(m, 0, ring(1, j), ring(1, j + 1));
  for (std::uint32_t i = 1; i < rows; ++i)
    for (std::uint32_t j = 0; j < seg; ++j)
      addQuad(m, ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1));
  for (std::uint32_t j = 0; j < seg; ++j) addTriangle(m, ring(rows, j), south, ring(rows, j + 1));
  return m;
}

// Axis-aligned cube of edge `size`: 4 vertices per face so each face has its own flat normal.
Mesh makeCube(float size) {
  Mesh m;
  m.name = "cube";
  const float h = 0.5f * size;
  // For each face: its normal n and two in-plane axes u, v with u × v = n, so the corners
  // -u-v, +u-v, +u+v, -u+v are counter-clockwise seen from outside.
  struct Face {
    glm::vec3 n, u, v;
  };
  const Face faces[6] = {
      {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},  {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}},  {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}},
  };
  m.positions.reserve(24);
  m.normals.reserve(24);
  m.indices.reserve(36);
  for (const Face& f : faces) {
    const auto base = static_cast<std::uint32_t>(m.positions.size());
    const float su[4] = {-1, 1, 1, -1}, sv[4] = {-1, -1, 1, 1};
    for (int k = 0; k < 4; ++k) {
      m.positions.push_back(h * (f.n + su[k] * f.u + sv[k] * f.v));
      m.normals.push_back(f.n);
    }
    // Split every face along the diagonal joining the two corners with x·y·z > 0. Then each cube corner
    // touches the same number of triangles on each of its three faces, and averaged (Gouraud) or
    // area-weighted normals of the welded cube come out as the symmetric ±(1,1,1)/√3.
    const glm::vec3 c0 = m.positions[base];
    if (c0.x * c0.y * c0.z > 0.0f)
      addQuad(m, base, base + 1, base + 2, base + 3);
    else
      addQuad(m, base + 1, base + 2, base + 3, base);
  }
  return m;
}

// size × size square in XZ at y = 0, facing +Y, split into subdivisions² quads:
// (subdivisions+1)² vertices, 2·subdivisions² triangles.
Mesh makePlane(float size, int subdivisions) {
  Mesh m;
  m.name = "plane";
  const auto n = static_cast<std::uint32_t>(subdivisions);
  const float h = 0.5f * size;
  m.positions.reserve((n + 1) * (n + 1));
  for (std::uint32_t i = 0; i <= n; ++i)
    for (std::uint32_t j = 0; j <= n; ++j) {
      // Computed from the fraction, not by accumulating steps, so the far edge lands exactly on +h.
      const float z = -h + size * static_cast<float>(i) / static_cast<float>(n);
      const float x = -h + size * static_cast<float>(j) / static_cast<float>(n);
      m.positions.push_back({x, 0.0f, z});
    }
  m.normals.assign(m.positions.size(), glm::vec3(0.0f, 1.0f, 0.0f));
  auto at = [&](std::uint32_t i, std::uint32_t j) { return i * (n + 1) + j; };
  m.indices.reserve(6 * n * n);
  // Seen from +Y, +Z then +X is counter-clockwise (z × x = +y).
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = 0; j < n; ++j) addQuad(m, at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
  return m;
}

// Torus around the Y axis: `segments` steps of the major angle u around Y, `rings` steps of the minor angle
// v around the tube. segments·rings vertices, 2·segments·rings triangles. Assumes R > r.
Mesh makeTorus(float R, float r, int segments, int rings) {
  Mesh m;
  m.name = "torus";
  const float pi = glm::pi<float>();
  const auto seg = static_cast<std::uint32_t>(segments);
  const auto rg = static_cast<std::uint32_t>(rings);
  m.positions.reserve(seg * rg);
  m.normals.reserve(seg * rg);
  for (std::uint32_t i = 0; i < seg; ++i) {
    // u = 0 is +Z and grows toward +X, as the sphere's longitude.
    const float u = 2.0f * pi * static_cast<float>(i) / static_cast<float>(segments);
    const glm::vec3 radial{std::sin(u), 0.0f, std::cos(u)};
    for (std::uint32_t k = 0; k < rg; ++k) {
      // v = 0 is the outer equator and grows toward +Y.
      const float v = 2.0f * pi * static_cast<float>(k) / static_cast<float>(rings);
      const glm::vec3 n = glm::normalize(std::cos(v) * radial + glm::vec3(0.0f, std::sin(v), 0.0f));
      m.normals.push_back(n);
      m.positions.push_back(R * radial + r * n);
    }
  }
  auto at = [&](std::uint32_t i, std::uint32_t k) { return (i % seg) * rg + k % rg; };
  m.indices.reserve(6 * seg * rg);
  // Seen from outside, u grows to the right and v upward on the outer half, so (u,v), (u+1,v), (u+1,v+1),
  // (u,v+1) is counter-clockwise; the inner half is the same parametrisation seen from the hole.
  for (std::uint32_t i = 0; i < seg; ++i)
    for (std::uint32_t k = 0; k < rg; ++k) addQuad(m, at(i, k), at(i + 1, k), at(i + 1, k + 1), at(i, k + 1));
  return m;
}

}  // namespace phong
