// phong/scene_edit.h — setting values of a scene file by key path (docs/compare.md, "Keys and values").
//
// `phong compare` renders one scene under several settings, and the viewer's scripted "set" steps change
// one setting at a time; both name a setting by its place in the scene file and give its new value as
// text. The edit is made on the file's JSON, and the result is parsed by parseScene (scene_io.h), so an
// edited scene obeys exactly the rules of a written one: an unknown key, a wrong type or an illegal value
// gets the parser's message with its JSON path, never a silent default.
//
// Keys:
//   - a full path with `.key` and `[index]` steps, as the parser's messages print them:
//     `camera.fovy`, `materials.plastic.shininess`, `lights[0].linearAttenuation`, `globalAmbient`,
//     `materials["my gold"].diffuse`;
//   - shorthands: `shading`, `lighting`, `interpolation`, `viewer`, `cull`, `normals`, `twoSided`,
//     `normalize` for `render.<key>`, `width` and `height` for `image.<key>`. Like the command-line options
//     of the same names, the shorthands `shading`, `lighting` and `normals` also remove the objects' own
//     keys of that name, so the value applies to every object; the full path `render.shading` sets only
//     that key (and an object with its own `shading` keeps it).
// Values: JSON if the text parses as JSON (`64`, `true`, `[1, 0, 0]`, `"phong"`), else the text itself as
// a string (`flat`, `blinn-phong`).
// Missing objects on the way are created (`camera.fovy` in a scene without a camera adds a camera, which
// then replaces the automatic framing), except a material: `materials.NAME.key` must name a material
// the scene defines, so a misspelt name is an error and not a new, unused material (a whole material,
// `materials.NAME={...}`, may be added). An array index must exist (`lights[3]` in a scene with two
// lights is an error).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "phong/scene.h"
#include "phong/scene_io.h"

namespace phong {

struct SceneEdit {
  std::string key;    // a full path or a shorthand (above)
  std::string value;  // JSON, or else a string
};

// The full path a key stands for: "shading" → "render.shading", "width" → "image.width"; any other key
// is returned as it is.
std::string sceneKeyPath(const std::string& key);

// Applies `edits` in order to the scene file text `jsonText` and returns the new JSON text (key order
// kept, other keys' values unchanged; the layout is re-indented). `path` names the file in errors and is
// the base of relative mesh paths. The result is then parsed by parseScene, into `*parsed` when given (so a
// caller that needs the Scene does not parse twice). Throws phong::Error naming `path` and the JSON path:
// the original text's own errors as parseScene reports them; UnknownKey for an index beyond an array's
// end or a key that cannot be written (a step into a number); UnknownMaterial for an undefined material;
// the parser's error for a bad value or an unknown key.
std::string editSceneJson(const std::string& jsonText, const std::string& path,
                          const std::vector<SceneEdit>& edits, Scene* parsed = nullptr,
                          const SceneLimits& limits = {});

// One edit: `key` set to `valueText`.
std::string editSceneJson(const std::string& jsonText, const std::string& path, const std::string& key,
                          const std::string& valueText);

// A value for the whole scene of a render key an object may override (shading, lighting, normals):
// render.<key> is set and every object's own value removed, so that it applies to every object. The
// command-line options (`--shading flat`), the shorthand edits (`shading=flat`, above; editSceneJson does
// the same to the file's JSON) and the viewer's split and wipe views all mean this.
void setForEveryObject(Scene& scene, Shading shading);
void setForEveryObject(Scene& scene, LightingModel lighting);
void setForEveryObject(Scene& scene, NormalMode normals);

// A scene file or a bare mesh file, read once, from which edited variants are made.
//
// A scene file (.json) is kept as text and each variant is the edited text parsed again (mesh files the
// scene names are loaded again per variant). A mesh file is loaded once into the scene
// sceneForMeshFile gives it (camera framing, three-point rig, the file's materials); its variants may set
// only the keys that scene takes from the format's defaults, `image.*`, `render.*` and `globalAmbient`
// (validated by the parser as in a scene file): anything else needs a scene file that names the mesh.
class EditableScene {
 public:
  // Reads `path` as loadSceneOrMesh does, with its errors; variants are parsed with `limits`.
  explicit EditableScene(const std::string& path, const SceneLimits& limits = {});

  // The scene with `edits` applied (none: the scene as it is). Throws phong::Error as editSceneJson does.
  Scene variant(const std::vector<SceneEdit>& edits) const;

  const std::string& path() const { return path_; }
  bool isMesh() const { return meshScene_.has_value(); }

 private:
  std::string path_;
  SceneLimits limits_;
  std::string jsonText_;             // a scene file's text
  std::optional<Scene> meshScene_;   // a mesh file's scene
};

}  // namespace phong
