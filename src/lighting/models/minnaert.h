// Minnaert's darkening law for the Moon and planets (M. Minnaert, "The Reciprocity Principle in Lunar
// Photometry", Astrophysical Journal 93, 1941):
//
//   diffuse = (N·L)^k · (N·E)^(k − 1)     where N·L > 0 and N·E > 0, else 0
//
// k = 1 is Lambert; k = 1/2 with the light behind the viewer (N·L = N·E) gives a disc of even brightness,
// the full Moon's. (N·E)^(k−1) is computed once per point (perPoint), (N·L)^k once per light. No
// specular term.
#pragma once

#include "lighting/model.h"

namespace phong::lighting::models {

struct Minnaert {
  static constexpr std::string_view kTitle = "Minnaert";
  static constexpr std::string_view kSource = "M. Minnaert, The Reciprocity Principle in Lunar Photometry (1941)";
  static constexpr std::string_view kDiffuse = "(N·L)^k·(N·E)^(k−1)";
  static constexpr std::string_view kSpecular = "0";
  static constexpr std::string_view kDirection = "";
  static constexpr bool kUsesShininess = false;
  static constexpr bool kPowerOfTwoLoops = false;
  static constexpr std::array<LightingModelParameter, 1> kParameters{{
      {"minnaert", 0.5f, 0.0f, 16.0f, false, "Minnaert: the darkening exponent k (1: Lambert)"},
  }};
  static constexpr std::array<LightingModelQuantity, 2> kQuantities{{
      {"N·E", "cos θr"},
      {"k", "the material's minnaert"},
  }};

  static ModelConstants prepare(std::span<const float> p) { return {p[0], 0.0f, 0.0f, 0.0f}; }

  // (N·E)^(k−1) depends on the point only: once per point, where N·E > 0 (0 elsewhere).
  template <class T>
  struct PerPoint {
    T NdotE, eyeFactor;
  };
  template <class T>
  PHONG_LIGHTING_INLINE static PerPoint<T> perPoint(const Vec3<T>& N, const Vec3<T>& E, const ModelConstants& k) {
    using std::pow;
    const T zero(0.0f), one(1.0f);
    const T NdotE = dot(N, E);
    const auto seen = NdotE > zero;
    return {NdotE, select(seen, pow(select(seen, NdotE, one), k[0] - 1.0f), zero)};
  }

  template <class T, class Power>
  PHONG_LIGHTING_INLINE static ModelTerms<T> terms(const LightGeometry<T>& g, const Vec3<T>&, const Vec3<T>&,
                                                   const ModelConstants& k, const Power&, const PerPoint<T>& pp) {
    using std::max;
    using std::pow;
    const T zero(0.0f);
    ModelTerms<T> t;
    t.direction = Vec3<T>(zero, zero, zero);
    t.RdotE = zero;
    t.diffuse = select(g.NdotL > zero, pow(max(g.NdotL, zero), k[0]) * pp.eyeFactor, zero);
    t.specular = zero;
    t.q[0] = pp.NdotE;
    t.q[1] = T(k[0]);
    return t;
  }
};

}  // namespace phong::lighting::models
