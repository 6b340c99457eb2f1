#include "firmware/run_report.hpp"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "firmware/summary_format.hpp"

namespace terrastat::firmware {
namespace {

TimeNs percentile(std::vector<TimeNs>& v, double q) {
  if (v.empty()) {
    return 0;
  }
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace

void fill_results(RunState& run, RunReport& rep) {
  rep.published = run.publisher.counts();
  rep.snapshot_hash = rep.pipeline->snapshot_hash();
  rep.snapshots = rep.pipeline->map().counters().publications;
  rep.latency_p50_ns = percentile(run.latencies, 0.50);
  rep.latency_p99_ns = percentile(run.latencies, 0.99);
  rep.latency_max_ns = percentile(run.latencies, 1.0);
}

void note_allocations(const RunOptions& o, std::uint64_t at_init, RunReport& rep) {
  if (o.allocation_count != nullptr) {
    rep.allocations_after_init = o.allocation_count() - at_init;
    rep.allocations_counted = true;
  }
}

void progress_line(double data_s, double total_s, const RunState& run) {
  std::fprintf(stderr, "\rterrastatd: %6.1f / %.1f s of data, %llu scans, %llu snapshots", data_s,
               total_s, u64(run.p->map().counters().scans_ingested),
               u64(run.p->map().counters().publications));
}

}  // namespace terrastat::firmware
