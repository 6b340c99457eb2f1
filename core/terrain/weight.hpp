#pragma once
// Per-return weight from range and attitude uncertainty (paper §3.1.1, eq. 1 and 5;
// docs/paper-departures.md eq. 5). The paper prints w = 1/δs but its own Kalman argument
// (§3.2.1) needs the inverse variance, so that is the default; the printed form and plain averaging
// stay selectable as baselines (docs/paper-departures.md).
#include <cmath>
#include <cstdint>

namespace terrastat {

enum class WeightMode : std::uint8_t {
  kInverseVariance,  // w = 1 / (r²(dθ² + dφ²) + σ_range² + σ_pos²)
  kPaperEq5,  // w = 1 / sqrt(r²(dθ² + dφ²) + σ_range² + σ_pos²)  (eq. 5, 1/δs, floored)
  kUniform,   // w = 1 ("simple averaging", §4.2.1)
};

struct WeightParams {
  WeightMode mode = WeightMode::kInverseVariance;
  // Defaults equal config/terrastat.toml (test/config compares every key): one set of
  // defaults, so a run without --config builds the same maps as one with the shipped file.
  double mount_sigma_rad = 0.0017;   // lidar mounting calibration, per axis (1σ, 0.1 deg)
  double timing_sigma_rad = 0.0005;  // attitude change over the lidar-to-INS time misalignment
  double range_sigma_m = 0.02;       // sensor range noise (1σ)
  double position_sigma_m = 0.02;    // INS vertical position noise (1σ)
};

// Terms that are constant over a batch of returns taken with one pose, so the per-return
// work is one multiply-add and one division.
struct WeightTerms {
  WeightMode mode = WeightMode::kInverseVariance;
  double angular_var = 0.0;  // dθ² + dφ², rad²
  double floor_var = 0.0;    // σ_range² + σ_pos², m²
  // The split of a return's elevation error that the per-pose statistics need
  // (core/terrain/pass_stats.hpp): the part every return of one pose shares, attitude × range
  // lever arm and vertical position, and the part each return has alone, range noise.
  // A return at azimuth α sees r(−cos α·δpitch + sin α·δroll): its variance is at most
  // r²·max(dθ², dφ²) (plus the per-axis mount and timing terms), half of eq. 1's sum when
  // the two axes are alike. shared_ratio = that bound / angular_var, so the shared variance
  // of a return of weight w is shared_ratio·(1/w − floor_var) + position_var.
  double shared_ratio = 1.0;
  double position_var = 0.0;  // σ_pos², m²
  double range_var = 0.0;     // σ_range², m²
};

// dθ, dφ: the INS's reported pitch and roll standard deviations (radians).
inline WeightTerms weight_terms(const WeightParams& p, double sigma_pitch_rad,
                                double sigma_roll_rad) noexcept {
  const double extra =
      p.mount_sigma_rad * p.mount_sigma_rad + p.timing_sigma_rad * p.timing_sigma_rad;
  const double pitch2 = sigma_pitch_rad * sigma_pitch_rad;
  const double roll2 = sigma_roll_rad * sigma_roll_rad;
  const double angular = pitch2 + roll2 + 2.0 * extra;
  const double one_axis = (pitch2 > roll2 ? pitch2 : roll2) + extra;
  const double range2 = p.range_sigma_m * p.range_sigma_m;
  const double pos2 = p.position_sigma_m * p.position_sigma_m;
  return WeightTerms{p.mode, angular, range2 + pos2, angular > 0.0 ? one_axis / angular : 1.0,
                     pos2,   range2};
}

// The elevation variance of a return at squared range r2 (m²): what the weight inverts.
inline double return_variance(const WeightTerms& t, double r2) noexcept {
  return r2 * t.angular_var + t.floor_var;
}

inline double point_weight(const WeightTerms& t, double r2) noexcept {
  switch (t.mode) {
    case WeightMode::kInverseVariance:
      return 1.0 / return_variance(t, r2);
    case WeightMode::kPaperEq5:
      return 1.0 / std::sqrt(return_variance(t, r2));
    case WeightMode::kUniform:
      break;
  }
  return 1.0;
}

// False when the parameters would give an infinite or undefined weight (every variance
// term zero, negative or non-finite). Checked at configuration time.
bool weight_params_valid(const WeightParams& p) noexcept;

}  // namespace terrastat
