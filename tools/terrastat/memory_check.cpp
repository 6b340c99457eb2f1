#include "tools/terrastat/memory_check.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "core/terrain/cell_stats.hpp"
#include "core/terrain/pass_stats.hpp"

namespace terrastat::cli {
namespace {

constexpr std::uint64_t kMiB = std::uint64_t{1} << 20;
// Per traversability cell: the coarse cell, dirty flag, two index lists and the layer's
// outputs; a generous bound on trav_grid.hpp's vectors (measured ~90 B, rounded up).
constexpr std::uint64_t kTravBytesPerCell = 128;
constexpr std::uint64_t kGlobalTravBytesPerCell = 24;  // global_trav_map.hpp records

std::uint64_t cells(double extent_m, double resolution_m) {
  if (!(resolution_m > 0.0) || !std::isfinite(extent_m / resolution_m)) {
    return 0;
  }
  return static_cast<std::uint64_t>(std::ceil(extent_m / resolution_m));
}

std::uint64_t meminfo_kib(const std::string& key) {
  std::ifstream in("/proc/meminfo");
  std::string name;
  std::uint64_t value = 0;
  std::string unit;
  while (in >> name >> value >> unit) {
    if (name == key + ":") {
      return value;
    }
  }
  return 0;
}

std::uint64_t vm_size_bytes() {
  std::ifstream in("/proc/self/statm");
  std::uint64_t pages = 0;
  in >> pages;
  return pages * 4096;
}

}  // namespace

std::uint64_t replay_memory_bytes(const sim::ReplayOptions& o) {
  const auto lx = static_cast<std::uint64_t>(std::max(o.local.cells_x, 0));
  const auto ly = static_cast<std::uint64_t>(std::max(o.local.cells_y, 0));
  const auto block = static_cast<std::uint64_t>(std::max(o.local.block_cells, 1));
  // Per fine cell: the moments, the change flag and the per-pose statistics
  // (core/terrain/pass_stats.hpp).
  const std::uint64_t local = lx * ly * (sizeof(CellStats) + 1 + sizeof(PassStats));
  const std::uint64_t trav = (lx / block + 1) * (ly / block + 1) * kTravBytesPerCell;
  // The tiled global maps allocate at most their budgets (checked before they allocate).
  const std::uint64_t tiled =
      (o.global.terrain.memory_budget_mib + o.global.trav.memory_budget_mib) * kMiB;
  // The dense output window, when one is set (else the known tiles, bounded by
  // dense_budget_mib).
  std::uint64_t window = o.global.dense_budget_mib * kMiB;
  if (o.window) {
    const std::uint64_t gx = cells(o.window->extent_x_m, o.window->resolution_m);
    const std::uint64_t gy = cells(o.window->extent_y_m, o.window->resolution_m);
    window =
        gx * gy * sizeof(CellStats) + (gx / block + 1) * (gy / block + 1) * kGlobalTravBytesPerCell;
  }
  return local + trav + tiled + window;
}

std::uint64_t available_memory_bytes() {
  std::uint64_t avail = std::numeric_limits<std::uint64_t>::max();
  const std::uint64_t mem = meminfo_kib("MemAvailable");
  if (mem > 0) {
    avail = (mem + meminfo_kib("SwapFree")) * 1024;
  }
  for (const int res : {RLIMIT_AS, RLIMIT_DATA}) {
    rlimit lim{};
    if (::getrlimit(res, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY) {
      const std::uint64_t used = vm_size_bytes();
      const auto cap = static_cast<std::uint64_t>(lim.rlim_cur);
      avail = std::min(avail, cap > used ? cap - used : 0);
    }
  }
  return avail;
}

std::string check_memory(const sim::ReplayOptions& options, std::uint64_t other_bytes) {
  const std::uint64_t need = replay_memory_bytes(options) + other_bytes;
  const std::uint64_t have = available_memory_bytes();
  if (need <= have) {
    return {};
  }
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "the configuration needs about %llu MiB (terrain map %d x %d cells, global "
                "tile budgets %llu + %llu MiB), only %llu MiB are available",
                static_cast<unsigned long long>((need + kMiB - 1) / kMiB), options.local.cells_x,
                options.local.cells_y,
                static_cast<unsigned long long>(options.global.terrain.memory_budget_mib),
                static_cast<unsigned long long>(options.global.trav.memory_budget_mib),
                static_cast<unsigned long long>(have / kMiB));
  return buf;
}

}  // namespace terrastat::cli
