// Branch-free hot path of PacketDecoder for calibrations without two-point correction.
// Pass 1 computes all 32 channels of a block from struct-of-arrays lanes (vectorisable:
// no branches, no gathers); pass 2 stores every channel and advances the output index
// only for kept returns, so dropouts (often a third of the returns) cost no mispredictions.
// Loop inputs live in locals: the byte-sized stores into LidarPoint may alias any member.
#include <array>
#include <numbers>

#include "hal/velodyne/azimuth_table.hpp"
#include "hal/velodyne/decoder.hpp"

namespace terrastat::hal::velodyne {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kUnitToRad = std::numbers::pi / 18000.0;

}  // namespace

std::size_t PacketDecoder::decode_block_fast(const std::uint8_t* p, std::size_t b, TimeNs t0,
                                             LidarPoint* out) noexcept {
  constexpr std::size_t kN = kChannelsPerBlock;
  const std::uint8_t* block = p + b * kBlockSize;
  const std::uint16_t az = load_le16(block + 2);
  const AzimuthTable& trig = azimuth_table();
  const auto ca = static_cast<float>(trig.cos[az]);
  const auto sa = static_cast<float>(trig.sin[az]);
  const double az_rad = static_cast<double>(az) * kUnitToRad;
  const double* pdaz = pat_daz_rad_.data();
  const bool lower = load_le16(block) == kFlagLower;
  const std::size_t base = lower ? 32U : 0U;
  const std::size_t partner_step = config_.model == Model::kHdl64e ? 2U : 1U;
  const bool paired = table_->slots[b][0].second_of_pair;
  const std::uint8_t* partner = paired ? block - partner_step * kBlockSize : block;
  const auto res = static_cast<float>(calibration_.distance_resolution_m);
  const auto rmin = static_cast<float>(config_.min_range_m);
  const auto rmax = static_cast<float>(config_.max_range_m);
  const Lanes& L = lanes_;
  // Every element is written before it is read; no zero-fill (it showed in the profile).
  alignas(64) std::array<float, kN> raw, x, y, z;
  alignas(64) std::array<double, kN> a;
  alignas(64) std::array<std::uint32_t, kN> keep, zero, dup;
  for (std::size_t j = 0; j < kN; ++j) {
    const std::uint16_t r = load_le16(block + 4 + 3 * j);
    const std::uint16_t other = load_le16(partner + 4 + 3 * j);
    raw[j] = static_cast<float>(r);
    // Bitwise, not short-circuit: keeps the loop free of branches.
    zero[j] = static_cast<std::uint32_t>(r == 0);
    dup[j] = static_cast<std::uint32_t>(paired) & static_cast<std::uint32_t>(r != 0) &
             static_cast<std::uint32_t>(r == other);
  }
  for (std::size_t j = 0; j < kN; ++j) {
    const std::size_t k = base + j;
    const float d = raw[j] * res + L.dist[k];
    const float c = ca * L.pcos[k] - sa * L.psin[k];
    const float s = sa * L.pcos[k] + ca * L.psin[k];
    const float xy = d * L.cos_vert[k] - L.vo_sin[k];
    x[j] = xy * c + L.horiz[k] * s;  // REP-103 x = Velodyne y
    y[j] = L.horiz[k] * c - xy * s;  // REP-103 y = -Velodyne x
    z[j] = d * L.sin_vert[k] + L.vo_cos[k];
    // Summed in double (a float sum near 2 pi would round twice); wrapped in the store loop,
    // where the selects do not stop the vectoriser.
    a[j] = az_rad + pdaz[k];
    const std::uint32_t in_range =
        static_cast<std::uint32_t>(d >= rmin) & static_cast<std::uint32_t>(d <= rmax);
    keep[j] = (1U - (zero[j] | dup[j])) & in_range;
  }
  const TimeNs tb = t0 + table_->group_start_ns[b];
  const ReturnKind kind = table_->slots[b][0].kind;
  // 16/32-laser dual: the odd block holds the strongest echo, or the second strongest when
  // the last echo (even block) is also the strongest, i.e. when it is the brighter one.
  const bool may_be_second = paired && partner_step == 1;
  std::array<std::uint8_t, kN> idx;
  std::size_t n = 0;
  std::uint32_t zeros = 0;
  std::uint32_t dups = 0;
  for (std::size_t j = 0; j < kN; ++j) {  // branch-free compaction of the kept channels
    idx[n] = static_cast<std::uint8_t>(j);
    n += keep[j];
    zeros += zero[j];
    dups += dup[j];
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = idx[i];
    const std::size_t k = base + j;
    double ang = a[j];
    ang += ang < 0.0 ? kTwoPi : 0.0;
    ang -= ang >= kTwoPi ? kTwoPi : 0.0;
    LidarPoint& q = out[i];
    q.x = x[j];
    q.y = y[j];
    q.z = z[j];
    q.intensity = static_cast<float>(block[6 + 3 * j]);
    q.t_ns = tb + L.dt_ns[k];
    q.laser = L.laser[k];
    q.ring = L.ring[k];
    q.kind = may_be_second && partner[6 + 3 * j] > block[6 + 3 * j] ? ReturnKind::kSecondStrongest
                                                                    : kind;
    q.reserved = 0;
    q.azimuth_rad = static_cast<float>(ang);
  }
  counters_.no_return += zeros;
  counters_.dual_duplicate += dups;
  counters_.out_of_range +=
      static_cast<std::uint32_t>(kN) - static_cast<std::uint32_t>(n) - zeros - dups;
  return n;
}

}  // namespace terrastat::hal::velodyne
