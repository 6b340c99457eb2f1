// The per-return hot path of PacketDecoder: geometry of one block of 32 returns.
#include <cmath>
#include <numbers>

#include "hal/velodyne/azimuth_table.hpp"
#include "hal/velodyne/decoder.hpp"

namespace terrastat::hal::velodyne {
namespace {

constexpr double kUnitToRad = std::numbers::pi / 18000.0;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
// ros-drivers two-point correction anchors (HDL-64E): near x 2.4 m, near y 1.93 m, far 25.04 m.
constexpr double kNearX = 2.4;
constexpr double kNearY = 1.93;
constexpr double kFar = 25.04;

}  // namespace

std::size_t PacketDecoder::decode_block(const std::uint8_t* p, std::size_t b, TimeNs t0,
                                        std::span<LidarPoint> out, std::size_t n) noexcept {
  const std::uint8_t* block = p + b * kBlockSize;
  const std::uint16_t az = block_azimuth(block);
  const AzimuthTable& trig = azimuth_table();
  const double ca = trig.cos[az];
  const double sa = trig.sin[az];
  const double az_rad = static_cast<double>(az) * kUnitToRad;
  const std::size_t partner_step = config_.model == Model::kHdl64e ? 2U : 1U;
  const std::uint8_t* partner = b >= partner_step ? block - partner_step * kBlockSize : block;
  const double res = calibration_.distance_resolution_m;
  const auto& slots = table_->slots[b];
  for (std::size_t j = 0; j < kChannelsPerBlock; ++j) {
    const std::uint8_t* ret = block + 4 + 3 * j;
    const std::uint16_t raw = load_le16(ret);
    const Slot& s = slots[j];
    if (raw == 0) {
      ++counters_.no_return;
      continue;
    }
    if (s.second_of_pair && load_le16(partner + 4 + 3 * j) == raw) {
      ++counters_.dual_duplicate;
      continue;
    }
    const double d = static_cast<double>(raw) * res + terms_[s.laser].dist;
    if (d < config_.min_range_m || d > config_.max_range_m) {
      ++counters_.out_of_range;
      continue;
    }
    if (n >= out.size()) {
      ++counters_.output_full;
      continue;
    }
    emit(ret, s, ca, sa, az_rad, t0, out[n]);
    if (s.second_of_pair && partner_step == 1 && partner[6 + 3 * j] > ret[2]) {
      out[n].kind = ReturnKind::kSecondStrongest;  // see decoder_fast.cpp
    }
    ++n;
  }
  return n;
}

void PacketDecoder::emit(const std::uint8_t* ret, const Slot& s, double ca, double sa,
                         double az_rad, TimeNs t0, LidarPoint& pt) const noexcept {
  const LaserTerms& t = terms_[s.laser];
  const double pc = pat_cos_[s.pattern];
  const double ps = pat_sin_[s.pattern];
  const double c = ca * pc - sa * ps;  // cos(azimuth + advance - rot)
  const double sn = sa * pc + ca * ps;
  const double d =
      static_cast<double>(load_le16(ret)) * calibration_.distance_resolution_m + t.dist;
  double vx = 0.0;  // Velodyne frame: x right, y forward
  double vy = 0.0;
  double vz = 0.0;
  const LaserCalibration& l = calibration_.lasers[s.laser];
  if (!l.two_point) {
    const double xy = d * t.cos_vert - t.vo_sin;
    vx = xy * sn - t.horiz * c;
    vy = xy * c + t.horiz * sn;
    vz = d * t.sin_vert + t.vo_cos;
  } else {
    const double xy0 = d * t.cos_vert - t.vo_sin;
    const double xx = std::abs(xy0 * sn - t.horiz * c);
    const double yy = std::abs(xy0 * c + t.horiz * sn);
    const double cx =
        (l.dist_m - l.dist_x_m) * (xx - kNearX) / (kFar - kNearX) + l.dist_x_m - l.dist_m;
    const double cy =
        (l.dist_m - l.dist_y_m) * (yy - kNearY) / (kFar - kNearY) + l.dist_y_m - l.dist_m;
    vx = ((d + cx) * t.cos_vert - t.vo_sin) * sn - t.horiz * c;
    vy = ((d + cy) * t.cos_vert - t.vo_sin) * c + t.horiz * sn;
    vz = (d + cy) * t.sin_vert + t.vo_cos;
  }
  pt.x = static_cast<float>(vy);  // REP-103: x forward = Velodyne y
  pt.y = static_cast<float>(-vx);
  pt.z = static_cast<float>(vz);
  pt.intensity = static_cast<float>(ret[2]);
  pt.t_ns = t0 + s.time_offset_ns;
  pt.laser = s.laser;
  pt.ring = t.ring;
  pt.kind = s.kind;
  pt.reserved = 0;
  double a = az_rad + pat_daz_rad_[s.pattern];
  a = a < 0.0 ? a + kTwoPi : (a >= kTwoPi ? a - kTwoPi : a);
  pt.azimuth_rad = static_cast<float>(a);
}

}  // namespace terrastat::hal::velodyne
