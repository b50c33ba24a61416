// tests/conformance/scenes.cpp — the conformance scenes (scenes.h).
//
// Most feature scenes come in three variants, so each feature is seen by per-pixel evaluation with both
// specular models and by Mesa's own fixed-function lighting:
//   _phong   phong shading, phong lighting          (GLSL)
//   _blinn   phong shading, blinn-phong lighting    (GLSL)
//   _gouraud gouraud shading, blinn-phong lighting  (GLSL and fixed function)
#include "scenes.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include <glm/geometric.hpp>

#include "phong/lighting_models.h"
#include "phong/mesh.h"
#include "phong/scene_io.h"

#ifndef PHONG_SHARED_DATA
#define PHONG_SHARED_DATA "../shared/data"
#endif

namespace phong::conformance {

Scene baseScene(int width, int height) {
  Scene s;
  s.image.width = width;
  s.image.height = height;
  s.image.background = {0.05f, 0.05f, 0.1f};
  s.camera.specified = true;
  s.camera.position = {0.0f, 1.2f, 4.5f};
  s.camera.target = {0.0f, 0.0f, 0.0f};
  s.camera.fovy = 45.0f;
  s.camera.near = 0.5f;
  s.camera.far = 30.0f;
  s.globalAmbient = {0.1f, 0.1f, 0.1f};
  s.materials = {defaultMaterial()};
  return s;
}

int addMaterial(Scene& scene, const Material& material) {
  scene.materials.push_back(material);
  return static_cast<int>(scene.materials.size()) - 1;
}

Object& addObject(Scene& scene, Mesh mesh, int material, const Transform& transform) {
  Object o;
  o.name = mesh.name.empty() ? "mesh" : mesh.name;
  o.parts.push_back({std::make_shared<Mesh>(std::move(mesh)), material});
  o.transform = transform;
  scene.objects.push_back(std::move(o));
  return scene.objects.back();
}

std::uint32_t rgba(int r, int g, int b) {
  return static_cast<std::uint32_t>(r) | static_cast<std::uint32_t>(g) << 8 | static_cast<std::uint32_t>(b) << 16 |
         0xff000000u;
}

std::shared_ptr<const Texture> noiseTexture(int width, int height, std::uint32_t seed) {
  std::vector<std::uint32_t> texels(static_cast<std::size_t>(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      // A 32-bit integer hash (Wang's), one byte per channel.
      std::uint32_t h = static_cast<std::uint32_t>(x) * 73856093u ^ static_cast<std::uint32_t>(y) * 19349663u ^ seed;
      h = (h ^ 61u) ^ (h >> 16);
      h *= 9u;
      h ^= h >> 4;
      h *= 0x27d4eb2du;
      h ^= h >> 15;
      texels[static_cast<std::size_t>(y) * width + x] = h | 0xff000000u;
    }
  return std::make_shared<Texture>("noise " + std::to_string(width) + "x" + std::to_string(height), width, height,
                                   std::move(texels));
}

std::shared_ptr<const Texture> checkerTexture(int width, int height, int cell, std::uint32_t a, std::uint32_t b) {
  std::vector<std::uint32_t> texels(static_cast<std::size_t>(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) texels[static_cast<std::size_t>(y) * width + x] = (x / cell + y / cell) % 2 ? b : a;
  return std::make_shared<Texture>("checker " + std::to_string(width) + "x" + std::to_string(height), width, height,
                                   std::move(texels));
}

std::shared_ptr<const Texture> gradientTexture(int width, int height) {
  std::vector<std::uint32_t> texels(static_cast<std::size_t>(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const int r = 255 * x / std::max(1, width - 1), g = 255 * y / std::max(1, height - 1);
      const int b = 255 - 255 * (x + y) / std::max(1, width + height - 2);
      texels[static_cast<std::size_t>(y) * width + x] = rgba(r, g, b);
    }
  return std::make_shared<Texture>("gradient " + std::to_string(width) + "x" + std::to_string(height), width, height,
                                   std::move(texels));
}

Mesh texturedQuad(float width, float height, glm::vec2 uvMin, glm::vec2 uvMax) {
  Mesh m;
  m.name = "textured quad";
  const float x = 0.5f * width, y = 0.5f * height;
  m.positions = {{-x, -y, 0.0f}, {x, -y, 0.0f}, {x, y, 0.0f}, {-x, y, 0.0f}};
  m.normals.assign(4, glm::vec3(0.0f, 0.0f, 1.0f));
  m.uvs = {{uvMin.x, uvMax.y}, {uvMax.x, uvMax.y}, {uvMax.x, uvMin.y}, {uvMin.x, uvMin.y}};
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

Scene pixelExactScene(int width, int height, int border) {
  Scene s = baseScene(width + 2 * border, height + 2 * border);
  s.camera.projection = Projection::Orthographic;
  s.camera.height = static_cast<float>(height + 2 * border);
  // Far enough that a local viewer's E stays within a few degrees of +Z over the quad (world units are pixels).
  s.camera.position = {0.0f, 0.0f, 1000.0f};
  s.camera.target = {0.0f, 0.0f, 0.0f};
  s.camera.near = 500.0f;
  s.camera.far = 1500.0f;
  s.globalAmbient = glm::vec3(0.0f);
  Light black;
  black.type = LightType::Directional;
  black.diffuse = black.specular = black.ambient = glm::vec3(0.0f);
  s.lights = {black};
  return s;
}

Material emissionOnly(glm::vec3 Me) {
  Material m;
  m.name = "emission only";
  m.ambient = m.diffuse = m.specular = glm::vec3(0.0f);
  m.emission = Me;
  return m;
}

namespace {

Transform at(glm::vec3 translate, glm::vec3 rotate = glm::vec3(0.0f), glm::vec3 scale = glm::vec3(1.0f)) {
  Transform t;
  t.translate = translate;
  t.rotateDegrees = rotate;
  t.scale = scale;
  return t;
}

Material material(const char* name, glm::vec3 Md, glm::vec3 Ms, float Msh, glm::vec3 Ma = glm::vec3(0.2f),
                  glm::vec3 Me = glm::vec3(0.0f)) {
  Material m;
  m.name = name;
  m.ambient = Ma;
  m.diffuse = Md;
  m.specular = Ms;
  m.shininess = Msh;
  m.emission = Me;
  return m;
}

Light pointLight(glm::vec3 position, glm::vec3 Ld, glm::vec3 Ls, glm::vec3 att = {1.0f, 0.0f, 0.0f},
                 glm::vec3 La = glm::vec3(0.0f)) {
  Light l;
  l.type = LightType::Point;
  l.position = position;
  l.diffuse = Ld;
  l.specular = Ls;
  l.ambient = La;
  l.constantAttenuation = att.x;
  l.linearAttenuation = att.y;
  l.quadraticAttenuation = att.z;
  return l;
}

Light directionalLight(glm::vec3 direction, glm::vec3 Ld, glm::vec3 Ls, glm::vec3 La = glm::vec3(0.0f)) {
  Light l;
  l.type = LightType::Directional;
  l.direction = direction;
  l.diffuse = Ld;
  l.specular = Ls;
  l.ambient = La;
  return l;
}

Light spotLight(glm::vec3 position, glm::vec3 target, float cutoff, float exponent, glm::vec3 Ld, glm::vec3 Ls,
                glm::vec3 att = {1.0f, 0.0f, 0.0f}) {
  Light l = pointLight(position, Ld, Ls, att);
  l.type = LightType::Spot;
  l.spotDirection = target - position;
  l.spotCutoff = cutoff;
  l.spotExponent = exponent;
  return l;
}

// The default pair of lights: an attenuated warm key light and a cool directional fill.
void keyAndFill(Scene& s) {
  s.lights = {pointLight({2.0f, 2.5f, 3.0f}, {0.9f, 0.85f, 0.8f}, {1.0f, 1.0f, 1.0f}, {1.0f, 0.05f, 0.02f},
                         {0.05f, 0.05f, 0.05f}),
              directionalLight({1.0f, -0.3f, -1.0f}, {0.25f, 0.3f, 0.4f}, {0.3f, 0.3f, 0.3f})};
}

Material plasticRed() { return material("red", {0.7f, 0.15f, 0.12f}, {0.6f, 0.6f, 0.6f}, 32.0f, {0.25f, 0.1f, 0.1f}); }
Material glossyBlue() { return material("blue", {0.1f, 0.3f, 0.8f}, {0.8f, 0.8f, 0.8f}, 64.0f); }
Material matte() { return material("matte", {0.6f, 0.6f, 0.5f}, {0.05f, 0.05f, 0.05f}, 4.0f); }

void setShading(Scene& s, Shading shading, LightingModel lighting) {
  s.render.shading = shading;
  s.render.lighting = lighting;
}

// A coarse sphere and a torus: silhouettes, concave self-occlusion, highlights.
Scene pairScene(Shading shading, LightingModel lighting) {
  Scene s = baseScene();
  setShading(s, shading, lighting);
  keyAndFill(s);
  addObject(s, makeSphere(1.0f, 24, 12), addMaterial(s, plasticRed()), at({-1.1f, 0.0f, 0.0f}));
  addObject(s, makeTorus(0.65f, 0.28f, 32, 16), addMaterial(s, glossyBlue()), at({1.2f, 0.0f, 0.0f}, {60, 20, 0}));
  return s;
}

// A sphere on a floor: the stage for the light and material scenes.
Scene stage(Shading shading, LightingModel lighting, const Material& sphereMaterial) {
  Scene s = baseScene();
  setShading(s, shading, lighting);
  addObject(s, makeSphere(0.9f, 32, 16), addMaterial(s, sphereMaterial), at({0.0f, 0.0f, 0.0f}));
  addObject(s, makePlane(6.0f, 12), addMaterial(s, matte()), at({0.0f, -0.9f, 0.0f}));
  return s;
}

// A sphere with its top cut off: seen from above, the inside is back faces.
Mesh bowl() {
  const Mesh sphere = makeSphere(1.0f, 32, 16);
  Mesh m = sphere;
  m.name = "bowl";
  m.indices.clear();
  for (std::size_t t = 0; t + 2 < sphere.indices.size(); t += 3) {
    bool below = true;
    for (int k = 0; k < 3; ++k) below = below && sphere.positions[sphere.indices[t + k]].y < 0.45f;
    if (below) m.indices.insert(m.indices.end(), {sphere.indices[t], sphere.indices[t + 1], sphere.indices[t + 2]});
  }
  return m;
}

Scene bowlScene(Shading shading, LightingModel lighting, CullMode cull, bool twoSided, bool backMaterial) {
  Scene s = baseScene();
  setShading(s, shading, lighting);
  s.render.cull = cull;
  s.render.twoSided = twoSided;
  s.camera.position = {0.0f, 2.6f, 2.6f};
  s.camera.target = {0.0f, -0.1f, 0.0f};
  keyAndFill(s);
  s.lights.push_back(pointLight({-1.5f, 3.0f, 0.5f}, {0.5f, 0.5f, 0.45f}, {0.6f, 0.6f, 0.6f}));
  Object& o = addObject(s, bowl(), addMaterial(s, plasticRed()), at({0.0f, 0.0f, 0.0f}, {0, 25, 0}));
  (void)o;
  if (backMaterial) {
    const int back = addMaterial(s, material("inside", {0.2f, 0.7f, 0.3f}, {0.9f, 0.9f, 0.9f}, 20.0f, {0.1f, 0.3f, 0.1f},
                                            {0.02f, 0.0f, 0.05f}));
    s.objects.back().backMaterial = back;
  }
  return s;
}

// An irregular low-poly blob without normals: average, area and angle weighting give visibly different
// vertex normals. The displacement is a function of the position, so the sphere's seam stays welded.
Mesh blob() {
  Mesh m = makeSphere(1.0f, 12, 7);
  m.name = "blob";
  for (glm::vec3& p : m.positions) {
    const float r = 1.0f + 0.2f * std::sin(3.0f * p.x + 1.0f) * std::cos(2.0f * p.y) + 0.12f * std::sin(5.0f * p.z);
    p *= r;
  }
  m.normals.clear();
  return m;
}

Scene normalsScene(Shading shading, LightingModel lighting, NormalMode mode, bool withFileNormals) {
  Scene s = baseScene();
  setShading(s, shading, lighting);
  s.render.normals = mode;
  keyAndFill(s);
  if (withFileNormals) {
    addObject(s, makeTorus(0.8f, 0.35f, 20, 10), addMaterial(s, plasticRed()), at({0, 0, 0}, {50, 0, 0}));
  } else {
    addObject(s, blob(), addMaterial(s, plasticRed()), at({0, 0, 0}, {10, 30, 0}));
  }
  return s;
}

Scene sharedMeshScene(const char* relative, Shading shading, LightingModel lighting) {
  const std::string path = std::string(PHONG_SHARED_DATA) + "/" + relative;
  if (!std::filesystem::exists(path))
    throw SceneUnavailable{"shared test data not present: " + path + " (CI has ../shared/data; a clone may not)"};
  Scene s = sceneForMeshFile(path);
  s.image.width = 160;
  s.image.height = 120;
  setShading(s, shading, lighting);
  return s;
}

// The camera close above a large floor: the floor's triangles reach behind the eye, and a sphere is cut by the
// near plane.
Scene nearPlaneScene(Shading shading, LightingModel lighting) {
  Scene s = baseScene();
  setShading(s, shading, lighting);
  s.render.cull = CullMode::None;
  s.camera.position = {0.0f, 0.6f, 2.0f};
  s.camera.target = {0.0f, 0.2f, 0.0f};
  s.camera.near = 0.6f;
  keyAndFill(s);
  s.lights.push_back(pointLight({0.0f, 1.5f, 1.0f}, {0.6f, 0.6f, 0.5f}, {0.8f, 0.8f, 0.8f}, {1.0f, 0.3f, 0.3f}));
  addObject(s, makePlane(40.0f, 2), addMaterial(s, material("floor", {0.5f, 0.55f, 0.6f}, {0.5f, 0.5f, 0.5f}, 16.0f)),
            at({0.0f, -0.5f, 0.0f}));
  addObject(s, makeSphere(0.5f, 24, 12), addMaterial(s, plasticRed()), at({0.6f, 0.5f, 1.3f}));
  addObject(s, makeTorus(0.5f, 0.2f, 24, 12), addMaterial(s, glossyBlue()), at({-0.4f, 0.1f, -0.5f}, {70, 0, 0}));
  return s;
}

// fovy 110 over a floor of two triangles and a cube of twelve, a light close to the floor: screen-space
// interpolation puts the highlight in the wrong place, perspective-correct does not.
Scene perspectiveScene(Shading shading, LightingModel lighting, Interpolation interpolation) {
  Scene s = baseScene();
  setShading(s, shading, lighting);
  s.render.interpolation = interpolation;
  s.camera.position = {0.0f, 1.0f, 2.5f};
  s.camera.target = {0.0f, 0.0f, 0.0f};
  s.camera.fovy = 110.0f;
  s.camera.near = 0.3f;
  s.lights = {pointLight({0.3f, 0.25f, 0.8f}, {0.9f, 0.8f, 0.6f}, {1.0f, 1.0f, 1.0f}, {0.3f, 0.4f, 0.6f}),
              directionalLight({0.0f, -1.0f, -0.3f}, {0.2f, 0.2f, 0.3f}, {0.2f, 0.2f, 0.2f})};
  addObject(s, makePlane(4.0f, 1), addMaterial(s, material("floor", {0.5f, 0.5f, 0.55f}, {0.8f, 0.8f, 0.8f}, 24.0f)),
            at({0.0f, -0.2f, 0.0f}));
  addObject(s, makeCube(0.8f), addMaterial(s, glossyBlue()), at({-0.9f, 0.3f, 0.6f}, {0, 35, 0}));
  return s;
}

// ---- textured scenes (issue 19) --------------------------------------------------------------------------

// A cube of side `size` with each face's texture coordinates 0..1, (0, 0) at the face's top-left corner as
// seen from outside (the top face's "top" toward −Z, the bottom's toward +Z), 24 vertices.
Mesh texturedCube(float size) {
  Mesh m;
  m.name = "textured cube";
  const float h = 0.5f * size;
  // Each face: its outward normal, and the directions of u (right) and v (down) seen from outside.
  const glm::vec3 faces[6][3] = {{{0, 0, 1}, {1, 0, 0}, {0, -1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, -1, 0}},
                                 {{1, 0, 0}, {0, 0, -1}, {0, -1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, -1, 0}},
                                 {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}},   {{0, -1, 0}, {1, 0, 0}, {0, 0, -1}}};
  for (const auto& f : faces) {
    const glm::vec3 n = f[0], u = f[1], v = f[2];
    const auto base = static_cast<std::uint32_t>(m.positions.size());
    const glm::vec2 corners[4] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};  // bottom-left, counter-clockwise from outside
    for (const glm::vec2& c : corners) {
      m.positions.push_back(h * n + (2.0f * c.x - 1.0f) * h * u + (2.0f * c.y - 1.0f) * h * v);
      m.normals.push_back(n);
      m.uvs.push_back(c);
    }
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
  return m;
}

// A UV sphere by longitude and latitude: u = longitude / 360° with the seam at the back (−Z), v = 0 at the
// north pole (+Y), v = 1 at the south; the seam's vertices are doubled, the poles' triangles that collapse
// to a point are left out, and each triangle is wound counter-clockwise seen from outside.
Mesh texturedSphere(float radius, int slices, int stacks) {
  Mesh m;
  m.name = "textured sphere";
  const double pi = 3.14159265358979323846;
  for (int i = 0; i <= stacks; ++i)
    for (int j = 0; j <= slices; ++j) {
      const double theta = pi * i / stacks, phi = 2.0 * pi * j / slices + pi;
      const glm::vec3 n(static_cast<float>(std::sin(theta) * std::sin(phi)), static_cast<float>(std::cos(theta)),
                        static_cast<float>(std::sin(theta) * std::cos(phi)));
      m.positions.push_back(radius * n);
      m.normals.push_back(n);
      m.uvs.push_back({static_cast<float>(j) / slices, static_cast<float>(i) / stacks});
    }
  auto vertex = [&](int i, int j) { return static_cast<std::uint32_t>(i * (slices + 1) + j); };
  auto triangle = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    const glm::vec3 pa = m.positions[a], pb = m.positions[b], pc = m.positions[c];
    const glm::vec3 n = glm::cross(pb - pa, pc - pa);
    if (glm::dot(n, n) < 1e-12f) return;
    if (glm::dot(n, pa + pb + pc) > 0.0f)
      m.indices.insert(m.indices.end(), {a, b, c});
    else
      m.indices.insert(m.indices.end(), {a, c, b});
  };
  for (int i = 0; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      if (i > 0) triangle(vertex(i, j), vertex(i + 1, j), vertex(i, j + 1));
      if (i < stacks - 1) triangle(vertex(i, j + 1), vertex(i + 1, j), vertex(i + 1, j + 1));
    }
  return m;
}

// The maps of the "all four maps" material: four different images, so a map read in another's place shows.
struct FourMaps {
  std::shared_ptr<const Texture> diffuse, ambient, specular, emission;
};

Material fourMapMaterial(const FourMaps& maps, TextureFilter filter = TextureFilter::Trilinear,
                         TextureWrap wrap = TextureWrap::Repeat) {
  Material m = material("four maps", {0.8f, 0.8f, 0.8f}, {0.6f, 0.6f, 0.6f}, 24.0f, {0.4f, 0.4f, 0.4f},
                        {0.2f, 0.2f, 0.2f});
  m.diffuseMap.texture = maps.diffuse;
  m.ambientMap.texture = maps.ambient;
  m.specularMap.texture = maps.specular;
  m.emissionMap.texture = maps.emission;
  m.textureFilter = filter;
  m.textureWrap = wrap;
  return m;
}

// Lights for the pixel-exact (orthographic, one world unit per pixel) scenes: a warm point light in front of
// the quad's upper right, a cool directional fill, some ambient.
void pixelExactLights(Scene& s) {
  s.globalAmbient = {0.15f, 0.15f, 0.15f};
  s.lights = {pointLight({50.0f, 60.0f, 160.0f}, {0.9f, 0.85f, 0.8f}, {1.0f, 1.0f, 1.0f}, {1.0f, 0.0f, 0.0f},
                         {0.05f, 0.05f, 0.05f}),
              directionalLight({0.3f, 0.2f, -1.0f}, {0.2f, 0.25f, 0.35f}, {0.2f, 0.2f, 0.2f})};
}

// Magnified, aligned: a 16 × 12 texture at exactly 4 × 4 pixels per texel over UVs −0.5..1.5, so every wrap
// mode shows its copies and no pixel centre lies near a texel boundary (nearest is then exact too).
Scene alignedMagnifiedScene(TextureFilter filter, TextureWrap wrap) {
  Scene s = pixelExactScene(128, 96, 16);
  s.render.shading = Shading::Phong;
  pixelExactLights(s);
  Material m = material("noise", {0.9f, 0.9f, 0.9f}, {0.5f, 0.5f, 0.5f}, 16.0f, {0.3f, 0.3f, 0.3f});
  m.diffuseMap.texture = noiseTexture(16, 12, 5u);  // the ambient term reads it too (ka = kd)
  m.textureFilter = filter;
  m.textureWrap = wrap;
  addObject(s, texturedQuad(128.0f, 96.0f, {-0.5f, -0.5f}, {1.5f, 1.5f}), addMaterial(s, m));
  return s;
}

// Magnified under perspective: a 3.2 × 2.4 quad tilted back 35°, about 8 pixels per texel near, 5 far.
Scene perspectiveQuadScene(Shading shading, const Material& m, glm::vec2 uvMin = {0.0f, 0.0f},
                           glm::vec2 uvMax = {1.0f, 1.0f}) {
  Scene s = baseScene();
  s.render.shading = shading;
  s.render.lighting = LightingModel::Phong;
  s.camera.position = {0.0f, 0.4f, 3.6f};
  keyAndFill(s);
  addObject(s, texturedQuad(3.2f, 2.4f, uvMin, uvMax), addMaterial(s, m), at({0.0f, 0.0f, 0.0f}, {-35, 10, 0}));
  return s;
}

// Minified toward the horizon: a 24 × 24 floor with its UVs repeated `repeats` times, the camera low above it.
Scene floorScene(Shading shading, const Material& m, float repeats, glm::vec2 uvOffset = {0.0f, 0.0f}) {
  Scene s = baseScene();
  s.render.shading = shading;
  s.render.lighting = LightingModel::Phong;
  s.camera.position = {0.0f, 0.8f, 3.0f};
  s.camera.target = {0.0f, 0.0f, -3.0f};
  s.camera.near = 0.3f;
  s.camera.far = 40.0f;
  s.lights = {pointLight({1.0f, 2.0f, 0.5f}, {0.9f, 0.85f, 0.8f}, {1.0f, 1.0f, 1.0f}, {1.0f, 0.1f, 0.02f},
                         {0.05f, 0.05f, 0.05f}),
              directionalLight({-0.5f, -1.0f, -0.6f}, {0.25f, 0.3f, 0.4f}, {0.3f, 0.3f, 0.3f})};
  // A subdivided floor (8 × 8 quads): no triangle reaches far behind the eye, and Gouraud has vertices to light.
  Mesh floor;
  floor.name = "textured floor";
  const int n = 8;
  const float size = 24.0f;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const float fx = static_cast<float>(i) / n, fz = static_cast<float>(j) / n;
      floor.positions.push_back({size * (fx - 0.5f), 0.0f, size * (fz - 0.5f)});
      floor.normals.push_back({0.0f, 1.0f, 0.0f});
      floor.uvs.push_back(uvOffset + repeats * glm::vec2(fx, fz));
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const auto a = static_cast<std::uint32_t>(j * (n + 1) + i), b = a + 1, c = a + n + 1, d = c + 1;
      floor.indices.insert(floor.indices.end(), {a, c, d, a, d, b});  // counter-clockwise seen from +Y
    }
  addObject(s, std::move(floor), addMaterial(s, m));
  return s;
}

const char* filterLabel(TextureFilter f) {
  return f == TextureFilter::Trilinear ? "trilinear" : f == TextureFilter::Bilinear ? "bilinear" : "nearest";
}
const char* wrapLabel(TextureWrap w) {
  return w == TextureWrap::Repeat ? "repeat" : w == TextureWrap::Clamp ? "clamp" : "mirror";
}

const TextureFilter kFilters[] = {TextureFilter::Nearest, TextureFilter::Bilinear, TextureFilter::Trilinear};
const TextureWrap kWraps[] = {TextureWrap::Repeat, TextureWrap::Clamp, TextureWrap::Mirror};
const std::pair<Shading, const char*> kShadings[] = {
    {Shading::Flat, "flat"}, {Shading::Gouraud, "gouraud"}, {Shading::Phong, "phong"}};

// Each filter × wrap mode magnified on aligned texels, minified, and under perspective.
void addFilterAndWrapCases(std::vector<SceneCase>& cases) {
  // Each filter × wrap mode, magnified on pixel-aligned texels.
  for (TextureFilter filter : kFilters)
    for (TextureWrap wrap : kWraps)
      cases.push_back({std::string("tex_") + filterLabel(filter) + "_" + wrapLabel(wrap) + "_magnified",
                       [filter, wrap] { return alignedMagnifiedScene(filter, wrap); }, TextureScale::Magnified});

  // Minified: each filter (nearest and bilinear read level 0 alone, and alias), and the other wrap modes
  // where the floor's UVs leave [0, 1] on both sides.
  for (TextureFilter filter : kFilters)
    cases.push_back({std::string("tex_") + filterLabel(filter) + "_repeat_minified", [filter] {
                       Material m = material("checker", {0.9f, 0.9f, 0.9f}, {0.4f, 0.4f, 0.4f}, 32.0f);
                       m.diffuseMap.texture = checkerTexture(48, 40, 4, rgba(240, 240, 230), rgba(20, 40, 80));
                       m.textureFilter = filter;
                       return floorScene(Shading::Phong, m, 8.0f);
                     }, TextureScale::Minified});
  for (TextureWrap wrap : {TextureWrap::Clamp, TextureWrap::Mirror})
    cases.push_back({std::string("tex_trilinear_") + wrapLabel(wrap) + "_minified", [wrap] {
                       Material m = material("noise", {0.9f, 0.9f, 0.9f}, {0.4f, 0.4f, 0.4f}, 32.0f);
                       m.diffuseMap.texture = noiseTexture(30, 22, 9u);
                       m.textureWrap = wrap;
                       return floorScene(Shading::Phong, m, 3.0f, {-1.0f, -1.0f});
                     }, TextureScale::Minified});

  // Perspective-correct and screen-space UVs, magnified under perspective; nearest and bilinear there too.
  for (TextureFilter filter : kFilters)
    cases.push_back({std::string("tex_") + filterLabel(filter) + "_perspective_magnified", [filter] {
                       Material m = material("checker", {0.9f, 0.9f, 0.9f}, {0.5f, 0.5f, 0.5f}, 24.0f);
                       m.diffuseMap.texture = checkerTexture(20, 15, 2, rgba(250, 240, 220), rgba(30, 60, 120));
                       m.textureFilter = filter;
                       return perspectiveQuadScene(Shading::Phong, m);
                     }, TextureScale::Magnified});
  for (auto [shading, sname] : kShadings)
    cases.push_back({std::string("tex_screen_interpolation_") + sname, [shading] {
                       Material m = material("checker", {0.9f, 0.9f, 0.9f}, {0.5f, 0.5f, 0.5f}, 24.0f);
                       m.diffuseMap.texture = checkerTexture(20, 15, 2, rgba(250, 240, 220), rgba(30, 60, 120));
                       Scene s = perspectiveQuadScene(shading, m);
                       s.render.interpolation = Interpolation::Screen;
                       return s;
                     }, TextureScale::Magnified});
}

// Each colour space × shading × scale, with all four maps.
void addFourMapCases(std::vector<SceneCase>& cases) {
  for (ColorSpace space : {ColorSpace::Linear, ColorSpace::Srgb})
    for (auto [shading, sname] : kShadings) {
      const std::string suffix = std::string(space == ColorSpace::Srgb ? "_srgb_" : "_linear_") + sname;
      cases.push_back({"tex_four_maps" + suffix + "_magnified", [space, shading] {
                         const FourMaps maps{noiseTexture(16, 12, 1u), gradientTexture(13, 9),
                                             checkerTexture(12, 12, 3, rgba(255, 230, 200), rgba(40, 60, 90)),
                                             gradientTexture(8, 6)};
                         Scene s = perspectiveQuadScene(shading, fourMapMaterial(maps));
                         s.render.colorSpace = space;
                         return s;
                       }, TextureScale::Magnified});
      cases.push_back({"tex_four_maps" + suffix + "_one_to_one", [space, shading] {
                         const FourMaps maps{noiseTexture(144, 104, 2u), gradientTexture(144, 104),
                                             checkerTexture(144, 104, 6, rgba(255, 255, 255), rgba(30, 30, 30)),
                                             noiseTexture(144, 104, 3u)};
                         Scene s = pixelExactScene(144, 104, 8);
                         s.render.shading = shading;
                         s.render.colorSpace = space;
                         pixelExactLights(s);
                         addObject(s, texturedQuad(144.0f, 104.0f), addMaterial(s, fourMapMaterial(maps)));
                         return s;
                       }, TextureScale::OneToOne});
      cases.push_back({"tex_four_maps" + suffix + "_minified", [space, shading] {
                         const FourMaps maps{checkerTexture(64, 64, 8, rgba(230, 220, 200), rgba(60, 40, 30)),
                                             gradientTexture(64, 64), noiseTexture(32, 32, 4u), gradientTexture(16, 16)};
                         Scene s = floorScene(shading, fourMapMaterial(maps), 10.0f);
                         s.render.colorSpace = space;
                         return s;
                       }, TextureScale::Minified});
    }
}

// Meshes: closed ones with hand-made UVs, one with two parts, and the models of ../shared/data.
void addTexturedMeshCases(std::vector<SceneCase>& cases) {
  // Closed meshes with hand-made UVs: a cube (8 × 8 checker per face, magnified on every face) and a sphere
  // (compressed toward its outline: minified there), in each shading.
  for (auto [shading, sname] : kShadings) {
    cases.push_back({std::string("tex_cube_") + sname, [shading] {
                       Scene s = baseScene();
                       s.render.shading = shading;
                       keyAndFill(s);
                       Material m = material("cube", {0.9f, 0.9f, 0.9f}, {0.5f, 0.5f, 0.5f}, 32.0f);
                       m.diffuseMap.texture = checkerTexture(8, 8, 1, rgba(250, 200, 60), rgba(40, 90, 160));
                       m.specularMap.texture = gradientTexture(8, 8);
                       addObject(s, texturedCube(1.8f), addMaterial(s, m), at({0, 0, 0}, {25, 35, 0}));
                       return s;
                     }, TextureScale::Magnified});
    cases.push_back({std::string("tex_sphere_") + sname, [shading] {
                       Scene s = baseScene();
                       s.render.shading = shading;
                       s.render.colorSpace = ColorSpace::Srgb;
                       keyAndFill(s);
                       Material m = material("globe", {0.9f, 0.9f, 0.9f}, {0.6f, 0.6f, 0.6f}, 40.0f);
                       m.diffuseMap.texture = noiseTexture(64, 32, 17u);
                       m.emissionMap.texture = checkerTexture(32, 16, 4, rgba(40, 0, 0), rgba(0, 0, 30));
                       m.emission = glm::vec3(1.0f);
                       addObject(s, texturedSphere(1.3f, 32, 16), addMaterial(s, m), at({0, 0, 0}, {0, 20, 0}));
                       return s;
                     }, TextureScale::Minified});
  }

  // One object, two parts with their own maps, wrap and filter: each draw binds its own.
  cases.push_back({"tex_two_parts", [] {
                     Scene s = perspectiveQuadScene(Shading::Phong, material("unused", {0.5f, 0.5f, 0.5f}, {0, 0, 0}, 1));
                     Object& o = s.objects.back();
                     Material left = material("left", {0.9f, 0.9f, 0.9f}, {0.5f, 0.5f, 0.5f}, 24.0f);
                     left.diffuseMap.texture = noiseTexture(10, 10, 31u);
                     left.textureFilter = TextureFilter::Bilinear;
                     left.textureWrap = TextureWrap::Mirror;
                     Material right = material("right", {0.9f, 0.9f, 0.9f}, {0.5f, 0.5f, 0.5f}, 24.0f);
                     right.diffuseMap.texture = gradientTexture(12, 9);
                     right.emissionMap.texture = checkerTexture(6, 6, 1, rgba(60, 0, 0), rgba(0, 0, 0));
                     right.emission = glm::vec3(1.0f);
                     Mesh a = texturedQuad(1.6f, 2.4f, {-0.5f, 0.0f}, {1.5f, 1.0f}), b = texturedQuad(1.6f, 2.4f);
                     for (glm::vec3& p : a.positions) p.x -= 0.8f;
                     for (glm::vec3& p : b.positions) p.x += 0.8f;
                     o.parts = {{std::make_shared<Mesh>(std::move(a)), addMaterial(s, left)},
                                {std::make_shared<Mesh>(std::move(b)), addMaterial(s, right)}};
                     return s;
                   }, TextureScale::Magnified});

  // Real models with their own maps (OBJ/MTL map_Kd, glTF baseColorTexture and emissiveTexture), as a user
  // renders them: the bare-mesh scene (framing camera, three-point rig), trilinear. Their textures are far
  // larger than their 160×120 images: minified.
  // The OBJ files of spot and the African head name no MTL: their image is given as the objects' diffuse map,
  // as a scene file would.
  struct Model {
    const char* label;
    const char* path;
    const char* diffuseImage;  // nullptr: the file's own maps
  };
  const Model models[] = {
      {"spot", "meshes/02_small/spot/spot_triangulated.obj", "meshes/02_small/spot/spot_texture.png"},
      {"african_head", "meshes/02_small/african_head/african_head.obj",
       "meshes/02_small/african_head/african_head_diffuse.tga"},
      {"box_textured", "meshes/01_tiny/BoxTextured.glb", nullptr},
      {"damaged_helmet", "meshes/03_medium/DamagedHelmet/DamagedHelmet.gltf", nullptr}};
  for (const Model& model : models)
    for (auto [shading, sname] : kShadings) {
      // DamagedHelmet's five 2048² images take a second to decode and upload: Phong shading alone.
      if (std::string(model.label) == "damaged_helmet" && shading != Shading::Phong) continue;
      cases.push_back({std::string("tex_mesh_") + model.label + "_" + sname, [model, shading] {
                         Scene s = sharedMeshScene(model.path, shading, LightingModel::Phong);
                         if (model.diffuseImage) {
                           Material m = plasticRed();
                           m.diffuse = glm::vec3(0.9f);
                           m.diffuseMap.texture = loadTexture(std::string(PHONG_SHARED_DATA) + "/" + model.diffuseImage);
                           const int index = addMaterial(s, m);
                           for (Object& o : s.objects)
                             for (MeshPart& part : o.parts) part.material = index;
                         }
                         bool textured = false;
                         for (const Material& m : s.materials) textured = textured || m.textured();
                         for (const Object& o : s.objects)
                           for (const MeshPart& part : o.parts)
                             if (!part.mesh->hasUvs()) textured = false;
                         if (!textured)
                           throw SceneUnavailable{std::string(model.path) + ": no texture coordinates or maps in this build"};
                         return s;
                       }, TextureScale::Minified});
    }
}

void addTexturedCases(std::vector<SceneCase>& cases) {
  addFilterAndWrapCases(cases);
  addFourMapCases(cases);
  addTexturedMeshCases(cases);
  // srgb without textures: only the output encoding differs (the default criterion).
  cases.push_back({"srgb_untextured_phong", [] {
                     Scene s = pairScene(Shading::Phong, LightingModel::Phong);
                     s.render.colorSpace = ColorSpace::Srgb;
                     return s;
                   }});
  cases.push_back({"srgb_untextured_gouraud", [] {
                     Scene s = pairScene(Shading::Gouraud, LightingModel::BlinnPhong);
                     s.render.colorSpace = ColorSpace::Srgb;
                     return s;
                   }, true});
}

using Builder = std::function<Scene(Shading, LightingModel)>;

void addVariants(std::vector<SceneCase>& cases, const std::string& name, const Builder& build,
                 const std::string& knownFixedFunctionDeviation = "", int knownMaxDiff = 0) {
  cases.push_back({name + "_phong", [build] { return build(Shading::Phong, LightingModel::Phong); }});
  cases.push_back({name + "_blinn", [build] { return build(Shading::Phong, LightingModel::BlinnPhong); }});
  cases.push_back({name + "_gouraud", [build] { return build(Shading::Gouraud, LightingModel::BlinnPhong); }, true,
                   knownFixedFunctionDeviation, knownMaxDiff});
}

std::vector<SceneCase> buildCases() {
  std::vector<SceneCase> cases;

  // Each shading × lighting combination.
  const std::pair<Shading, const char*> shadings[] = {
      {Shading::Flat, "flat"}, {Shading::Gouraud, "gouraud"}, {Shading::Phong, "phong"}};
  const std::pair<LightingModel, const char*> models[] = {
      {LightingModel::Phong, "phong"}, {LightingModel::BlinnPhong, "blinn"}, {LightingModel::Lambert, "lambert"}};
  for (auto [shading, sname] : shadings)
    for (auto [model, mname] : models)
      cases.push_back({std::string("shading_") + sname + "_lighting_" + mname,
                       [shading, model] { return pairScene(shading, model); },
                       shading == Shading::Gouraud && model != LightingModel::Phong});

  // Lights.
  addVariants(cases, "light_point", [](Shading sh, LightingModel lm) {
    Scene s = stage(sh, lm, plasticRed());
    s.lights = {pointLight({1.5f, 2.0f, 2.0f}, {0.9f, 0.9f, 0.9f}, {1.0f, 1.0f, 1.0f})};
    return s;
  });
  addVariants(cases, "light_point_attenuated", [](Shading sh, LightingModel lm) {
    Scene s = stage(sh, lm, plasticRed());
    s.lights = {pointLight({1.0f, 1.0f, 1.5f}, {1.5f, 1.4f, 1.2f}, {1.0f, 1.0f, 1.0f}, {0.4f, 0.5f, 0.6f},
                           {0.1f, 0.1f, 0.1f})};
    return s;
  });
  addVariants(cases, "light_directional", [](Shading sh, LightingModel lm) {
    Scene s = stage(sh, lm, glossyBlue());
    s.lights = {directionalLight({-1.0f, -2.0f, -1.5f}, {0.9f, 0.9f, 0.8f}, {1.0f, 1.0f, 1.0f}, {0.1f, 0.1f, 0.1f})};
    return s;
  });
  addVariants(cases, "light_spot", [](Shading sh, LightingModel lm) {
    Scene s = stage(sh, lm, plasticRed());
    s.lights = {spotLight({1.5f, 3.0f, 1.5f}, {0.0f, -0.5f, 0.0f}, 30.0f, 12.0f, {1.0f, 1.0f, 0.9f},
                          {1.0f, 1.0f, 1.0f}, {1.0f, 0.05f, 0.01f}),
                directionalLight({0.0f, -1.0f, -1.0f}, {0.1f, 0.1f, 0.15f}, {0.0f, 0.0f, 0.0f})};
    return s;
  });
  addVariants(cases, "light_spot_hard_edge", [](Shading sh, LightingModel lm) {
    // spot exponent 0: the cone's edge is a step from 0 to full light.
    Scene s = stage(sh, lm, plasticRed());
    s.lights = {spotLight({-1.0f, 3.0f, 1.0f}, {0.3f, -0.9f, 0.0f}, 22.0f, 0.0f, {0.9f, 0.9f, 0.9f},
                          {1.0f, 1.0f, 1.0f})};
    return s;
  });
  addVariants(cases, "light_spot_cutoff180", [](Shading sh, LightingModel lm) {
    Scene s = stage(sh, lm, glossyBlue());
    // cutoff 180 is no cone at all: the exponent must be ignored (OpenGL 2.1, section 2.14.1).
    s.lights = {spotLight({1.5f, 2.5f, 2.0f}, {0.0f, 0.0f, 0.0f}, 180.0f, 50.0f, {0.9f, 0.9f, 0.9f},
                          {1.0f, 1.0f, 1.0f})};
    return s;
  });
  addVariants(cases, "viewer_infinite", [](Shading sh, LightingModel lm) {
    Scene s = pairScene(sh, lm);
    s.render.viewer = Viewer::Infinite;
    return s;
  });
  addVariants(cases, "emission_global_ambient", [](Shading sh, LightingModel lm) {
    Scene s = stage(sh, lm, material("glow", {0.4f, 0.3f, 0.2f}, {0.5f, 0.5f, 0.5f}, 16.0f, {0.5f, 0.4f, 0.6f},
                                     {0.15f, 0.05f, 0.0f}));
    s.globalAmbient = {0.3f, 0.25f, 0.2f};
    s.lights = {pointLight({1.5f, 2.0f, 2.0f}, {0.5f, 0.5f, 0.5f}, {0.6f, 0.6f, 0.6f}, {1.0f, 0.0f, 0.0f},
                           {0.2f, 0.2f, 0.3f})};
    return s;
  });
  addVariants(cases, "lights_three_coloured", [](Shading sh, LightingModel lm) {
    Scene s = pairScene(sh, lm);
    s.lights = {pointLight({-2.0f, 2.0f, 2.0f}, {0.8f, 0.1f, 0.1f}, {1.0f, 0.3f, 0.3f}, {1.0f, 0.1f, 0.0f}),
                pointLight({2.0f, 2.0f, 2.0f}, {0.1f, 0.8f, 0.1f}, {0.3f, 1.0f, 0.3f}, {1.0f, 0.0f, 0.05f}),
                pointLight({0.0f, -1.0f, 3.0f}, {0.1f, 0.1f, 0.8f}, {0.3f, 0.3f, 1.0f})};
    return s;
  });
  // Eight lights, the most fixed function has; twelve, beyond it (GLSL only).
  auto manyLights = [](int count) {
    return [count](Shading sh, LightingModel lm) {
      Scene s = pairScene(sh, lm);
      s.lights.clear();
      for (int i = 0; i < count; ++i) {
        const float a = 6.2831853f * static_cast<float>(i) / static_cast<float>(count);
        const glm::vec3 c(0.5f + 0.5f * std::cos(a), 0.5f + 0.5f * std::cos(a + 2.1f), 0.5f + 0.5f * std::cos(a + 4.2f));
        Light l = i % 3 == 2 ? directionalLight({-std::cos(a), -0.5f, -std::sin(a)}, c * 0.3f, c * 0.4f)
                             : pointLight({3.0f * std::cos(a), 1.5f + 0.5f * std::sin(3.0f * a), 3.0f * std::sin(a)},
                                          c * 0.35f, c * 0.5f, {1.0f, 0.05f, 0.02f});
        s.lights.push_back(l);
      }
      return s;
    };
  };
  addVariants(cases, "lights_eight", manyLights(8));
  {
    auto twelve = manyLights(12);
    cases.push_back({"lights_twelve_phong", [twelve] { return twelve(Shading::Phong, LightingModel::Phong); }});
    cases.push_back({"lights_twelve_gouraud", [twelve] { return twelve(Shading::Gouraud, LightingModel::BlinnPhong); }});
    cases.push_back({"lights_twelve_flat", [twelve] { return twelve(Shading::Flat, LightingModel::Phong); }});
  }

  // Shininess at both ends of OpenGL's range.
  // Shininess 0: f = 1 wherever N·L > 0, so the specular term steps from 0 to Ls·Ms at N·L = 0. The sphere is
  // turned by 7° so that none of its vertices lies exactly on that step (the fill light's direction is
  // perpendicular to the equator's vertices at 45°): there, float rounding alone decides the side, and a
  // Gouraud vertex colour jumps by Ls·Ms (expected-differences.md, section 5).
  addVariants(cases, "shininess_0", [](Shading sh, LightingModel lm) {
    Scene s = stage(sh, lm, material("shin0", {0.5f, 0.2f, 0.2f}, {0.3f, 0.3f, 0.3f}, 0.0f));
    s.objects[0].transform.rotateDegrees = {0.0f, 7.0f, 0.0f};
    s.lights = {pointLight({2.0f, 2.5f, 3.0f}, {0.9f, 0.85f, 0.8f}, {1.0f, 1.0f, 1.0f}),
                directionalLight({1.0f, -0.3f, -1.0f}, {0.25f, 0.3f, 0.4f}, {0.3f, 0.3f, 0.3f})};
    return s;
  });
  addVariants(
      cases, "shininess_0_attenuated",
      [](Shading sh, LightingModel lm) {
        Scene s = stage(sh, lm, material("shin0", {0.5f, 0.2f, 0.2f}, {0.3f, 0.3f, 0.3f}, 0.0f));
        s.objects[0].transform.rotateDegrees = {0.0f, 7.0f, 0.0f};
        keyAndFill(s);
        return s;
      },
      "Mesa's fixed function at shininess exactly 0 with an attenuated light: specular below att*Ls*Ms", 16);
  addVariants(cases, "shininess_128", [](Shading sh, LightingModel lm) {
    Scene s = stage(sh, lm, material("shin128", {0.3f, 0.3f, 0.6f}, {1.0f, 1.0f, 1.0f}, 128.0f));
    keyAndFill(s);
    return s;
  });
  addVariants(cases, "saturated", [](Shading sh, LightingModel lm) {
    // The sum exceeds 1 on every channel over much of the sphere: it is clamped once, at the end.
    Scene s = stage(sh, lm, plasticRed());
    s.lights = {pointLight({1.5f, 2.0f, 2.0f}, {2.5f, 2.0f, 1.5f}, {2.0f, 2.0f, 2.0f}),
                pointLight({-2.0f, 1.0f, 2.0f}, {0.5f, 1.5f, 2.5f}, {1.0f, 1.0f, 1.0f})};
    return s;
  });

  // Culling and two-sided lighting on an open bowl.
  const std::pair<CullMode, const char*> culls[] = {
      {CullMode::Back, "back"}, {CullMode::Front, "front"}, {CullMode::None, "none"}};
  for (auto [cull, cname] : culls)
    addVariants(cases, std::string("cull_") + cname,
                [cull](Shading sh, LightingModel lm) { return bowlScene(sh, lm, cull, false, false); });
  addVariants(cases, "two_sided_back_material",
              [](Shading sh, LightingModel lm) { return bowlScene(sh, lm, CullMode::None, true, true); });
  addVariants(cases, "two_sided_front_material",
              [](Shading sh, LightingModel lm) { return bowlScene(sh, lm, CullMode::None, true, false); });
  cases.push_back({"two_sided_back_material_flat",
                   [] { return bowlScene(Shading::Flat, LightingModel::Phong, CullMode::None, true, true); }});

  // Vertex normals: each mode on a mesh without normals, and the file's normals.
  const std::pair<NormalMode, const char*> normalModes[] = {{NormalMode::Auto, "auto"},
                                                            {NormalMode::Average, "average"},
                                                            {NormalMode::Area, "area"},
                                                            {NormalMode::Angle, "angle"}};
  for (auto [mode, nname] : normalModes)
    addVariants(cases, std::string("normals_") + nname + "_no_file_normals",
                [mode](Shading sh, LightingModel lm) { return normalsScene(sh, lm, mode, false); });
  addVariants(cases, "normals_file",
              [](Shading sh, LightingModel lm) { return normalsScene(sh, lm, NormalMode::File, true); });
  addVariants(cases, "normals_auto_file_normals",
              [](Shading sh, LightingModel lm) { return normalsScene(sh, lm, NormalMode::Auto, true); });

  // Real meshes, when ../shared/data is there: the bare-mesh scene (framing camera, three-point rig).
  addVariants(cases, "mesh_suzanne", [](Shading sh, LightingModel lm) {
    return sharedMeshScene("meshes/02_small/suzanne.obj", sh, lm);
  });
  addVariants(cases, "mesh_teapot_no_normals", [](Shading sh, LightingModel lm) {
    return sharedMeshScene("meshes/02_small/teapot.obj", sh, lm);
  });
  addVariants(cases, "mesh_bunny", [](Shading sh, LightingModel lm) {
    return sharedMeshScene("meshes/03_medium/stanford-bunny.obj", sh, lm);
  });

  // Clipping and projection.
  addVariants(cases, "near_plane_crossing", nearPlaneScene);
  for (auto [interp, iname] : {std::pair{Interpolation::Perspective, "perspective"}, std::pair{Interpolation::Screen, "screen"}}) {
    const bool ff = interp == Interpolation::Perspective;
    cases.push_back({std::string("strong_perspective_") + iname + "_phong",
                     [interp] { return perspectiveScene(Shading::Phong, LightingModel::Phong, interp); }});
    cases.push_back({std::string("strong_perspective_") + iname + "_gouraud",
                     [interp] { return perspectiveScene(Shading::Gouraud, LightingModel::BlinnPhong, interp); }, ff});
    cases.push_back({std::string("strong_perspective_") + iname + "_flat",
                     [interp] { return perspectiveScene(Shading::Flat, LightingModel::BlinnPhong, interp); }});
  }
  addVariants(cases, "orthographic", [](Shading sh, LightingModel lm) {
    Scene s = pairScene(sh, lm);
    s.camera.projection = Projection::Orthographic;
    s.camera.height = 3.2f;
    return s;
  });
  addVariants(cases, "transform_nonuniform_scale", [](Shading sh, LightingModel lm) {
    Scene s = pairScene(sh, lm);
    s.objects[0].transform = at({-1.1f, 0.0f, 0.0f}, {20, 0, 35}, {1.3f, 0.55f, 0.9f});
    return s;
  });
  addVariants(cases, "transform_mirrored", [](Shading sh, LightingModel lm) {
    // A negative scale turns the winding around: the torus's outside becomes clockwise, so back-face culling
    // shows its inside, in GL as in phong.
    Scene s = pairScene(sh, lm);
    s.objects[1].transform.scale = {-1.0f, 1.0f, 1.0f};
    return s;
  });
  addVariants(cases, "depth_intersecting", [](Shading sh, LightingModel lm) {
    Scene s = pairScene(sh, lm);
    addObject(s, makeCube(1.2f), addMaterial(s, matte()), at({-0.4f, -0.2f, 0.2f}, {15, 30, 0}));
    addObject(s, makePlane(5.0f, 4), addMaterial(s, matte()), at({0.0f, -0.3f, 0.0f}));
    return s;
  });
  cases.push_back({"per_object_overrides", [] {
                     // Flat, Gouraud and Phong objects and the three models in one image.
                     Scene s = pairScene(Shading::Phong, LightingModel::Phong);
                     s.objects[0].shading = Shading::Flat;
                     s.objects[1].shading = Shading::Gouraud;
                     s.objects[1].lighting = LightingModel::BlinnPhong;
                     addObject(s, makeSphere(0.6f, 16, 8), addMaterial(s, glossyBlue()), at({0.0f, 1.1f, -1.0f}));
                     s.objects[2].lighting = LightingModel::Lambert;
                     return s;
                   }});
  cases.push_back({"demo_scene", [] {
                     Scene s = demoScene();
                     s.image.width = 200;
                     s.image.height = 150;
                     return s;
                   }});
  addTexturedCases(cases);
  return cases;
}

// Each model's parameters, none at its default (phong/lighting_models.h), on every material of the scene: the
// floor is drawn with the sphere's model.
void setModelParameters(Scene& s, LightingModel model) {
  const std::string_view name = lightingModelInfo(model).name;
  for (Material& m : s.materials) {
    if (name == "oren-nayar") {
      m.parameters["sigma"] = 0.9f;  // default 0.5
    } else if (name == "cook-torrance") {
      m.parameters["roughness"] = 0.22f;  // default 0.3
      m.parameters["f0"] = 0.5f;          // default 0.04
    } else if (name == "minnaert") {
      m.parameters["minnaert"] = 0.8f;  // default 0.5
    } else if (name == "toon") {
      m.parameters["toonBands"] = 4.0f;                // default 3
      m.parameters["toonSpecularThreshold"] = 0.35f;  // default 0.5
    }
  }
}

Scene modelScene(LightingModel model, Shading shading, LightType lightType) {
  Material sphere = material("model sphere", {0.7f, 0.35f, 0.2f}, {0.8f, 0.75f, 0.6f}, 24.0f, {0.2f, 0.1f, 0.08f});
  Scene s = stage(shading, model, sphere);
  s.objects[0].transform.rotateDegrees = {0.0f, 7.0f, 0.0f};  // no vertex exactly on a light's terminator
  switch (lightType) {
    case LightType::Point:
      // Not above a floor vertex (the floor's are 0.5 apart): there N·L = 1 = n/n, a toon band's edge
      // (rounded above 1, ⌈n·N·L⌉ is n + 1), and under Gouraud that vertex decides its six triangles.
      s.lights = {pointLight({1.4f, 2.0f, 1.9f}, {1.0f, 0.95f, 0.9f}, {1.0f, 1.0f, 1.0f}, {1.0f, 0.05f, 0.02f},
                             {0.05f, 0.05f, 0.05f})};
      break;
    case LightType::Directional:
      s.lights = {directionalLight({-1.0f, -1.6f, -1.2f}, {0.9f, 0.9f, 0.85f}, {1.0f, 1.0f, 1.0f},
                                   {0.08f, 0.08f, 0.1f})};
      break;
    case LightType::Spot:
      s.lights = {spotLight({1.2f, 3.0f, 1.8f}, {0.0f, -0.4f, 0.0f}, 32.0f, 6.0f, {1.1f, 1.05f, 0.95f},
                            {1.0f, 1.0f, 1.0f}, {1.0f, 0.04f, 0.01f})};
      break;
  }
  setModelParameters(s, model);
  return s;
}

std::vector<ModelCase> buildModelCases() {
  std::vector<ModelCase> cases;
  const std::pair<Shading, const char*> shadings[] = {
      {Shading::Flat, "flat"}, {Shading::Gouraud, "gouraud"}, {Shading::Phong, "phong"}};
  const std::pair<LightType, const char*> lights[] = {
      {LightType::Point, "point"}, {LightType::Directional, "directional"}, {LightType::Spot, "spot"}};
  for (const LightingModel model :
       {LightingModel::OrenNayar, LightingModel::CookTorrance, LightingModel::Minnaert, LightingModel::Toon}) {
    std::string mname(lightingModelInfo(model).name);
    std::replace(mname.begin(), mname.end(), '-', '_');
    for (auto [shading, sname] : shadings)
      for (auto [type, lname] : lights)
        cases.push_back({"model_" + mname + "_" + sname + "_" + lname, model, shading,
                         [model, shading, type] { return modelScene(model, shading, type); }});
    // With all four maps (the perspective quad of the textured cases, magnified): Phong shading scales
    // each of the model's terms by its texel, Gouraud and flat modulate the model's primary and secondary
    // colours (docs/lighting.md, "Textures").
    for (auto [shading, sname] : shadings)
      cases.push_back({"model_" + mname + "_textured_" + sname, model, shading,
                       [model, shading] {
                         const FourMaps maps{noiseTexture(16, 12, 1u), gradientTexture(13, 9),
                                             checkerTexture(12, 12, 3, rgba(255, 230, 200), rgba(40, 60, 90)),
                                             gradientTexture(8, 6)};
                         Scene s = perspectiveQuadScene(shading, fourMapMaterial(maps));
                         s.render.lighting = model;
                         setModelParameters(s, model);
                         return s;
                       },
                       true});
  }
  return cases;
}

}  // namespace

const std::vector<SceneCase>& sceneCases() {
  static const std::vector<SceneCase> cases = buildCases();
  return cases;
}

const std::vector<ModelCase>& lightingModelCases() {
  static const std::vector<ModelCase> cases = buildModelCases();
  return cases;
}

}  // namespace phong::conformance
