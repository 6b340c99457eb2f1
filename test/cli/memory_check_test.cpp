// The memory plans (pipeline/memory_plan.hpp: terrastatd's start-up check; and the offline
// tools' report, tools/terrastat/memory_check.hpp) against an independent measure: the
// bytes the allocation counter (test/support/alloc_counter.hpp) sees while each structure's
// real constructor runs, for a configuration unlike the defaults (odd sizes, a small tile
// pool), so a figure that holds only for the shipped numbers is caught.
//
// Tolerance: each figure must match its constructor's bytes to within kSlack. The figures
// are exact products of sizeof and counts; the slack is for what a constructor may allocate
// besides its arrays (a std::function or string in a configuration copy; none today), and
// it is far below the smallest structure's figure, so a structure left out of the report
// (or an array left out of a structure) fails. The negative control checks just that: the
// report less any one structure misses the measure of the whole by more than the slack.
// Every structure here allocates through operator new (the C allocators are not counted
// under the sanitizers), so the measure holds in every build.
#include <catch2/catch.hpp>

#include <cstdint>
#include <memory>

#include "core/terrain/terrain_map.hpp"
#include "core/trav/baselines/stanley.hpp"
#include "core/trav/grid/trav_grid.hpp"
#include "core/trav/step/fine_step_grid.hpp"
#include "hal/ins/pose_history.hpp"
#include "hal/velodyne/calibration.hpp"
#include "hal/velodyne/decoder.hpp"
#include "hal/velodyne/scan_assembler.hpp"
#include "pipeline/global_stage.hpp"
#include "pipeline/map_stage.hpp"
#include "pipeline/memory_plan.hpp"
#include "pipeline/scan_buffers.hpp"
#include "pipeline/snapshot_cells.hpp"
#include "pipeline/stages.hpp"
#include "test/support/alloc_counter.hpp"
#include "tools/terrastat/memory_check.hpp"

namespace {

using terrastat::test::AllocationScope;
namespace cli = terrastat::cli;
namespace plan = terrastat::pipeline;  // pipeline/memory_plan.hpp

constexpr std::uint64_t kSlack = 256;  // bytes; see the file comment

terrastat::sim::ReplayOptions options() {
  terrastat::sim::ReplayOptions o;
  o.local.cells_x = 182;  // not the default 300, nor square, nor a multiple of 64 blocks
  o.local.cells_y = 146;
  o.global.terrain.tile_cells = 64;
  o.global.terrain.pool_tiles = 3;
  o.global.terrain.max_tiles = 4096;
  o.global.trav.tile_cells = 32;
  o.global.trav.pool_tiles = 5;
  o.global.trav.max_tiles = 4096;
  o.global = terrastat::pipeline::at_resolutions(o.global, o.local);
  o.stanley_config.capacity = 5;
  return o;
}

// Bytes allocated while make() runs; what it makes is kept until the count is read.
template <class F>
std::uint64_t measured(F&& make) {
  const AllocationScope scope;
  auto kept = make();
  const std::uint64_t bytes = scope.bytes();
  (void)kept;
  return bytes;
}

bool near(std::uint64_t a, std::uint64_t b) { return (a > b ? a - b : b - a) <= kSlack; }

}  // namespace

TEST_CASE("each structure's figure is what its constructor allocates") {
  const auto o = options();
  const terrastat::TerrainMap map(o.local, 0.0, 0.0);

  CHECK(measured([&] { return std::make_unique<terrastat::TerrainMap>(o.local, 1.0, 2.0); }) ==
        plan::terrain_map_bytes(o.local) + sizeof(terrastat::TerrainMap));
  CHECK(measured([&] { return std::make_unique<terrastat::FineStepGrid>(map, o.trav); }) ==
        plan::fine_step_grid_bytes(o.local, o.trav));
  CHECK(measured([&] { return std::make_unique<terrastat::TravGrid>(map, o.trav); }) ==
        plan::trav_grid_bytes(o.local) + plan::fine_step_grid_bytes(o.local, o.trav) +
            sizeof(terrastat::TravGrid));
  const std::size_t slots = map.block_window().cell_count();
  CHECK(measured([&] { return std::make_unique<terrastat::pipeline::SnapshotCells>(slots); }) ==
        plan::snapshot_cells_bytes(o.local) + sizeof(terrastat::pipeline::SnapshotCells));
  const terrastat::hal::ins::PoseHistoryConfig poses;
  CHECK(measured([&] { return std::make_unique<terrastat::hal::ins::PoseHistory>(poses); }) ==
        plan::pose_history_bytes(poses) + sizeof(terrastat::hal::ins::PoseHistory));
  const auto& w = map.block_window();
  CHECK(measured([&] {
          return std::make_unique<terrastat::ReturnStore>(w.nx(), w.ny(), w.origin(), 0.4,
                                                          o.stanley_config);
        }) == cli::return_store_bytes(o.local, o.stanley_config) + sizeof(terrastat::ReturnStore));
  // Near, not equal: tile_memory (core/terrain/tile_grid.cpp, the maps' own budget check)
  // counts 24 B a pool tile for its slot record and free-list entry, 4 B more than they take
  // on x86-64 (32 B over the 8 tiles here).
  CHECK(near(measured([&] {
               return std::make_unique<terrastat::pipeline::GlobalStage>(o.global, nullptr);
             }),
             plan::global_stage_bytes(o.global) + sizeof(terrastat::pipeline::GlobalStage)));

  // The other methods allocate no fine-step grid.
  auto paper = o.trav;
  paper.method = terrastat::TravMethod::kPaper;
  CHECK(plan::fine_step_grid_bytes(o.local, paper) == 0);
  CHECK(measured([&] { return std::make_unique<terrastat::TravGrid>(map, paper); }) ==
        plan::trav_grid_bytes(o.local) + sizeof(terrastat::TravGrid));
}

TEST_CASE(
    "the replay's report covers what its pipeline allocates, and misses any structure left out") {
  const auto o = options();
  // What replay_batches builds before its first batch (tools/sim/replay.cpp): the map stage,
  // the global stage and the Stanley store, on the stack there (sizeof not counted).
  terrastat::pipeline::MapStageConfig mc;
  mc.terrain = o.local;
  mc.trav = o.trav;
  std::uint64_t whole = 0;
  {
    const AllocationScope scope;
    const terrastat::pipeline::MapStage stage(mc, 0.0, 0.0);
    const terrastat::pipeline::GlobalStage global(o.global, nullptr);
    const auto& w = stage.terrain().block_window();
    const terrastat::ReturnStore store(w.nx(), w.ny(), w.origin(), 0.4, o.stanley_config);
    whole = scope.bytes();
  }
  cli::ReplayMemory m = cli::replay_memory(o);
  // Of the report, the pipeline's part: the results are copies made at the end (the
  // terrain map and layers, checked by structure above) and the dense output window.
  const std::uint64_t stanley_layer = plan::trav_layer_bytes(o.local);
  const std::uint64_t pipeline_part = m.total() - m.results - stanley_layer;
  CHECK(near(pipeline_part, whole));

  // Negative control: the report without any one of its structures is caught.
  std::uint64_t* parts[] = {&m.terrain_map,  &m.trav_grid, &m.fine_step_grid, &m.snapshot_cells,
                            &m.pose_history, &m.stanley,   &m.global};
  for (std::uint64_t* part : parts) {
    const std::uint64_t kept = *part;
    *part = 0;
    CHECK_FALSE(near(m.total() - m.results - stanley_layer, whole));
    *part = kept;
  }
  // And the old report's traversability figure (128 B a block, no fine-step grid, Stanley
  // store or snapshot cells) misses it.
  // (cells / block_cells + 1 blocks a side, as the old report counted them).
  const auto bx = static_cast<std::uint64_t>(o.local.cells_x) / 2 + 1;
  const auto by = static_cast<std::uint64_t>(o.local.cells_y) / 2 + 1;
  CHECK_FALSE(near(m.terrain_map + bx * by * 128 + m.global, whole));
}

namespace {
struct NullScanSink final : terrastat::hal::velodyne::ScanSink {
  bool try_publish(std::uint32_t /*slot*/) noexcept override { return true; }
};
}  // namespace

TEST_CASE("the scan buffers' figure is what the assembler's pool allocates") {
  namespace hv = terrastat::hal::velodyne;
  // Not in the replay's report (a sequence replay has no lidar stage): for terrastatd's and
  // the wire replay's, 16 MiB by default.
  const terrastat::pipeline::LidarStageConfig lidar;
  hv::DecoderConfig dc;
  dc.model = lidar.model;
  hv::PacketDecoder dec;
  REQUIRE(dec.init(dc, *hv::default_calibration(lidar.model)));
  NullScanSink sink;
  hv::ScanAssembler assembler;
  const AllocationScope scope;
  REQUIRE(assembler.init(&dec, &sink, lidar.scan_slots, lidar.scan_capacity_points));
  const std::uint64_t bytes = scope.bytes();
  const std::uint64_t figure = terrastat::pipeline::scan_buffer_bytes(lidar);
  CHECK(figure == std::uint64_t{16} << 20U);
  // Besides the buffers, the assembler's slot records (a pointer, a scan header, a size and
  // a state: under 256 B each) are not in the figure.
  CHECK(bytes >= figure);
  CHECK(bytes - figure < std::uint64_t{lidar.scan_slots} * 256);
}

TEST_CASE("terrastatd's start-up plan is what the pipeline's constructor allocates") {
  // pipeline_memory (firmware/pipeline_setup.cpp checks it against the machine before the
  // pipeline is allocated) on the odd-sized maps above, the shipped lidar stage.
  const auto o = options();
  plan::PipelineConfig c;
  c.map.terrain = o.local;
  c.map.trav = o.trav;
  c.global = o.global;
  const auto cal = terrastat::hal::velodyne::default_calibration(c.lidar.model);
  REQUIRE(cal);
  plan::PipelineMemory m = plan::pipeline_memory(c);
  const std::uint64_t whole =
      measured([&] { return std::make_unique<plan::Pipeline>(c, *cal, 0.0, 0.0, nullptr); });
  // The slack: kSlack and the assembler's slot records (as above: under 256 B a slot), which
  // the plan leaves out. Signed: the plan may be a little above the count (tile_memory's 4 B
  // a pool tile, above).
  const auto slack = static_cast<std::int64_t>(kSlack + std::uint64_t{c.lidar.scan_slots} * 256);
  const auto off = [&] {
    return static_cast<std::int64_t>(whole) - static_cast<std::int64_t>(m.total());
  };
  CHECK(off() <= slack);
  CHECK(off() >= -static_cast<std::int64_t>(kSlack));
  // Negative control: the plan without any one of its parts is caught.
  std::uint64_t* parts[] = {&m.object,         &m.snapshots,    &m.scan_buffers,
                            &m.terrain_map,    &m.trav_grid,    &m.fine_step_grid,
                            &m.snapshot_cells, &m.pose_history, &m.global};
  for (std::uint64_t* part : parts) {
    const std::uint64_t kept = *part;
    REQUIRE(static_cast<std::int64_t>(kept) > 2 * slack);
    *part = 0;
    CHECK(off() > slack);
    *part = kept;
  }
}
