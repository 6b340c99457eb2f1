// Pipeline::finish() when the map task stopped behind its inputs: a live run stopped while
// its map task lagged (a slow CPU, a stuck job) leaves poses in the pose ring and scans in
// the scan ring. The end of the run must map every scan a pose covers, exactly as a run
// whose map task kept up, and count the rest, never leave them silently. Before the fix the
// last job's watermark was the newest pose the history had taken, so the scans after it
// stayed in the ring, neither mapped nor counted (found by the HIL's live-equals-offline
// map check, docs/hil.md).
#include <catch2/catch.hpp>

#include <cstring>
#include <memory>
#include <span>
#include <string>

#include "config/config.hpp"
#include "hal/replay/replay_feed.hpp"
#include "hal/velodyne/calibration.hpp"
#include "pipeline/clock_domains.hpp"
#include "pipeline/stages.hpp"
#include "test/firmware/wire_fixture.hpp"

namespace {

using terrastat::TimeNs;
namespace pipeline = terrastat::pipeline;

struct Outcome {
  std::uint64_t ingested = 0;
  std::uint64_t no_pose = 0;
  bool poses_left_in_ring = false;  // at the stop: the case under test arose
  bool scan_after_newest_pose = false;
  std::unique_ptr<pipeline::Pipeline> p;
};

// The fixture drive fed on its data clock in 10 ms ticks, the map job at every tick until
// `stop_before_end` before the capture's last datagram and never after; then finish().
Outcome run(TimeNs stop_before_end) {
  const auto loaded = terrastat::config::load_file(TERRASTAT_DEFAULT_CONFIG);
  REQUIRE(loaded.error.empty());
  auto cfg = loaded.config.firmware.pipeline;
  cfg.global.terrain.pool_tiles = 16;
  cfg.global.trav.pool_tiles = 16;
  const auto cal = terrastat::hal::velodyne::default_calibration(cfg.lidar.model);
  REQUIRE(cal);
  Outcome o;
  o.p = std::make_unique<pipeline::Pipeline>(cfg, *cal);
  pipeline::Pipeline& p = *o.p;
  terrastat::hal::replay::ReplayFeed feed;
  std::string err;
  REQUIRE(feed.load(terrastat::test::wire_drive().pcap, terrastat::test::wire_drive().ins,
                    std::size_t{1} << 30U, &err));
  const int leap = cfg.lidar.leap_seconds;
  const auto gps = [leap](const terrastat::hal::replay::Datagram& d) {
    return pipeline::gps_from_realtime(pipeline::RealtimeNs{d.capture_realtime_ns}, leap).ns;
  };
  constexpr TimeNs kTick = 10'000'000;
  const TimeNs start = std::min(gps(feed.datagrams().front()), feed.first_ins_gps_ns());
  const TimeNs lidar_end = gps(feed.datagrams().back());
  const TimeNs end = std::max(lidar_end, feed.last_ins_gps_ns());
  terrastat::hal::replay::Cursor lidar;
  terrastat::hal::replay::Cursor ins;
  TimeNs last_lidar = 0;
  for (TimeNs t = start; t <= end + kTick; t += kTick) {
    lidar.take_until(feed.datagrams(), t, gps, [&](const terrastat::hal::replay::Datagram& d) {
      p.lidar_datagram(feed.payload(d), pipeline::RealtimeNs{d.capture_realtime_ns});
      last_lidar = gps(d);
    });
    ins.take_until(
        feed.ins_frames(), t,
        [](const terrastat::hal::replay::InsFrameRef& f) { return f.t_gps_ns; },
        [&](const terrastat::hal::replay::InsFrameRef& f) { p.ins_bytes(feed.ins_bytes(f)); });
    if (t < lidar_end - stop_before_end) {
      p.map_job(pipeline::GpsNs{t - 2'000'000}, pipeline::MonoNs{t});
    }
  }
  const auto& h = p.map().poses();
  o.poses_left_in_ring = p.pose_ring().size() > 0;
  o.scan_after_newest_pose = h.size() == 0 || h.newest().t_ns < last_lidar;
  p.finish();
  o.ingested = p.map().counters().scans_ingested;
  o.no_pose = p.map().counters().scans_no_pose;
  return o;
}

template <class Cell>
bool same_cells(std::span<const Cell> a, std::span<const Cell> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}

}  // namespace

TEST_CASE("finish maps every scan a pose covers though the map task stopped behind",
          "[firmware][pipeline]") {
  const Outcome kept_up = run(-10'000'000'000);
  REQUIRE(kept_up.ingested > 10);
  CHECK(kept_up.no_pose == 0);
  // The map task's last job 0.1 s of data before the capture ends: poses and about 10 scans
  // (the default 10 sectors a revolution) wait, within the assembler's 16 scan buffers.
  const Outcome stopped = run(100'000'000);
  CHECK(stopped.p->lidar().assembler().no_free_slot == 0);
  CHECK(stopped.p->lidar().assembler().scans_rejected == 0);
  // The case arose: poses the history never took, and scans after its newest pose (the
  // ones the old watermark left behind).
  REQUIRE(stopped.poses_left_in_ring);
  REQUIRE(stopped.scan_after_newest_pose);
  CHECK(stopped.ingested == kept_up.ingested);
  CHECK(stopped.no_pose == 0);
  CHECK(stopped.p->map().counters().ingest.accepted == kept_up.p->map().counters().ingest.accepted);
  std::string err;
  const auto a = kept_up.p->global().dense_terrain(err);
  const auto b = stopped.p->global().dense_terrain(err);
  REQUIRE(a);
  REQUIRE(b);
  CHECK(same_cells(a->cells(), b->cells()));
}

// Stopped further back, the scan buffers run out: the scans lost are the assembler's to
// count (the summary's `scans:` line), and every scan is accounted for either way.
TEST_CASE("finish: scans lost to a map task far behind are counted, not silent",
          "[firmware][pipeline]") {
  const Outcome kept_up = run(-10'000'000'000);
  const Outcome stopped = run(600'000'000);  // ~60 scans behind: 16 buffers
  const auto& ac = stopped.p->lidar().assembler();
  CHECK(ac.no_free_slot > 0);
  CHECK(stopped.ingested < kept_up.ingested);
  CHECK(stopped.no_pose == 0);
  // Every scan the kept-up run assembled was either mapped here or its packets dropped for
  // want of a buffer: the published scans are the ones mapped.
  CHECK(ac.scans_published == stopped.ingested);
  CHECK(kept_up.p->lidar().assembler().scans_published == kept_up.ingested);
}
