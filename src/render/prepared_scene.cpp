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

namespace {

std::string objectPath(const Scene& scene, std::size_t o) {
  const Object& object = scene.objects[o];
  return object.where.empty() ? "objects[" + std::to_string(o) + "]" : object.where;
}

// A material's maps need texture coordinates on the mesh, and loaded images (texture::mapsProblem).
const Material& checkedMaps(const Scene& scene, std::size_t o, const Mesh& mesh, const Material& material) {
  if (const std::string problem = texture::mapsProblem(material, mesh, scene.objects[o].name); !problem.empty())
    throw Error(ErrorCode::InvalidValue, scene.sourcePath, objectPath(scene, o), problem);
  return material;
}

}  // namespace

PreparedScene prepareScene(const Scene& scene) {
  PreparedScene r;
  const Material fallback = defaultMaterial();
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
        const std::string where = objectPath(scene, o);
        throw Error(ErrorCode::InvalidValue, scene.sourcePath,
                    object.normals ? where + ".normals" : "render.normals (" + where + ")",
                    "normals \"file\" requested but " + object.name +
                        " has no normals (use auto, average, area or angle)");
      }
      part.normalsObject = resolveVertexNormals(*meshPart.mesh, mode);
      const int m = meshPart.material;
      const Material& front = m >= 0 && m < materialCount ? scene.materials[m] : fallback;
      const int back = object.backMaterial.value_or(-1);
      const Material& backMaterial = back >= 0 && back < materialCount ? scene.materials[back] : front;
      part.lighting = object.lighting.value_or(scene.render.lighting);
      part.material = lighting::prepareMaterial(front, part.lighting);
      part.backMaterial = lighting::prepareMaterial(backMaterial, part.lighting);
      part.maps = texture::prepareMaps(checkedMaps(scene, o, *meshPart.mesh, front), scene.render.colorSpace);
      // Back faces take the back material only under two-sided lighting.
      part.backMaps = scene.render.twoSided
                          ? texture::prepareMaps(checkedMaps(scene, o, *meshPart.mesh, backMaterial), scene.render.colorSpace)
                          : part.maps;
      for (const Material* material : {&front, &backMaterial})
        for (const TextureMap* map : {&material->diffuseMap, &material->ambientMap, &material->specularMap, &material->emissionMap})
          if (map->texture) part.textures.push_back(map->texture);
      part.shading = object.shading.value_or(scene.render.shading);
      r.triangles += meshPart.mesh->triangleCount();
      r.parts.push_back(std::move(part));
    }
  }
  return r;
}

}  // namespace render
}  // namespace phong
