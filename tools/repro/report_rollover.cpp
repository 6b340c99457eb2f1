// Section 5 of `terrastat reproduce`: the rollover hazard against the true roll along a
// path over cross slopes.
#include "tools/repro/report_context.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/terrain/terrain_map.hpp"
#include "core/trav/rollover/rollover.hpp"
#include "tools/repro/plot.hpp"
#include "tools/repro/scenarios.hpp"
#include "tools/sim/ground_truth.hpp"
#include "tools/sim/world_drive.hpp"

namespace terrastat::repro::report_detail {
namespace {

struct RollStats {
  std::vector<std::array<double, 2>> est;  // x, estimated roll (deg), known poses
  std::vector<std::array<double, 2>> tru;  // x, true roll (deg)
  std::size_t steep = 0;
  std::size_t steep_flagged = 0;
  std::size_t mild = 0;
  std::size_t mild_flagged = 0;
  std::size_t unknown = 0;
  std::size_t known = 0;
  double err2 = 0.0;
};

RollStats roll_along_path(const sim::World& world, const TerrainMap& map,
                          const RolloverConfig& rc) {
  RollStats st;
  RolloverAnalysis an(rc, map.resolution());
  for (double x = 2.0; x <= 29.0; x += 0.5) {
    const PathPose pose{x, 0.0, 0.0};
    const RollResult r = an.evaluate(map, pose);
    const double t = sim::true_roll(world, pose, rc.vehicle);
    st.tru.push_back({x, t / kDeg});
    if (r.status != RollStatus::kOk) {
      ++st.unknown;
      continue;
    }
    st.est.push_back({x, r.roll_rad / kDeg});
    st.err2 += (r.roll_rad - t) * (r.roll_rad - t);
    ++st.known;
    const bool flagged = r.p_roll >= 0.95;
    if (std::fabs(t) > rc.roll_max_rad + 2 * kDeg) {
      ++st.steep;
      st.steep_flagged += flagged ? 1U : 0U;
    } else if (std::fabs(t) < rc.roll_max_rad - 2 * kDeg) {
      ++st.mild;
      st.mild_flagged += flagged ? 1U : 0U;
    }
  }
  return st;
}

}  // namespace

void experiment_rollover(Ctx& c) {
  sim::World world;
  if (!c.world("ramp.toml", world)) {
    return;
  }
  c.md.f("## 5. Rollover: too-steep cross slopes against the true roll\n\n");
  sim::SensorModel sensor = sim::SensorModel::vlp16();
  sim::InsErrorModel ins = scoreboard_scenarios(true).front().ins;
  sim::DrivePlan plan;
  plan.x0 = -4.0;
  plan.length_m = 34.0;
  plan.speed_mps = 4.0;
  plan.seed = 909;
  const sim::Sequence seq = sim::simulate_world_drive(world, sensor, ins, plan);
  TerrainMapConfig mc;
  TerrainMap map(mc, plan.x0, 0.0);
  for (const sim::Batch& b : seq.batches) {
    map.scroll_to(b.reported.x, b.reported.y, nullptr);
    map.ingest(b.points, b.reported, seq.mount);
  }
  const RolloverConfig rc;
  const RollStats st = roll_along_path(world, map, rc);
  Plot p(420, 320, 0.0, 30.0, -5.0, 30.0, 5.0, 5.0);
  p.line({{0.0, rc.roll_max_rad / kDeg}, {30.0, rc.roll_max_rad / kDeg}}, render::Rgb{200, 0, 0},
         1);
  p.line(st.tru, kPalette[2]);
  for (const auto& e : st.est) {
    p.marker(e[0], e[1], kPalette[0], 3);
  }
  c.images.emplace_back("repro-rollover.png", p.image());
  c.md.f(
      "`ramp.toml`: three ramps across the path with cross slopes 0.15, 0.30, 0.45 (8.5°, "
      "16.7°, 24.2°), roll limit 20°; a VLP-16 drive along y = 0 (the scoreboard's INS), then "
      "the rollover hazard at poses every 0.5 m on the final map, against the roll of the "
      "least-squares plane through the true surface under the four wheel patches.\n\n"
      "| poses | known | RMS roll error | true roll > 22°: flagged at 95 %% | true roll < 18°: "
      "flagged at 95 %% |\n|---|---|---|---|---|\n| %zu | %zu | %.2f° | %zu of %zu | %zu of %zu "
      "|\n\n",
      st.known + st.unknown, st.known,
      st.known > 0 ? std::sqrt(st.err2 / static_cast<double>(st.known)) / kDeg : 0.0,
      st.steep_flagged, st.steep, st.mild_flagged, st.mild);
  c.md.f(
      "![rollover](img/repro-rollover.png)\n\nRoll in degrees (up) along the path x in metres "
      "(right): green the true roll, blue dots the estimate (known poses), red the 20° "
      "limit.\n\n");
  std::printf("rollover: %zu known, steep %zu/%zu flagged, mild %zu/%zu flagged\n", st.known,
              st.steep_flagged, st.steep, st.mild_flagged, st.mild);
}

}  // namespace terrastat::repro::report_detail
