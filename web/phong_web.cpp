// The page's WebAssembly module (docs/web.md): one editable scene and the Renderer that draws it, bound to
// JavaScript with embind. Everything here is a library call — the scene file text is edited with
// editSceneJson (the key paths of `phong compare --vary`), parsed by parseScene, drawn by Renderer::renderInto
// and explained by explainPixel + explanationJson — so the page shows what `phong render` and `phong explain`
// print for the same scene file; web/phong.js is the page's side of these calls.
//
// Errors come back as text (the phong::Error message, as the command line prints it), never as exceptions
// across the JavaScript boundary: a method that fails leaves the scene as it was.
#include <emscripten/bind.h>
#include <emscripten/val.h>
#include <sys/stat.h>

#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <glm/vec4.hpp>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "phong/aov.h"
#include "phong/error.h"
#include "phong/explain.h"
#include "io/mesh_wire.h"
#include "phong/image.h"
#include "phong/lighting_models.h"
#include "phong/mesh_io.h"
#include "phong/render.h"
#include "phong/scene_edit.h"
#include "phong/scene_io.h"
#include "phong/scene_writer.h"
#include "phong/simd.h"

namespace {

using emscripten::val;

// RGB8 rows to RGBA8 (alpha 255): what a canvas's ImageData holds.
void toRgba(const std::vector<std::uint8_t>& rgb, std::vector<std::uint8_t>& rgba) {
  const std::size_t pixels = rgb.size() / 3;
  rgba.resize(pixels * 4);
  for (std::size_t i = 0; i < pixels; ++i) {
    rgba[4 * i] = rgb[3 * i];
    rgba[4 * i + 1] = rgb[3 * i + 1];
    rgba[4 * i + 2] = rgb[3 * i + 2];
    rgba[4 * i + 3] = 255;
  }
}

val bytesView(const std::vector<std::uint8_t>& bytes) {
  return val(emscripten::typed_memory_view(bytes.size(), bytes.data()));
}

// The Renderer's options in the browser: the tiled renderer on the calling thread (no pthreads in this
// build), the one SIMD target compiled (scalar).
phong::RenderOptions webOptions() {
  phong::RenderOptions options;
  options.threads = 1;
  return options;
}

// The page's limits on what a scene file may ask for (docs/web.md, "Limits"): a browser tab is not a
// workstation. The library allows a primitive of 16 000 000 quads (SceneLimits, about 0.8 GB once built);
// here one of 250 000 quads (500 000 triangles, 2.5 times the dragon) is built in about 45 ms and drawn in
// about 150 ms, and every edit parses the scene again, building it again. Both the worker's check of a scene
// (parseSceneFile) and the page's own parses use these, so a scene the worker accepts is one the page can
// parse in bounded time.
constexpr double kWebMaxPrimitiveQuads = 250'000;
phong::SceneLimits webLimits() {
  phong::SceneLimits limits;
  limits.maxPrimitiveQuads = kWebMaxPrimitiveQuads;
  return limits;
}

// The library's message for a primitive over the limit says how many quads are allowed; the reader also needs
// to know that the limit is the page's (phong render takes the file). Recognised by the library's own words
// (scene_parser.cpp: "too finely divided", "primitives together exceed").
std::string withPageLimit(std::string message) {
  if (message.find("too finely divided") != std::string::npos ||
      message.find("primitives together exceed") != std::string::npos)
    message += " (the page's limit, a browser tab's: phong render allows " +
               std::to_string(static_cast<long long>((message.find("together") != std::string::npos ? 2 : 1) *
                                                     phong::SceneLimits{}.maxPrimitiveQuads)) +  // scene_io.h
               " quads)";
  return message;
}

class Session {
 public:
  // Takes `json` (a scene file's text; `path` is its name in messages and the base of its mesh paths, in
  // the module's file system) as the scene, drawn by the next render(). "" or the error.
  std::string load(const std::string& json, const std::string& path) {
    return attempt([&] {
      phong::Scene scene;
      std::string text = phong::editSceneJson(json, path, {}, &scene, webLimits());
      adopt(std::move(text), path, std::move(scene));
    });
  }

  // One edit by key path (phong/scene_edit.h: `materials.plastic.shininess`, `lights[0].position`,
  // `shading`...), `value` as JSON or a bare string. "" or the error (the scene unchanged).
  std::string set(const std::string& key, const std::string& value) {
    return attempt([&] {
      phong::Scene scene;
      std::string text = phong::editSceneJson(json_, path_, {{key, value}}, &scene, webLimits());
      adopt(std::move(text), path_, std::move(scene));
    });
  }

  std::string json() const { return json_; }
  std::string path() const { return path_; }
  int width() const { return scene_ ? scene_->image.width : 0; }
  int height() const { return scene_ ? scene_->image.height : 0; }
  bool hasCamera() const { return scene_ && scene_->camera.specified; }

  // The camera the frame is drawn with, as a scene file's `camera` value: the scene's own, or the framing
  // one when it has none (so that orbiting can start from what is shown).
  std::string cameraJson() const {
    if (!scene_) return "null";
    phong::CameraSettings c = scene_->camera;
    if (!c.specified)
      c = phong::framingCamera(phong::sceneBounds(*scene_), {0.0f, 0.0f, 1.0f}, 45.0f,
                               static_cast<float>(width()) / static_cast<float>(height()));
    auto v = [](const glm::vec3& p) {
      return "[" + std::to_string(p.x) + ", " + std::to_string(p.y) + ", " + std::to_string(p.z) + "]";
    };
    return "{\"position\": " + v(c.position) + ", \"target\": " + v(c.target) + ", \"up\": " + v(c.up) +
           ", \"fovy\": " + std::to_string(c.fovy) + ", \"near\": " + std::to_string(c.near) +
           ", \"far\": " + std::to_string(c.far) + "}";
  }

  // Draws the scene; returns the error ("" when drawn). The pixels are then rgba().
  std::string render() {
    return attempt([&] {
      if (!renderer_) throw phong::Error(phong::ErrorCode::Usage, "", "", "no scene loaded");
      rgb_.resize(static_cast<std::size_t>(width()) * height() * 3);
      renderer_->renderInto(rgb_);
      toRgba(rgb_, rgba_);
    });
  }
  // The last frame, RGBA, row 0 at the top: a view of the module's memory, valid until the next call.
  val rgba() const { return bytesView(rgba_); }

  // The scene with one more edit (the scene kept as it is), drawn into variantRgba(): flat | Gouraud |
  // Phong side by side are three of these. "" or the error.
  std::string renderVariant(const std::string& key, const std::string& value) {
    return attempt([&] {
      phong::Scene scene;
      phong::editSceneJson(json_, path_, {{key, value}}, &scene, webLimits());
      if (!variantRenderer_)
        variantRenderer_ = std::make_unique<phong::Renderer>(scene, webOptions());
      else
        variantRenderer_->update(scene);
      std::vector<std::uint8_t> rgb(static_cast<std::size_t>(scene.image.width) * scene.image.height * 3);
      variantRenderer_->renderInto(rgb);
      toRgba(rgb, variantRgba_);
    });
  }
  val variantRgba() const { return bytesView(variantRgba_); }

  // One term or geometry image (phong/aov.h: "ambient", "diffuse", "specular", "emission", "normal",
  // "depth", ...) as aovImage draws it, into variantRgba(). "" or the error.
  std::string renderTerm(const std::string& name) {
    return attempt([&] {
      const std::optional<phong::Aov> aov = phong::aovFromName(name);
      if (!aov) throw phong::Error(phong::ErrorCode::Usage, "", "", "unknown image '" + name + "' (" + phong::aovNameList() + ")");
      if (!aovs_) aovs_ = phong::renderAovs(loaded());
      toRgba(phong::aovImage(*aovs_, *aov).rgb, variantRgba_);
    });
  }

  // `phong explain --json` and the text form for pixel (x, y), or {"error": ...}.
  std::string explainJson(int x, int y) const {
    std::string out;
    const std::string error = attempt([&] { out = phong::explanationJson(phong::explainPixel(loaded(), x, y)); });
    return error.empty() ? out : "{\"error\": " + quoted(error) + "}";
  }
  std::string explainText(int x, int y) const {
    std::string out;
    const std::string error = attempt([&] { out = phong::explanationText(phong::explainPixel(loaded(), x, y)); });
    return error.empty() ? out : error;
  }

  // The last frame as the PNG file `phong render -o` writes (the library's own encoder), as bytes.
  val png() {
    const std::string error = attempt([&] {
      phong::Image image;
      image.width = width();
      image.height = height();
      image.rgb = rgb_;
      phong::writePng("/tmp/frame.png", image);
      std::ifstream in("/tmp/frame.png", std::ios::binary);
      png_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    });
    if (!error.empty()) png_.clear();
    return bytesView(png_);
  }

  // Where world point p lands in the image: "[x, y]" in pixels (row 0 at the top), or "null" behind the eye.
  std::string project(float x, float y, float z) const {
    if (!renderer_) return "null";
    const glm::vec4 clip = renderer_->camera().clipFromWorld * glm::vec4(x, y, z, 1.0f);
    if (!(clip.w > 0.0f)) return "null";
    const float px = (clip.x / clip.w + 1.0f) * 0.5f * static_cast<float>(width());
    const float py = (1.0f - clip.y / clip.w) * 0.5f * static_cast<float>(height());
    return "[" + std::to_string(px) + ", " + std::to_string(py) + "]";
  }

  // The world point under pixel (px, py) (continuous, as project() gives it) on the plane through world point
  // `at` parallel to the image plane: where a light dragged on the image goes (web/lights-drag.js), so that
  // it stays under the pointer. "[x, y, z]", or "null" when `at` is behind the eye. The point keeps `at`'s
  // clip z and w (both depend on the view depth alone), so only x and y are unprojected; in double, since
  // clipFromWorld's inverse loses digits in float.
  std::string unproject(float px, float py, float x, float y, float z) const {
    if (!renderer_) return "null";
    const glm::dmat4 clipFromWorld(renderer_->camera().clipFromWorld);
    const glm::dvec4 clip = clipFromWorld * glm::dvec4(x, y, z, 1.0);
    if (!(clip.w > 0.0)) return "null";
    const double ndcX = 2.0 * px / width() - 1.0, ndcY = 1.0 - 2.0 * py / height();
    const glm::dvec4 p = glm::inverse(clipFromWorld) * glm::dvec4(ndcX * clip.w, ndcY * clip.w, clip.z, clip.w);
    auto num = [](double v) {
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "%.9g", v);
      return std::string(buffer);
    };
    return "[" + num(p.x / p.w) + ", " + num(p.y / p.w) + ", " + num(p.z / p.w) + "]";
  }

  // The scene `phong render MESH` draws for a mesh file (sceneForMeshFile: framed, three-point lit, the file's
  // materials), as a scene file's text to be saved at `savePath`: {"json": text} or {"error": message}.
  std::string meshSceneJson(const std::string& meshPath, const std::string& savePath) const {
    std::string text;
    const std::string error = attempt([&] { text = phong::sceneToJson(phong::sceneForMeshFile(meshPath), savePath); });
    return error.empty() ? "{\"json\": " + quoted(text) + "}" : "{\"error\": " + quoted(error) + "}";
  }

  // What loading the scene dropped or repaired, one line each.
  std::string warnings() const {
    std::string out;
    if (scene_)
      for (const std::string& w : scene_->warnings) out += w + "\n";
    return out;
  }

 private:
  const phong::Scene& loaded() const {
    if (!scene_) throw phong::Error(phong::ErrorCode::Usage, "", "", "no scene loaded");
    return *scene_;
  }

  template <class F>
  static std::string attempt(F&& f) {
    try {
      f();
      return "";
    } catch (const std::bad_alloc&) {
      return "out of memory";
    } catch (const std::exception& e) {
      return withPageLimit(e.what());
    }
  }

  // A JSON string.
  static std::string quoted(const std::string& s) {
    std::string q = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') {
        q += '\\';
        q += c;
      } else if (c == '\n') {
        q += "\\n";
      } else if (static_cast<unsigned char>(c) < 0x20) {
        static constexpr char kHex[] = "0123456789abcdef";
        q += "\\u00";
        q += kHex[(c >> 4) & 0xF];
        q += kHex[c & 0xF];
      } else {
        q += c;
      }
    }
    return q + "\"";
  }

  // The scene replaces the current one once the Renderer has accepted it (it throws for a scene it cannot
  // draw, and keeps the previous one). Every edit is parsed again, which builds every primitive again: an
  // object whose primitive is written as before keeps the meshes already built (the same source gives the
  // same mesh), so that an edit of the camera alone moves the camera and nothing else (Renderer::setCamera),
  // and any other edit prepares the scene once (Renderer::setScene: parseScene has checked it, where
  // Renderer::update would write and parse it again: ~2 ms a frame here). Mesh files are read again, from
  // the copy the page's worker parsed (phong::preloadMeshFile; a file dropped again is parsed again).
  void adopt(std::string text, const std::string& path, phong::Scene scene) {
    if (!renderer_) {
      renderer_ = std::make_unique<phong::Renderer>(scene, webOptions());
    } else {
      for (std::size_t i = 0; i < scene.objects.size() && i < scene_->objects.size(); ++i) {
        phong::Object& now = scene.objects[i];
        const phong::Object& before = scene_->objects[i];
        if (now.source.file.empty() && !now.source.empty() && now.source == before.source &&
            now.parts.size() == before.parts.size())
          for (std::size_t k = 0; k < now.parts.size(); ++k) now.parts[k].mesh = before.parts[k].mesh;
      }
      phong::Scene cameraAsBefore = scene;
      cameraAsBefore.camera = scene_->camera;
      if (!(cameraAsBefore == *scene_))
        renderer_->setScene(scene);
      else if (!(scene.camera == scene_->camera))
        renderer_->setCamera(scene.camera);
    }
    json_ = std::move(text);
    path_ = path;
    scene_ = std::move(scene);
    aovs_.reset();
  }

  std::string json_, path_;
  std::optional<phong::Scene> scene_;
  std::unique_ptr<phong::Renderer> renderer_, variantRenderer_;
  std::optional<phong::AovBuffers> aovs_;
  std::vector<std::uint8_t> rgb_, rgba_, variantRgba_, png_;
};

// ---- mesh files parsed in the worker (web/parse-worker.js; docs/web.md, "Files") ---------------------------
// The worker is a second instance of this module: it reads a mesh file with loadMeshFile and sends the
// MeshFile to the page as bytes, in the wire format of the native loader's importer child (src/io/mesh_wire.h:
// both ends are the same program, so the same layout); the page preloads it (phong/mesh_io.h), and every
// scene naming the file then gets it without parsing it on the page's thread.

// The worker's side: {bytes: Uint8Array} (a copy, transferable), or {error: message} as loadMeshFile says it.
// With a `savePath`, also {sceneJson}: the scene `phong render MESH` draws for it (Session::meshSceneJson), made
// here from the MeshFile just read, so that the page has nothing left to parse or frame — unless the mesh has
// texture maps, which only the page can decode (then no sceneJson: the page makes it).
val parseMeshFile(const std::string& path, const std::string& savePath) {
  val out = val::object();
  try {
    phong::MeshFile file = phong::loadMeshFile(path);
    const std::string wire = phong::io::encodeMeshAnswer(file);
    out.set("bytes", val(emscripten::typed_memory_view(wire.size(), reinterpret_cast<const std::uint8_t*>(wire.data())))
                         .call<val>("slice"));
    // Kept preloaded here too, as the page keeps it: the scene naming it, checked next (parseSceneFile), does
    // not parse it again. The page tells the worker when it lets the file go (parse-worker.js, "forget").
    phong::preloadMeshFile(path, std::move(file));
    if (!savePath.empty()) {
      try {
        out.set("sceneJson", phong::sceneToJson(phong::sceneForMeshFile(path), savePath));
      } catch (const std::exception&) {
        // Its textures are the page's (the worker has no images, and no browser decoding): the page makes the
        // scene itself, and says what is wrong if anything is.
      }
    }
  } catch (const std::bad_alloc&) {
    out = val::object();
    out.set("error", path + ": out of memory");
  } catch (const std::exception& e) {
    out = val::object();
    out.set("error", std::string(e.what()));
  }
  return out;
}

// A scene file checked in the worker before the page takes it (docs/web.md, "Files"): `text` parsed as the page
// would parse it (parseScene with the page's limits: every primitive built, every mesh file read), so that a
// scene the page cannot take — malformed, too finely divided, naming a broken or missing file — is refused
// here and never reaches the page's thread. `meshList`: the mesh files (one path a line) the page has not
// preloaded; each is read here first, kept preloaded here, and sent back as bytes for the page to preload, so
// that neither side reads it again. {meshes: [{path, bytes}]}, or {error: message} (then nothing is kept).
// PNG and JPEG maps are not decoded here (only the page can: browser_images.cpp, acceptUndecodedImages).
val parseSceneFile(const std::string& text, const std::string& path, const std::string& meshList) {
  val out = val::object();
  std::vector<std::string> loaded;
  try {
    val meshes = val::array();
    std::istringstream lines(meshList);
    for (std::string mesh; std::getline(lines, mesh);) {
      struct stat st;
      if (mesh.empty() || ::stat(mesh.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;  // parseScene says so
      phong::MeshFile file = phong::loadMeshFile(mesh);
      const std::string wire = phong::io::encodeMeshAnswer(file);
      val m = val::object();
      m.set("path", mesh);
      m.set("bytes", val(emscripten::typed_memory_view(wire.size(), reinterpret_cast<const std::uint8_t*>(wire.data())))
                         .call<val>("slice"));
      meshes.call<void>("push", m);
      phong::preloadMeshFile(mesh, std::move(file));
      loaded.push_back(mesh);
    }
    phong::parseScene(text, path, webLimits());
    out.set("meshes", meshes);
  } catch (const std::bad_alloc&) {
    out = val::object();
    out.set("error", path + ": out of memory");
  } catch (const std::exception& e) {
    out = val::object();
    out.set("error", withPageLimit(e.what()));
  }
  if (out["error"].isString())
    for (const std::string& mesh : loaded) phong::forgetPreloadedMeshFile(mesh);
  return out;
}

// The page's side: the worker's bytes for `path`, preloaded. "" or the error.
std::string preloadMeshFile(const std::string& path, const std::string& wire) {
  try {
    phong::preloadMeshFile(path, phong::io::decodeMeshAnswer(wire, path));
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

// The lighting models as the library lists them (phong/lighting_models.h), as JSON for the panel: it offers
// every model and each one's parameters from this, never from a list of its own.
std::string quoted(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      out += b;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string number(float v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

std::string lightingModelsJson() {
  std::string out = "[";
  for (const phong::LightingModelInfo& m : phong::lightingModels()) {
    if (out.size() > 1) out += ",";
    out += "{\"name\":" + quoted(m.name) + ",\"title\":" + quoted(m.title) + ",\"diffuse\":" + quoted(m.diffuse) +
           ",\"specular\":" + quoted(m.specular) + ",\"parameters\":[";
    for (std::size_t i = 0; i < m.parameters.size(); ++i) {
      const phong::LightingModelParameter& p = m.parameters[i];
      out += std::string(i ? "," : "") + "{\"name\":" + quoted(p.name) + ",\"default\":" + number(p.defaultValue) +
             ",\"min\":" + number(p.min) + ",\"max\":" + number(p.max) + ",\"integer\":" +
             (p.integer ? "true" : "false") + ",\"meaning\":" + quoted(p.meaning) + "}";
    }
    out += "],\"quantities\":[";
    for (std::size_t i = 0; i < m.quantities.size(); ++i)
      out += std::string(i ? "," : "") + "{\"name\":" + quoted(m.quantities[i].name) + ",\"formula\":" +
             quoted(m.quantities[i].formula) + "}";
    out += "]}";
  }
  return out + "]";
}

}  // namespace

EMSCRIPTEN_BINDINGS(phong_web) {
  // Emscripten starts a program with the umask 0777, so every file it creates (writePng's: 0666 & ~umask) has
  // mode 0 and cannot be opened again in its own file system; a process started from a shell has 022.
  ::umask(022);
  emscripten::class_<Session>("Session")
      .constructor<>()
      .function("load", &Session::load)
      .function("set", &Session::set)
      .function("json", &Session::json)
      .function("path", &Session::path)
      .function("width", &Session::width)
      .function("height", &Session::height)
      .function("hasCamera", &Session::hasCamera)
      .function("cameraJson", &Session::cameraJson)
      .function("render", &Session::render)
      .function("rgba", &Session::rgba)
      .function("renderVariant", &Session::renderVariant)
      .function("renderTerm", &Session::renderTerm)
      .function("variantRgba", &Session::variantRgba)
      .function("explainJson", &Session::explainJson)
      .function("explainText", &Session::explainText)
      .function("png", &Session::png)
      .function("project", &Session::project)
      .function("unproject", &Session::unproject)
      .function("meshSceneJson", &Session::meshSceneJson)
      .function("warnings", &Session::warnings);
  emscripten::function("simdTarget", emscripten::optional_override([] { return std::string(phong::simdTargetName(phong::bestSimdTarget())); }));
  emscripten::function("parseMeshFile", &parseMeshFile);
  emscripten::function("parseSceneFile", &parseSceneFile);
  emscripten::function("preloadMeshFile", &preloadMeshFile);
  emscripten::function("forgetPreloadedMeshFile", emscripten::optional_override([](const std::string& path) { phong::forgetPreloadedMeshFile(path); }));
  emscripten::function("lightingModelsJson", &lightingModelsJson);
  emscripten::function("demoSceneJson", emscripten::optional_override([] { return std::string(phong::demoSceneJson()); }));
}
