// phong explain (include/phong/explain.h): the 8-bit value it reports is the rendered pixel, in every mode;
// its quantities are the ones an independent double-precision computation gives; its parts agree with
// each other (the terms add up, N_X is the interpolation of the edges' normals, the weights reproduce the
// Gouraud colour).
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "sanitizers.h"
#include <nlohmann/json.hpp>

#include <glm/geometric.hpp>

#include "phong/error.h"
#include "phong/explain.h"
#include "phong/lighting_models.h"
#include "phong/render.h"
#include "phong/scene_io.h"

#include "lighting/lighting.h"

using namespace phong;

namespace {

const RenderOptions kScanline{Rasterizer::Scanline, 1, std::nullopt};

void expectNear(const glm::vec3& a, const glm::dvec3& b, double tol, const char* what) {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

Scene smallDemo() {
  Scene s = demoScene();
  s.image.width = 96;
  s.image.height = 54;
  return s;
}

// Under the address sanitizer (make test-asan) every explained pixel costs a whole instrumented frame of each
// rasterizer: there the pixels are sampled twice as sparsely in each direction — that run looks for
// memory errors, which the same code paths show; the plain build checks every sampled pixel's values.
using phong::test::kSparser;  // tests/unit/sanitizers.h

// Every mode: the explanation's bytes are the reference renderer's bytes at the pixel, and the fast
// renderer's bytes it reports are the fast renderer's.
void expectExplainsImage(const Scene& scene, int plainStep) {
  const int step = plainStep * kSparser;
  const Image reference = renderScene(scene, nullptr, kScanline);
  const Image fast = renderScene(scene);
  int surfaces = 0;
  for (int y = 1; y < scene.image.height; y += step)
    for (int x = 2; x < scene.image.width; x += step) {
      const PixelExplanation e = explainPixel(scene, x, y);
      const std::uint8_t* p = reference.pixel(x, y);
      const std::uint8_t* q = fast.pixel(x, y);
      ASSERT_EQ(e.rgb8[0], p[0]) << x << "," << y;
      ASSERT_EQ(e.rgb8[1], p[1]) << x << "," << y;
      ASSERT_EQ(e.rgb8[2], p[2]) << x << "," << y;
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(e.rgb8Tiled[c], q[c]);
        ASSERT_LE(std::abs(int(e.rgb8Tiled[c]) - int(e.rgb8[c])), 1);
        ASSERT_EQ(e.rgb8[c], lighting::quantize(e.color[c]));
      }
      if (e.background) continue;
      ++surfaces;
      // The walk: the pixel centre lies within the span, t places it there, N_X interpolates the edges.
      EXPECT_LE(e.left.x, x + 0.5 + 1e-3);
      EXPECT_GE(e.right.x, x + 0.5 - 1e-3);
      const glm::vec3 nLeft = e.left.N * e.left.weight, nRight = e.right.N * e.right.weight;
      const glm::vec3 nx = (nLeft + (nRight - nLeft) * static_cast<float>(e.spanT)) / e.weight;
      expectNear(e.NX, nx, 1e-4, "N_X = lerp(N_left/w, N_right/w, t)·w");
      const glm::vec3 b = e.barycentric;
      EXPECT_NEAR(b.x + b.y + b.z, 1.0, 1e-5);
      const ShadingPointExplanation& pt = e.point;
      switch (e.shading) {
        case Shading::Phong:
        case Shading::Flat: {
          // The written colour is the clamped sum of the terms.
          EXPECT_EQ(e.color, pt.clamped);
          glm::vec3 sum = pt.emission + pt.globalAmbient;
          for (const LightExplanation& l : pt.lights) sum += l.ambient + l.diffuse + l.specular;
          expectNear(pt.sum, sum, 1e-5, "I = Me + Ga·Ma + Σ terms");
          if (e.shading == Shading::Phong && e.normalize) {
            EXPECT_NEAR(glm::length(pt.N), 1.0, 1e-5);
          }
          break;
        }
        case Shading::Gouraud: {
          // The colour is the interpolation of the vertex colours (the walk's value: within float rounding
          // of the barycentric one), and each vertex colour is its own evaluation, clamped.
          if (!e.clipped) {
            const glm::vec3 c = b.x * e.vertices[0].color + b.y * e.vertices[1].color + b.z * e.vertices[2].color;
            expectNear(e.color, c, 2e-3, "Σ barycentric·vertex colour");
            // vertexShading is in the order A, B, C: the same points, whose clamped sums are the colours.
            for (int i = 0; i < 3; ++i) {
              EXPECT_EQ(e.vertexShading[i].meshVertex, e.vertices[i].meshIndex);
              EXPECT_EQ(e.vertexShading[i].P, e.vertices[i].P);
              EXPECT_EQ(e.vertexShading[i].clamped, e.vertices[i].color);
            }
          }
          break;
        }
      }
    }
  // Some surface was explained: more than 5 pixels at the plain density (a quarter of them under ASan).
  EXPECT_GT(surfaces * kSparser * kSparser, 5);
}

}  // namespace

TEST(Explain, ReportsTheRenderedBytesInEveryMode) {
  for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong})
    for (LightingModel lighting : {LightingModel::Phong, LightingModel::BlinnPhong, LightingModel::Lambert})
      for (Interpolation interp : {Interpolation::Perspective, Interpolation::Screen}) {
        SCOPED_TRACE(testing::Message() << int(shading) << " " << int(lighting) << " " << int(interp));
        Scene s = smallDemo();
        s.render.shading = shading;
        s.render.lighting = lighting;
        s.render.interpolation = interp;
        for (Object& o : s.objects) o.shading.reset(), o.lighting.reset();
        expectExplainsImage(s, 9);
      }
}

TEST(Explain, ReportsTheRenderedBytesWithTwoSidedInfiniteViewerAndNoNormalize) {
  Scene s = smallDemo();
  s.render.twoSided = true;
  s.render.cull = CullMode::None;
  s.render.viewer = Viewer::Infinite;
  s.render.normalize = false;
  expectExplainsImage(s, 7);
}

// A point on a plane seen from above: every quantity against a double-precision computation from the
// camera, the light and the material alone.
TEST(Explain, QuantitiesMatchAnIndependentComputation) {
  const Scene s = parseScene(R"({
    "image": {"width": 80, "height": 60, "background": [0.1, 0.2, 0.3]},
    "camera": {"position": [0, 5, 0], "target": [0, 0, 0], "up": [0, 0, -1], "fovy": 45, "near": 1, "far": 10},
    "render": {"shading": "phong", "lighting": "phong"},
    "globalAmbient": [0.1, 0.1, 0.1],
    "lights": [{"type": "point", "position": [0.3, 2, 0.2], "ambient": [0.05, 0.05, 0.05],
                "diffuse": [0.9, 0.8, 0.7], "specular": [1, 1, 1],
                "constantAttenuation": 1, "linearAttenuation": 0.1, "quadraticAttenuation": 0.05}],
    "materials": {"m": {"ambient": [0.3, 0.2, 0.1], "diffuse": [0.6, 0.5, 0.4], "specular": [0.5, 0.5, 0.5],
                        "shininess": 20, "emission": [0.01, 0.02, 0.03]}},
    "objects": [{"mesh": {"primitive": "plane", "size": 6, "subdivisions": 3}, "material": "m"}]})",
                             "plane.json");
  const int px = 47, py = 26;
  const PixelExplanation e = explainPixel(s, px, py);
  ASSERT_FALSE(e.background);
  EXPECT_EQ(e.object, 0);
  EXPECT_EQ(e.shading, Shading::Phong);

  // The pixel centre's ray from the eye (gluPerspective, y down in raster space) meets y = 0 at P.
  const double W = 80, H = 60, t = std::tan(22.5 * M_PI / 180.0);
  const double nx = 2.0 * (px + 0.5) / W - 1.0, ny = 1.0 - 2.0 * (py + 0.5) / H;
  const glm::dvec3 eye(0, 5, 0), forward(0, -1, 0), right(1, 0, 0), up(0, 0, -1);
  const glm::dvec3 dir = forward + right * (nx * t * W / H) + up * (ny * t);
  const glm::dvec3 P = eye + dir * (5.0 / 1.0);  // dir.y = −1: 5 units down to y = 0
  const glm::dvec3 N(0, 1, 0), E = glm::normalize(eye - P);
  const glm::dvec3 toLight = glm::dvec3(0.3, 2, 0.2) - P;
  const double LV = glm::length(toLight);
  const glm::dvec3 L = toLight / LV;
  const double att = 1.0 / (1.0 + 0.1 * LV + 0.05 * LV * LV);
  const double NdotL = glm::dot(N, L);
  const glm::dvec3 R = 2.0 * NdotL * N - L;
  const double RdotE = glm::dot(R, E), f = std::pow(std::max(RdotE, 0.0), 20.0);
  const glm::dvec3 Ma(0.3, 0.2, 0.1), Md(0.6, 0.5, 0.4), Ms(0.5), Me(0.01, 0.02, 0.03);
  const glm::dvec3 ambient = att * glm::dvec3(0.05) * Ma, diffuse = att * glm::dvec3(0.9, 0.8, 0.7) * Md * NdotL,
                   specular = att * Ms * f;
  const glm::dvec3 sum = Me + glm::dvec3(0.1) * Ma + ambient + diffuse + specular;

  const ShadingPointExplanation& p = e.point;
  expectNear(p.P, P, 2e-4, "P");
  expectNear(p.N, N, 1e-5, "N");
  expectNear(p.E, E, 1e-4, "E");
  ASSERT_EQ(p.lights.size(), 1u);
  const LightExplanation& l = p.lights[0];
  expectNear(l.L, L, 1e-4, "L");
  EXPECT_NEAR(l.LV, LV, 2e-4);
  EXPECT_NEAR(l.att, att, 1e-5);
  EXPECT_NEAR(l.spot, 1.0, 0);
  EXPECT_NEAR(l.NdotL, NdotL, 1e-4);
  EXPECT_NEAR(l.NdotLClamped, NdotL, 1e-4);
  expectNear(l.R, R, 1e-4, "R");
  EXPECT_NEAR(l.RdotE, RdotE, 1e-4);
  EXPECT_NEAR(l.specularFactor, f, 2e-3 * f + 1e-6);
  expectNear(l.ambient, ambient, 1e-5, "I_la");
  expectNear(l.diffuse, diffuse, 1e-4, "I_ld");
  expectNear(l.specular, specular, 2e-3 * specular.x + 1e-5, "I_ls");
  expectNear(p.globalAmbient, glm::dvec3(0.1) * Ma, 1e-6, "I_ga");
  expectNear(p.emission, Me, 1e-7, "Me");
  expectNear(p.sum, sum, 2e-3 * specular.x + 1e-4, "I");
  for (int c = 0; c < 3; ++c)
    EXPECT_LE(std::abs(int(e.rgb8[c]) - int(std::lround(std::clamp(sum[c], 0.0, 1.0) * 255.0))), 1);
  // A flat plane: the vertex normals, the edges' normals and N_X are all the face normal.
  for (const VertexExplanation& v : e.vertices) expectNear(v.N, N, 1e-6, "N_A/N_B/N_C");
  expectNear(e.left.N, N, 1e-5, "N_A-B");
  expectNear(e.NXunit, N, 1e-5, "N_X");
  // Depth: OpenGL's window z of a point 5 units in front of the eye (n = 1, f = 10).
  const double zNdc = (10.0 + 1.0) / (10.0 - 1.0) - 2.0 * 10.0 * 1.0 / ((10.0 - 1.0) * 5.0);
  EXPECT_NEAR(e.depth, 0.5 * zNdc + 0.5, 1e-5);

  // Looking past the plane: background, with the background's bytes.
  Scene sky = s;
  sky.camera.target = glm::vec3(0, 5, -10);
  sky.camera.up = glm::vec3(0, 1, 0);
  const PixelExplanation b = explainPixel(sky, 40, 5);
  EXPECT_TRUE(b.background);
  EXPECT_EQ(b.rgb8, (std::array<std::uint8_t, 3>{26, 51, 77}));
  EXPECT_NE(explanationText(b).find("background"), std::string::npos);
}

TEST(Explain, ReportsTheRenderedBytesForEveryModel) {
  for (const LightingModelInfo& model : lightingModels())
    for (Shading shading : {Shading::Gouraud, Shading::Phong}) {
      SCOPED_TRACE(testing::Message() << model.name << " " << int(shading));
      Scene s = smallDemo();
      s.render.shading = shading;
      s.render.lighting = model.model;
      for (Object& o : s.objects) o.shading.reset(), o.lighting.reset();
      expectExplainsImage(s, 13);
    }
}

namespace {

// The plane of QuantitiesMatchAnIndependentComputation under `lighting`, its material with `parameters`
// (JSON members), and that pixel's geometry from the camera and the light alone, in double precision.
struct PlanePixel {
  static constexpr int px = 47, py = 26;
  Scene scene;
  glm::dvec3 P, N, E, L;
  double att = 0;
  glm::dvec3 Ld{0.9, 0.8, 0.7}, Md{0.6, 0.5, 0.4}, Ms{0.5};
};

PlanePixel planePixel(const std::string& lighting, const std::string& parameters) {
  PlanePixel q;
  q.scene = parseScene(R"({
    "image": {"width": 80, "height": 60},
    "camera": {"position": [0, 5, 0], "target": [0, 0, 0], "up": [0, 0, -1], "fovy": 45, "near": 1, "far": 10},
    "render": {"shading": "phong", "lighting": ")" + lighting + R"("},
    "lights": [{"type": "point", "position": [0.3, 2, 0.2], "ambient": [0.05, 0.05, 0.05],
                "diffuse": [0.9, 0.8, 0.7], "specular": [1, 1, 1],
                "constantAttenuation": 1, "linearAttenuation": 0.1, "quadraticAttenuation": 0.05}],
    "materials": {"m": {"ambient": [0.3, 0.2, 0.1], "diffuse": [0.6, 0.5, 0.4], "specular": [0.5, 0.5, 0.5],
                        "shininess": 20)" + parameters + R"(}},
    "objects": [{"mesh": {"primitive": "plane", "size": 6, "subdivisions": 3}, "material": "m"}]})",
                       "plane.json");
  const double W = 80, H = 60, t = std::tan(22.5 * M_PI / 180.0);
  const double nx = 2.0 * (q.px + 0.5) / W - 1.0, ny = 1.0 - 2.0 * (q.py + 0.5) / H;
  const glm::dvec3 eye(0, 5, 0);
  const glm::dvec3 dir = glm::dvec3(0, -1, 0) + glm::dvec3(1, 0, 0) * (nx * t * W / H) + glm::dvec3(0, 0, -1) * (ny * t);
  q.P = eye + dir * 5.0;
  q.N = glm::dvec3(0, 1, 0);
  q.E = glm::normalize(eye - q.P);
  const glm::dvec3 toLight = glm::dvec3(0.3, 2, 0.2) - q.P;
  const double LV = glm::length(toLight);
  q.L = toLight / LV;
  q.att = 1.0 / (1.0 + 0.1 * LV + 0.05 * LV * LV);
  return q;
}

// The number after the last " = " of the text's line that starts (after its indent) with `start`.
double printedValue(const std::string& text, const std::string& start) {
  std::size_t at = 0;
  while ((at = text.find(start, at)) != std::string::npos) {
    if (at > 0 && text[at - 1] == ' ') {
      const std::size_t end = text.find('\n', at);
      const std::string line = text.substr(at, end - at);
      return std::stod(line.substr(line.rfind(" = ") + 3));
    }
    ++at;
  }
  ADD_FAILURE() << "no line '" << start << "' in\n" << text;
  return NAN;
}

// The light's quantity of that name (the test fails when there is none).
float quantity(const LightExplanation& l, const std::string& name) {
  for (const ModelQuantityExplanation& q : l.quantities)
    if (q.name == name) return q.value;
  ADD_FAILURE() << "no quantity " << name;
  return NAN;
}

}  // namespace

// Cook–Torrance at the plane's pixel: D, F, G and the weights as the papers define them, computed here from
// the geometry alone; the text prints each `name = formula = value` and JSON has them under `model`.
TEST(Explain, CookTorranceQuantitiesMatchAnIndependentComputation) {
  const double alpha = 0.4, F0 = 0.5;
  const PlanePixel q = planePixel("cook-torrance", R"(, "roughness": 0.4, "f0": 0.5)");
  const glm::dvec3 H = glm::normalize(q.L + q.E);
  const double NdotL = glm::dot(q.N, q.L), NdotE = glm::dot(q.N, q.E), NdotH = glm::dot(q.N, H),
               EdotH = glm::dot(q.E, H), a2 = alpha * alpha;
  ASSERT_GT(NdotL, 0);
  ASSERT_GT(NdotE, 0);
  const double D = a2 / (M_PI * std::pow(NdotH * NdotH * (a2 - 1) + 1, 2));
  const double F = F0 + (1 - F0) * std::pow(1 - EdotH, 5);
  const auto G1 = [&](double x) { return 2 * x / (x + std::sqrt(a2 + (1 - a2) * x * x)); };
  const double G = G1(NdotL) * G1(NdotE);
  // OpenGL's diffuse weight is π·(Lambert's BRDF)·cos θi; the specular weight is scaled alike.
  const double brdf = D * F * G / (4 * NdotL * NdotE), specular = M_PI * brdf * NdotL;

  const PixelExplanation e = explainPixel(q.scene, q.px, q.py);
  ASSERT_FALSE(e.background);
  EXPECT_EQ(e.lighting, LightingModel::CookTorrance);
  const ShadingPointExplanation& p = e.point;
  ASSERT_EQ(p.parameters.size(), 2u);
  EXPECT_EQ(p.parameters[0].name, "roughness");
  EXPECT_FLOAT_EQ(p.parameters[0].value, 0.4f);
  EXPECT_FALSE(p.parameters[0].isDefault);
  EXPECT_EQ(p.parameters[1].name, "f0");
  EXPECT_FLOAT_EQ(p.parameters[1].value, 0.5f);
  ASSERT_EQ(p.lights.size(), 1u);
  const LightExplanation& l = p.lights[0];
  expectNear(l.R, H, 1e-4, "H");
  EXPECT_NEAR(quantity(l, "N·H"), NdotH, 1e-4);
  EXPECT_NEAR(quantity(l, "N·E"), NdotE, 1e-4);
  EXPECT_NEAR(quantity(l, "E·H"), EdotH, 1e-4);
  EXPECT_NEAR(quantity(l, "D"), D, 1e-4 * D);
  EXPECT_NEAR(quantity(l, "F"), F, 1e-5);
  EXPECT_NEAR(quantity(l, "G"), G, 1e-5);
  EXPECT_NEAR(l.diffuseFactor, NdotL, 1e-5);
  EXPECT_NEAR(l.specularFactor, specular, 1e-4 * specular);
  expectNear(l.diffuse, q.att * q.Ld * q.Md * NdotL, 1e-5, "I_ld = att·spot·Ld·Md·diffuseFactor");
  expectNear(l.specular, q.att * q.Ms * specular, 1e-4 * q.att * specular, "I_ls = att·spot·Ls·Ms·specular");
  expectNear(l.diffuse, glm::dvec3(l.att * l.spot * glm::vec3(q.Ld * q.Md) * l.diffuseFactor), 1e-6,
             "diffuse = att·spot·Ld·Md·diffuseFactor");

  const std::string text = explanationText(e);
  EXPECT_NE(text.find("roughness = 0.4  f0 = 0.5"), std::string::npos) << text;
  EXPECT_NEAR(printedValue(text, "D = α²/(π·((N·H)²·(α²−1) + 1)²) = "), D, 1e-4 * D);
  EXPECT_NEAR(printedValue(text, "F = F0 + (1 − F0)·(1 − E·H)^5 = "), F, 1e-5);
  EXPECT_NEAR(printedValue(text, "G = G1(N·L)·G1(N·E), G1(x) = 2x/(x + √(α² + (1−α²)·x²)) = "), G, 1e-5);
  EXPECT_NEAR(printedValue(text, "specular = π·D·F·G/(4·N·E) = "), specular, 1e-4 * specular);
  EXPECT_NE(text.find("I_ls = att·spot·Ls·Ms·π·D·F·G/(4·N·E) = "), std::string::npos) << text;
  EXPECT_NE(text.find("I_ld = att·spot·Ld·Md·max(N·L, 0) = "), std::string::npos) << text;

  const nlohmann::json j = nlohmann::json::parse(explanationJson(e));
  const nlohmann::json& light = j["lights"][0];
  EXPECT_NEAR(light["model"]["D"].get<double>(), D, 1e-4 * D);
  EXPECT_NEAR(light["model"]["F"].get<double>(), F, 1e-5);
  EXPECT_NEAR(light["model"]["G"].get<double>(), G, 1e-5);
  EXPECT_NEAR(light["diffuseFactor"].get<double>(), NdotL, 1e-5);
  EXPECT_NEAR(light["specularFactor"].get<double>(), specular, 1e-4 * specular);
  EXPECT_TRUE(light.contains("H") && light.contains("NdotH")) << "a half-vector model names its vector H";
  EXPECT_NEAR(j["material"]["parameters"]["roughness"].get<double>(), 0.4, 1e-7);
}

// Oren–Nayar at the plane's pixel, against the paper's form with angles (θi, θr and the azimuths' difference
// from L and E projected onto the plane); σ left at its default (0.5) is reported as such.
TEST(Explain, OrenNayarQuantitiesMatchAnIndependentComputation) {
  for (const bool setSigma : {true, false}) {
    SCOPED_TRACE(setSigma);
    const double sigma = setSigma ? 0.9 : 0.5;
    const PlanePixel q = planePixel("oren-nayar", setSigma ? R"(, "sigma": 0.9)" : "");
    const double s2 = sigma * sigma, A = 1 - 0.5 * s2 / (s2 + 0.33), B = 0.45 * s2 / (s2 + 0.09);
    const double NdotL = glm::dot(q.N, q.L), NdotE = glm::dot(q.N, q.E);
    const double thetaI = std::acos(NdotL), thetaR = std::acos(NdotE);
    const glm::dvec3 Lp = q.L - NdotL * q.N, Ep = q.E - NdotE * q.N;
    const double cosPhi = glm::dot(Lp, Ep) / (glm::length(Lp) * glm::length(Ep));
    const double a = std::max(thetaI, thetaR), b = std::min(thetaI, thetaR);
    const double angular = std::max(cosPhi, 0.0) * std::sin(a) * std::tan(b);
    const double diffuse = NdotL * (A + B * angular);
    ASSERT_GT(angular, 0.01) << "the pixel must show the rough term";

    const PixelExplanation e = explainPixel(q.scene, q.px, q.py);
    ASSERT_FALSE(e.background);
    const ShadingPointExplanation& p = e.point;
    ASSERT_EQ(p.parameters.size(), 1u);
    EXPECT_EQ(p.parameters[0].name, "sigma");
    EXPECT_NEAR(p.parameters[0].value, sigma, 1e-7);
    EXPECT_EQ(p.parameters[0].isDefault, !setSigma);
    const LightExplanation& l = p.lights[0];
    EXPECT_NEAR(quantity(l, "A"), A, 1e-6);
    EXPECT_NEAR(quantity(l, "B"), B, 1e-6);
    EXPECT_NEAR(quantity(l, "s"), cosPhi * std::sin(thetaI) * std::sin(thetaR), 1e-5);
    EXPECT_NEAR(quantity(l, "sinα·tanβ·max(cos Δφ, 0)"), angular, 1e-5);
    EXPECT_NEAR(l.diffuseFactor, diffuse, 1e-5);
    EXPECT_EQ(l.specularFactor, 0.0f);
    expectNear(l.diffuse, q.att * q.Ld * q.Md * diffuse, 1e-5, "I_ld = att·spot·Ld·Md·diffuseFactor");
    expectNear(l.diffuse, glm::dvec3(l.att * l.spot * glm::vec3(q.Ld * q.Md) * l.diffuseFactor), 1e-6,
               "diffuse = att·spot·Ld·Md·diffuseFactor");

    const std::string text = explanationText(e);
    EXPECT_NE(text.find(setSigma ? "sigma = 0.9\n" : "sigma = 0.5 (default)\n"), std::string::npos) << text;
    EXPECT_NEAR(printedValue(text, "A = 1 − 0.5·σ²/(σ² + 0.33) = "), A, 1e-5);
    EXPECT_NEAR(printedValue(text, "B = 0.45·σ²/(σ² + 0.09) = "), B, 1e-5);
    EXPECT_NEAR(printedValue(text, "diffuse = max(N·L, 0)·(A + B·max(s, 0)/max(N·L, N·E)) = "), diffuse, 1e-5);
    EXPECT_NE(text.find("oren-nayar: no specular term"), std::string::npos) << text;
    EXPECT_NE(text.find("I_ld = att·spot·Ld·Md·max(N·L, 0)·(A + B·max(s, 0)/max(N·L, N·E)) = "), std::string::npos);

    const nlohmann::json j = nlohmann::json::parse(explanationJson(e));
    EXPECT_NEAR(j["lights"][0]["model"]["A"].get<double>(), A, 1e-6);
    EXPECT_NEAR(j["lights"][0]["model"]["B"].get<double>(), B, 1e-6);
    EXPECT_NEAR(j["lights"][0]["diffuseFactor"].get<double>(), diffuse, 1e-5);
    EXPECT_NEAR(j["material"]["parameters"]["sigma"].get<double>(), sigma, 1e-6);
  }
}

// Phong's explanation keeps its original lines and fields.
TEST(Explain, PhongKeepsItsLinesAndFields) {
  const PlanePixel q = planePixel("phong", "");
  const PixelExplanation e = explainPixel(q.scene, q.px, q.py);
  const std::string text = explanationText(e);
  for (const char* line : {"I_ld = att·spot·Ld·Md·max(N·L,0) = ", "I_ls = att·spot·Ls·Ms·(R·E)^Msh = ",
                           "R = 2N(N·L) − L = ", "   (R·E)^Msh = ", "Msh = 20\n"})
    EXPECT_NE(text.find(line), std::string::npos) << line << " in\n" << text;
  EXPECT_TRUE(e.point.parameters.empty());
  EXPECT_TRUE(e.point.lights[0].quantities.empty());
  EXPECT_FLOAT_EQ(e.point.lights[0].diffuseFactor, e.point.lights[0].NdotLClamped);
  const nlohmann::json j = nlohmann::json::parse(explanationJson(e));
  EXPECT_TRUE(j["lights"][0].contains("RdotE"));
  EXPECT_TRUE(j["lights"][0]["model"].empty());
  EXPECT_FALSE(j["material"].contains("parameters"));
}

// An open plane seen from below with two-sided lighting: the pixel is a back face, lit with −N and the
// back material; and a plane reaching behind the camera: its triangles are clipped, the piece's vertices
// made by clipping have no mesh index, and the bytes are still the rendered ones.
TEST(Explain, BackFacesAndClippedTriangles) {
  Scene s = parseScene(R"({
    "image": {"width": 64, "height": 48},
    "camera": {"position": [0, -3, 0.5], "target": [0, 0, 0], "up": [0, 0, 1]},
    "render": {"cull": "none", "twoSided": true},
    "lights": [{"type": "point", "position": [0.5, -2, 1]}],
    "materials": {"front": {"diffuse": [1, 0, 0]}, "back": {"diffuse": [0, 0, 1], "specular": [1, 1, 1], "shininess": 10}},
    "objects": [{"mesh": {"primitive": "plane", "size": 4}, "material": "front", "backMaterial": "back"}]})",
                       "b.json");
  for (Shading shading : {Shading::Phong, Shading::Gouraud, Shading::Flat}) {
    s.render.shading = shading;
    const Image reference = renderScene(s, nullptr, kScanline);
    const PixelExplanation e = explainPixel(s, 32, 24);
    ASSERT_FALSE(e.background);
    EXPECT_TRUE(e.backFace);
    const ShadingPointExplanation& p = shading == Shading::Gouraud ? e.vertexShading[0] : e.point;
    EXPECT_NEAR(p.N.y, -1.0f, 1e-6) << "lit with −N";
    EXPECT_EQ(p.Md, glm::vec3(0, 0, 1)) << "the back material";
    for (int c = 0; c < 3; ++c) EXPECT_EQ(e.rgb8[c], reference.pixel(32, 24)[c]);
  }
  // The camera just above a large floor, looking along it: near triangles cross the near plane.
  Scene near = parseScene(R"({
    "image": {"width": 64, "height": 48},
    "camera": {"position": [0, 0.2, 0], "target": [0, 0, -5], "near": 0.1, "far": 50},
    "objects": [{"mesh": {"primitive": "plane", "size": 40}}]})",
                          "n.json");
  const Image reference = renderScene(near, nullptr, kScanline);
  int clipped = 0;
  for (int x = 0; x < 64; x += 9) {
    const PixelExplanation e = explainPixel(near, x, 47);
    ASSERT_FALSE(e.background);
    for (int c = 0; c < 3; ++c) ASSERT_EQ(e.rgb8[c], reference.pixel(x, 47)[c]);
    if (!e.clipped) continue;
    ++clipped;
    int made = 0;
    for (const VertexExplanation& v : e.vertices) made += v.meshIndex < 0;
    EXPECT_GE(made, 1) << "a clipped piece has a vertex made by clipping";
  }
  EXPECT_GT(clipped, 0);
}

TEST(Explain, PixelOutsideTheImageIsAUsageError) {
  const Scene s = smallDemo();
  for (auto [x, y] : {std::pair{-1, 0}, {0, -1}, {96, 0}, {0, 54}}) {
    try {
      explainPixel(s, x, y);
      FAIL() << x << "," << y;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::Usage);
      EXPECT_NE(std::string(e.what()).find("outside the 96x54 image"), std::string::npos) << e.what();
    }
  }
}

TEST(Explain, JsonHasTheDocumentedFields) {
  Scene s = smallDemo();
  const PixelExplanation e = explainPixel(s, 66, 20);
  ASSERT_FALSE(e.background);
  const nlohmann::json j = nlohmann::json::parse(explanationJson(e));
  for (const char* key : {"pixel", "object", "triangle", "P", "N", "E", "lights", "terms", "color", "rgb8",
                          "rgb8Tiled", "vertices", "scanline", "depth", "shading", "lighting", "evaluatedAt",
                          "background", "clipped", "backFace", "interpolation", "viewer", "normalize",
                          "barycentric", "material", "Ga"})
    EXPECT_TRUE(j.contains(key)) << key;
  ASSERT_FALSE(j["lights"].empty());
  for (const char* key : {"L", "LV", "att", "spot", "NdotL", "R", "RdotE", "ambient", "diffuse", "specular"})
    EXPECT_TRUE(j["lights"][0].contains(key)) << key;
  for (const char* key : {"emission", "globalAmbient", "ambient", "diffuse", "specular", "sum", "clamped"})
    EXPECT_TRUE(j["terms"].contains(key)) << key;
  for (const char* key : {"left", "right", "t", "NX", "NXunit", "NXlength"})
    EXPECT_TRUE(j["scanline"].contains(key)) << key;
  EXPECT_EQ(j["pixel"], nlohmann::json::array({66, 20}));
  EXPECT_EQ(j["rgb8"][0].get<int>(), e.rgb8[0]);
  EXPECT_FLOAT_EQ(j["lights"][0]["att"].get<float>(), e.point.lights[0].att);
  // Gouraud puts the model at the vertices.
  s.render.shading = Shading::Gouraud;
  for (Object& o : s.objects) o.shading.reset();
  const nlohmann::json g = nlohmann::json::parse(explanationJson(explainPixel(s, 66, 20)));
  EXPECT_EQ(g["evaluatedAt"], "vertices");
  EXPECT_EQ(g["gouraud"]["vertexShading"].size(), 3u);
}
