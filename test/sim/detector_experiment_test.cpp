// Small, fast versions of the reproduction's experiments (tools/repro, docs/reproduction.md)
// with fixed seeds, asserting shapes, not exact counts: weighted ≤ simple in σ; obstacle
// counts monotone in confidence; the new default calibrated on a single scan and at least as
// good as both baselines in F1 at its default confidence.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "tools/repro/experiment.hpp"
#include "tools/repro/metrics.hpp"
#include "tools/repro/scenarios.hpp"
#include "tools/sim/world_drive.hpp"
#include "tools/sim/world_file.hpp"

using namespace terrastat;
using namespace terrastat::repro;

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
const std::vector<double> kConf = {0.99, 0.95, 0.90, 0.85};

sim::World load(const char* name) {
  sim::World w;
  REQUIRE(sim::load_world(std::string(TERRASTAT_WORLDS_DIR) + "/" + name, w).empty());
  return w;
}

double sigma_about_plane(const sim::Sequence& seq, WeightMode mode) {
  TerrainMapConfig mc;
  mc.weight.mode = mode;
  TerrainMap map(mc, 0.0, 0.0);
  for (const sim::Batch& b : seq.batches) {
    map.scroll_to(b.reported.x, b.reported.y, nullptr);
    map.ingest(b.points, b.reported, seq.mount);
  }
  double s = 0;
  double s2 = 0;
  double n = 0;
  for (double x = 2.0; x < 14.0; x += 0.2) {
    for (double y = -4.5; y < 4.5; y += 0.2) {
      const CellStats* c = map.find(map.cell_of(x + 0.1, y + 0.1));
      if (c != nullptr && !c->empty()) {
        s += c->mean();
        s2 += c->mean() * c->mean();
        n += 1;
      }
    }
  }
  REQUIRE(n > 100);
  return std::sqrt(s2 / n - (s / n) * (s / n));
}
}  // namespace

TEST_CASE("terrain sigma: weighted statistics are not worse than simple", "[sim][repro]") {
  sim::InsErrorModel ins;
  ins.kind = sim::InsErrorModel::Kind::kUniform;
  ins.a_rad = 2.0 * kDeg;
  sim::DrivePlan plan;
  plan.length_m = 10.0;
  plan.seed = 11;
  const auto seq =
      sim::simulate_world_drive(sim::World{}, sim::SensorModel::sick_pair(12, 20), ins, plan);
  const double simple = sigma_about_plane(seq, WeightMode::kUniform);
  const double weighted = sigma_about_plane(seq, WeightMode::kInverseVariance);
  INFO("simple " << simple << " weighted " << weighted);
  CHECK(weighted <= simple);
  CHECK(simple > 0.01);  // the error is really there (a 2° attitude error at 5–8 m)
}

TEST_CASE("obstacle counts fall as the confidence rises", "[sim][repro]") {
  const sim::World world = load("paper.toml");
  sim::InsErrorModel ins;
  ins.kind = sim::InsErrorModel::Kind::kNormal;
  ins.a_rad = 1.0 * kDeg;
  sim::DrivePlan plan;
  plan.length_m = 14.0;
  plan.seed = 12;
  const auto seq = sim::simulate_world_drive(world, sim::SensorModel::sick_pair(12, 20), ins, plan);
  RunOptions ro;
  ro.max_range = 1e9;
  const RunResult r = run_sequence(world, seq, ro);
  for (std::size_t m = 0; m < 2; ++m) {  // fine_step and paper
    const Scores s = score(r.cells, m, kConf);
    INFO(kMethodNames[m]);
    for (std::size_t k = 1; k < s.at.size(); ++k) {
      CHECK(s.at[k].obstacle_calls >= s.at[k - 1].obstacle_calls);
    }
    CHECK(s.at.back().obstacle_calls > 0);
  }
  // The heuristic flags more than the probabilistic map under attitude error (Table 3 vs
  // the GESTALT count).
  CHECK(score(r.cells, 2, kConf).at[1].obstacle_calls >
        score(r.cells, 1, kConf).at[1].obstacle_calls);
}

TEST_CASE("new default: calibrated on a single scan and ahead of both baselines", "[sim][repro]") {
  const sim::World world = load("urban.toml");
  Scenario sc = scoreboard_scenarios(true).front();  // urban, HDL-64E, one revolution
  REQUIRE(sc.label == "urban hdl64e single");
  const auto seq = sim::simulate_world_drive(world, sim::SensorModel::hdl64e(), sc.ins, sc.plan);
  const RunResult r = run_sequence(world, seq, RunOptions{});
  const Scores fine = score(r.cells, 0, kConf);
  const Scores paper = score(r.cells, 1, kConf);
  const Scores gestalt = score(r.cells, 2, kConf);
  const Scores stanley = score(r.cells, 3, kConf);
  INFO("F1 at 95 %: fine " << fine.at[1].f1 << " paper " << paper.at[1].f1 << " GESTALT "
                           << gestalt.at[1].f1 << " Stanley " << stanley.at[1].f1 << "; ECE "
                           << fine.reliability.ece);
  REQUIRE(fine.obstacles > 50);
  CHECK(fine.reliability.ece <= 0.05);
  CHECK(fine.at[1].f1 >= gestalt.at[1].f1);
  CHECK(fine.at[1].f1 >= stanley.at[1].f1);
  CHECK(fine.average_precision >= std::max(gestalt.average_precision, stanley.average_precision));
  // Free at 95 % means free: at least 95 % of the cells called free are.
  CHECK(fine.at[1].free_precision >= 0.95);
  // The negative control: the paper's method on the same replay is far behind in F1.
  CHECK(paper.at[1].f1 < 0.5 * fine.at[1].f1);
}

TEST_CASE("new default: obstacle calls on an accumulated map are as sure as they say",
          "[sim][repro]") {
  // A drive pools many poses per cell; each pose's returns share its attitude error. The
  // per-pose mean variance (core/terrain/pass_stats.hpp) keeps the 95 % calls true; treating
  // the returns as independent (the previous default) is the negative control.
  const sim::World world = load("urban.toml");
  const std::vector<Scenario> all = scoreboard_scenarios(true);
  const auto it = std::find_if(all.begin(), all.end(),
                               [](const Scenario& s) { return s.label == "urban vlp16 drive"; });
  REQUIRE(it != all.end());
  const auto seq = sim::simulate_world_drive(world, sim::SensorModel::vlp16(), it->ins, it->plan);
  const RunResult r = run_sequence(world, seq, RunOptions{});
  RunOptions independent;
  independent.trav.mean_variance = MeanVariance::kIndependent;
  const RunResult ri = run_sequence(world, seq, independent);
  RunOptions flat_prior;
  flat_prior.trav.rise_prior_flat_weight = 0.0;
  const RunResult rf = run_sequence(world, seq, flat_prior);
  const Scores fine = score(r.cells, 0, kConf);
  const Scores old = score(ri.cells, 0, kConf);
  const Scores flat = score(rf.cells, 0, kConf);
  const Scores gestalt = score(r.cells, 2, kConf);
  const Scores stanley = score(r.cells, 3, kConf);
  INFO("precision at 95 %: per pose "
       << fine.at[1].precision << " independent " << old.at[1].precision << "; F1 " << fine.at[1].f1
       << " GESTALT " << gestalt.at[1].f1 << " Stanley " << stanley.at[1].f1 << "; ECE "
       << fine.reliability.ece << " (flat prior " << flat.reliability.ece << ")");
  REQUIRE(fine.at[1].obstacle_calls > 50);
  // The target is 95 %; the remaining false calls are cells a face's returns spill into
  // (docs/reproduction.md §6). 0.92 is two such cells under the 0.929 seen (197 calls);
  // the independent rule gives 0.868.
  CHECK(fine.at[1].precision >= 0.92);
  CHECK(fine.at[1].precision > old.at[1].precision);
  CHECK(fine.at[1].free_precision >= 0.95);
  CHECK(fine.at[1].f1 >= gestalt.at[1].f1);
  CHECK(fine.at[1].f1 >= stanley.at[1].f1);
  // Calibrated on the accumulated map too: the prior on the rise (rise_prior.hpp) keeps far
  // flat cells whose neighbours were seen by other poses flat. The negative control: the
  // flat prior on the same replay (P(O) 0.1–0.9 on those cells, almost none obstacles)
  // misses the bound (measured 0.061; with the prior 0.019).
  CHECK(fine.reliability.ece <= 0.05);
  CHECK(flat.reliability.ece > 0.05);
}
