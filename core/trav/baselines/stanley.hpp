#pragma once
// Baseline 2 (paper §6; Thrun et al. 2006, "Stanley"): probabilistic terrain analysis on
// point pairs. Within each traversability cell, every pair of recent returns (z_i, t_i),
// (z_j, t_j) is tested: the pair indicates an obstacle with probability
//   P(|Z_i − Z_j| > δ),  Z_i − Z_j ~ N(z_i − z_j, 2σ_0² + q·|t_i − t_j|),
// i.e. the vertical error of two returns grows with the time between them (pose drift,
// modelled as a random walk of rate q). The cell's P(O) is the largest over its pairs, so
// Stanley's rule "obstacle if some pair exceeds α" is trinary(cell, α).
//
// The terrain map keeps only moments, so this needs its own per-return store: a fixed
// capacity of the most recent returns per cell, fed alongside the terrain map.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/common/time.hpp"
#include "core/terrain/ring_window.hpp"
#include "core/trav/grid/trav_layer.hpp"

namespace terrastat {

struct StanleyConfig {
  double delta_m = 0.15;              // δ: Stanley's obstacle height for a point pair
  double sigma0_m = 0.02;             // vertical noise of one return (1σ)
  double drift_var_m2_per_s = 0.002;  // q: growth of the pair variance with |t_i − t_j|
  double max_age_s = 5.0;             // returns older than this (at analysis) are ignored
  std::uint32_t capacity = 8;         // returns kept per cell (the most recent)
};

const char* check_config(const StanleyConfig& c) noexcept;

struct TimedReturn {
  double z = 0.0;
  TimeNs t_ns = 0;
};

// Fixed-capacity per-cell store of recent returns on the traversability cells' ring rule.
class ReturnStore {
 public:
  // nx, ny, origin, resolution: those of the terrain map's block window (TravGrid's).
  // Throws std::invalid_argument (initialisation only) when check_config fails.
  ReturnStore(std::int32_t nx, std::int32_t ny, CellIndex origin, double resolution_m,
              const StanleyConfig& config);

  // A map-frame return. False (and counted) when outside the window or not finite.
  bool add(double x, double y, double z, TimeNs t_ns) noexcept;
  // Follows the terrain map's block window; cells that leave are emptied.
  void follow(CellIndex origin) noexcept;

  [[nodiscard]] const RingWindow& window() const noexcept { return window_; }
  [[nodiscard]] double resolution() const noexcept { return resolution_; }
  [[nodiscard]] std::uint32_t capacity() const noexcept { return capacity_; }
  // The stored returns of the cell at a slot (at most capacity(), in no particular order).
  [[nodiscard]] std::span<const TimedReturn> returns_at(std::size_t slot) const noexcept {
    return {&returns_[slot * capacity_], count_[slot]};
  }
  [[nodiscard]] std::uint64_t overwritten() const noexcept { return overwritten_; }
  [[nodiscard]] std::uint64_t dropped_outside() const noexcept { return dropped_outside_; }
  [[nodiscard]] std::uint64_t dropped_invalid() const noexcept { return dropped_invalid_; }

 private:
  RingWindow window_;
  double resolution_;
  std::uint32_t capacity_;
  std::vector<TimedReturn> returns_;  // capacity_ per slot
  std::vector<std::uint32_t> count_;  // stored per slot
  std::vector<std::uint32_t> next_;   // slot's oldest entry, overwritten when full
  std::uint64_t overwritten_ = 0;
  std::uint64_t dropped_outside_ = 0;
  std::uint64_t dropped_invalid_ = 0;
};

class StanleyAnalysis {
 public:
  StanleyAnalysis(const ReturnStore& store, const StanleyConfig& config);
  // Every cell from the store's returns no older than max_age_s before now_ns.
  void run(const ReturnStore& store, TimeNs now_ns) noexcept;
  [[nodiscard]] const TravLayer& layer() const noexcept { return layer_; }

 private:
  [[nodiscard]] TravCell cell(std::span<const TimedReturn> r, TimeNs now_ns) const noexcept;
  StanleyConfig config_;
  TravLayer layer_;
};

}  // namespace terrastat
