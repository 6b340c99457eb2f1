#pragma once
// Single-producer single-consumer ring of trivially copyable values with a fixed
// power-of-two capacity. Wait-free on both sides: push() on a full ring and pop() on an
// empty one return false at once, and the producer counts its refusals so that a full
// ring is never a silent loss.
//
// Indices are free-running 64-bit counters (they do not wrap in the life of the vehicle:
// 2^64 pushes at 1 GHz is 584 years); the slot is index & (N - 1). Each side keeps a
// private cached copy of the other side's index, so in the common case a push or pop reads
// no cache line the other side writes.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "sched/lockfree/cache_line.hpp"

namespace terrastat::sched {

template <typename T, std::size_t N>
class SpscRing {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "capacity must be a power of two");
  static_assert(std::is_trivially_copyable_v<T>, "slots are copied, never constructed");
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free);

 public:
  static constexpr std::size_t kCapacity = N;

  // Producer side. The slot write happens before the release store of head_, so a
  // consumer that acquires head_ sees the whole value (the pairing that makes this
  // correct on weakly ordered CPUs such as aarch64, not only on x86's TSO).
  bool push(const T& value) noexcept {
    const std::uint64_t head = head_.value.load(std::memory_order_relaxed);  // only we write it
    if (head - tail_cache_.value == N) {
      // Acquire: the consumer's reads of the slot we are about to reuse happened before
      // its release store of tail, so our overwrite cannot race with them.
      tail_cache_.value = tail_.value.load(std::memory_order_acquire);
      if (head - tail_cache_.value == N) {
        refused_.value.store(refused_.value.load(std::memory_order_relaxed) + 1,
                             std::memory_order_relaxed);
        return false;
      }
    }
    slots_[head & (N - 1)] = value;
    head_.value.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer side. Mirror image of push().
  bool pop(T& out) noexcept {
    const std::uint64_t tail = tail_.value.load(std::memory_order_relaxed);  // only we write it
    if (tail == head_cache_.value) {
      head_cache_.value = head_.value.load(std::memory_order_acquire);
      if (tail == head_cache_.value) {
        return false;
      }
    }
    out = slots_[tail & (N - 1)];
    tail_.value.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Pushes refused because the ring was full. Readable from any thread (relaxed: a
  // monotonic counter needs no ordering with the data). Single writer, so a load+store
  // increment suffices and avoids a locked read-modify-write on the producer's path.
  [[nodiscard]] std::uint64_t refused() const noexcept {
    return refused_.value.load(std::memory_order_relaxed);
  }

  // Slots in use, in [0, N]. Any thread may call it: the producer, the consumer or a
  // third one (a monitor). Exact when the other side is quiescent; while both run, a
  // value the ring held at some moment during the call, or N when pushes and pops in
  // between made the difference larger.
  //
  // Order matters: tail is read first (acquire), then head. The consumer only ever
  // advances tail to a value it has read from head, so once we have acquired a tail
  // value we also see a head at least that large (write-read coherence through the
  // consumer's acquire of head), and head - tail cannot go negative. Reading head first,
  // as this did before, let the consumer move tail past it in between: a third thread
  // saw 2^64 - 64 in 4 of 4e8 calls.
  [[nodiscard]] std::size_t size() const noexcept {
    const std::uint64_t tail = tail_.value.load(std::memory_order_acquire);
    const std::uint64_t head = head_.value.load(std::memory_order_acquire);
    return ring_occupancy(tail, head);
  }

  // size()'s arithmetic, given a tail read before a head; exposed for its test.
  static constexpr std::size_t ring_occupancy(std::uint64_t tail, std::uint64_t head) noexcept {
    const std::uint64_t used = head >= tail ? head - tail : 0;  // cannot happen in this order
    return static_cast<std::size_t>(used < N ? used : N);
  }

 private:
  // Every hot word gets a line of its own (as in rigtorp's SPSCQueue): the consumer reading
  // head must not pull in the line holding the producer's private tail cache, or each
  // refresh would cost the producer a coherence miss on its next push.
  template <typename V>
  struct alignas(kCacheLine) Line {
    V value{};
  };
  using Index = Line<std::atomic<std::uint64_t>>;
  using Cache = Line<std::uint64_t>;
  static_assert(sizeof(Index) == kCacheLine && alignof(Index) == kCacheLine);
  static_assert(sizeof(Cache) == kCacheLine && alignof(Cache) == kCacheLine);

  Index head_;        // written by the producer
  Cache tail_cache_;  // producer-private
  Index refused_;     // written by the producer, read by anyone
  Index tail_;        // written by the consumer
  Cache head_cache_;  // consumer-private
  alignas(kCacheLine) std::array<T, N> slots_{};
};

}  // namespace terrastat::sched
