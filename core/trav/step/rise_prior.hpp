#pragma once
// The rise posterior under a two-part prior (docs/traversability.md, "Prior on the rise";
// a departure listed in docs/paper-departures.md, detector section).
//
// rise_probability (fine_step.hpp) gives P(true rise ≥ Δz_max | e) for a measured rise
// e ~ N(s, v) under a flat prior on the true rise s. On flat ground s is 0, and where the
// data are too poor to tell (a far cell whose neighbour was seen by another pose: v of
// 0.03–0.07 m²) the flat-prior posterior puts P(O) at 0.1–0.9 on cells that are almost never
// obstacles. Here the prior says what terrain is: with probability `flat_weight` the rise is
// flat ground, s ~ N(0, τ²) (τ = `flat_sigma_m`, the relief of ground that is flat at the
// map's scale); otherwise it is spread evenly over the rises s ≥ 0 with density
// (1 − flat_weight)/`span_m` per metre (the height band an obstacle may have; above it the
// density stays the same, an improper tail that the likelihood makes proper). Then, with
// σ = √v, a = (e − Δz_max)/σ, b = e/σ and c = (1 − flat_weight)/span_m:
//   F = N(e; 0, v + τ²)                     flat ground
//   A = ∫_{Δz_max}^∞ N(e; s, v) ds = Φ(a)   a rise at least Δz_max (an obstacle)
//   B = ∫_0^{Δz_max} N(e; s, v) ds = Φ(b) − Φ(a)   a rise below Δz_max (traversable)
//   P(O) = c·A / (flat_weight·F + c·(A + B)),  P(T) = (flat_weight·F + c·B) / (same).
// Where the data are precise (v ≪ τ², Δz_max²) the flat part only matters for e near 0 and
// P(O) is the flat-prior value; where they are not, a rise the noise explains stays flat.
// Each Φ comes from the project's normal tail on its own side (no libm erf/erfc, no exp or
// log from libm: F uses the tail's own exp), so both probabilities stay resolved near 0 and
// near 1. flat_weight = 0 is the flat prior on s ≥ 0. Pure, no allocation, no exception.
#include "core/trav/step/fine_step.hpp"

namespace terrastat {

struct RisePrior {
  double flat_weight = 0.0;    // prior probability that a rise is flat ground, [0, 1)
  double flat_sigma_m = 0.05;  // τ: that ground's relief, m (> 0)
  double span_m = 3.0;         // the rises ≥ 0 spread evenly over this height, m (> 0)
};

// P(O), P(T) of a measured rise e (m) with variance v (m²) against dz_max (m). v <= 0 gives
// the limit of rise_probability; non-finite input gives P(O) = 1; a rise so far below 0
// that every term underflows is flat (P(T) = 1).
StepTail rise_posterior(double e, double v, double dz_max, const RisePrior& prior) noexcept;

// What fine_step_cell reports for its deciding rise: rise_posterior with the configured
// prior, or rise_probability (the flat prior) when rise_prior_flat_weight is 0.
inline StepTail rise_decision(double e, double v, const TravConfig& c) noexcept {
  if (c.rise_prior_flat_weight > 0.0) {
    return rise_posterior(
        e, v, c.dz_max_m,
        RisePrior{c.rise_prior_flat_weight, c.rise_prior_flat_sigma_m, c.rise_prior_span_m});
  }
  return rise_probability(e, v, c.dz_max_m);
}

}  // namespace terrastat
