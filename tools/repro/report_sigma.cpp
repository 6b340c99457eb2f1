// Section 1 of `terrastat reproduce`: the terrain map σ from the true ground plane, simple
// against weighted (paper §4.2.1, Figs. 21–23).
#include "tools/repro/report_context.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/terrain/terrain_map.hpp"
#include "tools/sim/world_drive.hpp"

namespace terrastat::repro::report_detail {
namespace {

struct SigmaResult {
  double sd = 0.0;
  double rms = 0.0;
  std::size_t cells = 0;
};

// The cells both lasers hit (from one map per laser), |y| <= 10 m: the paper's overlap.
SigmaResult terrain_sigma(const sim::Sequence& seq, WeightMode mode) {
  TerrainMapConfig mc;
  mc.weight.mode = mode;
  const double x0 = seq.batches.front().reported.x;
  TerrainMap map(mc, x0, 0.0);
  std::array<TerrainMap, 2> per_laser = {TerrainMap(mc, x0, 0.0), TerrainMap(mc, x0, 0.0)};
  std::vector<LidarPoint> part;
  std::vector<std::array<double, 2>> both;
  for (const sim::Batch& b : seq.batches) {
    map.scroll_to(b.reported.x, b.reported.y, nullptr);
    map.ingest(b.points, b.reported, seq.mount);
    for (std::size_t k = 0; k < 2; ++k) {
      part.clear();
      for (const LidarPoint& p : b.points) {
        if (p.laser == k) {
          part.push_back(p);
        }
      }
      per_laser[k].scroll_to(b.reported.x, b.reported.y, nullptr);
      per_laser[k].ingest(part, b.reported, seq.mount);
    }
  }
  double s = 0.0;
  double s2 = 0.0;
  SigmaResult r;
  const RingWindow& w = map.window();
  for (std::int32_t ly = 0; ly < w.ny(); ++ly) {
    for (std::int32_t lx = 0; lx < w.nx(); ++lx) {
      const CellIndex g{w.origin().x + lx, w.origin().y + ly};
      const CellStats* c = map.find(g);
      const CellStats* a = per_laser[0].find(g);
      const CellStats* b = per_laser[1].find(g);
      const double y = (g.y + 0.5) * mc.resolution_m;
      if (c == nullptr || c->empty() || a == nullptr || a->empty() || b == nullptr || b->empty() ||
          std::fabs(y) > 10.0) {
        continue;
      }
      const double e = c->mean();  // the true ground is z = 0
      s += e;
      s2 += e * e;
      ++r.cells;
    }
  }
  if (r.cells > 1) {
    const double n = static_cast<double>(r.cells);
    r.rms = std::sqrt(s2 / n);
    r.sd = std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)));
  }
  return r;
}

}  // namespace

void experiment_sigma(Ctx& c) {
  struct Setup {
    const char* sensor;
    double a_deg;
    double paper_simple;
    double paper_weighted;
  };
  const Setup setups[] = {{"sick_12_20", 1.0, 36.1, 34.9},
                          {"sick_12_20", 2.0, 86.1, 83.1},
                          {"sick_3.8_20", 1.0, 70.7, 59.5}};
  const sim::World flat;
  c.md.f("## 1. Terrain map σ from the true ground plane (paper §4.2.1, Figs. 21–23)\n\n");
  c.md.f(
      "Flat world, the two fixed lasers 1.7 m up, a 40 m drive at 2 m/s, roll and pitch "
      "errors each uniform in [0, a] per scan (as printed), the INS reporting a/√12. Cells "
      "that both lasers hit, within 10 m of the path (the overlap; a cell counts once it has "
      "a return of each laser); σ is the standard deviation "
      "of the cell means about the true plane (RMS in brackets: the uniform error's mean "
      "a/2 is a bias). *simple* = `uniform` weights, *eq. 5* = the paper's weights, "
      "*weighted* = the default inverse-variance weights.\n\n");
  c.md.f(
      "| set-up | paper simple / weighted (mm) | simple | eq. 5 | weighted | cells | weighted ≤ "
      "simple |\n|---|---|---|---|---|---|---|\n");
  std::uint64_t seed = 4021;
  for (const Setup& s : setups) {
    sim::SensorModel sensor;
    sim::SensorModel::by_name(s.sensor, sensor);
    sim::InsErrorModel ins;
    ins.kind = sim::InsErrorModel::Kind::kUniform;
    ins.a_rad = s.a_deg * kDeg;
    sim::DrivePlan plan;
    plan.length_m = 40.0;
    plan.speed_mps = 2.0;
    plan.seed = seed++;
    const sim::Sequence seq = sim::simulate_world_drive(flat, sensor, ins, plan);
    const SigmaResult u = terrain_sigma(seq, WeightMode::kUniform);
    const SigmaResult e5 = terrain_sigma(seq, WeightMode::kPaperEq5);
    const SigmaResult w = terrain_sigma(seq, WeightMode::kInverseVariance);
    c.md.f(
        "| %s, [0, %.0f°] | %.1f / %.1f | %.1f (%.1f) | %.1f (%.1f) | %.1f (%.1f) | %zu | %s |\n",
        sensor.name.c_str(), s.a_deg, s.paper_simple, s.paper_weighted, 1e3 * u.sd, 1e3 * u.rms,
        1e3 * e5.sd, 1e3 * e5.rms, 1e3 * w.sd, 1e3 * w.rms, w.cells,
        w.sd <= u.sd ? "yes" : "**no**");
    c.weighted_le_simple = c.weighted_le_simple && w.sd <= u.sd;
    c.best_sigma_gain_mm = std::max(c.best_sigma_gain_mm, 1e3 * (u.sd - w.sd));
    c.sigma_rows.push_back({1e3 * u.sd, 1e3 * w.sd, s.paper_simple - s.paper_weighted});
    std::printf("sigma %s a=%.0f: simple %.1f eq5 %.1f weighted %.1f mm\n", sensor.name.c_str(),
                s.a_deg, 1e3 * u.sd, 1e3 * e5.sd, 1e3 * w.sd);
  }
  c.md.f("\n");
}

}  // namespace terrastat::repro::report_detail
