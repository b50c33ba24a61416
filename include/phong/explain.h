// phong/explain.h — why a pixel has its colour: every quantity of its computation, in the text's symbols.
//
// explainPixel re-runs the reference renderer (the scanline algorithm, src/raster/scanline) and captures,
// at one pixel, the fragment that is finally visible there: its triangle, the edge values at the row
// (N_A-B, N_A-C), the span position, N_X, and every term of the reflection model for every light, computed
// by the very functions that rendered the pixel (src/lighting/lighting.h, src/render/shading.h). So `rgb8`
// is exactly the byte triple `phong render --rasterizer scanline` writes at that pixel; the fast renderer
// (the default, `--rasterizer tiled`) writes the same bytes or differs by at most one unit
// (tests/unit/test_tiled.cpp); `rgb8Tiled` reports what it writes.
// With multisampling (render.samples > 1) the pixel is the resolve of its samples: the explanation lists
// each sample (where it is, which triangle covers it, its depth and bytes) and the resolve, and explains in
// full every triangle shaded at the pixel centre that holds a sample — the one holding the most in the
// fields below, the others in `surfaces`. `rgb8` is then the resolved pixel, as rendered.
// JSON field names are stable and documented in docs/explain.md.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/ext/vector_int2.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "phong/scene.h"

namespace phong {

// One of the lighting model's own quantities at a shading point (LightingModelInfo::quantities: D, F and G
// for Cook–Torrance), with its value there.
struct ModelQuantityExplanation {
  std::string name;     // "D"
  std::string formula;  // "α²/(π·((N·H)²·(α²−1) + 1)²)"
  float value = 0;
};

// A material parameter the lighting model reads (LightingModelInfo::parameters), as it was rendered with:
// the material's value, or the parameter's default where the material does not set it.
struct ModelParameterExplanation {
  std::string name;  // "roughness"
  float value = 0;
  bool isDefault = true;  // the material does not set it
};

// One light's contribution at a shading point (lighting::LightTerms, plus the light's parameters).
struct LightExplanation {
  int index = 0;  // into the lights the scene was rendered with (the scene's, or the default headlight)
  LightType type = LightType::Point;
  glm::vec3 La{0.0f}, Ld{0.0f}, Ls{0.0f};
  float kc = 1, kl = 0, kq = 0;
  glm::vec3 L{0.0f};         // world, unit, toward the light
  float LV = 0;              // |LV|: distance light–point (0 for directional)
  float att = 1;             // 1/(kc + kl·|LV| + kq·|LV|²)
  float spot = 1;            // spotlight factor
  float NdotL = 0;           // N·L before clamping ...
  float NdotLClamped = 0;    // ... and max(N·L, 0)
  glm::vec3 R{0.0f};         // phong: R = 2N(N·L) − L; blinn-phong: H = normalize(L + E); lambert: 0
  float RdotE = 0;           // phong: R·E; blinn-phong: N·H (before clamping) ...
  float RdotEClamped = 0;    // ... and max(·, 0)
  float specularFactor = 0;  // the model's specular weight (LightingModelInfo::specular): phong
                             // max(R·E,0)^Msh, 0 where N·L <= 0 (the clamping rule of OpenGL)
  float diffuseFactor = 0;   // the model's diffuse weight (LightingModelInfo::diffuse): max(N·L,0) for
                             // phong, blinn-phong and lambert
  std::vector<ModelQuantityExplanation> quantities;  // the model's own, in LightingModelInfo's order
  glm::vec3 ambient{0.0f};   // att·spot·La·Ma
  glm::vec3 diffuse{0.0f};   // att·spot·Ld·Md·diffuseFactor
  glm::vec3 specular{0.0f};  // att·spot·Ls·Ms·specularFactor
};

// One evaluation of the reflection model: at the pixel (phong), at a vertex (gouraud), at the centroid
// (flat).
struct ShadingPointExplanation {
  std::int64_t meshVertex = -1;  // gouraud: the mesh vertex evaluated; −1 for a pixel or a centroid
  glm::vec3 P{0.0f};  // world position
  glm::vec3 N{0.0f};  // world, unit normal used (negated for back faces under two-sided lighting)
  glm::vec3 E{0.0f};  // world, unit, toward the eye (or the view axis for `viewer: infinite`)
  glm::vec3 Ma{0.0f}, Md{0.0f}, Ms{0.0f}, Me{0.0f};
  float Msh = 0;
  std::vector<ModelParameterExplanation> parameters;  // the lighting model's (none for phong)
  glm::vec3 Ga{0.0f};
  std::vector<LightExplanation> lights;
  glm::vec3 emission{0.0f};       // Me
  glm::vec3 globalAmbient{0.0f};  // Ga·Ma
  glm::vec3 ambient{0.0f};        // Σ att·spot·La·Ma
  glm::vec3 diffuse{0.0f};        // Σ diffuse
  glm::vec3 specular{0.0f};       // Σ specular
  glm::vec3 sum{0.0f};            // Me + Ga·Ma + Σ (...), before clamping
  glm::vec3 clamped{0.0f};        // each channel clamped to [0, 1]
};

// A vertex of the rasterized triangle, named as the scanline algorithm names them: A is the top one.
struct VertexExplanation {
  char name = 'A';
  std::int64_t meshIndex = -1;  // the mesh vertex, or −1 for a vertex made by clipping
  glm::vec3 P{0.0f};            // world
  glm::vec3 N{0.0f};            // world vertex normal (N_A, N_B, N_C)
  glm::vec3 color{0.0f};        // gouraud: the vertex colour (clamped)
  float X = 0, Y = 0;           // raster position in pixels (after snapping to 1/256)
  float z = 0;                  // window depth
  float invW = 1;               // 1/w_clip
};

// The attributes along one edge at the pixel's row (the text's N_A-B, N_A-C).
struct EdgeExplanation {
  std::string name;     // "A-B", "A-C" or "B-C"
  double x = 0;         // pixels: where the edge crosses the row's centre
  glm::vec3 P{0.0f};    // world position on the edge at that row
  glm::vec3 N{0.0f};    // the interpolated normal there (not renormalised)
  glm::vec3 color{0.0f};
  float weight = 1;     // perspective: 1/w on the edge (the attributes are interpolated as v/w); screen: 1
};

// One map's lookup at the pixel (docs/lighting.md, "Textures"): where it reads and with which weights.
struct TexelExplanation {
  std::string map;     // "diffuseMap", "ambientMap", "specularMap" or "emissionMap"
  std::string image;   // the image it reads (a file path, or a name for an image made in code)
  int width = 0, height = 0;  // level 0
  TextureFilter filter = TextureFilter::Trilinear;
  TextureWrap wrap = TextureWrap::Repeat;
  float lod = 0;       // λ = log2 ρ (trilinear)
  int levels = 1;      // the mip levels read: 1, or 2 blended
  std::array<int, 2> level{};
  float levelWeight = 0;  // the weight of level[1]
  // Per level read: the texel columns x0, x1 and rows y0, y1 (wrapped), the bilinear weights of x1 and y1
  // (0 for nearest), and the four texels τ00, τ10, τ01, τ11 (linear light under srgb).
  struct Footprint {
    int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    float alpha = 0, beta = 0;
    std::array<glm::vec3, 4> texels{};
  };
  std::array<Footprint, 2> footprint{};
  glm::vec3 value{1.0f};  // the filtered texel: the map's factor at the pixel
};

// Multisampling: one of the pixel's samples (raster/sample_pattern.h's positions).
struct SampleExplanation {
  int index = 0;
  glm::ivec2 offset{0};           // from the pixel centre, in 1/16 pixel, raster space (y down)
  bool background = true;         // no triangle covers it (or none passed its depth test): the background
  int surface = -1;               // the explained surface whose bytes it holds: 0 the pixel's own fields,
                                  // i > 0 surfaces[i − 1]; −1 for the background
  int object = -1;                // that surface's object, part and triangle (as PixelExplanation's)
  std::string objectName;
  int part = 0;
  std::uint32_t triangle = 0;
  float depth = 1;                // the sample's depth buffer value: the triangle's z at the sample (1: background)
  std::array<std::uint8_t, 3> rgb8{};  // its colour bytes
};

// Multisampling: how the samples' bytes make the pixel's (render/resolve.h's rule).
struct ResolveExplanation {
  ColorSpace colorSpace = ColorSpace::Linear;
  // Per channel: linear, the mean of the samples' bytes (0–255), rounded half up; srgb, the mean of the
  // bytes decoded to linear light (0–1), encoded again.
  glm::vec3 mean{0.0f};
  std::array<std::uint8_t, 3> rgb8{};  // the resolved bytes: the pixel
};

struct PixelExplanation {
  int x = 0, y = 0;  // the pixel (row 0 = top)
  bool background = true;          // multisampling: no sample is covered
  glm::vec3 backgroundColor{0.0f};

  // The surface seen there.
  int object = -1;                 // index in Scene::objects
  std::string objectName;
  int part = 0;                    // mesh part of the object
  std::uint32_t triangle = 0;      // triangle index in the object (parts counted in order)
  bool clipped = false;            // the triangle was cut by a clip plane; A, B, C are its piece's vertices
  bool backFace = false;           // two-sided lighting lit it from behind with the back material
  Shading shading = Shading::Phong;
  LightingModel lighting = LightingModel::Phong;
  Interpolation interpolation = Interpolation::Perspective;
  Viewer viewer = Viewer::Local;
  bool normalize = true;           // render.normalize: N_X renormalised
  std::array<VertexExplanation, 3> vertices;  // A, B, C
  float depth = 1;                 // window z of the fragment (the depth buffer's value); multisampling:
                                   // the triangle's z at the pixel centre (the samples' are in `samples`)

  // The scanline walk at this pixel.
  EdgeExplanation left, right;     // the span's two edges at row y
  double spanT = 0;                // (x + 0.5 − left.x) / (right.x − left.x), clamped to [0, 1] (not
                                   // clamped where the centre is outside the triangle: multisampling)
  bool centreInside = true;        // the pixel centre is inside the triangle; false only with multisampling,
                                   // which shades a triangle at the centre of every pixel it covers a sample
                                   // of: the edges and the span are then extended to the centre (the
                                   // attributes extrapolated, as OpenGL does)
  float weight = 1;                // perspective: 1/w at the pixel; screen: 1
  glm::vec3 NX{0.0f};              // N_X interpolated across the span, before normalisation
  float NXlength = 0;
  glm::vec3 NXunit{0.0f};          // N_X / |N_X| (what phong shading lights with, before the back-face sign)

  // gouraud: the model at the triangle's three mesh vertices — in the order A, B, C unless the triangle was
  // clipped (then in the triangle's own order; see meshVertex) — and the pixel's barycentric weights of
  // A, B, C (perspective-corrected when `perspective`).
  std::array<ShadingPointExplanation, 3> vertexShading;
  glm::vec3 barycentric{0.0f};

  // flat: the centroid and the face normal the model is evaluated with.
  glm::vec3 centroid{0.0f};
  glm::vec3 faceNormal{0.0f};

  // phong: the pixel; flat: the centroid; gouraud: unused (see vertexShading).
  ShadingPointExplanation point;

  // Texture maps: the coordinates and their derivatives at the pixel, each map's lookup, and the factors
  // (1 for a map the material lacks; ka = kd without an ambient map). Phong shading's terms in `point`
  // are then each multiplied by its factor; gouraud and flat shading interpolate the primary and secondary
  // colours (the model's terms at the vertices or the centroid are without the maps) and write
  // clamp(Me·ke + kd·P + ks·S).
  bool textured = false;
  glm::vec2 uv{0.0f}, uvdx{0.0f}, uvdy{0.0f};  // (u, v), ∂(u, v)/∂x, ∂(u, v)/∂y
  std::vector<TexelExplanation> texels;
  glm::vec3 kd{1.0f}, ka{1.0f}, ks{1.0f}, ke{1.0f};
  glm::vec3 primary{0.0f}, secondary{0.0f};  // textured gouraud and flat: P and S at the pixel

  glm::vec3 color{0.0f};                   // the clamped colour written
  std::array<std::uint8_t, 3> rgb8{};      // round(255·color): the reference renderer's bytes
  std::array<std::uint8_t, 3> rgb8Tiled{}; // what the fast renderer writes there

  // Multisampling (render.samples > 1; otherwise sampleCount 1 and the rest empty). rgb8 above is then the
  // resolve of the samples (= resolve.rgb8), and color the colour of the surface explained here, at the
  // centre, whose bytes are surfaceRgb8.
  int sampleCount = 1;
  std::vector<SampleExplanation> samples;
  ResolveExplanation resolve;
  std::array<std::uint8_t, 3> surfaceRgb8{};  // outputByte(color): the bytes its samples hold
  int surfaceSamples = 0;                      // how many samples hold them (the most of any surface)
  // The other triangles shaded at the centre that hold samples, in the order of their first sample; each
  // explained as this one (their own samples, resolve and rgb8 fields unused).
  std::vector<PixelExplanation> surfaces;
};

// Explains pixel (x, y) of `scene` as rendered. Throws phong::Error (ErrorCode::Usage) when the pixel is
// outside the image, and what a Renderer throws for a scene it cannot draw.
PixelExplanation explainPixel(const Scene& scene, int x, int y);

// The explanation as text for people (the text's symbols, one quantity per line) and as one JSON object
// (docs/explain.md).
std::string explanationText(const PixelExplanation& e);
std::string explanationJson(const PixelExplanation& e);

}  // namespace phong
