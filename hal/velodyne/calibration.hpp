#pragma once
// Per-laser geometric calibration in SI units (radians, metres), loaded once at
// initialisation from a VeloView/db.xml or a ros-style YAML file, or taken from the
// built-in per-model defaults. validate() is what makes the decoder NaN-free: every value
// it lets through keeps every computed coordinate finite.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "hal/velodyne/model.hpp"

namespace terrastat::hal::velodyne {

inline constexpr std::size_t kMaxLasers = 64;

struct LaserCalibration {
  double rot_rad = 0.0;   // azimuth offset, subtracted from the measured azimuth
  double vert_rad = 0.0;  // elevation of the beam
  double dist_m = 0.0;    // additive distance correction (far)
  double dist_x_m = 0.0;  // two-point correction terms (HDL-64E)
  double dist_y_m = 0.0;
  double vert_offset_m = 0.0;   // beam origin offset along the sensor axis
  double horiz_offset_m = 0.0;  // beam origin offset perpendicular to the beam, horizontal
  double focal_distance_m = 0.0;
  double focal_slope = 0.0;
  std::uint8_t min_intensity = 0;
  std::uint8_t max_intensity = 255;
  bool two_point = false;
};

struct Calibration {
  std::size_t num_lasers = 0;
  double distance_resolution_m = 0.002;
  std::array<LaserCalibration, kMaxLasers> lasers{};
  std::array<std::uint8_t, kMaxLasers> ring{};  // rank of vert_rad, 0 = lowest

  // Recomputes ring[] from the elevations (ties broken by laser index).
  void compute_rings() noexcept;
  // Empty when usable; otherwise what is wrong (non-finite, out of physical bounds).
  [[nodiscard]] std::string validate() const;
};

// Built-in tables of protocols.md (VLP-16, Hi-Res, HDL-32E, VLP-32C). HDL-64E units differ
// too much for a generic table to be useful: nullopt, a calibration file is required.
std::optional<Calibration> default_calibration(Model model);

// Parsers for the two file formats; on failure nullopt and *error says why. The XML loader
// takes the lasers marked enabled (VeloView's rule); the YAML one num_lasers or the count
// of entries.
std::optional<Calibration> parse_calibration_xml(std::string_view text, std::string* error);
std::optional<Calibration> parse_calibration_yaml(std::string_view text, std::string* error);
// Picks the parser from the extension (.xml, .yaml/.yml) and validates the result.
std::optional<Calibration> load_calibration_file(const std::string& path, std::string* error);

// The calibration as the YAML parse_calibration_yaml reads (SI units, 17 significant digits:
// it reads back bit for bit), e.g. for a simulated unit's table given to terrastatd as
// [lidar] calibration. Init-time; allocates.
std::string calibration_yaml_text(const Calibration& calibration);

}  // namespace terrastat::hal::velodyne
