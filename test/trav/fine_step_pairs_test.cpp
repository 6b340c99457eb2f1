// fine_step_cell skips the pairs that cannot decide (a bound of their key below a key some
// pair reaches) and takes the largest rise from the extreme top and bottom: both must give
// bit for bit what visiting every pair gives. The reference below is the plain loop over
// every pair (the detector as it was before the skip), on terrain maps ingested with
// several poses (so the common-pose term is exercised), boxes of several heights (positive
// gaps, where the bound must use the variance floor) and noisy ground (negative gaps).
#include <array>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "core/trav/grid/trav_grid.hpp"
#include "core/trav/step/fine_step.hpp"
#include "core/trav/step/rise_prior.hpp"

using namespace terrastat;

namespace {

struct Own {
  std::uint64_t returns = 0;
  double sw = 0.0;
  double swm = 0.0;
  std::size_t valid = 0;
  std::vector<std::pair<CellIndex, const FineDerived*>> cells;  // the valid higher ends
};

// The face-edge rule (core/trav/step/face_edge.hpp), written out again: every return of f
// lies along a far edge, across which a neighbour that is no sliver itself reaches f's bottom
// plus Δz_max, or spans f's heights (top above f's top, bottom below f's bottom, each by more
// than twice the standard deviation of the two means' difference).
bool sliver(const RingWindow& fine, const std::vector<FineDerived>& derived, CellIndex g,
            const FineDerived& d, double dz_max) {
  const std::array<std::pair<std::uint32_t, CellIndex>, 4> across = {
      {{kEdgeWest, {g.x - 1, g.y}},
       {kEdgeEast, {g.x + 1, g.y}},
       {kEdgeSouth, {g.x, g.y - 1}},
       {kEdgeNorth, {g.x, g.y + 1}}}};
  for (const auto& [bit, n] : across) {
    if ((d.far_edges & bit) != 0 && fine.contains(n)) {
      const FineDerived& o = derived[fine.slot(n)];
      const bool step = o.hi >= d.lo + dz_max;
      const double t = 2.0 * std::sqrt(d.var + o.var);
      const bool spans = o.hi >= d.hi - t && o.lo <= d.lo - t;
      if (o.valid && o.far_edges == 0 && (step || spans)) {
        return true;
      }
    }
  }
  return false;
}

std::size_t g_slivers = 0;  // own cells the rule left out, over the test

Own own_cells(const RingWindow& fine, const std::vector<FineDerived>& derived, CellIndex f0,
              std::int32_t bc, double dz_max) {
  Own o;
  for (std::int32_t j = 0; j < bc; ++j) {
    for (std::int32_t i = 0; i < bc; ++i) {
      const CellIndex g{f0.x + i, f0.y + j};
      if (!fine.contains(g)) {
        continue;
      }
      const FineDerived& d = derived[fine.slot(g)];
      o.returns += d.returns;
      if (d.valid) {
        o.sw += d.sw;
        o.swm += d.sw * d.mean;
        ++o.valid;
        if (sliver(fine, derived, g, d, dz_max)) {
          ++g_slivers;
          continue;
        }
        o.cells.emplace_back(g, &d);
      }
    }
  }
  return o;
}

struct Decision {
  double key = -std::numeric_limits<double>::infinity();
  double e = 0.0;
  double v = 1.0;
  double largest = 0.0;
  std::uint32_t patch = 0;
};

// Every pair (f own, g patch) in scan order, the first of equal keys winning.
Decision every_pair(const RingWindow& fine, const std::vector<FineDerived>& derived, const Own& own,
                    CellIndex f0, std::int32_t bc, const TravConfig& cfg, std::size_t& common) {
  Decision best;
  const std::int32_t m = cfg.fine_margin_cells;
  for (std::int32_t j = -m; j < bc + m; ++j) {
    for (std::int32_t i = -m; i < bc + m; ++i) {
      const CellIndex g{f0.x + i, f0.y + j};
      if (!fine.contains(g) || !derived[fine.slot(g)].valid) {
        continue;
      }
      const FineDerived& lo = derived[fine.slot(g)];
      ++best.patch;
      for (const auto& [fg, hi] : own.cells) {
        const double e = hi->hi - lo.lo;
        const double v = fg == g ? hi->var : pair_variance(*hi, lo, cfg.min_sigma2_m2);
        common += fg != g && v < hi->var + lo.var ? 1U : 0U;
        const double gap = e - cfg.dz_max_m;
        const double key = gap * std::fabs(gap) / v;
        best.largest = e > best.largest ? e : best.largest;
        if (key > best.key) {
          best.key = key;
          best.e = e;
          best.v = v;
        }
      }
    }
  }
  return best;
}

// The detector as it was: fine_step_cell visiting every pair.
TravCell reference_cell(const RingWindow& fine, const std::vector<FineDerived>& derived,
                        CellIndex block, std::int32_t bc, const TravConfig& cfg,
                        std::size_t& common) {
  TravCell out;
  const CellIndex f0{block.x * bc, block.y * bc};
  const Own own = own_cells(fine, derived, f0, bc, cfg.dz_max_m);
  out.returns = static_cast<std::uint32_t>(own.returns);
  if (own.valid == 0 || out.returns < cfg.min_returns) {
    return out;
  }
  out.mean_z_m = static_cast<float>(own.swm / own.sw);
  const Decision best = every_pair(fine, derived, own, f0, bc, cfg, common);
  out.neighbours = static_cast<std::uint8_t>(best.patch > 255 ? 255 : best.patch);
  if (best.patch < cfg.min_patch_cells || own.cells.empty()) {
    return out;
  }
  const StepTail p = rise_decision(best.e, best.v, cfg);
  out.p_obstacle = static_cast<float>(p.p_obstacle);
  out.p_flat = static_cast<float>(p.p_flat);
  out.dz_m = static_cast<float>(best.e);
  out.sigma2_m2 = static_cast<float>(best.v);
  out.obstacle_height_m = static_cast<float>(best.largest);
  out.state = TravState::kKnown;
  return out;
}

// Bit for bit, member by member (the floats' bits: -0 and +0 differ, as they would in the
// published snapshot's hash).
bool same_bits(const TravCell& a, const TravCell& b) {
  const auto bits = [](float f) { return std::bit_cast<std::uint32_t>(f); };
  return bits(a.p_obstacle) == bits(b.p_obstacle) && bits(a.p_flat) == bits(b.p_flat) &&
         bits(a.dz_m) == bits(b.dz_m) && bits(a.sigma2_m2) == bits(b.sigma2_m2) &&
         bits(a.mean_z_m) == bits(b.mean_z_m) &&
         bits(a.obstacle_height_m) == bits(b.obstacle_height_m) && a.returns == b.returns &&
         a.state == b.state && a.neighbours == b.neighbours && a.reserved == b.reserved;
}

// Ground with noise and boxes, in sensor-frame returns of `poses` ingest calls, each pose
// with its own vertical offset (the disagreement the per-pose statistics model).
void scan_scene(TerrainMap& map, std::mt19937_64& rng, int poses, double extent) {
  std::uniform_real_distribution<double> u(0.0, extent);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::normal_distribution<double> bias(0.0, 0.03);
  Extrinsic mount;
  mount.z = 1.8;
  std::vector<LidarPoint> pts(600);
  for (int k = 0; k < poses; ++k) {
    Pose pose;
    pose.sigma.roll = 0.002;
    pose.sigma.pitch = 0.002;
    pose.sigma.up = 0.02;
    const double b = bias(rng);
    for (LidarPoint& p : pts) {
      const double x = u(rng);
      const double y = u(rng);
      // Boxes 0.2 m (below Δz_max), 0.4 m (near it) and 1 m high.
      double h = 0.0;
      h = x > 1.0 && x < 2.0 && y > 1.0 && y < 2.0 ? 0.2 : h;
      h = x > 3.1 && x < 4.3 && y > 2.5 && y < 3.3 ? 0.4 : h;
      h = x > 5.0 && x < 5.9 && y > 5.0 && y < 7.0 ? 1.0 : h;
      p.x = static_cast<float>(x);
      p.y = static_cast<float>(y);
      p.z = static_cast<float>(h + noise(rng) + b - 1.8);
    }
    map.ingest(pts, pose, mount);
  }
}

}  // namespace

TEST_CASE("fine step: skipping pairs gives what visiting every pair gives, bit for bit",
          "[trav][fine]") {
  std::mt19937_64 rng(7);
  std::size_t cells = 0;
  std::size_t known = 0;
  std::size_t rises = 0;    // deciding pair above Δz_max (positive gap)
  std::size_t not_top = 0;  // deciding pair is not the one with the largest rise
  std::size_t common = 0;   // pairs whose variance had a common pose removed
  for (const std::int32_t margin : {2, 1, 0}) {
    for (const int poses : {1, 3, 12}) {
      TerrainMapConfig mc;
      mc.cells_x = 40;
      mc.cells_y = 40;
      TerrainMap map(mc, 4.0, 4.0);
      scan_scene(map, rng, poses, 8.0);
      TravConfig cfg;
      cfg.fine_margin_cells = margin;
      cfg.min_returns = 2;
      TravGrid grid(map, cfg);
      grid.recompute_all(map, nullptr);
      const RingWindow& fw = map.window();
      std::vector<FineDerived> derived(fw.cell_count());
      for (std::size_t s = 0; s < derived.size(); ++s) {
        derived[s] = derive_fine(map.slots()[s], map.pass_stats(s), cfg);
        derived[s].far_edges =
            derived[s].valid
                ? static_cast<std::uint8_t>(sliver_edges(map.pass_stats(s), map.edge_ground_mm()))
                : std::uint8_t{0};
      }
      const RingWindow& bw = grid.layer().window();
      for (std::int32_t ly = 0; ly < bw.ny(); ++ly) {
        for (std::int32_t lx = 0; lx < bw.nx(); ++lx) {
          const CellIndex b{bw.origin().x + lx, bw.origin().y + ly};
          const TravCell ref = reference_cell(fw, derived, b, mc.block_cells, cfg, common);
          const TravCell& got = *grid.layer().find(b);
          ++cells;
          CHECK(same_bits(ref, got));
          if (ref.known()) {
            ++known;
            rises += ref.dz_m > cfg.dz_max_m ? 1U : 0U;
            not_top += ref.dz_m < ref.obstacle_height_m ? 1U : 0U;
          }
        }
      }
    }
  }
  // Coverage: the maps hold the cases the skip must get right.
  CHECK(cells == std::size_t{9} * 20 * 20);
  CHECK(known > cells / 2);
  CHECK(rises > 20);
  CHECK(not_top > known / 4);
  CHECK(common > cells);
  CHECK(g_slivers > 0);  // the face-edge rule decided some cells (7 with these seeds)
}
