// phong/scene.h — the in-memory scene: image, camera, render settings, lights, materials, objects.
//
// This mirrors the scene file format (version 1, docs/scene-format.md) one to one; every default here is
// the format's default. A Scene is plain data: the parser fills it, the CLI may override render settings,
// and a Renderer reads it. Colours are linear RGB; angles are in degrees; positions are in world space.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "phong/lighting_models.h"
#include "phong/mesh.h"
#include "phong/texture.h"

namespace phong {

enum class Shading { Flat, Gouraud, Phong };               // where the reflection model is evaluated
enum class Interpolation { Perspective, Screen };          // attribute/w and 1/w, or linear in screen space
enum class Viewer { Local, Infinite };                     // E toward the eye, or the camera's backward axis
enum class CullMode { Back, Front, None };
enum class NormalMode { Auto, File, Average, Area, Angle };
enum class Projection { Perspective, Orthographic };
enum class LightType { Point, Directional, Spot };
// The axes of the camera space a pose (CameraSettings::worldFromCamera) is given in: OpenGL's x right, y up,
// looking down −Z (phong's view space), or OpenCV's x right, y down, looking down +Z.
enum class CameraConvention { OpenGL, OpenCV };

// A pinhole camera's matrix K in pixels, as calibration tools give it: u = fx·x/z + cx, v = fy·y/z + cy
// for a point (x, y, z) in OpenCV camera space, with (u, v) = (0, 0) the centre of the top-left pixel
// (OpenCV's pixel coordinates: the pixel (i, j) covers [i − 0.5, i + 0.5) × [j − 0.5, j + 0.5)).
struct CameraIntrinsics {
  float fx = 1.0f, fy = 1.0f, cx = 0.0f, cy = 0.0f;
  bool operator==(const CameraIntrinsics&) const = default;
};

struct ImageSettings {
  int width = 640;
  int height = 480;
  glm::vec3 background{0.0f};
  bool operator==(const ImageSettings&) const = default;
};

struct CameraSettings {
  bool specified = false;  // false: the renderer frames the scene's bounding box from +Z
  glm::vec3 position{0.0f, 0.0f, 5.0f};
  glm::vec3 target{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  Projection projection = Projection::Perspective;
  float fovy = 45.0f;    // degrees, vertical, perspective only
  float height = 2.0f;   // world units visible vertically, orthographic only
  float near = 0.1f;
  float far = 100.0f;
  // When set, the projection is K's (perspective; fovy, height and projection are not used).
  std::optional<CameraIntrinsics> intrinsics;
  // When set, the camera's pose (camera space → world, in `convention`'s axes; a rigid transform):
  // position, target and up are not used.
  std::optional<glm::mat4> worldFromCamera;
  CameraConvention convention = CameraConvention::OpenGL;
  bool operator==(const CameraSettings&) const = default;
};

struct RenderSettings {
  Shading shading = Shading::Phong;
  LightingModel lighting = LightingModel::Phong;
  Interpolation interpolation = Interpolation::Perspective;
  Viewer viewer = Viewer::Local;
  CullMode cull = CullMode::Back;
  NormalMode normals = NormalMode::Auto;
  // OpenGL's GL_LIGHT_MODEL_TWO_SIDE: back faces are lit with the negated normal and the object's back
  // material. Off: every face is lit with its normal as it is (one-sided, OpenGL's default).
  bool twoSided = false;
  // Phong shading renormalises the interpolated normal N_X before lighting (the text's step). false skips
  // it, to show the classic artefact: between differing vertex normals |N_X| < 1 and the highlight dims.
  bool normalize = true;
  // How texels are read and colours written (phong/texture.h). Scenes without textures look the same under
  // both except that srgb encodes the written colour.
  ColorSpace colorSpace = ColorSpace::Linear;
  // Multisample anti-aliasing: 1 (off), 2, 4, 8 or 16 samples per pixel. Coverage and depth are tested per
  // sample at the standard positions, each triangle is shaded once per pixel at the pixel's centre, and the
  // pixel is the mean of its samples (docs/lighting.md, "Anti-aliasing"). AOVs other than colour ignore it.
  int samples = 1;
  bool operator==(const RenderSettings&) const = default;
};

// OpenGL's glLight parameters (OpenGL 2.1 section 2.14.1), with its defaults except that diffuse and
// specular default to white for every light (GL does so only for GL_LIGHT0).
struct Light {
  LightType type = LightType::Point;
  glm::vec3 position{0.0f};                    // point and spot
  glm::vec3 direction{0.0f, 0.0f, -1.0f};      // directional: the way the light travels
  glm::vec3 spotDirection{0.0f, 0.0f, -1.0f};  // spot
  float spotCutoff = 180.0f;                   // half-angle, [0,90] or 180 (no cone)
  float spotExponent = 0.0f;                   // [0,128]
  glm::vec3 ambient{0.0f};                     // La
  glm::vec3 diffuse{1.0f};                     // Ld
  glm::vec3 specular{1.0f};                    // Ls
  float constantAttenuation = 1.0f;            // kc
  float linearAttenuation = 0.0f;              // kl
  float quadraticAttenuation = 0.0f;           // kq
  bool operator==(const Light&) const = default;
};

// glMaterial's parameters with OpenGL's defaults, and the maps that modulate them per point (docs/lighting.md,
// "Textures"): with kd, ka, ks, ke the maps' texels (1 where a map is absent; ka = kd when only the diffuse
// map is given),  I = Me·ke + Ga·Ma·ka + Σ att·spot·(La·Ma·ka + Ld·Md·kd·max(N·L,0) + Ls·Ms·ks·f).
struct Material {
  std::string name;
  glm::vec3 ambient{0.2f};   // Ma
  glm::vec3 diffuse{0.8f};   // Md
  glm::vec3 specular{0.0f};  // Ms
  glm::vec3 emission{0.0f};  // Me
  float shininess = 0.0f;    // Msh, [0,128] in OpenGL; any value >= 0 here
  TextureMap diffuseMap, ambientMap, specularMap, emissionMap;  // kd, ka, ks, ke
  TextureWrap textureWrap = TextureWrap::Repeat;
  TextureFilter textureFilter = TextureFilter::Trilinear;
  // The lighting models' own parameters (roughness, f0, sigma, ...: phong/lighting_models.h,
  // lightingModelParameters()), only those set; a model uses its default for the others.
  std::map<std::string, float, std::less<>> parameters;

  bool textured() const {
    return diffuseMap.present() || ambientMap.present() || specularMap.present() || emissionMap.present();
  }
  bool operator==(const Material&) const = default;
};

// scale, then rotate about X, then Y, then Z (degrees), then translate.
struct Transform {
  glm::vec3 scale{1.0f};
  glm::vec3 rotateDegrees{0.0f};
  glm::vec3 translate{0.0f};
  // When set, worldFromObject() is this matrix and scale, rotate and translate are not used.
  std::optional<glm::mat4> matrix;

  glm::mat4 worldFromObject() const;
  bool operator==(const Transform&) const = default;
};

// One mesh of an object with the material it is drawn with (an index into Scene::materials).
struct MeshPart {
  std::shared_ptr<const Mesh> mesh;
  int material = 0;
  bool operator==(const MeshPart&) const = default;
};

// An object's mesh as the scene file gives it: the "mesh" value (a primitive's parameters, or a file path as
// written; JSON text) and, for a file, its path resolved. The parser sets it; the scene writer writes it back
// (phong/scene_writer.h); a client that builds an object from a primitive or a file may set it to make the
// object savable. Empty for a mesh built in code, which has nothing to write.
struct MeshSource {
  std::string value;  // JSON text: {"primitive": "sphere", ...} or "meshes/bunny.ply"
  std::string file;   // a mesh file's absolute path; "" for a primitive
  bool empty() const { return value.empty(); }
  bool operator==(const MeshSource&) const = default;
};

struct Object {
  std::string name;              // for messages: the mesh path or the primitive's name
  std::string where;             // its JSON path in the scene file ("objects[3]"), "" when built in code
  std::vector<MeshPart> parts;   // a file may hold several meshes, each with its own material
  Transform transform;
  std::optional<Shading> shading;         // per-object overrides of the render settings
  std::optional<LightingModel> lighting;
  std::optional<NormalMode> normals;
  std::optional<int> backMaterial;  // into Scene::materials, for back faces with twoSided; default: the front one
  MeshSource source;  // the mesh as the scene file gave it; empty when built in code
  bool operator==(const Object&) const = default;
};

struct Scene {
  std::string sourcePath;  // the file it came from ("" when built in code)
  ImageSettings image;
  CameraSettings camera;
  RenderSettings render;
  glm::vec3 globalAmbient{0.2f};  // Ga
  std::vector<Light> lights;      // empty: one white point light at the camera
  std::vector<Material> materials;  // never empty after loading: index 0 is the default material
  std::vector<Object> objects;
  // What loading dropped or repaired without failing (degenerate triangles, point and line primitives),
  // one line each, naming the file. Clients show them; the library never prints.
  std::vector<std::string> warnings;

  // Member by member; meshes by identity (they are immutable and shared). Renderer::update uses it.
  bool operator==(const Scene&) const = default;
};

// The material an object gets when neither the scene nor the mesh file gives one (OpenGL's defaults).
Material defaultMaterial();

}  // namespace phong
