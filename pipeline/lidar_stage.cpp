#include "pipeline/lidar_stage.hpp"

#include "core/common/top_of_hour.hpp"
#include "hal/ins/time_base.hpp"
#include "hal/velodyne/packet_format.hpp"

namespace terrastat::pipeline {

namespace hv = hal::velodyne;

const char* check_config(const LidarStageConfig& c) noexcept {
  if (c.sectors_per_revolution < 1 || c.sectors_per_revolution > 36) {
    return "lidar.sectors_per_revolution must be in 1..36";
  }
  if (!(c.spin_hz >= 5.0 && c.spin_hz <= 20.0)) {
    return "lidar.spin_hz must be in 5..20 (the sensor's RPM / 60)";
  }
  if (c.scan_slots < 2 || c.scan_slots >= kScanRingCapacity) {
    return "lidar.scan_slots must be in 2..63 (the scan ring holds 64)";
  }
  if (c.scan_capacity_points < hv::kMaxPointsPerPacket || c.scan_capacity_points > (1U << 22U)) {
    return "lidar.scan_capacity_points must hold one packet and at most 4 Mi returns";
  }
  if (!(c.min_range_m >= 0.0) || !(c.max_range_m > c.min_range_m)) {
    return "lidar.min_range_m / max_range_m: need 0 <= min < max";
  }
  if (c.leap_seconds < 0 || c.leap_seconds > 100) {
    return "clock.leap_seconds must be in 0..100";
  }
  return nullptr;
}

bool LidarStage::init(const LidarStageConfig& config, const hv::Calibration& calibration,
                      ScanRing& ring, const char** why) {
  *why = check_config(config);
  if (*why != nullptr) {
    return false;
  }
  config_ = config;
  ring_ = &ring;
  hv::DecoderConfig dc;
  dc.model = config.model;
  dc.min_range_m = config.min_range_m;
  dc.max_range_m = config.max_range_m;
  dc.sectors_per_revolution = config.sectors_per_revolution;
  dc.hdl64e_return_mode = config.hdl64e_return_mode;
  if (!decoder_.init(dc, calibration)) {
    *why = "lidar: the calibration does not match the model or fails validation";
    return false;
  }
  if (!assembler_.init(&decoder_, this, config.scan_slots, config.scan_capacity_points)) {
    *why = "lidar: scan pool sizes refused";
    return false;
  }
  return true;
}

void LidarStage::on_datagram(std::span<const std::uint8_t> payload, RealtimeNs stamp) noexcept {
  if (payload.size() == hv::kPositionPacketSize) {
    ++counters_.position_packets;
    hv::PositionError err = hv::PositionError::kNone;
    if (const auto p = hv::parse_position_packet(payload, &err)) {
      pps_ = p->pps;
    } else {
      ++counters_.position_errors;
    }
    return;
  }
  if (payload.size() != hv::kDataPacketSize) {
    ++counters_.other_datagrams;
    return;
  }
  ++counters_.data_packets;
  counters_.last_data_stamp = stamp;
  // The receive stamp is right to well within the half hour the resolution needs.
  const GpsNs reference = gps_from_realtime(stamp, config_.leap_seconds);
  const auto t =
      resolve_top_of_hour(hv::data_packet_toh_us(payload), reference.ns, config_.leap_seconds);
  if (!t) {
    ++counters_.bad_stamp;
    return;
  }
  if (!order_.admit(GpsNs{*t})) {
    return;  // a duplicate or an overtaken packet, counted by the check
  }
  assembler_.push(payload, *t);
}

}  // namespace terrastat::pipeline
