// Traversability update cost on the default 300 x 300 terrain map (150 x 150 cells).
// Targets (issue 3): full <= 0.5 ms, incremental after one lidar revolution <= 0.1 ms.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "core/terrain/terrain_map.hpp"
#include "core/trav/trav_grid.hpp"

using namespace terrastat;

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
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

// One VLP-16 revolution at 10 Hz (~29 000 returns) lands on a few thousand cells within
// ~20 m; model that as a ring of returns around the vehicle.
void revolution(TerrainMap& map, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> az(0.0, 6.283185307179586);
  std::uniform_real_distribution<double> r(2.0, 20.0);
  std::normal_distribution<double> z(0.0, 0.03);
  for (int k = 0; k < 29000; ++k) {
    const double a = az(rng);
    const double rr = r(rng);
    map.add_sample(rr * std::cos(a), rr * std::sin(a), z(rng), 400.0);
  }
}

}  // namespace

int main() {
  TerrainMap map{TerrainMapConfig{}};
  TravGrid grid(map, TravConfig{});
  std::mt19937_64 rng(1);
  fill(map, rng);
  grid.update(map, nullptr);
  std::vector<double> full;
  std::vector<double> inc;
  std::vector<double> changed;
  for (int it = 0; it < 200; ++it) {
    const auto t0 = Clock::now();
    grid.recompute_all(map, nullptr);
    full.push_back(ms_since(t0));
  }
  for (int it = 0; it < 200; ++it) {
    revolution(map, rng);
    const auto t0 = Clock::now();
    const TravUpdateStats st = grid.update(map, nullptr);
    inc.push_back(ms_since(t0));
    changed.push_back(static_cast<double>(st.blocks_changed));
  }
  std::printf("trav_full_update_median: %.4f ms\n", median(full));
  // The VM is shared: the minimum is the closest to an unloaded core.
  std::printf("trav_full_update_min: %.4f ms\n", *std::min_element(full.begin(), full.end()));
  std::printf("trav_full_update_max: %.4f ms\n", *std::max_element(full.begin(), full.end()));
  std::printf("trav_incremental_update_median: %.4f ms\n", median(inc));
  std::printf("trav_incremental_update_min: %.4f ms\n", *std::min_element(inc.begin(), inc.end()));
  std::printf("trav_incremental_update_max: %.4f ms\n", *std::max_element(inc.begin(), inc.end()));
  std::printf("trav_incremental_changed_blocks_median: %.0f blocks\n", median(changed));
  return 0;
}
