// src/io/mesh_readers.h — internal: phong's own bounded readers of the simple mesh formats (OBJ+MTL, PLY,
// STL) and the finishing steps every loaded mesh goes through, whoever read it (include/phong/mesh_io.h is
// the public side; src/io/mesh_loader.cpp dispatches between these readers and Assimp).
//
// Why our own readers: Debian's Assimp 5.2.5 segfaults on a fuzzed PLY header, loads one triangle of a
// triangle-strip PLY, and allocates whatever a header claims. These readers take the file's bytes (so the
// fuzzers in tests/fuzz/ drive them without a file system), check every count against the bytes present
// before allocating, and report bad input as phong::Error naming the file and, for text, the line.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "phong/error.h"
#include "phong/mesh.h"
#include "phong/mesh_io.h"

namespace phong::io {

// The bytes of a sibling file (an OBJ's MTL library), by the name the file gives; nullopt when it cannot
// be read. The loader resolves names against the OBJ's folder; a fuzzer returns what it likes.
using SiblingReader = std::function<std::optional<std::string>(const std::string& name)>;

// Each reader returns the meshes with positions, optional normals, optional texture coordinates (v flipped
// to phong's top-down convention, phong/texture.h) and indices as the file has them, already through
// finishMesh. `path` only names the file in errors. They throw phong::Error(MeshLoad).
MeshFile readObj(std::string_view bytes, const std::string& path, const SiblingReader& siblings);
MeshFile readPly(std::string_view bytes, const std::string& path);
MeshFile readStl(std::string_view bytes, const std::string& path);

// True when the bytes look like a PLY file ("ply" then a line break), whatever the file's name.
bool looksLikePly(std::string_view bytes);

// The common end of every loader: drops degenerate triangles (repeated index, zero or non-finite area,
// which covers NaN and infinite positions), repairs the normals listed in `badNormals` (zero or non-finite
// in the file) with generated ones, counts duplicate triangles, removes vertices no triangle uses (their
// normals and uvs with them), and
// appends the mesh to `out` (unless nothing is left). Normals, when present, must already be unit length
// except for the bad ones.
void finishMesh(Mesh mesh, std::vector<std::uint32_t> badNormals, MeshFile& out);

// Normalises `n` in place; false (leaving it) when it is zero or not finite.
bool normaliseInPlace(float& x, float& y, float& z);

[[noreturn]] inline void failAt(const std::string& path, std::size_t line, const std::string& message) {
  throw Error(ErrorCode::MeshLoad, path, line > 0 ? std::to_string(line) : std::string(), message);
}

// Upper bound on the vertices or triangles of one file: indices are 32-bit.
constexpr std::uint64_t kMaxElements = 0xFFFFFFF0u;

}  // namespace phong::io
