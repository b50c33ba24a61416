// The lights and the fallback material of a bare mesh file (src/io/bare_mesh_rig.h).
#include "io/bare_mesh_rig.h"

#include <cmath>
#include <limits>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace phong::io {
namespace {

Light rigLight(glm::vec3 position, glm::vec3 diffuse, glm::vec3 specular) {
  Light l;
  l.type = LightType::Point;
  l.position = position;
  l.diffuse = diffuse;
  l.specular = specular;
  return l;  // kc = 1, kl = kq = 0: no attenuation
}

}  // namespace

// The classic three-point rig, placed in the frame of the camera the renderer chooses for a scene
// without one (on +Z, looking at the centre c of the bounding box): positions are c + R·offset, with R the
// box's bounding-sphere radius, so every light stays outside the mesh whatever its size. Without
// attenuation only the directions matter for the shading, and they are the same for any mesh.
std::vector<Light> threePointRig(const std::vector<MeshPart>& parts) {
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
  for (const MeshPart& part : parts)
    for (const glm::vec3& p : part.mesh->positions)
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
      }
  glm::vec3 c(0.0f);
  float R = 1.0f;
  if (lo.x <= hi.x) {
    c = 0.5f * (lo + hi);
    const float half = 0.5f * glm::length(hi - lo);
    if (half > 0 && std::isfinite(half)) R = half;
  }
  return {
      // key: front-left-above, warm, the main light
      rigLight(c + R * glm::vec3(-2.0f, 2.0f, 3.0f), {1.0f, 0.92f, 0.8f}, {1.0f, 0.95f, 0.88f}),
      // fill: front-right, lower, cool and about a third of the key, so the key's shadow side is not black
      rigLight(c + R * glm::vec3(3.0f, 0.5f, 2.0f), {0.3f, 0.33f, 0.4f}, {0.15f, 0.16f, 0.2f}),
      // back (rim): behind and above, brightens the silhouette's edge to separate it from the background
      rigLight(c + R * glm::vec3(0.0f, 2.5f, -3.0f), {0.45f, 0.45f, 0.5f}, {0.6f, 0.6f, 0.65f}),
  };
}

Material greyPlastic() {
  Material m;
  m.name = "grey-plastic";
  m.ambient = glm::vec3(0.2f);
  m.diffuse = glm::vec3(0.7f);
  m.specular = glm::vec3(0.35f);
  m.shininess = 32.0f;
  return m;
}

}  // namespace phong::io
