// Bus load of a worst-case change set: every cell of the region changes every cycle. At the
// default configuration (classic CAN, 500 kbit/s, 40 % budget, 100 ms) the bits on the wire
// per cycle -- each frame's exact bits with its own stuffing, and the worst case the
// scheduler counts -- stay within 40 % of the bit rate; the blocks that do not fit are
// reported and the ones sent are the nearest to the vehicle.
#include <catch2/catch.hpp>

#include "test/cancost/cancost_fixture.hpp"

using namespace terrastat;                 // NOLINT(google-build-using-namespace)
using namespace terrastat::test::cancost;  // NOLINT(google-build-using-namespace)

namespace {

// Alternating checkerboards of lethal and unknown: each cycle flips every cell.
void flip_layer(TravLayer& layer, int phase) {
  const RingWindow& w = layer.window();
  for (std::int32_t y = w.origin().y; y < w.origin().y + w.ny(); ++y) {
    for (std::int32_t x = w.origin().x; x < w.origin().x + w.nx(); ++x) {
      TravCell& c = layer.mutable_slots()[w.slot(CellIndex{x, y})];
      const bool a = ((x + y + phase) & 1) == 0;
      c.state = a ? TravState::kKnown : TravState::kUnknown;
      c.p_obstacle = 0.99F;
    }
  }
}

struct Load {
  double worst = 0.0;  // fraction of bus time, worst-case bits
  double exact = 0.0;  // fraction of bus time, exact stuffed bits
  bool truncated_every_cycle = true;
  bool nearest_first = true;
};

Load run(const CanOutputConfig& cfg, int cycles) {
  CostEncoder enc;
  REQUIRE(enc.init(cfg) == nullptr);
  TravLayer layer(150, 150, CellIndex{-75, -75}, 0.4);
  Load load;
  for (int c = 0; c < cycles; ++c) {
    flip_layer(layer, c);
    LayerSnapshot ls(layer, 0.8, 0.0, 0.0, 0.0, static_cast<TimeNs>(c) * 100 * kNsPerMs);
    const CyclePlan& p = enc.plan(&ls.snap, healthy(), LinkReport{}, ls.snap.stamp_vehicle_ns);
    std::uint64_t exact_bits = 0;
    std::uint32_t last_block_seen = 0;
    for (const WireFrame& f : p.frames) {
      REQUIRE_FALSE(f.fd);
      exact_bits += classic_exact_bits(f);
      if (f.id == cfg.base_id + 2) {
        last_block_seen = get_bits(f.data, cells::kBlockIndex.start, cells::kBlockIndex.len);
      }
    }
    const double period_bits = cfg.bit_rate * cfg.period_s;
    load.worst = std::max(load.worst, static_cast<double>(p.bus_time_ns) * 1e-9 / cfg.period_s);
    load.exact = std::max(load.exact, static_cast<double>(exact_bits) / period_bits);
    load.truncated_every_cycle = load.truncated_every_cycle && p.truncated;
    // The last block sent is no farther than any block left pending: every block of the
    // region is dirty each cycle, so the pending ones are those after it in distance order.
    const RegionGeometry& g = enc.geometry();
    const auto dist = [&](std::uint32_t b) {
      double best = 1e9;
      for (std::uint32_t k = b * 8; k < std::min(b * 8 + 8, g.cell_count()); ++k) {
        const auto nx = static_cast<std::uint32_t>(g.nx);
        const double x = g.near_x_m + (k % nx + 0.5) * g.resolution_m();
        const std::uint32_t row = k / nx;  // integer: the cell's row
        const double y = g.right_y_m + (row + 0.5) * g.resolution_m();
        best = std::min(best, std::hypot(x, y));
      }
      return best;
    };
    std::uint32_t sent_farther = 0;
    std::vector<bool> sent(enc.block_count(), false);
    for (const WireFrame& f : p.frames) {
      if (f.id == cfg.base_id + 2) {
        sent[get_bits(f.data, cells::kBlockIndex.start, cells::kBlockIndex.len)] = true;
      }
    }
    for (std::uint32_t b = 0; b < enc.block_count(); ++b) {
      sent_farther += (!sent[b] && dist(b) < dist(last_block_seen) - 1e-9) ? 1U : 0U;
    }
    load.nearest_first = load.nearest_first && sent_farther == 0;
  }
  return load;
}

}  // namespace

TEST_CASE("worst-case change set at the default budget stays within 40 % on classic CAN",
          "[cancost][bus]") {
  const CanOutputConfig cfg;  // defaults: classic, 500 kbit/s, 40 %, 100 ms, 75 x 50 cells
  const Load load = run(cfg, 12);
  INFO("worst-case load " << load.worst << ", exact load " << load.exact);
  CHECK(load.worst <= 0.40);
  CHECK(load.exact <= load.worst);
  CHECK(load.worst > 0.38);  // the budget is used, not left idle
  CHECK(load.truncated_every_cycle);
  CHECK(load.nearest_first);
}

TEST_CASE("negative control: without the budget the same change set needs more than 40 %",
          "[cancost][bus]") {
  CanOutputConfig cfg;
  cfg.budget_fraction = 1.0;
  const Load load = run(cfg, 3);
  CHECK(load.worst > 0.40);
  CHECK(load.exact > 0.40);
}
