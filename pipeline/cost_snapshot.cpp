#include "pipeline/cost_snapshot.hpp"

#include <cmath>
#include <cstring>

namespace terrastat::pipeline {

namespace {

// One run of contiguous slots into the snapshot's row-major arrays; the known count.
std::uint32_t fill_run(const TravCell* src, std::size_t n, float* p, std::uint8_t* cost) noexcept {
  std::uint32_t known = 0;
  for (std::size_t i = 0; i < n; ++i) {
    known += publish_cell(src[i], p[i], cost[i]) ? 1U : 0U;
  }
  return known;
}

}  // namespace

void fill_window(const TravLayer& layer, CostSnapshot& out) noexcept {
  const RingWindow& w = layer.window();
  out.origin_x = w.origin().x;
  out.origin_y = w.origin().y;
  out.nx = w.nx();
  out.ny = w.ny();
  out.resolution_m = static_cast<float>(layer.resolution());
}

void fill_cells(const TravLayer& layer, CostSnapshot& out) noexcept {
  fill_window(layer, out);
  const RingWindow& w = layer.window();
  const std::span<const TravCell> slots = layer.slots();
  const auto nx = static_cast<std::size_t>(w.nx());
  std::uint32_t known = 0;
  std::size_t k = 0;
  for (std::int32_t ly = 0; ly < w.ny(); ++ly) {
    // A window row is two runs of storage slots: from the origin's column to the end of
    // the storage row, then from its start (the ring's wrap).
    const std::size_t first = w.slot_local(0, ly);
    const std::size_t row = first - first % nx;
    const std::size_t head = row + nx - first;
    known += fill_run(slots.data() + first, head, &out.p_obstacle[k], &out.cost[k]);
    known +=
        fill_run(slots.data() + row, nx - head, &out.p_obstacle[k + head], &out.cost[k + head]);
    k += nx;
  }
  out.known_cells = known;
}

namespace {

std::uint64_t fnv(std::uint64_t h, const void* data, std::size_t n) noexcept {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h = (h ^ p[i]) * 1099511628211ULL;
  }
  return h;
}

template <class T>
std::uint64_t fnv_value(std::uint64_t h, T v) noexcept {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  return fnv(h, b, sizeof(T));
}

}  // namespace

std::uint64_t snapshot_hash(const CostSnapshot& s, std::uint64_t seed) noexcept {
  std::uint64_t h = seed;
  h = fnv_value(h, s.sequence);
  h = fnv_value(h, s.watermark_gps_ns);
  h = fnv_value(h, s.origin_x);
  h = fnv_value(h, s.origin_y);
  h = fnv_value(h, s.nx);
  h = fnv_value(h, s.ny);
  h = fnv_value(h, s.flags);
  h = fnv_value(h, s.known_cells);
  // Words, not bytes: one multiply per 8 bytes (112 kB per snapshot at 150 x 150).
  const auto words = [&h](const void* data, std::size_t n) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) {
      std::uint64_t w = 0;
      std::memcpy(&w, bytes + i, sizeof w);
      h = (h ^ w) * 1099511628211ULL;
    }
    h = fnv(h, bytes + i, n - i);
  };
  const auto cells = s.cells();
  words(cells.data(), cells.size());
  const auto p = s.probabilities();
  words(p.data(), p.size_bytes());
  return h;
}

const char* check_snapshot_fits(std::int32_t nx, std::int32_t ny) noexcept {
  if (nx <= 0 || ny <= 0 || nx > kSnapshotMaxSide || ny > kSnapshotMaxSide) {
    return "the traversability window (terrain cells / block_cells) exceeds the published "
           "snapshot's 256 x 256 cells";
  }
  return nullptr;
}

}  // namespace terrastat::pipeline
