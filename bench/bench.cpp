// phong_bench: the tiled renderer against Mesa llvmpipe (through EGL surfaceless, tests/oracle), measured
// side by side in the same run, frames alternating phong, llvmpipe, phong, llvmpipe, ... so that both see
// the same machine state. Prints a table and writes a JSON file.
//
// llvmpipe runs phong's equation per pixel in GLSL with LP_NUM_THREADS set to the same thread count, in two
// programs: the conformance suite's general one (light count, kinds, model and viewer are uniforms) and the
// same source specialised for the scene (those compiled in as constants, as an application would write it;
// Mesa then unrolls the light loop and drops the branches not taken). The ratio is against the specialised,
// faster one. Frames alternate phong, specialised, general. Times are wall-clock per frame, from the first
// call to a complete RGB8 image in memory (for llvmpipe: draw, glFinish and glReadPixels). The bench also
// compares the images: phong's frame against llvmpipe's (specialised), channel by channel.
//
//   phong_bench [--frames N] [--threads T] [--json FILE] [--scaling] [--smoke] [scene.json ...]
//   phong_bench --matrix [--frames N] [--threads T] [--json FILE] [row name filter ...]
//   phong_bench --geometry [--frames N] [--threads T] [scene or mesh file ...]
//
// --matrix runs the users' scenes of issue 18 (matrixRows below: shininess values, light kinds and counts, the
// lighting models, two-sided, flat and Gouraud, meshes loaded from files), each side by side with llvmpipe and
// with its twin (the scene it varies), and prints them slowest first. `make bench` runs both.
//
// --geometry measures what the geometry beside the colours costs (Renderer::render(GeometryOutputs),
// phong/render.h), phong alone: each scene at 512×512, frames alternating between the colour frame alone,
// with the object and triangle ids, with depth and object id, and with depth, both ids and the normal.
// Without files: the Stanford bunny of ../shared/data and the 100k-triangle torus of bench/scenes.
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "gl_reference.h"
#include "phong/render.h"
#include "phong/scene_io.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Floating-point operations of the Phong model per pixel and point light in the tiled renderer's SIMD code
// (an FMA counts 2), counted from the compiled light loop (lighting::KnownFacts<Phong, 5>; L itself is not
// needed for Phong and compiles away): toL and |toL|² 8, 1/|LV| by rsqrt14 and a Newton step 7 (the
// estimate, x·y, ½·y, their product, 3/2·y, one FMA), |LV| 1, att 4 and its reciprocal 1 (the estimate),
// N·toL and N·L 6, R·E = (2(N·toL)(N·E) − toL·E)/|LV| 9 (N·E once per pixel, not counted), max and the
// specular power (shininess 32, by squaring) 6, the three sums 21. Used only for the fraction of the FMA
// peak, which is therefore an estimate by operation count.
constexpr double kFlopsPerPixelLight = 63.0;
constexpr double kPeakGflopsPerCore = 210.0;  // FP32 FMA, AVX-512, measured on this machine (DEVELOPERS.md)

struct Timing {
  double median = 0, min = 0, max = 0;
};

Timing summarize(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  Timing t;
  if (ms.empty()) return t;
  t.min = ms.front();
  t.max = ms.back();
  const std::size_t n = ms.size();
  t.median = n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
  return t;
}

// The processors this process may run on, as the bench found them.
cpu_set_t allowedProcessors() {
  static const cpu_set_t allowed = [] {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (pthread_getaffinity_np(pthread_self(), sizeof set, &set) != 0) CPU_SET(0, &set);
    return set;
  }();
  return allowed;
}

// The n-th processor this process may run on, or −1.
int allowedProcessor(int n) {
  const cpu_set_t allowed = allowedProcessors();
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &allowed) && n-- == 0) return c;
  return -1;
}

// Pins the calling thread to processor `cpu`, or (−1) gives it back every processor it had. Returns
// whether that worked.
bool pinTo(int cpu) {
  cpu_set_t set = allowedProcessors();
  if (cpu >= 0) {
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
  }
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

// The round trip of one cache line between the first two processors this process may run on (an atomic
// counter passed back and forth, each thread pinned), in nanoseconds; 0 with fewer than two. It tells where
// the two processors sit, which decides how a frame's phases hand their data from thread to thread: tens
// of nanoseconds on one die, hundreds across dies (docs/performance.md, "Why the 2-thread frames scatter
// here"). Printed with every run, since a VM's placement changes by itself.
double processorRoundTripNs() {
  const int a = allowedProcessor(0), b = allowedProcessor(1);
  if (a < 0 || b < 0) return 0.0;
  // At most 100 000 trips or 100 ms (a loaded machine may deschedule either thread); −1 tells the other
  // thread to stop.
  constexpr int kTrips = 100000;
  alignas(64) std::atomic<int> flag{0};
  std::atomic<bool> pinned{false};
  std::thread other([&] {
    pinned = pinTo(b);
    for (int i = 0; i < kTrips; ++i) {
      int v;
      while ((v = flag.load(std::memory_order_acquire)) != 2 * i + 1)
        if (v < 0) return;
      flag.store(2 * i + 2, std::memory_order_release);
    }
  });
  const bool here = pinTo(a);
  int trips = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (; trips < kTrips; ++trips) {
    if (trips % 256 == 0 && std::chrono::steady_clock::now() - t0 > std::chrono::milliseconds(100)) break;
    flag.store(2 * trips + 1, std::memory_order_release);
    while (flag.load(std::memory_order_acquire) != 2 * trips + 2) {
    }
  }
  const auto t1 = std::chrono::steady_clock::now();
  flag.store(-1, std::memory_order_release);
  other.join();
  pinTo(-1);
  if (!here || !pinned || trips == 0) return 0.0;
  return std::chrono::duration<double, std::nano>(t1 - t0).count() / trips;
}

double nowMs() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double peakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

bool allPhongShaded(const phong::Scene& s) {
  for (const phong::Object& o : s.objects)
    if (o.shading.value_or(s.render.shading) != phong::Shading::Phong) return false;
  return true;
}

struct Options {
  int frames = 15;
  int threads = 0;
  bool smoke = false, scaling = false, geometry = false, matrix = false;
  std::string jsonPath = "out/bench.json";
  std::vector<std::string> scenes;
};

// `twin` (the matrix's rows): the scene this row varies, rendered by phong in the same alternation, for the
// row's time against it.
json benchScene(const std::string& name, phong::Scene scene, const Options& opt, phong::oracle::GlReference* gl,
                const phong::Scene* twin = nullptr) {
  phong::Renderer renderer(scene, {phong::Rasterizer::Tiled, opt.threads, std::nullopt});
  std::unique_ptr<phong::Renderer> twinRenderer;
  if (twin) twinRenderer = std::make_unique<phong::Renderer>(*twin, phong::RenderOptions{phong::Rasterizer::Tiled, opt.threads, std::nullopt});
  // Where the default target is AVX-512, the same frames with AVX2 too (most users' processors), alternating.
  std::unique_ptr<phong::Renderer> avx2;
  if (phong::defaultSimdTarget() == phong::SimdTarget::Avx512 && phong::simdTargetSupported(phong::SimdTarget::Avx2))
    avx2 = std::make_unique<phong::Renderer>(scene,
                                             phong::RenderOptions{phong::Rasterizer::Tiled, opt.threads, phong::SimdTarget::Avx2});
  // Multisampled (render.samples > 1): the same scene with one sample too, frames alternating, for what
  // multisampling costs each renderer.
  const int samples = scene.render.samples;
  phong::Scene single = scene;
  single.render.samples = 1;
  std::unique_ptr<phong::Renderer> oneSample;
  if (samples > 1) oneSample = std::make_unique<phong::Renderer>(single, phong::RenderOptions{phong::Rasterizer::Tiled, opt.threads, std::nullopt});
  std::unique_ptr<phong::oracle::GlScene> glScene, glGeneral, glOneSample;
  std::string glWhy;
  if (gl) {
    std::string why;
    if (phong::oracle::supports(scene, phong::oracle::Mode::GlslSpecialized, &why)) {
      phong::oracle::UploadOptions upload;
      upload.samples = samples;
      try {
        glScene = gl->upload(scene, phong::oracle::Mode::GlslSpecialized, upload);
        glGeneral = gl->upload(scene, phong::oracle::Mode::Glsl, upload);
        if (samples > 1) glOneSample = gl->upload(single, phong::oracle::Mode::GlslSpecialized);
      } catch (const std::exception& e) {  // a sample count Mesa lacks
        glScene.reset();
        glGeneral.reset();
        glWhy = e.what();
      }
    } else {
      glWhy = why;
    }
  }
  // Warm-up: first-touch page faults and caches, for all.
  renderer.render();
  if (avx2) avx2->render();
  if (oneSample) oneSample->render();
  if (twinRenderer) twinRenderer->render();
  if (glScene) {
    glScene->timeFrames(1);
    glGeneral->timeFrames(1);
  }
  if (glOneSample) glOneSample->timeFrames(1);

  std::vector<double> ours, theirs, general, shading, oursAvx2, oursOne, theirsOne, oursTwin;
  for (int f = 0; f < opt.frames; ++f) {
    const double t0 = nowMs();
    renderer.render();
    ours.push_back(nowMs() - t0);
    shading.push_back(renderer.stats().tiled.msShadingAllThreads);
    if (avx2) {
      const double t1 = nowMs();
      avx2->render();
      oursAvx2.push_back(nowMs() - t1);
    }
    if (oneSample) {
      const double t1 = nowMs();
      oneSample->render();
      oursOne.push_back(nowMs() - t1);
    }
    if (twinRenderer) {
      const double t1 = nowMs();
      twinRenderer->render();
      oursTwin.push_back(nowMs() - t1);
    }
    if (glScene) {
      theirs.push_back(glScene->timeFrames(1).at(0));
      general.push_back(glGeneral->timeFrames(1).at(0));
    }
    if (glOneSample && glScene) theirsOne.push_back(glOneSample->timeFrames(1).at(0));
  }
  const Timing a = summarize(ours), b = summarize(theirs), g = summarize(general);
  const phong::RenderStats& st = renderer.stats();
  const std::size_t lights = std::max<std::size_t>(scene.lights.size(), 1);
  const int threads = opt.threads > 0 ? opt.threads : static_cast<int>(std::thread::hardware_concurrency());

  json j;
  j["scene"] = name;
  j["width"] = scene.image.width;
  j["height"] = scene.image.height;
  j["lights"] = lights;
  j["threads"] = threads;
  j["triangles"] = renderer.triangleCount();
  j["phong_ms"] = {{"median", a.median}, {"min", a.min}, {"max", a.max}};
  j["samples"] = samples;
  if (oneSample) {
    const Timing t = summarize(oursOne);
    j["phong_one_sample_ms"] = {{"median", t.median}, {"min", t.min}, {"max", t.max}};
    j["multisample_cost"] = a.median / t.median;  // this frame's time over the same frame with one sample
    if (!theirsOne.empty()) j["llvmpipe_multisample_cost"] = b.median / summarize(theirsOne).median;
  }
  if (twinRenderer) j["against_twin"] = a.median / summarize(oursTwin).median;
  j["simd"] = phong::simdTargetName(renderer.stats().simd);
  if (avx2) {
    const Timing t = summarize(oursAvx2);
    j["phong_avx2_ms"] = {{"median", t.median}, {"min", t.min}, {"max", t.max}};
    if (!theirs.empty()) j["ratio_avx2"] = b.median / t.median;
  }
  if (glScene) {
    j["llvmpipe_ms"] = {{"median", b.median}, {"min", b.min}, {"max", b.max}};
    j["llvmpipe_general_ms"] = {{"median", g.median}, {"min", g.min}, {"max", g.max}};
    j["ratio"] = b.median / a.median;
    j["ratio_general"] = g.median / a.median;
    // The same image? phong's frame against llvmpipe's, channel by channel.
    const phong::Image& mine = renderer.render();
    const phong::Image theirsImage = glScene->render();
    int maxDiff = 0;
    std::size_t over1 = 0;
    for (std::size_t i = 0; i < mine.rgb.size() && i < theirsImage.rgb.size(); i += 3) {
      int d = 0;
      for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(mine.rgb[i + c]) - int(theirsImage.rgb[i + c])));
      maxDiff = std::max(maxDiff, d);
      over1 += d > 1;
    }
    j["image_vs_llvmpipe"] = {{"max_channel_difference", maxDiff},
                              {"pixels_over_1", over1},
                              {"fraction_over_1", static_cast<double>(over1) / (mine.rgb.size() / 3)}};
  } else {
    j["llvmpipe_ms"] = nullptr;
    j["llvmpipe_unavailable"] = glWhy.empty() ? "no EGL/llvmpipe" : glWhy;
  }
  j["mpixel_lights_per_s"] = static_cast<double>(st.pixelsShaded) * lights / (a.median * 1e3);
  j["mtriangles_per_s"] = static_cast<double>(renderer.triangleCount()) / (a.median * 1e3);
  if (allPhongShaded(scene)) {
    // The model's operations against the peak of every thread: over the whole frame (wall time, setup,
    // rasterization and clears included), and in shading (the time the threads spent in the tiles'
    // shading loops, summed: the interpolation and normalisation of each pixel included, not counted as
    // operations).
    const double flops = static_cast<double>(st.pixelsShaded) * lights * kFlopsPerPixelLight;
    j["fma_peak_fraction"] = flops / (a.median * 1e-3) / (kPeakGflopsPerCore * 1e9 * threads);
    const double shadingMs = summarize(shading).median;
    if (shadingMs > 0) j["fma_peak_fraction_in_shading"] = flops / (shadingMs * 1e-3) / (kPeakGflopsPerCore * 1e9);
  }
  j["counters"] = {{"triangles_in", st.trianglesIn},         {"culled", st.trianglesCulled},
                   {"clipped", st.trianglesClipped},         {"clipped_away", st.trianglesClippedAway},
                   {"degenerate", st.trianglesDegenerate},   {"binned", st.trianglesRasterized},
                   {"fragments", st.fragments},              {"pixels_shaded", st.pixelsShaded}};
  j["phases_ms_last_frame"] = {{"vertex", st.tiled.msVertex},
                               {"setup_and_binning", st.tiled.msSetup},
                               {"tiles", st.tiled.msTiles},
                               {"shading_all_threads", st.tiled.msShadingAllThreads}};
  return j;
}

void printRow(const json& j) {
  const double ours = j["phong_ms"]["median"];
  std::printf("%-32s %5dx%-5d %8zu tri %2zu L  phong (%s) %8.2f ms", j["scene"].get<std::string>().c_str(),
              j["width"].get<int>(), j["height"].get<int>(), j["triangles"].get<std::size_t>(),
              j["lights"].get<std::size_t>(), j["simd"].get<std::string>().c_str(), ours);
  if (!j["llvmpipe_ms"].is_null())
    std::printf("  llvmpipe %8.2f ms  x%5.2f  (general program %7.2f ms x%5.2f)  image: %5.3f%% px > 1/255",
                j["llvmpipe_ms"]["median"].get<double>(), j["ratio"].get<double>(),
                j["llvmpipe_general_ms"]["median"].get<double>(), j["ratio_general"].get<double>(),
                100.0 * j["image_vs_llvmpipe"]["fraction_over_1"].get<double>());
  if (j.contains("phong_avx2_ms")) {
    std::printf("  avx2 %8.2f ms", j["phong_avx2_ms"]["median"].get<double>());
    if (j.contains("ratio_avx2")) std::printf(" x%5.2f", j["ratio_avx2"].get<double>());
  }
  std::printf("  %8.0f Mpix-L/s %7.1f Mtri/s", j["mpixel_lights_per_s"].get<double>(),
              j["mtriangles_per_s"].get<double>());
  if (j.contains("multisample_cost")) {
    std::printf("  %dx samples cost x%.2f of 1", j["samples"].get<int>(), j["multisample_cost"].get<double>());
    if (j.contains("llvmpipe_multisample_cost"))
      std::printf(" (llvmpipe x%.2f)", j["llvmpipe_multisample_cost"].get<double>());
  }
  if (j.contains("against_twin")) std::printf("  x%.2f of its twin", j["against_twin"].get<double>());
  if (j.contains("fma_peak_fraction")) std::printf("  FMA %4.1f%%", 100.0 * j["fma_peak_fraction"].get<double>());
  if (j.contains("fma_peak_fraction_in_shading"))
    std::printf(" (in shading %4.1f%%)", 100.0 * j["fma_peak_fraction_in_shading"].get<double>());
  const json& ph = j["phases_ms_last_frame"];
  std::printf("  [vertex %.1f setup %.1f tiles %.1f]\n", ph["vertex"].get<double>(), ph["setup_and_binning"].get<double>(),
              ph["tiles"].get<double>());
  std::fflush(stdout);
}

// n lights: the scene's, repeated as needed, each repeat a little further along z (not the same light twice).
void setLightCount(phong::Scene& s, int n) {
  const std::vector<phong::Light> base = s.lights;
  s.lights.clear();
  for (int i = 0; i < n; ++i) {
    phong::Light l = base[i % base.size()];
    l.position.z += 0.1f * static_cast<float>(i / base.size());
    s.lights.push_back(l);
  }
}

// Generated scenes for the scaling table: a full-screen plane (resolution, lights) and spheres (triangles).
phong::Scene planeScene(int width, int height, int lights) {
  phong::Scene s = phong::loadSceneFile(std::string(PHONG_BENCH_SCENES) + "/plane-8lights-phong.json");
  s.image.width = width;
  s.image.height = height;
  setLightCount(s, lights);
  return s;
}

phong::Scene sphereScene(int triangles) {
  phong::Scene s = phong::loadSceneFile(std::string(PHONG_BENCH_SCENES) + "/sphere1m-4lights-phong.json");
  // 2·segments·(rings−1) triangles with segments = 2·rings.
  const int rings = std::max(3, static_cast<int>(std::sqrt(triangles / 4.0)));
  s.objects[0].parts[0].mesh = std::make_shared<phong::Mesh>(phong::makeSphere(1.0f, 2 * rings, rings));
  return s;
}

// ---- the users' matrix (--matrix; issue 18) ---------------------------------------------------------------
// Scenes a user writes rather than the bench's own: each row changes one thing of a base scene (shininess, the
// kind or number of lights, the model, two-sided lighting, the shading mode) or loads a mesh from a file, and is
// timed against llvmpipe and against its twin (the scene it varies), both in the same alternation.
struct MatrixRow {
  std::string name;
  phong::Scene scene;
  int twin = -1;  // the row it varies (an index into the rows), or −1
};

// The base of the plane rows: the bench's 8-light plane as a 128-triangle wall (what a user's plane is: a
// subdivided one), shininess 32, point lights.
phong::Scene wallScene(const std::string& file = "plane-8lights-phong.json") {
  phong::Scene s = phong::loadSceneFile(std::string(PHONG_BENCH_SCENES) + "/" + file);
  s.objects.at(0).parts.at(0).mesh = std::make_shared<phong::Mesh>(phong::makePlane(12.0f, 8));
  return s;
}

// The lights of `s` as another kind: a directional light travels from where the light was towards the
// origin; a spot stays where it was and aims at the origin (cutoff 60°, exponent 4).
void makeLightsOfKind(phong::Scene& s, phong::LightType kind, bool mixed = false) {
  for (std::size_t i = 0; i < s.lights.size(); ++i) {
    phong::Light& l = s.lights[i];
    const phong::LightType k = mixed ? std::array{phong::LightType::Point, phong::LightType::Directional,
                                                  phong::LightType::Spot}[i % 3]
                                     : kind;
    l.type = k;
    const glm::vec3 towardsOrigin = glm::normalize(-l.position);
    if (k == phong::LightType::Directional) l.direction = towardsOrigin;
    if (k == phong::LightType::Spot) {
      l.spotDirection = towardsOrigin;
      l.spotCutoff = 60.0f;
      l.spotExponent = 4.0f;
    }
  }
}

// A mesh written as an OBJ with per-vertex normals (v, vn, f a//a) and read back through the OBJ reader: a
// mesh "loaded from a file" as users' are.
std::shared_ptr<const phong::Mesh> throughObjFile(const phong::Mesh& m, const fs::path& path) {
  {
    std::ofstream out(path);
    out.precision(9);
    for (const glm::vec3& p : m.positions) out << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
    for (const glm::vec3& n : m.normals) out << "vn " << n.x << ' ' << n.y << ' ' << n.z << '\n';
    for (std::size_t i = 0; i < m.indices.size(); i += 3)
      out << "f " << m.indices[i] + 1 << "//" << m.indices[i] + 1 << ' ' << m.indices[i + 1] + 1 << "//"
          << m.indices[i + 1] + 1 << ' ' << m.indices[i + 2] + 1 << "//" << m.indices[i + 2] + 1 << '\n';
    if (!out) throw std::runtime_error("cannot write " + path.string());
  }
  return phong::loadSceneOrMesh(path.string()).objects.at(0).parts.at(0).mesh;
}

std::vector<MatrixRow> matrixRows(const fs::path& scratch) {
  std::vector<MatrixRow> rows;
  auto add = [&](std::string name, phong::Scene s, int twin) {
    rows.push_back({std::move(name), std::move(s), twin});
    return static_cast<int>(rows.size()) - 1;
  };
  // The plane rows.
  const int base = add("wall, 8 point lights, shininess 32", wallScene(), -1);
  for (float sh : {1.0f, 5.0f, 10.0f, 12.5f, 20.0f, 40.0f, 50.0f, 100.0f, 128.0f, 200.0f, 1000.0f}) {
    phong::Scene s = wallScene();
    for (phong::Material& m : s.materials) m.shininess = sh;
    char name[64];
    std::snprintf(name, sizeof name, "wall, shininess %g", sh);
    add(name, s, base);
  }
  const std::pair<const char*, phong::LightType> kinds[] = {{"wall, 8 directional lights", phong::LightType::Directional},
                                                            {"wall, 8 spot lights (60°, exp 4)", phong::LightType::Spot}};
  for (const auto& [name, kind] : kinds) {
    phong::Scene s = wallScene();
    makeLightsOfKind(s, kind);
    add(name, s, base);
  }
  {
    phong::Scene s = wallScene();
    makeLightsOfKind(s, phong::LightType::Point, true);
    add("wall, 8 mixed lights (point, dir, spot)", s, base);
  }
  for (int n : {1, 4, 32}) {
    phong::Scene s = wallScene();
    setLightCount(s, n);
    add("wall, " + std::to_string(n) + " point light" + (n > 1 ? "s" : ""), s, base);
  }
  for (const char* model : {"blinn-phong", "lambert", "oren-nayar", "cook-torrance", "minnaert", "toon"})
    add(std::string("wall, ") + model, wallScene(std::string("models/plane-8lights-") + model + ".json"), base);
  {
    phong::Scene s = wallScene();
    s.render.twoSided = true;
    s.render.cull = phong::CullMode::None;
    add("wall, two-sided", s, base);
  }
  for (const auto& [name, shading] : {std::pair{"wall, Gouraud", phong::Shading::Gouraud}, std::pair{"wall, flat", phong::Shading::Flat}}) {
    phong::Scene s = wallScene();
    s.render.shading = shading;
    add(name, s, base);
  }
  // Meshes from files. The bench's torus and million-triangle sphere through an OBJ file with normals, against
  // the same scenes with the primitive; the Stanford bunny and dragon (../shared/data) as `phong render` frames
  // and lights a mesh file.
  fs::create_directories(scratch);
  for (const char* file : {"torus100k-1light-phong.json", "torus100k-1light-gouraud.json", "sphere1m-4lights-phong.json"}) {
    phong::Scene primitive = phong::loadSceneFile(std::string(PHONG_BENCH_SCENES) + "/" + file);
    const int twin = add(fs::path(file).stem().string() + " (primitive)", primitive, -1);
    const phong::Mesh& m = *primitive.objects.at(0).parts.at(0).mesh;
    phong::Scene s = primitive;
    s.objects[0].parts[0].mesh = throughObjFile(m, scratch / (fs::path(file).stem().string() + ".obj"));
    add(fs::path(file).stem().string() + " from an OBJ file", s, twin);
  }
  const fs::path shared = fs::path(PHONG_SHARED_DATA) / "meshes";
  // A mesh file framed and lit as `phong render` does it, at 1080p, Phong shaded, and a variant of it whose
  // twin it is.
  auto meshRows = [&](const std::string& label, const fs::path& path, const std::string& variant,
                      const std::function<void(phong::Scene&)>& vary) {
    if (!fs::exists(path)) {
      std::printf("(matrix: %s skipped: %s absent)\n", label.c_str(), path.c_str());
      return;
    }
    phong::Scene s = phong::loadSceneOrMesh(path.string());
    s.image.width = 1920;
    s.image.height = 1080;
    const int twin = add(label + ", Phong", s, -1);
    vary(s);
    add(label + ", " + variant, s, twin);
  };
  const auto gouraud = [](phong::Scene& s) { s.render.shading = phong::Shading::Gouraud; };
  const auto fourSamples = [](phong::Scene& s) { s.render.samples = 4; };
  // Textured (issue 19): the spot cow and the african head with their diffuse maps (trilinear), each also
  // multisampled 4× against itself with one sample.
  meshRows("spot cow OBJ, textured (5.9k)", shared / "02_small/spot/spot_triangulated.obj", "Phong, 4 samples", fourSamples);
  meshRows("african head OBJ, textured (2.5k)", shared / "02_small/african_head/african_head.obj", "Phong, 4 samples",
           fourSamples);
  // A textured 100k mesh: the bench's torus with the cow's 1024² texture (repeated, trilinear), and 4×.
  if (const fs::path texture = shared / "02_small/spot/spot_texture.png"; fs::exists(texture)) {
    nlohmann::json j = nlohmann::json::parse(std::ifstream(std::string(PHONG_BENCH_SCENES) + "/torus100k-1light-phong.json"));
    j["materials"]["m"]["diffuseMap"] = texture.string();
    const fs::path file = scratch / "torus100k-textured.json";
    std::ofstream(file) << j.dump();
    phong::Scene s = phong::loadSceneFile(file.string());
    const int twin = add("torus100k, textured (primitive)", s, -1);
    s.render.samples = 4;
    add("torus100k, textured, 4 samples", s, twin);
  }
  meshRows("bunny PLY (69k)", shared / "03_medium/bun_zipper/bun_zipper.ply", "Gouraud", gouraud);
  meshRows("bunny OBJ (70k)", shared / "03_medium/stanford-bunny.obj", "Gouraud", gouraud);
  const fs::path dragonGz = shared / "04_large/dragon_vrip.ply.gz", dragon = scratch / "dragon_vrip.ply";
  if (fs::exists(dragonGz) && !fs::exists(dragon)) {
    const std::string cmd = "gzip -dc '" + dragonGz.string() + "' > '" + dragon.string() + ".part' && mv '" +
                            dragon.string() + ".part' '" + dragon.string() + "'";
    if (std::system(cmd.c_str()) != 0) fs::remove(dragon.string() + ".part");
  }
  meshRows("dragon PLY (871k)", dragon, "Gouraud", gouraud);
  return rows;
}

// --geometry: the frame alone and with each set of GeometryOutputs, frames alternating.
json geometryCost(const std::string& name, phong::Scene scene, const Options& opt) {
  scene.image.width = scene.image.height = 512;
  const std::size_t n = 512 * 512;
  phong::Renderer renderer(scene, {phong::Rasterizer::Tiled, opt.threads, std::nullopt});
  std::vector<float> viewDepth(n);
  std::vector<std::uint32_t> objectId(n), triangleId(n);
  std::vector<glm::vec3> normal(n);
  struct Config {
    const char* name;
    phong::GeometryOutputs outputs;
  };
  const Config configs[] = {{"colour alone", {}},
                            {"+ object and triangle id", {{}, objectId, triangleId, {}, {}}},
                            {"+ depth + object id", {viewDepth, objectId, {}, {}, {}}},
                            {"+ depth + both ids + normal", {viewDepth, objectId, triangleId, normal, {}}}};
  std::vector<double> ms[4], geometryMs[4];
  for (const Config& c : configs) renderer.render(c.outputs);  // warm-up: the buffers of each
  for (int f = 0; f < opt.frames; ++f)
    for (int k = 0; k < 4; ++k) {
      const double t0 = nowMs();
      renderer.render(configs[k].outputs);
      ms[k].push_back(nowMs() - t0);
      geometryMs[k].push_back(renderer.stats().tiled.msGeometryAllThreads);
    }
  std::size_t covered = 0;
  for (std::uint32_t o : objectId) covered += o != phong::kNoId;
  json j;
  j["scene"] = name;
  j["triangles"] = renderer.triangleCount();
  j["covered_pixels"] = covered;
  std::printf("%s: 512x512, %zu triangles, %zu pixels covered, %d threads\n", name.c_str(), renderer.triangleCount(),
              covered, opt.threads);
  const double base = summarize(ms[0]).median;
  for (int k = 0; k < 4; ++k) {
    const Timing t = summarize(ms[k]);
    const double pass = summarize(geometryMs[k]).median;
    std::printf("  %-28s %7.2f ms (min %6.2f)  x%.3f  geometry pass %6.2f ms of all threads\n", configs[k].name,
                t.median, t.min, t.median / base, pass);
    j["configs"].push_back({{"outputs", configs[k].name}, {"median_ms", t.median}, {"min_ms", t.min},
                            {"cost", t.median / base}, {"geometry_pass_ms_all_threads", pass}});
  }
  std::fflush(stdout);
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "phong_bench: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--frames") opt.frames = std::max(1, std::atoi(next().c_str()));
    else if (a == "--threads") opt.threads = std::atoi(next().c_str());
    else if (a == "--json") opt.jsonPath = next();
    else if (a == "--scaling") opt.scaling = true;
    else if (a == "--smoke") opt.smoke = true;
    else if (a == "--geometry") opt.geometry = true;
    else if (a == "--matrix") opt.matrix = true;
    else if (a == "--help" || a == "-h") {
      std::printf("phong_bench [--frames N] [--threads T] [--json FILE] [--scaling] [--smoke] [scene.json ...]\n"
                  "phong_bench --matrix [--frames N] [--threads T] [--json FILE] [row name filter ...]\n"
                  "phong_bench --geometry [--frames N] [--threads T] [scene or mesh file ...]\n");
      return 0;
    } else opt.scenes.push_back(a);
  }
  if (opt.smoke) opt.frames = 1;
  if (opt.geometry) {
    if (opt.threads <= 0) opt.threads = static_cast<int>(std::thread::hardware_concurrency());
    if (opt.jsonPath == Options{}.jsonPath) opt.jsonPath = "out/bench-geometry.json";
    if (opt.scenes.empty()) {
      const std::string bunny = std::string(PHONG_SHARED_DATA) + "/meshes/03_medium/stanford-bunny.obj";
      if (fs::exists(bunny)) opt.scenes.push_back(bunny);
      opt.scenes.push_back(std::string(PHONG_BENCH_SCENES) + "/torus100k-1light-phong.json");
    }
    try {
      json out;
      for (const std::string& path : opt.scenes)
        out["geometry"].push_back(geometryCost(fs::path(path).filename().string(), phong::loadSceneOrMesh(path), opt));
      if (!opt.jsonPath.empty()) {
        fs::create_directories(fs::path(opt.jsonPath).parent_path().empty() ? "." : fs::path(opt.jsonPath).parent_path());
        std::ofstream(opt.jsonPath) << out.dump(2) << "\n";
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "phong_bench: %s\n", e.what());
      return 1;
    }
    return 0;
  }
  if (opt.matrix && opt.jsonPath == Options{}.jsonPath) opt.jsonPath = "out/bench-matrix.json";
  if (opt.scenes.empty() && !opt.matrix)
    for (const auto& e : fs::directory_iterator(PHONG_BENCH_SCENES))
      if (e.path().extension() == ".json") opt.scenes.push_back(e.path().string());
  std::sort(opt.scenes.begin(), opt.scenes.end());

  // llvmpipe with the same number of threads as phong.
  const int threads = opt.threads > 0 ? opt.threads : static_cast<int>(std::thread::hardware_concurrency());
  setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 0);
  std::string why;
  std::unique_ptr<phong::oracle::GlReference> gl = phong::oracle::GlReference::create(&why);
  const double roundTrip = processorRoundTripNs();
  std::printf("phong bench: %d thread(s); reference: %s; processors 0 and 1: a cache-line round trip %.0f ns\n",
              threads, gl ? gl->description().c_str() : why.c_str(), roundTrip);

  json out;
  out["threads"] = threads;
  out["processor_round_trip_ns"] = roundTrip;
  out["reference"] = gl ? gl->description() : "unavailable: " + why;
  out["frames"] = opt.frames;
  try {
    for (const std::string& path : opt.matrix ? std::vector<std::string>{} : opt.scenes) {
      phong::Scene scene = phong::loadSceneFile(path);
      if (opt.smoke) {  // the smoke run proves the harness, not the speed: small images
        scene.image.width = 320;
        scene.image.height = 180;
      }
      const json j = benchScene(fs::path(path).stem().string(), scene, opt, gl.get());
      printRow(j);
      out["scenes"].push_back(j);
    }
    if (opt.matrix) {
      const std::vector<MatrixRow> rows = matrixRows(fs::temp_directory_path() / "phong-bench-matrix");
      std::vector<json> results;
      for (const MatrixRow& row : rows) {
        // Scene arguments with --matrix filter its rows by name (a row runs when its name contains one).
        if (!opt.scenes.empty() && std::none_of(opt.scenes.begin(), opt.scenes.end(), [&](const std::string& f) {
              return row.name.find(f) != std::string::npos;
            }))
          continue;
        phong::Scene scene = row.scene;
        phong::Scene twin = row.twin >= 0 ? rows[row.twin].scene : phong::Scene{};
        if (opt.smoke)
          for (phong::Scene* x : {&scene, &twin}) x->image.width = 320, x->image.height = 180;
        const json j = benchScene(row.name, scene, opt, gl.get(), row.twin >= 0 ? &twin : nullptr);
        printRow(j);
        results.push_back(j);
        out["matrix"].push_back(j);
      }
      // Slowest first: the figure a user's scene gets is the worst row's, not the best.
      std::sort(results.begin(), results.end(), [](const json& a, const json& b) {
        return a.value("ratio", 0.0) < b.value("ratio", 0.0);
      });
      std::printf("\nthe matrix, slowest first (phong x faster than llvmpipe; time against the row's twin):\n");
      for (const json& j : results) {
        std::printf("  %-44s %8.2f ms  x%5.2f", j["scene"].get<std::string>().c_str(), j["phong_ms"]["median"].get<double>(),
                    j.value("ratio", 0.0));
        if (j.contains("ratio_avx2")) std::printf("  (avx2 x%5.2f)", j["ratio_avx2"].get<double>());
        if (j.contains("against_twin")) std::printf("  x%.2f of its twin", j["against_twin"].get<double>());
        std::printf("\n");
      }
    }
    if (opt.scaling && !opt.smoke) {
      Options o = opt;
      o.frames = std::min(opt.frames, 5);
      std::printf("\nscaling (phong only):\n");
      auto add = [&](const std::string& name, const phong::Scene& s, int t) {
        o.threads = t;
        json j = benchScene(name, s, o, nullptr);
        printRow(j);
        out["scaling"].push_back(j);
      };
      for (double mpix : {0.25, 0.5, 1.0, 2.0, 4.0, 8.0}) {
        const int h = static_cast<int>(std::sqrt(mpix * 1e6 * 9 / 16)), w = h * 16 / 9;
        add("resolution " + std::to_string(mpix) + " Mpix", planeScene(w, h, 8), threads);
      }
      for (int tris : {1000, 10000, 100000, 1000000, 4000000})
        add("sphere " + std::to_string(tris) + " triangles", sphereScene(tris), threads);
      for (int lights : {1, 2, 4, 8, 16, 32}) add("lights " + std::to_string(lights), planeScene(1920, 1080, lights), threads);
      for (int t : {1, 2}) add("threads " + std::to_string(t) + " (plane, 8 lights)", planeScene(1920, 1080, 8), t);
      // The same, frames alternating between a 1-thread and a 2-thread renderer: the VM's speed drifts
      // between the two rows above, not within this pair. The 1-thread frames run pinned to each processor
      // in turn: this machine's two virtual processors are not equally fast (measured: one 20–25% slower
      // on this scene, though not on a pure FMA loop), so "one thread" depends on where it runs, and the
      // best two threads can do is both processors' rates added: 1/(1/t0 + 1/t1).
      {
        const phong::Scene s = planeScene(1920, 1080, 8);
        phong::Renderer one(s, {phong::Rasterizer::Tiled, 1, std::nullopt}), two(s, {phong::Rasterizer::Tiled, 2, std::nullopt});  // unpinned
        one.render();
        two.render();
        allowedProcessors();  // the process's own set, read before any pinning
        std::vector<int> processors;
        for (int n = 0; n < 2 && allowedProcessor(n) >= 0; ++n) processors.push_back(allowedProcessor(n));
        bool pinned = true;
        std::vector<std::vector<double>> t1(processors.size());
        std::vector<double> t2;
        for (int f = 0; f < opt.frames; ++f) {
          for (std::size_t c = 0; c < processors.size(); ++c) {
            pinned = pinTo(processors[c]) && pinned;
            const double t0 = nowMs();
            one.render();
            t1[c].push_back(nowMs() - t0);
          }
          pinned = pinTo(-1) && pinned;
          const double t0 = nowMs();
          two.render();
          t2.push_back(nowMs() - t0);
        }
        if (!pinned) std::printf("(could not pin the 1-thread frames to one processor: they ran anywhere)\n");
        const double b = summarize(t2).median;
        json rows = json::array();
        double rateSum = 0;
        std::printf("threads 1 vs 2, frames alternating (plane, 8 lights): 2 threads %.2f ms;", b);
        for (std::size_t c = 0; c < processors.size(); ++c) {
          const double a = summarize(t1[c]).median;
          rateSum += 1.0 / a;
          std::printf(" 1 thread on processor %d %.2f ms (%.2fx);", processors[c], a, a / b);
          rows.push_back({{"processor", processors[c]}, {"one_thread_ms", a}, {"speedup", a / b}});
        }
        const double ideal = 1.0 / rateSum;
        std::printf(" both processors' rates added %.2f ms: 2 threads reach %.0f%% of it\n", ideal, 100.0 * ideal / b);
        out["thread_scaling"] = {{"scene", "plane, 8 lights"},
                                 {"pinned", pinned},
                                 {"two_threads_ms", b},
                                 {"one_thread_pinned", rows},
                                 {"ideal_two_threads_ms", ideal},
                                 {"parallel_efficiency", ideal / b}};
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "phong_bench: %s\n", e.what());
    return 1;
  }
  out["peak_rss_mib"] = peakRssMiB();
  std::printf("peak memory (RSS): %.0f MiB\n", peakRssMiB());
  if (!opt.jsonPath.empty() && !opt.smoke) {
    fs::create_directories(fs::path(opt.jsonPath).parent_path().empty() ? "." : fs::path(opt.jsonPath).parent_path());
    std::ofstream(opt.jsonPath) << out.dump(2) << "\n";
    std::printf("wrote %s\n", opt.jsonPath.c_str());
  }
  return 0;
}
