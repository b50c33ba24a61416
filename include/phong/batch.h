// phong/batch.h — rendering datasets: meshes × views, sharded, resumable (docs/batch.md).
//
// A job file is JSON Lines, one job per line: a mesh or a scene file, the views to render it from (cameras
// of the scene format, or an orbit around it), the image and render settings, and the outputs wanted.
// readJobs checks every line before anything is rendered; run renders one shard of the (job, view) pairs
// into an output folder:
//
//   OUT/<id>/<view:04d>.png            the colour image
//   OUT/<id>/<view:04d>.depth.pfm      depth along the viewing axis (.npy with NpyFloats)
//   OUT/<id>/<view:04d>.object_id.png  16-bit: object index + 1, 0 background (.npy: int32, −1 background)
//   OUT/<id>/<view:04d>.triangle_id.pfm  the triangle within its object, −1 background (.npy: int32)
//   OUT/<id>/<view:04d>.normal.pfm     the unit world normal (.npy with NpyFloats)
//   OUT/<id>/cameras.json              every view's K, worldFromCamera (OpenCV axes), width, height
//   OUT/manifest/<I>-of-<N>.jsonl      per view of shard I: its files and their SHA-256, or its error
//
// Every file is written atomically (a temporary file renamed into place). The N shards of a job list
// together write exactly the files of one unsharded run; a shard resumed after being killed skips the
// views whose files match its manifest and redoes the rest.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "phong/scene.h"
#include "phong/scene_edit.h"

namespace phong::batch {

enum class Output { Color, Depth, ObjectId, TriangleId, Normal };
const char* outputName(Output output);  // "color", "depth", "object_id", "triangle_id", "normal"

// Views evenly spaced around the scene's bounding sphere: view i at azimuth azimuth + 360°·i/count (0°
// looks from +Z, as the default framing; increasing toward +X) and elevation from elevation[0] to
// elevation[1] in equal steps (a helix; one value when they are equal), aimed at the box's centre with +Y
// up, at `distance` from it (nullopt, "auto": the distance at which the bounding sphere fills the view,
// as the default framing).
struct Orbit {
  int count = 1;
  float elevationMin = 0.0f, elevationMax = 0.0f;  // degrees
  float azimuth = 0.0f;                            // degrees, of view 0
  std::optional<float> distance;
  float fovy = 45.0f;  // degrees, vertical
  bool operator==(const Orbit&) const = default;
};

struct Job {
  std::string id;        // the output folder's name
  int line = 0;          // in the job file, for messages
  std::string source;    // the mesh or scene file (as loadSceneOrMesh takes it), resolved against the job file
  std::vector<SceneEdit> edits;  // the job's "image" and "render" keys, as edits of the source
  // The views: explicit cameras, or an orbit; neither = one view with the source's own camera.
  std::vector<CameraSettings> views;
  std::optional<Orbit> orbit;
  std::vector<Output> outputs{Output::Color};
  int viewCount() const { return orbit ? orbit->count : views.empty() ? 1 : static_cast<int>(views.size()); }
};

struct JobList {
  std::string path;
  std::vector<Job> jobs;
  std::size_t viewCount() const;
};

// Reads and checks a job file: every line's JSON, keys and values (cameras as the scene format checks
// them), unique ids, the files it names existing. Throws phong::Error naming the file, the line and the
// JSON path ("jobs.jsonl:3: orbit.count: must be at least 1"). Mesh and scene contents are read only by
// run (a mesh that does not load fails its job, not the list).
JobList readJobs(const std::string& path);

struct Shard {
  int index = 0, count = 1;
  std::string name() const;  // "I-of-N", the manifest's file name
  bool operator==(const Shard&) const = default;
};

// "I/N" (0 ≤ I < N). Throws phong::Error(Usage).
Shard parseShard(const std::string& text);

// A view of the list: the job (index in JobList::jobs) and the view within it.
struct ViewRef {
  std::size_t job = 0;
  int view = 0;
  bool operator==(const ViewRef&) const = default;
};

// Shard `shard`'s views: the list's views in order (job by job, view by view), cut into `count` contiguous
// runs whose lengths differ by at most one. Contiguous, so that a job's views stay together and a shard
// loads a mesh once (a job is split only where a run ends).
std::vector<ViewRef> shardViews(const JobList& jobs, const Shard& shard);

enum class ArrayFormat {
  Standard,  // depth, normals and triangle ids as PFM, object ids as 16-bit PNG
  Npy,       // depth, normals and ids as NumPy .npy (float32, int32)
};

struct Progress {
  std::size_t done = 0, total = 0;  // views of this shard finished (rendered, skipped or failed)
  std::size_t rendered = 0, skipped = 0, failed = 0;
  double seconds = 0;               // since the run started
  std::string job;                  // the job being rendered
};

struct RunOptions {
  std::string outputDir;
  Shard shard;
  bool resume = false;  // skip views whose files match the manifests' hashes
  ArrayFormat arrays = ArrayFormat::Standard;
  int threads = 0;      // cores to use; 0 = all
  // Views rendered at the same time, each by its own Renderer on threads / workers cores (0: one per core,
  // which docs/batch.md measured the faster: a view's PNG encoding then overlaps the others' rendering).
  int workers = 0;
  // Called from the thread that called run, after each view and at least once a second while a view
  // renders; and once at the end.
  std::function<void(const Progress&)> progress;
};

struct Summary {
  std::size_t views = 0, rendered = 0, skipped = 0, failed = 0;
  double seconds = 0;
  // Where the time went, summed over the workers (seconds of their threads): loading and preparing the
  // jobs' sources, rendering the views (colour and geometry), encoding their files, writing and hashing.
  double loadSeconds = 0, renderSeconds = 0, encodeSeconds = 0, writeSeconds = 0;
  std::vector<std::string> failures;  // one line per failed job: "id: message"
};

// Renders shard `options.shard` of `jobs`. A job that fails (its mesh does not load, a view cannot be
// written) is recorded in the manifest and the shard goes on. Throws phong::Error(Output) when the output
// folder cannot be used at all.
Summary run(const JobList& jobs, const RunOptions& options);

}  // namespace phong::batch
