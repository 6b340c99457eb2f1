#include "hal/velodyne/scan_assembler.hpp"

#include <algorithm>
#include <cstring>

namespace terrastat::hal::velodyne {

bool ScanAssembler::init(PacketDecoder* decoder, ScanSink* sink, std::uint32_t slots,
                         std::size_t capacity) {
  if (decoder == nullptr || sink == nullptr || !decoder->ready() || slots < 2 ||
      capacity < kMaxPointsPerPacket) {
    return false;
  }
  decoder_ = decoder;
  sink_ = sink;
  slot_count_ = slots;
  capacity_ = capacity;
  // A vector rather than new[]: ASan (clang) poisons new[] cookies, which the test
  // allocation counter's replacement operator delete[] cannot clear.
  slots_ = std::vector<Slot>(slots);
  for (std::uint32_t i = 0; i < slots; ++i) {
    slots_[i].storage = std::make_unique<LidarPoint[]>(capacity);
  }
  current_ = -1;
  return true;
}

bool ScanAssembler::acquire(bool complete) noexcept {
  for (std::uint32_t i = 0; i < slot_count_; ++i) {
    std::uint8_t expected = kFree;
    if (slots_[i].state.compare_exchange_strong(expected, kFilling, std::memory_order_acquire)) {
      Slot& s = slots_[i];
      s.size = 0;
      s.scan = Scan{};
      s.scan.complete = complete;
      s.scan.sequence = sequence_++;
      current_ = i;
      return true;
    }
  }
  current_ = -1;
  return false;
}

void ScanAssembler::note_times(Slot& s, std::size_t from, std::size_t to) noexcept {
  for (std::size_t i = from; i < to; ++i) {
    const TimeNs t = s.storage[i].t_ns;
    if (s.size == 0 && i == from) {
      s.scan.t_first_ns = t;
      s.scan.t_last_ns = t;
    }
    s.scan.t_first_ns = std::min(s.scan.t_first_ns, t);
    s.scan.t_last_ns = std::max(s.scan.t_last_ns, t);
  }
}

void ScanAssembler::publish_current() noexcept {
  if (current_ < 0) {
    return;
  }
  Slot& s = slots_[static_cast<std::size_t>(current_)];
  s.scan.points = {s.storage.get(), s.size};
  s.state.store(kPublished, std::memory_order_release);
  if (sink_->try_publish(static_cast<std::uint32_t>(current_))) {
    ++counters_.scans_published;
  } else {
    ++counters_.scans_rejected;
    s.state.store(kFree, std::memory_order_release);
  }
  current_ = -1;
}

void ScanAssembler::push(std::span<const std::uint8_t> packet, TimeNs packet_time_ns) noexcept {
  if (current_ < 0 && !acquire(false)) {  // starts mid-revolution: partial
    ++counters_.no_free_slot;
    (void)decoder_->decode(packet, packet_time_ns, scratch_);  // keeps boundary tracking
    return;
  }
  Slot* s = &slots_[static_cast<std::size_t>(current_)];
  const std::uint64_t full_before = decoder_->counters().output_full;
  const std::span<LidarPoint> tail(s->storage.get() + s->size, capacity_ - s->size);
  const DecodeResult r = decoder_->decode(packet, packet_time_ns, tail);
  const std::uint64_t lost = decoder_->counters().output_full - full_before;
  s->scan.points_lost += lost;
  counters_.points_lost += lost;
  if (!r.has_boundary) {
    note_times(*s, s->size, s->size + r.count);
    s->size += r.count;
    return;
  }
  note_times(*s, s->size, s->size + r.boundary);
  s->size += r.boundary;
  const LidarPoint* moved = tail.data() + r.boundary;
  const std::size_t n_moved = r.count - r.boundary;
  publish_current();
  if (!acquire(true)) {
    ++counters_.no_free_slot;
    return;
  }
  s = &slots_[static_cast<std::size_t>(current_)];
  std::memmove(s->storage.get(), moved, n_moved * sizeof(LidarPoint));  // may be the same slot
  counters_.points_copied += n_moved;
  note_times(*s, 0, n_moved);
  s->size = n_moved;
}

void ScanAssembler::flush() noexcept {
  if (current_ >= 0 && slots_[static_cast<std::size_t>(current_)].size > 0) {
    publish_current();
  }
}

void ScanAssembler::release(std::uint32_t slot) noexcept {
  if (slot < slot_count_) {
    slots_[slot].state.store(kFree, std::memory_order_release);
  }
}

}  // namespace terrastat::hal::velodyne
