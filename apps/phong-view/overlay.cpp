// The view: the frame at 1:1, and over it the gizmos: a handle per positional light (drag it to move the
// light) and, at a clicked pixel, the explanation's vectors N, L, R (H for Blinn-Phong) and E drawn from
// its shading point as in the textbook figure. The gizmos only project what explainPixel and the scene
// give, with the renderer's camera (CameraMatrices); no lighting is computed here.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>
#include <imgui.h>

#include "phong/lighting_models.h"
#include "viewer.h"

namespace phong::view {
namespace {

constexpr float kHandleRadius = 7.0f;

// Raster position (pixels, y down, as the renderer's viewport) of a world point; nullopt behind the eye.
std::optional<ImVec2> project(const CameraMatrices& camera, glm::vec3 pWorld, int width, int height) {
  const glm::vec4 pClip = camera.clipFromWorld * glm::vec4(pWorld, 1.0f);
  if (!(pClip.w > 1e-6f)) return std::nullopt;
  const float x = (pClip.x / pClip.w * 0.5f + 0.5f) * static_cast<float>(width);
  const float y = (0.5f - pClip.y / pClip.w * 0.5f) * static_cast<float>(height);
  if (!std::isfinite(x) || !std::isfinite(y)) return std::nullopt;
  return ImVec2(x, y);
}

ImU32 colour(glm::vec3 c, float alpha = 1.0f) {
  const glm::vec3 clamped = glm::clamp(c, glm::vec3(0.0f), glm::vec3(1.0f));
  return ImGui::ColorConvertFloat4ToU32(ImVec4(clamped.r, clamped.g, clamped.b, alpha));
}

void arrow(ImDrawList* list, ImVec2 from, ImVec2 to, ImU32 c, const char* label) {
  list->AddLine(from, to, c, 2.0f);
  const float dx = to.x - from.x, dy = to.y - from.y, length = std::sqrt(dx * dx + dy * dy);
  if (length > 1.0f) {
    const float ux = dx / length, uy = dy / length, head = std::min(9.0f, 0.4f * length);
    list->AddTriangleFilled(to, ImVec2(to.x - head * ux + 0.5f * head * uy, to.y - head * uy - 0.5f * head * ux),
                            ImVec2(to.x - head * ux - 0.5f * head * uy, to.y - head * uy + 0.5f * head * ux), c);
  }
  // The label just beyond the tip, centred on the arrow's line.
  const ImVec2 size = ImGui::CalcTextSize(label);
  const float ux = length > 0 ? dx / length : 1.0f, uy = length > 0 ? dy / length : 0.0f;
  list->AddText(ImVec2(to.x + ux * (4 + 0.5f * size.x) - 0.5f * size.x, to.y + uy * (4 + 0.5f * size.y) - 0.5f * size.y),
                c, label);
}

}  // namespace

int App::lightHandleAt(int x, int y) const {
  if (!gizmos_) return -1;
  for (int i = static_cast<int>(scene_.lights.size()) - 1; i >= 0; --i) {
    const Light& light = scene_.lights[static_cast<std::size_t>(i)];
    if (light.type == LightType::Directional) continue;
    if (const auto p = project(camera_, light.position, viewWidth_, viewHeight_)) {
      const float dx = p->x - (static_cast<float>(x) + 0.5f), dy = p->y - (static_cast<float>(y) + 0.5f);
      if (dx * dx + dy * dy <= (kHandleRadius + 2) * (kHandleRadius + 2)) return i;
    }
  }
  return -1;
}

void App::drawOverlay() {
  ImDrawList* list = ImGui::GetBackgroundDrawList();
  list->PushClipRect(ImVec2(0, 0), ImVec2(static_cast<float>(viewWidth_), static_cast<float>(viewHeight_)));
  const ImU32 white = IM_COL32(255, 255, 255, 255), black = IM_COL32(0, 0, 0, 255);

  if (mode_ == ViewMode::Wipe) {
    // The divider covers column wipeX_ exactly (a filled rectangle has no anti-aliased fringe).
    const float x = static_cast<float>(wipeX_);
    list->AddRectFilled(ImVec2(x, 0), ImVec2(x + 1, static_cast<float>(viewHeight_)), white);
  }
  if (!gizmos_) {
    list->PopClipRect();
    return;
  }

  // Light handles: a disc in the light's diffuse colour at its position.
  for (std::size_t i = 0; i < scene_.lights.size(); ++i) {
    const Light& light = scene_.lights[i];
    if (light.type == LightType::Directional) continue;
    const auto p = project(camera_, light.position, viewWidth_, viewHeight_);
    if (!p) continue;
    const bool active = drag_ == Drag::Light && dragLight_ == static_cast<int>(i);
    list->AddCircleFilled(*p, kHandleRadius, colour(light.diffuse));
    list->AddCircle(*p, kHandleRadius, active ? IM_COL32(255, 220, 0, 255) : white, 16, 2.0f);
    char label[24];
    std::snprintf(label, sizeof label, "%zu", i);
    list->AddText(ImVec2(p->x + kHandleRadius + 2, p->y - 7), white, label);
  }

  // The picked pixel and its vectors.
  if (picked_) {
    const ImVec2 c(static_cast<float>(picked_->first) + 0.5f, static_cast<float>(picked_->second) + 0.5f);
    list->AddRect(ImVec2(c.x - 4, c.y - 4), ImVec2(c.x + 5, c.y + 5), black, 0, 0, 3.0f);
    list->AddRect(ImVec2(c.x - 4, c.y - 4), ImVec2(c.x + 5, c.y + 5), white, 0, 0, 1.0f);
  }
  if (explanation_ && !explanation_->background) {
    const PixelExplanation& e = *explanation_;
    // The points the model was evaluated at: the pixel (phong), the centroid (flat), the vertices (gouraud).
    std::vector<const ShadingPointExplanation*> points;
    if (e.shading == Shading::Gouraud)
      for (const ShadingPointExplanation& v : e.vertexShading) points.push_back(&v);
    else
      points.push_back(&e.point);
    const float length = vectorLength_;  // world units
    const ImU32 cN = IM_COL32(255, 230, 60, 255), cE = IM_COL32(80, 220, 255, 255),
                cL = IM_COL32(255, 150, 40, 255), cR = IM_COL32(240, 90, 255, 255);
    // The model's own vector (R, H, or none: lighting_models.h's direction).
    const std::string reflected(lightingModelInfo(e.lighting).direction);
    for (const ShadingPointExplanation* sp : points) {
      const auto from = project(camera_, sp->P, viewWidth_, viewHeight_);
      if (!from) continue;
      auto draw = [&](glm::vec3 v, ImU32 c, const char* label) {
        if (glm::length(v) == 0) return;
        if (const auto to = project(camera_, sp->P + length * v, viewWidth_, viewHeight_)) arrow(list, *from, *to, c, label);
      };
      draw(sp->N, cN, "N");
      draw(sp->E, cE, "E");
      for (const LightExplanation& l : sp->lights) {
        char name[24];
        const bool several = sp->lights.size() > 1;
        std::snprintf(name, sizeof name, several ? "L%d" : "L", l.index);
        draw(l.L, cL, name);
        if (!reflected.empty()) {
          std::snprintf(name, sizeof name, several ? "%s%d" : "%s", reflected.c_str(), l.index);
          draw(l.R, cR, name);
        }
      }
      list->AddCircleFilled(*from, 3.0f, white);
    }
  }
  list->PopClipRect();
}

}  // namespace phong::view
