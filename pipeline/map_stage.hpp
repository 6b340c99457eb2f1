#pragma once
// The map stage: the one owner of the local terrain map, the local traversability grid and
// the pose history (single writer of all three; they run on the map task). Inputs are scans
// (sensor-frame returns with GPS times) and the gated poses the INS stage produced; outputs
// are the hand-overs of recycled cells (CellSink / TravSink: in the firmware, rings to the
// global-map worker) and the published cost snapshot.
//
// Event time: a job ingests a scan only when the scan's last return is at or before the
// job's watermark (derived from its release) and the pose history covers that time, so a
// replay on the virtual clock and a live run on the same inputs ingest the same scans with
// the same poses. Each scan is one step — scroll to the pose at its last return, ingest it
// in chunks with the pose at each chunk's middle, update traversability — so the maps do not
// depend on how scans were grouped into jobs either.
//
// Storage is allocated in the constructor; every other call allocates nothing, never
// throws, never blocks.
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/common/point.hpp"
#include "core/common/pose.hpp"
#include "core/terrain/cell_sink.hpp"
#include "core/terrain/terrain_map.hpp"
#include "core/trav/grid/trav_config.hpp"
#include "core/trav/grid/trav_grid.hpp"
#include "core/trav/grid/trav_sink.hpp"
#include "hal/ins/pose_history.hpp"
#include "pipeline/clock_domains.hpp"
#include "pipeline/cost_snapshot.hpp"
#include "pipeline/snapshot_cells.hpp"

namespace terrastat::pipeline {

struct MapStageConfig {
  TerrainMapConfig terrain;
  TravConfig trav;
  Extrinsic mount;                       // lidar → vehicle
  hal::ins::PoseHistoryConfig poses;     // the history this stage owns
  std::size_t chunk_points = 384;        // returns ingested with one pose (a VLP-16 packet)
  TimeNs pose_wait_ns = 200 * kNsPerMs;  // a scan this far behind the watermark
                                         // without a pose is dropped (no pose)
};

// nullptr when usable, else what is wrong.
const char* check_config(const MapStageConfig& c) noexcept;

// One scan as the map sees it (the lidar stage's assembler slot, or a replayed batch).
struct ScanView {
  std::span<const LidarPoint> points;
  GpsNs first;
  GpsNs last;
};

enum class ScanDecision : std::uint8_t {
  kIngest,  // at or before the watermark, poses cover it
  kWait,    // after the watermark, or poses not yet arrived: keep it for a later job
  kNoPose,  // the history will not cover it (gap, before the history, or waited too long)
};

struct MapCounters {
  std::uint64_t scans_ingested = 0;
  std::uint64_t scans_no_pose = 0;   // dropped: no pose for their time
  std::uint64_t scans_empty = 0;     // published with no return (nothing to map)
  std::uint64_t chunks_no_pose = 0;  // chunks of ingested scans skipped: no pose at their middle
  std::uint64_t points_no_pose = 0;
  std::uint64_t poses_rejected = 0;  // the history refused a pose from the ring
  std::uint64_t publications = 0;
  IngestCounts ingest;
  std::uint64_t cells_handed_over = 0;
  std::uint64_t trav_cells_handed_over = 0;
};

class MapStage {
 public:
  // Centred on a map-frame position (the first pose). Throws std::invalid_argument
  // (initialisation only) on a bad configuration.
  MapStage(const MapStageConfig& config, double centre_x, double centre_y);

  // Poses from the INS stage, in time order.
  void add_pose(const Pose& pose) noexcept;
  [[nodiscard]] ScanDecision decide(const ScanView& scan, GpsNs watermark) const noexcept;
  // One step (see above). Hand-overs go to the sinks (may be null: dropped, not counted).
  void ingest(const ScanView& scan, CellSink* cells, TravSink* trav) noexcept;
  void count_no_pose(const ScanView& scan) noexcept;
  void count_empty() noexcept { ++counters_.scans_empty; }

  // The snapshot of the current traversability layer. `flags` are the health bits the
  // caller adds (kSnapshotValid is set here only when a scan has been ingested and no
  // kSnapshotNoPose / kSnapshotNoLidar bit is given).
  void publish(GpsNs watermark, MonoNs release, std::uint32_t flags, CostSnapshot& out) noexcept;

  // End of the run: every known cell to the sinks.
  void handover_all(CellSink& cells, TravSink& trav) noexcept;

  // Every return the terrain map accepts from now on also goes to `accepted` (not owned;
  // null: none), with its map-frame position and time: the analyses that need returns, not
  // moments (the Stanley baseline's store, core/trav/baselines/stanley_feed.hpp), see
  // exactly the map's. Set at initialisation; the sink runs inside ingest on this task.
  void set_return_sink(ReturnSink* accepted) noexcept { accepted_ = accepted; }

  [[nodiscard]] const TerrainMap& terrain() const noexcept { return map_; }
  [[nodiscard]] const TravGrid& trav() const noexcept { return grid_; }
  [[nodiscard]] const SnapshotCells::Counts& snapshot_counts() const noexcept {
    return snapshot_cells_.counts();
  }
  [[nodiscard]] const hal::ins::PoseHistory& poses() const noexcept { return history_; }
  [[nodiscard]] const MapCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const MapStageConfig& config() const noexcept { return config_; }

 private:
  MapStageConfig config_;
  TerrainMap map_;
  TravGrid grid_;
  SnapshotCells snapshot_cells_;  // what publish() copies: the layer's cells, quantised
  hal::ins::PoseHistory history_;
  MapCounters counters_;
  std::uint64_t last_published_scans_ = 0;
  ReturnSink* accepted_ = nullptr;
};

}  // namespace terrastat::pipeline
