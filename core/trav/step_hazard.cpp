#include "core/trav/step_hazard.hpp"

#include "core/trav/step_batch.hpp"

namespace terrastat {

StepPrep step_prepare(const CoarseCell& centre, const std::array<const CoarseCell*, 4>& nbrs,
                      NeighbourRule rule, double* dz, double* sigma2) noexcept {
  StepPrep out;
  out.cell.returns = centre.returns;
  if (!centre.valid) {
    return out;
  }
  out.cell.mean_z_m = static_cast<float>(centre.mean);
  std::uint8_t count = 0;
  double lowest = centre.mean;
  double best_dz = -1.0;
  double best_s2 = 0.0;
  for (const CoarseCell* n : nbrs) {
    if (n == nullptr || !n->valid) {
      continue;
    }
    const double d = std::fabs(centre.mean - n->mean);
    const double s2 = centre.sigma2 + n->sigma2;
    lowest = n->mean < lowest ? n->mean : lowest;
    if (rule == NeighbourRule::kMaxProbability) {
      dz[count] = d;
      sigma2[count] = s2;
    } else if (d > best_dz) {  // strict: the first of equal steps wins, in a fixed order
      best_dz = d;
      best_s2 = s2;
    }
    ++count;
  }
  out.cell.neighbours = count;
  if (count == 0) {
    return out;
  }
  out.cell.state = TravState::kKnown;
  out.cell.obstacle_height_m = static_cast<float>(2.0 * (centre.mean - lowest));
  if (rule == NeighbourRule::kMaxProbability) {
    out.lanes = count;
  } else {
    dz[0] = best_dz;
    sigma2[0] = best_s2;
    out.lanes = 1;
  }
  return out;
}

TravCell step_finish(const StepPrep& prep, const double* dz, const double* sigma2,
                     const double* p_obstacle, const double* p_flat) noexcept {
  std::uint8_t best = 0;
  for (std::uint8_t k = 1; k < prep.lanes; ++k) {
    best = p_flat[k] < p_flat[best] ? k : best;
  }
  TravCell out = prep.cell;
  out.dz_m = static_cast<float>(dz[best]);
  out.sigma2_m2 = static_cast<float>(sigma2[best]);
  out.p_obstacle = static_cast<float>(p_obstacle[best]);
  out.p_flat = static_cast<float>(p_flat[best]);
  return out;
}

TravCell step_hazard(const CoarseCell& centre, const std::array<const CoarseCell*, 4>& nbrs,
                     const TravConfig& config) noexcept {
  StepBatch b;
  const StepPrep prep = step_prepare(centre, nbrs, config.rule, b.dz.data(), b.sigma2.data());
  if (prep.lanes == 0) {
    return prep.cell;
  }
  step_probability_batch(b, config.dz_max_m);
  return step_finish(prep, b.dz.data(), b.sigma2.data(), b.p_obstacle.data(), b.p_flat.data());
}

}  // namespace terrastat
