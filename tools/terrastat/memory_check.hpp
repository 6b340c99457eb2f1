#pragma once
// Memory a map configuration will allocate, checked against what the machine (and the
// process's limits) can give before anything is allocated, so that a configuration which
// validates but cannot be held is refused with "needs N MiB" instead of std::bad_alloc.
//
// One figure per structure the replay holds at its peak (the end of the run, when the
// results are copied out beside the live pipeline), each computed from sizeof of the
// structure's element types times the counts its constructor sizes them to.
// test/cli/memory_check_test.cpp holds each figure against the bytes the allocation counter
// sees while that constructor runs. Pure arithmetic: no allocation, no I/O (but check_memory,
// which reads /proc through sched::available_memory_bytes).
#include <cstdint>
#include <string>

#include "core/terrain/terrain_map.hpp"
#include "core/trav/baselines/stanley.hpp"
#include "core/trav/grid/trav_config.hpp"
#include "hal/ins/pose_history.hpp"
#include "pipeline/global_stage.hpp"
#include "pipeline/memory_plan.hpp"
#include "tools/sim/replay.hpp"

namespace terrastat::cli {

// The per-structure figures are the pipeline's (pipeline/memory_plan.hpp): the replay holds
// the same map stage and global stage. Here what only the offline tools hold.

// ReturnStore's constructor on the block window (the replay's Stanley baseline).
std::uint64_t return_store_bytes(const TerrainMapConfig& terrain, const StanleyConfig& stanley);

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

// Empty when `needed` (+ `other` bytes already known, such as a loaded sequence) fits,
// else "needs about N MiB (...), M MiB available".
std::string check_memory(const sim::ReplayOptions& options, std::uint64_t other_bytes);

}  // namespace terrastat::cli
