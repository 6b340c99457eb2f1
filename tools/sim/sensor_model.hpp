#pragma once
// Range sensors for the world simulator (world.hpp), with their real beam geometry, timing,
// range noise and dropouts; occlusion comes from casting each ray against the world.
//   VLP-16:  16 beams −15°..+15° every 2°, 0.2° azimuth steps at 10 Hz, 100 m.
//   HDL-32E: 32 beams −30.67°..+10.67° every 1.33°, 0.16° at 10 Hz, 100 m.
//   HDL-64E: 64 beams, upper block +2°..−8.33° every 1/3°, lower −8.83°..−24.33° every
//            0.5°, 0.17° at 10 Hz, 120 m; KITTI-like mount at 1.73 m.
//   SICK pair: two fixed single-line 180° fans 0.5° apart at 75 Hz, 1.7 m up, pitched down
//            by the given angles (paper §4.2: 12° and 20°, or 3.8° and 20°), 80 m.
// The simulator caps every range at `max_range_m` (the evaluation reaches 30 m; casting to
// 120 m would only cost time).
#include <cstdint>
#include <string>
#include <vector>

namespace terrastat::sim {

struct SensorModel {
  enum class Kind : std::uint8_t { kSpinning, kLine };
  std::string name;
  Kind kind = Kind::kSpinning;
  // kSpinning: beam elevations; kLine: one entry per scanner, its pitch below the horizon
  // as a negative elevation.
  std::vector<double> elevations_rad;
  double azimuth_step_rad = 0.0;
  double fan_rad = 0.0;   // kLine: field of view, centred ahead
  double rate_hz = 10.0;  // revolutions (kSpinning) or scans (kLine) per second
  double max_range_m = 40.0;
  double min_range_m = 0.5;
  double range_sigma_m = 0.02;
  double dropout = 0.0;  // probability that a return is lost
  double mount_height_m = 1.8;
  int sectors_per_revolution = 10;  // kSpinning: a batch (one reported pose) per sector

  static SensorModel vlp16();
  static SensorModel hdl32e();
  static SensorModel hdl64e();
  static SensorModel sick_pair(double pitch_a_deg, double pitch_b_deg);
  // By name: "vlp16", "hdl32e", "hdl64e", "sick_12_20", "sick_3.8_20". False if unknown.
  static bool by_name(const std::string& name, SensorModel& out);
};

// The INS's attitude error per batch, and what it reports (the reported σ weights the
// returns; it may differ from the true error's spread).
struct InsErrorModel {
  enum class Kind : std::uint8_t { kNone, kUniform, kNormal };
  Kind kind = Kind::kNone;
  // kUniform: roll and pitch errors each uniform in [0, a] (the paper's printed set-up);
  // kNormal: normal with σ = a.
  double a_rad = 0.0;
  double bias_walk_rad_per_sqrt_s = 0.0;  // random-walk bias added to roll and pitch
  double position_sigma_m = 0.0;          // vertical position error (1σ)
  // What the INS reports as its roll/pitch σ; negative: the error model's own standard
  // deviation (a/√12 for uniform, σ for normal, 0.01° floor for none).
  double reported_sigma_rad = -1.0;
  [[nodiscard]] double true_sigma_rad() const noexcept;
  [[nodiscard]] double reported() const noexcept {
    return reported_sigma_rad >= 0.0 ? reported_sigma_rad : true_sigma_rad();
  }
};

}  // namespace terrastat::sim
