#include "core/trav/step/step_hazard.hpp"

#include "core/trav/step/step_batch.hpp"

namespace terrastat {

void step_prepare(const CoarseCell& centre, const std::array<const CoarseCell*, 4>& nbrs,
                  NeighbourRule rule, double* dz, double* sigma2, StepPrep& out) noexcept {
  if (!centre.valid) {
    prepared(out, centre, 0, 0.0, 0);
    return;
  }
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
  if (rule != NeighbourRule::kMaxProbability) {
    dz[0] = best_dz;
    sigma2[0] = best_s2;
  }
  const auto lanes = static_cast<std::uint8_t>(rule == NeighbourRule::kMaxProbability ? count : 1);
  prepared(out, centre, count, 2.0 * (centre.mean - lowest), lanes);
}

TravCell step_hazard(const CoarseCell& centre, const std::array<const CoarseCell*, 4>& nbrs,
                     const TravConfig& config) noexcept {
  StepBatch b;
  StepPrep prep;
  step_prepare(centre, nbrs, config.rule, b.dz.data(), b.sigma2.data(), prep);
  if (prep.lanes == 0) {
    return prep.cell;
  }
  step_probability_batch(b, config.dz_max_m);
  TravCell out;
  step_finish(prep, b.dz.data(), b.sigma2.data(), b.p_obstacle.data(), b.p_flat.data(), out);
  return out;
}

}  // namespace terrastat
