// A face standing on the line between two traversability cells (core/trav/step/face_edge.hpp):
// range noise puts the returns of its first centimetres on both sides of the line. Hand-built
// scenes, one lidar at the origin 1.8 m up, 0.2 m fine cells, 0.4 m cells, the default zone
// (0.05 m): a 1 m box whose west face stands at x0, its top seen, ground in front of it.
//   x0 = 3.2 (a cell boundary): the face's returns within 3 cm in front of the line are all
//     the fine cell [3.0, 3.2) holds, so that cell is a sliver of the face; the cell
//     [2.8, 3.2) holds only ground and the sliver and must not be called an obstacle, the box's
//     cell [3.2, 3.6) must.
//   x0 = 3.12 (8 cm inside [2.8, 3.2), beyond the zone): that cell holds the face and must stay
//     an obstacle.
// Negative control: the same scene with the rule off (claim_edge_faces = false) calls the cell in
// front of the line an obstacle at 95 %, the false call the rule removes.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "core/terrain/terrain_map.hpp"
#include "core/trav/grid/trav_grid.hpp"
#include "core/trav/step/fine_step.hpp"

using namespace terrastat;

namespace {

constexpr float kLidarZ = 1.8F;

void add(std::vector<LidarPoint>& pts, double x, double y, double z) {
  LidarPoint p;
  p.x = static_cast<float>(x);
  p.y = static_cast<float>(y);
  p.z = static_cast<float>(z) - kLidarZ;
  pts.push_back(p);
}

// Ground (z = 0) in front of the face on x ∈ [1.0, 3.0) (the strip just in front of it unseen,
// as the rings of a lidar leave it at range), the face at x0 (heights 0.05 .. 0.95,
// returns 1–3 cm either side of the line: the range noise), the box's top (z = 1) beyond it to
// x0 + 0.8; y in [−0.6, 0.6). One pose.
TerrainMap scene(double x0, double ground_end = 3.0) {
  TerrainMapConfig cfg;
  cfg.cells_x = 60;
  cfg.cells_y = 60;
  TerrainMap map(cfg, 0.0, 0.0);
  std::vector<LidarPoint> pts;
  for (double y = -0.575; y < 0.6; y += 0.05) {
    for (double x = 1.025; x < ground_end; x += 0.05) {
      add(pts, x, y, 0.0);
    }
    for (int k = 0; k < 10; ++k) {
      const double off = 0.01 * (k % 3 + 1);
      add(pts, x0 - off, y, 0.05 + 0.1 * k);
      add(pts, x0 + off, y, 0.05 + 0.1 * k);
    }
    for (double x = x0 + 0.045; x < x0 + 0.8; x += 0.05) {
      add(pts, x, y, 1.0);
    }
  }
  Pose pose;
  pose.sigma.roll = 0.001;
  pose.sigma.pitch = 0.001;
  Extrinsic mount;
  mount.z = kLidarZ;
  REQUIRE(map.ingest(pts, pose, mount).accepted == pts.size());
  return map;
}

const TravCell& at(const TravGrid& g, double x, double y) {
  const TravCell* c = g.layer().find(CellIndex{static_cast<std::int32_t>(std::floor(x / 0.4)),
                                               static_cast<std::int32_t>(std::floor(y / 0.4))});
  REQUIRE(c != nullptr);
  return *c;
}

}  // namespace

TEST_CASE("face on a cell boundary: the sliver in front of it is the cell's beyond",
          "[trav][fine][face]") {
  const TerrainMap map = scene(3.2);
  // The map's view: the fine cell in front of the line holds only returns along its east edge.
  CHECK(map.pass_stats(map.window().slot(map.cell_of(3.1, 0.1))).all_far_edges() == kEdgeEast);
  TravConfig cfg;
  TravGrid on(map, cfg);
  on.recompute_all(map, nullptr);
  cfg.claim_edge_faces = false;
  TravGrid off(map, cfg);
  off.recompute_all(map, nullptr);
  for (const double y : {-0.4, 0.0, 0.2}) {
    const TravCell& front = at(on, 3.0, y);
    const TravCell& box = at(on, 3.4, y);
    // The ground and the sliver: a sliver is no higher end, the ground is flat.
    CHECK(front.known());
    CHECK(front.p_flat >= 0.95F);
    CHECK(trinary(front, 0.95) == Trinary::kFree);
    CHECK(box.p_obstacle >= 0.99F);
    // Negative control: without the rule the sliver's spread is a rise in the front cell.
    CHECK(at(off, 3.0, y).p_obstacle >= 0.95F);
    CHECK(at(off, 3.4, y).p_obstacle >= 0.99F);
    // Nothing else moves: the ground further in front is the same either way.
    CHECK(at(on, 2.6, y).p_obstacle == at(off, 2.6, y).p_obstacle);
  }
}

TEST_CASE("face on a cell boundary with ground seen in front of it, inside the sliver's cell",
          "[trav][fine][face]") {
  // Ground up to 3.15 m: the fine cell [3.0, 3.2) holds ground inside and the face's first
  // centimetres along its east edge (as on a drive, where another pose sees that ground).
  const TerrainMap map = scene(3.2, 3.15);
  const PassStats p = map.pass_stats(map.window().slot(map.cell_of(3.1, 0.1)));
  CHECK(p.all_far_edges() == 0);
  CHECK(sliver_edges(p, map.edge_ground_mm()) == kEdgeEast);
  TravConfig cfg;
  TravGrid on(map, cfg);
  on.recompute_all(map, nullptr);
  cfg.claim_edge_faces = false;
  TravGrid off(map, cfg);
  off.recompute_all(map, nullptr);
  for (const double y : {-0.4, 0.0, 0.2}) {
    CHECK(trinary(at(on, 3.0, y), 0.95) == Trinary::kFree);
    CHECK(at(on, 3.4, y).p_obstacle >= 0.99F);
    CHECK(at(off, 3.0, y).p_obstacle >= 0.95F);  // negative control
  }
}

TEST_CASE("face just inside a cell (beyond the zone): that cell holds it", "[trav][fine][face]") {
  const TerrainMap map = scene(3.12);
  CHECK(map.pass_stats(map.window().slot(map.cell_of(3.1, 0.1))).all_far_edges() == 0);
  const TravConfig cfg;
  TravGrid on(map, cfg);
  on.recompute_all(map, nullptr);
  for (const double y : {-0.4, 0.0, 0.2}) {
    CHECK(at(on, 3.0, y).p_obstacle >= 0.99F);
    CHECK(at(on, 3.4, y).p_obstacle >= 0.99F);
  }
}

TEST_CASE("face on a cell boundary seen from the other side: the rule follows the rays",
          "[trav][fine][face]") {
  // The scene mirrored (x → −x): the box at x < −3.2, the lidar still at the origin, so the
  // sliver is in [−3.2, −3.0), along its west edge, and the cell [−3.2, −2.8) must be free.
  TerrainMapConfig mc;
  mc.cells_x = 60;
  mc.cells_y = 60;
  TerrainMap map(mc, 0.0, 0.0);
  std::vector<LidarPoint> pts;
  for (double y = -0.575; y < 0.6; y += 0.05) {
    for (double x = 1.025; x < 3.0; x += 0.05) {
      add(pts, -x, y, 0.0);
    }
    for (int k = 0; k < 10; ++k) {
      const double off = 0.01 * (k % 3 + 1);
      add(pts, -(3.2 - off), y, 0.05 + 0.1 * k);
      add(pts, -(3.2 + off), y, 0.05 + 0.1 * k);
    }
    for (double x = 3.245; x < 4.0; x += 0.05) {
      add(pts, -x, y, 1.0);
    }
  }
  Pose pose;
  Extrinsic mount;
  mount.z = kLidarZ;
  REQUIRE(map.ingest(pts, pose, mount).accepted == pts.size());
  CHECK(map.pass_stats(map.window().slot(map.cell_of(-3.1, 0.1))).all_far_edges() == kEdgeWest);
  const TravConfig cfg;
  TravGrid on(map, cfg);
  on.recompute_all(map, nullptr);
  CHECK(trinary(at(on, -3.0, 0.1), 0.95) == Trinary::kFree);
  CHECK(at(on, -3.4, 0.1).p_obstacle >= 0.99F);
}

namespace {

// A 0.4 m step whose face stands on the line x = 3.2 (a cell boundary): ground (z = 0) on
// x ∈ [1.0, 3.0), the strip in front of the face unseen; the face's returns 1–3 cm beyond the
// line (0.05 .. 0.35 m up); its top's corner returns 1–3 cm in front of the line at the top's
// height (range noise shortening a ray that grazes the corner), so the fine cell [3.0, 3.2)
// holds nothing but returns 0.4 m up along its east edge. `top_beyond`: the step's top
// (z = 0.4) goes on to 4.0 m; else beyond the line is ground (z = 0): a 3 cm plank standing in
// the last centimetres of [3.0, 3.2). One pose.
TerrainMap corner_scene(bool top_beyond) {
  TerrainMapConfig cfg;
  cfg.cells_x = 60;
  cfg.cells_y = 60;
  TerrainMap map(cfg, 0.0, 0.0);
  std::vector<LidarPoint> pts;
  for (double y = -0.575; y < 0.6; y += 0.05) {
    for (double x = 1.025; x < 3.0; x += 0.05) {
      add(pts, x, y, 0.0);
    }
    for (int k = 0; k < 3; ++k) {
      add(pts, 3.2 - 0.01 * (k + 1), y, 0.4);
    }
    for (int k = 0; k < 4; ++k) {
      add(pts, 3.2 + 0.01 * (k % 3 + 1), y, top_beyond ? 0.05 + 0.1 * k : 0.0);
    }
    for (double x = 3.245; x < 4.0; x += 0.05) {
      add(pts, x, y, top_beyond ? 0.4 : 0.0);
    }
  }
  Pose pose;
  pose.sigma.roll = 0.001;
  pose.sigma.pitch = 0.001;
  Extrinsic mount;
  mount.z = kLidarZ;
  REQUIRE(map.ingest(pts, pose, mount).accepted == pts.size());
  return map;
}

FineDerived derived_at(const TerrainMap& map, const TravConfig& cfg, double x, double y) {
  const std::size_t s = map.window().slot(map.cell_of(x, y));
  return derive_fine(map.slots()[s], map.pass_stats(s), cfg);
}

}  // namespace

TEST_CASE("a step's top corner in front of the line: the cell beyond reaches as high",
          "[trav][fine][face]") {
  const TerrainMap map = corner_scene(true);
  TravConfig cfg;
  // Hand-worked: the front fine cell is flat at 0.4 m (lo = hi = 0.4), the neighbour beyond
  // holds the face and the top (mean 0.3, spread 0.12 m: lo ≈ 0.18, hi ≈ 0.42). The neighbour
  // does not reach the front cell's bottom plus Δz_max (0.75 m), the first test of the rule;
  // it spans the front cell's heights (top above its top, bottom below its bottom, each beyond
  // two standard deviations of the means' difference, a few mm here), the second: any rise
  // the front cell makes, the neighbour makes too.
  const FineDerived f = derived_at(map, cfg, 3.1, 0.1);
  const FineDerived o = derived_at(map, cfg, 3.3, 0.1);
  REQUIRE(f.valid);
  REQUIRE(o.valid);
  CHECK(f.lo == Approx(0.4).margin(1e-3));
  CHECK(f.hi == Approx(0.4).margin(1e-3));
  CHECK(o.hi < f.lo + cfg.dz_max_m);
  CHECK(o.hi >= f.hi - 2.0 * std::sqrt(f.var + o.var));
  CHECK(o.lo <= f.lo - 2.0 * std::sqrt(f.var + o.var));
  CHECK(map.pass_stats(map.window().slot(map.cell_of(3.1, 0.1))).all_far_edges() == kEdgeEast);
  TravGrid on(map, cfg);
  on.recompute_all(map, nullptr);
  cfg.claim_edge_faces = false;
  TravGrid off(map, cfg);
  off.recompute_all(map, nullptr);
  for (const double y : {-0.4, 0.0, 0.2}) {
    CHECK(trinary(at(on, 3.0, y), 0.95) == Trinary::kFree);
    CHECK(at(on, 3.4, y).p_obstacle >= 0.99F);
    // Negative control: without the rule the corner's returns are a 0.4 m rise over the ground.
    CHECK(at(off, 3.0, y).p_obstacle >= 0.95F);
  }
}

TEST_CASE("a plank on the line with ground beyond: the front cell keeps its rise",
          "[trav][fine][face]") {
  // The same returns in front of the line, but beyond it only ground: the neighbour reaches
  // neither test, so the 0.4 m top along the front cell's edge is the front cell's obstacle.
  const TerrainMap map = corner_scene(false);
  const TravConfig cfg;
  const FineDerived f = derived_at(map, cfg, 3.1, 0.1);
  const FineDerived o = derived_at(map, cfg, 3.3, 0.1);
  REQUIRE(o.valid);
  CHECK(o.hi < f.hi - 2.0 * std::sqrt(f.var + o.var));
  TravGrid on(map, cfg);
  on.recompute_all(map, nullptr);
  for (const double y : {-0.4, 0.0, 0.2}) {
    CHECK(at(on, 3.0, y).p_obstacle >= 0.95F);
  }
}

TEST_CASE("a ring crossing flat ground along a cell's far edge: no face, the cell stays known",
          "[trav][fine][face]") {
  // Flat ground (z = 0): the fine cells [2.8, 3.0) unseen, [3.0, 3.2) hit only 1–3 cm in
  // front of its east edge (one ring crossing it at range), the ground beyond seen from 3.2 m
  // on. The neighbour is as high as the front cell but does not reach below it: it holds no
  // face, so the front cell is no sliver and its cell is known and free. (A rule that took
  // any neighbour as high as f would leave the cell [2.8, 3.2) no higher end at all: unknown.)
  TerrainMapConfig mc;
  mc.cells_x = 60;
  mc.cells_y = 60;
  TerrainMap map(mc, 0.0, 0.0);
  std::vector<LidarPoint> pts;
  for (double y = -0.575; y < 0.6; y += 0.05) {
    for (int k = 0; k < 3; ++k) {
      add(pts, 3.2 - 0.01 * (k + 1), y, 0.0);
    }
    for (double x = 3.225; x < 4.0; x += 0.05) {
      add(pts, x, y, 0.0);
    }
  }
  Pose pose;
  pose.sigma.roll = 0.001;
  pose.sigma.pitch = 0.001;
  Extrinsic mount;
  mount.z = kLidarZ;
  REQUIRE(map.ingest(pts, pose, mount).accepted == pts.size());
  CHECK(map.pass_stats(map.window().slot(map.cell_of(3.1, 0.1))).all_far_edges() == kEdgeEast);
  const TravConfig cfg;
  TravGrid on(map, cfg);
  on.recompute_all(map, nullptr);
  for (const double y : {-0.4, 0.0, 0.2}) {
    CHECK(at(on, 3.0, y).known());
    CHECK(trinary(at(on, 3.0, y), 0.95) == Trinary::kFree);
  }
}
