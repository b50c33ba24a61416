// tests/conformance/test_simd_targets.cpp — every SIMD target this build carries and this processor runs
// draws every scene of the conformance matrix, and the images agree (issue 15, section 2).
//
// Expected answer: the tiled renderer's image under each target equals, byte for byte, its image under
// every other, except where tests/conformance/expected-differences.md §5 names the cause; there the largest
// difference is 1/255 on a channel (and, for FMA contraction alone, on at most 0.5% of the pixels). The per-target kernels are tested against
// their references by tests/kernels/ (one test binary per target).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>

#include <gtest/gtest.h>

#include "phong/render.h"
#include "phong/error.h"
#include "phong/simd.h"
#include "scenes.h"

using namespace phong;

namespace {

struct Agreement {
  std::size_t differing = 0;  // pixels with any channel different
  int largest = 0;
};

Agreement agreement(const Image& a, const Image& b) {
  Agreement g;
  for (std::size_t i = 0; i < a.rgb.size(); i += 3) {
    int m = 0;
    for (int k = 0; k < 3; ++k) m = std::max(m, std::abs(a.rgb[i + k] - b.rgb[i + k]));
    g.differing += m > 0;
    g.largest = std::max(g.largest, m);
  }
  return g;
}

// Targets whose arithmetic is the same as the best target's, operation for operation, so that their images
// must be identical: see expected-differences.md §5 for the others (the estimate instructions of 1/√x and
// 1/x that AVX2 and AVX-512 have and SSE4, NEON and scalar compute exactly instead).
bool sameArithmetic(SimdTarget a, SimdTarget b) {
  auto exact = [](SimdTarget t) {
    return t == SimdTarget::Sse4 || t == SimdTarget::Neon || t == SimdTarget::Scalar;
  };
  return a == b || (exact(a) && exact(b));
}

TEST(SimdTargets, TheBestTargetIsTheDefault) {
  ASSERT_FALSE(compiledSimdTargets().empty());
  const SimdTarget best = bestSimdTarget();
  EXPECT_TRUE(simdTargetSupported(best));
  for (SimdTarget t : compiledSimdTargets()) {
    if (t == best) break;
    EXPECT_FALSE(simdTargetSupported(t)) << simdTargetName(t) << " is better than the best, and runs here";
  }
  if (!std::getenv("PHONG_SIMD")) {
    EXPECT_EQ(defaultSimdTarget(), best);
  }
  RenderStats stats;
  renderScene(conformance::baseScene(), &stats);
  EXPECT_EQ(stats.simd, defaultSimdTarget());
}

TEST(SimdTargets, ALackingTargetIsAnError) {
  for (SimdTarget t : {SimdTarget::Scalar, SimdTarget::Sse4, SimdTarget::Avx2, SimdTarget::Avx512,
                       SimdTarget::Neon, SimdTarget::Native}) {
    RenderOptions options;
    options.simd = t;
    if (simdTargetSupported(t)) {
      RenderStats stats;
      renderScene(conformance::baseScene(32, 24), &stats, options);
      EXPECT_EQ(stats.simd, t);
    } else {
      EXPECT_THROW(Renderer(conformance::baseScene(), options), phong::Error) << simdTargetName(t);
    }
  }
}

TEST(SimdTargets, EveryTargetDrawsTheSameImages) {
  std::vector<SimdTarget> targets;
  for (SimdTarget t : compiledSimdTargets())
    if (simdTargetSupported(t)) targets.push_back(t);
  std::printf("targets run here:");
  for (SimdTarget t : targets) std::printf(" %s", simdTargetName(t));
  std::printf("\n");
  int scenes = 0, identical = 0;
  std::map<std::pair<SimdTarget, SimdTarget>, Agreement> worst;
  for (const conformance::SceneCase& c : conformance::sceneCases()) {
    Scene scene;
    try {
      scene = c.build();
    } catch (const conformance::SceneUnavailable&) {
      continue;  // a mesh of ../shared/data: test_conformance.cpp reports it
    }
    std::vector<Image> images;
    for (SimdTarget t : targets) {
      RenderOptions options;
      options.simd = t;
      options.threads = 2;
      images.push_back(Renderer(scene, options).render());
    }
    ++scenes;
    bool allSame = true;
    for (std::size_t i = 1; i < targets.size(); ++i) {
      const Agreement g = agreement(images[0], images[i]);
      allSame = allSame && g.differing == 0;
      Agreement& w = worst[{targets[0], targets[i]}];
      w.differing = std::max(w.differing, g.differing);
      w.largest = std::max(w.largest, g.largest);
      if (sameArithmetic(targets[0], targets[i])) {
        EXPECT_EQ(g.differing, 0u) << c.name << ": " << simdTargetName(targets[i]) << " vs "
                                   << simdTargetName(targets[0]) << ", largest " << g.largest;
      } else {
        EXPECT_LE(g.largest, 1) << c.name << ": " << simdTargetName(targets[i]) << " vs " << simdTargetName(targets[0]);
        // FMA contraction alone (avx2 against sse4 and scalar, measured: at most 9 of 19 200 pixels) moves
        // few pixels, at most 0.5%; AVX-512's estimates (1/x and 1/√x to 2^-14) more (measured on Zen 5: at
        // most 73 of 19 200, 0.38%), at most 1% (expected-differences.md, section 5).
        const bool estimates = targets[0] == SimdTarget::Avx512 || targets[i] == SimdTarget::Avx512;
        EXPECT_LE(g.differing, images[0].rgb.size() / 3 / (estimates ? 100 : 200))
            << c.name << ": " << simdTargetName(targets[i]) << " vs " << simdTargetName(targets[0]);
      }
      // The others among themselves (where avx512 runs, targets[0] is it): the same arithmetic (e.g. sse4
      // and scalar) identical, FMA contraction alone (avx2 against sse4) within the 0.5% above.
      for (std::size_t j = 1; j < i; ++j) {
        if (sameArithmetic(targets[i], targets[j])) {
          EXPECT_EQ(images[i].rgb, images[j].rgb)
              << c.name << ": " << simdTargetName(targets[i]) << " vs " << simdTargetName(targets[j]);
        } else if (targets[i] != SimdTarget::Avx512 && targets[j] != SimdTarget::Avx512) {
          const Agreement h = agreement(images[j], images[i]);
          Agreement& wij = worst[{targets[j], targets[i]}];
          wij.differing = std::max(wij.differing, h.differing);
          wij.largest = std::max(wij.largest, h.largest);
          EXPECT_LE(h.largest, 1) << c.name << ": " << simdTargetName(targets[i]) << " vs " << simdTargetName(targets[j]);
          EXPECT_LE(h.differing, images[0].rgb.size() / 3 / 200)
              << c.name << ": " << simdTargetName(targets[i]) << " vs " << simdTargetName(targets[j]);
        }
      }
    }
    identical += allSame;
  }
  for (const auto& [pair, w] : worst)
    std::printf("%s vs %s: at most %zu pixels differ in a scene, by at most %d/255\n", simdTargetName(pair.second),
                simdTargetName(pair.first), w.differing, w.largest);
  std::printf("%d of %d scenes identical under every target\n", identical, scenes);
  EXPECT_GT(scenes, 50);
}

}  // namespace
