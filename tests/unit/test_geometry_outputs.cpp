// The geometry a frame writes beside its colours (phong/render.h, GeometryOutputs): for both rasterizers, any
// thread count, every shading mode and camera, it is renderAovs' viewDepth, ids, normal and depth bit for bit
// (renderAovs draws with the reference's own walk; the tiled frame rebuilds its visible pieces), and asking
// for it leaves the colours as they are. With multisampling it is still the one-sample frame's. Spans of the
// wrong size are an error that writes nothing.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "phong/aov.h"
#include "phong/error.h"
#include "phong/mesh.h"
#include "phong/render.h"
#include "phong/texture.h"

using namespace phong;

namespace {

// 100 × 70: two tiles by two (the second ones partial), rows and columns that are no multiple of a SIMD width.
constexpr int W = 100, H = 70;

struct Buffers {
  std::vector<float> viewDepth, windowDepth;
  std::vector<std::uint32_t> objectId, triangleId;
  std::vector<glm::vec3> normal;

  explicit Buffers(std::size_t n, float fill = 0.5f)
      : viewDepth(n, fill), windowDepth(n, fill), objectId(n, 7u), triangleId(n, 7u), normal(n, glm::vec3(fill)) {}
  GeometryOutputs outputs() { return {viewDepth, objectId, triangleId, normal, windowDepth}; }
};

template <class T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// How many elements differ in their bits (for the failure message).
template <class T>
std::size_t differing(const std::vector<T>& a, const std::vector<T>& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += std::memcmp(&a[i], &b[i], sizeof(T)) != 0;
  return n;
}

std::shared_ptr<const Mesh> mesh(Mesh m) { return std::make_shared<const Mesh>(std::move(m)); }

Object objectOf(std::shared_ptr<const Mesh> m, int material = 0) {
  Object o;
  o.name = "o";
  o.parts = {{std::move(m), material}};
  return o;
}

Scene baseScene() {
  Scene s;
  s.image.width = W;
  s.image.height = H;
  s.image.background = {0.1f, 0.2f, 0.3f};
  Material m = defaultMaterial();
  m.specular = glm::vec3(0.6f);
  m.shininess = 30.0f;
  Material back = defaultMaterial();
  back.diffuse = {0.9f, 0.2f, 0.1f};
  s.materials = {m, back};
  Light key;
  key.position = {2.0f, 3.0f, 4.0f};
  Light fill;
  fill.type = LightType::Directional;
  fill.direction = {0.5f, -0.2f, -1.0f};
  fill.diffuse = glm::vec3(0.3f);
  s.lights = {key, fill};
  s.camera.specified = true;
  s.camera.position = {0.4f, 0.9f, 3.2f};
  s.camera.target = {0.0f, 0.0f, 0.0f};
  return s;
}

Scene withShading(Scene s, Shading shading) {
  s.render.shading = shading;
  return s;
}

// A sphere in front of a torus, partly hiding it (two objects, overlapping on the screen); the torus has two
// parts (triangle ids continue across them).
Scene overlapping(Shading shading) {
  Scene s = withShading(baseScene(), shading);
  Object torus = objectOf(mesh(makeTorus(1.0f, 0.3f, 40, 20)));
  torus.parts.push_back({mesh(makeSphere(0.25f, 16, 8)), 1});
  torus.transform.rotateDegrees = {70.0f, 10.0f, 0.0f};
  Object ball = objectOf(mesh(makeSphere(0.5f, 32, 16)), 1);
  ball.transform.translate = {0.35f, 0.1f, 0.9f};
  s.objects = {torus, ball};
  return s;
}

struct Case {
  std::string name;
  Scene scene;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  const char* names[] = {"flat", "gouraud", "phong"};
  for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
    const std::string mode = names[static_cast<int>(shading)];
    Scene sphere = withShading(baseScene(), shading);
    sphere.objects = {objectOf(mesh(makeSphere(1.0f, 40, 20)))};
    out.push_back({"sphere_perspective_" + mode, sphere});

    Scene ortho = withShading(baseScene(), shading);
    ortho.objects = {objectOf(mesh(makeTorus(1.0f, 0.35f, 48, 24)))};
    ortho.objects[0].transform.rotateDegrees = {60.0f, 0.0f, 20.0f};
    ortho.camera.projection = Projection::Orthographic;
    ortho.camera.height = 3.0f;
    out.push_back({"torus_orthographic_" + mode, ortho});

    Scene intrinsics = withShading(baseScene(), shading);
    intrinsics.objects = {objectOf(mesh(makeTorus(1.0f, 0.35f, 48, 24)))};
    intrinsics.objects[0].transform.rotateDegrees = {50.0f, 30.0f, 0.0f};
    intrinsics.camera.intrinsics = CameraIntrinsics{90.0f, 85.0f, 47.0f, 36.5f};
    intrinsics.camera.convention = CameraConvention::OpenCV;
    glm::mat4 pose = glm::translate(glm::mat4(1.0f), glm::vec3(0.2f, -0.3f, 3.4f));
    pose = glm::rotate(pose, glm::radians(180.0f), glm::vec3(1, 0, 0));  // OpenCV looks down +Z: toward the origin
    intrinsics.camera.worldFromCamera = glm::rotate(pose, glm::radians(8.0f), glm::vec3(0, 1, 0));
    out.push_back({"torus_intrinsics_" + mode, intrinsics});

    out.push_back({"overlapping_" + mode, overlapping(shading)});

    // Nothing culled, back faces lit from behind with their own material: the torus shows its inside.
    Scene twoSided = overlapping(shading);
    twoSided.render.cull = CullMode::None;
    twoSided.render.twoSided = true;
    twoSided.objects[0].backMaterial = 1;
    twoSided.objects[0].transform.rotateDegrees = {20.0f, 10.0f, 0.0f};
    out.push_back({"two_sided_cull_none_" + mode, twoSided});

    // Culling front faces: the far side of each object.
    Scene front = overlapping(shading);
    front.render.cull = CullMode::Front;
    out.push_back({"cull_front_" + mode, front});

    // A floor running under the camera and behind it: its triangles are cut by the near plane, into fans.
    Scene clipped = withShading(baseScene(), shading);
    Object floor = objectOf(mesh(makePlane(12.0f, 6)));
    floor.transform.translate = {0.0f, -0.4f, 0.0f};
    clipped.objects = {floor, objectOf(mesh(makeSphere(0.4f, 24, 12)), 1)};
    clipped.camera.position = {0.0f, 0.0f, 2.0f};
    clipped.camera.target = {0.0f, -0.3f, 0.0f};
    clipped.camera.near = 0.5f;
    out.push_back({"clipped_floor_" + mode, clipped});

    // The near plane through a sphere: its front cap cut away, the triangles around the hole cut into fans
    // (whose later pieces show), the inside seen through it.
    Scene cut = withShading(baseScene(), shading);
    cut.objects = {objectOf(mesh(makeSphere(1.0f, 40, 20)))};
    cut.objects[0].backMaterial = 1;
    cut.render.cull = CullMode::None;
    cut.render.twoSided = true;
    cut.camera.position = {0.3f, 0.4f, 2.55f};  // 2.6 from the centre: the front at 1.6, cut at 1.9
    cut.camera.fovy = 60.0f;
    cut.camera.near = 1.9f;
    out.push_back({"near_plane_through_a_sphere_" + mode, cut});

    // Textured: a sphere with coordinates and a diffuse map.
    Scene textured = withShading(baseScene(), shading);
    std::vector<std::uint32_t> texels(16 * 16);
    for (std::size_t i = 0; i < texels.size(); ++i) texels[i] = 0xFF000000u | static_cast<std::uint32_t>(i * 2654435761u >> 8);
    textured.materials[0].diffuseMap.path = "noise";
    textured.materials[0].diffuseMap.texture = std::make_shared<Texture>("noise", 16, 16, texels);
    textured.objects = {objectOf(mesh(makeSphere(1.0f, 32, 16, true)))};
    out.push_back({"textured_sphere_" + mode, textured});
  }
  Scene screen = overlapping(Shading::Phong);
  screen.render.interpolation = Interpolation::Screen;
  out.push_back({"screen_interpolation_phong", screen});
  Scene raw = overlapping(Shading::Phong);
  raw.render.normalize = false;
  out.push_back({"no_normalize_phong", raw});
  return out;
}

RenderOptions tiled(int threads) { return {Rasterizer::Tiled, threads, std::nullopt}; }
const RenderOptions kScanline{Rasterizer::Scanline, 1, std::nullopt};

// Renders `scene` with geometry and checks it against renderAovs' `reference`, and the colours against the
// same renderer's frame without geometry.
void expectAovGeometry(const Scene& scene, const RenderOptions& options, const AovBuffers& reference) {
  const std::size_t n = static_cast<std::size_t>(W) * H;
  Renderer renderer(scene, options);
  const std::vector<std::uint8_t> colours = renderer.render().rgb;
  Buffers b(n);
  for (int frame = 0; frame < 2; ++frame) {  // the second frame reuses every buffer
    SCOPED_TRACE(frame);
    EXPECT_EQ(renderer.render(b.outputs()).rgb, colours) << "asking for geometry changed the colours";
    EXPECT_TRUE(sameBits(b.viewDepth, reference.viewDepth)) << differing(b.viewDepth, reference.viewDepth) << " viewDepth";
    EXPECT_TRUE(sameBits(b.objectId, reference.objectId)) << differing(b.objectId, reference.objectId) << " objectId";
    EXPECT_TRUE(sameBits(b.triangleId, reference.triangleId)) << differing(b.triangleId, reference.triangleId) << " triangleId";
    EXPECT_TRUE(sameBits(b.normal, reference.normal)) << differing(b.normal, reference.normal) << " normal";
    EXPECT_TRUE(sameBits(b.windowDepth, reference.depth)) << differing(b.windowDepth, reference.depth) << " depth";
  }
  // renderInto, into padded rows: the same colours and geometry.
  const std::size_t rowBytes = 3 * W + 5;
  std::vector<std::uint8_t> rows(rowBytes * H, 0x5A);
  Buffers c(n);
  renderer.renderInto(rows, rowBytes, c.outputs());
  for (int y = 0; y < H; ++y)
    EXPECT_EQ(0, std::memcmp(&rows[y * rowBytes], &colours[3 * W * y], 3 * W)) << "row " << y;
  EXPECT_TRUE(sameBits(c.normal, reference.normal) && sameBits(c.viewDepth, reference.viewDepth));
}

}  // namespace

// The matrix: every case, the scanline frame and the tiled one with 1, 2 and 3 threads.
TEST(GeometryOutputs, EqualRenderAovsBitForBit) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const AovBuffers reference = renderAovs(c.scene);
    std::size_t covered = 0;
    for (std::uint8_t v : reference.covered) covered += v;
    ASSERT_GT(covered, static_cast<std::size_t>(W) * H / 10) << "the scene shows something";
    ASSERT_LT(covered, static_cast<std::size_t>(W) * H) << "and some background";
    {
      SCOPED_TRACE("scanline");
      expectAovGeometry(c.scene, kScanline, reference);
    }
    for (int threads : {1, 2, 3}) {
      SCOPED_TRACE("tiled, threads " + std::to_string(threads));
      expectAovGeometry(c.scene, tiled(threads), reference);
    }
  }
}

// Multisampled frames: the colours are the resolve of the samples, the geometry still the one-sample
// frame's — renderAovs' (which ignores render.samples) — for both rasterizers.
TEST(GeometryOutputs, MultisampledFramesWriteTheOneSampleGeometry) {
  for (int samples : {4, 16}) {
    for (Shading shading : {Shading::Flat, Shading::Phong}) {
      Scene s = overlapping(shading);
      s.render.samples = samples;
      SCOPED_TRACE(std::to_string(samples) + " samples, shading " + std::to_string(static_cast<int>(shading)));
      const AovBuffers reference = renderAovs(s);
      for (const RenderOptions& options : {kScanline, tiled(1), tiled(3)}) {
        SCOPED_TRACE(options.rasterizer == Rasterizer::Scanline ? "scanline" : "tiled");
        expectAovGeometry(s, options, reference);
      }
    }
  }
}

// What "the one-sample frame's" means where it shows: a triangle far smaller than a pixel around one pixel's
// centre, between the 4× samples (all at least 0.39 pixel from it). The colour image has no trace of it (no
// sample covers it), the geometry has it at that pixel and nowhere else, at its distance.
TEST(GeometryOutputs, ASliverBetweenTheSamplesIsInTheGeometryNotInTheColours) {
  Scene s;
  s.image.width = 32;
  s.image.height = 32;
  s.camera.specified = true;
  s.camera.projection = Projection::Orthographic;
  s.camera.height = 32.0f;  // one world unit per pixel, the image centre at the origin
  s.camera.position = {0.0f, 0.0f, 5.0f};
  s.materials = {defaultMaterial()};
  s.materials[0].emission = glm::vec3(1.0f);
  auto sliver = std::make_shared<Mesh>();
  // Around the centre of pixel (10, 20): x = 10.5 − 16, y = 16 − 20.5 in world units; radius 0.15 pixel.
  const glm::vec3 c{-5.5f, -4.5f, 0.0f};
  sliver->positions = {c + glm::vec3(-0.15f, -0.1f, 0), c + glm::vec3(0.15f, -0.1f, 0), c + glm::vec3(0, 0.15f, 0)};
  sliver->normals = {glm::vec3(0, 0, 1), glm::vec3(0, 0, 1), glm::vec3(0, 0, 1)};
  sliver->indices = {0, 1, 2};
  s.objects = {objectOf(sliver)};
  s.render.samples = 4;
  for (const RenderOptions& options : {kScanline, tiled(2)}) {
    SCOPED_TRACE(options.rasterizer == Rasterizer::Scanline ? "scanline" : "tiled");
    Renderer renderer(s, options);
    std::vector<float> viewDepth(32 * 32);
    std::vector<std::uint32_t> objectId(32 * 32);
    const Image& image = renderer.render({viewDepth, objectId, {}, {}, {}});
    for (std::size_t i = 0; i < 32 * 32; ++i) {
      SCOPED_TRACE(i);
      EXPECT_EQ(image.rgb[3 * i], 0) << "no sample covers the sliver";
      if (i == 20 * 32 + 10) {
        EXPECT_EQ(objectId[i], 0u);
        EXPECT_NEAR(viewDepth[i], 5.0f, 1e-5f);
      } else {
        EXPECT_EQ(objectId[i], kNoId);
        EXPECT_EQ(viewDepth[i], std::numeric_limits<float>::infinity());
      }
    }
  }
}

// Where the two rasterizers' depth tests can disagree: two coplanar planes of different triangulations, whose
// window depths at a pixel centre differ only by float rounding (z-fighting). The reference keeps one, the
// tiled frame may keep the other (expected-differences.md §10); then its geometry is its own triangle's — the
// one its colour image shows, each plane being one colour — with exactly the values renderAovs gives that
// triangle when the other plane is out of the way.
TEST(GeometryOutputs, CoplanarSurfacesGetTheTriangleTheTiledColoursShow) {
  Scene s = baseScene();
  s.image.width = 200;
  s.image.height = 150;
  s.lights.clear();
  for (Material& m : s.materials) m.ambient = m.diffuse = m.specular = glm::vec3(0.0f);
  s.materials[0].emission = {1.0f, 0.0f, 0.0f};
  s.materials[1].emission = {0.0f, 1.0f, 0.0f};
  s.objects = {objectOf(mesh(makePlane(4.0f, 5)), 0), objectOf(mesh(makePlane(4.0f, 7)), 1)};
  s.objects[1].transform.rotateDegrees = {0.0f, 17.0f, 0.0f};
  s.camera.position = {0.5f, 2.0f, 3.0f};
  const std::size_t n = 200 * 150;
  const AovBuffers reference = renderAovs(s);
  AovBuffers alone[2];  // each plane with the other moved out of view: its triangles' values everywhere
  for (int o = 0; o < 2; ++o) {
    Scene one = s;
    one.objects[1 - o].transform.translate = {100.0f, 0.0f, 0.0f};
    alone[o] = renderAovs(one);
  }
  Renderer renderer(s, tiled(2));
  Buffers b(n);
  const Image& image = renderer.render(b.outputs());
  std::size_t other = 0, covered = 0;
  for (std::size_t i = 0; i < n; ++i) {
    SCOPED_TRACE(i);
    const std::uint32_t o = b.objectId[i];
    if (o == kNoId) {
      EXPECT_EQ(reference.objectId[i], kNoId);
      continue;
    }
    ++covered;
    ASSERT_LT(o, 2u);
    EXPECT_EQ(image.rgb[3 * i + o], 255) << "the colour shows object " << o;
    EXPECT_EQ(image.rgb[3 * i + (1 - o)], 0);
    const AovBuffers& a = alone[o];
    EXPECT_EQ(b.triangleId[i], a.triangleId[i]);
    EXPECT_TRUE(std::memcmp(&b.viewDepth[i], &a.viewDepth[i], 4) == 0 && std::memcmp(&b.normal[i], &a.normal[i], 12) == 0 &&
                std::memcmp(&b.windowDepth[i], &a.depth[i], 4) == 0);
    if (o == reference.objectId[i]) continue;
    ++other;
    EXPECT_NEAR(b.windowDepth[i], reference.depth[i], 8.0f / (1 << 24)) << "only rounding between the two depths";
  }
  // Measured: 963 of 21 799 covered pixels; the reference's frame agrees with renderAovs everywhere.
  EXPECT_GT(covered, n / 2);
  EXPECT_GT(other, 0u) << "the case this test is about happened";
  EXPECT_LT(other, covered / 10);
  Renderer reference2(s, kScanline);
  Buffers r(n);
  reference2.render(r.outputs());
  EXPECT_TRUE(sameBits(r.objectId, reference.objectId) && sameBits(r.viewDepth, reference.viewDepth));
}

// Only what is asked for is written; the ids alone (no surface to interpolate) are those of the full set.
TEST(GeometryOutputs, OnlyTheSpansGivenAreWritten) {
  const Scene s = overlapping(Shading::Phong);
  const AovBuffers reference = renderAovs(s);
  for (const RenderOptions& options : {kScanline, tiled(2)}) {
    SCOPED_TRACE(options.rasterizer == Rasterizer::Scanline ? "scanline" : "tiled");
    Renderer renderer(s, options);
    Buffers b(static_cast<std::size_t>(W) * H);
    renderer.render({{}, b.objectId, b.triangleId, {}, {}});
    EXPECT_TRUE(sameBits(b.objectId, reference.objectId));
    EXPECT_TRUE(sameBits(b.triangleId, reference.triangleId));
    EXPECT_EQ(b.viewDepth, std::vector<float>(b.viewDepth.size(), 0.5f));
    EXPECT_EQ(b.normal, std::vector<glm::vec3>(b.normal.size(), glm::vec3(0.5f)));
  }
}

// A span neither empty nor of width × height elements: phong::Error (Usage), and neither the colours nor any
// span is written.
TEST(GeometryOutputs, ASpanOfTheWrongSizeIsAnErrorAndWritesNothing) {
  const Scene s = overlapping(Shading::Phong);
  const std::size_t n = static_cast<std::size_t>(W) * H;
  for (const RenderOptions& options : {kScanline, tiled(2)}) {
    Renderer renderer(s, options);
    for (std::size_t size : {n - 1, n + 1}) {
      Buffers good(n), bad(size);
      std::vector<std::uint8_t> rgb(3 * n, 0x33);
      GeometryOutputs outputs = good.outputs();
      outputs.triangleId = bad.triangleId;  // the others are right
      try {
        renderer.renderInto(rgb, 0, outputs);
        ADD_FAILURE() << "a span of " << size << " elements was accepted";
      } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::Usage);
        EXPECT_NE(e.message().find(std::to_string(size)), std::string::npos) << e.message();
      }
      EXPECT_EQ(rgb, std::vector<std::uint8_t>(3 * n, 0x33));
      EXPECT_EQ(good.viewDepth, Buffers(n).viewDepth);
      EXPECT_EQ(good.objectId, Buffers(n).objectId);
      EXPECT_EQ(bad.triangleId, Buffers(size).triangleId);
      EXPECT_THROW(renderer.render({{}, {}, {}, bad.normal, {}}), Error);
      EXPECT_EQ(bad.normal, Buffers(size).normal);
    }
  }
}
