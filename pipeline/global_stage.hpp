#pragma once
// The global-map stage: the one owner of the global terrain and traversability maps, fed
// only by the hand-over rings (never touched from the map task). In the firmware it runs on
// a non-real-time worker (SCHED_OTHER, away from the real-time CPU); `terrastat replay`
// drains it after each step on its one thread. The maps are today's fixed-extent ones
// (core/terrain/global_terrain_map.hpp); this class is the seam where sparse tiled maps
// drop in.
#include <cstddef>
#include <cstdint>
#include <memory>

#include "core/terrain/global_terrain_map.hpp"
#include "core/trav/global_trav_map.hpp"
#include "pipeline/handoff.hpp"

namespace terrastat::pipeline {

struct GlobalStageCounters {
  std::uint64_t cells = 0;       // terrain hand-overs absorbed
  std::uint64_t trav_cells = 0;  // traversability hand-overs absorbed
  std::uint64_t drains = 0;
};

class GlobalStage {
 public:
  // `terrain.resolution_m` is the terrain map's; the traversability map uses
  // trav_resolution_m. Allocates both maps (initialisation only; throws on a bad grid).
  GlobalStage(const GlobalMapConfig& terrain, double trav_resolution_m);

  // Absorbs at most `max_items` hand-overs from each ring (bounded work per call).
  // Returns the number absorbed. Consumer side of both rings.
  std::size_t drain(CellRing& cells, TravRing& trav, std::size_t max_items) noexcept;
  // Until both rings are empty (the producers have stopped).
  void drain_all(CellRing& cells, TravRing& trav) noexcept;

  [[nodiscard]] GlobalTerrainMap& terrain() noexcept { return *terrain_; }
  [[nodiscard]] GlobalTravMap& trav() noexcept { return *trav_; }
  [[nodiscard]] const GlobalTerrainMap& terrain() const noexcept { return *terrain_; }
  [[nodiscard]] const GlobalTravMap& trav() const noexcept { return *trav_; }
  [[nodiscard]] const GlobalStageCounters& counters() const noexcept { return counters_; }
  // The maps themselves, when the run is over (the stage is unusable afterwards).
  std::unique_ptr<GlobalTerrainMap> take_terrain() noexcept { return std::move(terrain_); }
  std::unique_ptr<GlobalTravMap> take_trav() noexcept { return std::move(trav_); }

 private:
  std::unique_ptr<GlobalTerrainMap> terrain_;
  std::unique_ptr<GlobalTravMap> trav_;
  GlobalStageCounters counters_;
};

// The traversability map's grid for a terrain configuration: same extent and centre, one
// cell per terrain block.
GlobalMapConfig trav_extent(const GlobalMapConfig& terrain, double trav_resolution_m) noexcept;

}  // namespace terrastat::pipeline
