// src/io/ply_reader.cpp — phong's own PLY reader (src/io/mesh_readers.h).
//
// ascii, binary_little_endian and binary_big_endian; every scalar type (char/int8 … double/float64); the
// `vertex` element's x, y, z (any numeric type), nx, ny, nz when all three are present, and texture
// coordinates as the first pair present of s t, u v, texture_u texture_v, texture_s texture_t (any numeric
// type; PLY's v points up like OBJ's, so phong's is 1 - v: phong/texture.h); the `face`
// element's `vertex_indices` (or `vertex_index`) list with any integer count and item types, fan-triangulated;
// the `tristrips` element's lists, where -1 restarts a strip and every other triangle is flipped to keep the
// winding. Other elements and properties are read past and ignored. Elements may come in any order.
//
// Bounded: the header must end within kMaxHeader bytes; before anything is allocated, each element's
// claimed count times the fewest bytes (binary) or tokens (ascii) one instance can take is checked against
// what follows the header, so a header claiming billions of vertices is refused at once; every list length
// is checked the same way before it is read; indices are checked against the vertex count.
#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "io/decimal.h"
#include "io/mesh_readers.h"

namespace phong::io {
namespace {

constexpr std::size_t kMaxHeader = 1 << 20;  // real headers are a few hundred bytes

// The names writers give texture coordinates, in the order they are looked for (Blender and Assimp write
// s t; others u v or texture_u texture_v).
constexpr std::string_view kUvNames[][2] = {{"s", "t"}, {"u", "v"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}};

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::size_t sizeOf(Type t) {
  switch (t) {
    case Type::Int8:
    case Type::UInt8: return 1;
    case Type::Int16:
    case Type::UInt16: return 2;
    case Type::Int32:
    case Type::UInt32:
    case Type::Float32: return 4;
    case Type::Float64: return 8;
  }
  return 1;
}

bool isInteger(Type t) { return t != Type::Float32 && t != Type::Float64; }

bool typeOf(std::string_view name, Type& t) {
  static constexpr std::pair<std::string_view, Type> kNames[] = {
      {"char", Type::Int8},     {"int8", Type::Int8},      {"uchar", Type::UInt8},    {"uint8", Type::UInt8},
      {"short", Type::Int16},   {"int16", Type::Int16},    {"ushort", Type::UInt16},  {"uint16", Type::UInt16},
      {"int", Type::Int32},     {"int32", Type::Int32},    {"uint", Type::UInt32},    {"uint32", Type::UInt32},
      {"float", Type::Float32}, {"float32", Type::Float32}, {"double", Type::Float64}, {"float64", Type::Float64}};
  for (const auto& [n, type] : kNames)
    if (n == name) {
      t = type;
      return true;
    }
  return false;
}

struct Property {
  std::string name;
  Type type = Type::Float32;  // the item type for a list
  bool list = false;
  Type countType = Type::UInt8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  std::size_t headerLine = 0;
};

enum class Format { Ascii, LittleEndian, BigEndian };

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

std::string printable(std::string_view t) {
  std::string s(t.substr(0, 40));
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7F) c = '?';
  return "'" + s + (t.size() > 40 ? "...'" : "'");
}

class PlyReader {
 public:
  explicit PlyReader(const std::string& path) : path_(path) {}

  MeshFile read(std::string_view bytes) {
    std::size_t dataStart = parseHeader(bytes);
    data_ = bytes.substr(dataStart);
    // Before reading (or allocating) anything: can the data hold what the header claims?
    std::uint64_t need = 0;
    for (const Element& e : elements_) {
      const std::uint64_t per = format_ == Format::Ascii ? minTokens(e) : minBytes(e);
      if (per == 0) continue;
      const std::uint64_t room = format_ == Format::Ascii ? (data_.size() + 1) / 2 : data_.size();
      if (e.count > room / per || need + e.count * per > room)
        failAt(path_, e.headerLine,
               "element '" + e.name + "' claims " + std::to_string(e.count) + " entries, but the " +
                   std::to_string(data_.size()) + " bytes after the header cannot hold them (file truncated?)");
      need += e.count * per;
    }
    for (const Element& e : elements_) readElement(e);
    return build();
  }

 private:
  // ---- header ----

  std::size_t parseHeader(std::string_view bytes) {
    if (!looksLikePly(bytes)) failAt(path_, 1, "not a PLY file (it must start with a line 'ply')");
    std::size_t at = 0, lineNo = 0;
    bool haveFormat = false;
    while (true) {
      if (at >= bytes.size() || at > kMaxHeader)
        failAt(path_, lineNo, at > kMaxHeader ? "the header is longer than 1 MB (no end_header?)"
                                              : "the header has no end_header line");
      const std::size_t nl = bytes.find('\n', at);
      const std::string_view line = bytes.substr(at, nl == std::string_view::npos ? bytes.size() - at : nl - at);
      at = nl == std::string_view::npos ? bytes.size() : nl + 1;
      ++lineNo;
      const std::vector<std::string_view> w = words(line);
      if (lineNo == 1 || w.empty()) continue;  // "ply"
      const std::string_view key = w[0];
      if (key == "comment" || key == "obj_info") continue;
      if (key == "end_header") {
        if (nl == std::string_view::npos && format_ != Format::Ascii)
          failAt(path_, lineNo, "end_header must end with a line break");
        if (!haveFormat) failAt(path_, lineNo, "the header has no format line");
        headerLines_ = lineNo;
        return at;
      }
      if (key == "format") {
        if (w.size() != 3) failAt(path_, lineNo, "expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
        if (w[1] == "ascii") format_ = Format::Ascii;
        else if (w[1] == "binary_little_endian") format_ = Format::LittleEndian;
        else if (w[1] == "binary_big_endian") format_ = Format::BigEndian;
        else failAt(path_, lineNo, "unknown PLY format " + printable(w[1]));
        if (w[2] != "1.0" && w[2] != "1") failAt(path_, lineNo, "unsupported PLY version " + printable(w[2]));
        haveFormat = true;
      } else if (key == "element") {
        if (w.size() != 3) failAt(path_, lineNo, "expected 'element <name> <count>'");
        Element e;
        e.name = std::string(w[1]);
        e.headerLine = lineNo;
        const auto [p, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
        if (ec != std::errc() || p != w[2].data() + w[2].size())
          failAt(path_, lineNo, "bad element count " + printable(w[2]));
        for (const Element& other : elements_)
          if (other.name == e.name) failAt(path_, lineNo, "element '" + e.name + "' is declared twice");
        elements_.push_back(std::move(e));
      } else if (key == "property") {
        if (elements_.empty()) failAt(path_, lineNo, "a property before any element");
        Property p;
        bool ok;
        if (w.size() == 5 && w[1] == "list") {
          p.list = true;
          ok = typeOf(w[2], p.countType) && typeOf(w[3], p.type) && isInteger(p.countType);
          p.name = std::string(w[4]);
        } else {
          ok = w.size() == 3 && typeOf(w[1], p.type);
          if (ok) p.name = std::string(w[2]);
        }
        if (!ok) failAt(path_, lineNo, "bad property line (expected 'property <type> <name>' or 'property list <int type> <type> <name>')");
        elements_.back().properties.push_back(std::move(p));
      } else {
        failAt(path_, lineNo, "unknown header keyword " + printable(key));
      }
    }
  }

  static std::uint64_t minBytes(const Element& e) {
    std::uint64_t n = 0;
    for (const Property& p : e.properties) n += sizeOf(p.list ? p.countType : p.type);
    return n;
  }
  static std::uint64_t minTokens(const Element& e) { return e.properties.size(); }

  // ---- values ----

  // The next value, in the file's format, as double (for coordinates) or int64 (counts and indices).
  template <class T>
  T binaryValue(Type t) {
    const std::size_t n = sizeOf(t);
    if (data_.size() - pos_ < n) truncated();
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    pos_ += n;
    if (format_ == Format::BigEndian) std::reverse(b, b + n);
    switch (t) {
      case Type::Int8: return static_cast<T>(static_cast<std::int8_t>(b[0]));
      case Type::UInt8: return static_cast<T>(b[0]);
      case Type::Int16: { std::int16_t v; std::memcpy(&v, b, 2); return static_cast<T>(v); }
      case Type::UInt16: { std::uint16_t v; std::memcpy(&v, b, 2); return static_cast<T>(v); }
      case Type::Int32: { std::int32_t v; std::memcpy(&v, b, 4); return static_cast<T>(v); }
      case Type::UInt32: { std::uint32_t v; std::memcpy(&v, b, 4); return static_cast<T>(v); }
      case Type::Float32: { float v; std::memcpy(&v, b, 4); return fromFloating<T>(v); }
      case Type::Float64: { double v; std::memcpy(&v, b, 8); return fromFloating<T>(v); }
    }
    return T{};
  }

  // A floating-point value where an integer is wanted must be integral and in range (else it is an error);
  // as a coordinate it is kept as it is (NaN and Inf included: that is data).
  template <class T>
  T fromFloating(double v) {
    if constexpr (std::is_floating_point_v<T>) {
      return v;
    } else {
      if (!(v >= -9.0e15 && v <= 9.0e15) || v != std::floor(v)) failHere("expected an integer, got " + std::to_string(v));
      return static_cast<T>(v);
    }
  }

  std::string_view asciiToken() {
    while (pos_ < data_.size() && (data_[pos_] == ' ' || data_[pos_] == '\t' || data_[pos_] == '\r' ||
                                   data_[pos_] == '\n')) {
      if (data_[pos_] == '\n') ++dataLine_;
      ++pos_;
    }
    if (pos_ == data_.size()) truncated();
    const std::size_t start = pos_;
    while (pos_ < data_.size() && data_[pos_] != ' ' && data_[pos_] != '\t' && data_[pos_] != '\r' &&
           data_[pos_] != '\n')
      ++pos_;
    return data_.substr(start, pos_ - start);
  }

  template <class T>
  T asciiValue(Type t) {
    const std::string_view tok = asciiToken();
    const char* end = tok.data() + tok.size();
    if constexpr (std::is_floating_point_v<T>) {
      double v = 0;
      auto [p, ec] = io::parseDecimal(tok.data(), end, v);
      if (ec == std::errc::result_out_of_range) {
        const bool negative = tok[0] == '-';
        const bool tiny = tok.find("e-") != std::string_view::npos || tok.find("E-") != std::string_view::npos;
        return tiny ? 0.0 : (negative ? -1.0 : 1.0) * std::numeric_limits<double>::infinity();
      }
      if (ec != std::errc() || p != end) failHere("expected a number, got " + printable(tok));
      return v;
    } else {
      long long v = 0;
      auto [p, ec] = std::from_chars(tok.data(), end, v);
      if (ec == std::errc() && p == end) return v;
      double d = 0;  // "3.0" where an integer is declared: accepted when integral
      auto [p2, ec2] = io::parseDecimal(tok.data(), end, d);
      if (ec2 != std::errc() || p2 != end) failHere("expected an integer, got " + printable(tok));
      (void)t;
      return fromFloating<T>(d);
    }
  }

  template <class T>
  T value(Type t) {
    return format_ == Format::Ascii ? asciiValue<T>(t) : binaryValue<T>(t);
  }

  [[noreturn]] void truncated() {
    failHere(element_ ? "the data ends inside element '" + element_->name + "' (file truncated?)"
                      : std::string("the data ends early (file truncated?)"));
  }

  [[noreturn]] void failHere(const std::string& message) {
    const std::string where = element_ ? " (" + element_->name + " " + std::to_string(instance_) + ")" : "";
    if (format_ == Format::Ascii) failAt(path_, headerLines_ + 1 + dataLine_, message + where);
    failAt(path_, 0, message + where);
  }

  // The length of a list, checked against the bytes (or tokens) that could still hold its items.
  std::uint64_t listLength(const Property& p) {
    const long long n = value<long long>(p.countType);
    if (n < 0) failHere("negative list length " + std::to_string(n));
    const std::uint64_t room = format_ == Format::Ascii ? (data_.size() - pos_) / 2 + 1 : (data_.size() - pos_) / sizeOf(p.type);
    if (static_cast<std::uint64_t>(n) > room)
      failHere("a list of " + std::to_string(n) + " items does not fit in the rest of the file (file truncated?)");
    return static_cast<std::uint64_t>(n);
  }

  // ---- elements ----

  void readElement(const Element& e) {
    element_ = &e;
    const bool isVertex = e.name == "vertex", isFace = e.name == "face", isStrips = e.name == "tristrips";
    int x = -1, y = -1, z = -1, nx = -1, ny = -1, nz = -1, indices = -1;
    int uvPair[std::size(kUvNames)][2] = {{-1, -1}, {-1, -1}, {-1, -1}, {-1, -1}};
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      const Property& p = e.properties[i];
      const int k = static_cast<int>(i);
      if (isVertex && !p.list) {
        if (p.name == "x") x = k;
        if (p.name == "y") y = k;
        if (p.name == "z") z = k;
        if (p.name == "nx") nx = k;
        if (p.name == "ny") ny = k;
        if (p.name == "nz") nz = k;
        for (std::size_t q = 0; q < std::size(kUvNames); ++q)
          for (int c = 0; c < 2; ++c)
            if (p.name == kUvNames[q][c] && uvPair[q][c] < 0) uvPair[q][c] = k;
      }
      if ((isFace || isStrips) && (p.name == "vertex_indices" || p.name == "vertex_index") && indices < 0) {
        if (!p.list) failAt(path_, e.headerLine, "'" + p.name + "' of element '" + e.name + "' must be a list");
        if (!isInteger(p.type)) failAt(path_, e.headerLine, "'" + p.name + "' must hold integers");
        indices = k;
      }
    }
    if (isVertex) {
      if (x < 0 || y < 0 || z < 0) failAt(path_, e.headerLine, "the vertex element has no x, y and z properties");
      if (e.count > kMaxElements) failAt(path_, e.headerLine, "too many vertices");
      vertexCount_ = e.count;
      positions_.resize(e.count);
      if (nx >= 0 && ny >= 0 && nz >= 0) normals_.resize(e.count);
      for (const auto& pair : uvPair)
        if (pair[0] >= 0 && pair[1] >= 0) {
          uProperty_ = pair[0];
          vProperty_ = pair[1];
          uvs_.resize(e.count);
          break;
        }
    }
    if ((isFace || isStrips) && indices < 0 && e.count > 0)
      failAt(path_, e.headerLine, "the " + e.name + " element has no vertex_indices list");
    if ((isFace || isStrips) && minBytes(e) >= 4) indices_.reserve(indices_.size() + 3 * e.count);

    if (format_ == Format::LittleEndian && isVertex && fastVertices(e, x, y, z, nx, ny, nz, uProperty_, vProperty_)) return;

    const std::size_t nprops = e.properties.size();
    if (nprops == 0) return;  // nothing to read, however many it claims
    // Where each property of a vertex goes in v (x y z, nx ny nz, u v), or -1 when it is not read.
    std::vector<int> slotOf(nprops, -1);
    if (isVertex) {
      const int used[8] = {x, y, z, nx, ny, nz, uProperty_, vProperty_};
      for (int slot = 0; slot < 8; ++slot)
        if (used[slot] >= 0) slotOf[static_cast<std::size_t>(used[slot])] = slot;
    }
    double v[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (instance_ = 0; instance_ < e.count; ++instance_) {
      for (std::size_t i = 0; i < nprops; ++i) {
        const Property& p = e.properties[i];
        const int k = static_cast<int>(i);
        if (p.list) {
          const std::uint64_t n = listLength(p);
          if (k == indices) {
            isFace ? face(p, n) : strip(p, n);
          } else {
            for (std::uint64_t j = 0; j < n; ++j) skip(p.type);
          }
        } else if (slotOf[i] >= 0) {
          v[slotOf[i]] = value<double>(p.type);
        } else {
          skip(p.type);
        }
      }
      if (isVertex) {
        positions_[instance_] = glm::vec3(toFloat(v[0]), toFloat(v[1]), toFloat(v[2]));
        if (!normals_.empty()) normals_[instance_] = glm::vec3(toFloat(v[3]), toFloat(v[4]), toFloat(v[5]));
        if (!uvs_.empty()) uvs_[instance_] = uvAt(v[6], v[7]);
      }
    }
    element_ = nullptr;
  }

  // Little-endian vertices of fixed-size scalar properties: the common big case, read at memory speed.
  bool fastVertices(const Element& e, int x, int y, int z, int nx, int ny, int nz, int u, int v) {
    std::size_t stride = 0;
    std::vector<std::size_t> offset(e.properties.size());
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      if (e.properties[i].list) return false;
      offset[i] = stride;
      stride += sizeOf(e.properties[i].type);
    }
    auto fetch = [&](const unsigned char* rec, int k) -> double {
      const Property& p = e.properties[static_cast<std::size_t>(k)];
      const unsigned char* b = rec + offset[static_cast<std::size_t>(k)];
      switch (p.type) {
        case Type::Float32: { float f; std::memcpy(&f, b, 4); return f; }
        case Type::Float64: { double d; std::memcpy(&d, b, 8); return d; }
        case Type::Int8: return static_cast<std::int8_t>(b[0]);
        case Type::UInt8: return b[0];
        case Type::Int16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
        case Type::UInt16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
        case Type::Int32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
        case Type::UInt32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
      }
      return 0;
    };
    if (stride * e.count > data_.size() - pos_) truncated();  // checked up front too; cheap to repeat
    const auto* base = reinterpret_cast<const unsigned char*>(data_.data()) + pos_;
    for (std::uint64_t i = 0; i < e.count; ++i) {
      const unsigned char* rec = base + i * stride;
      positions_[i] = glm::vec3(toFloat(fetch(rec, x)), toFloat(fetch(rec, y)), toFloat(fetch(rec, z)));
      if (!normals_.empty())
        normals_[i] = glm::vec3(toFloat(fetch(rec, nx)), toFloat(fetch(rec, ny)), toFloat(fetch(rec, nz)));
      if (!uvs_.empty()) uvs_[i] = uvAt(fetch(rec, u), fetch(rec, v));
    }
    pos_ += stride * e.count;
    element_ = nullptr;
    return true;
  }

  // v flipped in double, so that v = 1 - ε keeps its precision.
  static glm::vec2 uvAt(double u, double v) { return glm::vec2(toFloat(u), toFloat(1.0 - v)); }

  static float toFloat(double d) {
    if (std::isfinite(d) && std::fabs(d) > std::numeric_limits<float>::max())
      return (d < 0 ? -1.0f : 1.0f) * std::numeric_limits<float>::infinity();
    return static_cast<float>(d);
  }

  void skip(Type t) {
    if (format_ == Format::Ascii) {
      asciiToken();  // not parsed: an ignored property may hold anything
      return;
    }
    const std::size_t n = sizeOf(t);
    if (data_.size() - pos_ < n) truncated();
    pos_ += n;
  }

  std::uint32_t index(Type t) {
    const long long i = value<long long>(t);
    if (i < 0 || static_cast<std::uint64_t>(i) > kMaxElements) failHere("vertex index " + std::to_string(i) + " out of range");
    if (static_cast<std::uint64_t>(i) > maxIndex_) {
      maxIndex_ = static_cast<std::uint64_t>(i);
      maxIndexAt_ = element_->name + " " + std::to_string(instance_);
    }
    return static_cast<std::uint32_t>(i);
  }

  void face(const Property& p, std::uint64_t n) {
    if (n < 3) {
      ++stats_.nonTriangleSkipped;
      for (std::uint64_t j = 0; j < n; ++j) index(p.type);
      return;
    }
    const std::uint32_t first = index(p.type);
    std::uint32_t prev = index(p.type);
    for (std::uint64_t j = 2; j < n; ++j) {
      const std::uint32_t cur = index(p.type);
      indices_.insert(indices_.end(), {first, prev, cur});
      prev = cur;
    }
  }

  // A triangle strip: triangle j is (s[j], s[j+1], s[j+2]), with the first two swapped for odd j so that
  // every triangle keeps the strip's winding; -1 ends a strip and starts the next.
  void strip(const Property& p, std::uint64_t n) {
    std::uint32_t a = 0, b = 0;
    std::uint64_t inStrip = 0;
    for (std::uint64_t j = 0; j < n; ++j) {
      const long long raw = value<long long>(p.type);
      if (raw == -1 || (p.type == Type::UInt32 && raw == 0xFFFFFFFFll)) {
        inStrip = 0;
        continue;
      }
      if (raw < 0 || static_cast<std::uint64_t>(raw) > kMaxElements)
        failHere("vertex index " + std::to_string(raw) + " out of range");
      const auto c = static_cast<std::uint32_t>(raw);
      if (static_cast<std::uint64_t>(raw) > maxIndex_) {
        maxIndex_ = static_cast<std::uint64_t>(raw);
        maxIndexAt_ = element_->name + " " + std::to_string(instance_);
      }
      if (inStrip >= 2) {
        if (inStrip % 2 == 0)
          indices_.insert(indices_.end(), {a, b, c});
        else
          indices_.insert(indices_.end(), {b, a, c});
      }
      a = b;
      b = c;
      ++inStrip;
    }
  }

  MeshFile build() {
    if (!indices_.empty() && maxIndex_ >= vertexCount_)
      failAt(path_, 0,
             maxIndexAt_ + ": vertex index " + std::to_string(maxIndex_) + " out of range (the file has " +
                 std::to_string(vertexCount_) + " vertices)");
    MeshFile out;
    out.stats = stats_;
    Mesh mesh;
    mesh.positions = std::move(positions_);
    mesh.indices = std::move(indices_);
    std::vector<std::uint32_t> bad;
    if (!normals_.empty()) {
      for (std::size_t i = 0; i < normals_.size(); ++i)
        if (!normaliseInPlace(normals_[i].x, normals_[i].y, normals_[i].z)) bad.push_back(static_cast<std::uint32_t>(i));
      mesh.normals = std::move(normals_);
    }
    mesh.uvs = std::move(uvs_);
    finishMesh(std::move(mesh), std::move(bad), out);
    return out;
  }

  const std::string& path_;
  Format format_ = Format::Ascii;
  std::vector<Element> elements_;
  std::string_view data_;
  std::size_t pos_ = 0;
  std::size_t headerLines_ = 0, dataLine_ = 0;
  const Element* element_ = nullptr;
  std::uint64_t instance_ = 0;
  std::uint64_t vertexCount_ = 0, maxIndex_ = 0;
  std::string maxIndexAt_;
  std::vector<glm::vec3> positions_, normals_;
  std::vector<glm::vec2> uvs_;  // v flipped; empty when the vertex element has no texture coordinates
  int uProperty_ = -1, vProperty_ = -1;  // the vertex element's texture-coordinate properties
  std::vector<std::uint32_t> indices_;
  MeshFileStats stats_;
};

}  // namespace

bool looksLikePly(std::string_view bytes) {
  return bytes.size() >= 4 && bytes.substr(0, 3) == "ply" && (bytes[3] == '\n' || bytes[3] == '\r');
}

MeshFile readPly(std::string_view bytes, const std::string& path) { return PlyReader(path).read(bytes); }

}  // namespace phong::io
