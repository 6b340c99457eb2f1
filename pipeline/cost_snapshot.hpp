#pragma once
// The published traversal-cost snapshot: what the map task hands to the cost-publication
// task (CAN) and to tests, through a sched::TripleBuffer. A fixed-size POD so that the
// triple buffer can hold it (TravLayer needs a config to construct) and a copy never
// allocates. The cells are unwrapped from the ring: row-major from `origin`, nx × ny used
// of the kMaxSide² capacity (checked against the configuration at start-up).
#include <array>
#include <cstdint>
#include <span>
#include <type_traits>

#include "core/common/time.hpp"
#include "core/trav/grid/trav_layer.hpp"

namespace terrastat::pipeline {

inline constexpr std::int32_t kSnapshotMaxSide = 256;  // traversability cells per side
inline constexpr std::uint8_t kCostUnknown = 255;      // no data: never a cost of 0
inline constexpr std::uint8_t kCostScale = 250;        // P(O) = 1 → 250

// Why a snapshot may not be used as fresh (bits of CostSnapshot::flags).
enum SnapshotFlag : std::uint32_t {
  kSnapshotValid = 1U << 0U,     // cells describe the terrain at `watermark_gps_ns`
  kSnapshotStale = 1U << 1U,     // no map update since the previous snapshot
  kSnapshotNoPose = 1U << 2U,    // the INS gave no pose: ingest stopped
  kSnapshotNoLidar = 1U << 3U,   // no scan arrived within the lidar timeout
  kSnapshotShutdown = 1U << 4U,  // output invalid: the firmware is stopping
};

struct CostSnapshot {
  std::uint64_t sequence = 0;   // 1, 2, ... per publication; 0 = never published
  TimeNs watermark_gps_ns = 0;  // every scan at or before this time is in the cells
  TimeNs release_mono_ns = 0;   // the map job's release (latency accounting only)
  std::int32_t origin_x = 0;    // global traversability cell of cost[0]
  std::int32_t origin_y = 0;
  std::int32_t nx = 0;
  std::int32_t ny = 0;
  float resolution_m = 0.0F;
  std::uint32_t flags = 0;
  std::uint32_t known_cells = 0;
  std::uint64_t scans_ingested = 0;  // since start
  double vehicle_x_m = 0.0;          // the vehicle at the watermark (map frame, ENU)
  double vehicle_y_m = 0.0;
  double vehicle_yaw_rad = 0.0;  // from east, counter-clockwise
  // Quantised P(O): round(P(O) · 250), kCostUnknown where the cell has no data.
  std::array<std::uint8_t, static_cast<std::size_t>(kSnapshotMaxSide) * kSnapshotMaxSide> cost{};
  // The P(O) each cost was rounded from (-1 where unknown), same order: for consumers that
  // quantise differently (the CAN encoder) and for the determinism hash, which must see a
  // change that rounding would hide.
  std::array<float, static_cast<std::size_t>(kSnapshotMaxSide) * kSnapshotMaxSide> p_obstacle{};

  [[nodiscard]] bool valid() const noexcept { return (flags & kSnapshotValid) != 0U; }
  [[nodiscard]] std::span<const std::uint8_t> cells() const noexcept {
    return {cost.data(), static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny)};
  }
  [[nodiscard]] std::span<const float> probabilities() const noexcept {
    return {p_obstacle.data(), static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny)};
  }
};
static_assert(std::is_trivially_copyable_v<CostSnapshot>);

// round(p * 250) for p clamped to [0, 1] (NaN to 0), halves away from zero, as lround: for
// 0 <= x < 2^23 the truncation q is exact and so is x - q (x's own fraction bits), so
// "q + (x - q >= 0.5)" is lround(x) bit for bit, without libm's call (which took a third of
// the snapshot's cost) and in a form the compiler vectorises.
inline std::uint8_t quantise_p(float p) noexcept {
  p = p > 0.0F ? p : 0.0F;  // NaN too: lround(NaN) gave 0 as well
  p = p < 1.0F ? p : 1.0F;
  const float x = p * static_cast<float>(kCostScale);
  const auto q = static_cast<std::int32_t>(x);
  return static_cast<std::uint8_t>(q + (x - static_cast<float>(q) >= 0.5F ? 1 : 0));
}

// Quantises one cell: P(O) in [0, 1] → 0..250 (nearest, from a float: identical on every
// target), unknown → kCostUnknown.
inline std::uint8_t quantise_cost(const TravCell& c) noexcept {
  return c.known() ? quantise_p(c.p_obstacle) : kCostUnknown;
}

// One cell as the snapshot publishes it: P(O) (-1: unknown) and its cost code. True when
// known. The one rule fill_cells and SnapshotCells share.
inline bool publish_cell(const TravCell& c, float& p, std::uint8_t& cost) noexcept {
  const bool k = c.known();
  p = k ? c.p_obstacle : -1.0F;
  cost = quantise_cost(c);
  return k;
}

// The snapshot's window fields from the layer: origin, size, resolution (fill_cells and
// SnapshotCells::fill share it).
void fill_window(const TravLayer& layer, CostSnapshot& out) noexcept;

// Fills the snapshot's geometry and cells from a layer (nx, ny ≤ kSnapshotMaxSide, checked
// at start-up). Leaves sequence, times and flags to the caller. No allocation.
void fill_cells(const TravLayer& layer, CostSnapshot& out) noexcept;

// FNV-1a 64 over the fields that describe the published output (sequence, watermark,
// geometry, flags, costs, probabilities; the arrays a 64-bit word at a time), chained from
// `seed`. Release times are left out: they belong to the clock the run happened on, not to
// the output.
std::uint64_t snapshot_hash(const CostSnapshot& s, std::uint64_t seed) noexcept;
inline constexpr std::uint64_t kHashSeed = 14695981039346656037ULL;

// nullptr when a traversability window of nx × ny fits a snapshot.
const char* check_snapshot_fits(std::int32_t nx, std::int32_t ny) noexcept;

}  // namespace terrastat::pipeline
