// The pipeline stages: the vertex stage's normal transform, homogeneous clipping, the facing test, and whole
// renders of geometry that crosses the near plane or reaches far outside the view.
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <set>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "phong/render.h"
#include "pipeline/clip.h"
#include "pipeline/vertex_stage.h"
#include "pipeline/viewport.h"

using namespace phong;
using namespace phong::pipeline;

namespace {

ClipVertex cv(float x, float y, float z, float w, float attr) {
  ClipVertex v{};
  v.pClip = {x, y, z, w};
  v.v.pWorld = {attr, 0, 0};
  return v;
}

}  // namespace

// Non-uniform scale: the world normal must be the ellipsoid's analytic normal, ∇((x/a)²+(y/b)²+(z/c)²) ∝
// (x/a², y/b², z/c²) at the world point, which the model matrix itself would get wrong.
TEST(VertexStage, NonUniformScaleKeepsNormalsPerpendicular) {
  const Mesh sphere = makeSphere(1.0f, 24, 12);
  Transform t;
  t.scale = {1.0f, 3.0f, 0.5f};
  t.rotateDegrees = {0.0f, 30.0f, 0.0f};
  const glm::mat4 worldFromObject = t.worldFromObject();
  std::vector<ClipVertex> out;
  transformVertices(sphere.positions, sphere.normals, worldFromObject, glm::mat4(1.0f), out);
  const glm::mat4 objectFromWorld = glm::inverse(worldFromObject);
  double worstWithModelMatrix = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    // The analytic normal: the gradient of the implicit function, in world space.
    const glm::vec3 pObj = glm::vec3(objectFromWorld * glm::vec4(out[i].v.pWorld, 1.0f));
    const glm::vec3 gradObj = pObj;  // of |p|² = 1 on the unit sphere
    const glm::vec3 expected = glm::normalize(glm::transpose(glm::mat3(objectFromWorld)) * gradObj);
    EXPECT_NEAR(glm::length(out[i].v.nWorld), 1.0f, 1e-5f);
    EXPECT_GT(glm::dot(out[i].v.nWorld, expected), 1.0f - 1e-5f) << "vertex " << i;
    const glm::vec3 wrong = glm::normalize(glm::mat3(worldFromObject) * sphere.normals[i]);
    worstWithModelMatrix = std::max(worstWithModelMatrix, 1.0 - glm::dot(wrong, expected));
  }
  EXPECT_GT(worstWithModelMatrix, 0.1);  // the test would catch the model-matrix mistake
}

// transformVertex against the same transform in double: the reference's fused form is the vertex stage,
// to within float rounding.
TEST(VertexStage, TransformMatchesDoublePrecision) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  Transform tr;
  tr.translate = {0.5f, -1.0f, 2.0f};
  tr.rotateDegrees = {20.0f, 40.0f, -10.0f};
  tr.scale = {1.5f, 0.5f, 2.0f};
  const glm::mat4 M = tr.worldFromObject();
  const glm::mat4 C = glm::perspective(glm::radians(50.0f), 1.5f, 0.1f, 30.0f) *
                      glm::lookAt(glm::vec3(0, 1, 8), glm::vec3(0), glm::vec3(0, 1, 0));
  const VertexTransform t = makeVertexTransform(M, C);
  const glm::dmat4 Md(M), Cd(C);
  const glm::dmat3 Nd = glm::transpose(glm::inverse(glm::dmat3(Md)));
  for (int i = 0; i < 1000; ++i) {
    const glm::vec3 p(u(rng), u(rng), u(rng));
    const glm::vec3 n = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0.01f));
    const ClipVertex v = transformVertex(t, p, n);
    const glm::dvec4 wd = Md * glm::dvec4(glm::dvec3(p), 1.0);
    const glm::dvec4 cd = Cd * wd;
    const glm::dvec3 nd = glm::normalize(Nd * glm::dvec3(n));
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(v.v.pWorld[k], wd[k], 1e-5 * (1 + std::abs(wd[k])));
      EXPECT_NEAR(v.v.nWorld[k], nd[k], 1e-6);
    }
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(v.pClip[k], cd[k], 1e-5 * (1 + std::abs(cd[k])));
  }
}




TEST(Clip, InsideIsUntouched) {
  ClippedPolygon p;
  EXPECT_EQ(clipTriangle(cv(0, 0, 0, 1, 0), cv(0.5f, 0, 0, 1, 1), cv(0, 0.5f, 0, 1, 2), 64.0f, p),
            ClipResult::Inside);
  EXPECT_EQ(p.count, 3);
  EXPECT_EQ(p.v[1].pClip.x, 0.5f);
}

TEST(Clip, EntirelyBehindTheNearPlaneIsOutside) {
  ClippedPolygon p;
  // z < −w for all three.
  EXPECT_EQ(clipTriangle(cv(0, 0, -2, 1, 0), cv(1, 0, -3, 1, 0), cv(0, 1, -2.5f, 1, 0), 64.0f, p),
            ClipResult::Outside);
  EXPECT_EQ(p.count, 0);
}

// One vertex behind the near plane: a quadrilateral whose new vertices lie on z = −w, with attributes
// interpolated linearly in clip space.
TEST(Clip, OneVertexBehindGivesAQuad) {
  ClippedPolygon p;
  const ClipVertex a = cv(0, 0, 0, 1, 0), b = cv(0.5f, 0, 0, 1, 10), c = cv(0, 0, -3, 1, 20);  // c: z=−3 < −1
  ASSERT_EQ(clipTriangle(a, b, c, 64.0f, p), ClipResult::Clipped);
  ASSERT_EQ(p.count, 4);
  int onPlane = 0;
  for (int i = 0; i < p.count; ++i) {
    EXPECT_GE(p.v[i].pClip.z + p.v[i].pClip.w, -1e-6f);
    if (std::abs(p.v[i].pClip.z + p.v[i].pClip.w) < 1e-6f) {
      ++onPlane;
      // Along a–c (attr 0→20) and b–c (attr 10→20) the plane z = −1 is at t = 1/3.
      const float attr = p.v[i].v.pWorld.x;
      EXPECT_TRUE(std::abs(attr - 20.0f / 3.0f) < 1e-4f || std::abs(attr - (10.0f + 10.0f / 3.0f)) < 1e-4f) << attr;
    }
  }
  EXPECT_EQ(onPlane, 2);
}

// Two triangles sharing an edge that crosses the near plane produce bit-identical new vertices on it.
TEST(Clip, SharedEdgeIsCutIdentically) {
  const ClipVertex a = cv(-0.3f, 0.1f, 0.2f, 1.0f, 1), b = cv(0.7f, -0.2f, -4.0f, 0.9f, 2);  // the shared edge
  const ClipVertex c = cv(0.5f, 0.8f, 0.1f, 1.0f, 3), d = cv(-0.6f, -0.9f, 0.3f, 1.1f, 4);
  ClippedPolygon p, q;
  clipTriangle(a, b, c, 64.0f, p);
  clipTriangle(b, a, d, 64.0f, q);  // the edge in the other direction
  std::set<std::tuple<float, float, float, float>> fromP, fromQ;
  for (int i = 0; i < p.count; ++i) fromP.insert({p.v[i].pClip.x, p.v[i].pClip.y, p.v[i].pClip.z, p.v[i].pClip.w});
  for (int i = 0; i < q.count; ++i) fromQ.insert({q.v[i].pClip.x, q.v[i].pClip.y, q.v[i].pClip.z, q.v[i].pClip.w});
  int shared = 0;
  for (const auto& v : fromP) shared += fromQ.count(v);
  EXPECT_EQ(shared, 2);  // a and the new vertex on a–b
}

TEST(Clip, NonFiniteVerticesAreDropped) {
  ClippedPolygon p;
  EXPECT_EQ(clipTriangle(cv(0, 0, 0, 1, 0), cv(NAN, 0, 0, 1, 0), cv(0, 1, 0, 1, 0), 64.0f, p), ClipResult::Outside);
  EXPECT_EQ(clipTriangle(cv(0, 0, 0, 1, 0), cv(INFINITY, 0, 0, 1, 0), cv(0, 1, 0, 1, 0), 64.0f, p),
            ClipResult::Outside);
}

TEST(Viewport, FacingFollowsOpenGL) {
  // Counter-clockwise in NDC (y up) is front; it has negative area in raster space (y down).
  const glm::vec4 a{0, 0, 0, 1}, b{0.5f, 0, 0, 1}, c{0, 0.5f, 0, 1};
  EXPECT_EQ(clipSpaceFacing(a, b, c), 1);
  EXPECT_EQ(clipSpaceFacing(a, c, b), -1);
  const ClipVertex va{a, {}}, vb{b, {}}, vc{c, {}};
  EXPECT_LT(signedArea2(toScreen(va, 100, 100), toScreen(vb, 100, 100), toScreen(vc, 100, 100)), 0);
  // Scaling the homogeneous coordinates by different positive w changes nothing.
  EXPECT_EQ(clipSpaceFacing(a * 2.0f, b * 0.5f, c * 3.0f), 1);
}

namespace {

// A camera 1 above an endless floor (y = 0, far beyond the far plane and behind the camera), looking
// horizontally: the floor's triangles cross the near plane.
Scene floorScene() {
  Scene s;
  s.image.width = 120;
  s.image.height = 90;
  s.image.background = {0, 0, 1};
  s.camera.specified = true;
  s.camera.position = {0, 1, 0};
  s.camera.target = {0, 1, -1};
  s.camera.fovy = 60;
  s.camera.near = 0.1f;
  s.camera.far = 50;
  s.render.cull = CullMode::None;
  Material m;
  m.emission = {1, 0, 0};
  m.ambient = m.diffuse = {0, 0, 0};
  s.materials = {m};
  Object o;
  o.name = "floor";
  o.parts.push_back({std::make_shared<Mesh>(makePlane(400.0f, 3)), 0});
  s.objects.push_back(o);
  return s;
}

}  // namespace

// Every pixel below the horizon (where the ray hits the floor nearer than the far plane) is drawn, every
// pixel above it is not, and nothing is NaN or out of place.
TEST(PipelineRender, TrianglesCrossingTheNearPlane) {
  const Scene s = floorScene();
  RenderStats stats;
  const Image image = renderScene(s, &stats);
  EXPECT_GT(stats.trianglesClipped, 0u);
  const double tanHalf = std::tan(glm::radians(30.0));
  int checked = 0;
  for (int y = 0; y < image.height; ++y) {
    const double ndcY = 1.0 - 2.0 * (y + 0.5) / image.height;
    const double dy = ndcY * tanHalf;  // the ray (dx, dy, −1) in view space
    // The floor is hit at view depth 1/−dy; drawn when that depth is before the far plane.
    const bool expectFloor = dy < 0 && 1.0 / -dy < s.camera.far;
    const bool nearHorizon = dy < 0 && std::abs(1.0 / -dy - s.camera.far) < 5.0;
    if (nearHorizon) continue;
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      ++checked;
      if (expectFloor)
        ASSERT_TRUE(p[0] == 255 && p[1] == 0 && p[2] == 0) << x << "," << y;
      else
        ASSERT_TRUE(p[0] == 0 && p[1] == 0 && p[2] == 255) << x << "," << y;
    }
  }
  EXPECT_GT(checked, 100 * 80);
}

// One triangle reaching a million units to every side: drawn over the whole image, exactly once per pixel.
TEST(PipelineRender, TriangleFarOutsideTheImage) {
  Scene s = floorScene();
  s.camera.position = {0, 0, 5};
  s.camera.target = {0, 0, 0};
  auto tri = std::make_shared<Mesh>();
  tri->positions = {{-1e6f, -1e6f, 0}, {3e6f, -1e6f, 0}, {-1e6f, 3e6f, 0}};
  tri->normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  tri->indices = {0, 1, 2};
  s.objects[0].parts = {{tri, 0}};
  RenderStats stats;
  const Image image = renderScene(s, &stats);
  EXPECT_EQ(stats.pixelsShaded, static_cast<std::uint64_t>(image.width * image.height));
  EXPECT_EQ(stats.fragments, stats.pixelsShaded);  // no pixel covered twice by the clipped polygon's fan
  for (int i = 0; i < image.width * image.height; ++i) ASSERT_EQ(image.rgb[i * 3], 255);
}

// Back-face culling per render.cull, decided as OpenGL does (counter-clockwise = front).
TEST(PipelineRender, CullModes) {
  Scene s = floorScene();
  s.camera.position = {0, 0, 5};
  s.camera.target = {0, 0, 0};
  auto tri = std::make_shared<Mesh>();
  tri->positions = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}};  // counter-clockwise seen from +Z: front
  tri->normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  tri->indices = {0, 1, 2};
  s.objects[0].parts = {{tri, 0}};
  RenderStats stats;
  s.render.cull = CullMode::Back;
  renderScene(s, &stats);
  EXPECT_GT(stats.pixelsShaded, 0u);
  s.render.cull = CullMode::Front;
  renderScene(s, &stats);
  EXPECT_EQ(stats.pixelsShaded, 0u);
  EXPECT_EQ(stats.trianglesCulled, 1u);
  s.render.cull = CullMode::None;
  renderScene(s, &stats);
  EXPECT_GT(stats.pixelsShaded, 0u);
}

// Watertightness through the whole pipeline: a finely subdivided plane, tilted in perspective and reaching
// past every side of the image, covers every pixel exactly once: no background pixel shows through, and
// the pixels covered over all triangles (before the depth test) add up to exactly the image.
TEST(PipelineRender, WatertightThroughThePipeline) {
  for (const float tilt : {0.0f, 30.0f, 55.0f}) {
    Scene s = floorScene();
    s.image.width = 173;
    s.image.height = 111;
    s.camera.position = {0.1f, 0.2f, 3};
    s.camera.target = {0, 0, 0};
    s.camera.far = 5000;
    s.objects[0].parts = {{std::make_shared<Mesh>(makePlane(2000.0f, 397)), 0}};
    s.objects[0].transform.rotateDegrees = {90.0f - tilt, 17.0f, 0.0f};
    RenderStats stats;
    const Image image = renderScene(s, &stats);
    SCOPED_TRACE(tilt);
    int background = 0;
    for (int i = 0; i < image.width * image.height; ++i) background += image.rgb[i * 3 + 2] == 255;
    EXPECT_EQ(background, 0);
    EXPECT_EQ(stats.fragments, static_cast<std::uint64_t>(image.width * image.height));
    EXPECT_EQ(stats.pixelsShaded, stats.fragments);
  }
}

// A vertex whose w is 0 (at the eye, reachable with a degenerate camera) projects to finite, bounded raster
// coordinates instead of converting NaN to an integer (undefined behaviour; found by fuzz_render).
TEST(Viewport, VertexAtTheEyeProjectsToBoundedCoordinates) {
  ClipVertex v{};
  v.pClip = {0.0f, 0.0f, 0.0f, 0.0f};
  const ScreenVertex s = toScreen(v, 640, 480);
  EXPECT_LE(std::abs(s.X), std::int64_t{1} << 30);
  EXPECT_LE(std::abs(s.Y), std::int64_t{1} << 30);
  v.pClip = {1.0f, -1.0f, 0.0f, 1e-40f};  // x/w = +inf, y/w = −inf
  const ScreenVertex t = toScreen(v, 640, 480);
  EXPECT_EQ(t.X, (std::int64_t{1} << 21) * 256);
  EXPECT_EQ(t.Y, (std::int64_t{1} << 21) * 256);
}
