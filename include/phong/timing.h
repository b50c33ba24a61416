// phong/timing.h — repeated timings summarised: what `phong render --benchmark`, the viewer's scripted
// `bench` and bench/ print for their frames.
#pragma once

#include <vector>

namespace phong {

// In the samples' unit (milliseconds, as the clients time frames). The median of an even count is the mean
// of the middle two.
struct Timing {
  double median = 0, min = 0, max = 0;
};

// All zero for no samples.
Timing summarizeTimes(std::vector<double> samples);

}  // namespace phong
