#include "hal/can/cost_transmitter.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>

namespace terrastat::hal {
namespace {

CanFrame to_can_frame(const cancost::WireFrame& w) noexcept {
  CanFrame f;
  f.id = w.id;
  f.extended = w.extended;
  f.fd = w.fd;
  f.brs = w.fd;
  f.len = w.len;
  std::memcpy(f.data.data(), w.data, sizeof w.data);
  return f;
}

}  // namespace

void SocketTxPort::begin_job(TimeNs /*realtime_ns*/) noexcept {
  CanFrame f;
  for (int i = 0; i < max_drain; ++i) {
    const CanIo r = socket_.receive(f);
    if (r == CanIo::would_block || r == CanIo::not_open || r == CanIo::os_error) {
      break;
    }
  }
}

const char* CostTransmitter::init(const cancost::CanOutputConfig& cfg, CanTxPort& port) {
  if (const char* why = encoder_.init(cfg)) {
    return why;
  }
  port_ = &port;
  plan_ = &empty_;
  slices_ = cfg.slices_per_period;
  slice_budget_ns_ = static_cast<std::int64_t>(cfg.budget_fraction * cfg.period_s * 1e9) /
                     static_cast<std::int64_t>(slices_);
  cancost::WireFrame probe;
  probe.fd = cfg.fd;
  probe.extended = cfg.extended_ids;
  probe.len = cfg.fd ? cancost::kFdControlLen : cancost::kClassicLen;
  const std::int64_t shortest = cancost::worst_time_ns(probe, encoder_.rates());
  frames_per_slice_ = static_cast<std::uint32_t>(
      std::min<std::int64_t>(slice_budget_ns_ / shortest, encoder_.frame_capacity()));
  return nullptr;
}

void CostTransmitter::abandon() noexcept {
  if (in_progress_) {
    ++counters_.cycles_abandoned;
  }
  in_progress_ = false;
  next_ = 0;
  encoder_.reset_mirror();
}

// Faults are reported when they clear: the first status frame the bus carries again holds
// the new count and the reason bit.
void CostTransmitter::note_recovery() noexcept {
  if (in_bus_off_ && !port_->bus_off()) {
    in_bus_off_ = false;
    ++link_.bus_off_events;
  }
}

CostTxState CostTransmitter::drain() noexcept {
  std::int64_t budget = slice_budget_ns_;
  while (next_ < plan_->frames.size()) {
    const cancost::WireFrame& w = plan_->frames[next_];
    const std::int64_t t = cancost::worst_time_ns(w, encoder_.rates());
    if (t > budget) {
      ++counters_.slice_budget_stops;
      return CostTxState::sending;
    }
    const CanIo r = port_->send(to_can_frame(w));
    switch (r) {
      case CanIo::ok:
        ++next_;
        budget -= t;
        ++counters_.frames_sent;
        counters_.bus_time_sent_ns += t;
        if (in_link_down_) {
          in_link_down_ = false;
          ++link_.link_down_events;
        }
        continue;
      case CanIo::no_buffer:
        ++counters_.tx_no_buffer;
        ++link_.tx_refused;
        return CostTxState::paced;
      case CanIo::would_block:
        ++counters_.tx_would_block;
        ++link_.tx_refused;
        return CostTxState::paced;
      case CanIo::bus_off:
        ++counters_.tx_bus_off;
        in_bus_off_ = true;
        abandon();
        return CostTxState::bus_off;
      case CanIo::link_down:
        ++counters_.tx_link_down;
        in_link_down_ = true;
        abandon();
        return CostTxState::link_down;
      default:
        ++counters_.tx_errors;
        abandon();
        return CostTxState::error;
    }
  }
  in_progress_ = false;
  ++counters_.cycles_completed;
  return CostTxState::idle;
}

CostTxState CostTransmitter::job(const cancost::CostSnapshot* snapshot,
                                 const cancost::OutputHealth& health, TimeNs now_vehicle_ns,
                                 TimeNs now_realtime_ns) noexcept {
  ++counters_.jobs;
  port_->begin_job(now_realtime_ns);
  const bool cycle_start = slice_ == 0;
  slice_ = (slice_ + 1) % slices_;
  if (port_->bus_off()) {
    in_bus_off_ = true;
    ++counters_.jobs_in_bus_off;
    abandon();
    return CostTxState::bus_off;
  }
  note_recovery();
  if (cycle_start) {
    if (in_progress_) {
      ++counters_.cycles_deferred;
    } else {
      plan_ = &encoder_.plan(snapshot, health, link_, now_vehicle_ns);
      next_ = 0;
      in_progress_ = true;
      ++counters_.cycles_planned;
    }
  }
  if (!in_progress_) {
    return CostTxState::idle;
  }
  return drain();
}

int interface_txqueuelen(const char* ifname) noexcept {
  char path[96];
  if (std::snprintf(path, sizeof path, "/sys/class/net/%s/tx_queue_len", ifname) >=
      static_cast<int>(sizeof path)) {
    return -1;
  }
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    return -1;
  }
  char buf[32] = {};
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  if (n <= 0) {
    return -1;
  }
  int v = 0;
  for (ssize_t i = 0; i < n && buf[i] >= '0' && buf[i] <= '9'; ++i) {
    v = v * 10 + (buf[i] - '0');
  }
  return v;
}

}  // namespace terrastat::hal
