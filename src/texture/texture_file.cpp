// Textures from image files (phong/texture.h): read, checked, decoded.
#include <bit>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "io/image_decode.h"
#include "phong/error.h"
#include "phong/texture.h"

namespace phong {

static_assert(std::endian::native == std::endian::little, "texels are stored as little-endian RGBA words");

std::shared_ptr<const Texture> decodeTexture(std::span<const std::uint8_t> bytes, const std::string& name, int maxSide) {
  io::DecodedImage image = io::decodeImage(bytes, name, maxSide);
  return std::make_shared<const Texture>(name, image.width, image.height, std::move(image.rgba));
}

std::shared_ptr<const Texture> loadTexture(const std::string& path, int maxSide) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) throw Error(ErrorCode::FileNotFound, path, "", "no such image file");
  if (fs::is_directory(status)) throw Error(ErrorCode::FileUnreadable, path, "", "is a directory, not an image file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::FileUnreadable, path, "", std::string("cannot open: ") + std::strerror(errno));
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw Error(ErrorCode::FileUnreadable, path, "", "read error");
  return decodeTexture(bytes, path, maxSide);
}

}  // namespace phong
