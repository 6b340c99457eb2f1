// The face-edge rule (core/trav/step/face_edge.hpp) keeps incremental and full recomputation
// bit for bit equal: a sliver's verdict reads its neighbour across the line, which may lie in
// another block and change in another update. Boxes whose faces stand on fine-cell lines (and
// a centimetre or two off them), seen by a lidar moving between them; each pose's returns
// ingested as real rays (map.ingest, so the far edges are set), the window scrolled, and
// updates skipped at random so that a sliver and the cell beyond it change in different
// updates. Negative control: the same replay with claim_edge_faces off publishes different
// cells, so the equality is about cells the rule decided.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "core/terrain/terrain_map.hpp"
#include "core/trav/grid/trav_grid.hpp"

using namespace terrastat;

namespace {

constexpr double kLidarZ = 1.8;

bool same_cells(const TravGrid& a, const TravGrid& b) {
  const auto sa = a.layer().slots();
  const auto sb = b.layer().slots();
  return a.layer().window().origin() == b.layer().window().origin() && sa.size() == sb.size() &&
         std::memcmp(sa.data(), sb.data(), sa.size_bytes()) == 0;
}

struct Box {
  double x0, y0, x1, y1, h;  // metres, map frame
};

// The returns a lidar at (vx, vy) gets from the ground and the boxes' faces that look at it,
// as sensor-frame points (yaw 0, level): ground on a polar grid, each face sampled bottom to
// top with range noise across it.
std::vector<LidarPoint> look(const std::vector<Box>& boxes, double vx, double vy,
                             std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, 0.015);
  std::vector<LidarPoint> pts;
  const auto put = [&](double x, double y, double z) {
    LidarPoint p;
    p.x = static_cast<float>(x - vx);
    p.y = static_cast<float>(y - vy);
    p.z = static_cast<float>(z - kLidarZ);
    pts.push_back(p);
  };
  for (double r = 1.5; r < 7.0; r += 0.12) {
    for (double a = 0.0; a < 6.283; a += 0.03) {
      const double x = vx + r * std::cos(a);
      const double y = vy + r * std::sin(a);
      const bool inside = std::any_of(boxes.begin(), boxes.end(), [&](const Box& b) {
        return x >= b.x0 && x < b.x1 && y >= b.y0 && y < b.y1;
      });
      if (!inside) {
        put(x, y, 0.0);
      }
    }
  }
  for (const Box& b : boxes) {
    for (double t = 0.0; t < 1.0; t += 0.04) {
      for (double z = 0.05; z < b.h; z += 0.1) {
        if (vx < b.x0) {  // the west face, seen from the west
          put(b.x0 + noise(rng), b.y0 + t * (b.y1 - b.y0), z);
        }
        if (vy < b.y0) {  // the south face
          put(b.x0 + t * (b.x1 - b.x0), b.y0 + noise(rng), z);
        }
      }
    }
  }
  return pts;
}

struct Replay {
  TerrainMap map;
  TravGrid inc;
  TravGrid full;
  explicit Replay(const TravConfig& cfg, const TerrainMapConfig& mc)
      : map(mc, 0.0, 0.0), inc(map, cfg), full(map, cfg) {}
};

}  // namespace

TEST_CASE("face-edge rule: incremental equals full, slivers across blocks and updates",
          "[trav][fine][face][incremental]") {
  // Faces on fine-cell lines (multiples of 0.2 m), on coarse lines (0.4 m), and 1–2 cm off.
  const std::vector<Box> boxes{{3.2, -1.0, 4.0, 1.0, 1.0},
                               {-0.6, 3.6, 0.6, 4.4, 0.8},
                               {5.99, 2.41, 6.8, 3.2, 0.6},
                               {1.6, -4.01, 2.4, -3.2, 1.2},
                               {-4.0, -1.2, -3.2, -0.42, 0.7}};
  TerrainMapConfig mc;
  mc.cells_x = 80;  // 16 m: the walk below scrolls it
  mc.cells_y = 80;
  TravConfig on;
  REQUIRE(on.claim_edge_faces);  // the default
  TravConfig off = on;
  off.claim_edge_faces = false;
  Replay a(on, mc);
  Replay b(off, mc);
  std::mt19937_64 rng(1218);
  std::mt19937_64 rng_b(1218);  // the same returns for the control
  std::uniform_int_distribution<int> dice(0, 99);
  Pose pose;
  pose.sigma.roll = 0.002;
  pose.sigma.pitch = 0.002;
  Extrinsic mount;
  mount.z = kLidarZ;
  std::size_t mismatches = 0;
  std::size_t updates = 0;
  std::size_t differ_from_control = 0;
  std::size_t sliver_cells = 0;
  for (int it = 0; it < 60; ++it) {
    // A loop around the boxes, a pose every 0.5 rad, with a jitter off the lines.
    const double ang = 0.5 * it;
    pose.x = 1.0 + 1.5 * std::cos(ang) + 0.013 * (it % 7);
    pose.y = 0.5 + 1.5 * std::sin(ang) - 0.011 * (it % 5);
    pose.t_ns = static_cast<TimeNs>(it) * 100'000'000;
    const std::vector<LidarPoint> pts = look(boxes, pose.x, pose.y, rng);
    const std::vector<LidarPoint> pts_b = look(boxes, pose.x, pose.y, rng_b);
    for (Replay* r : {&a, &b}) {
      r->map.scroll_to(pose.x, pose.y, nullptr);
    }
    REQUIRE(a.map.ingest(pts, pose, mount).accepted > 0);
    REQUIRE(b.map.ingest(pts_b, pose, mount).accepted > 0);
    if (dice(rng) < 35 && it != 59) {
      continue;  // several poses between two updates: a sliver and its neighbour change apart
    }
    for (Replay* r : {&a, &b}) {
      r->inc.update(r->map, nullptr);
      r->full.recompute_all(r->map, nullptr);
    }
    ++updates;
    mismatches += same_cells(a.inc, a.full) ? 0U : 1U;
    differ_from_control += same_cells(a.full, b.full) ? 0U : 1U;
  }
  const RingWindow& w = a.map.window();
  for (std::int32_t j = 0; j < w.ny(); ++j) {
    for (std::int32_t i = 0; i < w.nx(); ++i) {
      const CellIndex c{w.origin().x + i, w.origin().y + j};
      const CellStats* s = a.map.find(c);
      if (s != nullptr && !s->empty() &&
          sliver_edges(a.map.pass_stats(w.slot(c)), a.map.edge_ground_mm()) != 0) {
        ++sliver_cells;
      }
    }
  }
  INFO("updates " << updates << ", sliver cells " << sliver_cells);
  CHECK(mismatches == 0);
  CHECK(updates > 30);
  CHECK(sliver_cells > 20);        // the scene does put faces on cell edges
  CHECK(differ_from_control > 0);  // and the rule changes what is published
}
