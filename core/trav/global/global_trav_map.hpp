#pragma once
// The global traversability map (paper §3.5; docs/traversability.md), dense over a fixed extent at
// the traversability resolution (the unbounded product map is TiledTravMap,
// global_trav_map_tiled.hpp; this form is its window for renderers and single files).
// Each visit's obstacle probability τ = P(O) is fused with the stored one by variance weighting,
//   τ' = (σ_v² τ_u + σ_u² τ_v) / (σ_u² + σ_v²),  σ'² = σ_u² σ_v² / (σ_u² + σ_v²),
// and the fused variance is kept, or the next revisit could not be fused (the paper prints
// only τ'). The variance of a visit is the step variance σ_Δz² its P(O) was computed with.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/common/byte_io.hpp"
#include "core/terrain/global_terrain_map.hpp"
#include "core/terrain/map_file.hpp"
#include "core/trav/grid/trav_sink.hpp"

namespace terrastat {

struct GlobalTravCell {
  double tau = 0.0;          // fused P(O)
  double variance = 0.0;     // fused variance
  std::uint32_t visits = 0;  // 0: never observed (unknown)
  std::uint32_t reserved = 0;
  [[nodiscard]] bool known() const noexcept { return visits != 0; }
};

// Fuses one visit (τ ∈ [0, 1], σ² already floored, both finite) into `c` (eq. above); the
// dense and the tiled maps share it so that they fuse bit for bit alike.
inline void fuse_visit(GlobalTravCell& c, double tau, double v) noexcept {
  if (c.visits == 0) {
    c.tau = tau;
    c.variance = v;
  } else {
    const double sum = c.variance + v;
    c.tau = (v * c.tau + c.variance * tau) / sum;
    c.variance = c.variance * v / sum;
  }
  c.visits += c.visits != UINT32_MAX ? 1U : 0U;
}

// A visit the maps accept: τ a probability, σ² finite.
inline bool fusable_visit(double tau, double variance) noexcept {
  return tau >= 0.0 && tau <= 1.0 && std::isfinite(variance);
}

class GlobalTravMap final : public TravSink {
 public:
  // config.resolution_m is the traversability resolution (0.4 m by default). Variances
  // below min_variance (e.g. the heuristic baseline's 0) are raised to it. Throws
  // std::invalid_argument (initialisation only) on a bad grid.
  explicit GlobalTravMap(const GlobalMapConfig& config, double min_variance = 1e-6);
  explicit GlobalTravMap(const GridSpec& grid, double min_variance = 1e-6);

  void absorb(CellIndex cell, const TravCell& result) noexcept override;
  // One visit with an explicit (τ, σ²), for replays and tests.
  void fuse(CellIndex cell, double tau, double variance) noexcept;

  [[nodiscard]] bool contains(CellIndex g) const noexcept {
    return g.x >= grid_.origin.x && g.x - grid_.origin.x < grid_.nx && g.y >= grid_.origin.y &&
           g.y - grid_.origin.y < grid_.ny;
  }
  [[nodiscard]] const GlobalTravCell* find(CellIndex g) const noexcept {
    return contains(g) ? &cells_[index(g)] : nullptr;
  }
  [[nodiscard]] const GridSpec& grid() const noexcept { return grid_; }
  [[nodiscard]] std::span<const GlobalTravCell> cells() const noexcept { return cells_; }
  [[nodiscard]] std::span<GlobalTravCell> mutable_cells() noexcept { return cells_; }
  [[nodiscard]] std::uint64_t fused() const noexcept { return fused_; }
  [[nodiscard]] std::uint64_t dropped_outside() const noexcept { return dropped_outside_; }
  [[nodiscard]] std::uint64_t dropped_unknown() const noexcept { return dropped_unknown_; }
  [[nodiscard]] std::uint64_t dropped_invalid() const noexcept { return dropped_invalid_; }

 private:
  [[nodiscard]] std::size_t index(CellIndex g) const noexcept {
    return static_cast<std::size_t>(g.y - grid_.origin.y) * static_cast<std::size_t>(grid_.nx) +
           static_cast<std::size_t>(g.x - grid_.origin.x);
  }

  GridSpec grid_;
  double min_variance_;
  std::vector<GlobalTravCell> cells_;
  std::uint64_t fused_ = 0;
  std::uint64_t dropped_outside_ = 0;
  std::uint64_t dropped_unknown_ = 0;
  std::uint64_t dropped_invalid_ = 0;
};

// Persistence in the map file family (core/terrain/map_file.hpp), kind kTraversability,
// 24-byte records: tau f64, variance f64, visits u32, reserved u32. decode refuses a record
// that would put NaN or an impossible probability into a map.
inline constexpr std::size_t kTravRecordBytes = 24;
std::array<std::byte, kTravRecordBytes> encode_trav_record(const GlobalTravCell& c) noexcept;
bool decode_trav_record(std::span<const std::byte> r, GlobalTravCell& c) noexcept;

// With the map frame's geodetic origin when it is known (map_file.hpp).
bool save_trav_map(const GlobalTravMap& map, ByteSink& sink,
                   const MapGeodeticOrigin& geodetic = {}) noexcept;

using TravMapLoad = GridLoad<GlobalTravMap>;
TravMapLoad load_trav_map(ByteSource& source);

}  // namespace terrastat
