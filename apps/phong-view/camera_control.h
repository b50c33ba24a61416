// Orbit, pan, zoom and framing of the scene's camera (CameraSettings), driven by the mouse.
//
// The controls move the camera the scene file describes, so what the viewer shows is always a scene
// `phong render` can draw: orbiting turns `position` about `target` (yaw about `up`, pitch about the
// camera's right axis, kept off the poles so `up` never becomes parallel to the view), panning moves both
// along the image plane, zooming scales the distance (orthographic: `height`).
#pragma once

#include "phong/render.h"
#include "phong/scene.h"

namespace phong::view {

// The camera that `resolveCamera` makes for a scene without one, as explicit settings: what orbiting starts
// from. `camera` is that scene's resolved camera (Renderer::camera()).
CameraSettings explicitCamera(const Scene& scene, const CameraMatrices& camera);

// Degrees per pixel of mouse motion when orbiting.
inline constexpr float kOrbitDegreesPerPixel = 0.3f;

// Turns the camera about its target: `dxPixels` yaws (right drag: the scene turns right), `dyPixels`
// pitches (down drag: the camera goes up).
void orbit(CameraSettings& camera, float dxPixels, float dyPixels);

// Moves the camera and its target so that a point at the target's depth follows the mouse, for an image
// `viewHeight` pixels high.
void pan(CameraSettings& camera, float dxPixels, float dyPixels, int viewHeight);

// Moves toward the target by 10% of the distance per step (negative: away); orthographic cameras scale
// `height` instead.
void zoom(CameraSettings& camera, float steps);

// Aims at the centre of `bounds` from the current direction, at the distance where the bounding sphere fits
// the image (as the automatic framing of a scene without a camera), with near and far hugging the sphere.
void frameAll(CameraSettings& camera, const Bounds& bounds, float aspect);

}  // namespace phong::view
