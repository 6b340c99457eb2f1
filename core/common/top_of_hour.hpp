#pragma once
// Velodyne sensors stamp each packet with microseconds since the top of the UTC hour (their
// clock is disciplined by the GPS receiver's PPS and $GPRMC, which carry UTC). This turns such
// a stamp into a full time on the caller's time scale. It is the only implementation; the
// Velodyne HAL (capture clock or GPRMC reference, both UTC) and the INS time base (GPS
// reference) both call it.
//
// Leap-second policy (docs/frames.md, "Time of hour"):
//  - The caller says how far its reference's time scale is ahead of UTC, in whole seconds:
//    0 for UTC-based clocks (Unix realtime, pcap capture stamps, $GPRMC), the GPS−UTC
//    leap-second count for GPS time (18 since 2017-01-01; the INS TIME log's utc_offset is
//    its negative). Both epochs (1970-01-01, 1980-01-06) are UTC midnights, so once the leap
//    seconds are removed the scale's hours are UTC hours.
//  - The count is the one in force at the reference time; nothing here knows a leap-second
//    table. Within half an hour of a leap second, stamps on the other side of it are off by
//    that second (the UTC hour holding 23:59:60 is 3601 s long and the stamp cannot say
//    which side it is on). Accepted: at most once in years, and bounded by 1 s.
//  - A leap-second count is never applied twice: the result is on the reference's scale.
#include <cstdint>
#include <optional>

#include "core/common/time.hpp"

namespace terrastat {

// The time on the reference's scale of the stamp `toh_us` (microseconds since the top of the
// UTC hour), taking the UTC hour from `reference_ns` (any instant known to be within 30
// minutes of the stamp: a mapped host clock, the last $GPRMC, the capture clock). A result
// exactly 1800 s from the reference stays in the reference's hour. nullopt when the stamp is
// not below one hour (a corrupt field). Pure arithmetic: no allocation, no clock read.
std::optional<TimeNs> resolve_top_of_hour(std::uint32_t toh_us, TimeNs reference_ns,
                                          std::int32_t scale_minus_utc_s) noexcept;

}  // namespace terrastat
