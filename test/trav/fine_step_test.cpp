// The fine-grid step detector (core/trav/fine_step*): its pieces against hand-worked values
// and an independent erfc reference, the behaviour the paper's method gets wrong (a taller
// face must not be less certain; an edge off the coarse grid must still be found), and the
// incremental update equal to the full one bit for bit, without allocating.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>

#include "core/trav/grid/trav_grid.hpp"
#include "core/trav/step/fine_step.hpp"
#include "test/support/alloc_counter.hpp"
#include "test/trav/trav_fixture.hpp"

using namespace terrastat;

namespace {

const TravCell& at(const TravGrid& g, int bx, int by) { return *g.layer().find({bx, by}); }

bool same_cells(const TravGrid& a, const TravGrid& b) {
  const auto sa = a.layer().slots();
  const auto sb = b.layer().slots();
  return a.layer().window().origin() == b.layer().window().origin() &&
         std::memcmp(sa.data(), sb.data(), sa.size_bytes()) == 0;
}

// A surface sampled densely (every 2 cm, weight 1e4: σ = 1 cm per return) with its vertical
// faces sampled too, as a lidar would see them: ground 0 and a box of height h over
// [x0, x1) × [y0, y1).
void sample_box(TerrainMap& map, double x0, double y0, double x1, double y1, double h,
                double extent, bool faces = true) {
  for (double x = 0.01; x < extent; x += 0.02) {
    for (double y = 0.01; y < extent; y += 0.02) {
      const bool in = x >= x0 && x < x1 && y >= y0 && y < y1;
      map.add_sample(x, y, in ? h : 0.0, 1e4);
      const bool face = in && (x - x0 < 0.02 || x1 - x < 0.02 || y - y0 < 0.02 || y1 - y < 0.02);
      for (double z = 0.05; faces && face && z < h; z += 0.05) {
        map.add_sample(x, y, z, 1e4);
      }
    }
  }
}

}  // namespace

TEST_CASE("fine step: a fine cell's relief and mean variance by hand", "[trav][fine]") {
  TravConfig cfg;
  CellStats c;
  c.add(1.0, 100.0);  // σ_i = 0.1 m each
  c.add(1.6, 100.0);
  // No per-pose statistics (cells built by CellStats::add): the independent rule.
  const PassStats none;
  const FineDerived d = derive_fine(c, none, cfg);
  // Mean 1.3, spread 0.09, 1/S_w = 0.005, noise part κ(n−1)/S_w = 0.005: relief
  // sqrt(0.085) = 0.29155, top and bottom ± relief_sigmas (1) of it.
  CHECK(d.mean == Approx(1.3));
  CHECK(d.var == Approx(0.005));
  CHECK(d.hi == Approx(1.3 + std::sqrt(0.085)));
  CHECK(d.lo == Approx(1.3 - std::sqrt(0.085)));
  cfg.mean_variance = MeanVariance::kShared;
  CHECK(derive_fine(c, none, cfg).var == Approx(0.01));  // n/S_w
  cfg.noise_spread_factor = 0.0;
  CHECK(derive_fine(c, none, cfg).hi == Approx(1.6));  // the whole spread: two levels ± 0.3
  CHECK_FALSE(derive_fine(CellStats{}, none, cfg).valid);
}

TEST_CASE("fine step: a pose both cells saw has its error removed from their step",
          "[trav][fine]") {
  // Means with errors D_p·ε_p from the poses they share (ε_p unit normal, one per pose) plus
  // their own parts: Var(m_f − m_g) = Σ_p (D_f,p − D_g,p)² + own parts, by hand.
  FineDerived f;
  f.var = 0.02;
  f.shared = {0.10F, 0.05F, 0.0F};
  f.pose = {9, 4, 0};
  FineDerived g;
  g.var = 0.015;
  g.shared = {0.08F, 0.04F, 0.0F};
  g.pose = {9, 3, 0};
  const double d9 = static_cast<double>(0.10F) * static_cast<double>(0.08F);
  CHECK(pair_variance(f, g, 1e-6) == Approx(0.035 - 2.0 * d9));
  // Negative control: no pose in common, nothing removed; id 0 (none) never matches.
  g.pose = {8, 3, 0};
  CHECK(pair_variance(f, g, 1e-6) == Approx(0.035));
  f.pose = {0, 0, 0};
  g.pose = {0, 0, 0};
  CHECK(pair_variance(f, g, 1e-6) == Approx(0.035));
  // The floor holds when rounding would take it below.
  f.var = 0.0;
  g.var = 0.0;
  CHECK(pair_variance(f, g, 1e-6) == 1e-6);
}

TEST_CASE("fine step: the rise probability against erfc", "[trav][fine]") {
  // Independent reference: P(N(e, v) >= Δ) = ½ erfc((Δ − e)/√(2v)) from glibc (the
  // detector uses the project's own tail; the two agree to its 1e-10 relative bound, so
  // 1e-9 absolute here, and relative where the tail is tiny).
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> e(-1.0, 2.0);
  std::uniform_real_distribution<double> lv(-8.0, 0.0);
  for (int i = 0; i < 20000; ++i) {
    const double ee = e(rng);
    const double v = std::pow(10.0, lv(rng));
    const StepTail p = rise_probability(ee, v, 0.35);
    const double ref_o = 0.5 * std::erfc((0.35 - ee) / std::sqrt(2.0 * v));
    const double ref_t = 0.5 * std::erfc((ee - 0.35) / std::sqrt(2.0 * v));
    CHECK(p.p_obstacle == Approx(ref_o).margin(1e-9).epsilon(1e-9));
    CHECK(p.p_flat == Approx(ref_t).margin(1e-9).epsilon(1e-9));
  }
  CHECK(rise_probability(0.5, 0.0, 0.35).p_obstacle == 1.0);
  CHECK(rise_probability(0.1, 0.0, 0.35).p_flat == 1.0);
  CHECK(rise_probability(NAN, 0.01, 0.35).p_obstacle == 1.0);
}

TEST_CASE("fine step: a taller face is not less certain (the paper's method is)", "[trav][fine]") {
  // A 1.2 m × 1.2 m box on flat ground at heights 0.6 .. 2.4 m. The paper's method reads
  // the face's spread (h/√12) as uncertainty of the cell height, so its best P(O) falls
  // short of the 95 % level; the fine-step detector keeps the spread as relief.
  double last = 0.0;
  for (const double h : {0.6, 1.2, 2.4}) {
    TerrainMap map = test::make_map(40);
    sample_box(map, 3.3, 3.3, 4.5, 4.5, h, 8.0);
    TravGrid fine(map, TravConfig{});
    TravGrid paper(map, test::paper_config());
    fine.update(map, nullptr);
    paper.recompute_all(map, nullptr);
    double best_fine = 0.0;
    double best_paper = 0.0;
    for (int by = 6; by <= 12; ++by) {
      for (int bx = 6; bx <= 12; ++bx) {
        best_fine = std::max(best_fine, static_cast<double>(at(fine, bx, by).p_obstacle));
        best_paper = std::max(best_paper, static_cast<double>(at(paper, bx, by).p_obstacle));
      }
    }
    INFO("h = " << h << " fine " << best_fine << " paper " << best_paper);
    CHECK(best_fine >= 0.999);
    CHECK(best_fine >= last);
    last = best_fine;
    // Flat ground far from the box is free at 95 %, and the ground beside the box is not
    // flagged for it (the rise is one-sided: the cell holds the higher end).
    CHECK(trinary(at(fine, 2, 2), 0.95) == Trinary::kFree);
    CHECK(trinary(at(fine, 7, 4), 0.95) == Trinary::kFree);  // y 1.6–2.0: 1.3 m below the box
  }
}

TEST_CASE("fine step: where an edge falls on the grid barely matters", "[trav][fine]") {
  // A 0.5 m high, 3 m box, its edges on the 0.4 m grid and shifted by 0.1 and 0.2 m. The
  // edge cells (those the box boundary crosses or bounds, inside the box) are counted as
  // found at 95 %. Target: the found fraction changes by less than 5 % of the edge cells.
  // The paper's method on the same maps is the control: its count moves far more.
  auto found = [](double shift, const TravConfig& cfg, bool faces, double conf) {
    TerrainMap map = test::make_map(40);
    const double x0 = 2.4 + shift;
    const double y0 = 2.4 + shift;
    sample_box(map, x0, y0, x0 + 3.0, y0 + 3.0, 0.5, 8.0, faces);
    TravGrid g(map, cfg);
    g.recompute_all(map, nullptr);
    int edge = 0;
    int hit = 0;
    for (int by = 0; by < 20; ++by) {
      for (int bx = 0; bx < 20; ++bx) {
        // The cell's part inside the box, and whether it touches the boundary.
        const double cx0 = bx * 0.4;
        const double cy0 = by * 0.4;
        const bool overlaps = cx0 + 0.4 > x0 && cx0 < x0 + 3.0 && cy0 + 0.4 > y0 && cy0 < y0 + 3.0;
        // Inside the box shrunk by half a cell: not an edge cell.
        const bool interior =
            cx0 >= x0 + 0.2 && cx0 + 0.4 <= x0 + 2.8 && cy0 >= y0 + 0.2 && cy0 + 0.4 <= y0 + 2.8;
        if (overlaps && !interior) {
          ++edge;
          hit += trinary(at(g, bx, by), conf) == Trinary::kObstacle ? 1 : 0;
        }
      }
    }
    return static_cast<double>(hit) / edge;
  };
  // With and without returns on the vertical faces (a lidar sees them or not).
  for (const bool faces : {true, false}) {
    const double aligned = found(0.0, TravConfig{}, faces, 0.95);
    CHECK(aligned >= 0.9);
    for (const double shift : {0.1, 0.2}) {
      INFO("faces " << faces << " shift " << shift);
      CHECK(std::fabs(found(shift, TravConfig{}, faces, 0.95) - aligned) < 0.05);
    }
  }
  // The control: the paper's method on the face-free maps, at 85 %: its count moves with
  // the grid (the issue measured 28 of 30 edge cells aligned, none shifted by 0.1 m).
  const double p_aligned = found(0.0, test::paper_config(), false, 0.85);
  const double p_shift = found(0.1, test::paper_config(), false, 0.85);
  INFO("paper " << p_aligned << " -> " << p_shift);
  CHECK(p_aligned - p_shift > 0.3);
}

TEST_CASE("fine step: incremental equals full, bit for bit, and allocates nothing",
          "[trav][fine][incremental]") {
  for (const bool small : {true, false}) {
    TerrainMap map = small ? test::make_map(40) : TerrainMap(TerrainMapConfig{});
    TravConfig cfg;
    cfg.min_returns = 2;
    TravGrid inc(map, cfg);
    TravGrid full(map, cfg);
    std::mt19937_64 rng(42);
    std::normal_distribution<double> step(0.0, small ? 0.5 : 3.0);
    std::uniform_real_distribution<double> off(-5.0, 5.0);
    std::uniform_real_distribution<double> z(-0.6, 0.6);
    std::uniform_real_distribution<double> w(1.0, 1e4);
    std::uniform_int_distribution<int> dice(0, 99);
    double vx = 4.0;
    double vy = 4.0;
    std::size_t mismatches = 0;
    std::size_t updates = 0;
    const test::AllocationScope scope;
    for (int it = 0; it < (small ? 600 : 40); ++it) {
      const int d = dice(rng);
      if (d < 3) {
        vx += (d == 0 ? -1.0 : 1.0) * 23.0;
        vy -= 17.0;
      } else {
        vx += step(rng);
        vy += step(rng);
      }
      map.scroll_to(vx, vy, nullptr);
      for (int k = 0; k < 1 + dice(rng) * 3; ++k) {
        map.add_sample(vx + off(rng), vy + off(rng), z(rng), w(rng));
      }
      if (dice(rng) < 30) {
        continue;
      }
      inc.update(map, nullptr);
      full.recompute_all(map, nullptr);
      mismatches += same_cells(inc, full) ? 0U : 1U;
      ++updates;
    }
    CHECK(scope.count() == 0);
    CHECK(updates > 20);
    CHECK(mismatches == 0);
  }
}
