// tests/conformance/test_geometry_outputs.cpp — the geometry frames write beside their colours
// (phong/render.h, GeometryOutputs) against renderAovs, over the whole conformance matrix.
//
// Expected answer: the scanline frame's geometry is renderAovs' bit for bit on every pixel of every scene
// (the same walk, the same function). The tiled frame's, under every SIMD target this machine runs (each
// compiles the setup that keeps the pieces with its own instructions), is too wherever its depth test keeps the same
// triangle as the reference's; where it keeps another (expected-differences.md §10), the two triangles'
// window depths at the pixel centre lie within float rounding of each other — the only way the two depth
// tests can disagree — and the pixel shows the tiled frame's own triangle, as its colour image does.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "phong/aov.h"
#include "phong/render.h"
#include "phong/simd.h"
#include "scenes.h"

using namespace phong;

namespace {

struct Geometry {
  std::vector<float> viewDepth, windowDepth;
  std::vector<std::uint32_t> objectId, triangleId;
  std::vector<glm::vec3> normal;

  explicit Geometry(std::size_t n) : viewDepth(n), windowDepth(n), objectId(n), triangleId(n), normal(n) {}
  GeometryOutputs outputs() { return {viewDepth, objectId, triangleId, normal, windowDepth}; }
};

template <class T>
bool same(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

// The two depth tests compute z in float by different sums (the walk's edges and spans, the tiled frame's
// plane): a few units of 2^-24 of the terms' magnitudes (window z is in [0, 1]) apart.
constexpr float kDepthRounding = 8.0f / (1 << 24);

}  // namespace

TEST(GeometryOutputs, EqualRenderAovsOverTheConformanceMatrix) {
  int scenes = 0;
  std::size_t pixels = 0, otherTriangle = 0;
  for (const conformance::SceneCase& c : conformance::sceneCases()) {
    Scene scene;
    try {
      scene = c.build();
    } catch (const conformance::SceneUnavailable&) {
      continue;  // a mesh or texture file this machine lacks: the matrix reports it
    }
    SCOPED_TRACE(c.name);
    const AovBuffers reference = renderAovs(scene);
    const std::size_t n = reference.covered.size();
    std::vector<RenderOptions> renderers = {{Rasterizer::Scanline, 1, std::nullopt}};
    for (SimdTarget t : compiledSimdTargets())
      if (simdTargetSupported(t)) renderers.push_back({Rasterizer::Tiled, 2, t});
    for (const RenderOptions& options : renderers) {
      const Rasterizer rasterizer = options.rasterizer;
      SCOPED_TRACE(rasterizer == Rasterizer::Tiled ? simdTargetName(*options.simd) : "scanline");
      Geometry g(n);
      Renderer(scene, options).render(g.outputs());
      std::size_t differing = 0, others = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const bool equal = same(g.viewDepth[i], reference.viewDepth[i]) && same(g.windowDepth[i], reference.depth[i]) &&
                           same(g.normal[i], reference.normal[i]) && g.objectId[i] == reference.objectId[i] &&
                           g.triangleId[i] == reference.triangleId[i];
        if (equal) continue;
        ++differing;
        const bool anotherTriangle = g.objectId[i] != reference.objectId[i] || g.triangleId[i] != reference.triangleId[i];
        if (rasterizer == Rasterizer::Tiled && anotherTriangle && g.objectId[i] != kNoId && reference.objectId[i] != kNoId &&
            std::abs(g.windowDepth[i] - reference.depth[i]) <= kDepthRounding) {
          ++others;
          std::printf("  %s: pixel (%zu, %zu) shows object %u triangle %u at z %.9g, the reference object %u triangle %u at z %.9g\n",
                      c.name.c_str(), i % scene.image.width, i / scene.image.width, g.objectId[i], g.triangleId[i],
                      g.windowDepth[i], reference.objectId[i], reference.triangleId[i], reference.depth[i]);
          continue;
        }
        if (differing - others <= 3)
          ADD_FAILURE() << (rasterizer == Rasterizer::Tiled ? "tiled" : "scanline") << " pixel (" << i % scene.image.width
                        << ", " << i / scene.image.width << "): object " << g.objectId[i] << " triangle " << g.triangleId[i]
                        << " z " << g.windowDepth[i] << " view depth " << g.viewDepth[i] << ", renderAovs' object "
                        << reference.objectId[i] << " triangle " << reference.triangleId[i] << " z " << reference.depth[i]
                        << " view depth " << reference.viewDepth[i];
      }
      EXPECT_EQ(differing, others) << (rasterizer == Rasterizer::Tiled ? "tiled" : "scanline");
      otherTriangle += others;
    }
    pixels += n;
    ++scenes;
  }
  std::printf("%d scenes, %zu pixels each renderer: the tiled frames keep another triangle than the reference at %zu\n",
              scenes, pixels, otherTriangle);
  EXPECT_GT(scenes, 150);
}
