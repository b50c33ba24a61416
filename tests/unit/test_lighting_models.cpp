// The lighting models of issue 22 (src/lighting/models/) against the papers' own formulas, written again
// here in double precision in the papers' terms, without any of the models' code: Oren–Nayar with the
// angles θi, θr, φi, φr (M. Oren, S. K. Nayar, "Generalization of Lambert's Reflectance Model", SIGGRAPH
// 1994, the qualitative model), Cook–Torrance with the GGX distribution and Smith's G1 in its tangent form
// (B. Walter et al., "Microfacet Models for Refraction through Rough Surfaces", EGSR 2007) and Schlick's
// Fresnel, Minnaert's (N·L)^k (N·E)^(k−1) (M. Minnaert 1941) and the toon bands. Both instantiations the
// renderers use, lighting::evaluate<float> and <double>, are compared with it at normal and grazing
// incidence and at random directions, under point, directional and spot lights with attenuation; the
// limits known in closed form are checked; every shading mode of the reference renderer is compared pixel
// by pixel; and the public description of the models, the parser's range checks and the writer's round
// trip of the parameters.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "sanitizers.h"
#include <nlohmann/json.hpp>

#include "phong/error.h"
#include "phong/explain.h"
#include "phong/lighting_models.h"
#include "phong/render.h"
#include "phong/scene_io.h"
#include "phong/scene_writer.h"

#include "lighting/lighting.h"

using namespace phong;

namespace {

// ---- the papers' formulas, in double ---------------------------------------------------------------------

struct D3 {
  double x = 0, y = 0, z = 0;
  D3 operator+(D3 o) const { return {x + o.x, y + o.y, z + o.z}; }
  D3 operator-(D3 o) const { return {x - o.x, y - o.y, z - o.z}; }
  D3 operator-() const { return {-x, -y, -z}; }
  D3 operator*(double s) const { return {x * s, y * s, z * s}; }
  D3 operator*(D3 o) const { return {x * o.x, y * o.y, z * o.z}; }
};
double dot(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
D3 cross(D3 a, D3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
D3 norm(D3 a) { return a * (1.0 / std::sqrt(dot(a, a))); }
D3 d3(glm::vec3 v) { return {v.x, v.y, v.z}; }
double acosClamped(double c) { return std::acos(std::clamp(c, -1.0, 1.0)); }

// The models' parameters, as the material stores them (floats).
struct Params {
  float sigma = 0.5f, roughness = 0.3f, f0 = 0.04f, minnaert = 0.5f, toonBands = 3.0f, toonThreshold = 0.5f;
};

Material materialWith(const Params& p) {
  Material m;
  m.ambient = {0.2f, 0.15f, 0.1f};
  m.diffuse = {0.7f, 0.5f, 0.3f};
  m.specular = {0.9f, 0.8f, 0.6f};
  m.emission = {0.01f, 0.02f, 0.0f};
  m.shininess = 20;
  m.parameters = {{"sigma", p.sigma},         {"roughness", p.roughness}, {"f0", p.f0},
                  {"minnaert", p.minnaert},   {"toonBands", p.toonBands}, {"toonSpecularThreshold", p.toonThreshold}};
  return m;
}

struct Weights {
  double diffuse = 0, specular = 0;
  double edge = std::numeric_limits<double>::infinity();  // toon: how far N·L and f are from a band's edge
};

// One light's two weights by the paper, at unit N, L, E.
Weights paperWeights(LightingModel model, const Params& p, double Msh, D3 N, D3 L, D3 E) {
  const double NL = dot(N, L), NE = dot(N, E);
  Weights w;
  switch (model) {
    case LightingModel::Lambert:
      w.diffuse = std::max(NL, 0.0);
      break;
    case LightingModel::OrenNayar: {
      if (NL <= 0) break;
      // The angles of L and E from N and their azimuths about N, in a tangent frame (T, B) of N.
      const double thetaI = acosClamped(NL), thetaR = acosClamped(NE);
      const D3 T = norm(cross(N, std::abs(N.x) < 0.9 ? D3{1, 0, 0} : D3{0, 1, 0})), B = cross(N, T);
      const double phiI = std::atan2(dot(L, B), dot(L, T)), phiR = std::atan2(dot(E, B), dot(E, T));
      const double alpha = std::max(thetaI, thetaR), beta = std::min(thetaI, thetaR);
      const double s2 = double(p.sigma) * double(p.sigma);
      const double A = 1.0 - 0.5 * s2 / (s2 + 0.33), Bc = 0.45 * s2 / (s2 + 0.09);
      w.diffuse =
          std::cos(thetaI) * (A + Bc * std::max(0.0, std::cos(phiR - phiI)) * std::sin(alpha) * std::tan(beta));
      break;
    }
    case LightingModel::CookTorrance: {
      w.diffuse = std::max(NL, 0.0);
      if (NL <= 0 || NE <= 0) break;
      const D3 H = norm(L + E);
      const double a = p.roughness, a2 = a * a, NH = dot(N, H), EH = dot(E, H);
      const double D = a2 / (M_PI * std::pow(NH * NH * (a2 - 1) + 1, 2));
      // Walter et al.'s G1 for GGX, eq. 34: χ⁺(v·H / v·N)·2 / (1 + √(1 + α² tan²θv)).
      auto G1 = [&](D3 v) {
        const double tanTheta = std::tan(acosClamped(dot(v, N)));
        return (dot(v, H) / dot(v, N) > 0 ? 1.0 : 0.0) * 2.0 / (1.0 + std::sqrt(1.0 + a2 * tanTheta * tanTheta));
      };
      const double F = p.f0 + (1.0 - p.f0) * std::pow(1.0 - EH, 5);
      const double brdf = D * F * G1(L) * G1(E) / (4.0 * NL * NE);
      w.specular = M_PI * brdf * NL;  // the header's scaling: π·BRDF·cos θi, as Lambert's Md/π·π·cos θi
      break;
    }
    case LightingModel::Minnaert:
      if (NL > 0 && NE > 0) w.diffuse = std::pow(NL, double(p.minnaert)) * std::pow(NE, double(p.minnaert) - 1.0);
      break;
    case LightingModel::Toon: {
      if (NL <= 0) {
        w.edge = -NL;
        break;
      }
      const double n = p.toonBands;
      w.diffuse = std::ceil(n * NL) / n;
      const D3 R = N * (2 * NL) - L;
      const double f = std::pow(std::max(dot(R, E), 0.0), Msh);
      w.specular = f > p.toonThreshold ? 1.0 : 0.0;
      // The edges: N·L = k/n for k = 0 … n−1 (N·L = 1 is the top band's end, with nothing beyond), and
      // R·E = t^(1/Msh) (none for t >= 1, which max(R·E, 0)^Msh <= 1 never exceeds, or for Msh = 0, f = 1).
      const double k = std::min(std::round(n * NL), n - 1);
      w.edge = std::abs(NL - k / n);
      if (Msh > 0 && p.toonThreshold < 1.0f)
        w.edge = std::min(w.edge, std::abs(dot(R, E) - std::pow(double(p.toonThreshold), 1.0 / Msh)));
      break;
    }
    default:
      ADD_FAILURE() << "not a model of this test";
  }
  return w;
}

// The whole equation (OpenGL 2.1 section 2.14.1) with the paper's weights, from the scene's own lights.
// `edge` gets how near the point is to a discontinuity: a toon band's edge or a spot cone's.
D3 paperColour(LightingModel model, const Params& p, const std::vector<Light>& lights, const Material& m,
               glm::vec3 Ga, D3 P, D3 N, D3 E, double* edge = nullptr) {
  D3 I = d3(m.emission) + d3(Ga) * d3(m.ambient);
  double nearest = std::numeric_limits<double>::infinity();
  for (const Light& l : lights) {
    D3 L;
    double att = 1;
    if (l.type == LightType::Directional) {
      L = -norm(d3(l.direction));
    } else {
      const D3 toL = d3(l.position) - P;
      const double dist = std::sqrt(dot(toL, toL));
      L = toL * (1.0 / dist);
      att = 1.0 / (l.constantAttenuation + l.linearAttenuation * dist + l.quadraticAttenuation * dist * dist);
    }
    double spot = 1;
    if (l.type == LightType::Spot && l.spotCutoff != 180.0f) {
      const double c = dot(-L, norm(d3(l.spotDirection))), cutoff = std::cos(l.spotCutoff * M_PI / 180.0);
      nearest = std::min(nearest, std::abs(c - cutoff));
      spot = c < cutoff ? 0.0 : std::pow(std::max(c, 0.0), double(l.spotExponent));
    }
    const Weights w = paperWeights(model, p, m.shininess, N, L, E);
    if (att * spot > 0) nearest = std::min(nearest, w.edge);
    I = I + (d3(l.ambient) * d3(m.ambient) + d3(l.diffuse) * d3(m.diffuse) * w.diffuse +
             d3(l.specular) * d3(m.specular) * w.specular) *
                (att * spot);
  }
  if (edge) *edge = nearest;
  return I;
}

D3 clamp01(D3 c) { return {std::clamp(c.x, 0.0, 1.0), std::clamp(c.y, 0.0, 1.0), std::clamp(c.z, 0.0, 1.0)}; }
int byteOf(double c) { return static_cast<int>(std::lround(255.0 * std::clamp(c, 0.0, 1.0))); }
int maxStep(D3 a, D3 b) {
  return std::max({std::abs(byteOf(a.x) - byteOf(b.x)), std::abs(byteOf(a.y) - byteOf(b.y)),
                   std::abs(byteOf(a.z) - byteOf(b.z))});
}

// ---- the library's two instantiations ----------------------------------------------------------------

std::vector<lighting::LightSource> sourcesOf(const std::vector<Light>& lights) {
  std::vector<lighting::LightSource> s;
  for (const Light& l : lights) s.push_back(lighting::prepareLight(l));
  return s;
}

D3 libraryDouble(LightingModel model, const std::vector<Light>& lights, const Material& m, glm::vec3 Ga, D3 P, D3 N,
                 D3 E) {
  using V = lighting::Vec3<double>;
  const auto s = sourcesOf(lights);
  const V c = lighting::evaluate<double>(model, s, lighting::prepareMaterial(m, model), Ga, V(P.x, P.y, P.z),
                                         V(N.x, N.y, N.z), V(E.x, E.y, E.z))
                  .total();
  return {c.x, c.y, c.z};
}

D3 libraryFloat(LightingModel model, const std::vector<Light>& lights, const Material& m, glm::vec3 Ga, D3 P, D3 N,
                D3 E) {
  using V = lighting::Vec3<float>;
  auto f = [](D3 v) { return V(float(v.x), float(v.y), float(v.z)); };
  const auto s = sourcesOf(lights);
  const V c = lighting::evaluate<float>(model, s, lighting::prepareMaterial(m, model), Ga, f(P), f(N), f(E)).total();
  return {c.x, c.y, c.z};
}

// Relative difference, against the larger of |expected| and 1e-3 (an 8-bit step is 4e-3).
double relative(D3 a, D3 b) {
  auto r = [](double x, double y) { return std::abs(x - y) / std::max(std::abs(y), 1e-3); };
  return std::max({r(a.x, b.x), r(a.y, b.y), r(a.z, b.z)});
}

// Lights of every kind, each with its attenuation. Directions along the axes, exact in float: the library
// normalises them in float, which at grazing incidence would move N·L by more than the double path's
// tolerance (the directions' rounding, not the models').
std::vector<Light> everyKindOfLight() {
  Light point;
  point.position = {1.5f, 2.0f, 3.0f};
  point.ambient = {0.05f, 0.05f, 0.05f};
  point.diffuse = {0.9f, 0.8f, 0.7f};
  point.specular = {1.0f, 0.9f, 0.8f};
  point.linearAttenuation = 0.2f;
  point.quadraticAttenuation = 0.05f;
  Light directional;
  directional.type = LightType::Directional;
  directional.direction = {0.0f, 0.0f, -1.0f};
  directional.diffuse = {0.3f, 0.35f, 0.4f};
  directional.specular = {0.5f, 0.5f, 0.5f};
  Light spot;
  spot.type = LightType::Spot;
  spot.position = {-0.5f, 0.5f, 4.0f};
  spot.spotDirection = {0.0f, 0.0f, -1.0f};
  spot.spotCutoff = 50.0f;
  spot.spotExponent = 3.0f;
  spot.ambient = {0.02f, 0.03f, 0.04f};
  spot.diffuse = {0.5f, 0.4f, 0.6f};
  spot.specular = {0.7f, 0.7f, 0.7f};
  spot.constantAttenuation = 0.5f;
  spot.linearAttenuation = 0.1f;
  return {point, directional, spot};
}

const LightingModel kNewModels[] = {LightingModel::OrenNayar, LightingModel::CookTorrance, LightingModel::Minnaert,
                                    LightingModel::Toon};

// Parameter sets covering each model's range (the defaults first).
std::vector<Params> parameterSets() {
  std::vector<Params> sets(1);
  sets.push_back({0.25f, 0.05f, 0.9f, 0.0f, 1.0f, 0.2f});
  sets.push_back({1.0f, 1.0f, 0.0f, 1.0f, 8.0f, 0.9f});
  sets.push_back({1.5707964f, 0.001f, 1.0f, 2.5f, 255.0f, 0.0f});
  sets.push_back({0.0f, 0.6f, 0.5f, 16.0f, 2.0f, 1.0f});
  return sets;
}

// A unit vector at angle theta from N with azimuth phi about it.
D3 atAngle(D3 N, double theta, double phi) {
  const D3 T = norm(cross(N, std::abs(N.x) < 0.9 ? D3{1, 0, 0} : D3{0, 1, 0})), B = cross(N, T);
  return N * std::cos(theta) + (T * std::cos(phi) + B * std::sin(phi)) * std::sin(theta);
}

// How near a discontinuity (a toon band's edge, a spot cone's) a point may be for the float evaluation to
// fall on either side: a few ulp of N·L, R·E or the cone's cosine, with a wide margin.
constexpr double kEdge = 1e-5;

struct Tally {
  double worstRelative = 0;  // double path
  int worstStep = 0;         // float path, 8-bit steps
  int compared = 0, nearEdge = 0;
};

// Compares both instantiations with the paper at one point.
void compareAt(Tally& t, LightingModel model, const Params& p, const std::vector<Light>& lights, glm::vec3 Ga, D3 P,
               D3 N, D3 E, const char* where) {
  const Material m = materialWith(p);
  double edge = 0;
  const D3 expected = paperColour(model, p, lights, m, Ga, P, N, E, &edge);
  // At a toon band's or a cone's edge the float path may fall on either side (and so may the float
  // constants of the double path): not a difference of the model.
  if (edge < kEdge) {
    ++t.nearEdge;
    return;
  }
  const D3 d = libraryDouble(model, lights, m, Ga, P, N, E), f = libraryFloat(model, lights, m, Ga, P, N, E);
  const double rel = relative(d, expected);
  const int step = maxStep(f, expected);
  EXPECT_LT(rel, 2e-6) << where << ": model " << lightingModelInfo(model).name << " N·L " << dot(N, norm(d3(lights[0].position) - P))
                       << " expected " << expected.x << " got " << d.x;
  EXPECT_LE(step, 1) << where << ": model " << lightingModelInfo(model).name << " expected " << expected.x << " "
                     << expected.y << " " << expected.z << ", float " << f.x << " " << f.y << " " << f.z;
  t.worstRelative = std::max(t.worstRelative, rel);
  t.worstStep = std::max(t.worstStep, step);
  ++t.compared;
}

}  // namespace

// ---- the models against the papers ------------------------------------------------------------------

// Normal incidence, L = E = N: the papers' closed forms — Oren–Nayar's bracket is A (sin θi = 0);
// Cook–Torrance's D = 1/(πα²), G = 1, F = F0, so π·D·F·G/(4·N·E) = F0/(4α²); Minnaert's 1^k·1^(k−1) = 1;
// toon: the top band, and R = E so the highlight is on (f = 1 > t for t < 1).
TEST(LightingModels, NormalIncidenceMatchesTheClosedForms) {
  const D3 P{0.2, -0.1, 0.0}, N{0, 0, 1};
  Light l;
  l.position = {0.2f, -0.1f, 2.0f};  // straight above P
  l.diffuse = {0.5f, 0.5f, 0.5f};
  l.specular = {0.25f, 0.25f, 0.25f};
  const std::vector<Light> lights{l};
  Tally t;
  for (const Params& p : parameterSets()) {
    const Material m = materialWith(p);
    const double s2 = double(p.sigma) * p.sigma, a2 = double(p.roughness) * p.roughness;
    const double closed[4][2] = {{1.0 - 0.5 * s2 / (s2 + 0.33), 0.0},
                                 {1.0, p.f0 / (4.0 * a2)},
                                 {1.0, 0.0},
                                 {1.0, p.toonThreshold < 1.0f ? 1.0 : 0.0}};
    for (int i = 0; i < 4; ++i) {
      const LightingModel model = kNewModels[i];
      SCOPED_TRACE(lightingModelInfo(model).name);
      const Weights w = paperWeights(model, p, m.shininess, N, N, N);
      EXPECT_NEAR(w.diffuse, closed[i][0], 1e-12);
      // Relative 1e-9: at α = 0.001, (N·H)²(α² − 1) + 1 = α² loses digits to the cancellation.
      EXPECT_NEAR(w.specular, closed[i][1], 1e-9 * std::max(1.0, closed[i][1]));
      // The library's terms of this one light: the weights themselves.
      using V = lighting::Vec3<double>;
      const lighting::LightTerms<double> lt =
          lighting::evaluateLight<double>(model, lighting::prepareLight(l), lighting::prepareMaterial(m, model),
                                          V(P.x, P.y, P.z), V(0, 0, 1), V(0, 0, 1));
      EXPECT_NEAR(lt.diffuseWeight, closed[i][0], 1e-6);
      EXPECT_NEAR(lt.f, closed[i][1], 1e-6 * std::max(1.0, closed[i][1]));
      compareAt(t, model, p, lights, {0.1f, 0.1f, 0.1f}, P, N, N, "normal incidence");
    }
  }
  EXPECT_EQ(t.nearEdge, 0);
  std::printf("normal incidence: %d points, worst relative (double) %.3g, worst step (float) %d\n", t.compared,
              t.worstRelative, t.worstStep);
}

// Grazing incidence: N·L and N·E at 89.9° (and 89°, 85°), in the plane of incidence and across it, with the
// light on either side; the divisions by N·L and N·E of the papers' formulas are where the headers'
// rewritten forms would lose precision.
TEST(LightingModels, GrazingIncidenceMatchesThePapers) {
  Tally t;
  int grazing = 0;
  const glm::vec3 Ga(0.1f);
  for (double degrees : {89.9, 89.0, 85.0})
    for (double eyeDegrees : {89.9, 60.0, 0.0})
      for (double phi : {0.0, 0.5 * M_PI, M_PI, 2.5})
        for (const Params& p : parameterSets()) {
          // The directional light from +Z: N tilted so that N·L = cos(degrees); E at eyeDegrees from N with
          // azimuth phi about N relative to L's.
          const double th = degrees * M_PI / 180.0;
          const D3 N{std::sin(th), 0, std::cos(th)};
          Light l;
          l.type = LightType::Directional;
          l.direction = {0, 0, -1};
          l.diffuse = {0.8f, 0.7f, 0.6f};
          const D3 L{0, 0, 1};
          const D3 T = norm(L - N * dot(N, L)), B = cross(N, T);
          const double te = eyeDegrees * M_PI / 180.0;
          const D3 E = N * std::cos(te) + (T * std::cos(phi) + B * std::sin(phi)) * std::sin(te);
          for (LightingModel model : kNewModels) {
            compareAt(t, model, p, {l}, Ga, {0.3, 0.1, 0.0}, N, E, "grazing, directional");
            // The same with a point light at that angle (attenuated), and the eye: P's own values.
            Light pl;
            const D3 P{0.1, 0.2, 0.3};
            const D3 at = P + atAngle(N, th, 0.3) * 1.7;
            pl.position = {float(at.x), float(at.y), float(at.z)};
            pl.linearAttenuation = 0.3f;
            pl.specular = {0.6f, 0.6f, 0.6f};
            compareAt(t, model, p, {pl}, Ga, P, N, E, "grazing, point");
            grazing += 2;
          }
        }
  EXPECT_GE(t.compared, grazing * 95 / 100) << t.nearEdge << " near an edge";
  std::printf("grazing: %d points (%d near a toon edge, skipped), worst relative (double) %.3g, worst step %d\n",
              t.compared, t.nearEdge, t.worstRelative, t.worstStep);
}

// Random points, normals and eye directions (a third of them with the eye below the surface, where the
// headers' selects take over), every kind of light at once, every parameter set.
TEST(LightingModels, RandomDirectionsMatchThePapers) {
  std::mt19937 rng(2207);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto unit = [&] {
    for (;;) {
      const D3 v{u(rng), u(rng), u(rng)};
      if (dot(v, v) > 1e-3 && dot(v, v) <= 1) return norm(v);
    }
  };
  const std::vector<Light> lights = everyKindOfLight();
  Tally t;
  int trials = 0;
  for (const Params& p : parameterSets())
    for (LightingModel model : kNewModels)
      for (int i = 0; i < 400; ++i, ++trials) {
        const D3 P{u(rng), u(rng), u(rng) * 0.5};
        D3 N = unit();
        if (N.z < -0.3) N = -N;  // most normals toward the lights
        D3 E = unit();
        if (i % 3 && dot(E, N) < 0) E = E - N * (2 * dot(E, N));
        compareAt(t, model, p, lights, {0.1f, 0.12f, 0.08f}, P, N, E, "random");
      }
  EXPECT_GE(t.compared, trials * 98 / 100) << t.nearEdge << " near an edge";
  std::printf("random: %d points (%d near an edge, skipped), worst relative (double) %.3g, worst step %d\n",
              t.compared, t.nearEdge, t.worstRelative, t.worstStep);
}

// ---- limits known in closed form -------------------------------------------------------------------

// σ = 0 makes A = 1 and B = 0: Oren–Nayar is Lambert, to the last bit in both instantiations.
TEST(LightingModels, OrenNayarSigmaZeroIsLambert) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Params p;
  p.sigma = 0.0f;
  const Material m = materialWith(p);
  const std::vector<Light> lights = everyKindOfLight();
  for (int i = 0; i < 2000; ++i) {
    const D3 P{u(rng), u(rng), u(rng)}, N = norm({u(rng), u(rng), u(rng) + 1.2}), E = norm({u(rng), u(rng), u(rng)});
    const D3 on = libraryDouble(LightingModel::OrenNayar, lights, m, {0.1f, 0.1f, 0.1f}, P, N, E);
    const D3 lam = libraryDouble(LightingModel::Lambert, lights, m, {0.1f, 0.1f, 0.1f}, P, N, E);
    ASSERT_EQ(on.x, lam.x) << i;
    ASSERT_EQ(on.y, lam.y) << i;
    ASSERT_EQ(on.z, lam.z) << i;
    const D3 onF = libraryFloat(LightingModel::OrenNayar, lights, m, {0.1f, 0.1f, 0.1f}, P, N, E);
    const D3 lamF = libraryFloat(LightingModel::Lambert, lights, m, {0.1f, 0.1f, 0.1f}, P, N, E);
    ASSERT_EQ(onF.x, lamF.x) << i;
    ASSERT_EQ(onF.y, lamF.y) << i;
    ASSERT_EQ(onF.z, lamF.z) << i;
  }
}

// k = 1: (N·L)^1 (N·E)^0 is Lambert's N·L wherever the eye is above the surface (Minnaert's law is 0
// below it); the header computes (N·L·N·E)/N·E, so equal within rounding and in bytes.
TEST(LightingModels, MinnaertOneIsLambert) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Params p;
  p.minnaert = 1.0f;
  const Material m = materialWith(p);
  const std::vector<Light> lights = everyKindOfLight();
  double worst = 0;
  for (int i = 0; i < 2000; ++i) {
    const D3 P{u(rng), u(rng), u(rng)}, N = norm({u(rng), u(rng), u(rng) + 1.2});
    D3 E = norm({u(rng), u(rng), u(rng)});
    if (dot(E, N) <= 0) E = E - N * (2 * dot(E, N));
    if (dot(E, N) < 1e-6) continue;
    const D3 mi = libraryDouble(LightingModel::Minnaert, lights, m, {0.1f, 0.1f, 0.1f}, P, N, E);
    const D3 lam = libraryDouble(LightingModel::Lambert, lights, m, {0.1f, 0.1f, 0.1f}, P, N, E);
    worst = std::max(worst, relative(mi, lam));
    const D3 miF = libraryFloat(LightingModel::Minnaert, lights, m, {0.1f, 0.1f, 0.1f}, P, N, E);
    const D3 lamF = libraryFloat(LightingModel::Lambert, lights, m, {0.1f, 0.1f, 0.1f}, P, N, E);
    ASSERT_LE(maxStep(miF, lamF), 1) << i;
  }
  EXPECT_LT(worst, 1e-13);
}

// Toon with n bands: ⌈n·x⌉/n − x lies in [0, 1/n), so as n grows the diffuse weight approaches Lambert's
// from above; with one band it is 1 wherever lit.
TEST(LightingModels, ToonWithManyBandsApproachesLambert) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Light l;
  l.type = LightType::Directional;
  l.direction = {0, 0, -1};
  for (float bands : {1.0f, 2.0f, 16.0f, 255.0f}) {
    Params p;
    p.toonBands = bands;
    const Material m = materialWith(p);
    const lighting::SurfaceMaterial sm = lighting::prepareMaterial(m, LightingModel::Toon);
    const lighting::LightSource s = lighting::prepareLight(l);
    double worstAbove = 0;
    for (int i = 0; i < 4000; ++i) {
      const D3 N = norm({u(rng), u(rng), u(rng) + 0.5});
      using V = lighting::Vec3<double>;
      const V n(N.x, N.y, N.z), E(0, 0, 1);
      const double toon = lighting::evaluateLight<double>(LightingModel::Toon, s, sm, V(0, 0, 0), n, E).diffuseWeight;
      const double lambert = std::max(N.z, 0.0);
      if (N.z <= 0) {
        EXPECT_EQ(toon, 0.0);
        continue;
      }
      EXPECT_GE(toon, lambert - 1e-7) << bands;
      EXPECT_LT(toon - lambert, 1.0 / bands + 1e-7) << bands;
      worstAbove = std::max(worstAbove, toon - lambert);
      if (bands == 1.0f) {
        EXPECT_EQ(toon, 1.0);
      }
    }
    EXPECT_GT(worstAbove, 0.9 / bands) << "the bands are 1/n wide";  // the bound is reached, not slack
  }
}

// At normal incidence N·L = 1 is the top band's end, not an edge: in float, N·L and R·E of unit vectors
// come out a rounding above 1 for some directions (1 + 2^−23), where ⌈n·N·L⌉/n would be a band brighter than
// any (2 with one band) and a threshold of 1 would be exceeded. Both weights stay those of N·L = R·E = 1.
TEST(LightingModels, ToonAtNormalIncidenceStaysInTheTopBand) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int aboveOne = 0, reAboveOne = 0;
  for (float bands : {1.0f, 3.0f, 255.0f}) {
    Params p;
    p.toonBands = bands;
    p.toonThreshold = 1.0f;
    const Material m = materialWith(p);
    const lighting::SurfaceMaterial sm = lighting::prepareMaterial(m, LightingModel::Toon);
    for (int i = 0; i < 3000; ++i) {
      const glm::vec3 n = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0, 0, 0.01f));
      Light l;
      l.type = LightType::Directional;
      l.direction = -n;
      using V = lighting::Vec3<float>;
      const lighting::LightTerms<float> t =
          lighting::evaluateLight<float>(LightingModel::Toon, lighting::prepareLight(l), sm, V(0, 0, 0),
                                         V(n.x, n.y, n.z), V(n.x, n.y, n.z));
      aboveOne += t.NdotL > 1.0f;
      reAboveOne += t.RdotE > 1.0f;
      ASSERT_EQ(t.diffuseWeight, 1.0f) << "N·L " << t.NdotL << ", " << bands << " bands";
      ASSERT_EQ(t.f, 0.0f) << "R·E " << t.RdotE << ": max(R·E, 0)^Msh never exceeds 1";
    }
  }
  EXPECT_GT(aboveOne, 0) << "no direction tried rounds N·L above 1: the test would not test";
  EXPECT_GT(reAboveOne, 0);
}

// Cook–Torrance: F at E·H = 1 is F0 whatever the roughness (L = E, any angle from N); at the full
// reflectance F0 = 1, F = 1 at every angle.
TEST(LightingModels, CookTorranceFresnelAtNormalIncidenceIsF0) {
  for (float f0 : {0.0f, 0.04f, 0.5f, 1.0f})
    for (float roughness : {0.05f, 0.3f, 1.0f})
      for (double degrees : {0.0, 30.0, 75.0}) {
        Params p;
        p.f0 = f0;
        p.roughness = roughness;
        const Material m = materialWith(p);
        const D3 N{0, 0, 1}, L = atAngle(N, degrees * M_PI / 180.0, 0.7);
        Light l;
        l.type = LightType::Directional;
        l.direction = {float(-L.x), float(-L.y), float(-L.z)};
        using V = lighting::Vec3<double>;
        const lighting::LightSource s = lighting::prepareLight(l);
        const V Lv(s.towardLight.x, s.towardLight.y, s.towardLight.z);
        const lighting::LightTerms<double> t = lighting::evaluateLight<double>(
            LightingModel::CookTorrance, s, lighting::prepareMaterial(m, LightingModel::CookTorrance), V(0, 0, 0),
            V(0, 0, 1), Lv);
        const auto& q = lightingModelInfo(LightingModel::CookTorrance).quantities;
        ASSERT_EQ(q[4].name, "F");
        EXPECT_NEAR(t.quantities[4], f0, 1e-6) << "roughness " << roughness << ", " << degrees << "°";
        // And away from E·H = 1, F0 = 1 still gives F = 1.
        if (f0 == 1.0f) {
          const lighting::LightTerms<double> off = lighting::evaluateLight<double>(
              LightingModel::CookTorrance, s, lighting::prepareMaterial(m, LightingModel::CookTorrance), V(0, 0, 0),
              V(0, 0, 1), V(0, 0, 1));
          EXPECT_NEAR(off.quantities[4], 1.0, 1e-12);
        }
      }
}

// Minnaert with k = 1/2 and the light behind the viewer (L = E: a directional light along the view axis
// and the infinite viewer) gives (N·L)^½ (N·E)^−½ = 1 at every point: the full Moon's disc of even
// brightness, where Lambert darkens toward the limb. In every shading mode, on both rasterizers.
TEST(LightingModels, MinnaertHalfWithTheLightAtTheEyeIsAnEvenDisc) {
  Scene s;
  s.image.width = 64;
  s.image.height = 64;
  s.camera.specified = true;
  s.camera.position = {0, 0, 4};
  s.camera.fovy = 40;
  s.render.viewer = Viewer::Infinite;
  s.render.lighting = LightingModel::Minnaert;
  s.globalAmbient = {0, 0, 0};
  Light l;
  l.type = LightType::Directional;
  l.direction = {0, 0, -1};
  s.lights = {l};
  Material m;
  m.ambient = {0, 0, 0};
  m.diffuse = {0.6f, 0.4f, 0.2f};  // 153, 102, 51: far from a rounding boundary
  m.parameters = {{"minnaert", 0.5f}};
  s.materials = {m};
  Object o;
  o.name = "moon";
  o.parts.push_back({std::make_shared<Mesh>(makeSphere(1.0f, 48, 24)), 0});
  o.transform.rotateDegrees = {10, 20, 0};
  s.objects.push_back(o);
  for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong})
    for (Rasterizer r : {Rasterizer::Scanline, Rasterizer::Tiled}) {
      SCOPED_TRACE(testing::Message() << "shading " << int(shading) << " rasterizer " << int(r));
      s.render.shading = shading;
      s.render.lighting = LightingModel::Minnaert;
      const Image image = renderScene(s, nullptr, RenderOptions{r, 1, std::nullopt});
      int disc = 0, even = 0;
      for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
          const std::uint8_t* px = image.pixel(x, y);
          if (px[0] == 0 && px[1] == 0 && px[2] == 0) continue;
          ++disc;
          even += px[0] == 153 && px[1] == 102 && px[2] == 51;
        }
      EXPECT_GT(disc, 1000);
      EXPECT_EQ(even, disc);
      // Lambert on the same disc: darker toward the limb, so not even.
      s.render.lighting = LightingModel::Lambert;
      const Image lambert = renderScene(s, nullptr, RenderOptions{r, 1, std::nullopt});
      int lambertEven = 0;
      for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) lambertEven += lambert.pixel(x, y)[0] == 153;
      EXPECT_LT(lambertEven, disc / 2);
    }
}

// ---- every shading mode of the reference renderer -----------------------------------------------------

namespace {

using phong::test::kSparser;  // tests/unit/sanitizers.h

Scene sphereScene(LightingModel model, Shading shading, const Params& p) {
  Scene s;
  s.image.width = 48;
  s.image.height = 48;
  s.camera.specified = true;
  s.camera.position = {0.3f, 0.2f, 4.0f};
  s.camera.fovy = 38;
  s.render.shading = shading;
  s.render.lighting = model;
  s.globalAmbient = {0.08f, 0.08f, 0.1f};
  Light point;
  point.position = {1.5f, 1.8f, 2.5f};
  point.ambient = {0.05f, 0.05f, 0.05f};
  point.linearAttenuation = 0.1f;
  point.quadraticAttenuation = 0.03f;
  Light spot;
  spot.type = LightType::Spot;
  spot.position = {-1.2f, 0.8f, 3.0f};
  spot.spotDirection = {1.2f, -0.8f, -3.0f};
  spot.spotCutoff = 25;
  spot.spotExponent = 6;
  spot.diffuse = {0.4f, 0.5f, 0.6f};
  spot.specular = {0.5f, 0.5f, 0.5f};
  s.lights = {point, spot};
  s.materials = {materialWith(p)};
  Object o;
  o.name = "sphere";
  o.parts.push_back({std::make_shared<Mesh>(makeSphere(1.0f, 14, 8)), 0});
  o.transform.rotateDegrees = {25, 35, 0};
  s.objects.push_back(o);
  return s;
}

struct ModeTally {
  int compared = 0, nearEdge = 0, worst = 0;
};

// The reference renderer's bytes at sampled pixels against the paper's equation at the points the mode
// evaluates it: flat, the centroid with the face normal (both computed here from the vertices); gouraud,
// the clamped colours at the three vertices (their positions and normals) interpolated with the pixel's
// weights; phong, the pixel's position with the interpolated normal renormalised. Positions and normals
// are the explanation's (phong/explain.h); E is toward the camera from there.
ModeTally compareMode(LightingModel model, Shading shading, const Params& p) {
  const Scene s = sphereScene(model, shading, p);
  const Image image = renderScene(s, nullptr, RenderOptions{Rasterizer::Scanline, 1, std::nullopt});
  const D3 eye = d3(s.camera.position);
  const Material& m = s.materials[0];
  ModeTally t;
  auto colourAt = [&](D3 P, D3 N, double* edge) {
    return paperColour(model, p, s.lights, m, s.globalAmbient, P, N, norm(eye - P), edge);
  };
  const int step = 3 * kSparser;
  for (int y = 1; y < s.image.height; y += step)
    for (int x = 1; x < s.image.width; x += step) {
      const PixelExplanation e = explainPixel(s, x, y);
      if (e.background) continue;
      EXPECT_EQ(e.lighting, model);
      EXPECT_EQ(e.shading, shading);
      EXPECT_FALSE(e.clipped);
      D3 expected;
      double edge = 0;
      if (shading == Shading::Flat) {
        const D3 A = d3(e.vertices[0].P), B = d3(e.vertices[1].P), C = d3(e.vertices[2].P);
        const D3 centroid = (A + B + C) * (1.0 / 3.0);
        D3 n = norm(cross(B - A, C - A));
        if (dot(n, d3(e.vertices[0].N) + d3(e.vertices[1].N) + d3(e.vertices[2].N)) < 0) n = -n;
        EXPECT_LT(std::sqrt(dot(centroid - d3(e.centroid), centroid - d3(e.centroid))), 1e-5);
        EXPECT_LT(std::sqrt(dot(n - d3(e.faceNormal), n - d3(e.faceNormal))), 1e-4);
        expected = clamp01(colourAt(centroid, n, &edge));
      } else if (shading == Shading::Gouraud) {
        const double w[3] = {e.barycentric.x, e.barycentric.y, e.barycentric.z};
        edge = std::numeric_limits<double>::infinity();
        for (int i = 0; i < 3; ++i) {
          double vertexEdge = 0;
          const D3 c = clamp01(colourAt(d3(e.vertices[i].P), norm(d3(e.vertices[i].N)), &vertexEdge));
          expected = expected + c * w[i];
          edge = std::min(edge, vertexEdge);
        }
      } else {
        expected = clamp01(colourAt(d3(e.point.P), norm(d3(e.NX)), &edge));
        EXPECT_LT(std::sqrt(dot(norm(eye - d3(e.point.P)) - d3(e.point.E), norm(eye - d3(e.point.P)) - d3(e.point.E))),
                  1e-5);
      }
      if (edge < kEdge) {
        ++t.nearEdge;
        continue;
      }
      const std::uint8_t* px = image.pixel(x, y);
      const int d = std::max({std::abs(px[0] - byteOf(expected.x)), std::abs(px[1] - byteOf(expected.y)),
                              std::abs(px[2] - byteOf(expected.z))});
      EXPECT_LE(d, 1) << lightingModelInfo(model).name << " shading " << int(shading) << " pixel " << x << "," << y
                      << ": " << int(px[0]) << " " << int(px[1]) << " " << int(px[2]) << ", the paper "
                      << expected.x * 255 << " " << expected.y * 255 << " " << expected.z * 255;
      t.worst = std::max(t.worst, d);
      ++t.compared;
    }
  return t;
}

}  // namespace

TEST(LightingModelsRender, EveryShadingModeMatchesThePaper) {
  Params p;
  p.sigma = 0.8f;
  p.roughness = 0.25f;
  p.f0 = 0.3f;
  p.minnaert = 0.7f;
  p.toonBands = 4.0f;
  p.toonThreshold = 0.4f;
  for (LightingModel model : kNewModels)
    for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
      const ModeTally t = compareMode(model, shading, p);
      EXPECT_GT(t.compared, 60 / (kSparser * kSparser)) << lightingModelInfo(model).name << " " << int(shading);
      EXPECT_LE(t.nearEdge, std::max(2, t.compared / 20));
      std::printf("%-14s %-8s %3d pixels (%d near an edge), worst %d/255\n",
                  std::string(lightingModelInfo(model).name).c_str(),
                  shading == Shading::Flat ? "flat" : shading == Shading::Gouraud ? "gouraud" : "phong", t.compared,
                  t.nearEdge, t.worst);
    }
}

// ---- what the library says about the models -------------------------------------------------------------

TEST(LightingModels, InfoDescribesEveryModel) {
  const char* names[] = {"phong", "blinn-phong", "lambert", "oren-nayar", "cook-torrance", "minnaert", "toon"};
  const bool shininess[] = {true, true, false, false, false, false, true};
  const auto models = lightingModels();
  ASSERT_EQ(models.size(), std::size(names));
  ASSERT_EQ(kLightingModelCount, static_cast<int>(std::size(names)));
  for (std::size_t i = 0; i < models.size(); ++i) {
    const LightingModelInfo& m = models[i];
    SCOPED_TRACE(m.name);
    EXPECT_EQ(m.name, names[i]);
    EXPECT_EQ(static_cast<std::size_t>(m.model), i);
    EXPECT_EQ(&lightingModelInfo(m.model), &m);
    EXPECT_FALSE(m.title.empty());
    EXPECT_FALSE(m.source.empty());
    EXPECT_FALSE(m.diffuse.empty());
    EXPECT_FALSE(m.specular.empty());
    EXPECT_EQ(m.usesShininess, shininess[i]);
    EXPECT_LE(m.quantities.size(), static_cast<std::size_t>(lighting::kMaxQuantities));
    for (const LightingModelQuantity& q : m.quantities) {
      EXPECT_FALSE(q.name.empty());
      EXPECT_FALSE(q.formula.empty()) << q.name;
    }
    for (const LightingModelParameter& p : m.parameters) {
      EXPECT_LT(p.min, p.max) << p.name;
      EXPECT_GE(p.defaultValue, p.min) << p.name;
      EXPECT_LE(p.defaultValue, p.max) << p.name;
      EXPECT_FALSE(p.meaning.empty()) << p.name;
      EXPECT_EQ(findLightingModelParameter(p.name), &*std::find_if(
                    lightingModelParameters().begin(), lightingModelParameters().end(),
                    [&](const LightingModelParameter& q) { return q.name == p.name; }));
      EXPECT_EQ(lightingModelParameterProblem(p, p.defaultValue), "") << p.name;
    }
    // The scene format's name reads back as the model.
    const Scene s = parseScene(nlohmann::json{{"render", {{"lighting", names[i]}}}}.dump(), "test.json");
    EXPECT_EQ(s.render.lighting, m.model);
  }
  // The documented parameters (docs/scene-format.md): which model reads each, its default and range.
  struct Expected {
    LightingModel model;
    const char* name;
    float defaultValue, min, max;
    bool integer;
  };
  const Expected expected[] = {
      {LightingModel::OrenNayar, "sigma", 0.5f, 0.0f, 1.5707964f, false},
      {LightingModel::CookTorrance, "roughness", 0.3f, 0.001f, 1.0f, false},
      {LightingModel::CookTorrance, "f0", 0.04f, 0.0f, 1.0f, false},
      {LightingModel::Minnaert, "minnaert", 0.5f, 0.0f, 16.0f, false},
      {LightingModel::Toon, "toonBands", 3.0f, 1.0f, 255.0f, true},
      {LightingModel::Toon, "toonSpecularThreshold", 0.5f, 0.0f, 1.0f, false},
  };
  ASSERT_EQ(lightingModelParameters().size(), std::size(expected));
  for (const Expected& x : expected) {
    SCOPED_TRACE(x.name);
    const LightingModelParameter* p = findLightingModelParameter(x.name);
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(p->defaultValue, x.defaultValue);
    EXPECT_EQ(p->min, x.min);
    EXPECT_EQ(p->max, x.max);
    EXPECT_EQ(p->integer, x.integer);
    const auto& own = lightingModelInfo(x.model).parameters;
    EXPECT_TRUE(std::any_of(own.begin(), own.end(), [&](const LightingModelParameter& q) { return q.name == x.name; }));
  }
  EXPECT_EQ(findLightingModelParameter("shininess"), nullptr);
  EXPECT_NE(lightingModelParameterProblem(*findLightingModelParameter("toonBands"), 2.5), "");
  EXPECT_NE(lightingModelParameterProblem(*findLightingModelParameter("roughness"), 0.0), "");
}

// A material without a model's parameters is drawn with their defaults: the same as with the defaults set.
TEST(LightingModels, UnsetParametersAreTheDefaults) {
  Material unset = materialWith(Params{});
  unset.parameters.clear();
  const Material set = materialWith(Params{});
  for (LightingModel model : kNewModels) {
    const lighting::SurfaceMaterial a = lighting::prepareMaterial(unset, model), b = lighting::prepareMaterial(set, model);
    EXPECT_EQ(a.model, b.model) << lightingModelInfo(model).name;
  }
}

// Out of range, each parameter is refused with the JSON path of its value; at its bounds it is read.
TEST(LightingModelsScene, ParserRefusesEveryParameterOutOfRange) {
  auto errorOf = [](const nlohmann::json& j) -> std::optional<Error> {
    try {
      parseScene(j.dump(), "test.json");
    } catch (const Error& e) {
      return e;
    }
    return std::nullopt;
  };
  for (const LightingModelParameter& p : lightingModelParameters()) {
    SCOPED_TRACE(p.name);
    const double span = double(p.max) - double(p.min);
    std::vector<double> bad = {double(p.min) - 0.01 * span, double(p.max) + 0.01 * span, -1e6, 1e6};
    if (p.integer) bad.push_back(double(p.min) + 1.5);
    for (double v : bad) {
      const std::optional<Error> e = errorOf({{"materials", {{"m", {{std::string(p.name), v}}}}}});
      ASSERT_TRUE(e.has_value()) << v;
      EXPECT_EQ(e->code(), ErrorCode::InvalidValue) << e->what();
      EXPECT_EQ(e->where(), "materials.m." + std::string(p.name)) << e->what();
      EXPECT_EQ(e->file(), "test.json");
      EXPECT_NE(e->message().find("must be"), std::string::npos) << e->message();
    }
    const std::optional<Error> wrongType = errorOf({{"materials", {{"m", {{std::string(p.name), "1"}}}}}});
    ASSERT_TRUE(wrongType.has_value());
    EXPECT_EQ(wrongType->where(), "materials.m." + std::string(p.name));
    for (float v : {p.min, p.max}) {
      const Scene s = parseScene(nlohmann::json{{"materials", {{"m", {{std::string(p.name), v}}}}}}.dump(), "test.json");
      const auto it = std::find_if(s.materials.begin(), s.materials.end(), [](const Material& m) { return m.name == "m"; });
      ASSERT_NE(it, s.materials.end());
      ASSERT_EQ(it->parameters.size(), 1u);
      EXPECT_EQ(it->parameters.at(std::string(p.name)), v);
    }
  }
}

// The writer keeps every parameter a material sets, bit for bit, and adds none to one that sets none; the
// scene read back renders to the same bytes with each new model.
TEST(LightingModelsScene, WriterRoundTripsTheParameters) {
  namespace fs = std::filesystem;
  const nlohmann::json scene = {
      {"image", {{"width", 40}, {"height", 30}}},
      {"materials",
       {{"rough", {{"sigma", 1.1f}, {"roughness", 0.123457f}, {"f0", 0.7f}, {"minnaert", 3.3f},
                   {"toonBands", 7}, {"toonSpecularThreshold", 0.35f}, {"specular", {0.5, 0.5, 0.5}}}},
        {"plain", {{"diffuse", {0.3, 0.6, 0.2}}}}}},
      {"objects",
       {{{"mesh", {{"primitive", "sphere"}}}, {"material", "rough"}, {"transform", {{"translate", {-0.8, 0, 0}}}}},
        {{"mesh", {{"primitive", "cube"}}}, {"material", "plain"}, {"transform", {{"translate", {0.9, 0, 0}}}}}}}};
  const fs::path dir = fs::temp_directory_path() / ("phong-lighting-models-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "scene.json").string();
  const Scene a = parseScene(scene.dump(), path);
  const Scene b = parseScene(sceneToJson(a, path), path);
  fs::remove_all(dir);
  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (std::size_t i = 0; i < a.materials.size(); ++i) {
    EXPECT_EQ(a.materials[i].name, b.materials[i].name);
    EXPECT_EQ(a.materials[i].parameters, b.materials[i].parameters) << a.materials[i].name;
  }
  const auto rough = std::find_if(b.materials.begin(), b.materials.end(), [](const Material& m) { return m.name == "rough"; });
  ASSERT_NE(rough, b.materials.end());
  EXPECT_EQ(rough->parameters.size(), lightingModelParameters().size());
  EXPECT_EQ(rough->parameters.at("roughness"), 0.123457f);
  const auto plain = std::find_if(b.materials.begin(), b.materials.end(), [](const Material& m) { return m.name == "plain"; });
  ASSERT_NE(plain, b.materials.end());
  EXPECT_TRUE(plain->parameters.empty());
  for (LightingModel model : kNewModels) {
    Scene x = a, y = b;
    x.render.lighting = y.render.lighting = model;
    EXPECT_EQ(renderScene(x).rgb, renderScene(y).rgb) << lightingModelInfo(model).name;
  }
}
