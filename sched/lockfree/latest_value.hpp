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
  // Copied out on every latest(): keep it to a few cache lines (a Pose is 104 bytes). Large
  // snapshots go through TripleBuffer directly, read in place through front().
  static_assert(sizeof(T) <= 512, "use TripleBuffer<T> for large snapshots");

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

  // Reader: a copy of the newest complete value (sequence 0 when none has been
  // published). By value, so it stays valid whatever the reader calls next: the front
  // slot it is copied from is reused by the reader's next call, and a reference into it
  // (what this returned before) silently changed under the caller.
  [[nodiscard]] Stamped latest() noexcept {
    buffer_.update();
    return buffer_.front();
  }

 private:
  TripleBuffer<Stamped> buffer_;
  std::uint64_t sequence_ = 0;  // writer-private
};

}  // namespace terrastat::sched
