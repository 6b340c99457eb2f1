#pragma once
// The global-map stage: the one owner of the global terrain and traversability maps, fed
// only by the hand-over rings (never touched from the map task). In the firmware it runs on
// a non-real-time worker (SCHED_OTHER, away from the real-time CPU); `terrastat replay`
// drains it after each step on its one thread.
//
// The maps are the sparse tiled ones (core/terrain/global_terrain_map_tiled.hpp,
// core/trav/global/global_trav_map_tiled.hpp): a drive of any length keeps every cell with RAM
// bounded by the configured pools; cold tiles go to the injected TileStore (the firmware's
// is hal::FileTileStore in the map folder; this layer stays OS-free). Without a store a full
// pool drops new tiles, counted by cause (TileDrop), never silently.
//
// Thread role: one thread (the worker). With a store, drain() and checkpoint() block on file
// I/O. No allocation after start() on drain() and checkpoint() (the tiled maps' guarantee);
// start(), dense_terrain() and dense_trav() allocate (start-up and the end of a run).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "core/common/time.hpp"
#include "core/terrain/global_terrain_map.hpp"
#include "core/terrain/global_terrain_map_tiled.hpp"
#include "core/terrain/terrain_map.hpp"
#include "core/terrain/tile_store.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "core/trav/global/global_trav_map_tiled.hpp"
#include "pipeline/handoff.hpp"

namespace terrastat::pipeline {

struct GlobalStageConfig {
  // Resolutions are not free: Pipeline sets them from the local map (terrain: its
  // resolution; traversability: resolution × block_cells), as config/ does.
  TiledMapConfig terrain;
  TiledMapConfig trav = default_tiled_trav_config();
  TimeNs checkpoint_period_ns = 10 * kNsPerS;  // worker checkpoints (0: only at the end)
  std::uint64_t dense_budget_mib = 512;        // RAM of a dense single-file output window
};

const char* check_config(const GlobalStageConfig& c) noexcept;
// `c` with the resolutions of a local map `local`: terrain local.resolution_m,
// traversability local.resolution_m × local.block_cells (one cell per terrain block).
GlobalStageConfig at_resolutions(GlobalStageConfig c, const TerrainMapConfig& local) noexcept;

struct GlobalStageCounters {
  std::uint64_t cells = 0;       // terrain hand-overs absorbed
  std::uint64_t trav_cells = 0;  // traversability hand-overs absorbed
  std::uint64_t drains = 0;
  std::uint64_t checkpoints = 0;          // committed (both maps)
  std::uint64_t checkpoint_failures = 0;  // either map's checkpoint failed (kept the previous)
  std::uint64_t checkpoints_skipped = 0;  // asked for without a store
};

enum class GlobalStart : std::uint8_t {
  kFresh,   // refuses a store that already holds a checkpoint
  kResume,  // loads the store's checkpoint (both maps)
  // Each map: its checkpoint where the store holds one, else fresh (terrastatd --resume:
  // a restart after a crash at any moment, the first boot included); resumed_*() say which.
  kResumeOrFresh,
};

class GlobalStage {
 public:
  // Allocates both maps (initialisation only). Throws std::invalid_argument on a bad or
  // over-budget configuration ("needs N MiB"). `store` may be null (RAM only); it must
  // outlive the stage.
  GlobalStage(const GlobalStageConfig& config, TileStore* store);

  // Opens the store (start-up, allocates error text): empty on success, else the reason.
  // Without a store: nothing to open, always succeeds.
  std::string start(GlobalStart how);
  [[nodiscard]] bool resumed_terrain() const noexcept { return resumed_terrain_; }
  [[nodiscard]] bool resumed_trav() const noexcept { return resumed_trav_; }

  // Absorbs at most `max_items` hand-overs from each ring (bounded work per call).
  // Returns the number absorbed. Consumer side of both rings.
  std::size_t drain(CellRing& cells, TravRing& trav, std::size_t max_items) noexcept;
  // Until both rings are empty (the producers have stopped).
  void drain_all(CellRing& cells, TravRing& trav) noexcept;
  // Both maps' changed tiles written and their manifests committed (no store: counted as
  // skipped, returns false). A failed checkpoint leaves the previous one loadable.
  bool checkpoint() noexcept;

  // Dense copies of the known tiles (for renderers and the single-file formats), refused
  // (nullptr, reason in `error`) above config().dense_budget_mib. Allocates.
  std::unique_ptr<GlobalTerrainMap> dense_terrain(std::string& error);
  std::unique_ptr<GlobalTravMap> dense_trav(std::string& error);

  [[nodiscard]] TiledTerrainMap& terrain() noexcept { return *terrain_; }
  [[nodiscard]] TiledTravMap& trav() noexcept { return *trav_; }
  [[nodiscard]] const TiledTerrainMap& terrain() const noexcept { return *terrain_; }
  [[nodiscard]] const TiledTravMap& trav() const noexcept { return *trav_; }
  [[nodiscard]] const GlobalStageCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const GlobalStageConfig& config() const noexcept { return config_; }
  [[nodiscard]] bool has_store() const noexcept { return store_ != nullptr; }

 private:
  GlobalStageConfig config_;
  TileStore* store_;
  std::unique_ptr<TiledTerrainMap> terrain_;
  std::unique_ptr<TiledTravMap> trav_;
  bool resumed_terrain_ = false;
  bool resumed_trav_ = false;
  GlobalStageCounters counters_;
};

}  // namespace terrastat::pipeline
