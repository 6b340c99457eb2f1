#pragma once
// Receives each return a terrain map accepted, in the map frame with its own time: for
// analyses that need returns rather than moments (the Stanley-style baseline's per-cell
// store), so that they see exactly the returns the map did.
#include "core/common/time.hpp"

namespace terrastat {

class ReturnSink {
 public:
  ReturnSink() = default;
  ReturnSink(const ReturnSink&) = default;
  ReturnSink& operator=(const ReturnSink&) = default;
  ReturnSink(ReturnSink&&) = default;
  ReturnSink& operator=(ReturnSink&&) = default;
  virtual ~ReturnSink() = default;
  // Must not allocate or block: it runs inside ingest on the map task.
  virtual void absorb(double x, double y, double z, TimeNs t_ns) noexcept = 0;
};

}  // namespace terrastat
