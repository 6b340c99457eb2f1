#include "tools/repro/prior_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/terrain/terrain_map.hpp"
#include "core/trav/grid/trav_grid.hpp"
#include "core/trav/step/rise_prior.hpp"
#include "tools/repro/experiment.hpp"
#include "tools/repro/scenarios.hpp"
#include "tools/sim/ground_truth.hpp"
#include "tools/sim/world_drive.hpp"
#include "tools/sim/world_file.hpp"

namespace terrastat::repro {
namespace {

struct Sample {
  double e = 0.0;  // deciding rise, m
  double v = 0.0;  // its variance, m²
  bool truth = false;
};

// The scored cells of one training run, as run_sequence scores them.
void collect(const sim::World& world, const Scenario& sc, std::vector<Sample>& out) {
  sim::SensorModel sensor;
  sim::SensorModel::by_name(sc.sensor, sensor);
  const sim::Sequence seq = sim::simulate_world_drive(world, sensor, sc.ins, sc.plan);
  if (seq.batches.empty()) {
    return;
  }
  const RunOptions o;
  TerrainMap map(o.map, seq.batches.front().reported.x, seq.batches.front().reported.y);
  for (const sim::Batch& b : seq.batches) {
    map.scroll_to(b.reported.x, b.reported.y, nullptr);
    map.ingest(b.points, b.reported, seq.mount, nullptr);
  }
  TravConfig tc = o.trav;
  tc.method = TravMethod::kFineStep;
  tc.rise_prior_flat_weight = 0.0;
  TravGrid grid(map, tc);
  grid.recompute_all(map, nullptr);
  const Pose end = seq.batches.back().truth;
  const RingWindow& w = map.block_window();
  const double cell = o.map.resolution_m * o.map.block_cells;
  for (std::int32_t ly = 0; ly < w.ny(); ++ly) {
    for (std::int32_t lx = 0; lx < w.nx(); ++lx) {
      const CellIndex g{w.origin().x + lx, w.origin().y + ly};
      const TravCell* c = grid.layer().find(g);
      if (c == nullptr || c->returns == 0 || !c->known()) {
        continue;
      }
      const double x = (g.x + 0.5) * cell - end.x;
      const double y = (g.y + 0.5) * cell - end.y;
      if (std::sqrt(x * x + y * y) > o.max_range) {
        continue;
      }
      const bool t = sim::truth_cell(world, g.x * cell, g.y * cell, cell, o.truth).obstacle;
      out.push_back({c->dz_m, c->sigma2_m2, t});
    }
  }
}

PriorFitRow score_weight(const std::vector<Sample>& samples, const TravConfig& base, double w) {
  PriorFitRow r;
  r.weight = w;
  std::array<double, 10> count{};
  std::array<double, 10> sum_p{};
  std::array<double, 10> sum_t{};
  std::size_t unknown = 0;
  TravConfig c = base;
  c.rise_prior_flat_weight = w;
  for (const Sample& s : samples) {
    const StepTail p = rise_decision(s.e, s.v, c);
    // As the grid stores them: float.
    const auto po = static_cast<double>(static_cast<float>(p.p_obstacle));
    const auto pt = static_cast<double>(static_cast<float>(p.p_flat));
    r.log_loss -= std::log(std::clamp(s.truth ? po : 1.0 - po, 1e-6, 1.0));
    const auto b = static_cast<std::size_t>(std::min(9.0, std::floor(po * 10.0)));
    count[b] += 1.0;
    sum_p[b] += po;
    sum_t[b] += s.truth ? 1.0 : 0.0;
    unknown += po < c.confidence && pt < c.confidence ? 1U : 0U;
  }
  const auto n = static_cast<double>(samples.size());
  if (n > 0.0) {
    r.log_loss /= n;
    for (std::size_t b = 0; b < count.size(); ++b) {
      if (count[b] > 0.0) {
        r.ece += count[b] / n * std::fabs(sum_p[b] / count[b] - sum_t[b] / count[b]);
      }
    }
    r.unknown95 = static_cast<double>(unknown) / n;
  }
  return r;
}

}  // namespace

PriorFit fit_rise_prior(const std::string& worlds_dir, const TravConfig& base,
                        std::span<const double> weights) {
  PriorFit fit;
  std::vector<Sample> samples;
  for (Scenario sc : scoreboard_scenarios(false)) {
    sc.plan.seed += kTrainingSeedOffset;
    sim::World world;
    if (std::string e = sim::load_world(worlds_dir + "/" + sc.world, world); !e.empty()) {
      fit.error = e;
      return fit;
    }
    collect(world, sc, samples);
  }
  fit.cells = samples.size();
  double best = std::numeric_limits<double>::infinity();
  for (const double w : weights) {
    fit.rows.push_back(score_weight(samples, base, w));
    if (fit.rows.back().log_loss < best) {
      best = fit.rows.back().log_loss;
      fit.best_weight = w;
    }
  }
  return fit;
}

}  // namespace terrastat::repro
