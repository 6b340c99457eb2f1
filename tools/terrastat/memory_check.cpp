#include "tools/terrastat/memory_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/terrain/cell_stats.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "pipeline/map_stage.hpp"
#include "sched/available_memory.hpp"

namespace terrastat::cli {
namespace {

constexpr std::uint64_t kMiB = std::uint64_t{1} << 20;

std::uint64_t cells(double extent_m, double resolution_m) {
  if (!(resolution_m > 0.0) || !std::isfinite(extent_m / resolution_m)) {
    return 0;
  }
  return static_cast<std::uint64_t>(std::ceil(extent_m / resolution_m));
}

}  // namespace

std::uint64_t return_store_bytes(const TerrainMapConfig& t, const StanleyConfig& s) {
  const CellIndex b = TerrainMap::block_window_size(t);
  const auto blocks = static_cast<std::uint64_t>(b.x) * static_cast<std::uint64_t>(b.y);
  return blocks * (std::uint64_t{s.capacity} * sizeof(TimedReturn) + 2 * sizeof(std::uint32_t));
}

ReplayMemory replay_memory(const sim::ReplayOptions& o) {
  using namespace pipeline;  // NOLINT(google-build-using-namespace): the figures, memory_plan.hpp
  const TerrainMapConfig& t = o.local;
  ReplayMemory m;
  m.terrain_map = terrain_map_bytes(t);
  m.trav_grid = trav_grid_bytes(t);
  m.fine_step_grid = fine_step_grid_bytes(t, o.trav);
  m.snapshot_cells = snapshot_cells_bytes(t);
  m.pose_history = pose_history_bytes(MapStageConfig{}.poses);  // replay's default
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

std::string check_memory(const sim::ReplayOptions& options, std::uint64_t other_bytes) {
  const std::uint64_t need = replay_memory_bytes(options) + other_bytes;
  const std::uint64_t have = sched::available_memory_bytes(sched::MemoryUse::kPageable);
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
