// Rendering a shard of a job list (phong::batch::run, phong/batch.h; docs/batch.md).
//
// A shard's views come job by job. For each job with work left: the source is loaded and prepared once,
// the shard that holds the job's first view writes cameras.json, and the views are shared out among the
// workers — one Renderer each, so that one view's PNG encoding overlaps another's rendering — whose every
// view is a camera change only (Renderer::setCamera: no normals or materials prepared again).
//
// Nothing lost, nothing partial: every file goes to a temporary name and is renamed into place
// (writeFileAtomic), and a view's manifest line is appended only once all its files are in place. A
// resumed shard trusts a view only if each of its files still has the manifest's SHA-256; its manifest is
// rewritten from those lines (a line cut by a kill is dropped), and the temporary files a killed run left
// for its own views are removed (only its own: another shard may be writing into the same folder).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <fcntl.h>
#include <sched.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <mutex>
#include <thread>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "batch/encode.h"
#include "batch/views.h"
#include "phong/batch.h"
#include "phong/error.h"
#include "phong/image.h"
#include "phong/render.h"
#include "phong/scene_edit.h"

namespace phong::batch {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

std::string viewStem(int view) {
  char s[16];
  std::snprintf(s, sizeof s, "%04d", view);
  return s;
}

// The file of `output` for a view, relative to the output folder.
std::string outputFile(const std::string& id, int view, Output output, ArrayFormat arrays) {
  const std::string stem = id + "/" + viewStem(view);
  if (output == Output::Color) return stem + ".png";
  const std::string name = stem + "." + outputName(output);
  if (arrays == ArrayFormat::Npy) return name + ".npy";
  return name + (output == Output::ObjectId ? ".png" : ".pfm");
}

Bytes readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The manifest lines of earlier runs (every shard's file: the shard count may have changed), by
// "id/view"; lines that do not parse (a line cut by a kill) are left out.
std::map<std::string, json> readManifests(const fs::path& folder) {
  std::map<std::string, json> entries;
  std::error_code ec;
  for (const auto& file : fs::directory_iterator(folder, ec)) {
    if (file.path().extension() != ".jsonl") continue;
    std::ifstream in(file.path());
    std::string line;
    while (std::getline(in, line)) {
      json j = json::parse(line, nullptr, false);
      if (j.is_discarded() || !j.is_object() || !j.contains("id") || !j.contains("view") || j.contains("error") ||
          !j.contains("files") || !j.contains("sha256"))
        continue;
      if (!j["id"].is_string() || !j["view"].is_number_integer()) continue;
      std::string key = j["id"].get<std::string>() + "/" + std::to_string(j["view"].get<int>());
      entries[std::move(key)] = std::move(j);
    }
  }
  return entries;
}

// True when every file `entry` lists is in `out` with the entry's hash, and the files are the ones the
// job asks for now.
bool verified(const json& entry, const fs::path& out, const Job& job, int view, ArrayFormat arrays) {
  const json& files = entry["files"];
  const json& hashes = entry["sha256"];
  if (!files.is_object() || !hashes.is_object() || files.size() != job.outputs.size()) return false;
  for (const Output o : job.outputs) {
    const std::string name = outputName(o), expected = outputFile(job.id, view, o, arrays);
    if (!files.contains(name) || files[name] != expected || !hashes.contains(name)) return false;
    std::error_code ec;
    if (!fs::is_regular_file(out / expected, ec)) return false;
    if (sha256Hex(readFile(out / expected)) != hashes[name]) return false;
  }
  return true;
}

// Removes from `folder` the temporary files writeFileAtomic leaves when killed (".NAME.tmp-XXXXXX") for
// the files `names` — this shard's own: another shard may be writing the rest of the folder right now.
void removeStrayTemporaries(const fs::path& folder, const std::set<std::string>& names) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string f = entry.path().filename().string();
    const std::size_t tmp = f.rfind(".tmp-");
    if (f.size() > 1 && f[0] == '.' && tmp != std::string::npos && names.count(f.substr(1, tmp - 1)))
      fs::remove(entry.path(), ec);
  }
}

// The shard's manifest: lines appended whole (one write(2) under O_APPEND each).
class Manifest {
 public:
  Manifest(const fs::path& path, const std::vector<std::string>& kept) : path_(path) {
    std::vector<std::uint8_t> text;
    for (const std::string& line : kept) {
      text.insert(text.end(), line.begin(), line.end());
      text.push_back('\n');
    }
    writeFileAtomic(path.string(), text, false);
    fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd_ < 0) throw Error(ErrorCode::Output, path.string(), "", "cannot be opened for appending");
  }
  ~Manifest() {
    if (fd_ >= 0) ::close(fd_);
  }
  Manifest(const Manifest&) = delete;
  Manifest& operator=(const Manifest&) = delete;

  void append(const json& entry) {
    const std::string line = entry.dump() + "\n";
    std::lock_guard lock(mutex_);
    std::size_t written = 0;
    while (written < line.size()) {
      const ssize_t n = ::write(fd_, line.data() + written, line.size() - written);
      if (n < 0) {
        if (errno == EINTR) continue;
        throw Error(ErrorCode::Output, path_.string(), "", "cannot append to the manifest");
      }
      written += static_cast<std::size_t>(n);
    }
  }

 private:
  fs::path path_;
  int fd_ = -1;
  std::mutex mutex_;
};

// One view's pixels: the colour image and the geometry the job asks for, from the same frame
// (Renderer::render with GeometryOutputs: renderAovs' values, the triangle the colour image shows).
struct ViewPixels {
  const Image* color = nullptr;  // the Renderer's image, valid until its next frame
  std::vector<float> viewDepth;
  std::vector<std::uint32_t> objectId, triangleId;
  std::vector<glm::vec3> normal;
};

void drawView(Renderer& renderer, const Scene& scene, const Job& job, ViewPixels& p) {
  const std::size_t n = static_cast<std::size_t>(scene.image.width) * scene.image.height;
  GeometryOutputs g;
  auto wants = [&](Output o) { return std::find(job.outputs.begin(), job.outputs.end(), o) != job.outputs.end(); };
  if (wants(Output::Depth)) p.viewDepth.resize(n), g.viewDepth = p.viewDepth;
  if (wants(Output::ObjectId)) p.objectId.resize(n), g.objectId = p.objectId;
  if (wants(Output::TriangleId)) p.triangleId.resize(n), g.triangleId = p.triangleId;
  if (wants(Output::Normal)) p.normal.resize(n), g.normal = p.normal;
  p.color = &renderer.render(g);
}

// A view's files, encoded, and the id images converted on the way: a worker keeps one from view to view, so
// that their buffers are allocated once (the depth map's megabyte, allocated afresh per view, had its pages
// faulted in every time).
struct EncodedView {
  std::vector<std::pair<Output, Bytes>> files;  // one per output, in the job's order
  std::vector<std::int32_t> ints;               // .npy ids
  std::vector<std::uint16_t> grey;              // the 16-bit object-id PNG
  std::vector<float> floats;                    // the triangle-id PFM
};

void encodeView(const Job& job, const ViewPixels& p, ArrayFormat arrays, EncodedView& view) {
  const int w = p.color->width, h = p.color->height;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<std::pair<Output, Bytes>>& files = view.files;
  files.resize(job.outputs.size());
  for (std::size_t k = 0; k < job.outputs.size(); ++k) {
    const Output o = job.outputs[k];
    files[k].first = o;
    Bytes& bytes = files[k].second;
    switch (o) {
      case Output::Color: bytes = encodePngRgb8(p.color->rgb.data(), w, h); break;
      case Output::Depth:
        if (arrays == ArrayFormat::Npy) encodeNpy(p.viewDepth.data(), "<f4", w, h, 1, bytes);
        else encodePfm(p.viewDepth.data(), w, h, 1, bytes);
        break;
      case Output::Normal:
        if (arrays == ArrayFormat::Npy) encodeNpy(p.normal.data(), "<f4", w, h, 3, bytes);
        else encodePfm(&p.normal[0].x, w, h, 3, bytes);
        break;
      case Output::ObjectId:
      case Output::TriangleId: {
        const std::vector<std::uint32_t>& ids = o == Output::ObjectId ? p.objectId : p.triangleId;
        if (arrays == ArrayFormat::Npy) {
          std::vector<std::int32_t>& v = view.ints;  // −1 background, as the Python module's arrays
          v.resize(n);
          for (std::size_t i = 0; i < n; ++i) v[i] = ids[i] == kNoId ? -1 : static_cast<std::int32_t>(ids[i]);
          encodeNpy(v.data(), "<i4", w, h, 1, bytes);
        } else if (o == Output::ObjectId) {
          std::vector<std::uint16_t>& v = view.grey;  // 0 background, object k as k + 1
          v.resize(n);
          for (std::size_t i = 0; i < n; ++i) {
            if (ids[i] != kNoId && ids[i] >= 65535)
              throw Error(ErrorCode::Output, "", "", "more than 65534 objects do not fit a 16-bit PNG (use .npy arrays)");
            v[i] = ids[i] == kNoId ? 0 : static_cast<std::uint16_t>(ids[i] + 1);
          }
          bytes = encodePngGrey16(v.data(), w, h);
        } else {
          std::vector<float>& v = view.floats;  // −1 background; exact below 2^24 triangles
          v.resize(n);
          for (std::size_t i = 0; i < n; ++i) v[i] = ids[i] == kNoId ? -1.0f : static_cast<float>(ids[i]);
          encodePfm(v.data(), w, h, 1, bytes);
        }
        break;
      }
    }
  }
}

// The cores this process may run on: its affinity mask (what Slurm's task/affinity, taskset and container
// cpusets give it), not hardware_concurrency's count of the whole machine.
unsigned usableCores() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

struct Counters {
  std::atomic<std::size_t> done{0}, rendered{0}, skipped{0}, failed{0};
  std::atomic<std::int64_t> loadNs{0}, renderNs{0}, encodeNs{0}, writeNs{0};
};

std::int64_t nanosecondsSince(Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t).count();
}

}  // namespace

Summary run(const JobList& jobs, const RunOptions& options) {
  const auto start = Clock::now();
  const fs::path out(options.outputDir);
  const fs::path manifestFolder = out / "manifest";
  std::error_code ec;
  fs::create_directories(manifestFolder, ec);
  if (ec || !fs::is_directory(manifestFolder, ec))
    throw Error(ErrorCode::Output, manifestFolder.string(), "", "cannot create the folder: " + ec.message());
  checkOutputPath((manifestFolder / "probe").string());

  const std::vector<ViewRef> views = shardViews(jobs, options.shard);
  const fs::path manifestPath = manifestFolder / (options.shard.name() + ".jsonl");
  std::map<std::string, json> earlier;
  if (options.resume) earlier = readManifests(manifestFolder);

  // What is already done (resume), and the manifest lines kept for it.
  std::vector<bool> done(views.size(), false);
  std::vector<std::string> kept;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const Job& job = jobs.jobs[views[i].job];
    const auto it = earlier.find(job.id + "/" + std::to_string(views[i].view));
    if (it != earlier.end() && verified(it->second, out, job, views[i].view, options.arrays)) {
      done[i] = true;
      kept.push_back(it->second.dump());
    }
  }
  Manifest manifest(manifestPath, kept);

  const unsigned cores = usableCores();
  const int threads = options.threads > 0 ? options.threads : static_cast<int>(cores);
  const int workers = std::clamp(options.workers > 0 ? options.workers : threads, 1, threads);
  RenderOptions renderOptions;
  renderOptions.threads = std::max(1, threads / workers);

  Summary summary;
  summary.views = views.size();
  Counters count;
  std::mutex progressMutex;
  std::string currentJob;
  auto report = [&] {
    if (!options.progress) return;
    Progress p;
    p.total = views.size();
    p.done = count.done;
    p.rendered = count.rendered;
    p.skipped = count.skipped;
    p.failed = count.failed;
    p.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    {
      std::lock_guard lock(progressMutex);
      p.job = currentJob;
    }
    options.progress(p);
  };
  auto recordFailure = [&](const Job& job, int view, const std::string& message) {
    manifest.append({{"id", job.id}, {"view", view}, {"error", message}});
    ++count.failed;
    ++count.done;
  };

  std::vector<std::unique_ptr<Renderer>> renderers;
  for (std::size_t begin = 0; begin < views.size();) {
    const std::size_t jobIndex = views[begin].job;
    std::size_t end = begin;
    while (end < views.size() && views[end].job == jobIndex) ++end;
    const Job& job = jobs.jobs[jobIndex];
    std::vector<int> todo;
    for (std::size_t i = begin; i < end; ++i) {
      if (done[i]) {
        ++count.skipped;
        ++count.done;
      } else {
        todo.push_back(views[i].view);
      }
    }
    const bool ownsCameras = views[begin].view == 0;  // the shard with the job's first view writes cameras.json
    const fs::path camerasPath = out / job.id / "cameras.json";
    {
      std::set<std::string> mine;
      if (ownsCameras) mine.insert("cameras.json");
      for (std::size_t i = begin; i < end; ++i)
        for (const Output o : job.outputs)
          mine.insert(fs::path(outputFile(job.id, views[i].view, o, options.arrays)).filename().string());
      removeStrayTemporaries(out / job.id, mine);
    }
    if (todo.empty() && (!ownsCameras || fs::exists(camerasPath, ec))) {
      begin = end;
      continue;
    }
    {
      std::lock_guard lock(progressMutex);
      currentJob = job.id;
    }
    report();

    // Load and prepare once; a job that fails here fails each of its views in this shard.
    Scene scene;
    Bounds bounds;  // the scene's, for the orbits' framing: once per job, not per view (it reads every vertex)
    const auto loadStart = Clock::now();
    try {
      scene = EditableScene(job.source).variant(job.edits);
      if (job.orbit) bounds = sceneBounds(scene);
      fs::create_directories(out / job.id, ec);
      if (ownsCameras) {
        // One view per line: a file people read as well as load.
        std::string text = "{\"id\": " + json(job.id).dump() + ", \"views\": [\n";
        Scene s = scene;
        for (int v = 0; v < job.viewCount(); ++v) {
          s.camera = viewCamera(job, v, scene, bounds);
          text += cameraRecord(s.camera, resolveCamera(s), s.image.width, s.image.height).dump();
          text += v + 1 < job.viewCount() ? ",\n" : "\n";
        }
        text += "]}\n";
        writeFileAtomic(camerasPath.string(), std::vector<std::uint8_t>(text.begin(), text.end()), false);
      }
      if (!todo.empty()) {
        for (auto& r : renderers) r->setScene(scene);  // keeps their threads and buffers
        while (renderers.size() < std::min<std::size_t>(static_cast<std::size_t>(workers), todo.size()))
          renderers.push_back(std::make_unique<Renderer>(scene, renderOptions));
      }
    } catch (const std::exception& e) {
      for (const int v : todo) recordFailure(job, v, e.what());
      summary.failures.push_back(job.id + ": " + e.what());
      begin = end;
      continue;
    }
    count.loadNs += nanosecondsSince(loadStart);

    // The views, shared out among the workers; this thread reports progress meanwhile.
    std::atomic<std::size_t> next{0};
    std::atomic<int> running{static_cast<int>(std::min(renderers.size(), todo.size()))};
    std::mutex failureMutex;
    std::string firstFailure;
    std::condition_variable wake;
    std::mutex wakeMutex;
    auto work = [&](Renderer& renderer) {
      Scene viewScene = scene;  // the camera only changes; meshes are shared
      ViewPixels pixels;
      EncodedView encoded;  // kept from view to view
      for (std::size_t k; (k = next.fetch_add(1)) < todo.size();) {
        const int view = todo[k];
        const auto t0 = Clock::now();
        try {
          viewScene.camera = viewCamera(job, view, scene, bounds);
          renderer.setCamera(viewScene.camera);
          drawView(renderer, viewScene, job, pixels);
          const auto t1 = Clock::now();
          count.renderNs += std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count();
          encodeView(job, pixels, options.arrays, encoded);
          const auto t2 = Clock::now();
          count.encodeNs += std::chrono::duration_cast<std::chrono::nanoseconds>(t2 - t1).count();
          json files = json::object(), hashes = json::object();
          for (auto& [o, bytes] : encoded.files) {
            const std::string file = outputFile(job.id, view, o, options.arrays);
            writeFileAtomic((out / file).string(), bytes, false);
            files[outputName(o)] = file;
            hashes[outputName(o)] = sha256Hex(bytes);
          }
          count.writeNs += nanosecondsSince(t2);
          const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
          manifest.append({{"id", job.id}, {"view", view}, {"files", files}, {"sha256", hashes},
                           {"ms", std::round(ms * 1000) / 1000}});
          ++count.rendered;
          ++count.done;
        } catch (const std::exception& e) {
          recordFailure(job, view, e.what());
          std::lock_guard lock(failureMutex);
          if (firstFailure.empty()) firstFailure = job.id + ": view " + std::to_string(view) + ": " + e.what();
        }
        wake.notify_all();
      }
      if (--running == 0) wake.notify_all();
    };
    std::vector<std::thread> pool;
    for (std::size_t w = 1; w < static_cast<std::size_t>(running.load()); ++w) pool.emplace_back(work, std::ref(*renderers[w]));
    if (!options.progress) {
      work(*renderers[0]);
    } else {
      pool.emplace_back(work, std::ref(*renderers[0]));
      std::unique_lock lock(wakeMutex);
      while (running > 0) {
        wake.wait_for(lock, std::chrono::seconds(1));
        lock.unlock();
        report();
        lock.lock();
      }
    }
    for (std::thread& t : pool) t.join();
    if (!firstFailure.empty()) summary.failures.push_back(firstFailure);
    begin = end;
  }

  summary.rendered = count.rendered;
  summary.skipped = count.skipped;
  summary.failed = count.failed;
  summary.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  summary.loadSeconds = static_cast<double>(count.loadNs) * 1e-9;
  summary.renderSeconds = static_cast<double>(count.renderNs) * 1e-9;
  summary.encodeSeconds = static_cast<double>(count.encodeNs) * 1e-9;
  summary.writeSeconds = static_cast<double>(count.writeNs) * 1e-9;
  report();
  return summary;
}

}  // namespace phong::batch
