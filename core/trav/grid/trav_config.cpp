#include "core/trav/grid/trav_config.hpp"

#include <cmath>

namespace terrastat {

const char* check_config(const TravConfig& c) noexcept {
  if (!(c.dz_max_m > 0.0) || !std::isfinite(c.dz_max_m)) {
    return "traversability: dz_max_m must be a positive number of metres";
  }
  if (!(c.confidence > 0.0 && c.confidence < 1.0)) {
    return "traversability: confidence must be strictly between 0 and 1";
  }
  if (!(c.p_max > 0.0 && c.p_max <= 1.0)) {
    return "traversability: p_max must be in (0, 1]";
  }
  if (!(c.min_sigma2_m2 > 0.0) || !std::isfinite(c.min_sigma2_m2)) {
    return "traversability: min_sigma2_m2 must be a positive, finite variance";
  }
  if (c.rule != NeighbourRule::kMaxStep && c.rule != NeighbourRule::kMaxProbability) {
    return "traversability: unknown neighbour rule";
  }
  if (c.method != TravMethod::kFineStep && c.method != TravMethod::kPaper) {
    return "traversability: unknown method";
  }
  if (c.fine_margin_cells < 0 || c.fine_margin_cells > 8) {
    return "traversability: fine_margin_cells must be 0 to 8 fine cells";
  }
  if (!(c.noise_spread_factor >= 0.0 && c.noise_spread_factor <= 10.0)) {
    return "traversability: noise_spread_factor must be in [0, 10]";
  }
  if (!(c.relief_sigmas >= 0.0 && c.relief_sigmas <= 4.0)) {
    return "traversability: relief_sigmas must be in [0, 4]";
  }
  if (!(c.rise_prior_flat_weight >= 0.0 && c.rise_prior_flat_weight < 1.0)) {
    return "traversability: rise_prior_flat_weight must be in [0, 1)";
  }
  if (!(c.rise_prior_flat_sigma_m > 0.0 && c.rise_prior_flat_sigma_m <= 1.0)) {
    return "traversability: rise_prior_flat_sigma_m must be in (0, 1] m";
  }
  if (!(c.rise_prior_span_m > 0.0 && c.rise_prior_span_m <= 100.0)) {
    return "traversability: rise_prior_span_m must be in (0, 100] m";
  }
  return nullptr;
}

}  // namespace terrastat
