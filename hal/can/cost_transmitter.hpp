#pragma once
// The cost-cell transmitter: the firmware's cost-publication task calls job() once per
// slice (period_s / slices_per_period). It plans a cycle with the CostEncoder when the
// previous one has gone out, then sends at most the slice's share of the bus budget.
//
// Never blocks: the port is non-blocking. ENOBUFS (device queue full) or EAGAIN (socket
// buffer full) stops the job and the same frame is retried by the next job, so frames are
// paced over later jobs; a new snapshot waits (counted) until the previous cycle is out.
// Bus-off and interface down abandon the cycle (the encoder then re-sends every block) and
// are counted; the status frame reports them once the bus is back (LinkReport counts an
// event when it clears). The device queue the protocol assumes is
// CanOutputConfig::txqueuelen (docs/can-protocol.md: `ip link set can0 txqueuelen 256`).
//
// Allocation: init() only (the encoder's buffers). job() allocates nothing, throws
// nothing, and sends at most the plan's frame count. Thread role: one task owns it.
#include <cstdint>

#include "core/cancost/cost_encoder.hpp"
#include "hal/can/can_tx_port.hpp"

namespace terrastat::hal {

struct CostTxCounters {
  std::uint64_t jobs = 0;
  std::uint64_t cycles_planned = 0;
  std::uint64_t cycles_completed = 0;
  std::uint64_t cycles_deferred = 0;   // a cycle was due while the previous was still going out
  std::uint64_t cycles_abandoned = 0;  // bus-off, link down or a send error cut a cycle
  std::uint64_t frames_sent = 0;
  std::uint64_t tx_no_buffer = 0;    // ENOBUFS: retried by a later job
  std::uint64_t tx_would_block = 0;  // EAGAIN: retried by a later job
  std::uint64_t tx_bus_off = 0;
  std::uint64_t tx_link_down = 0;
  std::uint64_t tx_errors = 0;  // invalid frame, os error, not open
  std::uint64_t jobs_in_bus_off = 0;
  std::uint64_t slice_budget_stops = 0;  // the slice's share was used up
  std::int64_t bus_time_sent_ns = 0;     // worst-case bus time of the frames sent
};

enum class CostTxState : std::uint8_t { idle, sending, paced, bus_off, link_down, error };

class CostTransmitter {
 public:
  // Initialisation: validates cfg and sizes the encoder. nullptr on success.
  const char* init(const cancost::CanOutputConfig& cfg, CanTxPort& port);

  // One job. snapshot: the latest published snapshot (null before the first); now_vehicle_ns
  // in the snapshot's time base (staleness); now_realtime_ns stamps log ports.
  CostTxState job(const cancost::CostSnapshot* snapshot, const cancost::OutputHealth& health,
                  TimeNs now_vehicle_ns, TimeNs now_realtime_ns) noexcept;

  [[nodiscard]] const cancost::CostEncoder& encoder() const noexcept { return encoder_; }
  [[nodiscard]] const cancost::CyclePlan& last_plan() const noexcept { return *plan_; }
  [[nodiscard]] const CostTxCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const cancost::LinkReport& link() const noexcept { return link_; }
  // Frames one slice may carry at most: the device queue must hold at least this many.
  [[nodiscard]] std::uint32_t frames_per_slice() const noexcept { return frames_per_slice_; }

 private:
  CostTxState drain() noexcept;
  void abandon() noexcept;
  void note_recovery() noexcept;

  cancost::CostEncoder encoder_;
  CanTxPort* port_ = nullptr;
  const cancost::CyclePlan* plan_ = nullptr;
  cancost::CyclePlan empty_{};
  std::uint32_t next_ = 0;  // next frame of the plan to send
  bool in_progress_ = false;
  std::uint32_t slices_ = 1;
  std::uint32_t slice_ = 0;
  std::int64_t slice_budget_ns_ = 0;
  std::uint32_t frames_per_slice_ = 0;
  bool in_bus_off_ = false;
  bool in_link_down_ = false;
  cancost::LinkReport link_{};
  CostTxCounters counters_{};
};

// The interface's device queue length (/sys/class/net/IF/tx_queue_len), or -1. For the
// start-up check against CostTransmitter::frames_per_slice().
int interface_txqueuelen(const char* ifname) noexcept;

}  // namespace terrastat::hal
