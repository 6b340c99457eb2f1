#pragma once
// P(O) and P(T) (paper eq. 16–18) for a fixed-size batch of steps, with the fast normal
// tail (normal_tail.hpp) instead of two glibc erfc per cell. Every call computes all
// kStepBatch lanes with the same instructions, so a cell's result does not depend on which
// update (full or incremental) put it in which lane: the two agree bit for bit.
//
// Accuracy (docs/traversability.md): with ε = kNormalTailRelError (1e-10) and X ~ N(Δz, σ²),
// u = (Δz_max − |Δz|)/σ, v = (Δz_max + |Δz|)/σ:
//   u >= 0: P(O) = Q(u) + Q(v), P(T) = C(u) + C(v): sums of same-sign terms, relative
//           error <= ε + 2⁻⁵² in both (both tails, P(O) down to 1e-299).
//   u < 0:  P(T) = Q(|u|) − Q(v) when |u| >= 1, else C(v) − C(|u|); absolute error
//           <= 2ε·P(T)-sized terms, i.e. relative error <= ε·(A + B)/(A − B) for the two
//           terms A > B (1 + tiny for walls; large only when σ >> Δz_max); P(O) = 1 − P(T).
// Outputs are then rounded to float (2⁻²⁴ = 6e-8 relative), which dominates.
#include <array>
#include <cstddef>

#include "core/trav/step/obstacle_probability.hpp"

namespace terrastat {

inline constexpr std::size_t kStepBatch = 64;

struct StepBatch {
  std::array<double, kStepBatch> dz{};      // step, any sign (|Δz| is used)
  std::array<double, kStepBatch> sigma2{};  // its variance, m²
  std::array<double, kStepBatch> p_obstacle{};
  std::array<double, kStepBatch> p_flat{};
  // The kernel's working arrays (z-scores |u| then v, their tails and centre masses, u),
  // kept with the batch so a call neither zeroes nor allocates them.
  std::array<double, 2 * kStepBatch> work_t{};
  std::array<double, 2 * kStepBatch> work_q{};
  std::array<double, 2 * kStepBatch> work_c{};
  std::array<double, kStepBatch> work_u{};
};

// Fills p_obstacle and p_flat of every lane. Same edge rules as step_probability: never NaN
// or Inf; σ² == 0 gives the limit (0, ½ or 1); non-finite or negative input gives P(O) = 1.
void step_probability_batch(StepBatch& b, double dz_max) noexcept;

// One step through the batch kernel (lane 0): for tests and tools, not for loops.
StepProbability step_probability_fast(double dz, double sigma2, double dz_max) noexcept;

}  // namespace terrastat
