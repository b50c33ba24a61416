// Scene files, format version 1 (docs/scene-format.md): JSON text → phong::Scene, the scene for a bare
// mesh file (lit by src/io/bare_mesh_rig.h), and the .json-or-mesh dispatch (include/phong/scene_io.h).
//
// Nothing here falls back to a default silently: a key no reader asks for is an error (the idea of
// pbrt-v4's ReportUnused), and every error carries the JSON path of the value it is about. Parsing runs in
// two passes: the whole document is validated first (into the Scene and one ObjectSpec per object), and
// only then are mesh files loaded and primitives built, so a typo at the end of a file is reported before
// any slow I/O.
#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <unordered_set>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <nlohmann/json.hpp>

#include "phong/error.h"
#include "phong/mesh.h"
#include "phong/mesh_io.h"
#include "io/bare_mesh_rig.h"
#include "raster/sample_pattern.h"
#include "io/json_text.h"
#include "phong/names.h"
#include "phong/scene_io.h"
#include "phong/texture.h"

namespace phong {
namespace {

namespace fs = std::filesystem;

// ordered_json keeps the file's key order, so scene materials are numbered in the order they are written.
using Json = nlohmann::ordered_json;
using io::offsetBeyondDepth;
using io::childPath;
using io::indexPath;
using io::typeName;

constexpr int kFormatVersion = 1;
constexpr std::size_t kMaxDepth = 64;  // nesting levels; a scene needs 5

// ---- text helpers -------------------------------------------------------------------------------------

std::string num(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

std::string inQuotes(std::string_view s) { return "'" + std::string(s) + "'"; }

// "a, b or c"
std::string alternatives(const std::vector<std::string_view>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) s += i + 1 == names.size() ? " or " : ", ";
    s += names[i];
  }
  return s;
}

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1] ? 1 : 0)});
      diagonal = above;
    }
  }
  return row[b.size()];
}


// "LINE:COL" of a byte offset, both 1-based; columns count characters (UTF-8 lead bytes), not bytes.
std::string lineColumn(const std::string& text, std::size_t offset) {
  offset = std::min(offset, text.size());
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

// ---- JSON text → Json ---------------------------------------------------------------------------------

struct NestingTooDeep {};
struct DuplicateKey {
  std::string path;
};

// Watches the parser's events (nlohmann's parser callback): refuses nesting deeper than kMaxDepth, so a
// hostile file cannot make later recursive code overflow the stack, and refuses a key repeated in one
// object, which nlohmann would otherwise resolve silently to the last value. It tracks the JSON path of
// the value being parsed only to name the duplicate.
class ParseGuard {
 public:
  bool operator()(int /*depth*/, Json::parse_event_t event, Json& parsed) {
    using Event = Json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        if (frames_.size() >= kMaxDepth) throw NestingTooDeep{};
        frames_.push_back(Frame{event == Event::array_start, 0, {}, {}});
        break;
      case Event::key: {
        Frame& object = frames_.back();
        object.key = parsed.get<std::string>();
        if (!object.keys.insert(object.key).second) throw DuplicateKey{currentPath()};
        break;
      }
      case Event::object_end:
      case Event::array_end:
        frames_.pop_back();
        elementDone();
        break;
      case Event::value: elementDone(); break;
    }
    return true;
  }

 private:
  struct Frame {
    bool isArray;
    std::size_t index;  // of the element being parsed, in an array
    std::string key;    // being parsed, in an object
    std::unordered_set<std::string> keys;
  };

  void elementDone() {
    if (!frames_.empty() && frames_.back().isArray) ++frames_.back().index;
  }

  std::string currentPath() const {
    std::string path;
    for (const Frame& f : frames_) path = f.isArray ? indexPath(path, f.index) : childPath(path, f.key);
    return path;
  }

  std::vector<Frame> frames_;
};


// nlohmann's message without its "[json.exception.parse_error.101] parse error at line L, column C: "
// preamble (we give our own position), and with bytes that are not printable ASCII replaced, since its
// "last read" may quote garbage from a binary file.
std::string syntaxMessage(const char* what) {
  std::string s = what;
  if (s.rfind("[json.exception.", 0) == 0)
    if (const auto end = s.find("] "); end != std::string::npos) s.erase(0, end + 2);
  if (s.rfind("parse error", 0) == 0)
    if (const auto colon = s.find(": "); colon != std::string::npos) s.erase(0, colon + 2);
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7F) c = '?';
  return s;
}

Json parseJson(const std::string& text, const std::string& file) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw Error(ErrorCode::JsonSyntax, file, lineColumn(text, text.size()),
                "empty file (expected a JSON object)");
  ParseGuard guard;
  try {
    return Json::parse(text, std::ref(guard));
  } catch (const NestingTooDeep&) {
    throw Error(ErrorCode::JsonSyntax, file, lineColumn(text, offsetBeyondDepth(text, kMaxDepth)),
                "nested deeper than " + std::to_string(kMaxDepth) + " levels");
  } catch (const DuplicateKey& d) {
    throw Error(ErrorCode::InvalidValue, file, d.path, "duplicate key (each key may appear once per object)");
  } catch (const Json::parse_error& e) {
    // e.byte is 1-based and points at the character that made the text invalid.
    throw Error(ErrorCode::JsonSyntax, file, lineColumn(text, e.byte > 0 ? e.byte - 1 : 0),
                syntaxMessage(e.what()));
  } catch (const Json::out_of_range& e) {
    // A number literal beyond double's range ("number overflow parsing '1e999'"): locate the literal.
    std::string where;
    const std::string message = e.what();
    const auto open = message.find('\''), close = message.rfind('\'');
    if (open != std::string::npos && close > open)
      if (const auto at = text.find(message.substr(open + 1, close - open - 1)); at != std::string::npos)
        where = lineColumn(text, at);
    throw Error(ErrorCode::JsonSyntax, file, where, syntaxMessage(e.what()));
  } catch (const Json::exception& e) {
    throw Error(ErrorCode::JsonSyntax, file, "", syntaxMessage(e.what()));
  }
}

// An absolute, lexically normal form of `path` (as it is when the current directory is unknown).
std::string absolutePath(const std::string& path) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  return (ec ? fs::path(path) : absolute).lexically_normal().string();
}

// ---- reading values -----------------------------------------------------------------------------------

// Reads JSON values into scene types. Each read takes the value and its JSON path and throws a
// phong::Error naming the scene file and that path.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  const std::string& file() const { return file_; }

  [[noreturn]] void fail(ErrorCode code, const std::string& where, const std::string& message) const {
    throw Error(code, file_, where, message);
  }

  void expect(bool ok, const Json& j, const std::string& path, const char* expected) const {
    if (!ok) fail(ErrorCode::JsonType, path, std::string("expected ") + expected + ", got " + typeName(j));
  }

  void read(const Json& j, const std::string& path, float& out) const {
    expect(j.is_number(), j, path, "a number");
    out = static_cast<float>(j.get<double>());
    if (!std::isfinite(out)) fail(ErrorCode::InvalidValue, path, "must be a finite number, got " + j.dump());
  }

  void read(const Json& j, const std::string& path, int& out) const {
    expect(j.is_number(), j, path, "a number");
    const double d = j.get<double>();
    if (d != std::floor(d)) fail(ErrorCode::InvalidValue, path, "must be an integer, got " + j.dump());
    if (d < std::numeric_limits<int>::min() || d > std::numeric_limits<int>::max())
      fail(ErrorCode::InvalidValue, path, "integer out of range: " + j.dump());
    out = static_cast<int>(d);
  }

  void read(const Json& j, const std::string& path, bool& out) const {
    expect(j.is_boolean(), j, path, "true or false");
    out = j.get<bool>();
  }

  void read(const Json& j, const std::string& path, std::string& out) const {
    expect(j.is_string(), j, path, "a string");
    out = j.get<std::string>();
  }

  // An array of exactly n numbers, the i-th read into at(i); `what` ("an array of 3 numbers") for messages.
  template <class At>
  void readNumbers(const Json& j, const std::string& path, std::size_t n, const std::string& what, At at) const {
    expect(j.is_array(), j, path, what.c_str());
    if (j.size() != n)
      fail(ErrorCode::JsonType, path,
           "expected " + what + ", got " + std::to_string(j.size()) + (j.size() == 1 ? " element" : " elements"));
    for (std::size_t i = 0; i < n; ++i) read(j[i], indexPath(path, i), at(i));
  }

  void read(const Json& j, const std::string& path, glm::vec3& out) const {
    readNumbers(j, path, 3, "an array of 3 numbers", [&](std::size_t i) -> float& { return out[static_cast<int>(i)]; });
  }

  // 16 numbers, row by row (as matrices are written on paper), into glm's column-major matrix.
  void read(const Json& j, const std::string& path, glm::mat4& out) const {
    readNumbers(j, path, 16, "an array of 16 numbers (a 4×4 matrix, row by row)", [&](std::size_t i) -> float& {
      return out[static_cast<int>(i % 4)][static_cast<int>(i / 4)];
    });
  }

  template <class E>
  requires std::is_enum_v<E>
  void read(const Json& j, const std::string& path, E& out) const {
    std::string name;
    read(j, path, name);
    const std::optional<E> value = fromName<E>(name);
    if (!value) fail(ErrorCode::InvalidValue, path, unknownNameMessage<E>(name));
    out = *value;
  }

  template <class T>
  void read(const Json& j, const std::string& path, std::optional<T>& out) const {
    T value{};
    read(j, path, value);
    out = value;
  }

 private:
  std::string file_;
};

// One JSON object whose keys must all be among `allowed`: the check runs on construction, so a typo is
// reported even for a key that would have been read last.
class Fields {
 public:
  Fields(const Reader& reader, const Json& j, std::string path, std::vector<std::string_view> allowed)
      : reader_(reader), j_(j), path_(std::move(path)) {
    reader.expect(j.is_object(), j, path_, "an object");
    for (const auto& item : j.items()) {
      const std::string& key = item.key();
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string_view closest;
      std::size_t best = 3;  // suggest only a near miss: at most two edits
      for (std::string_view a : allowed)
        if (const std::size_t d = editDistance(key, a); d < best && d < a.size()) best = d, closest = a;
      reader.fail(ErrorCode::UnknownKey, childPath(path_, key),
                  "unknown key" + (closest.empty() ? " (expected " + alternatives(allowed) + ")"
                                                   : " (did you mean " + inQuotes(closest) + "?)"));
    }
  }

  const std::string& path() const { return path_; }
  std::string path(std::string_view key) const { return childPath(path_, key); }
  bool has(std::string_view key) const { return j_.contains(std::string(key)); }
  const Json& at(std::string_view key) const { return j_.at(std::string(key)); }

  // Reads `key` into `out` when present; returns whether it was.
  template <class T>
  bool read(std::string_view key, T& out) const {
    if (!has(key)) return false;
    reader_.read(at(key), path(key), out);
    return true;
  }

 private:
  const Reader& reader_;
  const Json& j_;
  std::string path_;
};

// ---- the scene document -------------------------------------------------------------------------------

// Moves `file`'s meshes into parts and appends its materials to `scene` as "<label>:<name>"; a part whose
// mesh names no file material gets `fallbackMaterial`.
std::vector<MeshPart> adoptMeshFile(MeshFile file, const std::string& label, Scene& scene,
                                    int fallbackMaterial) {
  const int base = static_cast<int>(scene.materials.size());
  // Everything loading dropped or repaired, as one line per file (a scan with a thousand bad faces is one
  // problem, not a thousand).
  std::vector<std::string> notes;
  const MeshFileStats& st = file.stats;
  if (st.degenerateDropped > 0)
    notes.push_back(std::to_string(st.degenerateDropped) +
                    " degenerate triangles dropped (repeated index, zero area or non-finite coordinates)");
  if (st.nonTriangleSkipped > 0)
    notes.push_back(std::to_string(st.nonTriangleSkipped) + " point and line primitives skipped");
  if (st.normalsRepaired > 0)
    notes.push_back(std::to_string(st.normalsRepaired) + " zero, non-finite or missing normals regenerated");
  if (st.uvsMissing > 0)
    notes.push_back(std::to_string(st.uvsMissing) + " face corners without texture coordinates (given (0, 0))");
  if (st.duplicateTriangles > 0)
    notes.push_back(std::to_string(st.duplicateTriangles) + " duplicate triangles (kept)");
  if (!notes.empty()) {
    std::string line = label + ": ";
    for (std::size_t i = 0; i < notes.size(); ++i) line += (i ? "; " : "") + notes[i];
    scene.warnings.push_back(std::move(line));
  }
  for (std::size_t i = 0; i < file.materials.size(); ++i) {
    Material m = std::move(file.materials[i]);
    m.name = label + ":" + (m.name.empty() ? "material" + std::to_string(i) : m.name);
    scene.materials.push_back(std::move(m));
  }
  std::vector<MeshPart> parts;
  for (Mesh& mesh : file.meshes) {
    const bool hasOwn =
        mesh.materialIndex >= 0 && mesh.materialIndex < static_cast<int>(file.materials.size());
    const int material = hasOwn ? base + mesh.materialIndex : fallbackMaterial;
    parts.push_back(MeshPart{std::make_shared<const Mesh>(std::move(mesh)), material});
  }
  return parts;
}

// Decodes the materials' maps, each image file once per scene however many materials use it.
class TextureLoader {
 public:
  explicit TextureLoader(std::string sceneFile) : sceneFile_(std::move(sceneFile)) {}

  // The maps of a material the scene file defines: paths relative to the scene file; an error names the
  // map's key (materials.NAME.diffuseMap) and the file.
  void loadSceneMaterial(Material& m, const std::string& where) {
    const std::string folder = fs::path(sceneFile_).parent_path().string();
    for (const auto& [name, slot] : maps(m)) {
      TextureMap* map = slot;  // named again: clang 14 cannot capture a structured binding
      const std::string_view key = name;
      if (!map->present() || map->texture) continue;
      const fs::path p(map->path);
      const std::string resolved = (p.is_absolute() ? p : fs::path(folder) / p).lexically_normal().string();
      map->texture = load(resolved, nullptr, [&](const Error& e) {
        throw Error(e.code(), sceneFile_, childPath(where, key), mapProblem(e, resolved));
      });
    }
  }

  // The maps of a mesh file's material (paths resolved by the reader, or embedded images): an error names
  // the object's mesh key, the material and the image.
  void loadFileMaterial(Material& m, const std::string& file, const std::string& where) {
    for (const auto& [name, slot] : maps(m)) {
      TextureMap* map = slot;  // named again: clang 14 cannot capture a structured binding
      const std::string_view key = name;
      if (!map->present() || map->texture) continue;
      map->texture = load(map->path, map->embedded.get(), [&](const Error& e) {
        throw Error(e.code(), file, where, "material \"" + m.name + "\": " + std::string(key) + ": " + mapProblem(e, map->path));
      });
    }
  }

 private:
  static std::array<std::pair<std::string_view, TextureMap*>, 4> maps(Material& m) {
    return {{{"diffuseMap", &m.diffuseMap}, {"ambientMap", &m.ambientMap}, {"specularMap", &m.specularMap},
             {"emissionMap", &m.emissionMap}}};
  }

  static std::string mapProblem(const Error& e, const std::string& path) {
    return e.code() == ErrorCode::FileNotFound ? "image file not found: " + path : path + ": " + e.message();
  }

  template <class OnError>
  std::shared_ptr<const Texture> load(const std::string& key, const std::vector<std::uint8_t>* embedded,
                                      OnError&& onError) {
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    try {
      std::shared_ptr<const Texture> t = embedded ? decodeTexture(*embedded, key) : loadTexture(key);
      return cache_.emplace(key, std::move(t)).first->second;
    } catch (const Error& e) {
      onError(e);
      throw;
    }
  }

  std::string sceneFile_;
  std::map<std::string, std::shared_ptr<const Texture>> cache_;
};

// An object as validated in the first pass: everything but its mesh parts.
struct ObjectSpec {
  std::string where;         // "objects[3]"
  Object object;             // name, transform and overrides
  std::string meshPath;      // as written in the file; empty for a primitive
  std::string primitiveKey;  // equal for equal primitives, which then share one mesh
  std::function<Mesh(bool withUvs)> makePrimitive;  // sphere and torus need seams for texture coordinates
  std::optional<int> material;  // the object's "material", an index into Scene::materials
};

class SceneParser : public Reader {
 public:
  SceneParser(const std::string& file, const SceneLimits& limits) : Reader(file), limits_(limits) {}

  Scene parse(const Json& root) {
    Scene scene;
    scene.sourcePath = file();
    scene.materials = {defaultMaterial()};
    expect(root.is_object(), root, "", "a JSON object at the top level");
    Fields top(*this, root, "",
               {"version", "image", "camera", "render", "globalAmbient", "lights", "materials", "objects"});

    int version = kFormatVersion;
    if (top.read("version", version) && version != kFormatVersion)
      fail(ErrorCode::InvalidValue, top.path("version"),
           "unsupported version " + std::to_string(version) + " (this program reads version 1)");
    if (top.has("image")) readImage(top.at("image"), scene.image);
    if (top.has("camera")) readCamera(top.at("camera"), scene.camera);
    if (top.has("render")) readRender(top.at("render"), scene.render);
    top.read("globalAmbient", scene.globalAmbient);
    if (top.has("lights")) readLights(top.at("lights"), scene.lights);
    // Materials before objects, whatever their order in the file, so objects can name them.
    if (top.has("materials")) readMaterials(top.at("materials"), scene.materials);
    std::vector<ObjectSpec> specs;
    if (top.has("objects")) specs = readObjects(top.at("objects"));

    TextureLoader textures(file());
    for (std::size_t i = 1; i < scene.materials.size(); ++i)  // 0: the default material, which has no maps
      textures.loadSceneMaterial(scene.materials[i], childPath("materials", scene.materials[i].name));
    buildObjects(specs, scene, textures);
    return scene;
  }

 private:
  SceneLimits limits_;

  void readImage(const Json& j, ImageSettings& image) const {
    Fields f(*this, j, "image", {"width", "height", "background"});
    for (auto [key, side] : {std::pair{"width", &image.width}, std::pair{"height", &image.height}})
      if (f.read(key, *side) && (*side < 1 || *side > limits_.maxImageSide))
        fail(ErrorCode::InvalidValue, f.path(key),
             std::string(key) + " must be 1 to " + std::to_string(limits_.maxImageSide) + " pixels, got " +
                 std::to_string(*side) +
                 (*side > limits_.maxImageSide && limits_.maxImageSide < kMaxImageSideCeiling
                      ? " (the limit is raised with --max-image-side, up to " + std::to_string(kMaxImageSideCeiling) + ")"
                      : ""));
    f.read("background", image.background);
  }

  void readCamera(const Json& j, CameraSettings& c) const {
    // fovy and height may both be given: the projection may be switched later (the CLI can override it).
    Fields f(*this, j, "camera",
             {"position", "target", "up", "projection", "fovy", "height", "near", "far", "intrinsics",
              "worldFromCamera", "convention"});
    c.specified = true;
    f.read("position", c.position);
    f.read("target", c.target);
    f.read("up", c.up);
    f.read("projection", c.projection);
    if (f.read("fovy", c.fovy) && !(c.fovy > 0 && c.fovy < 180))
      fail(ErrorCode::InvalidValue, f.path("fovy"),
           "must be between 0 and 180 degrees (exclusive), got " + num(c.fovy));
    if (f.read("height", c.height) && !(c.height > 0))
      fail(ErrorCode::InvalidValue, f.path("height"), "must be positive, got " + num(c.height));
    if (f.read("near", c.near) && !(c.near > 0))
      fail(ErrorCode::InvalidValue, f.path("near"), "must be positive, got " + num(c.near));
    f.read("far", c.far);
    if (!(c.near < c.far))
      fail(ErrorCode::InvalidValue, f.path(f.has("near") ? "near" : "far"),
           "near (" + num(c.near) + ") must be less than far (" + num(c.far) + ")");
    f.read("convention", c.convention);
    if (f.has("intrinsics")) c.intrinsics = readIntrinsics(f, c);
    if (f.has("worldFromCamera")) {
      c.worldFromCamera = readPose(f);
      return;  // the pose replaces position, target and up
    }
    if (f.has("convention"))
      fail(ErrorCode::InvalidValue, f.path("convention"),
           "names the axes of worldFromCamera, which the camera does not have");

    // A camera defaulted in part may still be degenerate, so blame the key the user wrote.
    const glm::vec3 view = c.target - c.position;
    if (!(glm::length(view) > 0))
      fail(ErrorCode::InvalidValue, f.path(f.has("target") ? "target" : "position"),
           "the camera's position and target coincide");
    const std::string upPath = f.path(f.has("up") ? "up" : f.has("target") ? "target" : "position");
    if (!(glm::length(c.up) > 0)) fail(ErrorCode::InvalidValue, upPath, "the up vector is zero");
    if (!(glm::length(glm::cross(glm::normalize(view), glm::normalize(c.up))) > 1e-6f))
      fail(ErrorCode::InvalidValue, upPath, "the up vector is parallel to the view direction");
  }

  // camera.intrinsics {fx, fy, cx, cy}: K in pixels; a perspective projection, so the keys of the others
  // would be ignored, which the format never does silently.
  CameraIntrinsics readIntrinsics(const Fields& camera, const CameraSettings& c) const {
    for (std::string_view key : {"fovy", "height"})
      if (camera.has(key))
        fail(ErrorCode::InvalidValue, camera.path(key), "not used with intrinsics (K gives the field of view)");
    if (c.projection != Projection::Perspective)
      fail(ErrorCode::InvalidValue, camera.path("projection"), "intrinsics are a perspective camera's");
    Fields f(*this, camera.at("intrinsics"), camera.path("intrinsics"), {"fx", "fy", "cx", "cy"});
    CameraIntrinsics K;
    for (auto [key, value] : {std::pair{"fx", &K.fx}, std::pair{"fy", &K.fy}, std::pair{"cx", &K.cx},
                              std::pair{"cy", &K.cy}}) {
      if (!f.read(key, *value)) fail(ErrorCode::InvalidValue, f.path(key), "missing (intrinsics need fx, fy, cx and cy)");
    }
    for (auto [key, value] : {std::pair{"fx", K.fx}, std::pair{"fy", K.fy}})
      if (!(value > 0)) fail(ErrorCode::InvalidValue, f.path(key), "must be positive, got " + num(value));
    return K;
  }

  // camera.worldFromCamera: a rigid transform (rotation and translation), row by row.
  glm::mat4 readPose(const Fields& camera) const {
    for (std::string_view key : {"position", "target", "up"})
      if (camera.has(key))
        fail(ErrorCode::InvalidValue, camera.path(key), "not used with worldFromCamera (the pose gives it)");
    glm::mat4 T;
    read(camera.at("worldFromCamera"), camera.path("worldFromCamera"), T);
    const std::string path = camera.path("worldFromCamera");
    if (T[0][3] != 0 || T[1][3] != 0 || T[2][3] != 0 || T[3][3] != 1)
      fail(ErrorCode::InvalidValue, path, "the last row must be 0, 0, 0, 1");
    // Rigid: the columns of the 3×3 part orthonormal and right-handed, to float precision.
    const glm::mat3 R(T);
    const glm::mat3 RtR = glm::transpose(R) * R;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (std::abs(RtR[a][b] - (a == b ? 1.0f : 0.0f)) > 1e-4f)
          fail(ErrorCode::InvalidValue, path, "the 3×3 part must be a rotation (orthonormal columns)");
    if (glm::determinant(R) < 0)
      fail(ErrorCode::InvalidValue, path, "the 3×3 part must be a rotation, not a reflection (determinant −1)");
    return T;
  }

  void readRender(const Json& j, RenderSettings& r) const {
    Fields f(*this, j, "render",
             {"shading", "lighting", "interpolation", "viewer", "cull", "normals", "twoSided", "normalize", "colorSpace",
              "samples"});
    f.read("shading", r.shading);
    f.read("lighting", r.lighting);
    f.read("interpolation", r.interpolation);
    f.read("viewer", r.viewer);
    f.read("cull", r.cull);
    f.read("normals", r.normals);
    f.read("twoSided", r.twoSided);
    f.read("normalize", r.normalize);
    f.read("colorSpace", r.colorSpace);
    if (f.read("samples", r.samples) && !raster::validSampleCount(r.samples))
      fail(ErrorCode::InvalidValue, f.path("samples"),
           "must be 1, 2, 4, 8 or 16 samples per pixel, got " + std::to_string(r.samples));
  }

  void readLights(const Json& j, std::vector<Light>& lights) const {
    expect(j.is_array(), j, "lights", "an array");
    for (std::size_t i = 0; i < j.size(); ++i) lights.push_back(readLight(j[i], indexPath("lights", i)));
  }

  Light readLight(const Json& j, const std::string& path) const {
    expect(j.is_object(), j, path, "an object");
    Light l;
    if (j.contains("type")) read(j.at("type"), childPath(path, "type"), l.type);

    // Only the keys that mean something for this type: a "direction" on a spot light (which wants
    // "spotDirection") would otherwise be ignored without a word.
    const bool positional = l.type != LightType::Directional;
    std::vector<std::string_view> keys = {"type", "ambient", "diffuse", "specular"};
    if (positional)
      keys.insert(keys.end(),
                  {"position", "constantAttenuation", "linearAttenuation", "quadraticAttenuation"});
    if (l.type == LightType::Directional) keys.push_back("direction");
    if (l.type == LightType::Spot) keys.insert(keys.end(), {"spotDirection", "spotCutoff", "spotExponent"});
    for (std::string_view other : {"position", "direction", "spotDirection", "spotCutoff", "spotExponent",
                                   "constantAttenuation", "linearAttenuation", "quadraticAttenuation"})
      if (j.contains(std::string(other)) && std::find(keys.begin(), keys.end(), other) == keys.end())
        fail(ErrorCode::UnknownKey, childPath(path, other),
             "does not apply to a " + std::string(nameOf(l.type)) + " light");
    Fields f(*this, j, path, keys);

    f.read("ambient", l.ambient);
    f.read("diffuse", l.diffuse);
    f.read("specular", l.specular);
    f.read("position", l.position);
    if (f.read("direction", l.direction) && !(glm::length(l.direction) > 0))
      fail(ErrorCode::InvalidValue, f.path("direction"), "must not be the zero vector");
    if (f.read("spotDirection", l.spotDirection) && !(glm::length(l.spotDirection) > 0))
      fail(ErrorCode::InvalidValue, f.path("spotDirection"), "must not be the zero vector");
    if (f.read("spotCutoff", l.spotCutoff) &&
        !((l.spotCutoff >= 0 && l.spotCutoff <= 90) || l.spotCutoff == 180))
      fail(ErrorCode::InvalidValue, f.path("spotCutoff"),
           "must be between 0 and 90 degrees, or 180 (no cone), got " + num(l.spotCutoff));
    if (f.read("spotExponent", l.spotExponent) && !(l.spotExponent >= 0 && l.spotExponent <= 128))
      fail(ErrorCode::InvalidValue, f.path("spotExponent"),
           "must be between 0 and 128, got " + num(l.spotExponent));
    for (auto [key, k] : {std::pair{"constantAttenuation", &l.constantAttenuation},
                          std::pair{"linearAttenuation", &l.linearAttenuation},
                          std::pair{"quadraticAttenuation", &l.quadraticAttenuation}})
      if (f.read(key, *k) && *k < 0)
        fail(ErrorCode::InvalidValue, f.path(key), "must not be negative, got " + num(*k));
    if (positional && l.constantAttenuation == 0 && l.linearAttenuation == 0 && l.quadraticAttenuation == 0)
      fail(ErrorCode::InvalidValue, f.path("constantAttenuation"),
           "constant, linear and quadratic attenuation are all zero (the light would be infinitely bright)");
    return l;
  }

  void readMaterials(const Json& j, std::vector<Material>& materials) {
    expect(j.is_object(), j, "materials", "an object (material names as keys)");
    for (const auto& item : j.items()) {
      Material m;
      m.name = item.key();
      std::vector<std::string_view> keys = {"ambient",    "diffuse",     "specular",    "emission",
                                            "shininess",  "diffuseMap",  "ambientMap",  "specularMap",
                                            "emissionMap", "textureWrap", "textureFilter"};
      for (const LightingModelParameter& p : lightingModelParameters()) keys.push_back(p.name);
      Fields f(*this, item.value(), childPath("materials", m.name), std::move(keys));
      f.read("ambient", m.ambient);
      f.read("diffuse", m.diffuse);
      f.read("specular", m.specular);
      f.read("emission", m.emission);
      if (f.read("shininess", m.shininess) && m.shininess < 0)
        fail(ErrorCode::InvalidValue, f.path("shininess"), "must not be negative, got " + num(m.shininess));
      readMap(f, "diffuseMap", m.diffuseMap);
      readMap(f, "ambientMap", m.ambientMap);
      readMap(f, "specularMap", m.specularMap);
      readMap(f, "emissionMap", m.emissionMap);
      f.read("textureWrap", m.textureWrap);
      f.read("textureFilter", m.textureFilter);
      // The lighting models' parameters (phong/lighting_models.h), each checked against its range.
      for (const LightingModelParameter& p : lightingModelParameters()) {
        float value = 0.0f;
        if (!f.read(p.name, value)) continue;
        if (const std::string problem = lightingModelParameterProblem(p, value); !problem.empty())
          fail(ErrorCode::InvalidValue, f.path(p.name), problem);
        m.parameters.emplace(std::string(p.name), value);
      }
      materialIndex_[m.name] = static_cast<int>(materials.size());
      materials.push_back(std::move(m));
    }
  }

  // A map's image is a path relative to the scene file; it is decoded once the objects have brought their
  // files' materials too (TextureLoader), so that every image file is decoded once.
  void readMap(const Fields& f, std::string_view key, TextureMap& map) const {
    if (f.read(key, map.path) && map.path.empty())
      fail(ErrorCode::InvalidValue, f.path(key), "must name an image file, got \"\"");
  }

  std::vector<ObjectSpec> readObjects(const Json& j) {
    expect(j.is_array(), j, "objects", "an array");
    std::vector<ObjectSpec> specs;
    for (std::size_t i = 0; i < j.size(); ++i) specs.push_back(readObject(j[i], indexPath("objects", i)));
    return specs;
  }

  ObjectSpec readObject(const Json& j, const std::string& path) {
    Fields f(*this, j, path,
             {"mesh", "material", "backMaterial", "transform", "shading", "lighting", "normals"});
    ObjectSpec spec;
    spec.where = path;
    if (!f.has("mesh"))
      fail(ErrorCode::InvalidValue, path, "an object needs a \"mesh\" (a file path or a primitive)");
    const Json& mesh = f.at("mesh");
    spec.object.source.value = mesh.dump();
    if (mesh.is_string()) {
      spec.meshPath = mesh.get<std::string>();
      if (spec.meshPath.empty()) fail(ErrorCode::InvalidValue, f.path("mesh"), "the mesh path is empty");
      spec.object.name = spec.meshPath;
    } else if (mesh.is_object()) {
      readPrimitive(mesh, f.path("mesh"), spec);
    } else {
      expect(false, mesh, f.path("mesh"), "a mesh file path or a primitive object");
    }

    std::string material;
    if (f.read("material", material)) {
      const auto it = materialIndex_.find(material);
      if (it == materialIndex_.end())
        fail(ErrorCode::UnknownMaterial, f.path("material"), unknownMaterial(material));
      spec.material = it->second;
    }
    if (f.read("backMaterial", material)) {
      const auto it = materialIndex_.find(material);
      if (it == materialIndex_.end())
        fail(ErrorCode::UnknownMaterial, f.path("backMaterial"), unknownMaterial(material));
      spec.object.backMaterial = it->second;
    }
    if (f.has("transform")) spec.object.transform = readTransform(f.at("transform"), f.path("transform"));
    f.read("shading", spec.object.shading);
    f.read("lighting", spec.object.lighting);
    f.read("normals", spec.object.normals);
    return spec;
  }

  std::string unknownMaterial(const std::string& name) const {
    if (materialIndex_.empty())
      return "unknown material " + inQuotes(name) + " (the scene defines no materials)";
    std::vector<std::string_view> names;
    for (const auto& entry : materialIndex_) names.push_back(entry.first);
    return "unknown material " + inQuotes(name) + " (the scene defines " + alternatives(names) + ")";
  }

  Transform readTransform(const Json& j, const std::string& path) const {
    Fields f(*this, j, path, {"scale", "rotate", "translate", "matrix"});
    Transform t;
    if (f.has("matrix")) {
      for (std::string_view key : {"scale", "rotate", "translate"})
        if (f.has(key)) fail(ErrorCode::InvalidValue, f.path(key), "not used with matrix (the matrix gives it)");
      glm::mat4 m;
      f.read("matrix", m);
      if (!(std::abs(glm::determinant(m)) > 0))
        fail(ErrorCode::InvalidValue, f.path("matrix"), "must be invertible (it would flatten the object)");
      t.matrix = m;
      return t;
    }
    if (f.has("scale")) {
      const Json& s = f.at("scale");
      if (s.is_number()) {
        float uniform = 1;
        read(s, f.path("scale"), uniform);
        t.scale = glm::vec3(uniform);
      } else {
        expect(s.is_array(), s, f.path("scale"), "a number or an array of 3 numbers");
        read(s, f.path("scale"), t.scale);
      }
      if (t.scale.x == 0 || t.scale.y == 0 || t.scale.z == 0)
        fail(ErrorCode::InvalidValue, f.path("scale"), "must not be zero (it would flatten the object)");
    }
    f.read("rotate", t.rotateDegrees);
    f.read("translate", t.translate);
    return t;
  }

  void readPrimitive(const Json& j, const std::string& path, ObjectSpec& spec) {
    if (!j.contains("primitive"))
      fail(ErrorCode::InvalidValue, path,
           "a primitive needs a \"primitive\" key (sphere, cube, plane or torus)");
    PrimitiveKind kind{};
    read(j.at("primitive"), childPath(path, "primitive"), kind);
    spec.object.name = std::string(nameOf(kind));

    double quads = 6;
    std::ostringstream key;
    key.precision(9);
    key << spec.object.name;
    switch (kind) {
      case PrimitiveKind::Sphere: {
        Fields f(*this, j, path, {"primitive", "radius", "segments", "rings"});
        float radius = 1;
        int segments = 32, rings = 16;
        readSize(f, "radius", radius);
        readCount(f, "segments", segments, 3);
        readCount(f, "rings", rings, 2);
        quads = double(segments) * rings;
        key << ' ' << radius << ' ' << segments << ' ' << rings;
        spec.makePrimitive = [=](bool uvs) { return makeSphere(radius, segments, rings, uvs); };
        break;
      }
      case PrimitiveKind::Cube: {
        Fields f(*this, j, path, {"primitive", "size"});
        float size = 1;
        readSize(f, "size", size);
        key << ' ' << size;
        spec.makePrimitive = [=](bool) { return makeCube(size); };
        break;
      }
      case PrimitiveKind::Plane: {
        Fields f(*this, j, path, {"primitive", "size", "subdivisions"});
        float size = 2;
        int subdivisions = 1;
        readSize(f, "size", size);
        readCount(f, "subdivisions", subdivisions, 1);
        quads = double(subdivisions) * subdivisions;
        key << ' ' << size << ' ' << subdivisions;
        spec.makePrimitive = [=](bool) { return makePlane(size, subdivisions); };
        break;
      }
      case PrimitiveKind::Torus: {
        Fields f(*this, j, path, {"primitive", "R", "r", "segments", "rings"});
        float R = 1, r = 0.25f;
        int segments = 48, rings = 24;
        readSize(f, "R", R);
        readSize(f, "r", r);
        readCount(f, "segments", segments, 3);
        readCount(f, "rings", rings, 3);
        quads = double(segments) * rings;
        key << ' ' << R << ' ' << r << ' ' << segments << ' ' << rings;
        spec.makePrimitive = [=](bool uvs) { return makeTorus(R, r, segments, rings, uvs); };
        break;
      }
    }
    // (SceneLimits::maxPrimitiveQuads: a hostile line must not exhaust memory.)
    if (quads > limits_.maxPrimitiveQuads)
      fail(ErrorCode::InvalidValue, path,
           "too finely divided: " + num(quads) + " quads, at most " + num(limits_.maxPrimitiveQuads) +
               " are allowed");
    spec.primitiveKey = key.str();
    if (primitiveKeys_.insert(spec.primitiveKey).second && (primitiveQuads_ += quads) > 2 * limits_.maxPrimitiveQuads)
      fail(ErrorCode::InvalidValue, path,
           "the scene's primitives together exceed " + num(2 * limits_.maxPrimitiveQuads) + " quads");
  }

  void readSize(const Fields& f, std::string_view key, float& size) const {
    if (f.read(key, size) && !(size > 0))
      fail(ErrorCode::InvalidValue, f.path(key), "must be positive, got " + num(size));
  }

  void readCount(const Fields& f, std::string_view key, int& count, int min) const {
    if (f.read(key, count) && count < min)
      fail(ErrorCode::InvalidValue, f.path(key),
           "must be at least " + std::to_string(min) + ", got " + std::to_string(count));
  }

  // ---- second pass: meshes ----

  void buildObjects(std::vector<ObjectSpec>& specs, Scene& scene, TextureLoader& textures) {
    std::map<std::string, std::vector<MeshPart>> files;  // by resolved path: each file loads once
    std::map<std::string, std::shared_ptr<const Mesh>> primitives;
    for (ObjectSpec& spec : specs) {
      Object object = std::move(spec.object);
      object.where = spec.where;
      if (spec.meshPath.empty()) {
        // With maps, the primitive with its texture coordinates (and the seams they need); without, as ever.
        const auto textured = [&](std::optional<int> m) { return m && scene.materials[*m].textured(); };
        const bool uvs = textured(spec.material) || textured(object.backMaterial);
        std::shared_ptr<const Mesh>& mesh = primitives[spec.primitiveKey + (uvs ? " uv" : "")];
        if (!mesh) mesh = std::make_shared<const Mesh>(spec.makePrimitive(uvs));
        object.parts = {MeshPart{mesh, 0}};
      } else {
        const std::string resolved = resolveMeshPath(spec.meshPath);
        auto it = files.find(resolved);
        if (it == files.end()) {
          const std::size_t firstFileMaterial = scene.materials.size();
          std::vector<MeshPart> parts = adoptMeshFile(loadMesh(resolved, spec), spec.meshPath, scene, 0);
          for (std::size_t m = firstFileMaterial; m < scene.materials.size(); ++m)
            textures.loadFileMaterial(scene.materials[m], file(), childPath(spec.where, "mesh"));
          it = files.emplace(resolved, std::move(parts)).first;
        }
        object.parts = it->second;
        object.source.file = absolutePath(resolved);
      }
      if (spec.material)
        for (MeshPart& part : object.parts) part.material = *spec.material;
      scene.objects.push_back(std::move(object));
    }
  }

  std::string resolveMeshPath(const std::string& meshPath) const {
    const fs::path p(meshPath);
    if (p.is_absolute()) return p.lexically_normal().string();
    return (fs::path(file()).parent_path() / p).lexically_normal().string();
  }

  // The mesh file's own errors name it; a path that names no file (missing, or a directory) is the
  // scene's fault, so those name the scene file and the key.
  MeshFile loadMesh(const std::string& resolved, const ObjectSpec& spec) const {
    const std::string where = childPath(spec.where, "mesh");
    std::error_code ec;
    if (fs::is_directory(resolved, ec))
      fail(ErrorCode::FileUnreadable, where,
           Json(spec.meshPath).dump(-1, ' ', false, Json::error_handler_t::replace) +
               " is a directory, not a mesh file");
    try {
      return loadMeshFile(resolved);
    } catch (const Error& e) {
      if (e.code() != ErrorCode::FileNotFound) throw;
      fail(ErrorCode::FileNotFound, where, "mesh file not found: " + resolved);
    }
  }

 private:
  std::map<std::string, int> materialIndex_;  // scene materials by name
  std::set<std::string> primitiveKeys_;
  double primitiveQuads_ = 0;
};

}  // namespace

Scene parseScene(const std::string& jsonText, const std::string& path, const SceneLimits& limits) {
  const Json root = parseJson(jsonText, path);
  return SceneParser(path, limits).parse(root);
}

Scene loadSceneFile(const std::string& path, const SceneLimits& limits) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found)
    throw Error(ErrorCode::FileNotFound, path, "", "no such file");
  if (ec) throw Error(ErrorCode::FileUnreadable, path, "", "cannot read: " + ec.message());
  if (fs::is_directory(status))
    throw Error(ErrorCode::FileUnreadable, path, "", "is a directory, not a scene file");

  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw Error(ErrorCode::FileUnreadable, path, "", std::string("cannot open: ") + std::strerror(errno));
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw Error(ErrorCode::FileUnreadable, path, "", "read error");
  return parseScene(text, path, limits);
}

Scene sceneForMeshFile(const std::string& path) {
  MeshFile file = loadMeshFile(path);
  Scene scene;
  scene.sourcePath = path;
  scene.materials = {defaultMaterial()};

  int fallback = 0;
  const bool needsFallback = std::any_of(file.meshes.begin(), file.meshes.end(), [&](const Mesh& m) {
    return m.materialIndex < 0 || m.materialIndex >= static_cast<int>(file.materials.size());
  });
  if (needsFallback) {
    fallback = static_cast<int>(scene.materials.size());
    scene.materials.push_back(io::greyPlastic());
  }

  Object object;
  object.name = path;
  object.source.value = Json(path).dump(-1, ' ', false, Json::error_handler_t::replace);
  object.source.file = absolutePath(path);
  object.parts = adoptMeshFile(std::move(file), path, scene, fallback);
  TextureLoader textures(path);
  for (Material& m : scene.materials) textures.loadFileMaterial(m, path, "");
  scene.lights = io::threePointRig(object.parts);
  scene.objects.push_back(std::move(object));
  return scene;
}

Scene loadSceneOrMesh(const std::string& path, const SceneLimits& limits) {
  std::string extension = fs::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension == ".json" ? loadSceneFile(path, limits) : sceneForMeshFile(path);
}

}  // namespace phong
