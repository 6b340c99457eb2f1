#pragma once
// Replays recorded or simulated inputs through the pipeline's step functions
// (pipeline/stages.hpp), the same ones terrastatd runs on its tasks, so the offline maps
// are the live ones:
//   replay()       a point/pose sequence (.tsq): each batch is one scan with its reported
//                  pose, through the map stage (scroll, ingest, traversability update) and
//                  the global stage;
//   replay_wire()  a Velodyne capture and a NovAtel stream: the whole pipeline (lidar
//                  decode and assembly, INS framing and gate, map, global) stepped on the
//                  data's own clock in map-period ticks, on one thread.
// Both end with the rollover hazard along the last part of the driven path.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/terrain/global_terrain_map.hpp"
#include "core/terrain/terrain_map.hpp"
#include "core/trav/baselines/stanley.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "core/trav/grid/trav_config.hpp"
#include "core/trav/grid/trav_layer.hpp"
#include "core/trav/rollover/rollover.hpp"
#include "hal/velodyne/calibration.hpp"
#include "pipeline/stages.hpp"
#include "tools/sim/sequence_file.hpp"

namespace terrastat::sim {

struct ReplayOptions {
  TerrainMapConfig local;
  // The tiled global maps, RAM only (no tile store): the pools bound what a replay keeps;
  // cells past them are counted (ReplayResult::global_dropped). Resolutions from `local`.
  pipeline::GlobalStageConfig global;
  // The dense window of the outputs (ReplayResult::global, global_trav); none: the known
  // tiles. The traversability window has the same extent at its own resolution.
  std::optional<GlobalMapConfig> window;
  TravConfig trav;
  RolloverConfig rollover;
  double rollover_path_m = 25.0;  // evaluate the last this-many metres of the drive
  // Per-point times (terrastat ingest, clouds with a time field; points sorted by time and
  // stamped on the data clock): a batch's points are placed in chunks of `point_chunk`,
  // each with the pose interpolated at its middle time, as terrastatd places a packet's.
  // That needs the next batch's pose first, so batches are taken one ahead. Off (.tsq):
  // every return of a batch is placed with its batch's pose.
  bool point_times = false;
  std::size_t point_chunk = 384;
  // The Stanley baseline beside the map (ReplayResult::stanley_layer): its per-return store
  // fed from the map stage's accepted-return hook (StanleyReplayFeed). Defaults as
  // terrastat reproduce runs it.
  bool stanley = true;
  StanleyConfig stanley_config;
};

struct ReplayResult {
  // Dense windows over the known tiles of the tiled global maps (GlobalStage::dense_*).
  std::unique_ptr<GlobalTerrainMap> global;
  std::unique_ptr<GlobalTravMap> global_trav;
  std::uint64_t global_dropped = 0;      // hand-overs the global maps could not keep (both maps)
  std::size_t global_tiles = 0;          // terrain tiles known
  std::optional<TravLayer> final_layer;  // the local traversability grid at the end
  // The local terrain map at the end, for images that compare detectors on the same terrain
  // (terrastat replay's trav-compare.png).
  std::shared_ptr<const TerrainMap> final_terrain;
  std::vector<PathPose> path;  // where rollover was evaluated
  std::vector<RollResult> roll;
  PathRollResult path_roll;
  IngestCounts counts;
  std::size_t batches = 0;          // scans ingested
  std::uint64_t snapshot_hash = 0;  // wire replays: chained hash of the published snapshots
  std::uint64_t snapshots = 0;
  // The Stanley baseline (core/trav/baselines/stanley.hpp) on the returns the local map
  // accepted, analysed at the last return's time over the final block window (cells whose
  // returns are all older than StanleyConfig::max_age_s are unknown, by Stanley's rule).
  std::optional<TravLayer> stanley_layer;
  StanleyConfig stanley_config;  // what it ran with
  // The map frame's origin on the Earth: set by replay_wire (the INS's first accepted fix);
  // a sequence's poses are already local, so replay() leaves it unset.
  MapGeodeticOrigin geodetic;
};

// Feeds a Stanley return store from a map's accepted-return hook (ReturnSink), following
// the map's block window: the map scrolls at the start of each scan's ingest, so the first
// return after a scroll is where the store learns of it (nothing was added in between);
// finish() follows once more for a scroll with no return after it. Newest return time
// kept for the analysis. No allocation; runs inside ingest.
class StanleyReplayFeed final : public ReturnSink {
 public:
  StanleyReplayFeed(const TerrainMap& map, ReturnStore& store) noexcept
      : map_(map), store_(store), origin_(store.window().origin()) {}
  void absorb(double x, double y, double z, TimeNs t_ns) noexcept override;
  void finish() noexcept;
  [[nodiscard]] TimeNs newest_ns() const noexcept { return newest_ns_; }

 private:
  const TerrainMap& map_;
  ReturnStore& store_;
  CellIndex origin_;
  TimeNs newest_ns_ = 0;
};

// Throws std::invalid_argument on a bad configuration; `error` gets a dense output refused.
ReplayResult replay(const Sequence& seq, const ReplayOptions& options,
                    std::string* error = nullptr);

// The same steps as replay(), one batch at a time, for inputs too large to hold in memory
// (terrastat ingest: point clouds with a trajectory). `next` fills its argument with the
// next batch and returns false at the end (or on an input error, which the caller keeps
// and checks: the result is then incomplete). Batches go through the map stage in order,
// exactly as replay() takes a sequence's.
using BatchSource = std::function<bool(Batch&)>;
ReplayResult replay_batches(const Extrinsic& mount, const BatchSource& next,
                            const ReplayOptions& options, std::string* error = nullptr);

struct WireReplayOptions {
  pipeline::PipelineConfig pipeline;
  RolloverConfig rollover;
  double rollover_path_m = 25.0;
  TimeNs tick_ns = 10 * kNsPerMs;          // map job period on the data clock
  TimeNs watermark_lag_ns = 2 * kNsPerMs;  // as terrastatd's map task
  std::size_t max_bytes = std::size_t{1} << 31U;
  bool stanley = true;  // as ReplayOptions::stanley
  StanleyConfig stanley_config;
  // The lidar's table ([lidar] calibration, as terrastatd takes it); none: the model's
  // built-in one.
  std::optional<hal::velodyne::Calibration> lidar_calibration;
};

// Empty error on success. RAM only, like replay(): the pools of options.pipeline.global
// bound the maps (terrastatd adds a tile store in its map folder).
ReplayResult replay_wire(const std::string& pcap_path, const std::string& ins_path,
                         const WireReplayOptions& options, std::string* error);

}  // namespace terrastat::sim
