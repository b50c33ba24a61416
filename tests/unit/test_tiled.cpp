// The tiled renderer against the scanline reference: identical coverage, colours within 1/255 on at least
// 99.9% of the pixels in every mode, identical bytes for any thread count; and its SIMD reflection model
// (fast pow) against the double-precision one.
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <span>
#include <utility>

#include <gtest/gtest.h>

#include "phong/render.h"
#include "phong/mesh.h"
#include "phong/scene_io.h"

using namespace phong;

namespace {

struct Diff {
  std::size_t pixels = 0, over1 = 0;
  int maxDiff = 0;
};

Diff compareImages(const Image& a, const Image& b) {
  Diff d;
  d.pixels = static_cast<std::size_t>(a.width) * a.height;
  for (std::size_t i = 0; i < d.pixels; ++i) {
    int m = 0;
    for (int k = 0; k < 3; ++k) m = std::max(m, std::abs(a.rgb[3 * i + k] - b.rgb[3 * i + k]));
    d.maxDiff = std::max(d.maxDiff, m);
    d.over1 += m > 1;
  }
  return d;
}

Scene testScene() {
  Scene s = demoScene();
  s.image.width = 320;
  s.image.height = 180;
  return s;
}

const RenderOptions kScanline{Rasterizer::Scanline, 1, std::nullopt};

}  // namespace

// Tiles shown by one triangle (shaded without rasterizing: coversRectangle) and tiles a large triangle's
// box touches but it misses (not binned: missesRectangle), in the bench's full-screen plane at a size with
// partial tiles, with a sphere in front (tiles of several triangles): against the scanline reference, the
// same coverage, the same counters, the colours within one step; the same bytes for any thread count.
TEST(Tiled, LargeTrianglesMatchTheReference) {
  Scene s = loadSceneFile(PHONG_SOURCE_DIR "/bench/scenes/plane-8lights-phong.json");
  s.image.width = 1001;
  s.image.height = 703;
  Object ball;
  ball.name = "ball";
  ball.parts = {{std::make_shared<Mesh>(makeSphere(0.4f, 32, 16)), 0}};
  ball.transform.translate = {0.3f, -0.2f, 0.8f};
  s.objects.push_back(ball);
  RenderStats fast, reference;
  const Image a = renderScene(s, &fast), b = renderScene(s, &reference, kScanline);
  EXPECT_GT(fast.tiled.tilesOneTriangle, 60u);
  EXPECT_EQ(fast.fragments, reference.fragments);  // covered pixels, before the depth test
  EXPECT_EQ(fast.pixelsShaded, 1001u * 703u);      // each visible pixel once: the plane covers the image
  const Diff d = compareImages(b, a);
  EXPECT_LE(d.over1, d.pixels / 1000) << "max difference " << d.maxDiff;
  for (int threads : {2, 7}) EXPECT_EQ(renderScene(s, nullptr, {Rasterizer::Tiled, threads, std::nullopt}).rgb, a.rgb) << threads;
  for (Material& m : s.materials) {
    m.ambient = m.diffuse = m.specular = glm::vec3(0.0f);
    m.emission = {1.0f, 0.0f, 0.0f};
  }
  EXPECT_EQ(renderScene(s).rgb, renderScene(s, nullptr, kScanline).rgb);  // the same pixels covered
}

// Whole scenes: the coverage of every object is identical (an emission-only scene paints every covered
// pixel the same colour), and in every mode the colours agree within 1/255 on at least 99.9% of pixels.
TEST(Tiled, CoverageOfWholeScenesIsIdentical) {
  Scene s = testScene();
  for (Material& m : s.materials) {
    m.ambient = m.diffuse = m.specular = glm::vec3(0.0f);
    m.emission = {1.0f, 0.0f, 0.0f};
  }
  for (CullMode cull : {CullMode::Back, CullMode::None}) {
    s.render.cull = cull;
    const Image a = renderScene(s, nullptr, kScanline), b = renderScene(s);
    EXPECT_EQ(a.rgb, b.rgb);
  }
}

TEST(Tiled, ColoursMatchTheScanlineReferenceInEveryMode) {
  Scene base = testScene();
  for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong})
    for (LightingModel lighting : {LightingModel::Phong, LightingModel::BlinnPhong, LightingModel::Lambert})
      for (Interpolation interp : {Interpolation::Perspective, Interpolation::Screen})
        for (Viewer viewer : {Viewer::Local, Viewer::Infinite}) {
          Scene s = base;
          s.render.shading = shading;
          s.render.lighting = lighting;
          s.render.interpolation = interp;
          s.render.viewer = viewer;
          for (Object& o : s.objects) o.shading.reset();
          const Diff d = compareImages(renderScene(s, nullptr, kScanline), renderScene(s));
          SCOPED_TRACE(testing::Message() << "shading " << int(shading) << " lighting " << int(lighting) << " interp "
                                          << int(interp) << " viewer " << int(viewer));
          EXPECT_LE(d.over1, d.pixels / 1000) << "max difference " << d.maxDiff;
        }
}

TEST(Tiled, TwoSidedAndManyLightsMatchTheReference) {
  Scene s = testScene();
  s.render.cull = CullMode::None;
  s.render.twoSided = true;
  for (int i = 0; i < 12; ++i) {
    Light l;
    l.type = i % 3 == 0 ? LightType::Spot : (i % 3 == 1 ? LightType::Point : LightType::Directional);
    l.position = {std::sin(i * 1.3f) * 5, 3.0f + (i % 4), std::cos(i * 0.7f) * 5};
    l.direction = -l.position;
    l.spotDirection = -l.position;
    l.spotCutoff = 35;
    l.spotExponent = 4;
    l.diffuse = {0.2f + 0.05f * i, 0.15f, 0.3f};
    l.specular = {0.3f, 0.3f, 0.3f};
    l.quadraticAttenuation = 0.01f;
    s.lights.push_back(l);
  }
  const Diff d = compareImages(renderScene(s, nullptr, kScanline), renderScene(s));
  EXPECT_LE(d.over1, d.pixels / 1000) << "max difference " << d.maxDiff;
}

// The light loops instantiated for what is known (lighting::KnownFacts: shininess 2^K, point lights) and
// the general one where it is not, through the renderer's own choice: materials of shininess 32 and 1, a
// back material of 24 (two-sided), for every model of phong/lighting_models.h and for point lights only, then with a spot light with
// a cone, a directional light, and a spot of cutoff 180 added: always the scanline reference's image.
TEST(Tiled, EveryLightLoopMatchesTheReference) {
  Scene base = testScene();
  base.render.cull = CullMode::None;
  base.render.twoSided = true;
  base.lights.clear();
  for (int i = 0; i < 3; ++i) {
    Light l;
    l.position = {std::sin(i * 2.1f) * 4, 2.0f + i, std::cos(i * 2.1f) * 4};
    l.diffuse = {0.5f, 0.4f, 0.3f};
    l.specular = {0.6f, 0.6f, 0.6f};
    l.linearAttenuation = 0.05f;
    base.lights.push_back(l);
  }
  ASSERT_GE(base.materials.size(), 2u);
  for (std::size_t m = 0; m < base.materials.size(); ++m) {
    base.materials[m].specular = {0.7f, 0.7f, 0.7f};
    base.materials[m].shininess = m % 2 == 0 ? 32.0f : 1.0f;
  }
  Material back = base.materials[0];
  back.name = "back";
  back.shininess = 24.0f;
  back.diffuse = {0.2f, 0.6f, 0.3f};
  base.materials.push_back(back);
  for (Object& o : base.objects) o.backMaterial = static_cast<int>(base.materials.size()) - 1;
  Light cone, directional, wide;
  cone.type = LightType::Spot;
  cone.position = {0, 4, 2};
  cone.spotDirection = {0, -1, -0.5f};
  cone.spotCutoff = 40;
  cone.spotExponent = 8;
  directional.type = LightType::Directional;
  directional.direction = {-0.3f, -1, -0.4f};
  wide.type = LightType::Spot;
  wide.position = {2, 3, 3};
  wide.spotCutoff = 180;
  wide.spotExponent = 50;  // no cone: the exponent does nothing
  const Light* extras[] = {nullptr, &cone, &directional, &wide};
  for (const Light* extra : extras)
    for (const LightingModelInfo& info : lightingModels()) {
      const LightingModel model = info.model;
      Scene s = base;
      if (extra) s.lights.push_back(*extra);
      s.render.shading = Shading::Phong;
      s.render.lighting = model;
      for (Object& o : s.objects) {
        o.shading.reset();
        o.lighting.reset();
      }
      const Diff d = compareImages(renderScene(s, nullptr, kScanline), renderScene(s));
      SCOPED_TRACE(testing::Message() << "extra light " << (extra ? static_cast<int>(extra->type) : -1) << " cone "
                                      << (extra ? extra->spotCutoff : 0) << " model " << static_cast<int>(model));
      EXPECT_LE(d.over1, d.pixels / 1000) << "max difference " << d.maxDiff;
      // Toon's bands: where a last-bit difference crosses a band's edge the pixel takes the next band.
      if (model != LightingModel::Toon) {
        EXPECT_LE(d.maxDiff, 8);
      }
      for (Shading shading : {Shading::Gouraud, Shading::Flat}) {  // the per-vertex and per-face loops
        s.render.shading = shading;
        const Diff g = compareImages(renderScene(s, nullptr, kScanline), renderScene(s));
        EXPECT_LE(g.over1, g.pixels / 1000) << "shading " << static_cast<int>(shading) << ", max " << g.maxDiff;
      }
    }
}

// Extreme but legal parameters, where the fast reciprocal (rcp14) and reciprocal square root
// meet infinities: an attenuation whose denominator overflows to +inf (att = 1/inf = 0 in the reference,
// so only emission and global ambient remain), and a light exactly at a vertex (|LV| = 0, L = 0·inf).
TEST(Tiled, InfiniteAttenuationAndALightOnTheSurfaceMatchTheReference) {
  Scene s = testScene();
  for (Light& l : s.lights) l.quadraticAttenuation = 1e38f;
  for (Material& m : s.materials) m.emission = {0.1f, 0.2f, 0.3f};
  Diff d = compareImages(renderScene(s, nullptr, kScanline), renderScene(s));
  EXPECT_EQ(d.maxDiff, 0);  // att = 0 exactly: the same constant colours
  s = testScene();
  Light atVertex;  // at the first vertex of the first object, with kc = 0: att = 1/0 there
  const Object& o = s.objects[0];
  atVertex.position = glm::vec3(o.transform.worldFromObject() * glm::vec4(o.parts[0].mesh->positions[0], 1.0f));
  atVertex.constantAttenuation = 0.0f;
  atVertex.linearAttenuation = 1.0f;
  s.lights.push_back(atVertex);
  d = compareImages(renderScene(s, nullptr, kScanline), renderScene(s));
  EXPECT_LE(d.over1, d.pixels / 1000) << "max difference " << d.maxDiff;
}

TEST(Tiled, IdenticalBytesForAnyThreadCount) {
  const Scene s = testScene();
  const Image one = renderScene(s, nullptr, {Rasterizer::Tiled, 1, std::nullopt});
  for (int threads : {2, 7}) {
    Renderer r(s, {Rasterizer::Tiled, threads, std::nullopt});
    for (int frame = 0; frame < 3; ++frame) EXPECT_EQ(r.render().rgb, one.rgb) << threads << " threads";
  }
}

// Multisampled: the same bytes for any thread count, frame after frame (the per-sample buffers and the
// extra shadings' scratch are per worker), and the colours within one step of the scanline reference's
// (its resolve of the same samples, with its own interpolation); with one sample again, the one-sample
// image (nothing kept from the multisampled frames).
TEST(Tiled, MultisampledFramesMatchTheReferenceForAnyThreadCount) {
  for (int samples : {4, 16}) {
    Scene s = testScene();
    s.render.samples = samples;
    const Image one = renderScene(s, nullptr, {Rasterizer::Tiled, 1, std::nullopt});
    const Diff d = compareImages(one, renderScene(s, nullptr, kScanline));
    EXPECT_LE(d.maxDiff, 1) << samples << " samples";
    for (int threads : {2, 7}) {
      Renderer r(s, {Rasterizer::Tiled, threads, std::nullopt});
      for (int frame = 0; frame < 2; ++frame) EXPECT_EQ(r.render().rgb, one.rgb) << samples << " samples, " << threads << " threads";
      Scene single = s;
      single.render.samples = 1;
      r.update(single);
      EXPECT_EQ(r.render().rgb, renderScene(single, nullptr, {Rasterizer::Tiled, 1, std::nullopt}).rgb);
    }
  }
}

// Both renderers count the same triangles in, culled, degenerate, clipped and rasterized, for every cull
// mode, with a mesh that crosses the near plane.
TEST(Tiled, SetupCountsMatchTheScanlineReference) {
  Scene s = testScene();
  s.camera.specified = true;
  s.camera.position = {0.0f, 0.3f, 1.2f};
  s.camera.near = 0.5f;
  for (CullMode cull : {CullMode::Back, CullMode::Front, CullMode::None}) {
    s.render.cull = cull;
    RenderStats a, b;
    renderScene(s, &a, kScanline);
    renderScene(s, &b);
    SCOPED_TRACE(static_cast<int>(cull));
    EXPECT_EQ(a.trianglesIn, b.trianglesIn);
    EXPECT_EQ(a.trianglesCulled, b.trianglesCulled);
    EXPECT_EQ(a.trianglesDegenerate, b.trianglesDegenerate);
    EXPECT_EQ(a.trianglesClipped, b.trianglesClipped);
    EXPECT_EQ(a.trianglesClippedAway, b.trianglesClippedAway);
    EXPECT_EQ(a.trianglesRasterized, b.trianglesRasterized);
    EXPECT_GT(b.trianglesClipped, 0u);
    if (cull != CullMode::None) {
      EXPECT_GT(b.trianglesCulled, b.trianglesIn / 4);
    }
  }
}

// Where the interpolated normals cancel (here: a triangle whose vertex normals are all zero), Phong shading
// falls back to the triangle's geometric normal. A folded quad of two triangles with different geometric
// normals, one with zero normals and one with valid ones (segments that mix them), seen from the front and,
// two-sided, from behind: the image equals that of the same mesh with the geometric normal as the zero
// triangle's vertex normals, and the scanline reference's.
TEST(Tiled, CancellingNormalsFallBackToTheGeometricNormal) {
  Scene s = testScene();
  s.camera.specified = true;
  s.camera.target = {0.0f, 0.0f, 0.0f};
  s.render.shading = Shading::Phong;
  s.render.cull = CullMode::None;
  s.render.twoSided = true;
  const std::vector<glm::vec3> quad = {{-1, -1, 0}, {1, -1, 0.6f}, {1, 1, -0.3f}, {-1, 1, 0}};
  const glm::vec3 geometricA = glm::normalize(glm::cross(quad[1] - quad[0], quad[2] - quad[0]));
  const glm::vec3 validB = glm::normalize(glm::vec3(0.2f, 0.1f, 1.0f));
  auto meshWith = [&](glm::vec3 nA) {  // triangle A (0, 1, 2) with normals nA, B (0, 2, 3) with validB
    auto m = std::make_shared<Mesh>();
    m->positions = {quad[0], quad[1], quad[2], quad[0], quad[2], quad[3]};
    m->normals = {nA, nA, nA, validB, validB, validB};
    m->indices = {0, 1, 2, 3, 4, 5};
    return m;
  };
  s.objects.resize(1);
  s.objects[0].transform = Transform{};
  s.objects[0].shading.reset();
  s.objects[0].normals = NormalMode::File;
  Light behind;  // the back side needs a light of its own
  behind.position = {0.5f, 0.8f, -3.0f};
  s.lights.push_back(behind);
  for (float z : {3.0f, -3.0f}) {  // the front, then the back (lit from behind: −N)
    SCOPED_TRACE(z);
    s.camera.position = {0.2f, 0.1f, z};
    s.objects[0].parts = {{meshWith(glm::vec3(0.0f)), 0}};
    RenderStats stats;
    const Image zero = renderScene(s, &stats), zeroReference = renderScene(s, nullptr, kScanline);
    s.objects[0].parts = {{meshWith(geometricA), 0}};
    const Image withGeometric = renderScene(s);
    EXPECT_GT(stats.pixelsShaded, 10000u);
    const Diff a = compareImages(zero, withGeometric), b = compareImages(zero, zeroReference);
    EXPECT_LE(a.maxDiff, 1);
    EXPECT_LE(b.maxDiff, 1);
    std::size_t lit = 0;  // and it is lit, not black
    for (std::size_t i = 0; i < zero.rgb.size(); i += 3) lit += zero.rgb[i] + zero.rgb[i + 1] + zero.rgb[i + 2] > 60;
    EXPECT_GT(lit, 5000u);
  }
}

