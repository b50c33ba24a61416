// Textures (issue 19): mip chains, the sampler's wrap, filter and level of detail, the equation with maps
// in each shading mode, the colour spaces, and bad image files. Every expected value is computed here
// independently: OpenGL's formulas in double precision, written from the specification, not from
// src/texture.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <zlib.h>

#include "phong/aov.h"
#include "phong/error.h"
#include "phong/explain.h"
#include "phong/image.h"
#include "phong/render.h"
#include "phong/scene_io.h"
#include "phong/scene_writer.h"
#include "phong/texture.h"

using namespace phong;
namespace fs = std::filesystem;

namespace {

std::uint32_t rgba(int r, int g, int b) {
  return static_cast<std::uint32_t>(r) | static_cast<std::uint32_t>(g) << 8 | static_cast<std::uint32_t>(b) << 16 |
         0xff000000u;
}
int channel(std::uint32_t t, int c) { return static_cast<int>((t >> (8 * c)) & 0xffu); }

std::vector<std::uint32_t> noise(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<std::uint32_t> t(static_cast<std::size_t>(w) * h);
  for (auto& v : t) v = rgba(static_cast<int>(rng() % 256), static_cast<int>(rng() % 256), static_cast<int>(rng() % 256));
  return t;
}

double srgbDecode(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double srgbEncode(double l) { return l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1 / 2.4) - 0.055; }

// A square in z = 0 covering [−1, 1]², seen by an orthographic camera that shows exactly that square in a
// w × h image, with uv (0, 0) at the top-left corner (−1, 1) and (uMax, vMax) at the bottom-right, and a
// texture coordinate origin offset (u0, v0).
Scene quadScene(int w, int h, float u0, float v0, float u1, float v1) {
  Scene s;
  s.image.width = w;
  s.image.height = h;
  s.camera.specified = true;
  s.camera.projection = Projection::Orthographic;
  s.camera.position = {0, 0, 5};
  s.camera.height = 2.0f;
  s.globalAmbient = glm::vec3(0.0f);
  Light dark;
  dark.diffuse = dark.specular = glm::vec3(0.0f);
  s.lights = {dark};
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = {{-1, 1, 0}, {-1, -1, 0}, {1, -1, 0}, {1, 1, 0}};
  mesh->normals.assign(4, glm::vec3(0, 0, 1));
  mesh->uvs = {{u0, v0}, {u0, v1}, {u1, v1}, {u1, v0}};
  mesh->indices = {0, 1, 2, 0, 2, 3};
  Material m;
  m.name = "textured";
  m.ambient = m.diffuse = m.specular = glm::vec3(0.0f);
  m.emission = glm::vec3(1.0f);
  s.materials = {m};
  Object o;
  o.name = "quad";
  o.parts = {{mesh, 0}};
  s.objects = {o};
  return s;
}

Image render(const Scene& s, Rasterizer r) {
  RenderOptions options;
  options.rasterizer = r;
  return renderScene(s, nullptr, options);
}

// Independent OpenGL wrap (OpenGL 4.6 table 8.20), in floating point on the coordinate's repetitions.
int wrapGl(int i, int size, TextureWrap wrap) {
  if (wrap == TextureWrap::Clamp) return std::clamp(i, 0, size - 1);
  const int period = static_cast<int>(std::floor(static_cast<double>(i) / size));
  const int within = i - period * size;
  if (wrap == TextureWrap::Repeat) return within;
  return period % 2 == 0 ? within : size - 1 - within;  // odd repetitions are mirrored
}

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("phong-textures-" + std::to_string(::getpid()) + "-" +
                                        std::to_string(std::random_device{}()));
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

void writeTexturePng(const std::string& path, int w, int h, const std::vector<std::uint32_t>& texels) {
  Image image;
  image.resize(w, h);
  for (int i = 0; i < w * h; ++i)
    for (int c = 0; c < 3; ++c) image.rgb[3 * i + c] = static_cast<std::uint8_t>(channel(texels[i], c));
  writePng(path, image);
}

}  // namespace

// glGenerateMipmap's sizes, and each texel the rounded mean of the 2×2 (or 2×1) texels it covers; under
// srgb the mean is taken in linear light.
TEST(Textures, MipChainHalvesWithABoxFilter) {
  const int w = 5, h = 3;
  const std::vector<std::uint32_t> base = noise(w, h, 1);
  const Texture t("noise", w, h, base);
  const auto& linear = t.levels(ColorSpace::Linear);
  ASSERT_EQ(linear.size(), 3u);
  EXPECT_EQ(linear[1].width, 2);
  EXPECT_EQ(linear[1].height, 1);
  EXPECT_EQ(linear[2].width, 1);
  EXPECT_EQ(linear[2].height, 1);
  for (int x = 0; x < 2; ++x)
    for (int c = 0; c < 3; ++c) {
      double sum = 0, lin = 0;
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
          const int v = channel(base[j * w + 2 * x + i], c);
          sum += v;
          lin += srgbDecode(v / 255.0);
        }
      EXPECT_EQ(channel(linear[1].at(x, 0), c), std::lround(sum / 4)) << x << " " << c;
      EXPECT_EQ(channel(t.levels(ColorSpace::Srgb)[1].at(x, 0), c), std::lround(255 * srgbEncode(lin / 4)));
    }
  for (int c = 0; c < 3; ++c)
    EXPECT_EQ(channel(linear[2].at(0, 0), c),
              std::lround((channel(linear[1].at(0, 0), c) + channel(linear[1].at(1, 0), c)) / 2.0));
}

// A texture drawn 1:1 on an emissive square is the image itself, in every shading mode, both rasterizers
// and both colour spaces (sRGB decoding and then encoding a byte gives the byte back).
TEST(Textures, OneToOneEmissionMapReproducesTheImage) {
  const int n = 32;
  const std::vector<std::uint32_t> texels = noise(n, n, 2);
  Scene s = quadScene(n, n, 0, 0, 1, 1);
  s.materials[0].emissionMap.path = "noise";
  s.materials[0].emissionMap.texture = std::make_shared<Texture>("noise", n, n, texels);
  for (TextureFilter filter : {TextureFilter::Nearest, TextureFilter::Bilinear, TextureFilter::Trilinear})
    for (ColorSpace space : {ColorSpace::Linear, ColorSpace::Srgb})
      for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong})
        for (Rasterizer r : {Rasterizer::Scanline, Rasterizer::Tiled}) {
          s.materials[0].textureFilter = filter;
          s.render.colorSpace = space;
          s.render.shading = shading;
          const Image image = render(s, r);
          int wrong = 0;
          for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
              for (int c = 0; c < 3; ++c) wrong += image.pixel(x, y)[c] != channel(texels[y * n + x], c);
          EXPECT_EQ(wrong, 0) << "filter " << int(filter) << " space " << int(space) << " shading " << int(shading)
                              << " rasterizer " << int(r);
        }
}

// Texture coordinates from −1 to 2 across the square (three repetitions), nearest texels: each wrap mode's
// texel index against OpenGL's rule.
TEST(Textures, WrapModesFollowOpenGL) {
  const int n = 16, size = 3 * n;
  const std::vector<std::uint32_t> texels = noise(n, n, 3);
  Scene s = quadScene(size, size, -1, -1, 2, 2);
  s.materials[0].emissionMap.path = "noise";
  s.materials[0].emissionMap.texture = std::make_shared<Texture>("noise", n, n, texels);
  s.materials[0].textureFilter = TextureFilter::Nearest;
  for (TextureWrap wrap : {TextureWrap::Repeat, TextureWrap::Clamp, TextureWrap::Mirror}) {
    s.materials[0].textureWrap = wrap;
    const Image image = render(s, Rasterizer::Scanline);
    int wrong = 0;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        const int tx = wrapGl(x - n, n, wrap), ty = wrapGl(y - n, n, wrap);  // u·n = x + 0.5 − n
        for (int c = 0; c < 3; ++c) wrong += image.pixel(x, y)[c] != channel(texels[ty * n + tx], c);
      }
    EXPECT_EQ(wrong, 0) << "wrap " << int(wrap);
  }
}

// Magnified 2×, GL_LINEAR: each pixel the bilinear blend of OpenGL's four texels (weights 1/4 and 3/4),
// repeat wrap at the borders; computed in double.
TEST(Textures, BilinearMagnificationWeighsTheFourNearestTexels) {
  const int n = 8, size = 2 * n;
  const std::vector<std::uint32_t> texels = noise(n, n, 4);
  Scene s = quadScene(size, size, 0, 0, 1, 1);
  s.materials[0].emissionMap.path = "noise";
  s.materials[0].emissionMap.texture = std::make_shared<Texture>("noise", n, n, texels);
  s.materials[0].textureFilter = TextureFilter::Trilinear;  // magnified: GL_LINEAR on level 0
  const Image image = render(s, Rasterizer::Scanline);
  int maxDiff = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double us = (x + 0.5) / size * n - 0.5, vs = (y + 0.5) / size * n - 0.5;
      const int i0 = static_cast<int>(std::floor(us)), j0 = static_cast<int>(std::floor(vs));
      const double a = us - i0, b = vs - j0;
      for (int c = 0; c < 3; ++c) {
        auto t = [&](int i, int j) { return channel(texels[wrapGl(j, n, TextureWrap::Repeat) * n + wrapGl(i, n, TextureWrap::Repeat)], c) / 255.0; };
        const double v = (1 - a) * (1 - b) * t(i0, j0) + a * (1 - b) * t(i0 + 1, j0) + (1 - a) * b * t(i0, j0 + 1) +
                         a * b * t(i0 + 1, j0 + 1);
        maxDiff = std::max(maxDiff, std::abs(image.pixel(x, y)[c] - static_cast<int>(std::lround(255 * v))));
      }
    }
  EXPECT_LE(maxDiff, 1);  // float against double at a rounding boundary
}

// Minified 4× on an affine square: ρ = 4, λ = 2 exactly, so trilinear reads level 2 alone at its texel
// centres — the 4×4 box mean of level 0, rounded at each halving — and bilinear reads level 0.
TEST(Textures, TrilinearMinificationReadsTheLevelOfDetail) {
  const int n = 64, size = 16;
  const std::vector<std::uint32_t> texels = noise(n, n, 5);
  Scene s = quadScene(size, size, 0, 0, 1, 1);
  s.materials[0].emissionMap.path = "noise";
  s.materials[0].emissionMap.texture = std::make_shared<Texture>("noise", n, n, texels);
  const Image image = render(s, Rasterizer::Scanline);
  int wrong = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      for (int c = 0; c < 3; ++c) {
        long level1[2][2];
        for (int j = 0; j < 2; ++j)
          for (int i = 0; i < 2; ++i) {
            double sum = 0;
            for (int dy = 0; dy < 2; ++dy)
              for (int dx = 0; dx < 2; ++dx) sum += channel(texels[(4 * y + 2 * j + dy) * n + 4 * x + 2 * i + dx], c);
            level1[j][i] = std::lround(sum / 4);
          }
        const long level2 = std::lround((level1[0][0] + level1[0][1] + level1[1][0] + level1[1][1]) / 4.0);
        wrong += image.pixel(x, y)[c] != level2;
      }
  EXPECT_EQ(wrong, 0);
}

// Phong shading with diffuse and specular maps, a point light: per pixel the equation with kd and ks in
// double precision (ka = kd: only the diffuse map is given).
TEST(Textures, PhongShadingModulatesEachTermByItsMap) {
  const int n = 24;
  const std::vector<std::uint32_t> kd = noise(n, n, 6), ks = noise(n, n, 7);
  Scene s = quadScene(n, n, 0, 0, 1, 1);
  Material& m = s.materials[0];
  m.ambient = {0.3f, 0.2f, 0.1f};
  m.diffuse = {0.8f, 0.7f, 0.6f};
  m.specular = {0.9f, 0.9f, 0.9f};
  m.emission = glm::vec3(0.0f);
  m.shininess = 20;
  m.diffuseMap.path = "kd";
  m.diffuseMap.texture = std::make_shared<Texture>("kd", n, n, kd);
  m.specularMap.path = "ks";
  m.specularMap.texture = std::make_shared<Texture>("ks", n, n, ks);
  m.textureFilter = TextureFilter::Nearest;
  s.globalAmbient = glm::vec3(0.2f);
  Light l;
  l.position = {0.3f, 0.5f, 2.0f};
  l.ambient = glm::vec3(0.1f);
  s.lights = {l};
  for (Rasterizer r : {Rasterizer::Scanline, Rasterizer::Tiled}) {
    const Image image = render(s, r);
    int maxDiff = 0;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double px = -1 + 2 * (x + 0.5) / n, py = 1 - 2 * (y + 0.5) / n;
        double L[3] = {l.position.x - px, l.position.y - py, l.position.z};
        const double dist = std::sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]);
        for (double& v : L) v /= dist;
        double E[3] = {-px, -py, 5.0};
        const double e = std::sqrt(E[0] * E[0] + E[1] * E[1] + E[2] * E[2]);
        for (double& v : E) v /= e;
        const double NL = L[2];  // N = +Z
        const double R[3] = {-L[0], -L[1], 2 * NL - L[2]};
        const double RE = std::max(0.0, R[0] * E[0] + R[1] * E[1] + R[2] * E[2]);
        for (int c = 0; c < 3; ++c) {
          const double tkd = channel(kd[y * n + x], c) / 255.0, tks = channel(ks[y * n + x], c) / 255.0;
          const double I = 0.2 * m.ambient[c] * tkd + 0.1 * m.ambient[c] * tkd + m.diffuse[c] * tkd * std::max(NL, 0.0) +
                           (NL > 0 ? m.specular[c] * tks * std::pow(RE, 20.0) : 0.0);
          maxDiff = std::max(maxDiff, std::abs(image.pixel(x, y)[c] - static_cast<int>(std::lround(255 * std::clamp(I, 0.0, 1.0)))));
        }
      }
    EXPECT_LE(maxDiff, 1) << "rasterizer " << int(r);
  }
}

// Gouraud with maps: the clamped primary and secondary colours of the vertices interpolated, then
// clamp(Me·ke + kd·P + ks·S) per pixel; here the light is directional and the viewer infinite, so P and S
// are the same at every vertex and the pixel is that formula with the texels.
TEST(Textures, GouraudModulatesThePrimaryAndSecondaryColours) {
  const int n = 16;
  const std::vector<std::uint32_t> kd = noise(n, n, 8), ks = noise(n, n, 9), ke = noise(n, n, 10);
  Scene s = quadScene(n, n, 0, 0, 1, 1);
  s.render.shading = Shading::Gouraud;
  s.render.viewer = Viewer::Infinite;
  Material& m = s.materials[0];
  m.ambient = {0.5f, 0.5f, 0.5f};
  m.diffuse = {0.9f, 0.8f, 0.7f};
  m.specular = {0.6f, 0.6f, 0.6f};
  m.emission = {0.1f, 0.2f, 0.3f};
  m.shininess = 4;
  m.textureFilter = TextureFilter::Nearest;
  m.diffuseMap.texture = std::make_shared<Texture>("kd", n, n, kd);
  m.specularMap.texture = std::make_shared<Texture>("ks", n, n, ks);
  m.emissionMap.texture = std::make_shared<Texture>("ke", n, n, ke);
  m.diffuseMap.path = "kd";
  m.specularMap.path = "ks";
  m.emissionMap.path = "ke";
  s.globalAmbient = glm::vec3(0.2f);
  Light l;
  l.type = LightType::Directional;
  l.direction = {0.0f, -0.6f, -0.8f};  // L = (0, 0.6, 0.8), N·L = 0.8; R = (0, −0.6, 0.8), R·E = 0.8
  s.lights = {l};
  for (Rasterizer r : {Rasterizer::Scanline, Rasterizer::Tiled}) {
    const Image image = render(s, r);
    int maxDiff = 0;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        for (int c = 0; c < 3; ++c) {
          const double P = std::min(1.0, 0.2 * m.ambient[c] + m.diffuse[c] * 0.8), S = std::min(1.0, m.specular[c] * std::pow(0.8, 4));
          const double I = m.emission[c] * channel(ke[y * n + x], c) / 255.0 + channel(kd[y * n + x], c) / 255.0 * P +
                           channel(ks[y * n + x], c) / 255.0 * S;
          maxDiff = std::max(maxDiff, std::abs(image.pixel(x, y)[c] - static_cast<int>(std::lround(255 * std::min(I, 1.0)))));
        }
    EXPECT_LE(maxDiff, 1) << "rasterizer " << int(r);
  }
}

// srgb without textures: the written byte is the sRGB encoding of the computed colour.
TEST(Textures, SrgbEncodesTheWrittenColour) {
  Scene s = quadScene(4, 4, 0, 0, 1, 1);
  s.render.colorSpace = ColorSpace::Srgb;
  for (float e : {0.0f, 0.001f, 0.0031308f, 0.02f, 0.2140f, 0.5f, 0.73f, 0.999f, 1.0f}) {
    s.materials[0].emission = glm::vec3(e);
    for (Rasterizer r : {Rasterizer::Scanline, Rasterizer::Tiled})
      EXPECT_EQ(render(s, r).pixel(1, 1)[0], std::lround(255 * srgbEncode(e))) << e;
  }
}

// The scene format: maps relative to the scene file, each file decoded once, and the errors.
TEST(Textures, SceneFileMapsAreLoadedOncePerFile) {
  TempDir dir;
  writeTexturePng(dir.file("a.png"), 4, 4, noise(4, 4, 11));
  const std::string scene = R"({"materials": {
      "one": {"diffuseMap": "a.png", "textureWrap": "mirror", "textureFilter": "nearest"},
      "two": {"emissionMap": "./a.png", "specularMap": "a.png"}},
    "render": {"colorSpace": "srgb"}})";
  const Scene s = parseScene(scene, dir.file("scene.json"));
  ASSERT_EQ(s.materials.size(), 3u);
  ASSERT_TRUE(s.materials[1].diffuseMap.texture);
  EXPECT_EQ(s.materials[1].diffuseMap.texture->width(), 4);
  EXPECT_EQ(s.materials[1].textureWrap, TextureWrap::Mirror);
  EXPECT_EQ(s.materials[1].textureFilter, TextureFilter::Nearest);
  EXPECT_EQ(s.materials[1].diffuseMap.texture, s.materials[2].emissionMap.texture);
  EXPECT_EQ(s.materials[2].specularMap.texture, s.materials[2].emissionMap.texture);
  EXPECT_EQ(s.render.colorSpace, ColorSpace::Srgb);
}

TEST(Textures, BadImageFilesAreErrorsNamingTheMaterialAndFile) {
  TempDir dir;
  writeTexturePng(dir.file("good.png"), 4, 4, noise(4, 4, 12));
  std::string png;
  {
    std::ifstream in(dir.file("good.png"), std::ios::binary);
    png.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  writeBytes(dir.file("text.png"), "not an image at all\n");
  writeBytes(dir.file("truncated.png"), png.substr(0, png.size() / 2));
  std::string huge = png;  // IHDR's width (bytes 16–19, big-endian) claims 20000 pixels
  huge[16] = 0;
  huge[17] = 0;
  huge[18] = static_cast<char>(20000 >> 8);
  huge[19] = static_cast<char>(20000 & 0xff);
  {  // IHDR's CRC (bytes 29–32) over its type and data (bytes 12–28), so that only the size is wrong
    const auto* b = reinterpret_cast<const Bytef*>(huge.data());
    const uLong crc = crc32(crc32(0L, Z_NULL, 0), b + 12, 17);
    for (int k = 0; k < 4; ++k) huge[29 + k] = static_cast<char>(crc >> (24 - 8 * k));
  }
  writeBytes(dir.file("huge.png"), huge);
  fs::create_directories(dir.file("folder.png"));
  struct Case {
    std::string file;
    ErrorCode code;
    std::string says;
  };
  for (const Case& c : {Case{"missing.png", ErrorCode::FileNotFound, "image file not found"},
                        Case{"text.png", ErrorCode::FileUnreadable, "not a readable image"},
                        Case{"truncated.png", ErrorCode::FileUnreadable, "image"},
                        Case{"huge.png", ErrorCode::FileUnreadable, "larger than the limit"},
                        Case{"folder.png", ErrorCode::FileUnreadable, "directory"}}) {
    const std::string scene = R"({"materials": {"brick": {"diffuseMap": ")" + c.file + R"("}}})";
    try {
      parseScene(scene, dir.file("scene.json"));
      ADD_FAILURE() << c.file << ": no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), c.code) << c.file << ": " << e.what();
      EXPECT_EQ(e.file(), dir.file("scene.json"));
      EXPECT_EQ(e.where(), "materials.brick.diffuseMap") << e.what();
      EXPECT_NE(e.message().find(c.says), std::string::npos) << e.what();
      EXPECT_NE(e.message().find(c.file), std::string::npos) << e.what();
    }
  }
  try {
    parseScene(R"({"materials": {"m": {"textureWrap": "wrap"}}})", dir.file("scene.json"));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "materials.m.textureWrap");
  }
}

// A map needs texture coordinates: a mesh without them is an error naming the object.
TEST(Textures, MapsOnAMeshWithoutTextureCoordinatesAreAnError) {
  Scene s = quadScene(8, 8, 0, 0, 1, 1);
  s.materials[0].diffuseMap.path = "noise";
  s.materials[0].diffuseMap.texture = std::make_shared<Texture>("noise", 2, 2, noise(2, 2, 13));
  auto mesh = std::make_shared<Mesh>(*s.objects[0].parts[0].mesh);
  mesh->uvs.clear();
  s.objects[0].parts[0].mesh = mesh;
  try {
    renderScene(s);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "objects[0]");
    EXPECT_NE(e.message().find("no texture coordinates"), std::string::npos) << e.what();
  }
}

// The tiled renderer against the reference on a receding textured floor under perspective (magnified
// near the camera, minified far away), each shading mode, two-sided, both colour spaces. The two compute
// (u, v) differently (planes against the scanline walk) by a few ulps, which moves a bilinear sample by a
// fraction of a byte: at most 1/255 apart.
TEST(Textures, TiledMatchesTheReferenceUnderPerspective) {
  const int n = 64;
  Scene s;
  s.image.width = 160;
  s.image.height = 120;
  s.camera.specified = true;
  s.camera.position = {0, 1.0f, 3.0f};
  s.camera.target = {0, 0, -4};
  s.render.twoSided = true;
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = {{-3, 0, 3}, {3, 0, 3}, {3, 0, -12}, {-3, 0, -12}};
  mesh->normals.assign(4, glm::vec3(0, 1, 0));
  mesh->uvs = {{0, 0}, {2, 0}, {2, 5}, {0, 5}};
  mesh->indices = {0, 1, 2, 0, 2, 3};
  Material m;
  m.name = "floor";
  m.specular = glm::vec3(0.5f);
  m.shininess = 16;
  m.emission = glm::vec3(0.05f);
  m.diffuseMap.path = "kd";
  m.diffuseMap.texture = std::make_shared<Texture>("kd", n, n, noise(n, n, 20));
  m.specularMap.path = "ks";
  m.specularMap.texture = std::make_shared<Texture>("ks", n / 2, n / 2, noise(n / 2, n / 2, 21));
  m.emissionMap = m.diffuseMap;
  s.materials = {m};
  Light l;
  l.position = {1, 2, 0};
  l.quadraticAttenuation = 0.05f;
  s.lights = {l};
  Object o;
  o.name = "floor";
  o.parts = {{mesh, 0}};
  s.objects = {o};
  for (ColorSpace space : {ColorSpace::Linear, ColorSpace::Srgb})
    for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong})
      for (TextureFilter filter : {TextureFilter::Trilinear, TextureFilter::Bilinear}) {
        s.render.colorSpace = space;
        s.render.shading = shading;
        s.materials[0].textureFilter = filter;
        const Image a = render(s, Rasterizer::Scanline), b = render(s, Rasterizer::Tiled);
        int maxDiff = 0, over1 = 0, lit = 0;
        for (std::size_t i = 0; i < a.rgb.size(); ++i) {
          const int d = std::abs(a.rgb[i] - b.rgb[i]);
          maxDiff = std::max(maxDiff, d);
          over1 += d > 1;
          lit += a.rgb[i] != 0;
        }
        const std::string what = "space " + std::to_string(int(space)) + " shading " + std::to_string(int(shading)) +
                                 " filter " + std::to_string(int(filter));
        EXPECT_GT(lit, 10000) << what;  // the floor fills most of the image
        EXPECT_LE(maxDiff, 1) << what << ": " << over1 << " channels differ by more";
      }
}

// Saving a scene keeps its maps, filter and wrap: as written where the path still names the image from
// the folder the scene is saved in, else by the image's absolute path; parsing the text gives the same
// images back.
TEST(Textures, SavedScenesKeepTheirMaps) {
  TempDir dir;
  fs::create_directories(dir.path / "textures");
  fs::create_directories(dir.path / "elsewhere");
  writeTexturePng(dir.file("textures/a.png"), 4, 4, noise(4, 4, 14));
  const std::string text = R"({"materials": {"m": {"diffuseMap": "textures/a.png", "textureFilter": "bilinear"}},
                               "render": {"colorSpace": "srgb"}})";
  const Scene s = parseScene(text, dir.file("scene.json"));
  const std::string same = sceneToJson(s, dir.file("copy.json"));
  EXPECT_NE(same.find(R"("diffuseMap": "textures/a.png")"), std::string::npos) << same;
  EXPECT_NE(same.find(R"("textureFilter": "bilinear")"), std::string::npos) << same;
  EXPECT_NE(same.find(R"("colorSpace": "srgb")"), std::string::npos) << same;
  const std::string moved = sceneToJson(s, dir.file("elsewhere/copy.json"));
  const Scene back = parseScene(moved, dir.file("elsewhere/copy.json"));
  ASSERT_TRUE(back.materials[1].diffuseMap.texture);
  EXPECT_EQ(fs::path(back.materials[1].diffuseMap.path), fs::absolute(dir.file("textures/a.png")).lexically_normal());
  EXPECT_EQ(back.materials[1].diffuseMap.texture->levels(ColorSpace::Linear)[0].texels,
            s.materials[1].diffuseMap.texture->levels(ColorSpace::Linear)[0].texels);
  // An image made in code has no file: saving says so.
  Scene inCode = s;
  inCode.materials[1].diffuseMap.texture = std::make_shared<Texture>("made in code", 1, 1, std::vector<std::uint32_t>{0});
  EXPECT_THROW(sceneToJson(inCode, dir.file("x.json")), Error);
}

// The AOVs with maps: each colour term carries its texel, so they still add up to the image; albedo is
// Md·kd and uv the interpolated coordinates (here affine: u = (x + ½)/w, v = (y + ½)/h).
TEST(Textures, AovsCarryTheTexels) {
  const int n = 16;
  const std::vector<std::uint32_t> kd = noise(n, n, 30), ks = noise(n, n, 31), ke = noise(n, n, 32);
  Scene s = quadScene(n, n, 0, 0, 1, 1);
  Material& m = s.materials[0];
  m.ambient = glm::vec3(0.2f);
  m.diffuse = {0.5f, 0.4f, 0.3f};
  m.specular = glm::vec3(0.3f);
  m.emission = glm::vec3(0.1f);
  m.shininess = 8;
  m.textureFilter = TextureFilter::Nearest;
  m.diffuseMap.texture = std::make_shared<Texture>("kd", n, n, kd);
  m.specularMap.texture = std::make_shared<Texture>("ks", n, n, ks);
  m.emissionMap.texture = std::make_shared<Texture>("ke", n, n, ke);
  m.diffuseMap.path = "kd";
  m.specularMap.path = "ks";
  m.emissionMap.path = "ke";
  s.globalAmbient = glm::vec3(0.1f);
  Light l;
  l.position = {0.2f, 0.3f, 1.5f};
  s.lights = {l};
  const AovBuffers b = renderAovs(s);
  const Image image = render(s, Rasterizer::Scanline);
  int worst = 0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * n + x;
      const glm::vec3 sum = b.emission[i] + b.ambient[i] + b.diffuse[i] + b.specular[i];
      for (int c = 0; c < 3; ++c) {
        worst = std::max(worst, std::abs(image.pixel(x, y)[c] - static_cast<int>(std::lround(255 * std::clamp(sum[c], 0.0f, 1.0f)))));
        EXPECT_NEAR(b.albedo[i][c], m.diffuse[c] * channel(kd[i], c) / 255.0f, 1e-6f);
        EXPECT_NEAR(b.emission[i][c], m.emission[c] * channel(ke[i], c) / 255.0f, 1e-6f);
      }
      EXPECT_NEAR(b.uv[i].x, (x + 0.5f) / n, 1e-5f);
      EXPECT_NEAR(b.uv[i].y, (y + 0.5f) / n, 1e-5f);
    }
  EXPECT_LE(worst, 1);
}

// explain with maps: the coordinates, each map's texels and weights, and terms that add up to the colour.
TEST(Textures, ExplainShowsTheTexelsAndTheirWeights) {
  const int n = 16;
  const std::vector<std::uint32_t> kd = noise(n / 2, n / 2, 40), ks = noise(n, n, 41);
  Scene s = quadScene(n, n, 0, 0, 1, 1);
  Material& m = s.materials[0];
  m.ambient = glm::vec3(0.2f);
  m.diffuse = glm::vec3(0.6f);
  m.specular = glm::vec3(0.4f);
  m.emission = glm::vec3(0.0f);
  m.shininess = 10;
  m.diffuseMap.texture = std::make_shared<Texture>("kd", n / 2, n / 2, kd);  // magnified 2×: bilinear weights ¼, ¾
  m.diffuseMap.path = "kd";
  m.specularMap.texture = std::make_shared<Texture>("ks", n, n, ks);
  m.specularMap.path = "ks";
  Light l;
  l.position = {0, 0, 2};
  s.lights = {l};
  const PixelExplanation e = explainPixel(s, 5, 6);
  ASSERT_TRUE(e.textured);
  EXPECT_NEAR(e.uv.x, 5.5f / n, 1e-6f);
  EXPECT_NEAR(e.uv.y, 6.5f / n, 1e-6f);
  EXPECT_NEAR(e.uvdx.x, 1.0f / n, 1e-6f);
  EXPECT_NEAR(e.uvdy.y, 1.0f / n, 1e-6f);
  ASSERT_EQ(e.texels.size(), 3u);  // diffuse, ambient (= diffuse), specular
  const TexelExplanation& d = e.texels[0];
  EXPECT_EQ(d.map, "diffuseMap");
  EXPECT_EQ(d.levels, 1);  // λ = log2(1/2) < 0: magnified
  EXPECT_FLOAT_EQ(d.lod, -1.0f);
  // u·8 − ½ = 2.25, v·8 − ½ = 2.75: texels 2 and 3 across, 2 and 3 down, α = ¼, β = ¾.
  EXPECT_EQ(d.footprint[0].x0, 2);
  EXPECT_EQ(d.footprint[0].x1, 3);
  EXPECT_EQ(d.footprint[0].y0, 2);
  EXPECT_EQ(d.footprint[0].y1, 3);
  EXPECT_FLOAT_EQ(d.footprint[0].alpha, 0.25f);
  EXPECT_FLOAT_EQ(d.footprint[0].beta, 0.75f);
  for (int c = 0; c < 3; ++c) {
    EXPECT_FLOAT_EQ(d.footprint[0].texels[3][c], channel(kd[3 * (n / 2) + 3], c) / 255.0f);
    const double expected = 0.75 * 0.25 * channel(kd[2 * 8 + 2], c) + 0.25 * 0.25 * channel(kd[2 * 8 + 3], c) +
                            0.75 * 0.75 * channel(kd[3 * 8 + 2], c) + 0.25 * 0.75 * channel(kd[3 * 8 + 3], c);
    EXPECT_NEAR(d.value[c], expected / 255.0, 1e-6);
    EXPECT_FLOAT_EQ(e.kd[c], d.value[c]);
    EXPECT_FLOAT_EQ(e.ka[c], e.kd[c]);
    EXPECT_NEAR(e.point.sum[c], e.point.emission[c] + e.point.globalAmbient[c] + e.point.ambient[c] +
                                    e.point.diffuse[c] + e.point.specular[c], 1e-6f);
    EXPECT_FLOAT_EQ(e.point.clamped[c], e.color[c]);
  }
  EXPECT_EQ(e.texels[1].map, "ambientMap (the diffuse map)");
  EXPECT_EQ(e.texels[2].map, "specularMap");
  EXPECT_NE(explanationText(e).find("τ00"), std::string::npos);
  EXPECT_NE(explanationJson(e).find("\"textures\""), std::string::npos);
}

// Only PNG, JPEG, TGA and BMP are decoded: a PNM file (which stb_image could read, and whose header parser in
// 2.27 overflows a signed int on a long number: fuzz_texture's find) is refused with the formats named.
TEST(Textures, OtherImageFormatsAreRefused) {
  const std::string pnm = "P6" + std::string(23, '5');
  const std::vector<std::uint8_t> bytes(pnm.begin(), pnm.end());
  try {
    decodeTexture(bytes, "image.ppm");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileUnreadable);
    EXPECT_NE(e.message().find("PNG, JPEG, TGA or BMP"), std::string::npos) << e.what();
  }
  const std::string ppm = "P6 2 1 255\n" + std::string(6, '\x80');  // a valid 2×1 PPM
  try {
    decodeTexture(std::vector<std::uint8_t>(ppm.begin(), ppm.end()), "valid.ppm");
    ADD_FAILURE() << "a PPM was decoded";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileUnreadable);
  }
}
