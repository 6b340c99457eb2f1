#pragma once
// Parameters of the probabilistic step-hazard analysis (paper §3.4; docs/traversability.md).
#include <cstdint>

namespace terrastat {

// Which neighbour decides a cell's step hazard.
enum class NeighbourRule : std::uint8_t {
  kMaxStep,         // the paper's eq. 13: the neighbour with the largest |z̄_c − z̄_i|
  kMaxProbability,  // stricter: P(O) for every neighbour, the largest wins
};

struct TravConfig {
  double dz_max_m = 0.35;         // step height threshold Δz_max (§4.2.2: 350 mm)
  std::uint32_t min_returns = 1;  // a coarse cell with fewer returns holds no data
  NeighbourRule rule = NeighbourRule::kMaxStep;
  double confidence = 0.95;  // trinary map: obstacle where P(O) >= confidence
  double p_max = 0.8;        // hybrid map: cost P(O) below p_max, lethal at or above
  // σ² floor of a cell: max(weighted spread, 1/S_w if floor_from_sw, min_sigma2_m2). 1/S_w
  // is the variance of the cell's mean when the terrain weights are inverse variances; with
  // uniform or eq. 5 weights it is not a variance, so turn it off and set min_sigma2_m2.
  bool floor_from_sw = true;
  double min_sigma2_m2 = 1e-6;
};

// nullptr when usable, else what is wrong.
const char* check_config(const TravConfig& c) noexcept;

}  // namespace terrastat
