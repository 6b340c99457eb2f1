#pragma once
// Memory a map configuration will allocate, checked against what the machine (and the
// process's limits) can give before anything is allocated, so that a configuration which
// validates but cannot be held is refused with "needs N MiB" instead of std::bad_alloc.
//
// One figure per structure the replay holds at its peak (the end of the run, when the
// results are copied out beside the live pipeline), each computed from sizeof of the
// structure's element types times the counts its constructor sizes them to (the function
// names the constructor it mirrors). test/cli/memory_check_test.cpp holds each figure against
// the bytes the allocation counter sees while that constructor runs. Pure arithmetic: no
// allocation, no I/O (but available_memory_bytes, which reads /proc).
#include <cstdint>
#include <string>

#include "core/terrain/terrain_map.hpp"
#include "core/trav/baselines/stanley.hpp"
#include "core/trav/grid/trav_config.hpp"
#include "hal/ins/pose_history.hpp"
#include "pipeline/global_stage.hpp"
#include "tools/sim/replay.hpp"

namespace terrastat::cli {

// TerrainMap's constructor: per fine cell its moments and per-pose statistics, per block a
// change flag.
std::uint64_t terrain_map_bytes(const TerrainMapConfig& terrain);
// TravLayer's constructor, on the terrain map's block window: per cell the TravCell and its
// change stamp, per storage row a stamp.
std::uint64_t trav_layer_bytes(const TerrainMapConfig& terrain);
// TravGrid's constructor, less its FineStepGrid: the layer, the coarse cells (one extra),
// the dirty flags and both index lists, the in-flight work and the full update's rows.
std::uint64_t trav_grid_bytes(const TerrainMapConfig& terrain);
// FineStepGrid's constructor (TravMethod::kFineStep only, else 0): per fine cell its derived
// values, per block (on the per-block path) its summary and the memo of its deciding rise,
// the two bit windows and the per-cell scratch.
std::uint64_t fine_step_grid_bytes(const TerrainMapConfig& terrain, const TravConfig& trav);
// MapStage's SnapshotCells (pipeline::SnapshotCells::bytes_for) on the block window.
std::uint64_t snapshot_cells_bytes(const TerrainMapConfig& terrain);
// PoseHistory's constructor: a pose and its attitude quaternion per entry.
std::uint64_t pose_history_bytes(const hal::ins::PoseHistoryConfig& poses);
// ReturnStore's constructor on the block window (the replay's Stanley baseline).
std::uint64_t return_store_bytes(const TerrainMapConfig& terrain, const StanleyConfig& stanley);
// GlobalStage's constructor: the two tiled maps' pools, directories and buffers
// (tile_memory, as their own budget check counts them).
std::uint64_t global_stage_bytes(const pipeline::GlobalStageConfig& global);

// The replay's figures, per structure (the functions above for its options).
struct ReplayMemory {
  std::uint64_t terrain_map = 0;
  std::uint64_t trav_grid = 0;
  std::uint64_t fine_step_grid = 0;
  std::uint64_t snapshot_cells = 0;
  std::uint64_t pose_history = 0;
  std::uint64_t stanley = 0;  // the store, and its analysis's layer at the end
  std::uint64_t global = 0;
  // The end of the run, beside the live pipeline: the copied terrain map and local layer
  // (ReplayResult::final_terrain, final_layer) and the dense output windows.
  std::uint64_t results = 0;
  [[nodiscard]] std::uint64_t total() const noexcept {
    return terrain_map + trav_grid + fine_step_grid + snapshot_cells + pose_history + stanley +
           global + results;
  }
};
ReplayMemory replay_memory(const sim::ReplayOptions& options);

// Bytes the replay pipeline allocates for these options: replay_memory(options).total().
std::uint64_t replay_memory_bytes(const sim::ReplayOptions& options);

// Bytes this process may still allocate: MemAvailable + SwapFree, bounded by RLIMIT_AS and
// RLIMIT_DATA less what is mapped now. UINT64_MAX when nothing can be read.
std::uint64_t available_memory_bytes();

// Empty when `needed` (+ `other` bytes already known, such as a loaded sequence) fits,
// else "needs about N MiB (...), M MiB available".
std::string check_memory(const sim::ReplayOptions& options, std::uint64_t other_bytes);

}  // namespace terrastat::cli
