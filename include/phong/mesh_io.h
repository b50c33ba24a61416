// phong/mesh_io.h — reading mesh files (OBJ+MTL, PLY, STL, glTF 2.0, GLB, and what else Assimp reads).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "phong/mesh.h"
#include "phong/scene.h"

namespace phong {

struct MeshFileStats {
  std::size_t trianglesLoaded = 0;      // after triangulation, degenerate triangles excluded
  std::size_t degenerateDropped = 0;    // repeated index or zero/non-finite area
  std::size_t nonTriangleSkipped = 0;   // point and line primitives
  std::size_t duplicateTriangles = 0;   // the same corners in the same order as an earlier one; kept
  std::size_t normalsRepaired = 0;      // zero or non-finite normals in the file, replaced by generated ones
  // Face corners without texture coordinates in a mesh whose other corners have them (an OBJ face written
  // `v` or `v//vn` among `v/vt` faces): each such corner gets uv (0, 0).
  std::size_t uvsMissing = 0;
};

struct MeshFile {
  std::vector<Mesh> meshes;          // node transforms applied: positions are in the file's root space
  // The file's own: OBJ MTL Ka/Kd/Ks/Ns/Ke and map_Ka/Kd/Ks/Ke; glTF base colour and emission, their
  // textures, and metallic-roughness mapped to Ms and Msh (docs/lighting.md, "Materials from glTF files").
  // Maps name image files by their resolved path (texture left null: the scene loader decodes each file
  // once), or carry the encoded bytes of an image embedded in the mesh file (`embedded`, with a unique
  // descriptive `path` such as "model.glb#texture0").
  std::vector<Material> materials;
  MeshFileStats stats;
};

// Loads every triangle mesh of the file, triangulating quads and n-gons. Throws phong::Error
// (FileNotFound, FileUnreadable, MeshLoad) naming `path`; a file with no triangles is a MeshLoad error.
MeshFile loadMeshFile(const std::string& path);

// Mesh files read elsewhere: the web page parses a dropped file in a Web Worker, in a second instance of the
// library, and hands the MeshFile over (docs/web.md, "Files"). While one is preloaded for `path`,
// loadMeshFile(path) (and so every scene naming the file) returns a copy of it without reading the file;
// preloading the same path again replaces it. Paths are compared after lexical normalisation.
void preloadMeshFile(const std::string& path, MeshFile file);
void forgetPreloadedMeshFile(const std::string& path);

// Assimp, which reads the formats phong's own readers do not (glTF, GLB, ...), runs in a child process so
// that a crash of an importer is an error message. By default the child is forked. A program in which fork
// is unsafe — a multi-threaded interpreter, whose other threads may hold locks the child would inherit
// locked — names a helper program instead: `helper` (argv, argv[0] a path) with the mesh path appended,
// started with posix_spawn, which must call runAssimpHelper(path) and exit with its result (the Python
// module does: docs/python.md). Empty: fork again. Applies to the loads that start after the call.
void setAssimpHelper(std::vector<std::string> helper);

// The helper's side: loads `path` with Assimp (its address space capped) and writes the answer to standard
// output for the loader that started it. Returns the exit status.
int runAssimpHelper(const std::string& path);

}  // namespace phong
