// lighting/model.h — what a lighting model is: the one interface every file in lighting/models/ implements.
//
// The equation around a model is the same for all of them (lighting.h, OpenGL 2.1 section 2.14.1):
//
//   I = Me + Ga·Ma + Σ_i att_i · spot_i · ( La_i·Ma + Ld_i·Md·diffuse_i + Ls_i·Ms·specular_i )
//
// A model computes one light's two weights, diffuse and specular, from the light's geometry at the point
// (LightGeometry: L and N·L, already attenuated and coned by the caller), N and E. Nothing else differs
// between models: attenuation, spot cones, La/Ld/Ls, emission and global ambient keep OpenGL's meaning.
//
// A model is a struct in phong::lighting::models named as its enumerator in phong/lighting_models.h, with
//
//   static constexpr LightingModelInfo-like facts:
//     kTitle, kSource, kDiffuse, kSpecular (formulas), kUsesShininess,
//     kParameters (std::array<LightingModelParameter, n>), kQuantities (std::array<LightingModelQuantity, n>,
//     n <= kMaxQuantities), kDirection ("R", "H" or "": a vector explain reports)
//     kPowerOfTwoLoops: the fast renderer compiles a light loop per power-of-two shininess (Msh = 2^K as
//     K squarings; only where the specular weight is base^Msh)
//   static ModelConstants prepare(std::span<const float> parameters)   (values in kParameters' order)
//   template <class T, class Power>
//   static ModelTerms<T> terms(const LightGeometry<T>& g, const Vec3<T>& N, const Vec3<T>& E,
//                              const ModelConstants& k, const Power& power)
//
// A model may also compute what does not depend on the light once per point (N·E and its powers, say):
//   template <class T> static PerPoint<T> perPoint(const Vec3<T>& N, const Vec3<T>& E, const ModelConstants& k)
// and then `terms` takes it as a last argument, const PerPoint<T>&; evaluate calls perPoint once before
// the loop over the lights.
//
// `terms` is evaluated on float, double and the SIMD batch types alike, so it may use only what lighting.h
// lists for T (no branches on values: select). power(x) is x^Msh (Msh the material's shininess), computed
// as the light loop knows best (K squarings for a known power of two). The quantities it fills are for
// explain: where a loop does not read them, they compile away.
#pragma once

#include <array>
#include <span>

#include "lighting/vec3.h"
#include "phong/lighting_models.h"

namespace phong::lighting {

// A model's constants, derived once per material from its parameters (e.g. Oren–Nayar's A and B from σ).
inline constexpr int kMaxModelConstants = 4;
using ModelConstants = std::array<float, kMaxModelConstants>;

inline constexpr int kMaxQuantities = 8;

// One light's geometry at the point.
template <class T>
struct LightGeometry {
  Vec3<T> toL;    // toward the light, up to the positive factor invLV: L = toL·invLV (directional: toL = L)
  T invLV;        // 1/|toL| (1 for directional lights)
  T lengthToL;    // |toL| (1 for directional lights)
  Vec3<T> L;      // unit, toward the light
  T NdotToL;      // N·toL
  T NdotL;        // N·L, unclamped
};

// What a model returns for one light.
template <class T>
struct ModelTerms {
  T diffuse;       // the weight of Ld·Md (the cosine included: Lambert's is max(N·L, 0))
  T specular;      // the weight of Ls·Ms
  Vec3<T> direction;  // kDirection's vector (R, H), zero where the model has none
  T RdotE;         // phong: R·E; blinn-phong: N·H; others: the specular base or 0 (unclamped)
  std::array<T, kMaxQuantities> q;  // kQuantities' values, in order
};

}  // namespace phong::lighting
