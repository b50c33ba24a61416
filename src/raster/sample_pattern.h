// Where a pixel's samples are when render.samples > 1: the one place that decides it, for both rasterizers,
// explain and the tests.
//
// The standard multisample patterns (Direct3D 11's D3D11_STANDARD_MULTISAMPLE_PATTERN, Vulkan's standard
// sample locations), which OpenGL implementations report through GL_SAMPLE_POSITION — Mesa's llvmpipe
// among them. OpenGL gives them in its window coordinates, relative to the pixel's lower-left corner with y
// up; phong's raster space has y down (row 0 is the image's top row, pipeline/viewport.h), so the offsets
// below are Direct3D's with y negated. With them phong's samples fall exactly where Mesa's do in the same
// image (tests/conformance/test_oracle_textures.cpp, GlReferenceMultisample, measures Mesa's); with
// Direct3D's y-down offsets taken as they are, the pattern would be mirrored.
//
// Offsets are in 1/16 pixel from the pixel centre: multiples of 16 in the 1/256-pixel snapped raster space,
// so a sample's edge functions are exact integers like the centre's.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <span>

namespace phong::raster {

inline constexpr int kMaxSamples = 16;

struct SampleOffset {
  std::int8_t x, y;  // 1/16 pixel from the pixel centre, raster space (y down)
};

inline constexpr bool validSampleCount(int n) { return n == 1 || n == 2 || n == 4 || n == 8 || n == 16; }

// The pattern of `count` samples (validSampleCount); one sample is the pixel centre.
inline std::span<const SampleOffset> samplePattern(int count) {
  static constexpr SampleOffset k1[] = {{0, 0}};
  static constexpr SampleOffset k2[] = {{4, -4}, {-4, 4}};
  static constexpr SampleOffset k4[] = {{-2, 6}, {6, 2}, {-6, -2}, {2, -6}};
  static constexpr SampleOffset k8[] = {{1, 3}, {-1, -3}, {5, -1}, {-3, 5}, {-5, -5}, {-7, 1}, {3, -7}, {7, 7}};
  static constexpr SampleOffset k16[] = {{1, -1},  {-1, 3}, {-3, -2}, {4, 1},   {-5, 2},  {2, -5}, {5, -3}, {3, 5},
                                         {-2, -6}, {0, 7},  {-4, 6},  {-6, -4}, {-8, 0}, {7, 4},  {6, -7}, {-7, 8}};
  switch (count) {
    case 2: return k2;
    case 4: return k4;
    case 8: return k8;
    case 16: return k16;
    default: return k1;
  }
}

// A sample's offset in the snapped raster space's units (1/256 pixel, pipeline/viewport.h).
inline constexpr int kSampleUnit = 16;

// How far from its pixel's centre a sample of the pattern can lie, in either axis, in 1/256 pixel: a
// triangle can cover a sample of the pixels whose centres lie within this of its bounding box (0 for one
// sample: the centre).
inline int sampleReach(int count) {
  int reach = 0;
  for (const SampleOffset& o : samplePattern(count)) reach = std::max({reach, std::abs(int{o.x}), std::abs(int{o.y})});
  return reach * kSampleUnit;
}

}  // namespace phong::raster
