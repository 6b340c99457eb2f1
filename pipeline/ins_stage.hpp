#pragma once
// The INS stage (INS task): NovAtel bytes from any transport → framer (CRC) → decoder →
// InsGate → gated poses on the pose ring for the map task, which owns the pose history.
// Everything is counted per cause in the framer, decoder and gate. No allocation, no
// blocking; bounded by the bytes offered.
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/ins/ins_gate.hpp"
#include "hal/ins/ins_sample.hpp"
#include "hal/ins/novatel_decode.hpp"
#include "hal/ins/novatel_framer.hpp"
#include "pipeline/clock_domains.hpp"
#include "pipeline/handoff.hpp"

namespace terrastat::pipeline {

struct InsCounters {
  std::uint64_t messages = 0;
  std::uint64_t poses = 0;  // accepted by the gate and taken by the ring
  GpsNs last_pose;          // time of the newest accepted pose
};

class InsStage {
 public:
  InsStage(const hal::ins::InsGateConfig& gate, PoseRing& ring) noexcept
      : sink_(ring), gate_(gate, sink_) {}

  // Feeds every byte of `bytes` (in pieces as the framer takes them).
  void on_bytes(std::span<const std::byte> bytes) noexcept;
  // One solution decoded by another transport (NovAtel or NMEA 2000 over CAN, hal/ins
  // ins_can.hpp) through the same gate and ring.
  void on_sample(const hal::ins::InsSample& sample) noexcept;
  // End of a stream: the framer counts what is left as truncated.
  void finish() noexcept { framer_.finish(); }

  [[nodiscard]] const hal::novatel::FramerStats& framer() const noexcept { return framer_.stats(); }
  [[nodiscard]] const hal::novatel::DecodeStats& decoder() const noexcept { return decode_; }
  [[nodiscard]] const hal::ins::InsGateStats& gate() const noexcept { return gate_.stats(); }
  [[nodiscard]] std::uint32_t last_status() const noexcept { return gate_.last_status(); }
  [[nodiscard]] const InsCounters& counters() const noexcept { return counters_; }

 private:
  void drain_frames() noexcept;

  RingPoseSink sink_;
  hal::ins::InsGate gate_;
  hal::novatel::Framer framer_;
  hal::novatel::DecodeStats decode_;
  hal::novatel::Message message_;
  InsCounters counters_;
};

}  // namespace terrastat::pipeline
