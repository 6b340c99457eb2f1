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
#include <vector>

#include "core/terrain/terrain_map.hpp"
#include "core/trav/grid/trav_grid.hpp"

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
