// Tests of the built-in primitives (src/geometry/primitives.cpp): counts as formulas of the parameters,
// analytic unit normals, counter-clockwise winding seen from outside, watertightness, no degenerates.
#include <algorithm>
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

// Texture coordinates are v down (phong/texture.h): a triangle counter-clockwise seen from outside has a
// clockwise (negative) signed area in (u, v), unless the image is mirrored there.
void expectUvsNotMirrored(const Mesh& m) {
  ASSERT_TRUE(m.hasUvs());
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const glm::vec2 a = m.uvs[m.indices[3 * t]], b = m.uvs[m.indices[3 * t + 1]], c = m.uvs[m.indices[3 * t + 2]];
    const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    EXPECT_LT(area, 0.0f) << "triangle " << t;
  }
}

// The same triangles in the same order, position by position, bit for bit.
void expectSameTriangles(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.indices.size(), b.indices.size());
  for (std::size_t c = 0; c < a.indices.size(); ++c) {
    ASSERT_EQ(a.positions[a.indices[c]], b.positions[b.indices[c]]) << "corner " << c;
    ASSERT_EQ(a.normals[a.indices[c]], b.normals[b.indices[c]]) << "corner " << c;
  }
}

// u and u' name the same turn (u' may be the seam's 1 where the angle gives 0).
void expectSameTurn(float u, float expected, float tolerance) {
  const float d = std::fabs(u - expected);
  EXPECT_TRUE(d < tolerance || std::fabs(d - 1.0f) < tolerance) << u << " vs " << expected;
}

TEST(Primitives, SphereCountsNormalsWinding) {
  for (auto [radius, segments, rings] : std::vector<std::tuple<float, int, int>>{
           {1.0f, 3, 2}, {2.5f, 16, 8}, {0.5f, 7, 5}, {1.0f, 64, 32}}) {
    SCOPED_TRACE(testing::Message() << "sphere " << radius << " " << segments << " " << rings);
    const Mesh m = phong::makeSphere(radius, segments, rings);
    EXPECT_TRUE(m.uvs.empty());  // only when asked: the layout without them is the one images were made with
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
    EXPECT_TRUE(m.uvs.empty());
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

// ---- texture coordinates, against the formulas of include/phong/mesh.h ------------------------------------

TEST(Primitives, PlaneUvsOnceAcross) {
  for (auto [size, subdivisions] : std::vector<std::pair<float, int>>{{2.0f, 1}, {4.0f, 5}, {10.0f, 16}}) {
    SCOPED_TRACE(testing::Message() << "plane " << size << " " << subdivisions);
    const Mesh m = phong::makePlane(size, subdivisions);
    ASSERT_TRUE(m.hasUvs());
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      EXPECT_NEAR(m.uvs[i].x, (m.positions[i].x + 0.5f * size) / size, kEps);
      EXPECT_NEAR(m.uvs[i].y, (m.positions[i].z + 0.5f * size) / size, kEps);
    }
    expectUvsNotMirrored(m);
  }
}

TEST(Primitives, CubeUvsWholeImageUprightOnEachFace) {
  const float size = 3.0f, h = 1.5f;
  const Mesh m = phong::makeCube(size);
  ASSERT_TRUE(m.hasUvs());
  const glm::vec3 Y(0, 1, 0);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const glm::vec3 n = m.normals[i], p = m.positions[i];
    // Seen from outside: sides with +Y up and right = up × n; the top with -Z up, the bottom with +Z up.
    glm::vec3 up = Y, right = glm::cross(Y, n);
    if (n.y != 0.0f) {
      up = glm::vec3(0, 0, -n.y);
      right = glm::vec3(1, 0, 0);
    }
    EXPECT_EQ(m.uvs[i].x, 0.5f * (1.0f + glm::dot(p, right) / h)) << i;
    EXPECT_EQ(m.uvs[i].y, 0.5f * (1.0f - glm::dot(p, up) / h)) << i;
  }
  // The whole image on each face: its four corners are the image's four corners.
  for (std::size_t f = 0; f < 6; ++f) {
    std::set<std::pair<float, float>> corners;
    for (std::size_t k = 0; k < 4; ++k) corners.insert({m.uvs[4 * f + k].x, m.uvs[4 * f + k].y});
    EXPECT_EQ(corners, (std::set<std::pair<float, float>>{{0, 0}, {0, 1}, {1, 0}, {1, 1}})) << "face " << f;
  }
  expectUvsNotMirrored(m);
}

TEST(Primitives, SphereUvsLongitudeLatitude) {
  for (auto [radius, segments, rings] : std::vector<std::tuple<float, int, int>>{
           {1.0f, 3, 2}, {2.5f, 16, 8}, {0.5f, 7, 5}, {1.0f, 64, 32}}) {
    SCOPED_TRACE(testing::Message() << "sphere " << radius << " " << segments << " " << rings);
    const Mesh m = phong::makeSphere(radius, segments, rings, true);
    EXPECT_EQ(m.positions.size(), static_cast<std::size_t>(2 * segments + (rings - 1) * (segments + 1)));
    expectWellFormed(m);
    expectWatertight(m, 2);  // welded by position: the seam's doubles and the pole vertices coincide
    expectSameTriangles(phong::makeSphere(radius, segments, rings), m);
    ASSERT_TRUE(m.hasUvs());
    const float pi = 3.14159265358979f;
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      const glm::vec3 p = m.positions[i] / radius;
      // v = colatitude / π from the north pole (+Y).
      EXPECT_NEAR(m.uvs[i].y, std::acos(std::clamp(p.y, -1.0f, 1.0f)) / pi, 1e-5f) << i;
      if (std::fabs(p.y) == 1.0f) continue;  // a pole's u is its segment's (below)
      // u = longitude / 2π, longitude 0 at +Z growing toward +X.
      float lon = std::atan2(p.x, p.z) / (2.0f * pi);
      if (lon < 0.0f) lon += 1.0f;
      expectSameTurn(m.uvs[i].x, lon, 1e-5f);
    }
    // No triangle spans the seam: each one's u range is one segment wide, and a pole vertex sits at the
    // middle of its triangle's u range.
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
      float lo = 2.0f, hi = -1.0f;
      for (int k = 0; k < 3; ++k) {
        lo = std::min(lo, m.uvs[m.indices[3 * t + k]].x);
        hi = std::max(hi, m.uvs[m.indices[3 * t + k]].x);
      }
      EXPECT_NEAR(hi - lo, 1.0f / static_cast<float>(segments), 1e-5f) << "triangle " << t;
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = m.indices[3 * t + k];
        if (std::fabs(m.positions[v].y) == radius) {
          EXPECT_NEAR(m.uvs[v].x, 0.5f * (lo + hi), 1e-6f) << t;
        }
      }
    }
    expectUvsNotMirrored(m);
  }
}

TEST(Primitives, TorusUvsAroundBothCircles) {
  for (auto [R, r, segments, rings] : std::vector<std::tuple<float, float, int, int>>{
           {1.0f, 0.25f, 3, 3}, {2.0f, 0.5f, 24, 12}, {1.0f, 0.4f, 7, 5}}) {
    SCOPED_TRACE(testing::Message() << "torus " << R << " " << r << " " << segments << " " << rings);
    const Mesh m = phong::makeTorus(R, r, segments, rings, true);
    EXPECT_EQ(m.positions.size(), static_cast<std::size_t>((segments + 1) * (rings + 1)));
    expectWellFormed(m);
    expectWatertight(m, 0);
    expectSameTriangles(phong::makeTorus(R, r, segments, rings), m);
    ASSERT_TRUE(m.hasUvs());
    const float pi = 3.14159265358979f;
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      const glm::vec3 p = m.positions[i];
      // u: the major angle from +Z toward +X; 1 - v: the minor angle from the outer equator toward +Y.
      float major = std::atan2(p.x, p.z) / (2.0f * pi);
      if (major < 0.0f) major += 1.0f;
      expectSameTurn(m.uvs[i].x, major, 1e-5f);
      const float out = std::sqrt(p.x * p.x + p.z * p.z) - R;
      float minor = std::atan2(p.y, out) / (2.0f * pi);
      if (minor < 0.0f) minor += 1.0f;
      expectSameTurn(1.0f - m.uvs[i].y, minor, 1e-4f);
    }
    expectUvsNotMirrored(m);
  }
}

}  // namespace
