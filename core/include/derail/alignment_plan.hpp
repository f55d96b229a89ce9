// The track's alignment sampled along its stations, for plots and reports
// outside the core (the alignment itself is core/src/alignment/).
#pragma once

#include <vector>

#include "derail/scenario.hpp"

namespace derail {

struct AlignmentSample {
  double station = 0;    // [m]
  double x = 0, y = 0;   // [m] the centre line's point in plan
  double curvature = 0;  // [1/m] > 0 turning left
  double cant = 0;       // [m] of the outer rail
};

// Every `spacing` metres from 0 to the alignment's length (its end
// included); empty on a straight track (no segments).
std::vector<AlignmentSample> sample_alignment(const std::vector<AlignmentSegmentSpec>& segments, double spacing);

}  // namespace derail
