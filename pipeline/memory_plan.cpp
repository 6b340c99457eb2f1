#include "pipeline/memory_plan.hpp"

#include <algorithm>

#include "core/terrain/cell_stats.hpp"
#include "core/terrain/global_terrain_map_tiled.hpp"
#include "core/terrain/pass_stats.hpp"
#include "core/trav/global/global_trav_map_tiled.hpp"
#include "core/trav/grid/trav_grid.hpp"
#include "core/trav/grid/trav_layer.hpp"
#include "core/trav/step/fine_step_grid.hpp"
#include "hal/ins/attitude.hpp"
#include "pipeline/scan_buffers.hpp"
#include "pipeline/snapshot_cells.hpp"

namespace terrastat::pipeline {
namespace {

std::uint64_t fine_cells(const TerrainMapConfig& t) noexcept {
  return static_cast<std::uint64_t>(std::max(t.cells_x, 0)) *
         static_cast<std::uint64_t>(std::max(t.cells_y, 0));
}

// The block window's sides (TerrainMap's constructor: cells / block_cells).
std::int32_t block_nx(const TerrainMapConfig& t) noexcept {
  return std::max(t.cells_x, 0) / std::max(t.block_cells, 1);
}
std::int32_t block_ny(const TerrainMapConfig& t) noexcept {
  return std::max(t.cells_y, 0) / std::max(t.block_cells, 1);
}
std::uint64_t blocks(const TerrainMapConfig& t) noexcept {
  return static_cast<std::uint64_t>(block_nx(t)) * static_cast<std::uint64_t>(block_ny(t));
}

}  // namespace

std::uint64_t terrain_map_bytes(const TerrainMapConfig& t) noexcept {
  return fine_cells(t) * (sizeof(CellStats) + sizeof(PassStats)) + blocks(t) * sizeof(std::uint8_t);
}

std::uint64_t trav_layer_bytes(const TerrainMapConfig& t) noexcept {
  return TravLayer::bytes_for(block_nx(t), block_ny(t));
}

std::uint64_t trav_grid_bytes(const TerrainMapConfig& t) noexcept { return TravGrid::bytes_for(t); }

std::uint64_t fine_step_grid_bytes(const TerrainMapConfig& t, const TravConfig& trav) noexcept {
  return trav.method == TravMethod::kFineStep ? FineStepGrid::bytes_for(t, trav) : 0;
}

std::uint64_t snapshot_cells_bytes(const TerrainMapConfig& t) noexcept {
  return SnapshotCells::bytes_for(blocks(t));
}

std::uint64_t pose_history_bytes(const hal::ins::PoseHistoryConfig& poses) noexcept {
  return std::max<std::uint64_t>(poses.capacity, 2) * (sizeof(Pose) + sizeof(hal::ins::Quaternion));
}

std::uint64_t global_stage_bytes(const GlobalStageConfig& g) noexcept {
  // The two maps themselves (unique_ptr members) and what each TileGrid allocates.
  return sizeof(TiledTerrainMap) + sizeof(TiledTravMap) +
         tile_memory(g.terrain, sizeof(TerrainTileTraits::Cell), TerrainTileTraits::kRecordBytes)
             .total() +
         tile_memory(g.trav, sizeof(TravTileTraits::Cell), TravTileTraits::kRecordBytes).total();
}

PipelineMemory pipeline_memory(const PipelineConfig& c) noexcept {
  const TerrainMapConfig& t = c.map.terrain;
  PipelineMemory m;
  m.object = sizeof(Pipeline);
  m.snapshots = sizeof(sched::TripleBuffer<CostSnapshot>);
  m.scan_buffers = scan_buffer_bytes(c.lidar);
  m.terrain_map = terrain_map_bytes(t);
  m.trav_grid = trav_grid_bytes(t);
  m.fine_step_grid = fine_step_grid_bytes(t, c.map.trav);
  m.snapshot_cells = snapshot_cells_bytes(t);
  m.pose_history = pose_history_bytes(c.map.poses);
  m.global = global_stage_bytes(c.global);
  return m;
}

}  // namespace terrastat::pipeline
