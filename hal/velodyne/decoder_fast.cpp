// Branch-free hot path of PacketDecoder (two-point calibrations use a variant of pass 2).
// Pass 1 reads the 32 returns of a block; pass 2 computes all of them from
// struct-of-arrays lanes (vectorised: no branches, no gathers); pass 3 compacts the kept
// channels branch-free and stores only those, so dropouts (often a third of the returns)
// cost no mispredictions. Loop inputs live in locals: the byte-sized stores into
// LidarPoint may alias any member, which would otherwise force reloads after every point.
#include <array>
#include <cmath>
#include <numbers>

#include "hal/velodyne/azimuth_table.hpp"
#include "hal/velodyne/decoder.hpp"

namespace terrastat::hal::velodyne {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kUnitToRad = std::numbers::pi / 18000.0;
constexpr std::size_t kN = kChannelsPerBlock;

// Every element is written before it is read; zero-filling these showed in the profile.
struct BlockWork {  // NOLINT(cppcoreguidelines-pro-type-member-init)
  alignas(64) std::array<float, kN> raw, x, y, z;
  alignas(64) std::array<double, kN> a;
  alignas(64) std::array<std::uint32_t, kN> keep, zero, dup;
  std::array<std::uint8_t, kN> idx;
};

struct BlockInputs {
  float ca, sa, res, rmin, rmax;
  double az_rad;
  std::size_t base;  // first lane of this block (32 for HDL-64E lower blocks)
};

void read_returns(const std::uint8_t* block, const std::uint8_t* partner, bool paired,
                  BlockWork& w) noexcept {
  for (std::size_t j = 0; j < kN; ++j) {
    const std::uint16_t r = load_le16(block + 4 + 3 * j);
    const std::uint16_t other = load_le16(partner + 4 + 3 * j);
    w.raw[j] = static_cast<float>(r);
    // Bitwise, not short-circuit: keeps the loop free of branches.
    w.zero[j] = static_cast<std::uint32_t>(r == 0);
    w.dup[j] = static_cast<std::uint32_t>(paired) & static_cast<std::uint32_t>(r != 0) &
               static_cast<std::uint32_t>(r == other);
  }
}

void compute_block(const detail::DecoderLanes& L, const double* pdaz, const BlockInputs& in,
                   BlockWork& w) noexcept {
  for (std::size_t j = 0; j < kN; ++j) {
    const std::size_t k = in.base + j;
    const float d = w.raw[j] * in.res + L.dist[k];
    const float c = in.ca * L.pcos[k] - in.sa * L.psin[k];
    const float s = in.sa * L.pcos[k] + in.ca * L.psin[k];
    const float xy = d * L.cos_vert[k] - L.vo_sin[k];
    w.x[j] = xy * c + L.horiz[k] * s;  // REP-103 x = Velodyne y
    w.y[j] = L.horiz[k] * c - xy * s;  // REP-103 y = -Velodyne x
    w.z[j] = d * L.sin_vert[k] + L.vo_cos[k];
    // Summed in double (a float sum near 2 pi would round twice); wrapped in the store
    // loop, because a select here stops the vectoriser.
    w.a[j] = in.az_rad + pdaz[k];
    const std::uint32_t in_range =
        static_cast<std::uint32_t>(d >= in.rmin) & static_cast<std::uint32_t>(d <= in.rmax);
    w.keep[j] = (1U - (w.zero[j] | w.dup[j])) & in_range;
  }
}

// ros-drivers' two-point correction (near x 2.4 m, near y 1.93 m, far 25.04 m), blended in
// per lane with a 1/0 mask so the loop stays branch-free.
void compute_block_two_point(const detail::DecoderLanes& L, const double* pdaz,
                             const BlockInputs& in, BlockWork& w) noexcept {
  for (std::size_t j = 0; j < kN; ++j) {
    const std::size_t k = in.base + j;
    const float d = w.raw[j] * in.res + L.dist[k];
    const float c = in.ca * L.pcos[k] - in.sa * L.psin[k];
    const float s = in.sa * L.pcos[k] + in.ca * L.psin[k];
    const float xy = d * L.cos_vert[k] - L.vo_sin[k];
    const float xx = std::fabs(xy * s - L.horiz[k] * c);
    const float yy = std::fabs(xy * c + L.horiz[k] * s);
    const float far = L.dist[k];
    const float cx =
        L.two_point[k] * ((far - L.dist_x[k]) * (xx - 2.4F) / (25.04F - 2.4F) + L.dist_x[k] - far);
    const float cy = L.two_point[k] *
                     ((far - L.dist_y[k]) * (yy - 1.93F) / (25.04F - 1.93F) + L.dist_y[k] - far);
    const float xy_x = (d + cx) * L.cos_vert[k] - L.vo_sin[k];
    const float xy_y = (d + cy) * L.cos_vert[k] - L.vo_sin[k];
    w.x[j] = xy_y * c + L.horiz[k] * s;
    w.y[j] = L.horiz[k] * c - xy_x * s;
    w.z[j] = (d + cy) * L.sin_vert[k] + L.vo_cos[k];
    w.a[j] = in.az_rad + pdaz[k];
    const std::uint32_t in_range =
        static_cast<std::uint32_t>(d >= in.rmin) & static_cast<std::uint32_t>(d <= in.rmax);
    w.keep[j] = (1U - (w.zero[j] | w.dup[j])) & in_range;
  }
}

std::size_t compact(BlockWork& w) noexcept {
  std::size_t n = 0;
  for (std::size_t j = 0; j < kN; ++j) {
    w.idx[n] = static_cast<std::uint8_t>(j);
    n += w.keep[j];
  }
  return n;
}

}  // namespace

std::size_t PacketDecoder::decode_block_fast(const std::uint8_t* p, std::size_t b, TimeNs t0,
                                             LidarPoint* out) noexcept {
  const std::uint8_t* block = p + b * kBlockSize;
  const std::uint16_t az = block_azimuth(block);
  const AzimuthTable& trig = azimuth_table();
  const BlockInputs in{static_cast<float>(trig.cos[az]),
                       static_cast<float>(trig.sin[az]),
                       static_cast<float>(calibration_.distance_resolution_m),
                       static_cast<float>(config_.min_range_m),
                       static_cast<float>(config_.max_range_m),
                       static_cast<double>(az) * kUnitToRad,
                       load_le16(block) == kFlagLower ? 32U : 0U};
  const std::size_t partner_step = config_.model == Model::kHdl64e ? 2U : 1U;
  const bool paired = table_->slots[b][0].second_of_pair;
  const std::uint8_t* partner = paired ? block - partner_step * kBlockSize : block;
  BlockWork w;  // NOLINT(cppcoreguidelines-pro-type-member-init): see BlockWork
  read_returns(block, partner, paired, w);
  if (any_two_point_) {
    compute_block_two_point(lanes_, pat_daz_rad_.data(), in, w);
  } else {
    compute_block(lanes_, pat_daz_rad_.data(), in, w);
  }
  const std::size_t n = compact(w);
  const detail::DecoderLanes& L = lanes_;
  const TimeNs tb = t0 + table_->group_start_ns[b];
  // In-group firing times from the packet's own mode: the HDL-64E's differ between single
  // (48 us columns) and dual return (57.6 us), by up to 9.6 us.
  const std::int32_t* dt_ns = table_->pattern_dt_ns.data();
  const ReturnKind kind = table_->slots[b][0].kind;
  // 16/32-laser dual: the odd block holds the strongest echo, or the second strongest when
  // the last echo (even block) is also the strongest, i.e. when it is the brighter one.
  const bool may_be_second = paired && partner_step == 1;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = w.idx[i];
    const std::size_t k = in.base + j;
    double ang = w.a[j];
    ang += ang < 0.0 ? kTwoPi : 0.0;
    ang -= ang >= kTwoPi ? kTwoPi : 0.0;
    LidarPoint& q = out[i];
    q = {w.x[j],
         w.y[j],
         w.z[j],
         static_cast<float>(block[6 + 3 * j]),
         tb + dt_ns[k],
         L.laser[k],
         L.ring[k],
         may_be_second && partner[6 + 3 * j] > block[6 + 3 * j] ? ReturnKind::kSecondStrongest
                                                                : kind,
         0,
         static_cast<float>(ang)};
  }
  std::uint32_t zeros = 0;
  std::uint32_t dups = 0;
  for (std::size_t j = 0; j < kN; ++j) {
    zeros += w.zero[j];
    dups += w.dup[j];
  }
  counters_.no_return += zeros;
  counters_.dual_duplicate += dups;
  counters_.out_of_range += kN - n - zeros - dups;
  return n;
}

}  // namespace terrastat::hal::velodyne
