#include "pipeline/cost_snapshot.hpp"

#include <cstring>

namespace terrastat::pipeline {

std::uint8_t quantise_cost(const TravCell& c) noexcept {
  if (!c.known()) {
    return kCostUnknown;
  }
  // Float arithmetic with an explicit round-half-up: no libm call, so no result that
  // depends on the target's libm (erf/erfc/hypot differ between x86-64 and aarch64).
  float p = c.p_obstacle;
  p = p < 0.0F ? 0.0F : (p > 1.0F ? 1.0F : p);
  return static_cast<std::uint8_t>(
      static_cast<std::uint32_t>(p * static_cast<float>(kCostScale) + 0.5F));
}

void fill_cells(const TravLayer& layer, CostSnapshot& out) noexcept {
  const RingWindow& w = layer.window();
  out.origin_x = w.origin().x;
  out.origin_y = w.origin().y;
  out.nx = w.nx();
  out.ny = w.ny();
  out.resolution_m = static_cast<float>(layer.resolution());
  const std::span<const TravCell> slots = layer.slots();
  std::uint32_t known = 0;
  std::size_t k = 0;
  for (std::int32_t ly = 0; ly < w.ny(); ++ly) {
    for (std::int32_t lx = 0; lx < w.nx(); ++lx) {
      const TravCell& c = slots[w.slot_local(lx, ly)];
      known += c.known() ? 1U : 0U;
      out.p_obstacle[k] = c.known() ? c.p_obstacle : -1.0F;
      out.cost[k++] = quantise_cost(c);
    }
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
  const auto cells = s.cells();
  h = fnv(h, cells.data(), cells.size());
  // Words, not bytes: 90 kB per snapshot at one multiply per 8 bytes.
  const auto p = s.probabilities();
  std::size_t i = 0;
  for (; i + 2 <= p.size(); i += 2) {
    std::uint64_t word = 0;
    std::memcpy(&word, &p[i], sizeof word);
    h = (h ^ word) * 1099511628211ULL;
  }
  if (i < p.size()) {
    std::uint32_t last = 0;
    std::memcpy(&last, &p[i], sizeof last);
    h = (h ^ last) * 1099511628211ULL;
  }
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
