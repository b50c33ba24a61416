// The viewer's document, frames, input and scripted sessions (viewer.h).
#include "viewer.h"

#include "phong/names.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <imgui.h>

#include "camera_control.h"
#include "phong/error.h"
#include "phong/scene_edit.h"
#include "phong/scene_io.h"
#include "phong/scene_writer.h"
#include "phong/timing.h"

namespace phong::view {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// A frame that takes longer than this is drawn at half resolution while the user drags (progressive mode).
constexpr double kFrameBudgetMs = 1000.0 / 30.0;
// An edited scene's pixel is explained again once nothing has changed for this long.
constexpr double kExplainDelayMs = 150.0;
// A press that moves less than this (pixels) before its release is a click, not a drag.
constexpr int kClickSlop = 3;

struct ModeName {
  ViewMode mode;
  const char* name;
};
constexpr ModeName kModes[] = {
    {ViewMode::Beauty, "beauty"},     {ViewMode::Ambient, "ambient"}, {ViewMode::Diffuse, "diffuse"},
    {ViewMode::Specular, "specular"}, {ViewMode::Emission, "emission"}, {ViewMode::Normal, "normal"},
    {ViewMode::Depth, "depth"},       {ViewMode::Split, "split"},     {ViewMode::Wipe, "wipe"},
};

std::optional<Aov> aovOf(ViewMode mode) {
  switch (mode) {
    case ViewMode::Ambient: return Aov::Ambient;
    case ViewMode::Diffuse: return Aov::Diffuse;
    case ViewMode::Specular: return Aov::Specular;
    case ViewMode::Emission: return Aov::Emission;
    case ViewMode::Normal: return Aov::Normal;
    case ViewMode::Depth: return Aov::Depth;
    default: return std::nullopt;
  }
}

// Copies columns [x0, x1) of `from` into `to` (same size).
void copyColumns(const Image& from, Image& to, int x0, int x1) {
  x0 = std::clamp(x0, 0, from.width);
  x1 = std::clamp(x1, 0, from.width);
  if (x1 <= x0) return;
  for (int y = 0; y < from.height; ++y)
    std::copy_n(from.pixel(x0, y), static_cast<std::size_t>(x1 - x0) * 3, to.pixel(x0, y));
}

int toInt(const ScriptStep& step, std::size_t i) {
  try {
    std::size_t used = 0;
    const int v = std::stoi(step.args.at(i), &used);
    if (used == step.args[i].size()) return v;
  } catch (const std::exception&) {
  }
  throw Error(ErrorCode::Usage, "", "", "'" + step.args.at(i) + "' is not an integer");
}

float toFloat(const ScriptStep& step, std::size_t i) {
  try {
    std::size_t used = 0;
    const float v = std::stof(step.args.at(i), &used);
    if (used == step.args[i].size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw Error(ErrorCode::Usage, "", "", "'" + step.args.at(i) + "' is not a number");
}

bool onOff(const ScriptStep& step) {
  if (step.args[0] == "on") return true;
  if (step.args[0] == "off") return false;
  throw Error(ErrorCode::Usage, "", "", "expected on or off, got '" + step.args[0] + "'");
}

}  // namespace

const char* viewModeName(ViewMode mode) {
  for (const ModeName& m : kModes)
    if (m.mode == mode) return m.name;
  return "beauty";
}

std::optional<ViewMode> viewModeFromName(const std::string& name) {
  for (const ModeName& m : kModes)
    if (name == m.name) return m.mode;
  return std::nullopt;
}

// ---- the document ---------------------------------------------------------------------------------------

App::App(ViewerOptions options) : options_(std::move(options)) {
  Scene scene = options_.input.empty() ? demoScene() : loadSceneOrMesh(options_.input, SceneLimits{options_.maxImageSide});
  viewWidth_ = options_.viewWidth > 0 ? options_.viewWidth : scene.image.width;
  viewHeight_ = options_.viewHeight > 0 ? options_.viewHeight : scene.image.height;
  if (!options_.script.empty()) script_ = loadScript(options_.script);
  RenderOptions renderOptions;
  renderOptions.threads = options_.threads;
  scene.image.width = viewWidth_;
  scene.image.height = viewHeight_;
  renderer_ = std::make_unique<Renderer>(Scene{}, renderOptions);  // one for the viewer's lifetime; adopt prepares
  adopt(std::move(scene));
}

App::~App() = default;

void App::adopt(Scene scene) {
  scene.image.width = viewWidth_;
  scene.image.height = viewHeight_;
  renderer_->setScene(withPreparedNormals(scene));  // throws before anything changes for a scene it cannot draw
  rendererVersion_ = version_ + 1;
  scene_ = std::move(scene);
  pruneNormals();
  loadedCamera_ = scene_.camera;
  wipeX_ = viewWidth_ / 2;
  picked_.reset();
  explanation_.reset();
  const std::string source = scene_.sourcePath;
  const fs::path stem = fs::path(source).stem();
  saveField_ = (stem.empty() || source.front() == '<' ? std::string("scene") : stem.string()) + "-view.json";
  if (openField_.empty()) openField_ = options_.input;
  if (window_) window_->setTitle("phong-view - " + (source.empty() ? std::string("scene") : source));
  for (const std::string& warning : scene_.warnings) std::fprintf(stderr, "phong-view: warning: %s\n", warning.c_str());
  changed();
}

void App::open(const std::string& path) {
  try {
    adopt(loadSceneOrMesh(path, SceneLimits{options_.maxImageSide}));
    openField_ = path;
    mapFields_.clear();
    status_ = "opened " + path;
    statusIsError_ = false;
  } catch (const Error& e) {
    status_ = e.what();
    statusIsError_ = true;
  }
}

void App::save(const std::string& path) {
  saveSceneFile(scene_, path);
  status_ = "saved " + path;
  statusIsError_ = false;
}

void App::screenshot(const std::string& path) {
  pendingScreenshot_ = path;  // taken once this frame is drawn
}

void App::changed() {
  ++version_;
  frameDirty_ = true;
  explanationStale_ = picked_.has_value();
  lastChange_ = Clock::now();
  bounds_ = sceneBounds(scene_);
  camera_ = resolveCamera(scene_);
}

bool App::accept(const Scene& before) {
  try {
    // The parser's rules for every value the panel can set, on the scene as it would be saved, with each
    // object's mesh replaced by a cube so that no file is read.
    Scene settings = scene_;
    for (Object& object : settings.objects) object.source = {R"({"primitive": "cube"})", ""};
    parseScene(sceneToJson(settings, "edit.json"), "edit", SceneLimits{options_.maxImageSide});
    renderer_->setScene(withPreparedNormals(scene_));  // and the renderer's (normals "file" without normals)
    rendererVersion_ = version_ + 1;
    changed();
    return true;
  } catch (const Error& e) {
    scene_ = before;
    status_ = e.message().empty() ? e.what() : (e.where().empty() ? "" : e.where() + ": ") + e.message();
    statusIsError_ = true;
    return false;
  }
}

bool App::sameSettings(const Scene& b) const {
  const Scene& a = scene_;
  const auto sameCamera = [](const CameraSettings& x, const CameraSettings& y) {
    return x.specified == y.specified && x.position == y.position && x.target == y.target && x.up == y.up &&
           x.projection == y.projection && x.fovy == y.fovy && x.height == y.height && x.near == y.near &&
           x.far == y.far;
  };
  const auto sameLight = [](const Light& x, const Light& y) {
    return x.type == y.type && x.position == y.position && x.direction == y.direction &&
           x.spotDirection == y.spotDirection && x.spotCutoff == y.spotCutoff && x.spotExponent == y.spotExponent &&
           x.ambient == y.ambient && x.diffuse == y.diffuse && x.specular == y.specular &&
           x.constantAttenuation == y.constantAttenuation && x.linearAttenuation == y.linearAttenuation &&
           x.quadraticAttenuation == y.quadraticAttenuation;
  };
  const auto sameMaterial = [](const Material& x, const Material& y) {
    return x.ambient == y.ambient && x.diffuse == y.diffuse && x.specular == y.specular &&
           x.emission == y.emission && x.shininess == y.shininess && x.diffuseMap == y.diffuseMap &&
           x.ambientMap == y.ambientMap && x.specularMap == y.specularMap && x.emissionMap == y.emissionMap &&
           x.textureWrap == y.textureWrap && x.textureFilter == y.textureFilter && x.parameters == y.parameters;
  };
  const auto sameObject = [](const Object& x, const Object& y) {
    return x.transform.scale == y.transform.scale && x.transform.rotateDegrees == y.transform.rotateDegrees &&
           x.transform.translate == y.transform.translate && x.shading == y.shading && x.lighting == y.lighting &&
           x.normals == y.normals;
  };
  return a.image.width == b.image.width && a.image.height == b.image.height &&
         a.image.background == b.image.background && sameCamera(a.camera, b.camera) &&
         a.render == b.render && a.globalAmbient == b.globalAmbient &&
         std::equal(a.lights.begin(), a.lights.end(), b.lights.begin(), b.lights.end(), sameLight) &&
         std::equal(a.materials.begin(), a.materials.end(), b.materials.begin(), b.materials.end(), sameMaterial) &&
         std::equal(a.objects.begin(), a.objects.end(), b.objects.begin(), b.objects.end(), sameObject);
}

void App::resizeView(int width, int height) {
  width = std::max(width, 16);
  height = std::max(height, 16);
  if (width == viewWidth_ && height == viewHeight_) return;
  viewWidth_ = width;
  viewHeight_ = height;
  scene_.image.width = width;
  scene_.image.height = height;
  wipeX_ = std::min(wipeX_, width - 1);
  picked_.reset();
  explanation_.reset();
  changed();
}

CameraSettings& App::cameraForEditing() {
  if (!scene_.camera.specified) scene_.camera = explicitCamera(scene_, camera_);
  return scene_.camera;
}

void App::resetCamera() {
  scene_.camera = loadedCamera_;
  changed();
}

void App::frameAllObjects() {
  frameAll(cameraForEditing(), bounds_, float(viewWidth_) / float(viewHeight_));
  changed();
}

void App::addLight() {
  // A white point light above and in front of the scene, outside its bounding sphere.
  Light light;
  const glm::vec3 centre = bounds_.empty() ? glm::vec3(0.0f) : 0.5f * (bounds_.min + bounds_.max);
  const float radius = bounds_.empty() ? 1.0f : std::max(0.5f * glm::length(bounds_.max - bounds_.min), 1e-3f);
  light.position = centre + radius * glm::normalize(glm::normalize(camera_.backwardWorld) + glm::vec3(0, 1, 0)) * 2.0f;
  scene_.lights.push_back(light);
  changed();
}

void App::removeLight(int index) {
  if (index < 0 || index >= static_cast<int>(scene_.lights.size())) return;
  scene_.lights.erase(scene_.lights.begin() + index);
  changed();
}

// ---- frames ---------------------------------------------------------------------------------------------

bool App::interacting() const {
  return drag_ == Drag::Orbit || drag_ == Drag::Pan || drag_ == Drag::Light || ImGui::IsAnyItemActive();
}

// Renderer::setScene generates the vertex normals of every mesh that has none on each call. A camera move
// does not call it (Renderer::update moves the camera alone), but a light dragged or a material edited does,
// every frame: for a scan, a large part of the frame (docs/performance.md, "The viewer's prepared normals").
// So the renderer is given meshes that carry the normals resolveVertexNormals makes for their mode (the
// very ones it would generate, made once) with the normal mode `file`: the same pixels, without the
// per-frame cost. The document, and with it what is saved, explained and drawn as terms, keeps the meshes
// as loaded.
Scene App::withPreparedNormals(const Scene& scene) {
  Scene prepared = scene;
  for (Object& object : prepared.objects) {
    const NormalMode mode = object.normals.value_or(scene.render.normals);
    if (mode == NormalMode::File) continue;  // as it is, with the renderer's error for a mesh without them
    for (MeshPart& part : object.parts) {
      if (mode == NormalMode::Auto && part.mesh->hasNormals()) continue;  // the file's, as `file` takes them
      PreparedMesh& entry = normals_[{part.mesh.get(), mode}];
      if (!entry.withNormals) {
        Mesh copy = *part.mesh;
        copy.normals = resolveVertexNormals(*part.mesh, mode);
        entry = PreparedMesh{part.mesh, std::make_shared<const Mesh>(std::move(copy))};
      }
      part.mesh = entry.withNormals;
    }
    object.normals = NormalMode::File;
  }
  return prepared;
}

void App::pruneNormals() {
  // Meshes only the cache still holds belong to scenes no longer open.
  std::erase_if(normals_, [](const auto& entry) { return entry.second.source.use_count() == 1; });
}

Scene App::variantWithShading(const Scene& scene, Shading shading) const {
  Scene variant = scene;
  setForEveryObject(variant, shading);  // as `phong render --shading` does
  return variant;
}

const Scene& App::sceneShownAt(int x, Scene& storage) const {
  if (mode_ == ViewMode::Split) {
    const Shading thirds[] = {Shading::Flat, Shading::Gouraud, Shading::Phong};
    // The thirds' edges as produceFrame cuts them.
    storage = variantWithShading(scene_, thirds[x < viewWidth_ / 3 ? 0 : x < 2 * viewWidth_ / 3 ? 1 : 2]);
    return storage;
  }
  if (mode_ == ViewMode::Wipe) {
    storage = variantWithShading(scene_, x < wipeX_ ? wipeLeft_ : wipeRight_);
    return storage;
  }
  return scene_;
}

void App::produceFrame() {
  if (!frameDirty_) return;
  const auto t0 = Clock::now();
  prepareMs_ = 0;
  // Progressive: while the user drags and a full frame is too slow, half the pixels in each direction.
  const bool reduce = progressive_ && benchLeft_ == 0 && interacting() && fullRenderMs_ > kFrameBudgetMs;
  Scene reducedScene;
  const Scene* scene = &scene_;
  if (reduce) {
    reducedScene = scene_;
    reducedScene.image.width = std::max(1, viewWidth_ / 2);
    reducedScene.image.height = std::max(1, viewHeight_ / 2);
    scene = &reducedScene;
  }
  try {
    if (const std::optional<Aov> aov = aovOf(mode_)) {
      if (!aovs_ || aovsVersion_ != version_ || aovs_->width != scene->image.width) {
        aovs_ = renderAovs(*scene);
        aovsVersion_ = version_;
      }
      composite_ = aovImage(*aovs_, *aov);
      shown_ = &composite_;
    } else if (mode_ == ViewMode::Beauty) {
      const auto tPrepare = Clock::now();
      // Only what differs from the renderer's scene is prepared (Renderer::update): a camera move, the
      // camera alone.
      if (reduce || rendererVersion_ != version_) renderer_->update(withPreparedNormals(*scene));
      prepareMs_ = msSince(tPrepare);
      rendererVersion_ = reduce ? ~0ull : version_;
      shown_ = &renderer_->render();
      stats_ = renderer_->stats();
    } else {
      // Split: flat | Gouraud | Phong in thirds; wipe: two shadings either side of the divider.
      const int w = scene->image.width;
      const bool split = mode_ == ViewMode::Split;
      const Shading shadings[3] = {split ? Shading::Flat : wipeLeft_, split ? Shading::Gouraud : wipeRight_,
                                   Shading::Phong};
      const int wipe = reduce ? wipeX_ / 2 : wipeX_;
      const int edges[4] = {0, split ? w / 3 : wipe, split ? 2 * w / 3 : w, w};
      composite_.resize(scene->image.width, scene->image.height);
      for (int part = 0; part < (split ? 3 : 2); ++part) {
        renderer_->setScene(withPreparedNormals(variantWithShading(*scene, shadings[part])));
        copyColumns(renderer_->render(), composite_, edges[part], edges[part + 1]);
      }
      rendererVersion_ = ~0ull;
      stats_ = renderer_->stats();
      shown_ = &composite_;
    }
  } catch (const Error& e) {
    // A scene the renderer refuses (accept() checks edits first, so only a script or a file brings one).
    status_ = e.what();
    statusIsError_ = true;
    frameDirty_ = false;
    return;
  }
  renderMs_ = msSince(t0);
  if (!reduce) fullRenderMs_ = renderMs_;
  reduced_ = reduce;
  uploadPending_ = true;
  frameDirty_ = false;
}

void App::pick(int x, int y) {
  if (x < 0 || y < 0 || x >= viewWidth_ || y >= viewHeight_) return;
  picked_ = {x, y};
  showPixelTab_ = true;
  explainPicked();
}

void App::explainPicked() {
  explanationStale_ = false;
  if (!picked_) return;
  try {
    Scene storage;
    explanation_ = explainPixel(sceneShownAt(picked_->first, storage), picked_->first, picked_->second);
    // The vectors are drawn about as long as the object is large (but short beside a large floor).
    const auto radius = [](const Bounds& b) { return b.empty() ? 1.0f : 0.5f * glm::length(b.max - b.min); };
    vectorLength_ = 0.15f * radius(bounds_);
    if (!explanation_->background && explanation_->object >= 0) {
      Scene one;
      one.objects = {scene_.objects[static_cast<std::size_t>(explanation_->object)]};
      vectorLength_ = std::min(vectorLength_, 0.6f * radius(sceneBounds(one)));
    }
  } catch (const Error& e) {
    explanation_.reset();
    status_ = e.what();
    statusIsError_ = true;
  }
}

// ---- input ----------------------------------------------------------------------------------------------

void App::handleEvent(const SDL_Event& event) {
  const ImGuiIO& io = ImGui::GetIO();
  switch (event.type) {
    case SDL_QUIT: quit_ = true; break;
    case SDL_WINDOWEVENT:
      if (event.window.event == SDL_WINDOWEVENT_SIZE_CHANGED)
        resizeView(window_->width() - kPanelWidth, window_->height());
      break;
    case SDL_DROPFILE:
      open(event.drop.file);
      SDL_free(event.drop.file);
      break;
    case SDL_MOUSEBUTTONDOWN:
      if (!io.WantCaptureMouse && event.button.x < viewWidth_)
        press(event.button.x, event.button.y, event.button.button, (SDL_GetModState() & KMOD_SHIFT) != 0);
      break;
    case SDL_MOUSEMOTION:
      if (drag_ != Drag::None) motion(event.motion.x, event.motion.y, event.motion.xrel, event.motion.yrel);
      break;
    case SDL_MOUSEBUTTONUP:
      if (drag_ != Drag::None) release(event.button.x, event.button.y);
      break;
    case SDL_MOUSEWHEEL:
      if (!io.WantCaptureMouse) {
        int x = 0, y = 0;
        SDL_GetMouseState(&x, &y);
        if (x < viewWidth_ && event.wheel.y != 0) {
          zoom(cameraForEditing(), static_cast<float>(event.wheel.y));
          changed();
        }
      }
      break;
    case SDL_KEYDOWN:
      if (!io.WantCaptureKeyboard) keyPressed(event.key.keysym.sym);
      break;
    default: break;
  }
}

void App::press(int x, int y, int button, bool shift) {
  pressX_ = x;
  pressY_ = y;
  SDL_CaptureMouse(SDL_TRUE);  // the drag goes on when the mouse leaves the window
  if (mode_ == ViewMode::Wipe && button == SDL_BUTTON_LEFT && std::abs(x - wipeX_) <= 4) {
    drag_ = Drag::Wipe;
  } else if (button == SDL_BUTTON_LEFT && (dragLight_ = lightHandleAt(x, y)) >= 0) {
    drag_ = Drag::Light;
  } else if (button == SDL_BUTTON_MIDDLE || button == SDL_BUTTON_RIGHT || (button == SDL_BUTTON_LEFT && shift)) {
    drag_ = Drag::Pan;
  } else if (button == SDL_BUTTON_LEFT) {
    drag_ = Drag::MaybeClick;
  }
}

void App::motion(int x, int y, int dx, int dy) {
  if (drag_ == Drag::MaybeClick && std::max(std::abs(x - pressX_), std::abs(y - pressY_)) > kClickSlop) {
    drag_ = Drag::Orbit;
    dx = x - pressX_;
    dy = y - pressY_;
  }
  switch (drag_) {
    case Drag::Orbit:
      orbit(cameraForEditing(), static_cast<float>(dx), static_cast<float>(dy));
      changed();
      break;
    case Drag::Pan:
      pan(cameraForEditing(), static_cast<float>(dx), static_cast<float>(dy), viewHeight_);
      changed();
      break;
    case Drag::Wipe:
      wipeX_ = std::clamp(x, 0, viewWidth_ - 1);
      frameDirty_ = true;
      break;
    case Drag::Light: {
      // In the plane through the light parallel to the image: keep its window depth, follow the mouse.
      Light& light = scene_.lights[static_cast<std::size_t>(dragLight_)];
      const glm::vec4 clip = camera_.clipFromWorld * glm::vec4(light.position, 1.0f);
      if (clip.w <= 0) break;
      const glm::vec4 ndc((2.0f * (static_cast<float>(x) + 0.5f)) / static_cast<float>(viewWidth_) - 1.0f,
                          1.0f - (2.0f * (static_cast<float>(y) + 0.5f)) / static_cast<float>(viewHeight_),
                          clip.z / clip.w, 1.0f);
      const glm::vec4 world = glm::inverse(camera_.clipFromWorld) * ndc;
      if (world.w != 0) light.position = glm::vec3(world) / world.w;
      changed();
      break;
    }
    default: break;
  }
}

void App::release(int x, int y) {
  SDL_CaptureMouse(SDL_FALSE);
  if (drag_ == Drag::MaybeClick) pick(x, y);
  drag_ = Drag::None;
  dragLight_ = -1;
}

void App::keyPressed(SDL_Keycode key) {
  switch (key) {
    case SDLK_r: resetCamera(); break;
    case SDLK_f: frameAllObjects(); break;
    case SDLK_s: {
      std::string path;
      do path = "phong-view-" + std::to_string(++screenshotCounter_) + ".png";
      while (fs::exists(path));
      screenshot(path);
      break;
    }
    default:
      if (key >= SDLK_1 && key <= SDLK_9) {
        mode_ = kModes[key - SDLK_1].mode;
        frameDirty_ = true;
        if (picked_) explainPicked();
      }
      break;
  }
}

// ---- the loop -------------------------------------------------------------------------------------------

int App::run() {
  window_ = std::make_unique<Window>("phong-view - " + scene_.sourcePath, viewWidth_ + kPanelWidth, viewHeight_);
  Clock::time_point lastFrameEnd = Clock::now();
  while (!quit_) {
    // Idle: wait for an event (the frame changes only through one); busy: just take what is queued.
    const bool busy = frameDirty_ || uploadPending_ || explanationStale_ || nextStep_ < script_.size() ||
                      benchLeft_ > 0 || waitFrames_ > 0 || frameNumber_ < 3;
    SDL_Event event;
    if (!busy && window_->nextEvent(event, 100)) handleEvent(event);
    const auto t0 = Clock::now();  // the frame's work, without the idle wait
    while (window_->nextEvent(event, 0)) handleEvent(event);

    if (benchLeft_ > 0) {
      orbit(cameraForEditing(), 2.0f, 0.0f);
      changed();
    } else {
      runScriptStep();
    }
    if (reduced_ && !interacting()) frameDirty_ = true;  // the full-resolution frame, now that all is still
    produceFrame();
    // The explanation re-runs the reference renderer: once the scene has been still for a moment, not on
    // every step of a drag or a wheel.
    if (explanationStale_ && !interacting() && msSince(lastChange_) > kExplainDelayMs) explainPicked();
    const auto tUpload = Clock::now();
    if (uploadPending_ && shown_) {
      window_->uploadFrame(*shown_);
      uploadPending_ = false;
    }
    uploadMs_ = msSince(tUpload);

    const auto tDraw = Clock::now();
    window_->beginFrame();
    drawOverlay();
    drawPanel();
    window_->render(viewWidth_, viewHeight_);
    if (!pendingScreenshot_.empty()) {
      const std::string path = std::exchange(pendingScreenshot_, std::string());
      try {
        writePng(path, window_->readPixels());
        status_ = "screenshot " + path;
        statusIsError_ = false;
        if (!script_.empty()) std::printf("%s\n", path.c_str());
      } catch (const Error& e) {
        status_ = e.what();
        statusIsError_ = true;
      }
    }
    window_->present();
    drawMs_ = msSince(tDraw);
    ++frameNumber_;
    loopMs_ = msSince(t0);
    if (benchLeft_ > 0) benchFrameDone(msSince(lastFrameEnd));  // the frame period, all included
    lastFrameEnd = Clock::now();
  }
  window_.reset();
  return exitCode_;
}

// ---- scripted sessions ----------------------------------------------------------------------------------

void App::runScriptStep() {
  if (nextStep_ >= script_.size() || frameNumber_ < 3) return;  // the first frames lay the panel out
  if (waitFrames_ > 0) {
    --waitFrames_;
    return;
  }
  const ScriptStep& step = script_[nextStep_++];
  if (explanationStale_) explainPicked();  // each step sees the explanation of the scene as it is
  try {
    runStep(step);
  } catch (const Error& e) {
    std::fprintf(stderr, "phong-view: %s:%d: %s: %s\n", options_.script.c_str(), step.line, step.command.c_str(),
                 e.what());
    exitCode_ = 1;
    quit_ = true;
  }
}

void App::runStep(const ScriptStep& step) {
  const std::string& c = step.command;
  if (c == "set") {
    // Through the scene file's JSON and the parser (scene_edit.h): the edit obeys the format's rules.
    const std::string& key = step.args[0];
    const std::string value = scriptValue(step.rest.substr(step.rest.find(key) + key.size()));
    const std::string path = scene_.sourcePath.empty() ? "scene.json" : scene_.sourcePath;
    Scene edited;
    editSceneJson(sceneToJson(scene_, path), path, {SceneEdit{key, value}}, &edited,
                  SceneLimits{options_.maxImageSide});
    edited.sourcePath = scene_.sourcePath;
    if (edited.image.width != viewWidth_ || edited.image.height != viewHeight_) {
      // The view follows the scene's size, as the window does.
      viewWidth_ = edited.image.width;
      viewHeight_ = edited.image.height;
      window_->resize(viewWidth_ + kPanelWidth, viewHeight_);
    }
    renderer_->setScene(withPreparedNormals(edited));
    scene_ = std::move(edited);
    pruneNormals();
    rendererVersion_ = version_ + 1;
    changed();
  } else if (c == "view") {
    const std::optional<ViewMode> mode = viewModeFromName(step.args[0]);
    if (!mode) throw Error(ErrorCode::Usage, "", "", "unknown view '" + step.args[0] + "'");
    mode_ = *mode;
    frameDirty_ = true;
    if (picked_) explainPicked();
  } else if (c == "wipe") {
    const std::optional<Shading> left = fromName<Shading>(step.args[0]),
                                 right = fromName<Shading>(step.args[1]);
    if (!left || !right) throw Error(ErrorCode::Usage, "", "", "expected flat, gouraud or phong");
    wipeLeft_ = *left;
    wipeRight_ = *right;
    if (step.args.size() > 2) wipeX_ = std::clamp(toInt(step, 2), 0, viewWidth_ - 1);
    frameDirty_ = true;
  } else if (c == "click") {
    const int x = toInt(step, 0), y = toInt(step, 1);
    if (x < 0 || y < 0 || x >= viewWidth_ || y >= viewHeight_)
      throw Error(ErrorCode::Usage, "", "", "pixel outside the " + std::to_string(viewWidth_) + "x" +
                                                std::to_string(viewHeight_) + " frame");
    pick(x, y);
  } else if (c == "explain") {
    if (!explanation_) throw Error(ErrorCode::Usage, "", "", "no pixel clicked yet");
    const std::string json = explanationJson(*explanation_);
    writeFileAtomic(step.args[0], std::vector<std::uint8_t>(json.begin(), json.end()));
  } else if (c == "orbit" || c == "pan") {
    const float dx = toFloat(step, 0), dy = toFloat(step, 1);
    if (c == "orbit")
      orbit(cameraForEditing(), dx, dy);
    else
      pan(cameraForEditing(), dx, dy, viewHeight_);
    changed();
  } else if (c == "drag") {
    const std::string& b = step.args[0];
    const int button = b == "left" || b == "shift-left" ? SDL_BUTTON_LEFT
                       : b == "middle"                  ? SDL_BUTTON_MIDDLE
                       : b == "right"                   ? SDL_BUTTON_RIGHT
                                                        : 0;
    if (button == 0) throw Error(ErrorCode::Usage, "", "", "expected left, middle, right or shift-left");
    const int x0 = toInt(step, 1), y0 = toInt(step, 2), x1 = toInt(step, 3), y1 = toInt(step, 4);
    // Through the same handlers as the window's events, in eight moves.
    press(x0, y0, button, b == "shift-left");
    int x = x0, y = y0;
    for (int i = 1; i <= 8; ++i) {
      const int nx = x0 + (x1 - x0) * i / 8, ny = y0 + (y1 - y0) * i / 8;
      motion(nx, ny, nx - x, ny - y);
      x = nx;
      y = ny;
    }
    release(x1, y1);
  } else if (c == "zoom") {
    zoom(cameraForEditing(), toFloat(step, 0));
    changed();
  } else if (c == "key") {
    const std::string& k = step.args[0];
    if (k.size() != 1 || std::string("RFSrfs").find(k[0]) == std::string::npos)
      throw Error(ErrorCode::Usage, "", "", "expected the key R, F or S");
    keyPressed(static_cast<SDL_Keycode>(std::tolower(static_cast<unsigned char>(k[0]))));
  } else if (c == "light") {
    if (step.args[0] == "add" && step.args.size() == 1)
      addLight();
    else if (step.args[0] == "remove" && step.args.size() == 2) {
      const int i = toInt(step, 1);
      if (i < 0 || i >= static_cast<int>(scene_.lights.size()))
        throw Error(ErrorCode::Usage, "", "", "no light " + std::to_string(i));
      removeLight(i);
    } else {
      throw Error(ErrorCode::Usage, "", "", "expected 'light add' or 'light remove I'");
    }
  } else if (c == "gizmos") {
    gizmos_ = onOff(step);
  } else if (c == "progressive") {
    progressive_ = onOff(step);
  } else if (c == "open") {
    adopt(loadSceneOrMesh(step.args[0], SceneLimits{options_.maxImageSide}));
  } else if (c == "save") {
    save(step.args[0]);
  } else if (c == "screenshot") {
    screenshot(step.args[0]);
  } else if (c == "bench") {
    benchTotal_ = benchLeft_ = std::max(1, toInt(step, 0));
    for (std::vector<double>& phase : benchMs_) phase.clear();
  } else if (c == "wait") {
    waitFrames_ = std::max(0, toInt(step, 0));
  } else if (c == "quit") {
    quit_ = true;
  }
}

void App::benchFrameDone(double ms) {
  const double phases[] = {ms, prepareMs_, renderMs_ - prepareMs_, uploadMs_, drawMs_};
  for (std::size_t i = 0; i < benchMs_.size(); ++i) benchMs_[i].push_back(phases[i]);
  if (--benchLeft_ > 0) return;
  const Timing frames = summarizeTimes(benchMs_[0]);
  const double frame = frames.median;
  const auto median = [&](int phase) { return summarizeTimes(benchMs_[phase]).median; };
  // The frame period and its parts: preparing the edited scene (Renderer::setScene), rendering, uploading
  // the texture, and the panel with the window's drawing and presentation (OpenGL through Mesa).
  std::printf("{\"frames\":%d,\"median_ms\":%.3f,\"fps\":%.1f,\"min_ms\":%.3f,\"max_ms\":%.3f,"
              "\"prepare_ms\":%.3f,\"render_ms\":%.3f,\"upload_ms\":%.3f,\"draw_ms\":%.3f,"
              "\"triangles\":%zu,\"lights\":%zu,\"width\":%d,\"height\":%d,\"view\":\"%s\"}\n",
              benchTotal_, frame, frame > 0 ? 1000.0 / frame : 0.0, frames.min, frames.max, median(1), median(2),
              median(3), median(4), renderer_->triangleCount(),
              scene_.lights.size(), viewWidth_, viewHeight_, viewModeName(mode_));
  std::fflush(stdout);
}

}  // namespace phong::view
