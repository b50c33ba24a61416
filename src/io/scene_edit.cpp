// Scene edits by key path (include/phong/scene_edit.h): one value of a scene file's JSON set from text,
// the result validated by the scene parser.
//
// The edit works on the JSON document, not on phong::Scene, so that every rule of the format (types,
// ranges, unknown keys, which keys a light type takes) is checked in one place, the parser, and an edited
// scene can never hold a value a written one could not. The document is read as ordered_json so that the
// key order, and with it the numbering of the scene's materials, is kept.
#include "io/json_text.h"
#include "phong/scene_edit.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string_view>
#include <unordered_set>
#include <utility>

#include <nlohmann/json.hpp>

#include "phong/error.h"
#include "phong/scene_io.h"

namespace phong {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using io::offsetBeyondDepth;
using io::childPath;
using io::indexPath;
using io::isIdentifierChar;
using io::typeName;

// The scene parser's limit; deeper text is refused before it is built (dump() and the parser recurse).
constexpr std::size_t kMaxDepth = 64;

// ---- key paths ----------------------------------------------------------------------------------------

struct Step {
  bool isIndex = false;
  std::string key;        // an object step
  std::size_t index = 0;  // an array step
};

// Paths are spelt as the parser spells them (json_text.h), so that an edit's message names a value exactly
// as a parse error about the same value would.
std::string stepPath(const std::string& path, const Step& s) {
  return s.isIndex ? indexPath(path, s.index) : childPath(path, s.key);
}

// `camera.fovy`, `lights[0].diffuse`, `materials["my gold"].shininess`. A malformed key is a usage error:
// it is the command line (or script) that is wrong, not the scene.
std::vector<Step> parseKeyPath(const std::string& key) {
  auto bad = [&](const std::string& why) -> Error {
    return Error(ErrorCode::Usage, "", "",
                 "bad key '" + key + "': " + why + " (expected a path such as camera.fovy or lights[0].diffuse)");
  };
  std::vector<Step> steps;
  std::size_t i = 0;
  const std::size_t n = key.size();
  if (n == 0) throw bad("empty");
  while (i < n) {
    if (key[i] == '[') {
      ++i;
      Step s;
      if (i < n && key[i] == '"') {
        ++i;
        while (i < n && key[i] != '"') {
          if (key[i] == '\\' && i + 1 < n) ++i;
          s.key += key[i++];
        }
        if (i >= n) throw bad("unterminated \"");
        ++i;
        if (s.key.empty()) throw bad("empty [\"\"]");
      } else {
        const std::size_t start = i;
        while (i < n && std::isdigit(static_cast<unsigned char>(key[i]))) ++i;
        if (i == start) throw bad("expected an index or a quoted key after '['");
        if (i - start > 9) throw bad("index too large");
        s.isIndex = true;
        s.index = std::stoul(key.substr(start, i - start));
      }
      if (i >= n || key[i] != ']') throw bad("expected ']'");
      ++i;
      steps.push_back(std::move(s));
    } else {
      if (!steps.empty()) {
        if (key[i] != '.') throw bad("expected '.' or '[' after " + key.substr(0, i));
        ++i;
      }
      const std::size_t start = i;
      while (i < n && isIdentifierChar(key[i])) ++i;
      if (i == start) throw bad(i < n ? std::string("unexpected '") + key[i] + "'" : "ends with '.'");
      steps.push_back(Step{false, key.substr(start, i - start), 0});
    }
  }
  return steps;
}

// The render keys an object may override, whose shorthands (like the command-line options) set them for
// every object: the JSON form of setForEveryObject, whose overloads are these keys.
bool overridesObjects(const std::string& shorthand) {
  return shorthand == "shading" || shorthand == "lighting" || shorthand == "normals";
}

template <class E>
void setForEveryObject(Scene& scene, E RenderSettings::*setting, std::optional<E> Object::*own, E value) {
  scene.render.*setting = value;
  for (Object& object : scene.objects) (object.*own).reset();
}

// ---- JSON text ------------------------------------------------------------------------------------------

struct Refused {};

// Refuses what the scene parser refuses but nlohmann would accept or build recursively: nesting deeper
// than kMaxDepth and a key repeated in one object. The editor only needs to know that the text is bad;
// parseScene then says how, with its line and column or its path.
class ParseGuard {
 public:
  bool operator()(int /*depth*/, Json::parse_event_t event, Json& parsed) {
    using Event = Json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        if (keys_.size() >= kMaxDepth) throw Refused{};
        keys_.emplace_back();
        break;
      case Event::key:
        if (!keys_.back().insert(parsed.get<std::string>()).second) throw Refused{};
        break;
      case Event::object_end:
      case Event::array_end: keys_.pop_back(); break;
      case Event::value: break;
    }
    return true;
  }

 private:
  std::vector<std::unordered_set<std::string>> keys_;  // per open object (unused for arrays)
};

Json parseDocument(const std::string& text, const std::string& file) {
  try {
    ParseGuard guard;
    Json root = Json::parse(text, std::ref(guard));
    if (root.is_object()) return root;
  } catch (const Refused&) {
  } catch (const Json::exception&) {
  }
  // Not a scene document: the parser reports why, as it would for the unedited file.
  parseScene(text, file);
  throw Error(ErrorCode::JsonSyntax, file, "", "not a scene file");  // not reached: parseScene threw
}


// JSON when the text is JSON, else the text as a string: `64`, `true`, `[1,0,0]`, `"x"` are JSON; `flat`
// and `blinn-phong` are not, so `shading=flat` needs no quotes.
Json parseValue(const std::string& text, const std::string& file, const std::string& where) {
  if (offsetBeyondDepth(text, kMaxDepth) < text.size())
    throw Error(ErrorCode::JsonSyntax, file, where, "the value is nested deeper than 64 levels");
  Json value = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) value = text;
  return value;
}


std::string definedMaterials(const Json& materials) {
  if (!materials.is_object() || materials.empty()) return "the scene defines no materials";
  std::string s = "the scene defines ";
  bool first = true;
  for (const auto& item : materials.items()) {
    s += (first ? "'" : ", '") + item.key() + "'";
    first = false;
  }
  return s;
}

// Sets the value at `steps` in `root`, creating missing objects on the way (but not materials, and never
// array elements).
void setAt(Json& root, const std::vector<Step>& steps, Json value, const std::string& file) {
  Json* node = &root;
  std::string at;  // the path of *node
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const Step& step = steps[i];
    const bool last = i + 1 == steps.size();
    const std::string next = stepPath(at, step);
    if (step.isIndex) {
      if (!node->is_array())
        throw Error(ErrorCode::UnknownKey, file, next,
                    "no such element: " + (at.empty() ? std::string("the scene") : at) + " is " +
                        typeName(*node) + ", not an array");
      if (step.index >= node->size())
        throw Error(ErrorCode::UnknownKey, file, next,
                    "index out of range: " + at + " has " + std::to_string(node->size()) +
                        (node->size() == 1 ? " element" : " elements"));
      node = &(*node)[step.index];
    } else {
      if (!node->is_object())
        throw Error(ErrorCode::UnknownKey, file, next,
                    "no such key: " + at + " is " + typeName(*node) + ", not an object");
      if (!node->contains(step.key) && !last) {
        if (steps[i + 1].isIndex)
          throw Error(ErrorCode::UnknownKey, file, stepPath(next, steps[i + 1]),
                      "no such element: the scene has no " + next);
        if (i == 1 && !steps[0].isIndex && steps[0].key == "materials")
          throw Error(ErrorCode::UnknownMaterial, file, next,
                      "no material '" + step.key + "' (" + definedMaterials(*node) + ")");
        (*node)[step.key] = Json::object();
      }
      node = &(*node)[step.key];
    }
    at = next;
  }
  *node = std::move(value);
}

std::string dumpDocument(const Json& root, const std::string& file, const std::string& where) {
  try {
    return root.dump(2) + "\n";
  } catch (const Json::type_error&) {
    // dump() refuses a string that is not UTF-8; only a value from the command line can bring one.
    throw Error(ErrorCode::InvalidValue, file, where, "the value is not valid UTF-8");
  }
}

std::string lowerExtension(const std::string& path) {
  std::string extension = fs::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

}  // namespace

std::string sceneKeyPath(const std::string& key) {
  static const char* const kRender[] = {"shading", "lighting", "interpolation", "viewer",    "cull",
                                        "normals", "twoSided", "normalize",     "colorSpace", "samples"};
  for (const char* k : kRender)
    if (key == k) return "render." + key;
  if (key == "width" || key == "height") return "image." + key;
  return key;
}

std::string editSceneJson(const std::string& jsonText, const std::string& path,
                          const std::vector<SceneEdit>& edits, Scene* parsed, const SceneLimits& limits) {
  Json root = parseDocument(jsonText, path);
  std::string lastWhere;
  for (const SceneEdit& edit : edits) {
    const std::vector<Step> steps = parseKeyPath(sceneKeyPath(edit.key));
    std::string where;
    for (const Step& s : steps) where = stepPath(where, s);
    setAt(root, steps, parseValue(edit.value, path, where), path);
    if (overridesObjects(edit.key))
      if (auto objects = root.find("objects"); objects != root.end() && objects->is_array())
        for (Json& object : *objects)
          if (object.is_object()) object.erase(edit.key);
    lastWhere = where;
  }
  std::string text = dumpDocument(root, path, lastWhere);
  Scene scene = parseScene(text, path, limits);
  if (parsed) *parsed = std::move(scene);
  return text;
}

std::string editSceneJson(const std::string& jsonText, const std::string& path, const std::string& key,
                          const std::string& valueText) {
  return editSceneJson(jsonText, path, {SceneEdit{key, valueText}});
}

void setForEveryObject(Scene& scene, Shading shading) {
  setForEveryObject(scene, &RenderSettings::shading, &Object::shading, shading);
}
void setForEveryObject(Scene& scene, LightingModel lighting) {
  setForEveryObject(scene, &RenderSettings::lighting, &Object::lighting, lighting);
}
void setForEveryObject(Scene& scene, NormalMode normals) {
  setForEveryObject(scene, &RenderSettings::normals, &Object::normals, normals);
}

EditableScene::EditableScene(const std::string& path, const SceneLimits& limits) : path_(path), limits_(limits) {
  if (lowerExtension(path) != ".json") {
    meshScene_ = sceneForMeshFile(path);
    return;
  }
  std::error_code ec;
  std::ifstream in(path, std::ios::binary);
  if (fs::is_regular_file(path, ec) && in) {
    jsonText_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (!in.bad()) return;
  }
  // Missing, a directory, unreadable: loadSceneFile has the messages for each.
  loadSceneFile(path);
  throw Error(ErrorCode::FileUnreadable, path, "", "cannot read");  // not reached: loadSceneFile threw
}

Scene EditableScene::variant(const std::vector<SceneEdit>& edits) const {
  if (!meshScene_) {
    Scene scene;
    editSceneJson(jsonText_, path_, edits, &scene, limits_);
    return scene;
  }
  // A mesh file's scene differs from the format's defaults only in its objects, materials, lights and
  // framing, so an edit of the other keys is an edit of an empty scene file, validated like one.
  for (const SceneEdit& edit : edits) {
    const std::string full = sceneKeyPath(edit.key);
    const std::string first = parseKeyPath(full).front().key;
    if (first != "image" && first != "render" && first != "globalAmbient")
      throw Error(ErrorCode::UnknownKey, path_, full,
                  "a mesh file has only image.*, render.* and globalAmbient to set (write a scene file that "
                  "names the mesh to change the rest)");
  }
  Scene settings;
  editSceneJson("{}", path_, edits, &settings, limits_);
  Scene scene = *meshScene_;
  scene.image = settings.image;
  scene.render = settings.render;
  scene.globalAmbient = settings.globalAmbient;
  return scene;
}

}  // namespace phong
