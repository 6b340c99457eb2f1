#include "pipeline/stages.hpp"

#include <stdexcept>

namespace terrastat::pipeline {

const char* check_config(const PipelineConfig& c) noexcept {
  if (const char* why = check_config(c.lidar)) {
    return why;
  }
  if (const char* why = check_config(c.map)) {
    return why;
  }
  if (const char* why = check_config(c.global)) {
    return why;
  }
  if (c.lidar_timeout_ns <= 0) {
    return "lidar.timeout_s must be > 0";
  }
  return nullptr;
}

namespace {
// `c` checked, with the global maps' resolutions derived from the local map's.
PipelineConfig checked(const PipelineConfig& c) {
  if (const char* why = check_config(c)) {
    throw std::invalid_argument(why);
  }
  PipelineConfig out = c;
  out.global = at_resolutions(c.global, c.map.terrain);
  return out;
}
}  // namespace

Pipeline::Pipeline(const PipelineConfig& config, const hal::velodyne::Calibration& calibration,
                   double centre_x, double centre_y, TileStore* store)
    : config_(checked(config)),
      snapshots_(std::make_unique<sched::TripleBuffer<CostSnapshot>>()),
      ins_(config_.gate, poses_),
      map_(config_.map, centre_x, centre_y),
      global_(config_.global, store),
      cell_sink_(cells_),
      trav_sink_(trav_) {
  const char* why = nullptr;
  if (!lidar_.init(config_.lidar, calibration, scans_, &why)) {
    throw std::invalid_argument(why);
  }
}

std::uint32_t Pipeline::health_flags(GpsNs watermark) const noexcept {
  std::uint32_t f = 0;
  const auto& h = map_.poses();
  // Judged on data time, so a replay and a live run flag the same jobs.
  if (h.size() == 0 || watermark.ns - h.newest().t_ns > config_.map.pose_wait_ns) {
    f |= kSnapshotNoPose;
  }
  if (!any_scan_ || watermark.ns - last_scan_.ns > config_.lidar_timeout_ns) {
    f |= kSnapshotNoLidar;
  }
  return f;
}

void Pipeline::take_poses() noexcept {
  Pose p;
  // Bounded by the ring's capacity: the INS task cannot outrun one job by more.
  for (std::size_t i = 0; i < kPoseRingCapacity && poses_.pop(p); ++i) {
    map_.add_pose(p);
  }
}

bool Pipeline::next_scan(ScanSlot& slot) noexcept {
  if (pending_) {
    slot = *pending_;
    return true;
  }
  return scans_.pop(slot);
}

void Pipeline::count_unmapped(const ScanView& view) noexcept {
  if (view.points.empty()) {
    map_.count_empty();
  } else {
    map_.count_no_pose(view);
  }
}

MapJobResult Pipeline::map_job(GpsNs watermark, MonoNs release) noexcept {
  MapJobResult r;
  take_poses();
  for (std::size_t i = 0; i < kScanRingCapacity; ++i) {
    ScanSlot slot = 0;
    if (!next_scan(slot)) {
      break;
    }
    const hal::velodyne::Scan& s = lidar_.scan(slot);
    const ScanView view{s.points, GpsNs{s.t_first_ns}, GpsNs{s.t_last_ns}};
    const ScanDecision d =
        view.points.empty() ? ScanDecision::kNoPose : map_.decide(view, watermark);
    if (d == ScanDecision::kWait) {
      pending_ = slot;
      break;
    }
    pending_.reset();
    if (d == ScanDecision::kIngest) {
      map_.ingest(view, &cell_sink_, &trav_sink_);
      last_scan_ = view.last;
      any_scan_ = true;
      if (r.scans == 0) {
        r.oldest_last_gps_ns = view.last.ns;
      }
      ++r.scans;
    } else {
      count_unmapped(view);
      r.no_pose += view.points.empty() ? 0U : 1U;
    }
    lidar_.release(slot);
  }
  CostSnapshot& out = snapshots_->back();
  map_.publish(watermark, release, health_flags(watermark), out);
  hash_ = pipeline::snapshot_hash(out, hash_);
  last_flags_ = out.flags;
  r.flags = out.flags;
  snapshots_->publish();
  return r;
}

void Pipeline::finish() noexcept {
  lidar_.flush();
  ins_.finish();
  // Everything that arrived is ready now: a watermark at the newest pose. The poses still
  // in the ring count too: a live run stopped while its map task lagged leaves some there,
  // and a watermark at the newest pose the task had taken left the scans after it waiting,
  // never mapped and never counted (found by the HIL's live-equals-offline map check).
  take_poses();
  GpsNs end{0};
  if (map_.poses().size() > 0) {
    end = GpsNs{map_.poses().newest().t_ns};
  }
  (void)map_job(end, MonoNs{0});
  // What waits now (after the last pose) never will be mapped: counted as without pose.
  for (std::size_t i = 0; i < kScanRingCapacity; ++i) {
    ScanSlot slot = 0;
    if (!next_scan(slot)) {
      break;
    }
    pending_.reset();
    const hal::velodyne::Scan& s = lidar_.scan(slot);
    count_unmapped(ScanView{s.points, GpsNs{s.t_first_ns}, GpsNs{s.t_last_ns}});
    lidar_.release(slot);
  }
  global_.drain_all(cells_, trav_);
  // The local maps' cells straight into the global maps: every producer has stopped, so
  // this thread is the only one left touching either side.
  map_.handover_all(global_.terrain(), global_.trav());
}

}  // namespace terrastat::pipeline
