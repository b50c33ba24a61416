// Blinn's variant (J. F. Blinn, "Models of Light Reflection for Computer Synthesized Pictures", SIGGRAPH
// 1977): the specular weight is max(N·H, 0)^Msh with the half vector H = normalize(L + E).
#pragma once

#include "lighting/model.h"

namespace phong::lighting::models {

struct BlinnPhong {
  static constexpr std::string_view kTitle = "Blinn-Phong";
  static constexpr std::string_view kSource =
      "J. F. Blinn, Models of Light Reflection for Computer Synthesized Pictures (1977)";
  static constexpr std::string_view kDiffuse = "max(N·L, 0)";
  static constexpr std::string_view kSpecular = "max(N·H, 0)^Msh";
  static constexpr std::string_view kDirection = "H";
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
    // H = normalize(L + E) = normalize(toL + |toL|·E): from toL, as N·L.
    t.direction = normalize(g.toL + E * g.lengthToL);
    t.RdotE = dot(N, t.direction);  // N·H
    t.diffuse = max(g.NdotL, zero);
    t.specular = select(g.NdotL > zero, power(max(t.RdotE, zero)), zero);
    return t;
  }
};

}  // namespace phong::lighting::models
