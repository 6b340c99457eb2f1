// Per-pose statistics of a cell (core/terrain/pass_stats.hpp): the variance of the mean
// against a Monte Carlo of the error model it is derived for (shared error per pose,
// independent range noise), the within-pose relief unaffected by the poses' disagreement,
// and the terrain map's bookkeeping (one pose per ingest call, cleared with the cell).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "core/terrain/pass_stats.hpp"
#include "core/terrain/terrain_map.hpp"

using namespace terrastat;

namespace {

// One pose's returns in a cell: n returns, each with shared variance a and range noise b,
// inverse-variance weights 1/(a + b); heights about `level`.
struct PoseReturns {
  int n;
  double a;
};

}  // namespace

TEST_CASE("pass stats: variance of the mean against a Monte Carlo of shared pose errors",
          "[terrain][pass]") {
  // rho = 1, no position term: a_i = 1/w_i − b exactly, the form fold_open assumes.
  const double b = 0.02 * 0.02;
  const std::vector<PoseReturns> poses = {{6, 0.01}, {1, 0.04}, {3, 0.0025}, {12, 0.09}};
  PassStats s;
  double sw = 0.0;
  std::uint32_t id = 0;
  for (const PoseReturns& p : poses) {
    const double w = 1.0 / (p.a + b);
    ++id;
    for (int i = 0; i < p.n; ++i) {
      // k = ρ·floor − σ_pos² = b: each return adds w·a_i = 1 − b·w to A_p.
      add_return(s, id, static_cast<float>(w), 0.0F, 1.0F, static_cast<float>(b), b);
    }
    sw += static_cast<double>(static_cast<float>(w)) * p.n;
  }
  s = settled(s, b);
  const double model = static_cast<double>(s.mean_var_num) / (sw * sw);
  // Independent reference: draw the errors and measure the weighted mean's variance.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  const int trials = 40000;
  double sum2 = 0.0;
  for (int t = 0; t < trials; ++t) {
    double swe = 0.0;
    for (const PoseReturns& p : poses) {
      const double w = 1.0 / (p.a + b);
      const double shared = std::sqrt(p.a) * g(rng);
      for (int i = 0; i < p.n; ++i) {
        swe += w * (shared + std::sqrt(b) * g(rng));
      }
    }
    const double e = swe / sw;
    sum2 += e * e;
  }
  const double measured = sum2 / trials;
  INFO("model " << model << " measured " << measured << " 1/S_w " << 1.0 / sw);
  // 40 000 trials: the variance estimate's relative standard error is √(2/N) = 0.7 %; 3 %
  // is four of them.
  CHECK(model == Approx(measured).epsilon(0.03));
  // Negative control: treating the returns as independent understates it several times.
  CHECK(1.0 / sw < 0.5 * measured);
  // The latest poses, newest first, with C_p = √(W_p A_p) (A_p = n_p − b·W_p here).
  CHECK(s.pose[0] == 4);
  CHECK(s.pose[1] == 3);
  CHECK(s.pose[2] == 2);
  const double w4 = 12.0 / (0.09 + b);
  CHECK(static_cast<double>(s.shared[0]) == Approx(std::sqrt(w4 * (12.0 - b * w4))).epsilon(1e-5));
}

TEST_CASE("pass stats: relief from the spread within poses, not between them", "[terrain][pass]") {
  // Two levels 0.3 m apart in every pose (a cell straddling a step), each pose offset by its
  // own large error: the within-pose relief stays the step's (0.15² for two equal levels),
  // while the pooled spread grows with the offsets.
  const double b = 1e-4;
  const double w = 1.0 / (0.01 + b);
  PassStats s;
  CellStats cell;
  std::uint32_t id = 0;
  for (const double offset : {-0.4, 0.0, 0.5, 0.2}) {
    ++id;
    for (const double z : {0.0, 0.3, 0.0, 0.3}) {
      cell.add(offset + z, w);
      const double d = offset + z - static_cast<double>(cell.zref);
      add_return(s, id, static_cast<float>(w), static_cast<float>(d), 1.0F, static_cast<float>(b),
                 b);
    }
  }
  s = settled(s, b);
  const double relief2 = static_cast<double>(s.within_relief_num / s.within_w);
  // No noise was drawn: within-pose spread 0.0225 less the range-noise part b(1 − 1/n).
  CHECK(relief2 == Approx(0.0225 - b * 0.75).epsilon(1e-4));
  CHECK(cell.variance() > 0.05);  // the pooled spread holds the poses' disagreement
}

TEST_CASE("pass stats: the terrain map keeps one pose per ingest call, cleared with the cell",
          "[terrain][pass]") {
  TerrainMapConfig cfg;
  cfg.cells_x = 40;
  cfg.cells_y = 40;
  TerrainMap map(cfg, 0.0, 0.0);
  Pose pose;
  pose.sigma.roll = 0.005;
  pose.sigma.pitch = 0.005;
  Extrinsic mount;
  mount.z = 1.8;
  std::vector<LidarPoint> pts(3);
  for (LidarPoint& p : pts) {
    p.x = 3.05F;
    p.y = 0.05F;
    p.z = -1.8F;
  }
  map.ingest(pts, pose, mount);
  map.ingest(pts, pose, mount);
  const CellIndex g = map.cell_of(3.05, 0.05);
  const std::size_t slot = map.window().slot(g);
  const PassStats s = map.pass_stats(slot);
  const CellStats& c = map.slots()[slot];
  REQUIRE(c.n == 6);
  CHECK(map.poses() == 2);
  CHECK(s.pose[0] == 2);
  CHECK(s.pose[1] == 1);
  CHECK(s.pose[2] == 0);
  // Two poses of three equal returns: S_w² Var = 2 (W·A + b W²/3) with W = 3w; the variance
  // of the mean is about half a return's shared variance, not a sixth of its total.
  const WeightTerms wt = weight_terms(cfg.weight, 0.005, 0.005);
  const double r2 = 3.05 * 3.05 + 0.05 * 0.05 + 1.8 * 1.8;
  const double w = static_cast<double>(static_cast<float>(point_weight(wt, r2)));
  const double a = wt.shared_ratio * (1.0 / w - wt.floor_var) + wt.position_var;
  const double per_pose = 3.0 * w * 3.0 * w * a + wt.range_var * 9.0 * w * w / 3.0;
  CHECK(static_cast<double>(s.mean_var_num) == Approx(2.0 * per_pose).epsilon(1e-5));
  // Larger than six independent returns of the same modelled variance would give.
  CHECK(static_cast<double>(s.mean_var_num) / (c.sw * c.sw) > (a + wt.range_var) / 6.0 * 1.5);
  // Half of eq. 1's sum of the two axes (equal here), plus the per-axis mount/timing terms.
  CHECK(wt.shared_ratio == Approx(0.5));
  // An added sample is its own, independent pose.
  REQUIRE(map.add_sample(-2.05, 0.05, 0.0, 100.0));
  const std::size_t s2 = map.window().slot(map.cell_of(-2.05, 0.05));
  CHECK(map.pass_stats(s2).mean_var_num == 100.0F);
  CHECK(map.pass_stats(s2).pose[0] == 0);
  // A scroll recycles the cell; its next first return starts its pose statistics afresh.
  map.scroll_to(20.0, 0.0, nullptr);
  map.scroll_to(0.0, 0.0, nullptr);
  REQUIRE(map.slots()[slot].empty());
  map.ingest(pts, pose, mount);
  const PassStats again = map.pass_stats(slot);
  CHECK(again.pose[0] == 3);
  CHECK(again.pose[1] == 0);
  CHECK(static_cast<double>(again.mean_var_num) == Approx(per_pose).epsilon(1e-5));
}
