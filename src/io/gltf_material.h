// src/io/gltf_material.h — internal: glTF's metallic-roughness material as Phong's Md, Ms and Msh, the rule
// of docs/lighting.md, "Materials from glTF files".
//
// glTF 2.0 (section 3.9.2 and Appendix B) splits the base colour between a diffuse lobe, baseColor·(1 −
// metallic), and a specular lobe whose reflectance at normal incidence is F0 = mix(0.04, baseColor,
// metallic) (0.04: a dielectric of index 1.5). Roughness r is perceptual: the microfacet distribution's α is
// r² (Burley 2012; Karis 2013). A Blinn-Phong lobe (N·H)^n matches a Beckmann distribution of slope α for
// n = 2/α² − 2 (Walter et al. 2007, "Microfacet Models for Refraction through Rough Surfaces", section 5.2),
// clamped to [kMinShininess, kMaxShininess]: below 1 the lobe would brighten the whole lit side, above
// 1000 it is narrower than a pixel of any view.
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/vec3.hpp>

namespace phong::io {

inline constexpr float kDielectricF0 = 0.04f;
inline constexpr float kMinShininess = 1.0f, kMaxShininess = 1000.0f;

struct PhongFromPbr {
  glm::vec3 diffuse;   // Md
  glm::vec3 specular;  // Ms
  float shininess;     // Msh
};

// metallic and roughness are clamped to [0, 1] first (glTF's range).
inline PhongFromPbr phongFromMetallicRoughness(glm::vec3 baseColor, float metallic, float roughness) {
  const float m = std::clamp(metallic, 0.0f, 1.0f), r = std::clamp(roughness, 0.0f, 1.0f);
  const float alpha = r * r;
  const float n = alpha > 0.0f ? 2.0f / (alpha * alpha) - 2.0f : kMaxShininess;
  return {baseColor * (1.0f - m), glm::mix(glm::vec3(kDielectricF0), baseColor, m),
          std::clamp(n, kMinShininess, kMaxShininess)};
}

}  // namespace phong::io
