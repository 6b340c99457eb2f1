#pragma once
// The order check on a lidar's data packets (lidar task), before they are decoded. A
// Velodyne stamps every data packet with its firing time, strictly increasing at a fixed
// period (552.96 µs for the HDL-32E, 1327.2 µs for the VLP-16, half of that in dual return;
// the shipped captures in ../shared/data have no repeated or backward stamp). What the
// network does to that stream, each counted by cause:
//   - a stamp equal to the last accepted one: a duplicate (a switch or a replayer repeating
//     a datagram); dropped, or its returns would be mapped twice and weigh double;
//   - a stamp earlier than the last accepted one by up to kReorderWindowNs: a packet
//     overtaken on the way; dropped, since the scan it belongs to has moved on (sectors are
//     cut on azimuth, and the map task ingests by event time: a late packet would land in
//     the next sector out of place);
//   - earlier by more than that, or later by kSilenceNs or more: a jump of the stream's
//     clock (a sensor restart, a PPS resync, a replay starting over; forward, the sensor
//     silent for a while). Taken only once the new timeline has held for kConfirmNs of its
//     own stamps with no packet of the old one in between; the packets held meanwhile are
//     dropped (counted). One stray or hostile datagram with a far-off stamp therefore
//     cannot move the check's clock, and a flood of stale copies interleaved with the live
//     stream never confirms (every live packet restarts the confirmation);
//   - a stamp later than the last by more than 1.5 periods and less than kSilenceNs: lost
//     packets, estimated as the gap in periods minus one.
// The period is learned from the stream: the mean of the gaps within 1.5× the smallest gap
// seen (a lost packet only lengthens gaps, so the smallest is a true period, to the stamps'
// 1 µs resolution), so the check needs no per-model table and follows dual return.
// No allocation, no system call, O(1) per packet; one thread (the lidar task) owns it.
#include <cstdint>

#include "pipeline/clock_domains.hpp"

namespace terrastat::pipeline {

struct PacketOrderCounters {
  std::uint64_t accepted = 0;
  std::uint64_t duplicates = 0;        // dropped
  std::uint64_t out_of_order = 0;      // dropped
  std::uint64_t clock_jumps_back = 0;  // confirmed
  std::uint64_t silences = 0;          // confirmed forward jumps of kSilenceNs or more
  std::uint64_t held_at_jump = 0;      // dropped while a jump was being confirmed
  std::uint64_t lost_packets = 0;      // estimated from gaps shorter than kSilenceNs
};

class PacketOrderCheck {
 public:
  // A stamp this far before the last accepted one is a reordered packet; farther, a jump.
  static constexpr TimeNs kReorderWindowNs = 100'000'000;  // 100 ms: > any switch's queue
  static constexpr TimeNs kSilenceNs = 1'000'000'000;      // 1 s
  // Half a revolution at 10 Hz: what a real restart costs, against any number of strays.
  static constexpr TimeNs kConfirmNs = 50'000'000;

  // True: decode the packet. False: drop it (a duplicate or a late packet, counted).
  bool admit(GpsNs t) noexcept;

  [[nodiscard]] const PacketOrderCounters& counters() const noexcept { return counters_; }
  // The learned packet period (ns; 0 until two packets in a row were seen).
  [[nodiscard]] double period_ns() const noexcept {
    return period_count_ > 0
               ? static_cast<double>(period_sum_ns_) / static_cast<double>(period_count_)
               : 0.0;
  }

 private:
  void learn(TimeNs gap) noexcept;
  bool consider_jump(GpsNs t, bool back) noexcept;

  bool have_last_ = false;
  GpsNs last_{};
  bool jump_pending_ = false;      // a candidate timeline is being confirmed ...
  GpsNs jump_first_{};             // ... since this stamp ...
  GpsNs jump_last_{};              // ... and has reached this one
  TimeNs min_gap_ns_ = 0;          // 0: none yet
  TimeNs period_sum_ns_ = 0;       // the gaps within 1.5× min_gap_ns_ ...
  std::int64_t period_count_ = 0;  // ... and how many (saturated: see learn())
  PacketOrderCounters counters_{};
};

}  // namespace terrastat::pipeline
