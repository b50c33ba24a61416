// A scene prepared for drawing, shared by both rasterizers: normals chosen per object's normal mode,
// materials and lights in the equation's symbols, the camera resolved. Built once per Renderer.
#pragma once

#include <memory>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "lighting/lighting.h"
#include "phong/render.h"
#include "phong/scene.h"
#include "render/shading.h"

namespace phong::render {

// A mesh part ready to draw: its normals chosen by the object's normal mode, its settings resolved.
struct PreparedPart {
  std::shared_ptr<const Mesh> mesh;
  std::vector<glm::vec3> normalsObject;
  glm::mat4 worldFromObject{1.0f};
  lighting::SurfaceMaterial material;
  lighting::SurfaceMaterial backMaterial;  // two-sided lighting's back faces
  texture::MaterialMaps maps, backMaps;     // their maps (texture/sampling.h)
  std::vector<std::shared_ptr<const Texture>> textures;  // what the maps point into, kept alive
  Shading shading = Shading::Phong;
  LightingModel lighting = LightingModel::Phong;
  // Where it came from: Scene::objects[object].parts[partInObject]; its triangle t is triangle
  // firstTriangle + t of the object (the object's parts counted in order).
  std::size_t object = 0, partInObject = 0;
  std::uint32_t firstTriangle = 0;

  bool textured() const { return maps.any() || backMaps.any(); }
};

struct PreparedScene {
  ImageSettings image;
  RenderSettings settings;
  CameraMatrices camera;
  glm::vec3 Ga{0.2f};
  std::vector<lighting::LightSource> lights;
  std::vector<PreparedPart> parts;
  std::size_t triangles = 0;

  // The shading contexts of a part: its front material and its back material (two-sided lighting).
  ShadeContext shadeContext(const PreparedPart& part, bool back) const {
    ShadeContext c;
    c.lights = lights;
    c.material = back ? part.backMaterial : part.material;
    c.maps = back ? part.backMaps : part.maps;
    c.Ga = Ga;
    c.model = part.lighting;
    c.viewer = settings.viewer;
    c.eyeWorld = camera.eyeWorld;
    c.backwardWorld = camera.backwardWorld;
    return c;
  }
};

// Throws phong::Error for an object whose normal mode cannot be honoured.
PreparedScene prepareScene(const Scene& scene);

// What depends on the camera only: the camera's matrices and the lights (a scene without lights has a
// headlight at the eye), from `scene` into `prepared`. prepareScene calls it; Renderer::setCamera alone.
void prepareCamera(const Scene& scene, PreparedScene& prepared);

}  // namespace phong::render
