// Loading mesh files (include/phong/mesh_io.h): the checks before any reader sees a file, the dispatch to
// phong's own readers (OBJ+MTL, PLY, STL: src/io/obj_reader.cpp, ply_reader.cpp, stl_reader.cpp) or to
// Assimp (glTF, GLB and every other format), the finishing steps every mesh goes through (finishMesh), and
// Assimp's isolation in a child process (whose answer comes back through a pipe: src/io/mesh_wire.h).
//
// Why two paths: Debian's Assimp 5.2.5 segfaults on a fuzzed PLY header (../shared/data/meshes/06_nasty/
// ply/assimp_fuzz_crash.ply), loads 1 triangle of a triangle-strip PLY (igea.ply, 268 686 triangles), and
// allocates whatever a header claims. The simple formats are read by our own bounded readers, which are
// also faster (tests/fuzz/README.md has the measurements). Assimp stays for glTF/GLB and the formats
// nobody here reads, but its importers have known crash bugs we cannot validate away for 40 formats, so it
// runs in a child process (forked, or a helper program: setAssimpHelper): a crash (signal) or a hang (kAssimpTimeoutSeconds) of the importer becomes a
// MeshLoad error instead of taking the process down. Cheap checks come first (glTF must be JSON, GLB's
// header must match the file size) so that the common mistakes get a precise message.
//
// Assimp post-processing is limited to triangulation, vertex joining, primitive-type sorting and validation.
// Normals are never generated here (the renderer generates its own when asked), and
// aiProcess_FindDegenerates is not used because it turns zero-area triangles into lines and points;
// dropDegenerateTriangles removes and counts them instead.
//
// PHONG_WITHOUT_ASSIMP (the web build, CMakeLists.txt's PHONG_WEB block) compiles the Assimp path out: the
// own readers stay, and any other format is the MeshLoad error kNoAssimp.
#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#if !defined(PHONG_WITHOUT_ASSIMP)
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#endif
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <glm/vec2.hpp>

#include <nlohmann/json.hpp>

#if !defined(PHONG_WITHOUT_ASSIMP)
#include "io/assimp_material.h"
#endif
#include "io/mesh_readers.h"
#include "io/mesh_wire.h"
#include "phong/error.h"
#include "phong/mesh.h"
#include "phong/mesh_io.h"

namespace phong {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(ErrorCode code, const std::string& path, const std::string& message) {
  throw Error(code, path, "", message);
}

std::string lowercase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The checks Assimp would do badly or not at all: existence, type, readability, emptiness, compression.
void checkFile(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found) fail(ErrorCode::FileNotFound, path, "no such file");
  if (ec) fail(ErrorCode::FileUnreadable, path, "cannot access the file: " + ec.message());
  if (st.type() == fs::file_type::directory) fail(ErrorCode::FileUnreadable, path, "is a directory, not a mesh file");
  if (st.type() != fs::file_type::regular) fail(ErrorCode::FileUnreadable, path, "not a regular file");

  std::ifstream in(path, std::ios::binary);
  if (!in) fail(ErrorCode::FileUnreadable, path, "cannot open the file for reading");
  std::array<unsigned char, 2> magic{};
  in.read(reinterpret_cast<char*>(magic.data()), magic.size());
  const std::streamsize got = in.gcount();
  if (got == 0 && in.bad()) fail(ErrorCode::FileUnreadable, path, "cannot read the file");
  if (got == 0) fail(ErrorCode::MeshLoad, path, "empty file");

  const bool gzName = lowercase(fs::path(path).extension().string()) == ".gz";
  const bool gzMagic = got == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
  if (gzName || gzMagic)
    fail(ErrorCode::MeshLoad, path, "gzip-compressed mesh files are not supported; decompress it first");
}

#if !defined(PHONG_WITHOUT_ASSIMP)
// Assimp's matrices are row-major (a1..a4 is the first row); glm's are column-major.
glm::mat4 toGlm(const aiMatrix4x4& m) {
  return glm::mat4(m.a1, m.b1, m.c1, m.d1,   // column 0
                   m.a2, m.b2, m.c2, m.d2,   // column 1
                   m.a3, m.b3, m.c3, m.d3,   // column 2
                   m.a4, m.b4, m.c4, m.d4);  // column 3
}

bool isGltf(const aiScene& scene, const std::string& path) {
  if (scene.mMetaData) {
    aiString format;
    if (scene.mMetaData->Get("SourceAsset_Format", format)) return std::string(format.C_Str()).find("glTF") != std::string::npos;
  }
  const std::string ext = lowercase(fs::path(path).extension().string());
  return ext == ".gltf" || ext == ".glb";
}
#endif  // !PHONG_WITHOUT_ASSIMP

// Removes vertices no triangle uses (the ones only dropped triangles used, NaN positions among them), so
// bounding boxes computed from positions see only drawn geometry.
void compactVertices(Mesh& mesh) {
  constexpr std::uint32_t kUnused = 0xFFFFFFFFu;
  std::vector<std::uint32_t> remap(mesh.positions.size(), kUnused);
  std::uint32_t next = 0;
  for (std::uint32_t& i : mesh.indices) {
    if (remap[i] == kUnused) remap[i] = next++;
    i = remap[i];
  }
  if (next == mesh.positions.size()) {
    bool identity = true;
    for (std::uint32_t v = 0; v < remap.size() && identity; ++v) identity = remap[v] == v;
    if (identity) return;
  }
  std::vector<glm::vec3> positions(next), normals(mesh.hasNormals() ? next : 0);
  std::vector<glm::vec2> uvs(mesh.hasUvs() ? next : 0);
  for (std::size_t v = 0; v < remap.size(); ++v) {
    if (remap[v] == kUnused) continue;
    positions[remap[v]] = mesh.positions[v];
    if (!normals.empty()) normals[remap[v]] = mesh.normals[v];
    if (!uvs.empty()) uvs[remap[v]] = mesh.uvs[v];
  }
  mesh.positions = std::move(positions);
  mesh.normals = std::move(normals);
  mesh.uvs = std::move(uvs);
}

#if !defined(PHONG_WITHOUT_ASSIMP)
struct Walker {
  const aiScene& scene;
  MeshFile& out;

  void visit(const aiNode& node, const glm::mat4& parent) {
    const glm::mat4 world = parent * toGlm(node.mTransformation);
    for (unsigned k = 0; k < node.mNumMeshes; ++k) {
      const unsigned mi = node.mMeshes[k];
      if (mi < scene.mNumMeshes && scene.mMeshes[mi]) addMesh(*scene.mMeshes[mi], node, world);
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c)
      if (node.mChildren[c]) visit(*node.mChildren[c], world);
  }

  void addMesh(const aiMesh& am, const aiNode& node, const glm::mat4& world) {
    Mesh mesh;
    mesh.name = am.mName.length > 0 ? am.mName.C_Str() : node.mName.C_Str();
    mesh.materialIndex = am.mMaterialIndex < out.materials.size() ? static_cast<int>(am.mMaterialIndex) : -1;
    // Assimp's OBJ reader invents a material named AI_DEFAULT_MATERIAL_NAME for faces without `usemtl`;
    // the file gave none, so the scene's rules for "no material" apply.
    if (mesh.materialIndex >= 0 && out.materials[mesh.materialIndex].name == AI_DEFAULT_MATERIAL_NAME)
      mesh.materialIndex = -1;

    std::size_t nonTriangles = 0;
    mesh.indices.reserve(3 * static_cast<std::size_t>(am.mNumFaces));
    for (unsigned f = 0; f < am.mNumFaces; ++f) {
      const aiFace& face = am.mFaces[f];
      if (face.mNumIndices < 3) {
        ++nonTriangles;
        continue;
      }
      // Triangulate has already run; a fan here only guards against an importer that slipped a polygon past.
      for (unsigned j = 1; j + 1 < face.mNumIndices; ++j) {
        mesh.indices.push_back(face.mIndices[0]);
        mesh.indices.push_back(face.mIndices[j]);
        mesh.indices.push_back(face.mIndices[j + 1]);
      }
    }
    out.stats.nonTriangleSkipped += nonTriangles;
    if (mesh.indices.empty()) return;

    const glm::mat3 linear(world);
    const glm::mat3 normalMatrix = glm::transpose(glm::inverse(linear));
    mesh.positions.resize(am.mNumVertices);
    for (unsigned v = 0; v < am.mNumVertices; ++v) {
      const aiVector3D& p = am.mVertices[v];
      mesh.positions[v] = glm::vec3(world * glm::vec4(p.x, p.y, p.z, 1.0f));
    }
    // Assimp's texture coordinates have v up (every importer, glTF's included: its reader flips glTF's
    // top-down v); phong's point down (phong/texture.h). The third component (3D textures) is dropped.
    if (am.HasTextureCoords(0)) {
      mesh.uvs.resize(am.mNumVertices);
      for (unsigned v = 0; v < am.mNumVertices; ++v)
        mesh.uvs[v] = glm::vec2(am.mTextureCoords[0][v].x, 1.0f - am.mTextureCoords[0][v].y);
    }
    std::vector<std::uint32_t> badNormals;
    if (am.HasNormals()) {
      mesh.normals.resize(am.mNumVertices);
      for (unsigned v = 0; v < am.mNumVertices; ++v) {
        const aiVector3D& n = am.mNormals[v];
        glm::vec3 t = normalMatrix * glm::vec3(n.x, n.y, n.z);
        if (io::normaliseInPlace(t.x, t.y, t.z))
          mesh.normals[v] = t;
        else
          badNormals.push_back(v);
      }
    }
    // A mirroring transform turns counter-clockwise into clockwise; swap two corners to keep front faces.
    if (glm::determinant(linear) < 0.0f)
      for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
    io::finishMesh(std::move(mesh), std::move(badNormals), out);
  }
};
#endif  // !PHONG_WITHOUT_ASSIMP

}  // namespace

#if !defined(PHONG_WITHOUT_ASSIMP)
static MeshFile loadWithAssimp(const std::string& path) {
  Assimp::Importer importer;
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                         aiProcess_ValidateDataStructure;
  const aiScene* scene = importer.ReadFile(path, flags);
  if (!scene) {
    std::string why = importer.GetErrorString();
    fail(ErrorCode::MeshLoad, path, why.empty() ? "Assimp could not read the file" : why);
  }
  if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) fail(ErrorCode::MeshLoad, path, "the file's scene is incomplete");

  MeshFile out;
  const bool gltf = isGltf(*scene, path);
  // Every material, in Assimp's order, so aiMesh::mMaterialIndex indexes our vector unchanged (including
  // the default material Assimp's OBJ reader puts first).
  out.materials.reserve(scene->mNumMaterials);
  io::EmbeddedImages embedded;
  for (unsigned m = 0; m < scene->mNumMaterials; ++m)
    out.materials.push_back(io::convertAssimpMaterial(*scene, m, path, gltf, embedded));

  Walker walker{*scene, out};
  if (scene->mRootNode) {
    walker.visit(*scene->mRootNode, glm::mat4(1.0f));
  } else {
    // Without a hierarchy every mesh appears once, untransformed.
    aiNode none;
    for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi)
      if (scene->mMeshes[mi]) walker.addMesh(*scene->mMeshes[mi], none, glm::mat4(1.0f));
  }
  return out;
}
#endif  // !PHONG_WITHOUT_ASSIMP

// ---- the finishing steps every mesh goes through ---------------------------------------------------------

namespace io {

bool normaliseInPlace(float& x, float& y, float& z) {
  // In double: a float normal near the top of float's range would overflow its own squared length.
  const double len = std::sqrt(double(x) * x + double(y) * y + double(z) * z);
  if (!(len > 0.0) || !std::isfinite(len)) return false;
  x = static_cast<float>(x / len);
  y = static_cast<float>(y / len);
  z = static_cast<float>(z / len);
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
}

namespace {

// Triangles with the same corners in the same cyclic order as an earlier one. They stay (under the depth
// test LESS the second copy changes no pixel; a copy with the opposite winding is a two-sided face, not a
// duplicate), but a file with many is suspect, so they are counted. Open addressing over triangle numbers:
// linear in the triangle count.
std::size_t countDuplicateTriangles(const Mesh& mesh) {
  const std::size_t n = mesh.indices.size() / 3;
  if (n < 2) return 0;
  auto canonical = [&](std::size_t t) {
    const std::uint32_t* i = &mesh.indices[3 * t];
    const int k = i[0] <= i[1] && i[0] <= i[2] ? 0 : (i[1] <= i[2] ? 1 : 2);
    return std::array<std::uint32_t, 3>{i[k], i[(k + 1) % 3], i[(k + 2) % 3]};
  };
  std::size_t size = 16;
  while (size < 2 * n) size *= 2;
  constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;
  std::vector<std::uint32_t> table(size, kEmpty);
  std::size_t duplicates = 0;
  for (std::size_t t = 0; t < n; ++t) {
    const auto c = canonical(t);
    std::uint64_t h = (std::uint64_t{c[0]} * 0x9E3779B97F4A7C15ull) ^ (std::uint64_t{c[1]} * 0xC2B2AE3D27D4EB4Full) ^
                      (std::uint64_t{c[2]} * 0x165667B19E3779F9ull);
    h ^= h >> 29;
    for (std::size_t s = static_cast<std::size_t>(h) & (size - 1);; s = (s + 1) & (size - 1)) {
      if (table[s] == kEmpty) {
        table[s] = static_cast<std::uint32_t>(t);
        break;
      }
      if (canonical(table[s]) == c) {
        ++duplicates;
        break;
      }
    }
  }
  return duplicates;
}

}  // namespace

void finishMesh(Mesh mesh, std::vector<std::uint32_t> badNormals, MeshFile& out) {
  // Indices out of range would be a reader's bug, not the file's: the readers check them. Drop them anyway
  // (dropDegenerateTriangles does) rather than index out of bounds later.
  out.stats.degenerateDropped += dropDegenerateTriangles(mesh);
  if (mesh.indices.empty()) return;
  out.stats.duplicateTriangles += countDuplicateTriangles(mesh);
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size()) {
    mesh.normals.clear();  // a reader's inconsistency: let the renderer generate them all
    badNormals.clear();
  }
  if (!mesh.uvs.empty() && mesh.uvs.size() != mesh.positions.size()) mesh.uvs.clear();  // likewise
  if (!badNormals.empty() && mesh.hasNormals()) {
    // A zero, non-finite or missing normal has no direction to keep: only those get a generated normal
    // (after the degenerate faces are gone, so they cannot vote); the file's others stay.
    std::vector<bool> used(mesh.positions.size(), false);
    for (std::uint32_t i : mesh.indices) used[i] = true;
    const std::vector<glm::vec3> generated = generateVertexNormals(mesh, NormalWeighting::Angle);
    for (std::uint32_t v : badNormals) {
      if (v >= mesh.positions.size()) continue;
      mesh.normals[v] = generated[v];
      out.stats.normalsRepaired += used[v] ? 1 : 0;
    }
  }
  compactVertices(mesh);
  out.stats.trianglesLoaded += mesh.triangleCount();
  out.meshes.push_back(std::move(mesh));
}

}  // namespace io

namespace {

// ---- reading files --------------------------------------------------------------------------------------

// A read-only view of a whole file, mapped rather than copied: a 100 MB mesh costs no heap for its bytes.
class MappedFile {
 public:
  explicit MappedFile(const std::string& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd_ < 0) fail(ErrorCode::FileUnreadable, path, std::string("cannot open the file: ") + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) fail(ErrorCode::FileUnreadable, path, "not a regular file");
    size_ = static_cast<std::size_t>(st.st_size);
    if (size_ == 0) fail(ErrorCode::MeshLoad, path, "empty file");
    // MAP_POPULATE maps the whole file at once: one fault per page is what made reading slow on a VM.
    void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd_, 0);
    if (p == MAP_FAILED) fail(ErrorCode::FileUnreadable, path, std::string("cannot read the file: ") + std::strerror(errno));
    data_ = static_cast<const char*>(p);
  }
  ~MappedFile() {
    if (data_) ::munmap(const_cast<char*>(data_), size_);
    if (fd_ >= 0) ::close(fd_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  std::string_view bytes() const { return {data_, size_}; }

 private:
  std::string path_;
  int fd_ = -1;
  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

// An OBJ's MTL library, resolved against the OBJ's folder; nullopt when it is missing or not a file.
std::optional<std::string> readSibling(const std::string& objPath, const std::string& name) {
  const fs::path p = fs::path(name).is_absolute() ? fs::path(name) : fs::path(objPath).parent_path() / name;
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return std::nullopt;
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) return std::nullopt;
  return bytes;
}

// ---- Assimp in a child process ----------------------------------------------------------------------------

void writeAll(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

#if defined(PHONG_WITHOUT_ASSIMP)
// What a build without Assimp says of any other format.
constexpr char kNoAssimp[] = "this build reads OBJ, PLY, STL and scene files";
#else
constexpr int kAssimpTimeoutSeconds = 60;  // Assimp reads a 100 MB glTF in a few seconds

// The importer's side, in the child: Assimp's answer for `path` as mesh-wire bytes; never throws.
std::string assimpAnswer(const std::string& path) {
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#if defined(__has_feature)
#if !__has_feature(address_sanitizer) && !__has_feature(thread_sanitizer) && !__has_feature(memory_sanitizer)
#define PHONG_LIMIT_CHILD_MEMORY 1
#endif
#else
#define PHONG_LIMIT_CHILD_MEMORY 1
#endif
#endif
#ifdef PHONG_LIMIT_CHILD_MEMORY
  // A header claiming billions of elements makes Assimp allocate accordingly: cap the child's address
  // space (the sanitizers reserve terabytes of shadow memory, so not under them).
  const rlimit cap{std::uint64_t{16} << 30, std::uint64_t{16} << 30};
  ::setrlimit(RLIMIT_AS, &cap);
#endif
  try {
    return io::encodeMeshAnswer(loadWithAssimp(path));
  } catch (const Error& e) {
    return io::encodeMeshError(e.code(), e.message());
  } catch (const std::bad_alloc&) {
    return io::encodeMeshError(ErrorCode::MeshLoad, "out of memory while importing");
  } catch (const std::exception& e) {
    return io::encodeMeshError(ErrorCode::MeshLoad, std::string("the importer failed: ") + e.what());
  } catch (...) {
    return io::encodeMeshError(ErrorCode::MeshLoad, "the importer failed");
  }
}

// The parent's side: reads the child's answer from `fd` (closing it) until the child closes its end or
// the time is up (then the child is killed), reaps the child, and decodes.
MeshFile awaitAssimpAnswer(pid_t pid, int fd, const std::string& path) {
  std::string bytes;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kAssimpTimeoutSeconds);
  bool timedOut = false;
  char buf[1 << 16];
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timedOut = true;
      break;
    }
    pollfd p{fd, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) continue;
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (n <= 0) break;
    bytes.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  if (timedOut) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timedOut)
    fail(ErrorCode::MeshLoad, path, "the importer (Assimp) did not finish within " +
                                        std::to_string(kAssimpTimeoutSeconds) + " s");
  if (WIFSIGNALED(status))
    fail(ErrorCode::MeshLoad, path,
         std::string("the importer (Assimp) crashed on this file (") + strsignal(WTERMSIG(status)) + ")");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || bytes.empty())
    fail(ErrorCode::MeshLoad, path, "the importer (Assimp) failed without an answer");
  return io::decodeMeshAnswer(bytes, path);
}

// setAssimpHelper's program; empty: fork.
std::mutex helperMutex;
std::vector<std::string> helperCommand;

// Runs loadWithAssimp in a child and reads its answer. The child shares nothing with us but the pipe:
// whatever Assimp does to its memory, the worst outcome here is an error message. The child is forked,
// or, when a helper is set, started with posix_spawn (a vfork-and-exec: no fork handlers, no copy of the
// locks other threads hold).
MeshFile loadWithAssimpIsolated(const std::string& path) {
  std::vector<std::string> helper;
  {
    std::lock_guard lock(helperMutex);
    helper = helperCommand;
  }
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) fail(ErrorCode::MeshLoad, path, "cannot start the importer: pipe failed");
  pid_t pid = -1;
  if (!helper.empty()) {
    helper.push_back(path);
    std::vector<char*> argv;
    for (std::string& a : helper) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);  // the copy loses O_CLOEXEC
    const int error = ::posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (error != 0) {
      ::close(fds[0]);
      ::close(fds[1]);
      fail(ErrorCode::MeshLoad, path, "cannot start the importer " + helper.front() + ": " + std::strerror(error));
    }
  } else {
    pid = ::fork();
    if (pid < 0) {
      ::close(fds[0]);
      ::close(fds[1]);
      fail(ErrorCode::MeshLoad, path, "cannot start the importer: fork failed");
    }
    if (pid == 0) {
      ::close(fds[0]);
      writeAll(fds[1], assimpAnswer(path));
      ::_exit(0);  // no atexit handlers, no flushing of the parent's stdio buffers
    }
  }
  ::close(fds[1]);
  return awaitAssimpAnswer(pid, fds[0], path);
}

// What is cheap to check before Assimp sees a glTF file: that a .gltf is JSON at all (nlohmann's accept()
// is iterative, so deep nesting cannot overflow the stack), and that a GLB's header is a GLB 2 header whose
// length matches the file.
void checkGltf(std::string_view bytes, const std::string& path, bool binary) {
  if (binary) {
    if (bytes.size() < 20 || bytes.substr(0, 4) != "glTF")
      fail(ErrorCode::MeshLoad, path, "not a GLB file (no 'glTF' magic)");
    std::uint32_t version, length;
    std::memcpy(&version, bytes.data() + 4, 4);
    std::memcpy(&length, bytes.data() + 8, 4);
    if (version != 2) fail(ErrorCode::MeshLoad, path, "GLB version " + std::to_string(version) + " (only glTF 2.0 is read)");
    if (length != bytes.size())
      fail(ErrorCode::MeshLoad, path,
           "the GLB header says " + std::to_string(length) + " bytes, the file has " + std::to_string(bytes.size()) +
               " (truncated?)");
    return;
  }
  if (!nlohmann::json::accept(bytes)) fail(ErrorCode::MeshLoad, path, "not a glTF file: not valid JSON");
}

// OFF ("OFF", then the vertex, face and edge counts) is what Assimp's OutOfMemory.off test file abuses: it
// claims 3.5 billion vertices and Assimp loops for minutes. Each vertex takes at least 6 bytes (three
// numbers and their separators) and each face at least 8, so a count the file cannot hold is refused.
void checkOff(std::string_view bytes, const std::string& path) {
  std::istringstream in{std::string(bytes.substr(0, 4096))};
  std::string token;
  std::vector<unsigned long long> counts;
  while (counts.size() < 2 && in >> token) {
    if (token[0] == '#') {
      std::getline(in, token);
      continue;
    }
    if (counts.empty() && token.size() >= 3 && token.compare(token.size() - 3, 3, "OFF") == 0) continue;
    try {
      std::size_t used = 0;
      counts.push_back(std::stoull(token, &used));
      if (used != token.size()) return;  // not a plain OFF header: leave the judgement to Assimp
    } catch (const std::exception&) {
      return;
    }
  }
  if (counts.size() == 2 && (counts[0] > bytes.size() / 6 || counts[1] > bytes.size() / 8))
    fail(ErrorCode::MeshLoad, path,
         "the OFF header claims " + std::to_string(counts[0]) + " vertices and " + std::to_string(counts[1]) +
             " faces, more than the file's " + std::to_string(bytes.size()) + " bytes can hold");
}
#endif  // PHONG_WITHOUT_ASSIMP

}  // namespace

#if defined(PHONG_WITHOUT_ASSIMP)
void setAssimpHelper(std::vector<std::string>) {}  // nothing to start

int runAssimpHelper(const std::string&) {
  writeAll(STDOUT_FILENO, io::encodeMeshError(ErrorCode::MeshLoad, kNoAssimp));
  return 0;
}
#else
void setAssimpHelper(std::vector<std::string> helper) {
  std::lock_guard lock(helperMutex);
  helperCommand = std::move(helper);
}

int runAssimpHelper(const std::string& path) {
  writeAll(STDOUT_FILENO, assimpAnswer(path));
  return 0;
}
#endif

namespace {
std::mutex preloadedMutex;
std::map<std::string, std::shared_ptr<const MeshFile>>& preloaded() {
  static std::map<std::string, std::shared_ptr<const MeshFile>> files;  // by normalised path
  return files;
}
std::string preloadKey(const std::string& path) { return fs::path(path).lexically_normal().string(); }
}  // namespace

void preloadMeshFile(const std::string& path, MeshFile file) {
  auto shared = std::make_shared<const MeshFile>(std::move(file));
  std::lock_guard lock(preloadedMutex);
  preloaded()[preloadKey(path)] = std::move(shared);
}

void forgetPreloadedMeshFile(const std::string& path) {
  std::lock_guard lock(preloadedMutex);
  preloaded().erase(preloadKey(path));
}

MeshFile loadMeshFile(const std::string& path) {
  {
    std::shared_ptr<const MeshFile> given;
    {
      std::lock_guard lock(preloadedMutex);
      const auto it = preloaded().find(preloadKey(path));
      if (it != preloaded().end()) given = it->second;
    }
    if (given) return *given;  // a copy: the caller owns and moves its meshes
  }
  checkFile(path);
  const std::string ext = lowercase(fs::path(path).extension().string());
  MeshFile out;
  {
    const MappedFile file(path);
    const std::string_view bytes = file.bytes();
    if (io::looksLikePly(bytes) || ext == ".ply") {
      out = io::readPly(bytes, path);
    } else if (ext == ".obj") {
      out = io::readObj(bytes, path, [&](const std::string& name) { return readSibling(path, name); });
    } else if (ext == ".stl") {
      out = io::readStl(bytes, path);
    } else {
#if defined(PHONG_WITHOUT_ASSIMP)
      fail(ErrorCode::MeshLoad, path, kNoAssimp);
#else
      if (ext == ".gltf" || ext == ".glb" || bytes.substr(0, 4) == "glTF")
        checkGltf(bytes, path, bytes.substr(0, 4) == "glTF" || ext == ".glb");
      if (ext == ".off") checkOff(bytes, path);
      out = loadWithAssimpIsolated(path);
#endif
    }
  }
  if (out.meshes.empty()) fail(ErrorCode::MeshLoad, path, "no triangles");
  return out;
}

}  // namespace phong
