#pragma once
// The seam between the cost task and the vehicle bus: the cost task hands the newest
// snapshot to its CostPublishers every job. The CAN cost-cell output (can_publisher.hpp:
// core/cancost's encoder and hal/can's transmitter) is one; CountingPublisher counts what
// went out, valid, invalid and stale.
// Called on the cost task: must not allocate or block.
#include <cstdint>

#include "pipeline/cost_snapshot.hpp"

namespace terrastat::firmware {

class CostPublisher {
 public:
  CostPublisher() = default;
  CostPublisher(const CostPublisher&) = delete;
  CostPublisher& operator=(const CostPublisher&) = delete;
  CostPublisher(CostPublisher&&) = delete;
  CostPublisher& operator=(CostPublisher&&) = delete;
  virtual ~CostPublisher() = default;
  // Once per cost-task job with the newest snapshot (null before the first; the same one
  // again when none arrived since), the executive's cumulative misses and overruns, and
  // the job's wall-clock time (log stamps). Snapshots that are not valid() must go out as
  // "invalid"; a publisher paces its own output over the jobs.
  virtual void job(const pipeline::CostSnapshot* latest, std::uint32_t deadline_misses,
                   std::uint32_t overruns, TimeNs now_realtime_ns) noexcept = 0;
  // Output invalid from now on (shutdown, stuck task): the bus must not keep old costs.
  virtual void invalidate() noexcept = 0;
};

struct PublisherCounts {
  std::uint64_t published = 0;
  std::uint64_t valid = 0;
  std::uint64_t stale = 0;    // kSnapshotStale set
  std::uint64_t invalid = 0;  // not valid (no pose, no lidar, shutdown)
  std::uint64_t invalidations = 0;
};

class CountingPublisher final : public CostPublisher {
 public:
  void job(const pipeline::CostSnapshot* s, std::uint32_t, std::uint32_t,
           TimeNs) noexcept override {
    if (s == nullptr || s->sequence == last_) {
      return;
    }
    last_ = s->sequence;
    publish(*s);
  }
  void publish(const pipeline::CostSnapshot& s) noexcept {
    ++counts_.published;
    counts_.valid += s.valid() ? 1U : 0U;
    counts_.invalid += s.valid() ? 0U : 1U;
    counts_.stale += (s.flags & pipeline::kSnapshotStale) != 0U ? 1U : 0U;
  }
  void invalidate() noexcept override { ++counts_.invalidations; }
  [[nodiscard]] const PublisherCounts& counts() const noexcept { return counts_; }

 private:
  PublisherCounts counts_;
  std::uint64_t last_ = 0;
};

}  // namespace terrastat::firmware
