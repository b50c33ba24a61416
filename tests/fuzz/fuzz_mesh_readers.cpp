// tests/fuzz/fuzz_mesh_readers.cpp — libFuzzer targets for phong's own mesh readers (src/io/obj_reader.cpp,
// ply_reader.cpp, stl_reader.cpp), one binary per format (PHONG_FUZZ_FORMAT = 0 OBJ, 1 PLY, 2 STL).
//
// The input is the file's bytes; the readers take bytes, so no file system is involved. For OBJ the same
// bytes also serve as the MTL library any `mtllib` line names, so the MTL reader is fuzzed too. A reader may
// throw phong::Error (bad input, the expected outcome) and nothing else; every mesh it returns must be
// consistent (indices in range, normals absent or one per position and unit length, uvs absent or one per
// position, counts that add up).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "io/mesh_readers.h"
#include "phong/error.h"

namespace {

void check(bool ok) {
  if (!ok) std::abort();  // an inconsistent mesh: libFuzzer reports the input as a crash
}

void checkMeshFile(const phong::MeshFile& f) {
  std::size_t triangles = 0;
  for (const phong::Mesh& m : f.meshes) {
    check(m.indices.size() % 3 == 0 && !m.indices.empty());
    for (std::uint32_t i : m.indices) check(i < m.positions.size());
    check(m.normals.empty() || m.normals.size() == m.positions.size());
    for (const auto& n : m.normals) check(std::fabs(n.x * n.x + n.y * n.y + n.z * n.z - 1.0f) < 1e-3f);
    check(m.uvs.empty() || m.uvs.size() == m.positions.size());
    check(m.materialIndex >= -1 && m.materialIndex < static_cast<int>(f.materials.size()));
    triangles += m.triangleCount();
  }
  check(triangles == f.stats.trianglesLoaded);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const std::string path = "fuzz-input";
  try {
#if PHONG_FUZZ_FORMAT == 0
    const std::string copy(bytes);
    checkMeshFile(phong::io::readObj(bytes, path, [&](const std::string&) { return std::optional<std::string>(copy); }));
#elif PHONG_FUZZ_FORMAT == 1
    checkMeshFile(phong::io::readPly(bytes, path));
#else
    checkMeshFile(phong::io::readStl(bytes, path));
#endif
  } catch (const phong::Error& e) {
    check(e.code() == phong::ErrorCode::MeshLoad);
    check(std::string(e.what()).find('\n') == std::string::npos);  // one line, always
  }
  return 0;
}
