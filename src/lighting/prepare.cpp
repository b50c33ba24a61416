// From the scene's lights and materials (OpenGL's parameter names) to the equation's symbols
// (src/lighting/lighting.h): directions normalised and the spot cone's cosine taken once per frame.
#include <array>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "lighting/lighting.h"

namespace phong::lighting {

LightSource prepareLight(const Light& light) {
  LightSource s;
  s.type = light.type;
  s.position = light.position;
  if (light.type == LightType::Directional) s.towardLight = -glm::normalize(light.direction);
  s.spotDirection = glm::normalize(light.spotDirection);
  // OpenGL: a cutoff of 180 means no cone at all (spot = 1), whatever the exponent.
  s.hasCone = light.type == LightType::Spot && light.spotCutoff != 180.0f;
  s.spotCosCutoff = std::cos(glm::radians(light.spotCutoff));
  s.spotExponent = light.spotExponent;
  s.La = light.ambient;
  s.Ld = light.diffuse;
  s.Ls = light.specular;
  s.kc = light.constantAttenuation;
  s.kl = light.linearAttenuation;
  s.kq = light.quadraticAttenuation;
  return s;
}

SurfaceMaterial prepareMaterial(const Material& material, LightingModel model) {
  SurfaceMaterial m;
  m.Ma = material.ambient;
  m.Md = material.diffuse;
  m.Ms = material.specular;
  m.Me = material.emission;
  m.Msh = material.shininess;
  m.model = withModel(model, [&](auto M) {
    using Model = decltype(M);
    std::array<float, Model::kParameters.size()> values{};
    for (std::size_t i = 0; i < values.size(); ++i) {
      const auto it = material.parameters.find(Model::kParameters[i].name);
      values[i] = it != material.parameters.end() ? it->second : Model::kParameters[i].defaultValue;
    }
    return Model::prepare(values);
  });
  return m;
}

}  // namespace phong::lighting
