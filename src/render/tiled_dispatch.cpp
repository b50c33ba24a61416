// The tiled renderer of each SIMD target this build carries (cmake/PhongSimd.cmake compiles
// render/tiled/ once per target, in namespace phong::render::<target>), chosen by target.
#include <stdexcept>

#include "render/frame.h"
#include "simd_targets.h"

namespace phong::render {

#define PHONG_DECLARE_TILED(t) \
  namespace t {                \
  std::unique_ptr<FrameRenderer> makeTiledRenderer(int threads); \
  }
PHONG_FOR_EACH_SIMD_TARGET(PHONG_DECLARE_TILED)
#undef PHONG_DECLARE_TILED

std::unique_ptr<FrameRenderer> makeTiledRenderer(int threads, SimdTarget target) {
#define PHONG_MAKE_TILED(t) \
  if (simdTargetFromName(#t) == target) return t::makeTiledRenderer(threads);
  PHONG_FOR_EACH_SIMD_TARGET(PHONG_MAKE_TILED)
#undef PHONG_MAKE_TILED
  // Renderer checks the target first (checkedSimdTarget): a programmer error.
  throw std::logic_error(std::string("makeTiledRenderer: SIMD target '") + simdTargetName(target) + "' is not compiled in");
}

}  // namespace phong::render
