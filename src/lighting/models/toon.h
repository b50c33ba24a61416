// Cel (toon) shading: the Phong model's two weights quantised into flat bands, as cartoon renderers do
// (A. Lake, C. Marshall, M. Harris, M. Blackstein, "Stylized Rendering Techniques for Scalable Real-Time
// 3D Animation", NPAR 2000; P. Decaudin, "Cartoon-Looking Rendering of 3D-Scenes", INRIA 1996):
//
//   diffuse  = ⌈n·min(N·L, 1)⌉/n    where N·L > 0, else 0      (n = toonBands: 1/n, 2/n, …, 1)
//   specular = 1 where max(R·E, 0)^Msh > t and N·L > 0, else 0  (t = toonSpecularThreshold)
//
// R = 2N(N·L) − L as Phong's. A band's edge is where a weight crosses a threshold: there a last-bit
// difference between two evaluations picks the other band (the tests compare away from the edges).
//
// Two places where the float evaluation would leave the formula by more than a rounding
// (tests/unit/test_lighting_models.cpp found both):
//   - N·L = 1 and R·E = 1 are the ends of the bands, not edges, but in float the dot product of two unit
//     vectors comes out 1 + 2^−23 for some directions: ⌈n·N·L⌉/n was then (n + 1)/n (2 with one band) at
//     normal incidence, and a threshold of 1 was exceeded. Both are taken at most 1.
//   - t = 0 means a highlight wherever R·E > 0, but max(R·E, 0)^Msh underflows to 0 in float for small
//     R·E (below 2^(−149/Msh): 0.45 for Msh = 128), so f > 0 lost most of it. For t = 0 the test is
//     R·E > 0 (the same where f does not underflow; f = 1 > 0 for Msh = 0 as before). A positive t below
//     float's range (< 2^−126) still meets f's underflow.
#pragma once

#include "lighting/model.h"

namespace phong::lighting::models {

struct Toon {
  static constexpr std::string_view kTitle = "Toon (cel)";
  static constexpr std::string_view kSource =
      "A. Lake et al., Stylized Rendering Techniques for Scalable Real-Time 3D Animation (NPAR 2000)";
  static constexpr std::string_view kDiffuse = "⌈n·min(N·L, 1)⌉/n";
  static constexpr std::string_view kSpecular = "max(R·E, 0)^Msh > t ? 1 : 0";
  static constexpr std::string_view kDirection = "R";
  static constexpr bool kUsesShininess = true;
  static constexpr bool kPowerOfTwoLoops = false;
  static constexpr std::array<LightingModelParameter, 2> kParameters{{
      {"toonBands", 3.0f, 1.0f, 255.0f, true, "Toon: the number n of diffuse bands"},
      {"toonSpecularThreshold", 0.5f, 0.0f, 1.0f, false,
       "Toon: the specular highlight is where max(R·E, 0)^Msh exceeds it"},
  }};
  static constexpr std::array<LightingModelQuantity, 2> kQuantities{{
      {"R·E", "2(N·L)(N·E) − L·E"},
      {"(R·E)^Msh", "max(R·E, 0)^Msh"},
  }};

  // k[3]: 1 where t = 0 (the highlight is where R·E > 0), else 0.
  static ModelConstants prepare(std::span<const float> p) {
    return {p[0], 1.0f / p[0], p[1], p[1] <= 0.0f ? 1.0f : 0.0f};
  }

  template <class T, class Power>
  PHONG_LIGHTING_INLINE static ModelTerms<T> terms(const LightGeometry<T>& g, const Vec3<T>& N, const Vec3<T>& E,
                                                   const ModelConstants& k, const Power& power) {
    using std::floor;
    using std::max;
    using std::min;
    const T zero(0.0f), one(1.0f);
    ModelTerms<T> t;
    t.direction = N * (T(2.0f) * g.NdotL) - g.L;
    t.RdotE = (T(2.0f) * g.NdotToL * dot(N, E) - dot(g.toL, E)) * g.invLV;
    const T base = min(max(t.RdotE, zero), one);
    const T f = min(power(base), one);  // at most 1 also where a fast pow rounds 1^Msh above it
    t.diffuse = select(g.NdotL > zero, -floor(-(min(g.NdotL, one) * T(k[0]))) * T(k[1]), zero);
    t.specular = select(g.NdotL > zero, select(f > T(k[2]), one, select(base > zero, T(k[3]), zero)), zero);
    t.q[0] = t.RdotE;
    t.q[1] = f;
    return t;
  }
};

}  // namespace phong::lighting::models
