// phong-view: the interactive viewer (docs/viewer.md), as one App. A thin client of the library: the frame is a
// phong::Renderer's image (or renderAovs' term images, or several renders side by side), a clicked pixel
// is explained by explainPixel, and the scene is saved by saveSceneFile. The viewer itself only moves the
// camera, composes images and draws the panel and the gizmos.
//
// The frame is the scene's image: the scene's image size is the size of the view (the window without the
// panel), so what is shown, what `save` writes and what `phong render` draws from the saved file are the
// same pixels.
#pragma once

#include <array>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <SDL.h>

#include "phong/aov.h"
#include "phong/explain.h"
#include "phong/scene_io.h"
#include "phong/image.h"
#include "phong/render.h"
#include "phong/scene.h"
#include "script.h"
#include "window.h"

namespace phong::view {

enum class ViewMode { Beauty, Ambient, Diffuse, Specular, Emission, Normal, Depth, Split, Wipe };
const char* viewModeName(ViewMode mode);
std::optional<ViewMode> viewModeFromName(const std::string& name);

struct ViewerOptions {
  std::string input;                  // a scene (.json) or a mesh file; "" = the built-in demo
  int viewWidth = 0, viewHeight = 0;  // the frame's size; 0 = the scene's image size
  std::string script;                 // a scripted session (script.h), "" = interactive
  int threads = 0;                    // the tiled renderer's threads; 0 = one per core
  int maxImageSide = kDefaultMaxImageSide;  // bounds a loaded scene's image size (as phong's --max-image-side)
};

inline constexpr int kPanelWidth = 400;

class App {
 public:
  // Loads the input and the script; throws phong::Error for either, before any window opens.
  explicit App(ViewerOptions options);
  ~App();

  // Opens the window and runs until it is closed or the script quits. Returns the exit code: 0, or 1 when
  // a script step failed. Throws std::runtime_error when no window can be opened.
  int run();

 private:
  enum class Drag { None, MaybeClick, Orbit, Pan, Light, Wipe };

  // ---- the document (viewer.cpp) ----
  void adopt(Scene scene);              // a newly opened scene becomes the document
  void open(const std::string& path);   // errors go to the status line
  void save(const std::string& path);
  void screenshot(const std::string& path);
  // Everything that edits the scene calls this: the frame, the term images and the explanation are redone.
  void changed();
  // Checks an edited scene as the scene parser and the renderer would; on failure restores `before` and
  // shows the message. Returns whether the edit stands.
  bool accept(const Scene& before);
  bool sameSettings(const Scene& before) const;  // every value the panel edits equal in scene_ and `before`
  void resizeView(int width, int height);
  CameraSettings& cameraForEditing();  // the scene's camera, made explicit if it was automatic
  void resetCamera();
  void frameAllObjects();
  void addLight();
  void removeLight(int index);

  // ---- frames (viewer.cpp) ----
  bool interacting() const;
  Scene withPreparedNormals(const Scene& scene);
  void pruneNormals();
  void produceFrame();
  Scene variantWithShading(const Scene& scene, Shading shading) const;
  const Scene& sceneShownAt(int x, Scene& storage) const;  // the scene whose pixel the view shows at column x
  void pick(int x, int y);
  void explainPicked();

  // ---- input (viewer.cpp) ----
  void handleEvent(const SDL_Event& event);
  void press(int x, int y, int button, bool shift);
  void motion(int x, int y, int dx, int dy);
  void release(int x, int y);
  void keyPressed(SDL_Keycode key);

  // ---- drawing (panel.cpp, overlay.cpp) ----
  void drawOverlay();
  void drawPanel();
  void panelFile();
  void panelView();
  void panelRender();
  void panelCamera();
  void panelLights();
  void panelMaterials();
  void mapRow(const char* label, TextureMap& map, int id);
  void modelParameterSliders(Material& m);
  void panelObjects();
  void panelPixel();
  int lightHandleAt(int x, int y) const;  // the point or spot light whose handle is under (x, y), or −1

  // ---- scripted sessions (viewer.cpp) ----
  void runScriptStep();
  void runStep(const ScriptStep& step);
  void benchFrameDone(double ms);

  ViewerOptions options_;
  std::unique_ptr<Window> window_;
  std::unique_ptr<Renderer> renderer_;

  Scene scene_;                  // the document
  CameraSettings loadedCamera_;  // R resets to it
  CameraMatrices camera_;        // scene_'s, resolved: the gizmos project with it
  Bounds bounds_;
  std::uint64_t version_ = 0;          // bumped by every edit
  std::uint64_t rendererVersion_ = ~0ull;  // the version the renderer holds at full size, or ~0

  int viewWidth_ = 640, viewHeight_ = 480;
  ViewMode mode_ = ViewMode::Beauty;
  Shading wipeLeft_ = Shading::Gouraud, wipeRight_ = Shading::Phong;
  int wipeX_ = 320;
  bool gizmos_ = true, progressive_ = true;

  // Generated vertex normals by mesh and normal mode (withPreparedNormals): the mesh they were made for
  // (held, so that its address is not reused) and a copy of it that carries them.
  struct PreparedMesh {
    std::shared_ptr<const Mesh> source, withNormals;
  };
  std::map<std::pair<const Mesh*, NormalMode>, PreparedMesh> normals_;

  // The frame shown: `shown_` points at the renderer's image or at `composite_`.
  const Image* shown_ = nullptr;
  Image composite_;
  std::optional<AovBuffers> aovs_;
  std::uint64_t aovsVersion_ = 0;
  bool frameDirty_ = true, reduced_ = false, uploadPending_ = false;
  double renderMs_ = 0, fullRenderMs_ = 0, loopMs_ = 0;  // produceFrame (prepare included); the whole frame
  double prepareMs_ = 0, uploadMs_ = 0, drawMs_ = 0;     // Renderer::setScene; the texture; panel and window
  RenderStats stats_;

  std::optional<std::pair<int, int>> picked_;
  std::optional<PixelExplanation> explanation_;
  bool explanationStale_ = false;
  std::chrono::steady_clock::time_point lastChange_;
  bool showPixelTab_ = false;  // select the panel's Pixel tab on the next frame
  float vectorLength_ = 1.0f;  // of the drawn vectors, world units

  Drag drag_ = Drag::None;
  int dragLight_ = -1;
  int pressX_ = 0, pressY_ = 0;

  std::string status_;
  bool statusIsError_ = false;
  std::string openField_, saveField_;
  std::map<int, std::string> mapFields_;  // the materials' map path fields, by 4·material + map
  int screenshotCounter_ = 0;

  std::vector<ScriptStep> script_;
  std::size_t nextStep_ = 0;
  int waitFrames_ = 0, frameNumber_ = 0;
  int benchLeft_ = 0, benchTotal_ = 0;
  std::array<std::vector<double>, 5> benchMs_;  // per frame: period, prepare, render, upload, draw
  std::string pendingScreenshot_;
  bool quit_ = false;
  int exitCode_ = 0;
};

}  // namespace phong::view
