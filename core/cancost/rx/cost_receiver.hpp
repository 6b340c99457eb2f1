#pragma once
// The vehicle controller's side of the cost-cell protocol (docs/can-protocol.md §Receiver).
//
// Freestanding C++20: <cstdint>/<cstddef> and core/cancost/wire only; no heap, no
// exceptions, no RTTI, no OS, no library of ours, so it builds for a microcontroller
// (-ffreestanding -fno-exceptions -fno-rtti). Every buffer is a member array sized by the
// DBC's region capacity (kMaxRegionCells = 4096 cells: ~26 KB in all).
//
// Feed every received frame to on_frame() with the controller's clock in the vehicle time
// base (milliseconds, wrapping at 2^32 like the header's timestamp). The receiver checks
// each frame's E2E CRC and alive counter (repeats, gaps and frames older than the last
// accepted one are detected per identifier), assembles header, cells and commit of one
// snapshot sequence, and publishes the rebuilt region only when the commit confirms it:
// every header page, exactly the announced number of cell frames, a region CRC equal to the
// transmitter's, and a timestamp newer than the last and within max_age_ms. Readers see
// only published (complete) snapshots; each cell carries the time it was last confirmed.
// Not thread-safe: call from one context (e.g. the CAN receive task), or copy out.
#include <cstddef>
#include <cstdint>

#include "core/cancost/wire/cell_code.hpp"
#include "core/cancost/wire/layout.hpp"

namespace terrastat::cancost::rx {

struct ReceiverConfig {
  std::uint32_t base_id = kDefaultBaseId;
  bool extended_ids = false;
  bool fd = false;
  std::uint32_t max_age_ms = 500;  // older snapshots and status frames are stale
};

enum class FrameResult : std::uint8_t {
  accepted,
  not_ours,        // identifier outside the protocol's
  bad_length,      // wrong kind (classic/FD, 11/29-bit) or payload length
  crc_error,       // E2E CRC mismatch (or a counter value Profile 01 never sends)
  repeated,        // alive counter unchanged: a duplicate or a stuck sender
  out_of_order,    // alive counter behind the last accepted one
  wrong_snapshot,  // cells or commit of a sequence other than the one being assembled
  bad_value,       // a field outside its range (cell code, region size, page)
  committed,       // a commit that published a complete snapshot
  incomplete,      // a commit that did not confirm the assembled snapshot
  stale,           // a commit whose snapshot is too old or not newer than the last
};

struct RegionHeader {
  std::uint8_t seq = 0;
  std::uint32_t timestamp_ms = 0;
  CodeScale scale{};
  bool refresh_started = false;
  std::int32_t origin_x_cm = 0;
  std::int32_t origin_y_cm = 0;
  std::uint8_t nx = 0;
  std::uint8_t ny = 0;
  std::uint16_t heading_raw = 0;
  std::uint16_t resolution_mm = 0;
  std::int32_t vehicle_x_cm = 0;
  std::int32_t vehicle_y_cm = 0;
  std::uint8_t pending_blocks = 0;  // from the commit: blocks that lag the map
  bool truncated = false;
  [[nodiscard]] std::uint32_t cells() const noexcept {
    return static_cast<std::uint32_t>(nx) * static_cast<std::uint32_t>(ny);
  }
};

struct StatusInfo {
  bool received = false;
  OutputState state = OutputState::invalid;
  std::uint16_t reasons = 0;
  std::uint8_t seq = 0;
  std::uint8_t deadline_misses = 0;
  std::uint8_t overruns = 0;
  std::uint8_t bus_off_count = 0;
  std::uint8_t link_down_count = 0;
  std::uint32_t received_ms = 0;
};

struct RxCounters {
  std::uint32_t frames = 0;
  std::uint32_t accepted = 0;
  std::uint32_t not_ours = 0;
  std::uint32_t bad_length = 0;
  std::uint32_t crc_errors = 0;
  std::uint32_t repeated = 0;
  std::uint32_t out_of_order = 0;
  std::uint32_t lost_frames = 0;  // counter gaps, summed
  std::uint32_t resyncs = 0;      // counters taken over after kResyncAfter frames behind
  std::uint32_t wrong_snapshot = 0;
  std::uint32_t bad_values = 0;
  std::uint32_t snapshots_complete = 0;
  std::uint32_t snapshots_incomplete = 0;  // commit refused, or a new header before a commit
  std::uint32_t snapshots_stale = 0;
  std::uint32_t crc_mismatches = 0;  // commit's region CRC differs (a delta was lost)
};

class CostReceiver {
 public:
  static constexpr std::uint32_t kCapacity = kMaxRegionCells;
  static constexpr std::uint32_t kNeverConfirmed = 0xFFFFFFFFU;

  void init(const ReceiverConfig& cfg) noexcept;

  FrameResult on_frame(std::uint32_t id, bool extended, bool fd, const std::uint8_t* data,
                       std::uint8_t len, std::uint32_t now_ms) noexcept;

  // Published snapshot (only ever a complete one).
  [[nodiscard]] bool has_snapshot() const noexcept { return have_pub_; }
  [[nodiscard]] const RegionHeader& header() const noexcept { return pub_header_; }
  // Code of cell (i, j): i forward 0..nx-1, j from the right edge 0..ny-1; unknown outside.
  [[nodiscard]] std::uint8_t code(std::uint32_t i, std::uint32_t j) const noexcept;
  // Cost of the cell (cell_code.hpp): bin centre, 1 lethal, negative unknown.
  [[nodiscard]] double cost(std::uint32_t i, std::uint32_t j) const noexcept;
  // Milliseconds since the cell's value was last confirmed by a committed snapshot;
  // kNeverConfirmed when it never was (or the cell is outside the region).
  [[nodiscard]] std::uint32_t age_ms(std::uint32_t i, std::uint32_t j,
                                     std::uint32_t now_ms) const noexcept;
  // The snapshot is younger than max_age_ms and the last status frame, itself younger than
  // max_age_ms, says valid: the only condition under which the cells should steer.
  [[nodiscard]] bool usable(std::uint32_t now_ms) const noexcept;
  [[nodiscard]] const StatusInfo& status() const noexcept { return status_; }
  [[nodiscard]] const RxCounters& counters() const noexcept { return counters_; }

 private:
  struct CounterTrack {
    bool have = false;
    std::uint8_t last = 0;
    std::uint8_t behind = 0;  // consecutive frames refused as behind
  };
  // After this many consecutive frames "behind", the sender is taken to have restarted
  // (its counter began again): the next one resynchronises, and its snapshot is partial.
  static constexpr std::uint8_t kResyncAfter = 3;
  FrameResult check_counter(std::uint8_t kind, std::uint8_t counter) noexcept;
  std::uint32_t field(const std::uint8_t* data, const Field& f) const noexcept;
  FrameResult on_status(const std::uint8_t* data, std::uint32_t now_ms) noexcept;
  FrameResult on_header(const std::uint8_t* data) noexcept;
  FrameResult on_cells(const std::uint8_t* data) noexcept;
  FrameResult on_commit(const std::uint8_t* data, std::uint32_t now_ms) noexcept;
  void begin_assembly(std::uint8_t seq) noexcept;
  void publish() noexcept;
  FrameResult count(FrameResult r) noexcept;

  ReceiverConfig cfg_{};
  std::uint32_t per_frame_ = cells::kPerClassicFrame;
  CounterTrack counters_by_kind_[kKindCount]{};

  // Assembly of the snapshot in flight.
  bool asm_active_ = false;
  bool asm_damaged_ = false;
  std::uint8_t asm_pages_ = 0;  // bit p: page p received
  std::uint32_t asm_cell_frames_ = 0;
  RegionHeader asm_header_{};
  std::uint8_t work_nx_ = 0;  // geometry work_ currently holds
  std::uint8_t work_ny_ = 0;
  std::uint8_t work_[kCapacity] = {};
  std::uint8_t written_[kCapacity / 8] = {};

  // Published.
  bool have_pub_ = false;
  RegionHeader pub_header_{};
  std::uint8_t pub_codes_[kCapacity] = {};
  std::uint32_t pub_confirmed_ms_[kCapacity] = {};

  StatusInfo status_{};
  RxCounters counters_{};
};

}  // namespace terrastat::cancost::rx
