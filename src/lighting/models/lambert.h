// Lambert's cosine law (J. H. Lambert, Photometria, 1760): diffuse only.
#pragma once

#include "lighting/model.h"

namespace phong::lighting::models {

struct Lambert {
  static constexpr std::string_view kTitle = "Lambert";
  static constexpr std::string_view kSource = "J. H. Lambert, Photometria (1760)";
  static constexpr std::string_view kDiffuse = "max(N·L, 0)";
  static constexpr std::string_view kSpecular = "0";
  static constexpr std::string_view kDirection = "";
  static constexpr bool kUsesShininess = false;
  static constexpr bool kPowerOfTwoLoops = false;
  static constexpr std::array<LightingModelParameter, 0> kParameters{};
  static constexpr std::array<LightingModelQuantity, 0> kQuantities{};

  static ModelConstants prepare(std::span<const float>) { return {}; }

  template <class T, class Power>
  PHONG_LIGHTING_INLINE static ModelTerms<T> terms(const LightGeometry<T>& g, const Vec3<T>&, const Vec3<T>&,
                                                   const ModelConstants&, const Power&) {
    using std::max;
    const T zero(0.0f);
    ModelTerms<T> t;
    t.direction = Vec3<T>(zero, zero, zero);
    t.RdotE = zero;
    t.diffuse = max(g.NdotL, zero);
    t.specular = zero;
    return t;
  }
};

}  // namespace phong::lighting::models
