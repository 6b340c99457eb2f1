#include "core/common/top_of_hour.hpp"

#include "core/common/floor_div.hpp"

namespace terrastat {

std::optional<TimeNs> resolve_top_of_hour(std::uint32_t toh_us, TimeNs reference_ns,
                                          std::int32_t scale_minus_utc_s) noexcept {
  const TimeNs toh_ns = static_cast<TimeNs>(toh_us) * kNsPerUs;
  if (toh_ns >= kNsPerHour) {
    return std::nullopt;
  }
  const TimeNs leap_ns = static_cast<TimeNs>(scale_minus_utc_s) * kNsPerS;
  const TimeNs ref_utc = reference_ns - leap_ns;
  TimeNs t_utc = floor_div(ref_utc, kNsPerHour) * kNsPerHour + toh_ns;
  if (t_utc - ref_utc > kNsPerHour / 2) {
    t_utc -= kNsPerHour;
  } else if (ref_utc - t_utc > kNsPerHour / 2) {
    t_utc += kNsPerHour;
  }
  return t_utc + leap_ns;
}

}  // namespace terrastat
