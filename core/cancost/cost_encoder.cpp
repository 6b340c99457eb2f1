#include "core/cancost/cost_encoder.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/cancost/quantise.hpp"
#include "core/cancost/wire/bits.hpp"
#include "core/cancost/wire/e2e.hpp"
#include "core/cancost/wire/region_crc.hpp"

namespace terrastat::cancost {
namespace {

constexpr unsigned bit_index(std::uint16_t reason) noexcept {
  unsigned i = 0;
  while (i < 16 && (reason >> i) != 1U) {
    ++i;
  }
  return i;
}

// Nearest distance from the vehicle (vehicle-frame origin) to a cell centre of the block.
// Squares and one sqrt, not std::hypot: the order of the blocks on the bus depends on this,
// and libm's hypot is not guaranteed to round alike on every architecture, while IEEE
// +, × and sqrt are (FMA contraction is off: toolchains/cmake/TerrastatCpuLevel.cmake).
double block_distance(const RegionGeometry& g, std::uint32_t first, std::uint32_t count) {
  double best_sq = -1.0;  // none yet
  for (std::uint32_t k = first; k < first + count && k < g.cell_count(); ++k) {
    const auto i = static_cast<std::int32_t>(k % static_cast<std::uint32_t>(g.nx));
    const auto j = static_cast<std::int32_t>(k / static_cast<std::uint32_t>(g.nx));
    const double x = g.near_x_m + (i + 0.5) * g.resolution_m();
    const double y = g.right_y_m + (j + 0.5) * g.resolution_m();
    const double d2 = x * x + y * y;
    best_sq = best_sq < 0.0 || d2 < best_sq ? d2 : best_sq;
  }
  return best_sq < 0.0 ? 1e300 : std::sqrt(best_sq);
}

}  // namespace

const char* CostEncoder::init(const CanOutputConfig& cfg) {
  if (const char* why = check_config(cfg)) {
    return why;
  }
  cfg_ = cfg;
  geometry_ = region_geometry(cfg);
  scale_ = code_scale(cfg.cost_levels, cfg.lethal_p);
  per_frame_ = cells_per_frame(cfg);
  blocks_ = (geometry_.cell_count() + per_frame_ - 1) / per_frame_;
  const BusRates r = rates();
  WireFrame probe;
  probe.extended = cfg.extended_ids;
  probe.fd = cfg.fd;
  probe.len = cfg.fd ? kFdControlLen : kClassicLen;
  t_control_ns_ = worst_time_ns(probe, r);
  probe.len = cfg.fd ? kFdCellsLen : kClassicLen;
  t_cells_ns_ = worst_time_ns(probe, r);
  budget_ns_ = static_cast<std::int64_t>(cfg.budget_fraction * cfg.period_s * 1e9);
  if (cfg.slices_per_period > 1) {
    // The transmitter sends at most budget/slices per job and a frame that does not fit
    // waits for the next job, so up to one frame time per slice is lost to fragmentation.
    budget_ns_ -= static_cast<std::int64_t>(cfg.slices_per_period) * t_cells_ns_;
  }
  refresh_cycles_ =
      static_cast<std::uint32_t>(std::max(1L, std::lround(cfg.refresh_period_s / cfg.period_s)));
  frames_.assign(2U + header::kPageCount + blocks_, WireFrame{});
  codes_.assign(geometry_.cell_count(), kCodeUnknown);
  mirror_.assign(geometry_.cell_count(), kCodeUnknown);
  dirty_.assign(blocks_, 0);
  refresh_.assign(blocks_, 0);
  chosen_.assign(blocks_, 0);
  order_.resize(blocks_);
  std::vector<double> dist(blocks_);
  for (std::uint32_t b = 0; b < blocks_; ++b) {
    order_[b] = b;
    dist[b] = block_distance(geometry_, b * per_frame_, per_frame_);
  }
  std::stable_sort(order_.begin(), order_.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return dist[a] < dist[b]; });
  have_mirror_ = false;
  return nullptr;
}

void CostEncoder::reset_mirror() noexcept {
  have_mirror_ = false;
  ++counters_.mirror_resets;
}

WireFrame& CostEncoder::start_frame(MessageKind kind, std::uint8_t len) noexcept {
  WireFrame& f = frames_[frame_count_++];
  std::memset(f.data, 0, sizeof f.data);
  f.id = cfg_.base_id + static_cast<std::uint32_t>(kind) + (cfg_.fd ? kFdIdOffset : 0U);
  f.extended = cfg_.extended_ids;
  f.fd = cfg_.fd;
  f.len = len;
  return f;
}

void CostEncoder::put(WireFrame& f, const Field& field, std::uint32_t value) const noexcept {
  put_bits(f.data, cfg_.fd ? fd_bit(field.start) : field.start, field.len, value);
}

void CostEncoder::protect(WireFrame& f, MessageKind kind) noexcept {
  std::uint8_t& c = counter_[static_cast<std::size_t>(kind)];
  if (cfg_.fd) {
    p05_protect(f.data, f.len, data_id(kind), c);
    c = static_cast<std::uint8_t>(c + 1U);
  } else {
    p01_protect(f.data, f.len, data_id(kind), c);
    c = static_cast<std::uint8_t>((c + 1U) % kP01CounterModulo);
  }
}

std::uint16_t CostEncoder::hold_reasons(const OutputHealth& h, const LinkReport& link) noexcept {
  const struct {
    bool event;
    std::uint16_t bit;
  } events[] = {
      {h.deadline_misses != last_misses_, kReasonDeadlineMiss},
      {h.overruns != last_overruns_, kReasonOverrun},
      {link.bus_off_events != last_link_.bus_off_events, kReasonBusOffRecovered},
      {link.link_down_events != last_link_.link_down_events, kReasonLinkDownRecovered},
      {link.tx_refused != last_link_.tx_refused, kReasonTxDropped},
  };
  std::uint16_t bits = 0;
  for (const auto& e : events) {
    std::uint32_t& hold = hold_[bit_index(e.bit)];
    hold = e.event ? kHoldCycles : (hold > 0 ? hold - 1 : 0);
    bits = static_cast<std::uint16_t>(bits | (hold > 0 ? e.bit : 0U));
  }
  last_misses_ = h.deadline_misses;
  last_overruns_ = h.overruns;
  last_link_ = link;
  return bits;
}

void CostEncoder::fill_status(WireFrame& f, const OutputHealth& h, const LinkReport& link,
                              TimeNs now_ns) noexcept {
  std::uint16_t r = hold_reasons(h, link);
  const bool have = have_snapshot_now_;
  const bool stale_snapshot =
      have && static_cast<double>(now_ns - stamp_ns_) > cfg_.stale_after_s * 1e9;
  const auto set = [&r](bool cond, std::uint16_t bit) {
    r = static_cast<std::uint16_t>(r | (cond ? bit : 0U));
  };
  set(h.ins == InsHealth::stale, kReasonInsStale);
  set(h.ins == InsHealth::bad, kReasonInsBad);
  set(!h.lidar_ok, kReasonLidarStale);
  set(!h.time_synced, kReasonTimeUnsynced);
  set(!h.map_valid, kReasonMapInvalid);
  set(h.inhibit, kReasonInhibit);
  set(plan_.truncated, kReasonBudgetExceeded);
  set(stale_snapshot, kReasonSnapshotStale);
  set(refresh_running_, kReasonRefreshRunning);
  set(!have, kReasonNoSnapshot);
  OutputState st = OutputState::valid;
  if (h.inhibit) {
    st = OutputState::inhibited;
  } else if (!h.map_valid || h.ins == InsHealth::bad || !h.time_synced || !have) {
    st = OutputState::invalid;
  } else if (h.ins == InsHealth::stale || !h.lidar_ok || stale_snapshot) {
    st = OutputState::stale;
  }
  plan_.state = st;
  plan_.reasons = r;
  put(f, status::kOutputState, static_cast<std::uint32_t>(st));
  put(f, status::kReasons, r);
  put(f, status::kSeq, seq_);
  put(f, status::kDeadlineMisses, h.deadline_misses & 0xFFU);
  put(f, status::kOverruns, h.overruns & 0xFFU);
  put(f, status::kBusOffCount, link.bus_off_events & 0xFU);
  put(f, status::kLinkDownCount, link.link_down_events & 0xFU);
  protect(f, MessageKind::status);
}

void CostEncoder::fill_header_page(WireFrame& f, std::uint8_t page,
                                   const CostSnapshot& s) noexcept {
  put(f, header::kPage, page);
  put(f, header::kSeq, seq_);
  const auto u = [](std::int32_t v) { return static_cast<std::uint32_t>(v); };
  switch (page) {
    case 0: {
      const TimeNs ms = s.stamp_vehicle_ns / kNsPerMs;
      put(f, header::kTimestampMs, static_cast<std::uint32_t>(static_cast<std::uint64_t>(ms)));
      put(f, header::kCostLevels, scale_.levels);
      put(f, header::kRefreshFlag, refresh_started_now_ ? 1U : 0U);
      break;
    }
    case 1:
      put(f, header::kOriginX, u(placement_.origin_x_cm));
      put(f, header::kCellsX, u(geometry_.nx));
      break;
    case 2:
      put(f, header::kOriginY, u(placement_.origin_y_cm));
      put(f, header::kCellsY, u(geometry_.ny));
      break;
    case 3:
      put(f, header::kHeading, placement_.heading_raw);
      put(f, header::kResolution, geometry_.resolution_mm);
      put(f, header::kLethalP, scale_.lethal_raw);
      break;
    case 4:
      put(f, header::kVehicleX, u(placement_.vehicle_x_cm));
      break;
    default:
      put(f, header::kVehicleY, u(placement_.vehicle_y_cm));
      break;
  }
  protect(f, MessageKind::header);
}

void CostEncoder::fill_cells(WireFrame& f, std::uint32_t block) noexcept {
  put(f, cells::kBlockIndex, block);
  put(f, cells::kSeq, seq_);
  const std::uint32_t first = block * per_frame_;
  const unsigned base = cfg_.fd ? fd_bit(cells::kFirstCellBit) : cells::kFirstCellBit;
  for (std::uint32_t c = 0; c < per_frame_; ++c) {
    const std::uint32_t k = first + c;
    const std::uint8_t code = k < codes_.size() ? codes_[k] : kCodeUnknown;
    put_bits(f.data, base + c * cells::kCellBits, cells::kCellBits, code);
    if (k < codes_.size()) {
      mirror_[k] = code;
    }
  }
  refresh_[block] = 0;
  protect(f, MessageKind::cells);
}

void CostEncoder::fill_commit(WireFrame& f) noexcept {
  std::uint32_t flags = plan_.truncated ? commit::kFlagTruncated : 0U;
  flags |= refresh_done_now_ ? commit::kFlagRefreshDone : 0U;
  put(f, commit::kFlags, flags);
  put(f, commit::kSeq, seq_);
  put(f, commit::kCellFrames, plan_.cell_frames);
  put(f, commit::kRegionCrc, region_crc(mirror_.data(), mirror_.size()));
  put(f, commit::kPendingBlocks, std::min<std::uint32_t>(plan_.pending_blocks, 255U));
  protect(f, MessageKind::commit);
}

void CostEncoder::mark_dirty() noexcept {
  for (std::uint32_t b = 0; b < blocks_; ++b) {
    bool d = refresh_[b] != 0;
    const std::uint32_t end = std::min<std::uint32_t>((b + 1) * per_frame_, geometry_.cell_count());
    for (std::uint32_t k = b * per_frame_; k < end && !d; ++k) {
      d = codes_[k] != mirror_[k];
    }
    dirty_[b] = d ? 1 : 0;
  }
}

void CostEncoder::choose_blocks(std::int64_t remaining_ns) noexcept {
  std::uint32_t n = 0;
  std::uint32_t pending = 0;
  for (const std::uint32_t b : order_) {
    if (dirty_[b] == 0) {
      continue;
    }
    if (t_cells_ns_ <= remaining_ns) {
      chosen_[n++] = b;
      remaining_ns -= t_cells_ns_;
    } else {
      ++pending;
    }
  }
  plan_.cell_frames = n;
  plan_.pending_blocks = pending;
  plan_.truncated = pending > 0;
}

const CyclePlan& CostEncoder::plan(const CostSnapshot* snapshot, const OutputHealth& health,
                                   const LinkReport& link, TimeNs now_vehicle_ns) noexcept {
  plan_ = CyclePlan{};
  plan_.budget_ns = budget_ns_;
  frame_count_ = 0;
  ++counters_.cycles;
  refresh_done_now_ = false;
  refresh_started_now_ = false;
  have_snapshot_now_ = snapshot != nullptr;
  if (snapshot == nullptr) {
    ++counters_.cycles_without_snapshot;
    fill_status(start_frame(MessageKind::status, cfg_.fd ? kFdControlLen : kClassicLen), health,
                link, now_vehicle_ns);
  } else {
    plan_snapshot(*snapshot, health, link, now_vehicle_ns);
  }
  plan_.frames = std::span<const WireFrame>(frames_.data(), frame_count_);
  for (const WireFrame& f : plan_.frames) {
    plan_.bus_time_ns += worst_time_ns(f, rates());
  }
  return plan_;
}

void CostEncoder::plan_snapshot(const CostSnapshot& s, const OutputHealth& health,
                                const LinkReport& link, TimeNs now_ns) noexcept {
  ++seq_;
  ++cycle_;
  plan_.seq = seq_;
  stamp_ns_ = s.stamp_vehicle_ns;
  placement_ = place_region(geometry_, s.vehicle_x_m, s.vehicle_y_m, s.vehicle_yaw_rad);
  counters_.cells_refused += sample_region(geometry_, placement_, s, scale_, codes_.data());
  if (!have_mirror_ || (cycle_ - refresh_cycle_) >= refresh_cycles_) {
    std::fill(refresh_.begin(), refresh_.end(), 1);
    refresh_running_ = true;
    refresh_started_now_ = true;
    refresh_cycle_ = cycle_;
    have_mirror_ = true;
    ++counters_.refreshes_started;
  }
  mark_dirty();
  const std::uint8_t control_len = cfg_.fd ? kFdControlLen : kClassicLen;
  choose_blocks(budget_ns_ - (2 + header::kPageCount) * t_control_ns_);
  // Status and header go first on the wire, but they report what the cells could carry,
  // so the cells are chosen and written first, into the slots after them.
  frame_count_ = 1U + header::kPageCount;
  for (std::uint32_t n = 0; n < plan_.cell_frames; ++n) {
    fill_cells(start_frame(MessageKind::cells, cfg_.fd ? kFdCellsLen : kClassicLen), chosen_[n]);
  }
  if (refresh_running_ &&
      std::none_of(refresh_.begin(), refresh_.end(), [](std::uint8_t r) { return r != 0; })) {
    refresh_running_ = false;
    refresh_done_now_ = true;
    ++counters_.refreshes_completed;
  }
  fill_commit(start_frame(MessageKind::commit, control_len));
  const std::uint32_t end = frame_count_;
  frame_count_ = 0;
  // The status frame's alive counter must precede the header's on the wire only per id, so
  // filling it after the cells is fine: each id has its own counter.
  fill_status(start_frame(MessageKind::status, control_len), health, link, now_ns);
  for (std::uint8_t page = 0; page < header::kPageCount; ++page) {
    fill_header_page(start_frame(MessageKind::header, control_len), page, s);
  }
  frame_count_ = end;
  counters_.cell_frames += plan_.cell_frames;
  counters_.cycles_truncated += plan_.truncated ? 1U : 0U;
}

}  // namespace terrastat::cancost
