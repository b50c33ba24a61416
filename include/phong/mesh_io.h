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
};

struct MeshFile {
  std::vector<Mesh> meshes;          // node transforms applied: positions are in the file's root space
  std::vector<Material> materials;   // the file's own (OBJ MTL Ka/Kd/Ks/Ns/Ke; glTF base colour as diffuse)
  MeshFileStats stats;
};

// Loads every triangle mesh of the file, triangulating quads and n-gons. Throws phong::Error
// (FileNotFound, FileUnreadable, MeshLoad) naming `path`; a file with no triangles is a MeshLoad error.
MeshFile loadMeshFile(const std::string& path);

}  // namespace phong
