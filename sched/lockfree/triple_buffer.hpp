#pragma once
// Triple buffer: one writer hands complete snapshots (a terrain map) to one reader. The
// writer never waits and never fails; the reader always gets the latest snapshot that was
// completely written, possibly the same one again. Intermediate snapshots the reader did
// not look at are overwritten (that is the point: the reader wants the newest map, not a
// queue of old ones); the writer counts publications so the reader can tell how many it
// skipped.
//
// Three slots are owned one each by the writer (back), the reader (front) and neither
// (middle). Ownership moves only by atomically exchanging a slot index with `middle_`, so
// a slot is never touched by two threads at once: there is no retry loop and nothing torn,
// on any architecture (unlike a seqlock, which needs fences that x86 provides for free and
// aarch64 does not, and which makes the reader retry while the writer is busy).
#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

#include "sched/lockfree/cache_line.hpp"

namespace terrastat::sched {

template <typename T>
class TripleBuffer {
  static_assert(std::is_default_constructible_v<T>, "slots are built once at init and reused");

 public:
  TripleBuffer() = default;

  // The slot the writer may fill. Valid until the next publish().
  T& back() noexcept { return slots_[writer_.back].value; }

  // Makes back() the newest snapshot and takes the previous middle as the new back.
  // acq_rel: release so the reader that acquires this index sees every write to the
  // slot; acquire so that the slot we get back (which the reader may have just released)
  // has all of the reader's reads of it ordered before our coming writes.
  void publish() noexcept {
    const std::uint32_t old =
        middle_.value.exchange(writer_.back | kFreshBit, std::memory_order_acq_rel);
    writer_.back = old & kIndexMask;
    writer_.published.store(writer_.published.load(std::memory_order_relaxed) + 1,
                            std::memory_order_relaxed);
  }

  // Copies `value` into the back slot and publishes it.
  void write(const T& value) noexcept {
    back() = value;
    publish();
  }

  // Takes the newest snapshot if one arrived since the last call. Returns true when the
  // front slot changed. Same acq_rel reasoning as publish(), seen from the other side.
  bool update() noexcept {
    if ((middle_.value.load(std::memory_order_relaxed) & kFreshBit) == 0) {
      return false;  // a relaxed peek is enough: a stale "not fresh" only delays by a call
    }
    const std::uint32_t old = middle_.value.exchange(reader_.front, std::memory_order_acq_rel);
    reader_.front = old & kIndexMask;
    return true;
  }

  // The reader's current snapshot; valid until the next update().
  [[nodiscard]] const T& front() const noexcept { return slots_[reader_.front].value; }

  // Snapshots published so far (any thread; relaxed, it orders nothing).
  [[nodiscard]] std::uint64_t published() const noexcept {
    return writer_.published.load(std::memory_order_relaxed);
  }

 private:
  static constexpr std::uint32_t kIndexMask = 0x3;
  static constexpr std::uint32_t kFreshBit = 0x4;  // set by publish, cleared by update

  struct alignas(kCacheLine) Slot {
    T value{};
  };
  struct alignas(kCacheLine) WriterSide {
    std::uint32_t back = 0;
    std::atomic<std::uint64_t> published{0};
  };
  struct alignas(kCacheLine) ReaderSide {
    std::uint32_t front = 1;
  };
  // A 32-bit word rather than a byte: every target's native atomic width, and GCC's TSan at
  // -O1 reports false races around byte-wide exchanges that it does not for words.
  struct alignas(kCacheLine) Middle {
    std::atomic<std::uint32_t> value{2};  // initially slot 2, not fresh
  };
  static_assert(std::atomic<std::uint32_t>::is_always_lock_free);
  static_assert(sizeof(WriterSide) == kCacheLine && sizeof(ReaderSide) == kCacheLine);
  static_assert(sizeof(Middle) == kCacheLine);
  // Slots start on line boundaries and fill whole lines, so writing the back slot never
  // shares a line with the front slot the reader is copying.
  static_assert(sizeof(Slot) % kCacheLine == 0 && alignof(Slot) == kCacheLine);

  WriterSide writer_;
  ReaderSide reader_;
  Middle middle_;
  std::array<Slot, 3> slots_{};
};

}  // namespace terrastat::sched
