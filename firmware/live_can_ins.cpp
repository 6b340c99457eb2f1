#include "firmware/live_can_ins.hpp"

#include "firmware/host_clock.hpp"

namespace terrastat::firmware {

bool LiveCanInsSource::open(const config::LiveInputConfig& c, int leap_seconds,
                            std::string* error) {
  if (const char* why = config::check_live_ins(c)) {  // for callers that build it in code
    *error = why;
    return false;
  }
  hal::CanSocketOptions o;
  o.fd = false;  // NMEA 2000 is classic CAN; an FD interface delivers classic frames too
  o.loopback = false;
  o.error_frames = true;
  o.timestamps = true;
  const hal::CanOpenStatus s = socket_.open(c.ins_can_interface.c_str(), o);
  if (s != hal::CanOpenStatus::ok) {
    *error = "INS CAN interface " + c.ins_can_interface + ": " + hal::to_string(s);
    return false;
  }
  socket_port_.emplace(socket_);
  open_port(*socket_port_, leap_seconds);
  return true;
}

void LiveCanInsSource::open_port(hal::CanRxPort& port, int leap_seconds) noexcept {
  port_ = &port;
  leap_seconds_ = leap_seconds;
}

std::size_t LiveCanInsSource::poll(pipeline::GpsNs /*now*/, pipeline::Pipeline& p) noexcept {
  ++counters_.polls;
  if (port_ == nullptr) {
    ++counters_.receive_errors;
    return 0;
  }
  std::size_t frames = 0;
  int i = 0;
  for (; i < kMaxFramesPerJob; ++i) {  // bounded; what is left waits for the next job
    hal::CanFrame f;
    TimeNs rx_realtime = 0;
    const hal::CanIo io = port_->receive(f, rx_realtime);
    if (io == hal::CanIo::would_block) {
      break;
    }
    if (io == hal::CanIo::error_frame) {
      ++counters_.error_frames;
      continue;
    }
    if (io != hal::CanIo::ok) {
      ++(io == hal::CanIo::link_down ? counters_.link_down : counters_.receive_errors);
      break;
    }
    const TimeNs read_mono = host_monotonic_now().ns;
    if (rx_realtime == 0) {
      ++counters_.no_stamp;
      rx_realtime = host_realtime_now().ns;
    }
    ++counters_.frames;
    ++frames;
    const TimeNs t_gps =
        pipeline::gps_from_realtime(pipeline::RealtimeNs{rx_realtime}, leap_seconds_).ns;
    hal::ins::InsSample sample;
    if (decoder_.push(f, t_gps, sample)) {
      ++counters_.samples;
      p.ins_sample(sample);
      observe_clock(p, read_mono);
    }
  }
  if (i == kMaxFramesPerJob) {
    ++counters_.frame_limit;
  }
  return frames;
}

void LiveCanInsSource::observe_clock(const pipeline::Pipeline& p, TimeNs read_mono) noexcept {
  const pipeline::InsCounters& ic = p.ins().counters();
  if (ic.poses == poses_seen_) {
    return;  // the gate refused the sample: no evidence
  }
  poses_seen_ = ic.poses;
  clock_.observe_message(ic.last_pose.ns, read_mono);
  if (const auto off = clock_.offset(read_mono)) {  // host - gps
    gps_minus_mono_.store(-*off, std::memory_order_relaxed);
    mapped_.store(true, std::memory_order_release);
  }
}

std::optional<TimeNs> LiveCanInsSource::gps_minus_mono(pipeline::MonoNs /*now*/) const noexcept {
  if (!mapped_.load(std::memory_order_acquire)) {
    return std::nullopt;
  }
  return gps_minus_mono_.load(std::memory_order_relaxed);
}

}  // namespace terrastat::firmware
