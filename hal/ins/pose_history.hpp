#pragma once
// Fixed-capacity ring of timestamped poses (with their sigmas) that answers "where was the
// vehicle at time t": position interpolated linearly, attitude by slerp, sigmas taken as
// the larger of the two neighbours (never more confident than either measurement). Times
// outside the history, or inside a gap longer than the configured limit, give no pose,
// and the map must then not ingest the returns of that time.
//
// Storage is allocated once in the constructor; push() and at() never allocate. Not
// synchronised: one writer and readers on the same thread, or an external lock-free handoff.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/common/pose.hpp"
#include "core/common/time.hpp"
#include "hal/ins/attitude.hpp"
#include "hal/ins/pose_sink.hpp"

namespace terrastat::hal::ins {

struct PoseHistoryConfig {
  std::size_t capacity = 4096;         // samples kept (20 Hz INS: 200 s)
  TimeNs max_gap_ns = 200 * kNsPerMs;  // longest interval interpolated across
};

enum class LookupStatus : std::uint8_t { kOk, kEmpty, kBeforeHistory, kAfterHistory, kGap };

struct PoseLookup {
  LookupStatus status = LookupStatus::kEmpty;
  Pose pose;
  [[nodiscard]] bool ok() const noexcept { return status == LookupStatus::kOk; }
};

struct PoseHistoryStats {
  std::uint64_t pushed = 0;
  std::uint64_t rejected_not_increasing = 0;
  std::uint64_t rejected_invalid = 0;  // non-finite field
  std::uint64_t overwritten = 0;       // oldest sample dropped because the ring was full
};

class PoseHistory final : public PoseSink {
 public:
  explicit PoseHistory(const PoseHistoryConfig& config);
  // Bytes the constructor allocates (the memory plan, pipeline/memory_plan.hpp): an entry (a
  // pose and its attitude quaternion) per sample of the capacity, at least two.
  [[nodiscard]] static std::uint64_t bytes_for(const PoseHistoryConfig& config) noexcept {
    return std::uint64_t{config.capacity > 2 ? config.capacity : 2} * sizeof(Entry);
  }

  PushResult push(const Pose& pose) noexcept override;
  [[nodiscard]] PoseLookup at(TimeNs t_ns) const noexcept;

  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] std::size_t capacity() const noexcept { return ring_.size(); }
  [[nodiscard]] const Pose& oldest() const noexcept { return get(0).pose; }
  [[nodiscard]] const Pose& newest() const noexcept { return get(size_ - 1).pose; }
  [[nodiscard]] const PoseHistoryStats& stats() const noexcept { return stats_; }

 private:
  // The attitude quaternion is computed once at push() so lookups need no trigonometry
  // beyond the slerp and the conversion back.
  struct Entry {
    Pose pose;
    Quaternion q;
  };
  [[nodiscard]] const Entry& get(std::size_t i) const noexcept {
    const std::size_t k = head_ + i;
    return ring_[k < ring_.size() ? k : k - ring_.size()];
  }
  // Index of the last sample with t <= t_ns; the caller has checked the range.
  [[nodiscard]] std::size_t floor_index(TimeNs t_ns) const noexcept;

  PoseHistoryConfig config_;
  std::vector<Entry> ring_;
  std::size_t head_ = 0;  // oldest sample
  std::size_t size_ = 0;
  PoseHistoryStats stats_;
};

// Interpolates between two poses (a.t_ns <= t <= b.t_ns) whose attitude quaternions are
// qa and qb; exposed for tests and tools.
Pose interpolate(const Pose& a, const Quaternion& qa, const Pose& b, const Quaternion& qb,
                 TimeNs t_ns) noexcept;
Pose interpolate(const Pose& a, const Pose& b, TimeNs t_ns) noexcept;

bool pose_is_finite(const Pose& p) noexcept;

}  // namespace terrastat::hal::ins
