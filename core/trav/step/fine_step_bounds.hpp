#pragma once
// Upper bounds of the fine-step detector's pair decision key (fine_step.hpp), shared by the
// per-cell patch walk (fine_step.cpp) and the per-block one (fine_step_blocks.cpp). Pure,
// inline, no allocation.
//
// The key of a pair (own cell f, patch cell g) is κ = gap·|gap|/v, gap = (hi_f − lo_g) −
// Δz_max, v its variance. Without its common-pose term, v lies in [floor, max(v_f + v_g,
// floor)] (the covariance removed is ≥ 0: every D_p ≥ 0), and rounded subtraction,
// multiplication and division are monotone, so each bound below is ≥ the key as the key is
// rounded:
//  - one pair: gap ≥ 0: gap·|gap|/floor; gap < 0: gap·|gap|/max(v_f + v_g, floor); a cell
//    with itself is exact (v = v_f);
//  - every pair of a patch cell g at once, when even the highest own top gives a negative
//    gap G = (max hi_f − lo_g) − Δz_max: G·|G|/max(max v_f + v_g, floor) (each pair's gap is
//    ≤ G < 0, its v ≤ that maximum); otherwise +∞ (no bound). The same with lo_g the lowest
//    bottom and v_g the largest variance of a set of patch cells bounds every pair of the set.
#include <cmath>
#include <limits>

namespace terrastat::fine_bounds {

// The largest top and the largest variance of a cell's own valid fine cells.
struct OwnMax {
  double hi = 0.0;
  double var = 0.0;
};

inline double patch_bound(const OwnMax& own, double lo, double vg, double dz_max,
                          double floor) noexcept {
  const double gap = (own.hi - lo) - dz_max;
  if (!(gap < 0.0)) {
    return std::numeric_limits<double>::infinity();
  }
  const double sum = own.var + vg;
  return gap * std::fabs(gap) / (sum > floor ? sum : floor);
}

inline double pair_bound(double gap, double own_var, bool same, double vg, double floor) noexcept {
  const double g2 = gap * std::fabs(gap);
  if (same) {
    return g2 / own_var;
  }
  const double sum = own_var + vg;
  return g2 / (g2 >= 0.0 ? floor : (sum > floor ? sum : floor));
}

}  // namespace terrastat::fine_bounds
