#pragma once
// What the pipeline allocates at start-up, from its configuration alone, before anything is
// allocated: terrastatd refuses a configuration that validates but cannot be held ("needs
// about N MiB, M available") instead of dying of std::bad_alloc or the OOM killer half-way
// through its start, and `terrastat replay` / `map` / `ingest` add their own results to the
// same figures (tools/terrastat/memory_check.hpp).
//
// One figure per structure, each sizeof of the structure's element types times the counts
// its constructor sizes them to, given by the structure itself beside its members
// (TerrainMap::bytes_for, TravGrid::bytes_for, FineStepGrid::bytes_for, PoseHistory::bytes_for,
// ...; the function names the constructor it follows), so that the two change together.
// test/cli/memory_check_test.cpp holds each figure, and pipeline_memory as a whole, against
// the bytes the allocation counter sees while the real constructor runs.
//
// Pure arithmetic: no allocation, no I/O, no exception; not on any periodic path.
#include <cstdint>

#include "core/terrain/terrain_map.hpp"
#include "core/trav/grid/trav_config.hpp"
#include "hal/ins/pose_history.hpp"
#include "pipeline/global_stage.hpp"
#include "pipeline/stages.hpp"

namespace terrastat::pipeline {

// TerrainMap's constructor: per fine cell its moments and per-pose statistics, per block a
// change flag.
std::uint64_t terrain_map_bytes(const TerrainMapConfig& terrain) noexcept;
// TravLayer's constructor, on the terrain map's block window: per cell the TravCell and its
// change stamp, per storage row a stamp.
std::uint64_t trav_layer_bytes(const TerrainMapConfig& terrain) noexcept;
// TravGrid's constructor, less its FineStepGrid: the layer, the coarse cells (one extra),
// the dirty flags and both index lists, the in-flight work and the full update's rows.
std::uint64_t trav_grid_bytes(const TerrainMapConfig& terrain) noexcept;
// FineStepGrid's constructor (TravMethod::kFineStep only, else 0): per fine cell its derived
// values, per block (on the per-block path) its summary and the memo of its deciding rise,
// the two bit windows and the per-cell scratch.
std::uint64_t fine_step_grid_bytes(const TerrainMapConfig& terrain,
                                   const TravConfig& trav) noexcept;
// MapStage's SnapshotCells (SnapshotCells::bytes_for) on the block window.
std::uint64_t snapshot_cells_bytes(const TerrainMapConfig& terrain) noexcept;
// PoseHistory's constructor: a pose and its attitude quaternion per entry.
std::uint64_t pose_history_bytes(const hal::ins::PoseHistoryConfig& poses) noexcept;
// GlobalStage's constructor: the two tiled maps' pools, directories and buffers
// (tile_memory, as their own budget check counts them).
std::uint64_t global_stage_bytes(const GlobalStageConfig& global) noexcept;

// Pipeline's constructor (stages.hpp), per part.
struct PipelineMemory {
  std::uint64_t object = 0;        // sizeof(Pipeline): the scan, pose and hand-over rings inline
  std::uint64_t snapshots = 0;     // the cost snapshots' triple buffer
  std::uint64_t scan_buffers = 0;  // the lidar stage's (scan_buffer_bytes)
  // The map stage: the local terrain map, the traversability grid and its fine-step grid,
  // the snapshot cells, the pose history.
  std::uint64_t terrain_map = 0;
  std::uint64_t trav_grid = 0;
  std::uint64_t fine_step_grid = 0;
  std::uint64_t snapshot_cells = 0;
  std::uint64_t pose_history = 0;
  std::uint64_t global = 0;  // the global maps' tile pools (global_stage_bytes)

  // The local maps' part: the map stage's structures.
  [[nodiscard]] std::uint64_t local_maps() const noexcept {
    return terrain_map + trav_grid + fine_step_grid + snapshot_cells + pose_history;
  }
  [[nodiscard]] std::uint64_t total() const noexcept {
    return object + snapshots + scan_buffers + local_maps() + global;
  }
};
PipelineMemory pipeline_memory(const PipelineConfig& config) noexcept;

}  // namespace terrastat::pipeline
