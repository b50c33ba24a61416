// src/io/assimp_material.h — internal: an Assimp material as a phong Material (include/phong/scene.h), with
// the maps it names (src/io/mesh_loader.cpp calls it in the importer child, for every format Assimp reads).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <assimp/scene.h>

#include "phong/scene.h"

namespace phong::io {

// The encoded bytes of the scene's embedded images (aiScene::mTextures), each made once however many
// materials use it; indexed like mTextures.
struct EmbeddedImages {
  std::vector<std::shared_ptr<const std::vector<std::uint8_t>>> bytes;
};

// Material `index` of `scene`, read from the file `meshPath`:
// - colours: Ka, Kd, Ks, Ke, shininess as the file gives them; for glTF (`gltf`) baseColorFactor,
//   metallicFactor and roughnessFactor through phongFromMetallicRoughness (src/io/gltf_material.h) — with a
//   metallicRoughnessTexture, the factors times the texture's mean metalness (blue) and roughness (green),
//   since Phong's Ms and Msh have no map — and emissiveFactor (times KHR_materials_emissive_strength);
// - maps: diffuse, ambient, specular and emissive textures (glTF: baseColorTexture and emissiveTexture
//   only); an external image's path resolved against the mesh file's folder (glTF URIs percent-decoded);
//   an embedded one ("*N", or a name Assimp matches to an embedded image) as `embedded` bytes named
//   "<meshPath>#textureN"; texture left null;
// - textureWrap from the diffuse map's (else the first map's) U mapping mode (glTF's sampler wrapS).
Material convertAssimpMaterial(const aiScene& scene, unsigned index, const std::string& meshPath, bool gltf,
                               EmbeddedImages& embedded);

}  // namespace phong::io
