#include "core/trav/step/fine_step.hpp"

#include <cmath>
#include <limits>

#include "core/trav/step/normal_tail.hpp"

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
  // each pose less its range noise (pass_stats.hpp), where the poses' errors cancel.
  double relief2 = c.variance() - config.noise_spread_factor * (n - 1.0) * inv;
  if (config.mean_variance == MeanVariance::kShared) {
    var_mean = n * inv;
  } else if (config.mean_variance == MeanVariance::kPerPose && p.has_poses()) {
    var_mean = static_cast<double>(p.mean_var_num) * inv * inv;
    for (std::size_t k = 0; k < kPoseSlots; ++k) {
      d.shared[k] = static_cast<float>(static_cast<double>(p.shared[k]) * inv);
      d.pose[k] = p.pose[k];
    }
    relief2 = p.within_w > 0.0F
                  ? static_cast<double>(p.within_relief_num) / static_cast<double>(p.within_w)
                  : 0.0;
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
  std::uint32_t own = 0;
  std::uint32_t patch = 0;
};

Gathered gather(const RingWindow& fine, const FineDerived* derived, CellIndex f0, std::int32_t bc,
                std::int32_t m, const FineScratch& s) noexcept {
  Gathered g;
  const std::int32_t side = bc + 2 * m;
  for (std::int32_t j = -m; j < bc + m; ++j) {
    for (std::int32_t i = -m; i < bc + m; ++i) {
      const CellIndex c{f0.x + i, f0.y + j};
      if (!fine.contains(c)) {
        continue;
      }
      const FineDerived& d = derived[fine.slot(c)];
      const bool own = i >= 0 && i < bc && j >= 0 && j < bc;
      if (own) {
        g.returns += d.returns;
      }
      if (!d.valid) {
        continue;
      }
      const std::int32_t at = (i + m) + (j + m) * side;
      if (own) {
        g.sw += d.sw;
        g.swm += d.sw * d.mean;
        s.own_hi[g.own] = d.hi;
        s.own_var[g.own] = d.var;
        s.own_at[g.own] = at;
        s.own_d[g.own] = &d;
        ++g.own;
      }
      s.patch_lo[g.patch] = d.lo;
      s.patch_var[g.patch] = d.var;
      s.patch_at[g.patch] = at;
      s.patch_d[g.patch] = &d;
      ++g.patch;
    }
  }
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

// Pass 1: per pair an upper bound of its key κ = gap·|gap|/v (gap = e − Δz_max) without the
// common-pose term. v lies in [floor, max(v_f + v_g, floor)] (the covariance removed is
// ≥ 0: D_p ≥ 0), and a correctly rounded division is monotone, so for gap ≥ 0 the key is at
// most gap·|gap|/floor, for gap < 0 at most gap·|gap|/max(v_f + v_g, floor), each rounded
// as the key is; a cell with itself is exact (v = v_f). Returns the pair with the largest
// bound (the first of equal ones), the seed of the second pass.
std::uint32_t bound_pairs(const FineScratch& s, const Gathered& n, double dz_max,
                          double floor) noexcept {
  for (std::uint32_t g = 0; g < n.patch; ++g) {
    const double lo = s.patch_lo[g];
    const double vg = s.patch_var[g];
    const std::int32_t at = s.patch_at[g];
    double* b = s.bound.data() + static_cast<std::size_t>(g) * n.own;
    for (std::uint32_t k = 0; k < n.own; ++k) {
      const double gap = (s.own_hi[k] - lo) - dz_max;
      const double g2 = gap * std::fabs(gap);
      const double sum = s.own_var[k] + vg;
      const double vmax = sum > floor ? sum : floor;
      const double v = s.own_at[k] == at ? s.own_var[k] : (g2 >= 0.0 ? floor : vmax);
      b[k] = g2 / v;
    }
  }
  const std::size_t pairs = static_cast<std::size_t>(n.patch) * n.own;
  std::size_t top = 0;
  for (std::size_t p = 1; p < pairs; ++p) {
    top = s.bound[p] > s.bound[top] ? p : top;
  }
  return static_cast<std::uint32_t>(top);
}

// Pairs: f among the own cells, g anywhere in the patch; the pair with the largest key
// decides, the first of equal keys in the fixed order. The decision key is the signed
// square of the z-score, so no square root per pair. The seed pair's exact key L is a key
// some pair reaches, so the winner's key is ≥ L and a pair whose bound is < L cannot be it
// (nor change which pair is first to reach the largest key): its common-pose term, the
// nine pose comparisons, is never computed. NaN never skips. Bit for bit the result of
// visiting every pair.
BestRise best_rise(const FineScratch& s, const Gathered& n, double dz_max, double floor) noexcept {
  const std::uint32_t seed = bound_pairs(s, n, dz_max, floor);
  const std::uint32_t sg = seed / n.own;
  const std::uint32_t sk = seed % n.own;
  const double seed_gap = (s.own_hi[sk] - s.patch_lo[sg]) - dz_max;
  const double floor_key = seed_gap * std::fabs(seed_gap) / pair_v(s, sk, sg, floor);
  BestRise best;
  double best_key = -std::numeric_limits<double>::infinity();
  for (std::uint32_t g = 0; g < n.patch; ++g) {
    const double* b = s.bound.data() + static_cast<std::size_t>(g) * n.own;
    for (std::uint32_t k = 0; k < n.own; ++k) {
      if (b[k] < floor_key) {
        continue;
      }
      const double e = s.own_hi[k] - s.patch_lo[g];
      const double v = pair_v(s, k, g, floor);
      const double gap = e - dz_max;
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
  const Gathered n = gather(fine, derived, f0, bc, config.fine_margin_cells, scratch);
  out.returns = n.returns > UINT32_MAX ? UINT32_MAX : static_cast<std::uint32_t>(n.returns);
  if (n.own == 0 || out.returns < config.min_returns) {
    return out;
  }
  out.mean_z_m = static_cast<float>(n.swm / n.sw);
  out.neighbours = static_cast<std::uint8_t>(n.patch > 255 ? 255 : n.patch);
  if (n.patch < config.min_patch_cells) {
    return out;
  }
  const BestRise best = best_rise(scratch, n, config.dz_max_m, config.min_sigma2_m2);
  const StepTail p = rise_probability(best.e, best.v, config.dz_max_m);
  out.p_obstacle = static_cast<float>(p.p_obstacle);
  out.p_flat = static_cast<float>(p.p_flat);
  out.dz_m = static_cast<float>(best.e);
  out.sigma2_m2 = static_cast<float>(best.v);
  out.obstacle_height_m = static_cast<float>(largest_rise(scratch, n));
  out.state = TravState::kKnown;
  return out;
}

}  // namespace terrastat
