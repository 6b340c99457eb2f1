#include "hal/velodyne/decoder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hal/velodyne/azimuth_table.hpp"

namespace terrastat::hal::velodyne {
namespace {

constexpr double kUnitToRad = std::numbers::pi / 18000.0;
// 25 Hz, above every model's maximum spin (20 Hz): anything faster is a corrupt azimuth.
constexpr double kMaxRateUnitsPerNs = 36000.0 * 25.0 / 1e9;
constexpr double kNominalRateUnitsPerNs = 36000.0 * 10.0 / 1e9;

std::size_t mode_index(ReturnMode m) {
  return m == ReturnMode::kLast ? 1U : (m == ReturnMode::kDual ? 2U : 0U);
}

}  // namespace

const AzimuthTable& azimuth_table() noexcept {
  static const AzimuthTable table = [] {
    AzimuthTable t;
    for (std::size_t i = 0; i < kAzimuthUnits; ++i) {
      t.cos[i] = std::cos(static_cast<double>(i) * kUnitToRad);
      t.sin[i] = std::sin(static_cast<double>(i) * kUnitToRad);
    }
    return t;
  }();
  return table;
}

bool PacketDecoder::init(const DecoderConfig& config, const Calibration& calibration) noexcept {
  ready_ = false;
  const ModelInfo& info = model_info(config.model);
  if (config.model == Model::kUnknown || calibration.num_lasers != info.num_lasers ||
      !calibration.validate().empty() || config.sectors_per_revolution < 1 ||
      config.sectors_per_revolution > 36 || !(config.min_range_m <= config.max_range_m)) {
    return false;
  }
  config_ = config;
  calibration_ = calibration;
  for (std::size_t i = 0; i < calibration.num_lasers; ++i) {
    const LaserCalibration& l = calibration.lasers[i];
    terms_[i] = {std::cos(l.vert_rad),
                 std::sin(l.vert_rad),
                 l.vert_offset_m * std::sin(l.vert_rad),
                 l.vert_offset_m * std::cos(l.vert_rad),
                 l.horiz_offset_m,
                 l.dist_m,
                 std::cos(l.rot_rad),
                 std::sin(l.rot_rad),
                 calibration.ring[i]};
  }
  any_two_point_ = false;
  for (std::size_t i = 0; i < calibration.num_lasers; ++i) {
    any_two_point_ = any_two_point_ || calibration.lasers[i].two_point;
  }
  tables_[0] = make_firing_table(config.model, ReturnMode::kStrongest);
  tables_[1] = make_firing_table(config.model, ReturnMode::kLast);
  tables_[2] = make_firing_table(config.model, ReturnMode::kDual);
  fill_lanes();
  (void)azimuth_table();
  counters_ = {};
  last_rate_ = kNominalRateUnitsPerNs;
  last_sector_ = -1;
  ready_ = true;
  return true;
}

void PacketDecoder::fill_lanes() noexcept {
  // The pattern -> laser map does not depend on the return mode (the HDL-64E's in-group
  // firing times do: decode_block_fast takes them from the packet's table).
  const FiringTable& t = tables_[0];
  for (std::size_t k = 0; k < t.pattern_count; ++k) {
    const std::uint8_t l = t.pattern_laser[k];
    const LaserTerms& x = terms_[l];
    lanes_.cos_vert[k] = static_cast<float>(x.cos_vert);
    lanes_.sin_vert[k] = static_cast<float>(x.sin_vert);
    lanes_.vo_sin[k] = static_cast<float>(x.vo_sin);
    lanes_.vo_cos[k] = static_cast<float>(x.vo_cos);
    lanes_.horiz[k] = static_cast<float>(x.horiz);
    lanes_.dist[k] = static_cast<float>(x.dist);
    const LaserCalibration& lc = calibration_.lasers[l];
    lanes_.two_point[k] = lc.two_point ? 1.0F : 0.0F;
    lanes_.dist_x[k] = static_cast<float>(lc.dist_x_m);
    lanes_.dist_y[k] = static_cast<float>(lc.dist_y_m);
    lanes_.laser[k] = l;
    lanes_.ring[k] = x.ring;
  }
}

bool PacketDecoder::accept_header(std::span<const std::uint8_t> packet) noexcept {
  if (!ready_) {
    return false;  // init() failed or was not called: nothing to count against
  }
  if (packet.size() != kDataPacketSize) {
    ++counters_.wrong_size;
    return false;
  }
  const std::uint8_t product = packet[kProductIdOffset];
  const ModelInfo& info = model_info(config_.model);
  const bool is64 = config_.model == Model::kHdl64e;
  if (!is64 && product != info.product_id && !config_.override_product_id) {
    ++counters_.product_mismatch;
    return false;
  }
  ReturnMode mode =
      is64 ? config_.hdl64e_return_mode : return_mode_from_byte(packet[kReturnModeOffset]);
  if (mode == ReturnMode::kUnknown) {
    // HDL-32E before firmware 2.2.20.0 leaves the byte empty: it can only be strongest.
    ++counters_.unknown_return_mode;
    mode = ReturnMode::kStrongest;
  }
  mode_ = mode;
  table_ = &tables_[mode_index(mode)];
  return true;
}

bool PacketDecoder::compute_rate(const std::uint8_t* p, double& rate) noexcept {
  constexpr std::size_t kLast = kBlocksPerPacket - 1;
  const std::uint16_t first = block_azimuth(p);
  const std::uint16_t last = block_azimuth(p + kLast * kBlockSize);
  const std::int32_t dt = table_->group_start_ns[kLast] - table_->group_start_ns[0];
  if (first < kAzimuthUnits && last < kAzimuthUnits && dt > 0) {
    const int diff =
        (static_cast<int>(last) - static_cast<int>(first) + kAzimuthUnits) % kAzimuthUnits;
    const double r = static_cast<double>(diff) / static_cast<double>(dt);
    if (r <= kMaxRateUnitsPerNs) {
      rate = r;
      last_rate_ = r;
      return true;
    }
  }
  ++counters_.azimuth_rate_invalid;
  rate = last_rate_;
  return false;
}

void PacketDecoder::prepare_patterns(double rate) noexcept {
  for (std::size_t k = 0; k < table_->pattern_count; ++k) {
    // The interpolated advance is below 1 degree: a short series is exact to 1e-15.
    const double d = rate * static_cast<double>(table_->pattern_dt_ns[k]) * kUnitToRad;
    const double d2 = d * d;
    const double cd = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0));
    const double sd = d * (1.0 - d2 * ((1.0 / 6.0) - d2 * (1.0 / 120.0)));
    const LaserTerms& t = terms_[table_->pattern_laser[k]];
    pat_cos_[k] = cd * t.cos_rot + sd * t.sin_rot;  // cos(d - rot)
    pat_sin_[k] = sd * t.cos_rot - cd * t.sin_rot;  // sin(d - rot)
    pat_daz_rad_[k] = d - calibration_.lasers[table_->pattern_laser[k]].rot_rad;
    lanes_.pcos[k] = static_cast<float>(pat_cos_[k]);
    lanes_.psin[k] = static_cast<float>(pat_sin_[k]);
    lanes_.pdaz[k] = static_cast<float>(pat_daz_rad_[k]);
  }
}

std::size_t PacketDecoder::decode_block_into(const std::uint8_t* p, std::size_t b, TimeNs t0,
                                             std::span<LidarPoint> out, std::size_t n) noexcept {
  // The branch-free path stores all 32 channels: straight into the output when there is
  // room, else into a scratch block from which what fits is copied.
  if (out.size() - n >= kChannelsPerBlock) {
    return n + decode_block_fast(p, b, t0, out.data() + n);
  }
  std::array<LidarPoint, kChannelsPerBlock> scratch;
  const std::size_t kept = decode_block_fast(p, b, t0, scratch.data());
  const std::size_t fit = std::min(kept, out.size() - n);
  std::copy_n(scratch.begin(), fit, out.begin() + static_cast<std::ptrdiff_t>(n));
  counters_.output_full += kept - fit;
  return n + fit;
}

bool PacketDecoder::sector_changed(std::uint16_t az) noexcept {
  const auto sector =
      static_cast<std::int64_t>(az) * config_.sectors_per_revolution / kAzimuthUnits;
  // A wrap is a large backward jump; small backward jitter of a slow sensor is not.
  const bool wrapped = az < last_azimuth_ && (last_azimuth_ - az) > kAzimuthUnits / 2;
  const bool changed = last_sector_ >= 0 && (sector != last_sector_ || wrapped);
  last_sector_ = sector;
  last_azimuth_ = az;
  return changed;
}

DecodeResult PacketDecoder::decode(std::span<const std::uint8_t> packet, TimeNs packet_time_ns,
                                   std::span<LidarPoint> out) noexcept {
  DecodeResult result;
  if (!accept_header(packet)) {
    return result;
  }
  const std::uint8_t* p = packet.data();
  double rate = 0.0;
  (void)compute_rate(p, rate);
  prepare_patterns(rate);
  std::size_t n = 0;
  for (std::size_t b = 0; b < kBlocksPerPacket; ++b) {
    const std::uint8_t* block = p + b * kBlockSize;
    const std::uint16_t az = block_azimuth(block);
    if (load_le16(block) != table_->expected_flag[b]) {
      ++counters_.bad_block_flag;
      continue;
    }
    if (az >= kAzimuthUnits) {
      ++counters_.azimuth_out_of_range;
      continue;
    }
    if (sector_changed(az) && !result.has_boundary) {
      result.has_boundary = true;
      result.boundary = n;
    }
    n = config_.reference_path ? decode_block(p, b, packet_time_ns, out, n)
                               : decode_block_into(p, b, packet_time_ns, out, n);
  }
  ++counters_.packets;
  result.count = n;
  result.boundary = result.has_boundary ? result.boundary : n;
  result.accepted = true;
  return result;
}

}  // namespace terrastat::hal::velodyne
