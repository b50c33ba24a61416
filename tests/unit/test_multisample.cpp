// Multisampling in the scanline reference (render.samples = 2, 4, 8, 16), against answers computed here
// without the renderer's code: which samples a triangle covers (the edge functions and the top-left rule on
// the snapped integers, at the pattern's positions), which triangle is nearer at each sample (the planes in
// double), the colour at the pixel centre extrapolated (the plane through the vertex colours), and the
// resolve (the integer mean; under srgb the mean in linear light, by the sRGB formula). And: one sample is
// the centre as before; the AOVs ignore the samples; explain's samples and resolve are the image's.
//
// The scenes use an orthographic camera that maps world (x, y) to raster (x, H − y) exactly (every factor
// a power of two), so a vertex put at a multiple of 1/256 pixel is snapped exactly there.
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "phong/aov.h"
#include "phong/explain.h"
#include "phong/render.h"
#include "raster/sample_pattern.h"
#include "raster/scanline/scanline.h"

using namespace phong;

namespace {

constexpr int kW = 32, kH = 16;
constexpr int kCounts[] = {2, 4, 8, 16};

// A point in raster space, in 1/256 pixel (y down), with a world depth (larger = nearer the camera).
struct RasterPoint {
  std::int64_t X, Y;
  double z = 0.0;
};

Scene baseScene(int samples) {
  Scene s;
  s.image.width = kW;
  s.image.height = kH;
  s.image.background = {0.0f, 0.0f, 0.0f};
  s.camera.specified = true;
  s.camera.projection = Projection::Orthographic;
  s.camera.position = {kW / 2.0f, kH / 2.0f, 5.0f};
  s.camera.target = {kW / 2.0f, kH / 2.0f, 0.0f};
  s.camera.up = {0.0f, 1.0f, 0.0f};
  s.camera.height = kH;
  s.camera.near = 1.0f;
  s.camera.far = 9.0f;
  s.render.shading = Shading::Flat;
  s.render.cull = CullMode::None;
  s.render.samples = samples;
  s.globalAmbient = glm::vec3(0.0f);
  s.materials.clear();
  return s;
}

// A material that shows `emission` and nothing else.
int addEmissive(Scene& s, glm::vec3 emission) {
  Material m;
  m.ambient = m.diffuse = m.specular = glm::vec3(0.0f);
  m.emission = emission;
  s.materials.push_back(m);
  return static_cast<int>(s.materials.size()) - 1;
}

glm::vec3 world(const RasterPoint& p) {
  return {static_cast<float>(p.X / 256.0), static_cast<float>(kH - p.Y / 256.0), static_cast<float>(p.z)};
}

void addTriangles(Scene& s, const std::vector<RasterPoint>& points, int material,
                  const std::vector<glm::vec3>& normals = {}) {
  auto mesh = std::make_shared<Mesh>();
  for (const RasterPoint& p : points) mesh->positions.push_back(world(p));
  mesh->normals = normals;
  for (std::uint32_t i = 0; i < points.size(); ++i) mesh->indices.push_back(i);
  Object o;
  o.name = "triangles " + std::to_string(s.objects.size());
  o.parts.push_back({mesh, material});
  s.objects.push_back(o);
}

Image renderScanline(const Scene& s, RenderStats* stats = nullptr) {
  return renderScene(s, stats, RenderOptions{Rasterizer::Scanline, 1, std::nullopt});
}

// Whether the sample at (PX, PY) (1/256 pixel) is inside triangle abc: the three edge functions on the
// integers, a sample exactly on an edge inside only on a left or a horizontal top edge (the top-left rule,
// raster space with y down). Written here, independently of the rasterizer.
bool inside(RasterPoint a, RasterPoint b, RasterPoint c, std::int64_t PX, std::int64_t PY) {
  const std::int64_t area = (b.X - a.X) * (c.Y - a.Y) - (c.X - a.X) * (b.Y - a.Y);
  if (area == 0) return false;
  if (area < 0) std::swap(b, c);
  const RasterPoint* v[3] = {&a, &b, &c};
  for (int e = 0; e < 3; ++e) {
    const RasterPoint& p = *v[e];
    const RasterPoint& q = *v[(e + 1) % 3];
    const std::int64_t dX = q.X - p.X, dY = q.Y - p.Y;
    const std::int64_t E = dX * (PY - p.Y) - dY * (PX - p.X);
    const bool topLeft = (dY == 0 && dX > 0) || dY < 0;
    if (!(E > 0 || (E == 0 && topLeft))) return false;
  }
  return true;
}

// Sample s of pixel (x, y), in 1/256 pixel.
std::int64_t sampleX(int x, int n, int s) { return 256 * x + 128 + 16 * raster::samplePattern(n)[s].x; }
std::int64_t sampleY(int y, int n, int s) { return 256 * y + 128 + 16 * raster::samplePattern(n)[s].y; }

int roundedMean(int sum, int n) { return (sum + n / 2) / n; }  // the integer mean, half up

double srgbEncode(double linear) {
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}
double srgbDecode(double encoded) {
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

std::vector<RasterPoint> randomTriangles(std::mt19937& rng, int count, bool onSampleGrid) {
  std::vector<RasterPoint> points;
  auto coord = [&](int extent) -> std::int64_t {
    if (onSampleGrid) return 16 * std::uniform_int_distribution<int>(-16, extent * 16 + 16)(rng);  // ties
    return std::uniform_int_distribution<std::int64_t>(-256, extent * 256 + 256)(rng);
  };
  for (int i = 0; i < 3 * count; ++i) points.push_back({coord(kW), coord(kH)});
  return points;
}

}  // namespace

// White emission on black: each pixel is round-half-up(255·k/n), k the samples inside by the exact test.
// Random triangles anywhere on the 1/256 grid, and on the 1/16 grid where many samples lie exactly on
// edges; and a rotated square of two triangles, whose shared edge must give its samples to exactly one.
TEST(Multisample, CoverageIsTheCountOfSamplesInside) {
  std::mt19937 rng(2024);
  int partial = 0;
  for (int n : {1, 2, 4, 8, 16}) {
    for (int round = 0; round < 24; ++round) {
      std::vector<RasterPoint> tris = randomTriangles(rng, 1, round % 2 == 1);
      if (round == 0) {  // a square rotated by atan(1/3) around (16, 8), split along a diagonal
        const RasterPoint p0{256 * 16 + 1536 - 512, 256 * 8 - 512 - 1536}, p1{256 * 16 + 512 + 1536, 256 * 8 + 1536 - 512},
            p2{256 * 16 - 1536 + 512, 256 * 8 + 512 + 1536}, p3{256 * 16 - 512 - 1536, 256 * 8 - 1536 + 512};
        tris = {p0, p1, p2, p0, p2, p3};
      }
      Scene s = baseScene(n);
      addTriangles(s, tris, addEmissive(s, glm::vec3(1.0f)));
      RenderStats stats;
      const Image image = renderScanline(s, &stats);
      std::uint64_t covered = 0, shadings = 0;
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
          int k = 0;
          for (std::size_t t = 0; t + 2 < tris.size(); t += 3) {
            int kt = 0;
            for (int smp = 0; smp < n; ++smp)
              kt += inside(tris[t], tris[t + 1], tris[t + 2], sampleX(x, n, smp), sampleY(y, n, smp));
            k += kt;
            shadings += kt > 0;
          }
          ASSERT_LE(k, n) << "a sample covered twice at " << x << "," << y;
          covered += k;
          partial += k > 0 && k < n;
          const int expected = roundedMean(255 * k, n);
          for (int c = 0; c < 3; ++c)
            ASSERT_EQ(image.pixel(x, y)[c], expected)
                << n << " samples, pixel " << x << "," << y << " (" << k << " inside), round " << round;
        }
      EXPECT_EQ(stats.fragments, covered) << n << " samples: fragments count the covered samples";
      EXPECT_EQ(stats.pixelsShaded, shadings) << n << " samples: one shading per pixel a triangle touches";
    }
  }
  EXPECT_GT(partial, 500);  // many edge pixels really were partly covered
}

// Two planes covering the image that cross in depth along a slanted line: each sample takes the nearer at
// its own position (computed from the planes in double), so pixels on the line mix red and green.
TEST(Multisample, DepthIsTestedPerSample) {
  // World depth of the red plane: nearer (larger) toward the left and the top; green is flat.
  auto redZ = [](double x, double y) { return 0.5 - 0.13 * (x - 15.3) - 0.07 * (y - 8.0); };
  const double greenZ = 0.5;
  const std::int64_t lo = -4 * 256, hiX = (kW + 4) * 256, hiY = (kH + 4) * 256;
  auto corner = [&](std::int64_t X, std::int64_t Y, bool red) {
    return RasterPoint{X, Y, red ? redZ(X / 256.0, Y / 256.0) : greenZ};
  };
  int mixed = 0;
  for (int n : kCounts) {
    Scene s = baseScene(n);
    for (bool red : {true, false}) {
      const RasterPoint a = corner(lo, lo, red), b = corner(hiX, lo, red), c = corner(hiX, hiY, red),
                        d = corner(lo, hiY, red);
      addTriangles(s, {a, b, c, a, c, d}, addEmissive(s, red ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0)));
    }
    const Image image = renderScanline(s);
    int checked = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        int k = 0;  // samples where red is nearer
        bool close = false;
        for (int smp = 0; smp < n; ++smp) {
          const double d = redZ(sampleX(x, n, smp) / 256.0, sampleY(y, n, smp) / 256.0) - greenZ;
          close = close || std::abs(d) < 1e-3;
          k += d > 0;
        }
        if (close) continue;  // within float rounding of the crossing
        ++checked;
        mixed += k > 0 && k < n;
        ASSERT_EQ(image.pixel(x, y)[0], roundedMean(255 * k, n)) << n << " samples, pixel " << x << "," << y;
        ASSERT_EQ(image.pixel(x, y)[1], roundedMean(255 * (n - k), n)) << n << " samples, pixel " << x << "," << y;
        ASSERT_EQ(image.pixel(x, y)[2], 0);
      }
    EXPECT_GT(checked, kW * kH * 9 / 10);
  }
  EXPECT_GT(mixed, 20);
}

// Gouraud colours that change steeply across a small triangle (Lambert, a light along the view axis, the
// vertex normals chosen so that N·L is each vertex's colour): a pixel the triangle covers only some samples
// of resolves to k/n of the colour at the pixel centre — the plane through the vertex colours extrapolated
// there, not the colour at the nearest covered point.
TEST(Multisample, ShadedOnceAtThePixelCentreExtrapolated) {
  const RasterPoint a{256 * 5 + 37, 256 * 3 + 101}, b{256 * 13 + 200, 256 * 6 + 15}, c{256 * 7 + 77, 256 * 12 + 190};
  const double value[3] = {0.05, 0.95, 0.45};
  std::vector<glm::vec3> normals;
  for (double v : value) normals.push_back({static_cast<float>(std::sqrt(1.0 - v * v)), 0.0f, static_cast<float>(v)});
  // The plane colour(x, y) through the three vertices, in pixels.
  const double ax = a.X / 256.0, ay = a.Y / 256.0, bx = b.X / 256.0, by = b.Y / 256.0, cx = c.X / 256.0,
               cy = c.Y / 256.0;
  const double area = (bx - ax) * (cy - ay) - (cx - ax) * (by - ay);
  auto colourAt = [&](double px, double py) {
    const double la = ((bx - px) * (cy - py) - (cx - px) * (by - py)) / area;
    const double lb = ((cx - px) * (ay - py) - (ax - px) * (cy - py)) / area;
    return la * value[0] + lb * value[1] + (1.0 - la - lb) * value[2];
  };
  int outside = 0, farFromClamped = 0;
  for (int n : kCounts) {
    Scene s = baseScene(n);
    s.render.shading = Shading::Gouraud;
    s.render.lighting = LightingModel::Lambert;
    s.render.normals = NormalMode::File;
    Light l;
    l.type = LightType::Directional;
    l.direction = {0.0f, 0.0f, -1.0f};  // toward the scene: L = +Z
    l.diffuse = glm::vec3(1.0f);
    l.specular = glm::vec3(0.0f);
    s.lights = {l};
    Material m;
    m.ambient = m.specular = m.emission = glm::vec3(0.0f);
    m.diffuse = glm::vec3(1.0f);
    s.materials = {m};
    addTriangles(s, {a, b, c}, 0, normals);
    const Image image = renderScanline(s);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        int k = 0;
        for (int smp = 0; smp < n; ++smp) k += inside(a, b, c, sampleX(x, n, smp), sampleY(y, n, smp));
        const bool centre = inside(a, b, c, 256 * x + 128, 256 * y + 128);
        const double v = std::clamp(colourAt(x + 0.5, y + 0.5), 0.0, 1.0);
        const int byte = static_cast<int>(std::floor(255.0 * v + 0.5));
        const int expected = roundedMean(k * byte, n);
        for (int ch = 0; ch < 3; ++ch)
          ASSERT_NEAR(image.pixel(x, y)[ch], expected, 1)
              << n << " samples, pixel " << x << "," << y << ": " << k << " inside, centre colour " << v;
        if (k > 0 && !centre) {
          ++outside;
          // How far the centre's colour is from the colour of the nearest covered sample: the extrapolation
          // is visible (so a renderer that clamped would fail above).
          double nearest = 1e9, nearestValue = 0;
          for (int smp = 0; smp < n; ++smp)
            if (inside(a, b, c, sampleX(x, n, smp), sampleY(y, n, smp))) {
              const double dx = sampleX(x, n, smp) / 256.0 - (x + 0.5), dy = sampleY(y, n, smp) / 256.0 - (y + 0.5);
              if (dx * dx + dy * dy < nearest) nearest = dx * dx + dy * dy, nearestValue = colourAt(x + 0.5 + dx, y + 0.5 + dy);
            }
          farFromClamped += std::abs(roundedMean(k * static_cast<int>(std::floor(255.0 * nearestValue + 0.5)), n) - expected) > 2;
        }
      }
  }
  EXPECT_GT(outside, 40);
  EXPECT_GT(farFromClamped, 10);
}

// Under srgb the resolve averages in linear light: white (byte 255) and black samples give the encoding of
// k/n, not 255·k/n; a pixel covered entirely keeps its byte.
TEST(Multisample, SrgbResolvesInLinearLight) {
  const std::vector<RasterPoint> tri = {{256 * 3 + 11, 256 * 1 + 200}, {256 * 29 + 5, 256 * 4 + 60}, {256 * 9 + 150, 256 * 15 + 3}};
  int checked = 0;
  for (int n : kCounts) {
    for (const glm::vec3 colour : {glm::vec3(1.0f), glm::vec3(0.5f, 0.25f, 0.75f)}) {
      Scene s = baseScene(n);
      s.render.colorSpace = ColorSpace::Srgb;
      addTriangles(s, tri, addEmissive(s, colour));
      const Image image = renderScanline(s);
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
          int k = 0;
          for (int smp = 0; smp < n; ++smp) k += inside(tri[0], tri[1], tri[2], sampleX(x, n, smp), sampleY(y, n, smp));
          for (int ch = 0; ch < 3; ++ch) {
            const int byte = static_cast<int>(std::floor(255.0 * srgbEncode(colour[ch]) + 0.5));  // the sample's
            const double mean = k * srgbDecode(byte / 255.0) / n;  // the background is byte 0
            const int expected = static_cast<int>(std::floor(255.0 * srgbEncode(mean) + 0.5));
            ASSERT_EQ(image.pixel(x, y)[ch], expected) << n << " samples, pixel " << x << "," << y << " channel " << ch
                                                       << ": " << k << " inside";
            checked += k > 0 && k < n;
          }
        }
    }
  }
  EXPECT_GT(checked, 200);
}

// One sample: the pixel centre, exactly the image without multisampling (the whole suite holds that for
// every other scene); and its coverage is the centre's.
TEST(Multisample, OneSampleIsThePixelCentre) {
  std::mt19937 rng(99);
  for (int round = 0; round < 20; ++round) {
    const std::vector<RasterPoint> tri = randomTriangles(rng, 1, round % 2 == 0);
    Scene s = baseScene(1);
    addTriangles(s, tri, addEmissive(s, glm::vec3(1.0f)));
    const Image image = renderScanline(s);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x)
        ASSERT_EQ(image.pixel(x, y)[0], inside(tri[0], tri[1], tri[2], 256 * x + 128, 256 * y + 128) ? 255 : 0);
  }
}

// The AOVs are never blended: with any number of samples they are those of one sample.
TEST(Multisample, AovsIgnoreTheSamples) {
  Scene one = baseScene(1);
  addTriangles(one, {{256 * 3 + 11, 256 * 1 + 200, 0.2}, {256 * 29 + 5, 256 * 4 + 60, 0.1}, {256 * 9 + 150, 256 * 15 + 3, 0.7}},
               addEmissive(one, glm::vec3(0.3f, 0.6f, 0.9f)));
  const AovBuffers reference = renderAovs(one);
  for (int n : kCounts) {
    Scene s = one;
    s.render.samples = n;
    const AovBuffers b = renderAovs(s);
    EXPECT_EQ(b.emission, reference.emission) << n;
    EXPECT_EQ(b.depth, reference.depth) << n;
    EXPECT_EQ(b.triangleId, reference.triangleId) << n;
    EXPECT_EQ(b.coverage, reference.coverage) << n;
  }
}

// explain reports each sample (offset, the triangle covering it, depth, bytes) and the resolve, and its
// final bytes are the image's; the explained surface's terms give the bytes its samples hold.
TEST(Multisample, ExplainReportsTheSamplesAndTheResolve) {
  const RasterPoint a{256 * 4 + 30, 256 * 2 + 70, 0.4}, b{256 * 27 + 90, 256 * 5 + 3, 0.4}, c{256 * 11 + 9, 256 * 14 + 222, 0.4};
  const RasterPoint d{256 * 20 + 45, 256 * 1 + 9, 0.6}, e{256 * 30 + 1, 256 * 13 + 77, 0.6}, f{256 * 8 + 200, 256 * 11 + 130, 0.6};
  for (int n : kCounts) {
    Scene s = baseScene(n);
    addTriangles(s, {a, b, c}, addEmissive(s, glm::vec3(0.85f, 0.2f, 0.12f)));
    addTriangles(s, {d, e, f}, addEmissive(s, glm::vec3(0.12f, 0.65f, 0.33f)));  // nearer
    const Image image = renderScanline(s);
    int mixed = 0, twoSurfaces = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const PixelExplanation ex = explainPixel(s, x, y);
        ASSERT_EQ(ex.sampleCount, n);
        ASSERT_EQ(ex.samples.size(), static_cast<std::size_t>(n));
        for (int ch = 0; ch < 3; ++ch) {
          ASSERT_EQ(ex.rgb8[ch], image.pixel(x, y)[ch]) << x << "," << y;
          ASSERT_EQ(ex.resolve.rgb8[ch], image.pixel(x, y)[ch]) << x << "," << y;
        }
        int counts[3] = {0, 0, 0};  // background, object 0, object 1
        for (int smp = 0; smp < n; ++smp) {
          const SampleExplanation& se = ex.samples[smp];
          EXPECT_EQ(se.offset.x, raster::samplePattern(n)[smp].x);
          EXPECT_EQ(se.offset.y, raster::samplePattern(n)[smp].y);
          const std::int64_t PX = sampleX(x, n, smp), PY = sampleY(y, n, smp);
          const int expected = inside(d, e, f, PX, PY) ? 1 : inside(a, b, c, PX, PY) ? 0 : -1;
          ASSERT_EQ(se.background ? -1 : se.object, expected) << n << " samples, pixel " << x << "," << y << " sample " << smp;
          ++counts[expected + 1];
          if (!se.background) {
            const PixelExplanation& surface = se.surface == 0 ? ex : ex.surfaces.at(se.surface - 1);
            EXPECT_EQ(surface.object, se.object);
            EXPECT_EQ(se.rgb8, surface.surfaceRgb8);
            EXPECT_NEAR(se.depth, expected == 1 ? 0.5f - 0.6f / 8 : 0.5f - 0.4f / 8, 1e-6);  // window z of world z
          }
        }
        mixed += counts[0] > 0 && counts[0] < n;
        if (counts[1] + counts[2] == 0) {
          EXPECT_TRUE(ex.background);
          continue;
        }
        EXPECT_FALSE(ex.background);
        // The explained surface holds the most samples; the others are in `surfaces`.
        EXPECT_EQ(ex.surfaceSamples, std::max(counts[1], counts[2]));
        EXPECT_EQ(ex.surfaces.size(), (counts[1] > 0) + (counts[2] > 0) - 1u);
        twoSurfaces += !ex.surfaces.empty();
        const glm::vec3 emission = ex.object == 0 ? glm::vec3(0.85f, 0.2f, 0.12f) : glm::vec3(0.12f, 0.65f, 0.33f);
        EXPECT_EQ(ex.color, emission);
        EXPECT_EQ(ex.surfaceRgb8[1], static_cast<int>(std::floor(255.0 * emission.g + 0.5)));
      }
    EXPECT_GT(mixed, 10);
    EXPECT_GT(twoSurfaces, 2);
  }
}

// The JSON form gains `samples`, `resolve` and `surfaces` with samples > 1 and is unchanged without.
TEST(Multisample, ExplainJsonHasSamplesAndResolve) {
  Scene s = baseScene(4);
  addTriangles(s, {{256 * 4 + 30, 256 * 2 + 70}, {256 * 27 + 90, 256 * 5 + 3}, {256 * 11 + 9, 256 * 14 + 222}},
               addEmissive(s, glm::vec3(1.0f)));
  // Row 3 crosses the edge a–b.
  int found = 0;
  for (int x = 0; x < kW; ++x) {
    const PixelExplanation ex = explainPixel(s, x, 3);
    int covered = 0;
    for (const SampleExplanation& se : ex.samples) covered += !se.background;
    if (covered == 0 || covered == 4) continue;
    ++found;
    const nlohmann::json j = nlohmann::json::parse(explanationJson(ex));
    ASSERT_EQ(j.at("sampleCount"), 4);
    ASSERT_EQ(j.at("samples").size(), 4u);
    EXPECT_TRUE(j.at("samples")[0].contains("offset"));
    EXPECT_TRUE(j.at("samples")[0].contains("depth"));
    EXPECT_TRUE(j.at("samples")[0].contains("rgb8"));
    EXPECT_EQ(j.at("resolve").at("rgb8"), j.at("rgb8"));
    EXPECT_EQ(j.at("resolve").at("colorSpace"), "linear");
    EXPECT_EQ(j.at("surfaceSamples"), covered);
    EXPECT_TRUE(j.at("scanline").contains("centreInside"));
    const std::string text = explanationText(ex);
    EXPECT_NE(text.find("multisampling, 4 samples"), std::string::npos) << text;
    EXPECT_NE(text.find("resolve (linear)"), std::string::npos) << text;
  }
  EXPECT_GT(found, 3);
  Scene one = s;
  one.render.samples = 1;
  const nlohmann::json j = nlohmann::json::parse(explanationJson(explainPixel(one, 12, 8)));
  for (const char* key : {"samples", "resolve", "surfaces", "sampleCount", "surfaceSamples", "surfaceRgb8"})
    EXPECT_FALSE(j.contains(key)) << key;
  EXPECT_FALSE(j.at("scanline").contains("centreInside"));
}

// The walk at the centre (ScanlineTriangle::atCentre): where the centre is covered, exactly the one-sample
// walk's attributes; where it is not, the affine plane through the vertices extended — also on the row
// through the apex where the span has no width. In perspective mode the plane of attribute/w over the plane
// of 1/w. At every pixel multisampling shades the triangle at (a sample of it inside).
TEST(Multisample, AttributesAtTheCentreAreThePlaneExtended) {
  using pipeline::ScreenVertex;
  auto vertex = [](std::int64_t X, std::int64_t Y, float attr) {
    ScreenVertex v{};
    v.X = X;
    v.Y = Y;
    v.x = static_cast<float>(X / 256.0);
    v.y = static_cast<float>(Y / 256.0);
    v.z = 0.5f;
    v.invW = 1.0f;
    v.v.pWorld = glm::vec3(attr, 0.0f, 0.0f);
    return v;
  };
  struct Sink {
    raster::ScanlineTriangle* triangle;
    int written = 0;
    bool test(int, int, float) { return true; }
    void write(int x, int y, float, const pipeline::Varyings& v) {
      ++written;
      const raster::CentreState c = triangle->atCentre(x, y);
      EXPECT_TRUE(c.inside);
      EXPECT_EQ(c.v.pWorld.x, v.pWorld.x) << x << "," << y;  // bit for bit
    }
  };
  // The apexes A (top, at a row of pixel centres: 3.5) and C (bottom, at 12.5) of a triangle with a flat
  // side, and a general one.
  const std::int64_t triangles[][6] = {{256 * 6 + 77, 256 * 3 + 128, 256 * 14 + 3, 256 * 9 + 40, 256 * 2 + 200, 256 * 9 + 40},
                                       {256 * 3 + 5, 256 * 4 + 9, 256 * 15 + 130, 256 * 4 + 9, 256 * 9 + 71, 256 * 12 + 128},
                                       {256 * 2 + 19, 256 * 2 + 250, 256 * 13 + 1, 256 * 6 + 99, 256 * 6 + 140, 256 * 13 + 17}};
  const float attr[3] = {1.0f, 9.0f, 4.0f};
  const float invW[3] = {1.0f, 0.25f, 0.5f};  // perspective: the plane of attribute/w over the plane of 1/w
  auto check = [&](Interpolation mode, const std::int64_t* t) {
    ScreenVertex v0 = vertex(t[0], t[1], attr[0]), v1 = vertex(t[2], t[3], attr[1]), v2 = vertex(t[4], t[5], attr[2]);
    const bool perspective = mode == Interpolation::Perspective;
    v0.invW = perspective ? invW[0] : 1.0f;
    v1.invW = perspective ? invW[1] : 1.0f;
    v2.invW = perspective ? invW[2] : 1.0f;
    raster::ScanlineTriangle triangle(v0, v1, v2, mode);
    Sink sink{&triangle};
    triangle.draw(kW, kH, sink);
    EXPECT_GT(sink.written, 10);
    const double ax = t[0] / 256.0, ay = t[1] / 256.0, bx = t[2] / 256.0, by = t[3] / 256.0, cx = t[4] / 256.0,
                 cy = t[5] / 256.0;
    const double area = (bx - ax) * (cy - ay) - (cx - ax) * (by - ay);
    int extrapolated = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double la = ((bx - px) * (cy - py) - (cx - px) * (by - py)) / area;
        const double lb = ((cx - px) * (ay - py) - (ax - px) * (cy - py)) / area;
        const double lc = 1.0 - la - lb;
        const double expected =
            perspective ? (la * attr[0] * invW[0] + lb * attr[1] * invW[1] + lc * attr[2] * invW[2]) /
                              (la * invW[0] + lb * invW[1] + lc * invW[2])
                        : la * attr[0] + lb * attr[1] + lc * attr[2];
        const raster::CentreState c = triangle.atCentre(x, y);
        if (c.inside) continue;  // checked above
        // Only the pixels multisampling shades it at: those with a sample inside (of the densest pattern).
        bool shaded = false;
        for (int smp = 0; smp < 16; ++smp)
          shaded = shaded || inside({t[0], t[1]}, {t[2], t[3]}, {t[4], t[5]}, sampleX(x, 16, smp), sampleY(y, 16, smp));
        if (!shaded) continue;
        ++extrapolated;
        EXPECT_NEAR(c.v.pWorld.x, expected, 1e-4 * std::max(1.0, std::abs(expected)))
            << "pixel " << x << "," << y << (perspective ? " perspective" : "");
      }
    EXPECT_GT(extrapolated, 8);
  };
  for (const Interpolation mode : {Interpolation::Screen, Interpolation::Perspective})
    for (const auto& t : triangles) check(mode, t);
}

// The walk at a sample position covers exactly the samples an edge-function test at that position with the
// top-left rule covers, for every offset of every pattern: random triangles, half of them with vertices on
// the 1/16-pixel grid the samples lie on (many samples exactly on edges).
TEST(Multisample, SampleWalkMatchesEdgeFunctions) {
  using pipeline::ScreenVertex;
  struct Sink {
    std::vector<int> count = std::vector<int>(kW * kH, 0);
    void sample(int x, int y, float) { ++count[y * kW + x]; }
  };
  std::mt19937 rng(321);
  for (int i = 0; i < 600; ++i) {
    const std::vector<RasterPoint> p = randomTriangles(rng, 1, i % 2 == 0);
    ScreenVertex v[3]{};
    for (int k = 0; k < 3; ++k) {
      v[k].X = p[k].X;
      v[k].Y = p[k].Y;
      v[k].invW = 1.0f;
    }
    const raster::ScanlineTriangle triangle(v[0], v[1], v[2], Interpolation::Perspective);
    for (int n : kCounts)
      for (int s = 0; s < n; ++s) {
        const raster::SampleOffset o = raster::samplePattern(n)[s];
        Sink sink;
        triangle.drawSample(kW, kH, raster::kSampleUnit * o.x, raster::kSampleUnit * o.y, sink);
        for (int y = 0; y < kH; ++y)
          for (int x = 0; x < kW; ++x)
            ASSERT_EQ(sink.count[y * kW + x], inside(p[0], p[1], p[2], sampleX(x, n, s), sampleY(y, n, s)) ? 1 : 0)
                << "triangle " << i << ", " << n << " samples, sample " << s << ", pixel " << x << "," << y;
      }
  }
}
