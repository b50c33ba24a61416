// Minnaert's darkening law for the Moon and planets (M. Minnaert, "The Reciprocity Principle in Lunar
// Photometry", Astrophysical Journal 93, 1941):
//
//   diffuse = (N·L)^k · (N·E)^(k − 1)     where N·L > 0 and N·E > 0, else 0
//
// k = 1 is Lambert; k = 1/2 with the light behind the viewer (N·L = N·E) gives a disc of even brightness,
// the full Moon's. Computed as (N·L·N·E)^k / N·E: one power with a positive exponent. No specular term.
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

  template <class T, class Power>
  PHONG_LIGHTING_INLINE static ModelTerms<T> terms(const LightGeometry<T>& g, const Vec3<T>& N, const Vec3<T>& E,
                                                   const ModelConstants& k, const Power&) {
    using std::max;
    using std::pow;
    const T zero(0.0f);
    ModelTerms<T> t;
    t.direction = Vec3<T>(zero, zero, zero);
    t.RdotE = zero;
    const T NdotE = dot(N, E);
    const T lit = select(g.NdotL > zero, select(NdotE > zero, NdotE, zero), zero);
    // lit = 0 where N·L <= 0 or N·E <= 0: the power's base is then 0 and the quotient is discarded.
    const T w = pow(max(g.NdotL, zero) * lit, k[0]) / select(lit > zero, lit, T(1.0f));
    t.diffuse = select(lit > zero, w, zero);
    t.specular = zero;
    t.q[0] = NdotE;
    t.q[1] = T(k[0]);
    return t;
  }
};

}  // namespace phong::lighting::models
