// Cel (toon) shading: the Phong model's two weights quantised into flat bands, as cartoon renderers do
// (A. Lake, C. Marshall, M. Harris, M. Blackstein, "Stylized Rendering Techniques for Scalable Real-Time
// 3D Animation", NPAR 2000; P. Decaudin, "Cartoon-Looking Rendering of 3D-Scenes", INRIA 1996):
//
//   diffuse  = ⌈n·min(N·L, 1)⌉/n    where N·L > 0, else 0      (n = toonBands: 1/n, 2/n, …, 1)
//   specular = 1 where max(R·E, 0)^Msh > t and N·L > 0, else 0  (t = toonSpecularThreshold)
//
// R = 2N(N·L) − L as Phong's. A band's edge is where a weight crosses a threshold: there a last-bit
// difference between two evaluations picks the other band (the tests compare away from the edges).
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

  static ModelConstants prepare(std::span<const float> p) { return {p[0], 1.0f / p[0], p[1], 0.0f}; }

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
    const T f = power(max(t.RdotE, zero));
    // N·L of unit vectors may round just above 1: clamped, or ⌈n·N·L⌉ would be n + 1.
    t.diffuse = select(g.NdotL > zero, -floor(-(min(g.NdotL, one) * T(k[0]))) * T(k[1]), zero);
    t.specular = select(g.NdotL > zero, select(f > T(k[2]), one, zero), zero);
    t.q[0] = t.RdotE;
    t.q[1] = f;
    return t;
  }
};

}  // namespace phong::lighting::models
