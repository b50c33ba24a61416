// tests/oracle/gl_reference.h — Mesa's OpenGL as the outside reference for phong's images.
//
// Draws a phong::Scene with OpenGL, headless: EGL on Mesa's surfaceless platform (EGL_MESA_platform_surfaceless,
// no window and no display server), a desktop OpenGL compatibility-profile context (EGL_KHR_no_config_context,
// EGL_KHR_surfaceless_context) and a framebuffer object with an RGBA8 colour and a 32-bit float depth buffer,
// read back with glReadPixels and flipped so that row 0 is the top row, as in phong::Image.
//
// Textures (issue 19): a material's maps are sampled as the contract of docs/lighting.md ("Textures") says,
// with phong's own mip chains (Texture::levels) uploaded level by level, the material's wrap and filter as a
// sampler object, SRGB8_ALPHA8 textures and colour buffer with GL_FRAMEBUFFER_SRGB under colorSpace srgb,
// and the texture coordinates interpolated like the other varyings (smooth, or noperspective under
// `interpolation: screen`); the level of detail is Mesa's own unless UploadOptions::lod asks for the spec's
// exact one (see Lod). GLSL only: fixed function has no emission, ambient or specular maps.
// Multisampling (UploadOptions::samples): coverage and depth per sample, shading once per pixel at its centre,
// resolved with glBlitFramebuffer.
//
// Two ways of evaluating the lighting (docs/lighting.md, "How conformance is tested"):
//   Mode::FixedFunction  Mesa's own fixed-function lighting (OpenGL 2.1 section 2.14.1: glLightfv, glMaterialfv,
//                        glLightModelfv with GL_LIGHT_MODEL_LOCAL_VIEWER, GL_LIGHT_MODEL_TWO_SIDE,
//                        GL_LIGHT_MODEL_AMBIENT, GL_SINGLE_COLOR; GL_SMOOTH; GL_NORMALIZE). Not our code at all,
//                        so it can only draw what fixed function has: Gouraud shading with Blinn-Phong (or
//                        Lambert, as Blinn-Phong with a black specular material), perspective-correct
//                        interpolation, at most 8 lights, shininess and spot exponent in [0, 128].
//   Mode::Glsl           a GLSL 3.30 program that evaluates phong's equation (src/lighting/lighting.h) in
//                        world space, written independently of lighting.h, for every lighting model of
//                        phong/lighting_models.h (Phong, Blinn-Phong, Lambert, Oren–Nayar, Cook–Torrance,
//                        Minnaert, toon; the material's model parameters as uniforms): flat (per triangle in a geometry
//                        shader, at the centroid with the geometric normal), Gouraud (per vertex), Phong (per
//                        fragment, the interpolated normal renormalised), `smooth` or `noperspective`
//                        varyings for perspective or screen interpolation, up to kMaxGlslLights lights.
//
// Both draw exactly what phong::Renderer draws: the camera of phong::resolveCamera, the lights of
// phong::resolveLights, the vertex normals of phong::resolveVertexNormals under each object's normal mode, the
// same materials (back materials for two-sided lighting), object transforms, culling (glFrontFace(GL_CCW)),
// depth test GL_LESS against a depth cleared to 1, no multisampling (unless UploadOptions::samples asks),
// parts drawn in the same order.
//
// Also used by bench/ to time llvmpipe: upload a scene once, then GlScene::timeFrames.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "phong/image.h"
#include "phong/scene.h"

namespace phong::oracle {

// Glsl: one program for every scene (light count, kinds, model and viewer are uniforms), used by the
// conformance suite. GlslSpecialized: the same equation with those compiled in as constants, as an
// application would write it for a known scene; bench/ times llvmpipe with it.
enum class Mode { FixedFunction, Glsl, GlslSpecialized };

inline constexpr int kMaxFixedFunctionLights = 8;  // GL_MAX_LIGHTS in Mesa
inline constexpr int kMaxGlslLights = 32;

const char* modeName(Mode mode);

// Whether `mode` can draw `scene` as phong would; when it cannot, `why` (if given) says what it lacks (a
// lighting model the GLSL does not implement is named: upload() throws with that message).
bool supports(const Scene& scene, Mode mode, std::string* why = nullptr);

// Which surface covers each pixel, drawn with the same geometry, culling and depth test as the colour image.
// Row 0 is the top row.
struct IdImage {
  int width = 0, height = 0;
  std::vector<std::uint32_t> part;      // 0: background; else 1 + the index of the mesh part (objects' parts
                                        // in scene order)
  std::vector<std::uint32_t> triangle;  // the triangle's index within its part (gl_PrimitiveID)
  // The texture coordinate at the pixel centre as GL interpolated it (perspective-correct, or noperspective
  // under `interpolation: screen`); 0 on untextured parts and the background.
  std::vector<float> u, v;
  std::uint32_t partAt(int x, int y) const { return part[static_cast<std::size_t>(y) * width + x]; }
  std::uint32_t triangleAt(int x, int y) const { return triangle[static_cast<std::size_t>(y) * width + x]; }
};

class GlReference;

// A scene uploaded to GL once (vertex and index buffers, programs, uniforms): render it as often as needed.
// It must not outlive the GlReference that made it.
class GlScene {
 public:
  ~GlScene();
  GlScene(const GlScene&) = delete;
  GlScene& operator=(const GlScene&) = delete;

  Image render();       // one frame: draw, glFinish, read back
  IdImage renderIds();  // the coverage of the same frame
  // The depth buffer of the last render(), window z per pixel, row 0 the top row (single-sampled scenes).
  std::vector<float> readDepth();
  // The camera of `scene` (its camera and image size; the geometry, materials and lights stay those
  // uploaded): what a dataset renderer changes between views. Throws for a scene without lights, whose
  // headlight a specialised program has compiled in.
  void setCamera(const Scene& scene);
  // Renders `frames` frames and returns each one's wall time in milliseconds, from the first GL call to the
  // end of the read-back (glReadPixels waits for the frame), so it compares with phong::Renderer::render.
  std::vector<double> timeFrames(int frames);
  std::size_t triangleCount() const;
  Mode mode() const;

  struct Impl;

 private:
  friend class GlReference;
  explicit GlScene(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct GlOptions {
  // llvmpipe samples RGBA8 textures with LINEAR filters on its fast "AoS" path, 8-bit fixed-point weights
  // truncated from the float texel coordinate (off by 1/255 on about a fifth of the channels of a magnified
  // noise texture under GL_REPEAT, tests/conformance/test_oracle_textures.cpp). true: its float "SoA" path
  // instead (GALLIVM_PERF=no_aos_sampling), weights in float as the spec's equations (OpenGL 4.6 section
  // 8.14.2.1). Read when the driver loads, so the first create() of a process decides for all of them.
  bool floatSampling = false;
};

// How a minified texture's level of detail λ is found (OpenGL 4.6 section 8.14.1).
enum class Lod {
  // Mesa's own, texture(): the scale factor ρ from its 2×2-quad differences, λ = ½·log₂ρ² through llvmpipe's
  // piecewise-linear log₂ (exponent + mantissa − 1, up to 0.043 of a level below log₂ρ between powers of 2).
  Mesa,
  // λ = log₂ρ in the shader from the same quad differences (dFdx, dFdy) with GLSL's accurate log2, passed
  // to textureLod: the derivative rule is Mesa's, the logarithm exact.
  QuadDerivatives,
  // The spec's λ with the exact derivatives at the pixel centre, as phong computes it: uv/w and 1/w
  // (gl_FragCoord.w) are linear in window space, so their quad differences are their exact gradients, and
  // ∂uv/∂x = (∂(uv/w)/∂x − uv·∂(1/w)/∂x)·w at the pixel itself (under noperspective uv is linear already).
  Exact,
};

// How one scene is uploaded.
struct UploadOptions {
  Lod lod = Lod::Mesa;
  // Samples per pixel of the image (1: none). Mesa's llvmpipe has 4 only; upload() throws for a count GL does
  // not give exactly. The coverage pass (renderIds) stays single-sampled.
  int samples = 1;
  // Toon only: every band edge and the highlight's threshold moved by this much toward the brighter side
  // (⌈n·N·L + δ⌉/n, a highlight where max(R·E, 0)^Msh > t − δ); 0 draws the model as defined. Two renders
  // with ±δ agree wherever the pixel's value lies farther than δ from an edge, so where they differ a
  // last-bit difference could pick the other band: the conformance tests compare the other pixels.
  float toonEdgeNudge = 0.0f;
};

class GlReference {
 public:
  // Initialises EGL (surfaceless) and a compatibility-profile context. Returns nullptr when that is impossible
  // (no EGL, no Mesa, no surfaceless platform, no desktop GL), with the reason in `whyNot`.
  // Unless the environment already says otherwise it sets LIBGL_ALWAYS_SOFTWARE=1, so the reference is
  // llvmpipe even on a machine with a GPU: the accepted differences are measured against it.
  static std::unique_ptr<GlReference> create(std::string* whyNot = nullptr, const GlOptions& options = {});
  ~GlReference();
  GlReference(const GlReference&) = delete;
  GlReference& operator=(const GlReference&) = delete;

  // "llvmpipe (LLVM 15.0.6, 256 bits) / 4.5 (Compatibility Profile) Mesa 22.3.6"
  const std::string& description() const;

  // Uploads `scene` for `mode`. Throws std::runtime_error when !supports(scene, mode) or GL fails (with the
  // shader log or the GL error). Throws phong::Error as phong::Renderer does (`normals: file` on a mesh
  // without normals).
  std::unique_ptr<GlScene> upload(const Scene& scene, Mode mode, const UploadOptions& options = {});

  // upload(scene, mode, options)->render().
  Image render(const Scene& scene, Mode mode, const UploadOptions& options = {});

  struct Impl;

 private:
  GlReference();
  std::unique_ptr<Impl> impl_;
};

}  // namespace phong::oracle
