// The vertex stage and the viewport transform of the tiled renderer: 16 vertices at a time (AVX-512; 8 on
// AVX2).
//
// For each vertex: transformVertex (vertex_stage.h), insideClipVolume (clip.h) and, where inside, project
// (viewport.h) — the scalar reference, which the scanline renderer, explain and the AOVs run. This is the
// same arithmetic on AVX-512 registers, operation for operation (fused multiply-adds where the reference
// spells them out, the same divisions and square roots, the projection in double), so its results are the
// same bits; tests/kernels/test_vertex_batch.cpp (VertexBatch.*) holds that over random and extreme inputs.
// AVX2 does the same on 8 lanes; without either (and for the last vertices of a range) it runs the
// reference itself.
#pragma once

#include <cstdint>
#include <span>

#include "pipeline/vertex_stage.h"
#include "pipeline/viewport.h"

#include "core/fast_path.h"

namespace phong::pipeline {
inline namespace PHONG_SIMD_NAMESPACE {  // one copy per SIMD target

// Vertices i of [0, positions.size()): out[i] = transformVertex(t, positions[i], normals[i]);
// inside[i] = insideClipVolume(out[i].pClip, guardBand); screen[i] = project(out[i].pClip, width, height)
// where inside, else kNotProjected. All spans have positions.size() elements.
void transformAndProject(const VertexTransform& t, std::span<const glm::vec3> positions,
                         std::span<const glm::vec3> normals, int width, int height, float guardBand,
                         std::span<ClipVertex> out, std::span<ScreenPosition> screen,
                         std::span<std::uint8_t> inside);

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::pipeline
