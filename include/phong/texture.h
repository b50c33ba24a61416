// phong/texture.h — textures: image files decoded once, their mip chains, and how a material samples them.
//
// A Texture is immutable once made and shared by every material that uses its file (std::shared_ptr).
// Texels are RGBA8 as the file stores them (alpha is kept but never used), row 0 the image's top row;
// texture coordinates (u, v) = (0, 0) are the top-left corner of the image and (1, 1) the bottom-right
// (glTF's convention; readers of formats with v up, OBJ and PLY, flip v on loading). A texel (i, j) covers
// [i, i + 1) × [j, j + 1) in texel space (u·width, v·height): its centre is at (i + 0.5, j + 0.5), as in
// OpenGL (OpenGL 4.6 section 8.14.2).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

namespace phong {

// What a coordinate outside [0, 1] reads (OpenGL's GL_REPEAT, GL_CLAMP_TO_EDGE, GL_MIRRORED_REPEAT).
enum class TextureWrap { Repeat, Clamp, Mirror };
// trilinear: bilinear within a mip level, linear between the two nearest levels (GL_LINEAR_MIPMAP_LINEAR,
// magnified: GL_LINEAR); bilinear: level 0 only (GL_LINEAR); nearest: level 0 only (GL_NEAREST).
enum class TextureFilter { Trilinear, Bilinear, Nearest };
// linear: texels are used as stored and colours written as computed (OpenGL without sRGB formats);
// srgb: texels are decoded from sRGB before filtering and the clamped result is encoded to sRGB when
// written (glTF's convention; OpenGL's SRGB8_ALPHA8 textures and GL_FRAMEBUFFER_SRGB).
enum class ColorSpace { Linear, Srgb };

// One level of a mip chain: width × height RGBA8 texels, r in the low byte, row 0 the top row.
struct MipLevel {
  int width = 0, height = 0;
  std::vector<std::uint32_t> texels;
  std::uint32_t at(int x, int y) const { return texels[static_cast<std::size_t>(y) * width + x]; }
};

class Texture {
 public:
  // `name`: where the image came from, for messages (a path, or "<mesh file>: texture 0" when embedded).
  // `rgba`: width × height texels as MipLevel::texels. Throws std::invalid_argument for a size mismatch.
  Texture(std::string name, int width, int height, std::vector<std::uint32_t> rgba);

  const std::string& name() const { return name_; }
  int width() const { return levels_[0][0].width; }
  int height() const { return levels_[0][0].height; }
  const MipLevel& image() const { return levels_[0][0]; }  // level 0, without building any chain

  // The mip chain used under colour space `space`: level 0 is the image; level k + 1 halves level k
  // (each side max(1, floor(side / 2)), glGenerateMipmap's sizes), each texel the mean of the 2×2 texels
  // (2×1 or 1×2 where a side is 1) it covers — under srgb averaged in linear light and encoded again —
  // rounded to the nearest 8-bit value; an odd side's last row or column is left out, as Mesa's box
  // filter does. Built on first use, once (thread-safe).
  const std::vector<MipLevel>& levels(ColorSpace space) const;

 private:
  std::string name_;
  mutable std::array<std::vector<MipLevel>, 2> levels_;  // by ColorSpace; [space][0] is the image
  mutable std::array<std::once_flag, 2> built_;
};

// The largest width or height a texture may have (OpenGL implementations' GL_MAX_TEXTURE_SIZE, Mesa's
// included, is 16384): a file claiming more is an error before anything is decoded.
inline constexpr int kMaxTextureSide = 16384;

// Decodes a PNG, JPEG, TGA or BMP file (or its bytes, for textures embedded in a mesh file). Throws
// phong::Error naming `path` / `name`: FileNotFound, FileUnreadable (not an image, truncated, or larger
// than maxSide on a side).
std::shared_ptr<const Texture> loadTexture(const std::string& path, int maxSide = kMaxTextureSide);
std::shared_ptr<const Texture> decodeTexture(std::span<const std::uint8_t> bytes, const std::string& name,
                                             int maxSide = kMaxTextureSide);

// A material's map: the image as the scene or mesh file names it and, once loaded, its texture. A map
// with neither is absent. `embedded`: the encoded image inside a mesh file (a GLB's buffer view), decoded
// in place of reading `path`.
struct TextureMap {
  std::string path;  // as written in the scene file (relative to it), or resolved for a mesh file's maps
  std::shared_ptr<const Texture> texture;
  std::shared_ptr<const std::vector<std::uint8_t>> embedded;

  bool present() const { return texture != nullptr || !path.empty(); }
  bool operator==(const TextureMap&) const = default;
};

}  // namespace phong
