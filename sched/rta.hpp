#pragma once
// Schedulability analysis for fixed-priority preemptive scheduling on one CPU.
//
// - Liu & Layland (1973): rate-monotonic priorities with D = T are schedulable if
//   U = sum C_i / T_i <= n (2^(1/n) - 1). Sufficient, not necessary.
// - Exact response-time analysis (Joseph & Pandya 1986; with blocking and release jitter
//   as in Audsley, Burns, Tindell et al. 1993):
//     w_i^(k+1) = C_i + B_i + sum_{j in hp(i)} ceil((w_i^k + J_j) / T_j) C_j,
//     R_i = w_i + J_i,  starting from w_i^0 = C_i + B_i, until w stops changing.
//   Task i is schedulable iff R_i <= D_i. The iteration is monotonic, so it stops as soon
//   as R_i exceeds D_i (then R_i is only a lower bound and the verdict is "no").
// Integer nanoseconds throughout, so textbook examples come out exact; every sum and
// product is overflow-checked (an overflow is "not schedulable", never a wrapped value).
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/common/time.hpp"

namespace terrastat::sched {

struct RtaTask {
  TimeNs period_ns = 0;    // T
  TimeNs deadline_ns = 0;  // D
  TimeNs wcet_ns = 0;      // C (observed WCET in an audit)
  TimeNs blocking_ns = 0;  // B: longest time a lower-priority task can hold it up
  TimeNs jitter_ns = 0;    // J: release jitter
};

struct RtaResult {
  TimeNs response_ns = 0;  // worst-case response time (a lower bound when !schedulable)
  TimeNs slack_ns = 0;     // D - R (negative when not schedulable)
  std::uint32_t iterations = 0;
  bool schedulable = false;
  bool overflow = false;  // the sums left int64 range: not schedulable, response_ns meaningless
};

// n (2^(1/n) - 1).
double liu_layland_bound(std::size_t n) noexcept;

double utilisation(std::span<const RtaTask> tasks) noexcept;

// `tasks` in priority order, highest first; `out` has the same size. Returns true when
// every task is schedulable.
bool response_time_analysis(std::span<const RtaTask> tasks, std::span<RtaResult> out) noexcept;

}  // namespace terrastat::sched
