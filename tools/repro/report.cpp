#include "tools/repro/report.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "tools/repro/experiment.hpp"
#include "tools/repro/metrics.hpp"
#include "tools/repro/scenarios.hpp"
#include "tools/sim/world_file.hpp"

namespace terrastat::repro {

std::string reproduce(const ReportOptions& o) {
  const std::vector<double> conf = {0.99, 0.95, 0.90, 0.85};
  for (const Scenario& sc : scoreboard_scenarios(o.quick)) {
    sim::World world;
    if (std::string e = sim::load_world(o.worlds_dir + "/" + sc.world, world); !e.empty()) {
      return e;
    }
    sim::SensorModel sensor;
    if (!sim::SensorModel::by_name(sc.sensor, sensor)) {
      return "unknown sensor " + sc.sensor;
    }
    const sim::Sequence seq = sim::simulate_world_drive(world, sensor, sc.ins, sc.plan);
    RunOptions ro;
    if (const char* v = std::getenv("TS_K"))
      ro.trav.relief_sigmas = std::atof(v);
    if (const char* v = std::getenv("TS_CORR"))
      ro.trav.returns_correlated = std::atoi(v) != 0;
    if (const char* v = std::getenv("TS_M"))
      ro.trav.fine_margin_cells = std::atoi(v);
    if (const char* v = std::getenv("TS_KAPPA"))
      ro.trav.noise_spread_factor = std::atof(v);
    const RunResult r = run_sequence(world, seq, ro);
    std::printf("%s: %zu cells, %llu returns\n", sc.label.c_str(), r.cells.size(),
                static_cast<unsigned long long>(r.returns));
    if (std::getenv("TS_DEBUG") != nullptr) {
      std::size_t fp_near = 0, fp_far = 0, fn_edge = 0, fn_inner = 0;
      double rel_sum = 0;
      for (const CellEval& c : r.cells) {
        const bool ob = c.known[0] && c.p_obstacle[0] >= 0.95F;
        if (ob && !c.truth) {
          bool near = false;
          for (const CellEval& d : r.cells) {
            if (d.truth && std::fabs(d.x - c.x) < 0.5 && std::fabs(d.y - c.y) < 0.5)
              near = true;
          }
          (near ? fp_near : fp_far)++;
          rel_sum += c.relief;
          if (!near)
            std::printf("    fp far at %.1f %.1f relief %.2f p %.3f r %.1f\n", c.x, c.y, c.relief,
                        c.p_obstacle[0], c.range);
        }
        if (c.truth && !ob)
          (c.edge ? fn_edge : fn_inner)++;
      }
      std::printf("  debug: fp near %zu far %zu mean relief %.2f; fn edge %zu inner %zu\n", fp_near,
                  fp_far, rel_sum / double(fp_near + fp_far + 1), fn_edge, fn_inner);
    }
    for (std::size_t m = 0; m < kMethods; ++m) {
      const Scores s = score(r.cells, m, conf);
      std::printf("  %-24s obst %4zu AP %.3f ECE %.3f |", kMethodNames[m], s.obstacles,
                  s.average_precision, s.reliability.ece);
      for (const AtConfidence& a : s.at) {
        std::printf(" %.2f: P %.2f R %.2f F %.2f fp %.3f unk %.2f |", a.confidence, a.precision,
                    a.recall, a.f1, a.free_precision, a.fraction_unknown);
      }
      std::printf("\n");
    }
  }
  return {};
}

}  // namespace terrastat::repro
