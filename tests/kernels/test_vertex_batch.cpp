// The SIMD vertex stage (pipeline/vertex_batch.h) against the scalar reference, bit for bit, compiled and run
// once per SIMD target (tests/kernels/CMakeLists.txt).
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "phong/scene.h"
#include "pipeline/clip.h"
#include "pipeline/vertex_batch.h"
#include "pipeline/vertex_stage.h"
#include "pipeline/viewport.h"

using namespace phong;
using namespace phong::pipeline;

namespace {

// The same bits, or both NaN (which NaN a fused operation passes on is the compiler's choice).
bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b)); }

// transformAndProject against the reference vertex by vertex, bit for bit: every output float, the inside
// flag, and the projected position where inside.
void expectBatchMatchesReference(const VertexTransform& t, const std::vector<glm::vec3>& P,
                                 const std::vector<glm::vec3>& N, int width, int height) {
  const float g = guardBandFor(width, height);
  const std::size_t n = P.size();
  std::vector<ClipVertex> out(n);
  std::vector<ScreenPosition> screen(n, ScreenPosition{-7, -7, -7.0f, -7.0f});
  std::vector<std::uint8_t> inside(n, 9);
  transformAndProject(t, P, N, width, height, g, out, screen, inside);
  std::size_t insideCount = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const ClipVertex r = transformVertex(t, P[i], N[i]);
    const float* a = &out[i].pClip.x;
    const float* b = &r.pClip.x;
    for (int k = 0; k < 13; ++k)  // pClip, pWorld, nWorld, color
      ASSERT_TRUE(sameBits(a[k], b[k])) << "vertex " << i << " float " << k << ": " << a[k] << " vs " << b[k];
    const bool in = insideClipVolume(r.pClip, g);
    ASSERT_EQ(inside[i], in ? 1 : 0) << "vertex " << i;
    if (!in) {
      EXPECT_EQ(screen[i].X, kNotProjected.X);
      EXPECT_EQ(screen[i].Y, kNotProjected.Y);
      continue;
    }
    ++insideCount;
    const ScreenPosition s = project(r.pClip, width, height);
    ASSERT_EQ(screen[i].X, s.X) << "vertex " << i;
    ASSERT_EQ(screen[i].Y, s.Y) << "vertex " << i;
    ASSERT_TRUE(sameBits(screen[i].z, s.z)) << "vertex " << i;
    ASSERT_TRUE(sameBits(screen[i].invW, s.invW)) << "vertex " << i;
  }
  if (n < 17) return;  // too few to ask for both kinds
  EXPECT_GT(insideCount, 0u);
  EXPECT_LT(insideCount, n) << "the inputs should also reach outside the view volume";
}

}  // namespace

// The tiled renderer's vertex stage (16 at a time) computes the reference's bits: random vertices in and
// far outside the view, a perspective and an orthographic camera, ranges that end in a partial batch.
TEST(VertexBatch, MatchesTheReferenceBitForBit) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::uniform_real_distribution<float> scale(-6.0f, 3.0f);
  Transform tr;
  tr.translate = {0.25f, -0.5f, 1.0f};
  tr.rotateDegrees = {15.0f, -35.0f, 5.0f};
  tr.scale = {2.0f, 0.75f, 1.25f};
  const glm::mat4 view = glm::lookAt(glm::vec3(0.3f, 0.8f, 6.0f), glm::vec3(0), glm::vec3(0, 1, 0));
  const glm::mat4 cameras[2] = {glm::perspective(glm::radians(60.0f), 16.0f / 9.0f, 0.1f, 20.0f) * view,
                                glm::ortho(-3.0f, 3.0f, -2.0f, 2.0f, 0.5f, 12.0f) * view};
  for (const glm::mat4& C : cameras) {
    for (std::size_t n : {std::size_t{1}, std::size_t{16}, std::size_t{4099}}) {
      std::vector<glm::vec3> P(n), N(n);
      for (std::size_t i = 0; i < n; ++i) {
        const float s = std::exp2(scale(rng));  // positions from 1/64 to 8 times the view's size
        P[i] = glm::vec3(u(rng), u(rng), u(rng)) * s * 4.0f;
        N[i] = glm::vec3(u(rng), u(rng), u(rng));
      }
      SCOPED_TRACE(n);
      expectBatchMatchesReference(makeVertexTransform(tr.worldFromObject(), C), P, N, 1920, 1080);
      expectBatchMatchesReference(makeVertexTransform(tr.worldFromObject(), C), P, N, 333, 4000);
    }
  }
}

// Extreme inputs: zero and non-finite normals, non-finite and huge positions, a vertex at the eye (w = 0),
// on the near plane, on the guard band: the batch still agrees with the reference everywhere.
TEST(VertexBatch, MatchesTheReferenceOnExtremeInputs) {
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  const glm::vec3 eye(0.0f, 0.0f, 5.0f);
  const glm::mat4 C = glm::perspective(glm::radians(60.0f), 1.0f, 0.5f, 20.0f) *
                      glm::lookAt(eye, glm::vec3(0), glm::vec3(0, 1, 0));
  const float g = guardBandFor(640, 480);
  std::vector<glm::vec3> P = {eye, {0, 0, 4.5f}, {0, 0, 4.5000005f}, {0, 0, -15.0f}, {inf, 0, 0}, {nan, 1, 1},
                              {1e30f, 1e30f, 0}, {-1e30f, 2, 3}, {0, 0, 0}, {1e-30f, -1e-30f, 1e-38f},
                              {g * 5.0f, 0, 0}, {g * 5.0f * 1.0000001f, 0, 0}, {-g * 5.0f, g * 5.0f, 0},
                              {0.5f, 0.5f, 0.5f}, {3, -2, 1}, {0, 0, 4.9999f}, {0, 0, 5.0001f}};
  std::vector<glm::vec3> N = {{0, 0, 0}, {nan, 0, 0}, {inf, 0, 0}, {1e-30f, 0, 0}, {1e30f, 1e30f, 1e30f},
                              {0, 1, 0}, {1, 1, 1}, {-1, 0, 0}, {0, 0, 0}, {0.3f, 0.4f, 0.5f}, {1, 0, 0},
                              {0, 0, 1}, {0, 1, 0}, {1, 2, 3}, {-inf, 0, 0}, {0, 0, -1}, {2, 0, 0}};
  while (P.size() < 40) {  // a second batch and a partial one, with the same values shuffled
    P.push_back(P[(P.size() * 7) % 17]);
    N.push_back(N[(N.size() * 5) % 17]);
  }
  expectBatchMatchesReference(makeVertexTransform(glm::mat4(1.0f), C), P, N, 640, 480);
}

// Vertices on the guard band's planes and one ulp to either side, for many w (for most of them g·w is not
// a float): the inside test's fused multiply-adds decide them, in the batch as in the reference.
TEST(VertexBatch, MatchesTheReferenceOnTheGuardBand) {
  const int width = 640, height = 480;
  const float g = guardBandFor(width, height);
  glm::mat4 C(1.0f);  // clip (x, y, 0, w) = world (x, y, ·, z)
  C[2][2] = 0.0f;
  C[2][3] = 1.0f;
  C[3][3] = 0.0f;
  std::vector<glm::vec3> P;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> wDist(0.05f, 3.0f);
  for (int i = 0; i < 200; ++i) {
    const float w = wDist(rng), edge = g * w;  // the rounded g·w
    for (float x : {edge, std::nextafter(edge, 0.0f), std::nextafter(edge, 1e30f)})
      for (float sign : {1.0f, -1.0f}) {
        P.push_back({sign * x, 0.0f, w});
        P.push_back({0.0f, sign * x, w});
      }
  }
  const std::vector<glm::vec3> N(P.size(), glm::vec3(0.0f, 0.0f, 1.0f));
  expectBatchMatchesReference(makeVertexTransform(glm::mat4(1.0f), C), P, N, width, height);
}
