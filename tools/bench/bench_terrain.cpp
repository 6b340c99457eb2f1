// Terrain map benchmark: ingest ns/point at the origin and with the ring wrapped, and the
// cost of a scroll. Prints `name: value unit` lines. Not a test.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "core/terrain/terrain_map.hpp"
#include "tools/sim/drive.hpp"

namespace {

// Thread CPU time: on a shared machine, wall time would charge us for other processes.
struct Clock {
  using duration = std::chrono::nanoseconds;
  using time_point = std::chrono::time_point<Clock, duration>;
  static time_point now() noexcept {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return time_point(duration(std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec));
  }
};

std::vector<terrastat::LidarPoint> random_points(std::size_t n) {
  std::mt19937_64 rng(2013);
  std::uniform_real_distribution<float> xy(-29.0F, 29.0F);
  std::normal_distribution<float> z(-1.6F, 0.2F);
  std::vector<terrastat::LidarPoint> pts(n);
  for (auto& p : pts) {
    p.x = xy(rng);
    p.y = xy(rng);
    p.z = z(rng);
  }
  return pts;
}

double ns_per_point(terrastat::TerrainMap& map, const std::vector<terrastat::LidarPoint>& pts,
                    const terrastat::Pose& pose) {
  double best = 1e30;
  for (int rep = 0; rep < 7; ++rep) {
    const auto t0 = Clock::now();
    const auto c = map.ingest(pts, pose, terrastat::Extrinsic{});
    const auto t1 = Clock::now();
    if (c.accepted < pts.size() * 9 / 10) {
      std::fprintf(stderr, "bench: only %llu of %zu points accepted\n",
                   static_cast<unsigned long long>(c.accepted), pts.size());
    }
    best = std::min(best, std::chrono::duration<double, std::nano>(t1 - t0).count() /
                              static_cast<double>(pts.size()));
  }
  return best;
}

// Mean cost of scrolling back and forth by `cells` along x, with every cell populated.
double scroll_ns(std::int32_t block_cells, std::int32_t cells) {
  terrastat::TerrainMapConfig cfg;
  cfg.block_cells = block_cells;
  terrastat::TerrainMap map(cfg);
  for (auto& p : random_points(400000)) {
    map.add_sample(p.x, p.y, p.z, 1.0);
  }
  struct Null final : terrastat::CellSink {
    void absorb(terrastat::CellIndex, const terrastat::CellStats&) noexcept override {}
  } sink;
  const double step = cfg.resolution_m * cells;
  constexpr int kReps = 2000;
  const auto t0 = Clock::now();
  for (int i = 0; i < kReps; ++i) {
    map.scroll_to((i % 2 == 0 ? step : 0.0) + 0.5 * cfg.resolution_m, 0.0, &sink);
  }
  const auto t1 = Clock::now();
  return std::chrono::duration<double, std::nano>(t1 - t0).count() / kReps;
}

// Real scans arrive in azimuth order, so consecutive returns hit neighbouring cells: the
// simulated VLP-16 sectors of a short drive, each ingested with its own reported pose.
double scan_ns_per_point() {
  terrastat::sim::DriveConfig drive;
  drive.length_m = 4.0;
  const auto seq = terrastat::sim::simulate_drive(terrastat::sim::Scene::demo(),
                                                  terrastat::sim::LidarModel::vlp16(), drive);
  std::size_t n = 0;
  for (const auto& b : seq.batches) {
    n += b.points.size();
  }
  terrastat::TerrainMap map(terrastat::TerrainMapConfig{});
  double best = 1e30;
  for (int rep = 0; rep < 7; ++rep) {
    const auto t0 = Clock::now();
    for (const auto& b : seq.batches) {
      map.ingest(b.points, b.reported, seq.mount);
    }
    const auto t1 = Clock::now();
    best = std::min(
        best, std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(n));
  }
  return best;
}

}  // namespace

int main() {
  constexpr std::size_t kPoints = 1'000'000;
  const auto pts = random_points(kPoints);
  terrastat::TerrainMapConfig cfg;  // the default 300 x 300 x 0.2 m map
  terrastat::Pose pose;
  pose.z = 0.0;
  pose.sigma.roll = 0.01;
  pose.sigma.pitch = 0.01;
  pose.yaw = 0.3;

  terrastat::TerrainMap at_origin(cfg);
  std::printf("ingest_origin: %.2f ns/point\n", ns_per_point(at_origin, pts, pose));

  // Wrapped: the ring origin sits mid-buffer in both axes, so about three quarters of the
  // returns land in cells whose slot index wrapped.
  terrastat::TerrainMap wrapped(cfg);
  pose.x = 137 * cfg.resolution_m;
  pose.y = -89 * cfg.resolution_m;
  wrapped.scroll_to(pose.x, pose.y, nullptr);
  const auto o = wrapped.window().origin();
  std::printf("wrap_offset: %d,%d cells\n", terrastat::floor_mod(o.x, cfg.cells_x),
              terrastat::floor_mod(o.y, cfg.cells_y));
  std::printf("ingest_wrapped: %.2f ns/point\n", ns_per_point(wrapped, pts, pose));

  std::printf("ingest_vlp16_scan_order: %.2f ns/point\n", scan_ns_per_point());
  std::printf("scroll_1_cell: %.0f ns\n", scroll_ns(1, 1));
  std::printf("scroll_10_cells: %.0f ns\n", scroll_ns(1, 10));
  std::printf("scroll_1_block_2_cells: %.0f ns\n", scroll_ns(2, 2));
  std::printf("map_bytes: %zu bytes\n", at_origin.slots().size_bytes());
  return 0;
}
