// phong/render.h — turning a Scene into an Image.
//
// A Renderer prepares a scene once (vertex normals per object's normal mode, materials, lights, camera)
// and then renders frames into an image it owns, reusing every buffer: rendering a frame allocates nothing
// once the first frame has sized the buffers.
//
// The pipeline (docs/architecture.md): vertex stage (src/pipeline/vertex_stage) → per-triangle setup
// (src/render/triangle_setup.h: facing and culling, the flat colour, homogeneous clipping, the viewport
// transform) → rasterization and shading by one of two rasterizers, which cover exactly the same pixels
// (RenderOptions::rasterizer):
//   tiled     the default: triangles binned into 64×64 tiles on all cores, coverage by edge functions
//             (src/raster/tiled), each visible pixel shaded once with SIMD (src/render/tiled/);
//   scanline  the reference, single-threaded: the text's edge walk (src/raster/scanline), each pixel shaded
//             as it passes the depth test (src/render/scanline_frame.h)
// → the RGB8 image. Both evaluate the model with src/lighting/lighting.h.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "phong/image.h"
#include "phong/scene.h"
#include "phong/simd.h"

namespace phong {

// The camera as matrices, after defaults and framing are resolved.
struct CameraMatrices {
  glm::mat4 viewFromWorld{1.0f};
  glm::mat4 clipFromView{1.0f};
  glm::mat4 clipFromWorld{1.0f};
  glm::vec3 eyeWorld{0.0f};       // the camera position
  glm::vec3 backwardWorld{0.0f};  // unit, from the target toward the eye: E for `viewer: infinite`
  float near = 0.1f, far = 100.0f;
};

// The world-space bounding box of every object's every vertex (min > max when the scene is empty).
struct Bounds {
  glm::vec3 min{1e30f}, max{-1e30f};
  bool empty() const { return min.x > max.x; }
};
Bounds sceneBounds(const Scene& scene);

// The camera of `scene` for an image of the scene's size: the scene's own camera when specified, else one
// that frames the bounding box from +Z (framingCamera, fovy 45).
CameraMatrices resolveCamera(const Scene& scene);

// A camera that frames the box `b`: aimed at its centre from the unit `direction` (from the centre toward
// the eye), +Y up, perspective with `fovy` degrees for an image of `aspect` (width / height), at
// `distance` from the centre or else where the whole bounding sphere is in view with a small margin; near
// and far enclose the sphere. What the default framing and `phong batch`'s orbits use.
CameraSettings framingCamera(const Bounds& b, const glm::vec3& direction, float fovy, float aspect,
                             std::optional<float> distance = std::nullopt);

// The OpenGL projection (clip from view) of a pinhole camera K (phong/scene.h) for a width × height image:
// a point K projects to (u, v) lands on raster (u + 0.5, v + 0.5). Depth as gluPerspective's.
glm::mat4 clipFromViewOfIntrinsics(const CameraIntrinsics& K, int width, int height, float near, float far);

// viewFromWorld of a camera pose given as worldFromCamera in `convention`'s axes.
glm::mat4 viewFromWorldOfPose(const glm::mat4& worldFromCamera, CameraConvention convention);

// The distance of `pWorld` from the eye along the viewing axis (positive in front of the camera), in
// world units: what a depth image in metres holds.
double viewDepth(const CameraMatrices& camera, const glm::vec3& pWorld);

// The scene's lights, or one white point light at the eye when it has none.
std::vector<Light> resolveLights(const Scene& scene, const CameraMatrices& camera);

// The object-space vertex normals a mesh is drawn with under `mode`: the file's (`file`; `auto` when it has
// them) or generated (`average`, `area`, `angle`; `auto` when it has none). Returns an empty vector when
// `file` is asked of a mesh without normals (the Renderer reports that as an error).
std::vector<glm::vec3> resolveVertexNormals(const Mesh& mesh, NormalMode mode);

// What only the tiled renderer measures.
struct TiledStats {
  std::uint64_t tilesOneTriangle = 0;  // tiles shown by one triangle, shaded without rasterizing
  // Wall time of the frame's phases, in milliseconds (vertex stage, setup and binning, tiles), and the time
  // the tiles' shading loops took (after their rasterization) and their geometry passes (GeometryOutputs),
  // each summed over the threads.
  double msVertex = 0, msSetup = 0, msTiles = 0, msShadingAllThreads = 0, msGeometryAllThreads = 0;
};

enum class Rasterizer {
  Scanline,  // the reference: the source text's scanline algorithm, single-threaded (src/raster/scanline)
  Tiled,     // the fast one: binned 64×64 tiles, SIMD, all cores; the same coverage (src/raster/tiled)
};

struct RenderStats {
  std::uint64_t trianglesIn = 0;        // triangles submitted (all objects, all parts)
  std::uint64_t trianglesCulled = 0;    // removed by back/front-face culling
  std::uint64_t trianglesClippedAway = 0;  // entirely outside the view volume
  std::uint64_t trianglesClipped = 0;   // partly outside: cut by a clip plane
  std::uint64_t trianglesDegenerate = 0;  // zero area after snapping to the sub-pixel grid
  std::uint64_t trianglesRasterized = 0;  // triangles handed to the rasterizer (after clipping)
  std::uint64_t fragments = 0;          // pixels covered (before the depth test)
  std::uint64_t pixelsShaded = 0;       // scanline: fragments that passed the depth test and were shaded;
                                        // tiled (deferred): visible pixels, each shaded once
  SimdTarget simd = SimdTarget::Scalar;  // the instruction set the frame was drawn with (scanline: scalar)
  Rasterizer rasterizer = Rasterizer::Scanline;  // which rasterizer drew the frame
  TiledStats tiled;                      // the tiled renderer's own; zero for the scanline one
};

struct RenderOptions {
  Rasterizer rasterizer = Rasterizer::Tiled;
  int threads = 0;  // tiled: worker threads including the caller; 0 = one per core
  // Tiled: the SIMD target (phong/simd.h); empty = defaultSimdTarget() (PHONG_SIMD, else the best). The
  // Renderer throws phong::Error (Usage) for one this build or processor lacks.
  std::optional<SimdTarget> simd;
};

// Background in the id images and buffers (GeometryOutputs, phong/aov.h's AovBuffers).
inline constexpr std::uint32_t kNoId = 0xFFFFFFFFu;

// Per-pixel geometry of the visible surface, written by a frame beside its colours (Renderer::render and
// renderInto): one element per pixel, width × height, row major, row 0 the top row. An empty span is not
// wanted, and costs nothing; a frame with every span empty is the colour frame alone.
//
// The values are renderAovs' (phong/aov.h), bit for bit: the surface of the triangle nearest at the pixel
// centre, its position and normal interpolated there exactly as the reference's scanline walk interpolates
// them, by the one function renderAovs calls (src/render/surface_geometry.h). The tiled renderer takes the
// triangle from its own visibility buffer — the same triangle wherever its depth test decides as the
// reference's does, which it does unless two surfaces are within float rounding of each other at the pixel
// (tests/conformance/expected-differences.md §10) — and then the triangle of its own colour image.
//
// Multisampling does not apply (as to renderAovs): with render.samples > 1 the colours are the resolve of the
// samples, and the geometry is still the one-sample frame's, the triangle nearest at the pixel centre. So the
// geometry of a scene does not depend on its anti-aliasing, and an edge pixel's id is never a blend.
struct GeometryOutputs {
  std::span<float> viewDepth;          // as AovBuffers::viewDepth: distance along the viewing axis, +inf background
  std::span<std::uint32_t> objectId;   // as AovBuffers::objectId: the index in Scene::objects, kNoId background
  std::span<std::uint32_t> triangleId;  // as AovBuffers::triangleId: the triangle within its object, kNoId background
  std::span<glm::vec3> normal;         // as AovBuffers::normal: the unit world normal lit with, 0 background
  std::span<float> windowDepth;        // as AovBuffers::depth: window z (0 near, 1 far), 1 background

  bool empty() const {
    return viewDepth.empty() && objectId.empty() && triangleId.empty() && normal.empty() && windowDepth.empty();
  }
};

class Renderer {
 public:
  // Prepares `scene`, which must outlive the Renderer only for the duration of this call: all it needs is
  // copied. Throws phong::Error for an object whose normal mode cannot be honoured (`file` on a mesh
  // without normals). A tiled Renderer starts its worker threads here; they live as long as it does.
  explicit Renderer(const Scene& scene, const RenderOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Prepares another scene (or the same one edited) for the next frames, keeping the worker threads and
  // the buffers: what an interactive client calls after each edit. Throws as the constructor does; the
  // Renderer then keeps its previous scene.
  void setScene(const Scene& scene);

  // Moves the camera of the prepared scene (the scene's `camera` key, as CameraSettings; unspecified =
  // framing the scene's bounding box) and prepares nothing else: normals, materials and meshes are kept,
  // so a camera move costs nothing per vertex. The headlight of a scene without lights moves with the eye.
  void setCamera(const CameraSettings& camera);

  // Prepares `scene` only as far as it differs from the scene prepared (Scene's ==, meshes by identity):
  // nothing when they are equal, the camera alone (as setCamera) when only the camera differs, else all of
  // it (as setScene, after checkScene: a scene built in code may hold any value). What a client that edits
  // one scene between frames calls before each frame (the Python module does). Throws phong::Error; the
  // Renderer then keeps its previous scene.
  void update(const Scene& scene);

  // Renders one frame. The returned image stays valid until the next call or the Renderer's end.
  const Image& render();

  // Renders one frame into the caller's pixels: `rgb` holds height rows of width RGB8 pixels (the scene's
  // image size), row 0 the top one, rows `rowBytes` apart (0: packed, 3·width). Nothing is copied. Throws
  // phong::Error (Usage) if `rgb` is too small for that or rowBytes < 3·width; `rgb` is then untouched.
  void renderInto(std::span<std::uint8_t> rgb, std::size_t rowBytes = 0);

  // The same, writing the geometry of the frame's visible surface beside its colours (GeometryOutputs). Throws
  // phong::Error (Usage) as above, and if a span of `geometry` is neither empty nor of width × height elements;
  // then nothing (colours or geometry) is written.
  void renderInto(std::span<std::uint8_t> rgb, std::size_t rowBytes, const GeometryOutputs& geometry);
  const Image& render(const GeometryOutputs& geometry);

  const RenderStats& stats() const;  // of the last frame
  const CameraMatrices& camera() const;
  std::size_t triangleCount() const;  // triangles submitted per frame

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One call: prepare and render.
Image renderScene(const Scene& scene, RenderStats* stats = nullptr, const RenderOptions& options = {});

}  // namespace phong
