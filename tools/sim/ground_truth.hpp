#pragma once
// Ground truth of a World per cell at any resolution, and the true roll of a vehicle pose.
//
// A cell is an obstacle "by the step definition" when, on a grid of sample points inside it
// (`sample_m` apart, at the centres of the sub-squares, so a step on the cell's boundary
// belongs to the side it stands on), the surface differs from the natural ground by at
// least Δz_max anywhere (an object at least that tall, a ditch at least that deep), or its
// highest and lowest samples differ by at least Δz_max (a steep or broken ground). Objects
// whose bottom is `clearance` or more above the ground (canopies) are not in the way.
#include "core/trav/rollover/rollover.hpp"
#include "tools/sim/world.hpp"

namespace terrastat::sim {

struct TruthParams {
  double dz_max_m = 0.35;
  double clearance_m = 2.5;
  double sample_m = 0.05;
};

struct TruthCell {
  bool obstacle = false;
  double relief_m = 0.0;   // largest |surface − natural ground| or surface range, m
  double slope_rad = 0.0;  // of the natural ground at the centre
};

// The square cell [x0, x0 + size) × [y0, y0 + size).
TruthCell truth_cell(const World& world, double x0, double y0, double size, const TruthParams& p);

// The true roll (left side up positive) at a path pose: the least-squares plane through the
// surface under the four wheel patches (as RolloverAnalysis places them), sampled every
// 0.05 m, in the heading frame.
double true_roll(const World& world, const PathPose& pose, const VehicleFootprint& v);

}  // namespace terrastat::sim
