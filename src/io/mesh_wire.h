// src/io/mesh_wire.h — internal: the answer the mesh loader's importer child sends back through its pipe
// (src/io/mesh_loader.cpp runs Assimp in a forked child): the MeshFile it loaded, or an error's code and
// message, as bytes.
//
// Each type's layout is written once, as the list of its fields (mesh_wire.cpp), which the encoder and the
// decoder both walk; every field travels as its own type (a Material's shininess as a float). Both ends are
// the same program (the child is a fork), so values travel in its own byte order and sizes. The decoder
// still checks every count against the bytes received, so a child that died halfway, or bytes that are
// not an answer, give an error and never a read beyond the buffer.
#pragma once

#include <string>
#include <string_view>

#include "phong/error.h"
#include "phong/mesh_io.h"

namespace phong::io {

// The child's answer: the file as loaded, or why it could not be.
std::string encodeMeshAnswer(const MeshFile& file);
std::string encodeMeshError(ErrorCode code, const std::string& message);

// The parent's reading of an answer: the MeshFile; for an error answer throws phong::Error with its code
// and message, naming `path`; for bytes that are not a whole answer throws Error(MeshLoad) naming `path`.
MeshFile decodeMeshAnswer(std::string_view bytes, const std::string& path);

}  // namespace phong::io
