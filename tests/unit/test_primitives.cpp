// Tests of the built-in primitives (src/geometry/primitives.cpp): counts as formulas of the parameters,
// analytic unit normals, counter-clockwise winding seen from outside, watertightness, no degenerates.
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "phong/mesh.h"

namespace {

using phong::Mesh;

constexpr float kEps = 1e-5f;

// Index of the first vertex with exactly the same position, for every vertex.
std::vector<std::uint32_t> weld(const Mesh& m) {
  std::map<std::tuple<float, float, float>, std::uint32_t> first;
  std::vector<std::uint32_t> rep(m.positions.size());
  for (std::uint32_t i = 0; i < m.positions.size(); ++i) {
    const auto& p = m.positions[i];
    rep[i] = first.try_emplace({p.x + 0.0f, p.y + 0.0f, p.z + 0.0f}, i).first->second;
  }
  return rep;
}

struct EdgeCounts {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> undirected, directed;
  std::size_t vertices = 0;  // distinct welded vertices used by triangles
};

EdgeCounts countEdges(const Mesh& m) {
  const auto rep = weld(m);
  EdgeCounts e;
  std::set<std::uint32_t> used;
  for (std::size_t t = 0; t < m.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = rep[m.indices[3 * t + k]], b = rep[m.indices[3 * t + (k + 1) % 3]];
      ++e.directed[{a, b}];
      ++e.undirected[{std::min(a, b), std::max(a, b)}];
      used.insert(a);
    }
  e.vertices = used.size();
  return e;
}

void expectWatertight(const Mesh& m, int eulerCharacteristic) {
  const EdgeCounts e = countEdges(m);
  for (const auto& [edge, n] : e.undirected) EXPECT_EQ(n, 2) << "edge " << edge.first << "-" << edge.second;
  // Consistent orientation: each directed edge once, so its twin runs the other way.
  for (const auto& [edge, n] : e.directed) EXPECT_EQ(n, 1) << "directed edge " << edge.first << "-" << edge.second;
  const long long chi = static_cast<long long>(e.vertices) - static_cast<long long>(e.undirected.size()) +
                        static_cast<long long>(m.triangleCount());
  EXPECT_EQ(chi, eulerCharacteristic);
}

// Index validity, no degenerate triangles, and each face normal on the same side as its vertex normals.
void expectWellFormed(const Mesh& m) {
  ASSERT_EQ(m.indices.size() % 3, 0u);
  ASSERT_TRUE(m.hasNormals());
  for (const auto& n : m.normals) EXPECT_NEAR(glm::length(n), 1.0f, kEps);
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const std::uint32_t a = m.indices[3 * t], b = m.indices[3 * t + 1], c = m.indices[3 * t + 2];
    ASSERT_LT(a, m.positions.size());
    ASSERT_LT(b, m.positions.size());
    ASSERT_LT(c, m.positions.size());
    EXPECT_TRUE(a != b && b != c && a != c) << "triangle " << t;
    const glm::vec3 f = glm::cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);
    ASSERT_GT(glm::length(f), 0.0f) << "zero-area triangle " << t;
    const glm::vec3 fn = glm::normalize(f);
    for (std::uint32_t v : {a, b, c}) EXPECT_GT(glm::dot(fn, m.normals[v]), 0.0f) << "clockwise triangle " << t;
  }
  Mesh copy = m;
  EXPECT_EQ(phong::dropDegenerateTriangles(copy), 0u);
}

TEST(Primitives, SphereCountsNormalsWinding) {
  for (auto [radius, segments, rings] : std::vector<std::tuple<float, int, int>>{
           {1.0f, 3, 2}, {2.5f, 16, 8}, {0.5f, 7, 5}, {1.0f, 64, 32}}) {
    SCOPED_TRACE(testing::Message() << "sphere " << radius << " " << segments << " " << rings);
    const Mesh m = phong::makeSphere(radius, segments, rings);
    EXPECT_EQ(m.positions.size(), static_cast<std::size_t>(2 + (rings - 1) * segments));
    EXPECT_EQ(m.triangleCount(), static_cast<std::size_t>(2 * segments * (rings - 1)));
    expectWellFormed(m);
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      EXPECT_NEAR(glm::length(m.positions[i]), radius, kEps * radius);
      const glm::vec3 analytic = m.positions[i] / radius;
      EXPECT_NEAR(glm::distance(m.normals[i], analytic), 0.0f, kEps);
    }
    // Poles on ±Y.
    float ymax = -1e9f, ymin = 1e9f;
    for (const auto& p : m.positions) ymax = std::max(ymax, p.y), ymin = std::min(ymin, p.y);
    EXPECT_FLOAT_EQ(ymax, radius);
    EXPECT_FLOAT_EQ(ymin, -radius);
    expectWatertight(m, 2);
  }
}

TEST(Primitives, CubeCountsNormalsWinding) {
  for (float size : {1.0f, 3.0f}) {
    SCOPED_TRACE(testing::Message() << "cube " << size);
    const Mesh m = phong::makeCube(size);
    EXPECT_EQ(m.positions.size(), 24u);
    EXPECT_EQ(m.triangleCount(), 12u);
    expectWellFormed(m);
    std::map<std::tuple<float, float, float>, int> perNormal;
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      const glm::vec3 n = m.normals[i], p = m.positions[i];
      // Analytic: a face normal is an axis, and the vertex lies on the face plane dot(p, n) = size/2.
      EXPECT_FLOAT_EQ(std::abs(n.x) + std::abs(n.y) + std::abs(n.z), 1.0f);
      EXPECT_FLOAT_EQ(glm::dot(p, n), 0.5f * size);
      for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(std::abs(p[k]), 0.5f * size);
      ++perNormal[{n.x, n.y, n.z}];
    }
    EXPECT_EQ(perNormal.size(), 6u);
    for (const auto& [n, count] : perNormal) EXPECT_EQ(count, 4);
    // Flat faces: the triangle's own normal equals its vertices' normals exactly in direction.
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
      const auto a = m.indices[3 * t], b = m.indices[3 * t + 1], c = m.indices[3 * t + 2];
      const glm::vec3 fn = glm::normalize(glm::cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]));
      EXPECT_NEAR(glm::distance(fn, m.normals[a]), 0.0f, kEps);
      EXPECT_EQ(m.normals[a], m.normals[b]);
      EXPECT_EQ(m.normals[a], m.normals[c]);
    }
    expectWatertight(m, 2);
  }
}

TEST(Primitives, PlaneCountsNormalsWinding) {
  for (auto [size, subdivisions] : std::vector<std::pair<float, int>>{{2.0f, 1}, {4.0f, 5}, {10.0f, 16}}) {
    SCOPED_TRACE(testing::Message() << "plane " << size << " " << subdivisions);
    const Mesh m = phong::makePlane(size, subdivisions);
    const auto s = static_cast<std::size_t>(subdivisions);
    EXPECT_EQ(m.positions.size(), (s + 1) * (s + 1));
    EXPECT_EQ(m.triangleCount(), 2 * s * s);
    expectWellFormed(m);
    glm::vec3 lo(1e9f), hi(-1e9f);
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      EXPECT_EQ(m.normals[i], glm::vec3(0, 1, 0));
      EXPECT_EQ(m.positions[i].y, 0.0f);
      lo = glm::min(lo, m.positions[i]);
      hi = glm::max(hi, m.positions[i]);
    }
    EXPECT_FLOAT_EQ(lo.x, -0.5f * size);
    EXPECT_FLOAT_EQ(lo.z, -0.5f * size);
    EXPECT_FLOAT_EQ(hi.x, 0.5f * size);
    EXPECT_FLOAT_EQ(hi.z, 0.5f * size);
    // Facing +Y: every triangle's cross product points up.
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
      const auto a = m.indices[3 * t], b = m.indices[3 * t + 1], c = m.indices[3 * t + 2];
      EXPECT_GT(glm::cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]).y, 0.0f);
    }
    // An open square: 4·s boundary edges, every other edge shared by two triangles, consistently oriented.
    const EdgeCounts e = countEdges(m);
    std::size_t boundary = 0;
    for (const auto& [edge, n] : e.undirected) {
      EXPECT_TRUE(n == 1 || n == 2);
      boundary += n == 1;
    }
    EXPECT_EQ(boundary, 4 * s);
    for (const auto& [edge, n] : e.directed) EXPECT_EQ(n, 1);
  }
}

TEST(Primitives, TorusCountsNormalsWinding) {
  for (auto [R, r, segments, rings] : std::vector<std::tuple<float, float, int, int>>{
           {1.0f, 0.25f, 3, 3}, {2.0f, 0.5f, 24, 12}, {1.0f, 0.4f, 7, 5}}) {
    SCOPED_TRACE(testing::Message() << "torus " << R << " " << r << " " << segments << " " << rings);
    const Mesh m = phong::makeTorus(R, r, segments, rings);
    EXPECT_EQ(m.positions.size(), static_cast<std::size_t>(segments * rings));
    EXPECT_EQ(m.triangleCount(), static_cast<std::size_t>(2 * segments * rings));
    expectWellFormed(m);
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      const glm::vec3 p = m.positions[i];
      // The nearest point of the core circle (radius R in XZ), and the analytic normal away from it.
      const glm::vec3 core = R * glm::normalize(glm::vec3(p.x, 0.0f, p.z));
      EXPECT_NEAR(glm::distance(p, core), r, kEps);
      EXPECT_NEAR(glm::distance(m.normals[i], glm::normalize(p - core)), 0.0f, 1e-4f);
    }
    expectWatertight(m, 0);
  }
}

}  // namespace
