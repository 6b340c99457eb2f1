#pragma once
// The hand-off types on the edges of the task graph (pipeline/stages.hpp) and the
// ring-backed sinks that carry them. Every edge is single-producer single-consumer; every
// capacity is a compile-time power of two checked against the configuration at start-up;
// a full ring refuses and counts (sched::SpscRing::refused), it never blocks.
#include <cstdint>

#include "core/common/pose.hpp"
#include "core/terrain/cell_sink.hpp"
#include "core/terrain/cell_stats.hpp"
#include "core/trav/grid/trav_cell.hpp"
#include "core/trav/grid/trav_sink.hpp"
#include "hal/ins/pose_sink.hpp"
#include "sched/lockfree/spsc_ring.hpp"

namespace terrastat::pipeline {

// lidar task → map task: an assembler slot index (the scan stays in the assembler's pool).
using ScanSlot = std::uint32_t;
inline constexpr std::size_t kScanRingCapacity = 64;
using ScanRing = sched::SpscRing<ScanSlot, kScanRingCapacity>;

// INS task → map task: gated poses in the map frame (the map task owns the history).
inline constexpr std::size_t kPoseRingCapacity = 1024;  // 5 s at 200 Hz
using PoseRing = sched::SpscRing<Pose, kPoseRingCapacity>;

// map task → global-map worker: cells recycled by the local maps, in recycling order.
struct CellHandover {
  CellIndex cell;
  CellStats stats;
};
struct TravHandover {
  CellIndex cell;
  TravCell result;
};
// A scroll by one block of a 300 × 300 map recycles 600 cells; a jump across the whole
// window, 90 000. The worker drains every 10 ms, so 2^17 covers a window jump with margin.
inline constexpr std::size_t kCellRingCapacity = std::size_t{1} << 17U;
inline constexpr std::size_t kTravRingCapacity = std::size_t{1} << 15U;
using CellRing = sched::SpscRing<CellHandover, kCellRingCapacity>;
using TravRing = sched::SpscRing<TravHandover, kTravRingCapacity>;

// Producer-side adapters: the local maps hand over through these on the map task.
class RingCellSink final : public CellSink {
 public:
  explicit RingCellSink(CellRing& ring) noexcept : ring_(ring) {}
  void absorb(CellIndex cell, const CellStats& stats) noexcept override {
    (void)ring_.push(CellHandover{cell, stats});  // a refusal is counted by the ring
  }

 private:
  CellRing& ring_;
};

class RingTravSink final : public TravSink {
 public:
  explicit RingTravSink(TravRing& ring) noexcept : ring_(ring) {}
  void absorb(CellIndex cell, const TravCell& result) noexcept override {
    (void)ring_.push(TravHandover{cell, result});
  }

 private:
  TravRing& ring_;
};

// The INS gate's sink on the INS task.
class RingPoseSink final : public hal::ins::PoseSink {
 public:
  explicit RingPoseSink(PoseRing& ring) noexcept : ring_(ring) {}
  hal::ins::PushResult push(const Pose& pose) noexcept override {
    return ring_.push(pose) ? hal::ins::PushResult::kOk : hal::ins::PushResult::kFull;
  }

 private:
  PoseRing& ring_;
};

}  // namespace terrastat::pipeline
