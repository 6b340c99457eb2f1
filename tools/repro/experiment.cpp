#include "tools/repro/experiment.hpp"

#include <cmath>
#include <functional>

#include "core/trav/baselines/gestalt.hpp"
#include "core/trav/baselines/stanley.hpp"
#include "core/trav/baselines/stanley_feed.hpp"
#include "core/trav/grid/trav_grid.hpp"
#include "tools/render/trav_render.hpp"

namespace terrastat::repro {

namespace {

// One scored cell: truth (and whether it is on an obstacle's edge) and every method's call.
CellEval evaluate_cell(const sim::World& world, CellIndex g, double cell, const Pose& end,
                       const RunOptions& o, const std::array<const TravLayer*, kMethods>& layers,
                       const TravLayer& flat_prior, const TravLayer& no_claim,
                       const std::function<int(CellIndex)>& truth_at) {
  CellEval e;
  e.x = (g.x + 0.5) * cell;
  e.y = (g.y + 0.5) * cell;
  e.range = std::sqrt((e.x - end.x) * (e.x - end.x) + (e.y - end.y) * (e.y - end.y));
  const sim::TruthCell t = sim::truth_cell(world, g.x * cell, g.y * cell, cell, o.truth);
  e.truth = t.obstacle;
  e.relief = t.relief_m;
  if (e.truth) {
    for (const CellIndex d :
         {CellIndex{1, 0}, CellIndex{-1, 0}, CellIndex{0, 1}, CellIndex{0, -1}}) {
      e.edge = e.edge || truth_at(CellIndex{g.x + d.x, g.y + d.y}) == 0;
    }
  } else {
    for (std::int32_t dy = -1; dy <= 1; ++dy) {
      for (std::int32_t dx = -1; dx <= 1; ++dx) {
        e.near_obstacle = e.near_obstacle || truth_at(CellIndex{g.x + dx, g.y + dy}) == 1;
      }
    }
  }
  for (std::size_t m = 0; m < kMethods; ++m) {
    const TravCell* c = layers[m]->find(g);
    e.known[m] = c != nullptr && c->known();
    e.p_obstacle[m] = e.known[m] ? c->p_obstacle : 0.0F;
    e.p_flat[m] = e.known[m] ? c->p_flat : 0.0F;
  }
  const TravCell* f = flat_prior.find(g);
  e.flat_prior_known = f != nullptr && f->known();
  e.flat_prior_p_obstacle = e.flat_prior_known ? f->p_obstacle : 0.0F;
  e.flat_prior_p_flat = e.flat_prior_known ? f->p_flat : 0.0F;
  const TravCell* n = no_claim.find(g);
  e.no_claim_known = n != nullptr && n->known();
  e.no_claim_p_obstacle = e.no_claim_known ? n->p_obstacle : 0.0F;
  e.no_claim_p_flat = e.no_claim_known ? n->p_flat : 0.0F;
  return e;
}

}  // namespace

// The four analyses of one map (the Stanley store fed alongside it), and fine_step with the
// flat prior on the rise for the before/after comparison.
struct Analyses {
  Analyses(const TerrainMap& map, const ReturnStore& store, TimeNs now, const RunOptions& o)
      : fine(map, with_method(o.trav, TravMethod::kFineStep)),
        fine_flat_prior(map, flat_prior_of(o.trav)),
        fine_no_claim(map, no_claim_of(o.trav)),
        paper(map, with_method(o.trav, TravMethod::kPaper)),
        gestalt(map, gestalt_config(o)),
        stanley(store, StanleyConfig{}) {
    fine.recompute_all(map, nullptr);
    fine_flat_prior.recompute_all(map, nullptr);
    fine_no_claim.recompute_all(map, nullptr);
    paper.recompute_all(map, nullptr);
    gestalt.run(map);
    stanley.run(store, now);
  }
  static TravConfig with_method(TravConfig c, TravMethod m) {
    c.method = m;
    return c;
  }
  static TravConfig flat_prior_of(TravConfig c) {
    c.method = TravMethod::kFineStep;
    c.rise_prior_flat_weight = 0.0;
    return c;
  }
  static TravConfig no_claim_of(TravConfig c) {
    c.method = TravMethod::kFineStep;
    c.claim_edge_faces = false;
    return c;
  }
  static GestaltConfig gestalt_config(const RunOptions& o) {
    GestaltConfig gc;
    gc.dz_max_m = o.trav.dz_max_m;
    return gc;
  }
  [[nodiscard]] std::array<const TravLayer*, kMethods> layers() const {
    return {&fine.layer(), &paper.layer(), &gestalt.layer(), &stanley.layer()};
  }
  TravGrid fine;
  TravGrid fine_flat_prior;
  TravGrid fine_no_claim;
  TravGrid paper;
  GestaltAnalysis gestalt;
  StanleyAnalysis stanley;
};

RunResult run_sequence(const sim::World& world, const sim::Sequence& seq, const RunOptions& o) {
  RunResult out;
  if (seq.batches.empty()) {
    return out;
  }
  const Pose start = seq.batches.front().reported;
  TerrainMap map(o.map, start.x, start.y);
  const double cell = o.map.resolution_m * o.map.block_cells;
  ReturnStore store(map.block_window().nx(), map.block_window().ny(), map.block_window().origin(),
                    cell, StanleyConfig{});
  StanleyFeed feed(store);
  TimeNs last = 0;
  for (const sim::Batch& b : seq.batches) {
    map.scroll_to(b.reported.x, b.reported.y, nullptr);
    store.follow(map.block_window().origin());
    out.returns += map.ingest(b.points, b.reported, seq.mount, &feed).accepted;
    last = b.truth.t_ns;
    ++out.batches;
  }
  const Analyses an(map, store, last, o);
  const std::array<const TravLayer*, kMethods> layers = an.layers();
  if (o.render_px > 0) {
    for (std::size_t m = 0; m < kMethods; ++m) {
      out.trinary[m] = render::render_trinary(*layers[m], 0.95, o.render_px);
    }
  }
  const Pose end = seq.batches.back().truth;
  const RingWindow& w = map.block_window();
  // Truth of the window's cells on demand, once each (the edge flag reads neighbours).
  std::vector<std::int8_t> truth(w.cell_count(), -1);
  const std::function<int(CellIndex)> truth_at = [&](CellIndex g) -> int {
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
      const TravCell* pc = an.paper.layer().find(g);
      if (pc == nullptr || pc->returns == 0) {
        continue;  // no data: no method can say anything
      }
      const double x = (g.x + 0.5) * cell - end.x;
      const double y = (g.y + 0.5) * cell - end.y;
      if (std::sqrt(x * x + y * y) > o.max_range) {
        continue;
      }
      out.cells.push_back(evaluate_cell(world, g, cell, end, o, layers, an.fine_flat_prior.layer(),
                                        an.fine_no_claim.layer(), truth_at));
    }
  }
  return out;
}

std::vector<CellEval> with_flat_prior(std::vector<CellEval> cells) {
  for (CellEval& e : cells) {
    e.known[0] = e.flat_prior_known;
    e.p_obstacle[0] = e.flat_prior_p_obstacle;
    e.p_flat[0] = e.flat_prior_p_flat;
  }
  return cells;
}

std::vector<CellEval> without_face_rule(std::vector<CellEval> cells) {
  for (CellEval& e : cells) {
    e.known[0] = e.no_claim_known;
    e.p_obstacle[0] = e.no_claim_p_obstacle;
    e.p_flat[0] = e.no_claim_p_flat;
  }
  return cells;
}

}  // namespace terrastat::repro
