// The importer child's answer as bytes (src/io/mesh_wire.h).
#include "io/mesh_wire.h"

#include <concepts>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <type_traits>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace phong::io {
namespace {

// The first value of an answer: which of the two it is.
enum class AnswerKind : std::uint8_t { MeshFile, Error };

struct ErrorAnswer {
  ErrorCode code = ErrorCode::MeshLoad;
  std::string message;
};

// ---- the fields of each type, in the order they travel -------------------------------------------------
// `io` is an Encoder (reading the fields) or a Decoder (writing them): one list for both directions.

template <class T>
using Plain = std::remove_const_t<T>;

// The child never decodes images: `texture` stays null and does not travel. An embedded image travels
// with every map that uses it; the decoder shares one copy between the maps of the same path.
template <class Io, class T>
  requires std::same_as<Plain<T>, TextureMap>
void fields(Io& io, T& t) {
  io(t.path);
  io(t.embedded);
  io.shareEmbedded(t);
}

template <class Io, class M>
  requires std::same_as<Plain<M>, Material>
void fields(Io& io, M& m) {
  io(m.name);
  io(m.ambient);
  io(m.diffuse);
  io(m.specular);
  io(m.emission);
  io(m.shininess);
  io(m.diffuseMap);
  io(m.ambientMap);
  io(m.specularMap);
  io(m.emissionMap);
  io(m.textureWrap);
  io(m.textureFilter);
}

template <class Io, class S>
  requires std::same_as<Plain<S>, MeshFileStats>
void fields(Io& io, S& s) {
  io(s.trianglesLoaded);
  io(s.degenerateDropped);
  io(s.nonTriangleSkipped);
  io(s.duplicateTriangles);
  io(s.normalsRepaired);
  io(s.uvsMissing);
}

template <class Io, class M>
  requires std::same_as<Plain<M>, Mesh>
void fields(Io& io, M& m) {
  io(m.name);
  io(m.positions);
  io(m.normals);
  io(m.uvs);
  io(m.indices);
  io(m.materialIndex);
}

template <class Io, class F>
  requires std::same_as<Plain<F>, MeshFile>
void fields(Io& io, F& f) {
  io(f.meshes);
  io(f.materials);
  io(f.stats);
}

template <class Io, class E>
  requires std::same_as<Plain<E>, ErrorAnswer>
void fields(Io& io, E& e) {
  io(e.code);
  io(e.message);
}

// Values copied as their bytes: numbers, enumerations, vectors of two or three floats.
template <class T>
concept Bytes = std::is_arithmetic_v<T> || std::is_enum_v<T> || std::same_as<T, glm::vec2> || std::same_as<T, glm::vec3>;

using EmbeddedImage = std::shared_ptr<const std::vector<std::uint8_t>>;

// The types with a field list above.
template <class T>
concept Described = std::same_as<T, TextureMap> || std::same_as<T, Material> || std::same_as<T, MeshFileStats> || std::same_as<T, Mesh> ||
                    std::same_as<T, MeshFile> || std::same_as<T, ErrorAnswer>;

// A string or a vector is its element count (64 bits), then its elements.
class Encoder {
 public:
  std::string bytes;

  template <Bytes T>
  void operator()(const T& v) {
    append(&v, sizeof v);
  }
  void operator()(const std::string& s) {
    count(s.size());
    append(s.data(), s.size());
  }
  template <class T>
  void operator()(const std::vector<T>& v) {
    count(v.size());
    if constexpr (Bytes<T>) {
      append(v.data(), v.size() * sizeof(T));
    } else {
      for (const T& element : v) (*this)(element);
    }
  }
  template <Described T>
  void operator()(const T& v) {
    fields(*this, v);
  }
  // An embedded image: a presence flag, then its bytes.
  void operator()(const EmbeddedImage& image) {
    (*this)(static_cast<std::uint8_t>(image != nullptr));
    if (image) (*this)(*image);
  }
  void shareEmbedded(const TextureMap&) {}

 private:
  void count(std::size_t n) { (*this)(static_cast<std::uint64_t>(n)); }
  void append(const void* p, std::size_t n) {
    if (n > 0) bytes.append(static_cast<const char*>(p), n);  // an empty vector's data() may be null
  }
};

struct Malformed {};

class Decoder {
 public:
  explicit Decoder(std::string_view bytes) : bytes_(bytes) {}

  template <Bytes T>
  void operator()(T& v) {
    take(&v, sizeof v);
  }
  void operator()(std::string& s) {
    s.resize(count(1));
    take(s.data(), s.size());
  }
  template <class T>
  void operator()(std::vector<T>& v) {
    if constexpr (Bytes<T>) {
      v.resize(count(sizeof(T)));
      take(v.data(), v.size() * sizeof(T));
    } else {
      v.resize(count(1));  // each element takes at least a byte: a count the bytes cannot hold is refused
      for (T& element : v) (*this)(element);
    }
  }
  template <Described T>
  void operator()(T& v) {
    fields(*this, v);
  }
  void operator()(EmbeddedImage& image) {
    std::uint8_t present = 0;
    (*this)(present);
    if (present > 1) throw Malformed{};
    if (!present) return image.reset();
    auto bytes = std::make_shared<std::vector<std::uint8_t>>();
    (*this)(*bytes);
    image = std::move(bytes);
  }
  void shareEmbedded(TextureMap& map) {
    if (!map.embedded) return;
    const auto [it, inserted] = embedded_.try_emplace(map.path, map.embedded);
    if (!inserted && *it->second == *map.embedded) map.embedded = it->second;
  }

  bool atEnd() const { return at_ == bytes_.size(); }

 private:
  // An element count, refused when the bytes left cannot hold that many elements of `minBytes` each.
  std::size_t count(std::size_t minBytes) {
    std::uint64_t n = 0;
    (*this)(n);
    if (n > (bytes_.size() - at_) / minBytes) throw Malformed{};
    return static_cast<std::size_t>(n);
  }
  void take(void* p, std::size_t n) {
    if (n > bytes_.size() - at_) throw Malformed{};
    if (n > 0) std::memcpy(p, bytes_.data() + at_, n);
    at_ += n;
  }

  std::string_view bytes_;
  std::size_t at_ = 0;
  std::map<std::string, EmbeddedImage> embedded_;  // by map path
};

}  // namespace

std::string encodeMeshAnswer(const MeshFile& file) {
  Encoder e;
  e(AnswerKind::MeshFile);
  e(file);
  return std::move(e.bytes);
}

std::string encodeMeshError(ErrorCode code, const std::string& message) {
  Encoder e;
  e(AnswerKind::Error);
  e(ErrorAnswer{code, message});
  return std::move(e.bytes);
}

MeshFile decodeMeshAnswer(std::string_view bytes, const std::string& path) {
  Decoder d(bytes);
  try {
    AnswerKind kind{};
    d(kind);
    if (kind == AnswerKind::Error) {
      ErrorAnswer error;
      d(error);
      if (d.atEnd()) throw Error(error.code, path, "", error.message);
    } else if (kind == AnswerKind::MeshFile) {
      MeshFile file;
      d(file);
      if (d.atEnd()) return file;
    }
  } catch (const Malformed&) {
  } catch (const std::length_error&) {
  }
  throw Error(ErrorCode::MeshLoad, path, "", "the importer (Assimp) gave a malformed answer");
}

}  // namespace phong::io
