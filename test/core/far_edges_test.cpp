// Where a cell's returns lie within it (core/terrain/pass_stats.hpp note_edges,
// locate_simd.hpp): the far edges (those a return's ray leaves the cell by) that every return
// of a cell lies within edge_zone_m of. Hand-placed returns from a lidar at the origin, 0.2 m
// cells, a 0.05 m zone (a quarter of a cell).
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "core/terrain/pass_stats.hpp"
#include "core/terrain/terrain_map.hpp"

using namespace terrastat;

namespace {

struct Rig {
  TerrainMapConfig cfg;
  Pose pose;
  Extrinsic mount;
  explicit Rig(double zone) {
    cfg.cells_x = 40;
    cfg.cells_y = 40;
    cfg.edge_zone_m = zone;
    mount.z = 1.8;
  }
};

// One ingest call of `n` returns at map-frame (x, y) on the ground (the vehicle at the
// origin, level, the lidar 1.8 m up: sensor-frame x, y are the map's).
void put(TerrainMap& map, const Rig& r, float x, float y, int n = 3) {
  std::vector<LidarPoint> pts(static_cast<std::size_t>(n));
  for (LidarPoint& p : pts) {
    p.x = x;
    p.y = y;
    p.z = -1.8F;
  }
  REQUIRE(map.ingest(pts, r.pose, r.mount).accepted == static_cast<std::uint64_t>(n));
}

std::uint32_t edges_at(const TerrainMap& map, double x, double y) {
  return map.pass_stats(map.window().slot(map.cell_of(x, y))).all_far_edges();
}

}  // namespace

TEST_CASE("far edges: a cell's returns along the edge their rays leave by", "[terrain][edges]") {
  const Rig r(0.05);
  TerrainMap map(r.cfg, 0.0, 0.0);
  // Cell [3.0, 3.2) × [0, 0.2): rays heading +x, +y.
  put(map, r, 3.19F, 0.10F);  // 1 cm from the east edge, the far one
  CHECK(edges_at(map, 3.1, 0.1) == kEdgeEast);
  put(map, r, 3.17F, 0.12F, 1);  // 3 cm: still in the zone
  CHECK(edges_at(map, 3.1, 0.1) == kEdgeEast);
  put(map, r, 3.10F, 0.10F, 1);  // one return inside: the cell is no longer a sliver
  CHECK(edges_at(map, 3.1, 0.1) == 0);
  // The edge a ray comes in by is not a far edge: 1 cm inside the west edge, heading +x.
  put(map, r, 3.41F, 0.10F);
  CHECK(edges_at(map, 3.5, 0.1) == 0);
  // The lidar on the other side: heading −x, the west edge is the far one.
  put(map, r, -3.19F, 0.10F);
  CHECK(edges_at(map, -3.1, 0.1) == kEdgeWest);
  put(map, r, -3.01F, 0.10F);
  CHECK(edges_at(map, -3.1, 0.1) == 0);  // its east edge is where those rays came in
  // A corner: near the east and the north edge, heading +x and +y.
  put(map, r, 2.19F, 1.19F);
  CHECK(edges_at(map, 2.1, 1.1) == (kEdgeEast | kEdgeNorth));
  put(map, r, 2.19F, 1.10F, 1);  // this one only near the east edge: the bits both share
  CHECK(edges_at(map, 2.1, 1.1) == kEdgeEast);
  // South, heading −y.
  put(map, r, 1.10F, -1.19F);
  CHECK(edges_at(map, 1.1, -1.1) == kEdgeSouth);
  // A sample without a position is near no edge, and keeps the cell from being a sliver.
  REQUIRE(map.add_sample(-2.1, -2.1, 0.0, 100.0));
  CHECK(edges_at(map, -2.1, -2.1) == 0);
  // A recycled cell starts afresh with its next first return.
  map.scroll_to(20.0, 0.0, nullptr);
  map.scroll_to(0.0, 0.0, nullptr);
  REQUIRE(map.find(map.cell_of(3.1, 0.1))->empty());
  put(map, r, 3.19F, 0.10F);
  CHECK(edges_at(map, 3.1, 0.1) == kEdgeEast);
}

TEST_CASE("far edges: ground inside the cell and a face along its far edge", "[terrain][edges]") {
  Rig r(0.05);
  r.cfg.edge_ground_m = 0.1;  // the hand-worked heights below are against a 0.1 m ground
  TerrainMap map(r.cfg, 0.0, 0.0);
  const std::int32_t g = map.edge_ground_mm();
  REQUIRE(g == 100);
  const auto one = [&](float x, float y, float z) {
    std::vector<LidarPoint> p(1);
    p[0].x = x;
    p[0].y = y;
    p[0].z = z - 1.8F;
    REQUIRE(map.ingest(p, r.pose, r.mount).accepted == 1);
  };
  const auto at = [&](double x, double y) {
    return map.pass_stats(map.window().slot(map.cell_of(x, y)));
  };
  // Cell [3.0, 3.2) × [0, 0.2): ground at 0 inside, a face's returns 1–2 cm from the east edge
  // up to 0.9 m. Not every return is near the edge, but every one above the ground is.
  put(map, r, 3.10F, 0.10F);
  for (int k = 1; k < 10; ++k) {
    one(k % 2 == 0 ? 3.19F : 3.18F, 0.05F + 0.01F * static_cast<float>(k),
        0.1F * static_cast<float>(k));
  }
  CHECK(at(3.1, 0.1).all_far_edges() == 0);
  CHECK(sliver_edges(at(3.1, 0.1), g) == kEdgeEast);
  // A return 0.5 m up inside the cell (an object of its own): no longer a sliver.
  one(3.09F, 0.10F, 0.5F);
  CHECK(sliver_edges(at(3.1, 0.1), g) == 0);
  // Negative control: no return inside the cell, the low one near another far edge (returns
  // scattered through vegetation): not a sliver, though every high one is near the north edge.
  one(2.19F, 1.10F, 0.0F);
  one(2.10F, 1.19F, 1.0F);
  CHECK(at(2.1, 1.1).all_far_edges() == 0);
  CHECK(sliver_edges(at(2.1, 1.1), g) == 0);
  // The lowest arriving last: the inner height is re-read from it (ground 0.3 m under the
  // first, inner, return).
  one(1.10F, 0.30F, 0.0F);
  one(1.19F, 0.30F, -0.3F);
  CHECK(at(1.1, 0.3).inner_above_cm == 30);
  CHECK(at(1.1, 0.3).low_mm == -300);
}

TEST_CASE("far edges: a zone of 0 puts no return near an edge; the loader bounds it",
          "[terrain][edges]") {
  const Rig r(0.0);
  TerrainMap map(r.cfg, 0.0, 0.0);
  put(map, r, 3.199F, 0.10F);
  CHECK(edges_at(map, 3.1, 0.1) == 0);
  TerrainMapConfig c;
  CHECK(check_config(c) == nullptr);
  c.edge_zone_m = 0.1;  // half a cell: every return would be near an edge
  CHECK(check_config(c) != nullptr);
  c.edge_zone_m = -0.01;
  CHECK(check_config(c) != nullptr);
}

namespace {

struct Ret {
  float z;  // m above zref
  std::uint32_t e;
};

// The sliver edges the definition gives for a whole set of returns, with no order
// (face_edge.hpp): those every return lies near; else those every return standing more than
// g mm above the lowest lies near, when every return near no far edge is within g of it.
// Written from the definition, independently of note_edges' incremental bookkeeping.
std::uint32_t sliver_of_set(const std::vector<Ret>& rs, std::int32_t g) {
  const auto mm = [](float z) { return static_cast<std::int32_t>(std::lround(z * 1000.0F)); };
  std::int32_t low = mm(rs[0].z);
  std::uint32_t all = 0x0F;
  for (const Ret& r : rs) {
    low = std::min(low, mm(r.z));
    all &= r.e;
  }
  if (all != 0) {
    return all;
  }
  std::uint32_t high = 0x0F;
  bool any_high = false;
  bool ground_inside = false;
  for (const Ret& r : rs) {
    const std::int32_t above = mm(r.z) - low;
    if (above > g) {
      high &= r.e;
      any_high = true;
    }
    if (r.e == 0) {
      ground_inside = true;
      if (above > g) {
        return 0;  // a return inside the cell, above the ground: something of its own
      }
    }
  }
  return any_high && ground_inside ? high : 0;
}

std::uint32_t sliver_in_order(const std::vector<Ret>& rs, std::int32_t g) {
  PassStats s;
  for (std::size_t i = 0; i < rs.size(); ++i) {
    note_edges(s, rs[i].e, rs[i].z, i == 0, g);
  }
  return sliver_edges(s, g);
}

}  // namespace

// The order returns arrive in must not make a sliver: each is judged against the lowest
// return so far, and a lower one may come later (review finding: a 0.9 m return near the
// east edge, taken as ground while it was the lowest, left out of the high edges once the
// ground came, so the cell read as a sliver of its north neighbour while a return 0.9 m up
// lay nowhere near north).
TEST_CASE("far edges: the arrival order never makes a sliver the set of returns is not",
          "[terrain][edges]") {
  const std::int32_t g = 100;
  // The finding's case, in all six orders: never a sliver (0.9 m near east, 0.5 m near north).
  std::vector<Ret> rs{{0.90F, kEdgeEast}, {0.00F, 0}, {0.50F, kEdgeNorth}};
  REQUIRE(sliver_of_set(rs, g) == 0);
  std::sort(rs.begin(), rs.end(), [](const Ret& a, const Ret& b) { return a.z < b.z; });
  int orders = 0;
  do {
    CHECK(sliver_in_order(rs, g) == 0);
    ++orders;
  } while (std::next_permutation(rs.begin(), rs.end(),
                                 [](const Ret& a, const Ret& b) { return a.z < b.z; }));
  CHECK(orders == 6);
  // A face along the north edge over ground inside the cell: a sliver of north in every
  // order (the pending returns cost nothing here), the face's first return arriving first
  // included.
  std::vector<Ret> face{{0.00F, 0},
                        {0.02F, 0},
                        {0.30F, kEdgeNorth},
                        {0.50F, kEdgeNorth},
                        {0.90F, kEdgeNorth | kEdgeEast}};
  REQUIRE(sliver_of_set(face, g) == kEdgeNorth);
  orders = 0;
  do {
    CHECK(sliver_in_order(face, g) == kEdgeNorth);
    ++orders;
  } while (std::next_permutation(face.begin(), face.end(),
                                 [](const Ret& a, const Ret& b) { return a.z < b.z; }));
  CHECK(orders == 120);
  // Random sets in random orders: the edges found are always among those of the set (fewer
  // are allowed: the pending returns are ANDed in together, some still inside the band).
  std::mt19937 rng(20261218);
  std::uniform_int_distribution<int> cm(-40, 120);
  std::uniform_int_distribution<int> bits(0, 3);
  const std::array<std::uint32_t, 4> pick{0, kEdgeNorth, kEdgeEast, kEdgeNorth | kEdgeEast};
  int slivers = 0;
  for (int t = 0; t < 4000; ++t) {
    std::vector<Ret> set(2 + static_cast<std::size_t>(t % 6));
    for (Ret& r : set) {
      r = {0.01F * static_cast<float>(cm(rng)), pick[static_cast<std::size_t>(bits(rng))]};
    }
    const std::uint32_t want = sliver_of_set(set, g);
    slivers += want != 0 ? 1 : 0;
    for (int k = 0; k < 4; ++k) {
      std::shuffle(set.begin(), set.end(), rng);
      const std::uint32_t got = sliver_in_order(set, g);
      CHECK((got & ~want) == 0);
    }
  }
  CHECK(slivers > 200);  // the random sets do reach the sliver branch
}
