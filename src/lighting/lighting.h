// lighting/lighting.h — the reflection models, written once.
//
// This is the single source of truth for the lighting equation. It is private to the library (the public
// headers expose results, not the machinery: phong/explain.h reports every term of a pixel, phong/aov.h
// each term's image): the light loop's compile-time facts and its forced inlining are the fast renderer's. Flat shading evaluates it once per
// triangle, Gouraud once per vertex, Phong once per pixel; the reference uses double, the renderers float,
// and the fast renderer a SIMD batch type: all of them instantiate the templates below.
//
// The equation, in the symbols of the project's source text and with OpenGL's parameter names
// (OpenGL 2.1 specification, section 2.14.1, "Lighting"):
//
//   I = Me + Ga·Ma + Σ_i att_i · spot_i · ( La_i·Ma + Ld_i·Md·d_i + Ls_i·Ms·f_i )
//
//   d_i, f_i: the lighting model's diffuse and specular weights (lighting/models/, one file each; e.g.
//   phong: d = max(N·L, 0), f = max(R·E, 0)^Msh with R = 2N(N·L) − L, and f = 0 wherever N·L <= 0, as
//   OpenGL; Msh = 0 gives f = 1 where N·L > 0 (0^0 = 1)).
//   att = 1 / (kc + kl·|LV| + kq·|LV|²) for point and spot lights, 1 for directional lights.
//   spot = 1 unless the light is a spot with spotCutoff != 180; then 0 outside the cone
//          (−L·D < cos spotCutoff), else max(−L·D, 0)^spotExponent, D = normalize(spotDirection).
//
// Everything is in world space. N, E must be unit vectors. The sum is returned unclamped, term by term;
// clamping to [0,1] and quantising are the caller's (see clampColor/quantize).
//
// The number type T needs +, −, ×, /, comparisons returning a mask type, and these functions found by
// unqualified lookup (std:: for float and double; a SIMD type provides them in its own namespace):
// rsqrt(T) (1/√x), rsqrtFinite(T) (1/√x for finite x > 0; a SIMD type may return NaN for 0 and ±inf, where
// the light's distance LV = LV2·(1/√LV2) is NaN whichever it returns), reciprocal(T) (1/x, for the
// attenuation: a SIMD type may estimate it, as it scales the colour linearly), pow(T, float) (the exponent
// is a material's or a light's parameter, the same for every lane), max(T, T), min(T, T) and
// select(mask, T, T) sqrt(T), floor(T)
// (select, rsqrt, rsqrtFinite and reciprocal are defined in lighting/vec3.h for scalars).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <type_traits>

#include <glm/vec3.hpp>

#include "lighting/model.h"
#include "lighting/models.h"
#include "lighting/vec3.h"
#include "phong/scene.h"

namespace phong::lighting {

// ---- the parameters, prepared once per frame ---------------------------------------------------------

// A light with its world-space quantities derived once (normalised directions, the cone's cosine).
struct LightSource {
  LightType type = LightType::Point;
  glm::vec3 position{0.0f};       // world, point and spot
  glm::vec3 towardLight{0.0f};    // world, unit, directional only: L = −normalize(direction)
  glm::vec3 spotDirection{0.0f};  // world, unit: D
  bool hasCone = false;           // a spot light with spotCutoff != 180
  float spotCosCutoff = -1.0f;
  float spotExponent = 0.0f;
  glm::vec3 La{0.0f}, Ld{1.0f}, Ls{1.0f};
  float kc = 1.0f, kl = 0.0f, kq = 0.0f;
};

LightSource prepareLight(const Light& light);

// The material in the text's symbols, and the constants its lighting model derives from the material's
// parameters (lighting/model.h, ModelConstants).
struct SurfaceMaterial {
  glm::vec3 Ma{0.2f}, Md{0.8f}, Ms{0.0f}, Me{0.0f};
  float Msh = 0.0f;
  ModelConstants model{};
};

// The material for `model`: its parameters (Material::parameters, the model's defaults for those unset)
// prepared by the model.
SurfaceMaterial prepareMaterial(const Material& material, LightingModel model);

// ---- what a light loop may know when it is compiled --------------------------------------------------

// The model is always known when a light loop is compiled (evaluate dispatches on it once, outside the
// loop). The lights' types and cones and the shininess are read as the loop runs: right for every light,
// but in a SIMD loop over the lights those are branches, and branches split the loop's body into pieces
// the processor cannot overlap (measured: the 8-light plane one thread 17.1 -> 13.5 ms without them). A
// fast renderer that knows more can say so with a Facts type; the arithmetic is the same.
//
// RuntimeFacts<Model>: nothing known but the model.
template <class Model>
struct RuntimeFacts {
  using M = Model;
  static constexpr bool kPointLights = false;
  template <class T>
  PHONG_LIGHTING_INLINE static T specularPower(const T& x, float Msh) {
    using std::pow;
    return pow(x, Msh);
  }
};

// KnownFacts<Model, K>: every light is a point light or a spot light without a cone (LightSource::hasCone
// false; directional lights excluded), and Msh = 2^K, so the power is K squarings, which is how the SIMD
// pow computes a power-of-two exponent (render/tiled/simd_float.h, up to 2^10). K is meaningless for a
// model that does not use the shininess (K = 0 then). For such lights and materials evaluate<T,
// KnownFacts<...>> performs the operations of evaluate<T> on the SIMD type (where the branches are gone
// the compiler may fuse a multiply-add differently: last-bit differences); allPointLights and
// powerOfTwoExponent tell whether they apply.
// Msh up to 2^7 = 128, OpenGL's range (larger ones take the general loop): each K is a light loop of its own
// to compile.
inline constexpr int kMaxSquarings = 7;

template <class Model, int K>
struct KnownFacts {
  static_assert(K >= 0 && K <= kMaxSquarings);
  using M = Model;
  static constexpr bool kPointLights = true;
  template <class T>
  PHONG_LIGHTING_INLINE static T specularPower(const T& x, float) {
    T b = x;
    for (int i = 0; i < K; ++i) b = b * b;
    return b;
  }
};

// PointLightFacts<Model>: every light is a point light or a spot light without a cone, as KnownFacts, with
// any shininess (the power as RuntimeFacts computes it): the branch-free loop for the exponents people
// type (20, 40, 100, 12.5) and for the models whose weights need no power.
template <class Model>
struct PointLightFacts : RuntimeFacts<Model> {
  static constexpr bool kPointLights = true;
};

// K with Msh = 2^K, 0 <= K <= kMaxSquarings, or −1 when Msh is not such a power (0 and fractional ones
// included).
inline int powerOfTwoExponent(float Msh) {
  for (int k = 0; k <= kMaxSquarings; ++k)
    if (Msh == static_cast<float>(1 << k)) return k;
  return -1;
}

// Whether every light is a point light or a spot light without a cone, as KnownFacts and PointLightFacts
// assume.
inline bool allPointLights(std::span<const LightSource> lights) {
  for (const LightSource& light : lights)
    if (light.type == LightType::Directional || light.hasCone) return false;
  return true;
}

// ---- one light ---------------------------------------------------------------------------------------

// Every intermediate quantity of one light's contribution, for the renderers and for explaining a pixel.
template <class T>
struct LightTerms {
  Vec3<T> L;        // unit, from the point toward the light
  T LV;             // |LV|, the distance from the light to the point (0 for directional lights)
  T att;            // attenuation
  T spot;           // spotlight factor
  T NdotL;          // N·L, unclamped
  Vec3<T> R;        // the model's direction (phong: R, the reflection of L about N; blinn-phong: H); or zero
  T RdotE;          // phong: R·E; blinn-phong: N·H; others: the model's specular base, or 0 (unclamped)
  T diffuseWeight;  // the model's weight of Ld·Md: max(N·L, 0) for Phong, Blinn-Phong and Lambert
  T f;              // the model's weight of Ls·Ms: max(R·E, 0)^Msh for Phong, 0 where N·L <= 0
  std::array<T, kMaxQuantities> quantities;  // the model's own (Model::kQuantities)
  Vec3<T> ambient;  // att·spot·La·Ma      (the text's I_la, attenuated)
  Vec3<T> diffuse;  // att·spot·Ld·Md·diffuseWeight
  Vec3<T> specular; // att·spot·Ls·Ms·f
};

// What a model computes once per point, whatever the light (lighting/model.h, perPoint), or nothing.
struct NoPerPoint {};
template <class Model, class T>
PHONG_LIGHTING_INLINE auto perPointOf(const Vec3<T>& N, const Vec3<T>& E, const ModelConstants& k) {
  if constexpr (requires { Model::template perPoint<T>(N, E, k); })
    return Model::template perPoint<T>(N, E, k);
  else
    return NoPerPoint{};
}

template <class T, class Facts, class PerPoint>
PHONG_LIGHTING_INLINE LightTerms<T> evaluateLight(const LightSource& light, const SurfaceMaterial& m,
                                                  const Vec3<T>& P, const Vec3<T>& N, const Vec3<T>& E,
                                                  const PerPoint& perPoint) {
  using std::max;
  using std::pow;
  const T zero(0.0f), one(1.0f);
  LightTerms<T> t;

  // L, |LV| and att; N·L. For point and spot lights L = toLight/|LV|: the dot products are taken with
  // toLight and scaled by 1/|LV| afterwards (the same quantities, but they need not wait for the reciprocal
  // square root: the fast renderer's light loop is bound by this chain's latency).
  LightGeometry<T> g;
  g.invLV = one;
  g.lengthToL = one;
  if (!Facts::kPointLights && light.type == LightType::Directional) {
    t.L = Vec3<T>::from(light.towardLight);
    t.LV = zero;
    t.att = one;
    g.toL = t.L;
  } else {
    g.toL = Vec3<T>::from(light.position) - P;
    const T LV2 = dot(g.toL, g.toL);
    // LV2 = 0 or inf: LV = LV2·(1/√LV2) is NaN whether 1/√LV2 is inf, 0 (rsqrt's) or NaN (rsqrtFinite's
    // may be), and so are att and every term.
    g.invLV = rsqrtFinite(LV2);
    t.LV = LV2 * g.invLV;
    g.lengthToL = t.LV;
    t.L = g.toL * g.invLV;
    t.att = reciprocal(T(light.kc) + T(light.kl) * t.LV + T(light.kq) * LV2);
  }
  g.L = t.L;
  g.NdotToL = dot(N, g.toL);
  g.NdotL = g.NdotToL * g.invLV;
  t.NdotL = g.NdotL;

  // spot: the cosine of the angle between the light's axis D and the ray from the light to the point (−L).
  t.spot = one;
  if (!Facts::kPointLights && light.hasCone) {
    // From toL, as N·L and H: L itself is then only reported, never an operand, whatever a KnownFacts
    // leaves out.
    const T cosAngle = -dot(g.toL, Vec3<T>::from(light.spotDirection)) * g.invLV;
    t.spot = select(cosAngle >= T(light.spotCosCutoff), pow(max(cosAngle, zero), light.spotExponent), zero);
  }

  const float Msh = m.Msh;
  const auto power = [Msh](const T& x) PHONG_LIGHTING_LAMBDA { return Facts::specularPower(x, Msh); };
  // Initialised by the call itself: assigning to a default-constructed ModelTerms made GCC keep the
  // copies (Lambert's 8-light plane 19 -> 35 ms).
  const ModelTerms<T> w = [&]() PHONG_LIGHTING_LAMBDA {
    if constexpr (std::is_same_v<PerPoint, NoPerPoint>)
      return Facts::M::template terms<T>(g, N, E, m.model, power);
    else
      return Facts::M::template terms<T>(g, N, E, m.model, power, perPoint);
  }();
  t.R = w.direction;
  t.RdotE = w.RdotE;
  t.diffuseWeight = w.diffuse;
  t.f = w.specular;
  t.quantities = w.q;

  const T scale = t.att * t.spot;
  t.ambient = Vec3<T>::from(light.La * m.Ma) * scale;
  t.diffuse = Vec3<T>::from(light.Ld * m.Md) * (scale * t.diffuseWeight);
  t.specular = Vec3<T>::from(light.Ls * m.Ms) * (scale * t.f);
  return t;
}

template <class T, class Facts>
PHONG_LIGHTING_INLINE LightTerms<T> evaluateLight(const LightSource& light, const SurfaceMaterial& m,
                                                  const Vec3<T>& P, const Vec3<T>& N, const Vec3<T>& E) {
  return evaluateLight<T, Facts>(light, m, P, N, E, perPointOf<typename Facts::M>(N, E, m.model));
}

// ---- all lights --------------------------------------------------------------------------------------

// The equation's terms summed over the lights, before clamping.
template <class T>
struct Reflection {
  Vec3<T> emission;       // Me
  Vec3<T> globalAmbient;  // Ga·Ma (the text's I_ga)
  Vec3<T> ambient;        // Σ att·spot·La·Ma
  Vec3<T> diffuse;        // Σ att·spot·Ld·Md·diffuseWeight
  Vec3<T> specular;       // Σ att·spot·Ls·Ms·f

  Vec3<T> total() const { return emission + globalAmbient + ambient + diffuse + specular; }
  // The equation with a material's texels ke, ka, kd, ks (phong/scene.h, Material): each term times its
  // factor, summed in total()'s order, so that factors of 1 give total()'s bits. The model is linear in
  // the material colours: Ld·(Md·kd)·w = kd·(Ld·Md·w), and each term is evaluated with the untextured
  // material and scaled here, once per point whatever the number of lights.
  Vec3<T> modulated(const Vec3<T>& ke, const Vec3<T>& ka, const Vec3<T>& kd, const Vec3<T>& ks) const {
    return emission * ke + globalAmbient * ka + ambient * ka + diffuse * kd + specular * ks;
  }
  // OpenGL's separate specular colour (GL_SEPARATE_SPECULAR_COLOR, OpenGL 2.1 section 2.14.1): the primary
  // colour without emission (which takes its own map) and the secondary, the specular term.
  Vec3<T> primary() const { return globalAmbient + ambient + diffuse; }
};

// The sums over the lights of one point, and the Reflection they make: what evaluate and evaluateTotals
// share, so that both perform the same operations in the same order.
template <class T>
struct LightSums {
  Vec3<T> a, d, s;  // Σ att·spot·La, Σ att·spot·diffuseWeight·Ld, Σ att·spot·f·Ls
};
template <class T>
PHONG_LIGHTING_INLINE LightSums<T> noLight() {
  const T zero(0.0f);
  return {Vec3<T>(zero, zero, zero), Vec3<T>(zero, zero, zero), Vec3<T>(zero, zero, zero)};
}
// Σ att·spot·La·Ma = Ma·Σ (att·spot)·La, and so on: the light colours are summed with their scalar
// weights (three fused multiply-adds per term and light) and multiplied by the material once. The
// per-light colour terms of evaluateLight are not needed here and compile away.
// A model without a specular term (kHasSpecular) leaves Σ Ls·f at 0.
template <class Model, class T>
PHONG_LIGHTING_INLINE void addLight(LightSums<T>& sums, const LightSource& light, const LightTerms<T>& t) {
  const T scale = t.att * t.spot;
  sums.a += Vec3<T>::from(light.La) * scale;
  sums.d += Vec3<T>::from(light.Ld) * (scale * t.diffuseWeight);
  if constexpr (kHasSpecular<Model>) sums.s += Vec3<T>::from(light.Ls) * (scale * t.f);
}
template <class T>
PHONG_LIGHTING_INLINE Reflection<T> reflectionOf(const LightSums<T>& sums, const SurfaceMaterial& m,
                                                 const glm::vec3& Ga) {
  Reflection<T> r;
  r.emission = Vec3<T>::from(m.Me);
  r.globalAmbient = Vec3<T>::from(Ga * m.Ma);
  r.ambient = sums.a * Vec3<T>::from(m.Ma);
  r.diffuse = sums.d * Vec3<T>::from(m.Md);
  r.specular = sums.s * Vec3<T>::from(m.Ms);
  return r;
}

// I at the world-space point P with unit normal N and unit eye direction E, by the model Facts::M.
template <class T, class Facts>
PHONG_LIGHTING_INLINE Reflection<T> evaluate(std::span<const LightSource> lights, const SurfaceMaterial& m,
                                             const glm::vec3& Ga, const Vec3<T>& P, const Vec3<T>& N,
                                             const Vec3<T>& E) {
  LightSums<T> sums = noLight<T>();
  const auto perPoint = perPointOf<typename Facts::M>(N, E, m.model);  // once, for every light
  for (const LightSource& light : lights)
    addLight<typename Facts::M>(sums, light, evaluateLight<T, Facts>(light, m, P, N, E, perPoint));
  return reflectionOf(sums, m, Ga);
}

// evaluate(...).total() at `count` points (count <= kMax) at once: totals[i] for P[i], N[i], E[i], each
// by the same operations in the same order as evaluate. The loop over the lights is the outer one: a
// light's parameters are read once for all the points, and the points' dependency chains, independent of
// one another, are what the processor overlaps — the light loop of one SIMD batch of points is bound by
// its chain's latency (docs/performance.md).
template <class T, class Facts, int kMax>
PHONG_LIGHTING_INLINE void evaluateTotals(std::span<const LightSource> lights, const SurfaceMaterial& m,
                                          const glm::vec3& Ga, int count, const Vec3<T>* P, const Vec3<T>* N,
                                          const Vec3<T>* E, Vec3<T>* totals) {
  using PerPoint = decltype(perPointOf<typename Facts::M>(N[0], E[0], m.model));
  LightSums<T> sums[kMax];
  PerPoint perPoint[kMax];
  for (int i = 0; i < count; ++i) {
    sums[i] = noLight<T>();
    perPoint[i] = perPointOf<typename Facts::M>(N[i], E[i], m.model);
  }
  for (const LightSource& light : lights)
    for (int i = 0; i < count; ++i)
      addLight<typename Facts::M>(sums[i], light, evaluateLight<T, Facts>(light, m, P[i], N[i], E[i], perPoint[i]));
  for (int i = 0; i < count; ++i) totals[i] = reflectionOf(sums[i], m, Ga).total();
}

// ---- the model chosen at run time --------------------------------------------------------------------

// f(Model{}) for the model's type (lighting/models/), one switch over the list.
template <class F>
PHONG_LIGHTING_INLINE decltype(auto) withModel(LightingModel model, F&& f) {
  switch (model) {
#define PHONG_MODEL_CASE(Type, name) \
  case LightingModel::Type:          \
    return f(models::Type{});
    PHONG_LIGHTING_MODELS(PHONG_MODEL_CASE)
#undef PHONG_MODEL_CASE
  }
  return f(models::Phong{});
}

template <class T>
PHONG_LIGHTING_INLINE LightTerms<T> evaluateLight(LightingModel model, const LightSource& light,
                                                  const SurfaceMaterial& m, const Vec3<T>& P, const Vec3<T>& N,
                                                  const Vec3<T>& E) {
  return withModel(model, [&](auto M) PHONG_LIGHTING_LAMBDA {
    return evaluateLight<T, RuntimeFacts<decltype(M)>>(light, m, P, N, E);
  });
}

template <class T>
PHONG_LIGHTING_INLINE Reflection<T> evaluate(LightingModel model, std::span<const LightSource> lights,
                                             const SurfaceMaterial& m, const glm::vec3& Ga, const Vec3<T>& P,
                                             const Vec3<T>& N, const Vec3<T>& E) {
  return withModel(model, [&](auto M) PHONG_LIGHTING_LAMBDA {
    return evaluate<T, RuntimeFacts<decltype(M)>>(lights, m, Ga, P, N, E);
  });
}

// ---- from the sum to the pixel -----------------------------------------------------------------------

// The sum over all lights is clamped to [0,1] once (OpenGL 2.1 section 2.14.1, "clamped to [0,1]").
template <class T>
PHONG_LIGHTING_INLINE Vec3<T> clampColor(const Vec3<T>& c) {
  using std::max;
  using std::min;
  const T zero(0.0f), one(1.0f);
  return {min(max(c.x, zero), one), min(max(c.y, zero), one), min(max(c.z, zero), one)};
}

// round(255·c) of a clamped channel; no gamma (linear, as OpenGL without sRGB framebuffers).
// Values outside [0,1] are clamped here too, and NaN gives 0, so no input can produce an out-of-range byte.
inline std::uint8_t quantize(float c) {
  c = c > 0.0f ? (c < 1.0f ? c : 1.0f) : 0.0f;
  return static_cast<std::uint8_t>(std::lround(c * 255.0f));
}
inline std::uint8_t quantize(double c) {
  c = c > 0.0 ? (c < 1.0 ? c : 1.0) : 0.0;
  return static_cast<std::uint8_t>(std::lround(c * 255.0));
}

}  // namespace phong::lighting
