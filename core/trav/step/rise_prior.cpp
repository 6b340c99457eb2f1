#include "core/trav/step/rise_prior.hpp"

#include <cmath>

#include "core/trav/step/normal_tail.hpp"

namespace terrastat {
namespace {

// Φ(x) = P(Z ≤ x) and 1 − Φ(x), each from the tail on its own side.
struct Cdf {
  double below = 0.5;  // Φ(x)
  double above = 0.5;  // 1 − Φ(x)
};

Cdf cdf(double x) noexcept {
  const double q = normal_upper_tail(std::fabs(x));
  return x >= 0.0 ? Cdf{1.0 - q, q} : Cdf{q, 1.0 - q};
}

// Φ(hi) − Φ(lo) for lo <= hi, without cancelling where both are in one tail.
double mass_between(double lo, double hi) noexcept {
  if (lo >= 0.0) {
    return normal_upper_tail(lo) - normal_upper_tail(hi);
  }
  if (hi <= 0.0) {
    return normal_upper_tail(-hi) - normal_upper_tail(-lo);
  }
  return 1.0 - normal_upper_tail(-lo) - normal_upper_tail(hi);
}

constexpr double kInvSqrt2Pi = 0.39894228040143267794;

}  // namespace

StepTail rise_posterior(double e, double v, double dz_max, const RisePrior& prior) noexcept {
  StepTail out;
  if (!std::isfinite(e) || !std::isfinite(v) || !std::isfinite(dz_max)) {
    return out;  // conservative: P(O) = 1
  }
  if (!(v > 0.0)) {
    return rise_probability(e, v, dz_max);
  }
  const double sigma = std::sqrt(v);
  const double a = (e - dz_max) / sigma;
  const double b = e / sigma;
  const double c = (1.0 - prior.flat_weight) / prior.span_m;
  const double vf = v + prior.flat_sigma_m * prior.flat_sigma_m;
  const double flat =
      prior.flat_weight * kInvSqrt2Pi / std::sqrt(vf) * normal_detail::exp_neg(-0.5 * (e * e) / vf);
  const Cdf ca = cdf(a);
  const double obstacle = c * ca.below;
  const double traversable = flat + c * mass_between(a, b);
  const double total = obstacle + traversable;
  if (!(total > 0.0)) {
    // Every term underflowed: e lies far below 0 (the pair falls), which is flat ground.
    out.p_obstacle = 0.0;
    out.p_flat = 1.0;
    return out;
  }
  out.p_obstacle = obstacle / total;
  out.p_flat = traversable / total;
  return out;
}

}  // namespace terrastat
