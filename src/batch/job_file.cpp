// Job files (phong/batch.h, docs/batch.md): JSON Lines, every line checked before anything renders.
//
// A job's settings are the scene format's own: its "image" and "render" objects, and each of its "views",
// are checked by parseScene (a small scene of just those keys, no objects, so no mesh is read), and a
// parser's JSON path is rewritten to the line's ("camera.fovy" of the third view is "views[2].fovy").
// One checker for scene files and job files: a job file cannot accept what a scene file refuses.
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "phong/batch.h"
#include "phong/error.h"
#include "phong/scene_io.h"

namespace phong::batch {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kMaxViewsPerJob = 1'000'000;

// Errors of one line: "jobs.jsonl:3: orbit.count: must be at least 1".
struct LineErrors {
  const std::string& file;
  int line;
  [[noreturn]] void fail(ErrorCode code, const std::string& path, const std::string& message) const {
    throw Error(code, file, std::to_string(line) + (path.empty() ? "" : ": " + path), message);
  }
};

const char* typeName(const json& j) {
  return j.is_object() ? "an object" : j.is_array() ? "an array" : j.is_string() ? "a string"
       : j.is_boolean() ? "a boolean" : j.is_number() ? "a number" : "null";
}

bool safeId(const std::string& id) {
  if (id.empty() || id.size() > 200 || id[0] == '.' || id == "manifest") return false;
  for (const char c : id)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) return false;
  return true;
}

std::optional<Output> outputFromName(const std::string& name) {
  for (const Output o : {Output::Color, Output::Depth, Output::ObjectId, Output::TriangleId, Output::Normal})
    if (name == outputName(o)) return o;
  return std::nullopt;
}

// parseScene of `sceneJson`, its errors moved to the job line with `prefix` for `from` in their JSON path.
Scene parseOnLine(const json& sceneJson, const LineErrors& at, const std::string& from, const std::string& to) {
  try {
    return parseScene(sceneJson.dump(), at.file);
  } catch (const Error& e) {
    std::string where = e.where();
    if (where.compare(0, from.size(), from) == 0) where = to + where.substr(from.size());
    at.fail(e.code(), where, e.message());
  }
}

float number(const json& j, const LineErrors& at, const std::string& path) {
  if (!j.is_number()) at.fail(ErrorCode::JsonType, path, std::string("must be a number, not ") + typeName(j));
  return j.get<float>();
}

Orbit readOrbit(const json& j, const LineErrors& at) {
  if (!j.is_object()) at.fail(ErrorCode::JsonType, "orbit", std::string("must be an object, not ") + typeName(j));
  Orbit o;
  for (const auto& [key, value] : j.items()) {
    const std::string path = "orbit." + key;
    if (key == "count") {
      if (!value.is_number_integer())
        at.fail(ErrorCode::JsonType, path, std::string("must be a whole number, not ") + typeName(value));
      const auto n = value.get<std::int64_t>();
      if (n < 1 || n > kMaxViewsPerJob)
        at.fail(ErrorCode::InvalidValue, path, "must be between 1 and " + std::to_string(kMaxViewsPerJob) + ", got " + value.dump());
      o.count = static_cast<int>(n);
    } else if (key == "elevation") {
      if (value.is_array()) {
        if (value.size() != 2) at.fail(ErrorCode::InvalidValue, path, "must be [low, high] or one number");
        o.elevationMin = number(value[0], at, path + "[0]");
        o.elevationMax = number(value[1], at, path + "[1]");
      } else {
        o.elevationMin = o.elevationMax = number(value, at, path);
      }
      for (const float e : {o.elevationMin, o.elevationMax})
        if (!(e >= -89.0f && e <= 89.0f))  // at ±90° the +Y up vector is the viewing axis
          at.fail(ErrorCode::InvalidValue, path, "must be between -89 and 89 degrees");
      if (o.elevationMin > o.elevationMax) at.fail(ErrorCode::InvalidValue, path, "[low, high] with low > high");
    } else if (key == "azimuth") {
      o.azimuth = number(value, at, path);
      if (!std::isfinite(o.azimuth)) at.fail(ErrorCode::InvalidValue, path, "must be finite");
    } else if (key == "distance") {
      if (value.is_string()) {
        if (value.get<std::string>() != "auto") at.fail(ErrorCode::InvalidValue, path, "must be \"auto\" or a number > 0");
      } else {
        const float d = number(value, at, path);
        if (!(d > 0.0f && std::isfinite(d))) at.fail(ErrorCode::InvalidValue, path, "must be \"auto\" or a number > 0");
        o.distance = d;
      }
    } else if (key == "fovy") {
      o.fovy = number(value, at, path);
      if (!(o.fovy > 0.0f && o.fovy < 180.0f))
        at.fail(ErrorCode::InvalidValue, path, "must be between 0 and 180 degrees (exclusive)");
    } else {
      at.fail(ErrorCode::UnknownKey, path, "unknown key (orbit takes count, elevation, azimuth, distance, fovy)");
    }
  }
  return o;
}

// The scene format's keys `object` may hold, as edits of the source ("image.width" = "512").
void appendEdits(const json& object, const std::string& key, std::vector<SceneEdit>& edits) {
  for (const auto& [k, v] : object.items()) edits.push_back({key + "." + k, v.dump()});
}

Job readJob(const json& j, const LineErrors& at, const fs::path& base) {
  if (!j.is_object()) at.fail(ErrorCode::JsonType, "", std::string("a job must be a JSON object, not ") + typeName(j));
  static const char* const kKeys[] = {"id", "mesh", "scene", "views", "orbit", "image", "render", "aovs"};
  for (const auto& item : j.items()) {
    const std::string& key = item.key();
    if (std::find_if(std::begin(kKeys), std::end(kKeys), [&](const char* k) { return key == k; }) == std::end(kKeys))
      at.fail(ErrorCode::UnknownKey, key, "unknown key (a job takes id, mesh or scene, views or orbit, image, render, aovs)");
  }
  Job job;
  job.line = at.line;

  if (!j.contains("id")) at.fail(ErrorCode::InvalidValue, "", "a job needs an \"id\" (its output folder's name)");
  if (!j["id"].is_string()) at.fail(ErrorCode::JsonType, "id", std::string("must be a string, not ") + typeName(j["id"]));
  job.id = j["id"].get<std::string>();
  if (!safeId(job.id))
    at.fail(ErrorCode::InvalidValue, "id",
            "'" + job.id + "' is not a folder name: letters, digits, '-', '_' and '.', not starting with '.', "
            "at most 200, and not 'manifest'");

  const bool mesh = j.contains("mesh"), scene = j.contains("scene");
  if (mesh == scene) at.fail(ErrorCode::InvalidValue, "", "a job needs exactly one of \"mesh\" and \"scene\"");
  const char* sourceKey = mesh ? "mesh" : "scene";
  const json& source = j[sourceKey];
  if (!source.is_string() || source.get<std::string>().empty())
    at.fail(ErrorCode::JsonType, sourceKey, "must be a file name");
  const fs::path file = base / source.get<std::string>();
  std::error_code ec;
  if (!fs::exists(file, ec)) at.fail(ErrorCode::FileNotFound, sourceKey, "no such file: " + file.string());
  if (fs::is_directory(file, ec)) at.fail(ErrorCode::FileUnreadable, sourceKey, "is a directory: " + file.string());
  job.source = file.string();
  const bool sceneFile = file.extension() == ".json";
  if (scene && !sceneFile) at.fail(ErrorCode::InvalidValue, "scene", "a scene file ends in .json (a mesh is \"mesh\")");
  if (mesh && sceneFile) at.fail(ErrorCode::InvalidValue, "mesh", "a .json file is a scene (\"scene\")");

  // image and render: checked as a scene file's, then edits of the source.
  json settings = json::object();
  for (const char* key : {"image", "render"})
    if (j.contains(key)) {
      if (!j[key].is_object()) at.fail(ErrorCode::JsonType, key, std::string("must be an object, not ") + typeName(j[key]));
      settings[key] = j[key];
      appendEdits(j[key], key, job.edits);
    }
  parseOnLine(settings, at, "", "");

  if (j.contains("views") && j.contains("orbit")) at.fail(ErrorCode::InvalidValue, "", "a job has \"views\" or \"orbit\", not both");
  if (j.contains("views")) {
    const json& views = j["views"];
    if (!views.is_array() || views.empty())
      at.fail(ErrorCode::JsonType, "views", "must be a non-empty array of cameras");
    if (views.size() > kMaxViewsPerJob) at.fail(ErrorCode::InvalidValue, "views", "more than a million views");
    for (std::size_t k = 0; k < views.size(); ++k) {
      json camera = settings;
      camera["camera"] = views[k];
      job.views.push_back(parseOnLine(camera, at, "camera", "views[" + std::to_string(k) + "]").camera);
    }
  }
  if (j.contains("orbit")) job.orbit = readOrbit(j["orbit"], at);

  if (j.contains("aovs")) {
    const json& aovs = j["aovs"];
    if (!aovs.is_array() || aovs.empty()) at.fail(ErrorCode::JsonType, "aovs", "must be a non-empty array of names");
    job.outputs.clear();
    for (std::size_t k = 0; k < aovs.size(); ++k) {
      const std::string path = "aovs[" + std::to_string(k) + "]";
      const std::optional<Output> o = aovs[k].is_string() ? outputFromName(aovs[k].get<std::string>()) : std::nullopt;
      if (!o) at.fail(ErrorCode::InvalidValue, path, "must be one of color, depth, object_id, triangle_id, normal");
      if (std::find(job.outputs.begin(), job.outputs.end(), *o) != job.outputs.end())
        at.fail(ErrorCode::InvalidValue, path, std::string("'") + outputName(*o) + "' is asked for twice");
      job.outputs.push_back(*o);
    }
  }
  return job;
}

}  // namespace

const char* outputName(Output output) {
  switch (output) {
    case Output::Color: return "color";
    case Output::Depth: return "depth";
    case Output::ObjectId: return "object_id";
    case Output::TriangleId: return "triangle_id";
    case Output::Normal: return "normal";
  }
  return "?";
}

std::size_t JobList::viewCount() const {
  std::size_t n = 0;
  for (const Job& j : jobs) n += static_cast<std::size_t>(j.viewCount());
  return n;
}

JobList readJobs(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(ErrorCode::FileNotFound, path, "", "no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in || fs::is_directory(path, ec)) throw Error(ErrorCode::FileUnreadable, path, "", "cannot be read");
  JobList list;
  list.path = path;
  const fs::path base = fs::path(path).parent_path();
  std::map<std::string, int> idLines;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.find_first_not_of(" \t") == std::string::npos) continue;  // blank lines separate nothing
    const LineErrors at{path, line};
    json j;
    try {
      j = json::parse(text);
    } catch (const json::parse_error& e) {
      std::string what = e.what();  // "[json.exception.parse_error.101] parse error at line 1, column 5: ..."
      const std::size_t colon = what.find(": ", what.find("column"));
      at.fail(ErrorCode::JsonSyntax, "", "not a JSON object: " + (colon == std::string::npos ? what : what.substr(colon + 2)));
    }
    Job job = readJob(j, at, base);
    if (const auto [it, fresh] = idLines.emplace(job.id, line); !fresh)
      at.fail(ErrorCode::InvalidValue, "id", "'" + job.id + "' is also the id of line " + std::to_string(it->second));
    list.jobs.push_back(std::move(job));
  }
  if (in.bad()) throw Error(ErrorCode::FileUnreadable, path, "", "read error");
  if (list.jobs.empty()) throw Error(ErrorCode::InvalidValue, path, "", "no jobs (one JSON object per line)");
  return list;
}

std::string Shard::name() const { return std::to_string(index) + "-of-" + std::to_string(count); }

Shard parseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  auto bad = [&]() -> Shard {
    throw Error(ErrorCode::Usage, "", "--shard", "'" + text + "' is not I/N with 0 <= I < N");
  };
  if (slash == std::string::npos) return bad();
  Shard s;
  try {
    std::size_t used = 0;
    s.index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) return bad();
    const std::string n = text.substr(slash + 1);
    s.count = std::stoi(n, &used);
    if (used != n.size()) return bad();
  } catch (const std::exception&) {
    return bad();
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count) return bad();
  return s;
}

std::vector<ViewRef> shardViews(const JobList& jobs, const Shard& shard) {
  const std::size_t total = jobs.viewCount(), n = static_cast<std::size_t>(shard.count);
  const std::size_t i = static_cast<std::size_t>(shard.index);
  // Run i is [⌊i·total/n⌋, ⌊(i+1)·total/n⌋): lengths ⌊total/n⌋ or ⌈total/n⌉.
  const std::size_t begin = i * total / n, end = (i + 1) * total / n;
  std::vector<ViewRef> out;
  out.reserve(end - begin);
  std::size_t at = 0;
  for (std::size_t j = 0; j < jobs.jobs.size() && at < end; ++j) {
    const int count = jobs.jobs[j].viewCount();
    for (int v = 0; v < count; ++v, ++at)
      if (at >= begin && at < end) out.push_back({j, v});
  }
  return out;
}

}  // namespace phong::batch
