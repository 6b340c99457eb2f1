// VeloView / Velodyne db.xml (boost_serialization) calibration: angles in degrees,
// lengths in centimetres. A purpose-built scanner, not an XML parser: it reads the few
// tags the format defines and rejects files where they are missing or malformed.
#include <cmath>
#include <numbers>

#include "hal/velodyne/calibration.hpp"
#include "hal/velodyne/calibration_text.hpp"

namespace terrastat::hal::velodyne {
namespace {

using detail::parse_double;

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kCmToM = 0.01;

// Position of "<tag" followed by '>' or ' ' (or of "</tag>" when closing) at or after pos.
std::size_t find_tag(std::string_view text, std::string_view tag, std::size_t pos, bool closing) {
  const std::size_t lead = closing ? 2 : 1;
  std::size_t at = text.find(tag, pos);
  while (at != std::string_view::npos) {
    const std::size_t after = at + tag.size();
    const bool lead_ok = at >= lead && text[at - lead] == '<' && (!closing || text[at - 1] == '/');
    const char next = after < text.size() ? text[after] : '\0';
    if (lead_ok && (next == '>' || (!closing && next == ' '))) {
      return at - lead;
    }
    at = text.find(tag, at + 1);
  }
  return std::string_view::npos;
}

// Text between <tag ...> and </tag> at or after pos, or nullopt; pos moves past the close.
std::optional<std::string_view> next_element(std::string_view text, std::string_view tag,
                                             std::size_t& pos) {
  const std::size_t start = find_tag(text, tag, pos, false);
  if (start == std::string_view::npos) {
    return std::nullopt;
  }
  const std::size_t body = text.find('>', start);
  const std::size_t end = find_tag(text, tag, body, true);
  if (body == std::string_view::npos || end == std::string_view::npos) {
    return std::nullopt;
  }
  pos = end + tag.size() + 3;
  return text.substr(body + 1, end - body - 1);
}

std::optional<double> element_number(std::string_view text, std::string_view tag) {
  std::size_t pos = 0;
  const auto e = next_element(text, tag, pos);
  return e ? parse_double(*e) : std::nullopt;
}

// The <item> values of a list element such as <enabled_> or <minIntensity_>.
template <typename Fn>
std::size_t for_each_item(std::string_view list, Fn&& fn) {
  std::size_t pos = 0;
  std::size_t index = 0;
  while (auto item = next_element(list, "item", pos)) {
    if (auto v = parse_double(*item)) {
      fn(index, *v);
      ++index;
    }
  }
  return index;
}

bool read_laser(std::string_view px, Calibration& c, std::string* error) {
  const auto id = element_number(px, "id_");
  const auto rot = element_number(px, "rotCorrection_");
  const auto vert = element_number(px, "vertCorrection_");
  if (!id || !rot || !vert || !(*id >= 0.0 && *id < static_cast<double>(kMaxLasers))) {
    *error = "laser entry without valid id_/rotCorrection_/vertCorrection_";
    return false;
  }
  LaserCalibration& l = c.lasers[static_cast<std::size_t>(*id)];
  l.rot_rad = *rot * kDegToRad;
  l.vert_rad = *vert * kDegToRad;
  l.dist_m = element_number(px, "distCorrection_").value_or(0.0) * kCmToM;
  l.dist_x_m = element_number(px, "distCorrectionX_").value_or(0.0) * kCmToM;
  l.dist_y_m = element_number(px, "distCorrectionY_").value_or(0.0) * kCmToM;
  l.vert_offset_m = element_number(px, "vertOffsetCorrection_").value_or(0.0) * kCmToM;
  l.horiz_offset_m = element_number(px, "horizOffsetCorrection_").value_or(0.0) * kCmToM;
  l.focal_distance_m = element_number(px, "focalDistance_").value_or(0.0) * kCmToM;
  l.focal_slope = element_number(px, "focalSlope_").value_or(0.0);
  l.two_point = l.dist_x_m != 0.0 || l.dist_y_m != 0.0;
  return true;
}

void read_intensity_limits(std::string_view text, Calibration& c) {
  std::size_t pos = 0;
  if (auto list = next_element(text, "minIntensity_", pos)) {
    for_each_item(*list, [&](std::size_t i, double v) {
      if (i < kMaxLasers && v >= 0 && v <= 255) {
        c.lasers[i].min_intensity = static_cast<std::uint8_t>(v);
      }
    });
  }
  pos = 0;
  if (auto list = next_element(text, "maxIntensity_", pos)) {
    for_each_item(*list, [&](std::size_t i, double v) {
      if (i < kMaxLasers && v >= 0 && v <= 255) {
        c.lasers[i].max_intensity = static_cast<std::uint8_t>(v);
      }
    });
  }
}

}  // namespace

std::optional<Calibration> parse_calibration_xml(std::string_view text, std::string* error) {
  Calibration c;
  const auto lsb_cm = element_number(text, "distLSB_");
  c.distance_resolution_m = lsb_cm ? *lsb_cm * kCmToM : 0.002;
  std::size_t pos = 0;
  const auto enabled = next_element(text, "enabled_", pos);
  if (!enabled) {
    *error = "no <enabled_> list";
    return std::nullopt;
  }
  for_each_item(*enabled, [&](std::size_t, double v) { c.num_lasers += v == 1.0 ? 1U : 0U; });
  // More enabled lasers than the decoders handle overran the ring computation (found by
  // calibration_fuzz); a real file like that is a VLS-128 or similar.
  if (c.num_lasers > kMaxLasers) {
    *error = "unsupported model: " + std::to_string(c.num_lasers) +
             " enabled lasers, terrastat decodes sensors of at most 64";
    return std::nullopt;
  }
  pos = 0;
  const auto points = next_element(text, "points_", pos);
  if (!points) {
    *error = "no <points_> list";
    return std::nullopt;
  }
  std::size_t px_pos = 0;
  std::size_t entries = 0;
  while (auto px = next_element(*points, "px", px_pos)) {
    if (!read_laser(*px, c, error)) {
      return std::nullopt;
    }
    ++entries;
  }
  if (entries < c.num_lasers) {
    *error = "fewer <px> entries than enabled lasers";
    return std::nullopt;
  }
  read_intensity_limits(text, c);
  c.compute_rings();
  return c;
}

}  // namespace terrastat::hal::velodyne
