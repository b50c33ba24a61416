// The tiled frame's first stage: every part's vertices transformed and projected, in parallel blocks
// (pipeline/vertex_batch.h: the reference's arithmetic, 16 vertices at a time), and for Gouraud the model
// at every vertex, kLanes at a time (batch_lighting.h). What the later stages read of the parts lives here.
#pragma once

#include "core/fast_path.h"

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "pipeline/vertex_stage.h"
#include "pipeline/viewport.h"
#include "render/prepared_scene.h"
#include "render/shading.h"
#include "render/tiled/light_loops.h"

namespace phong::render {
inline namespace PHONG_SIMD_NAMESPACE {  // one copy per SIMD target

// Per part of the prepared scene, kept across frames.
struct FrameParts {
  std::vector<std::vector<pipeline::ClipVertex>> vertices;
  std::vector<std::vector<glm::vec3>> backColors;  // two-sided Gouraud: the back material's vertex colours
  std::vector<std::vector<pipeline::ScreenPosition>> screen;  // each vertex projected, where inside the view volume
  std::vector<std::vector<std::uint8_t>> inside;
  std::vector<ShadeContext> fronts, backs;
  std::vector<TotalFn> frontTotals, backTotals;  // their contexts' light loops (totalFor)
  // The frame's triangles are the parts' in order: triangle t is part p's triangle t − start[p], for
  // start[p] <= t < start[p + 1].
  std::vector<std::size_t> start;

  // Sizes every buffer for `scene` and prepares the shading contexts.
  void prepare(const PreparedScene& scene);
  std::size_t partOf(std::size_t t) const;
  std::size_t triangles() const { return start.back(); }
};

// A block of a part's vertices: the vertex stage's unit of work.
struct VertexTask {
  std::size_t part, begin, end;
};
void vertexTasks(const FrameParts& parts, std::vector<VertexTask>& tasks);
void runVertexTask(const PreparedScene& scene, const VertexTask& task, int width, int height, FrameParts& parts);

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
