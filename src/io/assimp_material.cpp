// Assimp materials as phong Materials (src/io/assimp_material.h). Runs in the importer child: nothing here
// may reach the parent but the Material it returns.
#include "io/assimp_material.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>

#include <assimp/material.h>
#include <glm/vec3.hpp>

#include "io/gltf_material.h"
#include "io/image_decode.h"
#include "phong/error.h"
#include "phong/texture.h"

namespace phong::io {
namespace {

namespace fs = std::filesystem;

bool getColor(const aiMaterial& m, const char* key, unsigned type, unsigned index, glm::vec3& out) {
  aiColor4D c;
  if (m.Get(key, type, index, c) != aiReturn_SUCCESS) return false;
  if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b)) return false;
  out = glm::vec3(c.r, c.g, c.b);
  return true;
}

std::optional<float> getFloat(const aiMaterial& m, const char* key, unsigned type, unsigned index) {
  float f = 0;
  if (m.Get(key, type, index, f) != aiReturn_SUCCESS || !std::isfinite(f)) return std::nullopt;
  return f;
}

// RFC 3986 percent-escapes, as glTF writes its URIs ("my%20image.png").
std::string percentDecoded(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

// An uncompressed embedded image (aiTexel rows, b g r a, top row first) as a 32-bit TGA, so that every
// embedded image reaches the scene loader as encoded bytes it decodes like a file.
std::vector<std::uint8_t> tgaFromTexels(const aiTexture& t) {
  std::vector<std::uint8_t> out(18, 0);
  out[2] = 2;  // uncompressed true-colour
  out[12] = static_cast<std::uint8_t>(t.mWidth & 0xFF);
  out[13] = static_cast<std::uint8_t>(t.mWidth >> 8);
  out[14] = static_cast<std::uint8_t>(t.mHeight & 0xFF);
  out[15] = static_cast<std::uint8_t>(t.mHeight >> 8);
  out[16] = 32;
  out[17] = 0x28;  // 8 alpha bits, origin at the top left
  const std::size_t n = std::size_t{t.mWidth} * t.mHeight;
  out.reserve(18 + 4 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const aiTexel& p = t.pcData[i];
    out.insert(out.end(), {p.b, p.g, p.r, p.a});
  }
  return out;
}

class MapReader {
 public:
  MapReader(const aiScene& scene, const aiMaterial& material, const std::string& meshPath, bool gltf,
            EmbeddedImages& embedded)
      : scene_(scene), material_(material), meshPath_(meshPath), gltf_(gltf), embedded_(embedded) {}

  // The material's first texture of `type` as a map; absent (empty path) when it has none.
  TextureMap map(aiTextureType type) const {
    TextureMap map;
    aiString file;
    if (material_.GetTextureCount(type) == 0 || material_.GetTexture(type, 0, &file) != aiReturn_SUCCESS ||
        file.length == 0)
      return map;
    const auto [texture, index] = scene_.GetEmbeddedTextureAndIndex(file.C_Str());
    if (texture && index >= 0 && static_cast<unsigned>(index) < scene_.mNumTextures) {
      map.embedded = embeddedBytes(static_cast<unsigned>(index));
      map.path = meshPath_ + "#texture" + std::to_string(index);
      return map;
    }
    std::string name = gltf_ ? percentDecoded(file.C_Str()) : std::string(file.C_Str());
    std::replace(name.begin(), name.end(), '\\', '/');
    const fs::path p(name);
    map.path = (p.is_absolute() ? p : fs::path(meshPath_).parent_path() / p).lexically_normal().string();
    return map;
  }

  std::optional<TextureWrap> wrap(aiTextureType type) const {
    int mode = 0;
    if (material_.GetTextureCount(type) == 0 ||
        material_.Get(AI_MATKEY_MAPPINGMODE_U(type, 0), mode) != aiReturn_SUCCESS)
      return std::nullopt;
    switch (mode) {
      case aiTextureMapMode_Wrap: return TextureWrap::Repeat;
      case aiTextureMapMode_Mirror: return TextureWrap::Mirror;
      case aiTextureMapMode_Clamp:
      case aiTextureMapMode_Decal: return TextureWrap::Clamp;  // decal: clamp to a transparent border
      default: return std::nullopt;
    }
  }

  // The image of a map as pixels, for statistics; nullopt when it cannot be read.
  std::optional<DecodedImage> decode(const TextureMap& map) const {
    try {
      if (map.embedded) return decodeImage(*map.embedded, map.path, kMaxTextureSide);
      std::ifstream in(map.path, std::ios::binary);
      if (!in) return std::nullopt;
      const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
      return decodeImage(bytes, map.path, kMaxTextureSide);
    } catch (const Error&) {
      return std::nullopt;
    }
  }

 private:
  std::shared_ptr<const std::vector<std::uint8_t>> embeddedBytes(unsigned index) const {
    if (embedded_.bytes.size() < scene_.mNumTextures) embedded_.bytes.resize(scene_.mNumTextures);
    auto& slot = embedded_.bytes[index];
    if (!slot) {
      const aiTexture& t = *scene_.mTextures[index];
      if (t.mHeight == 0) {  // compressed (PNG, JPEG, ...): mWidth bytes
        const auto* data = reinterpret_cast<const std::uint8_t*>(t.pcData);
        slot = std::make_shared<const std::vector<std::uint8_t>>(data, data + t.mWidth);
      } else {
        slot = std::make_shared<const std::vector<std::uint8_t>>(tgaFromTexels(t));
      }
    }
    return slot;
  }

  const aiScene& scene_;
  const aiMaterial& material_;
  const std::string& meshPath_;
  bool gltf_;
  EmbeddedImages& embedded_;
};

// The mean of one 8-bit channel (0 = r … 3 = a) of an image, in [0, 1].
float channelMean(const DecodedImage& image, int channel) {
  if (image.rgba.empty()) return 1.0f;
  double sum = 0;
  for (std::uint32_t t : image.rgba) sum += (t >> (8 * channel)) & 0xFF;
  return static_cast<float>(sum / (255.0 * static_cast<double>(image.rgba.size())));
}

// glTF's metallic-roughness (docs/lighting.md, "Materials from glTF files").
void applyMetallicRoughness(const aiMaterial& am, const MapReader& maps, Material& m) {
  const std::optional<float> metallicFactor = getFloat(am, AI_MATKEY_METALLIC_FACTOR);
  if (!metallicFactor) return;  // not a metallic-roughness material (KHR_materials_pbrSpecularGlossiness)
  glm::vec3 base(1.0f);
  if (!getColor(am, AI_MATKEY_BASE_COLOR, base)) getColor(am, AI_MATKEY_COLOR_DIFFUSE, base);
  float metallic = *metallicFactor;
  float roughness = getFloat(am, AI_MATKEY_ROUGHNESS_FACTOR).value_or(1.0f);
  // glTF's metallicRoughnessTexture: metalness in blue, roughness in green, multiplying the factors.
  // Phong's Ms and Msh are one value per material, so the texture contributes its mean.
  const TextureMap texture = maps.map(aiTextureType_METALNESS);
  if (texture.present()) {
    if (const std::optional<DecodedImage> image = maps.decode(texture)) {
      metallic *= channelMean(*image, 2);
      roughness *= channelMean(*image, 1);
    }
  }
  const PhongFromPbr phong = phongFromMetallicRoughness(base, metallic, roughness);
  m.diffuse = phong.diffuse;
  m.specular = phong.specular;
  m.shininess = phong.shininess;
}

}  // namespace

Material convertAssimpMaterial(const aiScene& scene, unsigned index, const std::string& meshPath, bool gltf,
                               EmbeddedImages& embedded) {
  Material m;  // OpenGL's defaults where the file says nothing: Ka 0.2, Kd 0.8, Ks 0, Ke 0, shininess 0
  if (index >= scene.mNumMaterials || !scene.mMaterials[index]) return m;
  const aiMaterial& am = *scene.mMaterials[index];
  aiString name;
  if (am.Get(AI_MATKEY_NAME, name) == aiReturn_SUCCESS && name.length > 0)
    m.name = name.C_Str();
  else
    m.name = "material " + std::to_string(index);

  getColor(am, AI_MATKEY_COLOR_AMBIENT, m.ambient);
  glm::vec3 diffuse;
  // glTF's base colour is the closest thing it has to Kd; Assimp copies it into the diffuse key too, but
  // reading the base colour first keeps working if a later Assimp stops doing so.
  if (gltf && getColor(am, AI_MATKEY_BASE_COLOR, diffuse))
    m.diffuse = diffuse;
  else if (getColor(am, AI_MATKEY_COLOR_DIFFUSE, diffuse))
    m.diffuse = diffuse;
  getColor(am, AI_MATKEY_COLOR_SPECULAR, m.specular);
  getColor(am, AI_MATKEY_COLOR_EMISSIVE, m.emission);
  if (const std::optional<float> shininess = getFloat(am, AI_MATKEY_SHININESS)) m.shininess = std::max(*shininess, 0.0f);

  const MapReader maps(scene, am, meshPath, gltf, embedded);
  if (gltf) {
    applyMetallicRoughness(am, maps, m);
    if (const std::optional<float> strength = getFloat(am, AI_MATKEY_EMISSIVE_INTENSITY))
      m.emission *= std::max(*strength, 0.0f);  // KHR_materials_emissive_strength
    m.diffuseMap = maps.map(aiTextureType_BASE_COLOR);
    if (!m.diffuseMap.present()) m.diffuseMap = maps.map(aiTextureType_DIFFUSE);
    m.emissionMap = maps.map(aiTextureType_EMISSIVE);
  } else {
    m.diffuseMap = maps.map(aiTextureType_DIFFUSE);
    m.ambientMap = maps.map(aiTextureType_AMBIENT);
    m.specularMap = maps.map(aiTextureType_SPECULAR);
    m.emissionMap = maps.map(aiTextureType_EMISSIVE);
  }
  for (aiTextureType type : {aiTextureType_BASE_COLOR, aiTextureType_DIFFUSE, aiTextureType_AMBIENT,
                             aiTextureType_SPECULAR, aiTextureType_EMISSIVE})
    if (const std::optional<TextureWrap> wrap = maps.wrap(type)) {
      m.textureWrap = *wrap;
      break;
    }
  return m;
}

}  // namespace phong::io
