// tests/conformance/scenes.h — the matrix of conformance scenes, built in code.
//
// Every feature of the scene format (docs/scene-format.md) appears in at least one scene: each shading ×
// lighting combination, point/directional/spot lights, attenuation, local/infinite viewer, emission and
// global ambient, several lights (more than 8 for GLSL), shininess 0 and 128, the culling modes, two-sided
// lighting with a back material, meshes with and without normals under each normal mode, a mesh from
// ../shared/data when present, triangles crossing the near plane, strong perspective with screen and
// perspective interpolation, orthographic projection, non-uniform and mirroring transforms.
// Images are small (160×120) so the whole suite runs in seconds.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "phong/scene.h"

namespace phong::conformance {

// Thrown by a builder whose input is missing (a mesh of ../shared/data): the test skips with the message.
struct SceneUnavailable {
  std::string why;
};

struct SceneCase {
  std::string name;             // also the test's name: letters, digits and '_'
  std::function<Scene()> build;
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
};

const std::vector<SceneCase>& sceneCases();

// Building blocks, also used by the analytic and determinism tests.
Scene baseScene(int width = 160, int height = 120);
int addMaterial(Scene& scene, const Material& material);  // returns its index
Object& addObject(Scene& scene, Mesh mesh, int material, const Transform& transform = {});

}  // namespace phong::conformance
