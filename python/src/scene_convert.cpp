// The Python scene (python/phong/_scene.py) ↔ phong::Scene (bindings.h). Plain copying, field by field:
// the values' ranges are the library's to check (checkScene, when the Renderer prepares the scene).
#include <filesystem>
#include <optional>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "phong/error.h"
#include "phong/lighting_models.h"
#include "phong/mesh_io.h"
#include "phong/names.h"
#include "phong/scene_io.h"
#include "phong/scene_writer.h"

namespace phong::python {

namespace {

using namespace pybind11::literals;

std::string typeName(py::handle h) { return py::str(py::type::of(h).attr("__name__")); }

// Reads of one Python value, each naming its place in the scene for a message.
float toFloat(py::handle h, const std::string& where) {
  if (!PyNumber_Check(h.ptr()) || PyBool_Check(h.ptr()) || PyComplex_Check(h.ptr()))
    fail(where, "expected a number, got " + typeName(h));
  return static_cast<float>(py::cast<double>(py::float_(py::reinterpret_borrow<py::object>(h))));
}

int toInt(py::handle h, const std::string& where) {
  if (!PyIndex_Check(h.ptr()) || PyBool_Check(h.ptr())) fail(where, "expected an integer, got " + typeName(h));
  const long long v = py::cast<long long>(py::int_(py::reinterpret_borrow<py::object>(h)));
  if (v < INT32_MIN || v > INT32_MAX) fail(where, "integer out of range: " + std::to_string(v));
  return static_cast<int>(v);
}

bool toBool(py::handle h, const std::string& where) {
  if (!PyBool_Check(h.ptr()) && typeName(h) != "bool_")  // bool_: numpy's
    fail(where, "expected True or False, got " + typeName(h));
  return py::cast<bool>(py::bool_(py::reinterpret_borrow<py::object>(h)));
}

std::string toString(py::handle h, const std::string& where) {
  if (!py::isinstance<py::str>(h)) fail(where, "expected a string, got " + typeName(h));
  return py::cast<std::string>(h);
}

glm::vec3 toVec3(py::handle h, const std::string& where) {
  if (!PySequence_Check(h.ptr()) && !py::isinstance<py::array>(h))
    fail(where, "expected 3 numbers, got " + typeName(h));
  const py::sequence s = py::reinterpret_borrow<py::sequence>(h);
  if (py::len(s) != 3) fail(where, "expected 3 numbers, got " + std::to_string(py::len(s)));
  return {toFloat(s[0], where + "[0]"), toFloat(s[1], where + "[1]"), toFloat(s[2], where + "[2]")};
}

// A 4×4 array (numpy or nested sequences), row-major as printed, into glm's column-major matrix.
glm::mat4 toMat4(py::handle h, const std::string& where) {
  const py::array_t<double, py::array::c_style | py::array::forcecast> a =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
  if (!a || a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) {
    PyErr_Clear();
    fail(where, "expected a 4×4 matrix (numpy array or nested lists), got " + typeName(h));
  }
  glm::mat4 m;
  for (int row = 0; row < 4; ++row)
    for (int column = 0; column < 4; ++column) m[column][row] = static_cast<float>(a.at(row, column));
  return m;
}

template <class E>
E toEnum(py::handle h, const std::string& where) {
  const std::string name = toString(h, where);
  const std::optional<E> value = fromName<E>(name);
  if (!value) fail(where, unknownNameMessage<E>(name));
  return *value;
}

template <class E>
std::optional<E> toOptionalEnum(py::handle h, const std::string& where) {
  if (h.is_none()) return std::nullopt;
  return toEnum<E>(h, where);
}

py::object attr(py::handle h, const char* name) { return h.attr(name); }

std::string indexed(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

ImageSettings imageFrom(py::handle h) {
  ImageSettings image;
  image.width = toInt(attr(h, "width"), "image.width");
  image.height = toInt(attr(h, "height"), "image.height");
  image.background = toVec3(attr(h, "background"), "image.background");
  return image;
}

CameraSettings cameraFrom(py::handle h, const ImageSettings& image) {
  CameraSettings c;
  if (h.is_none()) return c;  // framed automatically
  c.specified = true;
  c.position = toVec3(attr(h, "position"), "camera.position");
  c.target = toVec3(attr(h, "target"), "camera.target");
  c.up = toVec3(attr(h, "up"), "camera.up");
  c.projection = toEnum<Projection>(attr(h, "projection"), "camera.projection");
  c.fovy = toFloat(attr(h, "fovy"), "camera.fovy");
  c.height = toFloat(attr(h, "height"), "camera.height");
  c.near = toFloat(attr(h, "near"), "camera.near");
  c.far = toFloat(attr(h, "far"), "camera.far");
  c.convention = toEnum<CameraConvention>(attr(h, "convention"), "camera.convention");
  if (const py::object K = attr(h, "intrinsics"); !K.is_none()) {
    const py::sequence s = py::reinterpret_borrow<py::sequence>(K);
    if (!PySequence_Check(K.ptr()) || py::len(s) != 4) fail("camera.intrinsics", "expected (fx, fy, cx, cy)");
    c.intrinsics = CameraIntrinsics{toFloat(s[0], "camera.intrinsics.fx"), toFloat(s[1], "camera.intrinsics.fy"),
                                    toFloat(s[2], "camera.intrinsics.cx"), toFloat(s[3], "camera.intrinsics.cy")};
  }
  if (const py::object T = attr(h, "world_from_camera"); !T.is_none())
    c.worldFromCamera = toMat4(T, "camera.world_from_camera");
  // K is only meaningful for the image size it was calibrated for.
  if (const py::object size = attr(h, "image_size"); !size.is_none()) {
    const auto [w, h2] = py::cast<std::pair<int, int>>(size);
    if (w != image.width || h2 != image.height)
      fail("camera", "the intrinsics are for a " + std::to_string(w) + "×" + std::to_string(h2) +
                         " image, the scene's is " + std::to_string(image.width) + "×" +
                         std::to_string(image.height));
  }
  return c;
}

Light lightFrom(py::handle h, const std::string& p) {
  Light l;
  l.type = toEnum<LightType>(attr(h, "type"), p + ".type");
  l.position = toVec3(attr(h, "position"), p + ".position");
  l.direction = toVec3(attr(h, "direction"), p + ".direction");
  l.spotDirection = toVec3(attr(h, "spot_direction"), p + ".spot_direction");
  l.spotCutoff = toFloat(attr(h, "spot_cutoff"), p + ".spot_cutoff");
  l.spotExponent = toFloat(attr(h, "spot_exponent"), p + ".spot_exponent");
  l.ambient = toVec3(attr(h, "ambient"), p + ".ambient");
  l.diffuse = toVec3(attr(h, "diffuse"), p + ".diffuse");
  l.specular = toVec3(attr(h, "specular"), p + ".specular");
  l.constantAttenuation = toFloat(attr(h, "constant_attenuation"), p + ".constant_attenuation");
  l.linearAttenuation = toFloat(attr(h, "linear_attenuation"), p + ".linear_attenuation");
  l.quadraticAttenuation = toFloat(attr(h, "quadratic_attenuation"), p + ".quadratic_attenuation");
  return l;
}

// The path a scene file would name `texture`'s image by: relative to the folder of the scene it was loaded
// from where it can be (the scene file's own spelling, for maps loaded by the parser; the writer keeps it
// when the scene is saved beside it), else its file as named. A texture made from an array has no file
// (the writer refuses it, whatever the path).
std::string mapPathOf(const Texture& texture, const std::string& sourcePath) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (sourcePath.empty() || !fs::is_regular_file(texture.name(), ec)) return texture.name();
  const fs::path file = fs::absolute(texture.name(), ec).lexically_normal();
  const fs::path parent = fs::path(sourcePath).parent_path();  // "" for "scene.json": the current directory
  const fs::path folder = (parent.empty() ? fs::current_path(ec) : fs::absolute(parent, ec)).lexically_normal();
  if (ec) return texture.name();
  const fs::path relative = file.lexically_relative(folder);
  return relative.empty() ? texture.name() : relative.string();
}

// A map: None, a phong.Texture, or a path (str or os.PathLike) read relative to the folder of the scene's
// source_path (as the scene file's maps are), else to the current directory.
TextureMap mapFrom(py::handle h, const std::string& sourcePath, const std::string& where) {
  TextureMap map;
  if (h.is_none()) return map;
  if (py::isinstance<Texture>(h)) {
    map.texture = py::cast<std::shared_ptr<Texture>>(h);
    map.path = mapPathOf(*map.texture, sourcePath);
    return map;
  }
  if (!py::isinstance<py::str>(h) && !py::hasattr(h, "__fspath__"))
    fail(where, "expected None, a phong.Texture or an image file's path, got " + typeName(h));
  namespace fs = std::filesystem;
  map.path = py::cast<std::string>(py::module_::import("os").attr("fspath")(h));
  if (map.path.empty()) fail(where, "expected an image file's path, got an empty string");
  const fs::path p(map.path);
  const std::string resolved = p.is_absolute() || sourcePath.empty()
                                   ? map.path
                                   : (fs::path(sourcePath).parent_path() / p).lexically_normal().string();
  try {
    map.texture = loadTextureShared(resolved);
  } catch (const Error& e) {
    // The scene file's message for its maps (scene_parser.cpp), at the material's field.
    throw Error(e.code(), "", where,
                e.code() == ErrorCode::FileNotFound ? "image file not found: " + resolved
                                                    : resolved + ": " + e.message());
  }
  return map;
}

Material materialFrom(py::handle h, const std::string& name, const std::string& p, const std::string& sourcePath) {
  Material m;
  m.name = name;
  m.ambient = toVec3(attr(h, "ambient"), p + ".ambient");
  m.diffuse = toVec3(attr(h, "diffuse"), p + ".diffuse");
  m.specular = toVec3(attr(h, "specular"), p + ".specular");
  m.emission = toVec3(attr(h, "emission"), p + ".emission");
  m.shininess = toFloat(attr(h, "shininess"), p + ".shininess");
  m.diffuseMap = mapFrom(attr(h, "diffuse_map"), sourcePath, p + ".diffuse_map");
  m.ambientMap = mapFrom(attr(h, "ambient_map"), sourcePath, p + ".ambient_map");
  m.specularMap = mapFrom(attr(h, "specular_map"), sourcePath, p + ".specular_map");
  m.emissionMap = mapFrom(attr(h, "emission_map"), sourcePath, p + ".emission_map");
  m.textureWrap = toEnum<TextureWrap>(attr(h, "texture_wrap"), p + ".texture_wrap");
  m.textureFilter = toEnum<TextureFilter>(attr(h, "texture_filter"), p + ".texture_filter");
  // The lighting models' parameters, by their scene-file names (phong/lighting_models.h), each checked as
  // the scene file's are: a name no model reads, or a value outside the parameter's range, is refused here
  // naming the key.
  const py::handle parameters = attr(h, "parameters");
  if (!py::isinstance<py::dict>(parameters))
    fail(p + ".parameters", "expected a dict of parameter names to numbers, got " + typeName(parameters));
  for (auto [key, value] : py::reinterpret_borrow<py::dict>(parameters)) {
    const std::string name = toString(key, p + ".parameters");
    const std::string where = p + ".parameters['" + name + "']";
    const LightingModelParameter* parameter = findLightingModelParameter(name);
    if (!parameter) {
      std::string known;
      for (const LightingModelParameter& q : lightingModelParameters()) {
        if (!known.empty()) known += ", ";
        known += q.name;
      }
      fail(where, "no lighting model reads '" + name + "' (the parameters are " + known + ")");
    }
    const float v = toFloat(value, where);
    if (const std::string problem = lightingModelParameterProblem(*parameter, v); !problem.empty()) fail(where, problem);
    m.parameters[name] = v;
  }
  return m;
}

// A material by name: None is the default one (index 0).
int materialIndex(const Scene& scene, py::handle name, const std::string& where) {
  if (name.is_none()) return 0;
  const std::string n = toString(name, where);
  // From the end: a material of the scene's own called "default" is meant, not the implicit one at 0.
  for (std::size_t i = scene.materials.size(); i-- > 0;)
    if (scene.materials[i].name == n) return static_cast<int>(i);
  std::string defined;
  for (std::size_t i = 1; i < scene.materials.size(); ++i) defined += (i > 1 ? ", " : "") + scene.materials[i].name;
  throw Error(ErrorCode::UnknownMaterial, "", where,
              "unknown material '" + n + "' (" + (defined.empty() ? "the scene defines no materials)"
                                                                  : "the scene defines " + defined + ")"));
}

std::shared_ptr<const Mesh> meshFrom(py::handle h, const std::string& where) {
  if (!py::isinstance<PyMesh>(h)) fail(where, "expected a phong.Mesh, got " + typeName(h));
  return py::cast<const PyMesh&>(h).mesh;
}

Object objectFrom(py::handle h, const Scene& scene, const std::string& p) {
  Object o;
  o.name = toString(attr(h, "name"), p + ".name");
  o.where = toString(attr(h, "where"), p + ".where");
  o.source.value = toString(attr(h, "source"), p + ".source");
  o.source.file = toString(attr(h, "file"), p + ".file");
  const int material = materialIndex(scene, attr(h, "material"), p + ".material");
  if (const py::object parts = attr(h, "parts"); !parts.is_none()) {
    std::size_t i = 0;
    for (py::handle part : parts) {
      const std::string pp = indexed(p + ".parts", i++);
      const py::tuple t = py::cast<py::tuple>(part);
      if (t.size() != 2) fail(pp, "expected (mesh, material name or None)");
      const int own = t[1].is_none() ? material : materialIndex(scene, t[1], pp + "[1]");
      o.parts.push_back(MeshPart{meshFrom(t[0], pp + "[0]"), own});
    }
  } else {
    o.parts.push_back(MeshPart{meshFrom(attr(h, "mesh"), p + ".mesh"), material});
  }
  if (const py::object back = attr(h, "back_material"); !back.is_none())
    o.backMaterial = materialIndex(scene, back, p + ".back_material");
  if (const py::object T = attr(h, "transform"); !T.is_none()) o.transform.matrix = toMat4(T, p + ".transform");
  o.shading = toOptionalEnum<Shading>(attr(h, "shading"), p + ".shading");
  o.lighting = toOptionalEnum<LightingModel>(attr(h, "lighting"), p + ".lighting");
  o.normals = toOptionalEnum<NormalMode>(attr(h, "normals"), p + ".normals");
  return o;
}

// ---- C++ → Python ----------------------------------------------------------------------------------------

py::tuple fromVec3(const glm::vec3& v) { return py::make_tuple(v.x, v.y, v.z); }

py::array_t<double> fromMat4(const glm::mat4& m) {
  py::array_t<double> a({4, 4});
  for (int row = 0; row < 4; ++row)
    for (int column = 0; column < 4; ++column) a.mutable_at(row, column) = m[column][row];
  return a;
}

template <class E>
py::object fromOptionalEnum(const std::optional<E>& v) {
  return v ? py::object(py::str(std::string(nameOf(*v)))) : py::object(py::none());
}

py::str name(auto v) { return py::str(std::string(nameOf(v))); }

// A material's lighting model parameters as set (only those), by name.
py::dict parametersOf(const Material& m) {
  py::dict d;
  for (const auto& [name, value] : m.parameters) d[py::str(name)] = value;
  return d;
}

// A loaded map is its Texture (the same Python object for every material sharing the image); one not
// loaded, only named, stays its path.
py::object fromMap(const TextureMap& map) {
  if (map.texture) return textureToPython(map.texture);
  return map.path.empty() ? py::object(py::none()) : py::object(py::str(map.path));
}

}  // namespace

Scene sceneFromPython(py::handle h) {
  Scene scene;
  scene.sourcePath = toString(attr(h, "source_path"), "source_path");
  scene.image = imageFrom(attr(h, "image"));
  scene.camera = cameraFrom(attr(h, "camera"), scene.image);
  RenderSettings& r = scene.render;
  r.shading = toEnum<Shading>(attr(h, "shading"), "shading");
  r.lighting = toEnum<LightingModel>(attr(h, "lighting"), "lighting");
  r.interpolation = toEnum<Interpolation>(attr(h, "interpolation"), "interpolation");
  r.viewer = toEnum<Viewer>(attr(h, "viewer"), "viewer");
  r.cull = toEnum<CullMode>(attr(h, "cull"), "cull");
  r.normals = toEnum<NormalMode>(attr(h, "normals"), "normals");
  r.twoSided = toBool(attr(h, "two_sided"), "two_sided");
  r.normalize = toBool(attr(h, "normalize"), "normalize");
  r.colorSpace = toEnum<ColorSpace>(attr(h, "color_space"), "color_space");
  r.samples = toInt(attr(h, "samples"), "samples");
  scene.globalAmbient = toVec3(attr(h, "global_ambient"), "global_ambient");
  std::size_t i = 0;
  for (py::handle light : attr(h, "lights")) scene.lights.push_back(lightFrom(light, indexed("lights", i++)));
  scene.materials = {defaultMaterial()};
  const py::dict materials = py::cast<py::dict>(attr(h, "materials"));
  for (auto [key, value] : materials) {
    const std::string n = toString(key, "materials");
    scene.materials.push_back(materialFrom(value, n, "materials['" + n + "']", scene.sourcePath));
  }
  i = 0;
  for (py::handle object : attr(h, "objects")) scene.objects.push_back(objectFrom(object, scene, indexed("objects", i++)));
  for (py::handle w : attr(h, "warnings")) scene.warnings.push_back(toString(w, "warnings"));
  return scene;
}

py::object sceneToPython(const Scene& scene) {
  const py::module_ types = py::module_::import("phong._scene");
  const ImageSettings& im = scene.image;
  py::object image = types.attr("Image")("width"_a = im.width, "height"_a = im.height,
                                         "background"_a = fromVec3(im.background));
  py::object camera = py::none();
  if (const CameraSettings& c = scene.camera; c.specified) {
    camera = types.attr("Camera")(
        "position"_a = fromVec3(c.position), "target"_a = fromVec3(c.target), "up"_a = fromVec3(c.up),
        "projection"_a = name(c.projection), "fovy"_a = c.fovy, "height"_a = c.height, "near"_a = c.near,
        "far"_a = c.far, "convention"_a = name(c.convention),
        "intrinsics"_a = c.intrinsics ? py::object(py::make_tuple(c.intrinsics->fx, c.intrinsics->fy,
                                                                  c.intrinsics->cx, c.intrinsics->cy))
                                      : py::object(py::none()),
        "world_from_camera"_a = c.worldFromCamera ? py::object(fromMat4(*c.worldFromCamera)) : py::object(py::none()));
  }
  py::list lights;
  for (const Light& l : scene.lights)
    lights.append(types.attr("Light")(
        "type"_a = name(l.type), "position"_a = fromVec3(l.position), "direction"_a = fromVec3(l.direction),
        "spot_direction"_a = fromVec3(l.spotDirection), "spot_cutoff"_a = l.spotCutoff,
        "spot_exponent"_a = l.spotExponent, "ambient"_a = fromVec3(l.ambient), "diffuse"_a = fromVec3(l.diffuse),
        "specular"_a = fromVec3(l.specular), "constant_attenuation"_a = l.constantAttenuation,
        "linear_attenuation"_a = l.linearAttenuation, "quadratic_attenuation"_a = l.quadraticAttenuation));
  py::dict materials;
  for (std::size_t m = 1; m < scene.materials.size(); ++m) {
    const Material& mat = scene.materials[m];
    materials[py::str(mat.name)] = types.attr("Material")(
        "ambient"_a = fromVec3(mat.ambient), "diffuse"_a = fromVec3(mat.diffuse), "specular"_a = fromVec3(mat.specular),
        "emission"_a = fromVec3(mat.emission), "shininess"_a = mat.shininess,
        "diffuse_map"_a = fromMap(mat.diffuseMap), "ambient_map"_a = fromMap(mat.ambientMap),
        "specular_map"_a = fromMap(mat.specularMap), "emission_map"_a = fromMap(mat.emissionMap),
        "texture_wrap"_a = name(mat.textureWrap), "texture_filter"_a = name(mat.textureFilter),
        "parameters"_a = parametersOf(mat));
  }
  auto materialName = [&](int m) -> py::object {
    return m <= 0 || m >= static_cast<int>(scene.materials.size()) ? py::object(py::none())
                                                                     : py::object(py::str(scene.materials[m].name));
  };
  py::list objects;
  for (const Object& o : scene.objects) {
    py::object mesh = py::none(), material = py::none(), parts = py::none();
    if (o.parts.size() == 1) {
      mesh = py::cast(PyMesh{o.parts[0].mesh});
      material = materialName(o.parts[0].material);
    } else {
      py::list list;
      for (const MeshPart& part : o.parts) list.append(py::make_tuple(PyMesh{part.mesh}, materialName(part.material)));
      parts = list;
    }
    objects.append(types.attr("Object")(
        "mesh"_a = mesh, "material"_a = material, "parts"_a = parts,
        "transform"_a = fromMat4(o.transform.worldFromObject()), "shading"_a = fromOptionalEnum(o.shading),
        "lighting"_a = fromOptionalEnum(o.lighting), "normals"_a = fromOptionalEnum(o.normals),
        "back_material"_a = o.backMaterial ? materialName(*o.backMaterial) : py::object(py::none()),
        "name"_a = o.name, "source"_a = o.source.value, "file"_a = o.source.file, "where"_a = o.where));
  }
  const RenderSettings& r = scene.render;
  return types.attr("Scene")(
      "image"_a = image, "camera"_a = camera, "lights"_a = lights, "materials"_a = materials, "objects"_a = objects,
      "shading"_a = name(r.shading), "lighting"_a = name(r.lighting), "interpolation"_a = name(r.interpolation),
      "viewer"_a = name(r.viewer), "cull"_a = name(r.cull), "normals"_a = name(r.normals),
      "two_sided"_a = r.twoSided, "normalize"_a = r.normalize, "color_space"_a = name(r.colorSpace), "samples"_a = r.samples,
      "global_ambient"_a = fromVec3(scene.globalAmbient),
      "warnings"_a = py::cast(scene.warnings), "source_path"_a = scene.sourcePath);
}

// A pinhole camera matrix [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] as (fx, fy, cx, cy).
py::tuple intrinsicsOfK(py::handle K) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(K);
  if (!a || a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 3) {
    PyErr_Clear();
    fail("camera.K", "expected a 3×3 matrix, got " + typeName(K));
  }
  if (a.at(0, 1) != 0 || a.at(1, 0) != 0 || a.at(2, 0) != 0 || a.at(2, 1) != 0 || a.at(2, 2) != 1)
    fail("camera.K", "expected [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] (no skew, last row 0, 0, 1)");
  return py::make_tuple(a.at(0, 0), a.at(1, 1), a.at(0, 2), a.at(1, 2));
}

void bindScenes(py::module_& m) {
  m.def("_intrinsics_of_K", &intrinsicsOfK, py::arg("K"));
  // Reading files and meshes touches nothing of Python: other threads run meanwhile.
  m.def(
      "_load",
      [](const std::string& path) {
        std::optional<Scene> scene;
        {
          py::gil_scoped_release release;
          scene = loadSceneOrMesh(path);
        }
        return sceneToPython(*scene);
      },
      py::arg("path"));
  m.def(
      "_parse",
      [](const std::string& text, const std::string& path) {
        std::optional<Scene> scene;
        {
          py::gil_scoped_release release;
          scene = parseScene(text, path);
        }
        return sceneToPython(*scene);
      },
      py::arg("text"), py::arg("path"));
  // The importer for formats only Assimp reads runs as a helper process started with posix_spawn: fork in
  // a multi-threaded interpreter could copy locks other threads hold (phong/mesh_io.h, setAssimpHelper).
  m.def("_set_assimp_helper", [](std::vector<std::string> argv) { setAssimpHelper(std::move(argv)); });
  m.def("_assimp_helper", [](const std::string& path) { return runAssimpHelper(path); });
  m.def("_to_json", [](py::handle scene, const std::string& savePath) {
    return sceneToJson(sceneFromPython(scene), savePath);
  });
  m.def("_save", [](py::handle scene, const std::string& path) { saveSceneFile(sceneFromPython(scene), path); });
  m.def("_check", [](py::handle scene) { checkScene(sceneFromPython(scene)); });
  // The lighting models as the library lists them (phong/lighting_models.h), for phong.lighting_models().
  m.def("_lighting_models", [] {
    py::list models;
    for (const LightingModelInfo& info : lightingModels()) {
      py::list parameters, quantities;
      for (const LightingModelParameter& q : info.parameters)
        parameters.append(py::dict("name"_a = std::string(q.name), "default"_a = q.defaultValue, "min"_a = q.min,
                                   "max"_a = q.max, "integer"_a = q.integer, "meaning"_a = std::string(q.meaning)));
      for (const LightingModelQuantity& q : info.quantities)
        quantities.append(py::dict("name"_a = std::string(q.name), "formula"_a = std::string(q.formula)));
      models.append(py::dict("name"_a = std::string(info.name), "title"_a = std::string(info.title),
                             "source"_a = std::string(info.source), "diffuse"_a = std::string(info.diffuse),
                             "specular"_a = std::string(info.specular), "uses_shininess"_a = info.usesShininess,
                             "parameters"_a = parameters, "quantities"_a = quantities));
    }
    return models;
  });
}

}  // namespace phong::python
