#pragma once
// Probability that a normally distributed step exceeds the threshold in either direction
// (paper eq. 16–18; docs/traversability.md): with X ~ N(Δz, σ²),
//   P(T) = P(|X| <= Δz_max) = Φ((Δz + Δz_max)/σ) − Φ((Δz − Δz_max)/σ),  P(O) = 1 − P(T).
// Both are returned, each computed from erf/erfc terms that do not cancel, so P(O) is
// accurate where it is tiny (flat, well-measured ground) and P(T) where P(O) is near one.

namespace terrastat {

struct StepProbability {
  double p_obstacle = 1.0;  // P(O)
  double p_flat = 0.0;      // P(T)
};

// dz: step (any sign; |dz| is used), sigma2: its variance (m²), dz_max > 0. Never NaN or
// Inf: sigma2 == 0 gives the limit (0, 1/2 or 1); non-finite input gives P(O) = 1.
StepProbability step_probability(double dz, double sigma2, double dz_max) noexcept;

}  // namespace terrastat
