// phong batch (issue 20, phong/batch.h): job files and their errors, shards, orbits, cameras.json, the
// files of a run, shards against one run, resume, failures. Expected values are computed here: orbit
// positions from their angles, K from the field of view, pixels by a Renderer and renderAovs on the same
// scene and camera, files decoded with libpng and by hand (PFM, .npy).
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <map>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <png.h>
#include <glm/trigonometric.hpp>
#include <glm/geometric.hpp>

#include "batch/views.h"
#include "phong/aov.h"
#include "phong/batch.h"
#include "phong/error.h"
#include "phong/image.h"
#include "phong/render.h"
#include "phong/scene_io.h"

using namespace phong;
using namespace phong::batch;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("phong-batch-" + std::to_string(::getpid()) + "-" + std::to_string(std::random_device{}()));
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path / name, std::ios::binary) << text; }
};

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Two objects (so that object ids mean something), small images.
const char* kPairScene = R"({"image": {"width": 40, "height": 30},
  "objects": [{"mesh": {"primitive": "torus"}, "transform": {"translate": [-1, 0, 0]}},
              {"mesh": {"primitive": "sphere"}, "transform": {"translate": [1, 0, 0]}}]})";

// A job folder with the pair scene and a job file of `lines`.
struct Dataset {
  TempDir dir;
  explicit Dataset(const std::string& lines) {
    dir.write("pair.json", kPairScene);
    dir.write("jobs.jsonl", lines);
  }
  std::string jobs() const { return dir.file("jobs.jsonl"); }
};

std::string jobError(const std::string& line) {
  Dataset d(line + "\n");
  try {
    readJobs(d.jobs());
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

// Every file under `root` but the manifests, by relative path.
std::map<std::string, std::string> datasetFiles(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), root).string();
    if (rel.rfind("manifest/", 0) == 0) continue;
    files[rel] = readText(e.path());
  }
  return files;
}

// The files that differ between two datasets (names only: the contents are binary).
std::string differences(const std::map<std::string, std::string>& a, const std::map<std::string, std::string>& b) {
  std::string d;
  for (const auto& [name, bytes] : a)
    if (!b.count(name)) d += " only-first:" + name;
    else if (b.at(name) != bytes) d += " differs:" + name;
  for (const auto& [name, bytes] : b)
    if (!a.count(name)) d += " only-second:" + name;
  return d;
}

// A 16-bit grey PNG's samples, decoded by libpng.
std::vector<std::uint16_t> readGrey16(const fs::path& p, int& w, int& h) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_file(&image, p.c_str())) << p;
  EXPECT_EQ(image.format & PNG_FORMAT_FLAG_LINEAR, PNG_FORMAT_FLAG_LINEAR) << "a 16-bit file";
  image.format = PNG_FORMAT_LINEAR_Y;
  w = static_cast<int>(image.width);
  h = static_cast<int>(image.height);
  std::vector<std::uint16_t> v(static_cast<std::size_t>(w) * h);
  EXPECT_TRUE(png_image_finish_read(&image, nullptr, v.data(), 0, nullptr)) << image.message;
  return v;
}

// A PFM's floats, rows top to bottom.
std::vector<float> readPfm(const fs::path& p, int& w, int& h, int& channels) {
  const std::string s = readText(p);
  std::istringstream in(s);
  std::string magic;
  float scale = 0;
  in >> magic >> w >> h >> scale;
  in.get();
  channels = magic == "PF" ? 3 : 1;
  EXPECT_LT(scale, 0) << "little-endian";
  const std::size_t at = static_cast<std::size_t>(in.tellg()), row = static_cast<std::size_t>(w) * channels;
  std::vector<float> v(row * h);
  EXPECT_EQ(s.size(), at + v.size() * 4);
  for (int y = 0; y < h; ++y) std::memcpy(&v[static_cast<std::size_t>(h - 1 - y) * row], s.data() + at + y * row * 4, row * 4);
  return v;
}

}  // namespace

TEST(BatchJobs, LinesAreReadWithTheirSettings) {
  Dataset d(R"({"id": "a", "scene": "pair.json", "orbit": {"count": 6, "elevation": [10, 40]}, "image": {"width": 32}, "aovs": ["color", "depth"]}

{"id": "b", "scene": "pair.json", "views": [{"position": [0, 0, 6]}, {"position": [3, 3, 3], "fovy": 30}], "render": {"shading": "flat"}}
{"id": "c", "scene": "pair.json"}
)");
  const JobList list = readJobs(d.jobs());
  ASSERT_EQ(list.jobs.size(), 3u);
  EXPECT_EQ(list.viewCount(), 6u + 2u + 1u);
  EXPECT_EQ(list.jobs[0].orbit->count, 6);
  EXPECT_FLOAT_EQ(list.jobs[0].orbit->elevationMax, 40.0f);
  EXPECT_EQ(list.jobs[0].outputs, (std::vector<Output>{Output::Color, Output::Depth}));
  ASSERT_EQ(list.jobs[0].edits.size(), 1u);
  EXPECT_EQ(list.jobs[0].edits[0].key, "image.width");
  EXPECT_EQ(list.jobs[1].line, 3) << "a blank line still counts";
  ASSERT_EQ(list.jobs[1].views.size(), 2u);
  EXPECT_FLOAT_EQ(list.jobs[1].views[1].fovy, 30.0f);
  EXPECT_TRUE(list.jobs[1].views[1].specified);
  EXPECT_EQ(list.jobs[2].viewCount(), 1);
}

TEST(BatchJobs, BadLinesNameTheFileLineAndKey) {
  struct Case {
    std::string line, says;
  };
  for (const Case& c : std::vector<Case>{
           {R"({"id": "a", "scene": "pair.json", "orbit": {"count": 0}})", "jobs.jsonl:1: orbit.count: must be between 1"},
           {R"({"id": "a", "scene": "pair.json", "views": [{"fovy": 200}]})", "jobs.jsonl:1: views[0].fovy:"},
           {R"({"id": "a", "scene": "pair.json", "views": [{"position": [0, 0, 5]}, {"positon": [1, 2, 3]}]})", "jobs.jsonl:1: views[1].positon: unknown key"},
           {R"({"id": "a", "scene": "pair.json", "image": {"width": -3}})", "jobs.jsonl:1: image.width:"},
           {R"({"id": "a", "scene": "pair.json", "render": {"shading": "smooth"}})", "jobs.jsonl:1: render.shading:"},
           {R"({"id": "a", "scene": "missing.json"})", "jobs.jsonl:1: scene: no such file"},
           {R"({"id": "a", "mesh": "pair.json"})", "jobs.jsonl:1: mesh: a .json file is a scene"},
           {R"({"id": "a", "scene": "pair.json", "mesh": "x.obj"})", "exactly one of \"mesh\" and \"scene\""},
           {R"({"id": "../up", "scene": "pair.json"})", "jobs.jsonl:1: id: '../up' is not a folder name"},
           {R"({"id": "manifest", "scene": "pair.json"})", "is not a folder name"},
           {R"({"scene": "pair.json"})", "needs an \"id\""},
           {R"({"id": "a", "scene": "pair.json", "aovs": ["color", "color"]})", "jobs.jsonl:1: aovs[1]: 'color' is asked for twice"},
           {R"({"id": "a", "scene": "pair.json", "aovs": ["albedo"]})", "jobs.jsonl:1: aovs[0]: must be one of"},
           {R"({"id": "a", "scene": "pair.json", "orbit": {"count": 3, "elevation": [40, 10]}})", "low > high"},
           {R"({"id": "a", "scene": "pair.json", "orbit": {"count": 3}, "views": [{}]})", "not both"},
           {R"({"id": "a", "scene": "pair.json", "colour": 1})", "jobs.jsonl:1: colour: unknown key"},
           {R"({"id": "a", "scene": "pair.json",)", "jobs.jsonl:1: not a JSON object"},
           {R"([1, 2])", "a job must be a JSON object"},
       }) {
    const std::string what = jobError(c.line);
    EXPECT_NE(what.find(c.says), std::string::npos) << c.line << "\n  gave: " << what;
    EXPECT_EQ(what.find('\n'), std::string::npos);
  }
  Dataset twice(R"({"id": "a", "scene": "pair.json"}
{"id": "a", "scene": "pair.json"}
)");
  try {
    readJobs(twice.jobs());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("jobs.jsonl:2: id: 'a' is also the id of line 1"), std::string::npos) << e.what();
  }
}

TEST(BatchShards, EveryViewOnceInContiguousBalancedRuns) {
  JobList list;
  for (int count : {7, 1, 12, 3, 5}) {
    Job j;
    j.id = "j" + std::to_string(list.jobs.size());
    Orbit o;
    o.count = count;
    j.orbit = o;
    list.jobs.push_back(j);
  }
  const std::size_t total = list.viewCount();
  for (int n : {1, 2, 3, 4, 7, 28, 40}) {
    std::vector<ViewRef> all;
    std::size_t smallest = total, largest = 0;
    for (int i = 0; i < n; ++i) {
      const std::vector<ViewRef> part = shardViews(list, {i, n});
      smallest = std::min(smallest, part.size());
      largest = std::max(largest, part.size());
      all.insert(all.end(), part.begin(), part.end());
    }
    ASSERT_EQ(all.size(), total) << n << " shards";
    std::size_t k = 0;
    for (std::size_t j = 0; j < list.jobs.size(); ++j)
      for (int v = 0; v < list.jobs[j].viewCount(); ++v, ++k) EXPECT_EQ(all[k], (ViewRef{j, v})) << n << " shards, view " << k;
    EXPECT_LE(largest - smallest, 1u) << n << " shards";
  }
  EXPECT_EQ(parseShard("3/8"), (Shard{3, 8}));
  for (const char* bad : {"8/8", "-1/4", "1", "a/b", "1/0", "1/2x", ""}) EXPECT_THROW(parseShard(bad), Error) << bad;
}

TEST(BatchViews, OrbitPointsAreWhereTheirAnglesSay) {
  Scene scene = parseScene(kPairScene, "pair.json");
  Job job;
  Orbit o;
  o.count = 8;
  o.elevationMin = 10;
  o.elevationMax = 45;
  o.azimuth = 20;
  job.orbit = o;
  const Bounds b = sceneBounds(scene);
  const glm::dvec3 centre = 0.5 * (glm::dvec3(b.min) + glm::dvec3(b.max));
  double distance = -1;
  for (int v = 0; v < o.count; ++v) {
    const CameraSettings c = viewCamera(job, v, scene);
    const glm::dvec3 d = glm::dvec3(c.position) - centre;
    const double r = glm::length(d);
    if (v == 0) distance = r;
    EXPECT_NEAR(r, distance, 1e-4 * r) << "every view at one distance";
    EXPECT_NEAR(glm::degrees(std::asin(d.y / r)), 10.0 + 35.0 * v / 7.0, 1e-3) << v;
    const double azimuth = glm::degrees(std::atan2(d.x, d.z));
    EXPECT_NEAR(std::remainder(azimuth - (20.0 + 45.0 * v), 360.0), 0.0, 1e-3) << v;
    EXPECT_NEAR(glm::length(glm::dvec3(c.target) - centre), 0.0, 1e-6);
  }
  // "auto" is the default framing's distance: view 0 of an orbit at elevation 0, azimuth 0 is the default camera.
  Orbit front;
  front.count = 1;
  job.orbit = front;
  const CameraSettings c = viewCamera(job, 0, scene);
  Scene framed = scene;
  framed.camera = c;
  EXPECT_EQ(resolveCamera(framed).viewFromWorld, resolveCamera(scene).viewFromWorld);
  EXPECT_EQ(resolveCamera(framed).clipFromView, resolveCamera(scene).clipFromView);
}

TEST(BatchViews, CameraRecordsGiveKAndTheOpenCvPose) {
  Scene scene = parseScene(kPairScene, "pair.json");
  // A camera with intrinsics: the record's K is K.
  CameraSettings c;
  c.specified = true;
  c.position = {0.5f, 1.0f, 6.0f};
  c.intrinsics = CameraIntrinsics{50.0f, 45.0f, 19.0f, 16.5f};
  scene.camera = c;
  json r = cameraRecord(c, resolveCamera(scene), 40, 30);
  EXPECT_NEAR(r["K"][0][0].get<double>(), 50.0, 1e-4);
  EXPECT_NEAR(r["K"][1][1].get<double>(), 45.0, 1e-4);
  EXPECT_NEAR(r["K"][0][2].get<double>(), 19.0, 1e-4);
  EXPECT_NEAR(r["K"][1][2].get<double>(), 16.5, 1e-4);
  // OpenCV's pose: the camera looks along its +z at the target, its +y points down the image.
  const json& T = r["worldFromCamera"];
  const glm::dvec3 eye(T[0][3].get<double>(), T[1][3].get<double>(), T[2][3].get<double>());
  const glm::dvec3 forward(T[0][2].get<double>(), T[1][2].get<double>(), T[2][2].get<double>());
  const glm::dvec3 down(T[0][1].get<double>(), T[1][1].get<double>(), T[2][1].get<double>());
  EXPECT_NEAR(glm::length(eye - glm::dvec3(0.5, 1.0, 6.0)), 0.0, 1e-5);
  EXPECT_NEAR(glm::dot(forward, glm::normalize(glm::dvec3(0, 0, 0) - eye)), 1.0, 1e-6);
  EXPECT_LT(down.y, 0.0);
  EXPECT_EQ(r["convention"], "opencv");
  // A field of view: fy = (H/2) / tan(fovy/2), square pixels, the principal point at the image centre.
  CameraSettings f;
  f.specified = true;
  f.fovy = 50.0f;
  scene.camera = f;
  r = cameraRecord(f, resolveCamera(scene), 40, 30);
  const double fy = 15.0 / std::tan(glm::radians(25.0));
  EXPECT_NEAR(r["K"][1][1].get<double>(), fy, 1e-4 * fy);
  EXPECT_NEAR(r["K"][0][0].get<double>(), fy, 1e-4 * fy);
  EXPECT_NEAR(r["K"][0][2].get<double>(), 19.5, 1e-4);
  EXPECT_NEAR(r["K"][1][2].get<double>(), 14.5, 1e-4);
}

TEST(BatchRun, FilesHoldTheRendererAndAovPixels) {
  Dataset d(R"({"id": "pair", "scene": "pair.json", "orbit": {"count": 3, "elevation": [20, 40]}, "aovs": ["color", "depth", "object_id", "triangle_id", "normal"]})"
            "\n");
  const JobList list = readJobs(d.jobs());
  RunOptions options;
  options.outputDir = d.dir.file("out");
  const Summary s = run(list, options);
  EXPECT_EQ(s.rendered, 3u);
  EXPECT_EQ(s.failed, 0u);
  Scene scene = loadSceneFile(d.dir.file("pair.json"));
  for (int v = 0; v < 3; ++v) {
    Scene view = scene;
    view.camera = viewCamera(list.jobs[0], v, scene);
    const fs::path stem = fs::path(options.outputDir) / "pair" / (v == 0 ? "0000" : v == 1 ? "0001" : "0002");
    const Image expected = renderScene(view);
    const Image color = readPng(stem.string() + ".png");
    EXPECT_TRUE(color.rgb == expected.rgb) << v;
    const AovBuffers aov = renderAovs(view);
    int w = 0, h = 0, channels = 0;
    const std::vector<float> depth = readPfm(stem.string() + ".depth.pfm", w, h, channels);
    ASSERT_EQ(w * h, 40 * 30);
    EXPECT_EQ(channels, 1);
    EXPECT_EQ(std::memcmp(depth.data(), aov.viewDepth.data(), depth.size() * 4), 0) << v;
    const std::vector<float> normal = readPfm(stem.string() + ".normal.pfm", w, h, channels);
    EXPECT_EQ(channels, 3);
    EXPECT_EQ(std::memcmp(normal.data(), aov.normal.data(), normal.size() * 4), 0) << v;
    const std::vector<std::uint16_t> ids = readGrey16(stem.string() + ".object_id.png", w, h);
    const std::vector<float> triangles = readPfm(stem.string() + ".triangle_id.pfm", w, h, channels);
    std::set<int> seen;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      EXPECT_EQ(ids[i], aov.objectId[i] == kNoId ? 0 : aov.objectId[i] + 1) << i;
      EXPECT_EQ(triangles[i], aov.triangleId[i] == kNoId ? -1.0f : static_cast<float>(aov.triangleId[i])) << i;
      seen.insert(ids[i]);
    }
    EXPECT_EQ(seen, (std::set<int>{0, 1, 2})) << "both objects and background in view " << v;
  }
  const json cameras = json::parse(readText(fs::path(options.outputDir) / "pair" / "cameras.json"));
  EXPECT_EQ(cameras["views"].size(), 3u);
  // The manifest: a line per view, its hashes the files'.
  std::istringstream manifest(readText(fs::path(options.outputDir) / "manifest" / "0-of-1.jsonl"));
  int lines = 0;
  for (std::string line; std::getline(manifest, line); ++lines) {
    const json j = json::parse(line);
    EXPECT_EQ(j["id"], "pair");
    EXPECT_EQ(j["files"].size(), 5u);
  }
  EXPECT_EQ(lines, 3);
}

TEST(BatchRun, ShardsTogetherWriteTheFilesOfOneRun) {
  Dataset d(R"({"id": "one", "scene": "pair.json", "orbit": {"count": 5, "elevation": [0, 60]}, "aovs": ["color", "object_id"]}
{"id": "two", "scene": "pair.json", "views": [{"position": [0, 4, 4]}, {"position": [4, 0, 4]}], "render": {"shading": "gouraud"}}
{"id": "three", "scene": "pair.json", "orbit": {"count": 4, "elevation": 30}, "aovs": ["depth"]}
)");
  const JobList list = readJobs(d.jobs());
  RunOptions whole;
  whole.outputDir = d.dir.file("whole");
  run(list, whole);
  const auto expected = datasetFiles(whole.outputDir);
  EXPECT_EQ(expected.size(), 5u * 2 + 2 + 4 + 3) << "files and three cameras.json";
  for (int n : {2, 3, 5}) {
    RunOptions part;
    part.outputDir = d.dir.file("sharded-" + std::to_string(n));
    part.workers = 1 + n % 2;
    for (int i = n - 1; i >= 0; --i) {  // any order
      part.shard = {i, n};
      run(list, part);
    }
    EXPECT_EQ(differences(datasetFiles(part.outputDir), expected), "") << n << " shards";
    EXPECT_EQ(std::distance(fs::directory_iterator(fs::path(part.outputDir) / "manifest"), fs::directory_iterator()), n);
  }
}

TEST(BatchRun, ResumeRedoesOnlyWhatIsMissingOrChanged) {
  Dataset d(R"({"id": "pair", "scene": "pair.json", "orbit": {"count": 6, "elevation": [10, 50]}, "aovs": ["color", "depth"]})"
            "\n");
  const JobList list = readJobs(d.jobs());
  RunOptions options;
  options.outputDir = d.dir.file("out");
  run(list, options);
  const auto expected = datasetFiles(options.outputDir);
  const fs::path out(options.outputDir);
  fs::remove(out / "pair" / "0002.png");                        // lost
  std::ofstream(out / "pair" / "0004.depth.pfm", std::ios::binary | std::ios::app) << "x";  // damaged
  std::ofstream(out / "pair" / ".0005.png.tmp-Ab12Cd") << "left by a killed run";
  {  // a manifest line cut short by a kill
    std::ofstream(out / "manifest" / "0-of-1.jsonl", std::ios::app) << "{\"id\": \"pair\", \"vi";
  }
  options.resume = true;
  const Summary s = run(list, options);
  EXPECT_EQ(s.rendered, 2u);
  EXPECT_EQ(s.skipped, 4u);
  EXPECT_EQ(differences(datasetFiles(options.outputDir), expected), "") << "the same files, the stray temporary gone";
  std::istringstream manifest(readText(out / "manifest" / "0-of-1.jsonl"));
  std::set<int> views;
  for (std::string line; std::getline(manifest, line);) views.insert(json::parse(line)["view"].get<int>());
  EXPECT_EQ(views, (std::set<int>{0, 1, 2, 3, 4, 5}));
  // Nothing to do: nothing rendered.
  EXPECT_EQ(run(list, options).rendered, 0u);
}

TEST(BatchRun, AFailingJobIsRecordedAndTheOthersAreRendered) {
  Dataset d(R"({"id": "broken", "mesh": "broken.obj", "orbit": {"count": 2}}
{"id": "pair", "scene": "pair.json"}
)");
  d.dir.write("broken.obj", "v 1 2\nf 1 2 3\n");
  RunOptions options;
  options.outputDir = d.dir.file("out");
  const Summary s = run(readJobs(d.jobs()), options);
  EXPECT_EQ(s.failed, 2u);
  EXPECT_EQ(s.rendered, 1u);
  ASSERT_EQ(s.failures.size(), 1u);
  EXPECT_NE(s.failures[0].find("broken: "), std::string::npos) << s.failures[0];
  EXPECT_NE(s.failures[0].find("broken.obj:1"), std::string::npos) << s.failures[0];
  EXPECT_TRUE(fs::exists(fs::path(options.outputDir) / "pair" / "0000.png"));
  const std::string manifest = readText(fs::path(options.outputDir) / "manifest" / "0-of-1.jsonl");
  EXPECT_NE(manifest.find("\"error\""), std::string::npos);
}

TEST(BatchRun, NpyArraysHoldTheSameValues) {
  Dataset d(R"({"id": "pair", "scene": "pair.json", "aovs": ["depth", "object_id", "normal"]})"
            "\n");
  RunOptions options;
  options.outputDir = d.dir.file("out");
  options.arrays = ArrayFormat::Npy;
  run(readJobs(d.jobs()), options);
  const AovBuffers aov = renderAovs(loadSceneFile(d.dir.file("pair.json")));
  auto npy = [&](const std::string& name, const std::string& descr, const std::string& shape) {
    const std::string s = readText(fs::path(options.outputDir) / "pair" / name);
    EXPECT_EQ(s.compare(0, 6, "\x93NUMPY"), 0);
    const std::size_t headerLength = static_cast<unsigned char>(s[8]) | static_cast<unsigned char>(s[9]) << 8;
    const std::string header = s.substr(10, headerLength);
    EXPECT_EQ((10 + headerLength) % 64, 0u) << "data aligned";
    EXPECT_NE(header.find("'descr': '" + descr + "'"), std::string::npos) << header;
    EXPECT_NE(header.find("'shape': " + shape), std::string::npos) << header;
    return s.substr(10 + headerLength);
  };
  const std::string depth = npy("0000.depth.npy", "<f4", "(30, 40)");
  ASSERT_EQ(depth.size(), 40u * 30 * 4);
  EXPECT_EQ(std::memcmp(depth.data(), aov.viewDepth.data(), depth.size()), 0);
  const std::string normal = npy("0000.normal.npy", "<f4", "(30, 40, 3)");
  EXPECT_EQ(std::memcmp(normal.data(), aov.normal.data(), normal.size()), 0);
  const std::string ids = npy("0000.object_id.npy", "<i4", "(30, 40)");
  for (std::size_t i = 0; i < aov.objectId.size(); ++i) {
    std::int32_t id = 0;
    std::memcpy(&id, ids.data() + 4 * i, 4);
    EXPECT_EQ(id, aov.objectId[i] == kNoId ? -1 : static_cast<std::int32_t>(aov.objectId[i])) << i;
  }
}
