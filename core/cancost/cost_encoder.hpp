#pragma once
// Plans one cycle of cost-cell frames within the bus-load budget (docs/can-protocol.md).
//
// Each cycle: status, the six header pages, the cell blocks that changed since what the
// receiver holds (or are due for the periodic full refresh), nearest the vehicle first,
// then the commit. Frames are counted at their worst-case bits on the wire
// (core/cancost/bus_time.hpp) and the cycle never exceeds budget_fraction * period_s of
// bus time; blocks that do not fit stay pending for the next cycles, and the status and
// commit frames say so.
//
// Ownership and allocation: init() sizes every buffer from the configuration (the only
// allocation); plan() allocates nothing, never throws, and its loops are bounded by the
// region's block count. Thread role: one task (the firmware's cost-publication task) owns
// an encoder; nothing in it is shared.
#include <cstdint>
#include <span>
#include <vector>

#include "core/cancost/bus_time.hpp"
#include "core/cancost/can_output_config.hpp"
#include "core/cancost/cost_snapshot.hpp"
#include "core/cancost/output_health.hpp"
#include "core/cancost/region.hpp"
#include "core/cancost/wire/layout.hpp"
#include "core/cancost/wire_frame.hpp"

namespace terrastat::cancost {

struct CyclePlan {
  std::span<const WireFrame> frames;  // in send order; valid until the next plan()
  std::int64_t bus_time_ns = 0;       // worst-case bus time of all frames
  std::int64_t budget_ns = 0;         // what the cycle was allowed
  std::uint8_t seq = 0;
  std::uint32_t cell_frames = 0;
  std::uint32_t pending_blocks = 0;  // changed blocks that did not fit
  bool truncated = false;
  OutputState state = OutputState::invalid;
  std::uint16_t reasons = 0;
};

// Per-cause counters, cumulative.
struct EncoderCounters {
  std::uint64_t cycles = 0;
  std::uint64_t cycles_without_snapshot = 0;
  std::uint64_t cycles_truncated = 0;
  std::uint64_t cell_frames = 0;
  std::uint64_t cells_refused = 0;  // non-finite or out-of-range P(O) sent as unknown
  std::uint64_t refreshes_started = 0;
  std::uint64_t refreshes_completed = 0;
  std::uint64_t mirror_resets = 0;  // frames were lost by the transmitter: full resend
};

class CostEncoder {
 public:
  // Initialisation: validates cfg (check_config) and sizes the buffers; nullptr on success.
  const char* init(const CanOutputConfig& cfg);

  // Periodic: plans one cycle. snapshot null: no snapshot exists yet (status only). now is
  // in the snapshot's (vehicle) time base, for the staleness of the snapshot.
  const CyclePlan& plan(const CostSnapshot* snapshot, const OutputHealth& health,
                        const LinkReport& link, TimeNs now_vehicle_ns) noexcept;

  // The transmitter abandoned frames of a plan (bus-off, interface down): what the receiver
  // holds is unknown, so every block is sent again, nearest first.
  void reset_mirror() noexcept;

  [[nodiscard]] const RegionGeometry& geometry() const noexcept { return geometry_; }
  [[nodiscard]] const CodeScale& scale() const noexcept { return scale_; }
  [[nodiscard]] const CanOutputConfig& config() const noexcept { return cfg_; }
  [[nodiscard]] BusRates rates() const noexcept { return {cfg_.bit_rate, cfg_.data_bit_rate}; }
  [[nodiscard]] std::uint32_t block_count() const noexcept { return blocks_; }
  // The codes the receiver holds after the last plan's frames (the mirror).
  [[nodiscard]] std::span<const std::uint8_t> mirror() const noexcept { return mirror_; }
  [[nodiscard]] const RegionPlacement& placement() const noexcept { return placement_; }
  [[nodiscard]] const EncoderCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] std::uint32_t frame_capacity() const noexcept {
    return static_cast<std::uint32_t>(frames_.size());
  }

 private:
  WireFrame& start_frame(MessageKind kind, std::uint8_t len) noexcept;
  void put(WireFrame& f, const Field& field, std::uint32_t value) const noexcept;
  void protect(WireFrame& f, MessageKind kind) noexcept;
  void fill_status(WireFrame& f, const OutputHealth& h, const LinkReport& link,
                   TimeNs now_ns) noexcept;
  void fill_header_page(WireFrame& f, std::uint8_t page, const CostSnapshot& s) noexcept;
  void fill_cells(WireFrame& f, std::uint32_t block) noexcept;
  void fill_commit(WireFrame& f) noexcept;
  void plan_snapshot(const CostSnapshot& s, const OutputHealth& health, const LinkReport& link,
                     TimeNs now_ns) noexcept;
  void mark_dirty() noexcept;
  void choose_blocks(std::int64_t remaining_ns) noexcept;
  std::uint16_t hold_reasons(const OutputHealth& h, const LinkReport& link) noexcept;

  CanOutputConfig cfg_{};
  RegionGeometry geometry_{};
  CodeScale scale_{};
  RegionPlacement placement_{};
  std::uint32_t per_frame_ = 8;
  std::uint32_t blocks_ = 0;
  std::int64_t budget_ns_ = 0;
  std::int64_t t_control_ns_ = 0;
  std::int64_t t_cells_ns_ = 0;
  std::uint32_t refresh_cycles_ = 10;

  std::vector<WireFrame> frames_;      // capacity: 2 + pages + blocks
  std::vector<std::uint8_t> codes_;    // this cycle's sampled region
  std::vector<std::uint8_t> mirror_;   // what the receiver holds
  std::vector<std::uint8_t> dirty_;    // per block: differs or refresh pending
  std::vector<std::uint8_t> refresh_;  // per block: refresh pending
  std::vector<std::uint32_t> order_;   // blocks nearest the vehicle first
  std::vector<std::uint32_t> chosen_;  // this cycle's blocks, in send order

  CyclePlan plan_{};
  EncoderCounters counters_{};
  std::uint32_t frame_count_ = 0;
  std::uint8_t counter_[kKindCount] = {};
  std::uint8_t seq_ = 0;
  std::uint64_t cycle_ = 0;
  bool refresh_running_ = false;
  bool refresh_done_now_ = false;
  bool refresh_started_now_ = false;
  bool have_snapshot_now_ = false;
  std::uint64_t refresh_cycle_ = 0;
  bool have_mirror_ = false;
  TimeNs stamp_ns_ = 0;
  // Event reasons are held for this many cycles so a receiver that loses a status frame
  // still sees them.
  static constexpr std::uint32_t kHoldCycles = 10;
  LinkReport last_link_{};
  std::uint32_t last_misses_ = 0;
  std::uint32_t last_overruns_ = 0;
  std::uint32_t hold_[16] = {};
};

}  // namespace terrastat::cancost
