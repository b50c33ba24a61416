// Where the model is evaluated: flat (per triangle), Gouraud (per vertex), Phong (per pixel).
#include <algorithm>
#include <memory>
#include <set>

#include <gtest/gtest.h>

#include "phong/render.h"

#include "lighting/lighting.h"

using namespace phong;

namespace {

Scene sphereScene(Shading shading, int segments, int rings, const Material& m, const Light& light) {
  Scene s;
  s.image.width = 200;
  s.image.height = 200;
  s.camera.specified = true;
  s.camera.position = {0, 0, 4};
  s.camera.fovy = 40;
  s.render.shading = shading;
  s.globalAmbient = {0, 0, 0};
  s.lights = {light};
  s.materials = {m};
  Object o;
  o.name = "sphere";
  o.parts.push_back({std::make_shared<Mesh>(makeSphere(1.0f, segments, rings)), 0});
  s.objects.push_back(o);
  return s;
}

std::set<std::uint32_t> colours(const Image& image) {
  std::set<std::uint32_t> c;
  for (std::size_t i = 0; i < image.rgb.size(); i += 3)
    c.insert(image.rgb[i] << 16 | image.rgb[i + 1] << 8 | image.rgb[i + 2]);
  return c;
}

int maxChannel(const Image& image) { return *std::max_element(image.rgb.begin(), image.rgb.end()); }

}  // namespace

// Flat: one colour per triangle. An octahedron has 8 faces, so at most 8 colours besides the background;
// Phong shading of the same object shows hundreds.
TEST(Shading, FlatIsConstantPerTriangle) {
  Material m;
  m.specular = {0.5f, 0.5f, 0.5f};
  m.shininess = 10;
  Light l;
  l.position = {0.5f, 0.5f, 10.0f};  // near the eye: every face the camera sees is lit, each differently
  l.linearAttenuation = 0.3f;
  Scene s = sphereScene(Shading::Flat, 4, 2, m, l);  // a 4×2 UV sphere is an octahedron
  s.objects[0].transform.rotateDegrees = {20, 30, 0};
  EXPECT_LE(colours(renderScene(s)).size(), 8u + 1u);
  EXPECT_GE(colours(renderScene(s)).size(), 3u + 1u);  // three faces face the camera, each lit differently
  s.render.shading = Shading::Phong;
  EXPECT_GT(colours(renderScene(s)).size(), 50u);
}

// Diffuse light only, on a finely tessellated sphere: interpolating colours (Gouraud) and interpolating
// normals (Phong) agree to within 2/255 everywhere.
TEST(Shading, GouraudAndPhongAgreeForDiffuseOnAFineSphere) {
  Material m;
  m.ambient = {0.1f, 0.1f, 0.1f};
  m.diffuse = {0.9f, 0.7f, 0.5f};
  Light l;
  l.type = LightType::Directional;
  l.direction = {-1, -1, -2};
  const Image g = renderScene(sphereScene(Shading::Gouraud, 256, 128, m, l));
  const Image p = renderScene(sphereScene(Shading::Phong, 256, 128, m, l));
  int maxDiff = 0;
  for (std::size_t i = 0; i < g.rgb.size(); ++i) maxDiff = std::max(maxDiff, std::abs(g.rgb[i] - p.rgb[i]));
  EXPECT_LE(maxDiff, 2);
}

// A coarse sphere with a tight highlight between vertices: Gouraud misses most of it (the highlight only
// exists where it is sampled, at vertices), Phong finds it at the pixel where R·E peaks.
TEST(Shading, PhongFindsTheHighlightGouraudMisses) {
  Material m;
  m.ambient = {0, 0, 0};
  m.diffuse = {0.3f, 0, 0};
  m.specular = {1, 1, 1};
  m.shininess = 100;
  Light l;
  l.position = {0, 0, 10};  // near the eye: the highlight is at the sphere's centre in the image
  Scene gs = sphereScene(Shading::Gouraud, 12, 6, m, l);
  Scene ps = sphereScene(Shading::Phong, 12, 6, m, l);
  // Turn the sphere so that no vertex sits at the highlight.
  gs.objects[0].transform.rotateDegrees = ps.objects[0].transform.rotateDegrees = {15, 15, 0};
  const Image g = renderScene(gs), p = renderScene(ps);
  // The green channel is specular only (the diffuse colour has none).
  auto maxGreen = [](const Image& im) {
    int best = 0;
    for (std::size_t i = 1; i < im.rgb.size(); i += 3) best = std::max(best, int(im.rgb[i]));
    return best;
  };
  EXPECT_GE(maxGreen(p), 240);
  EXPECT_LT(maxGreen(g), maxGreen(p) - 60);
  EXPECT_GE(maxChannel(p), maxChannel(g));
}

// Per-object overrides: one image, three shading modes.
TEST(Shading, PerObjectOverrides) {
  Material m;
  Light l;
  l.position = {0, 0, 10};
  Scene s = sphereScene(Shading::Phong, 4, 2, m, l);
  s.objects[0].shading = Shading::Flat;
  const std::size_t flat = colours(renderScene(s)).size();
  s.objects[0].shading.reset();
  const std::size_t phong = colours(renderScene(s)).size();
  EXPECT_LE(flat, 9u);
  EXPECT_GT(phong, 50u);
}

// Two-sided lighting (GL_LIGHT_MODEL_TWO_SIDE): a plane seen from behind is lit with its negated normal and
// its back material, so it looks exactly like the same plane turned toward the camera with that material.
// Without two-sided lighting its back is lit with the normal that points away: ambient terms only.
TEST(Shading, TwoSidedLighting) {
  for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
    SCOPED_TRACE(static_cast<int>(shading));
    Material front;  // never seen from the front in the flipped render
    front.diffuse = {0, 1, 0};
    Material back;
    back.ambient = {0.1f, 0.1f, 0.1f};
    back.diffuse = {0.8f, 0.3f, 0.1f};
    back.specular = {0.6f, 0.6f, 0.6f};
    back.shininess = 30;
    Light l;
    l.position = {0.3f, 0.4f, 3.0f};
    l.quadraticAttenuation = 0.05f;

    Scene facing = sphereScene(shading, 4, 2, back, l);
    facing.render.cull = CullMode::None;
    facing.objects[0].parts = {{std::make_shared<Mesh>(makePlane(2.0f, 8)), 0}};
    facing.objects[0].transform.rotateDegrees = {90, 0, 0};  // +Y turned to +Z: toward the camera

    // The same triangles with the other winding and negated normals: its back now faces the camera.
    auto reversed = std::make_shared<Mesh>(makePlane(2.0f, 8));
    for (std::size_t t = 0; t < reversed->indices.size(); t += 3)
      std::swap(reversed->indices[t + 1], reversed->indices[t + 2]);
    for (glm::vec3& n : reversed->normals) n = -n;
    Scene flipped = facing;
    flipped.materials = {front, back};
    flipped.objects[0].parts = {{reversed, 0}};
    flipped.objects[0].backMaterial = 1;
    flipped.render.twoSided = true;

    const Image a = renderScene(facing), b = renderScene(flipped);
    int maxDiff = 0;
    for (std::size_t i = 0; i < a.rgb.size(); ++i) maxDiff = std::max(maxDiff, std::abs(a.rgb[i] - b.rgb[i]));
    EXPECT_LE(maxDiff, 1);
    EXPECT_GT(maxChannel(a), 150);

    flipped.render.twoSided = false;  // one-sided: the back is unlit but for Ga·Ma with the front material
    const Image c = renderScene(flipped);
    EXPECT_EQ(c.pixel(100, 100)[1], lighting::quantize(0.0f * 0.2f + 0.0f));  // Ga is 0 here, La is 0
    EXPECT_EQ(maxChannel(c), 0);
  }
}
