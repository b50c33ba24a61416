// src/io/stl_reader.cpp — phong's own STL reader, binary and ASCII (src/io/mesh_readers.h).
//
// Binary: an 80-byte header, a little-endian uint32 triangle count, then 50 bytes per triangle (facet
// normal, three vertices, a 16-bit attribute). The count is checked against the file size before anything
// is allocated. A file whose size is exactly 84 + 50·count is binary even when its header starts with
// "solid" (some exporters write that); otherwise a file starting with "solid" is ASCII.
// ASCII: `solid … facet normal n n n / outer loop / vertex x y z ×3 / endloop / endfacet … endsolid`;
// each solid becomes one mesh. A loop of more than three vertices is fan-triangulated.
//
// STL has no shared vertices: each triangle gets three of its own, with the facet normal as their normal
// (what the file says: flat facets). A zero or non-finite facet normal is repaired from the geometry.
// Welding is left to the renderer's normal generation, which treats equal positions as one vertex.
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "io/decimal.h"
#include "io/mesh_readers.h"

namespace phong::io {
namespace {

float readFloatLE(const unsigned char* b) {
  std::uint32_t u = std::uint32_t{b[0]} | std::uint32_t{b[1]} << 8 | std::uint32_t{b[2]} << 16 | std::uint32_t{b[3]} << 24;
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

void addFacet(Mesh& mesh, std::vector<std::uint32_t>& bad, glm::vec3 n, const glm::vec3* v, std::size_t count) {
  const bool ok = normaliseInPlace(n.x, n.y, n.z);
  for (std::size_t k = 1; k + 1 < count; ++k) {
    for (const glm::vec3& p : {v[0], v[k], v[k + 1]}) {
      const auto i = static_cast<std::uint32_t>(mesh.positions.size());
      mesh.positions.push_back(p);
      mesh.normals.push_back(ok ? n : glm::vec3(0.0f));
      if (!ok) bad.push_back(i);
      mesh.indices.push_back(i);
    }
  }
}

MeshFile readBinary(std::string_view bytes, const std::string& path) {
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::uint64_t count =
      std::uint64_t{b[80]} | std::uint64_t{b[81]} << 8 | std::uint64_t{b[82]} << 16 | std::uint64_t{b[83]} << 24;
  const std::uint64_t need = 84 + 50 * count;
  if (bytes.size() < need)
    failAt(path, 0,
           "binary STL header claims " + std::to_string(count) + " triangles (" + std::to_string(need) +
               " bytes), but the file has " + std::to_string(bytes.size()) + " bytes (truncated?)");
  MeshFile out;
  Mesh mesh;
  mesh.positions.reserve(3 * count);
  mesh.normals.reserve(3 * count);
  mesh.indices.reserve(3 * count);
  std::vector<std::uint32_t> bad;
  for (std::uint64_t t = 0; t < count; ++t) {
    const unsigned char* f = b + 84 + 50 * t;
    const glm::vec3 n(readFloatLE(f), readFloatLE(f + 4), readFloatLE(f + 8));
    glm::vec3 v[3];
    for (int k = 0; k < 3; ++k) v[k] = glm::vec3(readFloatLE(f + 12 + 12 * k), readFloatLE(f + 16 + 12 * k), readFloatLE(f + 20 + 12 * k));
    addFacet(mesh, bad, n, v, 3);
  }
  finishMesh(std::move(mesh), std::move(bad), out);
  return out;
}

class AsciiStl {
 public:
  AsciiStl(std::string_view bytes, const std::string& path) : s_(bytes), path_(path) {}

  MeshFile read() {
    MeshFile out;
    std::string_view t;
    while (next(t)) {
      if (t != "solid") fail("expected 'solid', got " + printable(t));
      restOfLine();  // the solid's name, which may contain spaces
      Mesh mesh;
      mesh.name = name_;
      std::vector<std::uint32_t> bad;
      while (true) {
        if (!next(t)) fail("the file ends inside a solid (no endsolid)");
        if (t == "endsolid") {
          restOfLine();
          break;
        }
        if (t != "facet") fail("expected 'facet' or 'endsolid', got " + printable(t));
        expect("normal");
        const glm::vec3 n = vec3();
        expect("outer");
        expect("loop");
        corners_.clear();
        while (true) {
          if (!next(t)) fail("the file ends inside a facet");
          if (t == "endloop") break;
          if (t != "vertex") fail("expected 'vertex' or 'endloop', got " + printable(t));
          corners_.push_back(vec3());
        }
        expect("endfacet");
        if (corners_.size() < 3) {
          ++out.stats.nonTriangleSkipped;
          continue;
        }
        if (mesh.positions.size() + 3 * corners_.size() > kMaxElements) fail("too many triangles");
        addFacet(mesh, bad, n, corners_.data(), corners_.size());
      }
      finishMesh(std::move(mesh), std::move(bad), out);
    }
    return out;
  }

 private:
  static bool space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

  bool next(std::string_view& t) {
    while (at_ < s_.size() && space(s_[at_])) {
      if (s_[at_] == '\n') ++line_;
      ++at_;
    }
    if (at_ == s_.size()) return false;
    const std::size_t start = at_;
    while (at_ < s_.size() && !space(s_[at_])) ++at_;
    t = s_.substr(start, at_ - start);
    return true;
  }

  void restOfLine() {
    const std::size_t nl = s_.find('\n', at_);
    std::string_view rest = s_.substr(at_, nl == std::string_view::npos ? std::string_view::npos : nl - at_);
    while (!rest.empty() && space(rest.front())) rest.remove_prefix(1);
    while (!rest.empty() && space(rest.back())) rest.remove_suffix(1);
    name_ = std::string(rest.substr(0, 200));
    at_ = nl == std::string_view::npos ? s_.size() : nl;
  }

  void expect(std::string_view word) {
    std::string_view t;
    if (!next(t)) fail("the file ends where '" + std::string(word) + "' was expected");
    if (t != word) fail("expected '" + std::string(word) + "', got " + printable(t));
  }

  glm::vec3 vec3() {
    glm::vec3 v;
    for (int k = 0; k < 3; ++k) {
      std::string_view t;
      if (!next(t)) fail("the file ends inside a vector");
      double d = 0;
      if (t.size() > 1 && t[0] == '+') t.remove_prefix(1);
      const auto [p, ec] = io::parseDecimal(t.data(), t.data() + t.size(), d);
      if (ec == std::errc::result_out_of_range) {
        d = t.find("e-") != std::string_view::npos || t.find("E-") != std::string_view::npos
                ? 0.0
                : (t[0] == '-' ? -1.0 : 1.0) * std::numeric_limits<double>::infinity();
      } else if (ec != std::errc() || p != t.data() + t.size()) {
        fail("expected a number, got " + printable(t));
      }
      v[k] = std::isfinite(d) && std::fabs(d) > std::numeric_limits<float>::max()
                 ? (d < 0 ? -1.0f : 1.0f) * std::numeric_limits<float>::infinity()
                 : static_cast<float>(d);
    }
    return v;
  }

  static std::string printable(std::string_view t) {
    std::string s(t.substr(0, 40));
    for (char& c : s)
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7F) c = '?';
    return "'" + s + (t.size() > 40 ? "...'" : "'");
  }

  [[noreturn]] void fail(const std::string& message) { failAt(path_, line_, message); }

  std::string_view s_;
  const std::string& path_;
  std::size_t at_ = 0, line_ = 1;
  std::string name_;
  std::vector<glm::vec3> corners_;
};

bool startsWithSolid(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\r' || bytes[i] == '\n')) ++i;
  return bytes.substr(i, 5) == "solid" && (i + 5 == bytes.size() || std::isspace(static_cast<unsigned char>(bytes[i + 5])));
}

}  // namespace

MeshFile readStl(std::string_view bytes, const std::string& path) {
  if (bytes.size() >= 84) {
    const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
    const std::uint64_t count =
        std::uint64_t{b[80]} | std::uint64_t{b[81]} << 8 | std::uint64_t{b[82]} << 16 | std::uint64_t{b[83]} << 24;
    if (bytes.size() == 84 + 50 * count) return readBinary(bytes, path);
  }
  if (startsWithSolid(bytes)) return AsciiStl(bytes, path).read();
  if (bytes.size() < 84) failAt(path, 0, "too short for a binary STL (" + std::to_string(bytes.size()) + " bytes) and not ASCII STL");
  return readBinary(bytes, path);  // reports the count that does not match the size
}

}  // namespace phong::io
