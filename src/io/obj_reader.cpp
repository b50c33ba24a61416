// src/io/obj_reader.cpp — phong's own Wavefront OBJ (+MTL) reader (src/io/mesh_readers.h).
//
// Reads v, vt, vn, f (v, v/vt, v//vn, v/vt/vn corners; negative = relative; quads and n-gons fan-triangulated,
// which keeps their winding), p and l (counted and skipped), o and g (mesh names), usemtl and mtllib (MTL:
// newmtl, Ka, Kd, Ks, Ke, Ns, map_Ka, map_Kd, map_Ks, map_Ke), comments, CRLF and a UTF-8 byte-order mark.
// Everything else (vp, s, free-form curves, other maps) is ignored. One mesh per material used, in the order
// of first use: splitting per `o`/`g` as well would let a file with a `g` before every face make a million
// meshes.
//
// Texture coordinates: OBJ's v points up (v = 0 is the image's bottom row), phong's down (phong/texture.h),
// so `vt u v` is stored as (u, 1 - v). A vertex is one (position, texture coordinate, normal) triple. In a
// file without any `vt` line, the vt indices of faces are ignored, as they always were (they index
// nothing); otherwise they are checked like the others. Corners without vt in a mesh that has them get
// (0, 0) and are counted (MeshFileStats::uvsMissing).
//
// Bounded: nothing is allocated beyond what the lines present need, every index is checked against the
// vertices read so far (OBJ indices refer backwards), and no step is worse than linear in the file size (the
// corner → vertex map is a hash table, so one position with a million different normals stays linear).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "io/decimal.h"
#include "io/mesh_readers.h"

namespace phong::io {
namespace {

constexpr std::uint32_t kNone = 0xFFFFFFFFu;

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// Walks the whitespace-separated tokens of one line; a '#' starts a comment that ends the line.
class Tokens {
 public:
  explicit Tokens(std::string_view line) : p_(line.data()), end_(line.data() + line.size()) {}

  bool next(std::string_view& token) {
    while (p_ < end_ && isSpace(*p_)) ++p_;
    if (p_ == end_ || *p_ == '#') return false;
    const char* start = p_;
    while (p_ < end_ && !isSpace(*p_)) ++p_;
    token = std::string_view(start, static_cast<std::size_t>(p_ - start));
    return true;
  }

  // The rest of the line, trimmed (names may contain spaces: `usemtl my material`).
  std::string_view rest() {
    while (p_ < end_ && isSpace(*p_)) ++p_;
    const char* e = end_;
    while (e > p_ && isSpace(e[-1])) --e;
    return std::string_view(p_, static_cast<std::size_t>(e - p_));
  }

 private:
  const char* p_;
  const char* end_;
};

// A float as OBJ writers print them: anything std::from_chars reads ("nan", "inf", "1e-7"), a leading '+',
// and MSVC's "1.#IND" / "1.#INF" / "1.#QNAN". Values beyond float's range become ±inf or 0 (data, which
// the degenerate-triangle check drops), never undefined behaviour.
bool parseFloat(std::string_view t, float& out) {
  if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);
  double d = 0;
  const auto [ptr, ec] = io::parseDecimal(t.data(), t.data() + t.size(), d);
  const char* end = t.data() + t.size();
  if (ec == std::errc::result_out_of_range) {
    // from_chars leaves d alone; decide between overflow and underflow by the exponent's sign.
    const auto e = t.find_first_of("eE");
    const bool underflow = e != std::string_view::npos && e + 1 < t.size() && t[e + 1] == '-';
    const bool negative = !t.empty() && t[0] == '-';
    out = underflow ? 0.0f : (negative ? -1.0f : 1.0f) * std::numeric_limits<float>::infinity();
    return ptr == end;
  }
  if (ec != std::errc()) return false;
  if (ptr != end) {
    const std::string_view tail(ptr, static_cast<std::size_t>(end - ptr));
    if (tail == "#IND" || tail == "#QNAN" || tail == "#SNAN" || tail == "#IND00" || tail == "#QNAN0")
      d = std::numeric_limits<double>::quiet_NaN();
    else if (tail == "#INF" || tail == "#INF00")
      d = d < 0 ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    else
      return false;
  }
  if (std::isfinite(d) && std::fabs(d) > std::numeric_limits<float>::max())
    out = (d < 0 ? -1.0f : 1.0f) * std::numeric_limits<float>::infinity();
  else
    out = static_cast<float>(d);
  return true;
}

std::string quoted(std::string_view t) {
  std::string s(t.substr(0, 40));
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7F) c = '?';
  return "'" + s + (t.size() > 40 ? "...'" : "'");
}

// A corner as the file writes it: position, texture coordinate and normal indices (kNone when absent).
struct Corner {
  std::uint32_t v, t, n;
  bool operator==(const Corner&) const = default;
};

// An open-addressing map from a corner to the mesh's vertex, for the corners whose position already has a
// vertex with another normal or texture coordinate (seams): linear probing in a power-of-two table that
// doubles at half load, so each lookup is O(1) amortised whatever the file does.
class CornerMap {
 public:
  // The value stored for `key`, inserting `fresh` when absent; sets `inserted`.
  std::uint32_t find(const Corner& key, std::uint32_t fresh, bool& inserted) {
    if (2 * (used_ + 1) > keys_.size()) grow();
    std::size_t i = slot(key);
    while (keys_[i].v != kNone) {
      if (keys_[i] == key) {
        inserted = false;
        return values_[i];
      }
      i = (i + 1) & mask_;
    }
    keys_[i] = key;
    values_[i] = fresh;
    ++used_;
    inserted = true;
    return fresh;
  }

 private:
  std::size_t slot(const Corner& key) const {
    const std::uint64_t h = ((std::uint64_t{key.v} << 32) | key.n) * 0x9E3779B97F4A7C15ull ^
                            std::uint64_t{key.t} * 0xC2B2AE3D27D4EB4Full;
    return static_cast<std::size_t>(h >> 20) & mask_;
  }
  void grow() {
    std::vector<Corner> oldKeys = std::move(keys_);
    std::vector<std::uint32_t> oldValues = std::move(values_);
    const std::size_t size = std::max<std::size_t>(64, 2 * oldKeys.size());
    keys_.assign(size, kEmpty);
    values_.assign(size, 0);
    mask_ = size - 1;
    for (std::size_t j = 0; j < oldKeys.size(); ++j) {
      if (oldKeys[j].v == kNone) continue;
      std::size_t i = slot(oldKeys[j]);
      while (keys_[i].v != kNone) i = (i + 1) & mask_;
      keys_[i] = oldKeys[j];
      values_[i] = oldValues[j];
    }
  }

  static constexpr Corner kEmpty{kNone, kNone, kNone};  // a real corner always has a position
  std::vector<Corner> keys_;
  std::vector<std::uint32_t> values_;
  std::size_t mask_ = 0, used_ = 0;
};

// The faces of one `usemtl` name, as position, normal and texture-coordinate indices (kNone when absent).
struct Group {
  std::string material;  // as `usemtl` named it; "" before any usemtl
  std::string name;      // the `o`/`g` in force at its first face
  std::vector<std::uint32_t> v, n;  // 3 per triangle
  std::vector<std::uint32_t> t;     // empty until the group's first corner with a vt; then as v
  bool anyNormal = false, anyUv = false;
  std::size_t cornersWithoutUv = 0;  // as written in its faces (before fan triangulation)
};

// A map statement's image: its options (MTL spec, "Texture map statements") read past, the file name the
// rest of the line (names may contain spaces; Windows exporters write backslashes), resolved against the
// MTL file's folder. `-clamp on` makes the material's wrap mode clamp: phong has one wrap mode per material.
void readMap(Tokens& tokens, std::string_view tag, const std::string& path, std::size_t lineNo, Material& m,
             TextureMap& map) {
  // The options, with the number of arguments each takes: on/off switches, required numbers, and up to
  // three numbers (-o, -s, -t: u [v [w]]).
  enum class Args { Switch, Numbers1, Numbers2, UpTo3, Channel };
  static constexpr std::pair<std::string_view, Args> kOptions[] = {
      {"-blendu", Args::Switch},  {"-blendv", Args::Switch},   {"-cc", Args::Switch},
      {"-clamp", Args::Switch},   {"-bm", Args::Numbers1},     {"-boost", Args::Numbers1},
      {"-texres", Args::Numbers1}, {"-mm", Args::Numbers2},    {"-o", Args::UpTo3},
      {"-s", Args::UpTo3},        {"-t", Args::UpTo3},         {"-imfchan", Args::Channel}};
  const std::string what(tag);
  while (true) {
    Tokens before = tokens;
    std::string_view option;
    if (!tokens.next(option) || option.size() < 2 || option[0] != '-' || (option[1] >= '0' && option[1] <= '9')) {
      tokens = before;
      break;
    }
    const auto* known = std::find_if(std::begin(kOptions), std::end(kOptions),
                                     [&](const auto& o) { return o.first == option; });
    if (known == std::end(kOptions)) failAt(path, lineNo, "unknown option " + quoted(option) + " in " + what);
    std::string_view arg;
    float number = 0;
    switch (known->second) {
      case Args::Switch:
        if (!tokens.next(arg) || (arg != "on" && arg != "off"))
          failAt(path, lineNo, std::string(option) + " in " + what + " needs 'on' or 'off'");
        if (option == "-clamp" && arg == "on") m.textureWrap = TextureWrap::Clamp;
        break;
      case Args::Numbers1:
      case Args::Numbers2:
        for (int k = known->second == Args::Numbers1 ? 1 : 2; k > 0; --k)
          if (!tokens.next(arg) || !parseFloat(arg, number))
            failAt(path, lineNo, std::string(option) + " in " + what + " needs " +
                                     (known->second == Args::Numbers1 ? "a number" : "2 numbers"));
        break;
      case Args::UpTo3: {
        if (!tokens.next(arg) || !parseFloat(arg, number))
          failAt(path, lineNo, std::string(option) + " in " + what + " needs 1 to 3 numbers");
        for (int k = 0; k < 2; ++k) {
          Tokens at = tokens;
          if (!tokens.next(arg) || !parseFloat(arg, number)) {
            tokens = at;
            break;
          }
        }
        break;
      }
      case Args::Channel:
        if (!tokens.next(arg) || arg.size() != 1 || std::string_view("rgbmlz").find(arg[0]) == std::string_view::npos)
          failAt(path, lineNo, "-imfchan in " + what + " needs one of r, g, b, m, l, z");
        break;
    }
  }
  std::string name(tokens.rest());
  if (name.empty()) failAt(path, lineNo, what + " needs a file name");
  std::replace(name.begin(), name.end(), '\\', '/');
  const std::filesystem::path file(name);
  map.path = (file.is_absolute() ? file : std::filesystem::path(path).parent_path() / file).lexically_normal().string();
}

void readMtl(std::string_view bytes, const std::string& path, std::vector<Material>& materials) {
  if (bytes.size() >= 3 && std::memcmp(bytes.data(), "\xEF\xBB\xBF", 3) == 0) bytes.remove_prefix(3);
  Material* current = nullptr;
  std::size_t lineNo = 0;
  while (!bytes.empty()) {
    const std::size_t nl = bytes.find('\n');
    const std::string_view line = bytes.substr(0, nl);
    bytes.remove_prefix(nl == std::string_view::npos ? bytes.size() : nl + 1);
    ++lineNo;
    Tokens tokens(line);
    std::string_view tag;
    if (!tokens.next(tag)) continue;
    if (tag == "newmtl") {
      materials.emplace_back();
      current = &materials.back();
      current->name = std::string(tokens.rest());
      continue;
    }
    if (!current) continue;
    glm::vec3* colour = tag == "Ka" ? &current->ambient
                        : tag == "Kd" ? &current->diffuse
                        : tag == "Ks" ? &current->specular
                        : tag == "Ke" ? &current->emission
                                      : nullptr;
    if (colour) {
      float c[3];
      int n = 0;
      std::string_view t;
      while (n < 3 && tokens.next(t)) {
        if (!parseFloat(t, c[n])) {
          // "Kd spectral file.rfl" and "Kd xyz ..." are legal MTL that phong does not model: keep the default.
          if (n == 0 && (t == "spectral" || t == "xyz")) break;
          failAt(path, lineNo, "expected a number in " + std::string(tag) + ", got " + quoted(t));
        }
        ++n;
      }
      if (n == 1) c[1] = c[2] = c[0];  // one value is a grey
      if (n == 1 || n == 3)
        for (int k = 0; k < 3; ++k)
          if (std::isfinite(c[k])) (*colour)[k] = c[k];
      if (n == 2) failAt(path, lineNo, std::string(tag) + " needs 1 or 3 numbers");
    } else if (TextureMap* map = tag == "map_Kd"   ? &current->diffuseMap
                                 : tag == "map_Ka" ? &current->ambientMap
                                 : tag == "map_Ks" ? &current->specularMap
                                 : tag == "map_Ke" ? &current->emissionMap
                                                   : nullptr) {
      readMap(tokens, tag, path, lineNo, *current, *map);
    } else if (tag == "Ns") {
      std::string_view t;
      float ns = 0;
      if (!tokens.next(t) || !parseFloat(t, ns)) failAt(path, lineNo, "expected a number after Ns");
      if (std::isfinite(ns)) current->shininess = std::max(ns, 0.0f);
    }
  }
}

class ObjReader {
 public:
  ObjReader(const std::string& path, const SiblingReader& siblings) : path_(path), siblings_(siblings) {}

  MeshFile read(std::string_view bytes) {
    if (bytes.size() >= 2 && ((bytes[0] == '\xFE' && bytes[1] == '\xFF') || (bytes[0] == '\xFF' && bytes[1] == '\xFE')))
      failAt(path_, 0, "UTF-16 text is not supported; save the OBJ file as UTF-8");
    if (bytes.size() >= 3 && std::memcmp(bytes.data(), "\xEF\xBB\xBF", 3) == 0) bytes.remove_prefix(3);
    reserve(bytes);
    while (!bytes.empty()) {
      const std::size_t nl = bytes.find('\n');
      line(bytes.substr(0, nl));
      bytes.remove_prefix(nl == std::string_view::npos ? bytes.size() : nl + 1);
    }
    return build();
  }

 private:
  // One quick pass counting `v`, `vt`, `vn` and `f` lines, so the big arrays are allocated once at their size
  // (growing them by doubling costs copies and, on a virtual machine, expensive page faults). Bounded by
  // the file: every counted line is at least 2 bytes.
  void reserve(std::string_view bytes) {
    std::size_t v = 0, vn = 0, vt = 0, f = 0;
    for (std::size_t at = 0; at + 2 < bytes.size();) {
      const char* p = bytes.data() + at;
      if (p[0] == 'v' && (p[1] == ' ' || p[1] == '\t')) ++v;
      else if (p[0] == 'v' && p[1] == 'n') ++vn;
      else if (p[0] == 'v' && p[1] == 't') ++vt;
      else if (p[0] == 'f' && (p[1] == ' ' || p[1] == '\t')) ++f;
      const void* nl = std::memchr(p, '\n', bytes.size() - at);
      if (!nl) break;
      at = static_cast<std::size_t>(static_cast<const char*>(nl) - bytes.data()) + 1;
    }
    positions_.reserve(v);
    normals_.reserve(vn);
    uvs_.reserve(vt);
    haveUvs_ = vt > 0;
    firstGroupCorners_ = 3 * f;
  }

  void line(std::string_view text) {
    ++lineNo_;
    Tokens tokens(text);
    std::string_view tag;
    if (!tokens.next(tag)) return;
    switch (tag[0]) {
      case 'v':
        if (tag.size() == 1) return vertex(tokens, positions_, "v");
        if (tag == "vn") return vertex(tokens, normals_, "vn");
        if (tag == "vt") return texcoord(tokens);
        return;  // vp: not used
      case 'f':
        if (tag.size() == 1 || tag == "fo") return face(tokens);
        return;
      case 'p':
      case 'l':
        if (tag.size() == 1) {
          // Points and polylines have nothing to shade: counted (per point, per segment) and skipped.
          std::size_t n = 0;
          std::string_view t;
          while (tokens.next(t)) ++n;
          stats_.nonTriangleSkipped += tag[0] == 'p' ? n : (n > 0 ? n - 1 : 0);
        }
        return;
      case 'o':
      case 'g':
        if (tag.size() == 1) objectName_ = std::string(tokens.rest());
        return;
      case 'u':
        if (tag == "usemtl") useMaterial(std::string(tokens.rest()));
        return;
      case 'm':
        if (tag == "mtllib") materialLibrary(tokens.rest());
        return;
      default: return;
    }
  }

  void vertex(Tokens& tokens, std::vector<glm::vec3>& out, const char* what) {
    float c[3];
    for (float& x : c) {
      std::string_view t;
      if (!tokens.next(t)) failAt(path_, lineNo_, std::string(what) + " needs 3 numbers");
      if (!parseFloat(t, x)) failAt(path_, lineNo_, "expected a number in " + std::string(what) + ", got " + quoted(t));
    }
    if (out.size() >= kMaxElements) failAt(path_, lineNo_, "too many vertices");
    out.emplace_back(c[0], c[1], c[2]);  // a 4th number (w) or vertex colours are ignored
  }

  // `vt u [v [w]]`: v defaults to 0 (the spec's default), w is ignored; stored with v flipped (top down).
  void texcoord(Tokens& tokens) {
    float c[2] = {0.0f, 0.0f};
    std::string_view t;
    if (!tokens.next(t)) failAt(path_, lineNo_, "vt needs 1 to 3 numbers");
    if (!parseFloat(t, c[0])) failAt(path_, lineNo_, "expected a number in vt, got " + quoted(t));
    if (tokens.next(t) && !parseFloat(t, c[1])) failAt(path_, lineNo_, "expected a number in vt, got " + quoted(t));
    if (uvs_.size() >= kMaxElements) failAt(path_, lineNo_, "too many texture coordinates");
    uvs_.emplace_back(c[0], 1.0f - c[1]);
    haveUvs_ = true;  // also when the counting pass missed an indented `vt`
  }

  // A 1-based index, or negative relative to the `count` read so far, as a 0-based index.
  std::uint32_t resolve(std::string_view t, std::size_t count, const char* what) {
    long long i = 0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), i);
    if (ec != std::errc() || ptr != t.data() + t.size())
      failAt(path_, lineNo_, std::string("bad ") + what + " index " + quoted(t));
    const long long n = static_cast<long long>(count);
    const std::string w(what);
    const std::string plural = w == "vertex" ? (n == 1 ? "vertex" : "vertices") : (n == 1 ? w : w + "s");
    if (i == 0) failAt(path_, lineNo_, std::string(what) + " index 0 is invalid (OBJ indices start at 1)");
    const long long r = i > 0 ? i - 1 : n + i;
    if (r < 0 || r >= n)
      failAt(path_, lineNo_,
             std::string(what) + " index " + std::to_string(i) + " out of range (" + std::to_string(n) + " " +
                 plural + " so far)");
    return static_cast<std::uint32_t>(r);
  }

  void face(Tokens& tokens) {
    corners_.clear();
    std::string_view t;
    while (tokens.next(t)) {
      // v, v/vt, v//vn or v/vt/vn
      const std::size_t s1 = t.find('/');
      const std::string_view v = t.substr(0, s1);
      std::string_view vt, vn;
      if (s1 != std::string_view::npos) {
        const std::size_t s2 = t.find('/', s1 + 1);
        vt = t.substr(s1 + 1, s2 == std::string_view::npos ? std::string_view::npos : s2 - s1 - 1);
        if (s2 != std::string_view::npos) vn = t.substr(s2 + 1);
      }
      Corner c{resolve(v, positions_.size(), "vertex"), kNone, kNone};
      if (!vt.empty() && haveUvs_) c.t = resolve(vt, uvs_.size(), "texture coordinate");
      if (!vn.empty()) c.n = resolve(vn, normals_.size(), "normal");
      corners_.push_back(c);
    }
    if (corners_.size() < 3) {
      ++stats_.nonTriangleSkipped;  // a point, a line, or an empty `f`
      return;
    }
    Group& g = currentGroup();
    std::size_t withoutUv = 0;
    for (const Corner& c : corners_) withoutUv += c.t == kNone ? 1 : 0;
    g.cornersWithoutUv += withoutUv;
    if (withoutUv < corners_.size() && !g.anyUv) {
      g.anyUv = true;
      g.t.reserve(g.v.capacity());
      g.t.assign(g.v.size(), kNone);  // the group's first corner with a vt: the earlier ones had none
    }
    for (std::size_t k = 1; k + 1 < corners_.size(); ++k)
      for (const Corner& c : {corners_[0], corners_[k], corners_[k + 1]}) {
        g.v.push_back(c.v);
        g.n.push_back(c.n);
        if (g.anyUv) g.t.push_back(c.t);
        g.anyNormal |= c.n != kNone;
      }
  }

  Group& currentGroup() {
    if (current_ == kNone) {
      const auto [it, inserted] = groupOf_.try_emplace(material_, static_cast<std::uint32_t>(groups_.size()));
      if (inserted) {
        groups_.emplace_back();
        groups_.back().material = material_;
        groups_.back().name = objectName_;
        if (groups_.size() == 1) {
          // Most files have one material: give it room for a triangle per face line (quads grow it once).
          groups_.back().v.reserve(firstGroupCorners_);
          groups_.back().n.reserve(firstGroupCorners_);
        }
      }
      current_ = it->second;
    }
    return groups_[current_];
  }

  void useMaterial(std::string name) {
    material_ = std::move(name);
    current_ = kNone;
  }

  void materialLibrary(std::string_view names) {
    // `mtllib a.mtl b.mtl` names several files, but a single name may contain spaces: try it whole first.
    if (names.empty()) return;
    if (loadLibrary(std::string(names))) return;
    Tokens tokens(names);
    std::string_view t;
    while (tokens.next(t)) loadLibrary(std::string(t));
  }

  bool loadLibrary(std::string name) {
    std::replace(name.begin(), name.end(), '\\', '/');  // Windows exporters write .\dir\file.mtl
    if (!siblings_) return false;
    const std::optional<std::string> bytes = siblings_(name);
    if (!bytes) return false;  // a missing MTL leaves its materials undefined, as in every OBJ reader
    readMtl(*bytes, (std::filesystem::path(path_).parent_path() / name).string(), materials_);
    return true;
  }

  MeshFile build() {
    MeshFile out;
    out.stats = stats_;
    out.materials = materials_;
    std::map<std::string, int> byName;
    for (std::size_t m = 0; m < materials_.size(); ++m) byName.try_emplace(materials_[m].name, static_cast<int>(m));

    // Normals normalised once, so each vertex that uses one just copies it.
    std::vector<bool> normalOk(normals_.size());
    for (std::size_t i = 0; i < normals_.size(); ++i) {
      glm::vec3& n = normals_[i];
      normalOk[i] = normaliseInPlace(n.x, n.y, n.z);
    }

    // Position index → the first vertex made from it in the current mesh; only the entries a mesh touched
    // are reset, so many small meshes cost no more than one big one.
    std::vector<std::uint32_t> first(positions_.size(), kNone);
    std::vector<std::uint32_t> touched;
    for (Group& g : groups_) {
      Mesh mesh;
      mesh.name = g.name;
      const auto it = byName.find(g.material);
      mesh.materialIndex = it == byName.end() ? -1 : it->second;
      CornerMap seams;
      std::vector<std::uint32_t> normalOf;  // per vertex: the file's normal index (or kNone)
      std::vector<std::uint32_t> uvOf;      // per vertex: the file's texture-coordinate index (or kNone)
      std::vector<std::uint32_t> badNormals;
      const bool anyUv = g.anyUv;
      if (anyUv) out.stats.uvsMissing += g.cornersWithoutUv;
      mesh.indices.reserve(g.v.size());
      for (std::size_t c = 0; c < g.v.size(); ++c) {
        const std::uint32_t v = g.v[c], n = g.n[c], t = anyUv ? g.t[c] : kNone;
        std::uint32_t vertex = first[v];
        bool inserted = false;
        if (vertex == kNone) {
          vertex = first[v] = static_cast<std::uint32_t>(mesh.positions.size());
          touched.push_back(v);
          inserted = true;
        } else if ((g.anyNormal && normalOf[vertex] != n) || (anyUv && uvOf[vertex] != t)) {
          vertex = seams.find(Corner{v, t, n}, static_cast<std::uint32_t>(mesh.positions.size()), inserted);
        }
        if (inserted) {
          mesh.positions.push_back(positions_[v]);
          if (anyUv) {
            uvOf.push_back(t);
            mesh.uvs.push_back(t == kNone ? glm::vec2(0.0f) : uvs_[t]);
          }
          if (g.anyNormal) {
            normalOf.push_back(n);
            const bool ok = n != kNone && normalOk[n];
            mesh.normals.push_back(ok ? normals_[n] : glm::vec3(0.0f));
            if (!ok) badNormals.push_back(vertex);  // zero, non-finite or missing in a mesh that has normals
          }
        }
        mesh.indices.push_back(vertex);
      }
      for (std::uint32_t v : touched) first[v] = kNone;
      touched.clear();
      std::vector<std::uint32_t>().swap(g.v);
      std::vector<std::uint32_t>().swap(g.n);
      std::vector<std::uint32_t>().swap(g.t);
      finishMesh(std::move(mesh), std::move(badNormals), out);
    }
    return out;
  }

  const std::string& path_;
  const SiblingReader& siblings_;
  std::size_t lineNo_ = 0;
  std::vector<glm::vec3> positions_, normals_;
  std::vector<glm::vec2> uvs_;  // v already flipped
  bool haveUvs_ = false;        // the file has a `vt` line: face vt indices are used
  std::vector<Corner> corners_;
  std::vector<Group> groups_;
  std::map<std::string, std::uint32_t> groupOf_;
  std::uint32_t current_ = kNone;
  std::string material_, objectName_;
  std::vector<Material> materials_;
  MeshFileStats stats_;
  std::size_t firstGroupCorners_ = 0;
};

}  // namespace

MeshFile readObj(std::string_view bytes, const std::string& path, const SiblingReader& siblings) {
  return ObjReader(path, siblings).read(bytes);
}

}  // namespace phong::io
