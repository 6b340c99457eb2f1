#include "core/trav/step_hazard.hpp"

#include <cmath>

#include "core/trav/obstacle_probability.hpp"

namespace terrastat {

namespace {

struct Choice {
  double dz = -1.0;
  double sigma2 = 0.0;
  StepProbability p;
};

Choice choose_max_step(const CoarseCell& c, const std::array<const CoarseCell*, 4>& nbrs,
                       const TravConfig& config) noexcept {
  Choice best;
  for (const CoarseCell* n : nbrs) {
    if (n == nullptr) {
      continue;
    }
    const double dz = std::fabs(c.mean - n->mean);
    if (dz > best.dz) {  // strict: the first of equal steps wins, in a fixed order
      best.dz = dz;
      best.sigma2 = c.sigma2 + n->sigma2;
    }
  }
  best.p = step_probability(best.dz, best.sigma2, config.dz_max_m);
  return best;
}

Choice choose_max_probability(const CoarseCell& c, const std::array<const CoarseCell*, 4>& nbrs,
                              const TravConfig& config) noexcept {
  Choice best;
  for (const CoarseCell* n : nbrs) {
    if (n == nullptr) {
      continue;
    }
    const double dz = std::fabs(c.mean - n->mean);
    const double s2 = c.sigma2 + n->sigma2;
    const StepProbability p = step_probability(dz, s2, config.dz_max_m);
    if (best.dz < 0.0 || p.p_flat < best.p.p_flat) {
      best = Choice{dz, s2, p};
    }
  }
  return best;
}

}  // namespace

TravCell step_hazard(const CoarseCell& centre, const std::array<const CoarseCell*, 4>& nbrs,
                     const TravConfig& config) noexcept {
  TravCell out;
  out.returns = centre.returns;
  if (!centre.valid) {
    return out;
  }
  out.mean_z_m = static_cast<float>(centre.mean);
  std::uint8_t count = 0;
  double lowest = centre.mean;
  for (const CoarseCell* n : nbrs) {
    if (n != nullptr) {
      ++count;
      lowest = n->mean < lowest ? n->mean : lowest;
    }
  }
  out.neighbours = count;
  if (count == 0) {
    return out;
  }
  const Choice ch = config.rule == NeighbourRule::kMaxProbability
                        ? choose_max_probability(centre, nbrs, config)
                        : choose_max_step(centre, nbrs, config);
  out.state = TravState::kKnown;
  out.dz_m = static_cast<float>(ch.dz);
  out.sigma2_m2 = static_cast<float>(ch.sigma2);
  out.p_obstacle = static_cast<float>(ch.p.p_obstacle);
  out.p_flat = static_cast<float>(ch.p.p_flat);
  out.obstacle_height_m = static_cast<float>(2.0 * (centre.mean - lowest));
  return out;
}

}  // namespace terrastat
