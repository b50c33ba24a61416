// The command-line program, run as a user runs it: exit codes, one-line errors naming the file and the
// place, no output file on failure, an existing output file left untouched, overrides, --benchmark.
#include <sys/wait.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "phong/image.h"
#include "phong/render.h"

namespace fs = std::filesystem;

namespace {

struct CliRun {
  int exitCode;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

class Cli : public testing::Test {
 protected:
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("phong-cli-" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" +
           std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }

  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

  CliRun run(const std::string& args) {
    const fs::path outFile = dir / "stdout.txt", errFile = dir / "stderr.txt";
    const std::string cmd = std::string("'") + PHONG_CLI + "' " + args + " >'" + outFile.string() + "' 2>'" +
                            errFile.string() + "'";
    const int status = std::system(cmd.c_str());
    CliRun r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(outFile), slurp(errFile)};
    fs::remove(outFile);
    fs::remove(errFile);
    return r;
  }

  // Only the files the test made itself: no output, no temporary file left behind.
  int filesInDir() const {
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir)) n += e.is_regular_file();
    return n;
  }

  // A bad scene: exit 1, one line on stderr naming the file and containing `expect`, and no output file.
  void expectBadScene(const std::string& json, const std::string& expect) {
    SCOPED_TRACE(json);
    const fs::path scene = write("bad.json", json);
    const int before = filesInDir();
    const CliRun r = run("render '" + scene.string() + "' -o '" + (dir / "out.png").string() + "'");
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_NE(r.err.find(scene.string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.png"));
    EXPECT_EQ(filesInDir(), before);
  }
};

const char* kGoodScene = R"({"image": {"width": 64, "height": 48},
  "objects": [{"mesh": {"primitive": "sphere"}}]})";

}  // namespace

TEST_F(Cli, RendersASceneFile) {
  const fs::path scene = write("s.json", kGoodScene);
  const CliRun r = run("render '" + scene.string() + "' -o '" + (dir / "out.png").string() + "'");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const phong::Image image = phong::readPng((dir / "out.png").string());
  EXPECT_EQ(image.width, 64);
  EXPECT_EQ(image.height, 48);
  // The sphere is framed in the middle and lit: the centre pixel is not the black background.
  const std::uint8_t* centre = image.pixel(32, 24);
  EXPECT_GT(centre[0] + centre[1] + centre[2], 30);
}

TEST_F(Cli, RendersABareMeshFile) {
  const fs::path mesh = write("tri.obj", "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n");
  const CliRun r = run("render '" + mesh.string() + "' -o '" + (dir / "out.png").string() + "' --width 80 --height 60");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const phong::Image image = phong::readPng((dir / "out.png").string());
  EXPECT_EQ(image.width, 80);
  EXPECT_EQ(image.height, 60);
  const std::uint8_t* centre = image.pixel(40, 30);
  EXPECT_GT(centre[0] + centre[1] + centre[2], 30);
}

TEST_F(Cli, OverridesChangeTheImage) {
  const fs::path scene = write("s.json", kGoodScene);
  ASSERT_EQ(run("render '" + scene.string() + "' -o '" + (dir / "a.png").string() + "' --shading phong").exitCode, 0);
  ASSERT_EQ(run("render '" + scene.string() + "' -o '" + (dir / "b.png").string() +
                "' --shading flat --lighting blinn-phong --interpolation screen --viewer infinite --cull none "
                "--normals average --width 32 --height 24")
                .exitCode,
            0);
  const phong::Image b = phong::readPng((dir / "b.png").string());
  EXPECT_EQ(b.width, 32);
  EXPECT_EQ(b.height, 24);
}

TEST_F(Cli, Benchmark) {
  const fs::path scene = write("s.json", kGoodScene);
  const CliRun r = run("render '" + scene.string() + "' --benchmark 3");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"], 3);
  EXPECT_EQ(j["width"], 64);
  EXPECT_EQ(j["height"], 48);
  EXPECT_GT(j["triangles"].get<int>(), 100);
  EXPECT_LE(j["min_ms"].get<double>(), j["median_ms"].get<double>());
  EXPECT_LE(j["median_ms"].get<double>(), j["max_ms"].get<double>());
  EXPECT_EQ(j["samples"], 1);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1);
  const CliRun four = run("render '" + scene.string() + "' --benchmark 1 --samples 4");
  ASSERT_EQ(four.exitCode, 0) << four.err;
  EXPECT_EQ(nlohmann::json::parse(four.out)["samples"], 4);
}

TEST_F(Cli, VersionAndHelp) {
  CliRun r = run("--version");
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find("phong " PHONG_VERSION), std::string::npos) << r.out;
  r = run("--help");
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find("Examples"), std::string::npos);
  EXPECT_NE(r.out.find("render"), std::string::npos);
  r = run("render --help");
  EXPECT_EQ(r.exitCode, 0);
  for (const char* option : {"--width", "--height", "--shading", "--lighting", "--interpolation", "--viewer", "--cull",
                             "--normals", "--benchmark", "Examples"})
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
}

TEST_F(Cli, UsageErrorsExit2) {
  const fs::path scene = write("s.json", kGoodScene);
  EXPECT_EQ(run("").exitCode, 2);
  EXPECT_EQ(run("frobnicate").exitCode, 2);
  EXPECT_EQ(run("render '" + scene.string() + "' -o x.png --shading glossy").exitCode, 2);
  EXPECT_EQ(run("render '" + scene.string() + "' -o x.png --width 0").exitCode, 2);
  EXPECT_EQ(run("render '" + scene.string() + "' -o x.png --no-such-option").exitCode, 2);
  EXPECT_EQ(run("render '" + scene.string() + "'").exitCode, 2);  // neither -o nor --benchmark
  EXPECT_FALSE(fs::exists("x.png"));
}

TEST_F(Cli, MissingSceneFile) {
  const std::string missing = (dir / "nope.json").string();
  const CliRun r = run("render '" + missing + "' -o '" + (dir / "out.png").string() + "'");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.png"));
}

TEST_F(Cli, BadScenes) {
  expectBadScene("{\n  \"image\": {\"width\": 64,,}\n}", ":2:");  // syntax: names the line
  expectBadScene(R"({"image": {"width": "wide"}})", "image.width");
  expectBadScene(R"({"camera": {"fov": 45}})", "camera.fov");
  expectBadScene(R"({"lights": [{"difuse": [1, 1, 1]}]})", "lights[0].difuse");
  expectBadScene(R"({"objects": [{"mesh": {"primitive": "sphere"}, "material": "nope"}]})", "objects[0].material");
  expectBadScene(R"({"image": {"width": 0}})", "image.width");
  expectBadScene(R"({"image": {"height": -5}})", "image.height");
  expectBadScene(R"({"camera": {"fovy": 180}})", "camera.fovy");
  expectBadScene(R"({"camera": {"fovy": 0}})", "camera.fovy");
  expectBadScene(R"({"camera": {"near": 0}})", "camera.near");
  expectBadScene(R"({"camera": {"near": 10, "far": 5}})", "camera");
  expectBadScene(R"({"lights": [{"linearAttenuation": -1}]})", "lights[0].linearAttenuation");
  expectBadScene(R"({"lights": [{"constantAttenuation": 0}]})", "lights[0]");
  expectBadScene(R"({"render": {"shading": "glossy"}})", "render.shading");
  expectBadScene(R"({"objects": [{"mesh": "missing.obj"}]})", "missing.obj");
  expectBadScene(R"([1, 2, 3])", "object");
}

TEST_F(Cli, MeshAssimpRejects) {
  const fs::path mesh = write("garbage.obj", "this is not a mesh\n\x01\x02\x03");
  const CliRun r = run("render '" + mesh.string() + "' -o '" + (dir / "out.png").string() + "'");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find(mesh.string()), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.png"));
}

// A failed render leaves an existing output file byte for byte as it was.
TEST_F(Cli, ExistingOutputSurvivesAFailure) {
  const fs::path out = write("keep.png", "precious bytes, not even a PNG");
  const fs::path scene = write("bad.json", R"({"camera": {"fovy": -3}})");
  const CliRun r = run("render '" + scene.string() + "' -o '" + out.string() + "'");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_EQ(slurp(out), "precious bytes, not even a PNG");
  // An unwritable destination (a missing folder): exit 1, named, nothing created.
  const fs::path good = write("s.json", kGoodScene);
  const CliRun r2 = run("render '" + good.string() + "' -o '" + (dir / "no" / "such" / "dir.png").string() + "'");
  EXPECT_EQ(r2.exitCode, 1);
  EXPECT_NE(r2.err.find("dir.png"), std::string::npos) << r2.err;
  EXPECT_EQ(filesInDir(), 3);
}

TEST_F(Cli, Demo) {
  const CliRun r = run("demo -o '" + (dir / "demo.png").string() + "' --width 192 --height 108");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("demo.png"), std::string::npos);
  const phong::Image image = phong::readPng((dir / "demo.png").string());
  EXPECT_EQ(image.width, 192);
}

// ---- explain and --aov (issue 5) ---------------------------------------------------------------------

TEST_F(Cli, ExplainPrintsTheTermsAndTheRenderedBytes) {
  const fs::path scene = write("s.json", kGoodScene);
  const CliRun text = run("explain '" + scene.string() + "' --pixel 32,24");
  ASSERT_EQ(text.exitCode, 0) << text.err;
  for (const char* s : {"N_X", "N·L", "R = 2N(N·L) − L", "att = 1/(kc + kl·|LV| + kq·|LV|²)", "I_ga", "8-bit"})
    EXPECT_NE(text.out.find(s), std::string::npos) << s << "\n" << text.out;
  const CliRun json = run("explain '" + scene.string() + "' --pixel 32,24 --json");
  ASSERT_EQ(json.exitCode, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  // The bytes are the reference renderer's pixel.
  ASSERT_EQ(run("render '" + scene.string() + "' -o '" + (dir / "r.png").string() + "' --rasterizer scanline").exitCode, 0);
  const phong::Image image = phong::readPng((dir / "r.png").string());
  for (int c = 0; c < 3; ++c) EXPECT_EQ(j["rgb8"][c].get<int>(), image.pixel(32, 24)[c]);
  EXPECT_FALSE(j["background"].get<bool>());
}

TEST_F(Cli, ExplainErrors) {
  const fs::path scene = write("s.json", kGoodScene);
  CliRun r = run("explain '" + scene.string() + "' --pixel 64,0");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("outside the 64x48 image"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  r = run("explain '" + scene.string() + "' --pixel 3");
  EXPECT_EQ(r.exitCode, 2);
  r = run("explain '" + write("bad.json", "{\"image\": {\"widht\": 3}}").string() + "' --pixel 1,1");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("image.widht"), std::string::npos) << r.err;
}

TEST_F(Cli, AovsAreWrittenBesideTheImage) {
  const fs::path scene = write("s.json", kGoodScene);
  const CliRun r = run("render '" + scene.string() + "' -o '" + (dir / "b.png").string() + "' --aov specular='" +
                       (dir / "s.png").string() + "' --aov depth='" + (dir / "z.pfm").string() +
                       "' --aov object-id='" + (dir / "o.u32").string() + "'");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const char* f : {"b.png", "s.png", "z.pfm", "o.u32"}) EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_EQ(phong::readPng((dir / "s.png").string()).width, 64);
}

// The geometric AOVs are the written image's own (one frame of the renderer that drew it, issue 15): the
// image is the one `render` writes without AOVs, byte for byte, and a pixel has an object id exactly where
// it shows the sphere (lit at least by the global ambient term, 0.2·0.2 → 10/255) instead of the black
// background — for either rasterizer.
TEST_F(Cli, GeometricAovsComeFromTheFrameOfTheImage) {
  const fs::path scene = write("s.json", kGoodScene);
  for (const std::string rasterizer : {"tiled", "scanline"}) {
    SCOPED_TRACE(rasterizer);
    const std::string common = "render '" + scene.string() + "' --rasterizer " + rasterizer + " -o '";
    ASSERT_EQ(run(common + (dir / "plain.png").string() + "'").exitCode, 0);
    const CliRun r = run(common + (dir / "b.png").string() + "' --aov object-id='" + (dir / "o.u32").string() +
                         "' --aov depth='" + (dir / "z.pfm").string() + "'");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(slurp(dir / "b.png"), slurp(dir / "plain.png"));
    const phong::Image image = phong::readPng((dir / "b.png").string());
    const std::string raw = slurp(dir / "o.u32");
    ASSERT_EQ(raw.size(), 16u + 4u * 64 * 48);
    std::size_t covered = 0;
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 64; ++x) {
        std::uint32_t id = 0;
        std::memcpy(&id, &raw[16 + 4 * (static_cast<std::size_t>(y) * 64 + x)], 4);
        const std::uint8_t* p = image.pixel(x, y);
        const bool lit = p[0] + p[1] + p[2] > 0;
        EXPECT_EQ(id != phong::kNoId, lit) << x << "," << y;
        covered += lit;
      }
    EXPECT_GT(covered, 64u * 48 / 8);  // the framed sphere: ~460 pixels
  }
}

// Two planes crossing at a tenth of a degree, one emitting pure red and the other pure green: along their
// crossing the depths are within float rounding, where the two rasterizers may keep different surfaces
// (tests/conformance/expected-differences.md §10; on the AVX2 target here they differ at 6 pixels). Each
// pixel's object id must name the surface whose colour the written image shows there — which ids from another
// rasterizer than the image's (as before issue 15) get wrong at those pixels.
TEST_F(Cli, ObjectIdsNameTheSurfaceTheImageShows) {
  const fs::path scene = write("crossing.json", R"({"image": {"width": 256, "height": 192},
    "camera": {"position": [0.3, 2.5, 3.1], "target": [0, 0, 0], "fovy": 40}, "globalAmbient": [0, 0, 0],
    "materials": {"red": {"ambient": [0, 0, 0], "diffuse": [0, 0, 0], "specular": [0, 0, 0], "emission": [1, 0, 0]},
                  "green": {"ambient": [0, 0, 0], "diffuse": [0, 0, 0], "specular": [0, 0, 0], "emission": [0, 1, 0]}},
    "objects": [{"mesh": {"primitive": "plane"}, "material": "red", "transform": {"rotate": [0.1, 0.05, 0]}},
                {"mesh": {"primitive": "plane"}, "material": "green", "transform": {"rotate": [-0.1, 0, 0.05]}}]})");
  for (const std::string rasterizer : {"tiled", "scanline"}) {
    SCOPED_TRACE(rasterizer);
    const CliRun r = run("render '" + scene.string() + "' --rasterizer " + rasterizer + " -o '" +
                         (dir / "b.png").string() + "' --aov object-id='" + (dir / "o.u32").string() + "'");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const phong::Image image = phong::readPng((dir / "b.png").string());
    const std::string raw = slurp(dir / "o.u32");
    ASSERT_EQ(raw.size(), 16u + 4u * 256 * 192);
    std::size_t red = 0, green = 0;
    for (int y = 0; y < 192; ++y)
      for (int x = 0; x < 256; ++x) {
        std::uint32_t id = 0;
        std::memcpy(&id, &raw[16 + 4 * (static_cast<std::size_t>(y) * 256 + x)], 4);
        const std::uint8_t* p = image.pixel(x, y);
        const std::uint32_t shown = p[0] == 255 && p[1] == 0 ? 0u : p[1] == 255 && p[0] == 0 ? 1u : phong::kNoId;
        ASSERT_EQ(id, shown) << x << "," << y << ": rgb " << int(p[0]) << " " << int(p[1]) << " " << int(p[2]);
        red += shown == 0;
        green += shown == 1;
      }
    EXPECT_GT(red, 1000u);
    EXPECT_GT(green, 1000u);
  }
}

TEST_F(Cli, BadAovsAreUsageErrorsAndWriteNothing) {
  const fs::path scene = write("s.json", kGoodScene);
  std::ofstream(dir / "b.png") << "old";
  const std::string d = dir.string() + "/";
  for (const std::string& aov : std::vector<std::string>{"beauty=" + d + "x.png", "diffuse", "diffuse=", "diffuse=" + d + "x.jpg",
                                "diffuse=" + d + "x.u32", "diffuse=" + d + "missing/x.png"}) {
    SCOPED_TRACE(aov);
    const int before = filesInDir();
    const CliRun r = run("render '" + scene.string() + "' -o '" + (dir / "b.png").string() + "' --aov '" + aov + "'");
    EXPECT_EQ(r.exitCode, aov.find("missing/") != std::string::npos ? 1 : 2) << r.err;  // a missing folder: bad output
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(filesInDir(), before);
    EXPECT_EQ(slurp(dir / "b.png"), "old") << "the image is not written when an AOV cannot be";
  }
}

// Issue 7: hostile image sizes are refused before allocation; the limit is documented and overridable.
TEST_F(Cli, ImageSizeLimitIsOverridable) {
  const fs::path wide = write("wide.json", R"({"image": {"width": 16385, "height": 1}})");
  const fs::path out = dir / "o.png";
  CliRun r = run("render '" + wide.string() + "' -o '" + out.string() + "'");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("image.width: width must be 1 to 16384 pixels, got 16385"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--max-image-side"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = run("render '" + wide.string() + "' -o '" + out.string() + "' --max-image-side 16385");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(phong::readPng(out.string()).width, 16385);
  // The command-line sizes obey the same limit; the limit itself has a ceiling.
  const fs::path good = write("s.json", kGoodScene);
  r = run("render '" + good.string() + "' -o '" + (dir / "p.png").string() + "' --width 16385");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("beyond the image-size limit 16384"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "p.png"));
  r = run("render '" + good.string() + "' -o '" + (dir / "p.png").string() + "' --max-image-side 65537");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_FALSE(fs::exists(dir / "p.png"));
}

// phong batch (issue 20): --check, a bad job line (exit 1, one line naming the file and line, nothing
// written), a failing job (exit 1, the others written), usage errors (exit 2), the shard from Slurm's and
// Kubernetes' environment, and --progress json's lines.
TEST_F(Cli, BatchChecksRendersAndReports) {
  write("s.json", kGoodScene);
  const fs::path jobs = write("jobs.jsonl", "{\"id\": \"s\", \"scene\": \"s.json\", \"orbit\": {\"count\": 4}}\n"
                                            "{\"id\": \"t\", \"scene\": \"s.json\", \"aovs\": [\"color\", \"depth\"]}\n");
  const std::string out = (dir / "out").string();
  CliRun r = run("batch '" + jobs.string() + "' --check");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("2 jobs, 5 views"), std::string::npos) << r.out;

  r = run("batch '" + jobs.string() + "' -o '" + out + "' --progress json");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  std::istringstream lines(r.err);
  std::string line, last;
  int progressLines = 0;
  while (std::getline(lines, line))
    if (!line.empty() && line[0] == '{') {
      const auto j = nlohmann::json::parse(line);  // every progress line is JSON
      EXPECT_EQ(j["total"], 5);
      ++progressLines;
      last = line;
    }
  EXPECT_GE(progressLines, 1);
  EXPECT_NE(last.find("\"done\":5"), std::string::npos) << last;
  EXPECT_NE(r.err.find("5 views: 5 rendered"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "t" / "0000.depth.pfm"));

  // The shard from the environment: Slurm's array 0..N-1, Kubernetes' index with --shards.
  r = run("batch '" + jobs.string() + "' -o '" + (dir / "slurm").string() + "' --progress none");
  const std::string slurmEnv = "SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=2 SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_MAX=1 ";
  const std::string cmd = slurmEnv + "'" + PHONG_CLI + "' batch '" + jobs.string() + "' -o '" + (dir / "slurm").string() +
                          "' --progress none 2>/dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_TRUE(fs::exists(dir / "slurm" / "manifest" / "1-of-2.jsonl"));
  const std::string k8s = "JOB_COMPLETION_INDEX=2 '" + std::string(PHONG_CLI) + "' batch '" + jobs.string() + "' -o '" +
                          (dir / "k8s").string() + "' --shards 3 --progress none 2>/dev/null";
  EXPECT_EQ(std::system(k8s.c_str()), 0);
  EXPECT_TRUE(fs::exists(dir / "k8s" / "manifest" / "2-of-3.jsonl"));
  const std::string resubmitted = "SLURM_ARRAY_TASK_ID=3 SLURM_ARRAY_TASK_COUNT=2 SLURM_ARRAY_TASK_MIN=3 SLURM_ARRAY_TASK_MAX=7 '" +
                                  std::string(PHONG_CLI) + "' batch '" + jobs.string() + "' -o '" + (dir / "x").string() +
                                  "' 2>/dev/null";
  EXPECT_EQ(WEXITSTATUS(std::system(resubmitted.c_str())), 2) << "an array that is not 0..N-1 names no shard";

  // Usage errors: exit 2.
  EXPECT_EQ(run("batch '" + jobs.string() + "' -o '" + out + "' --shard 2/2").exitCode, 2);
  EXPECT_EQ(run("batch '" + jobs.string() + "'").exitCode, 2) << "no -o";
  EXPECT_EQ(run("batch '" + jobs.string() + "' -o '" + out + "' --progress loud").exitCode, 2);

  // A bad line: exit 1, one line naming file:line:key, nothing rendered.
  const fs::path bad = write("bad.jsonl", "{\"id\": \"s\", \"scene\": \"s.json\"}\n{\"id\": \"u\", \"scene\": \"s.json\", \"orbit\": {\"count\": -2}}\n");
  r = run("batch '" + bad.string() + "' -o '" + (dir / "bad").string() + "'");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find(bad.string() + ":2: orbit.count:"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir / "bad"));

  // A job that fails: exit 1, the other job's views written, the failure named.
  write("broken.obj", "v 1 2\n");
  const fs::path mixed = write("mixed.jsonl", "{\"id\": \"b\", \"mesh\": \"broken.obj\"}\n{\"id\": \"s\", \"scene\": \"s.json\"}\n");
  r = run("batch '" + mixed.string() + "' -o '" + (dir / "mixed").string() + "' --progress none");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("failed: b: "), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir / "mixed" / "s" / "0000.png"));
}
