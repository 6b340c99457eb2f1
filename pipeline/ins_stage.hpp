#pragma once
// The INS stage (INS task): NovAtel bytes from any transport → framer (CRC) → decoder →
// InsGate → gated poses on the pose ring for the map task, which owns the pose history.
// Everything is counted per cause in the framer, decoder and gate. No allocation, no
// blocking; bounded by the bytes offered.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/terrain/map_file.hpp"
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
  // The map frame's origin on the Earth (the first position the gate accepted: the local
  // ENU frame's origin, docs/frames.md), for the map files; not set before that. Written
  // once by the INS task: read it from that task, or once the tasks have stopped.
  [[nodiscard]] MapGeodeticOrigin geodetic_origin() const noexcept {
    if (!gate_.frame()) {
      return {};
    }
    constexpr double kDegPerRad = 57.295779513082320876798;  // 180 / pi
    const hal::ins::Geodetic& g = gate_.frame()->origin();
    // The gate took degrees within range; the round trip through radians may leave 1 ulp.
    return {.set = true,
            .latitude_deg = std::clamp(g.latitude_rad * kDegPerRad, -90.0, 90.0),
            .longitude_deg = std::clamp(g.longitude_rad * kDegPerRad, -180.0, 180.0),
            .height_m = g.height_m};
  }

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
