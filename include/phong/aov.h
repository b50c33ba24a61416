// phong/aov.h — per-term images ("arbitrary output variables"): each term of the equation on its own.
//
// renderAovs draws the scene with the reference renderer and keeps, per pixel of the visible surface, the
// equation's terms before clamping and the geometry's identity. The colour terms add up to the beauty
// image before clamping: emission + ambient + diffuse + specular = the unclamped I of every Phong- and
// flat-shaded pixel (Gouraud interpolates clamped vertex colours, so there it holds where no vertex
// colour was clamped; with texture maps, Gouraud and flat clamp the primary and secondary colours, so
// there it holds where neither was clamped). With maps each term is its texel times the untextured term. docs/aov.md documents every image and its file forms.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "phong/image.h"
#include "phong/render.h"  // kNoId
#include "phong/scene.h"

namespace phong {

enum class Aov {
  Ambient,     // Ga·Ma + Σ att·spot·La·Ma
  Diffuse,     // Σ att·spot·Ld·Md·max(N·L, 0)
  Specular,    // Σ att·spot·Ls·Ms·(R·E)^Msh
  Emission,    // Me
  Normal,      // the unit world normal lit with, N mapped to RGB as (N + 1)/2
  Depth,       // window z (the depth buffer's value, 1 = far / background)
  ObjectId,    // index in Scene::objects
  TriangleId,  // triangle index within its object
  Coverage,    // how many fragments were rasterized at the pixel (1 inside a closed, convex, culled mesh)
  Albedo,      // the diffuse colour at the point: Md·kd (Md where the material has no diffuse map)
  Uv,          // the mesh's texture coordinates at the point, as (u, v, 0) (maps or not); 0 on meshes without them
};

inline constexpr Aov kAllAovs[] = {Aov::Ambient,    Aov::Diffuse,  Aov::Specular, Aov::Emission,
                                   Aov::Normal,     Aov::Depth,    Aov::ObjectId, Aov::TriangleId,
                                   Aov::Coverage,   Aov::Albedo,   Aov::Uv};

// "ambient", "diffuse", ... "object-id", "triangle-id", "coverage"; nullopt for an unknown name.
std::optional<Aov> aovFromName(const std::string& name);
const char* aovName(Aov aov);
std::string aovNameList();  // "ambient, diffuse, ..., coverage", for messages

// "" when `path` names a file form `aov` can be written as (below; the extension in any case), else
// what is wrong, for a message. writeAov refuses exactly these; a client checks before rendering.
std::string aovFormProblem(Aov aov, const std::string& path);

struct AovBuffers {
  int width = 0, height = 0;
  // Row-major, row 0 = top; one element per pixel. Background pixels: zero colours, zero normal, depth 1,
  // ids kNoId, coverage 0.
  std::vector<glm::vec3> ambient, diffuse, specular, emission, normal, albedo, uv;
  std::vector<float> depth;
  // The distance along the camera's viewing axis of the visible point (world units, viewDepth in
  // phong/render.h): depth as a camera's depth image gives it; +infinity for background.
  std::vector<float> viewDepth;
  std::vector<std::uint32_t> objectId, triangleId, coverage;
  std::vector<std::uint8_t> covered;  // 1 where a surface is visible
};

// Draws `scene` (its settings as given) and fills every buffer.
AovBuffers renderAovs(const Scene& scene);

// The same for the AOVs `wanted` only: when they are all the visible surface's geometry (normal, depth,
// object-id, triangle-id), only the geometric buffers (normal, depth, viewDepth, objectId, triangleId,
// covered) are filled, with the same values, by the reference frame's GeometryOutputs (phong/render.h) —
// without evaluating the terms, about three times faster; otherwise every buffer, as renderAovs(scene).
// Only the buffers of the AOVs wanted are to be read.
AovBuffers renderAovs(const Scene& scene, std::span<const Aov> wanted);

// Whether `aov` is the visible surface's geometry (normal, depth, object-id, triangle-id): what a frame
// writes beside its colours (GeometryOutputs, phong/render.h).
bool isGeometricAov(Aov aov);

// Draws `renderer`'s next frame with the geometric buffers of `out` (normal, depth, viewDepth, objectId,
// triangleId, covered; sized width × height, the scene's image size) written beside its colours, and returns
// its image: the AOVs of the image itself, whichever rasterizer `renderer` has. The other buffers of `out`
// are left as they are (a client that also wants the terms fills them first with renderAovs: only the
// reference evaluates them). Throws as Renderer::render.
const Image& renderGeometryAovs(Renderer& renderer, int width, int height, AovBuffers& out);

// The image of `renderer`'s next frame (of `scene`, the scene it was given) and the AOVs `wanted` of it: the
// geometric ones written beside its colours (renderGeometryAovs), the others — only the reference evaluates
// the terms, coverage, albedo and uv — by renderAovs(scene) first; `covered` is then the frame's, so every
// AOV's picture is masked by the image's own coverage. What `phong render --aov` writes.
const Image& renderImageAndAovs(Renderer& renderer, const Scene& scene, std::span<const Aov> wanted, AovBuffers& out);

// The 8-bit picture of one AOV: colours clamped and quantised as the beauty image; normal (N+1)/2; depth
// normalised over the visible pixels (nearest white, farthest dark grey, background black); ids and
// coverage colour-coded (background black); uv as (u, v, 0) with each coordinate's fraction (a repeated
// texture shows its tiles).
Image aovImage(const AovBuffers& buffers, Aov aov);

// Writes one AOV, atomically, in the form the file name asks for (its extension, in any case):
//   .png  the 8-bit picture (aovImage);
//   .pfm  exact floats (Portable Float Map, 3 channels; depth: 1 channel; ids and coverage as floats, exact
//         below 2^24);
//   .u32  raw: a 16-byte header "PHONGU32" + width + height (uint32 little-endian), then one little-endian
//         uint32 per pixel, rows top to bottom (ids: kNoId for background) — for ids and coverage only.
// Throws phong::Error(ErrorCode::Output) naming `path` for an unknown extension or a write failure.
void writeAov(const std::string& path, const AovBuffers& buffers, Aov aov);

}  // namespace phong
