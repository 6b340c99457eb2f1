// Encoder -> receiver on random layers, regions and headings: after the refresh has gone
// through, every received cell equals the layer's cell under it (the test's own sampling,
// cancost_fixture.hpp) after quantisation; unknown and lethal cells arrive as such.
#include <catch2/catch.hpp>
#include <numbers>

#include "test/cancost/cancost_fixture.hpp"
#include "test/support/alloc_counter.hpp"

using namespace terrastat;                 // NOLINT(google-build-using-namespace)
using namespace terrastat::test::cancost;  // NOLINT(google-build-using-namespace)

namespace {

struct Tally {
  std::uint32_t cells = 0;
  std::uint32_t mismatches = 0;
  std::uint32_t unknown = 0;
  std::uint32_t lethal = 0;
};

// Runs cycles on one snapshot until a commit reports nothing pending; returns the tally of
// the received region against the layer.
Tally run_until_current(CostEncoder& enc, rx::CostReceiver& rxr, const TravLayer& layer,
                        LayerSnapshot& ls, double p_max, std::uint32_t& now_ms) {
  for (int cycle = 0; cycle < 40; ++cycle) {
    now_ms += 100;
    ls.snap.stamp_vehicle_ns = static_cast<TimeNs>(now_ms) * kNsPerMs;
    const CyclePlan& plan =
        enc.plan(&ls.snap, healthy(), LinkReport{}, static_cast<TimeNs>(now_ms) * kNsPerMs);
    for (const WireFrame& f : plan.frames) {
      feed(rxr, f, now_ms);
    }
    if (plan.pending_blocks == 0 && rxr.has_snapshot() && rxr.header().seq == plan.seq) {
      break;
    }
  }
  Tally t;
  const rx::RegionHeader& h = rxr.header();
  for (std::uint32_t j = 0; j < h.ny; ++j) {
    for (std::uint32_t i = 0; i < h.nx; ++i) {
      const std::uint8_t want = expected_code(layer, h, i, j, p_max);
      ++t.cells;
      t.mismatches += rxr.code(i, j) == want ? 0U : 1U;
      t.unknown += want == kCodeUnknown && rxr.code(i, j) == kCodeUnknown ? 1U : 0U;
      t.lethal += want == kCodeLethal && rxr.code(i, j) == kCodeLethal ? 1U : 0U;
    }
  }
  return t;
}

}  // namespace

TEST_CASE("round trip on random layers, regions and headings", "[cancost][roundtrip]") {
  std::mt19937 rng(20261217);
  for (int trial = 0; trial < 24; ++trial) {
    CanOutputConfig cfg;
    cfg.fd = (trial % 3) == 2;
    cfg.extended_ids = (trial % 4) == 1;
    cfg.base_id = cfg.extended_ids ? 0x18DA0000U : 0x600U;
    std::uniform_real_distribution<double> ahead(4.0, 28.0);  // 4096 cells at most
    std::uniform_real_distribution<double> width(2.0, 20.0);
    cfg.roi_ahead_m = ahead(rng);
    cfg.roi_behind_m = (trial % 2) == 0 ? 0.0 : 2.0;
    cfg.roi_width_m = width(rng);
    cfg.roi_resolution_m = (trial % 5) == 0 ? 0.5 : 0.4;
    cfg.cost_levels = 2 + static_cast<std::uint32_t>(trial % 13);
    INFO("trial " << trial << " fd " << cfg.fd << " ahead " << cfg.roi_ahead_m << " width "
                  << cfg.roi_width_m << " levels " << cfg.cost_levels);
    CostEncoder enc;
    REQUIRE(enc.init(cfg) == nullptr);
    rx::CostReceiver rxr;
    rxr.init(receiver_config(cfg));
    const TravLayer layer = random_layer(rng, 150, 150, CellIndex{-75, -75}, 0.4);
    std::uniform_real_distribution<double> pos(-20.0, 20.0);
    std::uniform_real_distribution<double> yaw(-std::numbers::pi, 3 * std::numbers::pi);
    std::uint32_t now_ms = 1000;
    LayerSnapshot ls(layer, 0.8, pos(rng), pos(rng), yaw(rng), TimeNs{0});
    ls.snap.stamp_vehicle_ns = static_cast<TimeNs>(now_ms + 100) * kNsPerMs;
    Tally t = run_until_current(enc, rxr, layer, ls, 0.8, now_ms);
    REQUIRE(rxr.has_snapshot());
    CHECK(rxr.header().pending_blocks == 0);
    CHECK(t.mismatches == 0);
    CHECK(t.unknown > 0);
    CHECK(t.lethal > 0);
    // A second pose: the region moves and turns; only the changed blocks are sent, and the
    // receiver's region equals the new sampling again.
    LayerSnapshot moved(layer, 0.8, ls.snap.vehicle_x_m + 1.3, ls.snap.vehicle_y_m - 0.7,
                        ls.snap.vehicle_yaw_rad + 0.3, TimeNs{0});
    moved.snap.stamp_vehicle_ns = static_cast<TimeNs>(now_ms + 100) * kNsPerMs;
    const std::uint64_t refreshes = enc.counters().refreshes_started;
    t = run_until_current(enc, rxr, layer, moved, 0.8, now_ms);
    CHECK(t.mismatches == 0);
    CHECK(rxr.counters().crc_mismatches == 0);
    CHECK(rxr.counters().crc_errors == 0);
    CHECK(enc.counters().refreshes_started >= refreshes);
  }
}

TEST_CASE("negative control: a receiver fed a corrupted code is caught by the comparison",
          "[cancost][roundtrip]") {
  // The comparison above must be able to fail: flip one cell code in a cell frame and fix
  // its E2E CRC, so only the region CRC of the commit stands between it and the reader.
  std::mt19937 rng(5);
  CanOutputConfig cfg;
  cfg.budget_fraction = 1.0;  // 469 cell frames: 0.2 s of bus time carries them all
  cfg.period_s = 0.2;
  cfg.refresh_period_s = 2.0;
  CostEncoder enc;
  REQUIRE(enc.init(cfg) == nullptr);
  rx::CostReceiver rxr;
  rxr.init(receiver_config(cfg));
  const TravLayer layer = random_layer(rng, 150, 150, CellIndex{-75, -75}, 0.4);
  LayerSnapshot ls(layer, 0.8, 0.0, 0.0, 0.2, 100 * kNsPerMs);
  const CyclePlan& plan = enc.plan(&ls.snap, healthy(), LinkReport{}, 100 * kNsPerMs);
  REQUIRE(plan.pending_blocks == 0);
  rx::FrameResult last = rx::FrameResult::accepted;
  for (std::size_t n = 0; n < plan.frames.size(); ++n) {
    WireFrame f = plan.frames[n];
    if (n == 10) {
      f.data[5] ^= 0x01;
      p01_protect(f.data, f.len, data_id(MessageKind::cells), p01_counter(f.data));
    }
    feed(rxr, f, 100, &last);
  }
  CHECK(last == rx::FrameResult::incomplete);
  CHECK(rxr.counters().crc_mismatches == 1);
  CHECK_FALSE(rxr.has_snapshot());
}

TEST_CASE("plan() and on_frame() allocate nothing", "[cancost][alloc]") {
  std::mt19937 rng(11);
  CanOutputConfig cfg;
  CostEncoder enc;
  REQUIRE(enc.init(cfg) == nullptr);
  rx::CostReceiver rxr;
  rxr.init(receiver_config(cfg));
  const TravLayer layer = random_layer(rng, 150, 150, CellIndex{-75, -75}, 0.4);
  LayerSnapshot ls(layer, 0.8, 0.0, 0.0, 0.0, 0);
  terrastat::test::AllocationScope scope;
  for (std::uint32_t c = 1; c <= 20; ++c) {
    ls.snap.vehicle_x_m = 0.05 * c;
    ls.snap.stamp_vehicle_ns = static_cast<TimeNs>(c) * 100 * kNsPerMs;
    const CyclePlan& plan = enc.plan(&ls.snap, healthy(), LinkReport{}, ls.snap.stamp_vehicle_ns);
    for (const WireFrame& f : plan.frames) {
      feed(rxr, f, c * 100);
    }
  }
  CHECK(scope.count() == 0);
  CHECK(rxr.counters().snapshots_complete == 20);
}

TEST_CASE("a row-major snapshot without classes (P(O) -1 unknown) samples the same codes",
          "[cancost][roundtrip]") {
  // The firmware's snapshot layout: row-major from the origin, no class array.
  std::mt19937 rng(31);
  const TravLayer layer = random_layer(rng, 120, 90, CellIndex{-60, -40}, 0.4);
  LayerSnapshot ring(layer, 0.8, 3.0, -2.0, 0.9, 0);
  std::vector<float> p(layer.slots().size());
  const RingWindow& w = layer.window();
  for (std::int32_t ly = 0; ly < w.ny(); ++ly) {
    for (std::int32_t lx = 0; lx < w.nx(); ++lx) {
      const TravCell& c = layer.slots()[w.slot_local(lx, ly)];
      p[static_cast<std::size_t>(ly) * static_cast<std::size_t>(w.nx()) +
        static_cast<std::size_t>(lx)] = c.known() ? c.p_obstacle : -1.0F;
    }
  }
  CostSnapshot flat = ring.snap;
  flat.p_obstacle = p;
  flat.cls = {};
  flat.layout = SnapshotLayout::row_major;
  const CanOutputConfig cfg;
  const RegionGeometry g = region_geometry(cfg);
  const CodeScale s = code_scale(cfg.cost_levels, cfg.lethal_p);
  const RegionPlacement pl = place_region(g, 3.0, -2.0, 0.9);
  std::vector<std::uint8_t> a(g.cell_count());
  std::vector<std::uint8_t> b(g.cell_count());
  CHECK(sample_region(g, pl, ring.snap, s, a.data()) == 0);
  CHECK(sample_region(g, pl, flat, s, b.data()) == 0);
  CHECK(a == b);
  CHECK(std::count(a.begin(), a.end(), kCodeUnknown) > 0);
  CHECK(std::count(a.begin(), a.end(), kCodeLethal) > 0);
}
