// tests/fuzz/fuzz_render.cpp — libFuzzer target for the geometry pipeline: random triangles through the
// vertex stage, clipping, the viewport transform, both rasterizers and every shading mode, via the public
// Renderer API (include/phong/render.h). Bytes are decoded into a scene built in code:
//
//   byte 0..3   settings: shading, lighting model, interpolation, viewer, cull, normal mode, two-sided,
//               projection, rasterizer (scanline or tiled), threads, camera framed or given
//   then        image size (1..64 each way), camera (position, target, up, fovy/height, near, far),
//               a light, then triangles until the bytes run out (at most kMaxTriangles)
//
// Each coordinate is one selector byte: a grid value in [-4, 4], a special value (0, ±1e-30, ±1e30,
// ±FLT_MAX, NaN, ±Inf, a denormal, values at the near plane) or the raw bits of the next 4 bytes. So inputs
// mix near-plane crossings, huge and tiny coordinates and NaN freely. The mesh is given as it is, NaN
// included: the loaders drop such triangles, but a Scene built in code may hold anything, and the renderer
// must not crash, hang or write outside its image whatever it is. The camera alone is made valid the way
// the scene parser validates it (a camera the parser refuses is not a Renderer input).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>

#include <glm/geometric.hpp>

#include "phong/error.h"
#include "phong/render.h"

namespace {

constexpr std::size_t kMaxTriangles = 64;

class Bytes {
 public:
  Bytes(const std::uint8_t* d, std::size_t n) : d_(d), n_(n) {}
  bool empty() const { return at_ >= n_; }
  std::uint8_t byte() { return at_ < n_ ? d_[at_++] : 0; }
  float coordinate() {
    static const float kSpecial[] = {0.0f, -0.0f, 1.0f, -1.0f, 1e-30f, -1e-30f, 1e30f, -1e30f,
                                     std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(),
                                     std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                                     -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::denorm_min(),
                                     0.1f, -0.1f, 0.0999999f, 0.1000001f, 100.0f, -100.0f, 1e6f, 1e-6f, 4.9f, 5.0f,
                                     5.1f, 1e15f, -1e15f, 3.0e38f, 65536.0f, 16777217.0f, 0.5f, -0.5f};
    const std::uint8_t b = byte();
    if (b < 128) return (static_cast<float>(b) - 64.0f) / 16.0f;  // [-4, 4), a 1/16 grid: shared edges
    if (b < 192) return kSpecial[(b - 128) % (sizeof kSpecial / sizeof kSpecial[0])];
    std::uint32_t bits = 0;
    for (int k = 0; k < 4; ++k) bits = bits << 8 | byte();
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
  }
  glm::vec3 vec3() {
    const float x = coordinate(), y = coordinate();
    return glm::vec3(x, y, coordinate());
  }

 private:
  const std::uint8_t* d_;
  std::size_t n_, at_ = 0;
};

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  Bytes in(data, size);
  const std::uint8_t s0 = in.byte(), s1 = in.byte(), s2 = in.byte(), s3 = in.byte();

  phong::Scene scene;
  scene.materials = {phong::defaultMaterial()};
  phong::Material shiny;
  shiny.specular = glm::vec3(0.8f);
  shiny.shininess = static_cast<float>(s3 & 0x3F) * 4.0f;
  scene.materials.push_back(shiny);

  scene.render.shading = static_cast<phong::Shading>(s0 % 3);
  scene.render.lighting = static_cast<phong::LightingModel>((s0 / 3) % 3);
  scene.render.interpolation = static_cast<phong::Interpolation>((s0 / 9) % 2);
  scene.render.viewer = static_cast<phong::Viewer>((s0 / 18) % 2);
  scene.render.cull = static_cast<phong::CullMode>(s1 % 3);
  // `file` only when the mesh gets normals (below); the Renderer rightly refuses it otherwise.
  const bool withNormals = (s1 / 3) % 2;
  const phong::NormalMode modes[] = {phong::NormalMode::Auto, phong::NormalMode::Average, phong::NormalMode::Area,
                                     phong::NormalMode::Angle, phong::NormalMode::File};
  scene.render.normals = modes[(s1 / 6) % (withNormals ? 5 : 4)];
  scene.render.twoSided = (s1 / 30) % 2;

  phong::RenderOptions options;
  options.rasterizer = (s2 & 1) ? phong::Rasterizer::Tiled : phong::Rasterizer::Scanline;
  options.threads = (s2 & 2) ? 2 : 1;
  scene.image.width = 1 + in.byte() % 64;
  scene.image.height = 1 + in.byte() % 64;

  // The camera: given (and made valid like the parser would) or framed from the bounds.
  phong::CameraSettings& c = scene.camera;
  c.specified = (s2 & 4) != 0;
  c.projection = (s2 & 8) ? phong::Projection::Orthographic : phong::Projection::Perspective;
  if (c.specified) {
    c.position = in.vec3();
    c.target = in.vec3();
    c.up = in.vec3();
    const float fovy = std::fabs(in.coordinate()) * 45.0f, near = std::fabs(in.coordinate()), far = std::fabs(in.coordinate());
    if (!finite(c.position) || !finite(c.target) || !finite(c.up)) return 0;
    const glm::vec3 view = c.target - c.position;
    if (!(glm::length(view) > 0) || !(glm::length(c.up) > 0) ||
        !(glm::length(glm::cross(glm::normalize(view), glm::normalize(c.up))) > 1e-6f))
      return 0;
    if (fovy > 0 && fovy < 180) c.fovy = fovy;
    if (near > 0 && std::isfinite(near)) c.near = near;
    if (far > c.near && std::isfinite(far)) c.far = far;
    if (!(c.near < c.far)) return 0;
    c.height = std::isfinite(fovy) && fovy > 0 ? fovy : 2.0f;
  }

  phong::Light light;
  light.type = static_cast<phong::LightType>(s3 >> 6 < 3 ? s3 >> 6 : 0);
  light.position = in.vec3();
  light.direction = glm::vec3(-1, -1, -1);
  light.spotDirection = glm::vec3(0, 0, -1);
  light.spotCutoff = light.type == phong::LightType::Spot ? 45.0f : 180.0f;
  light.quadraticAttenuation = 0.01f;
  if (finite(light.position)) scene.lights.push_back(light);

  auto mesh = std::make_shared<phong::Mesh>();
  while (!in.empty() && mesh->triangleCount() < kMaxTriangles) {
    for (int k = 0; k < 3; ++k) {
      // A corner either reuses an earlier vertex (shared edges, repeated indices) or adds a new one.
      const std::uint8_t b = in.byte();
      if (!mesh->positions.empty() && b < 96) {
        mesh->indices.push_back(b % mesh->positions.size());
        continue;
      }
      mesh->indices.push_back(static_cast<std::uint32_t>(mesh->positions.size()));
      mesh->positions.push_back(in.vec3());
      if (withNormals) mesh->normals.push_back(in.vec3());  // anything: zero, NaN, not unit
    }
  }
  if (mesh->indices.empty()) return 0;
  phong::Object object;
  object.name = "fuzz";
  object.parts.push_back(phong::MeshPart{mesh, (s3 & 0x20) ? 1 : 0});
  scene.objects.push_back(object);

  try {
    phong::Renderer renderer(scene, options);
    const phong::Image& image = renderer.render();
    if (image.width != scene.image.width || image.height != scene.image.height ||
        image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3)
      std::abort();
    const phong::RenderStats& st = renderer.stats();
    if (st.pixelsShaded > st.fragments) std::abort();
  } catch (const phong::Error&) {
    // `file` normals on a mesh whose normals the Renderer cannot use: a reported error, fine.
  }
  return 0;
}
