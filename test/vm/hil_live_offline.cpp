// The HIL live scenario's reference (hil_live_phases.hpp): terrastatd's offline replay of
// the same drive on the virtual clock, its candump log decoded the same way; after the
// input ended, the region on the live bus is the offline run's last region, cell for cell,
// at the same placement, and the global maps are the same bytes.
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "test/vm/hil_live_phases.hpp"

namespace terrastat::test::hil::live {
namespace {

bool complete(const CommitSeen& c) { return c.header.pending_blocks == 0; }

bool same_region(const CommitSeen& a, const CommitSeen& b) {
  return a.header.origin_x_cm == b.header.origin_x_cm &&
         a.header.origin_y_cm == b.header.origin_y_cm &&
         a.header.heading_raw == b.header.heading_raw && a.header.nx == b.header.nx &&
         a.header.ny == b.header.ny && a.header.resolution_mm == b.header.resolution_mm &&
         a.codes == b.codes;
}

std::size_t known_cells(const CommitSeen& c) {
  return static_cast<std::size_t>(
      std::count_if(c.codes.begin(), c.codes.end(), [](std::uint8_t v) { return v != 15; }));
}

// The offline run into `off`, its bus log read back. The reference's bus carries every
// snapshot whole: CAN FD (64-byte frames at 2 Mbit/s: the 75 x 50 region in ~10 ms of bus
// time), the whole cycle as its budget and a cycle at the map task's period (20 ms), so
// each region it sends is complete and every map job's snapshot is sent. The live bus
// (classic, 0.4, 100 ms) completes a region only when a snapshot stays for enough cycles.
// The CAN output moves no map cell; the regions decode to the same cells in either layout.
BusLog run_offline(const std::string& dir, const std::string& cfg, const std::string& off) {
  std::string off_cfg = slurp(cfg);
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"fd = false ", "fd = true "},
           {"budget_fraction = 0.4", "budget_fraction = 1.0"},
           {"period_s = 0.1               # one snapshot cycle", "period_s = 0.02"},
           {"[tasks.cost_tx]\ncpu = 0\n", "[tasks.cost_tx]\ncpu = 0\nperiod_s = 0.02\n"}}) {
    REQUIRE(off_cfg.find(from) != std::string::npos);
    off_cfg.replace(off_cfg.find(from), from.size(), to);
  }
  std::ofstream(dir + "/offline.toml") << off_cfg;
  Child r = spawn({TERRASTATD_PATH, "--replay", drive().pcap, "--ins", drive().ins, "--config",
                   dir + "/offline.toml", "--virtual-clock", "--out", off, "--no-progress"});
  std::string rsaid;
  read_until(r.err, "\x01", 300.0, rsaid);
  INFO(rsaid);
  const int rc = wait_exit(r.pid, 60.0);
  close(r.err);
  REQUIRE(rc == 0);
  mark("offline replay done");
  BusLog ref = read_bus_log({off + "/cost.candump"}, 0x600, true);
  REQUIRE_FALSE(ref.commits.empty());
  return ref;
}

// Of the live bus's complete regions with mapped cells, how many equal an offline region,
// in order.
struct RegionMatch {
  std::size_t live_complete = 0;
  std::size_t with_cells = 0;
  std::size_t matched = 0;
  std::size_t out_of_order = 0;
  std::size_t most_known = 0;
  const CommitSeen* last_live = nullptr;  // the last complete live region with cells
};

// The fewest cells in which a complete offline region of the same size differs from `c`.
std::size_t closest_offline(const CommitSeen& c, const BusLog& ref) {
  std::size_t fewest = SIZE_MAX;
  for (const CommitSeen& o : ref.commits) {
    if (complete(o) && o.codes.size() == c.codes.size()) {
      std::size_t n = 0;
      for (std::size_t k = 0; k < c.codes.size(); ++k) {
        n += o.codes[k] != c.codes[k] ? 1U : 0U;
      }
      fewest = std::min(fewest, n);
    }
  }
  return fewest;
}

// Every region the live bus completed (a commit with no block lagging the map) must be one
// the offline replay completed too, cell for cell at the same placement, and in the same
// order: the live run ingests the same scans with the same poses (event time), only later
// (the cost task's cycle, and on a stretched platform the inputs' arrival). Which of the
// regions each run sent depends on when its cost jobs ran, so the check is membership and
// order, not index or watermark (the live watermark is the host's GPS time, the replay's
// the data's), nor the vehicle position (the newest pose when the map job ran). Regions
// with no mapped cell carry nothing to compare (their placement follows the first pose,
// which the live run may not have had yet): counted, not compared.
RegionMatch match_regions(const BusLog& bus, const BusLog& ref) {
  RegionMatch m;
  std::size_t cursor = 0;  // the offline region the previous live one equalled
  for (const CommitSeen& c : bus.commits) {
    if (!complete(c)) {
      continue;
    }
    ++m.live_complete;
    const std::size_t known = known_cells(c);
    if (known == 0) {
      continue;
    }
    ++m.with_cells;
    m.last_live = &c;
    const auto equal = [&](const CommitSeen& o) { return complete(o) && same_region(o, c); };
    const auto hit = std::find_if(ref.commits.begin() + static_cast<std::ptrdiff_t>(cursor),
                                  ref.commits.end(), equal);
    if (hit != ref.commits.end()) {
      ++m.matched;
      cursor = static_cast<std::size_t>(hit - ref.commits.begin());
      m.most_known = std::max(m.most_known, known);
    } else if (std::any_of(ref.commits.begin(), ref.commits.end(), equal)) {
      ++m.out_of_order;
    } else {
      std::printf(
          "hil: a live region (%zu known cells) equals no offline region: the closest "
          "differs in %zu cells\n",
          known, closest_offline(c, ref));
    }
  }
  return m;
}

}  // namespace

void compare_with_offline(const std::string& dir, const std::string& cfg, const BusLog& bus,
                          const Verdict& v) {
  const std::string off = dir + "/offline";
  mark("offline replay");
  const BusLog ref = run_offline(dir, cfg, off);
  const RegionMatch m = match_regions(bus, ref);
  // The offline run's last complete region with mapped cells: the map after every scan.
  const auto final_off = std::find_if(ref.commits.rbegin(), ref.commits.rend(), [&](const auto& o) {
    return complete(o) && known_cells(o) > 0;
  });
  const bool final_equal = m.last_live != nullptr && final_off != ref.commits.rend() &&
                           same_region(*m.last_live, *final_off);
  std::printf(
      "hil: live regions: %zu of %zu commits complete, %zu with mapped cells, %zu of them equal "
      "an offline region in order (up to %zu known cells), %zu out of order; the last equals "
      "the offline run's final region: %s; offline %zu commits, %lld scans ingested (live "
      "%lld)\n",
      m.live_complete, bus.commits.size(), m.with_cells, m.matched, m.most_known, m.out_of_order,
      final_equal ? "yes" : "no", ref.commits.size(),
      count_before(slurp(off + "/summary.txt"), "scans ingested"), v.ingested);
  // Asserted: the final region. Before the inputs end a region is placed at the vehicle's
  // newest pose when its map job ran, which depends on when the INS arrived against that
  // job (timing), so an intermediate live region may be one the offline run never had
  // (seen in the slower arm64 guest: 14 of 15, the odd one 227 cells off): printed. Once
  // the inputs ended and the last pose arrived, the map and its placement are the inputs'
  // alone.
  if (v.lossless) {
    CHECK(m.with_cells > 0);  // the final region completes in the 2 s waited above
    CHECK(final_equal);
  } else {
    WARN(
        "the live run lost inputs on this platform (see the hil: lines): its regions are "
        "compared, not asserted equal");
  }
  // The global maps at the end hold every scan either run ingested: byte for byte the same
  // when the live run lost nothing (test/firmware/live_test.cpp asserts the same on the
  // host's pty and loopback; here through the guest's 8250s, kernel UDP and SocketCAN).
  for (const char* map : {"/terrain.tstat", "/traversability.tstat"}) {
    const bool same = slurp(dir + "/out" + map) == slurp(off + map);
    std::printf("hil: global map %s %s the offline replay's\n", map + 1,
                same ? "equals" : "DIFFERS from");
    if (v.lossless) {
      CHECK(same);
    }
  }
}

}  // namespace terrastat::test::hil::live
