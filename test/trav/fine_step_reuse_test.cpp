// The fine-step grid's posterior reuse (FineStepGrid::cell_reusing): a cell recomputed by
// update() that decides on the same rise (e, v), bit for bit, takes P(O) and P(T) from the
// cell its slot held instead of evaluating the posterior again. Here a cell is recomputed
// with the same deciding e and a different v, and its result must equal a from-scratch
// recomputation (a fresh grid's recompute_all, which never reuses).
//
// Negative control: the reuse comparing e but not v (the `m.v_bits == v_bits` term of
// cell_reusing dropped, tried by hand) keeps the first update's P(O) and P(T) for the
// obstacle cell and fails the comparison below (and the check that P(O) moved). A reuse
// that never fires would pass it, so the second case proves that an unchanged (e, v) is
// reused.
//
// The terrain: ground at z = 0 around a block of fine cells at z = 0.5 (a 0.5 m rise, over
// dz_max = 0.35 m), every fine cell two or more returns at one height, so its relief is 0
// (the noise part (n − 1)/S_w exceeds a spread of 0) and its top and bottom are its mean,
// exactly (dyadic heights). Variances are independent (1/S_w, MeanVariance::kIndependent),
// so a return added at the ground's height changes that cell's variance and nothing else.
// One ground cell beside the rise has twice the weight of the others: its pair with the
// rise has the least variance, so it decides; doubling its weight again keeps e = 0.5 and
// lowers v.
#include <bit>
#include <catch2/catch.hpp>
#include <cstring>

#include "core/terrain/terrain_map.hpp"
#include "core/trav/grid/trav_layer.hpp"
#include "core/trav/step/fine_step_grid.hpp"
#include "test/trav/trav_fixture.hpp"

using namespace terrastat;

namespace {

constexpr double kWeight = 100.0;  // per return: a fine cell of two has variance 1/200 m²

void add_returns(TerrainMap& map, std::int32_t fx, std::int32_t fy, double z, int count) {
  const double res = map.resolution();
  for (int k = 0; k < count; ++k) {
    map.add_sample((fx + 0.5) * res, (fy + 0.5) * res, z, kWeight);
  }
}

TravLayer layer_for(const TerrainMap& map) {
  const RingWindow& b = map.block_window();
  return TravLayer(b.nx(), b.ny(), b.origin(), map.resolution() * map.config().block_cells);
}

bool same_layers(const TravLayer& a, const TravLayer& b) {
  const auto sa = a.slots();
  const auto sb = b.slots();
  return sa.size() == sb.size() && std::memcmp(sa.data(), sb.data(), sa.size_bytes()) == 0;
}

// A fresh grid's full recomputation of `map`: no previous cell to reuse.
TravLayer from_scratch(const TerrainMap& map, const TravConfig& cfg) {
  FineStepGrid fresh(map, cfg);
  TravLayer layer = layer_for(map);
  TravUpdateStats st;
  fresh.recompute_all(map, layer, nullptr, st);
  return layer;
}

TravConfig config() {
  TravConfig cfg;  // kFineStep, fine_margin_cells == block_cells: the per-block path
  cfg.mean_variance = MeanVariance::kIndependent;
  cfg.min_returns = 2;
  return cfg;
}

// The rise: block (10, 10), fine cells 20..21 × 20..21; the decisive ground cell (22, 20),
// in the block east of it.
constexpr CellIndex kRise{10, 10};
constexpr std::int32_t kGroundX = 22;
constexpr std::int32_t kGroundY = 20;

TerrainMap make_terrain() {
  TerrainMap map = test::make_map(40);
  for (std::int32_t fy = 0; fy < 40; ++fy) {
    for (std::int32_t fx = 0; fx < 40; ++fx) {
      const bool rise = fx / 2 == kRise.x && fy / 2 == kRise.y;
      const bool decisive = fx == kGroundX && fy == kGroundY;
      add_returns(map, fx, fy, rise ? 0.5 : 0.0, decisive ? 4 : 2);
    }
  }
  return map;
}

}  // namespace

TEST_CASE("fine step reuse: the same deciding e with another v is evaluated again",
          "[trav][fine]") {
  const TravConfig cfg = config();
  TerrainMap map = make_terrain();
  FineStepGrid grid(map, cfg);
  TravLayer layer = layer_for(map);
  TravUpdateStats st;
  grid.update(map, layer, nullptr, st);  // every block changed: every cell computed, memoised
  REQUIRE(same_layers(layer, from_scratch(map, cfg)));
  const TravCell before = *layer.find(kRise);
  REQUIRE(before.known());
  REQUIRE(before.dz_m == 0.5F);  // the deciding rise, exact

  // Twice the decisive cell's weight: its block and the eight around it (the rise's among
  // them) are recomputed; the rise's cell decides on the same pair, e = 0.5 still.
  add_returns(map, kGroundX, kGroundY, 0.0, 4);
  const std::uint64_t reused_before = grid.rises_reused();
  grid.update(map, layer, nullptr, st);
  const TravCell after = *layer.find(kRise);
  CHECK(after.dz_m == 0.5F);                    // the same e (bit for bit: a dyadic 0.5)
  CHECK(after.sigma2_m2 < before.sigma2_m2);    // another v: 1/200 + 1/800 below 1/200 + 1/400
  CHECK(after.p_obstacle > before.p_obstacle);  // so another posterior
  CHECK(same_layers(layer, from_scratch(map, cfg)));  // equal to the recomputation
  // The recomputed ground cells beside the rise decide on unchanged pairs: those reuse.
  CHECK(grid.rises_reused() > reused_before);
}

TEST_CASE("fine step reuse: an unchanged (e, v) is reused and still equals the recomputation",
          "[trav][fine]") {
  const TravConfig cfg = config();
  TerrainMap map = make_terrain();
  FineStepGrid grid(map, cfg);
  TravLayer layer = layer_for(map);
  TravUpdateStats st;
  grid.update(map, layer, nullptr, st);
  // A return at a far corner's height: its block and neighbours are recomputed on the same
  // pairs as before (flat ground: every cell there decides as it did).
  add_returns(map, 2, 2, 0.0, 1);
  const std::uint64_t reused_before = grid.rises_reused();
  grid.update(map, layer, nullptr, st);
  CHECK(grid.rises_reused() > reused_before);
  CHECK(same_layers(layer, from_scratch(map, cfg)));
}
