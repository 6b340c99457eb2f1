// The Stanley baseline on the replay path (tools/sim/replay.hpp: the map stage's
// accepted-return hook feeding a ReturnStore through StanleyReplayFeed) against the path
// terrastat reproduce takes (tools/repro/experiment.cpp: a TerrainMap ingesting each batch
// with a StanleyFeed, the store following the block window after each scroll), written out
// here from the library's pieces: the same sequence must give the same Stanley layer, cell
// for cell. Negative control: the reference without the last batch differs.
#include <catch2/catch.hpp>

#include "core/terrain/terrain_map.hpp"
#include "core/trav/baselines/stanley.hpp"
#include "core/trav/baselines/stanley_feed.hpp"
#include "tools/sim/drive.hpp"
#include "tools/sim/replay.hpp"

namespace {

using namespace terrastat;

const sim::Sequence& drive() {
  static const auto seq = [] {
    sim::DriveConfig cfg;
    cfg.length_m = 12.0;
    return sim::simulate_drive(sim::Scene::demo(), sim::LidarModel::vlp16(), cfg);
  }();
  return seq;
}

// Reproduce's way, on the first `batches` batches.
TravLayer reference(const sim::Sequence& seq, const sim::ReplayOptions& o, std::size_t batches) {
  const Pose start = seq.batches.front().reported;
  TerrainMap map(o.local, start.x, start.y);
  const RingWindow& w = map.block_window();
  ReturnStore store(w.nx(), w.ny(), w.origin(), o.local.resolution_m * o.local.block_cells,
                    o.stanley_config);
  StanleyFeed feed(store);
  TimeNs newest = 0;
  for (std::size_t i = 0; i < batches; ++i) {
    const sim::Batch& b = seq.batches[i];
    map.scroll_to(b.reported.x, b.reported.y, nullptr);
    store.follow(map.block_window().origin());
    if (map.ingest(b.points, b.reported, seq.mount, &feed).accepted > 0) {
      newest = std::max(newest, b.reported.t_ns);  // a .tsq stamps returns with the pose
    }
  }
  StanleyAnalysis an(store, o.stanley_config);
  an.run(store, newest);
  return an.layer();
}

bool same(const TravCell& a, const TravCell& b) {
  return a.p_obstacle == b.p_obstacle && a.p_flat == b.p_flat && a.dz_m == b.dz_m &&
         a.sigma2_m2 == b.sigma2_m2 && a.mean_z_m == b.mean_z_m && a.returns == b.returns &&
         a.obstacle_height_m == b.obstacle_height_m && a.state == b.state &&
         a.neighbours == b.neighbours;
}

std::size_t differing(const TravLayer& a, const TravLayer& b, std::size_t& known) {
  REQUIRE(a.window().origin() == b.window().origin());
  REQUIRE(a.window().nx() == b.window().nx());
  std::size_t diff = 0;
  known = 0;
  const RingWindow& w = a.window();
  for (std::int32_t y = 0; y < w.ny(); ++y) {
    for (std::int32_t x = 0; x < w.nx(); ++x) {
      const CellIndex g{w.origin().x + x, w.origin().y + y};
      const TravCell* ca = a.find(g);
      const TravCell* cb = b.find(g);
      known += ca->known() ? 1U : 0U;
      diff += same(*ca, *cb) ? 0U : 1U;
    }
  }
  return diff;
}

}  // namespace

TEST_CASE("replay's Stanley layer is reproduce's on the same returns", "[replay][stanley]") {
  const sim::Sequence& seq = drive();
  sim::ReplayOptions o;
  const auto r = sim::replay(seq, o);
  REQUIRE(r.stanley_layer.has_value());
  std::size_t known = 0;
  CHECK(differing(*r.stanley_layer, reference(seq, o, seq.batches.size()), known) == 0);
  INFO(known << " known cells");
  CHECK(known > 1000);  // the drive's returns reach the baseline, not an empty layer
  // Negative control: one batch fewer in the reference is seen.
  std::size_t known_cut = 0;
  CHECK(differing(*r.stanley_layer, reference(seq, o, seq.batches.size() - 1), known_cut) > 0);
}

TEST_CASE("replay without Stanley keeps no layer", "[replay][stanley]") {
  sim::ReplayOptions o;
  o.stanley = false;
  CHECK_FALSE(sim::replay(drive(), o).stanley_layer.has_value());
}
