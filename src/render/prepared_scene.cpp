// Preparing a scene for drawing (prepared_scene.h) and choosing vertex normals (include/phong/render.h).
#include "render/prepared_scene.h"

#include "phong/error.h"

namespace phong {

std::vector<glm::vec3> resolveVertexNormals(const Mesh& mesh, NormalMode mode) {
  switch (mode) {
    case NormalMode::Auto:
      return mesh.hasNormals() ? mesh.normals : generateVertexNormals(mesh, NormalWeighting::Average);
    case NormalMode::File: return mesh.hasNormals() ? mesh.normals : std::vector<glm::vec3>{};
    case NormalMode::Average: return generateVertexNormals(mesh, NormalWeighting::Average);
    case NormalMode::Area: return generateVertexNormals(mesh, NormalWeighting::Area);
    case NormalMode::Angle: return generateVertexNormals(mesh, NormalWeighting::Angle);
  }
  return {};
}

namespace render {

void prepareCamera(const Scene& scene, PreparedScene& prepared) {
  prepared.camera = resolveCamera(scene);
  prepared.lights.clear();
  for (const Light& light : resolveLights(scene, prepared.camera))
    prepared.lights.push_back(lighting::prepareLight(light));
}

PreparedScene prepareScene(const Scene& scene) {
  PreparedScene r;
  r.image = scene.image;
  r.settings = scene.render;
  prepareCamera(scene, r);
  r.Ga = scene.globalAmbient;

  const int materialCount = static_cast<int>(scene.materials.size());
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& object = scene.objects[o];
    std::uint32_t firstTriangle = 0;
    for (std::size_t inObject = 0; inObject < object.parts.size(); ++inObject) {
      const MeshPart& meshPart = object.parts[inObject];
      PreparedPart part;
      part.object = o;
      part.partInObject = inObject;
      part.firstTriangle = firstTriangle;
      firstTriangle += static_cast<std::uint32_t>(meshPart.mesh->triangleCount());
      part.mesh = meshPart.mesh;
      part.worldFromObject = object.transform.worldFromObject();
      const NormalMode mode = object.normals.value_or(scene.render.normals);
      if (mode == NormalMode::File && !meshPart.mesh->hasNormals()) {
        // Blame the key that asked for the normals: the object's own, or render.normals.
        const std::string objectPath = object.where.empty() ? "objects[" + std::to_string(o) + "]" : object.where;
        throw Error(ErrorCode::InvalidValue, scene.sourcePath,
                    object.normals ? objectPath + ".normals" : "render.normals (" + objectPath + ")",
                    "normals \"file\" requested but " + object.name +
                        " has no normals (use auto, average, area or angle)");
      }
      part.normalsObject = resolveVertexNormals(*meshPart.mesh, mode);
      const int m = meshPart.material;
      part.material =
          lighting::prepareMaterial(m >= 0 && m < materialCount ? scene.materials[m] : defaultMaterial());
      const int back = object.backMaterial.value_or(-1);
      part.backMaterial = back >= 0 && back < materialCount ? lighting::prepareMaterial(scene.materials[back])
                                                            : part.material;
      part.shading = object.shading.value_or(scene.render.shading);
      part.lighting = object.lighting.value_or(scene.render.lighting);
      r.triangles += meshPart.mesh->triangleCount();
      r.parts.push_back(std::move(part));
    }
  }
  return r;
}

}  // namespace render
}  // namespace phong
