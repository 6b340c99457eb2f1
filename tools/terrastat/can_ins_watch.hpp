#pragma once
// The socket-free part of `terrastat ins --can IF`: CAN frames (with their receive time) in,
// the once-a-second bring-up summary out. Each frame goes through hal/ins's InsCanDecoder,
// the decoder terrastatd's INS-over-CAN source uses (firmware/live_can_ins.hpp: NMEA 2000
// fast-packet reassembly, NovAtel INSPVACMP + INSPVASDCMP or NMEA 2000 127257 with
// 129025/129029), so what the view shows is what the firmware would make of the bus.
//
// Per second: the source (NovAtel CMP logs or standard NMEA 2000 PGNs, from the PGNs seen),
// frames, the PGNs seen (frames of each), INS solutions completed, error frames
// and drops by cause (fast-packet sequence errors, orphans, bad frames; bad payloads, CMP
// logs before the week is known), other traffic (11-bit frames, PGNs the decoder ignores); time
// sync: the last solution's GPS week and seconds and its latency against the frame's receive time
// (host realtime mapped to GPS with the leap-second count: a receiver's latency plus the two
// clocks' disagreement); the last fix (latitude, longitude, height, INS status, sigmas).
//
// Tools only: allocates (std::map of PGNs, strings), not for a real-time path. Not
// thread-safe: one caller.
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "core/common/time.hpp"
#include "hal/can/can_frame.hpp"
#include "hal/ins/ins_can.hpp"
#include "hal/ins/ins_sample.hpp"

namespace terrastat::cli {

struct CanInsWatchTotals {
  std::uint64_t frames = 0;        // data frames offered to the decoder
  std::uint64_t error_frames = 0;  // bus error frames the socket delivered
  std::uint64_t link_down = 0;     // reads refused: the interface is down
  std::uint64_t standard = 0;      // 11-bit frames: not NMEA 2000 (other traffic, not drops)
  std::uint64_t samples = 0;       // INS solutions completed
};

class CanInsWatch {
 public:
  // One data frame received at t_rx_gps_ns (the frame's receive time on the GPS scale).
  void frame(const hal::CanFrame& f, TimeNs t_rx_gps_ns);
  void error_frame() { ++totals_.error_frames; }
  void link_down() { ++totals_.link_down; }

  // The status since the previous call (counts per interval; `block`: one item a line, for
  // a terminal; otherwise one line), headed by `label`, then starts a new interval.
  std::string status(const std::string& label, double elapsed_s, bool block);
  // Lines status(…, true) has, for redrawing in place.
  static constexpr int kBlockLines = 5;

  [[nodiscard]] const CanInsWatchTotals& totals() const noexcept { return totals_; }
  [[nodiscard]] const hal::ins::InsCanStats& decoder() const noexcept { return decoder_.stats(); }
  [[nodiscard]] const hal::n2k::FastPacketStats& fast_packets() const noexcept {
    return decoder_.fast_packet_stats();
  }
  [[nodiscard]] const std::optional<hal::ins::InsSample>& last_fix() const noexcept {
    return last_;
  }
  // The last solution's latency: its frame's receive time minus the solution's own time
  // (ns; 0 for NMEA 2000 sources, which are stamped on receipt), once a solution arrived.
  [[nodiscard]] std::optional<TimeNs> last_latency_ns() const noexcept { return latency_ns_; }
  // Drops of every cause, decoder and fast-packet assembler together (frames of other
  // traffic, 11-bit or of PGNs the decoder does not read, are not drops).
  [[nodiscard]] std::uint64_t drops() const noexcept;

 private:
  hal::ins::InsCanDecoder decoder_;
  CanInsWatchTotals totals_;
  CanInsWatchTotals prev_;
  std::uint64_t prev_drops_ = 0;
  std::map<std::uint32_t, std::uint64_t> pgns_;  // this interval: PGN -> frames
  std::optional<hal::ins::InsSample> last_;
  std::optional<TimeNs> latency_ns_;
};

}  // namespace terrastat::cli
