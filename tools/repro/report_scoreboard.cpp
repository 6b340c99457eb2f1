// Section 3 of `terrastat reproduce`: the four detectors on the same replays, by scenario
// and range band, with precision/recall and reliability figures.
#include "tools/repro/report_context.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "tools/repro/experiment.hpp"
#include "tools/repro/metrics.hpp"
#include "tools/repro/plot.hpp"
#include "tools/repro/scenarios.hpp"
#include "tools/sim/world_drive.hpp"

namespace terrastat::repro::report_detail {
namespace {

void pr_plot(Ctx& c, const std::vector<CellEval>& cells, const std::string& name) {
  Plot p(420, 320, 0.0, 1.0, 0.0, 1.0, 0.2, 0.2);
  for (std::size_t m = 0; m < kMethods; ++m) {
    const Scores s = score(cells, m, kConf);
    p.line(s.pr_curve, kPalette[m]);
    for (const AtConfidence& a : s.at) {
      if (a.confidence == 0.95) {
        p.marker(a.recall, a.precision, kPalette[m], 5);
      }
    }
    p.legend(static_cast<int>(m), kPalette[m]);
  }
  c.images.emplace_back(name, p.image());
}

void reliability_plot(Ctx& c, const std::vector<CellEval>& cells, const std::string& name) {
  Plot p(420, 320, 0.0, 1.0, 0.0, 1.0, 0.2, 0.2);
  p.line({{0.0, 0.0}, {1.0, 1.0}}, render::Rgb{160, 160, 160}, 1);
  for (std::size_t m = 0; m < 2; ++m) {
    const Scores s = score(cells, m, kConf);
    std::vector<std::array<double, 2>> pts;
    for (std::size_t b = 0; b < 10; ++b) {
      if (s.reliability.count[b] > 0) {
        pts.push_back({s.reliability.mean_p[b], s.reliability.frac_obstacle[b]});
        p.marker(s.reliability.mean_p[b], s.reliability.frac_obstacle[b], kPalette[m], 4);
      }
    }
    p.line(pts, kPalette[m]);
    p.legend(static_cast<int>(m), kPalette[m]);
  }
  c.images.emplace_back(name, p.image());
}

void band_table(Ctx& c, const std::vector<CellEval>& cells, const char* title) {
  c.md.f("**%s**\n\n", title);
  c.md.f(
      "| range | method | cells / obstacles | F1 99 / 95 / 90 / 85 %% | precision at 95 %% | "
      "recall at 95 %% | free correct at 95 %% | unknown at 95 %% | AP | ECE |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n");
  const double bands[4][2] = {{0, 10}, {10, 20}, {20, 30}, {0, 30}};
  for (const auto& b : bands) {
    for (std::size_t m = 0; m < kMethods; ++m) {
      const Scores s = score(cells, m, kConf, b[0], b[1]);
      c.md.f(
          "| %.0f–%.0f m | %s | %zu / %zu | %.2f / %.2f / %.2f / %.2f | %.3f | %.3f | %.4f | "
          "%.2f | %.3f | %.3f |\n",
          b[0], b[1], kMethodNames[m], s.cells, s.obstacles, s.at[0].f1, s.at[1].f1, s.at[2].f1,
          s.at[3].f1, s.at[1].precision, s.at[1].recall, s.at[1].free_precision,
          s.at[1].fraction_unknown, s.average_precision, s.reliability.ece);
    }
  }
  c.md.f("\n");
}

void calibration_table(Ctx& c, const std::vector<CellEval>& cells) {
  c.md.f(
      "Calibration of the new default on all scored cells: of the cells with P(O) ≥ p, the "
      "fraction that are obstacles (it must be at least p), and the reliability diagram's "
      "bins (mean P(O) → observed fraction, cells).\n\n| p | 0.5 | 0.6 | 0.7 | 0.8 | 0.9 | "
      "0.95 | 0.99 |\n|---|---|---|---|---|---|---|---|\n| fraction obstacles |");
  for (const double p : {0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.99}) {
    std::size_t n = 0;
    std::size_t t = 0;
    for (const CellEval& e : cells) {
      if (e.known[0] && static_cast<double>(e.p_obstacle[0]) >= p) {
        ++n;
        t += e.truth ? 1U : 0U;
      }
    }
    c.md.f(" %.3f (%zu) |", n > 0 ? static_cast<double>(t) / static_cast<double>(n) : 1.0, n);
  }
  const Scores s = score(cells, 0, kConf);
  c.md.f("\n\n| bin | ");
  for (std::size_t b = 0; b < 10; ++b) {
    c.md.f("%.1f–%.1f | ", static_cast<double>(b) / 10.0, static_cast<double>(b + 1) / 10.0);
  }
  c.md.f("\n|---|---|---|---|---|---|---|---|---|---|---|\n| mean P(O) → fraction (cells) | ");
  for (std::size_t b = 0; b < 10; ++b) {
    c.md.f("%.2f → %.2f (%zu) | ", s.reliability.mean_p[b], s.reliability.frac_obstacle[b],
           s.reliability.count[b]);
  }
  c.md.f("\n\nExpected calibration error: **%.3f** (target ≤ 0.05).\n\n", s.reliability.ece);
}

void scoreboard_intro(Ctx& c) {
  c.md.f("## 3. Scoreboard: four detectors on the same replays\n\n");
  c.md.f(
      "Worlds `urban.toml` (kerbs of 0.15 and 0.4 m, building faces, parked vehicles, poles, a "
      "sign, a crate off the grid, a 0.5 m box, a low wall, a ditch) and `vegetated.toml` "
      "(rough ground, berms, bushes and a hedge (porous), trunks under canopies, a log, "
      "rocks); VLP-16, HDL-32E and HDL-64E (1.73 m); INS attitude noise normal σ = 0.3° per "
      "sector with a 0.02°/√s bias random walk (reported σ 0.3°); *single* = one revolution "
      "standing, *drive* = an 8 m drive at 4 m/s (accumulated). Every method reads the same "
      "terrain map; Stanley's store is fed by the map's accepted-return hook. Cells scored: "
      "those with returns, within 30 m of the vehicle's last position; truth by the step "
      "definition (tools/sim/ground_truth.hpp). Trinary at c: obstacle where P(O) ≥ c, free "
      "where P(T) ≥ c, else unknown (an unknown obstacle cell is a miss). AP ranks by P(O) "
      "(unknown last). Confidence default 95 %%.\n\n");
  c.md.f(
      "| scenario | cells / obstacles | F1 at 95 %%: fine_step / paper / GESTALT / Stanley | AP "
      "| ECE fine_step | unknown at 95 %% fine_step |\n|---|---|---|---|---|---|\n");
}

// One scenario: its row, and its cells into the pool.
bool scoreboard_row(Ctx& c, const Scenario& sc, std::vector<CellEval>& single,
                    std::vector<CellEval>& drive) {
  sim::World world;
  if (!c.world(sc.world, world)) {
    return false;
  }
  sim::SensorModel sensor;
  sim::SensorModel::by_name(sc.sensor, sensor);
  const sim::Sequence seq = sim::simulate_world_drive(world, sensor, sc.ins, sc.plan);
  RunOptions ro;
  const bool pictures = sc.label == "urban hdl64e single";
  ro.render_px = pictures ? 3 : 0;
  RunResult r = run_sequence(world, seq, ro);
  if (pictures) {
    c.images.emplace_back("repro-urban-fine_step.png", r.trinary[0]);
    c.images.emplace_back("repro-urban-paper.png", r.trinary[1]);
  }
  std::array<Scores, kMethods> s;
  for (std::size_t m = 0; m < kMethods; ++m) {
    s[m] = score(r.cells, m, kConf);
  }
  const bool f1 = s[0].at[1].f1 >= std::max(s[2].at[1].f1, s[3].at[1].f1);
  const bool ap =
      s[0].average_precision >= std::max(s[2].average_precision, s[3].average_precision);
  c.wins_f1 += f1 ? 1 : 0;
  c.wins_ap += ap ? 1 : 0;
  ++c.scenarios;
  c.md.f(
      "| %s | %zu / %zu | %s%.2f%s / %.2f / %.2f / %.2f | %.2f / %.2f / %.2f / %.2f | %.3f "
      "| %.2f |\n",
      sc.label.c_str(), s[0].cells, s[0].obstacles, f1 ? "**" : "", s[0].at[1].f1, f1 ? "**" : "",
      s[1].at[1].f1, s[2].at[1].f1, s[3].at[1].f1, s[0].average_precision, s[1].average_precision,
      s[2].average_precision, s[3].average_precision, s[0].reliability.ece,
      s[0].at[1].fraction_unknown);
  std::printf("score %-26s F1@95 %.2f %.2f %.2f %.2f AP %.2f %.2f %.2f %.2f ECE %.3f\n",
              sc.label.c_str(), s[0].at[1].f1, s[1].at[1].f1, s[2].at[1].f1, s[3].at[1].f1,
              s[0].average_precision, s[1].average_precision, s[2].average_precision,
              s[3].average_precision, s[0].reliability.ece);
  auto& pool = sc.plan.length_m > 0.0 ? drive : single;
  pool.insert(pool.end(), r.cells.begin(), r.cells.end());
  return true;
}

// fine_step's false calls at 95 %: how many, how many beside a true obstacle, how many sure.
std::array<std::size_t, 3> false_calls(const std::vector<CellEval>& cells) {
  std::array<std::size_t, 3> n{};
  for (const CellEval& e : cells) {
    if (e.known[0] && !e.truth && static_cast<double>(e.p_obstacle[0]) >= 0.95) {
      ++n[0];
      n[1] += e.near_obstacle ? 1U : 0U;
      n[2] += e.p_obstacle[0] > 0.999F ? 1U : 0U;
    }
  }
  return n;
}

void scoreboard_summary(Ctx& c, const std::vector<CellEval>& single,
                        const std::vector<CellEval>& drive) {
  c.false95_single = false_calls(single);
  c.false95_drive = false_calls(drive);
  {
    const Scores ss = score(single, 0, kConf);
    c.ece_single = ss.reliability.ece;
    c.prec95_single = ss.at[1].precision;
    c.free95_single = ss.at[1].free_precision;
    c.unknown95_single = ss.at[1].fraction_unknown;
    c.recall95_single = ss.at[1].recall;
    c.flat_prior_ece_single = score(with_flat_prior(single), 0, kConf).reliability.ece;
    const Scores ns = score(without_face_rule(single), 0, kConf);
    c.no_claim_prec95_single = ns.at[1].precision;
    c.no_claim_recall95_single = ns.at[1].recall;
    if (!drive.empty()) {
      const Scores sd = score(drive, 0, kConf);
      c.ece_drive = sd.reliability.ece;
      c.prec95_drive = sd.at[1].precision;
      c.free95_drive = sd.at[1].free_precision;
      c.unknown95_drive = sd.at[1].fraction_unknown;
      const Scores fd = score(with_flat_prior(drive), 0, kConf);
      c.flat_prior_ece_drive = fd.reliability.ece;
      c.flat_prior_unknown95_drive = fd.at[1].fraction_unknown;
      c.flat_prior_prec95_drive = fd.at[1].precision;
      c.recall95_drive = sd.at[1].recall;
      const Scores nd = score(without_face_rule(drive), 0, kConf);
      c.no_claim_prec95_drive = nd.at[1].precision;
      c.no_claim_recall95_drive = nd.at[1].recall;
    }
  }
  c.md.f(
      "\nThe new default has the best F1 at 95 %% (bold) against both baselines in %d of %d "
      "scenarios and the best average precision in %d of %d.\n\n",
      c.wins_f1, c.scenarios, c.wins_ap, c.scenarios);
  band_table(c, single, "Single scans, pooled over worlds and sensors, by range band");
  if (!drive.empty()) {
    band_table(c, drive, "Accumulated (drives), pooled, by range band");
  }
  std::vector<CellEval> all = single;
  all.insert(all.end(), drive.begin(), drive.end());
  calibration_table(c, all);
}

void scoreboard_figures(Ctx& c, const std::vector<CellEval>& single,
                        const std::vector<CellEval>& drive) {
  std::vector<CellEval> all = single;
  all.insert(all.end(), drive.begin(), drive.end());
  pr_plot(c, single, "repro-pr-single.png");
  if (!drive.empty()) {
    pr_plot(c, drive, "repro-pr-drive.png");
  }
  reliability_plot(c, all, "repro-reliability.png");
  c.md.f(
      "![precision/recall, single scans](img/repro-pr-single.png) "
      "![precision/recall, drives](img/repro-pr-drive.png)\n\n"
      "Precision (up) against recall (right) as the P(O) threshold falls, pooled: single scans "
      "(left), drives (right). 1 fine_step, 2 paper, 3 GESTALT (one point: it is binary), 4 "
      "Stanley; the dot on each curve is its 95 %% trinary call.\n\n"
      "![reliability](img/repro-reliability.png)\n\n"
      "Reliability diagram (all scored cells): observed fraction of obstacles (up) against "
      "mean P(O) in 10 bins (right); 1 fine_step, 2 paper; grey: perfect calibration.\n\n"
      "![fine_step](img/repro-urban-fine_step.png) ![paper](img/repro-urban-paper.png)\n\n"
      "Urban world, one HDL-64E revolution, trinary at 95 %% (red obstacle, light free, grey "
      "unknown), north up: left the new default, right the paper's method.\n\n");
}

}  // namespace

void experiment_scoreboard(Ctx& c) {
  scoreboard_intro(c);
  std::vector<CellEval> single;
  std::vector<CellEval> drive;
  for (const Scenario& sc : scoreboard_scenarios(c.o.quick)) {
    if (!scoreboard_row(c, sc, single, drive)) {
      return;
    }
  }
  scoreboard_summary(c, single, drive);
  scoreboard_figures(c, single, drive);
}

}  // namespace terrastat::repro::report_detail
