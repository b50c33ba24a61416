// Tests of the scene writer (src/io/scene_writer.cpp, include/phong/scene_writer.h): parse → write → parse
// gives the same scene, field by field and in rendered bytes; numbers are written as the shortest text that
// reads back to the same float; mesh files are written by the path as written when it still names the
// file, else absolutely; a bare mesh file's scene is written as a scene file; and what cannot be written is
// an error naming the object.
#include <unistd.h>

#include <atomic>
#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "phong/error.h"
#include "phong/render.h"
#include "phong/scene_io.h"
#include "phong/scene_writer.h"

namespace phong {
namespace {

namespace fs = std::filesystem;

// Bit-exact float comparison: the writer promises the very same floats back, not close ones.
void expectSame(float a, float b, const std::string& what) {
  EXPECT_EQ(std::bit_cast<std::uint32_t>(a), std::bit_cast<std::uint32_t>(b)) << what << ": " << a << " vs " << b;
}
void expectSame(glm::vec3 a, glm::vec3 b, const std::string& what) {
  for (int i = 0; i < 3; ++i) expectSame(a[i], b[i], what + "[" + std::to_string(i) + "]");
}

// Every field a scene file sets, compared exactly (sourcePath and warnings are not the file's content).
void expectSameScene(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.image.width, b.image.width);
  EXPECT_EQ(a.image.height, b.image.height);
  expectSame(a.image.background, b.image.background, "image.background");
  EXPECT_EQ(a.camera.specified, b.camera.specified);
  if (a.camera.specified && b.camera.specified) {
    expectSame(a.camera.position, b.camera.position, "camera.position");
    expectSame(a.camera.target, b.camera.target, "camera.target");
    expectSame(a.camera.up, b.camera.up, "camera.up");
    EXPECT_EQ(a.camera.projection, b.camera.projection);
    expectSame(a.camera.fovy, b.camera.fovy, "camera.fovy");
    expectSame(a.camera.height, b.camera.height, "camera.height");
    expectSame(a.camera.near, b.camera.near, "camera.near");
    expectSame(a.camera.far, b.camera.far, "camera.far");
  }
  EXPECT_EQ(a.render.shading, b.render.shading);
  EXPECT_EQ(a.render.lighting, b.render.lighting);
  EXPECT_EQ(a.render.interpolation, b.render.interpolation);
  EXPECT_EQ(a.render.viewer, b.render.viewer);
  EXPECT_EQ(a.render.cull, b.render.cull);
  EXPECT_EQ(a.render.normals, b.render.normals);
  EXPECT_EQ(a.render.twoSided, b.render.twoSided);
  EXPECT_EQ(a.render.normalize, b.render.normalize);
  expectSame(a.globalAmbient, b.globalAmbient, "globalAmbient");

  ASSERT_EQ(a.lights.size(), b.lights.size());
  for (std::size_t i = 0; i < a.lights.size(); ++i) {
    const Light &x = a.lights[i], &y = b.lights[i];
    const std::string at = "lights[" + std::to_string(i) + "].";
    EXPECT_EQ(x.type, y.type) << at;
    if (x.type != LightType::Directional) expectSame(x.position, y.position, at + "position");
    if (x.type == LightType::Directional) expectSame(x.direction, y.direction, at + "direction");
    expectSame(x.spotDirection, y.spotDirection, at + "spotDirection");
    expectSame(x.spotCutoff, y.spotCutoff, at + "spotCutoff");
    expectSame(x.spotExponent, y.spotExponent, at + "spotExponent");
    expectSame(x.ambient, y.ambient, at + "ambient");
    expectSame(x.diffuse, y.diffuse, at + "diffuse");
    expectSame(x.specular, y.specular, at + "specular");
    expectSame(x.constantAttenuation, y.constantAttenuation, at + "kc");
    expectSame(x.linearAttenuation, y.linearAttenuation, at + "kl");
    expectSame(x.quadraticAttenuation, y.quadraticAttenuation, at + "kq");
  }

  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (std::size_t i = 0; i < a.materials.size(); ++i) {
    const Material &x = a.materials[i], &y = b.materials[i];
    EXPECT_EQ(x.name, y.name);
    expectSame(x.ambient, y.ambient, x.name + ".ambient");
    expectSame(x.diffuse, y.diffuse, x.name + ".diffuse");
    expectSame(x.specular, y.specular, x.name + ".specular");
    expectSame(x.emission, y.emission, x.name + ".emission");
    expectSame(x.shininess, y.shininess, x.name + ".shininess");
  }

  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    const Object &x = a.objects[i], &y = b.objects[i];
    const std::string at = "objects[" + std::to_string(i) + "].";
    EXPECT_EQ(x.source.file, y.source.file) << at;
    ASSERT_EQ(x.parts.size(), y.parts.size()) << at;
    for (std::size_t p = 0; p < x.parts.size(); ++p) {
      EXPECT_EQ(x.parts[p].material, y.parts[p].material) << at << "parts[" << p << "]";
      EXPECT_EQ(x.parts[p].mesh->positions.size(), y.parts[p].mesh->positions.size()) << at;
      EXPECT_EQ(x.parts[p].mesh->indices, y.parts[p].mesh->indices) << at;
    }
    expectSame(x.transform.scale, y.transform.scale, at + "scale");
    expectSame(x.transform.rotateDegrees, y.transform.rotateDegrees, at + "rotate");
    expectSame(x.transform.translate, y.transform.translate, at + "translate");
    EXPECT_EQ(x.shading, y.shading) << at;
    EXPECT_EQ(x.lighting, y.lighting) << at;
    EXPECT_EQ(x.normals, y.normals) << at;
    EXPECT_EQ(x.backMaterial, y.backMaterial) << at;
  }
}

void expectSameImage(const Scene& a, const Scene& b) {
  const Image x = renderScene(a), y = renderScene(b);
  ASSERT_EQ(x.width, y.width);
  ASSERT_EQ(x.height, y.height);
  EXPECT_TRUE(x.rgb == y.rgb) << "the written scene renders differently";
}

// Every key of the format, none at its default, every light type, a material name that needs quoting.
constexpr const char* kEverything = R"({
  "image": {"width": 96, "height": 64, "background": [0.1, 0.2, 0.3]},
  "camera": {"position": [0.5, 2, 7], "target": [0, 0.25, 0], "up": [0.1, 1, 0], "projection": "perspective",
             "fovy": 38.5, "height": 3.5, "near": 0.3, "far": 40},
  "render": {"shading": "gouraud", "lighting": "blinn-phong", "interpolation": "screen", "viewer": "infinite",
             "cull": "none", "normals": "angle", "twoSided": true, "normalize": false},
  "globalAmbient": [0.05, 0.1, 0.15],
  "lights": [
    {"type": "point", "position": [2, 3, 4], "ambient": [0.01, 0.02, 0.03], "diffuse": [0.9, 0.8, 0.7],
     "specular": [0.6, 0.5, 0.4], "constantAttenuation": 0.7, "linearAttenuation": 0.05, "quadraticAttenuation": 0.003},
    {"type": "directional", "direction": [-1, -1, -1], "diffuse": [0.3, 0.3, 0.4], "specular": [0, 0, 0]},
    {"type": "spot", "position": [0, 4, 1], "spotDirection": [0, -1, -0.2], "spotCutoff": 30, "spotExponent": 8,
     "linearAttenuation": 0.1}
  ],
  "materials": {
    "my gold": {"ambient": [0.4, 0.3, 0.1], "diffuse": [0.75, 0.55, 0.2], "specular": [1, 0.95, 0.8],
                "emission": [0.02, 0.01, 0], "shininess": 77.7},
    "back \"side\"": {"diffuse": [0.1, 0.9, 0.1]}
  },
  "objects": [
    {"mesh": {"primitive": "sphere", "radius": 0.9, "segments": 18, "rings": 9}, "material": "my gold",
     "backMaterial": "back \"side\"", "shading": "phong", "lighting": "phong", "normals": "file",
     "transform": {"scale": [1, 0.5, 2], "rotate": [10, 20, 30], "translate": [-1, 0.5, 0]}},
    {"mesh": {"primitive": "torus", "R": 0.65, "r": 0.28, "segments": 20, "rings": 10},
     "transform": {"scale": 1.5, "translate": [1.2, 0, 0]}},
    {"mesh": {"primitive": "cube", "size": 0.75}, "shading": "flat", "lighting": "lambert"},
    {"mesh": {"primitive": "plane", "size": 6, "subdivisions": 3}, "transform": {"translate": [0, -1, 0]}}
  ]
})";

TEST(SceneWriter, EveryKeyRoundTripsExactly) {
  const Scene original = parseScene(kEverything, "everything.json");
  const std::string text = sceneToJson(original, "everything.json");
  const Scene again = parseScene(text, "everything.json");
  expectSameScene(original, again);
  expectSameImage(original, again);
  // Written once more, the text is the same: nothing drifts.
  EXPECT_EQ(sceneToJson(again, "everything.json"), text);
}

TEST(SceneWriter, DemoSceneRendersTheSame) {
  Scene demo = demoScene();
  demo.image.width = 240;
  demo.image.height = 135;
  const Scene again = parseScene(sceneToJson(demo, "demo-saved.json"), "demo-saved.json");
  expectSameScene(demo, again);
  expectSameImage(demo, again);
}

TEST(SceneWriter, DefaultsAreWrittenOutAndCameraOnlyWhenGiven) {
  const std::string text = sceneToJson(parseScene("{}", "empty.json"), "empty.json");
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j.at("version"), 1);
  EXPECT_EQ(j.at("image").at("width"), 640);
  EXPECT_EQ(j.at("render").at("shading"), "phong");
  EXPECT_EQ(j.at("render").at("normalize"), true);
  EXPECT_EQ(j.at("globalAmbient"), nlohmann::json::parse("[0.2, 0.2, 0.2]"));
  EXPECT_FALSE(j.contains("camera")) << "no camera: the scene keeps its automatic framing";
  EXPECT_TRUE(j.at("lights").empty());
  EXPECT_TRUE(j.at("objects").empty());
}

TEST(SceneWriter, ShortestNumbersThatReadBackToTheSameFloat) {
  const std::string text = sceneToJson(parseScene(kEverything, "e.json"), "e.json");
  // 0.1f is 0.100000001490116...; the shortest text giving that float back is "0.1".
  EXPECT_NE(text.find(R"("background": [0.1, 0.2, 0.3])"), std::string::npos) << text;
  EXPECT_NE(text.find(R"("shininess": 77.7,)"), std::string::npos) << text;
  // A directional light gets only its own keys (the parser rejects position or attenuation on it).
  EXPECT_NE(text.find(R"({"type": "directional", "direction": [-1, -1, -1], "ambient": [0, 0, 0], )"
                      R"("diffuse": [0.3, 0.3, 0.4], "specular": [0, 0, 0]})"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(R"("transform": {"scale": 1.5, "translate": [1.2, 0, 0]})"), std::string::npos) << text;

  // Random floats of every magnitude survive text and back bit for bit.
  std::mt19937 random(12345);
  std::uniform_int_distribution<std::uint32_t> bits;
  for (int i = 0; i < 2000; ++i) {
    float v = std::bit_cast<float>(bits(random));
    if (!std::isfinite(v)) continue;
    Scene s = parseScene("{}", "n.json");
    s.globalAmbient = glm::vec3(v, -v, v * 0.5f);
    const Scene back = parseScene(sceneToJson(s, "n.json"), "n.json");
    expectSame(back.globalAmbient, s.globalAmbient, "globalAmbient");
  }
}

TEST(SceneWriter, ObjectBuiltInCodeIsAnErrorNamingIt) {
  Scene s = parseScene(R"({"objects": [{"mesh": {"primitive": "cube"}}]})", "s.json");
  Object extra;
  extra.parts = s.objects[0].parts;
  s.objects.push_back(extra);
  try {
    sceneToJson(s, "out.json");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Output);
    EXPECT_EQ(e.file(), "out.json");
    EXPECT_EQ(e.where(), "objects[1]");
  }
}

// ---- mesh files -----------------------------------------------------------------------------------------

class SceneWriterFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    dir_ = fs::temp_directory_path() /
           ("phong-writer-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::create_directories(dir_ / "meshes");
    fs::create_directories(dir_ / "elsewhere");
    // Two triangles facing +Z with two materials of their own, and a square without materials.
    write("meshes/two.mtl", "newmtl red\nKd 0.9 0.1 0.1\nKs 0.5 0.5 0.5\nNs 20\nnewmtl blue\nKd 0.1 0.1 0.9\n");
    write("meshes/two.obj",
          "mtllib two.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nusemtl red\nf 1 2 3\nusemtl blue\nf 1 3 4\n");
    write("meshes/square.obj", "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3 4\n");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string write(const std::string& relative, const std::string& text) const {
    const fs::path p = dir_ / relative;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  static std::string read(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  fs::path dir_;
};

constexpr const char* kWithMeshes = R"({
  "image": {"width": 64, "height": 48},
  "camera": {"position": [0, 0, 4]},
  "materials": {"grey": {"diffuse": [0.5, 0.5, 0.5]}},
  "objects": [
    {"mesh": "meshes/two.obj", "transform": {"translate": [-1, 0, 0]}},
    {"mesh": "meshes/square.obj", "material": "grey", "transform": {"translate": [1.2, 0, 0]}}
  ]
})";

TEST_F(SceneWriterFiles, SavedBesideTheSourceKeepsRelativePathsAndMaterialNames) {
  const std::string source = write("scene.json", kWithMeshes);
  const Scene original = loadSceneFile(source);
  ASSERT_EQ(sceneMaterialCount(original), 2);  // default, grey; then meshes/two.obj:red and :blue
  const std::string saved = (dir_ / "saved.json").string();
  saveSceneFile(original, saved);
  const nlohmann::json j = nlohmann::json::parse(read(saved));
  EXPECT_EQ(j.at("objects")[0].at("mesh"), "meshes/two.obj");
  EXPECT_FALSE(j.at("objects")[0].contains("material")) << "its parts keep the file's own materials";
  EXPECT_EQ(j.at("objects")[1].at("material"), "grey");
  EXPECT_EQ(j.at("materials").size(), 1u) << "the file's materials come back with the file";
  const Scene again = loadSceneFile(saved);
  expectSameScene(original, again);
  expectSameImage(original, again);
}

TEST_F(SceneWriterFiles, SavedElsewhereWritesAbsolutePaths) {
  const Scene original = loadSceneFile(write("scene.json", kWithMeshes));
  const std::string saved = (dir_ / "elsewhere" / "saved.json").string();
  saveSceneFile(original, saved);
  const nlohmann::json j = nlohmann::json::parse(read(saved));
  const fs::path written = j.at("objects")[0].at("mesh").get<std::string>();
  EXPECT_TRUE(written.is_absolute()) << written;
  EXPECT_TRUE(fs::equivalent(written, dir_ / "meshes" / "two.obj"));
  const Scene again = loadSceneFile(saved);
  expectSameImage(original, again);
  // The file's materials are named by the path as written, so here they carry the absolute path.
  EXPECT_EQ(again.materials.back().name, written.string() + ":blue");
}

TEST_F(SceneWriterFiles, BareMeshFileBecomesASceneFile) {
  const std::string mesh = (dir_ / "meshes" / "square.obj").string();
  const Scene bare = sceneForMeshFile(mesh);
  const std::string saved = (dir_ / "elsewhere" / "bare.json").string();
  saveSceneFile(bare, saved);
  const nlohmann::json j = nlohmann::json::parse(read(saved));
  EXPECT_EQ(j.at("objects")[0].at("mesh"), fs::absolute(mesh).lexically_normal().string());
  EXPECT_EQ(j.at("objects")[0].at("material"), "grey-plastic");
  EXPECT_EQ(j.at("lights").size(), 3u) << "the three-point rig";
  const Scene again = loadSceneFile(saved);
  expectSameScene(bare, again);
  expectSameImage(bare, again);
}

}  // namespace
}  // namespace phong
