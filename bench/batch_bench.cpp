// bench/batch_bench.cpp — `phong batch` against Mesa llvmpipe rendering the same views in one process
// (issue 20; numbers in docs/batch.md). `make bench-batch`.
//
// The dataset: one mesh (default the Stanford bunny of ../shared/data, 69k triangles) framed and lit as
// `phong render` frames a bare mesh, an orbit of V views at S × S, colour + depth + object id.
//   phong     phong::batch::run into a temporary folder: loading, rendering, PNG/PFM encoding, hashing
//             and atomic writes — views/s of the whole run, and where its CPU time went (Summary).
//   llvmpipe  the tests' GL oracle (GLSL specialised to the scene, the program an application would write),
//             the scene uploaded once, then per view: the camera, the colour frame read back, the depth
//             buffer read back, and the id pass read back — views/s of rendering alone (no encoding).
// Rounds alternate between the two, so that the machine's drift hits both alike; the ratio of medians is
// printed per round and overall.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "../tests/oracle/gl_reference.h"
#include "batch/views.h"
#include "phong/batch.h"
#include "phong/render.h"
#include "phong/scene_io.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::string mesh = PHONG_SHARED_DATA "/meshes/03_medium/bun_zipper/bun_zipper.ply";
  int views = 36, size = 512, rounds = 5, threads = 0, workers = 0;
  bool colorOnly = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--mesh") mesh = next();
    else if (a == "--views") views = std::stoi(next());
    else if (a == "--size") size = std::stoi(next());
    else if (a == "--rounds") rounds = std::stoi(next());
    else if (a == "--threads") threads = std::stoi(next());
    else if (a == "--workers") workers = std::stoi(next());
    else if (a == "--color-only") colorOnly = true;
    else {
      std::fprintf(stderr, "usage: batch_bench [--mesh FILE] [--views N] [--size S] [--rounds R] [--threads T] [--workers W] [--color-only]\n");
      return 2;
    }
  }
  if (!fs::exists(mesh)) {
    std::fprintf(stderr, "batch_bench: %s not found (../shared/data; or give --mesh)\n", mesh.c_str());
    return 1;
  }
  const fs::path dir = fs::temp_directory_path() / ("phong-batch-bench-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string jobs = (dir / "jobs.jsonl").string();
  std::ofstream(jobs) << "{\"id\": \"m\", \"mesh\": \"" << fs::absolute(mesh).string() << "\", \"image\": {\"width\": " << size
                      << ", \"height\": " << size << "}, \"orbit\": {\"count\": " << views
                      << ", \"elevation\": [10, 50]}, \"aovs\": "
                      << (colorOnly ? "[\"color\"]" : "[\"color\", \"depth\", \"object_id\"]") << "}\n";
  const phong::batch::JobList list = phong::batch::readJobs(jobs);

  std::string why;
  auto gl = phong::oracle::GlReference::create(&why);
  if (!gl) {
    std::fprintf(stderr, "batch_bench: no llvmpipe: %s\n", why.c_str());
    return 1;
  }
  phong::Scene scene = phong::loadSceneOrMesh(mesh);
  scene.image.width = scene.image.height = size;
  std::vector<phong::Scene> viewScenes;
  for (int v = 0; v < views; ++v) {
    phong::Scene s = scene;
    s.camera = phong::batch::viewCamera(list.jobs[0], v, scene);
    viewScenes.push_back(s);
  }
  auto glScene = gl->upload(viewScenes[0], phong::oracle::Mode::GlslSpecialized);

  std::printf("batch_bench: %s, %zu triangles, %d views of %d×%d, colour + depth + object id\n", mesh.c_str(),
              glScene->triangleCount(), views, size, size);
  std::printf("%-6s %14s %14s %8s   phong CPU: load render encode write (%% of the workers' time)\n", "round",
              "phong views/s", "llvmpipe v/s", "ratio");
  std::vector<double> phongRates, glRates, ratios;
  for (int r = 0; r < rounds; ++r) {
    phong::batch::RunOptions options;
    options.outputDir = (dir / ("out" + std::to_string(r))).string();
    options.threads = threads;
    options.workers = workers;
    const phong::batch::Summary s = phong::batch::run(list, options);
    const double phongRate = static_cast<double>(s.rendered) / s.seconds;
    fs::remove_all(options.outputDir);

    const auto t0 = Clock::now();
    for (const phong::Scene& v : viewScenes) {
      glScene->setCamera(v);
      const phong::Image color = glScene->render();
      if (colorOnly) continue;
      const std::vector<float> depth = glScene->readDepth();
      const phong::oracle::IdImage ids = glScene->renderIds();
      if (color.width != size || depth.size() != ids.part.size()) return 1;
    }
    const double glRate = views / std::chrono::duration<double>(Clock::now() - t0).count();
    const double busy = s.loadSeconds + s.renderSeconds + s.encodeSeconds + s.writeSeconds;
    std::printf("%-6d %14.1f %14.1f %7.2fx   %4.1f %5.1f %5.1f %5.1f\n", r, phongRate, glRate, phongRate / glRate,
                100 * s.loadSeconds / busy, 100 * s.renderSeconds / busy, 100 * s.encodeSeconds / busy,
                100 * s.writeSeconds / busy);
    phongRates.push_back(phongRate);
    glRates.push_back(glRate);
    ratios.push_back(phongRate / glRate);
  }
  std::printf("median: phong %.1f views/s, llvmpipe %.1f views/s, ratio %.2fx (per-round ratios: min %.2fx)\n",
              median(phongRates), median(glRates), median(ratios), *std::min_element(ratios.begin(), ratios.end()));
  fs::remove_all(dir);
  return 0;
}
