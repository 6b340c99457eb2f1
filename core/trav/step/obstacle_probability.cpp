#include "core/trav/step/obstacle_probability.hpp"

#include <cmath>

namespace terrastat {
namespace {

constexpr double kInvSqrt2 = 0.70710678118654752440;

// Upper tail of the standard normal, Q(x) = 1 − Φ(x).
double upper_tail(double x) noexcept { return 0.5 * std::erfc(x * kInvSqrt2); }

StepProbability degenerate(double dz, double dz_max) noexcept {
  if (dz < dz_max) {
    return StepProbability{0.0, 1.0};
  }
  if (dz > dz_max) {
    return StepProbability{1.0, 0.0};
  }
  return StepProbability{0.5, 0.5};
}

}  // namespace

StepProbability step_probability(double dz, double sigma2, double dz_max) noexcept {
  dz = std::fabs(dz);
  if (!std::isfinite(dz) || !std::isfinite(sigma2) || !(sigma2 >= 0.0) || !(dz_max > 0.0) ||
      !std::isfinite(dz_max)) {
    return StepProbability{1.0, 0.0};
  }
  const double sigma = std::sqrt(sigma2);
  const double u = (dz_max - dz) / sigma;  // distance of the near edge, in σ
  const double v = (dz_max + dz) / sigma;  // distance of the far edge, in σ (v >= |u|)
  if (!std::isfinite(u) || !std::isfinite(v)) {
    return degenerate(dz, dz_max);  // σ == 0 or so small that the z-scores overflow
  }
  StepProbability p;
  if (u >= 0.0) {
    // Threshold outside the mean: P(O) is the sum of two tails, exact when small.
    p.p_obstacle = upper_tail(u) + upper_tail(v);
    p.p_flat = p.p_obstacle <= 0.5 ? 1.0 - p.p_obstacle
                                   : 0.5 * (std::erf(u * kInvSqrt2) + std::erf(v * kInvSqrt2));
  } else {
    // Mean beyond the threshold: P(T) is the difference of two tails, both small.
    p.p_flat = upper_tail(-u) - upper_tail(v);
    p.p_flat = p.p_flat > 0.0 ? p.p_flat : 0.0;
    p.p_obstacle = 1.0 - p.p_flat;
  }
  return p;
}

}  // namespace terrastat
