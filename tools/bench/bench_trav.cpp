// Traversability update cost on the default 300 x 300 terrain map (150 x 150 cells), with
// ratios to floors measured in the same process (issue 15): the full update against one
// read-and-write memory pass over as many bytes as the terrain map holds, and every
// incremental update against the full update, sampled in alternation with it.
// Target: incremental after one VLP-16 revolution <= 0.25 x full.
//
// The machine is shared: wall time is inflated by other processes, so each figure is also
// taken in thread CPU time (CLOCK_THREAD_CPUTIME_ID), and the minimum over repetitions is
// the figure closest to an unloaded core. One revolution is cast with the simulator
// (LidarModel::vlp16 at 10 Hz: 0.2° azimuth steps, 16 beams) on flat ground from a lidar
// 1.8 m up; the older uniform model (29 000 returns spread over 2–20 m) is kept for
// comparison with the earlier figures.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string_view>
#include <vector>

#include "core/terrain/terrain_map.hpp"
#include "core/trav/grid/trav_grid.hpp"
#include "tools/bench/floors.hpp"
#include "tools/sim/lidar_sim.hpp"
#include "tools/sim/scene.hpp"

using namespace terrastat;

namespace {

double now_ms(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

struct Samples {
  std::vector<double> cpu;
  std::vector<double> wall;
};

template <class F>
auto timed(Samples& s, F&& f) {
  const double c0 = now_ms(CLOCK_THREAD_CPUTIME_ID);
  const double w0 = now_ms(CLOCK_MONOTONIC);
  auto r = f();
  s.wall.push_back(now_ms(CLOCK_MONOTONIC) - w0);
  s.cpu.push_back(now_ms(CLOCK_THREAD_CPUTIME_ID) - c0);
  return r;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void print(const char* name, const Samples& s) {
  std::printf("%s_cpu_min: %.4f ms\n", name, *std::min_element(s.cpu.begin(), s.cpu.end()));
  std::printf("%s_cpu_median: %.4f ms\n", name, median(s.cpu));
  std::printf("%s_wall_min: %.4f ms\n", name, *std::min_element(s.wall.begin(), s.wall.end()));
  std::printf("%s_wall_median: %.4f ms\n", name, median(s.wall));
}

// Ground with noise everywhere, so every cell is known and every P(O) is evaluated.
void fill(TerrainMap& map, std::mt19937_64& rng) {
  std::normal_distribution<double> z(0.0, 0.03);
  const RingWindow& w = map.window();
  for (std::int32_t ly = 0; ly < w.ny(); ++ly) {
    for (std::int32_t lx = 0; lx < w.nx(); ++lx) {
      const double x = (w.origin().x + lx + 0.5) * map.resolution();
      const double y = (w.origin().y + ly + 0.5) * map.resolution();
      for (int k = 0; k < 3; ++k) {
        map.add_sample(x, y, z(rng), 400.0);
      }
    }
  }
}

// The earlier model: 29 000 returns uniform in azimuth and in range over 2–20 m.
void uniform_revolution(TerrainMap& map, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> az(0.0, 6.283185307179586);
  std::uniform_real_distribution<double> r(2.0, 20.0);
  std::normal_distribution<double> z(0.0, 0.03);
  for (int k = 0; k < 29000; ++k) {
    const double a = az(rng);
    const double rr = r(rng);
    map.add_sample(rr * std::cos(a), rr * std::sin(a), z(rng), 400.0);
  }
}

// One VLP-16 revolution on flat ground, in the sensor frame (the same at every position).
std::vector<LidarPoint> vlp16_revolution(const Extrinsic& mount) {
  sim::Scene flat;
  flat.slope_x = 0.0;
  flat.undulation = 0.0;
  flat.base = 0.0;
  sim::LidarModel m = sim::LidarModel::vlp16();
  m.azimuth_step_rad = 0.2 * 3.14159265358979323846 / 180.0;  // 1800 steps at 10 Hz
  m.max_range_m = 100.0;                                      // VLP-16 data sheet
  m.march_step_m = 0.2;
  std::mt19937_64 rng(5);
  std::vector<LidarPoint> pts;
  sim::cast_sector(flat, m, Pose{}, mount, 0.0, 2.0 * 3.14159265358979323846, 0, rng, pts);
  return pts;
}

struct Run {
  Samples t;
  std::vector<double> blocks;
  std::vector<double> cells;
};

void print_run(const char* name, const Run& r) {
  print(name, r.t);
  std::printf("%s_changed_blocks: %.0f blocks\n", name, median(r.blocks));
  std::printf("%s_cells_computed: %.0f cells\n", name, median(r.cells));
}

void record(Run& r, const TravUpdateStats& st) {
  r.blocks.push_back(static_cast<double>(st.blocks_changed));
  r.cells.push_back(static_cast<double>(st.cells_computed));
}

// Full updates in alternation with memory passes over a buffer the size of the terrain map.
Samples full_vs_memory(TravGrid& grid, const TerrainMap& map, int reps, double& memory_min) {
  bench::AlignedBytes bytes(map.slots().size_bytes());
  Samples full;
  memory_min = 1e300;
  for (int it = 0; it < reps; ++it) {
    timed(full, [&] { return grid.recompute_all(map, nullptr); });
    const double c0 = now_ms(CLOCK_THREAD_CPUTIME_ID);
    bench::memory_pass(bytes.span());
    memory_min = std::min(memory_min, now_ms(CLOCK_THREAD_CPUTIME_ID) - c0);
  }
  return full;
}

double min_of(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

constexpr int kReps = 300;

// Incremental updates after one static VLP-16 revolution, each followed by a full update
// (which leaves the change marks alone) so that both see the same load; then the drain alone.
// Returns the full update's samples (the incremental figures' floor).
Samples static_revolution(TerrainMap& map, TravGrid& grid, const std::vector<LidarPoint>& rev,
                          const Extrinsic& mount) {
  Run still;
  Samples full_still;
  for (int it = 0; it < kReps; ++it) {
    map.ingest(rev, Pose{}, mount);
    record(still, timed(still.t, [&] { return grid.update(map, nullptr); }));
    timed(full_still, [&] { return grid.recompute_all(map, nullptr); });
  }
  print_run("trav_incremental_vlp16_static", still);
  bench::print_ratio("trav_incremental_vlp16_static_vs_full",
                     min_of(still.t.cpu) / min_of(full_still.cpu));
  // Of that, TerrainMap::drain_changed_blocks alone (core/terrain: it visits every block
  // flag of the window, changed or not), after the same ingest.
  Samples drain;
  for (int it = 0; it < kReps; ++it) {
    map.ingest(rev, Pose{}, mount);
    timed(drain, [&] {
      std::size_t n = 0;
      map.drain_changed_blocks([&](CellIndex) { ++n; });
      return n;
    });
  }
  print("terrain_drain_changed_blocks_vlp16", drain);
  bench::print_ratio("terrain_drain_changed_blocks_vlp16_vs_full",
                     min_of(drain.cpu) / min_of(full_still.cpu));
  grid.recompute_all(map, nullptr);  // the drained changes, so the next runs start clean
  return full_still;
}

}  // namespace

// Usage: bench_trav [fine_step|paper] — the step detector (traversability.method), the
// default's by default; the printed names are the same for both, so runs compare line by line.
int main(int argc, char** argv) {
  TravConfig config;
  if (argc > 1) {
    const std::string_view m = argv[1];
    if (m == "paper") {
      config.method = TravMethod::kPaper;
    } else if (m != "fine_step") {
      std::fprintf(stderr, "usage: bench_trav [fine_step|paper]\n");
      return 2;
    }
  }
  std::fprintf(stderr, "bench_trav: method %s\n",
               config.method == TravMethod::kPaper ? "paper" : "fine_step");
  TerrainMap map{TerrainMapConfig{}};
  TravGrid grid(map, config);
  std::mt19937_64 rng(1);
  fill(map, rng);
  grid.update(map, nullptr);

  double memory_min = 0.0;
  const Samples full = full_vs_memory(grid, map, kReps, memory_min);
  print("trav_full_update", full);
  std::printf("terrain_map_memory_pass_cpu_min: %.4f ms\n", memory_min);
  bench::print_ratio("trav_full_update_vs_memory_pass", min_of(full.cpu) / memory_min);

  Extrinsic mount;
  mount.z = 1.8;
  const std::vector<LidarPoint> rev = vlp16_revolution(mount);
  std::printf("vlp16_returns_per_revolution: %zu returns\n", rev.size());
  const Samples full_still = static_revolution(map, grid, rev, mount);
  Run uniform;
  for (int it = 0; it < kReps; ++it) {
    uniform_revolution(map, rng);
    record(uniform, timed(uniform.t, [&] { return grid.update(map, nullptr); }));
  }
  print_run("trav_incremental_uniform29k", uniform);

  // Driving at 5 m/s: 0.5 m per revolution, so the window scrolls one 0.4 m block on most.
  Run moving;
  Pose pose;
  for (int it = 0; it < kReps; ++it) {
    pose.x += 0.5;
    map.scroll_to(pose.x, pose.y, nullptr);
    map.ingest(rev, pose, mount);
    record(moving, timed(moving.t, [&] { return grid.update(map, nullptr); }));
  }
  print_run("trav_incremental_vlp16_5mps", moving);
  bench::print_ratio("trav_incremental_vlp16_5mps_vs_full",
                     min_of(moving.t.cpu) / min_of(full_still.cpu));

  return 0;
}
