#include "core/terrain/weight.hpp"

namespace terrastat {

bool weight_params_valid(const WeightParams& p) noexcept {
  const double terms[] = {p.mount_sigma_rad, p.timing_sigma_rad, p.range_sigma_m,
                          p.position_sigma_m};
  for (const double v : terms) {
    if (!std::isfinite(v) || v < 0.0) {
      return false;
    }
  }
  // The floor keeps w finite when the INS reports zero attitude error; uniform needs none.
  return p.mode == WeightMode::kUniform || p.range_sigma_m > 0.0 || p.position_sigma_m > 0.0;
}

}  // namespace terrastat
