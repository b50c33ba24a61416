// tests/fuzz/fuzz_texture.cpp — libFuzzer target for the texture decoder (phong::decodeTexture: the size
// check of src/io/png.cpp, then stb_image), the mip chains and the sampler.
//
// The input is an image file's bytes (PNG, JPEG, TGA, BMP seeds in corpus/texture). Decoding may throw
// phong::Error (FileUnreadable, one line) and nothing else; a texture it returns must have its size, a mip
// chain down to 1×1 that halves as glGenerateMipmap, and every sample, whatever the coordinates (NaN and
// infinities included) and the filter and wrap, must be a colour in [0, 1].
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <span>
#include <string>

#include "phong/error.h"
#include "phong/texture.h"
#include "texture/sampling.h"

namespace {

void check(bool ok) {
  if (!ok) std::abort();  // libFuzzer reports the input as a crash
}

void checkChain(const std::vector<phong::MipLevel>& levels, int width, int height) {
  check(!levels.empty() && levels[0].width == width && levels[0].height == height);
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const phong::MipLevel& l = levels[i];
    check(l.texels.size() == static_cast<std::size_t>(l.width) * static_cast<std::size_t>(l.height));
    if (i > 0) check(l.width == std::max(1, levels[i - 1].width / 2) && l.height == std::max(1, levels[i - 1].height / 2));
  }
  check(levels.back().width == 1 && levels.back().height == 1);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::shared_ptr<const phong::Texture> t;
  try {
    t = phong::decodeTexture(std::span(data, size), "fuzz-input", 1024);
  } catch (const phong::Error& e) {
    check(e.code() == phong::ErrorCode::FileUnreadable);
    check(std::string(e.what()).find('\n') == std::string::npos);  // one line, always
    return 0;
  }
  check(t->width() >= 1 && t->width() <= 1024 && t->height() >= 1 && t->height() <= 1024);
  const float special[] = {0.0f, 0.5f, -0.25f, 1.0f, 7.3f, -1e30f, 1e30f, std::numeric_limits<float>::quiet_NaN(),
                           std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()};
  for (phong::ColorSpace space : {phong::ColorSpace::Linear, phong::ColorSpace::Srgb}) {
    checkChain(t->levels(space), t->width(), t->height());
    for (phong::TextureWrap wrap : {phong::TextureWrap::Repeat, phong::TextureWrap::Clamp, phong::TextureWrap::Mirror})
      for (phong::TextureFilter filter :
           {phong::TextureFilter::Trilinear, phong::TextureFilter::Bilinear, phong::TextureFilter::Nearest}) {
        const phong::texture::Sampler s{&t->levels(space), wrap, filter, space};
        for (std::size_t i = 0; i < std::size(special); ++i) {
          const float u = special[i], v = special[(i * 7 + size) % std::size(special)];
          const float d = special[(i * 3 + 1) % std::size(special)];
          const phong::texture::UvDerivatives deriv{{d, 0.0f}, {0.0f, d * 0.5f}};
          const glm::vec3 c = phong::texture::sample(s, {u, v}, deriv);
          for (int k = 0; k < 3; ++k) check(c[k] >= 0.0f && c[k] <= 1.0f + 1e-5f);  // weights summing to 1, rounded
        }
      }
  }
  return 0;
}
