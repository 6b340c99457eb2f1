#pragma once
// Publication of a small value (a Pose) from one writer to one reader, correct on aarch64.
// Built on the triple buffer rather than a seqlock: the seqlock's reader must copy the
// value with plain loads that race with the writer (undefined behaviour in C++) and
// relies on fence placement that x86's strong ordering hides. The triple buffer never lets
// the two threads touch the same bytes, so its acq_rel exchanges are the whole argument.
//
// Each value carries the writer's sequence number, so a reader can tell a new value from
// the one it already had and count how many it missed.
#include <cstdint>
#include <type_traits>

#include "sched/lockfree/triple_buffer.hpp"

namespace terrastat::sched {

template <typename T>
class LatestValue {
  static_assert(std::is_trivially_copyable_v<T>, "published by copy");

 public:
  struct Stamped {
    std::uint64_t sequence = 0;  // 0: nothing published yet
    T value{};
  };

  // Writer: never waits.
  void publish(const T& value) noexcept {
    Stamped& slot = buffer_.back();
    slot.sequence = ++sequence_;
    slot.value = value;
    buffer_.publish();
  }

  // Reader: the newest complete value (sequence 0 when none has been published).
  [[nodiscard]] const Stamped& latest() noexcept {
    buffer_.update();
    return buffer_.front();
  }

 private:
  TripleBuffer<Stamped> buffer_;
  std::uint64_t sequence_ = 0;  // writer-private
};

}  // namespace terrastat::sched
