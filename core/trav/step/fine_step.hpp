#pragma once
// The default step-hazard detector, evaluated on the fine (terrain) grid before it is
// reported per traversability cell (docs/traversability.md, "Fine-grid step"; a departure
// from paper eq. 13–15 listed in docs/paper-departures.md).
//
// The paper's method pools a cell's returns and uses their spread as the uncertainty of the
// cell's height, so a tall face (spread h/√12) makes its own step less certain, and an edge
// that falls inside a coarse cell is averaged away. Here the two are kept apart, per fine
// cell f (one terrain cell, 0.2 m):
//   m_f        the weighted mean height;
//   v_f        the variance of that mean, measurement uncertainty: by default from the
//              per-pose statistics (core/terrain/pass_stats.hpp: a pose's returns share its
//              attitude and position error), V/S_w²; or 1/S_w (independent returns) or n/S_w
//              (all sharing one error), `mean_variance`;
//   s_f²       the terrain's own spread: the weighted spread less κ·(the part noise alone
//              would give: U/S_w − V/S_w² per pose, (n − 1)/S_w independent);
//   hi_f, lo_f = m_f ± k·s_f, the cell's top and bottom (k = relief_sigmas).
// A traversability cell c (its bc × bc fine cells F_c) against the patch P_c (F_c plus
// `fine_margin_cells` around it): the step evidence of a pair f ∈ F_c, g ∈ P_c is
// e = hi_f − lo_g with variance v_f + v_g − 2·Σ D_f,p·D_g,p over the latest poses the two
// cells have in common (D_p = the pose's shared error in the cell's mean, C_p/S_w: the
// covariance it gives the two means, removed) (f = g: the cell's own relief 2k·s_f), and
// P(O) = P(N(e, v) ≥ Δz_max), one-sided (e is a rise from g to f; c contains the higher
// end, so the ground beside an obstacle is not flagged for it). The pair with the largest
// z-score decides. P(O) and P(T) each come from the project's own normal tail
// (normal_tail.hpp), never libm erf/erfc.
//
// Everything here is a pure function of the fine cells, so the incremental and the full
// update (fine_step_grid.hpp) agree bit for bit. No allocation, no exception.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/terrain/cell_stats.hpp"
#include "core/terrain/pass_stats.hpp"
#include "core/terrain/terrain_map.hpp"
#include "core/trav/grid/trav_cell.hpp"
#include "core/trav/grid/trav_config.hpp"

namespace terrastat {

// What the detector needs of one fine cell, derived once per change.
struct FineDerived {
  double mean = 0.0;  // weighted mean height, m (map frame)
  double sw = 0.0;    // S_w, for the cell's pooled mean
  double hi = 0.0;    // top, m
  double lo = 0.0;    // bottom, m
  double var = 0.0;   // variance of the mean, m² (floored by min_sigma2_m2)
  // D_p: the latest poses' shared error in the mean, m, and their ids (kPerPose; 0: none).
  std::array<float, kPoseSlots> shared{};
  std::array<std::uint32_t, kPoseSlots> pose{};
  std::uint32_t returns = 0;
  bool valid = false;  // has returns and a positive weight
  // The far edges it is a sliver along (sliver_edges of the map's PassStats, face_edge.hpp;
  // set by the grid when claim_edge_faces, not by derive_fine).
  std::uint8_t far_edges = 0;
};

FineDerived derive_fine(const CellStats& c, const PassStats& p, const TravConfig& config) noexcept;

// The probability that a normal step N(e, v) reaches dz_max: P(O) and P(T) = 1 − P(O), each
// from its own tail so both stay resolved near 0. v <= 0 gives the limit (0, ½ or 1);
// non-finite input gives P(O) = 1.
struct StepTail {
  double p_obstacle = 1.0;
  double p_flat = 0.0;
};
StepTail rise_probability(double e, double v, double dz_max) noexcept;

// fine_step_cell's working storage, owned by the caller so nothing is allocated per cell:
// the block's valid fine cells (at least block_cells² entries), the patch's valid fine cells
// ((block_cells + 2·margin)² entries each) and one bound per patch cell. Structure of
// arrays: the passes over the patch read contiguous doubles.
struct FineScratch {
  // Own cells: top hi_f, variance v_f, offset in the block, the derived cell.
  std::span<double> own_hi;
  std::span<double> own_var;
  std::span<std::int32_t> own_at;  // offset i + j·(block_cells + 2·margin) in the patch
  std::span<const FineDerived*> own_d;
  // Patch cells: bottom lo_g, variance v_g, offset, the derived cell.
  std::span<double> patch_lo;
  std::span<double> patch_var;
  std::span<std::int32_t> patch_at;
  std::span<const FineDerived*> patch_d;
  std::span<double> bound;   // per patch cell: an upper bound of its pairs' decision keys
  std::span<double> seed_v;  // per own cell: its pair variance with the seed patch cell
};

// The variance of the step between two different fine cells' means: the sum of the two,
// less twice the covariance of the latest poses they have in common; at least `floor` (it is
// ≥ Σ_p (D_f,p − D_g,p)² ≥ 0 in exact arithmetic; the floor guards the float rounding of D).
inline double pair_variance(const FineDerived& hi, const FineDerived& lo, double floor) noexcept {
  double common = 0.0;
  for (std::size_t a = 0; a < kPoseSlots; ++a) {
    for (std::size_t b = 0; b < kPoseSlots; ++b) {
      const bool same = hi.pose[a] != 0 && hi.pose[a] == lo.pose[b];
      common += same ? static_cast<double>(hi.shared[a]) * static_cast<double>(lo.shared[b]) : 0.0;
    }
  }
  const double v = hi.var + lo.var - 2.0 * common;
  return v > floor ? v : floor;
}

// The traversability cell `block` (global block index) from the derived fine cells
// `derived` (on the terrain map's fine ring window `fine`). Fine cells outside the window
// count as having no data. `scratch` (sized as FineScratch says) receives the block's and
// the patch's valid fine cells, gathered once, and the pairs' bounds.
TravCell fine_step_cell(const RingWindow& fine, const FineDerived* derived, CellIndex block,
                        std::int32_t block_cells, const TravConfig& config,
                        const FineScratch& scratch) noexcept;

}  // namespace terrastat
