#include "hal/ins/time_base.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/civil_date.hpp"
#include "core/common/floor_div.hpp"

namespace terrastat::hal::ins {

std::optional<TimeNs> gps_from_utc(int year, unsigned month, unsigned day, std::uint32_t ms_of_day,
                                   int gps_minus_utc_s) noexcept {
  if (year < 1980 || month < 1 || month > 12 || day < 1 || day > 31 || ms_of_day > 86'400'999U) {
    return std::nullopt;
  }
  const std::int64_t days = days_from_civil(year, month, day) - kGpsEpochDays;
  return days * 86'400 * kNsPerS + static_cast<TimeNs>(ms_of_day) * kNsPerMs +
         static_cast<TimeNs>(gps_minus_utc_s) * kNsPerS;
}

std::optional<TimeNs> gps_time_from_ms(std::uint32_t week, std::uint32_t ms_of_week) noexcept {
  if (ms_of_week >= 604'800'000U || week > kMaxGpsWeek) {
    return std::nullopt;
  }
  return static_cast<TimeNs>(week) * kNsPerWeek + static_cast<TimeNs>(ms_of_week) * kNsPerMs;
}

std::optional<TimeNs> gps_time_ns(std::uint32_t week, double seconds_of_week) noexcept {
  if (!(seconds_of_week >= 0.0 && seconds_of_week < 604800.0) || week > kMaxGpsWeek) {
    return std::nullopt;
  }
  const auto ns = static_cast<TimeNs>(std::llround(seconds_of_week * 1e9));
  return static_cast<TimeNs>(week) * kNsPerWeek + ns;
}

void GpsHostClock::observe_message(TimeNs t_gps_ns, TimeNs t_host_ns) noexcept {
  const TimeNs off = t_host_ns - t_gps_ns;
  const auto current = offset(t_host_ns);
  // Against an established mapping, a message cannot arrive before it was stamped and
  // should not arrive absurdly late; either means a bad stamp, not a clock change.
  if (current &&
      (off < *current - config_.max_latency_ns || off > *current + config_.max_latency_ns)) {
    ++stats_.rejected_latency;
    return;
  }
  if (count_ > 0 && t_host_ns - last_host_ns_ > config_.max_age_ns) {
    count_ = 0;  // the old window describes a clock we no longer trust
  }
  offsets_[next_] = off;
  next_ = (next_ + 1) % kWindow;
  count_ = std::min(count_ + 1, kWindow);
  last_host_ns_ = t_host_ns;
  message_offset_ =
      *std::min_element(offsets_.begin(), offsets_.begin() + static_cast<std::ptrdiff_t>(count_));
  ++stats_.observations;
}

bool GpsHostClock::observe_pps(TimeNs t_host_ns) noexcept {
  const auto gps = gps_from_host(t_host_ns);
  if (!gps) {
    ++stats_.pps_rejected;
    return false;
  }
  const TimeNs second = floor_div(*gps + kNsPerS / 2, kNsPerS) * kNsPerS;
  if (std::abs(*gps - second) >= kNsPerS / 2 - kNsPerMs) {
    ++stats_.pps_rejected;
    return false;
  }
  have_pps_ = true;
  pps_host_ns_ = t_host_ns;
  pps_offset_ = t_host_ns - second;
  ++stats_.pps_edges;
  return true;
}

std::optional<TimeNs> GpsHostClock::offset(TimeNs now_host_ns) const noexcept {
  if (have_pps_ && now_host_ns - pps_host_ns_ <= config_.pps_max_age_ns) {
    return pps_offset_;
  }
  if (count_ == 0 || now_host_ns - last_host_ns_ > config_.max_age_ns) {
    return std::nullopt;
  }
  return message_offset_;
}

std::optional<TimeNs> GpsHostClock::gps_from_host(TimeNs t_host_ns) const noexcept {
  const auto off = offset(t_host_ns);
  if (!off) {
    return std::nullopt;
  }
  return t_host_ns - *off;
}

std::optional<TimeNs> GpsHostClock::host_from_gps(TimeNs t_gps_ns) const noexcept {
  if (count_ == 0 && !have_pps_) {
    return std::nullopt;
  }
  const TimeNs guess_host = t_gps_ns + (have_pps_ ? pps_offset_ : message_offset_);
  const auto off = offset(guess_host);
  if (!off) {
    return std::nullopt;
  }
  return t_gps_ns + *off;
}

}  // namespace terrastat::hal::ins
