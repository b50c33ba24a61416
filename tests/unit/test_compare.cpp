// `phong compare` and what it is made of: scene edits by key path (scene_edit.h), the captioned grid and
// the difference heat map (compare.h), the command line, and the course scenes (scenes/course/) that are
// rendered with it. Expectations are computed here independently: cells against scenes rendered
// separately, sizes from the documented layout, colours from the documented ramp, and the course images'
// claims measured on their pixels.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "phong/compare.h"
#include "phong/error.h"
#include "phong/image.h"
#include "phong/lighting_models.h"
#include "phong/render.h"
#include "phong/scene_edit.h"
#include "phong/scene_io.h"
#include "tools/bitmap_font.h"

namespace fs = std::filesystem;
using namespace phong;
using Json = nlohmann::ordered_json;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

// The error an edit throws (the test fails when it does not throw).
Error editError(const std::string& json, const std::string& key, const std::string& value) {
  try {
    editSceneJson(json, "scene.json", key, value);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << key << "=" << value << " did not throw";
  return Error(ErrorCode::Usage, "", "", "");
}

const Material& materialNamed(const Scene& s, const std::string& name) {
  for (const Material& m : s.materials)
    if (m.name == name) return m;
  throw std::runtime_error("no material " + name);
}

// A small scene with every part an edit can reach: render keys, image, camera, two lights, two materials
// (one whose name needs brackets), and an object with its own shading.
const char* kScene = R"({
  "image": {"width": 40, "height": 30},
  "camera": {"position": [0, 0, 5], "fovy": 45},
  "render": {"shading": "phong", "lighting": "phong"},
  "globalAmbient": [0.2, 0.2, 0.2],
  "lights": [{"type": "point", "position": [2, 3, 4]},
             {"type": "directional", "direction": [-1, -1, -1]}],
  "materials": {
    "plastic": {"diffuse": [0.8, 0.1, 0.1], "specular": [0.5, 0.5, 0.5], "shininess": 32},
    "my gold": {"diffuse": [0.8, 0.6, 0.2]}
  },
  "objects": [{"mesh": {"primitive": "sphere", "segments": 12, "rings": 6}, "material": "plastic", "shading": "gouraud"},
              {"mesh": {"primitive": "cube"}, "material": "my gold"}]
})";

}  // namespace

// ---- scene edits ------------------------------------------------------------------------------------------

TEST(SceneEdit, ShorthandsNameRenderAndImageKeys) {
  EXPECT_EQ(sceneKeyPath("shading"), "render.shading");
  EXPECT_EQ(sceneKeyPath("normalize"), "render.normalize");
  EXPECT_EQ(sceneKeyPath("twoSided"), "render.twoSided");
  EXPECT_EQ(sceneKeyPath("width"), "image.width");
  EXPECT_EQ(sceneKeyPath("camera.fovy"), "camera.fovy");
  EXPECT_EQ(sceneKeyPath("fovy"), "fovy");  // not a shorthand: the parser will refuse it

  Scene s;
  const auto edit = [&](const std::string& key, const std::string& value) {
    const std::string text = editSceneJson(kScene, "scene.json", {{key, value}}, &s);
    return Json::parse(text);
  };
  EXPECT_EQ(edit("shading", "flat")["render"]["shading"], "flat");
  EXPECT_EQ(s.render.shading, Shading::Flat);
  edit("lighting", "blinn-phong");
  EXPECT_EQ(s.render.lighting, LightingModel::BlinnPhong);
  edit("interpolation", "screen");
  EXPECT_EQ(s.render.interpolation, Interpolation::Screen);
  edit("viewer", "infinite");
  EXPECT_EQ(s.render.viewer, Viewer::Infinite);
  edit("cull", "none");
  EXPECT_EQ(s.render.cull, CullMode::None);
  edit("normals", "angle");
  EXPECT_EQ(s.render.normals, NormalMode::Angle);
  EXPECT_EQ(edit("twoSided", "true")["render"]["twoSided"], true);
  EXPECT_TRUE(s.render.twoSided);
  edit("normalize", "false");
  EXPECT_FALSE(s.render.normalize);
  EXPECT_EQ(edit("width", "64")["image"]["width"], 64);
  EXPECT_EQ(s.image.width, 64);
  EXPECT_EQ(s.image.height, 30);
  edit("height", "16");
  EXPECT_EQ(s.image.height, 16);
}

// The shorthands act like the command-line options (--shading wins over the objects' own keys); the full
// path sets only render.shading, and the object that has its own keeps it.
TEST(SceneEdit, ShorthandsOverrideTheObjectsOwnKeysFullPathsDoNot) {
  const Json shorthand = Json::parse(editSceneJson(kScene, "scene.json", "shading", "flat"));
  EXPECT_FALSE(shorthand["objects"][0].contains("shading"));
  const Json full = Json::parse(editSceneJson(kScene, "scene.json", "render.shading", "flat"));
  EXPECT_EQ(full["render"]["shading"], "flat");
  EXPECT_EQ(full["objects"][0]["shading"], "gouraud");
  Scene s;
  editSceneJson(kScene, "scene.json", {{"render.shading", "flat"}}, &s);
  ASSERT_TRUE(s.objects[0].shading.has_value());
  EXPECT_EQ(*s.objects[0].shading, Shading::Gouraud);
}

// setForEveryObject, what the command line and the viewer call, is the shorthand edit on a Scene: the same
// render keys and the same objects' overrides, for each of the three keys an object may override.
TEST(SceneEdit, SetForEveryObjectIsTheShorthandEdit) {
  const std::string withOverrides = replaceAll(kScene, R"("shading": "gouraud")",
                                               R"("shading": "gouraud", "lighting": "lambert", "normals": "area")");
  Scene parsed;
  editSceneJson(withOverrides, "scene.json", {}, &parsed);
  ASSERT_TRUE(parsed.objects[0].shading && parsed.objects[0].lighting && parsed.objects[0].normals);
  const auto expectSame = [](const Scene& a, const Scene& b) {
    EXPECT_EQ(a.render.shading, b.render.shading);
    EXPECT_EQ(a.render.lighting, b.render.lighting);
    EXPECT_EQ(a.render.normals, b.render.normals);
    ASSERT_EQ(a.objects.size(), b.objects.size());
    for (std::size_t i = 0; i < a.objects.size(); ++i) {
      EXPECT_EQ(a.objects[i].shading, b.objects[i].shading) << i;
      EXPECT_EQ(a.objects[i].lighting, b.objects[i].lighting) << i;
      EXPECT_EQ(a.objects[i].normals, b.objects[i].normals) << i;
    }
  };
  Scene edited, set = parsed;
  editSceneJson(withOverrides, "scene.json", {{"shading", "flat"}}, &edited);
  setForEveryObject(set, Shading::Flat);
  expectSame(edited, set);
  EXPECT_FALSE(set.objects[0].shading);
  EXPECT_EQ(set.objects[0].lighting, LightingModel::Lambert);  // the other keys keep the object's own

  set = parsed;
  editSceneJson(withOverrides, "scene.json", {{"lighting", "blinn-phong"}}, &edited);
  setForEveryObject(set, LightingModel::BlinnPhong);
  expectSame(edited, set);
  EXPECT_FALSE(set.objects[0].lighting);

  set = parsed;
  editSceneJson(withOverrides, "scene.json", {{"normals", "angle"}}, &edited);
  setForEveryObject(set, NormalMode::Angle);
  expectSame(edited, set);
  EXPECT_FALSE(set.objects[0].normals);
  EXPECT_EQ(set.objects[0].shading, Shading::Gouraud);
}

TEST(SceneEdit, PathsReachMaterialsLightsCameraAndTopLevelKeys) {
  Scene s;
  editSceneJson(kScene, "scene.json", {{"materials.plastic.shininess", "4"}}, &s);
  EXPECT_EQ(materialNamed(s, "plastic").shininess, 4.0f);
  editSceneJson(kScene, "scene.json", {{"lights[0].linearAttenuation", "0.5"}}, &s);
  EXPECT_EQ(s.lights[0].linearAttenuation, 0.5f);
  EXPECT_EQ(s.lights[1].type, LightType::Directional);
  editSceneJson(kScene, "scene.json", {{"lights[1].direction", "[0, -1, 0]"}}, &s);
  EXPECT_EQ(s.lights[1].direction, glm::vec3(0, -1, 0));
  editSceneJson(kScene, "scene.json", {{"camera.fovy", "30"}}, &s);
  EXPECT_EQ(s.camera.fovy, 30.0f);
  editSceneJson(kScene, "scene.json", {{"globalAmbient", "[0.1,0.2,0.3]"}}, &s);
  EXPECT_EQ(s.globalAmbient, glm::vec3(0.1f, 0.2f, 0.3f));
  editSceneJson(kScene, "scene.json", {{"materials[\"my gold\"].diffuse", "[1,0,0]"}}, &s);
  EXPECT_EQ(materialNamed(s, "my gold").diffuse, glm::vec3(1, 0, 0));
  editSceneJson(kScene, "scene.json", {{"objects[0].mesh.segments", "5"}}, &s);
  EXPECT_EQ(s.objects[0].parts[0].mesh->positions.size(), 2u + 5u * 5u);  // 2 poles + (rings-1)·segments
  // A missing object on the way is created: a camera in a scene that had none.
  editSceneJson(R"({"objects": [{"mesh": {"primitive": "cube"}}]})", "scene.json", {{"camera.fovy", "20"}}, &s);
  EXPECT_TRUE(s.camera.specified);
  EXPECT_EQ(s.camera.fovy, 20.0f);
  // Two edits are applied, then validated together.
  editSceneJson(kScene, "scene.json", {{"camera.near", "50"}, {"camera.far", "200"}}, &s);
  EXPECT_EQ(s.camera.near, 50.0f);
  EXPECT_EQ(s.camera.far, 200.0f);
}

TEST(SceneEdit, ValuesAreJsonElseStrings) {
  const auto valueOf = [](const std::string& key, const std::string& value) {
    const Json j = Json::parse(editSceneJson(kScene, "scene.json", key, value));
    Json at = j;
    for (const char* k : {"render", "image", "globalAmbient"})
      if (sceneKeyPath(key).rfind(k, 0) == 0) at = j[k];
    return at;
  };
  EXPECT_TRUE(valueOf("shading", "flat")["shading"].is_string());
  EXPECT_EQ(valueOf("shading", "\"flat\"")["shading"], "flat");  // a JSON string is the same string
  EXPECT_TRUE(valueOf("width", "64")["width"].is_number_integer());
  EXPECT_TRUE(valueOf("normalize", "false")["normalize"].is_boolean());
  const Json ga = valueOf("globalAmbient", "[0.5, 0.25, 0]");
  ASSERT_TRUE(ga.is_array());
  EXPECT_EQ(ga[1].get<double>(), 0.25);
  // A quoted number is a string, which a number key refuses with the parser's message.
  const Error e = editError(kScene, "materials.plastic.shininess", "\"64\"");
  EXPECT_EQ(e.code(), ErrorCode::JsonType);
  EXPECT_EQ(e.where(), "materials.plastic.shininess");
}

TEST(SceneEdit, ErrorsNameTheFileAndTheKey) {
  // Unknown key: the parser's message, with its suggestion.
  Error e = editError(kScene, "camera.fov", "30");
  EXPECT_EQ(e.code(), ErrorCode::UnknownKey);
  EXPECT_EQ(e.file(), "scene.json");
  EXPECT_EQ(e.where(), "camera.fov");
  EXPECT_NE(e.message().find("did you mean 'fovy'"), std::string::npos) << e.what();
  e = editError(kScene, "fovy", "30");
  EXPECT_EQ(e.code(), ErrorCode::UnknownKey);
  EXPECT_EQ(e.where(), "fovy");
  // An index beyond the end.
  e = editError(kScene, "lights[2].diffuse", "[1,1,1]");
  EXPECT_EQ(e.code(), ErrorCode::UnknownKey);
  EXPECT_EQ(e.where(), "lights[2]");
  EXPECT_NE(e.message().find("has 2 elements"), std::string::npos) << e.what();
  e = editError(R"({"objects": []})", "lights[0].diffuse", "[1,1,1]");
  EXPECT_EQ(e.where(), "lights[0]");
  // Bad values: the parser's checks.
  e = editError(kScene, "shading", "glossy");
  EXPECT_EQ(e.code(), ErrorCode::InvalidValue);
  EXPECT_EQ(e.where(), "render.shading");
  EXPECT_NE(e.message().find("flat, gouraud or phong"), std::string::npos) << e.what();
  e = editError(kScene, "camera.fovy", "200");
  EXPECT_EQ(e.code(), ErrorCode::InvalidValue);
  EXPECT_EQ(e.where(), "camera.fovy");
  e = editError(kScene, "width", "wide");
  EXPECT_EQ(e.code(), ErrorCode::JsonType);
  EXPECT_EQ(e.where(), "image.width");
  e = editError(kScene, "lights[1].linearAttenuation", "0.5");  // a directional light has none
  EXPECT_EQ(e.code(), ErrorCode::UnknownKey);
  EXPECT_EQ(e.where(), "lights[1].linearAttenuation");
  // A misspelt material is not created.
  e = editError(kScene, "materials.plastik.shininess", "4");
  EXPECT_EQ(e.code(), ErrorCode::UnknownMaterial);
  EXPECT_EQ(e.where(), "materials.plastik");
  EXPECT_NE(e.message().find("'plastic'"), std::string::npos) << e.what();
  // A step into a value that is not an object or an array.
  e = editError(kScene, "camera.fovy.x", "1");
  EXPECT_EQ(e.code(), ErrorCode::UnknownKey);
  EXPECT_EQ(e.where(), "camera.fovy.x");
  e = editError(kScene, "camera[0]", "1");
  EXPECT_EQ(e.where(), "camera[0]");
  // A malformed key is a usage error.
  for (const char* key : {"", "lights[x]", "lights[0", "a..b", "a.", ".a", "a b", "[\"x"})
    EXPECT_EQ(editError(kScene, key, "1").code(), ErrorCode::Usage) << key;
  // The original text's own errors, as the parser reports them.
  e = editError("{\"image\": {\"width\": 1, \"width\": 2}}", "height", "5");
  EXPECT_EQ(e.code(), ErrorCode::InvalidValue);
  EXPECT_EQ(e.where(), "image.width");
  EXPECT_NE(e.message().find("duplicate"), std::string::npos);
  e = editError("{\n  \"image\": {,}\n}", "height", "5");
  EXPECT_EQ(e.code(), ErrorCode::JsonSyntax);
  EXPECT_EQ(e.where().rfind("2:", 0), 0u) << e.where();
  e = editError("[1, 2]", "height", "5");
  EXPECT_EQ(e.code(), ErrorCode::JsonType);
  e = editError(kScene, "globalAmbient", std::string(70, '[') + std::string(70, ']'));
  EXPECT_EQ(e.code(), ErrorCode::JsonSyntax);
}

// The lighting models' material parameters (phong/lighting_models.h) are keys of a material like its
// colours: each one of the list is set at both ends of its range, and a value outside it, or a fraction for
// an integer parameter, is the parser's error naming the key and the range.
TEST(SceneEdit, LightingModelParametersAreMaterialKeys) {
  ASSERT_FALSE(lightingModelParameters().empty());
  for (const LightingModelParameter& p : lightingModelParameters()) {
    SCOPED_TRACE(std::string(p.name));
    const std::string key = "materials.plastic." + std::string(p.name);
    for (const float v : {p.min, p.max}) {
      Scene s;
      editSceneJson(kScene, "scene.json", {{key, std::to_string(v)}}, &s);
      const Material& m = materialNamed(s, "plastic");
      ASSERT_EQ(m.parameters.count(p.name), 1u);
      EXPECT_NEAR(m.parameters.find(p.name)->second, v, 1e-5f * std::max(1.0f, std::abs(v)));
      EXPECT_TRUE(materialNamed(s, "my gold").parameters.empty()) << "only the material named";
    }
    Error e = editError(kScene, key, std::to_string(p.max + 1.0f));
    EXPECT_EQ(e.code(), ErrorCode::InvalidValue);
    EXPECT_EQ(e.file(), "scene.json");
    EXPECT_EQ(e.where(), key);
    EXPECT_EQ(e.message(), lightingModelParameterProblem(p, p.max + 1.0f)) << e.what();
    EXPECT_NE(e.message().find("must be"), std::string::npos) << e.what();
    if (p.integer) {
      e = editError(kScene, key, std::to_string(p.min + 0.5f));
      EXPECT_EQ(e.where(), key);
      EXPECT_NE(e.message().find("integer"), std::string::npos) << e.what();
    }
    e = editError(kScene, key, "\"rough\"");
    EXPECT_EQ(e.code(), ErrorCode::JsonType);
    EXPECT_EQ(e.where(), key);
  }
  // A name no model reads is an unknown key, with the parser's suggestion.
  const Error e = editError(kScene, "materials.plastic.roughnes", "0.2");
  EXPECT_EQ(e.code(), ErrorCode::UnknownKey);
  EXPECT_EQ(e.where(), "materials.plastic.roughnes");
  EXPECT_NE(e.message().find("roughness"), std::string::npos) << e.what();
}

// Everything but the edited value comes back as it was, in the same order (material numbering depends
// on it).
TEST(SceneEdit, RoundTripLeavesOtherKeysUntouched) {
  const Json before = Json::parse(kScene);
  Json after = Json::parse(editSceneJson(kScene, "scene.json", "lights[0].quadraticAttenuation", "0.25"));
  EXPECT_EQ(after["lights"][0]["quadraticAttenuation"], 0.25);
  after["lights"][0].erase("quadraticAttenuation");
  EXPECT_EQ(after, before);  // ordered_json: equal includes the key order
  EXPECT_EQ(after.dump(), before.dump());

  Json changed = Json::parse(editSceneJson(kScene, "scene.json", "materials.plastic.shininess", "4"));
  changed["materials"]["plastic"]["shininess"] = 32;
  EXPECT_EQ(changed.dump(), before.dump());
}

TEST(EditableScene, SceneFileVariants) {
  const fs::path dir = fs::temp_directory_path() / ("phong-edit-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "s.json") << kScene;
  const EditableScene source((dir / "s.json").string());
  EXPECT_FALSE(source.isMesh());
  const Scene plain = source.variant({});
  EXPECT_EQ(plain.render.shading, Shading::Phong);
  EXPECT_EQ(plain.sourcePath, (dir / "s.json").string());
  const Scene flat = source.variant({{"shading", "flat"}, {"materials.plastic.shininess", "8"}});
  EXPECT_EQ(flat.render.shading, Shading::Flat);
  EXPECT_EQ(materialNamed(flat, "plastic").shininess, 8.0f);
  try {
    source.variant({{"shading", "glossy"}});
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), (dir / "s.json").string());
  }
  try {
    EditableScene missing((dir / "missing.json").string());
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileNotFound);
  }
  fs::remove_all(dir);
}

// A mesh file keeps the scene `phong render mesh.obj` gives it; only image, render and globalAmbient vary.
TEST(EditableScene, MeshFileVariantsSetOnlyImageRenderAndGlobalAmbient) {
  const fs::path dir = fs::temp_directory_path() / ("phong-edit-mesh-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string mesh = (dir / "tri.obj").string();
  std::ofstream(mesh) << "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n";
  const EditableScene source(mesh);
  EXPECT_TRUE(source.isMesh());
  const Scene reference = sceneForMeshFile(mesh);
  const Scene v = source.variant({{"shading", "flat"}, {"width", "32"}, {"globalAmbient", "[0, 0, 0]"}});
  EXPECT_EQ(v.render.shading, Shading::Flat);
  EXPECT_EQ(v.image.width, 32);
  EXPECT_EQ(v.image.height, reference.image.height);
  EXPECT_EQ(v.globalAmbient, glm::vec3(0.0f));
  ASSERT_EQ(v.lights.size(), reference.lights.size());
  for (std::size_t i = 0; i < v.lights.size(); ++i) EXPECT_EQ(v.lights[i].position, reference.lights[i].position);
  EXPECT_EQ(v.materials.size(), reference.materials.size());
  for (const char* key : {"materials.grey-plastic.shininess", "lights[0].diffuse", "camera.fovy"}) {
    try {
      source.variant({{key, "1"}});
      ADD_FAILURE() << key;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::UnknownKey) << key;
      EXPECT_EQ(e.file(), mesh);
      EXPECT_EQ(e.where(), key);
    }
  }
  try {
    source.variant({{"shading", "glossy"}});
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "render.shading");
    EXPECT_EQ(e.file(), mesh);
  }
  fs::remove_all(dir);
}

// ---- --vary -------------------------------------------------------------------------------------------------

TEST(Variation, SplitsAtTopLevelCommas) {
  Variation v = parseVariation("shading=flat,gouraud,phong");
  EXPECT_EQ(v.key, "shading");
  EXPECT_EQ(v.values, (std::vector<std::string>{"flat", "gouraud", "phong"}));
  v = parseVariation("globalAmbient=[0,0,0],[0.2,0.2,0.2]");
  EXPECT_EQ(v.values, (std::vector<std::string>{"[0,0,0]", "[0.2,0.2,0.2]"}));
  v = parseVariation("lights[0].linearAttenuation=0");
  EXPECT_EQ(v.key, "lights[0].linearAttenuation");
  EXPECT_EQ(v.values, (std::vector<std::string>{"0"}));
  v = parseVariation(R"(name="a,b",c)");
  EXPECT_EQ(v.values, (std::vector<std::string>{"\"a,b\"", "c"}));
  v = parseVariation("a=x=y");  // only the first '=' separates the key
  EXPECT_EQ(v.key, "a");
  EXPECT_EQ(v.values, (std::vector<std::string>{"x=y"}));
  for (const char* bad : {"shading", "=flat", "shading=", "shading=flat,", "shading=,flat", "shading=flat,,phong"}) {
    try {
      parseVariation(bad);
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::Usage) << bad;
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

// ---- the font, the grid, the heat map --------------------------------------------------------------------

// The table is font8x8_basic: 'A' and 'g' as in the source (bit 0 is the leftmost pixel), drawn as such.
TEST(BitmapFont, GlyphsAreFont8x8Basic) {
  const std::array<std::uint8_t, 8> A = {0x0C, 0x1E, 0x33, 0x33, 0x3F, 0x33, 0x33, 0x00};
  const std::array<std::uint8_t, 8> g = {0x00, 0x00, 0x6E, 0x33, 0x33, 0x3E, 0x30, 0x1F};
  EXPECT_EQ(font::glyph('A'), A);
  EXPECT_EQ(font::glyph('g'), g);
  EXPECT_EQ(font::glyph('\x01'), font::glyph('?'));
  EXPECT_EQ(font::glyph('\xC3'), font::glyph('?'));
  EXPECT_EQ(font::textWidth("abc", 2), 48);

  Image img;
  img.resize(8, 8);
  font::drawText(img, 0, 0, "A", {255, 255, 255});
  const char* expected[8] = {"..##....", ".####...", "##..##..", "##..##..",
                             "######..", "##..##..", "##..##..", "........"};
  for (int y = 0; y < 8; ++y) {
    std::string row;
    for (int x = 0; x < 8; ++x) row += img.pixel(x, y)[0] ? '#' : '.';
    EXPECT_EQ(row, expected[y]) << "row " << y;
  }
  // Clipped at the image's edges, no write outside.
  font::drawText(img, -4, 5, "AAA", {1, 2, 3}, 2);
}

TEST(Grid, SizeFollowsTheLayout) {
  GridStyle style;  // border 4, padding 3, text scale 1: a caption line is 8 + 3 pixels
  ASSERT_EQ(style.border, 4);
  ASSERT_EQ(style.padding, 3);
  EXPECT_EQ(captionHeight(0, style), 3);
  EXPECT_EQ(captionHeight(1, style), 3 + 11);
  EXPECT_EQ(captionHeight(2, style), 3 + 22);

  const auto cell = [](int w, int h, std::vector<std::string> caption) {
    GridCell c;
    c.image.resize(w, h);
    c.caption = std::move(caption);
    return c;
  };
  // Column 0 is 40 wide: (40 − 2·3) / 8 = 4 characters a line, so "abcdefgh" takes 2 lines.
  std::vector<std::vector<GridCell>> rows(2);
  rows[0].push_back(cell(40, 30, {"abcdefgh"}));
  rows[1].push_back(cell(20, 10, {"x"}));
  rows[1].push_back(cell(50, 20, {}));
  const Image grid = composeGrid(rows, style);
  EXPECT_EQ(grid.width, 4 + 40 + 4 + 50 + 4);
  EXPECT_EQ(grid.height, 4 + (30 + 25) + 4 + (20 + 14) + 4);

  // One line each: three 130 × 64 cells side by side.
  std::vector<std::vector<GridCell>> one(1);
  for (int i = 0; i < 3; ++i) one[0].push_back(cell(130, 64, {"shading=gouraud"}));
  const Image g1 = composeGrid(one, style);
  EXPECT_EQ(g1.width, 4 + 3 * (130 + 4));
  EXPECT_EQ(g1.height, 4 + 64 + 14 + 4);

  std::vector<std::vector<GridCell>> empty(1);
  empty[0].push_back(GridCell{});
  EXPECT_THROW(composeGrid(empty, style), Error);
}

// Each cell is a separate render of its variant, byte for byte; captions are drawn in the caption band
// and nowhere else.
TEST(Grid, CellsAreTheVariantsRenderedAlone) {
  const fs::path dir = fs::temp_directory_path() / ("phong-grid-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // The variants, written out by hand: the same scene with render.shading replaced.
  const std::string scene = R"({"image": {"width": 128, "height": 64, "background": [0.1, 0.1, 0.2]},
    "render": {"shading": "@"}, "lights": [{"position": [-2, 3, 4]}],
    "materials": {"m": {"diffuse": [0.8, 0.2, 0.1], "specular": [1, 1, 1], "shininess": 20}},
    "objects": [{"mesh": {"primitive": "sphere", "segments": 10, "rings": 5}, "material": "m"}]})";
  std::ofstream(dir / "s.json") << replaceAll(scene, "@", "phong");
  const EditableScene source((dir / "s.json").string());
  const std::vector<std::string> values = {"flat", "gouraud", "phong"};
  const Image grid = compareScene(source, {Variation{"shading", values}});

  const GridStyle style;
  const int W = 128, H = 64, band = 3 + 11;
  ASSERT_EQ(grid.width, 4 + 3 * (W + 4));
  ASSERT_EQ(grid.height, 4 + H + band + 4);
  const auto isBackground = [&](int x, int y) {
    const std::uint8_t* p = grid.pixel(x, y);
    return p[0] == style.background[0] && p[1] == style.background[1] && p[2] == style.background[2];
  };
  std::vector<Image> cells;
  for (std::size_t c = 0; c < values.size(); ++c) {
    SCOPED_TRACE(values[c]);
    const Image alone = renderScene(parseScene(replaceAll(scene, "@", values[c]), (dir / "s.json").string()));
    ASSERT_EQ(alone.width, W);
    const int x0 = 4 + static_cast<int>(c) * (W + 4), y0 = 4;
    int mismatches = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        mismatches += !std::equal(alone.pixel(x, y), alone.pixel(x, y) + 3, grid.pixel(x0 + x, y0 + y));
    EXPECT_EQ(mismatches, 0);
    cells.push_back(alone);

    // The caption: as many text-coloured pixels in the band as the glyphs of "shading=<value>" have set
    // bits, and the band's other pixels background.
    const std::string caption = "shading=" + values[c];
    int bits = 0;
    for (char ch : caption)
      for (std::uint8_t row : font::glyph(ch)) bits += std::popcount(row);
    int text = 0, other = 0;
    for (int y = y0 + H; y < y0 + H + band; ++y)
      for (int x = x0; x < x0 + W; ++x) {
        const std::uint8_t* p = grid.pixel(x, y);
        if (p[0] == style.text[0] && p[1] == style.text[1] && p[2] == style.text[2])
          ++text;
        else
          other += !isBackground(x, y);
      }
    EXPECT_EQ(text, bits);
    EXPECT_EQ(other, 0);
  }
  // The three shadings really differ (else the test above could not tell the cells apart).
  EXPECT_NE(cells[0].rgb, cells[1].rgb);
  EXPECT_NE(cells[1].rgb, cells[2].rgb);
  // Borders: the outer frame and the gaps between cells are background.
  for (int y = 0; y < grid.height; ++y)
    for (int x : {0, 3, 4 + W, 4 + W + 3, 4 + 2 * W + 4, grid.width - 1}) EXPECT_TRUE(isBackground(x, y)) << x << "," << y;
  for (int x = 0; x < grid.width; ++x)
    for (int y : {0, 3, grid.height - 4, grid.height - 1}) EXPECT_TRUE(isBackground(x, y)) << x << "," << y;
  fs::remove_all(dir);
}

// `lighting` takes every model of the list: each cell is the scene rendered with that model alone (the
// shorthand also removes an object's own `lighting`), and the models' cells differ from each other.
TEST(Grid, EveryLightingModelIsAVariant) {
  const fs::path dir = fs::temp_directory_path() / ("phong-grid-models-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string scene = R"({"image": {"width": 40, "height": 30},
    "render": {"lighting": "@"}, "lights": [{"position": [-2, 3, 4]}],
    "materials": {"m": {"diffuse": [0.8, 0.2, 0.1], "specular": [1, 1, 1], "shininess": 20,
                        "roughness": 0.35, "sigma": 0.7, "toonBands": 3}},
    "objects": [{"mesh": {"primitive": "sphere", "segments": 12, "rings": 6}, "material": "m",
                 "lighting": "lambert"}]})";
  std::ofstream(dir / "s.json") << replaceAll(scene, "@", "phong");
  const EditableScene source((dir / "s.json").string());
  std::vector<std::string> values;
  for (const LightingModelInfo& m : lightingModels()) values.emplace_back(m.name);
  ASSERT_EQ(values.size(), static_cast<std::size_t>(kLightingModelCount));
  const Image grid = compareScene(source, {Variation{"lighting", values}});
  const int W = 40, H = 30;
  ASSERT_EQ(grid.width, 4 + kLightingModelCount * (W + 4));
  std::vector<std::vector<std::uint8_t>> cells;
  for (std::size_t c = 0; c < values.size(); ++c) {
    SCOPED_TRACE(values[c]);
    std::string alone = replaceAll(scene, "@", values[c]);
    alone = replaceAll(alone, R"(, "material": "m",
                 "lighting": "lambert")", R"(, "material": "m")");
    const Image expected = renderScene(parseScene(alone, (dir / "s.json").string()));
    const int x0 = 4 + static_cast<int>(c) * (W + 4), y0 = 4;
    int mismatches = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        mismatches += !std::equal(expected.pixel(x, y), expected.pixel(x, y) + 3, grid.pixel(x0 + x, y0 + y));
    EXPECT_EQ(mismatches, 0);
    for (const std::vector<std::uint8_t>& other : cells) EXPECT_NE(expected.rgb, other);
    cells.push_back(expected.rgb);
  }
  fs::remove_all(dir);
}

// Two variations: rows are the first key's values, columns the second's; --diff adds a heat-map row under
// each row, the first cell's own all black.
TEST(Grid, RowsColumnsAndDiffRows) {
  const fs::path dir = fs::temp_directory_path() / ("phong-grid2-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string scene = R"({"image": {"width": 176, "height": 40},
    "render": {"shading": "@S", "lighting": "@L"},
    "materials": {"m": {"specular": [1, 1, 1], "shininess": 10}},
    "objects": [{"mesh": {"primitive": "sphere", "segments": 8, "rings": 4}, "material": "m"}]})";
  std::ofstream(dir / "s.json") << replaceAll(replaceAll(scene, "@S", "phong"), "@L", "phong");
  CompareOptions options;
  options.diff = true;
  const std::vector<std::string> shadings = {"flat", "phong"}, lightings = {"phong", "blinn-phong", "lambert"};
  const Image grid = compareScene(EditableScene((dir / "s.json").string()),
                                  {Variation{"shading", shadings}, Variation{"lighting", lightings}}, options);
  const int W = 176, H = 40;
  // (176 − 2·3) / 8 = 21 characters a line: "shading=flat" / "lighting=blinn-phong" are two lines, as
  // are the heat maps' "diff max D/255" / "in P% of px".
  const int cellBand = 3 + 2 * 11;
  const int diffBand = 3 + 2 * 11;
  ASSERT_EQ(grid.width, 4 + 3 * (W + 4));
  ASSERT_EQ(grid.height, 4 + 2 * ((H + cellBand + 4) + (H + diffBand + 4)));

  const Image first = renderScene(
      parseScene(replaceAll(replaceAll(scene, "@S", "flat"), "@L", "phong"), (dir / "s.json").string()));
  for (std::size_t r = 0; r < shadings.size(); ++r)
    for (std::size_t c = 0; c < lightings.size(); ++c) {
      SCOPED_TRACE(shadings[r] + " " + lightings[c]);
      const Image alone = renderScene(parseScene(
          replaceAll(replaceAll(scene, "@S", shadings[r]), "@L", lightings[c]), (dir / "s.json").string()));
      const int x0 = 4 + static_cast<int>(c) * (W + 4);
      const int y0 = 4 + static_cast<int>(r) * (2 * H + cellBand + diffBand + 8);
      const int yDiff = y0 + H + cellBand + 4;
      int cellMismatches = 0, heatMismatches = 0;
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
          cellMismatches += !std::equal(alone.pixel(x, y), alone.pixel(x, y) + 3, grid.pixel(x0 + x, y0 + y));
          int d = 0;
          for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(alone.pixel(x, y)[k] - first.pixel(x, y)[k]));
          const Rgb8 expected = heatColour(d);
          heatMismatches += !std::equal(expected.begin(), expected.end(), grid.pixel(x0 + x, yDiff + y));
        }
      EXPECT_EQ(cellMismatches, 0);
      EXPECT_EQ(heatMismatches, 0);
    }
  fs::remove_all(dir);
}

TEST(HeatMap, ColourRamp) {
  // t = sqrt(d/255) between the stops (0,0,192) @0, (224,0,128) @1/3, (255,192,0) @2/3, (255,255,255) @1:
  //   d = 1:   t = 0.0626, 3t = 0.1879 of the first segment → (42.08, 0, 179.98)
  //   d = 64:  t = 0.5010, 3t − 1 = 0.5029 of the second    → (239.59, 96.56, 63.62)
  //   d = 200: t = 0.8856, 3t − 2 = 0.6568 of the third     → (255, 233.38, 167.50)
  EXPECT_EQ(heatColour(0), (Rgb8{0, 0, 0}));
  EXPECT_EQ(heatColour(1), (Rgb8{42, 0, 180}));
  EXPECT_EQ(heatColour(64), (Rgb8{240, 97, 64}));
  EXPECT_EQ(heatColour(200), (Rgb8{255, 233, 167}));
  EXPECT_EQ(heatColour(255), (Rgb8{255, 255, 255}));
  // Brighter (by the channel sum) with every step of difference, up to the rounding of the three channels
  // (each stop is brighter than the one before).
  int previous = -1;
  for (int d = 0; d <= 255; ++d) {
    const Rgb8 c = heatColour(d);
    const int sum = c[0] + c[1] + c[2];
    EXPECT_GE(sum, previous - 1) << d;
    previous = std::max(previous, sum);
  }
}

TEST(HeatMap, ZeroAgainstItselfNonzeroWhereImagesDiffer) {
  Image a;
  a.resize(8, 6);
  for (std::size_t i = 0; i < a.rgb.size(); ++i) a.rgb[i] = static_cast<std::uint8_t>(i * 7);
  DiffSummary s;
  const Image same = diffHeatMap(a, a, &s);
  EXPECT_EQ(same.width, 8);
  EXPECT_EQ(same.height, 6);
  EXPECT_TRUE(std::all_of(same.rgb.begin(), same.rgb.end(), [](std::uint8_t v) { return v == 0; }));
  EXPECT_EQ(s.maxDifference, 0);
  EXPECT_EQ(s.pixelsDiffering, 0u);
  EXPECT_EQ(s.pixels, 48u);

  Image b = a;
  b.pixel(2, 3)[1] ^= 1;  // one level in green
  b.pixel(5, 5)[0] = static_cast<std::uint8_t>(a.pixel(5, 5)[0] < 128 ? 255 : 0);
  const int d55 = std::abs(b.pixel(5, 5)[0] - a.pixel(5, 5)[0]);
  const Image heat = diffHeatMap(b, a, &s);
  EXPECT_EQ(s.pixelsDiffering, 2u);
  EXPECT_EQ(s.maxDifference, std::max(1, d55));
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 8; ++x) {
      const Rgb8 expected = x == 2 && y == 3 ? heatColour(1) : x == 5 && y == 5 ? heatColour(d55) : Rgb8{0, 0, 0};
      EXPECT_TRUE(std::equal(expected.begin(), expected.end(), heat.pixel(x, y))) << x << "," << y;
    }
  EXPECT_NE(heatColour(1), (Rgb8{0, 0, 0}));

  Image c;
  c.resize(4, 6);
  EXPECT_THROW(diffHeatMap(a, c), Error);
}

TEST(Compare, RefusesBadVariationCounts) {
  const fs::path dir = fs::temp_directory_path() / ("phong-cmp-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "s.json") << R"({"image": {"width": 16, "height": 12}})";
  const EditableScene source((dir / "s.json").string());
  const Variation v{"shading", {"flat"}};
  const auto code = [&](const std::vector<Variation>& vs, CompareOptions o = {}) {
    try {
      compareScene(source, vs, o);
    } catch (const Error& e) {
      return e.code();
    }
    return ErrorCode::FileNotFound;  // "did not throw"
  };
  EXPECT_EQ(code({}), ErrorCode::Usage);
  EXPECT_EQ(code({v, v, v}), ErrorCode::Usage);
  EXPECT_EQ(code({Variation{"shading", {}}}), ErrorCode::Usage);
  CompareOptions diff;
  diff.diff = true;
  EXPECT_EQ(code({Variation{"width", {"16", "20"}}}, diff), ErrorCode::Usage);  // cells of two sizes
  EXPECT_EQ(code({Variation{"shading", {"flat", "glossy"}}}), ErrorCode::InvalidValue);
  fs::remove_all(dir);
}

// ---- the command line -------------------------------------------------------------------------------------

namespace {

struct CliResult {
  int exitCode;
  std::string out, err;
};

class CompareCli : public testing::Test {
 protected:
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("phong-compare-" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" +
           std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    scene = (dir / "s.json").string();
    std::ofstream(scene) << R"({"image": {"width": 48, "height": 36},
      "lights": [{"position": [2, 3, 4]}],
      "materials": {"plastic": {"specular": [1, 1, 1], "shininess": 16}},
      "objects": [{"mesh": {"primitive": "sphere", "segments": 12, "rings": 6}, "material": "plastic"}]})";
    out = (dir / "grid.png").string();
  }
  void TearDown() override { fs::remove_all(dir); }

  CliResult run(const std::string& args) {
    const fs::path o = dir / "stdout.txt", e = dir / "stderr.txt";
    const std::string cmd =
        std::string("'") + PHONG_CLI + "' " + args + " >'" + o.string() + "' 2>'" + e.string() + "'";
    const int status = std::system(cmd.c_str());
    CliResult r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(o), slurp(e)};
    fs::remove(o);
    fs::remove(e);
    return r;
  }

  std::set<std::string> files() const {
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename().string());
    return names;
  }

  // Exit `code`, one line on stderr containing each of `expect`, and no file added.
  void expectFailure(const std::string& args, int code, const std::vector<std::string>& expect) {
    SCOPED_TRACE(args);
    const std::set<std::string> before = files();
    const CliResult r = run("compare '" + scene + "' " + args);
    EXPECT_EQ(r.exitCode, code) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    for (const std::string& s : expect) EXPECT_NE(r.err.find(s), std::string::npos) << s << " in " << r.err;
    EXPECT_EQ(files(), before);
  }

  std::string scene, out;
};

}  // namespace

TEST_F(CompareCli, WritesTheGrid) {
  const CliResult r = run("compare '" + scene + "' --vary shading=flat,gouraud,phong --vary 'materials.plastic.shininess=4,64' -o '" +
                    out + "'");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out, out + "\n");
  const Image grid = readPng(out);
  // Rows: 3 shadings, columns: 2 exponents (the captions wrap to 5 characters, so the bands' height is
  // not checked here; Grid.* does).
  EXPECT_EQ(grid.width, 4 + 2 * (48 + 4));
  EXPECT_GT(grid.height, 4 + 3 * (36 + 4));
}

TEST_F(CompareCli, OverridesShrinkEveryCellAndDiffAddsRows) {
  const CliResult r = run("compare '" + scene + "' --vary lighting=phong,blinn-phong --width 176 --height 20 --diff -o '" + out + "'");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Image grid = readPng(out);
  // (176 − 2·3) / 8 = 21 characters a line: "lighting=blinn-phong" is one line, the heat maps' captions
  // ("diff max D/255", "in P% of px") two.
  EXPECT_EQ(grid.width, 4 + 2 * (176 + 4));
  EXPECT_EQ(grid.height, 4 + (20 + 3 + 11 + 4) + (20 + 3 + 2 * 11 + 4));
}

TEST_F(CompareCli, VariesEveryLightingModelAndItsParameters) {
  std::string models;
  for (const LightingModelInfo& m : lightingModels()) {
    if (!models.empty()) models += ',';
    models += m.name;
  }
  CliResult r = run("compare '" + scene + "' --vary lighting=" + models + " -o '" + out + "'");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(readPng(out).width, 4 + kLightingModelCount * (48 + 4));
  fs::remove(out);
  r = run("compare '" + scene + "' --vary lighting=cook-torrance --vary materials.plastic.roughness=0.1,0.6 -o '" +
          out + "'");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(readPng(out).width, 4 + 2 * (48 + 4));
  fs::remove(out);
  expectFailure("--vary materials.plastic.roughness=0.1,2 -o '" + out + "'", 1,
                {scene + ": materials.plastic.roughness: must be in [0.001, 1], got 2"});
  expectFailure("--vary lighting=phong,glossy -o '" + out + "'", 1, {scene + ": render.lighting", "glossy"});
}

TEST_F(CompareCli, AMeshFileVariesItsRenderKeys) {
  const std::string mesh = (dir / "tri.obj").string();
  std::ofstream(mesh) << "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n";
  CliResult r = run("compare '" + mesh + "' --vary shading=flat,phong --width 40 --height 30 -o '" + out + "'");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(readPng(out).width, 4 + 2 * (40 + 4));
  fs::remove(out);
  r = run("compare '" + mesh + "' --vary 'lights[0].diffuse=[1,0,0]' -o '" + out + "'");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find(mesh + ": lights[0].diffuse: a mesh file has only"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CompareCli, UsageErrorsExit2) {
  const std::string o = " -o '" + out + "'";
  expectFailure("--vary shading" + o, 2, {"--vary 'shading'", "no '='"});
  expectFailure("--vary =flat" + o, 2, {"empty key"});
  expectFailure("--vary shading=flat,,phong" + o, 2, {"empty value"});
  expectFailure("--vary 'lights[x].diffuse=1'" + o, 2, {"bad key 'lights[x].diffuse'"});
  expectFailure("--vary shading=flat --vary lighting=phong --vary cull=none" + o, 2, {"at most two --vary"});
  expectFailure("--vary shading=flat,phong --shading gouraud" + o, 2, {"render.shading"});
  expectFailure("--vary width=40,48 --diff" + o, 2, {"--diff needs cells of one size"});
  EXPECT_EQ(run("compare '" + scene + "'" + o).exitCode, 2);                  // no --vary
  EXPECT_EQ(run("compare '" + scene + "' --vary shading=flat").exitCode, 2);  // no -o
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CompareCli, BadKeysAndValuesExit1NamingTheFileAndKey) {
  const std::string o = " -o '" + out + "'";
  expectFailure("--vary camera.fov=30,60" + o, 1, {scene + ": camera.fov: unknown key", "fovy"});
  expectFailure("--vary shading=flat,glossy" + o, 1, {scene + ": render.shading: unknown shading 'glossy'"});
  expectFailure("--vary 'materials.plastic.shininess=4,-1'" + o, 1, {scene + ": materials.plastic.shininess"});
  expectFailure("--vary 'materials.plastik.shininess=4'" + o, 1, {scene + ": materials.plastik: no material"});
  expectFailure("--vary 'lights[1].diffuse=[1,0,0]'" + o, 1, {scene + ": lights[1]: index out of range"});
  expectFailure("--vary 'globalAmbient=[1,0]'" + o, 1, {scene + ": globalAmbient"});
  const std::string missing = (dir / "nope.json").string();
  const CliResult r = run("compare '" + missing + "' --vary shading=flat" + o);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// A value that fails in the last cell still leaves an existing grid byte for byte as it was.
TEST_F(CompareCli, ExistingOutputSurvivesAFailure) {
  std::ofstream(out, std::ios::binary) << "precious bytes";
  const CliResult r = run("compare '" + scene + "' --vary shading=flat,gouraud,glossy -o '" + out + "'");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_EQ(slurp(out), "precious bytes");
  const CliResult r2 = run("compare '" + scene + "' --vary shading=flat -o '" + (dir / "no" / "dir" / "g.png").string() + "'");
  EXPECT_EQ(r2.exitCode, 1);
  EXPECT_NE(r2.err.find("g.png"), std::string::npos) << r2.err;
  EXPECT_EQ(files(), (std::set<std::string>{"grid.png", "s.json"}));
}

TEST_F(CompareCli, Help) {
  const CliResult r = run("compare --help");
  EXPECT_EQ(r.exitCode, 0);
  for (const char* s : {"--vary", "--diff", "--width", "--no-normalize", "Examples"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

// ---- the course scenes (scenes/course/) -------------------------------------------------------------------

namespace {

const fs::path kCourse = fs::path(PHONG_SOURCE_DIR) / "scenes" / "course";

Image renderCourse(const std::string& scene, const std::vector<SceneEdit>& edits = {}) {
  return renderScene(EditableScene((kCourse / scene).string()).variant(edits));
}

// The largest value of `channel` in the columns [x0, x1).
int maxChannel(const Image& img, int channel, int x0, int x1) {
  int m = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = x0; x < x1; ++x) m = std::max(m, static_cast<int>(img.pixel(x, y)[channel]));
  return m;
}

int maxDifference(const Image& a, const Image& b) {
  DiffSummary s;
  diffHeatMap(a, b, &s);
  return s.maxDifference;
}

}  // namespace

// Every scene parses without warnings, and every scene and every image of render.sh has its README line.
TEST(CourseScenes, EverySceneParsesAndIsDocumented) {
  const std::string readme = slurp(kCourse / "README.md"), script = slurp(kCourse / "render.sh");
  int scenes = 0;
  for (const auto& entry : fs::directory_iterator(kCourse)) {
    if (entry.path().extension() != ".json") continue;
    ++scenes;
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    const Scene s = loadSceneFile(entry.path().string());
    EXPECT_TRUE(s.warnings.empty());
    EXPECT_FALSE(s.objects.empty());
    EXPECT_NE(readme.find("`" + name + "`"), std::string::npos) << "README.md does not name " << name;
    EXPECT_NE(script.find(entry.path().stem().string()), std::string::npos) << "render.sh does not use " << name;
  }
  EXPECT_GE(scenes, 11);
}

// The same script as `make course`, with small images: every command succeeds and every image it
// writes is a PNG that the README describes.
TEST(CourseScenes, RenderScriptRendersEveryImage) {
  const fs::path out = fs::temp_directory_path() / ("phong-course-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string cmd = "'" + (kCourse / "render.sh").string() + "' '" + PHONG_CLI + "' '" + out.string() +
                          "' --width 48 --height 36 >'" + out.string() + ".log' 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << slurp(out.string() + ".log");
  const std::string readme = slurp(kCourse / "README.md");
  int images = 0;
  for (const auto& entry : fs::directory_iterator(out)) {
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    EXPECT_EQ(entry.path().extension(), ".png");
    EXPECT_GT(readPng(entry.path().string()).width, 0);
    EXPECT_NE(readme.find("`" + name + "`"), std::string::npos) << "README.md does not describe " << name;
    ++images;
  }
  EXPECT_EQ(images, 20);
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}

// shading.json: the coarse sphere (left half) has its highlight between vertices. Gouraud, evaluating the
// model at the vertices only, misses it; Phong shading finds it; on the fine sphere (right half) both do.
// The material is red (green 0.15), so a green channel near 255 is the white highlight.
TEST(CourseScenes, GouraudMissesTheCoarseSpheresHighlight) {
  const Image gouraud = renderCourse("shading.json", {{"shading", "gouraud"}});
  const Image phong = renderCourse("shading.json", {{"shading", "phong"}});
  const int half = gouraud.width / 2;
  EXPECT_GT(maxChannel(phong, 1, 0, half), 200);
  EXPECT_LT(maxChannel(gouraud, 1, 0, half), 80);
  EXPECT_GT(maxChannel(phong, 1, half, phong.width), 200);
  EXPECT_GT(maxChannel(gouraud, 1, half, gouraud.width), 150);
}

// shading.json with normalize false: the coarse sphere's highlight dims a lot, the fine one's little.
TEST(CourseScenes, UnnormalisedNormalDimsTheCoarseHighlight) {
  const Image on = renderCourse("shading.json");
  const Image off = renderCourse("shading.json", {{"normalize", "false"}});
  const int half = on.width / 2;
  EXPECT_GT(maxChannel(on, 1, 0, half), 200);
  EXPECT_LT(maxChannel(off, 1, 0, half), 0.6 * maxChannel(on, 1, 0, half));
  EXPECT_GT(maxChannel(off, 1, half, off.width), 0.85 * maxChannel(on, 1, half, on.width));
}

// phong-vs-blinn.json: Blinn-Phong with 4× the exponent is nearly Phong's image; with the same exponent
// its highlight is much larger.
TEST(CourseScenes, BlinnWithFourTimesTheExponentMatchesPhong) {
  const Image phong16 = renderCourse("phong-vs-blinn.json", {{"lighting", "phong"}});
  const Image blinn16 = renderCourse("phong-vs-blinn.json", {{"lighting", "blinn-phong"}});
  const Image blinn64 =
      renderCourse("phong-vs-blinn.json", {{"lighting", "blinn-phong"}, {"materials.plastic.shininess", "64"}});
  EXPECT_GT(maxDifference(blinn16, phong16), 60);
  EXPECT_LT(maxDifference(blinn64, phong16), 12);
}

// interpolation.json: on two large triangles seen at a grazing angle, screen-space interpolation moves
// the light pool (large differences); on 512 small ones it hardly matters.
TEST(CourseScenes, ScreenInterpolationShowsOnLargeForeshortenedTriangles) {
  const auto pair = [](const std::string& subdivisions) {
    return maxDifference(renderCourse("interpolation.json", {{"objects[0].mesh.subdivisions", subdivisions}}),
                         renderCourse("interpolation.json", {{"objects[0].mesh.subdivisions", subdivisions},
                                                             {"interpolation", "screen"}}));
  };
  EXPECT_GT(pair("1"), 100);
  EXPECT_LT(pair("16"), 8);
}

// terms-*.json: each term alone adds up to the sum (terms-all.json uses other amounts of each, so this
// checks the switches: a scene with one term has no light where that term gives none).
TEST(CourseScenes, EachTermAloneIsThatTerm) {
  // Emission alone: the floor (the bottom rows, below the sphere) is black; global ambient alone: flat
  // colour, so the floor's bottom row is one colour from edge to edge.
  const Image emission = renderCourse("terms-emission.json");
  const Image global = renderCourse("terms-global-ambient.json");
  const Image local = renderCourse("terms-light-ambient.json");
  const Image specular = renderCourse("terms-specular.json");
  const int bottom = emission.height - 1;
  EXPECT_EQ(emission.pixel(emission.width / 2, bottom)[0], 0);
  EXPECT_GT(emission.pixel(emission.width / 2, emission.height / 2 - 20)[0], 100);  // the glowing sphere
  EXPECT_TRUE(std::equal(global.pixel(0, bottom), global.pixel(0, bottom) + 3, global.pixel(global.width - 1, bottom)));
  EXPECT_GT(global.pixel(0, bottom)[0], 0);
  // Light ambient is attenuated: the floor near the light (bottom left) is brighter than far right.
  EXPECT_GT(local.pixel(0, bottom)[0], local.pixel(local.width - 1, local.height / 2 + 10)[0]);
  // Specular alone: white (equal channels) wherever it is lit.
  int lit = 0;
  for (int y = 0; y < specular.height; ++y)
    for (int x = 0; x < specular.width; ++x) {
      const std::uint8_t* p = specular.pixel(x, y);
      if (p[0] > 20) {
        ++lit;
        EXPECT_EQ(p[0], p[1]);
        EXPECT_EQ(p[1], p[2]);
      }
    }
  EXPECT_GT(lit, 20);
}

// textures.json: far away, where a pixel covers many texels, nearest sampling aliases (neighbouring
// pixels jump between the checkerboard's colours and its lines) and trilinear filtering averages them:
// the far floor's pixel-to-pixel differences fall to a fraction.
TEST(CourseScenes, TrilinearFilteringCalmsTheFarFloor) {
  const Image nearest = renderCourse("textures.json", {{"materials.floor.textureFilter", "\"nearest\""}});
  const Image trilinear = renderCourse("textures.json", {{"materials.floor.textureFilter", "\"trilinear\""}});
  auto roughness = [](const Image& image) {
    // Rows 82–92 of 240: the floor just below the horizon, where the checkerboard is most minified.
    double sum = 0;
    int n = 0;
    for (int y = 82; y < 92; ++y)
      for (int x = 1; x < image.width; ++x) {
        for (int c = 0; c < 3; ++c) sum += std::abs(image.pixel(x, y)[c] - image.pixel(x - 1, y)[c]);
        ++n;
      }
    return sum / n;
  };
  EXPECT_LT(roughness(trilinear), 0.4 * roughness(nearest)) << roughness(trilinear) << " vs " << roughness(nearest);
}

// ---- the lighting models' course scenes ------------------------------------------------------------------

namespace {

// The pixels whose channel 0 exceeds `floor` (the object against the black background), and their
// channel-0 values.
std::vector<int> objectPixels(const Image& img, int floor = 0) {
  std::vector<int> v;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.pixel(x, y)[0] > floor) v.push_back(img.pixel(x, y)[0]);
  return v;
}

}  // namespace

// models.json: the seven models on one sphere and torus, each image different from every other.
TEST(CourseScenes, SevenModelsSevenImages) {
  std::vector<Image> images;
  for (const LightingModelInfo& m : lightingModels())
    images.push_back(renderCourse("models.json", {{"lighting", std::string(m.name)}}));
  ASSERT_EQ(images.size(), 7u);
  for (std::size_t i = 0; i < images.size(); ++i)
    for (std::size_t j = i + 1; j < images.size(); ++j)
      EXPECT_GT(maxDifference(images[i], images[j]), 8) << lightingModels()[i].name << " vs " << lightingModels()[j].name;
}

// oren-nayar.json: σ = 0 is Lambert's image byte for byte (A = 1, B = 0); a rougher surface is darker
// where the light meets it head-on (A < 1) and flatter: the ratio of the dimmest lit pixel to the
// brightest grows with σ.
TEST(CourseScenes, OrenNayarSigmaZeroIsLambertAndRoughnessFlattens) {
  const Image zero = renderCourse("oren-nayar.json", {{"materials.clay.sigma", "0"}});
  const Image lambert = renderCourse("oren-nayar.json", {{"lighting", "lambert"}});
  EXPECT_EQ(maxDifference(zero, lambert), 0);
  double previous = 0;
  for (const char* sigma : {"0", "0.6", "1.2"}) {
    const std::vector<int> v = objectPixels(renderCourse("oren-nayar.json", {{"materials.clay.sigma", sigma}}), 20);
    ASSERT_FALSE(v.empty());
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    std::vector<int> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    // The 10th percentile against the maximum: the limb against the lit centre.
    const double flatness = sorted[sorted.size() / 10] / static_cast<double>(*hi);
    EXPECT_GT(flatness, previous) << "sigma " << sigma << " (min " << *lo << ")";
    previous = flatness;
  }
}

// cook-torrance.json: a rougher surface spreads the highlight: its peak falls and the area above half of
// the smooth peak's brightness changes; a larger F0 brightens it.
TEST(CourseScenes, CookTorranceRoughnessSpreadsTheHighlight) {
  auto peak = [](const Image& img) { return maxChannel(img, 2, 0, img.width); };
  const Image smooth = renderCourse("cook-torrance.json", {{"materials.metal.roughness", "0.1"}});
  const Image medium = renderCourse("cook-torrance.json", {{"materials.metal.roughness", "0.3"}});
  const Image rough = renderCourse("cook-torrance.json", {{"materials.metal.roughness", "0.6"}});
  EXPECT_GE(peak(smooth), peak(medium));
  EXPECT_GT(peak(medium), peak(rough));
  const Image dull = renderCourse("cook-torrance.json", {{"materials.metal.f0", "0.04"}});
  EXPECT_GT(peak(medium), peak(dull) + 50);
}

// minnaert.json: the light behind the viewer (N·L = N·E), so k = 1/2 gives (N·L)^(2k−1) = 1: an evenly
// bright disc, the full Moon; k = 1 (Lambert) darkens toward the limb.
TEST(CourseScenes, MinnaertHalfIsAnEvenDisc) {
  const std::vector<int> half = objectPixels(renderCourse("minnaert.json"));
  ASSERT_GT(half.size(), 1000u);
  const auto [lo, hi] = std::minmax_element(half.begin(), half.end());
  EXPECT_LE(*hi - *lo, 1);
  const std::vector<int> lambert = objectPixels(renderCourse("minnaert.json", {{"materials.moon.minnaert", "1"}}));
  const auto [llo, lhi] = std::minmax_element(lambert.begin(), lambert.end());
  EXPECT_GT(*lhi - *llo, 100);
}

// toon.json: n bands: the torus has at most (n + 1)·2 colours (a band, or the unlit side, with or without
// the highlight), and at least n + 1 of them.
TEST(CourseScenes, ToonHasItsBands) {
  for (int n : {2, 3, 5}) {
    const Image img = renderCourse("toon.json", {{"materials.paint.toonBands", std::to_string(n)}});
    std::set<std::array<std::uint8_t, 3>> colours;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const std::uint8_t* p = img.pixel(x, y);
        if (p[0] || p[1] || p[2]) colours.insert({p[0], p[1], p[2]});
      }
    EXPECT_LE(colours.size(), static_cast<std::size_t>((n + 1) * 2)) << n << " bands";
    EXPECT_GE(colours.size(), static_cast<std::size_t>(n + 1)) << n << " bands";
  }
}
