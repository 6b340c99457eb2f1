#pragma once
// The seam between the cost task and the vehicle bus: the cost task hands each new
// snapshot to a CostPublisher. The CAN cost-cell encoder and transmitter (issue 11) plug in
// here; until then the firmware counts what it would have sent (CountingPublisher).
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
  // A snapshot newer than the last one given. Not valid() ones must go out as "invalid".
  virtual void publish(const pipeline::CostSnapshot& snapshot) noexcept = 0;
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
  void publish(const pipeline::CostSnapshot& s) noexcept override {
    ++counts_.published;
    counts_.valid += s.valid() ? 1U : 0U;
    counts_.invalid += s.valid() ? 0U : 1U;
    counts_.stale += (s.flags & pipeline::kSnapshotStale) != 0U ? 1U : 0U;
  }
  void invalidate() noexcept override { ++counts_.invalidations; }
  [[nodiscard]] const PublisherCounts& counts() const noexcept { return counts_; }

 private:
  PublisherCounts counts_;
};

}  // namespace terrastat::firmware
