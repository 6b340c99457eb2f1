// A terrain and traversability map from points, through the installed terrastat package
// (docs/library.md). A lidar 1.8 m above flat ground at z = 0 sees the ground and the top
// of a 0.6 m box; the program builds the local terrain map, hands it to a global map,
// saves and reloads that map in the project's file format (in memory, and with a path
// argument also as a file through the HAL's atomic storage), runs the step-hazard analysis
// and checks what it knows must come out: ground cells at z = 0, box cells at 0.6 m, the
// reloaded map equal to the saved one, a low P(O) on open ground and a high one at the box.
// usage: terrastat_consumer [MAP.tstat]. Exit 0 when every check holds, 1 otherwise.
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <numbers>
#include <span>
#include <vector>

#include "core/common/byte_io.hpp"
#include "core/common/point.hpp"
#include "core/common/pose.hpp"
#include "core/terrain/global_terrain_map.hpp"
#include "core/terrain/map_file.hpp"
#include "core/terrain/terrain_map.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "core/trav/grid/trav_config.hpp"
#include "core/trav/grid/trav_grid.hpp"
#include "hal/storage/atomic_file.hpp"
#include "hal/storage/file_source.hpp"

namespace {

constexpr double kMountHeight = 1.8;  // lidar above the vehicle origin, metres
constexpr double kBoxTop = 0.6;       // above Δz_max = 0.35 m: an obstacle
constexpr double kBoxX0 = 6.0, kBoxX1 = 7.0, kBoxY0 = -1.0, kBoxY1 = 1.0;

bool in_box(double x, double y) { return x >= kBoxX0 && x < kBoxX1 && y >= kBoxY0 && y < kBoxY1; }

// Sensor-frame returns: a polar pattern on the ground, a dense grid on the box's top.
std::vector<terrastat::LidarPoint> make_points() {
  std::vector<terrastat::LidarPoint> pts;
  for (double r = 1.0; r < 20.0; r += 0.05) {
    for (int k = 0; k < 720; ++k) {
      const double a = k * (2.0 * std::numbers::pi / 720.0);
      const double x = r * std::cos(a);
      const double y = r * std::sin(a);
      if (!in_box(x, y)) {
        terrastat::LidarPoint p;
        p.x = static_cast<float>(x);
        p.y = static_cast<float>(y);
        p.z = static_cast<float>(-kMountHeight);
        pts.push_back(p);
      }
    }
  }
  for (double x = kBoxX0 + 0.025; x < kBoxX1; x += 0.05) {
    for (double y = kBoxY0 + 0.025; y < kBoxY1; y += 0.05) {
      terrastat::LidarPoint p;
      p.x = static_cast<float>(x);
      p.y = static_cast<float>(y);
      p.z = static_cast<float>(kBoxTop - kMountHeight);
      pts.push_back(p);
    }
  }
  return pts;
}

// An in-memory file for the map's save and load.
class Memory final : public terrastat::ByteSink, public terrastat::ByteSource {
 public:
  bool write(std::span<const std::byte> d) noexcept override {
    bytes_.insert(bytes_.end(), d.begin(), d.end());
    return true;
  }
  std::size_t read(std::span<std::byte> out) noexcept override {
    std::size_t n = 0;
    for (; n < out.size() && pos_ < bytes_.size(); ++n) {
      out[n] = bytes_[pos_++];
    }
    return n;
  }
  [[nodiscard]] std::size_t size() const { return bytes_.size(); }

 private:
  std::vector<std::byte> bytes_;
  std::size_t pos_ = 0;
};

int failures = 0;

bool same_cells(const terrastat::GlobalTerrainMap& a, const terrastat::GlobalTerrainMap* b) {
  bool same = b != nullptr && b->cells().size() == a.cells().size();
  for (std::size_t i = 0; same && i < a.cells().size(); ++i) {
    same = b->cells()[i].n == a.cells()[i].n && b->cells()[i].sw == a.cells()[i].sw &&
           b->cells()[i].swd == a.cells()[i].swd && b->cells()[i].swd2 == a.cells()[i].swd2;
  }
  return same;
}

void check(bool ok, const char* what) {
  std::printf("%s: %s\n", ok ? "ok  " : "FAIL", what);
  failures += ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  terrastat::TerrainMapConfig cfg;  // 300 x 300 cells of 0.2 m
  terrastat::TerrainMap local(cfg);
  terrastat::Pose pose;  // the vehicle at the map origin, level, facing east
  terrastat::Extrinsic mount;
  mount.z = kMountHeight;
  const auto points = make_points();
  const auto counts = local.ingest(points, pose, mount);
  std::printf("ingested %zu returns: %llu mapped\n", points.size(),
              static_cast<unsigned long long>(counts.accepted));
  check(counts.accepted == points.size(), "every return lands on the map");

  // Sensor-frame coordinates are float32: a height of 1.8 m carries up to ~1e-7 m of
  // rounding, so 1e-6 m bounds it; the weighted mean of equal heights is that height.
  const auto* ground = local.find(local.cell_of(3.1, 2.1));
  const auto* box = local.find(local.cell_of(6.5, 0.1));
  check(ground != nullptr && !ground->empty() && std::abs(ground->mean()) < 1e-6,
        "ground cell mean elevation is 0 m");
  check(box != nullptr && !box->empty() && std::abs(box->mean() - kBoxTop) < 1e-6,
        "box cell mean elevation is 0.6 m");

  // Traversability on the local map (the default fine-grid step detector).
  const terrastat::TravConfig trav_cfg;
  terrastat::TravGrid trav(local, trav_cfg);
  trav.recompute_all(local, nullptr);
  terrastat::GlobalMapConfig gcfg;
  gcfg.extent_x_m = gcfg.extent_y_m = 60.0;
  gcfg.resolution_m = cfg.resolution_m * cfg.block_cells;  // traversability cells: 0.4 m
  terrastat::GlobalTravMap global_trav(gcfg);
  trav.handover_all(global_trav);
  const auto p_at = [&](double x, double y) {
    const terrastat::CellIndex g{static_cast<std::int32_t>(std::floor(x / gcfg.resolution_m)),
                                 static_cast<std::int32_t>(std::floor(y / gcfg.resolution_m))};
    const auto* c = global_trav.find(g);
    return c != nullptr && c->known() ? c->tau : -1.0;
  };
  const double p_open = p_at(3.1, 2.1);
  const double p_edge = p_at(6.1, 0.1);  // the box cell at its face
  std::printf("P(O): open ground %.3g, at the box face %.3g\n", p_open, p_edge);
  check(p_open >= 0.0 && p_open < 0.05, "open ground is traversable (P(O) < 0.05)");
  check(p_edge > 0.95, "the box's edge is an obstacle (P(O) > 0.95)");

  // The global terrain map, saved and reloaded in the project's map file format.
  gcfg.resolution_m = cfg.resolution_m;
  terrastat::GlobalTerrainMap global(gcfg);
  const std::size_t handed = local.handover_all(global);
  Memory file;
  check(terrastat::save_terrain_map(global, file), "terrain map saved");
  const auto loaded = terrastat::load_terrain_map(file);
  std::printf("global map: %zu cells handed over, file %zu bytes\n", handed, file.size());
  check(same_cells(global, loaded.map.get()), "reloaded map equals the saved one");
  if (argc > 1) {  // the same through a file: written atomically, read back
    terrastat::hal::AtomicFileSink sink(argv[1]);
    check(terrastat::save_terrain_map(global, sink) && sink.commit(), "map file written");
    terrastat::hal::FileSource src(argv[1]);
    const auto from_file = terrastat::load_terrain_map(src);
    check(same_cells(global, from_file.map.get()), "map file reads back equal");
  }
  return failures == 0 ? 0 : 1;
}
