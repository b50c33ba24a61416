// tests/conformance/image_compare.cpp — the metrics and the edge classification of image_compare.h.
#include "image_compare.h"

#include "lighting/lighting.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

namespace phong::conformance {

namespace {

int channelDiff(const Image& a, const Image& b, int x, int y) {
  const std::uint8_t* p = a.pixel(x, y);
  const std::uint8_t* q = b.pixel(x, y);
  int d = 0;
  for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(static_cast<int>(p[k]) - static_cast<int>(q[k])));
  return d;
}

}  // namespace

std::string Comparison::summary() const {
  char psnrText[32];
  if (std::isinf(psnr))
    std::snprintf(psnrText, sizeof psnrText, "inf");
  else
    std::snprintf(psnrText, sizeof psnrText, "%.1f", psnr);
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "max %d (interior %d) mean %.4f PSNR %s dB, over tolerance %d: %ld of %ld (%.2f%%; silhouette %ld, "
                "facet edge %ld, texel edge %ld, interior %ld), coverage mismatch %ld",
                maxDiff, maxDiffInterior, meanDiff, psnrText, criterion.tolerance, overTolerance, pixels,
                pixels ? 100.0 * static_cast<double>(overTolerance) / static_cast<double>(pixels) : 0.0,
                overOnSilhouette, overOnFacetEdge, overOnTexelEdge, overInterior, coverageMismatch);
  return buf;
}

Comparison compareImages(const Image& ours, const Image& mesa, const oracle::IdImage& ids,
                         const std::vector<PartTraits>& parts, const std::vector<std::uint8_t>& background,
                         const Criterion& criterion) {
  Comparison c;
  c.criterion = criterion;
  c.width = ours.width;
  c.height = ours.height;
  c.pixels = static_cast<long>(ours.width) * ours.height;
  c.edgeClass.assign(static_cast<std::size_t>(c.pixels), 0);
  if (mesa.width != ours.width || mesa.height != ours.height || ids.width != ours.width ||
      ids.height != ours.height) {
    c.overTolerance = c.overInterior = c.pixels;
    return c;
  }
  const int w = ours.width, h = ours.height;

  // Edge pixels from Mesa's coverage.
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint32_t part = ids.partAt(x, y), tri = ids.triangleAt(x, y);
      bool silhouette = false, facetEdge = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = std::clamp(x + dx, 0, w - 1), ny = std::clamp(y + dy, 0, h - 1);
          const std::uint32_t np = ids.partAt(nx, ny);
          if (np != part) silhouette = true;
          else if (part != 0 && ids.triangleAt(nx, ny) != tri && part - 1 < parts.size() && parts[part - 1].flat)
            facetEdge = true;
        }
      bool texelEdge = false;
      if (part != 0 && part - 1 < parts.size() && !ids.u.empty()) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        auto nearBoundary = [](double t) { return std::abs(t - std::round(t)) < kTexelEdge; };
        for (const auto& [tw, th] : parts[part - 1].nearestMapSizes)
          texelEdge = texelEdge || nearBoundary(static_cast<double>(ids.u[i]) * tw) ||
                      nearBoundary(static_cast<double>(ids.v[i]) * th);
      }
      unsigned char& e = c.edgeClass[static_cast<std::size_t>(y) * w + x];
      e = silhouette ? 1 : facetEdge ? 2 : texelEdge ? 3 : 0;
      c.silhouettePixels += e == 1;
      c.facetEdgePixels += e == 2;
      c.texelEdgePixels += e == 3;
    }

  double sumAbs = 0.0, sumSq = 0.0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* p = ours.pixel(x, y);
      const std::uint8_t* q = mesa.pixel(x, y);
      for (int k = 0; k < 3; ++k) {
        const double d = static_cast<double>(p[k]) - static_cast<double>(q[k]);
        sumAbs += std::abs(d);
        sumSq += d * d;
      }
      const int d = channelDiff(ours, mesa, x, y);
      const unsigned char e = c.edgeClass[static_cast<std::size_t>(y) * w + x];
      c.maxDiff = std::max(c.maxDiff, d);
      if (e == 0) c.maxDiffInterior = std::max(c.maxDiffInterior, d);
      if (d > criterion.tolerance) {
        ++c.overTolerance;
        if (e == 1) ++c.overOnSilhouette;
        else if (e == 2) ++c.overOnFacetEdge;
        else if (e == 3) ++c.overOnTexelEdge;
        else if (++c.overInterior <= 8) {
          char buf[96];
          std::snprintf(buf, sizeof buf, "%s(%d, %d) ours %d %d %d mesa %d %d %d", c.interiorExamples.empty() ? "" : "; ",
                        x, y, p[0], p[1], p[2], q[0], q[1], q[2]);
          c.interiorExamples += buf;
        }
      }
      const bool oursBackground = p[0] == background[0] && p[1] == background[1] && p[2] == background[2];
      const bool mesaCovered = ids.partAt(x, y) != 0;
      const bool mesaBackground = q[0] == background[0] && q[1] == background[1] && q[2] == background[2];
      // A covered pixel may happen to have the background's colour; only a disagreement with a visible colour
      // difference counts.
      if (oursBackground == mesaCovered && oursBackground != mesaBackground) ++c.coverageMismatch;
    }
  const double n = 3.0 * static_cast<double>(c.pixels);
  c.meanDiff = sumAbs / n;
  const double mse = sumSq / n;
  c.psnr = mse == 0.0 ? std::numeric_limits<double>::infinity() : 10.0 * std::log10(255.0 * 255.0 / mse);
  return c;
}

Image heatMap(const Image& ours, const Image& mesa, const Comparison& c) {
  Image out;
  out.resize(ours.width, ours.height);
  const int tolerance = c.criterion.tolerance;
  const int span = std::max(c.maxDiff - tolerance, 1);
  for (int y = 0; y < ours.height; ++y)
    for (int x = 0; x < ours.width; ++x) {
      const int d = channelDiff(ours, mesa, x, y);
      std::uint8_t* o = out.pixel(x, y);
      const unsigned char e = c.edgeClass[static_cast<std::size_t>(y) * ours.width + x];
      if (d == 0) {
        o[0] = o[1] = o[2] = 0;
      } else if (d <= tolerance) {
        o[0] = o[1] = o[2] = static_cast<std::uint8_t>(40 * d);
      } else if (e != 0) {
        o[0] = 0;
        o[1] = 80;
        o[2] = 255;
      } else {
        const double t = static_cast<double>(d - tolerance) / span;  // red → yellow
        o[0] = 255;
        o[1] = static_cast<std::uint8_t>(std::lround(255 * t));
        o[2] = 0;
      }
    }
  return out;
}

std::string writeFailureImages(const std::string& directory, const Image& ours, const Image& mesa,
                               const Comparison& c) {
  std::filesystem::create_directories(directory);
  writePng(directory + "/ours.png", ours);
  writePng(directory + "/mesa.png", mesa);
  writePng(directory + "/diff.png", heatMap(ours, mesa, c));
  return directory;
}

std::vector<std::uint8_t> backgroundBytes(const Scene& scene) {
  return {lighting::quantize(scene.image.background.r), lighting::quantize(scene.image.background.g),
          lighting::quantize(scene.image.background.b)};
}

std::vector<PartTraits> partTraits(const Scene& scene) {
  std::vector<PartTraits> parts;
  for (const Object& object : scene.objects)
    for (const MeshPart& part : object.parts) {
      PartTraits traits;
      traits.flat = object.shading.value_or(scene.render.shading) == Shading::Flat;
      const bool known = part.material >= 0 && part.material < static_cast<int>(scene.materials.size());
      const Material& m = known ? scene.materials[static_cast<std::size_t>(part.material)] : scene.materials[0];
      if (m.textureFilter == TextureFilter::Nearest)  // a texel edge is a discontinuity
        for (const TextureMap* map : {&m.diffuseMap, &m.ambientMap, &m.specularMap, &m.emissionMap})
          if (map->texture) traits.nearestMapSizes.push_back({map->texture->width(), map->texture->height()});
      parts.push_back(std::move(traits));
    }
  return parts;
}

}  // namespace phong::conformance
