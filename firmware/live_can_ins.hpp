#pragma once
// The live INS source over CAN ([ins] source = "can"): a CAN_RAW socket on
// [ins] can_interface, read non-blocking, each frame through hal/ins's InsCanDecoder
// (NMEA 2000 fast-packet reassembly; NovAtel INSPVACMP + INSPVASDCMP, or NMEA 2000 127257
// attitude with 129025/129029 position) into an InsSample, and each sample into the
// pipeline's INS stage: the same gate and pose ring as the serial path's decoded logs.
//
// Time: a frame's kernel receive stamp (SO_TIMESTAMPNS, CLOCK_REALTIME; when the kernel
// attached none, CLOCK_REALTIME at the read, counted) converted to GPS in
// pipeline/clock_domains.hpp is the decoder's receive time (the NMEA 2000 PGNs carry no
// time of their own; NovAtel's CMP logs do and use theirs). Clock evidence as the serial
// source: each accepted pose's GPS time and the CLOCK_MONOTONIC time of its read feed
// hal/ins GpsHostClock, whose estimate is the run's monotonic <-> GPS mapping (for NMEA 2000
// sources that is the host's realtime clock again, as before any pose).
//
// Thread role: poll() by the INS task only; gps_minus_mono() from any task (one word,
// relaxed, as LiveInsSource). open() is start-up (socket, options; may fail with a reason).
// poll() never allocates, never blocks and reads at most kMaxFramesPerJob frames per job;
// every outcome is counted by cause (here, in the decoder and the fast-packet assembler).
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include "config/firmware_config.hpp"
#include "firmware/input_source.hpp"
#include "hal/can/can_rx_port.hpp"
#include "hal/can/socketcan.hpp"
#include "hal/ins/ins_can.hpp"
#include "hal/ins/time_base.hpp"

namespace terrastat::firmware {

struct LiveCanInsCounters {
  std::uint64_t polls = 0;
  std::uint64_t frames = 0;          // data frames read (every one offered to the decoder)
  std::uint64_t samples = 0;         // INS solutions completed and handed to the gate
  std::uint64_t error_frames = 0;    // bus error frames (CanSocket::last_error has the last)
  std::uint64_t link_down = 0;       // reads refused: the interface is down
  std::uint64_t receive_errors = 0;  // other failed reads (malformed, OS error)
  std::uint64_t no_stamp = 0;        // frames without a kernel stamp: read time used
  std::uint64_t frame_limit = 0;     // jobs that left frames for the next job
};

class LiveCanInsSource final : public InsSource {
 public:
  // An INS at 200 Hz sends ~1.4 k frames/s over NMEA 2000 fast packets (INSPVACMP 5 frames,
  // INSPVASDCMP 5 at its own rate): 7 per 5 ms job; 256 leaves room for bursts.
  static constexpr int kMaxFramesPerJob = 256;

  // Opens a classic-CAN CAN_RAW socket on c.ins_can_interface with receive stamps and error
  // frames. False with the reason in *error (bad name, missing interface, socket refused).
  bool open(const config::LiveInputConfig& c, int leap_seconds, std::string* error);
  // The same source reading `port` (not owned; it must outlive the source) instead of a
  // socket: the seam for tests and other transports.
  void open_port(hal::CanRxPort& port, int leap_seconds) noexcept;

  std::size_t poll(pipeline::GpsNs now, pipeline::Pipeline& p) noexcept override;
  [[nodiscard]] std::optional<TimeNs> gps_minus_mono(pipeline::MonoNs now) const noexcept override;

  [[nodiscard]] const LiveCanInsCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const hal::ins::InsCanStats& decoder() const noexcept { return decoder_.stats(); }
  [[nodiscard]] const hal::n2k::FastPacketStats& fast_packets() const noexcept {
    return decoder_.fast_packet_stats();
  }
  [[nodiscard]] const hal::ins::ClockMappingStats& clock() const noexcept { return clock_.stats(); }
  [[nodiscard]] const hal::CanSocket& socket() const noexcept { return socket_; }

 private:
  void observe_clock(const pipeline::Pipeline& p, TimeNs read_mono) noexcept;

  hal::CanSocket socket_;
  std::optional<hal::SocketRxPort> socket_port_;
  hal::CanRxPort* port_ = nullptr;
  hal::ins::InsCanDecoder decoder_;
  int leap_seconds_ = 0;
  hal::ins::GpsHostClock clock_;
  std::uint64_t poses_seen_ = 0;
  std::atomic<TimeNs> gps_minus_mono_{0};
  std::atomic<bool> mapped_{false};
  LiveCanInsCounters counters_;
};

}  // namespace terrastat::firmware
