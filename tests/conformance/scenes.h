// tests/conformance/scenes.h — the matrix of conformance scenes, built in code.
//
// Every feature of the scene format (docs/scene-format.md) appears in at least one scene: each shading ×
// lighting combination, point/directional/spot lights, attenuation, local/infinite viewer, emission and
// global ambient, several lights (more than 8 for GLSL), shininess 0 and 128, the culling modes, two-sided
// lighting with a back material, meshes with and without normals under each normal mode, a mesh from
// ../shared/data when present, triangles crossing the near plane, strong perspective with screen and
// perspective interpolation, orthographic projection, non-uniform and mirroring transforms.
// Textured scenes (issue 19, "tex_*"): each filter × wrap mode, linear and srgb × flat, Gouraud and Phong with
// all four maps, each magnified, 1:1 and minified, perspective and screen UVs, a cube and a sphere with
// hand-made UVs, two parts with their own maps, the textured models of ../shared/data (spot, the African
// head, BoxTextured, DamagedHelmet) in each shading; and srgb without textures.
// Images are small (160×120) so the whole suite runs in seconds.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "phong/scene.h"

namespace phong::conformance {

// Thrown by a builder whose input is missing (a mesh of ../shared/data): the test skips with the message.
struct SceneUnavailable {
  std::string why;
};

// How a textured scene sees its textures, which chooses its pass criterion (image_compare.h, Criterion).
enum class TextureScale { None, Magnified, OneToOne, Minified };

struct SceneCase {
  std::string name;             // also the test's name: letters, digits and '_'
  std::function<Scene()> build;
  TextureScale texture = TextureScale::None;  // None: untextured, the default criterion
  bool fixedFunction = false;   // also compare with Mesa's fixed-function lighting (the test checks supports())
  // A deviation of Mesa's fixed-function lighting from OpenGL 2.1 section 2.14.1 that
  // tests/conformance/expected-differences.md documents with its measured numbers (our image agrees with the
  // GLSL reference and with the double-precision equation there). Empty: none, the strict criterion applies.
  // Otherwise the fixed-function comparison only checks that the deviation has not grown beyond
  // knownDeviationMaxDiff, and prints it.
  std::string knownFixedFunctionDeviation;
  int knownDeviationMaxDiff = 0;

  SceneCase(std::string name_, std::function<Scene()> build_, bool fixedFunction_ = false,
            std::string knownDeviation = {}, int knownMaxDiff = 0)
      : name(std::move(name_)), build(std::move(build_)), fixedFunction(fixedFunction_),
        knownFixedFunctionDeviation(std::move(knownDeviation)), knownDeviationMaxDiff(knownMaxDiff) {}
  SceneCase(std::string name_, std::function<Scene()> build_, TextureScale texture_)
      : name(std::move(name_)), build(std::move(build_)), texture(texture_) {}
};

const std::vector<SceneCase>& sceneCases();

// The lighting models beyond Phong, Blinn-Phong and Lambert (Oren–Nayar, Cook–Torrance, Minnaert, toon), each
// in every shading mode under a point, a directional and a spot light, every material with parameters other
// than the defaults (test_lighting_models.cpp holds them within 1/255 of Mesa).
struct ModelCase {
  std::string name;  // "model_cook_torrance_gouraud_spot": letters, digits and '_'
  LightingModel model;
  Shading shading;
  std::function<Scene()> build;
  bool textured = false;  // all four maps, magnified: compared with the oracle's exact level of detail
};
const std::vector<ModelCase>& lightingModelCases();

// Building blocks, also used by the analytic and determinism tests.
Scene baseScene(int width = 160, int height = 120);
int addMaterial(Scene& scene, const Material& material);  // returns its index
Object& addObject(Scene& scene, Mesh mesh, int material, const Transform& transform = {});

// Textured building blocks (issue 19), made in code so that every expected value is independent of the
// image decoders and of phong's primitives.
// Texels as phong::MipLevel stores them: r in the low byte, alpha 255.
std::uint32_t rgba(int r, int g, int b);
// Each texel's channels from a hash of (x, y, seed): no two neighbours alike, so a texel off by one shows.
std::shared_ptr<const Texture> noiseTexture(int width, int height, std::uint32_t seed);
// Squares of `cell` texels alternating between colours a and b.
std::shared_ptr<const Texture> checkerTexture(int width, int height, int cell, std::uint32_t a, std::uint32_t b);
// r rising left to right, g top to bottom, b falling along the diagonal: smooth, so filtering errors are small.
std::shared_ptr<const Texture> gradientTexture(int width, int height);
// A width × height rectangle in the XY plane at z = 0, centred, facing +Z, two triangles; the corner
// (−w/2, +h/2) (top-left as seen from +Z) has texture coordinate uvMin, (+w/2, −h/2) has uvMax.
Mesh texturedQuad(float width, float height, glm::vec2 uvMin = {0.0f, 0.0f}, glm::vec2 uvMax = {1.0f, 1.0f});
// The same rectangle seen exactly 1:1: an orthographic camera at +Z with one world unit per pixel, an image of
// (width + 2·border) × (height + 2·border) pixels; the quad's edges lie on pixel boundaries, so pixel
// (border + i, border + j) has its centre at texture coordinate uvMin + (uvMax − uvMin)·((i + ½)/w, (j + ½)/h).
Scene pixelExactScene(int width, int height, int border);
// A material with no light response at all: black Ma, Md, Ms, emission Me (the pixel is Me·ke).
Material emissionOnly(glm::vec3 Me = glm::vec3(1.0f));

}  // namespace phong::conformance
