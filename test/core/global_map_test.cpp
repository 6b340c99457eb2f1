// Global terrain map: every return enters exactly once, revisits pool exactly.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "core/terrain/global_terrain_map.hpp"
#include "core/terrain/terrain_map.hpp"

namespace {

terrastat::TerrainMapConfig small_local() {
  terrastat::TerrainMapConfig c;
  c.cells_x = 40;
  c.cells_y = 30;
  c.resolution_m = 0.25;
  return c;
}

terrastat::GlobalMapConfig small_global() {
  terrastat::GlobalMapConfig g;
  g.extent_x_m = 120.0;
  g.extent_y_m = 120.0;
  g.resolution_m = 0.25;
  return g;
}

long double total_weight(const terrastat::TerrainMap& local,
                         const terrastat::GlobalTerrainMap& global) {
  long double s = 0;
  for (const auto& c : local.slots()) {
    s += c.sw;
  }
  for (const auto& c : global.cells()) {
    s += c.sw;
  }
  return s;
}

}  // namespace

TEST_CASE("after a random drive, global + local hold every ingested weight once", "[global]") {
  terrastat::TerrainMap local(small_local());
  terrastat::GlobalTerrainMap global(small_global());
  std::mt19937_64 rng(77);
  std::normal_distribution<double> step(0.0, 1.5);
  std::uniform_real_distribution<double> around(-6.0, 6.0), w(0.01, 50.0);
  std::normal_distribution<double> z(3.0, 0.2);
  long double ingested = 0;
  double vx = 0.0, vy = 0.0;
  for (int i = 0; i < 600; ++i) {
    // A random walk that wanders off and comes back (revisits).
    vx = 0.97 * vx + step(rng);
    vy = 0.97 * vy + step(rng);
    local.scroll_to(vx, vy, &global);
    for (int k = 0; k < 50; ++k) {
      const double ww = w(rng);
      if (local.add_sample(vx + around(rng), vy + around(rng), z(rng), ww)) {
        ingested += ww;
      }
    }
  }
  CHECK(global.absorbed() > 0);
  CHECK(global.dropped_outside() == 0);
  const long double held = total_weight(local, global);
  CHECK(std::fabs(static_cast<double>((held - ingested) / ingested)) <= 1e-9);
  local.handover_all(global);
  long double after = 0;
  for (const auto& c : global.cells()) {
    after += c.sw;
  }
  CHECK(std::fabs(static_cast<double>((after - ingested) / ingested)) <= 1e-9);
}

TEST_CASE("a revisit pools the two visits exactly", "[global]") {
  terrastat::TerrainMap local(small_local());
  terrastat::GlobalTerrainMap global(small_global());
  const double x = 1.1, y = -0.6;
  terrastat::CellStats a, b;
  const double za[] = {2.001, 2.003, 1.998};
  const double zb[] = {2.010, 2.012};
  for (const double z : za) {
    local.add_sample(x, y, z, 4.0);
    a.add(z, 4.0);
  }
  local.scroll_to(40.0, 0.0, &global);  // drive away: the cell is handed over
  local.scroll_to(0.0, 0.0, &global);   // and back
  CHECK(local.find(local.cell_of(x, y))->empty());
  for (const double z : zb) {
    local.add_sample(x, y, z, 9.0);
    b.add(z, 9.0);
  }
  local.scroll_to(-40.0, 0.0, &global);
  const auto* g = global.find(local.cell_of(x, y));
  REQUIRE(g != nullptr);
  // Direct pooling of both batches, by the definition of the weighted moments.
  long double sw = 0, swz = 0;
  for (const double z : za) {
    sw += 4.0;
    swz += 4.0L * z;
  }
  for (const double z : zb) {
    sw += 9.0;
    swz += 9.0L * z;
  }
  const long double mean = swz / sw;
  long double m2 = 0;
  for (const double z : za) {
    m2 += 4.0L * (z - mean) * (z - mean);
  }
  for (const double z : zb) {
    m2 += 9.0L * (z - mean) * (z - mean);
  }
  CHECK(g->n == 5);
  CHECK(g->sw == Approx(static_cast<double>(sw)).epsilon(1e-15));
  CHECK(g->mean() == Approx(static_cast<double>(mean)).epsilon(1e-13));
  CHECK(g->variance() == Approx(static_cast<double>(m2 / sw)).epsilon(1e-9));
  auto pooled = a;
  pooled.merge(b);
  CHECK(g->variance() == Approx(pooled.variance()).epsilon(1e-12));
}

TEST_CASE("cells outside the global extent are counted, not wrapped", "[global]") {
  terrastat::GlobalTerrainMap global(small_global());
  terrastat::CellStats s;
  s.add(1.0, 1.0);
  global.absorb(terrastat::CellIndex{10000, 0}, s);
  global.absorb(terrastat::CellIndex{0, -241}, s);
  global.absorb(terrastat::CellIndex{0, 0}, s);
  CHECK(global.dropped_outside() == 2);
  CHECK(global.absorbed() == 1);
}

TEST_CASE("bad global map configurations are refused", "[global]") {
  auto g = small_global();
  g.resolution_m = 0.0;
  CHECK_THROWS_AS(terrastat::GlobalTerrainMap(g), std::invalid_argument);
  g = small_global();
  g.extent_x_m = 1e6;
  g.resolution_m = 0.1;
  CHECK(terrastat::check_config(g) != nullptr);
}
