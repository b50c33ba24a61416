// The tiled renderer's kernels against their references, compiled and run once per SIMD target
// (tests/kernels/CMakeLists.txt): coverage against edge functions, the attribute planes, the whole-rectangle
// tests, the triangles the cull pass drops, the fast pow, 1/x and 1/sqrt, and the SIMD reflection model
// (every light loop) against double precision.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <span>
#include <utility>

#include <gtest/gtest.h>

#include "phong/render.h"
#include "phong/mesh.h"
#include "phong/scene_io.h"
#include "lighting/lighting.h"
#include "raster/tiled/tile_raster.h"
#include "render/tiled/attribute_planes.h"
#include "render/tiled/simd_float.h"
#include "render/tiled/batch_lighting.h"
#include "render/tiled/pixel_packing.h"
#include "render/tiled/texture_lanes.h"
#include "render/tiled/triangle_cull.h"
#include "render/prepared_scene.h"

using namespace phong;
using phong::pipeline::ScreenVertex;

namespace {

ScreenVertex fixedAt(std::int64_t X, std::int64_t Y) {
  ScreenVertex v{};
  v.X = X;
  v.Y = Y;
  v.x = static_cast<float>(X / 256.0);
  v.y = static_cast<float>(Y / 256.0);
  v.z = 0.5f;
  v.invW = 1.0f;
  return v;
}

// The edge-function reference of tests/unit/test_scanline.cpp, written again independently.
bool covers(ScreenVertex a, ScreenVertex b, ScreenVertex c, int x, int y) {
  std::int64_t area = (b.X - a.X) * (c.Y - a.Y) - (c.X - a.X) * (b.Y - a.Y);
  if (area == 0) return false;
  if (area < 0) std::swap(b, c);
  const ScreenVertex* v[3] = {&a, &b, &c};
  const std::int64_t px = x * 256 + 128, py = y * 256 + 128;
  for (int e = 0; e < 3; ++e) {
    const ScreenVertex& p = *v[e];
    const ScreenVertex& q = *v[(e + 1) % 3];
    const std::int64_t dX = q.X - p.X, dY = q.Y - p.Y;
    const std::int64_t E = dX * (py - p.Y) - dY * (px - p.X);
    if (!(E > 0 || (E == 0 && ((dY == 0 && dX > 0) || dY < 0)))) return false;
  }
  return true;
}

// The model's sum on SIMD lanes with the given facts, and in double: each compiled once, out of line (inlined
// into every instantiation of the test's check, the sanitizer builds took many minutes to compile them).
template <class Facts>
[[gnu::noinline]] lighting::Vec3<simd::Float> simdTotal(std::span<const lighting::LightSource> lights,
                                                       const lighting::SurfaceMaterial& m, const glm::vec3& Ga,
                                                       const lighting::Vec3<simd::Float>& P,
                                                       const lighting::Vec3<simd::Float>& N,
                                                       const lighting::Vec3<simd::Float>& E) {
  return lighting::evaluate<simd::Float, Facts>(lights, m, Ga, P, N, E).total();
}
// Every model's general loop through the run-time dispatch, in one out-of-line function.
[[gnu::noinline]] lighting::Vec3<simd::Float> simdTotal(LightingModel model, std::span<const lighting::LightSource> lights,
                                                       const lighting::SurfaceMaterial& m, const glm::vec3& Ga,
                                                       const lighting::Vec3<simd::Float>& P,
                                                       const lighting::Vec3<simd::Float>& N,
                                                       const lighting::Vec3<simd::Float>& E) {
  return lighting::evaluate<simd::Float>(model, lights, m, Ga, P, N, E).total();
}
[[gnu::noinline]] lighting::Vec3<double> doubleTotal(LightingModel model, std::span<const lighting::LightSource> lights,
                                                     const lighting::SurfaceMaterial& m, const glm::vec3& Ga,
                                                     const glm::vec3& p, const glm::vec3& n, const glm::vec3& e) {
  using V = lighting::Vec3<double>;
  return lighting::evaluate<double>(model, lights, m, Ga, V(p.x, p.y, p.z), V(n.x, n.y, n.z), V(e.x, e.y, e.z)).total();
}

}  // namespace

// Coverage: every tile of a 150×90 image, triangles with vertices on pixel centres, corners or anywhere.
TEST(Tiled, CoverageMatchesEdgeFunctions) {
  std::mt19937 rng(99);
  const int w = 150, h = 90;
  for (int i = 0; i < 1500; ++i) {
    auto coord = [&](int extent) -> std::int64_t {
      if (i % 2 == 0) return std::uniform_int_distribution<int>(-4, 2 * extent + 4)(rng) * 128;
      return std::uniform_int_distribution<std::int64_t>(-2000, extent * 256 + 2000)(rng);
    };
    const ScreenVertex a = fixedAt(coord(w), coord(h)), b = fixedAt(coord(w), coord(h)), c = fixedAt(coord(w), coord(h));
    raster::tiled::RasterTriangle t;
    std::vector<int> count(w * h, 0);
    if (raster::tiled::setupRasterTriangle(a, b, c, w, h, t)) {
      for (int ty = 0; ty < h; ty += raster::tiled::kTileSize)
        for (int tx = 0; tx < w; tx += raster::tiled::kTileSize) {
          raster::tiled::TileBuffers tile;
          tile.clear();
          raster::tiled::rasterizeInTile(t, 7, tx, ty, tile);
          for (int y = ty; y < std::min(h, ty + 64); ++y)
            for (int x = tx; x < std::min(w, tx + 64); ++x) count[y * w + x] += tile.id[(y - ty) * 64 + (x - tx)] == 7;
        }
    }
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        ASSERT_EQ(count[y * w + x], covers(a, b, c, x, y) ? 1 : 0)
            << "pixel " << x << "," << y << " triangle (" << a.X << "," << a.Y << ") (" << b.X << "," << b.Y << ") ("
            << c.X << "," << c.Y << ")";
  }
}

// The shading record's attribute planes and the raster record's depth plane, all at once (AVX-512) against
// one at a time and against the raster setup's own depth plane: random triangles
// from tiny to larger than the image, random positions, normals, colours and depths, both sets of planes,
// with and without perspective, either sign of the normal. Both compute in double and round to float: equal
// up to the last bit of a rounding tie (or an FMA the compiler chose in one of them).
TEST(Tiled, AttributePlanesMatchTheReference) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int compared = 0;
  for (int i = 0; i < 4000; ++i) {
    const double size = std::pow(10.0, std::uniform_real_distribution<double>(-0.5, 3.5)(rng));
    const double cx = 960 + 900 * u(rng), cy = 540 + 500 * u(rng);
    ScreenVertex v[3];
    for (ScreenVertex& x : v) {
      x = fixedAt(static_cast<std::int64_t>((cx + size * u(rng)) * 256), static_cast<std::int64_t>((cy + size * u(rng)) * 256));
      x.invW = std::pow(10.0f, 2.0f * u(rng));
      x.v.pWorld = glm::vec3(u(rng), u(rng), u(rng)) * 100.0f;
      x.v.nWorld = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0, 0, 1e-3f));
      x.v.color = glm::vec3(u(rng), u(rng), u(rng)) * 0.5f + 0.5f;
      x.v.secondary = glm::vec3(u(rng), u(rng), u(rng)) * 0.5f + 0.5f;
      x.v.uv = glm::vec2(u(rng), u(rng)) * 4.0f;
      x.z = 0.5f + 0.5f * u(rng);
    }
    if (pipeline::signedArea2(v[0], v[1], v[2]) == 0) continue;
    auto compare = [&]<const render::AttributeSet& Set>() {
      const int floats = 3 * Set.components();
      const float sign = i % 2 ? -1.0f : 1.0f;
      const bool perspective = i % 3 != 0;
      constexpr int kDepth = 30;  // after the largest set's planes (9 components: 27 floats) and a margin
      float fast[kDepth + 3], reference[kDepth + 3];
      std::fill(fast, fast + kDepth + 3, -7.0f);
      render::planes<Set>(v[0], v[1], v[2], sign, perspective, fast, &fast[kDepth]);
      render::planesReference(Set, v[0], v[1], v[2], sign, perspective, reference, &reference[kDepth]);
      // The depth plane as the raster record's own setup computes it.
      raster::tiled::RasterTriangle t;
      raster::tiled::setDepthPlane(v[0], v[1], v[2], t);
      const float raster[3] = {t.z, t.dzdx, t.dzdy};
      for (int j = 0; j < 3; ++j) {
        const double a = fast[kDepth + j], b = raster[j], c = reference[kDepth + j];
        ASSERT_LE(std::abs(a - b), 2e-7 * std::max(std::abs(a), std::abs(b)) + 1e-30) << "depth " << j << " triangle " << i;
        ASSERT_LE(std::abs(c - b), 2e-7 * std::max(std::abs(c), std::abs(b)) + 1e-30) << "depth " << j << " triangle " << i;
      }
#if defined(__AVX2__) && !defined(__AVX512F__)
      // AVX2's planes are the reference's bits (the avx2 target's images must not depend on which ran).
      for (int j = 0; j < floats; ++j)
        ASSERT_EQ(fast[j], reference[j]) << "triangle " << i << " set of " << Set.components() << " float " << j;
      for (int j = kDepth; j < kDepth + 3; ++j) ASSERT_EQ(fast[j], reference[j]) << "depth " << j - kDepth << " triangle " << i;
#endif
      for (int j = 0; j < floats; ++j) {
        const double a = fast[j], b = reference[j];
        ASSERT_LE(std::abs(a - b), 2e-7 * std::max(std::abs(a), std::abs(b)) + 1e-30)
            << "triangle " << i << " set of " << Set.components() << " components, float " << j << ": " << a << " vs " << b;
      }
      if (floats < kDepth) {
        ASSERT_EQ(fast[floats], -7.0f) << "wrote past its planes: " << Set.components() << " components, triangle " << i;
      }
      ++compared;
    };
    compare.template operator()<render::kPhongAttributes>();
    if (HasFatalFailure()) return;
    compare.template operator()<render::kColorAttributes>();
    if (HasFatalFailure()) return;
    compare.template operator()<render::kPhongTexturedAttributes>();
    if (HasFatalFailure()) return;
    compare.template operator()<render::kColorTexturedAttributes>();
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(compared, 14000);
}

// The whole-rectangle decisions (a tile the binning leaves out, a tile shown by one triangle without
// rasterizing it) against the rasterizer and the independent edge-function reference: random triangles,
// mostly larger than a tile, with depths around the far plane, and random rectangles inside a tile.
TEST(Tiled, WholeRectangleTestsAgreeWithTheRasterizer) {
  std::mt19937 rng(5);
  const int w = 200, h = 140;
  int covering = 0, missing = 0, coveredButTooFar = 0;
  for (int i = 0; i < 3000; ++i) {
    auto coord = [&](int extent) -> std::int64_t {
      if (i % 3 == 0) return std::uniform_int_distribution<int>(-8, 2 * extent + 8)(rng) * 128;  // centres, edges
      return std::uniform_int_distribution<std::int64_t>(-extent * 256, 2 * extent * 256)(rng);
    };
    ScreenVertex v[3];
    for (ScreenVertex& x : v) x = fixedAt(coord(w), coord(h));
    // Every third triangle a right triangle whose legs run along a row and a column of pixel centres, and
    // rectangles with a side on one of them: centres exactly on an edge, where the top-left rule decides.
    const int legX = std::uniform_int_distribution<int>(0, w - 1)(rng), legY = std::uniform_int_distribution<int>(0, h - 1)(rng);
    if (i % 3 == 1) {
      const int lx = (i & 4 ? 1 : -1) * std::uniform_int_distribution<int>(40, 300)(rng);
      const int ly = (i & 8 ? 1 : -1) * std::uniform_int_distribution<int>(40, 300)(rng);
      v[0] = fixedAt(256 * legX + 128, 256 * legY + 128);
      v[1] = fixedAt(256 * (legX + lx) + 128, 256 * legY + 128);
      v[2] = fixedAt(256 * legX + 128, 256 * (legY + ly) + 128);
    }
    for (ScreenVertex& x : v) x.z = std::uniform_real_distribution<float>(0.9f, i % 2 ? 1.0f : 1.1f)(rng);
    raster::tiled::RasterTriangle t;
    if (!raster::tiled::setupRasterTriangle(v[0], v[1], v[2], w, h, t)) continue;
    for (int r = 0; r < 4; ++r) {
      int tx = std::uniform_int_distribution<int>(0, (w - 1) / 64)(rng) * 64;
      int ty = std::uniform_int_distribution<int>(0, (h - 1) / 64)(rng) * 64;
      if (i % 3 == 1 && r > 0) tx = legX / 64 * 64, ty = legY / 64 * 64;
      const int tw = std::min(64, w - tx), th = std::min(64, h - ty);
      int x0 = tx + std::uniform_int_distribution<int>(0, tw - 1)(rng), y0 = ty + std::uniform_int_distribution<int>(0, th - 1)(rng);
      int x1 = tx + std::uniform_int_distribution<int>(0, tw - 1)(rng), y1 = ty + std::uniform_int_distribution<int>(0, th - 1)(rng);
      if (r == 0) x0 = tx, y0 = ty, x1 = tx + tw - 1, y1 = ty + th - 1;  // the whole tile, as the renderer asks
      if (i % 3 == 1 && r == 1) y0 = legY;  // a side on the horizontal leg
      if (i % 3 == 1 && r == 2) x0 = legX;  // on the vertical one
      if (i % 3 == 1 && r == 3) x0 = legX, y0 = legY;
      if (x0 > x1) std::swap(x0, x1);
      if (y0 > y1) std::swap(y0, y1);
      raster::tiled::TileBuffers tile;
      tile.clear();
      raster::tiled::rasterizeInTile(t, 7, tx, ty, tile);
      bool allWritten = true, noneCovered = true, allCovered = true;
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          allWritten = allWritten && tile.id[(y - ty) * 64 + (x - tx)] == 7;
          const bool c = covers(v[0], v[1], v[2], x, y);
          noneCovered = noneCovered && !c;
          allCovered = allCovered && c;
        }
      const bool claimsAll = raster::tiled::coversRectangle(t, x0, y0, x1, y1);
      const bool claimsNone = raster::tiled::missesRectangle(t, x0, y0, x1, y1);
      ASSERT_TRUE(!claimsAll || allWritten) << "triangle " << i << " rectangle " << x0 << "," << y0 << "-" << x1 << "," << y1;
      ASSERT_TRUE(!claimsNone || noneCovered) << "triangle " << i << " rectangle " << x0 << "," << y0 << "-" << x1 << "," << y1;
      // The edge part is exact: all four corner centres inside is all centres inside.
      if (x0 >= t.minX && x1 <= t.maxX && y0 >= t.minY && y1 <= t.maxY) {
        ASSERT_EQ(raster::tiled::EdgeRanges(t, x0, y0, x1, y1).coversAll(), allCovered) << "triangle " << i;
      }
      covering += claimsAll;
      missing += claimsNone && !(x1 < t.minX || x0 > t.maxX || y1 < t.minY || y0 > t.maxY);
      coveredButTooFar += allCovered && !claimsAll;
    }
  }
  // Every decision was taken often enough to mean something.
  EXPECT_GT(covering, 300);
  EXPECT_GT(missing, 300);
  EXPECT_GT(coveredButTooFar, 100);

  // The depth margin at the scale of float rounding: huge triangles around a tile (their reference vertex up
  // to 10^5 pixels away, so the depth's terms are large and cancel), their depth plane grazing the far plane
  // inside the tile: its largest value 1 + δ, δ of either sign from 2^-12 down to 2^-28 of the terms'
  // magnitude. The rasterizer, not the construction, says which pixels pass.
  int claimed = 0, nearMiss = 0;
  for (int i = 0; i < 6000; ++i) {
    const double pi = 3.14159265358979;
    const double angle = std::uniform_real_distribution<double>(0, 2 * pi)(rng);
    const double radius = std::pow(10.0, std::uniform_real_distribution<double>(2.2, 5.0)(rng));
    const double gx = std::pow(10.0, std::uniform_real_distribution<double>(-8, -3)(rng)) * (i & 1 ? 1 : -1);
    const double gy = std::pow(10.0, std::uniform_real_distribution<double>(-8, -3)(rng)) * (i & 2 ? 1 : -1);
    const double cx = 96, cy = 96;  // the tile (64, 64)–(127, 127); its extreme centres ±31.5 away
    const double magnitude = 1 + (std::abs(gx) + std::abs(gy)) * radius;
    const double delta = (i & 4 ? 1 : -1) * magnitude * std::pow(2.0, -std::uniform_real_distribution<double>(12, 28)(rng));
    const double zCentre = 1 + delta - (std::abs(gx) + std::abs(gy)) * 31.5;
    ScreenVertex v[3];
    for (int k = 0; k < 3; ++k) {
      const double x = cx + radius * std::cos(angle + 2 * pi * k / 3), y = cy + radius * std::sin(angle + 2 * pi * k / 3);
      v[k] = fixedAt(static_cast<std::int64_t>(std::llround(x * 256)), static_cast<std::int64_t>(std::llround(y * 256)));
      v[k].z = static_cast<float>(zCentre + gx * (x - cx) + gy * (y - cy));
    }
    raster::tiled::RasterTriangle t;
    if (!raster::tiled::setupRasterTriangle(v[0], v[1], v[2], 256, 256, t)) continue;
    raster::tiled::TileBuffers tile;
    tile.clear();
    raster::tiled::rasterizeInTile(t, 7, 64, 64, tile);
    bool allWritten = true;
    for (int p = 0; p < 64 * 64; ++p) allWritten = allWritten && tile.id[p] == 7;
    const bool claims = raster::tiled::coversRectangle(t, 64, 64, 127, 127);
    ASSERT_TRUE(!claims || allWritten) << "grazing triangle " << i;
    claimed += claims;
    nearMiss += !allWritten && raster::tiled::EdgeRanges(t, 64, 64, 127, 127).coversAll();
  }
  EXPECT_GT(claimed, 1000);
  EXPECT_GT(nearMiss, 1000);  // covered, but some pixel at or beyond the far plane
}

// pow(x, y) = exp2(y·log2 x) over the whole range the model uses: x in [0,1] (R·E, N·H, the spot cosine),
// y in [0,128] (shininess, spot exponent), against std::pow in double. The error allowed, 2e-5 absolute,
// is 1/200 of an 8-bit step.
TEST(Tiled, FastPowIsAccurate) {
  double worst = 0;
  for (int yi = 0; yi <= 256; ++yi) {
    const float y = yi * 0.5f;
    for (int xi = 0; xi < 4096; xi += simd::Float::kLanes) {
      const simd::Float x = simd::Float::generate([&](int l) { return std::min(1.0f, (xi + l) / 4095.0f); });
      const simd::Float r = simd::pow(x, y);
      for (int l = 0; l < simd::Float::kLanes; ++l) {
        const double expected = std::pow(static_cast<double>(x[l]), static_cast<double>(y));
        worst = std::max(worst, std::abs(r[l] - expected));
      }
    }
  }
  EXPECT_LT(worst, 2e-5);
  // The corner cases OpenGL defines: 0^0 = 1 (shininess 0), 0^y = 0, 1^y = 1.
  EXPECT_EQ(simd::pow(simd::Float(0.0f), 0.0f)[0], 1.0f);
  EXPECT_EQ(simd::pow(simd::Float(0.0f), 5.0f)[0], 0.0f);
  EXPECT_NEAR(simd::pow(simd::Float(1.0f), 128.0f)[0], 1.0f, 1e-6);
}

// No power is a denormal float (their products cost a microcode assist each), over bases from 2^-30 to 1,
// each within pow's error: for integral exponents (the squarings: powers of two and the others) a result
// is 0 — only where the power is below 2^-50 — or at least 2^-100; for the others (exp2·log2) 0 or normal.
TEST(Tiled, FastPowHasNoDenormals) {
  int flushed = 0, kept = 0;
  for (float y : {1.0f, 2.0f, 3.0f, 5.0f, 20.0f, 32.0f, 100.0f, 128.0f, 1000.0f, 1024.0f, 0.5f, 12.5f, 77.7f}) {
    const bool integral = y == std::floor(y);
    for (int xi = 0; xi < 30 * 256; xi += simd::Float::kLanes) {
      const simd::Float x = simd::Float::generate([&](int l) { return std::exp2(-(xi + l) / 256.0f); });
      const simd::Float r = simd::pow(x, y);
      for (int l = 0; l < simd::Float::kLanes; ++l) {
        const double expected = std::pow(static_cast<double>(x[l]), static_cast<double>(y));
        ASSERT_TRUE(r[l] == 0.0f || r[l] >= (integral ? 0x1p-100f : 0x1p-126f)) << x[l] << "^" << y << " = " << r[l];
        if (r[l] == 0.0f) {
          ASSERT_LT(expected, 0x1p-50) << x[l] << "^" << y;
          ++flushed;
        } else {
          ASSERT_LT(std::abs(r[l] - expected), 2e-5) << x[l] << "^" << y;
          ++kept;
        }
      }
    }
  }
  EXPECT_GT(flushed, 0);
  EXPECT_GT(kept, 0);
}

// The model on SIMD lanes against the double reference at random geometry, for every model of
// phong/lighting_models.h with its parameters at their defaults and at a second set, with every light type:
// the 8-bit colours differ by at most 1. Toon's weights jump at its bands' edges (N·L = k/n, and where
// max(R·E, 0)^Msh crosses the threshold; lighting/models/toon.h): a lane whose double values lie within
// 1e-4 of an edge (the fast pow's error is 2e-5) may fall in the other band, and is counted, not compared.
TEST(Tiled, SimdModelWithinOneStepOfDouble) {
  using lighting::Vec3;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<lighting::LightSource> lights;
  for (int i = 0; i < 4; ++i) {
    Light l;
    l.type = static_cast<LightType>(i % 3);
    l.position = {u(rng) * 4, u(rng) * 4, 2 + u(rng)};
    l.direction = {u(rng), u(rng), -1};
    l.spotDirection = -l.position;
    l.spotCutoff = 60;
    l.spotExponent = 10;
    l.linearAttenuation = 0.1f;
    l.diffuse = {0.6f, 0.5f, 0.4f};
    lights.push_back(lighting::prepareLight(l));
  }
  // The defaults (no parameter set), and a second set toward the ranges' ends.
  const std::map<std::string, float, std::less<>> parameterSets[] = {
      {},
      {{"sigma", 1.3f}, {"roughness", 0.06f}, {"f0", 0.8f}, {"minnaert", 1.8f}, {"toonBands", 9.0f},
       {"toonSpecularThreshold", 0.0f}},
  };
  for (const LightingModelInfo& info : lightingModels()) {
    const LightingModel model = info.model;
    int worst = 0, compared = 0, nearEdge = 0;
    for (const auto& parameters : parameterSets)
      for (float shininess : {0.0f, 1.0f, 5.0f, 32.0f, 128.0f}) {
        Material material;
        material.specular = {0.8f, 0.8f, 0.8f};
        material.shininess = shininess;
        material.parameters = parameters;
        const lighting::SurfaceMaterial m = lighting::prepareMaterial(material, model);
        const float bands = m.model[0], threshold = m.model[2];  // toon's (lighting/models/toon.h)
        for (int trial = 0; trial < 200; ++trial) {
          float P[16][3], N[16][3], E[16][3];
          for (int l = 0; l < simd::Float::kLanes; ++l) {
            glm::vec3 n = glm::normalize(glm::vec3(u(rng), u(rng), u(rng) + 1.5f));
            glm::vec3 e = glm::normalize(glm::vec3(u(rng), u(rng), 1.0f));
            for (int k = 0; k < 3; ++k) P[l][k] = u(rng), N[l][k] = n[k], E[l][k] = e[k];
          }
          auto lane = [&](float (*a)[3], int k) { return simd::Float::generate([&](int l) { return a[l][k]; }); };
          const Vec3<simd::Float> Ps(lane(P, 0), lane(P, 1), lane(P, 2)), Ns(lane(N, 0), lane(N, 1), lane(N, 2)),
              Es(lane(E, 0), lane(E, 1), lane(E, 2));
          const Vec3<simd::Float> c = lighting::clampColor(simdTotal(model, lights, m, {0.2f, 0.2f, 0.2f}, Ps, Ns, Es));
          for (int l = 0; l < simd::Float::kLanes; ++l) {
            const Vec3<double> p(P[l][0], P[l][1], P[l][2]), n(N[l][0], N[l][1], N[l][2]), e(E[l][0], E[l][1], E[l][2]);
            if (model == LightingModel::Toon) {
              bool edge = false;
              for (const lighting::LightSource& light : lights) {
                const lighting::LightTerms<double> t = lighting::evaluateLight<double>(model, light, m, p, n, e);
                if (!(t.att * t.spot > 0) || t.NdotL < -1e-4) continue;
                // N·L = k/n, k = 0 … n − 1 (N·L = 1 ends the top band); the highlight's edge: f = t, or
                // R·E = 0 for t = 0 (none for Msh = 0, f = 1, or for t = 1).
                const double k = std::clamp(std::round(t.NdotL * bands), 0.0, double(bands) - 1);
                edge |= std::abs(t.NdotL - k / bands) < 1e-4;
                if (t.NdotL > 0 && shininess > 0 && threshold < 1)
                  edge |= threshold > 0
                              ? std::abs(std::pow(std::clamp(t.RdotE, 0.0, 1.0), double(shininess)) - threshold) < 1e-4
                              : std::abs(t.RdotE) < 1e-4;
              }
              if (edge) {
                ++nearEdge;
                continue;
              }
            }
            const Vec3<double> d = lighting::clampColor(doubleTotal(model, lights, m, {0.2f, 0.2f, 0.2f},
                                                                    {P[l][0], P[l][1], P[l][2]}, {N[l][0], N[l][1], N[l][2]},
                                                                    {E[l][0], E[l][1], E[l][2]}));
            const int step = std::max({std::abs(lighting::quantize(c.x[l]) - lighting::quantize(d.x)),
                                       std::abs(lighting::quantize(c.y[l]) - lighting::quantize(d.y)),
                                       std::abs(lighting::quantize(c.z[l]) - lighting::quantize(d.z))});
            EXPECT_LE(step, 1) << info.name << " Msh " << shininess << " trial " << trial << " lane " << l;
            worst = std::max(worst, step);
            ++compared;
          }
        }
      }
    const int lanes = 2 * 5 * 200 * simd::Float::kLanes;
    EXPECT_EQ(compared + nearEdge, lanes);
    EXPECT_LE(nearEdge, lanes / 100) << info.name;  // the edges are thin: nearly every lane is compared
    EXPECT_LE(worst, 1) << info.name;
    std::printf("%-14s %d lanes within %d/255 of double (%d at a band's edge, not compared)\n",
                std::string(info.name).c_str(), compared, worst, nearEdge);
  }
}

// Several batches of points at once (lighting::evaluateTotals, the light loop over the lights and then the
// batches, as the renderer calls it) give each batch what evaluate gives it alone: the same operations in
// the same order, so bit for bit where the target has no fused multiply-add (and within the last bits where
// the compiler may fuse differently). Every model, 1 to kMaxPointBatches batches, lights of every kind.
template <class Facts>
[[gnu::noinline]] void simdTotals(std::span<const lighting::LightSource> lights, const lighting::SurfaceMaterial& m,
                                  const glm::vec3& Ga, int count, const lighting::Vec3<simd::Float>* P,
                                  const lighting::Vec3<simd::Float>* N, const lighting::Vec3<simd::Float>* E,
                                  lighting::Vec3<simd::Float>* totals) {
  lighting::evaluateTotals<simd::Float, Facts, render::kMaxPointBatches>(lights, m, Ga, count, P, N, E, totals);
}

TEST(Tiled, BatchesTogetherComputeEachBatchAlone) {
  using lighting::Vec3;
  using simd::Float;
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<lighting::LightSource> lights;
  for (LightType type : {LightType::Point, LightType::Directional, LightType::Spot, LightType::Point}) {
    Light l;
    l.type = type;
    l.position = {u(rng) * 3, u(rng) * 3, 1 + u(rng)};
    l.direction = {u(rng), u(rng), -1.0f};
    l.spotCutoff = 50;
    l.spotExponent = 3;
    l.linearAttenuation = 0.1f;
    l.quadraticAttenuation = 0.05f;
    l.ambient = {0.1f, 0.05f, 0.0f};
    lights.push_back(lighting::prepareLight(l));
  }
  const glm::vec3 Ga(0.2f);
  int compared = 0;
  auto check = [&]<LightingModel M>() {
    using Facts = lighting::RuntimeFacts<lighting::ModelOf<M>>;
    Material material;
    material.specular = {0.8f, 0.8f, 0.8f};
    material.shininess = 20.5f;
    material.parameters = {{"sigma", 0.9f}, {"roughness", 0.2f}, {"f0", 0.3f}, {"minnaert", 0.8f}};
    const lighting::SurfaceMaterial m = lighting::prepareMaterial(material, M);
    for (int count = 1; count <= render::kMaxPointBatches; ++count) {
      Vec3<Float> P[render::kMaxPointBatches], N[render::kMaxPointBatches], E[render::kMaxPointBatches];
      Vec3<Float> totals[render::kMaxPointBatches];
      auto random = [&](float scale, float z) {
        return Vec3<Float>(Float::generate([&](int) { return u(rng) * scale; }),
                           Float::generate([&](int) { return u(rng) * scale; }),
                           Float::generate([&](int) { return z + u(rng) * scale; }));
      };
      for (int b = 0; b < count; ++b) {
        P[b] = random(2.0f, 0.0f);
        N[b] = lighting::normalize(random(1.0f, 0.5f));
        E[b] = lighting::normalize(random(0.5f, 1.0f));
      }
      simdTotals<Facts>(lights, m, Ga, count, P, N, E, totals);
      for (int b = 0; b < count; ++b) {
        const Vec3<Float> alone = simdTotal<Facts>(lights, m, Ga, P[b], N[b], E[b]);
        for (int l = 0; l < Float::kLanes; ++l) {
          const float together[3] = {totals[b].x[l], totals[b].y[l], totals[b].z[l]};
          const float single[3] = {alone.x[l], alone.y[l], alone.z[l]};
          for (int c = 0; c < 3; ++c) {
#if defined(__FMA__)
            // Compiled in another context, the compiler may fuse a product into a multiply-add here and
            // not there: the last bits may differ, not more.
            EXPECT_LE(std::abs(together[c] - single[c]), 1e-6f * std::max(1.0f, std::abs(single[c])))
#else
            EXPECT_EQ(together[c], single[c])
#endif
                << lightingModelInfo(M).name << " count " << count << " batch " << b << " lane " << l;
          }
          ++compared;
        }
      }
    }
  };
#define PHONG_CHECK_MODEL(Type, name) check.template operator()<LightingModel::Type>();
  PHONG_LIGHTING_MODELS(PHONG_CHECK_MODEL)
#undef PHONG_CHECK_MODEL
  EXPECT_EQ(compared, kLightingModelCount * 36 * Float::kLanes);
}

// The light loop with what the renderer knows in advance (lighting::KnownFacts: the model, point lights
// only, Msh = 2^K) against the general loop and the double reference, for every model of the list that has
// such a loop in the renderer (render/tiled/light_loops.h: K = 0 for a model without shininess, one K for
// the power-of-two ones; toon has none), on random geometry with points behind the surface, at a light and
// far away: the same arithmetic, so within a few ulp of the general loop (not always bit for bit: the
// compiler may fuse a multiply-add differently where the branches are gone), and within one 8-bit step of
// double precision. allPointLights and powerOfTwoExponent say when it applies.
TEST(Tiled, KnownFactsComputeTheGeneralModel) {
  using lighting::Vec3;
  using simd::Float;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<lighting::LightSource> lights;
  for (int i = 0; i < 5; ++i) {
    Light l;
    l.type = i == 4 ? LightType::Spot : LightType::Point;  // a spot without a cone (cutoff 180) counts
    l.position = {u(rng) * 3, u(rng) * 3, 1 + u(rng)};
    l.spotCutoff = 180;
    l.linearAttenuation = 0.1f * static_cast<float>(i);
    l.quadraticAttenuation = 0.05f;
    l.ambient = {0.1f, 0.05f, 0.0f};
    l.diffuse = {0.6f, 0.5f, 0.4f};
    l.specular = {0.9f, 0.8f, 0.7f};
    lights.push_back(lighting::prepareLight(l));
  }
  ASSERT_TRUE(lighting::allPointLights(lights));
  const glm::vec3 Ga(0.2f);
  auto check = [&]<LightingModel M, int K>() {
    Material material;
    material.ambient = {0.2f, 0.2f, 0.2f};
    material.diffuse = {0.7f, 0.6f, 0.5f};
    material.specular = {0.8f, 0.8f, 0.8f};
    material.shininess = static_cast<float>(1 << K);
    material.parameters = {{"sigma", 0.9f}, {"roughness", 0.2f}, {"f0", 0.3f}, {"minnaert", 0.8f}};
    const lighting::SurfaceMaterial m = lighting::prepareMaterial(material, M);
    ASSERT_EQ(lighting::powerOfTwoExponent(m.Msh), K);
    double worstRelative = 0;
    int worstStep = 0, lanes = 0;
    for (int trial = 0; trial < 40; ++trial) {
      // Points on and around the lights (trial 0: exactly at the first light, where L is undefined),
      // unit normals of any direction (half of them facing away), unit eye directions.
      glm::vec3 p[Float::kLanes], n[Float::kLanes], e[Float::kLanes];
      for (int l = 0; l < Float::kLanes; ++l) {
        p[l] = trial == 0 ? lights[0].position
                          : glm::vec3(u(rng) * 4, u(rng) * 4, u(rng) * (trial % 7 == 0 ? 1e4f : 2.0f));
        n[l] = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0, 0, 1e-3f));
        e[l] = glm::normalize(glm::vec3(u(rng), u(rng), 1.0f));
      }
      auto lanesOf = [&](const glm::vec3* v) {
        return Vec3<Float>(Float::generate([&](int l) { return v[l].x; }), Float::generate([&](int l) { return v[l].y; }),
                           Float::generate([&](int l) { return v[l].z; }));
      };
      const Vec3<Float> P = lanesOf(p), N = lanesOf(n), E = lanesOf(e);
      const Vec3<Float> general = simdTotal(M, lights, m, Ga, P, N, E);  // RuntimeFacts<Model>, as dispatched
      const Vec3<Float> known = simdTotal<lighting::KnownFacts<lighting::ModelOf<M>, K>>(lights, m, Ga, P, N, E);
      for (int l = 0; l < Float::kLanes; ++l) {
        if (trial == 0) continue;  // at the light: N·L is 0·inf in both, whatever the rounding
        const Vec3<double> d = doubleTotal(M, lights, m, Ga, p[l], n[l], e[l]);
        const float g[3] = {general.x[l], general.y[l], general.z[l]}, k[3] = {known.x[l], known.y[l], known.z[l]};
        const double r[3] = {d.x, d.y, d.z};
        for (int c = 0; c < 3; ++c) {
          ASSERT_TRUE(std::isfinite(k[c])) << "trial " << trial << " lane " << l;
          worstRelative = std::max(worstRelative, std::abs(double{k[c]} - g[c]) / std::max(1e-3, std::abs(double{g[c]})));
          worstStep = std::max(worstStep, std::abs(lighting::quantize(k[c]) - lighting::quantize(r[c])));
        }
        ++lanes;
      }
      // At the light both loops give the same bytes, and so does double precision: |LV| = 0·(1/|LV|) is NaN
      // there, whether 1/|LV| is inf (double) or NaN (rsqrtFinite may give it).
      if (trial == 0) {
        for (int l = 0; l < Float::kLanes; ++l) {
          const Vec3<double> d = doubleTotal(M, lights, m, Ga, p[l], n[l], e[l]);
          const float k[3] = {known.x[l], known.y[l], known.z[l]}, g[3] = {general.x[l], general.y[l], general.z[l]};
          const double r[3] = {d.x, d.y, d.z};
          for (int c = 0; c < 3; ++c) {
            EXPECT_EQ(lighting::quantize(k[c]), lighting::quantize(g[c])) << "at the light, lane " << l;
            EXPECT_EQ(lighting::quantize(k[c]), lighting::quantize(r[c])) << "at the light, lane " << l;
          }
        }
      }
    }
    EXPECT_EQ(lanes, 39 * Float::kLanes);
    // 1e-5: a fused multiply-add where the other loop rounds twice moves Cook–Torrance's D by its
    // cancellation, 1 − (1 − α²)·(N·H)² near N·H = 1 (×25 at roughness 0.2; 3.8e-6 measured).
    EXPECT_LT(worstRelative, 1e-5) << lightingModelInfo(M).name << ", Msh 2^" << K;
    EXPECT_LE(worstStep, 1) << lightingModelInfo(M).name << ", Msh 2^" << K;
    std::printf("%-14s KnownFacts<K = %d>: worst %.3g relative to the general loop, %d/255 from double\n",
                std::string(lightingModelInfo(M).name).c_str(), K, worstRelative, worstStep);
  };
  // One power per model (each instantiation is a light loop of its own, ~35 s to compile under ASan: all 23
  // made the sanitizer builds of this file take many minutes; the general loops are the one run-time
  // dispatch of simdTotal above). Every K and model the renderer picks is compared with the scanline
  // reference in Tiled.EveryLightLoopMatchesTheReference.
  int checked = 0, without = 0;
  auto checkModel = [&]<LightingModel M>() {
    using Model = lighting::ModelOf<M>;
    if constexpr (!Model::kUsesShininess) {
      check.template operator()<M, 0>();  // the loop the renderer compiles (KnownFacts<Model, 0>)
      ++checked;
    } else if constexpr (Model::kPowerOfTwoLoops) {
      check.template operator()<M, M == LightingModel::Phong ? 5 : 7>();
      ++checked;
    } else {
      ++without;  // shininess, but not as K squarings (toon): the renderer has only the general loop
    }
  };
#define PHONG_CHECK_MODEL(Type, name) checkModel.template operator()<LightingModel::Type>();
  PHONG_LIGHTING_MODELS(PHONG_CHECK_MODEL)
#undef PHONG_CHECK_MODEL
  EXPECT_EQ(checked + without, kLightingModelCount);
  EXPECT_EQ(without, 1);  // toon

  // When the facts hold.
  for (float msh : {0.0f, 3.0f, 2.5f, 256.0f, 1024.0f, -2.0f}) {
    EXPECT_EQ(lighting::powerOfTwoExponent(msh), -1) << msh;
  }
  EXPECT_EQ(lighting::powerOfTwoExponent(1.0f), 0);
  EXPECT_EQ(lighting::powerOfTwoExponent(128.0f), lighting::kMaxSquarings);
  for (LightType type : {LightType::Directional, LightType::Spot}) {
    Light l;
    l.type = type;
    l.spotCutoff = 45;  // a cone
    std::vector<lighting::LightSource> mixed = lights;
    mixed.push_back(lighting::prepareLight(l));
    EXPECT_FALSE(lighting::allPointLights(mixed)) << static_cast<int>(type);
  }
}

// The setup's first pass, 16 triangles at a time, against the setup's own decision per triangle (and the
// rasterizer's, for a triangle dropped though its box holds a pixel centre): random snapped positions (some collinear, some huge), vertices outside the view volume, indices out of range,
// every cull mode.
TEST(Tiled, DroppedTrianglesMatchTheSetupsDecision) {
  std::mt19937 rng(3);
  constexpr std::size_t kVertices = 300;
  std::vector<pipeline::ScreenPosition> screen(kVertices);
  std::vector<std::uint8_t> inside(kVertices, 0);
  std::uniform_int_distribution<int> small(-2000, 2000), huge(-(1 << 29) + 1, (1 << 29) - 1), coin(0, 9);
  for (std::size_t i = 0; i < kVertices; ++i) {
    const bool big = coin(rng) == 0;
    // Small positions often exactly on a pixel centre (256k + 128) or edge (256k): the bounding box's rounding.
    auto snapped = [&](int X) {
      const int kind = coin(rng);
      return kind < 3 ? X - X % 256 + 128 : kind < 5 ? X - X % 256 : X;
    };
    screen[i] = {big ? huge(rng) : snapped(small(rng)), big ? huge(rng) : snapped(small(rng)), 0.5f, 1.0f};
    inside[i] = coin(rng) != 0;
  }
  auto markOutside = [&] {  // as pipeline::transformAndProject keeps them
    for (std::size_t i = 0; i < kVertices; ++i)
      if (!inside[i]) screen[i] = pipeline::kNotProjected;
  };
  // Collinear triples: vertex 3k+2 on the line through 3k and 3k+1 (zero area, whatever the order).
  for (std::size_t k = 0; 3 * k + 2 < 60; ++k) {
    const auto &a = screen[3 * k], &b = screen[3 * k + 1];
    screen[3 * k + 2] = {a.X + 2 * (b.X - a.X), a.Y + 2 * (b.Y - a.Y), 0.5f, 1.0f};
    inside[3 * k] = inside[3 * k + 1] = inside[3 * k + 2] = 1;
  }
  // Small triples: vertices 60 .. 119 in threes less than three pixels apart (a dense mesh's subpixel
  // triangles, whose few pixel centres the first look tests).
  std::uniform_int_distribution<int> near(-400, 400);  // extents up to 800: either side of the 768 bound
  for (std::size_t k = 20; 3 * k + 2 < 120; ++k) {
    auto centre = [&](int X) { return coin(rng) < 5 ? X - X % 256 + 128 : X; };  // often on a pixel centre
    const pipeline::ScreenPosition a{centre(small(rng)), centre(small(rng)), 0.5f, 1.0f};
    screen[3 * k] = a;
    // Offsets often of whole half pixels: edges through pixel centres, where the top-left rule decides.
    auto offset = [&] { return coin(rng) < 5 ? near(rng) / 128 * 128 : near(rng); };
    for (int v = 1; v < 3; ++v) screen[3 * k + v] = {a.X + offset(), a.Y + offset(), 0.5f, 1.0f};
    inside[3 * k] = inside[3 * k + 1] = inside[3 * k + 2] = 1;
  }
  // Border triples: vertices 120 .. 149, one far outside the image's top-left corner and two near it, so
  // that the box, clamped to the image, holds one or a few centres while the edge functions there exceed
  // 32 bits (a path that tested them in 32 bits would decide garbage).
  std::uniform_int_distribution<int> far(600000, 900000);
  for (std::size_t k = 40; 3 * k + 2 < 150; ++k) {
    screen[3 * k] = {-far(rng), -far(rng), 0.5f, 1.0f};
    for (int v = 1; v < 3; ++v) screen[3 * k + v] = {near(rng) + 400, near(rng) + 400, 0.5f, 1.0f};
    inside[3 * k] = inside[3 * k + 1] = inside[3 * k + 2] = 1;
  }
  markOutside();
  std::uniform_int_distribution<std::uint32_t> index(0, kVertices - 1);
  int dropped = 0, degenerate = 0, noCentre = 0, centresMissed = 0;
  // A small image (the small positions are within ±8 pixels of its corner) and a large one.
  for (const auto& [width, height] : {std::pair{12, 7}, std::pair{1920, 1080}})
  for (const int reach : {0, raster::sampleReach(4)})  // one sample, and 4× multisampling's boxes
  for (CullMode cull : {CullMode::Back, CullMode::Front, CullMode::None}) {
    for (int batch = 0; batch < 400; ++batch) {
      std::uint32_t indices[48];
      for (int l = 0; l < 16; ++l) {
        const int kind = coin(rng);
        // A collinear, a small or a border triple, or any three vertices.
        const std::uint32_t k = kind < 2 ? index(rng) % 20 : kind < 4 ? 20 + index(rng) % 20 : 40 + index(rng) % 10;
        for (int v = 0; v < 3; ++v) indices[3 * l + v] = kind < 5 ? 3 * k + (v + l) % 3 : index(rng);
        if (kind == 9) indices[3 * l + coin(rng) % 3] = static_cast<std::uint32_t>(kVertices + coin(rng) * 1000);
      }
      const render::DroppedTriangles d = render::droppedTriangles16(indices, screen, cull, width, height, reach);
      int expectDegenerate = 0, expectCulled = 0, expectNoCentre = 0;
      for (int l = 0; l < 16; ++l) {
        using render::Drop;
        const Drop r = render::droppedTriangle(&indices[3 * l], screen, inside.data(), cull, width, height, reach);
        ASSERT_EQ((d.mask >> l) & 1, r != Drop::Kept ? 1u : 0u)
            << "batch " << batch << " lane " << l << " kind " << static_cast<int>(r);
        expectDegenerate += r == Drop::Degenerate;
        expectCulled += r == Drop::Culled;
        expectNoCentre += r == Drop::NoPixelCentre;
        if (r == Drop::NoPixelCentre) {  // what the raster record says of it (its facing is the snapped area's):
          ScreenVertex v[3];           // none, or one the rasterizer covers no pixel with
          for (int k = 0; k < 3; ++k) v[k] = fixedAt(screen[indices[3 * l + k]].X, screen[indices[3 * l + k]].Y);
          raster::tiled::RasterTriangle t;
          if (raster::tiled::setupRasterTriangle(v[0], v[1], v[2], width, height, t)) {
            ++centresMissed;
            EXPECT_TRUE(t.maxX - t.minX <= 1 && t.maxY - t.minY <= 1) << "batch " << batch << " lane " << l;
            constexpr int kTile = raster::tiled::kTileSize;
            for (int ty = t.minY / kTile * kTile; ty <= t.maxY; ty += kTile)
              for (int tx = t.minX / kTile * kTile; tx <= t.maxX; tx += kTile) {
                raster::tiled::TileBuffers tile;
                tile.clear();
                EXPECT_EQ(raster::tiled::rasterizeInTile(t, 7, tx, ty, tile), 0u) << "batch " << batch << " lane " << l;
              }
          }
        }
      }
      EXPECT_EQ(d.degenerate, expectDegenerate);
      EXPECT_EQ(d.culled, expectCulled);
      EXPECT_EQ(d.noCentre, expectNoCentre);
      dropped += __builtin_popcount(d.mask);
      degenerate += d.degenerate;
      noCentre += d.noCentre;
    }
  }
  EXPECT_GT(degenerate, 100);  // the cases occur
  EXPECT_GT(noCentre, 500);
  EXPECT_GT(centresMissed, 50);  // a box with up to 2 × 2 pixel centres that the triangle leaves out
  EXPECT_GT(dropped, 5000);
}

// The fast 1/x and 1/√x (and rsqrtFinite) of the SIMD path at the edges of the float range: zeros, infinities, denormals
// (some so small that 1/x overflows), and ordinary values, against the scalar operations.
TEST(Tiled, FastReciprocalsMatchTheScalarOnesAtTheEdges) {
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> xs = {0.0f, -0.0f, inf, -inf, 0x1p-149f, -0x1p-149f, 0x1p-130f, 0x1p-128f, 0x1.8p-128f,
                                 0x1p-127f, -0x1p-127f, 0x1.fffffcp-127f, 0x1p-126f, 1e-30f, 0.5f, 1.0f, 3.0f,
                                 1e30f, 3.4e38f, -2.0f};
  for (std::size_t start = 0; start < xs.size(); start += simd::Float::kLanes) {
    const simd::Float x = simd::Float::generate([&](int l) { return xs[std::min(start + l, xs.size() - 1)]; });
    const simd::Float r = simd::reciprocal(x), q = simd::rsqrt(x), qFinite = simd::rsqrtFinite(x);
    for (int l = 0; l < simd::Float::kLanes && start + l < xs.size(); ++l) {
      const float v = xs[start + l];
      auto expectClose = [&](float got, float want, float relative, const char* what) {
        if (std::isnan(want)) {
          EXPECT_TRUE(std::isnan(got)) << what << "(" << v << ")";
        } else if (std::isinf(want) || want == 0.0f) {
          EXPECT_EQ(got, want) << what << "(" << v << ")";
        } else {
          EXPECT_NEAR(static_cast<double>(got) / want, 1.0, relative) << what << "(" << v << ") = " << got << ", want " << want;
        }
      };
      // 1/x is the hardware's estimate (2^-14, for the attenuation); 1/sqrt x is refined (2 ulp).
      expectClose(r[l], 1.0f / v, 0x1p-14f, "1/x");
      if (v >= 0.0f || std::isnan(v)) expectClose(q[l], 1.0f / std::sqrt(v), 1e-6f, "1/sqrt");
      // Without the fix-up for 0 and inf: the same for every finite x > 0, denormals included.
      if (v > 0.0f && std::isfinite(v)) expectClose(qFinite[l], 1.0f / std::sqrt(v), 1e-6f, "rsqrtFinite");
      if (v == 0.0f || std::isinf(v)) {
        EXPECT_TRUE(!(qFinite[l] > 0.0f && qFinite[l] < 1e30f)) << "rsqrtFinite(" << v << ")";
      }
    }
  }
}

// The output packing against the definition of an 8-bit channel (lighting::quantize: clamp to [0, 1], NaN to
// 0, round(255·c)): colours at and around every rounding tie, out of range, ±inf and NaN, under random lane
// masks; the lanes outside the mask keep their bytes. Both the target's writePixels (AVX-512: one byte
// permutation and a masked store) and the plain reference.
TEST(Tiled, PixelPackingWritesQuantizedBytesOfTheMaskedLanesOnly) {
  constexpr int kLanes = simd::Float::kLanes;
  std::mt19937 rng(8);
  std::uniform_int_distribution<int> step(0, 255);
  std::uniform_real_distribution<float> u(-0.5f, 1.5f);
  const float special[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                           -std::numeric_limits<float>::infinity(), -0.0f, 1.0f, 0.5f / 255.0f, 254.5f / 255.0f};
  auto value = [&](int pick) {
    if (pick % 5 == 0) return special[static_cast<std::size_t>(pick / 5) % std::size(special)];
    if (pick % 5 == 1) return (step(rng) + 0.5f) / 255.0f;  // a tie, as float
    if (pick % 5 == 2) return std::nextafter((step(rng) + 0.5f) / 255.0f, 2.0f);
    return u(rng);
  };
  // Around every rounding tie: the floats c whose 255·c is nearest k + 0.5, and 255·c = 0.5 − 2^-25 (where
  // 255·c + 0.5 rounds up to 1: lround gives 0).
  std::vector<float> nearTies = {0.0019607842f};
  for (int k = 0; k < 255; ++k) {
    float t = (k + 0.5f) / 255.0f;
    for (int i = 0; i < 4; ++i) t = std::nextafter(t, 0.0f);
    for (int i = 0; i < 9; ++i, t = std::nextafter(t, 2.0f)) nearTies.push_back(t);
  }
  std::size_t nextTie = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    float c[3][kLanes];
    for (auto& channel : c)
      for (float& x : channel) x = trial % 2 ? nearTies[nextTie++ % nearTies.size()] : value(step(rng));
    const auto batch = [&](int k) { return simd::Float::generate([&](int l) { return c[k][l]; }); };
    const render::SimdColor color(batch(0), batch(1), batch(2));
    const std::uint32_t lanes =
        trial % 3 == 0 ? render::lanesBelow(kLanes) : static_cast<std::uint32_t>(rng()) & render::lanesBelow(kLanes);
    std::uint8_t fast[3 * kLanes], reference[3 * kLanes], expected[3 * kLanes];
    std::fill(std::begin(fast), std::end(fast), 0xA5);
    std::fill(std::begin(reference), std::end(reference), 0xA5);
    for (int l = 0; l < kLanes; ++l)
      for (int k = 0; k < 3; ++k) expected[3 * l + k] = (lanes >> l & 1) ? lighting::quantize(c[k][l]) : 0xA5;
    render::writePixels(color, lanes, fast);
    render::writePixelsReference(color, lanes, reference);
    for (int i = 0; i < 3 * kLanes; ++i) {
      ASSERT_EQ(fast[i], expected[i]) << "trial " << trial << " byte " << i << " value " << c[i % 3][i / 3];
      ASSERT_EQ(reference[i], expected[i]) << "trial " << trial << " byte " << i;
    }
  }
}

// A segment's lanes by triangle id (sameId, sameIds: AVX-512 and AVX2 one compare) against the plain loop, and the
// blend of a triangle's values into its lanes (blendLanes: a mask register, an integer compare, or laneMask)
// against a lane-by-lane choice: random ids from a few distinct values (as a segment of a dense mesh) and
// every mask of the first 8 lanes, then random ones.
TEST(Tiled, SegmentLanesMatchTheReference) {
  constexpr int kLanes = simd::Float::kLanes;
  std::mt19937 rng(18);
  for (int trial = 0; trial < 4000; ++trial) {
    std::uint32_t ids[kLanes];
    for (auto& id : ids) id = trial % 7 == 0 ? raster::tiled::kNoTriangle : static_cast<std::uint32_t>(rng() % 4);
    const std::uint32_t id = trial % 5 == 0 ? raster::tiled::kNoTriangle : static_cast<std::uint32_t>(rng() % 4);
    ASSERT_EQ(render::sameId(ids, id), render::sameIdReference(ids, id)) << "trial " << trial;
    std::uint32_t others[kLanes];
    for (int l = 0; l < kLanes; ++l) others[l] = rng() % 3 == 0 ? ids[l] : static_cast<std::uint32_t>(rng() % 4);
    ASSERT_EQ(render::sameIds(ids, others), render::sameIdsReference(ids, others)) << "trial " << trial;
    const std::uint32_t bits = (trial < 256 ? static_cast<std::uint32_t>(trial) : static_cast<std::uint32_t>(rng())) &
                               render::lanesBelow(kLanes);
    float a[kLanes], b[kLanes];
    for (int l = 0; l < kLanes; ++l) a[l] = static_cast<float>(l + 1), b[l] = -static_cast<float>(rng() % 100);
    simd::Float out = simd::Float::load(b);
    render::blendLanes(bits, simd::Float::load(a), out);
    for (int l = 0; l < kLanes; ++l) ASSERT_EQ(out[l], (bits >> l & 1) ? a[l] : b[l]) << "trial " << trial << " lane " << l;
  }
}

// The batched lighting of Gouraud vertices and flat triangles (render/tiled/batch_lighting.h) against the
// reference's one point at a time (shadePoint), through a prepared scene's own shading contexts and light
// loops: every model, shininess values the branch-free loops know and others, a spot, a directional and a
// point light, local and infinite viewer, front and back sides: within one 8-bit step (the SIMD power and
// reciprocal square root are approximations far below it).
TEST(Tiled, BatchLightingMatchesThePointByPointReference) {
  constexpr int kLanes = simd::Float::kLanes;
  std::mt19937 rng(13);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int worst = 0, compared = 0;
  for (LightingModel model : {LightingModel::Phong, LightingModel::BlinnPhong, LightingModel::Lambert})
    for (float shininess : {1.0f, 12.5f, 32.0f, 100.0f})
      for (Viewer viewer : {Viewer::Local, Viewer::Infinite}) {
        Scene scene;
        scene.image.width = scene.image.height = 64;
        scene.render.lighting = model;
        scene.render.viewer = viewer;
        for (int i = 0; i < 3; ++i) {
          Light l;
          l.type = static_cast<LightType>(i);
          l.position = {2.0f * i - 2.0f, 3.0f, 4.0f};
          l.direction = {0.3f, -1.0f, -0.5f};
          l.spotDirection = -l.position;
          l.spotCutoff = 50;
          l.spotExponent = 4;
          l.quadraticAttenuation = 0.02f;
          scene.lights.push_back(l);
        }
        Material m;
        m.specular = glm::vec3(0.7f);
        m.shininess = shininess;
        scene.materials.push_back(m);
        Object o;
        o.parts.push_back({std::make_shared<Mesh>(makeSphere(1.0f, 8, 4)), 0});
        scene.objects.push_back(o);
        const render::PreparedScene prepared = render::prepareScene(scene);
        for (bool back : {false, true}) {
          const render::ShadeContext ctx = prepared.shadeContext(prepared.parts[0], back);
          const float sign = back ? -1.0f : 1.0f;
          for (int trial = 0; trial < 20; ++trial) {
            // 1 to kMaxPointBatches batches at once, as the light loop takes them.
            const int batches = 1 + trial % render::kMaxPointBatches;
            constexpr int kMax = render::kMaxPointBatches * kLanes;
            glm::vec3 P[kMax], N[kMax], out[kMax];
            for (int l = 0; l < batches * kLanes; ++l) {
              P[l] = glm::vec3(u(rng), u(rng), u(rng)) * 1.5f;
              N[l] = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0.0f, 0.0f, 1e-3f));
            }
            render::shadeBatches(ctx, render::totalFor(ctx), batches, P, N, sign, out);
            for (int l = 0; l < batches * kLanes; ++l) {
              const glm::vec3 expected = render::shadePoint(ctx, P[l], sign * N[l]);
              for (int k = 0; k < 3; ++k)
                worst = std::max(worst, std::abs(lighting::quantize(out[l][k]) - lighting::quantize(expected[k])));
              ++compared;
            }
          }
        }
      }
  EXPECT_LE(worst, 1);
  static_assert(render::kMaxPointBatches == 8);
  EXPECT_EQ(compared, 3 * 4 * 2 * 2 * 82 * kLanes);  // 82: the batches of the 20 trials, 1 + trial % 8 each
}

// The texture sampler on lanes (render/tiled/texture_lanes.h) against the reference (texture/sampling.h),
// lane by lane: every filter and wrap, both colour spaces, a non-power-of-two texture, coordinates from
// −3 to 4 and derivatives from magnification to beyond the last mip level. Nearest and bilinear read the
// same texels with the same weights; trilinear's blend weight comes from a different log2 (1e-6 apart).
TEST(Tiled, TextureLanesMatchTheReferenceSampler) {
  constexpr int kLanes = simd::Float::kLanes;
  std::mt19937 rng(17);
  std::vector<std::uint32_t> texels(37 * 23);
  for (auto& t : texels) t = rng() | 0xff000000u;
  const Texture texture("noise", 37, 23, texels);
  std::uniform_real_distribution<float> coordinate(-3.0f, 4.0f), exponent(-8.0f, 2.0f), sign(-1.0f, 1.0f);
  float worst = 0.0f;
  for (ColorSpace space : {ColorSpace::Linear, ColorSpace::Srgb})
    for (TextureWrap wrap : {TextureWrap::Repeat, TextureWrap::Clamp, TextureWrap::Mirror})
      for (TextureFilter filter : {TextureFilter::Trilinear, TextureFilter::Bilinear, TextureFilter::Nearest}) {
        const texture::Sampler s{&texture.levels(space), wrap, filter, space};
        for (int trial = 0; trial < 200; ++trial) {
          float u[kLanes], v[kLanes], d[4][kLanes];
          for (int l = 0; l < kLanes; ++l) {
            u[l] = coordinate(rng);
            v[l] = coordinate(rng);
            for (auto& row : d) row[l] = sign(rng) * std::exp2(exponent(rng));
          }
          const render::UvLanes lanes{simd::Float::load(u),    simd::Float::load(v),    simd::Float::load(d[0]),
                                      simd::Float::load(d[1]), simd::Float::load(d[2]), simd::Float::load(d[3])};
          const lighting::Vec3<simd::Float> got = render::sampleLanes(s, lanes);
          for (int l = 0; l < kLanes; ++l) {
            const texture::UvDerivatives deriv{{d[0][l], d[1][l]}, {d[2][l], d[3][l]}};
            const glm::vec3 expected = texture::sample(s, {u[l], v[l]}, deriv);
            worst = std::max({worst, std::abs(got.x[l] - expected.x), std::abs(got.y[l] - expected.y),
                              std::abs(got.z[l] - expected.z)});
          }
        }
      }
  EXPECT_LE(worst, 1e-5f);
}
