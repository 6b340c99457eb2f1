#include "core/cancost/rx/cost_receiver.hpp"

#include "core/cancost/wire/bits.hpp"
#include "core/cancost/wire/e2e.hpp"
#include "core/cancost/wire/region_crc.hpp"

namespace terrastat::cancost::rx {
namespace {

constexpr std::uint8_t kAllPages = (1U << header::kPageCount) - 1U;

void fill(std::uint8_t* p, std::size_t n, std::uint8_t v) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    p[i] = v;
  }
}

// Signed difference of two wrapping millisecond stamps.
constexpr std::int32_t ms_diff(std::uint32_t a, std::uint32_t b) noexcept {
  return static_cast<std::int32_t>(a - b);
}

}  // namespace

void CostReceiver::init(const ReceiverConfig& cfg) noexcept {
  cfg_ = cfg;
  per_frame_ = cfg.fd ? cells::kPerFdFrame : cells::kPerClassicFrame;
  for (CounterTrack& t : counters_by_kind_) {
    t = CounterTrack{};
  }
  asm_active_ = false;
  have_pub_ = false;
  work_nx_ = 0;
  work_ny_ = 0;
  fill(work_, kCapacity, kCodeUnknown);
  fill(pub_codes_, kCapacity, kCodeUnknown);
  for (std::uint32_t& c : pub_confirmed_ms_) {
    c = kNeverConfirmed;
  }
  status_ = StatusInfo{};
  counters_ = RxCounters{};
}

FrameResult CostReceiver::count(FrameResult r) noexcept {
  switch (r) {
    case FrameResult::accepted:
    case FrameResult::committed:
      ++counters_.accepted;
      break;
    case FrameResult::not_ours:
      ++counters_.not_ours;
      break;
    case FrameResult::bad_length:
      ++counters_.bad_length;
      break;
    case FrameResult::crc_error:
      ++counters_.crc_errors;
      break;
    case FrameResult::repeated:
      ++counters_.repeated;
      break;
    case FrameResult::out_of_order:
      ++counters_.out_of_order;
      break;
    case FrameResult::wrong_snapshot:
      ++counters_.wrong_snapshot;
      break;
    case FrameResult::bad_value:
      ++counters_.bad_values;
      break;
    case FrameResult::incomplete:
    case FrameResult::stale:
      break;  // counted where the cause is known
  }
  return r;
}

std::uint32_t CostReceiver::field(const std::uint8_t* data, const Field& f) const noexcept {
  return get_bits(data, cfg_.fd ? fd_bit(f.start) : f.start, f.len);
}

// Profile 01 counters run 0..14, the FD counter 0..255. A step of one is the next frame; no
// step is a repeat; a step of up to half the range is a gap (frames lost, the frame itself
// is taken and the counter resynchronises); more is a frame older than the last accepted.
FrameResult CostReceiver::check_counter(std::uint8_t kind, std::uint8_t counter) noexcept {
  CounterTrack& t = counters_by_kind_[kind];
  const std::uint32_t modulo = cfg_.fd ? 256U : kP01CounterModulo;
  if (!t.have) {
    t.have = true;
    t.last = counter;
    return FrameResult::accepted;
  }
  const std::uint32_t step = (counter + modulo - t.last) % modulo;
  if (step == 0) {
    return FrameResult::repeated;
  }
  if (step > modulo / 2 && t.behind < kResyncAfter) {
    ++t.behind;
    return FrameResult::out_of_order;
  }
  if (step > modulo / 2) {
    ++counters_.resyncs;
    asm_damaged_ = asm_damaged_ || kind != static_cast<std::uint8_t>(MessageKind::status);
    t.behind = 0;
    t.last = counter;
    return FrameResult::accepted;
  }
  t.behind = 0;
  if (step > 1) {
    counters_.lost_frames += step - 1;
    if (kind != static_cast<std::uint8_t>(MessageKind::status)) {
      asm_damaged_ = true;
    }
  }
  t.last = counter;
  return FrameResult::accepted;
}

FrameResult CostReceiver::on_frame(std::uint32_t id, bool extended, bool fd,
                                   const std::uint8_t* data, std::uint8_t len,
                                   std::uint32_t now_ms) noexcept {
  ++counters_.frames;
  const std::uint32_t first = cfg_.base_id + (cfg_.fd ? kFdIdOffset : 0U);
  if (extended != cfg_.extended_ids || id < first || id >= first + kKindCount) {
    return count(FrameResult::not_ours);
  }
  const auto kind = static_cast<std::uint8_t>(id - first);
  const bool is_cells = kind == static_cast<std::uint8_t>(MessageKind::cells);
  const std::uint8_t want = !cfg_.fd ? kClassicLen : (is_cells ? kFdCellsLen : kFdControlLen);
  if (fd != cfg_.fd || len != want || data == nullptr) {
    return count(FrameResult::bad_length);
  }
  const bool crc_ok = cfg_.fd ? p05_check(data, len, data_id(static_cast<MessageKind>(kind)))
                              : p01_check(data, len, data_id(static_cast<MessageKind>(kind)));
  if (!crc_ok) {
    return count(FrameResult::crc_error);
  }
  const std::uint8_t counter = cfg_.fd ? data[2] : p01_counter(data);
  if (const FrameResult r = check_counter(kind, counter); r != FrameResult::accepted) {
    return count(r);
  }
  switch (static_cast<MessageKind>(kind)) {
    case MessageKind::status:
      return count(on_status(data, now_ms));
    case MessageKind::header:
      return count(on_header(data));
    case MessageKind::cells:
      return count(on_cells(data));
    default:
      return count(on_commit(data, now_ms));
  }
}

FrameResult CostReceiver::on_status(const std::uint8_t* data, std::uint32_t now_ms) noexcept {
  const std::uint32_t st = field(data, status::kOutputState);
  if (st > static_cast<std::uint32_t>(OutputState::inhibited)) {
    return FrameResult::bad_value;
  }
  status_.received = true;
  status_.state = static_cast<OutputState>(st);
  status_.reasons = static_cast<std::uint16_t>(field(data, status::kReasons));
  status_.seq = static_cast<std::uint8_t>(field(data, status::kSeq));
  status_.deadline_misses = static_cast<std::uint8_t>(field(data, status::kDeadlineMisses));
  status_.overruns = static_cast<std::uint8_t>(field(data, status::kOverruns));
  status_.bus_off_count = static_cast<std::uint8_t>(field(data, status::kBusOffCount));
  status_.link_down_count = static_cast<std::uint8_t>(field(data, status::kLinkDownCount));
  status_.received_ms = now_ms;
  return FrameResult::accepted;
}

void CostReceiver::begin_assembly(std::uint8_t seq) noexcept {
  if (asm_active_) {
    ++counters_.snapshots_incomplete;  // the previous one never saw its commit
  }
  asm_active_ = true;
  asm_damaged_ = false;
  asm_pages_ = 0;
  asm_cell_frames_ = 0;
  asm_header_ = RegionHeader{};
  asm_header_.seq = seq;
  fill(written_, sizeof written_, 0);
}

FrameResult CostReceiver::on_header(const std::uint8_t* data) noexcept {
  const auto page = static_cast<std::uint8_t>(field(data, header::kPage));
  const auto seq = static_cast<std::uint8_t>(field(data, header::kSeq));
  if (page >= header::kPageCount) {
    return FrameResult::bad_value;
  }
  if (!asm_active_ || seq != asm_header_.seq) {
    begin_assembly(seq);
  }
  RegionHeader& h = asm_header_;
  switch (page) {
    case 0:
      h.timestamp_ms = field(data, header::kTimestampMs);
      h.scale.levels = static_cast<std::uint8_t>(field(data, header::kCostLevels));
      h.refresh_started = field(data, header::kRefreshFlag) != 0;
      if (h.scale.levels < 2 || h.scale.levels > kMaxCostLevels) {
        asm_damaged_ = true;
        return FrameResult::bad_value;
      }
      break;
    case 1:
      h.origin_x_cm = sign_extend(field(data, header::kOriginX), header::kOriginX.len);
      h.nx = static_cast<std::uint8_t>(field(data, header::kCellsX));
      break;
    case 2:
      h.origin_y_cm = sign_extend(field(data, header::kOriginY), header::kOriginY.len);
      h.ny = static_cast<std::uint8_t>(field(data, header::kCellsY));
      break;
    case 3:
      h.heading_raw = static_cast<std::uint16_t>(field(data, header::kHeading));
      h.resolution_mm = static_cast<std::uint16_t>(field(data, header::kResolution));
      h.scale.lethal_raw = static_cast<std::uint8_t>(field(data, header::kLethalP));
      break;
    case 4:
      h.vehicle_x_cm = sign_extend(field(data, header::kVehicleX), header::kVehicleX.len);
      break;
    default:
      h.vehicle_y_cm = sign_extend(field(data, header::kVehicleY), header::kVehicleY.len);
      break;
  }
  asm_pages_ = static_cast<std::uint8_t>(asm_pages_ | (1U << page));
  constexpr std::uint8_t kSize = (1U << 1U) | (1U << 2U);
  if ((asm_pages_ & kSize) == kSize && (page == 1 || page == 2)) {
    if (h.nx == 0 || h.ny == 0 || h.cells() > kCapacity) {
      asm_damaged_ = true;
      return FrameResult::bad_value;
    }
    if (h.nx != work_nx_ || h.ny != work_ny_) {
      // A region of another shape: nothing held applies to it.
      fill(work_, kCapacity, kCodeUnknown);
      work_nx_ = h.nx;
      work_ny_ = h.ny;
    }
  }
  return FrameResult::accepted;
}

FrameResult CostReceiver::on_cells(const std::uint8_t* data) noexcept {
  const auto seq = static_cast<std::uint8_t>(field(data, cells::kSeq));
  constexpr std::uint8_t kSize = (1U << 1U) | (1U << 2U);
  if (!asm_active_ || seq != asm_header_.seq || (asm_pages_ & kSize) != kSize) {
    return FrameResult::wrong_snapshot;
  }
  const std::uint32_t block = field(data, cells::kBlockIndex);
  const std::uint32_t n = asm_header_.cells();
  const std::uint32_t first = block * per_frame_;
  if (first >= n) {
    asm_damaged_ = true;
    return FrameResult::bad_value;
  }
  const unsigned base = cfg_.fd ? fd_bit(cells::kFirstCellBit) : cells::kFirstCellBit;
  for (std::uint32_t c = 0; c < per_frame_ && first + c < n; ++c) {
    const auto code =
        static_cast<std::uint8_t>(get_bits(data, base + c * cells::kCellBits, cells::kCellBits));
    const std::uint32_t k = first + c;
    work_[k] = code;
    written_[k / 8] = static_cast<std::uint8_t>(written_[k / 8] | (1U << (k % 8)));
  }
  ++asm_cell_frames_;
  return FrameResult::accepted;
}

void CostReceiver::publish() noexcept {
  const std::uint32_t n = asm_header_.cells();
  const bool geometry_same =
      have_pub_ && pub_header_.nx == asm_header_.nx && pub_header_.ny == asm_header_.ny;
  for (std::uint32_t k = 0; k < n; ++k) {
    const bool written = ((static_cast<unsigned>(written_[k / 8]) >> (k % 8)) & 1U) != 0;
    pub_codes_[k] = work_[k];
    if (written || asm_header_.pending_blocks == 0) {
      pub_confirmed_ms_[k] = asm_header_.timestamp_ms;
    } else if (!geometry_same) {
      pub_confirmed_ms_[k] = kNeverConfirmed;
    }
  }
  pub_header_ = asm_header_;
  have_pub_ = true;
}

FrameResult CostReceiver::on_commit(const std::uint8_t* data, std::uint32_t now_ms) noexcept {
  const auto seq = static_cast<std::uint8_t>(field(data, commit::kSeq));
  if (!asm_active_ || seq != asm_header_.seq) {
    return FrameResult::wrong_snapshot;
  }
  asm_active_ = false;
  const std::uint32_t flags = field(data, commit::kFlags);
  asm_header_.truncated = (flags & commit::kFlagTruncated) != 0;
  asm_header_.pending_blocks = static_cast<std::uint8_t>(field(data, commit::kPendingBlocks));
  const bool frames_ok = field(data, commit::kCellFrames) == asm_cell_frames_;
  if (asm_damaged_ || asm_pages_ != kAllPages || !frames_ok) {
    ++counters_.snapshots_incomplete;
    return FrameResult::incomplete;
  }
  bool codes_ok = true;
  for (std::uint32_t k = 0; k < asm_header_.cells(); ++k) {
    const std::uint8_t c = work_[k];
    codes_ok = codes_ok && (c == kCodeLethal || c == kCodeUnknown || c < asm_header_.scale.levels);
  }
  if (!codes_ok || region_crc(work_, asm_header_.cells()) != field(data, commit::kRegionCrc)) {
    ++counters_.crc_mismatches;
    ++counters_.snapshots_incomplete;
    return FrameResult::incomplete;
  }
  const bool too_old =
      ms_diff(now_ms, asm_header_.timestamp_ms) > static_cast<std::int32_t>(cfg_.max_age_ms);
  const bool not_newer =
      have_pub_ && ms_diff(asm_header_.timestamp_ms, pub_header_.timestamp_ms) < 0;
  if (too_old || not_newer) {
    ++counters_.snapshots_stale;
    return FrameResult::stale;
  }
  publish();
  ++counters_.snapshots_complete;
  return FrameResult::committed;
}

std::uint8_t CostReceiver::code(std::uint32_t i, std::uint32_t j) const noexcept {
  if (!have_pub_ || i >= pub_header_.nx || j >= pub_header_.ny) {
    return kCodeUnknown;
  }
  return pub_codes_[j * pub_header_.nx + i];
}

double CostReceiver::cost(std::uint32_t i, std::uint32_t j) const noexcept {
  return code_to_cost(code(i, j), pub_header_.scale);
}

std::uint32_t CostReceiver::age_ms(std::uint32_t i, std::uint32_t j,
                                   std::uint32_t now_ms) const noexcept {
  if (!have_pub_ || i >= pub_header_.nx || j >= pub_header_.ny) {
    return kNeverConfirmed;
  }
  const std::uint32_t c = pub_confirmed_ms_[j * pub_header_.nx + i];
  return c == kNeverConfirmed ? kNeverConfirmed : now_ms - c;
}

bool CostReceiver::usable(std::uint32_t now_ms) const noexcept {
  const auto max_age = static_cast<std::int32_t>(cfg_.max_age_ms);
  return have_pub_ && status_.received && status_.state == OutputState::valid &&
         ms_diff(now_ms, pub_header_.timestamp_ms) <= max_age &&
         ms_diff(now_ms, status_.received_ms) <= max_age;
}

}  // namespace terrastat::cancost::rx
