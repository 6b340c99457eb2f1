#include "firmware/live_source.hpp"

#include <cstring>

#include "firmware/host_clock.hpp"

namespace terrastat::firmware {
bool LiveLidarSource::open(const config::LiveInputConfig& c, std::string* error) {
  // The loader has checked these (config::check_live_lidar); checked again for callers
  // that build the configuration in code.
  if (const char* why = config::check_live_lidar(c)) {
    *error = why;
    return false;
  }
  hal::velodyne::ReceiverConfig rc;
  (void)config::parse_ipv4(c.lidar_address, rc.bind_ip);
  (void)config::parse_ipv4(c.lidar_sensor_address, rc.sensor_ip);  // 0.0.0.0: any source
  rc.bind_interface = c.lidar_interface;
  rc.data_port = static_cast<std::uint16_t>(c.lidar_data_port);
  rc.position_port = static_cast<std::uint16_t>(c.lidar_position_port);
  rc.sensor_data_src_port = static_cast<std::uint16_t>(c.lidar_sensor_data_source_port);
  rc.sensor_position_src_port = static_cast<std::uint16_t>(c.lidar_sensor_position_source_port);
  std::string why;
  asked_rcvbuf_ = rc.receive_buffer_bytes;
  if (!rx_.open(rc, &why)) {
    *error = "lidar UDP receiver on " + c.lidar_address + ":" + std::to_string(c.lidar_data_port) +
             (c.lidar_interface.empty() ? "" : " (interface " + c.lidar_interface + ")") + ": " +
             why;
    return false;
  }
  return true;
}

std::size_t LiveLidarSource::poll(pipeline::GpsNs /*now*/, pipeline::Pipeline& p) noexcept {
  ++counters_.polls;
  p_ = &p;
  std::size_t total = 0;
  int batches = 0;
  for (; batches < kMaxBatchesPerJob; ++batches) {  // bounded: one recvmmsg batch per socket each
    const std::size_t n = rx_.poll(*this);
    total += n;
    if (n == 0) {
      break;
    }
  }
  if (batches == kMaxBatchesPerJob) {
    ++counters_.batch_limit;
  }
  p_ = nullptr;
  return total;
}

// Data and position packets go to the lidar stage alike: it tells them apart by size.
void LiveLidarSource::on_data(std::span<const std::uint8_t> payload, TimeNs kernel_ns) noexcept {
  p_->lidar_datagram(payload, pipeline::RealtimeNs{kernel_ns});
}
void LiveLidarSource::on_position(std::span<const std::uint8_t> payload,
                                  TimeNs kernel_ns) noexcept {
  p_->lidar_datagram(payload, pipeline::RealtimeNs{kernel_ns});
}

bool LiveInsSource::open(const config::LiveInputConfig& c, TimeNs ins_period_ns,
                         std::string* error) {
  if (!hal::serial::baud_supported(c.ins_baud)) {
    *error = "ins.baud " + std::to_string(c.ins_baud) + " is not a supported serial rate";
    return false;
  }
  const hal::serial::SerialError e = port_.open({c.ins_device, c.ins_baud});
  if (e != hal::serial::SerialError::kNone) {
    *error = "INS serial device " + c.ins_device + ": " + std::string(hal::serial::describe(e));
    if (port_.last_errno() != 0) {
      *error += std::string(" (") + std::strerror(port_.last_errno()) + ")";
    }
    return false;
  }
  buf_.assign(hal::serial::read_size_for(c.ins_baud, ins_period_ns), std::byte{0});
  return true;
}

std::size_t LiveInsSource::poll(pipeline::GpsNs /*now*/, pipeline::Pipeline& p) noexcept {
  ++counters_.polls;
  if (pps_ != nullptr) {
    // PPS edges (kernel CLOCK_MONOTONIC stamps) pin the mapping to the whole GPS second;
    // the clock counts the edges it takes and the ones it rejects (no mapping yet, or not
    // near a whole second).
    hal::GpioEdgeEvent ev;
    bool took = false;
    for (int i = 0; i < kMaxPpsEdgesPerJob && pps_->read_event(ev) == hal::GpioStatus::ok; ++i) {
      took = (ev.rising && clock_.observe_pps(ev.monotonic_ns)) || took;
    }
    if (took) {
      if (const auto off = clock_.offset(host_monotonic_now().ns)) {  // host − gps
        gps_minus_mono_.store(-*off, std::memory_order_relaxed);
        mapped_.store(true, std::memory_order_release);
      }
    }
  }
  std::size_t reads = 0;
  for (int i = 0; i < kMaxReadsPerJob; ++i) {  // bounded; a full buffer means more waits
    const hal::serial::IoResult r = port_.read(buf_);
    const TimeNs read_mono = host_monotonic_now().ns;
    if (!r.ok()) {
      ++(r.error == hal::serial::SerialError::kHangup ? counters_.hangups : counters_.read_errors);
      break;
    }
    if (r.bytes == 0) {
      break;
    }
    ++reads;
    p.ins_bytes(std::span<const std::byte>(buf_.data(), r.bytes));
    // Clock evidence: the newest accepted pose's GPS time, read no earlier than now.
    const pipeline::InsCounters& ic = p.ins().counters();
    if (ic.poses != poses_seen_) {
      poses_seen_ = ic.poses;
      clock_.observe_message(ic.last_pose.ns, read_mono);
      if (const auto off = clock_.offset(read_mono)) {  // host − gps
        gps_minus_mono_.store(-*off, std::memory_order_relaxed);
        mapped_.store(true, std::memory_order_release);
      }
    }
    if (r.bytes < buf_.size()) {
      break;
    }
    if (i + 1 == kMaxReadsPerJob) {
      ++counters_.read_limit;
    }
  }
  return reads;
}

std::optional<TimeNs> LiveInsSource::gps_minus_mono(pipeline::MonoNs /*now*/) const noexcept {
  if (!mapped_.load(std::memory_order_acquire)) {
    return std::nullopt;
  }
  return gps_minus_mono_.load(std::memory_order_relaxed);
}

}  // namespace terrastat::firmware
