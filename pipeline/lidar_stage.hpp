#pragma once
// The lidar stage (lidar task): Velodyne datagrams → decode → scan/sector assembly →
// slot indices on the scan ring for the map task. Position packets keep the PPS state.
// Each data packet's top-of-hour stamp is resolved to GPS time against its receive stamp
// (CLOCK_REALTIME → GPS in clock_domains.hpp), so every return carries GPS time; then the
// order check (packet_order.hpp) drops duplicates and overtaken packets and counts losses.
// init() allocates the scan pool; on_datagram() allocates nothing, never blocks.
#include <cstdint>
#include <span>

#include "hal/velodyne/calibration.hpp"
#include "hal/velodyne/decoder.hpp"
#include "hal/velodyne/model.hpp"
#include "hal/velodyne/position_packet.hpp"
#include "hal/velodyne/scan_assembler.hpp"
#include "pipeline/clock_domains.hpp"
#include "pipeline/handoff.hpp"
#include "pipeline/packet_order.hpp"

namespace terrastat::pipeline {

struct LidarStageConfig {
  hal::velodyne::Model model = hal::velodyne::Model::kVlp16;
  std::uint32_t sectors_per_revolution = 10;  // one scan per sector: lower latency
  // The sensor's motor setting (its web page's RPM / 60), revolutions a second: not used to
  // decode (azimuths come in the packets), only to size the scan buffers at start-up
  // (scan_buffers.hpp). 5..20 Hz, the Velodyne range.
  double spin_hz = 10.0;
  // 24 needed at 10 Hz x 10 sectors with the default waits (scan_buffers.hpp); 32 leaves room.
  std::uint32_t scan_slots = 32;             // < kScanRingCapacity
  std::size_t scan_capacity_points = 16384;  // returns per scan buffer
  double min_range_m = 0.0;
  double max_range_m = 500.0;
  int leap_seconds = kDefaultLeapSeconds;
  // HDL-64E only: its return mode (the packets carry it in status bytes not parsed; see
  // hal::velodyne::DecoderConfig::hdl64e_return_mode).
  hal::velodyne::ReturnMode hdl64e_return_mode = hal::velodyne::ReturnMode::kStrongest;
};

const char* check_config(const LidarStageConfig& c) noexcept;

struct LidarCounters {
  std::uint64_t data_packets = 0;
  std::uint64_t position_packets = 0;
  std::uint64_t other_datagrams = 0;  // neither size
  std::uint64_t bad_stamp = 0;        // top-of-hour stamp could not be resolved
  std::uint64_t position_errors = 0;
  RealtimeNs last_data_stamp;  // receive stamp of the newest data packet
};

class LidarStage final : public hal::velodyne::ScanSink {
 public:
  // False (with the reason in *why) on a bad configuration or calibration.
  bool init(const LidarStageConfig& config, const hal::velodyne::Calibration& calibration,
            ScanRing& ring, const char** why);

  void on_datagram(std::span<const std::uint8_t> payload, RealtimeNs stamp) noexcept;
  // End of a capture: publish the scan being filled.
  void flush() noexcept { assembler_.flush(); }

  // Consumer side (map task).
  [[nodiscard]] const hal::velodyne::Scan& scan(ScanSlot slot) const noexcept {
    return assembler_.scan(slot);
  }
  void release(ScanSlot slot) noexcept { assembler_.release(slot); }

  bool try_publish(std::uint32_t slot) noexcept override { return ring_->push(slot); }

  [[nodiscard]] const LidarCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const hal::velodyne::DecodeCounters& decoder() const noexcept {
    return decoder_.counters();
  }
  [[nodiscard]] const hal::velodyne::AssemblerCounters& assembler() const noexcept {
    return assembler_.counters();
  }
  [[nodiscard]] const PacketOrderCounters& packet_order() const noexcept {
    return order_.counters();
  }
  [[nodiscard]] hal::velodyne::PpsStatus pps() const noexcept { return pps_; }

 private:
  LidarStageConfig config_;
  hal::velodyne::PacketDecoder decoder_;
  hal::velodyne::ScanAssembler assembler_;
  PacketOrderCheck order_;
  ScanRing* ring_ = nullptr;
  LidarCounters counters_;
  hal::velodyne::PpsStatus pps_ = hal::velodyne::PpsStatus::kAbsent;
};

}  // namespace terrastat::pipeline
