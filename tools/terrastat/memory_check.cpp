#include "tools/terrastat/memory_check.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "core/terrain/cell_stats.hpp"
#include "core/terrain/global_terrain_map_tiled.hpp"
#include "core/terrain/pass_stats.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "core/trav/global/global_trav_map_tiled.hpp"
#include "core/trav/grid/trav_grid.hpp"
#include "core/trav/grid/trav_layer.hpp"
#include "core/trav/step/fine_step_grid.hpp"
#include "hal/ins/attitude.hpp"
#include "pipeline/map_stage.hpp"
#include "pipeline/snapshot_cells.hpp"

namespace terrastat::cli {
namespace {

constexpr std::uint64_t kMiB = std::uint64_t{1} << 20;

std::uint64_t fine_cells(const TerrainMapConfig& t) {
  return static_cast<std::uint64_t>(std::max(t.cells_x, 0)) *
         static_cast<std::uint64_t>(std::max(t.cells_y, 0));
}

// The block window's sides (TerrainMap's constructor: cells / block_cells).
std::uint64_t block_nx(const TerrainMapConfig& t) {
  return static_cast<std::uint64_t>(std::max(t.cells_x, 0) / std::max(t.block_cells, 1));
}
std::uint64_t block_ny(const TerrainMapConfig& t) {
  return static_cast<std::uint64_t>(std::max(t.cells_y, 0) / std::max(t.block_cells, 1));
}
std::uint64_t blocks(const TerrainMapConfig& t) { return block_nx(t) * block_ny(t); }

std::uint64_t cells(double extent_m, double resolution_m) {
  if (!(resolution_m > 0.0) || !std::isfinite(extent_m / resolution_m)) {
    return 0;
  }
  return static_cast<std::uint64_t>(std::ceil(extent_m / resolution_m));
}

std::uint64_t meminfo_kib(const std::string& key) {
  std::ifstream in("/proc/meminfo");
  std::string name;
  std::uint64_t value = 0;
  std::string unit;
  while (in >> name >> value >> unit) {
    if (name == key + ":") {
      return value;
    }
  }
  return 0;
}

std::uint64_t vm_size_bytes() {
  std::ifstream in("/proc/self/statm");
  std::uint64_t pages = 0;
  in >> pages;
  return pages * 4096;
}

}  // namespace

std::uint64_t terrain_map_bytes(const TerrainMapConfig& t) {
  return fine_cells(t) * (sizeof(CellStats) + sizeof(PassStats)) + blocks(t) * sizeof(std::uint8_t);
}

std::uint64_t trav_layer_bytes(const TerrainMapConfig& t) {
  return TravLayer::bytes_for(static_cast<std::int32_t>(block_nx(t)),
                              static_cast<std::int32_t>(block_ny(t)));
}

std::uint64_t trav_grid_bytes(const TerrainMapConfig& t) { return TravGrid::bytes_for(t); }

std::uint64_t fine_step_grid_bytes(const TerrainMapConfig& t, const TravConfig& trav) {
  return trav.method == TravMethod::kFineStep ? FineStepGrid::bytes_for(t, trav) : 0;
}

std::uint64_t snapshot_cells_bytes(const TerrainMapConfig& t) {
  return pipeline::SnapshotCells::bytes_for(blocks(t));
}

std::uint64_t pose_history_bytes(const hal::ins::PoseHistoryConfig& poses) {
  return std::max<std::uint64_t>(poses.capacity, 2) * (sizeof(Pose) + sizeof(hal::ins::Quaternion));
}

std::uint64_t return_store_bytes(const TerrainMapConfig& t, const StanleyConfig& s) {
  return blocks(t) * (std::uint64_t{s.capacity} * sizeof(TimedReturn) + 2 * sizeof(std::uint32_t));
}

std::uint64_t global_stage_bytes(const pipeline::GlobalStageConfig& g) {
  // The two maps themselves (unique_ptr members) and what each TileGrid allocates.
  return sizeof(TiledTerrainMap) + sizeof(TiledTravMap) +
         tile_memory(g.terrain, sizeof(TerrainTileTraits::Cell), TerrainTileTraits::kRecordBytes)
             .total() +
         tile_memory(g.trav, sizeof(TravTileTraits::Cell), TravTileTraits::kRecordBytes).total();
}

ReplayMemory replay_memory(const sim::ReplayOptions& o) {
  const TerrainMapConfig& t = o.local;
  ReplayMemory m;
  m.terrain_map = terrain_map_bytes(t);
  m.trav_grid = trav_grid_bytes(t);
  m.fine_step_grid = fine_step_grid_bytes(t, o.trav);
  m.snapshot_cells = snapshot_cells_bytes(t);
  m.pose_history = pose_history_bytes(pipeline::MapStageConfig{}.poses);  // replay's default
  m.stanley = o.stanley ? return_store_bytes(t, o.stanley_config) + trav_layer_bytes(t) : 0;
  m.global = global_stage_bytes(o.global);
  // The dense output window, when one is set (else the known tiles, bounded by
  // dense_budget_mib).
  std::uint64_t window = o.global.dense_budget_mib * kMiB;
  if (o.window) {
    const auto block = static_cast<std::uint64_t>(std::max(t.block_cells, 1));
    const std::uint64_t gx = cells(o.window->extent_x_m, o.window->resolution_m);
    const std::uint64_t gy = cells(o.window->extent_y_m, o.window->resolution_m);
    window =
        gx * gy * sizeof(CellStats) + (gx / block + 1) * (gy / block + 1) * sizeof(GlobalTravCell);
  }
  m.results = terrain_map_bytes(t) + trav_layer_bytes(t) + window;
  return m;
}

std::uint64_t replay_memory_bytes(const sim::ReplayOptions& o) { return replay_memory(o).total(); }

std::uint64_t available_memory_bytes() {
  std::uint64_t avail = std::numeric_limits<std::uint64_t>::max();
  const std::uint64_t mem = meminfo_kib("MemAvailable");
  if (mem > 0) {
    avail = (mem + meminfo_kib("SwapFree")) * 1024;
  }
  for (const int res : {RLIMIT_AS, RLIMIT_DATA}) {
    rlimit lim{};
    if (::getrlimit(res, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY) {
      const std::uint64_t used = vm_size_bytes();
      const auto cap = static_cast<std::uint64_t>(lim.rlim_cur);
      avail = std::min(avail, cap > used ? cap - used : 0);
    }
  }
  return avail;
}

std::string check_memory(const sim::ReplayOptions& options, std::uint64_t other_bytes) {
  const std::uint64_t need = replay_memory_bytes(options) + other_bytes;
  const std::uint64_t have = available_memory_bytes();
  if (need <= have) {
    return {};
  }
  const ReplayMemory m = replay_memory(options);
  const auto mib = [](std::uint64_t b) {
    return static_cast<unsigned long long>((b + kMiB - 1) / kMiB);
  };
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "the configuration needs about %llu MiB (terrain map %d x %d cells: local maps "
                "%llu MiB, global tile pools %llu MiB, results %llu MiB), only %llu MiB are "
                "available",
                mib(need), options.local.cells_x, options.local.cells_y,
                mib(m.total() - m.global - m.results), mib(m.global), mib(m.results),
                static_cast<unsigned long long>(have / kMiB));
  return buf;
}

}  // namespace terrastat::cli
