#include "hal/velodyne/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <numeric>
#include <span>
#include <sstream>

namespace terrastat::hal::velodyne {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

constexpr std::array<double, 16> kVlp16Vert{-15, 1, -13, 3,  -11, 5,  -9, 7,
                                            -7,  9, -5,  11, -3,  13, -1, 15};
constexpr std::array<double, 16> kVlp16HiResVert{-10, 0.667, -8.667, 2, -7.333, 3.333,
                                                 -6,  4.667, -4.667, 6, -3.333, 7.333,
                                                 -2,  8.667, -0.667, 10};
constexpr std::array<double, 32> kHdl32eVert{
    -30.67, -9.33,  -29.33, -8.00,  -28.00, -6.67,  -26.67, -5.33,  -25.33, -4.00,  -24.00,
    -2.67,  -22.67, -1.33,  -21.33, 0.00,   -20.00, 1.33,   -18.67, 2.67,   -17.33, 4.00,
    -16.00, 5.33,   -14.67, 6.67,   -13.33, 8.00,   -12.00, 9.33,   -10.67, 10.67};
constexpr std::array<double, 32> kVlp32cVert{
    -25,    -1,     -1.667, -15.639, -11.31, 0,      -0.667, -8.843, -7.254, 0.333,  -0.333,
    -6.148, -5.333, 1.333,  0.667,   -4,     -4.667, 1.667,  1,      -3.667, -3.333, 3.333,
    2.333,  -2.667, -3,     7,       4.667,  -2.333, -2,     15,     10.333, -1.333};
constexpr std::array<double, 32> kVlp32cRot{
    -1.4, 4.2, -1.4, 1.4, -1.4, 1.4, -4.2, 1.4, -1.4, 4.2, -1.4, 1.4, -4.2, 1.4, -4.2, 1.4,
    -1.4, 4.2, -1.4, 4.2, -4.2, 1.4, -1.4, 1.4, -1.4, 1.4, -1.4, 4.2, -4.2, 1.4, -1.4, 1.4};

Calibration from_tables(Model model, std::span<const double> vert_deg,
                        std::span<const double> rot_deg) {
  Calibration c;
  c.num_lasers = vert_deg.size();
  c.distance_resolution_m = model_info(model).distance_resolution_m;
  for (std::size_t i = 0; i < vert_deg.size(); ++i) {
    c.lasers[i].vert_rad = vert_deg[i] * kDegToRad;
    c.lasers[i].rot_rad = rot_deg.empty() ? 0.0 : rot_deg[i] * kDegToRad;
  }
  c.compute_rings();
  return c;
}

bool finite_and_within(double v, double bound) { return std::isfinite(v) && std::abs(v) <= bound; }

std::string check_laser(const LaserCalibration& l, std::size_t i) {
  const bool ok = finite_and_within(l.rot_rad, 0.5) && finite_and_within(l.vert_rad, 1.4) &&
                  finite_and_within(l.dist_m, 5.0) && finite_and_within(l.dist_x_m, 5.0) &&
                  finite_and_within(l.dist_y_m, 5.0) && finite_and_within(l.vert_offset_m, 1.0) &&
                  finite_and_within(l.horiz_offset_m, 1.0) &&
                  finite_and_within(l.focal_distance_m, 1000.0) &&
                  finite_and_within(l.focal_slope, 100.0);
  return ok ? std::string{} : "laser " + std::to_string(i) + ": value non-finite or out of bounds";
}

}  // namespace

void Calibration::compute_rings() noexcept {
  num_lasers = std::min(num_lasers, kMaxLasers);  // never index past the tables
  std::array<std::uint8_t, kMaxLasers> order{};
  std::iota(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(num_lasers), 0);
  std::stable_sort(
      order.begin(), order.begin() + static_cast<std::ptrdiff_t>(num_lasers),
      [this](std::uint8_t a, std::uint8_t b) { return lasers[a].vert_rad < lasers[b].vert_rad; });
  for (std::size_t rank = 0; rank < num_lasers; ++rank) {
    ring[order[rank]] = static_cast<std::uint8_t>(rank);
  }
}

std::string Calibration::validate() const {
  if (num_lasers != 16 && num_lasers != 32 && num_lasers != 64) {
    return "laser count must be 16, 32 or 64, got " + std::to_string(num_lasers);
  }
  if (!(distance_resolution_m > 0.0005 && distance_resolution_m < 0.01)) {
    return "distance resolution out of range (0.5..10 mm)";
  }
  for (std::size_t i = 0; i < num_lasers; ++i) {
    if (std::string e = check_laser(lasers[i], i); !e.empty()) {
      return e;
    }
  }
  return {};
}

std::optional<Calibration> default_calibration(Model model) {
  switch (model) {
    case Model::kVlp16:
      return from_tables(model, kVlp16Vert, {});
    case Model::kVlp16HiRes:
      return from_tables(model, kVlp16HiResVert, {});
    case Model::kHdl32e:
      return from_tables(model, kHdl32eVert, {});
    case Model::kVlp32c:
      return from_tables(model, kVlp32cVert, kVlp32cRot);
    default:
      return std::nullopt;
  }
}

std::optional<Calibration> load_calibration_file(const std::string& path, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = "cannot open " + path;
    return std::nullopt;
  }
  std::ostringstream text;
  text << in.rdbuf();
  const bool xml = path.size() >= 4 && path.compare(path.size() - 4, 4, ".xml") == 0;
  std::optional<Calibration> c =
      xml ? parse_calibration_xml(text.str(), error) : parse_calibration_yaml(text.str(), error);
  if (c) {
    if (std::string e = c->validate(); !e.empty()) {
      *error = path + ": " + e;
      return std::nullopt;
    }
  }
  return c;
}

}  // namespace terrastat::hal::velodyne
