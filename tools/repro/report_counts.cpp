// Section 2 of `terrastat reproduce`: obstacle cells against confidence, without and with
// attitude error (paper §4.2.2, Tables 2–3, Fig. 28).
#include "tools/repro/report_context.hpp"

#include <cstdio>

#include "tools/repro/experiment.hpp"
#include "tools/repro/metrics.hpp"
#include "tools/sim/world_drive.hpp"

namespace terrastat::repro::report_detail {
namespace {

struct Err {
  const char* label;
  sim::InsErrorModel::Kind kind;
  double a;
  const char* paper;
  const char* paper_gestalt;
};

void counts_intro(Ctx& c) {
  c.md.f("## 2. Obstacle cells vs confidence (paper §4.2.2, Tables 2–3, Fig. 28)\n\n");
  c.md.f(
      "`tools/sim/worlds/paper.toml`: flat, two 1 m blocks; the 12°/20° lasers; a 30 m drive "
      "at 2 m/s; the 60 m × 60 m local map (0.2 m terrain cells, 0.4 m traversability cells, "
      "Δz_max = 0.35 m) at the end of the drive. Counts are cells called obstacle; *true* "
      "counts those that are obstacles by the simulator's ground truth.\n\n");
  c.md.f(
      "| roll/pitch error | method | 99 %% | 95 %% | 90 %% | 85 %% | true at 95 %% | truth "
      "obstacles seen |\n|---|---|---|---|---|---|---|---|\n");
}

void counts_row(Ctx& c, const sim::World& world, const sim::SensorModel& sensor, const Err& e) {
  sim::InsErrorModel ins;
  ins.kind = e.kind;
  ins.a_rad = e.a;
  sim::DrivePlan plan;
  plan.x0 = 0.0;
  plan.length_m = 30.0;
  plan.speed_mps = 2.0;
  plan.seed = 77;
  const sim::Sequence seq = sim::simulate_world_drive(world, sensor, ins, plan);
  RunOptions ro;
  ro.max_range = 1e9;  // the whole 60 m window
  const RunResult r = run_sequence(world, seq, ro);
  std::size_t truth = 0;
  for (const CellEval& ce : r.cells) {
    truth += ce.truth ? 1U : 0U;
  }
  c.md.f("| %s | paper (printed) | %s | | | | | |\n", e.label, e.paper);
  for (const std::size_t m : {std::size_t{1}, std::size_t{0}, std::size_t{2}}) {
    const Scores s = score(r.cells, m, kConf);
    for (std::size_t k = 1; k < s.at.size(); ++k) {
      c.counts_monotone = c.counts_monotone && s.at[k].obstacle_calls >= s.at[k - 1].obstacle_calls;
    }
    if (e.kind != sim::InsErrorModel::Kind::kNone) {
      (m == 1 ? c.paper_95_err : m == 2 ? c.gestalt_err : c.fine_95_err) = s.at[1].obstacle_calls;
      c.fine_95_err_true = m == 0 ? s.at[1].tp : c.fine_95_err_true;
    }
    c.md.f("| %s | %s | %zu | %zu | %zu | %zu | %zu | %zu |\n", e.label, kMethodNames[m],
           s.at[0].obstacle_calls, s.at[1].obstacle_calls, s.at[2].obstacle_calls,
           s.at[3].obstacle_calls, s.at[1].tp, truth);
    std::printf("counts %s %s: %zu %zu %zu %zu\n", e.label, kMethodNames[m], s.at[0].obstacle_calls,
                s.at[1].obstacle_calls, s.at[2].obstacle_calls, s.at[3].obstacle_calls);
  }
  c.md.f("| %s | GESTALT (paper's count) | %s | | | | | |\n", e.label, e.paper_gestalt);
}

}  // namespace

void experiment_counts(Ctx& c) {
  sim::World world;
  if (!c.world("paper.toml", world)) {
    return;
  }
  const sim::SensorModel sensor = sim::SensorModel::sick_pair(12.0, 20.0);
  counts_intro(c);
  const Err errs[] = {{"none", sim::InsErrorModel::Kind::kNone, 0.0, "33 / 85 / 132 / 172", "1278"},
                      {"normal σ = 1°", sim::InsErrorModel::Kind::kNormal, 1.0 * kDeg,
                       "1178 / 2317 / 3071 / 3646", "4178"}};
  for (const Err& e : errs) {
    counts_row(c, world, sensor, e);
  }
  c.md.f("\n");
}

}  // namespace terrastat::repro::report_detail
