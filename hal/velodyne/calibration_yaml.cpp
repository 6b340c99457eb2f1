// ros-drivers/velodyne_pointcloud style YAML calibration (radians, metres). Purpose-built:
// flow maps ({a: 1, b: 2}) and block maps are both flattened to `key: value` lines, and
// a line starting with '-' opens the next laser entry.
#include <cmath>
#include <cstdio>
#include <string>

#include "hal/velodyne/calibration.hpp"
#include "hal/velodyne/calibration_text.hpp"

namespace terrastat::hal::velodyne {
namespace {

using detail::parse_double;
using detail::trim;

struct Entry {
  LaserCalibration laser;
  int id = -1;
  bool two_point_key = false;
};

// Laser ids a real sensor may carry (VLS-128: 0..127); beyond this an id is corrupt.
constexpr double kMaxLaserId = 1024.0;

std::string unsupported_model(double lasers) {
  return "unsupported model: the file describes " + std::to_string(static_cast<int>(lasers)) +
         " or more lasers, terrastat decodes sensors of at most 64 (VLS-128 and VLP-32A/B are "
         "not supported)";
}

bool apply_key(Entry& e, std::string_view key, std::string_view value) {
  if (key == "two_pt_correction_available") {
    e.two_point_key = true;
    e.laser.two_point = trim(value) == "true";
    return true;
  }
  const auto v = parse_double(value);
  if (!v) {
    return false;
  }
  LaserCalibration& l = e.laser;
  // Range-checked before the cast (NaN and huge values too). Ids past the 64 lasers the
  // decoders handle are kept (kMaxLaserId) so that store() can say "unsupported model"
  // rather than call a valid VLS-128 file malformed.
  if (key == "laser_id") {
    e.id = *v >= 0.0 && *v < kMaxLaserId && *v == std::floor(*v) ? static_cast<int>(*v) : -1;
  } else if (key == "rot_correction") {
    l.rot_rad = *v;
  } else if (key == "vert_correction") {
    l.vert_rad = *v;
  } else if (key == "dist_correction") {
    l.dist_m = *v;
  } else if (key == "dist_correction_x") {
    l.dist_x_m = *v;
  } else if (key == "dist_correction_y") {
    l.dist_y_m = *v;
  } else if (key == "vert_offset_correction") {
    l.vert_offset_m = *v;
  } else if (key == "horiz_offset_correction") {
    l.horiz_offset_m = *v;
  } else if (key == "focal_distance") {
    l.focal_distance_m = *v;
  } else if (key == "focal_slope") {
    l.focal_slope = *v;
  } else if (key == "min_intensity" && *v >= 0 && *v <= 255) {
    l.min_intensity = static_cast<std::uint8_t>(*v);
  } else if (key == "max_intensity" && *v >= 0 && *v <= 255) {
    l.max_intensity = static_cast<std::uint8_t>(*v);
  }
  return true;
}

bool store(const Entry& e, Calibration& c, std::size_t& count, std::string* error) {
  if (e.id >= static_cast<int>(kMaxLasers)) {
    *error = unsupported_model(static_cast<double>(e.id) + 1.0);
    return false;
  }
  if (e.id < 0) {
    *error = "laser entry without a valid laser_id";
    return false;
  }
  c.lasers[static_cast<std::size_t>(e.id)] = e.laser;
  count = std::max(count, static_cast<std::size_t>(e.id) + 1);
  return true;
}

std::string flatten(std::string_view text) {
  std::string flat(text);
  for (char& ch : flat) {
    if (ch == '{' || ch == '}' || ch == ',') {
      ch = '\n';
    }
  }
  return flat;
}

}  // namespace

std::optional<Calibration> parse_calibration_yaml(std::string_view text, std::string* error) {
  Calibration c;
  const std::string flat = flatten(text);
  std::string_view rest(flat);
  std::optional<Entry> entry;
  std::size_t count = 0;
  std::optional<double> declared;
  while (!rest.empty()) {
    const std::size_t eol = std::min(rest.find('\n'), rest.size());
    std::string_view line = trim(rest.substr(0, eol));
    rest.remove_prefix(std::min(eol + 1, rest.size()));
    if (!line.empty() && line.front() == '-') {
      if (entry && !store(*entry, c, count, error)) {
        return std::nullopt;
      }
      entry = Entry{};
      line = trim(line.substr(1));
    }
    const std::size_t colon = line.find(':');
    if (line.empty() || line.front() == '#' || colon == std::string_view::npos) {
      continue;
    }
    const std::string_view key = trim(line.substr(0, colon));
    const std::string_view value = line.substr(colon + 1);
    if (key == "distance_resolution") {
      c.distance_resolution_m = parse_double(value).value_or(0.0);
    } else if (key == "num_lasers") {
      declared = parse_double(value);
    } else if (key == "lasers") {
      continue;
    } else if (entry && !apply_key(*entry, key, value)) {
      *error = "malformed value for " + std::string(key);
      return std::nullopt;
    }
  }
  if (entry && !store(*entry, c, count, error)) {
    return std::nullopt;
  }
  const bool declared_ok =
      declared && *declared >= 0.0 && *declared <= static_cast<double>(kMaxLasers);
  if (declared && *declared > static_cast<double>(kMaxLasers) && *declared < kMaxLaserId) {
    *error = unsupported_model(*declared);
    return std::nullopt;
  }
  if (declared && !declared_ok) {
    *error = "num_lasers out of range";
    return std::nullopt;
  }
  c.num_lasers = declared ? static_cast<std::size_t>(*declared) : count;
  if (c.num_lasers > count || c.num_lasers == 0) {
    *error = "num_lasers does not match the laser entries";
    return std::nullopt;
  }
  c.compute_rings();
  return c;
}

std::string calibration_yaml_text(const Calibration& calibration) {
  std::string out;
  char line[160];
  const auto put = [&](const char* key, double v) {
    std::snprintf(line, sizeof line, "  %s: %.17g\n", key, v);
    out += line;
  };
  out += "# Velodyne calibration, SI units (radians, metres)\n";
  std::snprintf(line, sizeof line, "distance_resolution: %.17g\nnum_lasers: %zu\nlasers:\n",
                calibration.distance_resolution_m, calibration.num_lasers);
  out += line;
  for (std::size_t i = 0; i < calibration.num_lasers && i < kMaxLasers; ++i) {
    const LaserCalibration& l = calibration.lasers[i];
    std::snprintf(line, sizeof line, "- laser_id: %zu\n", i);
    out += line;
    put("rot_correction", l.rot_rad);
    put("vert_correction", l.vert_rad);
    put("dist_correction", l.dist_m);
    put("dist_correction_x", l.dist_x_m);
    put("dist_correction_y", l.dist_y_m);
    put("vert_offset_correction", l.vert_offset_m);
    put("horiz_offset_correction", l.horiz_offset_m);
    put("focal_distance", l.focal_distance_m);
    put("focal_slope", l.focal_slope);
    put("min_intensity", l.min_intensity);
    put("max_intensity", l.max_intensity);
    out += l.two_point ? "  two_pt_correction_available: true\n"
                       : "  two_pt_correction_available: false\n";
  }
  return out;
}

}  // namespace terrastat::hal::velodyne
