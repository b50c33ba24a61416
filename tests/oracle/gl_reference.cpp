// tests/oracle/gl_reference.cpp — the GL reference renderer (gl_reference.h): EGL surfaceless set-up, the
// fixed-function path (OpenGL 2.1 section 2.14.1) and the GLSL 3.30 path that evaluates phong's equation.
//
// Nothing here calls phong's lighting code (src/lighting): the GLSL equation is
// written from docs/lighting.md, and the light preparation (normalised directions, the cone's cosine) is done
// again here in double precision. What is shared with phong on purpose is the *input*: the camera, the lights,
// the vertex normals and the transforms come from phong's public API, so a difference in the images is a
// difference in rasterization, interpolation or evaluation, never in set-up.
#include "gl_reference.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <map>
#include <utility>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "phong/error.h"
#include "phong/lighting_models.h"
#include "phong/render.h"

#ifdef PHONG_HAVE_EGL
#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#endif

namespace phong::oracle {

const char* modeName(Mode mode) {
  switch (mode) {
    case Mode::FixedFunction: return "fixed-function";
    case Mode::Glsl: return "glsl";
    case Mode::GlslSpecialized: return "glsl-specialized";
  }
  return "?";
}

namespace {

Shading shadingOf(const Scene& scene, const Object& object) { return object.shading.value_or(scene.render.shading); }
LightingModel lightingOf(const Scene& scene, const Object& object) {
  return object.lighting.value_or(scene.render.lighting);
}
const Material* materialOf(const Scene& scene, int index) {
  return index >= 0 && index < static_cast<int>(scene.materials.size()) ? &scene.materials[index] : nullptr;
}
bool sameMaps(const Material& a, const Material& b) {
  return a.diffuseMap == b.diffuseMap && a.ambientMap == b.ambientMap && a.specularMap == b.specularMap &&
         a.emissionMap == b.emissionMap && a.textureWrap == b.textureWrap && a.textureFilter == b.textureFilter;
}

// The lighting models kShadeGlsl implements, by their names in the scene format (phong/lighting_models.h's
// list), each with the GLSL constant the shader tests; a model's id in the GLSL is its index here. The
// enumerators are never mapped by hand: a model added to the list and not here is unsupported (supports()
// says which), never drawn silently as another one.
struct GlslModel {
  std::string_view name;
  const char* constant;
};
constexpr GlslModel kGlslModels[] = {
    {"phong", "kPhong"},           {"blinn-phong", "kBlinnPhong"}, {"lambert", "kLambert"},
    {"oren-nayar", "kOrenNayar"},  {"cook-torrance", "kCookTorrance"}, {"minnaert", "kMinnaert"},
    {"toon", "kToon"},
};
constexpr int kGlslModelCount = static_cast<int>(std::size(kGlslModels));

// The model's id in the GLSL, or −1 when the oracle has no GLSL for it.
int glslModelId(LightingModel model) {
  const std::string_view name = lightingModelInfo(model).name;
  for (int i = 0; i < kGlslModelCount; ++i)
    if (kGlslModels[i].name == name) return i;
  return -1;
}

// What fixed function can draw: Blinn-Phong (N·H) as OpenGL 2.1 section 2.14.1 defines it, and Lambert as
// Blinn-Phong with a black specular material (drawFixedFunction).
bool fixedFunctionHas(LightingModel model) {
  const std::string_view name = lightingModelInfo(model).name;
  return name == "blinn-phong" || name == "lambert";
}

}  // namespace

bool supports(const Scene& scene, Mode mode, std::string* why) {
  auto no = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  const std::size_t lightCount = scene.lights.empty() ? 1 : scene.lights.size();
  bool textured = false;
  for (const Object& object : scene.objects)
    for (const MeshPart& part : object.parts) {
      const Material* front = materialOf(scene, part.material);
      if (!front || !front->textured()) continue;
      textured = true;
      // The program samples one set of maps per draw, the front material's; a two-sided back material with
      // other maps would need a second set.
      const Material* back = object.backMaterial ? materialOf(scene, *object.backMaterial) : nullptr;
      if (scene.render.twoSided && back && !sameMaps(*front, *back))
        return no("a back material with other texture maps than its front material");
    }
  for (const Object& object : scene.objects) {
    const LightingModel model = lightingOf(scene, object);
    if (glslModelId(model) < 0)
      return no("the GL oracle has no GLSL for the lighting model \"" + std::string(lightingModelInfo(model).name) +
                "\" (tests/oracle/gl_reference.cpp, kGlslModels)");
    if (mode == Mode::FixedFunction && !fixedFunctionHas(model))
      return no("fixed function has Blinn-Phong (N.H) and Lambert only, not \"" +
                std::string(lightingModelInfo(model).name) + "\"");
  }
  if (mode == Mode::Glsl || mode == Mode::GlslSpecialized) {
    if (lightCount > static_cast<std::size_t>(kMaxGlslLights))
      return no("more than " + std::to_string(kMaxGlslLights) + " lights");
    return true;
  }
  if (lightCount > static_cast<std::size_t>(kMaxFixedFunctionLights))
    return no("fixed function has at most 8 lights (GL_MAX_LIGHTS)");
  if (textured)
    return no("fixed function textures the lit colour as a whole (its texture environment, OpenGL 2.1 section "
              "3.9): no separate emission, ambient or specular maps");
  if (scene.render.interpolation != Interpolation::Perspective)
    return no("fixed function interpolates perspective-correctly only (no noperspective)");
  for (const Object& object : scene.objects) {
    if (shadingOf(scene, object) != Shading::Gouraud)
      return no("fixed function shades per vertex only (GL_SMOOTH): no flat-at-centroid, no per-pixel phong");
  }
  for (const Material& m : scene.materials)
    if (m.shininess < 0.0f || m.shininess > 128.0f) return no("GL_SHININESS must lie in [0, 128]");
  for (const Light& l : scene.lights)
    if (l.spotExponent < 0.0f || l.spotExponent > 128.0f) return no("GL_SPOT_EXPONENT must lie in [0, 128]");
  return true;
}

#ifndef PHONG_HAVE_EGL

// Built without EGL and OpenGL headers: every test that needs the reference skips.
struct GlReference::Impl {};
struct GlScene::Impl {};
GlReference::GlReference() = default;
GlReference::~GlReference() = default;
GlScene::GlScene(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GlScene::~GlScene() = default;
std::unique_ptr<GlReference> GlReference::create(std::string* whyNot, const GlOptions&) {
  if (whyNot) *whyNot = "built without EGL/OpenGL (install libegl-dev libopengl-dev libgl-dev libgl1-mesa-dri)";
  return nullptr;
}
const std::string& GlReference::description() const {
  static const std::string none = "none";
  return none;
}
std::unique_ptr<GlScene> GlReference::upload(const Scene&, Mode, const UploadOptions&) {
  throw std::runtime_error("no GL");
}
Image GlReference::render(const Scene&, Mode, const UploadOptions&) { throw std::runtime_error("no GL"); }
Image GlScene::render() { throw std::runtime_error("no GL"); }
IdImage GlScene::renderIds() { throw std::runtime_error("no GL"); }
std::vector<double> GlScene::timeFrames(int) { throw std::runtime_error("no GL"); }
std::size_t GlScene::triangleCount() const { return 0; }
Mode GlScene::mode() const { return Mode::Glsl; }

#else

namespace {

void checkGl(const char* what) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) throw std::runtime_error(std::string("GL error 0x") + [e] {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%04x", e);
    return std::string(buf);
  }() + " after " + what);
}

// ---- the GLSL program: phong's equation, in world space ------------------------------------------------

// The shared part: the uniforms and shade(), the equation of docs/lighting.md. pow is guarded because GLSL
// leaves pow(0, 0) undefined (Mesa computes exp2(0·log2 0) = NaN) while the equation wants 0^0 = 1.
// The models' ids (kPhong, kBlinnPhong, ...) are defined before this text from kGlslModels.
// Each model's two weights are written here from the papers' formulas, in their own terms (angles' sines and
// tangents, D, F and G as products), not as phong's light loops rearrange them:
//   Oren–Nayar (M. Oren, S. K. Nayar, "Generalization of Lambert's Reflectance Model", SIGGRAPH 1994, the
//     qualitative model): cos θi·(A + B·max(0, cos(φr − φi))·sin α·tan β), α = max(θi, θr), β = min(θi, θr),
//     A = 1 − 0.5σ²/(σ² + 0.33), B = 0.45σ²/(σ² + 0.09); the azimuths' cosine from L and E projected onto the
//     tangent plane, the sine and tangent from the cosines N·L and N·E.
//   Cook–Torrance (R. L. Cook, K. E. Torrance, 1982) with GGX's D and Smith's G (B. Walter et al., "Microfacet
//     Models for Refraction through Rough Surfaces", 2007) and Schlick's F (1994): the specular weight is
//     π·BRDF·(N·L) = π·D·F·G/(4·N·E), 0 where N·L <= 0 or N·E <= 0; the diffuse weight Lambert's.
//   Minnaert (M. Minnaert, "The Reciprocity Principle in Lunar Photometry", 1941): (N·L)^k·(N·E)^(k−1), 0 where
//     N·L <= 0 or N·E <= 0; no specular.
//   Toon (A. Lake et al., NPAR 2000): ⌈n·min(N·L, 1)⌉/n and a highlight of 1 where max(R·E, 0)^Msh > t. uToonNudge
//     (UploadOptions::toonEdgeNudge, 0 otherwise) moves every band edge and the highlight's threshold toward
//     the brighter side by that much, so that two renders nudged each way tell which pixels lie on an edge.
const char* kShadeGlsl = R"(
const int kPoint = 0, kDirectional = 1, kSpot = 2;
const float kPi = 3.14159265358979;
struct LightSource {
  int type;
  vec3 position;       // world
  vec3 towardLight;    // world, unit: directional lights' L
  vec3 spotDirection;  // world, unit: D
  bool hasCone;
  float spotCosCutoff;
  float spotExponent;
  vec3 La, Ld, Ls;
  float kc, kl, kq;
};
struct SurfaceMaterial {
  vec3 Ma, Md, Ms, Me;
  float Msh;
  float sigma;                  // Oren–Nayar's σ, radians
  float roughness, f0;          // Cook–Torrance's α (not squared) and F0
  float minnaert;               // Minnaert's k
  float toonBands;              // toon's n (an integer)
  float toonSpecularThreshold;  // toon's t
};
uniform LightSource uLights[MAX_LIGHTS];
uniform int uLightCount;
uniform SurfaceMaterial uFront, uBack;
uniform vec3 uGa;
uniform int uModel;
uniform bool uLocalViewer;
uniform bool uTwoSided;
uniform vec3 uEyeWorld;
uniform vec3 uBackwardWorld;
uniform float uToonNudge;

float powGuarded(float x, float y) { return y == 0.0 ? 1.0 : (x <= 0.0 ? 0.0 : pow(x, y)); }

// The general program reads the light count, each light's kind, the model and the viewer from uniforms;
// the specialised one has them compiled in as constants (as an application writes a shader for a known
// scene), so the compiler unrolls the loop and drops the branches not taken.
#if SPECIALIZED
const int kLightType[LIGHT_COUNT] = int[LIGHT_COUNT](LIGHT_TYPES);
const bool kLightCone[LIGHT_COUNT] = bool[LIGHT_COUNT](LIGHT_CONES);
#define LIGHTS LIGHT_COUNT
#define LIGHT_TYPE(i) kLightType[i]
#define LIGHT_CONE(i) kLightCone[i]
#define MODEL_IS(m) (MODEL == m)
#define VIEWER_LOCAL LOCAL_VIEWER
#else
#define LIGHTS uLightCount
#define LIGHT_TYPE(i) uLights[i].type
#define LIGHT_CONE(i) uLights[i].hasCone
#define MODEL_IS(m) (uModel == m)
#define VIEWER_LOCAL uLocalViewer
#endif

float orenNayar(vec3 N, vec3 L, vec3 E, float NdotL, SurfaceMaterial m) {
  float s2 = m.sigma * m.sigma;
  float A = 1.0 - 0.5 * s2 / (s2 + 0.33);
  float B = 0.45 * s2 / (s2 + 0.09);
  float NdotE = dot(N, E);
  // cos(φr − φi): the angle between L and E projected onto the tangent plane (none where either is along N,
  // where sin θ = 0 makes the term vanish anyway).
  vec3 Lt = L - NdotL * N, Et = E - NdotE * N;
  float lt = length(Lt), et = length(Et);
  float cosPhi = lt > 0.0 && et > 0.0 ? dot(Lt, Et) / (lt * et) : 0.0;
  // α is the larger angle: the smaller cosine; β the smaller angle (θi or θr).
  float cosAlpha = min(NdotL, NdotE), cosBeta = max(NdotL, NdotE);
  float sinAlpha = sqrt(max(1.0 - cosAlpha * cosAlpha, 0.0));
  float tanBeta = sqrt(max(1.0 - cosBeta * cosBeta, 0.0)) / cosBeta;
  return NdotL * (A + B * max(cosPhi, 0.0) * sinAlpha * tanBeta);
}

// Smith's shadowing-masking for GGX, one direction at cosine x (Walter et al., equation 34).
float smithG1(float x, float a2) { return 2.0 * x / (x + sqrt(a2 + (1.0 - a2) * x * x)); }

float cookTorrance(vec3 N, vec3 L, vec3 E, float NdotL, SurfaceMaterial m) {
  float NdotE = dot(N, E);
  if (NdotE <= 0.0) return 0.0;
  vec3 H = normalize(L + E);
  float NdotH = dot(N, H);
  float EdotH = clamp(dot(E, H), 0.0, 1.0);
  float a2 = m.roughness * m.roughness;
  float t = NdotH * NdotH * (a2 - 1.0) + 1.0;
  float D = a2 / (kPi * t * t);
  float c = 1.0 - EdotH;
  float F = m.f0 + (1.0 - m.f0) * (c * c * c * c * c);
  float G = smithG1(NdotL, a2) * smithG1(NdotE, a2);
  return kPi * D * F * G / (4.0 * NdotE);
}

float minnaert(vec3 N, vec3 E, float NdotL, SurfaceMaterial m) {
  float NdotE = dot(N, E);
  return NdotE > 0.0 ? pow(NdotL, m.minnaert) * pow(NdotE, m.minnaert - 1.0) : 0.0;
}

// I = Me + Ga·Ma + Σ att·spot·(La·Ma + Ld·Md·d + Ls·Ms·f), clamped to [0,1] once; d and f the model's
// weights, both 0 where N·L <= 0.
vec3 shade(vec3 P, vec3 N, SurfaceMaterial m) {
  vec3 E = VIEWER_LOCAL ? normalize(uEyeWorld - P) : uBackwardWorld;
  vec3 I = m.Me + uGa * m.Ma;
  for (int i = 0; i < LIGHTS; ++i) {
    vec3 L;
    float att = 1.0;
    if (LIGHT_TYPE(i) == kDirectional) {
      L = uLights[i].towardLight;
    } else {
      vec3 toLight = uLights[i].position - P;
      float LV = length(toLight);
      L = toLight / LV;
      att = 1.0 / (uLights[i].kc + uLights[i].kl * LV + uLights[i].kq * LV * LV);
    }
    float spot = 1.0;
    if (LIGHT_CONE(i)) {
      float cosAngle = dot(-L, uLights[i].spotDirection);
      spot = cosAngle >= uLights[i].spotCosCutoff ? powGuarded(max(cosAngle, 0.0), uLights[i].spotExponent) : 0.0;
    }
    float NdotL = dot(N, L);
    float d = 0.0, f = 0.0;
    if (NdotL > 0.0) {
      if (MODEL_IS(kPhong)) {
        vec3 R = 2.0 * NdotL * N - L;
        d = NdotL;
        f = powGuarded(max(dot(R, E), 0.0), m.Msh);
      } else if (MODEL_IS(kBlinnPhong)) {
        vec3 H = normalize(L + E);
        d = NdotL;
        f = powGuarded(max(dot(N, H), 0.0), m.Msh);
      } else if (MODEL_IS(kLambert)) {
        d = NdotL;
      } else if (MODEL_IS(kOrenNayar)) {
        d = orenNayar(N, L, E, NdotL, m);
      } else if (MODEL_IS(kCookTorrance)) {
        d = NdotL;
        f = cookTorrance(N, L, E, NdotL, m);
      } else if (MODEL_IS(kMinnaert)) {
        d = minnaert(N, E, NdotL, m);
      } else if (MODEL_IS(kToon)) {
        vec3 R = 2.0 * NdotL * N - L;
        d = ceil(m.toonBands * min(NdotL, 1.0) + uToonNudge) / m.toonBands;
        // t = 0: a highlight wherever R·E > 0 (docs/lighting.md), whatever float's underflow of the power.
        float base = clamp(dot(R, E), 0.0, 1.0);
        f = min(powGuarded(base, m.Msh), 1.0) > m.toonSpecularThreshold - uToonNudge ||
                    (m.toonSpecularThreshold <= 0.0 && base > 0.0) ? 1.0 : 0.0;
      }
    }
    I += att * spot * (uLights[i].La * m.Ma + uLights[i].Ld * m.Md * d + uLights[i].Ls * m.Ms * f);
  }
  return clamp(I, 0.0, 1.0);
}

#if TEXTURED
// Gouraud and flat with maps: OpenGL's primary and secondary colours (OpenGL 2.1 section 2.14.1 with
// GL_SEPARATE_SPECULAR_COLOR), each clamped where it is computed: P = Ga·Ma + Σ att·spot·(La·Ma + Ld·Md·N·L),
// S = Σ att·spot·Ls·Ms·f. Both are shade() with the other terms' material zeroed.
vec3 primaryColor(vec3 P, vec3 N, SurfaceMaterial m) {
  m.Ms = vec3(0.0);
  m.Me = vec3(0.0);
  return shade(P, N, m);
}
vec3 secondaryColor(vec3 P, vec3 N, SurfaceMaterial m) {
  m.Ma = vec3(0.0);
  m.Md = vec3(0.0);
  m.Me = vec3(0.0);
  return shade(P, N, m);
}
#endif
)";

const char* kVertexGlsl = R"(
layout(location = 0) in vec3 aPObject;
layout(location = 1) in vec3 aNObject;
uniform mat4 uWorldFromObject;
uniform mat3 uNormalWorldFromObject;
uniform mat4 uClipFromWorld;
#if TEXTURED
layout(location = 2) in vec2 aUV;
#if SHADING_FLAT
out vec2 gUV;
#else
INTERP out vec2 vUV;
#endif
#endif
#if SHADING_FLAT
out vec3 gPWorld;
#elif SHADING_GOURAUD && TEXTURED
INTERP out vec3 vFrontP;
INTERP out vec3 vFrontS;
INTERP out vec3 vBackP;
INTERP out vec3 vBackS;
#elif SHADING_GOURAUD
INTERP out vec3 vFront;
INTERP out vec3 vBack;
#else
INTERP out vec3 vPWorld;
INTERP out vec3 vNWorld;
#endif
void main() {
  vec4 pWorld = uWorldFromObject * vec4(aPObject, 1.0);
  vec3 nWorld = uNormalWorldFromObject * aNObject;
  float len = length(nWorld);
  nWorld = len > 0.0 ? nWorld / len : nWorld;
  gl_Position = uClipFromWorld * pWorld;
#if TEXTURED && SHADING_FLAT
  gUV = aUV;
#elif TEXTURED
  vUV = aUV;
#endif
#if SHADING_FLAT
  gPWorld = pWorld.xyz;
#elif SHADING_GOURAUD && TEXTURED
  vFrontP = primaryColor(pWorld.xyz, nWorld, uFront);
  vFrontS = secondaryColor(pWorld.xyz, nWorld, uFront);
  vBackP = uTwoSided ? primaryColor(pWorld.xyz, -nWorld, uBack) : vFrontP;
  vBackS = uTwoSided ? secondaryColor(pWorld.xyz, -nWorld, uBack) : vFrontS;
#elif SHADING_GOURAUD
  // Both sides' colours per vertex; the fragment's facing picks one (as GL_LIGHT_MODEL_TWO_SIDE).
  vFront = shade(pWorld.xyz, nWorld, uFront);
  vBack = uTwoSided ? shade(pWorld.xyz, -nWorld, uBack) : vFront;
#else
  vPWorld = pWorld.xyz;
  vNWorld = nWorld;
#endif
}
)";

// Flat: once per triangle, at the centroid of the whole (unclipped) triangle, with the world-space geometric
// normal of its counter-clockwise winding. With maps, the face's primary and secondary colours, and the
// vertices' texture coordinates passed on to be interpolated.
const char* kGeometryGlsl = R"(
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
in vec3 gPWorld[];
#if TEXTURED
in vec2 gUV[];
INTERP out vec2 vUV;
flat out vec3 vFrontP;
flat out vec3 vFrontS;
flat out vec3 vBackP;
flat out vec3 vBackS;
#else
flat out vec3 vFront;
flat out vec3 vBack;
#endif
void main() {
  vec3 a = gPWorld[0], b = gPWorld[1], c = gPWorld[2];
  vec3 n = cross(b - a, c - a);
  float len = length(n);
  n = len > 0.0 ? n / len : vec3(0.0, 0.0, 1.0);
  vec3 pCentroid = (a + b + c) / 3.0;
#if TEXTURED
  vec3 frontP = primaryColor(pCentroid, n, uFront), frontS = secondaryColor(pCentroid, n, uFront);
  vec3 backP = uTwoSided ? primaryColor(pCentroid, -n, uBack) : frontP;
  vec3 backS = uTwoSided ? secondaryColor(pCentroid, -n, uBack) : frontS;
#else
  vec3 front = shade(pCentroid, n, uFront);
  vec3 back = uTwoSided ? shade(pCentroid, -n, uBack) : front;
#endif
  for (int i = 0; i < 3; ++i) {
    gl_Position = gl_in[i].gl_Position;
    gl_PrimitiveID = gl_PrimitiveIDIn;
#if TEXTURED
    vUV = gUV[i];
    vFrontP = frontP;
    vFrontS = frontS;
    vBackP = backP;
    vBackS = backS;
#else
    vFront = front;
    vBack = back;
#endif
    EmitVertex();
  }
  EndPrimitive();
}
)";

// With maps, the four samplers are always read: upload() binds a white texel for an absent map and the
// diffuse map as the ambient map when only the diffuse map is given, so kd, ka, ks, ke follow the contract
// (docs/lighting.md, "Textures") without branches here. texture() takes its level of detail from the
// implicit derivatives of vUV (OpenGL 4.6 section 8.14.1), which Mesa forms per 2×2 quad.
const char* kFragmentGlsl = R"(
#if SHADING_FLAT && TEXTURED
flat in vec3 vFrontP;
flat in vec3 vFrontS;
flat in vec3 vBackP;
flat in vec3 vBackS;
#elif SHADING_FLAT
flat in vec3 vFront;
flat in vec3 vBack;
#elif SHADING_GOURAUD && TEXTURED
INTERP in vec3 vFrontP;
INTERP in vec3 vFrontS;
INTERP in vec3 vBackP;
INTERP in vec3 vBackS;
#elif SHADING_GOURAUD
INTERP in vec3 vFront;
INTERP in vec3 vBack;
#else
INTERP in vec3 vPWorld;
INTERP in vec3 vNWorld;
#endif
#if TEXTURED
INTERP in vec2 vUV;
uniform sampler2D uDiffuseMap, uAmbientMap, uSpecularMap, uEmissionMap;
// LOD (UploadOptions::lod; 0 Mesa, 1 quad derivatives, 2 exact): with 1 and 2, λ = log₂ max(‖∂(u·w, v·h)/∂x‖,
// ‖∂(u·w, v·h)/∂y‖), the spec's scale factor (OpenGL 4.6 equation 8.7) with an accurate log₂, and textureLod
// selects magnification (λ ≤ 0) or the mip levels exactly as texture() would with that λ.
vec4 sampleMap(sampler2D map, vec2 uv) {
#if LOD == 0
  return texture(map, uv);
#else
#if LOD == 1 || SCREEN_INTERPOLATION
  vec2 dUVdx = dFdx(uv), dUVdy = dFdy(uv);
#else
  // uv/w and 1/w are linear in window space: their differences across the quad are their exact gradients.
  float wInv = gl_FragCoord.w;
  vec2 dUVdx = (dFdx(uv * wInv) - uv * dFdx(wInv)) / wInv;
  vec2 dUVdy = (dFdy(uv * wInv) - uv * dFdy(wInv)) / wInv;
#endif
  vec2 size = vec2(textureSize(map, 0));
  vec2 dx = dUVdx * size, dy = dUVdy * size;
  return textureLod(map, uv, 0.5 * log2(max(dot(dx, dx), dot(dy, dy))));
#endif
}
#endif
out vec4 fragColor;
void main() {
  bool litFromBehind = uTwoSided && !gl_FrontFacing;
#if TEXTURED
  vec3 kd = sampleMap(uDiffuseMap, vUV).rgb;
  vec3 ka = sampleMap(uAmbientMap, vUV).rgb;
  vec3 ks = sampleMap(uSpecularMap, vUV).rgb;
  vec3 ke = sampleMap(uEmissionMap, vUV).rgb;
#endif
#if SHADING_PHONG
  // N_X renormalised: between differing vertex normals the interpolated one is shorter than unit.
  float len = length(vNWorld);
  vec3 N = len > 0.0 ? vNWorld / len : vec3(0.0, 0.0, 1.0);
#if TEXTURED
  // Per fragment the maps scale the material: Me·ke + Ga·Ma·ka + Σ att·spot·(La·Ma·ka + Ld·Md·kd·N·L +
  // Ls·Ms·ks·f) is shade() of the material (Ma·ka, Md·kd, Ms·ks, Me·ke).
  SurfaceMaterial m = litFromBehind ? uBack : uFront;
  m.Ma *= ka;
  m.Md *= kd;
  m.Ms *= ks;
  m.Me *= ke;
  fragColor = vec4(shade(vPWorld, litFromBehind ? -N : N, m), 1.0);
#else
  fragColor = vec4(shade(vPWorld, litFromBehind ? -N : N, litFromBehind ? uBack : uFront), 1.0);
#endif
#elif TEXTURED
  // GL_MODULATE of the primary colour by kd, the secondary colour added after texturing
  // (GL_SEPARATE_SPECULAR_COLOR, OpenGL 2.1 section 3.9), scaled by ks; the emission takes its own map.
  vec3 Me = litFromBehind ? uBack.Me : uFront.Me;
  vec3 P = litFromBehind ? vBackP : vFrontP;
  vec3 S = litFromBehind ? vBackS : vFrontS;
  fragColor = vec4(clamp(Me * ke + kd * P + ks * S, 0.0, 1.0), 1.0);
#else
  fragColor = vec4(litFromBehind ? vBack : vFront, 1.0);
#endif
}
)";

// The coverage pass: which part and which triangle won the depth test at each pixel, and the texture
// coordinate there, interpolated as the colour pass interpolates it (attribute 2 is disabled for untextured
// parts, so it reads the current generic value (0, 0, 0, 1), OpenGL 4.6 section 10.2).
const char* kIdVertexGlsl = R"(
layout(location = 0) in vec3 aPObject;
layout(location = 2) in vec2 aUV;
uniform mat4 uWorldFromObject;
uniform mat4 uClipFromWorld;
INTERP out vec2 vUV;
void main() {
  gl_Position = uClipFromWorld * (uWorldFromObject * vec4(aPObject, 1.0));
  vUV = aUV;
}
)";
const char* kIdFragmentGlsl = R"(
uniform uint uPart;
INTERP in vec2 vUV;
layout(location = 0) out uvec2 id;
layout(location = 1) out vec2 uv;
void main() {
  id = uvec2(uPart, uint(gl_PrimitiveID));
  uv = vUV;
}
)";

GLuint compileShader(GLenum type, const std::string& source) {
  const GLuint shader = glCreateShader(type);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    throw std::runtime_error(std::string("GLSL compile error: ") + log);
  }
  return shader;
}

GLuint linkProgram(const std::vector<GLuint>& shaders) {
  const GLuint program = glCreateProgram();
  for (GLuint s : shaders) glAttachShader(program, s);
  glLinkProgram(program);
  for (GLuint s : shaders) glDeleteShader(s);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    glDeleteProgram(program);
    throw std::runtime_error(std::string("GLSL link error: ") + log);
  }
  return program;
}

// `specialized`: the scene's lights, whose count and kinds (and the model and viewer) are then compiled in.
GLuint buildShadingProgram(Shading shading, Interpolation interpolation, bool textured, Lod lod,
                           const std::vector<Light>* specialized, LightingModel model, Viewer viewer) {
  if (glslModelId(model) < 0)
    throw std::runtime_error("the GL oracle has no GLSL for the lighting model \"" +
                             std::string(lightingModelInfo(model).name) + "\"");
  std::string prefix = "#version 330 core\n";
  for (int i = 0; i < kGlslModelCount; ++i)
    prefix += std::string("const int ") + kGlslModels[i].constant + " = " + std::to_string(i) + ";\n";
  prefix += "#define MAX_LIGHTS " + std::to_string(kMaxGlslLights) + "\n";
  prefix += std::string("#define SPECIALIZED ") + (specialized ? "1" : "0") + "\n";
  if (specialized) {
    std::string types, cones;
    for (const Light& l : *specialized) {
      if (!types.empty()) types += ", ", cones += ", ";
      types += l.type == LightType::Point ? "0" : l.type == LightType::Directional ? "1" : "2";
      cones += l.type == LightType::Spot && l.spotCutoff != 180.0f ? "true" : "false";
    }
    prefix += "#define LIGHT_COUNT " + std::to_string(specialized->size()) + "\n";
    prefix += "#define LIGHT_TYPES " + types + "\n";
    prefix += "#define LIGHT_CONES " + cones + "\n";
    prefix += "#define MODEL " + std::to_string(glslModelId(model)) + "\n";
    prefix += std::string("#define LOCAL_VIEWER ") + (viewer == Viewer::Local ? "true" : "false") + "\n";
  }
  prefix += std::string("#define SHADING_FLAT ") + (shading == Shading::Flat ? "1" : "0") + "\n";
  prefix += std::string("#define SHADING_GOURAUD ") + (shading == Shading::Gouraud ? "1" : "0") + "\n";
  prefix += std::string("#define SHADING_PHONG ") + (shading == Shading::Phong ? "1" : "0") + "\n";
  prefix += std::string("#define TEXTURED ") + (textured ? "1" : "0") + "\n";
  prefix += "#define LOD " + std::to_string(static_cast<int>(lod)) + "\n";
  prefix += std::string("#define SCREEN_INTERPOLATION ") + (interpolation == Interpolation::Screen ? "1" : "0") + "\n";
  // `screen` is the classic linear-in-screen-space interpolation: GLSL's noperspective.
  prefix += std::string("#define INTERP ") + (interpolation == Interpolation::Screen ? "noperspective" : "smooth") + "\n";
  std::vector<GLuint> shaders;
  shaders.push_back(compileShader(GL_VERTEX_SHADER, prefix + kShadeGlsl + kVertexGlsl));
  if (shading == Shading::Flat) shaders.push_back(compileShader(GL_GEOMETRY_SHADER, prefix + kShadeGlsl + kGeometryGlsl));
  shaders.push_back(compileShader(GL_FRAGMENT_SHADER, prefix + kShadeGlsl + kFragmentGlsl));
  return linkProgram(shaders);
}

// A lighting model's parameter of the material (Material::parameters), or the default the scene format
// documents for it (phong/lighting_models.h: the input, as the material's colours are).
float modelParameter(const Material& material, std::string_view name) {
  const auto it = material.parameters.find(name);
  if (it != material.parameters.end()) return it->second;
  const LightingModelParameter* parameter = findLightingModelParameter(name);
  if (!parameter) throw std::runtime_error("no lighting model has the parameter \"" + std::string(name) + "\"");
  return parameter->defaultValue;
}

glm::vec3 normalizedInDouble(const glm::vec3& v) {
  const glm::dvec3 d(v);
  return glm::vec3(d / std::sqrt(glm::dot(d, d)));
}

// inverse(transpose(M)) of the upper 3×3, in double: the matrix that keeps normals perpendicular.
glm::mat3 normalMatrix(const glm::mat4& worldFromObject) {
  return glm::mat3(glm::transpose(glm::inverse(glm::dmat3(glm::dmat4(worldFromObject)))));
}

// Texture units of the four maps (the sampler uniforms of kFragmentGlsl).
enum MapUnit { kDiffuseUnit, kAmbientUnit, kSpecularUnit, kEmissionUnit, kMapUnits };

struct PartBuffers {
  GLuint vao = 0, positions = 0, normals = 0, uvs = 0, indices = 0;
  bool textured = false;
  GLuint maps[kMapUnits] = {};  // the texture bound to each unit for this part's draw
  GLuint sampler = 0;           // the material's wrap and filter
  GLsizei indexCount = 0;
  glm::mat4 worldFromObject{1.0f};
  Material front, back;
  Shading shading = Shading::Phong;
  LightingModel lighting = LightingModel::Phong;
};

}  // namespace

struct GlReference::Impl {
  GlOptions options;
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::string description;
  GLuint idPrograms[2] = {};  // by Interpolation

  void makeCurrent() const {
    if (eglGetCurrentContext() != context) eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context);
  }
};

struct GlScene::Impl {
  const GlReference::Impl* gl = nullptr;
  Mode mode = Mode::Glsl;
  int width = 0, height = 0;
  glm::vec3 background{0.0f};
  RenderSettings settings;
  CameraMatrices camera;
  glm::vec3 Ga{0.2f};
  std::vector<Light> lights;
  std::vector<PartBuffers> parts;
  std::size_t triangles = 0;
  GLuint fbo = 0, colorRb = 0, depthRb = 0;
  int samples = 1;                            // UploadOptions::samples: > 1 draws into fbo multisampled
  float toonEdgeNudge = 0.0f;                 // UploadOptions::toonEdgeNudge
  GLuint resolveFbo = 0, resolveRb = 0;       // then resolved here (glBlitFramebuffer) and read back
  GLuint idFbo = 0, idRb = 0, idDepthRb = 0, uvRb = 0;
  // [shading][interpolation][model][textured], built when a part needs one; [model] is the GLSL id
  // (kGlslModels) of the specialised program, 0 for the general one, which reads the model from uModel.
  GLuint programs[3][2][kGlslModelCount][2] = {};
  // One GL texture per phong::Texture and colour space, with every level of Texture::levels(space); one
  // sampler object per wrap × filter; a 1×1 white texture for absent maps.
  std::map<std::pair<const Texture*, ColorSpace>, GLuint> textures;
  std::vector<std::shared_ptr<const Texture>> loadedTextures;  // maps the scene names by path only
  GLuint samplers[3][3] = {};  // [wrap][filter]
  GLuint white = 0;
  std::vector<std::uint8_t> readback;

  ~Impl();
  void setCommonState() const;
  void drawFixedFunction();
  void drawGlsl();
  void setGlslUniforms(GLuint program, const PartBuffers& part) const;
  Image readColor();
  GLuint textureFor(const TextureMap& map, const std::string& scenePath, const std::string& materialName);
  GLuint samplerFor(TextureWrap wrap, TextureFilter filter);
  GLuint whiteTexture();
  void bindMaps(const Material& material, const std::string& scenePath, PartBuffers& part);
};

// Texel rows in phong's order, row 0 the image's top row, go to GL's t = 0 row, so that GL's (s, t) is
// phong's (u, v) unchanged (phong/texture.h). Every level of phong's own chain is uploaded, none generated:
// the comparison tests sampling and level selection, not mipmap generation (OpenGL 4.6 section 8.14.3,
// mipmap completeness: levels base..max, here 0..levels − 1). GL_UNSIGNED_INT_8_8_8_8_REV reads r from the
// low byte of each 32-bit texel, as phong stores them, on any byte order. Under srgb the internal format is
// SRGB8_ALPHA8: texels are decoded to linear before filtering (section 8.24).
GLuint GlScene::Impl::textureFor(const TextureMap& map, const std::string& scenePath, const std::string& materialName) {
  std::shared_ptr<const Texture> texture = map.texture;
  if (!texture) {
    // A map named by the scene but not yet decoded: read it as the renderer would, relative to the scene file.
    try {
      if (map.embedded) {
        texture = decodeTexture(*map.embedded, map.path);
      } else {
        std::filesystem::path path(map.path);
        if (path.is_relative() && !scenePath.empty()) path = std::filesystem::path(scenePath).parent_path() / path;
        texture = loadTexture(path.string());
      }
    } catch (const std::exception& e) {
      throw std::runtime_error("material \"" + materialName + "\": " + e.what());
    }
    loadedTextures.push_back(texture);
  }
  const ColorSpace space = settings.colorSpace;
  GLuint& name = textures[{texture.get(), space}];
  if (name) return name;
  const std::vector<MipLevel>& levels = texture->levels(space);
  glGenTextures(1, &name);
  glBindTexture(GL_TEXTURE_2D, name);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  const GLint internalFormat = space == ColorSpace::Srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8;
  for (std::size_t k = 0; k < levels.size(); ++k)
    glTexImage2D(GL_TEXTURE_2D, static_cast<GLint>(k), internalFormat, levels[k].width, levels[k].height, 0, GL_RGBA,
                 GL_UNSIGNED_INT_8_8_8_8_REV, levels[k].texels.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, static_cast<GLint>(levels.size()) - 1);
  glBindTexture(GL_TEXTURE_2D, 0);
  checkGl("texture upload");
  return name;
}

// The material's wrap and filter as a sampler object (OpenGL 4.6 section 8.2), on S and T alike.
// trilinear: LINEAR_MIPMAP_LINEAR when minified, LINEAR when magnified (the switch at λ = 0, section 8.14.2,
// since the magnification filter is LINEAR); bilinear and nearest: LINEAR or NEAREST both ways, and a
// minification filter without MIPMAP reads level_base alone (section 8.14.2.1), level 0.
GLuint GlScene::Impl::samplerFor(TextureWrap wrap, TextureFilter filter) {
  GLuint& sampler = samplers[static_cast<int>(wrap)][static_cast<int>(filter)];
  if (sampler) return sampler;
  const GLint glWrap = wrap == TextureWrap::Repeat ? GL_REPEAT
                       : wrap == TextureWrap::Clamp ? GL_CLAMP_TO_EDGE
                                                    : GL_MIRRORED_REPEAT;
  const GLint minFilter = filter == TextureFilter::Trilinear ? GL_LINEAR_MIPMAP_LINEAR
                          : filter == TextureFilter::Bilinear ? GL_LINEAR
                                                              : GL_NEAREST;
  const GLint magFilter = filter == TextureFilter::Nearest ? GL_NEAREST : GL_LINEAR;
  glGenSamplers(1, &sampler);
  glSamplerParameteri(sampler, GL_TEXTURE_WRAP_S, glWrap);
  glSamplerParameteri(sampler, GL_TEXTURE_WRAP_T, glWrap);
  glSamplerParameteri(sampler, GL_TEXTURE_MIN_FILTER, minFilter);
  glSamplerParameteri(sampler, GL_TEXTURE_MAG_FILTER, magFilter);
  return sampler;
}

// An absent map reads 1: a white texel (255 is exactly 1.0 in a normalised format, section 2.3.5.1), drawn
// with its own NEAREST filter (bound without a sampler object), so it is complete without mipmaps.
GLuint GlScene::Impl::whiteTexture() {
  if (white) return white;
  const std::uint32_t texel = 0xffffffffu;
  glGenTextures(1, &white);
  glBindTexture(GL_TEXTURE_2D, white);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 1, 1, 0, GL_RGBA, GL_UNSIGNED_INT_8_8_8_8_REV, &texel);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
  glBindTexture(GL_TEXTURE_2D, 0);
  return white;
}

// kd, ka, ks, ke: each map's texture, white where absent, and ka = kd when the ambient map is absent and the
// diffuse map present (the contract: exporters write Ka with map_Kd alone).
void GlScene::Impl::bindMaps(const Material& material, const std::string& scenePath, PartBuffers& part) {
  auto mapTexture = [&](const TextureMap& map) {
    return map.present() ? textureFor(map, scenePath, material.name) : whiteTexture();
  };
  part.maps[kDiffuseUnit] = mapTexture(material.diffuseMap);
  part.maps[kAmbientUnit] = material.ambientMap.present() ? mapTexture(material.ambientMap) : part.maps[kDiffuseUnit];
  part.maps[kSpecularUnit] = mapTexture(material.specularMap);
  part.maps[kEmissionUnit] = mapTexture(material.emissionMap);
  part.sampler = samplerFor(material.textureWrap, material.textureFilter);
}

GlScene::Impl::~Impl() {
  gl->makeCurrent();
  for (PartBuffers& p : parts) {
    glDeleteVertexArrays(1, &p.vao);
    const GLuint buffers[4] = {p.positions, p.normals, p.uvs, p.indices};
    glDeleteBuffers(4, buffers);
  }
  for (auto& byShading : programs)
    for (auto& byInterpolation : byShading)
      for (auto& byModel : byInterpolation)
        for (GLuint p : byModel)
          if (p) glDeleteProgram(p);
  for (const auto& [key, texture] : textures) glDeleteTextures(1, &texture);
  if (white) glDeleteTextures(1, &white);
  for (auto& byWrap : samplers)
    for (GLuint sampler : byWrap)
      if (sampler) glDeleteSamplers(1, &sampler);
  const GLuint rbs[6] = {colorRb, depthRb, idRb, idDepthRb, uvRb, resolveRb};
  glDeleteRenderbuffers(6, rbs);
  const GLuint fbos[3] = {fbo, idFbo, resolveFbo};
  glDeleteFramebuffers(3, fbos);
}

GlReference::GlReference() : impl_(std::make_unique<Impl>()) {}

GlReference::~GlReference() {
  if (impl_->display != EGL_NO_DISPLAY) {
    eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (impl_->context != EGL_NO_CONTEXT) eglDestroyContext(impl_->display, impl_->context);
    eglTerminate(impl_->display);
  }
}

const std::string& GlReference::description() const { return impl_->description; }

std::unique_ptr<GlReference> GlReference::create(std::string* whyNot, const GlOptions& options) {
  auto fail = [&](const std::string& reason) -> std::unique_ptr<GlReference> {
    if (whyNot) *whyNot = reason;
    return nullptr;
  };
  setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
  if (options.floatSampling) {
    const char* perf = std::getenv("GALLIVM_PERF");
    const std::string current = perf ? perf : "";
    if (current.find("no_aos_sampling") == std::string::npos)
      setenv("GALLIVM_PERF", (current.empty() ? "" : current + ",").append("no_aos_sampling").c_str(), 1);
  }

  const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!clientExtensions || std::string(clientExtensions).find("EGL_MESA_platform_surfaceless") == std::string::npos)
    return fail("EGL has no EGL_MESA_platform_surfaceless (is Mesa's libegl-mesa0 installed?)");
  auto getPlatformDisplay =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!getPlatformDisplay) return fail("EGL has no eglGetPlatformDisplayEXT");

  std::unique_ptr<GlReference> ref(new GlReference());
  Impl& r = *ref->impl_;
  r.options = options;
  r.display = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (r.display == EGL_NO_DISPLAY) return fail("eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA) failed");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(r.display, &major, &minor)) {
    r.display = EGL_NO_DISPLAY;
    return fail("eglInitialize failed on the surfaceless platform (no Mesa driver? install libgl1-mesa-dri)");
  }
  const std::string displayExtensions = eglQueryString(r.display, EGL_EXTENSIONS);
  if (displayExtensions.find("EGL_KHR_no_config_context") == std::string::npos ||
      displayExtensions.find("EGL_KHR_surfaceless_context") == std::string::npos)
    return fail("EGL lacks EGL_KHR_no_config_context or EGL_KHR_surfaceless_context");
  if (!eglBindAPI(EGL_OPENGL_API)) return fail("eglBindAPI(EGL_OPENGL_API) failed: no desktop OpenGL");
  const EGLint contextAttributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                      EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT, EGL_NONE};
  r.context = eglCreateContext(r.display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, contextAttributes);
  if (r.context == EGL_NO_CONTEXT) return fail("no OpenGL 3.3 compatibility-profile context");
  if (!eglMakeCurrent(r.display, EGL_NO_SURFACE, EGL_NO_SURFACE, r.context)) return fail("eglMakeCurrent failed");

  r.description = std::string(reinterpret_cast<const char*>(glGetString(GL_RENDERER))) + " / " +
                  reinterpret_cast<const char*>(glGetString(GL_VERSION));
  try {
    for (Interpolation interpolation : {Interpolation::Perspective, Interpolation::Screen}) {
      const std::string prefix = std::string("#version 330 core\n#define INTERP ") +
                                 (interpolation == Interpolation::Screen ? "noperspective" : "smooth") + "\n";
      r.idPrograms[static_cast<int>(interpolation)] =
          linkProgram({compileShader(GL_VERTEX_SHADER, prefix + kIdVertexGlsl),
                       compileShader(GL_FRAGMENT_SHADER, prefix + kIdFragmentGlsl)});
    }
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  return ref;
}

Image GlReference::render(const Scene& scene, Mode mode, const UploadOptions& options) {
  return upload(scene, mode, options)->render();
}

std::unique_ptr<GlScene> GlReference::upload(const Scene& scene, Mode mode, const UploadOptions& options) {
  std::string why;
  if (!supports(scene, mode, &why)) throw std::runtime_error(std::string(modeName(mode)) + " cannot draw this scene: " + why);
  impl_->makeCurrent();
  auto s = std::make_unique<GlScene::Impl>();
  s->gl = impl_.get();
  s->mode = mode;
  s->width = scene.image.width;
  s->height = scene.image.height;
  s->background = scene.image.background;
  s->settings = scene.render;
  s->camera = resolveCamera(scene);
  s->Ga = scene.globalAmbient;
  s->lights = resolveLights(scene, s->camera);
  s->toonEdgeNudge = options.toonEdgeNudge;

  const int materialCount = static_cast<int>(scene.materials.size());
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& object = scene.objects[o];
    for (const MeshPart& meshPart : object.parts) {
      const Mesh& mesh = *meshPart.mesh;
      const NormalMode normalMode = object.normals.value_or(scene.render.normals);
      const std::vector<glm::vec3> normals = resolveVertexNormals(mesh, normalMode);
      if (normals.size() != mesh.positions.size())
        throw Error(ErrorCode::InvalidValue, scene.sourcePath, "objects[" + std::to_string(o) + "]",
                    "normals \"file\" requested but " + object.name + " has no normals");
      // Triangles with an index out of range are skipped, as the renderer counts them degenerate.
      std::vector<std::uint32_t> indices;
      indices.reserve(mesh.indices.size());
      for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const std::uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1], i2 = mesh.indices[t + 2];
        if (i0 >= mesh.positions.size() || i1 >= mesh.positions.size() || i2 >= mesh.positions.size()) continue;
        indices.insert(indices.end(), {i0, i1, i2});
      }
      PartBuffers p;
      p.worldFromObject = object.transform.worldFromObject();
      const int m = meshPart.material;
      p.front = m >= 0 && m < materialCount ? scene.materials[m] : defaultMaterial();
      const int back = object.backMaterial.value_or(-1);
      p.back = back >= 0 && back < materialCount ? scene.materials[back] : p.front;
      p.shading = shadingOf(scene, object);
      p.lighting = lightingOf(scene, object);
      p.indexCount = static_cast<GLsizei>(indices.size());
      s->triangles += indices.size() / 3;
      p.textured = p.front.textured();
      if (p.textured) {
        if (!mesh.hasUvs())
          throw Error(ErrorCode::InvalidValue, scene.sourcePath, "objects[" + std::to_string(o) + "]",
                      object.name + " has no texture coordinates but its material \"" + p.front.name +
                          "\" has texture maps");
        s->bindMaps(p.front, scene.sourcePath, p);
      }

      glGenVertexArrays(1, &p.vao);
      glBindVertexArray(p.vao);
      glGenBuffers(1, &p.positions);
      glBindBuffer(GL_ARRAY_BUFFER, p.positions);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.positions.size() * sizeof(glm::vec3)),
                   mesh.positions.data(), GL_STATIC_DRAW);
      if (mode == Mode::FixedFunction) {
        glEnableClientState(GL_VERTEX_ARRAY);
        glVertexPointer(3, GL_FLOAT, 0, nullptr);
      }
      // Attribute 0 also feeds the coverage pass in both modes.
      glEnableVertexAttribArray(0);
      glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
      glGenBuffers(1, &p.normals);
      glBindBuffer(GL_ARRAY_BUFFER, p.normals);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(normals.size() * sizeof(glm::vec3)), normals.data(),
                   GL_STATIC_DRAW);
      if (mode == Mode::FixedFunction) {
        glEnableClientState(GL_NORMAL_ARRAY);
        glNormalPointer(GL_FLOAT, 0, nullptr);
      } else {
        glEnableVertexAttribArray(1);
        glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
      }
      if (p.textured) {
        glGenBuffers(1, &p.uvs);
        glBindBuffer(GL_ARRAY_BUFFER, p.uvs);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.uvs.size() * sizeof(glm::vec2)), mesh.uvs.data(),
                     GL_STATIC_DRAW);
        glEnableVertexAttribArray(2);
        glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
      }
      glGenBuffers(1, &p.indices);
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, p.indices);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)),
                   indices.data(), GL_STATIC_DRAW);
      glBindVertexArray(0);
      s->parts.push_back(p);

      if (mode != Mode::FixedFunction) {
        // The general program serves every lighting model (a uniform); the specialised one is built per model.
        const int model = mode == Mode::GlslSpecialized ? glslModelId(p.lighting) : 0;
        GLuint& program =
            s->programs[static_cast<int>(p.shading)][static_cast<int>(scene.render.interpolation)][model][p.textured];
        if (!program)
          program = buildShadingProgram(p.shading, scene.render.interpolation, p.textured, options.lod,
                                        mode == Mode::GlslSpecialized ? &s->lights : nullptr, p.lighting,
                                        s->settings.viewer);
      }
    }
  }

  // The framebuffers: colour RGBA8 + depth 32F for the image, RG32UI + depth for the coverage pass. Under
  // srgb the colour buffer is SRGB8_ALPHA8, so that with FRAMEBUFFER_SRGB the shader's linear result is
  // encoded when written (OpenGL 4.6 section 17.3.7).
  // With UploadOptions::samples > 1 the image's colour and depth are multisampled (OpenGL 4.6 section 14.3.1)
  // and resolved into a single-sampled colour buffer; the coverage pass stays single-sampled (the pixel
  // centre's triangle, as phong's non-colour AOVs).
  auto makeFbo = [&](GLuint& fbo, GLuint& color, GLuint& depth, GLenum colorFormat, int samples) {
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glGenRenderbuffers(1, &color);
    glBindRenderbuffer(GL_RENDERBUFFER, color);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples > 1 ? samples : 0, colorFormat, s->width, s->height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    glGenRenderbuffers(1, &depth);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples > 1 ? samples : 0, GL_DEPTH_COMPONENT32F, s->width,
                                     s->height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("incomplete framebuffer");
  };
  const GLenum colorFormat = s->settings.colorSpace == ColorSpace::Srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8;
  s->samples = std::max(options.samples, 1);
  makeFbo(s->fbo, s->colorRb, s->depthRb, colorFormat, s->samples);
  if (s->samples > 1) {
    GLint got = 0;
    glBindRenderbuffer(GL_RENDERBUFFER, s->colorRb);
    glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_SAMPLES, &got);
    if (got != s->samples)
      throw std::runtime_error("GL gives " + std::to_string(got) + " samples for " + std::to_string(s->samples) +
                               " (llvmpipe has 4 only)");
    glGenFramebuffers(1, &s->resolveFbo);
    glBindFramebuffer(GL_FRAMEBUFFER, s->resolveFbo);
    glGenRenderbuffers(1, &s->resolveRb);
    glBindRenderbuffer(GL_RENDERBUFFER, s->resolveRb);
    glRenderbufferStorage(GL_RENDERBUFFER, colorFormat, s->width, s->height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, s->resolveRb);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("incomplete resolve framebuffer");
  }
  makeFbo(s->idFbo, s->idRb, s->idDepthRb, GL_RG32UI, 1);
  glGenRenderbuffers(1, &s->uvRb);
  glBindRenderbuffer(GL_RENDERBUFFER, s->uvRb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RG32F, s->width, s->height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, s->uvRb);
  const GLenum idBuffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(2, idBuffers);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("incomplete framebuffer (ids and texture coordinates)");
  checkGl("upload");
  return std::unique_ptr<GlScene>(new GlScene(std::move(s)));
}

GlScene::GlScene(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GlScene::~GlScene() = default;
std::size_t GlScene::triangleCount() const { return impl_->triangles; }
Mode GlScene::mode() const { return impl_->mode; }

// The state both passes share: viewport, depth test LESS, culling, no dithering, no multisampling.
void GlScene::Impl::setCommonState() const {
  glViewport(0, 0, width, height);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_BLEND);
  glDisable(GL_DITHER);
  glDisable(GL_MULTISAMPLE);
  glDisable(GL_SAMPLE_SHADING);
  glDisable(GL_SAMPLE_ALPHA_TO_COVERAGE);
  glDisable(GL_SAMPLE_COVERAGE);
  glDisable(GL_DEPTH_CLAMP);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDepthRange(0.0, 1.0);
  glFrontFace(GL_CCW);
  if (settings.cull == CullMode::None) {
    glDisable(GL_CULL_FACE);
  } else {
    glEnable(GL_CULL_FACE);
    glCullFace(settings.cull == CullMode::Back ? GL_BACK : GL_FRONT);
  }
}

void GlScene::Impl::setGlslUniforms(GLuint program, const PartBuffers& part) const {
  auto loc = [&](const std::string& name) { return glGetUniformLocation(program, name.c_str()); };
  glUniformMatrix4fv(loc("uWorldFromObject"), 1, GL_FALSE, glm::value_ptr(part.worldFromObject));
  const glm::mat3 n = normalMatrix(part.worldFromObject);
  glUniformMatrix3fv(loc("uNormalWorldFromObject"), 1, GL_FALSE, glm::value_ptr(n));
  glUniformMatrix4fv(loc("uClipFromWorld"), 1, GL_FALSE, glm::value_ptr(camera.clipFromWorld));
  glUniform3fv(loc("uGa"), 1, glm::value_ptr(Ga));
  glUniform1i(loc("uModel"), glslModelId(part.lighting));
  glUniform1f(loc("uToonNudge"), toonEdgeNudge);
  glUniform1i(loc("uLocalViewer"), settings.viewer == Viewer::Local);
  glUniform1i(loc("uTwoSided"), settings.twoSided);
  glUniform3fv(loc("uEyeWorld"), 1, glm::value_ptr(camera.eyeWorld));
  glUniform3fv(loc("uBackwardWorld"), 1, glm::value_ptr(camera.backwardWorld));
  auto material = [&](const std::string& name, const Material& m) {
    glUniform3fv(loc(name + ".Ma"), 1, glm::value_ptr(m.ambient));
    glUniform3fv(loc(name + ".Md"), 1, glm::value_ptr(m.diffuse));
    glUniform3fv(loc(name + ".Ms"), 1, glm::value_ptr(m.specular));
    glUniform3fv(loc(name + ".Me"), 1, glm::value_ptr(m.emission));
    glUniform1f(loc(name + ".Msh"), m.shininess);
    glUniform1f(loc(name + ".sigma"), modelParameter(m, "sigma"));
    glUniform1f(loc(name + ".roughness"), modelParameter(m, "roughness"));
    glUniform1f(loc(name + ".f0"), modelParameter(m, "f0"));
    glUniform1f(loc(name + ".minnaert"), modelParameter(m, "minnaert"));
    glUniform1f(loc(name + ".toonBands"), modelParameter(m, "toonBands"));
    glUniform1f(loc(name + ".toonSpecularThreshold"), modelParameter(m, "toonSpecularThreshold"));
  };
  material("uFront", part.front);
  material("uBack", part.back);
  glUniform1i(loc("uLightCount"), static_cast<GLint>(lights.size()));
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const Light& l = lights[i];
    const std::string p = "uLights[" + std::to_string(i) + "].";
    glUniform1i(loc(p + "type"), l.type == LightType::Point ? 0 : l.type == LightType::Directional ? 1 : 2);
    glUniform3fv(loc(p + "position"), 1, glm::value_ptr(l.position));
    const glm::vec3 towardLight = normalizedInDouble(-l.direction);
    glUniform3fv(loc(p + "towardLight"), 1, glm::value_ptr(towardLight));
    const glm::vec3 spotDirection = normalizedInDouble(l.spotDirection);
    glUniform3fv(loc(p + "spotDirection"), 1, glm::value_ptr(spotDirection));
    // OpenGL: a cutoff of exactly 180 is no cone at all, whatever the exponent.
    glUniform1i(loc(p + "hasCone"), l.type == LightType::Spot && l.spotCutoff != 180.0f);
    glUniform1f(loc(p + "spotCosCutoff"), static_cast<float>(std::cos(l.spotCutoff * M_PI / 180.0)));
    glUniform1f(loc(p + "spotExponent"), l.spotExponent);
    glUniform3fv(loc(p + "La"), 1, glm::value_ptr(l.ambient));
    glUniform3fv(loc(p + "Ld"), 1, glm::value_ptr(l.diffuse));
    glUniform3fv(loc(p + "Ls"), 1, glm::value_ptr(l.specular));
    glUniform1f(loc(p + "kc"), l.constantAttenuation);
    glUniform1f(loc(p + "kl"), l.linearAttenuation);
    glUniform1f(loc(p + "kq"), l.quadraticAttenuation);
  }
}

void GlScene::Impl::drawGlsl() {
  for (const PartBuffers& part : parts) {
    const int model = mode == Mode::GlslSpecialized ? glslModelId(part.lighting) : 0;
    const GLuint program =
        programs[static_cast<int>(part.shading)][static_cast<int>(settings.interpolation)][model][part.textured];
    glUseProgram(program);
    setGlslUniforms(program, part);
    if (part.textured) {
      // Each part's own maps, bound for its draw.
      const char* uniforms[kMapUnits] = {"uDiffuseMap", "uAmbientMap", "uSpecularMap", "uEmissionMap"};
      for (int unit = 0; unit < kMapUnits; ++unit) {
        glUniform1i(glGetUniformLocation(program, uniforms[unit]), unit);
        glActiveTexture(GL_TEXTURE0 + unit);
        glBindTexture(GL_TEXTURE_2D, part.maps[unit]);
        glBindSampler(unit, part.maps[unit] == white ? 0 : part.sampler);
      }
    }
    glBindVertexArray(part.vao);
    glDrawElements(GL_TRIANGLES, part.indexCount, GL_UNSIGNED_INT, nullptr);
  }
  for (int unit = 0; unit < kMapUnits; ++unit) {
    glActiveTexture(GL_TEXTURE0 + unit);
    glBindTexture(GL_TEXTURE_2D, 0);
    glBindSampler(unit, 0);
  }
  glActiveTexture(GL_TEXTURE0);
  glBindVertexArray(0);
  glUseProgram(0);
}

// OpenGL 2.1 section 2.14.1 through Mesa's fixed-function vertex processing. Light positions and spot
// directions are transformed by the modelview current when glLightfv is called, so the lights are given
// with the modelview = viewFromWorld (world → eye), before any object's model matrix is multiplied in.
void GlScene::Impl::drawFixedFunction() {
  auto rgba = [](const glm::vec3& c) { return glm::vec4(c, 1.0f); };
  glUseProgram(0);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixf(glm::value_ptr(camera.clipFromView));
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixf(glm::value_ptr(camera.viewFromWorld));

  glEnable(GL_LIGHTING);
  glShadeModel(GL_SMOOTH);
  glHint(GL_PERSPECTIVE_CORRECTION_HINT, GL_NICEST);
  glEnable(GL_NORMALIZE);  // after the inverse-transpose of the modelview, as our vertex stage renormalises
  glDisable(GL_COLOR_MATERIAL);
  glDisable(GL_TEXTURE_2D);
  glDisable(GL_FOG);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, glm::value_ptr(rgba(Ga)));
  glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, settings.viewer == Viewer::Local ? GL_TRUE : GL_FALSE);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, settings.twoSided ? GL_TRUE : GL_FALSE);
  // One colour, clamped once after the whole sum: our equation (see docs/lighting.md).
  glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SINGLE_COLOR);

  for (int i = 0; i < kMaxFixedFunctionLights; ++i) glDisable(GL_LIGHT0 + i);
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const Light& l = lights[i];
    const GLenum id = GL_LIGHT0 + static_cast<GLenum>(i);
    glEnable(id);
    // w = 0: a directional light, the vector toward it; w = 1: a point or spot light at that position.
    const glm::vec4 position =
        l.type == LightType::Directional ? glm::vec4(-l.direction, 0.0f) : glm::vec4(l.position, 1.0f);
    glLightfv(id, GL_POSITION, glm::value_ptr(position));
    glLightfv(id, GL_AMBIENT, glm::value_ptr(rgba(l.ambient)));
    glLightfv(id, GL_DIFFUSE, glm::value_ptr(rgba(l.diffuse)));
    glLightfv(id, GL_SPECULAR, glm::value_ptr(rgba(l.specular)));
    const bool spot = l.type == LightType::Spot;
    glLightfv(id, GL_SPOT_DIRECTION, glm::value_ptr(spot ? l.spotDirection : glm::vec3(0, 0, -1)));
    glLightf(id, GL_SPOT_CUTOFF, spot ? l.spotCutoff : 180.0f);
    glLightf(id, GL_SPOT_EXPONENT, spot ? l.spotExponent : 0.0f);
    glLightf(id, GL_CONSTANT_ATTENUATION, l.constantAttenuation);
    glLightf(id, GL_LINEAR_ATTENUATION, l.linearAttenuation);
    glLightf(id, GL_QUADRATIC_ATTENUATION, l.quadraticAttenuation);
  }

  for (const PartBuffers& part : parts) {
    auto material = [&](GLenum face, const Material& m) {
      // Lambert is Blinn-Phong without the specular term: a black specular material.
      const glm::vec3 Ms = part.lighting == LightingModel::Lambert ? glm::vec3(0.0f) : m.specular;
      glMaterialfv(face, GL_AMBIENT, glm::value_ptr(rgba(m.ambient)));
      glMaterialfv(face, GL_DIFFUSE, glm::value_ptr(rgba(m.diffuse)));
      glMaterialfv(face, GL_SPECULAR, glm::value_ptr(rgba(Ms)));
      glMaterialfv(face, GL_EMISSION, glm::value_ptr(rgba(m.emission)));
      glMaterialf(face, GL_SHININESS, m.shininess);
    };
    material(GL_FRONT, part.front);
    material(GL_BACK, part.back);
    glLoadMatrixf(glm::value_ptr(camera.viewFromWorld * part.worldFromObject));
    glBindVertexArray(part.vao);
    glDrawElements(GL_TRIANGLES, part.indexCount, GL_UNSIGNED_INT, nullptr);
  }
  glBindVertexArray(0);
  glDisable(GL_LIGHTING);
}

Image GlScene::Impl::readColor() {
  readback.resize(static_cast<std::size_t>(width) * height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, readback.data());
  Image image;
  image.resize(width, height);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* src = &readback[static_cast<std::size_t>(height - 1 - y) * width * 4];  // GL row 0: bottom
    for (int x = 0; x < width; ++x) {
      std::uint8_t* dst = image.pixel(x, y);
      dst[0] = src[4 * x];
      dst[1] = src[4 * x + 1];
      dst[2] = src[4 * x + 2];
    }
  }
  return image;
}

Image GlScene::render() {
  Impl& s = *impl_;
  s.gl->makeCurrent();
  glBindFramebuffer(GL_FRAMEBUFFER, s.fbo);
  s.setCommonState();
  // The background is given in the output space (docs/scene-format.md): cleared without sRGB encoding, which
  // applies to the draws alone, and off again for the read-back, which then returns the stored bytes.
  glDisable(GL_FRAMEBUFFER_SRGB);
  glClearColor(s.background.r, s.background.g, s.background.b, 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (s.settings.colorSpace == ColorSpace::Srgb) glEnable(GL_FRAMEBUFFER_SRGB);
  // Multisampled: coverage and depth per sample, the fragment shader once per pixel and primitive at the
  // pixel centre (no sample shading, OpenGL 4.6 section 14.3.1.1, the centre even where it lies outside the
  // primitive, as no varying is `centroid`).
  if (s.samples > 1) glEnable(GL_MULTISAMPLE);
  if (s.mode == Mode::FixedFunction)
    s.drawFixedFunction();
  else
    s.drawGlsl();
  glDisable(GL_MULTISAMPLE);
  if (s.samples > 1) {
    // The resolve: each pixel the mean of its samples (section 18.3.2). Under srgb with FRAMEBUFFER_SRGB
    // still enabled, so that the samples are decoded to linear, averaged and encoded again (the rule phong
    // follows, render/resolve.h); with it off the stored bytes would be averaged as they are.
    glBindFramebuffer(GL_READ_FRAMEBUFFER, s.fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, s.resolveFbo);
    glBlitFramebuffer(0, 0, s.width, s.height, 0, 0, s.width, s.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, s.resolveFbo);
  }
  glDisable(GL_FRAMEBUFFER_SRGB);
  glFinish();
  Image image = s.readColor();
  checkGl("render");
  return image;
}

IdImage GlScene::renderIds() {
  Impl& s = *impl_;
  s.gl->makeCurrent();
  glBindFramebuffer(GL_FRAMEBUFFER, s.idFbo);
  s.setCommonState();
  const GLuint zero[4] = {0, 0, 0, 0};
  const GLfloat zeroUv[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  glClearBufferuiv(GL_COLOR, 0, zero);
  glClearBufferfv(GL_COLOR, 1, zeroUv);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  const GLuint program = s.gl->idPrograms[static_cast<int>(s.settings.interpolation)];
  glVertexAttrib2f(2, 0.0f, 0.0f);
  glUseProgram(program);
  glUniformMatrix4fv(glGetUniformLocation(program, "uClipFromWorld"), 1, GL_FALSE,
                     glm::value_ptr(s.camera.clipFromWorld));
  for (std::size_t i = 0; i < s.parts.size(); ++i) {
    glUniformMatrix4fv(glGetUniformLocation(program, "uWorldFromObject"), 1, GL_FALSE,
                       glm::value_ptr(s.parts[i].worldFromObject));
    glUniform1ui(glGetUniformLocation(program, "uPart"), static_cast<GLuint>(i + 1));
    glBindVertexArray(s.parts[i].vao);
    glDrawElements(GL_TRIANGLES, s.parts[i].indexCount, GL_UNSIGNED_INT, nullptr);
  }
  glBindVertexArray(0);
  glUseProgram(0);
  std::vector<GLuint> ids(static_cast<std::size_t>(s.width) * s.height * 2);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, s.width, s.height, GL_RG_INTEGER, GL_UNSIGNED_INT, ids.data());
  std::vector<GLfloat> uvs(ids.size());
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(0, 0, s.width, s.height, GL_RG, GL_FLOAT, uvs.data());
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  checkGl("renderIds");
  IdImage out;
  out.width = s.width;
  out.height = s.height;
  out.part.resize(static_cast<std::size_t>(s.width) * s.height);
  out.triangle.resize(out.part.size());
  out.u.resize(out.part.size());
  out.v.resize(out.part.size());
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const std::size_t src = (static_cast<std::size_t>(s.height - 1 - y) * s.width + x) * 2;
      const std::size_t dst = static_cast<std::size_t>(y) * s.width + x;
      out.part[dst] = ids[src];
      out.u[dst] = uvs[src];
      out.v[dst] = uvs[src + 1];
      out.triangle[dst] = ids[src + 1];
    }
  return out;
}

std::vector<float> GlScene::readDepth() {
  Impl& s = *impl_;
  s.gl->makeCurrent();
  if (s.samples > 1) throw std::runtime_error("readDepth: the scene is multisampled");
  glBindFramebuffer(GL_FRAMEBUFFER, s.fbo);
  std::vector<float> flipped(static_cast<std::size_t>(s.width) * s.height), depth(flipped.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, s.width, s.height, GL_DEPTH_COMPONENT, GL_FLOAT, flipped.data());
  checkGl("readDepth");
  for (int y = 0; y < s.height; ++y)
    std::copy_n(&flipped[static_cast<std::size_t>(s.height - 1 - y) * s.width], s.width, &depth[static_cast<std::size_t>(y) * s.width]);
  return depth;
}

void GlScene::setCamera(const Scene& scene) {
  Impl& s = *impl_;
  if (scene.image.width != s.width || scene.image.height != s.height)
    throw std::runtime_error("setCamera: the image size differs from the uploaded scene's");
  if (scene.lights.empty() && s.mode == Mode::GlslSpecialized)
    throw std::runtime_error("setCamera: a specialised program has the headlight of the first camera compiled in");
  s.camera = resolveCamera(scene);
  s.lights = resolveLights(scene, s.camera);
}

std::vector<double> GlScene::timeFrames(int frames) {
  impl_->gl->makeCurrent();
  glFinish();
  std::vector<double> ms;
  ms.reserve(static_cast<std::size_t>(frames > 0 ? frames : 0));
  for (int i = 0; i < frames; ++i) {
    const auto start = std::chrono::steady_clock::now();
    const Image image = render();
    const auto end = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(end - start).count());
  }
  return ms;
}

#endif  // PHONG_HAVE_EGL

}  // namespace phong::oracle
