#pragma once
// The CAN cost output behind the CostPublisher seam: the cost task converts each snapshot
// for the cost-cell encoder (core/cancost) and runs the transmitter (hal/can
// CostTransmitter) once per job. In a replay the frames go to a candump log: the
// transmitter writes each line into a ring (no file I/O on the cost task) and the
// non-real-time worker appends the lines to OUT/cost.candump, which `terrastat can-decode`
// reads as the vehicle controller would. Live, the same transmitter sends on the SocketCAN
// port the caller opened (can_socket_output.hpp).
//
// Health (docs/can-protocol.md, Status frame): the snapshot's flags give INS, lidar and map;
// set_conditions() gives, per job, the clock's state, an operator inhibit (GPIO) and the
// time now on the snapshots' (GPS) clock, so a snapshot that stops being replaced ages into
// `stale` (stale_after_s) instead of going on as valid. Inhibited (GPIO or shutdown), no
// cells are sent: the cycles carry the status frame alone, state inhibited.
//
// Allocation: init() only. job() allocates nothing and never blocks.
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "core/cancost/can_output_config.hpp"
#include "core/cancost/cost_snapshot.hpp"
#include "core/cancost/output_health.hpp"
#include "core/common/byte_io.hpp"
#include "firmware/cost_publisher.hpp"
#include "hal/can/candump_log.hpp"
#include "hal/can/cost_transmitter.hpp"
#include "sched/lockfree/spsc_ring.hpp"

namespace terrastat::firmware {

// One candump line in flight from the cost task to the worker.
struct CandumpLine {
  std::uint16_t size = 0;
  std::array<char, hal::kCandumpLineMax> text{};
};
using CandumpRing = sched::SpscRing<CandumpLine, 4096>;

// The cost task's ByteSink: each write (one line) becomes a ring slot; a full ring refuses
// and is counted, never waits.
class LineRingSink final : public ByteSink {
 public:
  explicit LineRingSink(CandumpRing& ring) noexcept : ring_(ring) {}
  bool write(std::span<const std::byte> data) noexcept override;

 private:
  CandumpRing& ring_;
};

struct CanPublisherCounts {
  std::uint64_t jobs = 0;
  std::uint64_t snapshots = 0;
  std::uint64_t frames = 0;
};

class CanCostPublisher final : public CostPublisher {
 public:
  // Sizes the encoder (start-up). live: the port to send on (owned by the caller, outliving
  // this); null: the candump log ring. nullptr on success, else the reason.
  const char* init(const cancost::CanOutputConfig& config, std::uint32_t nominal_bps,
                   std::uint32_t data_bps, hal::CanTxPort* live = nullptr);

  // Before each job (cost task): the GPS <-> host mapping holds; the operator inhibit is
  // asserted; now on the snapshots' clock (GPS ns); the INS reports a status outside the
  // gate's good set (InsBad: the output is `invalid` until a good solution comes back).
  void set_conditions(bool time_synced, bool inhibit, TimeNs now_gps_ns,
                      bool ins_bad = false) noexcept {
    time_synced_ = time_synced;
    gpio_inhibit_ = inhibit;
    now_gps_ns_ = now_gps_ns;
    ins_bad_ = ins_bad;
  }
  // The state the last status frame carried was `valid` (the map-valid GPIO follows it).
  [[nodiscard]] bool output_valid() const noexcept {
    return tx_.last_plan().state == cancost::OutputState::valid;
  }
  [[nodiscard]] const hal::CostTransmitter& transmitter_state() const noexcept { return tx_; }

  void job(const pipeline::CostSnapshot* latest, std::uint32_t deadline_misses,
           std::uint32_t overruns, TimeNs now_realtime_ns) noexcept override;
  void invalidate() noexcept override { invalid_ = true; }

  // Worker side: lines the transmitter produced, for the log file.
  CandumpRing& lines() noexcept { return ring_; }
  [[nodiscard]] const hal::CostTxCounters& transmitter() const noexcept { return tx_.counters(); }
  [[nodiscard]] const CanPublisherCounts& counts() const noexcept { return counts_; }

 private:
  cancost::CanOutputConfig config_;
  CandumpRing ring_;
  LineRingSink sink_{ring_};
  std::unique_ptr<hal::CandumpLogPort> port_;
  hal::CostTransmitter tx_;
  std::uint64_t last_sequence_ = 0;
  bool invalid_ = false;
  CanPublisherCounts counts_;
  // The encoder's view of the newest snapshot: class per cell (P(O) is the snapshot's own).
  std::array<cancost::CellClass,
             static_cast<std::size_t>(pipeline::kSnapshotMaxSide) * pipeline::kSnapshotMaxSide>
      cls_{};
  cancost::CostSnapshot view_{};
  bool have_view_ = false;
  cancost::OutputHealth health_{};
  bool time_synced_ = true;
  bool gpio_inhibit_ = false;
  bool ins_bad_ = false;
  cancost::InsHealth snapshot_ins_ = cancost::InsHealth::bad;  // the newest snapshot's view
  TimeNs now_gps_ns_ = 0;
  std::uint64_t inhibited_jobs_ = 0;

 public:
  [[nodiscard]] std::uint64_t inhibited_jobs() const noexcept { return inhibited_jobs_; }
};

}  // namespace terrastat::firmware
