// Phong's model (Bui Tuong Phong, "Illumination for Computer-Generated Pictures", CACM 1975), with OpenGL's
// parameters: the specular weight is max(R·E, 0)^Msh with R = 2N(N·L) − L, the reflection of L about N.
#pragma once

#include "lighting/model.h"

namespace phong::lighting::models {

struct Phong {
  static constexpr std::string_view kTitle = "Phong";
  static constexpr std::string_view kSource = "B. T. Phong, Illumination for Computer-Generated Pictures (1975)";
  static constexpr std::string_view kDiffuse = "max(N·L, 0)";
  static constexpr std::string_view kSpecular = "max(R·E, 0)^Msh";
  static constexpr std::string_view kDirection = "R";
  static constexpr bool kUsesShininess = true;
  static constexpr bool kPowerOfTwoLoops = true;
  static constexpr std::array<LightingModelParameter, 0> kParameters{};
  static constexpr std::array<LightingModelQuantity, 0> kQuantities{};

  static ModelConstants prepare(std::span<const float>) { return {}; }

  template <class T, class Power>
  PHONG_LIGHTING_INLINE static ModelTerms<T> terms(const LightGeometry<T>& g, const Vec3<T>& N, const Vec3<T>& E,
                                                   const ModelConstants&, const Power& power) {
    using std::max;
    const T zero(0.0f);
    ModelTerms<T> t;
    t.direction = N * (T(2.0f) * g.NdotL) - g.L;  // R = 2N(N·L) − L
    // R·E = 2(N·L)(N·E) − L·E, with toL for L and then scaled: the same number, without waiting for R
    // or for 1/|LV| (N·E is the same for every light).
    t.RdotE = (T(2.0f) * g.NdotToL * dot(N, E) - dot(g.toL, E)) * g.invLV;
    t.diffuse = max(g.NdotL, zero);
    t.specular = select(g.NdotL > zero, power(max(t.RdotE, zero)), zero);
    return t;
  }
};

}  // namespace phong::lighting::models
