// Tests of vertex-normal generation and degenerate-triangle removal (src/geometry/normals.cpp) on tiny
// hand-made meshes whose expected normals are worked out by hand in each test.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "phong/mesh.h"

namespace {

using phong::Mesh;
using phong::NormalWeighting;

constexpr float kEps = 1e-6f;
const NormalWeighting kAll[] = {NormalWeighting::Average, NormalWeighting::Area, NormalWeighting::Angle};

Mesh makeMesh(std::vector<glm::vec3> positions, std::vector<std::uint32_t> indices) {
  Mesh m;
  m.positions = std::move(positions);
  m.indices = std::move(indices);
  return m;
}

void expectNear(const glm::vec3& got, const glm::vec3& want, float eps = kEps) {
  EXPECT_NEAR(got.x, want.x, eps);
  EXPECT_NEAR(got.y, want.y, eps);
  EXPECT_NEAR(got.z, want.z, eps);
}

TEST(Normals, SingleTriangle) {
  const Mesh m = makeMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 1, 2});
  for (NormalWeighting w : kAll) {
    const auto n = phong::generateVertexNormals(m, w);
    ASSERT_EQ(n.size(), 3u);
    for (const auto& v : n) expectNear(v, {0, 0, 1});
  }
  // The opposite winding faces the other way.
  const Mesh flipped = makeMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 2, 1});
  for (const auto& v : phong::generateVertexNormals(flipped, NormalWeighting::Average)) expectNear(v, {0, 0, -1});
}

// Triangle A = (p0, p1, p2) lies in z = 0 with normal +Z and area 1; triangle B = (p1, p0, p3) lies in
// y = 0 with normal +Y and area 3. They share the edge p0-p1 along X and meet at 90°.
//   A: cross(p1-p0, p2-p0) = cross((2,0,0), (0,1,0)) = (0,0,2)
//   B: cross(p0-p1, p3-p1) = cross((-2,0,0), (-2,0,3)) = (0,6,0)
const std::vector<glm::vec3> kFold = {{0, 0, 0}, {2, 0, 0}, {0, 1, 0}, {0, 0, 3}};
const std::vector<std::uint32_t> kFoldIndices = {0, 1, 2, 1, 0, 3};

TEST(Normals, TwoTrianglesAtRightAngleAverage) {
  const auto n = phong::generateVertexNormals(makeMesh(kFold, kFoldIndices), NormalWeighting::Average);
  const float s = 1.0f / std::sqrt(2.0f);
  expectNear(n[0], {0, s, s});  // (0,0,1) + (0,1,0), normalised
  expectNear(n[1], {0, s, s});
  expectNear(n[2], {0, 0, 1});
  expectNear(n[3], {0, 1, 0});
}

TEST(Normals, TwoTrianglesAtRightAngleArea) {
  const auto n = phong::generateVertexNormals(makeMesh(kFold, kFoldIndices), NormalWeighting::Area);
  const float k = 1.0f / std::sqrt(10.0f);
  expectNear(n[0], {0, 3 * k, k});  // (0,0,2) + (0,6,0) = (0,6,2), normalised
  expectNear(n[1], {0, 3 * k, k});
  expectNear(n[2], {0, 0, 1});
  expectNear(n[3], {0, 1, 0});
}

TEST(Normals, TwoTrianglesAtRightAngleAngle) {
  const auto n = phong::generateVertexNormals(makeMesh(kFold, kFoldIndices), NormalWeighting::Angle);
  // At p0 both corners are 90°, so the result equals the plain average.
  const float s = 1.0f / std::sqrt(2.0f);
  expectNear(n[0], {0, s, s});
  // At p1: in A the corner between (-2,0,0) and (-2,1,0) is atan(1/2); in B between (-2,0,0) and
  // (-2,0,3) it is atan(3/2). Weighted sum: atan(1/2)·(0,0,1) + atan(3/2)·(0,1,0).
  const glm::vec3 want = glm::normalize(glm::vec3(0.0f, std::atan(1.5f), std::atan(0.5f)));
  expectNear(n[1], want);
}

// One vertex (the origin, three separate copies) with corner angles 90° (face normal +Z), 45° (+X) and
// 60° (+Y). Angle weighting gives normalise(π/4·x + π/3·y + π/2·z); Average gives (1,1,1)/√3.
TEST(Normals, AngleWeightingKnownCornerAngles) {
  const float c45 = std::sqrt(0.5f), s60 = std::sqrt(3.0f) / 2.0f;
  const Mesh m = makeMesh(
      {
          {0, 0, 0}, {1, 0, 0}, {0, 1, 0},      // z = 0, cross = +Z, 90° at the origin
          {0, 0, 0}, {0, 1, 0}, {0, c45, c45},  // x = 0, cross((0,1,0),(0,c,s)) = +X, 45°
          {0, 0, 0}, {0, 0, 1}, {s60, 0, 0.5f}, // y = 0, cross((0,0,1),(s,0,c)) = +Y, 60°
      },
      {0, 1, 2, 3, 4, 5, 6, 7, 8});
  const float pi = 3.14159265358979f;
  const glm::vec3 want = glm::normalize(glm::vec3(pi / 4, pi / 3, pi / 2));
  const auto angle = phong::generateVertexNormals(m, NormalWeighting::Angle);
  for (int v : {0, 3, 6}) expectNear(angle[v], want);
  const auto avg = phong::generateVertexNormals(m, NormalWeighting::Average);
  for (int v : {0, 3, 6}) expectNear(avg[v], glm::vec3(1.0f / std::sqrt(3.0f)));
  // (1,0,0) belongs to the +Z face only and (0,c,c) to the +X face only.
  expectNear(angle[1], {0, 0, 1});
  expectNear(angle[5], {1, 0, 0});
}

// The fold above with the shared edge split into two copies per corner (a UV seam in the file's layout);
// one copy of the origin is written as -0.0.
TEST(Normals, SeamCopiesGetTheSameNormal) {
  const Mesh m = makeMesh({{0, 0, 0}, {2, 0, 0}, {0, 1, 0}, {2, 0, 0}, {-0.0f, 0, -0.0f}, {0, 0, 3}},
                          {0, 1, 2, 3, 4, 5});
  const Mesh welded = makeMesh(kFold, kFoldIndices);
  for (NormalWeighting w : kAll) {
    const auto n = phong::generateVertexNormals(m, w);
    const auto ref = phong::generateVertexNormals(welded, w);
    EXPECT_EQ(n[0], n[4]);
    EXPECT_EQ(n[1], n[3]);
    expectNear(n[0], ref[0]);
    expectNear(n[1], ref[1]);
    expectNear(n[2], ref[2]);
    expectNear(n[5], ref[3]);
  }
}

TEST(Normals, CubeCornersAreDiagonal) {
  const Mesh cube = phong::makeCube(2.0f);
  for (NormalWeighting w : kAll) {
    const auto n = phong::generateVertexNormals(cube, w);
    ASSERT_EQ(n.size(), 24u);
    for (std::size_t i = 0; i < n.size(); ++i) {
      const glm::vec3 p = cube.positions[i];
      // Corner (±1,±1,±1): the normal is (±1,±1,±1)/√3 with the same signs.
      expectNear(n[i], p / std::sqrt(3.0f));
    }
  }
}

TEST(Normals, ZeroAreaFaceContributesNothing) {
  // The fold plus a degenerate triangle at p0 (p0, p1 and the midpoint of p0-p1 are collinear) and one
  // with a repeated index.
  std::vector<glm::vec3> pos = kFold;
  pos.push_back({1, 0, 0});
  std::vector<std::uint32_t> idx = kFoldIndices;
  idx.insert(idx.end(), {0, 4, 1, 0, 0, 2});
  for (NormalWeighting w : kAll) {
    const auto n = phong::generateVertexNormals(makeMesh(pos, idx), w);
    const auto ref = phong::generateVertexNormals(makeMesh(kFold, kFoldIndices), w);
    for (int v = 0; v < 4; ++v) expectNear(n[v], ref[v]);
    // The midpoint belongs only to the zero-area face: the fallback +Z.
    expectNear(n[4], {0, 0, 1});
  }
}

TEST(Normals, FallbackFirstFaceOrPlusZ) {
  // Two copies of one triangle with opposite windings cancel exactly: the first face's normal wins.
  // Vertex 3 is used by no face: +Z.
  const Mesh m = makeMesh({{0, 0, 0}, {0, 1, 0}, {0, 0, 1}, {5, 5, 5}}, {0, 1, 2, 0, 2, 1});
  for (NormalWeighting w : kAll) {
    const auto n = phong::generateVertexNormals(m, w);
    ASSERT_EQ(n.size(), 4u);
    for (int v = 0; v < 3; ++v) expectNear(n[v], {1, 0, 0});  // cross((0,1,0),(0,0,1)) = +X
    expectNear(n[3], {0, 0, 1});
  }
  EXPECT_TRUE(phong::generateVertexNormals(Mesh{}, NormalWeighting::Average).empty());
}

TEST(Normals, SmoothSphereMatchesAnalytic) {
  // makeSphere's vertices are already shared, so generated normals should approach position/radius.
  const Mesh s = phong::makeSphere(2.0f, 64, 32);
  for (NormalWeighting w : kAll) {
    const auto n = phong::generateVertexNormals(s, w);
    for (std::size_t i = 0; i < n.size(); ++i) {
      EXPECT_NEAR(glm::length(n[i]), 1.0f, 1e-5f);
      EXPECT_GT(glm::dot(n[i], s.positions[i] / 2.0f), 0.999f);
    }
  }
}

TEST(Normals, MillionTrianglesIsFast) {
  const Mesh s = phong::makeSphere(1.0f, 1000, 501);  // 2·1000·500 = 1,000,000 triangles
  ASSERT_EQ(s.triangleCount(), 1000000u);
  const auto t0 = std::chrono::steady_clock::now();
  const auto n = phong::generateVertexNormals(s, NormalWeighting::Angle);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "[ timing   ] generateVertexNormals(Angle), 1M triangles: " << ms << " ms\n";
  ASSERT_EQ(n.size(), s.positions.size());
  // Generous: only an accidentally quadratic weld would miss it, even in a debug build.
  EXPECT_LT(ms, 10000.0);
}

TEST(Normals, DropDegenerateTriangles) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  Mesh m = makeMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 0, 0}, {nan, 0, 0}, {0, inf, 0}},
                    {
                        0, 1, 2,   // kept
                        0, 0, 1,   // repeated index
                        0, 1, 4,   // zero area: p4 is on the line through p0 and p1
                        0, 1, 99,  // out of range
                        0, 5, 2,   // NaN position
                        1, 6, 2,   // infinite position
                        1, 3, 2,   // kept
                        2, 1, 2,   // repeated index (first and last)
                    });
  EXPECT_EQ(phong::dropDegenerateTriangles(m), 6u);
  EXPECT_EQ(m.indices, (std::vector<std::uint32_t>{0, 1, 2, 1, 3, 2}));
  EXPECT_EQ(m.positions.size(), 7u);  // only triangles go; vertices stay
  EXPECT_EQ(phong::dropDegenerateTriangles(m), 0u);
}

}  // namespace
