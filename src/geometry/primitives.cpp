// The built-in primitives (include/phong/mesh.h): sphere, cube, plane and torus, each with exact analytic
// normals and counter-clockwise front faces seen from outside.
//
// Angles are laid out so that, seen from outside, the first parameter (longitude / major angle) grows to
// the right and the rows are ordered so that each quad (a, b, c, d) below is counter-clockwise. Without
// texture coordinates the sphere and the torus share vertices across their wrap-around seams, so they are
// watertight as built (and their layout is the one every image rendered before textures came from). With
// them (withUvs), the seam's vertices are doubled, u = 0 and u = 1 at the same position, and the sphere has
// one pole vertex per segment, at the middle of its u range: the positions and normals of the doubles are
// computed from the same wrapped angle, so they are bit-identical and the mesh is still closed once welded
// by position. Texture coordinates follow phong/texture.h: v points down the image, so every primitive's
// picture is upright seen from outside (sides with +Y up), not mirrored.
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
// triangles, so no triangle has two corners at a pole. withUvs: rows of segments+1 vertices (the last at
// u = 1 doubles the first) and `segments` vertices at each pole, 2·segments + (rings-1)·(segments+1) in
// all; the same triangles in the same order.
Mesh makeSphere(float radius, int segments, int rings, bool withUvs) {
  Mesh m;
  m.name = "sphere";
  const float pi = glm::pi<float>();
  const auto seg = static_cast<std::uint32_t>(segments);
  const auto rows = static_cast<std::uint32_t>(rings - 1);
  const std::uint32_t columns = withUvs ? seg + 1 : seg;  // per latitude row
  const std::uint32_t poleVertices = withUvs ? seg : 1;   // per pole
  const std::size_t vertices = 2 * poleVertices + rows * columns;
  m.positions.reserve(vertices);
  m.normals.reserve(vertices);
  if (withUvs) m.uvs.reserve(vertices);

  auto addVertex = [&](glm::vec3 n, float u, float v) {
    m.normals.push_back(n);
    m.positions.push_back(radius * n);
    if (withUvs) m.uvs.emplace_back(u, v);
  };
  auto fraction = [](std::uint32_t k, int n) { return static_cast<float>(k) / static_cast<float>(n); };
  for (std::uint32_t j = 0; j < poleVertices; ++j)
    addVertex({0.0f, 1.0f, 0.0f}, fraction(2 * j + 1, 2 * segments), 0.0f);
  for (std::uint32_t i = 1; i <= rows; ++i) {
    const float phi = pi * static_cast<float>(i) / static_cast<float>(rings);  // from +Y
    const float s = std::sin(phi), c = std::cos(phi);
    for (std::uint32_t j = 0; j < columns; ++j) {
      // Longitude 0 is +Z and grows toward +X: to the right seen from outside. The seam's double (j =
      // segments) takes longitude 0's angle, so its position is bit-identical.
      const float lambda = 2.0f * pi * static_cast<float>(j % seg) / static_cast<float>(segments);
      glm::vec3 n{s * std::sin(lambda), c, s * std::cos(lambda)};
      addVertex(glm::normalize(n), fraction(j, segments), fraction(i, rings));
    }
  }
  const auto south = static_cast<std::uint32_t>(m.positions.size());
  for (std::uint32_t j = 0; j < poleVertices; ++j)
    addVertex({0.0f, -1.0f, 0.0f}, fraction(2 * j + 1, 2 * segments), 1.0f);

  // Without uvs, column `segments` wraps to column 0; with them it is the seam's own vertex.
  auto ring = [&](std::uint32_t i, std::uint32_t j) { return poleVertices + (i - 1) * columns + j % columns; };
  auto pole = [&](std::uint32_t first, std::uint32_t j) { return first + (withUvs ? j : 0); };
  m.indices.reserve(6 * seg * rows);
  for (std::uint32_t j = 0; j < seg; ++j) addTriangle(m, pole(0, j), ring(1, j), ring(1, j + 1));
  for (std::uint32_t i = 1; i < rows; ++i)
    for (std::uint32_t j = 0; j < seg; ++j)
      addQuad(m, ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1));
  for (std::uint32_t j = 0; j < seg; ++j) addTriangle(m, ring(rows, j), pole(south, j), ring(rows, j + 1));
  return m;
}

// Axis-aligned cube of edge `size`: 4 vertices per face so each face has its own flat normal, and the
// whole image on each face (u to the right and v down as seen from outside: `right` and `up` below).
Mesh makeCube(float size) {
  Mesh m;
  m.name = "cube";
  const float h = 0.5f * size;
  // For each face: its normal n and two in-plane axes u, v with u × v = n, so the corners
  // -u-v, +u-v, +u+v, -u+v are counter-clockwise seen from outside.
  // The image's axes on each face, seen from outside: `up` is +Y on the four sides; the top face is seen
  // with -Z up and the bottom with +Z up (as if the cube were tipped toward the viewer, then away), and
  // right × up = n so that no face is mirrored.
  struct Face {
    glm::vec3 n, u, v, right, up;
  };
  const Face faces[6] = {
      {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}, {0, 1, 0}},
      {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}, {1, 0, 0}, {0, 0, -1}},
      {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}, {1, 0, 0}, {0, 0, 1}},
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 1, 0}},
      {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}},
  };
  m.positions.reserve(24);
  m.normals.reserve(24);
  m.uvs.reserve(24);
  m.indices.reserve(36);
  for (const Face& f : faces) {
    const auto base = static_cast<std::uint32_t>(m.positions.size());
    const float su[4] = {-1, 1, 1, -1}, sv[4] = {-1, -1, 1, 1};
    for (int k = 0; k < 4; ++k) {
      const glm::vec3 inFace = su[k] * f.u + sv[k] * f.v;  // each coordinate -1, 0 or 1
      m.positions.push_back(h * (f.n + inFace));
      m.normals.push_back(f.n);
      m.uvs.emplace_back(0.5f * (1.0f + glm::dot(inFace, f.right)), 0.5f * (1.0f - glm::dot(inFace, f.up)));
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
// (subdivisions+1)² vertices, 2·subdivisions² triangles. The image once across: u along +X, v along +Z
// (upright seen from above with -Z up, as the cube's top).
Mesh makePlane(float size, int subdivisions) {
  Mesh m;
  m.name = "plane";
  const auto n = static_cast<std::uint32_t>(subdivisions);
  const float h = 0.5f * size;
  m.positions.reserve((n + 1) * (n + 1));
  m.uvs.reserve((n + 1) * (n + 1));
  for (std::uint32_t i = 0; i <= n; ++i)
    for (std::uint32_t j = 0; j <= n; ++j) {
      // Computed from the fraction, not by accumulating steps, so the far edge lands exactly on +h.
      const float z = -h + size * static_cast<float>(i) / static_cast<float>(n);
      const float x = -h + size * static_cast<float>(j) / static_cast<float>(n);
      m.positions.push_back({x, 0.0f, z});
      m.uvs.emplace_back(static_cast<float>(j) / static_cast<float>(n), static_cast<float>(i) / static_cast<float>(n));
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
// v around the tube. segments·rings vertices, 2·segments·rings triangles. Assumes R > r. withUvs:
// (segments+1)·(rings+1) vertices (both seams doubled), texture u = major angle / 2π and texture
// v = 1 - minor angle / 2π (v down the image while the minor angle climbs the outside: upright there).
Mesh makeTorus(float R, float r, int segments, int rings, bool withUvs) {
  Mesh m;
  m.name = "torus";
  const float pi = glm::pi<float>();
  const auto seg = static_cast<std::uint32_t>(segments);
  const auto rg = static_cast<std::uint32_t>(rings);
  const std::uint32_t columns = withUvs ? seg + 1 : seg, rows = withUvs ? rg + 1 : rg;
  m.positions.reserve(columns * rows);
  m.normals.reserve(columns * rows);
  if (withUvs) m.uvs.reserve(columns * rows);
  for (std::uint32_t i = 0; i < columns; ++i) {
    // u = 0 is +Z and grows toward +X, as the sphere's longitude; a seam's double takes the wrapped angle.
    const float u = 2.0f * pi * static_cast<float>(i % seg) / static_cast<float>(segments);
    const glm::vec3 radial{std::sin(u), 0.0f, std::cos(u)};
    for (std::uint32_t k = 0; k < rows; ++k) {
      // v = 0 is the outer equator and grows toward +Y.
      const float v = 2.0f * pi * static_cast<float>(k % rg) / static_cast<float>(rings);
      const glm::vec3 n = glm::normalize(std::cos(v) * radial + glm::vec3(0.0f, std::sin(v), 0.0f));
      m.normals.push_back(n);
      m.positions.push_back(R * radial + r * n);
      if (withUvs)
        m.uvs.emplace_back(static_cast<float>(i) / static_cast<float>(segments),
                           1.0f - static_cast<float>(k) / static_cast<float>(rings));
    }
  }
  // Without uvs, index `segments` (`rings`) wraps to 0; with them it is the seam's own vertex.
  auto at = [&](std::uint32_t i, std::uint32_t k) { return (i % columns) * rows + k % rows; };
  m.indices.reserve(6 * seg * rg);
  // Seen from outside, u grows to the right and v upward on the outer half, so (u,v), (u+1,v), (u+1,v+1),
  // (u,v+1) is counter-clockwise; the inner half is the same parametrisation seen from the hole.
  for (std::uint32_t i = 0; i < seg; ++i)
    for (std::uint32_t k = 0; k < rg; ++k) addQuad(m, at(i, k), at(i + 1, k), at(i + 1, k + 1), at(i, k + 1));
  return m;
}

}  // namespace phong
