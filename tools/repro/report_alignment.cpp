// Section 4 of `terrastat reproduce`: how a box's detection depends on where its edges
// fall on the grid.
#include "tools/repro/report_context.hpp"

#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "tools/repro/experiment.hpp"
#include "tools/repro/scenarios.hpp"
#include "tools/sim/world_drive.hpp"

namespace terrastat::repro::report_detail {
namespace {

// Edge cells of the box shifted by `shift`: [0] all with returns, [1] observed (a free
// 4-neighbour with returns); found at 95 %: [0..1] of all (fine_step, paper), [2..3] of the
// observed ones.
struct EdgeCounts {
  std::array<std::size_t, 2> edge{};
  std::array<std::size_t, 4> hit{};
};

EdgeCounts alignment_counts(double shift) {
  const Scenario base = scoreboard_scenarios(true).front();
  sim::Object box;
  box.kind = "box";
  box.cx = 6.0 + 1.5 + shift;
  box.cy = -1.6 + 1.5 + shift;
  box.sx = 3.0;
  box.sy = 3.0;
  box.z1 = 0.5;
  const sim::World world(sim::Ground{}, {box});
  sim::DrivePlan plan = base.plan;
  plan.length_m = 0.0;
  plan.revolutions = 1.0;
  plan.seed = 555;
  const sim::Sequence seq =
      sim::simulate_world_drive(world, sim::SensorModel::hdl64e(), base.ins, plan);
  const RunResult r = run_sequence(world, seq, RunOptions{});
  // Scored cells by position (0.4 m cells: centres on a 0.2 + 0.4 k lattice).
  auto key = [](double x, double y) {
    return std::make_pair(std::lround(x / 0.4 - 0.5), std::lround(y / 0.4 - 0.5));
  };
  std::map<std::pair<long, long>, const CellEval*> at;
  for (const CellEval& e : r.cells) {
    at[key(e.x, e.y)] = &e;
  }
  EdgeCounts n;
  for (const CellEval& e : r.cells) {
    if (!e.edge) {
      continue;
    }
    bool observed = false;
    const auto k = key(e.x, e.y);
    for (const auto& d : {std::make_pair(1L, 0L), std::make_pair(-1L, 0L), std::make_pair(0L, 1L),
                          std::make_pair(0L, -1L)}) {
      const auto it = at.find({k.first + d.first, k.second + d.second});
      observed = observed || (it != at.end() && !it->second->truth);
    }
    ++n.edge[0];
    n.edge[1] += observed ? 1U : 0U;
    for (std::size_t m = 0; m < 2; ++m) {
      const bool found = e.known[m] && e.p_obstacle[m] >= 0.95F;
      n.hit[m] += found ? 1U : 0U;
      n.hit[2 + m] += found && observed ? 1U : 0U;
    }
  }
  return n;
}

}  // namespace

void experiment_alignment(Ctx& c) {
  c.md.f("## 4. Where an edge falls on the grid\n\n");
  c.md.f(
      "A 0.5 m high, 3 m × 3 m box 6 m ahead of a standing HDL-64E (one revolution, the "
      "scoreboard's INS), its corner on the 0.4 m grid and shifted by 0.1 and 0.2 m. Edge "
      "cells: truth obstacle cells with a free 4-neighbour, seen by the lidar (they have "
      "returns); *observed*: those whose free neighbour has returns too, so that the step "
      "itself was seen; found: obstacle at 95 %%.\n\n| shift | edge cells | fine_step found "
      "| paper found | observed edges | fine_step found | paper found |\n"
      "|---|---|---|---|---|---|---|\n");
  for (const double shift : {0.0, 0.1, 0.2}) {
    const EdgeCounts k = alignment_counts(shift);
    const double n = k.edge[0] > 0 ? static_cast<double>(k.edge[0]) : 1.0;
    const double no = k.edge[1] > 0 ? static_cast<double>(k.edge[1]) : 1.0;
    c.md.f(
        "| %.1f m | %zu | %zu (%.0f %%) | %zu (%.0f %%) | %zu | %zu (%.0f %%) | %zu (%.0f %%) |\n",
        shift, k.edge[0], k.hit[0], 100.0 * static_cast<double>(k.hit[0]) / n, k.hit[1],
        100.0 * static_cast<double>(k.hit[1]) / n, k.edge[1], k.hit[2],
        100.0 * static_cast<double>(k.hit[2]) / no, k.hit[3],
        100.0 * static_cast<double>(k.hit[3]) / no);
  }
  c.md.f(
      "\nThe edge cells that are not observed are on the box's far side and the far part of "
      "its north or south side, where the ground beyond the top lies in the box's shadow "
      "(3.7 m long at 9 m): there the lidar sees a flat top and nothing beyond, so no step "
      "test can find the edge. Which of them have returns at all depends on the shift (the "
      "top is sampled in rings: unshifted, the top's last 0.2 m strip in the cell at "
      "8.8–9.2 m holds none and the cell is not scored; shifted 0.2 m, the top fills that "
      "cell and it is), which is what moved the first measure.\n\n");
}

}  // namespace terrastat::repro::report_detail
