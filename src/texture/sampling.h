// Sampling a material's maps at a point: wrap, filter and level of detail as OpenGL defines them
// (OpenGL 4.6 sections 8.14 "Texture minification" and 8.15 "Texture magnification").
//
// The reference: scalar, one compiled copy (not inline) that the scanline renderer, explain and the AOVs
// call, and that the tiled renderer calls lane by lane, so that given the same (u, v) and derivatives every
// renderer reads the same texels with the same weights.
//
// Level of detail. OpenGL's scale factor is ρ = max(√((∂u/∂x·w)² + (∂v/∂x·h)²), √((∂u/∂y·w)² + (∂v/∂y·h)²))
// and λ = log2 ρ (equation 8.7 with the exact norm the spec allows), where implementations take the
// derivatives by finite differences over a 2×2 pixel quad (Mesa's llvmpipe included). phong shades pixel by
// pixel, not in quads, and takes them analytically at the pixel centre from the triangle's planes of u/w,
// v/w and 1/w (Heckbert and Moreton 1991): ∂u/∂x = (∂(u/w)/∂x − u·∂(1/w)/∂x) / (1/w). Within a quad the two
// differ by the change of the derivatives over one pixel — nothing on an affine mapping, a fraction of a
// level under strong perspective (docs/lighting.md, "Level of detail", has the measured difference on a
// receding checkerboard).
#pragma once

#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "phong/scene.h"
#include "phong/texture.h"

namespace phong::texture {

// One map ready to sample: its mip chain in the scene's colour space. Absent when levels is null.
struct Sampler {
  const std::vector<MipLevel>* levels = nullptr;
  TextureWrap wrap = TextureWrap::Repeat;
  TextureFilter filter = TextureFilter::Trilinear;
  ColorSpace space = ColorSpace::Linear;
  explicit operator bool() const { return levels != nullptr; }
};

// A material's four maps. ka is the ambient map, or the diffuse map when the material has none (exporters
// write Ka beside map_Kd alone, meaning the same colour).
struct MaterialMaps {
  Sampler kd, ka, ks, ke;
  bool any() const { return kd || ka || ks || ke; }
};

// The maps of `material` (whose TextureMaps are loaded) under `space`.
MaterialMaps prepareMaps(const Material& material, ColorSpace space);

// What keeps `material`'s maps from being drawn on `mesh` ("" when nothing): texture coordinates missing,
// or a map whose image is not loaded. checkScene and the renderer's preparation both ask here.
std::string mapsProblem(const Material& material, const Mesh& mesh, const std::string& meshName);

// The derivatives of (u, v) with respect to the pixel's x and y.
struct UvDerivatives {
  glm::vec2 dx{0.0f}, dy{0.0f};
};

// The texels' factors at a point: 1 where a map is absent.
struct Texels {
  glm::vec3 kd{1.0f}, ka{1.0f}, ks{1.0f}, ke{1.0f};
};

// λ for a texture whose level 0 is `base` (OpenGL's log2 ρ; −inf where the derivatives vanish).
float levelOfDetail(const MipLevel& base, const UvDerivatives& d);

// What a sample read, for explaining it: the level(s), texel indices and weights.
struct SampleTrace {
  float lod = 0.0f;
  int levels = 0;             // 1 or 2 levels read
  int level[2] = {0, 0};
  float levelWeight = 0.0f;   // the weight of level[1] (trilinear)
  int x[2][2] = {}, y[2][2] = {};  // per level: texel columns x0, x1 and rows y0, y1 (wrapped)
  float alpha[2] = {}, beta[2] = {};  // per level: the bilinear weights of x1 and y1 (0 for nearest)
};

// The filtered RGB of map `s` at (u, v) (each channel 0..1, linear light under srgb).
glm::vec3 sample(const Sampler& s, glm::vec2 uv, const UvDerivatives& d, SampleTrace* trace = nullptr);

Texels sampleMaps(const MaterialMaps& maps, glm::vec2 uv, const UvDerivatives& d);

// The derivatives of (u, v) at pixel centre (x, y) from three screen vertices (pixel positions, 1/w — or
// 1 under screen interpolation — and uv), exactly: the planes of u/w, v/w and 1/w in double. Degenerate
// triangles give zero derivatives.
struct UvPlanes {
  double x0 = 0, y0 = 0;           // where the planes' values are taken (vertex 0)
  double U[3] = {}, V[3] = {}, W[3] = {1, 0, 0};  // value at (x0, y0), d/dx, d/dy
};
UvPlanes uvPlanes(const glm::vec2 (&xy)[3], const float (&invW)[3], const glm::vec2 (&uv)[3]);
UvDerivatives derivativesAt(const UvPlanes& p, float x, float y);

}  // namespace phong::texture
