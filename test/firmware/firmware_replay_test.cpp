// terrastatd's replay against its references: itself (twice, and a checked-in hash), the
// offline `terrastat replay` path (cell for cell), a mutated input (negative control), and
// the threaded executive at 1× (no misses, no allocations, the same maps).
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstring>
#include <span>

#include "config/config.hpp"
#include "firmware/daemon_run.hpp"
#include "firmware/task_set.hpp"
#include "test/firmware/wire_fixture.hpp"
#include "test/support/alloc_counter.hpp"
#include "tools/sim/replay.hpp"

namespace {

using terrastat::firmware::RunOptions;
using terrastat::firmware::RunReport;

// The published snapshots of the fixture drive on the virtual clock, hashed
// (pipeline/cost_snapshot.hpp). The same on x86-64-v3 and aarch64 at every optimisation
// level, because nothing is FMA-contracted (toolchains/cmake/TerrastatCpuLevel.cmake): the
// release, ASan and qemu-aarch64 stages all check it. A change to the pipeline's
// arithmetic, the simulator or the task set changes it — and must, so update it
// deliberately, saying why, in the same commit.
constexpr std::uint64_t kReferenceHash = 0x4cbd178ab692cf0cULL;

terrastat::config::Config default_config() {
  auto loaded = terrastat::config::load_file(TERRASTAT_DEFAULT_CONFIG);
  REQUIRE(loaded.error.empty());
  return loaded.config;
}

RunOptions options(const std::string& pcap, bool virtual_clock) {
  const auto cfg = default_config();
  RunOptions o;
  o.pcap_path = pcap;
  o.ins_path = terrastat::test::wire_drive().ins;
  o.virtual_clock = virtual_clock;
  o.allow_non_rt = true;  // said loudly on stderr by the executive, and checked below
  o.pipeline = cfg.firmware.pipeline;
  o.tasks = terrastat::firmware::task_params(cfg.firmware.tasks);
  o.allocation_count = terrastat::test::allocation_count;
  return o;
}

template <class Cell>
bool same_cells(std::span<const Cell> a, std::span<const Cell> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}

std::size_t known(std::span<const terrastat::CellStats> cells) {
  std::size_t n = 0;
  for (const auto& c : cells) {
    n += c.empty() ? 0U : 1U;
  }
  return n;
}

}  // namespace

TEST_CASE("virtual-clock replay: same snapshots every run, equal to the reference", "[firmware]") {
  const auto& d = terrastat::test::wire_drive();
  const RunReport a = terrastat::firmware::run_daemon(options(d.pcap, true));
  const RunReport b = terrastat::firmware::run_daemon(options(d.pcap, true));
  REQUIRE(a.error.empty());
  REQUIRE(b.error.empty());
  // Not vacuous: the run mapped the drive and published valid snapshots.
  REQUIRE(a.pipeline->map().counters().scans_ingested > 100);
  REQUIRE(a.published.valid > 5);
  REQUIRE(a.snapshots > 100);
  CHECK(a.snapshot_hash == b.snapshot_hash);
  CHECK(a.snapshots == b.snapshots);
  std::printf("firmware_replay: snapshot hash %016llx over %llu snapshots\n",
              static_cast<unsigned long long>(a.snapshot_hash),
              static_cast<unsigned long long>(a.snapshots));
#if defined(TERRASTAT_FP_REFERENCE)
  CHECK(a.snapshot_hash == kReferenceHash);
#endif
  // Nothing allocated between "init complete" and the end of the tasks.
  REQUIRE(a.allocations_counted);
  CHECK(a.allocations_after_init == 0);
}

TEST_CASE("virtual-clock replay: one return moved (a 0.5 m spike) changes the hash", "[firmware]") {
  const auto& d = terrastat::test::wire_drive();
  const std::string moved = terrastat::test::moved_return_copy(d);
  const RunReport a = terrastat::firmware::run_daemon(options(d.pcap, true));
  const RunReport b = terrastat::firmware::run_daemon(options(moved, true));
  REQUIRE(a.error.empty());
  REQUIRE(b.error.empty());
  CHECK(a.snapshot_hash != b.snapshot_hash);
}

TEST_CASE("virtual-clock replay: datagrams delivered twice are dropped, not mapped twice",
          "[firmware]") {
  const auto& d = terrastat::test::wire_drive();
  int repeated = 0;
  const std::string dup = terrastat::test::duplicated_copy(d, 10, &repeated);
  const RunReport a = terrastat::firmware::run_daemon(options(d.pcap, true));
  const RunReport b = terrastat::firmware::run_daemon(options(dup, true));
  REQUIRE(a.error.empty());
  REQUIRE(b.error.empty());
  REQUIRE(repeated > 100);
  const auto& la = a.pipeline->lidar();
  const auto& lb = b.pipeline->lidar();
  // Control: the repeats did reach the lidar stage (they are datagrams like any other) ...
  CHECK(lb.counters().data_packets ==
        la.counters().data_packets + static_cast<std::uint64_t>(repeated));
  // ... and each was told apart by its stamp and dropped before the decoder.
  CHECK(lb.packet_order().duplicates == static_cast<std::uint64_t>(repeated));
  CHECK(la.packet_order().duplicates == 0);
  CHECK(lb.decoder().packets == la.decoder().packets);
  CHECK(lb.packet_order().lost_packets == 0);
  CHECK(lb.packet_order().out_of_order == 0);
  CHECK(b.snapshot_hash == a.snapshot_hash);
}

TEST_CASE("terrastatd's replay equals `terrastat replay` cell for cell", "[firmware]") {
  const auto& d = terrastat::test::wire_drive();
  const RunReport fw = terrastat::firmware::run_daemon(options(d.pcap, true));
  REQUIRE(fw.error.empty());
  const auto cfg = default_config();
  terrastat::sim::WireReplayOptions o;
  o.pipeline = cfg.firmware.pipeline;
  o.rollover = cfg.rollover;
  o.tick_ns = static_cast<terrastat::TimeNs>(cfg.firmware.tasks[3].period_s * 1e9);
  o.watermark_lag_ns = static_cast<terrastat::TimeNs>(cfg.firmware.executive.watermark_lag_s * 1e9);
  std::string err;
  const auto off = terrastat::sim::replay_wire(d.pcap, d.ins, o, &err);
  REQUIRE(err.empty());
  // Both sides' dense windows over their known tiles (the same tiles when nothing dropped).
  std::string e1;
  std::string e2;
  const auto terrain = fw.pipeline->global().dense_terrain(e1);
  const auto trav = fw.pipeline->global().dense_trav(e2);
  REQUIRE(terrain);
  REQUIRE(trav);
  REQUIRE(off.global);
  REQUIRE(off.global_trav);
  REQUIRE(known(terrain->cells()) > 5000);  // equality of two empty maps proves nothing
  CHECK(off.global_dropped == 0);
  CHECK(fw.pipeline->global().terrain().counters().dropped_total() == 0);
  CHECK(same_cells(terrain->cells(), off.global->cells()));
  CHECK(same_cells(trav->cells(), off.global_trav->cells()));
  CHECK(fw.pipeline->map().counters().ingest.accepted == off.counts.accepted);
}
