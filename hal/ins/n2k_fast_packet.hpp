#pragma once
// J1939 identifiers and NMEA 2000 fast-packet reassembly on byte buffers (no sockets), so
// the INS-over-CAN codec is testable anywhere; SocketCAN lives in hal/can.
//
// Fast packet: frame 0 = [seq<<5 | 0][total length][6 data bytes]; frame n = [seq<<5 | n]
// [7 data bytes]; up to 32 frames, 223 bytes. Messages are keyed by (source, PGN); a fixed
// number of slots holds those in progress. Every irregularity is counted: a frame out of
// order or from another sequence aborts the message (a lost frame cannot be recovered).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/common/time.hpp"
#include "hal/can/can_frame.hpp"

namespace terrastat::hal::n2k {

struct J1939Id {
  std::uint8_t priority = 6;
  std::uint32_t pgn = 0;
  std::uint8_t source = 0;
  std::uint8_t destination = 0xFF;  // PDU1 only; 0xFF (global) for PDU2
};

J1939Id parse_j1939_id(std::uint32_t id29) noexcept;
std::uint32_t make_j1939_id(const J1939Id& id) noexcept;

inline constexpr std::size_t kFastPacketMax = 223;

struct FastPacketMessage {
  std::uint32_t pgn = 0;
  std::uint8_t source = 0;
  std::span<const std::uint8_t> payload;  // valid until the next push()
};

struct FastPacketStats {
  std::uint64_t frames = 0;
  std::uint64_t completed = 0;
  std::uint64_t not_extended = 0;     // 11-bit frame offered: not NMEA 2000
  std::uint64_t bad_frame = 0;        // DLC too short, or declared length > 223
  std::uint64_t orphan = 0;           // continuation with no message in progress
  std::uint64_t sequence_errors = 0;  // wrong sequence counter or frame index: aborted
  std::uint64_t restarted = 0;        // new frame 0 while the previous was incomplete
  std::uint64_t stale = 0;            // in-progress message older than max_age: dropped
  std::uint64_t no_slot = 0;          // more concurrent messages than slots
};

class FastPacketAssembler {
 public:
  static constexpr std::size_t kSlots = 8;

  explicit FastPacketAssembler(TimeNs max_age_ns = 750 * kNsPerMs) noexcept
      : max_age_ns_(max_age_ns) {}

  // Feeds one frame received at t_ns; true when it completed a message.
  bool push(const CanFrame& frame, TimeNs t_ns, FastPacketMessage& out) noexcept;
  [[nodiscard]] const FastPacketStats& stats() const noexcept { return stats_; }

 private:
  struct Slot {
    bool active = false;
    std::uint32_t pgn = 0;
    std::uint8_t source = 0;
    std::uint8_t sequence = 0;
    std::uint8_t next_index = 0;
    std::size_t length = 0;
    std::size_t received = 0;
    TimeNs started_ns = 0;
    std::array<std::uint8_t, kFastPacketMax + 7> data{};
  };
  Slot* find(std::uint32_t pgn, std::uint8_t source, TimeNs t_ns) noexcept;
  Slot* claim(TimeNs t_ns) noexcept;
  bool start(const CanFrame& f, const J1939Id& id, TimeNs t_ns, FastPacketMessage& out) noexcept;

  TimeNs max_age_ns_;
  FastPacketStats stats_;
  std::array<Slot, kSlots> slots_{};
};

// Splits a payload into fast-packet frames (for tests and the simulator). Returns the
// number of frames written, 0 if the payload or `out` is too small/large.
std::size_t encode_fast_packet(const J1939Id& id, std::uint8_t sequence,
                               std::span<const std::uint8_t> payload,
                               std::span<CanFrame> out) noexcept;

}  // namespace terrastat::hal::n2k
