// phong/mesh.h — triangle meshes, the primitives, and vertex-normal generation.
//
// A Mesh is an indexed triangle list in its own object space. Normals, when present, are one per position
// and of unit length. Meshes are immutable once loaded and shared between objects (std::shared_ptr).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace phong {

struct Mesh {
  std::string name;
  std::vector<glm::vec3> positions;  // object space
  std::vector<glm::vec3> normals;    // object space, unit; empty, or positions.size() entries
  // Texture coordinates, empty or positions.size() entries: (0, 0) the image's top-left corner, v down
  // (phong/texture.h; the OBJ and PLY readers flip their v-up coordinates).
  std::vector<glm::vec2> uvs;
  std::vector<std::uint32_t> indices;  // 3 per triangle, counter-clockwise front faces
  int materialIndex = -1;            // into MeshFile::materials; -1 = the file gave none

  std::size_t triangleCount() const { return indices.size() / 3; }
  bool hasNormals() const { return !normals.empty() && normals.size() == positions.size(); }
  bool hasUvs() const { return !uvs.empty() && uvs.size() == positions.size(); }
};

// How vertex normals are generated from face normals. All three treat vertices at the same position as one
// vertex, so a seam in the file's vertex layout (a UV or normal split) does not split the average.
enum class NormalWeighting {
  Average,  // the unweighted mean of the unit normals of the faces around a vertex (Gouraud 1971)
  Area,     // faces weighted by their area (the sum of unnormalised cross products)
  Angle,    // faces weighted by the corner angle at the vertex (Thürmer and Wüthrich 1998)
};

// One unit normal per position of `mesh`, generated from its faces. A vertex whose weighted sum vanishes
// (no faces, or faces that cancel) gets the normal of the first face that uses it, or +Z if none does.
std::vector<glm::vec3> generateVertexNormals(const Mesh& mesh, NormalWeighting weighting);

// Checks a mesh built in code (the Python module's arrays) for what would make it meaningless: a position
// that is not finite, an index not below positions.size(), normals or uvs neither absent nor one per
// position, a normal that is zero or not finite, a uv that is not finite. Normalises the normals. Throws
// phong::Error(InvalidValue) with `name` as the file and the element as the location ("vertices[12]",
// "faces[3]", "normals[0]", "uvs[5]").
// Degenerate triangles are not an error (the renderer culls them).
void checkMesh(Mesh& mesh, const std::string& name);

// Drops triangles that have a repeated index or zero (or non-finite) area. Returns how many were dropped.
std::size_t dropDegenerateTriangles(Mesh& mesh);

// The primitives (a scene file names them by phong/names.h: `{"primitive": "sphere"}`), each with exact
// analytic normals and counter-clockwise front faces seen from outside. Arguments are validated by the
// scene parser; these functions assume positive sizes and counts >= 3 (segments), >= 2 (rings), >= 1
// (subdivisions).
//
// Texture coordinates (phong/texture.h: (0, 0) the image's top-left, v down), each picture upright and not
// mirrored seen from outside. The plane and the cube always have them; the sphere and the torus only
// with `withUvs`, which doubles their seam vertices (and gives the sphere one pole vertex per segment):
// without it their vertices, triangles and every value are exactly as before textures existed.
// - plane: u = (x + size/2) / size, v = (z + size/2) / size (u along +X, v along +Z: upright seen from
//   +Y with -Z up).
// - cube: the whole image on each face; the four sides with +Y up (u along -Z on +X, +Z on -X, +X on +Z,
//   -X on -Z), the top (+Y) with -Z up (u along +X, v along +Z), the bottom (-Y) with +Z up (u along +X,
//   v along -Z).
// - sphere: u = longitude / 2π, longitude 0 at +Z growing toward +X (u = 0 and u = 1 on the seam at +Z);
//   v = colatitude / π, 0 at the north pole (+Y) and 1 at the south pole. The pole vertex of segment j
//   has u = (j + 1/2) / segments.
// - torus: u = major angle / 2π (0 at +Z, growing toward +X), v = 1 - minor angle / 2π (the minor angle
//   0 on the outer equator, growing toward +Y): both seams, u = 0|1 at +Z and v = 0|1 on the outer equator.
enum class PrimitiveKind { Sphere, Cube, Plane, Torus };
Mesh makeSphere(float radius, int segments, int rings, bool withUvs = false);  // centred, poles on ±Y
Mesh makeCube(float size);                     // axis-aligned, centred, 24 vertices (flat faces)
Mesh makePlane(float size, int subdivisions);  // in XZ at y = 0, facing +Y
Mesh makeTorus(float R, float r, int segments, int rings, bool withUvs = false);  // around Y; R major, r minor

}  // namespace phong
