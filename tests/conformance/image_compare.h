// tests/conformance/image_compare.h — comparing phong's image with Mesa's, and where a difference is allowed.
//
// The pass criterion of issue 3 (Criterion below, with the textured scenes' variants): at least 99.9% of the
// pixels within kTolerance (2/255) on every channel, and
// every other pixel an edge pixel, where the two rasterizers may legitimately disagree on coverage:
//   silhouette  the 3×3 neighbourhood (in Mesa's coverage image, oracle::IdImage) holds another part or the
//               background: which surface covers a pixel centre near an outline depends on the last bit of
//               the snapped vertex positions and on the fill rule, and both differ between the two
//               pipelines (GL computes clip positions in eye space, we in world space);
//   facet edge  for flat-shaded parts only, the neighbourhood holds another triangle of the same part: a flat
//               colour jumps at every triangle edge, so the same ±1/256-pixel uncertainty shows there.
//   texel edge  for parts with a NEAREST-filtered map only, the pixel centre lies within kTexelEdge texels of a
//               texel boundary of one of those maps (by Mesa's interpolated texture coordinate): NEAREST jumps
//               from one texel to the next there, and which one a centre reads depends on the last bits of
//               the interpolated coordinate (measured: 3·10⁻⁵ texels decided one pixel).
// Everything else (the interior of every surface, Gouraud and Phong across internal edges, where the
// interpolated quantities are continuous) must be within tolerance.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "gl_reference.h"
#include "phong/image.h"

namespace phong::conformance {

inline constexpr int kTolerance = 2;          // on every 8-bit channel
inline constexpr double kMinFractionWithin = 0.999;

// What a scene must meet. The default is issue 3's; textured scenes (issue 19) choose theirs by how the
// texture is seen (SceneCase::texture):
//   magnified or 1:1  within 1/255, interior pixels all of them: filtering is the same arithmetic in both;
//   minified          within 2/255 on at least 99% of the pixels, interior ones included: the level of detail
//                     is phong's per pixel from the analytic UV derivatives and Mesa's per 2×2 quad from
//                     finite differences (OpenGL 4.6 section 8.14.1 allows both), so the mip blend differs
//                     where λ changes fast.
inline constexpr double kTexelEdge = 1e-3;  // texels

// What the classification needs to know of each mesh part (in IdImage::part order, part − 1).
struct PartTraits {
  bool flat = false;
  std::vector<std::pair<int, int>> nearestMapSizes;  // width × height of each NEAREST-filtered map
};
// The traits of every mesh part of `scene`, in draw order (the order of Mesa's part ids).
std::vector<PartTraits> partTraits(const Scene& scene);
// The scene's background as the bytes both renderers write (compareImages' `background`).
std::vector<std::uint8_t> backgroundBytes(const Scene& scene);

struct Criterion {
  int tolerance = kTolerance;
  double minFractionWithin = kMinFractionWithin;
  bool interiorMustBeWithin = true;  // false: interior pixels count toward the fraction like any other
};
inline constexpr Criterion kUntextured{};
inline constexpr Criterion kTexturedMagnified{1, kMinFractionWithin, true};
inline constexpr Criterion kTexturedMinified{2, 0.99, false};

struct Comparison {
  Criterion criterion;
  int width = 0, height = 0;
  long pixels = 0;
  int maxDiff = 0;            // the largest channel difference anywhere
  int maxDiffInterior = 0;    // the same, off the edge pixels
  double meanDiff = 0.0;      // mean absolute channel difference, all pixels and channels (in 1/255)
  double psnr = 0.0;          // dB over RGB; +inf when identical
  long overTolerance = 0;     // pixels with a channel difference > criterion.tolerance
  long overOnSilhouette = 0;
  long overOnFacetEdge = 0;
  long overOnTexelEdge = 0;
  long overInterior = 0;      // over tolerance and neither: a real disagreement
  long coverageMismatch = 0;  // background in one image, covered in the other (from colours and Mesa's ids)
  long silhouettePixels = 0, facetEdgePixels = 0, texelEdgePixels = 0;
  std::vector<unsigned char> edgeClass;  // per pixel: 0 interior, 1 silhouette, 2 facet edge, 3 texel edge
  // The first interior pixels over tolerance (up to 8), "(x, y) ours r g b mesa r g b", for the message.
  std::string interiorExamples;

  bool passes() const {
    return (overInterior == 0 || !criterion.interiorMustBeWithin) &&
           static_cast<double>(pixels - overTolerance) >= criterion.minFractionWithin * static_cast<double>(pixels);
  }
  std::string summary() const;  // "max 2 (interior 1) mean 0.031 PSNR 58.2 dB over 3 (silhouette 3, ...)"
};

// `parts[i]`: part i (0-based, as IdImage::part − 1).
Comparison compareImages(const Image& ours, const Image& mesa, const oracle::IdImage& ids,
                         const std::vector<PartTraits>& parts, const std::vector<std::uint8_t>& background,
                         const Criterion& criterion = kUntextured);

// The difference as a heat map: black where equal, grey up to the tolerance, red to yellow beyond it (scaled
// to the largest difference), and edge pixels over tolerance in blue, so real disagreements stand out.
Image heatMap(const Image& ours, const Image& mesa, const Comparison& c);

// Writes ours.png, mesa.png and diff.png into `directory` (created). Returns the directory.
std::string writeFailureImages(const std::string& directory, const Image& ours, const Image& mesa,
                               const Comparison& c);

}  // namespace phong::conformance
