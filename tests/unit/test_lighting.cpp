// The reflection model against values computed by hand (the expected numbers are derived in the comments).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "lighting/lighting.h"

using namespace phong;
using namespace phong::lighting;
using V = Vec3<double>;

namespace {

constexpr double kEps = 1e-6;
const double kSqrt2 = std::sqrt(2.0);

void expectVec(const V& v, double x, double y, double z, double eps = kEps) {
  EXPECT_NEAR(v.x, x, eps);
  EXPECT_NEAR(v.y, y, eps);
  EXPECT_NEAR(v.z, z, eps);
}

Light pointLight(glm::vec3 position) {
  Light l;
  l.type = LightType::Point;
  l.position = position;
  return l;
}

SurfaceMaterial material(glm::vec3 Ma, glm::vec3 Md, glm::vec3 Ms, float Msh, glm::vec3 Me = glm::vec3(0)) {
  SurfaceMaterial m;
  m.Ma = Ma;
  m.Md = Md;
  m.Ms = Ms;
  m.Msh = Msh;
  m.Me = Me;
  return m;
}

}  // namespace

// Light straight above the point, eye straight above: N·L = 1, R = N, R·E = 1, every term at full strength.
TEST(Lighting, HeadOnEveryTerm) {
  Light l = pointLight({0, 0, 1});
  l.ambient = {0.1f, 0.1f, 0.1f};
  const LightSource s = prepareLight(l);
  const SurfaceMaterial m = material({0.2f, 0.2f, 0.2f}, {0.5f, 0.4f, 0.3f}, {0.5f, 0.5f, 0.5f}, 10);
  const V P(0, 0, 0), N(0, 0, 1), E(0, 0, 1);
  const LightTerms<double> t = evaluateLight(LightingModel::Phong, s, m, P, N, E);
  EXPECT_NEAR(t.LV, 1.0, kEps);
  EXPECT_NEAR(t.att, 1.0, kEps);
  EXPECT_NEAR(t.NdotL, 1.0, kEps);
  expectVec(t.R, 0, 0, 1);
  EXPECT_NEAR(t.RdotE, 1.0, kEps);
  expectVec(t.ambient, 0.02, 0.02, 0.02);   // La·Ma = 0.1·0.2
  expectVec(t.diffuse, 0.5, 0.4, 0.3);      // Ld·Md·1
  expectVec(t.specular, 0.5, 0.5, 0.5);     // Ls·Ms·1^10

  const std::vector<LightSource> lights{s};
  const Reflection<double> r = evaluate<double>(LightingModel::Phong, lights, m, {0.2f, 0.2f, 0.2f}, P, N, E);
  expectVec(r.globalAmbient, 0.04, 0.04, 0.04);  // Ga·Ma = 0.2·0.2
  expectVec(r.total(), 0.04 + 0.02 + 0.5 + 0.5, 0.04 + 0.02 + 0.4 + 0.5, 0.04 + 0.02 + 0.3 + 0.5);
}

// Light at 45° from the normal at distance √2 with all three attenuation coefficients; eye on the normal.
// att = 1/(1 + 0.5·√2 + 0.25·2); N·L = cos 45°; R = (−1, 0, 1)/√2 so R·E = cos 45°; H bisects L and E, so
// N·H = cos 22.5°.
TEST(Lighting, AttenuationAndAngles) {
  Light l = pointLight({1, 0, 1});
  l.constantAttenuation = 1.0f;
  l.linearAttenuation = 0.5f;
  l.quadraticAttenuation = 0.25f;
  const LightSource s = prepareLight(l);
  const SurfaceMaterial m = material({0, 0, 0}, {1, 1, 1}, {1, 1, 1}, 4);
  const V P(0, 0, 0), N(0, 0, 1), E(0, 0, 1);
  const double att = 1.0 / (1.0 + 0.5 * kSqrt2 + 0.25 * 2.0);
  const double c45 = 1.0 / kSqrt2, c225 = std::cos(M_PI / 8.0);

  const LightTerms<double> p = evaluateLight(LightingModel::Phong, s, m, P, N, E);
  EXPECT_NEAR(p.LV, kSqrt2, 1e-6);
  EXPECT_NEAR(p.att, att, 1e-6);
  expectVec(p.L, c45, 0, c45);
  EXPECT_NEAR(p.NdotL, c45, 1e-6);
  expectVec(p.R, -c45, 0, c45);
  EXPECT_NEAR(p.RdotE, c45, 1e-6);
  EXPECT_NEAR(p.diffuse.x, att * c45, 1e-6);
  EXPECT_NEAR(p.specular.x, att * std::pow(c45, 4), 1e-6);

  const LightTerms<double> b = evaluateLight(LightingModel::BlinnPhong, s, m, P, N, E);
  EXPECT_NEAR(b.RdotE, c225, 1e-6);  // N·H
  EXPECT_NEAR(b.specular.x, att * std::pow(c225, 4), 1e-6);
  EXPECT_NEAR(b.diffuse.x, p.diffuse.x, 1e-12);

  const LightTerms<double> lam = evaluateLight(LightingModel::Lambert, s, m, P, N, E);
  expectVec(lam.specular, 0, 0, 0);
  EXPECT_NEAR(lam.diffuse.x, p.diffuse.x, 1e-12);
}

// A light grazing from below the surface: N·L < 0 although R·E > 0. OpenGL (and we) give no specular.
TEST(Lighting, SpecularGatedByNdotL) {
  const LightSource s = prepareLight(pointLight({10, 0, -1}));
  const SurfaceMaterial m = material({0, 0, 0}, {1, 1, 1}, {1, 1, 1}, 1);
  const V P(0, 0, 0), N(0, 0, 1);
  const V E = normalize(V(-1, 0, 0.05));
  const LightTerms<double> t = evaluateLight(LightingModel::Phong, s, m, P, N, E);
  ASSERT_LT(t.NdotL, 0.0);
  ASSERT_GT(t.RdotE, 0.9);  // without the gate the highlight would be almost full
  expectVec(t.diffuse, 0, 0, 0);
  expectVec(t.specular, 0, 0, 0);
  const LightTerms<double> b = evaluateLight(LightingModel::BlinnPhong, s, m, P, N, E);
  expectVec(b.specular, 0, 0, 0);
}

// Shininess 0: max(R·E, 0)^0 = 1 wherever N·L > 0, even where R·E <= 0; still nothing where N·L <= 0.
TEST(Lighting, ShininessZeroGivesFullSpecular) {
  const SurfaceMaterial m = material({0, 0, 0}, {0, 0, 0}, {0.25f, 0.5f, 0.75f}, 0);
  const V P(0, 0, 0), N(0, 0, 1);
  const V E = normalize(V(1, 0, 0.1));  // R = (−1,0,1)/√2 below: R·E < 0
  const LightTerms<double> lit = evaluateLight(LightingModel::Phong, prepareLight(pointLight({1, 0, 1})), m, P, N, E);
  ASSERT_LT(lit.RdotE, 0.0);
  expectVec(lit.specular, 0.25, 0.5, 0.75);
  const LightTerms<double> unlit =
      evaluateLight(LightingModel::Phong, prepareLight(pointLight({1, 0, -1})), m, P, N, E);
  expectVec(unlit.specular, 0, 0, 0);
}

// Directional lights: L = −normalize(direction), no attenuation whatever the coefficients.
TEST(Lighting, DirectionalLight) {
  Light l;
  l.type = LightType::Directional;
  l.direction = {0, 0, -3};
  l.constantAttenuation = 4;
  l.quadraticAttenuation = 9;
  const SurfaceMaterial m = material({0, 0, 0}, {0.5f, 0.5f, 0.5f}, {0, 0, 0}, 0);
  const LightTerms<double> t =
      evaluateLight(LightingModel::Phong, prepareLight(l), m, V(100, 5, -7), V(0, 0, 1), V(0, 0, 1));
  EXPECT_NEAR(t.att, 1.0, kEps);
  expectVec(t.L, 0, 0, 1);
  expectVec(t.diffuse, 0.5, 0.5, 0.5);
}

// Spot light straight above, pointing down, cutoff 30°, exponent 2. At a point seen from the light at angle
// θ from its axis: spot = cos²θ inside the cone, 0 outside; the factor also scales the ambient term.
TEST(Lighting, SpotLight) {
  Light l = pointLight({0, 0, 1});
  l.type = LightType::Spot;
  l.spotDirection = {0, 0, -1};
  l.spotCutoff = 30;
  l.spotExponent = 2;
  l.ambient = {1, 1, 1};
  const LightSource s = prepareLight(l);
  const SurfaceMaterial m = material({0.5f, 0.5f, 0.5f}, {1, 1, 1}, {0, 0, 0}, 0);
  const V N(0, 0, 1), E(0, 0, 1);
  // θ = atan(0.5) ≈ 26.6° < 30°: inside.
  const LightTerms<double> in = evaluateLight(LightingModel::Phong, s, m, V(0.5, 0, 0), N, E);
  const double cosTheta = 1.0 / std::sqrt(1.25);
  EXPECT_NEAR(in.spot, cosTheta * cosTheta, 1e-6);
  EXPECT_NEAR(in.ambient.x, 0.5 * cosTheta * cosTheta, 1e-6);
  EXPECT_NEAR(in.diffuse.x, cosTheta * cosTheta * cosTheta, 1e-6);  // spot · N·L, N·L = cos θ
  // θ = 45° > 30°: outside, every term zero, ambient included.
  const LightTerms<double> out = evaluateLight(LightingModel::Phong, s, m, V(1, 0, 0), N, E);
  EXPECT_EQ(out.spot, 0.0);
  expectVec(out.ambient, 0, 0, 0);
  expectVec(out.diffuse, 0, 0, 0);
  // Cutoff 180: no cone, spot = 1 whatever the exponent (OpenGL).
  l.spotCutoff = 180;
  const LightTerms<double> none = evaluateLight(LightingModel::Phong, prepareLight(l), m, V(1, 0, 0), N, E);
  EXPECT_EQ(none.spot, 1.0);
}

// Several lights add; emission and the global ambient term are added once, unattenuated.
TEST(Lighting, SeveralLightsAndEmission) {
  Light a = pointLight({0, 0, 2});
  a.diffuse = {0.5f, 0, 0};
  a.constantAttenuation = 0;
  a.quadraticAttenuation = 1;  // att = 1/4 at distance 2
  Light b;
  b.type = LightType::Directional;
  b.direction = {0, 0, -1};
  b.diffuse = {0, 0.25f, 0};
  const std::vector<LightSource> lights{prepareLight(a), prepareLight(b)};
  const SurfaceMaterial m = material({0.1f, 0.1f, 0.1f}, {1, 1, 1}, {0, 0, 0}, 0, {0, 0, 0.3f});
  const Reflection<double> r =
      evaluate<double>(LightingModel::Phong, lights, m, {1, 1, 1}, V(0, 0, 0), V(0, 0, 1), V(0, 0, 1));
  expectVec(r.emission, 0, 0, 0.3);
  expectVec(r.globalAmbient, 0.1, 0.1, 0.1);
  expectVec(r.diffuse, 0.5 * 0.25, 0.25, 0);
  expectVec(r.total(), 0.1 + 0.125, 0.1 + 0.25, 0.1 + 0.3);
}

// The sum is clamped to [0,1] once, then quantised as round(255·c).
TEST(Lighting, ClampAndQuantize) {
  const V c = clampColor(V(1.7, -0.2, 0.5));
  expectVec(c, 1.0, 0.0, 0.5);
  EXPECT_EQ(quantize(1.0), 255);
  EXPECT_EQ(quantize(0.0), 0);
  EXPECT_EQ(quantize(0.5), 128);         // 127.5 rounds half away from zero
  EXPECT_EQ(quantize(100.0 / 255.0), 100);
  EXPECT_EQ(quantize(std::nan("")), 0);  // never an out-of-range byte
  EXPECT_EQ(quantize(3.0f), 255);
}

// The float instantiation (what the renderers run) agrees with the double one.
TEST(Lighting, FloatAgreesWithDouble) {
  Light l = pointLight({0.3f, 2.0f, 1.5f});
  l.linearAttenuation = 0.2f;
  const std::vector<LightSource> lights{prepareLight(l)};
  const SurfaceMaterial m = material({0.2f, 0.2f, 0.2f}, {0.7f, 0.3f, 0.2f}, {0.9f, 0.9f, 0.9f}, 57);
  const V Nd = normalize(V(0.1, 0.9, 0.3)), Ed = normalize(V(-0.2, 0.5, 1.0));
  for (LightingModel model : {LightingModel::Phong, LightingModel::BlinnPhong, LightingModel::Lambert}) {
    const Reflection<double> d = evaluate<double>(model, lights, m, {0.2f, 0.2f, 0.2f}, V(0.1, 0.2, 0.3), Nd, Ed);
    const Reflection<float> f = evaluate<float>(
        model, lights, m, {0.2f, 0.2f, 0.2f}, Vec3<float>(0.1f, 0.2f, 0.3f),
        Vec3<float>(float(Nd.x), float(Nd.y), float(Nd.z)), Vec3<float>(float(Ed.x), float(Ed.y), float(Ed.z)));
    EXPECT_NEAR(f.total().x, d.total().x, 1e-5);
    EXPECT_NEAR(f.total().y, d.total().y, 1e-5);
    EXPECT_NEAR(f.total().z, d.total().z, 1e-5);
  }
}
