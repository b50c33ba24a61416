// tests/conformance/test_analytic.cpp — phong's and Mesa's per-pixel images against an independent
// double-precision evaluation of the equation (docs/lighting.md), at sampled pixels.
//
// For each sampled pixel the test casts the ray through the pixel centre from the camera's settings (not its
// matrices), intersects the analytic surface (a sphere, with its exact normal P/r, or a plane) and evaluates
// every term of the equation itself, without lighting.h or the renderer. The renderers draw the same surface
// finely tessellated (a 256×128 sphere) with Phong shading. Samples are every second pixel in x and y whose
// ray and its neighbours' one pixel away all hit, and where the surface is not seen at a grazing angle
// (N·E >= 0.25), since there a facet and the true surface differ along the ray.
// Expected answer: every sample within 2/255 of the double-precision value, for phong and for Mesa.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <iterator>
#include <optional>

#include <gtest/gtest.h>

#include "gl_reference.h"
#include "oracle_instance.h"
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include "phong/render.h"
#include "scenes.h"

using namespace phong;

namespace {

struct D3 {
  double x = 0, y = 0, z = 0;
  D3() = default;
  D3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}
  explicit D3(const glm::vec3& v) : x(v.x), y(v.y), z(v.z) {}
  D3 operator+(D3 o) const { return {x + o.x, y + o.y, z + o.z}; }
  D3 operator-(D3 o) const { return {x - o.x, y - o.y, z - o.z}; }
  D3 operator-() const { return {-x, -y, -z}; }
  D3 operator*(double s) const { return {x * s, y * s, z * s}; }
  D3 operator*(D3 o) const { return {x * o.x, y * o.y, z * o.z}; }
};
double dot(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
D3 cross(D3 a, D3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double len(D3 a) { return std::sqrt(dot(a, a)); }
D3 unit(D3 a) { return a * (1.0 / len(a)); }

struct Hit {
  D3 P, N;
};

// The analytic surface: a sphere (centre, radius) or a square plane (centre, normal, in-plane axes, half size).
struct Surface {
  bool sphere = true;
  D3 centre;
  double radius = 1;
  D3 normal, u, v;
  double half = 1;

  std::optional<Hit> intersect(D3 origin, D3 dir) const {
    if (sphere) {
      const D3 oc = origin - centre;
      const double b = dot(oc, dir), c = dot(oc, oc) - radius * radius, disc = b * b - c;
      if (disc < 0) return std::nullopt;
      const double t = -b - std::sqrt(disc);
      if (t <= 0) return std::nullopt;
      const D3 P = origin + dir * t;
      return Hit{P, unit(P - centre)};
    }
    const double denom = dot(normal, dir);
    if (std::abs(denom) < 1e-12) return std::nullopt;
    const double t = dot(centre - origin, normal) / denom;
    if (t <= 0) return std::nullopt;
    const D3 P = origin + dir * t;
    if (std::abs(dot(P - centre, u)) >= half || std::abs(dot(P - centre, v)) >= half) return std::nullopt;
    return Hit{P, normal};
  }
};

// The ray through pixel (px, py) (pixel units, y down) from the camera's look-at and fovy.
void cameraRay(const Scene& s, double px, double py, D3& origin, D3& dir) {
  const CameraSettings& c = s.camera;
  const double W = s.image.width, H = s.image.height;
  const double tanHalf = std::tan(c.fovy * M_PI / 360.0);
  const D3 eye(c.position), forward = unit(D3(c.target) - eye);
  const D3 right = unit(cross(forward, D3(c.up))), up = cross(right, forward);
  origin = eye;
  dir = unit(forward + right * (((px / W) * 2 - 1) * tanHalf * (W / H)) + up * ((1 - (py / H) * 2) * tanHalf));
}

// Where the equation itself jumps, a position or normal error of a few float ulps moves a pixel to the other
// side: samples this close to a discontinuity are not compared (and counted).
constexpr double kDiscontinuityBand = 1e-4;

// I at P with unit normal N, every term in double (docs/lighting.md), clamped and quantised. Returns false
// when P lies within kDiscontinuityBand of a step of the equation: a spot cone's edge (a step of
// cos(cutoff)^exponent) or, with shininess 0, N·L = 0 (a step of Ls·Ms).
bool equation(const Scene& s, const Material& m, D3 P, D3 N, double rgb[3]) {
  bool nearStep = false;
  const D3 eye(s.camera.position);
  const D3 E = s.render.viewer == Viewer::Local ? unit(eye - P) : unit(eye - D3(s.camera.target));
  D3 I = D3(m.emission) + D3(s.globalAmbient) * D3(m.ambient);
  for (const Light& l : s.lights) {
    D3 L;
    double att = 1;
    if (l.type == LightType::Directional) {
      L = unit(-D3(l.direction));
    } else {
      const D3 toLight = D3(l.position) - P;
      const double d = len(toLight);
      L = toLight * (1 / d);
      att = 1 / (l.constantAttenuation + l.linearAttenuation * d + l.quadraticAttenuation * d * d);
    }
    double spot = 1;
    if (l.type == LightType::Spot && l.spotCutoff != 180.0f) {
      const double cosAngle = dot(-L, unit(D3(l.spotDirection)));
      const double cosCutoff = std::cos(l.spotCutoff * M_PI / 180);
      spot = cosAngle >= cosCutoff ? std::pow(std::max(cosAngle, 0.0), l.spotExponent) : 0;
      nearStep = nearStep || std::abs(cosAngle - cosCutoff) < kDiscontinuityBand;
    }
    const double NL = dot(N, L);
    nearStep = nearStep || (m.shininess == 0 && s.render.lighting != LightingModel::Lambert &&
                            std::abs(NL) < kDiscontinuityBand);
    double f = 0;
    if (NL > 0 && s.render.lighting == LightingModel::Phong)
      f = std::pow(std::max(dot(N * (2 * NL) - L, E), 0.0), m.shininess);
    else if (NL > 0 && s.render.lighting == LightingModel::BlinnPhong)
      f = std::pow(std::max(dot(N, unit(L + E)), 0.0), m.shininess);
    I = I + (D3(l.ambient) * D3(m.ambient) + D3(l.diffuse) * D3(m.diffuse) * std::max(NL, 0.0) +
             D3(l.specular) * D3(m.specular) * f) *
                (att * spot);
  }
  rgb[0] = std::round(255 * std::clamp(I.x, 0.0, 1.0));
  rgb[1] = std::round(255 * std::clamp(I.y, 0.0, 1.0));
  rgb[2] = std::round(255 * std::clamp(I.z, 0.0, 1.0));
  return !nearStep;
}

struct Stats {
  int samples = 0, over = 0, maxDiff = 0, nearStep = 0;
  double sumDiff = 0;
};

Stats compareWithEquation(const Scene& s, const Surface& surface, const Material& m, const Image& image) {
  Stats st;
  for (int y = 0; y < image.height; y += 2)
    for (int x = 0; x < image.width; x += 2) {
      D3 origin, dir;
      bool allHit = true;
      for (int dy = -1; dy <= 1 && allHit; ++dy)
        for (int dx = -1; dx <= 1 && allHit; ++dx) {
          cameraRay(s, x + 0.5 + dx, y + 0.5 + dy, origin, dir);
          allHit = surface.intersect(origin, dir).has_value();
        }
      if (!allHit) continue;
      cameraRay(s, x + 0.5, y + 0.5, origin, dir);
      const Hit hit = *surface.intersect(origin, dir);
      if (dot(hit.N, -dir) < 0.25) continue;
      double rgb[3];
      if (!equation(s, m, hit.P, hit.N, rgb)) {
        ++st.nearStep;
        continue;
      }
      const std::uint8_t* p = image.pixel(x, y);
      int d = 0;
      for (int k = 0; k < 3; ++k) d = std::max(d, static_cast<int>(std::abs(p[k] - rgb[k])));
      ++st.samples;
      st.sumDiff += d;
      st.maxDiff = std::max(st.maxDiff, d);
      st.over += d > 2;
    }
  return st;
}

struct AnalyticCase {
  const char* name;
  Scene scene;
  Surface surface;
};

Material shinyMaterial(float shininess) {
  Material m;
  m.name = "analytic";
  m.ambient = {0.3f, 0.2f, 0.1f};
  m.diffuse = {0.6f, 0.5f, 0.4f};
  m.specular = {0.7f, 0.7f, 0.7f};
  m.shininess = shininess;
  m.emission = {0.02f, 0.0f, 0.01f};
  return m;
}

AnalyticCase sphereCase(const char* name, LightingModel model, Viewer viewer, std::vector<Light> lights,
                        float shininess) {
  Scene s = conformance::baseScene(200, 150);
  s.camera.position = {0.3f, 0.8f, 4.0f};
  s.render.shading = Shading::Phong;
  s.render.lighting = model;
  s.render.viewer = viewer;
  s.lights = std::move(lights);
  conformance::addObject(s, makeSphere(1.2f, 256, 128), conformance::addMaterial(s, shinyMaterial(shininess)));
  Surface surface;
  surface.sphere = true;
  surface.centre = {0, 0, 0};
  surface.radius = 1.2;
  return {name, s, surface};
}

Light point(glm::vec3 p, glm::vec3 att) {
  Light l;
  l.position = p;
  l.ambient = {0.05f, 0.05f, 0.05f};
  l.diffuse = {0.9f, 0.8f, 0.7f};
  l.constantAttenuation = att.x;
  l.linearAttenuation = att.y;
  l.quadraticAttenuation = att.z;
  return l;
}

std::vector<AnalyticCase> buildAnalyticCases() {
  std::vector<AnalyticCase> cases;
  cases.push_back(sphereCase("sphere_phong_point_attenuated", LightingModel::Phong, Viewer::Local,
                             {point({2.0f, 2.0f, 3.0f}, {0.5f, 0.2f, 0.05f})}, 20.0f));
  Light dir;
  dir.type = LightType::Directional;
  dir.direction = {-1.0f, -1.0f, -0.5f};
  dir.diffuse = {0.5f, 0.6f, 0.7f};
  Light spot = point({-1.5f, 2.5f, 2.5f}, {1.0f, 0.0f, 0.02f});
  spot.type = LightType::Spot;
  spot.spotDirection = {1.5f, -2.5f, -2.5f};
  spot.spotCutoff = 40.0f;
  spot.spotExponent = 8.0f;
  cases.push_back(sphereCase("sphere_blinn_infinite_directional_spot", LightingModel::BlinnPhong, Viewer::Infinite,
                             {dir, spot}, 40.0f));
  cases.push_back(sphereCase("sphere_lambert_three_lights", LightingModel::Lambert, Viewer::Local,
                             {point({2, 2, 3}, {1, 0, 0}), point({-3, 0, 2}, {1, 0.1f, 0}), dir}, 1.0f));
  cases.push_back(sphereCase("sphere_phong_shininess_128", LightingModel::Phong, Viewer::Local,
                             {point({1.0f, 1.5f, 3.0f}, {1, 0, 0})}, 128.0f));
  cases.push_back(sphereCase("sphere_blinn_shininess_0_attenuated", LightingModel::BlinnPhong, Viewer::Local,
                             {point({2.0f, 2.5f, 3.0f}, {1.0f, 0.05f, 0.02f})}, 0.0f));

  // A plane turned 50° away under a spot light, drawn as few large triangles: perspective-correct
  // interpolation must put every pixel's position where the ray hits it.
  Scene s = conformance::baseScene(200, 150);
  s.camera.position = {0, 0, 5};
  s.render.lighting = LightingModel::Phong;
  s.render.cull = CullMode::None;
  Light planeSpot = point({0.5f, 0.8f, 2.0f}, {0.5f, 0.2f, 0.1f});
  planeSpot.type = LightType::Spot;
  planeSpot.spotDirection = {-0.5f, -0.8f, -2.0f};
  planeSpot.spotCutoff = 60.0f;
  planeSpot.spotExponent = 4.0f;
  s.lights = {planeSpot};
  Transform t;
  t.rotateDegrees = {90.0f, 50.0f, 0.0f};
  conformance::addObject(s, makePlane(4.0f, 3), conformance::addMaterial(s, shinyMaterial(20.0f)), t);
  Surface plane;
  plane.sphere = false;
  const double yaw = 50.0 * M_PI / 180.0;
  plane.centre = {0, 0, 0};
  plane.normal = {std::sin(yaw), 0, std::cos(yaw)};
  plane.u = {std::cos(yaw), 0, -std::sin(yaw)};
  plane.v = {0, 1, 0};
  plane.half = 2.0;
  cases.push_back({"plane_tilted_spot_perspective", s, plane});
  return cases;
}

// The names, in the order buildAnalyticCases makes them: registering the tests must not build the 256×128
// spheres in every test process.
const char* const kAnalyticCaseNames[] = {"sphere_phong_point_attenuated",
                                          "sphere_blinn_infinite_directional_spot",
                                          "sphere_lambert_three_lights",
                                          "sphere_phong_shininess_128",
                                          "sphere_blinn_shininess_0_attenuated",
                                          "plane_tilted_spot_perspective"};

const std::vector<AnalyticCase>& analyticCases() {
  static const std::vector<AnalyticCase> cases = buildAnalyticCases();
  return cases;
}

class Analytic : public testing::TestWithParam<int> {};

TEST_P(Analytic, OursAndMesaMatchTheEquationInDouble) {
  const AnalyticCase& c = analyticCases()[GetParam()];
  ASSERT_STREQ(c.name, kAnalyticCaseNames[GetParam()]);
  const Material& m = c.scene.materials.back();
  for (Rasterizer rasterizer : {Rasterizer::Scanline, Rasterizer::Tiled}) {
    const char* who = rasterizer == Rasterizer::Scanline ? "scanline" : "tiled";
    RenderOptions options;
    options.rasterizer = rasterizer;
    const Stats ours = compareWithEquation(c.scene, c.surface, m, renderScene(c.scene, nullptr, options));
    std::printf("[analytic] %-40s %-8s: %d samples, max %d, mean %.3f, over %d (%d on a step, not compared)\n",
                c.name, who, ours.samples, ours.maxDiff, ours.samples ? ours.sumDiff / ours.samples : 0.0, ours.over,
                ours.nearStep);
    EXPECT_GT(ours.samples, 500);
    EXPECT_EQ(ours.over, 0) << who << ": max difference " << ours.maxDiff;
  }

  std::string why;
  oracle::GlReference* gl = conformance::glReference(&why);
  if (!gl) GTEST_FAIL() << "no OpenGL reference (Mesa llvmpipe through EGL; make deps installs it): " << why;
  const Stats mesa = compareWithEquation(c.scene, c.surface, m, gl->render(c.scene, oracle::Mode::Glsl));
  std::printf("[analytic] %-40s mesa    : %d samples, max %d, mean %.3f, over %d\n", c.name, mesa.samples, mesa.maxDiff,
              mesa.samples ? mesa.sumDiff / mesa.samples : 0.0, mesa.over);
  EXPECT_EQ(mesa.over, 0) << "Mesa (GLSL): max difference " << mesa.maxDiff;
}

// `interpolation: screen` is linear in screen space over the whole triangle (GLSL's noperspective; OpenGL 4.6
// section 13.7 adjusts clipped vertices so that this holds). A floor of two triangles under a 110° field of
// view, with a different normal at each corner, is compared at every covered pixel with P and N interpolated
// by screen-space barycentrics of the projected corners, in double, and the equation evaluated there.
// Expected answer: every pixel away from the triangles' edges within 2/255, for phong; for Mesa too while no
// vertex lies beyond its guard band (half size 2), see expected-differences.md for the larger floor.
class ScreenInterpolation : public testing::TestWithParam<float> {};

TEST_P(ScreenInterpolation, LinearInScreenSpaceOverTheWholeTriangle) {
  const float half = GetParam();
  const bool mesaClips = half > 2.2f;  // measured: Mesa 22.3 llvmpipe clips beyond about 1.75 viewport widths
  Scene s = conformance::baseScene(160, 120);
  s.camera.position = {0.0f, 1.0f, 2.5f};
  s.camera.fovy = 110.0f;
  s.camera.near = 0.3f;
  s.render.interpolation = Interpolation::Screen;
  s.render.cull = CullMode::None;
  s.lights = {point({0.3f, 0.25f, 0.8f}, {0.3f, 0.4f, 0.6f})};
  Mesh floor;
  floor.name = "floor";
  floor.positions = {{-half, -0.2f, -half}, {half, -0.2f, -half}, {half, -0.2f, half}, {-half, -0.2f, half}};
  floor.normals = {glm::normalize(glm::vec3(0.3f, 1.0f, 0.0f)), glm::normalize(glm::vec3(0.0f, 1.0f, 0.3f)),
                   glm::normalize(glm::vec3(-0.3f, 1.0f, 0.0f)), glm::normalize(glm::vec3(0.0f, 1.0f, -0.3f))};
  floor.indices = {0, 2, 1, 0, 3, 2};  // counter-clockwise seen from above
  s.render.normals = NormalMode::File;
  conformance::addObject(s, floor, conformance::addMaterial(s, shinyMaterial(24.0f)));
  const Material& m = s.materials.back();

  const CameraMatrices cam = resolveCamera(s);
  const glm::dmat4 clipFromWorld(cam.clipFromWorld);
  std::vector<glm::dvec2> raster;  // the corners in raster space (pixels, y down)
  for (const glm::vec3& p : floor.positions) {
    const glm::dvec4 c = clipFromWorld * glm::dvec4(glm::dvec3(p), 1.0);
    raster.push_back({(c.x / c.w + 1) * 0.5 * s.image.width, (1 - c.y / c.w) * 0.5 * s.image.height});
  }
  auto expected = [&](double px, double py, double rgb[3]) {
    for (std::size_t t = 0; t < floor.indices.size(); t += 3) {
      const std::uint32_t i0 = floor.indices[t], i1 = floor.indices[t + 1], i2 = floor.indices[t + 2];
      const glm::dvec2 a = raster[i0], b = raster[i1], c = raster[i2];
      const double area = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
      const double w1 = ((px - a.x) * (c.y - a.y) - (c.x - a.x) * (py - a.y)) / area;
      const double w2 = ((b.x - a.x) * (py - a.y) - (px - a.x) * (b.y - a.y)) / area;
      const double w0 = 1 - w1 - w2;
      const double margin = 0.02;  // away from the shared diagonal and the outline
      if (w0 < margin || w1 < margin || w2 < margin) continue;
      auto lerp3 = [&](const std::vector<glm::vec3>& v) {
        return D3(v[i0]) * w0 + D3(v[i1]) * w1 + D3(v[i2]) * w2;
      };
      (void)equation(s, m, lerp3(floor.positions), unit(lerp3(floor.normals)), rgb);  // no step here
      return true;
    }
    return false;
  };
  auto check = [&](const Image& image, const char* who, bool strict) {
    int samples = 0, over = 0, maxDiff = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        double rgb[3];
        if (!expected(x + 0.5, y + 0.5, rgb)) continue;
        const std::uint8_t* p = image.pixel(x, y);
        int d = 0;
        for (int k = 0; k < 3; ++k) d = std::max(d, static_cast<int>(std::abs(p[k] - rgb[k])));
        ++samples;
        maxDiff = std::max(maxDiff, d);
        over += d > 2;
      }
    std::printf("[analytic] screen_interpolation_floor_half_%.1f         %s: %d samples, max %d, over %d%s\n", half,
                who, samples, maxDiff, over, strict ? "" : " (Mesa clips: not asserted)");
    EXPECT_GT(samples, 3000) << who;
    if (strict) {
      EXPECT_EQ(over, 0) << who << ": max difference " << maxDiff;
    }
  };
  for (Rasterizer rasterizer : {Rasterizer::Scanline, Rasterizer::Tiled}) {
    RenderOptions options;
    options.rasterizer = rasterizer;
    check(renderScene(s, nullptr, options), rasterizer == Rasterizer::Scanline ? "scanline" : "tiled", true);
  }
  std::string why;
  oracle::GlReference* gl = conformance::glReference(&why);
  if (!gl) GTEST_FAIL() << "no OpenGL reference (Mesa llvmpipe through EGL; make deps installs it): " << why;
  check(gl->render(s, oracle::Mode::Glsl), "mesa", !mesaClips);
}

INSTANTIATE_TEST_SUITE_P(Floor, ScreenInterpolation, testing::Values(2.0f, 2.5f),
                         [](const testing::TestParamInfo<float>& info) {
                           return info.param > 2.2f ? std::string("BeyondMesasGuardBand") : std::string("InsideMesasGuardBand");
                         });

INSTANTIATE_TEST_SUITE_P(Equation, Analytic, testing::Range(0, static_cast<int>(std::size(kAnalyticCaseNames))),
                         [](const testing::TestParamInfo<int>& info) { return std::string(kAnalyticCaseNames[info.param]); });

}  // namespace
