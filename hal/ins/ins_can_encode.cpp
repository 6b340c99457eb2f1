#include "hal/ins/ins_can_encode.hpp"

#include <algorithm>
#include <cmath>

namespace terrastat::hal::ins {
namespace {

// value / step rounded, saturated to an n-byte signed (or unsigned) field, little-endian.
void put(std::span<std::uint8_t> p, std::size_t at, std::size_t n, double value, double step,
         bool is_signed) {
  const double bits = 8.0 * static_cast<double>(n);
  const double hi = is_signed ? std::exp2(bits - 1.0) - 1.0 : std::exp2(bits) - 1.0;
  const double lo = is_signed ? -std::exp2(bits - 1.0) : 0.0;
  const double q = std::clamp(std::nearbyint(value / step), lo, hi);
  auto v = static_cast<std::uint64_t>(static_cast<std::int64_t>(q));
  for (std::size_t i = 0; i < n; ++i) {
    p[at + i] = static_cast<std::uint8_t>(v & 0xFFU);
    v >>= 8U;
  }
}

constexpr double kLatLonStep = 180.0 / 549755813888.0;  // 180 / 2^39

}  // namespace

std::size_t encode_inspvacmp(const InsPvaCmp& c, std::span<std::uint8_t> out) noexcept {
  if (out.size() < kInsPvaCmpBytes) {
    return 0;
  }
  const auto p = out.first(kInsPvaCmpBytes);
  put(p, 0, 4, c.seconds, 1e-3, false);
  p[4] = c.ins_status;
  p[5] = c.position_type;
  put(p, 6, 5, c.latitude_deg, kLatLonStep, true);
  put(p, 11, 5, c.longitude_deg, kLatLonStep, true);
  put(p, 16, 4, c.height_m, 1e-4, true);
  put(p, 20, 2, c.north_mps, 0.002, true);
  put(p, 22, 2, c.east_mps, 0.002, true);
  put(p, 24, 2, c.up_mps, 0.002, true);
  put(p, 26, 2, c.roll_deg, 0.01, true);
  put(p, 28, 2, c.pitch_deg, 0.01, true);
  put(p, 30, 2, c.azimuth_deg, 0.01, false);
  put(p, 32, 2, c.azimuth_rate_dps, 0.01, true);
  return kInsPvaCmpBytes;
}

std::size_t encode_inspvasdcmp(const InsPvaSdCmp& s, std::span<std::uint8_t> out) noexcept {
  if (out.size() < kInsPvaSdCmpBytes) {
    return 0;
  }
  const auto p = out.first(kInsPvaSdCmpBytes);
  put(p, 0, 2, s.week, 1.0, false);
  put(p, 2, 4, s.seconds, 1e-3, false);
  for (std::size_t i = 0; i < 9; ++i) {
    put(p, 6 + 2 * i, 2, static_cast<double>(s.sigma[i]), i < 6 ? 1e-3 : 1e-2, false);
  }
  p[24] = s.time_since_update_s;
  p[25] = s.position_type;
  put(p, 26, 4, s.extended_status, 1.0, false);
  return kInsPvaSdCmpBytes;
}

}  // namespace terrastat::hal::ins
