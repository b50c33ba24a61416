// Oren and Nayar's rough diffuse surfaces (M. Oren, S. K. Nayar, "Generalization of Lambert's Reflectance
// Model", SIGGRAPH 1994), the paper's qualitative model: a surface of V-cavities whose slopes have the
// standard deviation σ (radians; σ = 0 is Lambert),
//
//   diffuse = cos θi · (A + B · max(0, cos(φr − φi)) · sin α · tan β),   α = max(θi, θr), β = min(θi, θr)
//   A = 1 − 0.5 σ²/(σ² + 0.33),   B = 0.45 σ²/(σ² + 0.09)
//
// with θi, θr the angles of L and E from N and φ their azimuths. Without angles: cos(φr − φi)·sin θi·sin θr
// = L·E − (N·L)(N·E) = s, and sin α·tan β = sin θi·sin θr / max(cos θi, cos θr), so the bracket is
// A + B·max(s, 0)/max(N·L, N·E) — the same number, no trigonometry. No specular term (as Lambert).
#pragma once

#include "lighting/model.h"

namespace phong::lighting::models {

struct OrenNayar {
  static constexpr std::string_view kTitle = "Oren–Nayar";
  static constexpr std::string_view kSource =
      "M. Oren, S. K. Nayar, Generalization of Lambert's Reflectance Model (SIGGRAPH 1994)";
  static constexpr std::string_view kDiffuse = "max(N·L, 0)·(A + B·max(s, 0)/max(N·L, N·E))";
  static constexpr std::string_view kSpecular = "0";
  static constexpr std::string_view kDirection = "";
  static constexpr bool kUsesShininess = false;
  static constexpr bool kPowerOfTwoLoops = false;
  static constexpr std::array<LightingModelParameter, 1> kParameters{{
      {"sigma", 0.5f, 0.0f, 1.5707964f, false,
       "Oren–Nayar: the standard deviation σ of the facets' slope angle, radians (0: Lambert)"},
  }};
  static constexpr std::array<LightingModelQuantity, 5> kQuantities{{
      {"N·E", "cos θr"},
      {"A", "1 − 0.5·σ²/(σ² + 0.33)"},
      {"B", "0.45·σ²/(σ² + 0.09)"},
      {"s", "L·E − (N·L)(N·E) = cos(φr − φi)·sin θi·sin θr"},
      {"sinα·tanβ·max(cos Δφ, 0)", "max(s, 0)/max(N·L, N·E)"},
  }};

  static ModelConstants prepare(std::span<const float> p) {
    const float s2 = p[0] * p[0];
    return {1.0f - 0.5f * s2 / (s2 + 0.33f), 0.45f * s2 / (s2 + 0.09f), 0.0f, 0.0f};
  }

  template <class T, class Power>
  PHONG_LIGHTING_INLINE static ModelTerms<T> terms(const LightGeometry<T>& g, const Vec3<T>& N, const Vec3<T>& E,
                                                   const ModelConstants& k, const Power&) {
    using std::max;
    const T zero(0.0f);
    ModelTerms<T> t;
    t.direction = Vec3<T>(zero, zero, zero);
    t.RdotE = zero;
    const T NdotE = dot(N, E);
    const T s = dot(g.toL, E) * g.invLV - g.NdotL * NdotE;
    // Where N·L > 0 the divisor is at least N·L; elsewhere the lane is discarded.
    // Linear in the reciprocal: a SIMD estimate of it only scales the B term.
    const T angular = max(s, zero) * reciprocal(max(g.NdotL, NdotE));
    t.diffuse = select(g.NdotL > zero, g.NdotL * (T(k[0]) + T(k[1]) * angular), zero);
    t.specular = zero;
    t.q[0] = NdotE;
    t.q[1] = T(k[0]);
    t.q[2] = T(k[1]);
    t.q[3] = s;
    t.q[4] = angular;
    return t;
  }
};

}  // namespace phong::lighting::models
