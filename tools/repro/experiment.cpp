#include "tools/repro/experiment.hpp"

#include <cmath>

#include "core/trav/gestalt.hpp"
#include "core/trav/stanley.hpp"
#include "core/trav/stanley_feed.hpp"
#include "core/trav/trav_grid.hpp"
#include "tools/render/trav_render.hpp"

namespace terrastat::repro {

RunResult run_sequence(const sim::World& world, const sim::Sequence& seq, const RunOptions& o) {
  RunResult out;
  if (seq.batches.empty()) {
    return out;
  }
  const Pose start = seq.batches.front().reported;
  TerrainMap map(o.map, start.x, start.y);
  const double cell = o.map.resolution_m * o.map.block_cells;
  StanleyConfig sc;
  ReturnStore store(map.block_window().nx(), map.block_window().ny(), map.block_window().origin(),
                    cell, sc);
  StanleyFeed feed(store);
  TimeNs last = 0;
  for (const sim::Batch& b : seq.batches) {
    map.scroll_to(b.reported.x, b.reported.y, nullptr);
    store.follow(map.block_window().origin());
    out.returns += map.ingest(b.points, b.reported, seq.mount, &feed).accepted;
    last = b.truth.t_ns;
    ++out.batches;
  }
  TravConfig fine = o.trav;
  fine.method = TravMethod::kFineStep;
  TravConfig paper = o.trav;
  paper.method = TravMethod::kPaper;
  TravGrid g_fine(map, fine);
  TravGrid g_paper(map, paper);
  g_fine.recompute_all(map, nullptr);
  g_paper.recompute_all(map, nullptr);
  GestaltConfig gc;
  gc.dz_max_m = o.trav.dz_max_m;
  GestaltAnalysis gestalt(map, gc);
  gestalt.run(map);
  StanleyAnalysis stanley(store, sc);
  stanley.run(store, last);
  const std::array<const TravLayer*, kMethods> layers = {&g_fine.layer(), &g_paper.layer(),
                                                         &gestalt.layer(), &stanley.layer()};
  if (o.render_px > 0) {
    for (std::size_t m = 0; m < kMethods; ++m) {
      out.trinary[m] = render::render_trinary(*layers[m], 0.95, o.render_px);
    }
  }
  const Pose end = seq.batches.back().truth;
  const RingWindow& w = map.block_window();
  // Truth for the whole window first (the edge flag reads neighbours).
  std::vector<std::int8_t> truth(w.cell_count(), -1);
  auto truth_at = [&](CellIndex g) -> int {
    if (!w.contains(g)) {
      return -1;
    }
    std::int8_t& t = truth[w.slot(g)];
    if (t < 0) {
      t = sim::truth_cell(world, g.x * cell, g.y * cell, cell, o.truth).obstacle ? 1 : 0;
    }
    return t;
  };
  for (std::int32_t ly = 0; ly < w.ny(); ++ly) {
    for (std::int32_t lx = 0; lx < w.nx(); ++lx) {
      const CellIndex g{w.origin().x + lx, w.origin().y + ly};
      const TravCell* pc = g_paper.layer().find(g);
      if (pc == nullptr || pc->returns == 0) {
        continue;  // no data: no method can say anything
      }
      CellEval e;
      e.x = (g.x + 0.5) * cell;
      e.y = (g.y + 0.5) * cell;
      e.range = std::sqrt((e.x - end.x) * (e.x - end.x) + (e.y - end.y) * (e.y - end.y));
      if (e.range > o.max_range) {
        continue;
      }
      const sim::TruthCell t = sim::truth_cell(world, g.x * cell, g.y * cell, cell, o.truth);
      e.truth = t.obstacle;
      e.relief = t.relief_m;
      if (e.truth) {
        for (const CellIndex d :
             {CellIndex{1, 0}, CellIndex{-1, 0}, CellIndex{0, 1}, CellIndex{0, -1}}) {
          e.edge = e.edge || truth_at(CellIndex{g.x + d.x, g.y + d.y}) == 0;
        }
      }
      for (std::size_t m = 0; m < kMethods; ++m) {
        const TravCell* c = layers[m]->find(g);
        e.known[m] = c != nullptr && c->known();
        e.p_obstacle[m] = e.known[m] ? c->p_obstacle : 0.0F;
        e.p_flat[m] = e.known[m] ? c->p_flat : 0.0F;
      }
      out.cells.push_back(e);
    }
  }
  return out;
}

}  // namespace terrastat::repro
