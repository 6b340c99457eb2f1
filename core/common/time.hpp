#pragma once
// Time in terrastat is an int64 count of nanoseconds. Which clock it counts (GPS time,
// host monotonic) is stated by the name of the variable or field, never implied.
#include <cstdint>

namespace terrastat {

using TimeNs = std::int64_t;

inline constexpr TimeNs kNsPerUs = 1'000;
inline constexpr TimeNs kNsPerMs = 1'000'000;
inline constexpr TimeNs kNsPerS = 1'000'000'000;
inline constexpr TimeNs kNsPerHour = 3'600 * kNsPerS;

constexpr double to_seconds(TimeNs t) { return static_cast<double>(t) * 1e-9; }
constexpr TimeNs from_seconds(double s) { return static_cast<TimeNs>(s * 1e9); }

}  // namespace terrastat
