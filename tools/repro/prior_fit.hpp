#pragma once
// The fit of the rise prior's weight (docs/traversability.md, "Prior on the rise";
// `terrastat reproduce --fit-prior`). Training runs: the scoreboard's scenarios with their
// seeds + kTrainingSeedOffset (same worlds and drives, other INS, range-noise and dropout
// draws), so the scoreboard's own seeds stay held out. For every scored cell (returns,
// within 30 m, known) the deciding rise e and its variance v are taken with the flat prior
// (the pair choice does not depend on the prior), and each candidate weight is scored by
// the mean log loss of its posterior against the ground truth (a proper scoring rule), with
// the ECE and the fraction unknown at 95 % beside it. Tools only: allocates freely.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/trav/grid/trav_config.hpp"

namespace terrastat::repro {

inline constexpr std::uint64_t kTrainingSeedOffset = 1000;

struct PriorFitRow {
  double weight = 0.0;
  double log_loss = 0.0;  // mean −ln P(truth), P clamped to ≥ 1e-6
  double ece = 0.0;       // 10 bins, as the scoreboard's
  double unknown95 = 0.0;
};

struct PriorFit {
  std::vector<PriorFitRow> rows;  // one per weight, in the order given
  std::size_t cells = 0;
  double best_weight = 0.0;  // the smallest log loss
  std::string error;         // a world that did not load
};

// τ and the span from `base` (rise_prior_flat_sigma_m, rise_prior_span_m); weight 0 is the
// flat prior.
PriorFit fit_rise_prior(const std::string& worlds_dir, const TravConfig& base,
                        std::span<const double> weights);

}  // namespace terrastat::repro
