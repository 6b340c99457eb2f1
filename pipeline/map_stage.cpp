#include "pipeline/map_stage.hpp"

#include <stdexcept>

namespace terrastat::pipeline {

const char* check_config(const MapStageConfig& c) noexcept {
  if (const char* why = check_config(c.terrain)) {
    return why;
  }
  if (const char* why = check_config(c.trav)) {
    return why;
  }
  // The face-edge rule takes returns within edge_ground_m of a cell's lowest for its ground
  // (core/trav/step/face_edge.hpp): a band as tall as a step would hide one.
  if (!(c.terrain.edge_ground_m < c.trav.dz_max_m)) {
    return "terrain_map.edge_ground_m must be below traversability.dz_max_m (a rise it takes "
           "for ground would be a step)";
  }
  if (c.chunk_points == 0 || c.chunk_points > 65536) {
    return "map.chunk_points must be in 1..65536";
  }
  if (c.poses.capacity < 2 || c.poses.max_gap_ns <= 0) {
    return "ins.history_capacity must be >= 2 and ins.max_gap_s > 0";
  }
  if (c.pose_wait_ns <= 0) {
    return "map.pose_wait_s must be > 0";
  }
  return check_snapshot_fits(c.terrain.cells_x / c.terrain.block_cells,
                             c.terrain.cells_y / c.terrain.block_cells);
}

namespace {
const MapStageConfig& checked(const MapStageConfig& c) {
  if (const char* why = check_config(c)) {
    throw std::invalid_argument(why);
  }
  return c;
}
}  // namespace

MapStage::MapStage(const MapStageConfig& config, double centre_x, double centre_y)
    : config_(checked(config)),
      map_(config_.terrain, centre_x, centre_y),
      grid_(map_, config_.trav),
      snapshot_cells_(grid_.layer().slots().size()),
      history_(config_.poses) {}

void MapStage::add_pose(const Pose& pose) noexcept {
  if (history_.push(pose) != hal::ins::PushResult::kOk) {
    ++counters_.poses_rejected;
  }
}

ScanDecision MapStage::decide(const ScanView& scan, GpsNs watermark) const noexcept {
  if (scan.last > watermark) {
    return ScanDecision::kWait;
  }
  const hal::ins::PoseLookup p = history_.at(scan.last.ns);
  if (p.ok()) {
    return ScanDecision::kIngest;
  }
  // Only "the INS has not got there yet" is worth waiting for, and only for a while.
  if (p.status == hal::ins::LookupStatus::kAfterHistory ||
      p.status == hal::ins::LookupStatus::kEmpty) {
    return watermark.ns - scan.last.ns > config_.pose_wait_ns ? ScanDecision::kNoPose
                                                              : ScanDecision::kWait;
  }
  return ScanDecision::kNoPose;
}

void MapStage::count_no_pose(const ScanView& scan) noexcept {
  ++counters_.scans_no_pose;
  counters_.points_no_pose += scan.points.size();
}

void MapStage::ingest(const ScanView& scan, CellSink* cells, TravSink* trav) noexcept {
  const hal::ins::PoseLookup end = history_.at(scan.last.ns);
  if (!end.ok()) {
    count_no_pose(scan);
    return;
  }
  const ScrollResult sr = map_.scroll_to(end.pose.x, end.pose.y, cells);
  counters_.cells_handed_over += sr.cells_handed_over;
  const std::span<const LidarPoint> pts = scan.points;
  for (std::size_t i = 0; i < pts.size(); i += config_.chunk_points) {
    const std::size_t n =
        pts.size() - i < config_.chunk_points ? pts.size() - i : config_.chunk_points;
    const std::span<const LidarPoint> chunk = pts.subspan(i, n);
    // Middle of the chunk's time span: the pose error is at most half the chunk's motion.
    const TimeNs mid = chunk.front().t_ns + (chunk.back().t_ns - chunk.front().t_ns) / 2;
    const hal::ins::PoseLookup p = history_.at(mid);
    if (!p.ok()) {
      ++counters_.chunks_no_pose;
      counters_.points_no_pose += n;
      continue;
    }
    counters_.ingest += map_.ingest(chunk, p.pose, config_.mount, accepted_);
  }
  const TravUpdateStats ts = grid_.update(map_, trav);
  counters_.trav_cells_handed_over += ts.cells_handed_over;
  ++counters_.scans_ingested;
}

void MapStage::publish(GpsNs watermark, MonoNs release, std::uint32_t flags,
                       CostSnapshot& out) noexcept {
  snapshot_cells_.fill(grid_.layer(), out);
  ++counters_.publications;
  out.sequence = counters_.publications;
  out.watermark_gps_ns = watermark.ns;
  out.release_mono_ns = release.ns;
  out.scans_ingested = counters_.scans_ingested;
  if (history_.size() > 0) {
    const Pose& v = history_.newest();
    out.vehicle_x_m = v.x;
    out.vehicle_y_m = v.y;
    out.vehicle_yaw_rad = v.yaw;
  }
  std::uint32_t f = flags & ~static_cast<std::uint32_t>(kSnapshotValid | kSnapshotStale);
  if (counters_.scans_ingested == last_published_scans_) {
    f |= kSnapshotStale;
  }
  if (counters_.scans_ingested > 0 &&
      (f & (kSnapshotNoPose | kSnapshotNoLidar | kSnapshotShutdown)) == 0U) {
    f |= kSnapshotValid;
  }
  out.flags = f;
  last_published_scans_ = counters_.scans_ingested;
}

void MapStage::handover_all(CellSink& cells, TravSink& trav) noexcept {
  counters_.trav_cells_handed_over += grid_.handover_all(trav);
  counters_.cells_handed_over += map_.handover_all(cells);
}

}  // namespace terrastat::pipeline
