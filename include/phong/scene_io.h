// phong/scene_io.h — scene files (format version 1, docs/scene-format.md) and the built-in scenes.
#pragma once

#include <string>

#include "phong/scene.h"

namespace phong {

// Limits on what a scene file may ask for, checked before anything is allocated (docs/scene-format.md).
inline constexpr int kDefaultMaxImageSide = 16384;  // 16384² RGB8 is 768 MiB of image alone
inline constexpr int kMaxImageSideCeiling = 65536;  // what the limit itself may be raised to
struct SceneLimits {
  int maxImageSide = kDefaultMaxImageSide;  // image.width and image.height, each; CLI --max-image-side
  // A primitive's segments × rings (or subdivisions²), and twice that for all of a scene's distinct
  // primitives together: a quad costs about 50 bytes once built, so one line of a hostile file cannot ask
  // for more than about 0.8 GB (1.6 GB in all). The fuzz targets lower it, so that a legal but huge sphere
  // is not a slow unit.
  double maxPrimitiveQuads = 16'000'000;
};

// Parses a scene from JSON text. `path` names the file in errors and is the base for relative mesh paths.
// Every key is optional; an unknown key, a wrong type or an illegal value throws phong::Error with the
// JSON path of the offending value (e.g. "lights[1].diffuse"); a syntax error gives line and column.
Scene parseScene(const std::string& jsonText, const std::string& path, const SceneLimits& limits = {});

// Reads and parses a scene file. Throws phong::Error.
Scene loadSceneFile(const std::string& path, const SceneLimits& limits = {});

// A scene for a bare mesh file: the camera frames its bounding box from the front (+Z), a three-point
// light rig (key, fill, back) scaled to its size, and the file's materials or else a default grey plastic.
Scene sceneForMeshFile(const std::string& path);

// Loads `path` as a scene when it ends in .json, otherwise as a bare mesh.
Scene loadSceneOrMesh(const std::string& path, const SceneLimits& limits = {});

// Checks a scene built in code (the Python module's) as parseScene checks a file, so that it gets the same
// messages: its image, camera, render settings, lights and scene materials are written as a scene file
// (phong/scene_writer.h) and parsed ("camera.fovy: must be between 0 and 180 degrees ..."); its objects
// are checked for what a file cannot get wrong (a mesh in every part, material indices in range, a finite,
// invertible transform), named "objects[i]". Throws phong::Error.
void checkScene(const Scene& scene, const SceneLimits& limits = {});

// The built-in demo scene (scenes/demo.json, compiled in): it needs no file at all.
Scene demoScene();
const char* demoSceneJson();

}  // namespace phong
