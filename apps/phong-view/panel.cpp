// The side panel (Dear ImGui): files, the frame's numbers and view modes, and every scene parameter:
// render settings, camera, global ambient, lights (added, removed, every glLight parameter), materials,
// objects; and the clicked pixel's explanation. Each widget edits the document (App::scene_) in place;
// an edit that the scene format or the renderer refuses is undone and its message shown (App::accept).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <imgui.h>
#include <imgui_stdlib.h>

#include "camera_control.h"
#include "phong/names.h"
#include "phong/error.h"
#include "phong/lighting_models.h"
#include "phong/scene_writer.h"
#include "viewer.h"

namespace phong::view {
namespace {

// The format's names of a setting (phong/names.h), as ImGui wants them (the names are string literals).
template <class E>
const char* label(E value) {
  return phong::nameOf(value).data();
}

template <class E>
bool combo(const char* title, E& value) {
  bool changed = false;
  if (ImGui::BeginCombo(title, label(value))) {
    for (const auto& [name, v] : EnumNames<E>::names)
      if (ImGui::Selectable(name.data(), v == value)) {
        changed = v != value;
        value = v;
      }
    ImGui::EndCombo();
  }
  return changed;
}

// An object's override: "(scene's)" for none.
template <class E>
bool overrideCombo(const char* title, std::optional<E>& value) {
  bool changed = false;
  if (ImGui::BeginCombo(title, value ? label(*value) : "(scene's)")) {
    if (ImGui::Selectable("(scene's)", !value)) {
      changed = value.has_value();
      value.reset();
    }
    for (const auto& [name, v] : EnumNames<E>::names)
      if (ImGui::Selectable(name.data(), value && *value == v)) {
        changed = !value || *value != v;
        value = v;
      }
    ImGui::EndCombo();
  }
  return changed;
}

// A colour (linear, values above 1 allowed: they brighten) and its intensity, the largest component:
// dragging the intensity scales the colour.
bool colourWithIntensity(const char* label, glm::vec3& c) {
  ImGui::PushID(label);
  bool changed = ImGui::ColorEdit3("##colour", &c.x, ImGuiColorEditFlags_Float | ImGuiColorEditFlags_HDR);
  ImGui::SameLine();
  float intensity = std::max({c.r, c.g, c.b});
  ImGui::SetNextItemWidth(60);
  if (ImGui::DragFloat("##intensity", &intensity, 0.01f, 0.0f, 100.0f, "x%.2f")) {
    const float old = std::max({c.r, c.g, c.b});
    c = old > 0 ? c * (intensity / old) : glm::vec3(intensity);
    changed = true;
  }
  ImGui::SameLine();
  ImGui::TextUnformatted(label);
  ImGui::PopID();
  return changed;
}

bool colour(const char* label, glm::vec3& c) {
  return ImGui::ColorEdit3(label, &c.x, ImGuiColorEditFlags_Float | ImGuiColorEditFlags_HDR);
}

void textVec(const char* label, glm::vec3 v) { ImGui::Text("%-6s %8.4f %8.4f %8.4f", label, v.x, v.y, v.z); }

}  // namespace

void App::drawPanel() {
  const Scene before = scene_;
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(viewWidth_), 0));
  ImGui::SetNextWindowSize(ImVec2(static_cast<float>(kPanelWidth), static_cast<float>(window_->height())));
  ImGui::Begin("phong-view", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  ImGui::PushItemWidth(-150);
  const std::uint64_t version = version_;
  panelFile();
  panelView();
  if (ImGui::BeginTabBar("scene")) {
    const auto tab = [](const char* name, bool select) {
      return ImGui::BeginTabItem(name, nullptr, select ? ImGuiTabItemFlags_SetSelected : 0);
    };
    if (tab("Render", false)) panelRender(), ImGui::EndTabItem();
    if (tab("Lights", false)) panelLights(), ImGui::EndTabItem();
    if (tab("Materials", false)) panelMaterials(), ImGui::EndTabItem();
    if (tab("Camera", false)) panelCamera(), ImGui::EndTabItem();
    if (tab("Objects", false)) panelObjects(), ImGui::EndTabItem();
    // A click brings the pixel's explanation to the front.
    if (tab("Pixel", std::exchange(showPixelTab_, false))) panelPixel(), ImGui::EndTabItem();
    ImGui::EndTabBar();
  }
  ImGui::PopItemWidth();
  ImGui::End();
  // The panel's widgets edit scene_ directly and bump nothing; buttons that call changed() bump version_.
  if (version == version_ && !sameSettings(before)) accept(before);
}

void App::panelFile() {
  ImGui::InputText("##open", &openField_);
  ImGui::SameLine();
  if (ImGui::Button("Open")) open(openField_);
  ImGui::InputText("##save", &saveField_);
  ImGui::SameLine();
  if (ImGui::Button("Save")) {
    try {
      save(saveField_);
    } catch (const Error& e) {
      status_ = e.what();
      statusIsError_ = true;
    }
  }
  if (ImGui::Button("Screenshot (S)")) keyPressed(SDLK_s);
  ImGui::SameLine();
  ImGui::TextDisabled("or drop a scene or mesh file");
  if (!status_.empty()) {
    if (statusIsError_) ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 110, 110, 255));
    ImGui::TextWrapped("%s", status_.c_str());
    if (statusIsError_) ImGui::PopStyleColor();
  }
  ImGui::Separator();
}

void App::panelView() {
  const int fw = shown_ ? shown_->width : 0, fh = shown_ ? shown_->height : 0;
  ImGui::Text("%d x %d%s, %zu triangles, %zu lights", fw, fh, reduced_ ? " (progressive)" : "",
              renderer_->triangleCount(), scene_.lights.size());
  ImGui::Text("render %.1f ms, frame %.1f ms (%.0f fps)", renderMs_, loopMs_, loopMs_ > 0 ? 1000.0 / loopMs_ : 0.0);
  if (mode_ == ViewMode::Beauty || mode_ == ViewMode::Split || mode_ == ViewMode::Wipe)
    ImGui::TextDisabled("culled %llu  clipped %llu  drawn %llu  pixels %llu",
                        static_cast<unsigned long long>(stats_.trianglesCulled),
                        static_cast<unsigned long long>(stats_.trianglesClipped + stats_.trianglesClippedAway),
                        static_cast<unsigned long long>(stats_.trianglesRasterized),
                        static_cast<unsigned long long>(stats_.pixelsShaded));
  ImGui::TextUnformatted("View (keys 1-9)");
  int mode = static_cast<int>(mode_);
  const ViewMode modes[] = {ViewMode::Beauty,   ViewMode::Ambient, ViewMode::Diffuse,
                            ViewMode::Specular, ViewMode::Emission, ViewMode::Normal,
                            ViewMode::Depth,    ViewMode::Split,   ViewMode::Wipe};
  for (int i = 0; i < 9; ++i) {
    if (i % 3) ImGui::SameLine(static_cast<float>(8 + (i % 3) * 120));
    if (ImGui::RadioButton(viewModeName(modes[i]), &mode, static_cast<int>(modes[i]))) {
      mode_ = modes[i];
      frameDirty_ = true;
      if (picked_) explainPicked();
    }
  }
  if (mode_ == ViewMode::Split) ImGui::TextDisabled("flat | gouraud | phong, every object");
  if (mode_ == ViewMode::Wipe) {
    bool wipeChanged = combo("left of the divider", wipeLeft_);
    wipeChanged |= combo("right of the divider", wipeRight_);
    wipeChanged |= ImGui::SliderInt("divider", &wipeX_, 0, viewWidth_ - 1);
    if (wipeChanged) frameDirty_ = true;
  }
  ImGui::Checkbox("gizmos (light handles, vectors)", &gizmos_);
  ImGui::SameLine();
  ImGui::Checkbox("progressive", &progressive_);
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::TextWrapped("drag: orbit, shift/middle/right drag: pan, wheel: zoom, click: explain a pixel, R reset, "
                     "F frame all, S screenshot");
  ImGui::PopStyleColor();
}

void App::panelRender() {
  RenderSettings& r = scene_.render;
  combo("shading", r.shading);
  combo("lighting model", r.lighting);
  combo("interpolation", r.interpolation);
  combo("viewer", r.viewer);
  combo("cull", r.cull);
  combo("normals", r.normals);
  ImGui::Checkbox("two-sided", &r.twoSided);
  ImGui::SameLine();
  ImGui::Checkbox("normalize N_X", &r.normalize);
  combo("colour space", r.colorSpace);
  // Multisampling: the sample counts render.samples takes.
  static const char* const kSamples[] = {"1", "2", "4", "8", "16"};
  int level = 0;
  while ((1 << level) < r.samples && level < 4) ++level;
  if (ImGui::Combo("samples (anti-aliasing)", &level, kSamples, IM_ARRAYSIZE(kSamples))) r.samples = 1 << level;
  colour("global ambient Ga", scene_.globalAmbient);
  colour("background", scene_.image.background);
}

void App::panelCamera() {
  // An automatic camera is shown as the explicit one it amounts to; editing it makes it explicit.
  CameraSettings c = scene_.camera.specified ? scene_.camera : explicitCamera(scene_, camera_);
  if (!scene_.camera.specified) ImGui::TextDisabled("automatic framing (an edit fixes it)");
  bool edited = ImGui::DragFloat3("position", &c.position.x, 0.01f);
  edited |= ImGui::DragFloat3("target", &c.target.x, 0.01f);
  edited |= ImGui::DragFloat3("up", &c.up.x, 0.01f);
  edited |= combo("projection", c.projection);
  if (c.projection == Projection::Perspective)
    edited |= ImGui::SliderFloat("fovy", &c.fovy, 1.0f, 170.0f, "%.1f deg");
  else
    edited |= ImGui::DragFloat("height", &c.height, 0.01f, 1e-4f, 1e6f);
  edited |= ImGui::DragFloat("near", &c.near, 0.001f, 1e-5f, 1e6f, "%.4f");
  edited |= ImGui::DragFloat("far", &c.far, 0.1f, 1e-4f, 1e7f);
  if (edited) scene_.camera = c;
  if (ImGui::Button("Reset (R)")) resetCamera();
  ImGui::SameLine();
  if (ImGui::Button("Frame all (F)")) frameAllObjects();
}

void App::panelLights() {
  if (scene_.lights.empty()) ImGui::TextDisabled("no lights: a white headlight at the camera");
  int remove = -1;
  for (std::size_t i = 0; i < scene_.lights.size(); ++i) {
    Light& l = scene_.lights[i];
    ImGui::PushID(static_cast<int>(i));
    char title[64];
    std::snprintf(title, sizeof title, "light %zu: %s###light", i, label(l.type));
    if (ImGui::TreeNodeEx(title, i == 0 ? ImGuiTreeNodeFlags_DefaultOpen : 0)) {
      combo("type", l.type);
      if (l.type == LightType::Directional) {
        ImGui::DragFloat3("direction", &l.direction.x, 0.01f);
      } else {
        ImGui::DragFloat3("position", &l.position.x, 0.02f);
      }
      colourWithIntensity("ambient La", l.ambient);
      colourWithIntensity("diffuse Ld", l.diffuse);
      colourWithIntensity("specular Ls", l.specular);
      if (l.type != LightType::Directional) {
        ImGui::DragFloat("kc constant", &l.constantAttenuation, 0.005f, 0.0f, 100.0f, "%.4f");
        ImGui::DragFloat("kl linear", &l.linearAttenuation, 0.001f, 0.0f, 100.0f, "%.4f");
        ImGui::DragFloat("kq quadratic", &l.quadraticAttenuation, 0.0005f, 0.0f, 100.0f, "%.5f");
      }
      if (l.type == LightType::Spot) {
        ImGui::DragFloat3("spot direction", &l.spotDirection.x, 0.01f);
        bool cone = l.spotCutoff != 180.0f;
        if (ImGui::Checkbox("cone", &cone)) l.spotCutoff = cone ? 45.0f : 180.0f;
        if (cone) {
          ImGui::SameLine();
          ImGui::SetNextItemWidth(120);
          ImGui::SliderFloat("cutoff", &l.spotCutoff, 0.0f, 90.0f, "%.1f deg");
        }
        ImGui::SliderFloat("spot exponent", &l.spotExponent, 0.0f, 128.0f, "%.1f");
      }
      if (ImGui::Button("Remove")) remove = static_cast<int>(i);
      ImGui::TreePop();
    }
    ImGui::PopID();
  }
  if (remove >= 0) removeLight(remove);
  if (ImGui::Button("Add light")) addLight();
}

// One map of a material: the image it reads (name and size), a path field to load another (relative to
// the scene file) and a button that removes it. Loading errors go to the status line.
void App::mapRow(const char* label, TextureMap& map, int id) {
  ImGui::PushID(id);
  std::string& field = mapFields_[id];
  if (field.empty() && !map.path.empty()) field = map.path;
  ImGui::TextUnformatted(label);
  ImGui::SameLine();
  if (map.texture)
    ImGui::TextDisabled("%dx%d", map.texture->width(), map.texture->height());
  else
    ImGui::TextDisabled("none");
  ImGui::InputText("##path", &field);
  ImGui::SameLine();
  if (ImGui::Button("load")) {
    try {
      const std::filesystem::path p(field);
      const std::filesystem::path folder = std::filesystem::path(scene_.sourcePath).parent_path();
      map.texture = loadTexture((p.is_absolute() || folder.empty() ? p : folder / p).lexically_normal().string());
      map.path = field;
      map.embedded.reset();
    } catch (const Error& e) {
      status_ = e.what();
      statusIsError_ = true;
    }
  }
  if (map.present()) {
    ImGui::SameLine();
    if (ImGui::Button("remove")) map = TextureMap{}, field.clear();
  }
  ImGui::PopID();
}

// The parameters of the lighting models the scene draws with (render.lighting and the objects' own), as
// sliders over each parameter's range (phong/lighting_models.h); one the material does not set shows the
// default, and "default" removes a value set.
void App::modelParameterSliders(Material& m) {
  std::vector<LightingModel> used{scene_.render.lighting};
  for (const Object& o : scene_.objects)
    if (o.lighting && std::find(used.begin(), used.end(), *o.lighting) == used.end()) used.push_back(*o.lighting);
  std::vector<std::string_view> shown;
  for (const LightingModelInfo& model : lightingModels()) {
    if (std::find(used.begin(), used.end(), model.model) == used.end()) continue;
    for (const LightingModelParameter& p : model.parameters) {
      if (std::find(shown.begin(), shown.end(), p.name) != shown.end()) continue;
      shown.push_back(p.name);
      const std::string name(p.name);
      const auto it = m.parameters.find(p.name);
      const bool set = it != m.parameters.end();
      float value = set ? it->second : p.defaultValue;
      ImGui::PushID(name.c_str());
      bool changed = false;
      if (p.integer) {
        int v = static_cast<int>(value);
        changed = ImGui::SliderInt(name.c_str(), &v, static_cast<int>(p.min), static_cast<int>(p.max));
        value = static_cast<float>(v);
      } else {
        changed = ImGui::SliderFloat(name.c_str(), &value, p.min, p.max, "%.3f");
      }
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", std::string(p.meaning).c_str());
      if (changed) m.parameters[name] = std::clamp(value, p.min, p.max);
      if (set) {
        ImGui::SameLine();
        if (ImGui::SmallButton("default")) m.parameters.erase(name);
      }
      ImGui::PopID();
    }
  }
}

void App::panelMaterials() {
  const int own = sceneMaterialCount(scene_);
  for (std::size_t i = 0; i < scene_.materials.size(); ++i) {
    Material& m = scene_.materials[i];
    ImGui::PushID(static_cast<int>(i));
    if (ImGui::TreeNode("material", "%s", m.name.c_str())) {
      if (static_cast<int>(i) >= own) ImGui::TextDisabled("from the mesh file: edits are not saved");
      colour("ambient Ma", m.ambient);
      colour("diffuse Md", m.diffuse);
      colour("specular Ms", m.specular);
      colour("emission Me", m.emission);
      ImGui::DragFloat("shininess Msh", &m.shininess, 0.5f, 0.0f, 2048.0f, "%.1f");
      modelParameterSliders(m);
      int slot = 0;
      for (auto [label, map] : {std::pair{"diffuse map kd", &m.diffuseMap}, std::pair{"ambient map ka", &m.ambientMap},
                                std::pair{"specular map ks", &m.specularMap}, std::pair{"emission map ke", &m.emissionMap}})
        mapRow(label, *map, 4 * static_cast<int>(i) + slot++);
      if (m.textured()) {
        combo("texture wrap", m.textureWrap);
        combo("texture filter", m.textureFilter);
      }
      ImGui::TreePop();
    }
    ImGui::PopID();
  }
}

void App::panelObjects() {
  for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
    Object& o = scene_.objects[i];
    ImGui::PushID(static_cast<int>(i));
    if (ImGui::TreeNode("object", "%zu: %s", i, o.name.c_str())) {
      std::size_t triangles = 0;
      for (const MeshPart& p : o.parts) triangles += p.mesh->triangleCount();
      ImGui::TextDisabled("%zu part(s), %zu triangles, material %s", o.parts.size(), triangles,
                          o.parts.empty() ? "-" : scene_.materials[static_cast<std::size_t>(o.parts[0].material)].name.c_str());
      overrideCombo("shading", o.shading);
      overrideCombo("lighting model", o.lighting);
      overrideCombo("normals", o.normals);
      ImGui::DragFloat3("scale", &o.transform.scale.x, 0.01f);
      ImGui::DragFloat3("rotate", &o.transform.rotateDegrees.x, 0.5f);
      ImGui::DragFloat3("translate", &o.transform.translate.x, 0.01f);
      ImGui::TreePop();
    }
    ImGui::PopID();
  }
}

void App::panelPixel() {
  if (!picked_) {
    ImGui::TextDisabled("click the image to explain a pixel");
    return;
  }
  ImGui::Text("pixel (%d, %d)%s", picked_->first, picked_->second, explanationStale_ ? " (updating)" : "");
  if (!explanation_) return;
  const PixelExplanation& e = *explanation_;
  if (e.background) {
    ImGui::Text("background  rgb8 %d %d %d", e.rgb8[0], e.rgb8[1], e.rgb8[2]);
    return;
  }
  ImGui::Text("object %d (%s), triangle %u%s", e.object, e.objectName.c_str(), e.triangle,
              e.backFace ? ", back face" : "");
  ImGui::Text("%s shading, %s model", label(e.shading), label(e.lighting));
  ImGui::Text("rgb8 %d %d %d (fast renderer %d %d %d)", e.rgb8[0], e.rgb8[1], e.rgb8[2], e.rgb8Tiled[0],
              e.rgb8Tiled[1], e.rgb8Tiled[2]);
  const ShadingPointExplanation& p = e.shading == Shading::Gouraud ? e.vertexShading[0] : e.point;
  if (e.shading == Shading::Gouraud) ImGui::TextDisabled("gouraud: the model at vertex A (all three below)");
  textVec("P", p.P);
  textVec("N", p.N);
  textVec("E", p.E);
  textVec("Me", p.emission);
  textVec("Ga*Ma", p.globalAmbient);
  const LightingModelInfo& model = lightingModelInfo(e.lighting);
  for (const ModelParameterExplanation& q : p.parameters)
    ImGui::Text("%s %.4g%s", q.name.c_str(), q.value, q.isDefault ? " (default)" : "");
  for (const LightExplanation& l : p.lights) {
    ImGui::Text("light %d: att %.4f  spot %.4f  N.L %.4f", l.index, l.att, l.spot, l.NdotL);
    textVec("  L", l.L);
    if (model.direction == "H") textVec("  H", l.R), ImGui::Text("  N.H %.4f", l.RdotE);
    if (model.direction == "R") textVec("  R", l.R), ImGui::Text("  R.E %.4f", l.RdotE);
    for (const ModelQuantityExplanation& q : l.quantities) {
      ImGui::Text("  %s %.4f", q.name.c_str(), q.value);
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s = %s", q.name.c_str(), q.formula.c_str());
    }
    ImGui::Text("  diffuse %.4f  specular %.4f", l.diffuseFactor, l.specularFactor);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("diffuse = %s\nspecular = %s", std::string(model.diffuse).c_str(),
                        std::string(model.specular).c_str());
    textVec("  amb", l.ambient);
    textVec("  diff", l.diffuse);
    textVec("  spec", l.specular);
  }
  textVec("sum", p.sum);
  textVec("clamped", p.clamped);
  if (ImGui::Button("Copy JSON")) ImGui::SetClipboardText(explanationJson(e).c_str());
  if (ImGui::TreeNode("Full explanation")) {
    ImGui::TextUnformatted(explanationText(e).c_str());
    ImGui::TreePop();
  }
}

}  // namespace phong::view
