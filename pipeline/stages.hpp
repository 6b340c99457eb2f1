#pragma once
// The task graph of terrastat, in code: the stages, the one owner of each structure and the
// hand-off type on each edge. `terrastat replay` and terrastatd both call these step
// functions, so offline and live maps cannot drift apart.
//
//   stage (task)        owns                                  hand-off out (type, ring)
//   ─────────────────── ───────────────────────────────────── ─────────────────────────────
//   lidar (lidar_rx)    decoder, scan assembler + its pool    ScanSlot → ScanRing
//   ins   (ins_rx)      framer, decoder, InsGate              Pose → PoseRing
//   map   (map)         PoseHistory, TerrainMap, TravGrid     CellHandover → CellRing,
//                                                             TravHandover → TravRing,
//                                                             CostSnapshot → TripleBuffer
//   cost  (cost_tx)     the reader side of the snapshot       CostPublisher (CAN)
//   global (worker,     TiledTerrainMap, TiledTravMap         tile files + manifests
//          non-RT)     (cold tiles in the injected TileStore) (checkpoints)
//
// Every structure has one writer; the only shared objects are the rings and the triple
// buffer (sched/lockfree), each single-producer single-consumer. The map task's job is
// lidar- and INS-time driven (event time): see MapStage. Construction allocates
// everything; the step functions allocate nothing, never throw and never block.
#include <cstdint>
#include <memory>
#include <optional>

#include "hal/ins/ins_gate.hpp"
#include "hal/velodyne/calibration.hpp"
#include "pipeline/clock_domains.hpp"
#include "pipeline/cost_snapshot.hpp"
#include "pipeline/global_stage.hpp"
#include "pipeline/handoff.hpp"
#include "pipeline/ins_stage.hpp"
#include "pipeline/lidar_stage.hpp"
#include "pipeline/map_stage.hpp"
#include "sched/lockfree/triple_buffer.hpp"

namespace terrastat::pipeline {

struct PipelineConfig {
  LidarStageConfig lidar;
  hal::ins::InsGateConfig gate;
  MapStageConfig map;
  GlobalStageConfig global;                  // the tiled global maps and their checkpoint period
  TimeNs lidar_timeout_ns = 500 * kNsPerMs;  // no scan for this long: output not valid
};

const char* check_config(const PipelineConfig& c) noexcept;

// What one map job did.
struct MapJobResult {
  std::uint32_t scans = 0;        // ingested in this job
  std::uint32_t no_pose = 0;      // dropped in this job
  std::uint32_t flags = 0;        // of the snapshot it published
  TimeNs oldest_last_gps_ns = 0;  // last return of the oldest scan ingested (latency)
};

class Pipeline {
 public:
  // Allocates every stage, ring and snapshot buffer. Throws std::invalid_argument on a bad
  // configuration (start-up only); the local map starts centred on (x, y). The global
  // maps keep cold tiles in `store` (null: RAM only, bounded by the pools); it must outlive
  // the pipeline, and global().start() opens it before the run.
  Pipeline(const PipelineConfig& config, const hal::velodyne::Calibration& calibration,
           double centre_x = 0.0, double centre_y = 0.0, TileStore* store = nullptr);

  // lidar task
  void lidar_datagram(std::span<const std::uint8_t> payload, RealtimeNs stamp) noexcept {
    lidar_.on_datagram(payload, stamp);
  }
  void lidar_flush() noexcept { lidar_.flush(); }
  // ins task
  void ins_bytes(std::span<const std::byte> bytes) noexcept { ins_.on_bytes(bytes); }
  void ins_sample(const hal::ins::InsSample& sample) noexcept { ins_.on_sample(sample); }
  // map task: poses into the history, every ready scan ingested in order, one snapshot
  // published with the health flags of this watermark.
  MapJobResult map_job(GpsNs watermark, MonoNs release) noexcept;
  // global worker: bounded drain of the hand-over rings.
  std::size_t global_step(std::size_t max_items) noexcept {
    return global_.drain(cells_, trav_, max_items);
  }
  // global worker: both global maps checkpointed (blocks on the store's I/O).
  bool global_checkpoint() noexcept { return global_.checkpoint(); }
  // After every producer stopped: the poses still in their ring into the history, one last
  // job at a watermark past every pose that arrived, the scans that still cannot be mapped
  // (after the last pose) counted as without pose, the local maps handed over whole, rings
  // drained into the global maps (single-threaded end of a run).
  void finish() noexcept;

  // cost task (reader side of the triple buffer)
  sched::TripleBuffer<CostSnapshot>& snapshots() noexcept { return *snapshots_; }

  [[nodiscard]] const LidarStage& lidar() const noexcept { return lidar_; }
  [[nodiscard]] const InsStage& ins() const noexcept { return ins_; }
  [[nodiscard]] const MapStage& map() const noexcept { return map_; }
  // The map stage's accepted-return hook (MapStage::set_return_sink); initialisation only.
  void set_return_sink(ReturnSink* accepted) noexcept { map_.set_return_sink(accepted); }
  [[nodiscard]] const GlobalStage& global() const noexcept { return global_; }
  [[nodiscard]] GlobalStage& global() noexcept { return global_; }
  [[nodiscard]] const CellRing& cell_ring() const noexcept { return cells_; }
  [[nodiscard]] const TravRing& trav_ring() const noexcept { return trav_; }
  [[nodiscard]] const ScanRing& scan_ring() const noexcept { return scans_; }
  [[nodiscard]] const PoseRing& pose_ring() const noexcept { return poses_; }
  [[nodiscard]] const PipelineConfig& config() const noexcept { return config_; }
  // Chained hash of every snapshot the map task published (pipeline/cost_snapshot.hpp).
  [[nodiscard]] std::uint64_t snapshot_hash() const noexcept { return hash_; }
  // Flags of the newest publication (health at the end of a run).
  [[nodiscard]] std::uint32_t last_flags() const noexcept { return last_flags_; }

 private:
  [[nodiscard]] std::uint32_t health_flags(GpsNs watermark) const noexcept;
  void take_poses() noexcept;  // the pose ring into the history, bounded by its capacity
  bool next_scan(ScanSlot& slot) noexcept;             // the held scan first, else the ring's next
  void count_unmapped(const ScanView& view) noexcept;  // without pose, or empty

  PipelineConfig config_;
  // Rings first: the stages hold references to them.
  ScanRing scans_;
  PoseRing poses_;
  CellRing cells_;
  TravRing trav_;
  std::unique_ptr<sched::TripleBuffer<CostSnapshot>> snapshots_;
  LidarStage lidar_;
  InsStage ins_;
  MapStage map_;
  GlobalStage global_;
  RingCellSink cell_sink_;
  RingTravSink trav_sink_;
  std::optional<ScanSlot> pending_;  // popped, not yet ready (after the watermark)
  GpsNs last_scan_;                  // last return of the newest scan ingested
  bool any_scan_ = false;
  std::uint64_t hash_ = kHashSeed;
  std::uint32_t last_flags_ = 0;
};

}  // namespace terrastat::pipeline
