// libFuzzer target for the two Velodyne calibration parsers (VeloView/db.xml and ros-style
// YAML): any text gives a calibration or an error; a calibration the parser returns and
// validate() accepts has finite values for every laser it declares.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "hal/velodyne/calibration.hpp"
#include "test/fuzz/fuzz_support.hpp"

namespace {

namespace vel = terrastat::hal::velodyne;

void check(const std::optional<vel::Calibration>& c) {
  if (!c || !c->validate().empty()) {
    return;
  }
  terrastat::fuzz::require(c->num_lasers <= vel::kMaxLasers);
  for (std::size_t i = 0; i < c->num_lasers; ++i) {
    const auto& l = c->lasers[i];
    terrastat::fuzz::require(std::isfinite(l.rot_rad) && std::isfinite(l.vert_rad) &&
                             std::isfinite(l.dist_m) && std::isfinite(l.vert_offset_m) &&
                             std::isfinite(l.horiz_offset_m));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::string error;
  check(vel::parse_calibration_xml(text, &error));
  check(vel::parse_calibration_yaml(text, &error));
  return 0;
}
