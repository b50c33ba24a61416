// Whole renders against an independent per-pixel evaluation of the equation in double precision: for each
// pixel the test casts the ray through the pixel centre, intersects the plane, and computes N, L, R (or H),
// E, att and every term itself, without any of the renderer's code (not even lighting.h).
#include <cmath>
#include <memory>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "phong/render.h"

using namespace phong;

namespace {

struct D3 {
  double x, y, z;
  D3 operator+(D3 o) const { return {x + o.x, y + o.y, z + o.z}; }
  D3 operator-(D3 o) const { return {x - o.x, y - o.y, z - o.z}; }
  D3 operator*(double s) const { return {x * s, y * s, z * s}; }
  D3 operator*(D3 o) const { return {x * o.x, y * o.y, z * o.z}; }
};
double dot(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
D3 norm(D3 a) { return a * (1.0 / std::sqrt(dot(a, a))); }
D3 d3(glm::vec3 v) { return {v.x, v.y, v.z}; }

struct PlaneSetup {
  double yawDegrees;  // the plane (2·half × 2·half, centred at the origin) faces +Z rotated about Y by this
  double half = 2.0;
};

Scene planeScene(const PlaneSetup& setup, LightingModel model, Viewer viewer, Interpolation interp) {
  Scene s;
  s.image.width = 160;
  s.image.height = 120;
  s.image.background = {0.0f, 0.0f, 1.0f};
  s.camera.specified = true;
  s.camera.position = {0, 0, 5};
  s.camera.target = {0, 0, 0};
  s.camera.fovy = 45;
  s.camera.near = 0.5f;
  s.camera.far = 20;
  s.render.shading = Shading::Phong;
  s.render.lighting = model;
  s.render.viewer = viewer;
  s.render.interpolation = interp;
  s.render.cull = CullMode::None;
  s.globalAmbient = {0.1f, 0.1f, 0.1f};
  Light l;
  l.position = {0.6f, 0.8f, 1.5f};
  l.ambient = {0.05f, 0.05f, 0.05f};
  l.diffuse = {0.9f, 0.8f, 0.7f};
  l.specular = {1.0f, 1.0f, 1.0f};
  l.constantAttenuation = 0.5f;
  l.linearAttenuation = 0.2f;
  l.quadraticAttenuation = 0.1f;
  s.lights = {l};
  Material m;
  m.ambient = {0.3f, 0.2f, 0.1f};
  m.diffuse = {0.6f, 0.5f, 0.4f};
  m.specular = {0.7f, 0.7f, 0.7f};
  m.shininess = 20;
  m.emission = {0.02f, 0.0f, 0.01f};
  s.materials = {m};
  Object o;
  o.name = "plane";
  o.parts.push_back({std::make_shared<Mesh>(makePlane(static_cast<float>(2 * setup.half), 6)), 0});
  o.transform.rotateDegrees = {90.0f, static_cast<float>(setup.yawDegrees), 0.0f};
  s.objects.push_back(o);
  return s;
}

// Returns -1 for a pixel whose ray misses the plane, +1 for a hit, with the expected RGB in `rgb`.
int expectedPixel(const Scene& s, const PlaneSetup& setup, double px, double py, double rgb[3]) {
  const double W = s.image.width, H = s.image.height;
  const double tanHalf = std::tan(s.camera.fovy * M_PI / 360.0);
  const D3 eye{0, 0, 5};
  const D3 dir{((px / W) * 2 - 1) * tanHalf * (W / H), (1 - (py / H) * 2) * tanHalf, -1.0};
  const double yaw = setup.yawDegrees * M_PI / 180.0;
  const D3 n{std::sin(yaw), 0, std::cos(yaw)}, u{std::cos(yaw), 0, -std::sin(yaw)};
  const double t = -dot(n, eye) / dot(n, dir);
  const D3 P = eye + dir * t;
  if (std::abs(dot(P, u)) >= setup.half || std::abs(P.y) >= setup.half) return -1;

  const Light& l = s.lights[0];
  const Material& m = s.materials[0];
  const D3 N = n;  // one-sided lighting: the plane's own normal, whichever side the eye is on
  const D3 E = s.render.viewer == Viewer::Local ? norm(eye - P) : D3{0, 0, 1};
  const D3 toLight = d3(l.position) - P;
  const double dist = std::sqrt(dot(toLight, toLight));
  const D3 L = toLight * (1.0 / dist);
  const double att = 1.0 / (l.constantAttenuation + l.linearAttenuation * dist + l.quadraticAttenuation * dist * dist);
  const double NL = dot(N, L);
  double f = 0;
  if (NL > 0) {
    if (s.render.lighting == LightingModel::Phong) {
      const D3 R = N * (2 * NL) - L;
      f = std::pow(std::max(dot(R, E), 0.0), m.shininess);
    } else if (s.render.lighting == LightingModel::BlinnPhong) {
      f = std::pow(std::max(dot(N, norm(L + E)), 0.0), m.shininess);
    }
  }
  const D3 I = d3(m.emission) + d3(s.globalAmbient) * d3(m.ambient) +
               (d3(l.ambient) * d3(m.ambient) + d3(l.diffuse) * d3(m.diffuse) * std::max(NL, 0.0) +
                d3(l.specular) * d3(m.specular) * f) *
                   att;
  rgb[0] = std::round(255 * std::clamp(I.x, 0.0, 1.0));
  rgb[1] = std::round(255 * std::clamp(I.y, 0.0, 1.0));
  rgb[2] = std::round(255 * std::clamp(I.z, 0.0, 1.0));
  return 1;
}

struct Comparison {
  int compared = 0, over = 0, maxDiff = 0, background = 0;
};

Comparison compare(const Scene& s, const PlaneSetup& setup) {
  const Image image = renderScene(s);
  Comparison c;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      double rgb[3], unused[3];
      const int hit = expectedPixel(s, setup, x + 0.5, y + 0.5, rgb);
      // Pixels next to the plane's border may be covered or not depending on sub-pixel snapping: skip them.
      bool border = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) border |= expectedPixel(s, setup, x + 0.5 + dx, y + 0.5 + dy, unused) != hit;
      if (border) continue;
      const std::uint8_t* p = image.pixel(x, y);
      if (hit < 0) {
        c.background += p[0] == 0 && p[1] == 0 && p[2] == 255;
        continue;
      }
      ++c.compared;
      int d = 0;
      for (int k = 0; k < 3; ++k) d = std::max(d, static_cast<int>(std::abs(p[k] - rgb[k])));
      c.maxDiff = std::max(c.maxDiff, d);
      c.over += d > 1;
    }
  return c;
}

}  // namespace

// A plane facing the camera: every pixel within 1/255 of the equation, for each model and viewer, and
// screen interpolation agrees with perspective because w is the same at every vertex.
TEST(RenderReference, PlaneFacingTheCamera) {
  const PlaneSetup setup{0.0};
  for (LightingModel model : {LightingModel::Phong, LightingModel::BlinnPhong, LightingModel::Lambert})
    for (Viewer viewer : {Viewer::Local, Viewer::Infinite})
      for (Interpolation interp : {Interpolation::Perspective, Interpolation::Screen}) {
        const Comparison c = compare(planeScene(setup, model, viewer, interp), setup);
        SCOPED_TRACE(testing::Message() << "model " << int(model) << " viewer " << int(viewer) << " interp " << int(interp));
        EXPECT_GT(c.compared, 10000);
        EXPECT_EQ(c.over, 0) << "max difference " << c.maxDiff;
        EXPECT_GT(c.background, 1000);
      }
}

// A plane turned 55° away: perspective-correct interpolation still matches the equation at every pixel;
// screen-space interpolation puts P in the wrong place and visibly does not.
TEST(RenderReference, TiltedPlanePerspectiveIsExactScreenIsNot) {
  const PlaneSetup setup{55.0};
  const Comparison persp =
      compare(planeScene(setup, LightingModel::Phong, Viewer::Local, Interpolation::Perspective), setup);
  EXPECT_GT(persp.compared, 5000);
  EXPECT_EQ(persp.over, 0) << "max difference " << persp.maxDiff;
  const Comparison screen =
      compare(planeScene(setup, LightingModel::Phong, Viewer::Local, Interpolation::Screen), setup);
  EXPECT_GT(screen.over, 500) << "max difference " << screen.maxDiff;
}
