#include "pipeline/memory_plan.hpp"

#include "core/terrain/global_terrain_map_tiled.hpp"
#include "core/trav/global/global_trav_map_tiled.hpp"
#include "core/trav/grid/trav_grid.hpp"
#include "core/trav/grid/trav_layer.hpp"
#include "core/trav/step/fine_step_grid.hpp"
#include "pipeline/scan_buffers.hpp"
#include "pipeline/snapshot_cells.hpp"

namespace terrastat::pipeline {
namespace {

std::uint64_t blocks(const TerrainMapConfig& t) noexcept {
  const CellIndex b = TerrainMap::block_window_size(t);
  return static_cast<std::uint64_t>(b.x) * static_cast<std::uint64_t>(b.y);
}

}  // namespace

std::uint64_t terrain_map_bytes(const TerrainMapConfig& t) noexcept {
  return TerrainMap::bytes_for(t);
}

std::uint64_t trav_layer_bytes(const TerrainMapConfig& t) noexcept {
  const CellIndex b = TerrainMap::block_window_size(t);
  return TravLayer::bytes_for(b.x, b.y);
}

std::uint64_t trav_grid_bytes(const TerrainMapConfig& t) noexcept { return TravGrid::bytes_for(t); }

std::uint64_t fine_step_grid_bytes(const TerrainMapConfig& t, const TravConfig& trav) noexcept {
  return trav.method == TravMethod::kFineStep ? FineStepGrid::bytes_for(t, trav) : 0;
}

std::uint64_t snapshot_cells_bytes(const TerrainMapConfig& t) noexcept {
  return SnapshotCells::bytes_for(blocks(t));
}

std::uint64_t pose_history_bytes(const hal::ins::PoseHistoryConfig& poses) noexcept {
  return hal::ins::PoseHistory::bytes_for(poses);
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
