// Checking a scene built in code (include/phong/scene_io.h, checkScene): the parser's rules applied by
// the parser itself, so a value set from Python is refused with the message a scene file would get.
#include <cmath>
#include <string>

#include <glm/matrix.hpp>

#include "phong/error.h"
#include "phong/scene_io.h"
#include "phong/scene_writer.h"
#include "texture/sampling.h"

namespace phong {

namespace {

bool finite(const glm::mat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return false;
  return true;
}

void checkObject(const Scene& scene, const Object& object, std::size_t i, int materialCount) {
  const std::string where = object.where.empty() ? "objects[" + std::to_string(i) + "]" : object.where;
  auto fail = [&](const std::string& key, const std::string& message) {
    throw Error(ErrorCode::InvalidValue, "", where + key, message);
  };
  if (object.parts.empty()) fail("", "has no mesh");
  for (std::size_t p = 0; p < object.parts.size(); ++p) {
    const MeshPart& part = object.parts[p];
    if (!part.mesh) fail(".parts[" + std::to_string(p) + "]", "has no mesh");
    if (part.material < 0 || part.material >= materialCount)
      fail(".parts[" + std::to_string(p) + "].material",
           "material index " + std::to_string(part.material) + " out of range (the scene has " +
               std::to_string(materialCount) + ")");
  }
  if (object.backMaterial && (*object.backMaterial < 0 || *object.backMaterial >= materialCount))
    fail(".backMaterial", "material index " + std::to_string(*object.backMaterial) + " out of range");
  for (const MeshPart& part : object.parts) {
    const std::string problem = texture::mapsProblem(scene.materials[static_cast<std::size_t>(part.material)], *part.mesh, object.name);
    if (!problem.empty()) fail("", problem);
    if (object.backMaterial && scene.render.twoSided)
      if (const std::string back = texture::mapsProblem(scene.materials[static_cast<std::size_t>(*object.backMaterial)],
                                                        *part.mesh, object.name);
          !back.empty())
        fail(".backMaterial", back);
  }
  const glm::mat4 m = object.transform.worldFromObject();
  if (!finite(m)) fail(".transform", "must be finite");
  if (!(std::abs(glm::determinant(m)) > 0)) fail(".transform", "must be invertible (it would flatten the object)");
}

}  // namespace

void checkScene(const Scene& scene, const SceneLimits& limits) {
  // The objects' meshes have no source a file could name: the settings are written without them.
  Scene settings = scene;
  settings.objects.clear();
  // Their maps are images already decoded (a file's, or made in code, which no file names): the parser
  // would only read them again. What they need, texture coordinates, the renderer checks when it prepares.
  for (Material& m : settings.materials) m.diffuseMap = m.ambientMap = m.specularMap = m.emissionMap = {};
  parseScene(sceneToJson(settings, ""), "", limits);
  const int materialCount = static_cast<int>(scene.materials.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) checkObject(scene, scene.objects[i], i, materialCount);
}

}  // namespace phong
