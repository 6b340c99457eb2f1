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

// The cell's own fine cells: returns, pooled mean (Σ S_w·m / Σ S_w), and the valid ones in
// scan order (j, then i) in `tops`, gathered once so the pair loop below reads a small array
// instead of looking every own cell up again for each patch cell (36 times per cell at the
// default block and margin). The order is the one the pairs were always visited in, so the
// first of equal keys is the same pair as before.
struct Own {
  std::uint64_t returns = 0;
  double sw = 0.0;
  double swm = 0.0;
  std::uint32_t valid = 0;
  std::span<FineTop> tops;
};

void pool_own(const RingWindow& fine, const FineDerived* derived, CellIndex f0, std::int32_t bc,
              Own& o) noexcept {
  for (std::int32_t j = 0; j < bc; ++j) {
    for (std::int32_t i = 0; i < bc; ++i) {
      const CellIndex g{f0.x + i, f0.y + j};
      if (!fine.contains(g)) {
        continue;
      }
      const FineDerived& d = derived[fine.slot(g)];
      o.returns += d.returns;
      if (d.valid) {
        o.sw += d.sw;
        o.swm += d.sw * d.mean;
        o.tops[o.valid] = FineTop{d.hi, d.var, i, j, &d};
        ++o.valid;
      }
    }
  }
}

struct BestRise {
  double e = 0.0;  // rise of the deciding pair, m
  double v = 1.0;  // its variance, m²
  double largest = 0.0;
  std::uint32_t patch = 0;  // fine cells with data in the patch
};

// The rises from `lo` (a patch cell at offset (i, j)) to each valid own fine cell, into `best`.
void rises_to(const Own& own, std::int32_t i, std::int32_t j, const FineDerived& lo, double dz_max,
              double floor, double& best_key, BestRise& best) noexcept {
  for (std::uint32_t k = 0; k < own.valid; ++k) {
    const FineTop& hi = own.tops[k];
    const bool same = hi.i == i && hi.j == j;
    const double e = hi.hi - lo.lo;
    const double v = same ? hi.var : pair_variance(*hi.d, lo, floor);
    const double gap = e - dz_max;
    const double key = gap * std::fabs(gap) / v;
    best.largest = e > best.largest ? e : best.largest;
    if (key > best_key) {
      best_key = key;
      best.e = e;
      best.v = v;
    }
  }
}

// Pairs: f among the own cells, g anywhere in the patch. The decision key is the signed
// square of the z-score, (e − Δz_max)·|e − Δz_max|/v, so no square root per pair; the
// first of equal keys in a fixed order wins.
BestRise best_rise(const RingWindow& fine, const FineDerived* derived, const Own& own, CellIndex f0,
                   std::int32_t bc, std::int32_t m, double dz_max, double floor) noexcept {
  BestRise best;
  double best_key = -std::numeric_limits<double>::infinity();
  for (std::int32_t j = -m; j < bc + m; ++j) {
    for (std::int32_t i = -m; i < bc + m; ++i) {
      const CellIndex g{f0.x + i, f0.y + j};
      if (!fine.contains(g)) {
        continue;
      }
      const FineDerived& lo = derived[fine.slot(g)];
      if (!lo.valid) {
        continue;
      }
      ++best.patch;
      rises_to(own, i, j, lo, dz_max, floor, best_key, best);
    }
  }
  return best;
}

}  // namespace

TravCell fine_step_cell(const RingWindow& fine, const FineDerived* derived, CellIndex block,
                        std::int32_t block_cells, const TravConfig& config,
                        std::span<FineTop> scratch) noexcept {
  TravCell out;
  const std::int32_t bc = block_cells;
  const CellIndex f0{block.x * bc, block.y * bc};
  Own own;
  own.tops = scratch;
  pool_own(fine, derived, f0, bc, own);
  out.returns = own.returns > UINT32_MAX ? UINT32_MAX : static_cast<std::uint32_t>(own.returns);
  if (own.valid == 0 || out.returns < config.min_returns) {
    return out;
  }
  out.mean_z_m = static_cast<float>(own.swm / own.sw);
  const BestRise best = best_rise(fine, derived, own, f0, bc, config.fine_margin_cells,
                                  config.dz_max_m, config.min_sigma2_m2);
  out.neighbours = static_cast<std::uint8_t>(best.patch > 255 ? 255 : best.patch);
  if (best.patch < config.min_patch_cells) {
    return out;
  }
  const StepTail p = rise_probability(best.e, best.v, config.dz_max_m);
  out.p_obstacle = static_cast<float>(p.p_obstacle);
  out.p_flat = static_cast<float>(p.p_flat);
  out.dz_m = static_cast<float>(best.e);
  out.sigma2_m2 = static_cast<float>(best.v);
  out.obstacle_height_m = static_cast<float>(best.largest);
  out.state = TravState::kKnown;
  return out;
}

}  // namespace terrastat
