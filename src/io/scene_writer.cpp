// A Scene back to a scene file (include/phong/scene_writer.h), the inverse of src/io/scene_parser.cpp.
//
// Numbers are written as the shortest decimal that reads back to the same float (std::to_chars: io/decimal.h), so a
// colour of 0.1f is written 0.1, not 0.10000000149011612, and parsing gives the very same bits. The
// layout follows docs/scene-format.md's examples: one line per light, material and object.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/decimal.h"
#include "phong/error.h"
#include "phong/image.h"
#include "phong/names.h"
#include "phong/scene_writer.h"

namespace phong {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// ---- values ---------------------------------------------------------------------------------------------

std::string number(float v) {
  // JSON has no NaN nor infinity: such a value (a scene built in code) is written as a string, which the
  // parser refuses at its key (checkScene relies on it), rather than as text that is not JSON at all.
  if (!std::isfinite(v)) return std::isnan(v) ? "\"nan\"" : v > 0 ? "\"inf\"" : "\"-inf\"";
  char buffer[48];
  return std::string(buffer, io::formatDecimal(buffer, v));  // shortest round trip
}

// Row by row, as the parser reads it.
std::string matrix(const glm::mat4& m) {
  std::string s = "[";
  for (int row = 0; row < 4; ++row)
    for (int column = 0; column < 4; ++column) s += (row + column ? ", " : "") + number(m[column][row]);
  return s + "]";
}

std::string vec(glm::vec3 v) {
  // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on the chain of operator+.
  std::string s = "[";
  for (int i = 0; i < 3; ++i) (s += i ? ", " : "") += number(v[i]);
  return s + "]";
}

std::string jsonString(std::string_view s) {
  return Json(std::string(s)).dump(-1, ' ', false, Json::error_handler_t::replace);
}

// `"key": value` pairs joined into one JSON object on one line.
class Line {
 public:
  // `json`: a value already written as JSON text.
  Line& raw(std::string_view key, const std::string& json) {
    text_ += (text_.empty() ? "{" : ", ") + jsonString(key) + ": " + json;
    return *this;
  }
  Line& add(std::string_view key, std::string_view text) { return raw(key, jsonString(text)); }
  Line& add(std::string_view key, const char* text) { return raw(key, jsonString(text)); }
  Line& add(std::string_view key, bool v) { return raw(key, v ? "true" : "false"); }
  Line& add(std::string_view key, float v) { return raw(key, number(v)); }
  Line& add(std::string_view key, int v) { return raw(key, std::to_string(v)); }
  Line& add(std::string_view key, glm::vec3 v) { return raw(key, vec(v)); }
  std::string str() const { return text_.empty() ? "{}" : text_ + "}"; }

 private:
  std::string text_;
};

// A primitive's JSON as the parser kept it ({"primitive":"sphere","radius":0.9}), laid out as a Line.
std::string primitive(const std::string& source) {
  const Json j = Json::parse(source);
  Line line;
  for (const auto& item : j.items()) line.raw(item.key(), item.value().dump());
  return line.str();
}

// ---- materials and mesh paths ---------------------------------------------------------------------------

// The label a mesh file's materials are named with ("<label>:<name>"): the path as the scene wrote it.
std::string meshLabel(const Object& object) {
  if (object.source.file.empty() || object.source.empty()) return {};
  const Json j = Json::parse(object.source.value);
  return j.is_string() ? j.get<std::string>() : std::string();
}

bool sameFile(const fs::path& a, const std::string& b) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(a, ec);
  return !ec && absolute.lexically_normal() == fs::path(b).lexically_normal();
}

// The path to write for a mesh file, when the scene is saved in `saveFolder`.
std::string meshPathToWrite(const Object& object, const fs::path& saveFolder) {
  const std::string label = meshLabel(object);
  const fs::path asWritten(label);
  if (!label.empty() && (asWritten.is_absolute() ? sameFile(asWritten, object.source.file)
                                                 : sameFile(saveFolder / asWritten, object.source.file)))
    return label;
  return object.source.file;
}

// The parser refuses the keys a pose or intrinsics replace: only the ones in use are written.
std::string cameraLine(const CameraSettings& c) {
  Line line;
  if (c.worldFromCamera)
    line.raw("worldFromCamera", matrix(*c.worldFromCamera)).add("convention", nameOf(c.convention));
  else
    line.add("position", c.position).add("target", c.target).add("up", c.up);
  line.add("projection", nameOf(c.projection));
  if (c.intrinsics) {
    const CameraIntrinsics& K = *c.intrinsics;
    line.raw("intrinsics", Line().add("fx", K.fx).add("fy", K.fy).add("cx", K.cx).add("cy", K.cy).str());
  } else {
    line.add("fovy", c.fovy).add("height", c.height);
  }
  return line.add("near", c.near).add("far", c.far).str();
}

std::string renderLine(const RenderSettings& r) {
  return Line()
      .add("shading", nameOf(r.shading))
      .add("lighting", nameOf(r.lighting))
      .add("interpolation", nameOf(r.interpolation))
      .add("viewer", nameOf(r.viewer))
      .add("cull", nameOf(r.cull))
      .add("normals", nameOf(r.normals))
      .add("twoSided", r.twoSided)
      .add("normalize", r.normalize)
      .add("colorSpace", nameOf(r.colorSpace))
      .add("samples", r.samples)
      .str();
}

// Only the keys of the light's type: the parser rejects the others (docs/scene-format.md, lights).
std::string lightLine(const Light& l) {
  Line line;
  line.add("type", nameOf(l.type));
  if (l.type == LightType::Directional) {
    line.add("direction", l.direction);
  } else {
    line.add("position", l.position);
    if (l.type == LightType::Spot)
      line.add("spotDirection", l.spotDirection).add("spotCutoff", l.spotCutoff).add("spotExponent", l.spotExponent);
  }
  line.add("ambient", l.ambient).add("diffuse", l.diffuse).add("specular", l.specular);
  if (l.type != LightType::Directional)
    line.add("constantAttenuation", l.constantAttenuation)
        .add("linearAttenuation", l.linearAttenuation)
        .add("quadraticAttenuation", l.quadraticAttenuation);
  return line.str();
}

// A map's image as written when it still names the same file from the folder the scene is saved in, else
// the file it was loaded from (the texture's name, an absolute or scene-relative path).
std::string mapPathToWrite(const TextureMap& map, const fs::path& saveFolder, const std::string& savePath,
                           const std::string& where) {
  if (!map.texture) return map.path;
  std::error_code ec;
  if (!fs::is_regular_file(map.texture->name(), ec))
    throw Error(ErrorCode::Output, savePath, where, "built in code: its image has no file to write");
  const fs::path asWritten(map.path);
  const std::string image = fs::absolute(map.texture->name()).lexically_normal().string();
  if (sameFile(asWritten.is_absolute() ? asWritten : saveFolder / asWritten, image)) return map.path;
  return fs::absolute(map.texture->name()).lexically_normal().string();
}

std::string materialLine(const Material& m, const fs::path& saveFolder, const std::string& savePath) {
  Line line;
  line.add("ambient", m.ambient)
      .add("diffuse", m.diffuse)
      .add("specular", m.specular)
      .add("emission", m.emission)
      .add("shininess", m.shininess);
  for (const auto& [name, value] : m.parameters) line.add(name, value);
  for (auto [key, map] : {std::pair{"diffuseMap", &m.diffuseMap}, std::pair{"ambientMap", &m.ambientMap},
                          std::pair{"specularMap", &m.specularMap}, std::pair{"emissionMap", &m.emissionMap}})
    if (map->present())
      line.add(key, mapPathToWrite(*map, saveFolder, savePath, "materials." + m.name + "." + key));
  return line.add("textureWrap", nameOf(m.textureWrap)).add("textureFilter", nameOf(m.textureFilter)).str();
}

std::string transformLine(const Transform& t) {
  Line line;
  if (t.matrix) return line.raw("matrix", matrix(*t.matrix)).str();
  if (t.scale != glm::vec3(1.0f))
    line.raw("scale", t.scale.x == t.scale.y && t.scale.y == t.scale.z ? number(t.scale.x) : vec(t.scale));
  if (t.rotateDegrees != glm::vec3(0.0f)) line.add("rotate", t.rotateDegrees);
  if (t.translate != glm::vec3(0.0f)) line.add("translate", t.translate);
  return line.str();
}

std::string objectLine(const Scene& scene, std::size_t i, int sceneMaterials, const fs::path& saveFolder,
                       const std::string& savePath) {
  const Object& o = scene.objects[i];
  if (o.source.empty())
    throw Error(ErrorCode::Output, savePath, "objects[" + std::to_string(i) + "]",
                "built in code: its mesh has no source to write");
  Line line;
  line.raw("mesh", o.source.file.empty() ? primitive(o.source.value) : jsonString(meshPathToWrite(o, saveFolder)));
  // A material is named only when every part has the same one and the scene defines it (index 0, the
  // default, is what an object without "material" gets; a mesh file's own materials come with the file).
  const int m = o.parts.empty() ? 0 : o.parts.front().material;
  const bool shared = std::all_of(o.parts.begin(), o.parts.end(), [&](const MeshPart& p) { return p.material == m; });
  const auto defined = [&](int index) { return index >= 1 && index < sceneMaterials; };
  if (shared && defined(m)) line.add("material", scene.materials[m].name);
  if (o.backMaterial && defined(*o.backMaterial)) line.add("backMaterial", scene.materials[*o.backMaterial].name);
  const std::string transform = transformLine(o.transform);
  if (transform != "{}") line.raw("transform", transform);
  if (o.shading) line.add("shading", nameOf(*o.shading));
  if (o.lighting) line.add("lighting", nameOf(*o.lighting));
  if (o.normals) line.add("normals", nameOf(*o.normals));
  return line.str();
}

// "  key: [\n    a,\n    b\n  ]" for an array or an object of one-line items.
std::string block(std::string_view open, std::string_view close, const std::vector<std::string>& items) {
  if (items.empty()) return std::string(open) + std::string(close);
  std::string s(open);
  for (std::size_t i = 0; i < items.size(); ++i) s += "\n    " + items[i] + (i + 1 < items.size() ? "," : "");
  return s + "\n  " + std::string(close);
}

}  // namespace

int sceneMaterialCount(const Scene& scene) {
  // Mesh files' materials follow the scene's own, each named "<label>:<name>" (scene_parser.cpp,
  // adoptMeshFile): the longest such tail of the list is theirs.
  std::vector<std::string> prefixes;
  for (const Object& o : scene.objects)
    if (const std::string label = meshLabel(o); !label.empty()) prefixes.push_back(label + ":");
  int count = static_cast<int>(scene.materials.size());
  while (count > 1) {
    const std::string& n = scene.materials[count - 1].name;
    if (!std::any_of(prefixes.begin(), prefixes.end(), [&](const std::string& p) { return n.rfind(p, 0) == 0; }))
      break;
    --count;
  }
  return std::max(count, 1);
}

std::string sceneToJson(const Scene& scene, const std::string& savePath) {
  const fs::path saveFolder = fs::path(savePath).parent_path();
  const int sceneMaterials = sceneMaterialCount(scene);

  std::vector<std::string> lights, materials, objects;
  for (const Light& l : scene.lights) lights.push_back(lightLine(l));
  for (int m = 1; m < sceneMaterials; ++m)
    materials.push_back(jsonString(scene.materials[m].name) + ": " + materialLine(scene.materials[m], saveFolder, savePath));
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    objects.push_back(objectLine(scene, i, sceneMaterials, saveFolder, savePath));

  const ImageSettings& image = scene.image;
  std::string s = "{\n  \"version\": 1,\n";
  s += "  \"image\": " +
       Line().add("width", image.width).add("height", image.height).add("background", image.background).str() +
       ",\n";
  if (scene.camera.specified) s += "  \"camera\": " + cameraLine(scene.camera) + ",\n";
  s += "  \"render\": " + renderLine(scene.render) + ",\n";
  s += "  \"globalAmbient\": " + vec(scene.globalAmbient) + ",\n";
  s += "  \"lights\": " + block("[", "]", lights) + ",\n";
  s += "  \"materials\": " + block("{", "}", materials) + ",\n";
  s += "  \"objects\": " + block("[", "]", objects) + "\n}\n";
  return s;
}

void saveSceneFile(const Scene& scene, const std::string& path) {
  const std::string text = sceneToJson(scene, path);
  writeFileAtomic(path, std::vector<std::uint8_t>(text.begin(), text.end()));
}

}  // namespace phong
