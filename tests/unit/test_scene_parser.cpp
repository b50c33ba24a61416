// Tests of the scene file parser (src/io/scene_parser.cpp, docs/scene-format.md): defaults, every key into
// its field, the error code and JSON path of each kind of bad input, mesh path resolution and caching,
// material resolution, and the scene for a bare mesh file.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "phong/error.h"
#include "phong/scene_io.h"

namespace phong {
namespace {

namespace fs = std::filesystem;

std::optional<Error> errorOf(const std::string& json, const std::string& path = "test.json") {
  try {
    parseScene(json, path);
  } catch (const Error& e) {
    return e;
  }
  return std::nullopt;
}

// The index of the material called `name`, or -1.
int materialNamed(const Scene& scene, const std::string& name) {
  for (std::size_t i = 0; i < scene.materials.size(); ++i)
    if (scene.materials[i].name == name) return static_cast<int>(i);
  return -1;
}

void expectVec3(glm::vec3 actual, glm::vec3 expected) {
  EXPECT_FLOAT_EQ(actual.x, expected.x);
  EXPECT_FLOAT_EQ(actual.y, expected.y);
  EXPECT_FLOAT_EQ(actual.z, expected.z);
}

// ---- defaults and the full round trip -----------------------------------------------------------------

TEST(SceneParser, EmptyObjectGivesTheDefaults) {
  const Scene s = parseScene("{}", "empty.json");
  EXPECT_EQ(s.sourcePath, "empty.json");
  EXPECT_EQ(s.image.width, 640);
  EXPECT_EQ(s.image.height, 480);
  expectVec3(s.image.background, glm::vec3(0.0f));
  EXPECT_FALSE(s.camera.specified);
  expectVec3(s.camera.position, {0, 0, 5});
  expectVec3(s.camera.target, {0, 0, 0});
  expectVec3(s.camera.up, {0, 1, 0});
  EXPECT_EQ(s.camera.projection, Projection::Perspective);
  EXPECT_FLOAT_EQ(s.camera.fovy, 45.0f);
  EXPECT_FLOAT_EQ(s.camera.height, 2.0f);
  EXPECT_FLOAT_EQ(s.camera.near, 0.1f);
  EXPECT_FLOAT_EQ(s.camera.far, 100.0f);
  EXPECT_EQ(s.render.shading, Shading::Phong);
  EXPECT_EQ(s.render.lighting, LightingModel::Phong);
  EXPECT_EQ(s.render.interpolation, Interpolation::Perspective);
  EXPECT_EQ(s.render.viewer, Viewer::Local);
  EXPECT_EQ(s.render.cull, CullMode::Back);
  EXPECT_EQ(s.render.normals, NormalMode::Auto);
  expectVec3(s.globalAmbient, glm::vec3(0.2f));
  EXPECT_TRUE(s.lights.empty());
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, defaultMaterial().name);
  expectVec3(s.materials[0].diffuse, glm::vec3(0.8f));
  EXPECT_TRUE(s.objects.empty());
}

TEST(SceneParser, EmptyCameraIsSpecifiedWithDefaults) {
  const Scene s = parseScene(R"({"camera": {}})", "c.json");
  EXPECT_TRUE(s.camera.specified);
  expectVec3(s.camera.position, {0, 0, 5});
  EXPECT_FLOAT_EQ(s.camera.fovy, 45.0f);
}

TEST(SceneParser, EveryKeyLandsInItsField) {
  const Scene s = parseScene(R"({
    "version": 1,
    "image": {"width": 320, "height": 200, "background": [0.1, 0.2, 0.3]},
    "camera": {"position": [1, 2, 3], "target": [0, 1, 0], "up": [0, 0, 1], "projection": "orthographic",
               "fovy": 30, "height": 4.5, "near": 0.5, "far": 20},
    "render": {"shading": "gouraud", "lighting": "blinn-phong", "interpolation": "screen",
               "viewer": "infinite", "cull": "front", "normals": "angle"},
    "globalAmbient": [0.01, 0.02, 0.03],
    "lights": [
      {"type": "point", "position": [2, 3, 4], "ambient": [0.1, 0.1, 0.1], "diffuse": [0.9, 0.8, 0.7],
       "specular": [0.6, 0.5, 0.4], "constantAttenuation": 0.5, "linearAttenuation": 0.25,
       "quadraticAttenuation": 0.125},
      {"type": "directional", "direction": [-1, -1, -1], "diffuse": [1, 0, 0], "specular": [0, 1, 0]},
      {"type": "spot", "position": [0, 4, 0], "spotDirection": [0, -1, 0], "spotCutoff": 30, "spotExponent": 8},
      {}
    ],
    "materials": {
      "plastic": {"ambient": [0.2, 0.3, 0.4], "diffuse": [0.8, 0.1, 0.1], "specular": [0.5, 0.6, 0.7],
                  "shininess": 32, "emission": [0.01, 0.02, 0.03]},
      "chalk": {}
    },
    "objects": [
      {"mesh": {"primitive": "sphere", "radius": 2, "segments": 8, "rings": 4}, "material": "plastic",
       "transform": {"scale": 2, "rotate": [10, 20, 30], "translate": [4, 5, 6]},
       "shading": "flat", "lighting": "lambert", "normals": "file"},
      {"mesh": {"primitive": "cube", "size": 3}, "material": "chalk", "transform": {"scale": [1, 2, 3]}},
      {"mesh": {"primitive": "plane", "size": 5, "subdivisions": 2}},
      {"mesh": {"primitive": "torus", "R": 2, "r": 0.5, "segments": 6, "rings": 5}}
    ]
  })", "full.json");

  EXPECT_EQ(s.image.width, 320);
  EXPECT_EQ(s.image.height, 200);
  expectVec3(s.image.background, {0.1f, 0.2f, 0.3f});

  EXPECT_TRUE(s.camera.specified);
  expectVec3(s.camera.position, {1, 2, 3});
  expectVec3(s.camera.target, {0, 1, 0});
  expectVec3(s.camera.up, {0, 0, 1});
  EXPECT_EQ(s.camera.projection, Projection::Orthographic);
  EXPECT_FLOAT_EQ(s.camera.fovy, 30.0f);
  EXPECT_FLOAT_EQ(s.camera.height, 4.5f);
  EXPECT_FLOAT_EQ(s.camera.near, 0.5f);
  EXPECT_FLOAT_EQ(s.camera.far, 20.0f);

  EXPECT_EQ(s.render.shading, Shading::Gouraud);
  EXPECT_EQ(s.render.lighting, LightingModel::BlinnPhong);
  EXPECT_EQ(s.render.interpolation, Interpolation::Screen);
  EXPECT_EQ(s.render.viewer, Viewer::Infinite);
  EXPECT_EQ(s.render.cull, CullMode::Front);
  EXPECT_EQ(s.render.normals, NormalMode::Angle);
  expectVec3(s.globalAmbient, {0.01f, 0.02f, 0.03f});

  ASSERT_EQ(s.lights.size(), 4u);
  const Light& point = s.lights[0];
  EXPECT_EQ(point.type, LightType::Point);
  expectVec3(point.position, {2, 3, 4});
  expectVec3(point.ambient, glm::vec3(0.1f));
  expectVec3(point.diffuse, {0.9f, 0.8f, 0.7f});
  expectVec3(point.specular, {0.6f, 0.5f, 0.4f});
  EXPECT_FLOAT_EQ(point.constantAttenuation, 0.5f);
  EXPECT_FLOAT_EQ(point.linearAttenuation, 0.25f);
  EXPECT_FLOAT_EQ(point.quadraticAttenuation, 0.125f);
  const Light& directional = s.lights[1];
  EXPECT_EQ(directional.type, LightType::Directional);
  expectVec3(directional.direction, {-1, -1, -1});
  expectVec3(directional.diffuse, {1, 0, 0});
  expectVec3(directional.specular, {0, 1, 0});
  const Light& spot = s.lights[2];
  EXPECT_EQ(spot.type, LightType::Spot);
  expectVec3(spot.position, {0, 4, 0});
  expectVec3(spot.spotDirection, {0, -1, 0});
  EXPECT_FLOAT_EQ(spot.spotCutoff, 30.0f);
  EXPECT_FLOAT_EQ(spot.spotExponent, 8.0f);
  const Light& defaults = s.lights[3];
  EXPECT_EQ(defaults.type, LightType::Point);
  expectVec3(defaults.diffuse, glm::vec3(1.0f));
  expectVec3(defaults.specular, glm::vec3(1.0f));
  expectVec3(defaults.ambient, glm::vec3(0.0f));
  EXPECT_FLOAT_EQ(defaults.constantAttenuation, 1.0f);
  EXPECT_FLOAT_EQ(defaults.spotCutoff, 180.0f);

  // Index 0 is the default material; the scene's follow in the order they are written.
  ASSERT_EQ(s.materials.size(), 3u);
  EXPECT_EQ(s.materials[0].name, "default");
  const Material& plastic = s.materials[1];
  EXPECT_EQ(plastic.name, "plastic");
  expectVec3(plastic.ambient, {0.2f, 0.3f, 0.4f});
  expectVec3(plastic.diffuse, {0.8f, 0.1f, 0.1f});
  expectVec3(plastic.specular, {0.5f, 0.6f, 0.7f});
  expectVec3(plastic.emission, {0.01f, 0.02f, 0.03f});
  EXPECT_FLOAT_EQ(plastic.shininess, 32.0f);
  const Material& chalk = s.materials[2];
  EXPECT_EQ(chalk.name, "chalk");
  expectVec3(chalk.diffuse, glm::vec3(0.8f));
  EXPECT_FLOAT_EQ(chalk.shininess, 0.0f);

  ASSERT_EQ(s.objects.size(), 4u);
  const Object& sphere = s.objects[0];
  EXPECT_EQ(sphere.name, "sphere");
  ASSERT_EQ(sphere.parts.size(), 1u);
  ASSERT_TRUE(sphere.parts[0].mesh);
  EXPECT_GT(sphere.parts[0].mesh->triangleCount(), 0u);
  EXPECT_EQ(sphere.parts[0].material, 1);
  expectVec3(sphere.transform.scale, glm::vec3(2.0f));
  expectVec3(sphere.transform.rotateDegrees, {10, 20, 30});
  expectVec3(sphere.transform.translate, {4, 5, 6});
  EXPECT_EQ(sphere.shading, Shading::Flat);
  EXPECT_EQ(sphere.lighting, LightingModel::Lambert);
  EXPECT_EQ(sphere.normals, NormalMode::File);

  const Object& cube = s.objects[1];
  EXPECT_EQ(cube.name, "cube");
  EXPECT_EQ(cube.parts.at(0).material, 2);
  expectVec3(cube.transform.scale, {1, 2, 3});
  expectVec3(cube.transform.rotateDegrees, glm::vec3(0.0f));
  EXPECT_FALSE(cube.shading.has_value());
  EXPECT_FALSE(cube.lighting.has_value());
  EXPECT_FALSE(cube.normals.has_value());

  EXPECT_EQ(s.objects[2].name, "plane");
  EXPECT_EQ(s.objects[2].parts.at(0).material, 0);
  EXPECT_EQ(s.objects[3].name, "torus");
  EXPECT_EQ(s.objects[3].parts.at(0).material, 0);
}

TEST(SceneParser, LimitsThatAreAllowed) {
  const Scene s = parseScene(R"({
    "image": {"width": 16384, "height": 1.0},
    "camera": {"fovy": 179.5, "near": 1e-6, "far": 1e6},
    "lights": [{"type": "spot", "spotCutoff": 180, "spotExponent": 128},
               {"type": "spot", "spotCutoff": 0, "spotExponent": 0},
               {"type": "spot", "spotCutoff": 90},
               {"constantAttenuation": 0, "linearAttenuation": 1}],
    "materials": {"very shiny": {"shininess": 1000}},
    "objects": [{"mesh": {"primitive": "sphere", "segments": 3, "rings": 2}, "material": "very shiny",
                 "transform": {"scale": -1}},
                {"mesh": {"primitive": "torus", "segments": 3, "rings": 3}},
                {"mesh": {"primitive": "plane", "subdivisions": 1}}]
  })", "limits.json");
  EXPECT_EQ(s.image.width, 16384);
  EXPECT_EQ(s.image.height, 1);
  EXPECT_EQ(s.objects.at(0).parts.at(0).material, 1);
  expectVec3(s.objects[0].transform.scale, glm::vec3(-1.0f));
}

TEST(SceneParser, IdenticalPrimitivesShareOneMesh) {
  const Scene s = parseScene(R"({"objects": [
    {"mesh": {"primitive": "sphere", "radius": 1}},
    {"mesh": {"primitive": "sphere"}},
    {"mesh": {"primitive": "sphere", "radius": 2}}]})", "p.json");
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.objects[0].parts[0].mesh.get(), s.objects[1].parts[0].mesh.get());
  EXPECT_NE(s.objects[0].parts[0].mesh.get(), s.objects[2].parts[0].mesh.get());
}

TEST(SceneParser, ByteOrderMarkAndWhitespaceAreFine) {
  EXPECT_NO_THROW(parseScene("\xEF\xBB\xBF { }\n", "bom.json"));
}

TEST(SceneParser, DemoSceneParses) {
  const Scene s = loadSceneFile(PHONG_SOURCE_DIR "/scenes/demo.json");
  EXPECT_EQ(s.sourcePath, PHONG_SOURCE_DIR "/scenes/demo.json");
  EXPECT_TRUE(s.camera.specified);
  EXPECT_EQ(s.image.width, 960);
  EXPECT_EQ(s.lights.size(), 2u);
  EXPECT_EQ(s.materials.size(), 6u);  // the default and five of its own
  ASSERT_EQ(s.objects.size(), 7u);
  for (const Object& o : s.objects) {
    ASSERT_EQ(o.parts.size(), 1u);
    EXPECT_GT(o.parts[0].mesh->triangleCount(), 0u);
    EXPECT_GT(o.parts[0].material, 0);
  }
  const Scene built = demoScene();
  EXPECT_EQ(built.objects.size(), s.objects.size());
}

// ---- errors: code and JSON path -----------------------------------------------------------------------

struct ErrorCase {
  const char* json;
  ErrorCode code;
  const char* where;
};

void expectErrors(std::initializer_list<ErrorCase> cases) {
  for (const ErrorCase& c : cases) {
    SCOPED_TRACE(c.json);
    const std::optional<Error> e = errorOf(c.json);
    ASSERT_TRUE(e.has_value()) << "no error";
    EXPECT_EQ(errorCodeName(e->code()), std::string(errorCodeName(c.code))) << e->what();
    EXPECT_EQ(e->where(), c.where) << e->what();
    EXPECT_EQ(e->file(), "test.json");
  }
}

TEST(SceneParserErrors, UnknownKeysAtEveryDepth) {
  expectErrors({
      {R"({"fov": 45})", ErrorCode::UnknownKey, "fov"},
      {R"({"camera": {"fov": 45}})", ErrorCode::UnknownKey, "camera.fov"},
      {R"({"image": {"depth": 8}})", ErrorCode::UnknownKey, "image.depth"},
      {R"({"render": {"shade": "flat"}})", ErrorCode::UnknownKey, "render.shade"},
      {R"({"lights": [{}, {"difuse": [1, 1, 1]}]})", ErrorCode::UnknownKey, "lights[1].difuse"},
      {R"({"materials": {"red": {"shine": 3}}})", ErrorCode::UnknownKey, "materials.red.shine"},
      {R"({"materials": {"a b": {"shine": 3}}})", ErrorCode::UnknownKey, R"(materials["a b"].shine)"},
      {R"({"objects": [{"mesh": {"primitive": "cube"}, "transform": {"rotation": [0, 0, 0]}}]})",
       ErrorCode::UnknownKey, "objects[0].transform.rotation"},
      {R"({"objects": [{"mesh": {"primitive": "sphere", "radiuss": 1}}]})", ErrorCode::UnknownKey,
       "objects[0].mesh.radiuss"},
      {R"({"objects": [{"mesh": {"primitive": "cube", "segments": 3}}]})", ErrorCode::UnknownKey,
       "objects[0].mesh.segments"},
      {R"({"objects": [{"mesh": {"primitive": "cube"}, "name": "box"}]})", ErrorCode::UnknownKey,
       "objects[0].name"},
      // A key of another light type would be ignored, so it is refused too.
      {R"({"lights": [{"type": "point", "direction": [0, 0, -1]}]})", ErrorCode::UnknownKey,
       "lights[0].direction"},
      {R"({"lights": [{"type": "spot", "direction": [0, 0, -1]}]})", ErrorCode::UnknownKey,
       "lights[0].direction"},
      {R"({"lights": [{"type": "directional", "position": [0, 0, 1]}]})", ErrorCode::UnknownKey,
       "lights[0].position"},
      {R"({"lights": [{"type": "directional", "constantAttenuation": 1}]})", ErrorCode::UnknownKey,
       "lights[0].constantAttenuation"},
      {R"({"lights": [{"spotCutoff": 30}]})", ErrorCode::UnknownKey, "lights[0].spotCutoff"},
  });
}

TEST(SceneParserErrors, UnknownKeySuggestsTheNearestKey) {
  const std::optional<Error> e = errorOf(R"({"lights": [{"difuse": [1, 1, 1]}]})");
  ASSERT_TRUE(e.has_value());
  EXPECT_NE(e->message().find("diffuse"), std::string::npos) << e->message();
  EXPECT_EQ(std::string(e->what()).rfind("test.json: lights[0].difuse: ", 0), 0u) << e->what();
}

TEST(SceneParserErrors, WrongTypes) {
  expectErrors({
      {"[]", ErrorCode::JsonType, ""},
      {"42", ErrorCode::JsonType, ""},
      {R"({"camera": {"fovy": "45"}})", ErrorCode::JsonType, "camera.fovy"},
      {R"({"camera": []})", ErrorCode::JsonType, "camera"},
      {R"({"camera": {"projection": 1}})", ErrorCode::JsonType, "camera.projection"},
      {R"({"image": {"width": true}})", ErrorCode::JsonType, "image.width"},
      {R"({"image": {"background": [0, 0]}})", ErrorCode::JsonType, "image.background"},
      {R"({"image": {"background": [0, 0, 0, 0]}})", ErrorCode::JsonType, "image.background"},
      {R"({"image": {"background": [0, "1", 0]}})", ErrorCode::JsonType, "image.background[1]"},
      {R"({"image": {"background": 0.5}})", ErrorCode::JsonType, "image.background"},
      {R"({"globalAmbient": null})", ErrorCode::JsonType, "globalAmbient"},
      {R"({"lights": {}})", ErrorCode::JsonType, "lights"},
      {R"({"lights": [1]})", ErrorCode::JsonType, "lights[0]"},
      {R"({"lights": [{"type": 2}]})", ErrorCode::JsonType, "lights[0].type"},
      {R"({"materials": []})", ErrorCode::JsonType, "materials"},
      {R"({"materials": {"m": 1}})", ErrorCode::JsonType, "materials.m"},
      {R"({"objects": {}})", ErrorCode::JsonType, "objects"},
      {R"({"objects": [{"mesh": 5}]})", ErrorCode::JsonType, "objects[0].mesh"},
      {R"({"objects": [{"mesh": "a.obj", "material": 1}]})", ErrorCode::JsonType, "objects[0].material"},
      {R"({"objects": [{"mesh": {"primitive": "cube"}, "transform": {"scale": "big"}}]})",
       ErrorCode::JsonType, "objects[0].transform.scale"},
      {R"({"objects": [{"mesh": {"primitive": "cube"}, "transform": {"translate": [0, 0]}}]})",
       ErrorCode::JsonType, "objects[0].transform.translate"},
      {R"({"version": "1"})", ErrorCode::JsonType, "version"},
  });
  const std::optional<Error> e = errorOf(R"({"camera": {"fovy": "45"}})");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->message(), "expected a number, got a string");
}

TEST(SceneParserErrors, ImageSize) {
  expectErrors({
      {R"({"image": {"width": 0}})", ErrorCode::InvalidValue, "image.width"},
      {R"({"image": {"width": -1}})", ErrorCode::InvalidValue, "image.width"},
      {R"({"image": {"width": 1.5}})", ErrorCode::InvalidValue, "image.width"},
      {R"({"image": {"width": 16385}})", ErrorCode::InvalidValue, "image.width"},
      {R"({"image": {"width": 1e12}})", ErrorCode::InvalidValue, "image.width"},
      {R"({"image": {"height": 0}})", ErrorCode::InvalidValue, "image.height"},
  });
}

TEST(SceneParserErrors, Camera) {
  expectErrors({
      {R"({"camera": {"fovy": 0}})", ErrorCode::InvalidValue, "camera.fovy"},
      {R"({"camera": {"fovy": 180}})", ErrorCode::InvalidValue, "camera.fovy"},
      {R"({"camera": {"fovy": -10}})", ErrorCode::InvalidValue, "camera.fovy"},
      {R"({"camera": {"near": 0}})", ErrorCode::InvalidValue, "camera.near"},
      {R"({"camera": {"near": -1}})", ErrorCode::InvalidValue, "camera.near"},
      {R"({"camera": {"near": 10, "far": 5}})", ErrorCode::InvalidValue, "camera.near"},
      {R"({"camera": {"near": 5, "far": 5}})", ErrorCode::InvalidValue, "camera.near"},
      {R"({"camera": {"far": 0.05}})", ErrorCode::InvalidValue, "camera.far"},
      {R"({"camera": {"projection": "orthographic", "height": 0}})", ErrorCode::InvalidValue,
       "camera.height"},
      {R"({"camera": {"projection": "fisheye"}})", ErrorCode::InvalidValue, "camera.projection"},
      {R"({"camera": {"position": [1, 1, 1], "target": [1, 1, 1]}})", ErrorCode::InvalidValue,
       "camera.target"},
      {R"({"camera": {"position": [0, 0, 0]}})", ErrorCode::InvalidValue, "camera.position"},
      {R"({"camera": {"up": [0, 0, 2]}})", ErrorCode::InvalidValue, "camera.up"},
      {R"({"camera": {"up": [0, 0, 0]}})", ErrorCode::InvalidValue, "camera.up"},
      {R"({"camera": {"position": [0, 5, 0]}})", ErrorCode::InvalidValue, "camera.position"},
  });
}

TEST(SceneParserErrors, EnumValuesListTheAllowedOnes) {
  expectErrors({
      {R"({"render": {"shading": "smooth"}})", ErrorCode::InvalidValue, "render.shading"},
      {R"({"render": {"lighting": "blinn"}})", ErrorCode::InvalidValue, "render.lighting"},
      {R"({"render": {"interpolation": "linear"}})", ErrorCode::InvalidValue, "render.interpolation"},
      {R"({"render": {"viewer": "far"}})", ErrorCode::InvalidValue, "render.viewer"},
      {R"({"render": {"cull": "both"}})", ErrorCode::InvalidValue, "render.cull"},
      {R"({"render": {"normals": "smooth"}})", ErrorCode::InvalidValue, "render.normals"},
      {R"({"render": {"shading": "Phong"}})", ErrorCode::InvalidValue, "render.shading"},
      {R"({"lights": [{"type": "area"}]})", ErrorCode::InvalidValue, "lights[0].type"},
      {R"({"objects": [{"mesh": {"primitive": "cone"}}]})", ErrorCode::InvalidValue,
       "objects[0].mesh.primitive"},
      {R"({"objects": [{"mesh": {"primitive": "cube"}, "shading": "none"}]})", ErrorCode::InvalidValue,
       "objects[0].shading"},
  });
  const std::optional<Error> e = errorOf(R"({"render": {"shading": "smooth"}})");
  ASSERT_TRUE(e.has_value());
  for (const char* name : {"flat", "gouraud", "phong", "smooth"})
    EXPECT_NE(e->message().find(name), std::string::npos) << e->message();
}

TEST(SceneParserErrors, Lights) {
  expectErrors({
      {R"({"lights": [{"constantAttenuation": 0}]})", ErrorCode::InvalidValue,
       "lights[0].constantAttenuation"},
      {R"({"lights": [{"type": "spot", "constantAttenuation": 0, "linearAttenuation": 0,
                       "quadraticAttenuation": 0}]})",
       ErrorCode::InvalidValue, "lights[0].constantAttenuation"},
      {R"({"lights": [{"constantAttenuation": -1}]})", ErrorCode::InvalidValue,
       "lights[0].constantAttenuation"},
      {R"({"lights": [{"linearAttenuation": -0.1}]})", ErrorCode::InvalidValue,
       "lights[0].linearAttenuation"},
      {R"({"lights": [{"quadraticAttenuation": -2}]})", ErrorCode::InvalidValue,
       "lights[0].quadraticAttenuation"},
      {R"({"lights": [{"type": "spot", "spotCutoff": 90.5}]})", ErrorCode::InvalidValue,
       "lights[0].spotCutoff"},
      {R"({"lights": [{"type": "spot", "spotCutoff": -1}]})", ErrorCode::InvalidValue,
       "lights[0].spotCutoff"},
      {R"({"lights": [{"type": "spot", "spotCutoff": 179}]})", ErrorCode::InvalidValue,
       "lights[0].spotCutoff"},
      {R"({"lights": [{"type": "spot", "spotExponent": 129}]})", ErrorCode::InvalidValue,
       "lights[0].spotExponent"},
      {R"({"lights": [{"type": "spot", "spotExponent": -1}]})", ErrorCode::InvalidValue,
       "lights[0].spotExponent"},
      {R"({"lights": [{"type": "spot", "spotDirection": [0, 0, 0]}]})", ErrorCode::InvalidValue,
       "lights[0].spotDirection"},
      {R"({"lights": [{}, {"type": "directional", "direction": [0, 0, 0]}]})", ErrorCode::InvalidValue,
       "lights[1].direction"},
      {R"({"lights": [{"diffuse": [1, 1, 1e39]}]})", ErrorCode::InvalidValue, "lights[0].diffuse[2]"},
  });
}

TEST(SceneParserErrors, MaterialsAndObjects) {
  expectErrors({
      {R"({"materials": {"m": {"shininess": -1}}})", ErrorCode::InvalidValue, "materials.m.shininess"},
      {R"({"objects": [{"mesh": {"primitive": "cube"}, "material": "gold"}]})", ErrorCode::UnknownMaterial,
       "objects[0].material"},
      {R"({"materials": {"gold": {}}, "objects": [{"mesh": {"primitive": "cube"}}, {"mesh": {"primitive": "cube"},
          "material": "Gold"}]})",
       ErrorCode::UnknownMaterial, "objects[1].material"},
      {R"({"objects": [{}]})", ErrorCode::InvalidValue, "objects[0]"},
      {R"({"objects": [{"mesh": ""}]})", ErrorCode::InvalidValue, "objects[0].mesh"},
      {R"({"objects": [{"mesh": {"radius": 1}}]})", ErrorCode::InvalidValue, "objects[0].mesh"},
      {R"({"objects": [{"mesh": {"primitive": "cube"}, "transform": {"scale": 0}}]})",
       ErrorCode::InvalidValue, "objects[0].transform.scale"},
      {R"({"objects": [{"mesh": {"primitive": "cube"}, "transform": {"scale": [1, 0, 1]}}]})",
       ErrorCode::InvalidValue, "objects[0].transform.scale"},
      {R"({"objects": [{"mesh": {"primitive": "cube"}, "transform": {"scale": 1e40}}]})",
       ErrorCode::InvalidValue, "objects[0].transform.scale"},
      {R"({"version": 2})", ErrorCode::InvalidValue, "version"},
  });
}

TEST(SceneParserErrors, PrimitiveSizesAndCounts) {
  expectErrors({
      {R"({"objects": [{"mesh": {"primitive": "sphere", "radius": 0}}]})", ErrorCode::InvalidValue,
       "objects[0].mesh.radius"},
      {R"({"objects": [{"mesh": {"primitive": "sphere", "segments": 2}}]})", ErrorCode::InvalidValue,
       "objects[0].mesh.segments"},
      {R"({"objects": [{"mesh": {"primitive": "sphere", "rings": 1}}]})", ErrorCode::InvalidValue,
       "objects[0].mesh.rings"},
      {R"({"objects": [{"mesh": {"primitive": "sphere", "segments": 3.5}}]})", ErrorCode::InvalidValue,
       "objects[0].mesh.segments"},
      {R"({"objects": [{"mesh": {"primitive": "cube", "size": -1}}]})", ErrorCode::InvalidValue,
       "objects[0].mesh.size"},
      {R"({"objects": [{"mesh": {"primitive": "plane", "size": 0}}]})", ErrorCode::InvalidValue,
       "objects[0].mesh.size"},
      {R"({"objects": [{"mesh": {"primitive": "plane", "subdivisions": 0}}]})", ErrorCode::InvalidValue,
       "objects[0].mesh.subdivisions"},
      {R"({"objects": [{"mesh": {"primitive": "torus", "R": 0}}]})", ErrorCode::InvalidValue,
       "objects[0].mesh.R"},
      {R"({"objects": [{"mesh": {"primitive": "torus", "r": -0.1}}]})", ErrorCode::InvalidValue,
       "objects[0].mesh.r"},
      {R"({"objects": [{"mesh": {"primitive": "torus", "segments": 2}}]})", ErrorCode::InvalidValue,
       "objects[0].mesh.segments"},
      {R"({"objects": [{"mesh": {"primitive": "torus", "rings": 2}}]})", ErrorCode::InvalidValue,
       "objects[0].mesh.rings"},
      // Counts a hostile file could use to exhaust memory.
      {R"({"objects": [{"mesh": {"primitive": "sphere", "segments": 5000, "rings": 5000}}]})",
       ErrorCode::InvalidValue, "objects[0].mesh"},
      {R"({"objects": [{"mesh": {"primitive": "plane", "subdivisions": 100000}}]})", ErrorCode::InvalidValue,
       "objects[0].mesh"},
      {R"({"objects": [{"mesh": {"primitive": "torus", "segments": 2000000000, "rings": 2000000000}}]})",
       ErrorCode::InvalidValue, "objects[0].mesh"},
      {R"({"objects": [{"mesh": {"primitive": "sphere", "segments": 1e30}}]})", ErrorCode::InvalidValue,
       "objects[0].mesh.segments"},
      {R"({"objects": [{"mesh": {"primitive": "sphere", "segments": 4000, "rings": 3000}},
                       {"mesh": {"primitive": "sphere", "segments": 4000, "rings": 3001}},
                       {"mesh": {"primitive": "sphere", "segments": 4000, "rings": 3002}}]})",
       ErrorCode::InvalidValue, "objects[2].mesh"},
  });
}

TEST(SceneParserErrors, DuplicateKeys) {
  expectErrors({
      {R"({"camera": {"fovy": 30, "fovy": 60}})", ErrorCode::InvalidValue, "camera.fovy"},
      {R"({"lights": [{}, {"diffuse": [1, 1, 1], "diffuse": [0, 0, 0]}]})", ErrorCode::InvalidValue,
       "lights[1].diffuse"},
      {R"({"image": {}, "image": {}})", ErrorCode::InvalidValue, "image"},
  });
}

TEST(SceneParserErrors, SyntaxErrorsGiveLineAndColumn) {
  expectErrors({
      {"{\n  \"image\": {\"width\": 10,}\n}", ErrorCode::JsonSyntax, "2:25"},
      {"{\"a\": tru}", ErrorCode::JsonSyntax, "1:10"},
      {"{} x", ErrorCode::JsonSyntax, "1:4"},
      {"{\n\n  \"é\": 1 2}", ErrorCode::JsonSyntax, "3:10"},  // columns count characters, not bytes
      {"{\"image\": {", ErrorCode::JsonSyntax, "1:12"},
      {"{\"a\": 1e999}", ErrorCode::JsonSyntax, "1:7"},
  });
  const std::optional<Error> e = errorOf("{\"a\": tru}");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(std::string(e->what()).rfind("test.json:1:10: ", 0), 0u) << e->what();
}

TEST(SceneParserErrors, EmptyAndGarbageInput) {
  for (const char* text :
       {"", "   \n\t", "\xFF\xFE\x00\x01", "{\"a\xFF\": 1}", "PK\x03\x04", "{\"a\":\"\xC3\"}"}) {
    SCOPED_TRACE(text);
    const std::optional<Error> e = errorOf(text);
    ASSERT_TRUE(e.has_value());
    EXPECT_EQ(e->code(), ErrorCode::JsonSyntax) << e->what();
    EXPECT_EQ(e->file(), "test.json");
    for (char c : std::string(e->what())) EXPECT_TRUE(c >= 0x20 && c < 0x7F) << e->what();
  }
}

TEST(SceneParserErrors, DeepNestingIsRefused) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::optional<Error> e = errorOf(deep);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->code(), ErrorCode::JsonSyntax);
  EXPECT_EQ(e->where(), "1:65");  // the 65th bracket is one level too deep

  const std::string nested =
      "{\"objects\": [{\"mesh\": " + std::string(70, '[') + std::string(70, ']') + "}]}";
  const std::optional<Error> e2 = errorOf(nested);
  ASSERT_TRUE(e2.has_value());
  EXPECT_EQ(e2->code(), ErrorCode::JsonSyntax);

  // Sixty-four levels are fine as JSON (the scene format then rejects the value's type).
  const std::string ok = "{\"objects\": [{\"mesh\": " + std::string(61, '[') + std::string(61, ']') + "}]}";
  const std::optional<Error> e3 = errorOf(ok);
  ASSERT_TRUE(e3.has_value());
  EXPECT_EQ(e3->code(), ErrorCode::JsonType);
  EXPECT_EQ(e3->where(), "objects[0].mesh");
}

TEST(SceneParserErrors, EveryErrorNamesTheSceneFileAsGiven) {
  const std::optional<Error> e = errorOf(R"({"camera": {"fovy": 0}})", "dir/../my scene.json");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file(), "dir/../my scene.json");
  EXPECT_EQ(std::string(e->what()).rfind("dir/../my scene.json: camera.fovy: ", 0), 0u) << e->what();
}

// ---- files on disk ------------------------------------------------------------------------------------

// A fresh directory under the system's temp directory, removed afterwards.
class SceneFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    dir_ = fs::temp_directory_path() /
           ("phong-scene-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::create_directories(dir_ / "meshes");
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_ / "locked.json", fs::perms::owner_all, ec);
    fs::remove_all(dir_, ec);
  }

  std::string write(const std::string& relative, const std::string& text) const {
    const fs::path p = dir_ / relative;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

  // A triangle with the material `material` from `library`, or none.
  std::string writeTriangle(const std::string& relative, const std::string& library = "",
                            const std::string& material = "") const {
    std::string obj;
    if (!library.empty()) obj += "mtllib " + library + "\n";
    if (!material.empty()) obj += "usemtl " + material + "\n";
    obj += "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    return write(relative, obj);
  }

  fs::path dir_;
};

TEST_F(SceneFiles, MissingAndUnreadableSceneFiles) {
  const std::string missing = (dir_ / "nope.json").string();
  try {
    loadSceneFile(missing);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileNotFound);
    EXPECT_EQ(e.file(), missing);
  }
  try {
    loadSceneFile(dir_.string());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileUnreadable);
    EXPECT_EQ(e.file(), dir_.string());
  }
  if (::geteuid() != 0) {  // root reads any file
    const std::string locked = write("locked.json", "{}");
    fs::permissions(locked, fs::perms::none);
    try {
      loadSceneFile(locked);
      FAIL() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::FileUnreadable);
      EXPECT_EQ(e.file(), locked);
    }
  }
}

TEST_F(SceneFiles, SyntaxErrorInAFileNamesTheFile) {
  const std::string path = write("bad.json", "{\n  \"camera\": {\"fovy\": 45,,}\n}\n");
  try {
    loadSceneFile(path);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::JsonSyntax);
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.where(), "2:25");
  }
}

TEST_F(SceneFiles, MeshPathsAreRelativeToTheSceneFile) {
  writeTriangle("meshes/tri.obj");
  const std::string scene = write("scene.json", R"({"objects": [{"mesh": "meshes/tri.obj"}]})");
  const Scene s = loadSceneFile(scene);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].name, "meshes/tri.obj");
  ASSERT_EQ(s.objects[0].parts.size(), 1u);
  EXPECT_EQ(s.objects[0].parts[0].mesh->positions.size(), 3u);
  EXPECT_EQ(s.objects[0].parts[0].mesh->triangleCount(), 1u);
  EXPECT_EQ(s.objects[0].parts[0].material, 0);  // the file gives none

  // parseScene resolves against its `path` argument in the same way; absolute paths stay as they are.
  EXPECT_EQ(parseScene(R"({"objects": [{"mesh": "meshes/tri.obj"}]})", scene).objects.size(), 1u);
  const std::string absolute = (dir_ / "meshes" / "tri.obj").string();
  EXPECT_EQ(
      parseScene(R"({"objects": [{"mesh": ")" + absolute + R"("}]})", "elsewhere/s.json").objects.size(), 1u);
}

TEST_F(SceneFiles, TheSameMeshFileLoadsOnce) {
  writeTriangle("meshes/tri.obj", "tri.mtl", "red");
  write("meshes/tri.mtl", "newmtl red\nKd 1 0 0\n");
  const Scene s = loadSceneFile(write("scene.json", R"({"objects": [
      {"mesh": "meshes/tri.obj"}, {"mesh": "./meshes/../meshes/tri.obj"}, {"mesh": "meshes/tri.obj"}]})"));
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.objects[0].parts.at(0).mesh.get(), s.objects[1].parts.at(0).mesh.get());
  EXPECT_EQ(s.objects[0].parts.at(0).mesh.get(), s.objects[2].parts.at(0).mesh.get());
  // The file's materials are appended once, not once per use.
  EXPECT_EQ(std::count_if(s.materials.begin(), s.materials.end(),
                          [](const Material& m) { return m.name == "meshes/tri.obj:red"; }),
            1);
}

TEST_F(SceneFiles, MaterialResolution) {
  writeTriangle("meshes/red.obj", "red.mtl", "red");
  write("meshes/red.mtl", "newmtl red\nKa 0.1 0 0\nKd 1 0 0\nKs 0.5 0.5 0.5\nNs 20\n");
  writeTriangle("meshes/bare.obj");
  const Scene s = loadSceneFile(write("scene.json", R"({
    "materials": {"plastic": {"diffuse": [0, 0, 1]}},
    "objects": [
      {"mesh": "meshes/red.obj"},
      {"mesh": "meshes/red.obj", "material": "plastic"},
      {"mesh": "meshes/bare.obj"},
      {"mesh": "meshes/bare.obj", "material": "plastic"}
    ]})"));
  // 0 default, 1 plastic, then the mesh file's own.
  EXPECT_EQ(s.materials[0].name, "default");
  EXPECT_EQ(s.materials.at(1).name, "plastic");
  const int red = materialNamed(s, "meshes/red.obj:red");
  ASSERT_GT(red, 1);
  expectVec3(s.materials[red].ambient, {0.1f, 0, 0});
  expectVec3(s.materials[red].diffuse, {1, 0, 0});
  expectVec3(s.materials[red].specular, glm::vec3(0.5f));

  ASSERT_EQ(s.objects.size(), 4u);
  EXPECT_EQ(s.objects[0].parts.at(0).material, red);  // the file's material
  EXPECT_EQ(s.objects[1].parts.at(0).material, 1);    // the object's "material" wins
  EXPECT_EQ(s.objects[2].parts.at(0).material, 0);    // neither: the default
  EXPECT_EQ(s.objects[3].parts.at(0).material, 1);
}

TEST_F(SceneFiles, PerObjectOverrides) {
  writeTriangle("meshes/tri.obj");
  const Scene s = loadSceneFile(write("scene.json", R"({"render": {"shading": "phong"}, "objects": [
      {"mesh": "meshes/tri.obj", "shading": "gouraud", "lighting": "blinn-phong", "normals": "area"},
      {"mesh": "meshes/tri.obj", "normals": "average"},
      {"mesh": "meshes/tri.obj"}]})"));
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.objects[0].shading, Shading::Gouraud);
  EXPECT_EQ(s.objects[0].lighting, LightingModel::BlinnPhong);
  EXPECT_EQ(s.objects[0].normals, NormalMode::Area);
  EXPECT_FALSE(s.objects[1].shading.has_value());
  EXPECT_EQ(s.objects[1].normals, NormalMode::Average);
  EXPECT_FALSE(s.objects[2].shading || s.objects[2].lighting || s.objects[2].normals);
  EXPECT_EQ(s.render.shading, Shading::Phong);
}

TEST_F(SceneFiles, MissingMeshNamesTheSceneAndTheObject) {
  writeTriangle("meshes/tri.obj");
  const std::string scene = write("scene.json", R"({"objects": [
      {"mesh": "meshes/tri.obj"}, {"mesh": {"primitive": "cube"}}, {"mesh": "meshes/bunny.obj"}]})");
  try {
    loadSceneFile(scene);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileNotFound);
    EXPECT_EQ(e.file(), scene);
    EXPECT_EQ(e.where(), "objects[2].mesh");
    EXPECT_NE(e.message().find((dir_ / "meshes" / "bunny.obj").string()), std::string::npos) << e.what();
  }
}

// Issue 15: a mesh path that names a directory is the scene's mistake, reported like every other one.
TEST_F(SceneFiles, AMeshPathThatIsADirectoryNamesTheSceneAndTheKey) {
  const std::string scene = write("scene.json", R"({"objects": [{"mesh": {"primitive": "cube"}}, {"mesh": "."}]})");
  try {
    loadSceneFile(scene);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileUnreadable);
    EXPECT_EQ(e.file(), scene);
    EXPECT_EQ(e.where(), "objects[1].mesh");
    EXPECT_EQ(std::string(e.what()), scene + ": objects[1].mesh: \".\" is a directory, not a mesh file");
  }
  const std::string nested = write("nested.json", R"({"objects": [{"mesh": "meshes"}]})");
  try {
    loadSceneFile(nested);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), nested + ": objects[0].mesh: \"meshes\" is a directory, not a mesh file");
  }
}

TEST_F(SceneFiles, ABrokenMeshFileReportsItself) {
  const std::string mesh = write("meshes/empty.obj", "v 0 0 0\n");  // no triangles
  const std::string scene = write("scene.json", R"({"objects": [{"mesh": "meshes/empty.obj"}]})");
  try {
    loadSceneFile(scene);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::MeshLoad) << e.what();
    EXPECT_NE(e.file().find("empty.obj"), std::string::npos) << e.what();
  }
}

TEST_F(SceneFiles, JsonErrorsComeBeforeAnyMeshIsLoaded) {
  // objects[0] names a missing mesh, but the typo in objects[1] is what gets reported.
  const std::string scene = write("scene.json", R"({"objects": [
      {"mesh": "meshes/missing.obj"}, {"mesh": {"primitive": "cube"}, "materal": "x"}]})");
  try {
    loadSceneFile(scene);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::UnknownKey);
    EXPECT_EQ(e.where(), "objects[1].materal");
  }
}

TEST_F(SceneFiles, BareMeshGetsGreyPlasticAndAThreePointRig) {
  // A triangle spanning (0,0,0)–(10,10,0): centre (5,5,0), bounding radius 5·√2.
  const std::string mesh = write("big.obj", "v 0 0 0\nv 10 0 0\nv 0 10 0\nf 1 2 3\n");
  const Scene s = sceneForMeshFile(mesh);
  EXPECT_EQ(s.sourcePath, mesh);
  EXPECT_FALSE(s.camera.specified);
  EXPECT_EQ(s.image.width, 640);
  EXPECT_EQ(s.image.height, 480);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].name, mesh);
  ASSERT_EQ(s.objects[0].parts.size(), 1u);
  const Material& m = s.materials.at(s.objects[0].parts[0].material);
  expectVec3(m.ambient, glm::vec3(0.2f));
  expectVec3(m.diffuse, glm::vec3(0.7f));
  expectVec3(m.specular, glm::vec3(0.35f));
  EXPECT_FLOAT_EQ(m.shininess, 32.0f);
  EXPECT_EQ(s.materials[0].name, "default");

  ASSERT_EQ(s.lights.size(), 3u);
  const glm::vec3 centre(5, 5, 0);
  for (const Light& l : s.lights) {
    EXPECT_EQ(l.type, LightType::Point);
    EXPECT_FLOAT_EQ(l.constantAttenuation, 1.0f);
    EXPECT_FLOAT_EQ(l.linearAttenuation, 0.0f);
    EXPECT_FLOAT_EQ(l.quadraticAttenuation, 0.0f);
    EXPECT_GT(glm::length(l.position - centre), 5.0f * std::sqrt(2.0f));  // outside the bounding sphere
  }
  const Light &key = s.lights[0], &fill = s.lights[1], &back = s.lights[2];
  EXPECT_LT(key.position.x, centre.x);  // key: front-left-above
  EXPECT_GT(key.position.y, centre.y);
  EXPECT_GT(key.position.z, centre.z);
  EXPECT_GT(key.diffuse.r, key.diffuse.b);  // warm
  EXPECT_GT(fill.position.x, centre.x);     // fill: front-right, dimmer than the key
  EXPECT_GT(fill.position.z, centre.z);
  EXPECT_LT(glm::length(fill.diffuse), glm::length(key.diffuse));
  EXPECT_LT(back.position.z, centre.z);  // back: behind, above
  EXPECT_GT(back.position.y, centre.y);

  // The rig scales with the mesh.
  const Scene small = sceneForMeshFile(write("small.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
  const glm::vec3 smallCentre(0.5f, 0.5f, 0);
  EXPECT_NEAR(glm::length(s.lights[0].position - centre),
              10 * glm::length(small.lights[0].position - smallCentre), 1e-3f);
}

TEST_F(SceneFiles, BareMeshKeepsItsOwnMaterials) {
  const std::string mesh = writeTriangle("meshes/red.obj", "red.mtl", "red");
  write("meshes/red.mtl", "newmtl red\nKd 1 0 0\n");
  const Scene s = sceneForMeshFile(mesh);
  ASSERT_EQ(s.objects.size(), 1u);
  const Material& m = s.materials.at(s.objects[0].parts.at(0).material);
  EXPECT_EQ(m.name, mesh + ":red");
  expectVec3(m.diffuse, {1, 0, 0});
  for (const Material& other : s.materials) EXPECT_NE(other.name, "grey-plastic");  // nobody needs it
}

TEST_F(SceneFiles, TheDocumentedExampleParses) {
  std::ifstream doc(PHONG_SOURCE_DIR "/docs/scene-format.md");
  ASSERT_TRUE(doc) << "docs/scene-format.md is missing";
  const std::string text{std::istreambuf_iterator<char>(doc), std::istreambuf_iterator<char>()};
  const std::size_t section = text.find("## A complete example");
  ASSERT_NE(section, std::string::npos);
  const std::size_t begin = text.find("```json\n", section);
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = text.find("```", begin + 8);
  ASSERT_NE(end, std::string::npos);

  writeTriangle("meshes/bunny.obj");  // the example's mesh file
  const Scene s = loadSceneFile(write("example.json", text.substr(begin + 8, end - begin - 8)));
  EXPECT_TRUE(s.camera.specified);
  EXPECT_EQ(s.lights.size(), 3u);
  EXPECT_EQ(s.objects.size(), 4u);
}

TEST_F(SceneFiles, LoadSceneOrMeshDispatchesOnTheExtension) {
  writeTriangle("meshes/tri.obj");
  const std::string scene = write("SCENE.JSON", R"({"camera": {}, "objects": [{"mesh": "meshes/tri.obj"}]})");
  EXPECT_TRUE(loadSceneOrMesh(scene).camera.specified);
  const Scene bare = loadSceneOrMesh((dir_ / "meshes" / "tri.obj").string());
  EXPECT_FALSE(bare.camera.specified);
  EXPECT_EQ(bare.lights.size(), 3u);
  try {
    loadSceneOrMesh((dir_ / "missing.json").string());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileNotFound);
  }
}

}  // namespace
// The image-size limit is a parameter of the parser (SceneLimits), checked before anything is allocated.
TEST(SceneParser, ImageSizeLimitIsAParameter) {
  const std::string text = R"({"image": {"width": 300, "height": 20}})";
  EXPECT_EQ(parseScene(text, "s.json").image.width, 300);
  try {
    parseScene(text, "s.json", SceneLimits{256});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidValue);
    EXPECT_EQ(e.where(), "image.width");
    EXPECT_NE(e.message().find("must be 1 to 256 pixels, got 300"), std::string::npos) << e.what();
  }
  EXPECT_EQ(parseScene(R"({"image": {"width": 20000, "height": 1}})", "s.json", SceneLimits{20000}).image.width,
            20000);
}

}  // namespace phong
