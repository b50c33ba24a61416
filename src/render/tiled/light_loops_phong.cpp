// The Phong light loops for a shininess 2^K, every K (light_loops.h).
#include "render/tiled/light_loops.h"

namespace phong::render {
inline namespace PHONG_SIMD_NAMESPACE {

const KnownPowerTotals& phongKnownPowerTotals() {
  static constexpr KnownPowerTotals kTotals =
      knownPowerTotals<lighting::models::Phong>(std::make_integer_sequence<int, lighting::kMaxSquarings + 1>());
  return kTotals;
}

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
