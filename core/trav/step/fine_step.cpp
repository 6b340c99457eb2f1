#include "core/trav/step/fine_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/trav/step/face_edge.hpp"
#include "core/trav/step/fine_step_bounds.hpp"
#include "core/trav/step/normal_tail.hpp"
#include "core/trav/step/rise_prior.hpp"

namespace terrastat {

FineDerived derive_fine(const CellStats& c, const PassStats& p, const TravConfig& config) noexcept {
  FineDerived d;
  d.returns = c.n;
  if (c.n == 0 || !(c.sw > 0.0)) {
    return d;
  }
  const double inv = 1.0 / c.sw;
  const double n = static_cast<double>(c.n);
  double var_mean = inv;
  // The terrain relief: the pooled spread less the part independent noise alone would give,
  // E[Σw(z − z̄)²/S_w] = (n − 1)/S_w for inverse-variance weights; per pose, the spread within
  // each pose less its range noise (pass_stats.hpp), where the poses' errors cancel (the
  // pooled spread is then not computed at all: two divisions a fine cell).
  double relief2 = 0.0;
  if (config.mean_variance == MeanVariance::kPerPose && p.has_poses()) {
    var_mean = static_cast<double>(p.mean_var_num) * inv * inv;
    for (std::size_t k = 0; k < kPoseSlots; ++k) {
      d.shared[k] = static_cast<float>(static_cast<double>(p.shared[k]) * inv);
      d.pose[k] = p.pose[k];
    }
    relief2 = p.within_w > 0.0F
                  ? static_cast<double>(p.within_relief_num) / static_cast<double>(p.within_w)
                  : 0.0;
  } else {
    relief2 = c.variance() - config.noise_spread_factor * (n - 1.0) * inv;
    var_mean = config.mean_variance == MeanVariance::kShared ? n * inv : inv;
  }
  const double h = relief2 > 0.0 ? config.relief_sigmas * std::sqrt(relief2) : 0.0;
  d.mean = c.mean();
  d.sw = c.sw;
  d.hi = d.mean + h;
  d.lo = d.mean - h;
  d.var = var_mean > config.min_sigma2_m2 ? var_mean : config.min_sigma2_m2;
  d.valid = std::isfinite(d.hi) && std::isfinite(d.lo) && std::isfinite(d.var);
  return d;
}

StepTail rise_probability(double e, double v, double dz_max) noexcept {
  StepTail out;
  if (!std::isfinite(e) || !std::isfinite(v) || !std::isfinite(dz_max)) {
    return out;  // conservative: P(O) = 1
  }
  const double gap = dz_max - e;
  if (!(v > 0.0)) {
    out.p_obstacle = gap < 0.0 ? 1.0 : (gap > 0.0 ? 0.0 : 0.5);
    out.p_flat = 1.0 - out.p_obstacle;
    return out;
  }
  // u = (Δz_max − e)/σ; P(O) = Q(u). Each probability from the tail on its own side.
  const double u = gap / std::sqrt(v);
  const double q = normal_upper_tail(std::fabs(u));
  out.p_obstacle = u >= 0.0 ? q : 1.0 - q;
  out.p_flat = u >= 0.0 ? 1.0 - q : q;
  return out;
}

namespace {

// The valid fine cells of the patch and, among them, of the cell's own block, in scan order
// (j, then i, from (−m, −m)): the order the pairs were always visited in, so the first of
// equal keys is the same pair, and the own sums below add in the same order as before.
struct Gathered {
  std::uint64_t returns = 0;  // returns in the own fine cells (valid or not)
  double sw = 0.0;            // Σ S_w over the valid own cells
  double swm = 0.0;           // Σ S_w·m
  std::uint32_t valid = 0;    // valid own cells
  std::uint32_t own = 0;      // of them, higher ends (face_edge.hpp)
  std::uint32_t patch = 0;
};

// The own cells first (bc² lookups, in scan order: the sums add in the order they always
// did), then the patch row by row: a row outside the window is skipped whole, the columns
// are clipped to it once and walked as at most two runs of consecutive storage slots (the
// ring's wrap), so no patch cell is tested or located on its own. Each cell is written to
// the patch arrays unconditionally and the count advanced by its validity (no branch on the
// data).
Gathered gather(const RingWindow& fine, const FineDerived* derived, CellIndex f0, std::int32_t bc,
                std::int32_t m, double dz_max, const FineScratch& s) noexcept {
  Gathered g;
  const std::int32_t side = bc + 2 * m;
  for (std::int32_t j = 0; j < bc; ++j) {
    for (std::int32_t i = 0; i < bc; ++i) {
      const CellIndex c{f0.x + i, f0.y + j};
      if (!fine.contains(c)) {
        continue;
      }
      const FineDerived& d = derived[fine.slot(c)];
      g.returns += d.returns;
      if (d.valid) {
        g.sw += d.sw;
        g.swm += d.sw * d.mean;
        ++g.valid;
        if (sliver_of_neighbour(fine, derived, c, d, dz_max)) {
          continue;  // a sliver of its neighbour's face: not a higher end here (face_edge.hpp)
        }
        s.own_hi[g.own] = d.hi;
        s.own_var[g.own] = d.var;
        s.own_at[g.own] = (i + m) + (j + m) * side;
        s.own_d[g.own] = &d;
        ++g.own;
      }
    }
  }
  const CellIndex o = fine.origin();
  const std::int32_t nx = fine.nx();
  const std::int32_t i0 = std::max(-m, o.x - f0.x);           // columns in the window,
  const std::int32_t i1 = std::min(bc + m, o.x + nx - f0.x);  // as offsets from f0.x
  double* lo_out = s.patch_lo.data();
  double* var_out = s.patch_var.data();
  std::int32_t* at_out = s.patch_at.data();
  const FineDerived** d_out = s.patch_d.data();
  std::uint32_t n = 0;
  for (std::int32_t j = -m; j < bc + m && i0 < i1; ++j) {
    const std::int32_t ly = f0.y + j - o.y;
    if (ly < 0 || ly >= fine.ny()) {
      continue;
    }
    const CellIndex start = fine.slot_xy(f0.x + i0 - o.x, ly);
    const FineDerived* row = derived + fine.slot_of_xy(CellIndex{0, start.y});
    std::int32_t at = (i0 + m) + (j + m) * side;
    std::int32_t sx = start.x;
    for (std::int32_t left = i1 - i0; left > 0; sx = 0) {
      const std::int32_t run = std::min(left, nx - sx);
      const FineDerived* d = row + sx;
      for (std::int32_t r = 0; r < run; ++r, ++d, ++at) {
        lo_out[n] = d->lo;
        var_out[n] = d->var;
        at_out[n] = at;
        d_out[n] = d;
        n += d->valid ? 1U : 0U;
      }
      left -= run;
    }
  }
  g.patch = n;
  return g;
}

struct BestRise {
  double e = 0.0;  // rise of the deciding pair, m
  double v = 1.0;  // its variance, m²
};

// A pair's variance exactly as the decision uses it: the own cell's relief variance when
// the two are the same cell, else pair_variance.
double pair_v(const FineScratch& s, std::uint32_t k, std::uint32_t g, double floor) noexcept {
  return s.own_at[k] == s.patch_at[g] ? s.own_var[k]
                                      : pair_variance(*s.own_d[k], *s.patch_d[g], floor);
}

using fine_bounds::OwnMax;
using fine_bounds::pair_bound;
using fine_bounds::patch_bound;

// Pairs: f among the own cells, g anywhere in the patch; the pair with the largest key
// decides, the first of equal keys in the fixed order (patch cell, then own cell). The key is
// the signed square of the z-score, so no square root per pair. First a key some pair
// reaches, L: the best exact key among the pairs of the patch cell with the largest bound.
// The winner's key is ≥ L, so a patch cell or a pair whose bound is < L cannot be it, and
// one whose bound is ≤ the best key so far cannot displace it (the first of equal keys
// stays): neither has its common-pose term (nine pose comparisons) or its key computed. A
// NaN bound never skips. Bit for bit the result of visiting every pair (test/trav
// fine_step_pairs_test.cpp).
BestRise best_rise(const FineScratch& s, const Gathered& n, double dz_max, double floor) noexcept {
  OwnMax own{s.own_hi[0], s.own_var[0]};
  for (std::uint32_t k = 1; k < n.own; ++k) {
    own.hi = s.own_hi[k] > own.hi ? s.own_hi[k] : own.hi;
    own.var = s.own_var[k] > own.var ? s.own_var[k] : own.var;
  }
  std::uint32_t seed = 0;
  for (std::uint32_t g = 0; g < n.patch; ++g) {
    s.bound[g] = patch_bound(own, s.patch_lo[g], s.patch_var[g], dz_max, floor);
    seed = s.bound[g] > s.bound[seed] ? g : seed;
  }
  double reached = -std::numeric_limits<double>::infinity();
  for (std::uint32_t k = 0; k < n.own; ++k) {
    const double gap = (s.own_hi[k] - s.patch_lo[seed]) - dz_max;
    s.seed_v[k] = pair_v(s, k, seed, floor);  // reused when the pass reaches the seed
    const double key = gap * std::fabs(gap) / s.seed_v[k];
    reached = key > reached ? key : reached;
  }
  BestRise best;
  double best_key = -std::numeric_limits<double>::infinity();
  for (std::uint32_t g = 0; g < n.patch; ++g) {
    if (s.bound[g] < reached) {
      continue;
    }
    const double lo = s.patch_lo[g];
    const double vg = s.patch_var[g];
    for (std::uint32_t k = 0; k < n.own; ++k) {
      const double e = s.own_hi[k] - lo;
      const double gap = e - dz_max;
      const double b = pair_bound(gap, s.own_var[k], s.own_at[k] == s.patch_at[g], vg, floor);
      if (b < reached || b <= best_key) {
        continue;
      }
      const double v = g == seed ? s.seed_v[k] : pair_v(s, k, g, floor);
      const double key = gap * std::fabs(gap) / v;
      if (key > best_key) {
        best_key = key;
        best.e = e;
        best.v = v;
      }
    }
  }
  return best;
}

// The largest rise in the patch, max(0, max over pairs of hi_f − lo_g): a rounded
// subtraction is monotone in each operand, so it is (max hi_f) − (min lo_g), rounded once.
double largest_rise(const FineScratch& s, const Gathered& n) noexcept {
  double hi = s.own_hi[0];
  for (std::uint32_t k = 1; k < n.own; ++k) {
    hi = s.own_hi[k] > hi ? s.own_hi[k] : hi;
  }
  double lo = s.patch_lo[0];
  for (std::uint32_t g = 1; g < n.patch; ++g) {
    lo = s.patch_lo[g] < lo ? s.patch_lo[g] : lo;
  }
  const double e = hi - lo;
  return e > 0.0 ? e : 0.0;
}

}  // namespace

TravCell fine_step_cell(const RingWindow& fine, const FineDerived* derived, CellIndex block,
                        std::int32_t block_cells, const TravConfig& config,
                        const FineScratch& scratch) noexcept {
  TravCell out;
  const std::int32_t bc = block_cells;
  const CellIndex f0{block.x * bc, block.y * bc};
  const Gathered n =
      gather(fine, derived, f0, bc, config.fine_margin_cells, config.dz_max_m, scratch);
  out.returns = n.returns > UINT32_MAX ? UINT32_MAX : static_cast<std::uint32_t>(n.returns);
  if (n.valid == 0 || out.returns < config.min_returns) {
    return out;
  }
  out.mean_z_m = static_cast<float>(n.swm / n.sw);
  out.neighbours = static_cast<std::uint8_t>(n.patch > 255 ? 255 : n.patch);
  // Unknown too when every own fine cell is a sliver of a neighbour's face (face_edge.hpp).
  if (n.patch < config.min_patch_cells || n.own == 0) {
    return out;
  }
  const BestRise best = best_rise(scratch, n, config.dz_max_m, config.min_sigma2_m2);
  const StepTail p = rise_decision(best.e, best.v, config);
  out.p_obstacle = static_cast<float>(p.p_obstacle);
  out.p_flat = static_cast<float>(p.p_flat);
  out.dz_m = static_cast<float>(best.e);
  out.sigma2_m2 = static_cast<float>(best.v);
  out.obstacle_height_m = static_cast<float>(largest_rise(scratch, n));
  out.state = TravState::kKnown;
  return out;
}

}  // namespace terrastat
