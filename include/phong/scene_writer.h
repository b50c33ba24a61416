// phong/scene_writer.h — a Scene back to a scene file (format version 1, docs/scene-format.md).
//
// What an interactive client saves after editing: parseScene of the text gives back a scene that renders to
// the same bytes, with the same settings, lights, scene materials, transforms and overrides. Every key is
// written, defaults included (the file documents the scene); `camera` only when the scene has one (else it
// is framed automatically, as before).
//
// Objects are written from their source (Object::source, set by the parser): a
// primitive as it was written; a mesh file by its path as written when that still names the same file from
// the folder the scene is saved in (so its materials keep their names, "<path>:<name>"), else by its
// absolute path. Materials a mesh file brought in (the trailing "<path>:<name>" entries of
// Scene::materials, docs/scene-format.md "Material resolution") are not written: the file gives them again
// when the scene is read, so edits to them are not kept (the format cannot assign materials per part).
#pragma once

#include <string>

#include "phong/scene.h"

namespace phong {

// The scene as JSON text, for a file to be saved at `savePath` (mesh paths are written relative to its
// folder when possible). Throws phong::Error(ErrorCode::Output) naming `savePath` and `objects[i]` for an
// object built in code, which has no source to write.
std::string sceneToJson(const Scene& scene, const std::string& savePath);

// Writes sceneToJson(scene, path) to `path`, atomically (as writePng). Throws phong::Error(ErrorCode::Output).
void saveSceneFile(const Scene& scene, const std::string& path);

// How many of Scene::materials the scene itself defines (the default material at index 0 included): the
// rest came from mesh files and are not written.
int sceneMaterialCount(const Scene& scene);

}  // namespace phong
