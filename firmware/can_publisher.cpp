#include "firmware/can_publisher.hpp"

#include <cstring>

namespace terrastat::firmware {

bool LineRingSink::write(std::span<const std::byte> data) noexcept {
  CandumpLine line;
  if (data.size() > line.text.size()) {
    return false;
  }
  line.size = static_cast<std::uint16_t>(data.size());
  std::memcpy(line.text.data(), data.data(), data.size());
  return ring_.push(line);  // a refusal is counted by the ring (and by the log port)
}

const char* CanCostPublisher::init(const cancost::CanOutputConfig& config,
                                   std::uint32_t nominal_bps, std::uint32_t data_bps,
                                   hal::CanTxPort* live) {
  config_ = config;
  if (live != nullptr) {
    return tx_.init(config, *live);
  }
  port_ = std::make_unique<hal::CandumpLogPort>(sink_, "can0", nominal_bps, data_bps);
  return tx_.init(config, *port_);
}

void CanCostPublisher::job(const pipeline::CostSnapshot* latest, std::uint32_t deadline_misses,
                           std::uint32_t overruns, TimeNs now_realtime_ns) noexcept {
  ++counts_.jobs;
  if (latest != nullptr && latest->sequence != last_sequence_) {
    last_sequence_ = latest->sequence;
    ++counts_.snapshots;
    const std::size_t n = latest->cells().size();
    const auto p = latest->probabilities();
    for (std::size_t k = 0; k < n; ++k) {
      // The hybrid interpretation (trav_cell.hpp): unknown, cost below lethal_p, lethal.
      cls_[k] = p[k] < 0.0F                                     ? cancost::CellClass::unknown
                : static_cast<double>(p[k]) >= config_.lethal_p ? cancost::CellClass::lethal
                                                                : cancost::CellClass::cost;
    }
    view_.p_obstacle = p;
    view_.cls = std::span<const cancost::CellClass>(cls_.data(), n);
    view_.nx = latest->nx;
    view_.ny = latest->ny;
    view_.origin_x = latest->origin_x;
    view_.origin_y = latest->origin_y;
    view_.resolution_m = static_cast<double>(latest->resolution_m);
    view_.layout = cancost::SnapshotLayout::row_major;
    view_.vehicle_x_m = latest->vehicle_x_m;
    view_.vehicle_y_m = latest->vehicle_y_m;
    view_.vehicle_yaw_rad = latest->vehicle_yaw_rad;
    view_.stamp_vehicle_ns = latest->watermark_gps_ns;
    have_view_ = true;
    snapshot_ins_ = (latest->flags & pipeline::kSnapshotNoPose) != 0U ? cancost::InsHealth::stale
                                                                      : cancost::InsHealth::ok;
    health_.lidar_ok = (latest->flags & pipeline::kSnapshotNoLidar) == 0U;
    health_.map_valid = latest->valid();
  }
  // A bad INS status outranks the snapshot's view: the poses stop at once, but the map's
  // flag says NoPose only after pose_wait_s, and then only `stale`.
  health_.ins = ins_bad_ ? cancost::InsHealth::bad : snapshot_ins_;
  health_.time_synced = have_view_ && time_synced_;
  // Inhibit: shutdown (invalidate) or the operator's line. A map that is not valid is
  // `invalid` (MapInvalid), not inhibited: the status says why.
  health_.inhibit = invalid_ || gpio_inhibit_;
  health_.deadline_misses = deadline_misses;
  health_.overruns = overruns;
  inhibited_jobs_ += health_.inhibit ? 1U : 0U;
  // The snapshot's age is judged against now on its own clock: a map task that stops
  // publishing leaves the last cells going out as stale, never as fresh.
  const TimeNs now_vehicle = now_gps_ns_ != 0 ? now_gps_ns_ : view_.stamp_vehicle_ns;
  const auto before = tx_.counters().frames_sent;
  // Inhibited: the status frame alone (no cells) until released. Likewise while the time
  // is not synchronised (live, before the INS clock mapping): cells stamped on the host's
  // clock would be followed, once the mapping exists, by cells stamped up to the host
  // clock's error *earlier*, which a receiver that keeps the newest snapshot ignores (the
  // HIL's regions stopped 15 s before the end of the drive that way).
  const bool send_cells = have_view_ && !health_.inhibit && health_.time_synced;
  (void)tx_.job(send_cells ? &view_ : nullptr, health_, now_vehicle, now_realtime_ns);
  counts_.frames += tx_.counters().frames_sent - before;
}

}  // namespace terrastat::firmware
