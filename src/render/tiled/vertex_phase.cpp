// The tiled frame's vertex stage (vertex_phase.h).
#include "render/tiled/vertex_phase.h"

#include <algorithm>
#include <span>

#include "pipeline/vertex_batch.h"
#include "render/tiled/batch_lighting.h"
#include "render/tiled/lanes.h"
#include "render/triangle_setup.h"

namespace phong::render {
inline namespace PHONG_SIMD_NAMESPACE {

void FrameParts::prepare(const PreparedScene& scene) {
  const std::size_t n = scene.parts.size();
  vertices.resize(n);
  backColors.resize(n);
  screen.resize(n);
  inside.resize(n);
  fronts.clear();
  backs.clear();
  frontTotals.clear();
  backTotals.clear();
  start.assign(n + 1, 0);
  for (std::size_t p = 0; p < n; ++p) {
    const PreparedPart& part = scene.parts[p];
    const std::size_t vertexCount = part.mesh->positions.size();
    vertices[p].resize(vertexCount);
    screen[p].resize(vertexCount);
    inside[p].resize(vertexCount);
    backColors[p].resize(backColorCount(scene, part, vertexCount));
    fronts.push_back(scene.shadeContext(part, false));
    backs.push_back(scene.shadeContext(part, true));
    frontTotals.push_back(totalFor(fronts.back()));
    backTotals.push_back(totalFor(backs.back()));
    start[p + 1] = start[p] + part.mesh->triangleCount();
  }
}

std::size_t FrameParts::partOf(std::size_t t) const {
  return static_cast<std::size_t>(std::upper_bound(start.begin(), start.end(), t) - start.begin() - 1);
}

void vertexTasks(const FrameParts& parts, std::vector<VertexTask>& tasks) {
  constexpr std::size_t kBlock = 8192;
  tasks.clear();
  for (std::size_t p = 0; p < parts.vertices.size(); ++p)
    for (std::size_t b = 0; b < parts.vertices[p].size(); b += kBlock)
      tasks.push_back({p, b, std::min(b + kBlock, parts.vertices[p].size())});
}

namespace {

void lightTexturedVertices(const PreparedScene& scene, const VertexTask& t, FrameParts& parts) {
  std::vector<pipeline::ClipVertex>& v = parts.vertices[t.part];
  for (std::size_t i = t.begin; i < t.end; ++i) {
    const SeparateColors c = separateColorsAt(parts.fronts[t.part], v[i].v.pWorld, v[i].v.nWorld);
    v[i].v.color = c.primary;
    v[i].v.secondary = c.secondary;
  }
  if (!scene.settings.twoSided) return;
  std::vector<glm::vec3>& back = parts.backColors[t.part];
  const std::size_t n = v.size();
  for (std::size_t i = t.begin; i < t.end; ++i) {
    const SeparateColors c = separateColorsAt(parts.backs[t.part], v[i].v.pWorld, -v[i].v.nWorld);
    back[i] = c.primary;
    back[n + i] = c.secondary;
  }
}

}  // namespace

void runVertexTask(const PreparedScene& scene, const VertexTask& t, int width, int height, FrameParts& parts) {
  const PreparedPart& part = scene.parts[t.part];
  std::vector<pipeline::ClipVertex>& v = parts.vertices[t.part];
  // Transformed and projected 16 at a time, with the reference's arithmetic (pipeline/vertex_batch.h).
  const std::size_t count = t.end - t.begin;
  pipeline::transformAndProject(pipeline::makeVertexTransform(part.worldFromObject, scene.camera.clipFromWorld),
                                std::span(part.mesh->positions).subspan(t.begin, count),
                                std::span(part.normalsObject).subspan(t.begin, count), width, height,
                                pipeline::guardBandFor(width, height), std::span(v).subspan(t.begin, count),
                                std::span(parts.screen[t.part]).subspan(t.begin, count),
                                std::span(parts.inside[t.part]).subspan(t.begin, count));
  if (part.textured()) {
    for (std::size_t i = t.begin; i < t.end; ++i) v[i].v.uv = part.mesh->uvs[i];
    // Gouraud's primary and secondary colours, one vertex at a time (the reference's processVertices).
    if (part.shading == Shading::Gouraud) lightTexturedVertices(scene, t, parts);
    return;
  }
  if (part.shading != Shading::Gouraud) return;
  // The model at every vertex, kMaxPointBatches·kLanes vertices at a time (front, and back for two-sided
  // lighting), as the reference's processVertices (render/triangle_setup.h) computes it one vertex at a time.
  constexpr int kBlock = kMaxBatchedPoints;
  glm::vec3 P[kBlock], N[kBlock], color[kBlock];
  for (std::size_t i = t.begin; i < t.end; i += kBlock) {
    const int n = static_cast<int>(std::min<std::size_t>(kBlock, t.end - i));
    const int batches = (n + kLanes - 1) / kLanes;
    for (int l = 0; l < batches * kLanes; ++l) {
      P[l] = v[i + std::min(l, n - 1)].v.pWorld;
      N[l] = v[i + std::min(l, n - 1)].v.nWorld;
    }
    shadeBatches(parts.fronts[t.part], parts.frontTotals[t.part], batches, P, N, 1.0f, color);
    for (int l = 0; l < n; ++l) v[i + l].v.color = color[l];
    if (scene.settings.twoSided) {
      shadeBatches(parts.backs[t.part], parts.backTotals[t.part], batches, P, N, -1.0f, color);
      for (int l = 0; l < n; ++l) parts.backColors[t.part][i + l] = color[l];
    }
  }
}

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
