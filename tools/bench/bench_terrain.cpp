// Terrain map benchmark (issue 15): each figure beside its ratio to a floor measured in the
// same process on the same data.
//   ingest  / the plain reference loop: the same returns as three float arrays, the same
//            arithmetic (transform, gates, weight, CellStats::add) one return at a time into
//            a plain nx x ny array: no ring, no change marks, no SIMD, no prefetch.
//   scroll  / a memset of exactly the cells the scroll clears (same slots, same runs).
// Prints `name: value unit` lines. Not a test.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string_view>
#include <vector>

#include "core/terrain/terrain_map.hpp"
#include "tools/bench/floors.hpp"
#include "tools/sim/drive.hpp"

namespace {

using namespace terrastat;
using bench::BestPair;

constexpr int kReps = 9;  // best of

std::vector<LidarPoint> random_points(std::size_t n) {
  std::mt19937_64 rng(2013);
  std::uniform_real_distribution<float> xy(-29.0F, 29.0F);
  std::normal_distribution<float> z(-1.6F, 0.2F);
  std::vector<LidarPoint> pts(n);
  for (auto& p : pts) {
    p.x = xy(rng);
    p.y = xy(rng);
    p.z = z(rng);
  }
  return pts;
}

// The returns of a batch as three float arrays (the plain loop's input layout).
struct Soa {
  std::vector<float> x, y, z;
  explicit Soa(std::span<const LidarPoint> p) : x(p.size()), y(p.size()), z(p.size()) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      x[i] = p[i].x;
      y[i] = p[i].y;
      z[i] = p[i].z;
    }
  }
};

// Returns [begin, begin + count) of a Soa.
struct SoaSlice {
  const float *x, *y, *z;
  std::size_t n;
  SoaSlice(const Soa& s, std::size_t begin, std::size_t count)
      : x(s.x.data() + begin), y(s.y.data() + begin), z(s.z.data() + begin), n(count) {}
  explicit SoaSlice(const Soa& s) : SoaSlice(s, 0, s.x.size()) {}
};

// Map <- vehicle <- lidar (as TerrainMap::ingest composes it).
RigidTransform compose(const Pose& pose, const Extrinsic& e) {
  const Mat3 rv = rotation_zyx(pose.roll, pose.pitch, pose.yaw);
  RigidTransform c{mat_mul(rv, rotation_zyx(e.roll, e.pitch, e.yaw)), {}};
  const double et[3] = {e.x, e.y, e.z};
  const double pt[3] = {pose.x, pose.y, pose.z};
  for (std::size_t i = 0; i < 3; ++i) {
    c.t[i] = rv[3 * i] * et[0] + rv[3 * i + 1] * et[1] + rv[3 * i + 2] * et[2] + pt[i];
  }
  return c;
}

// A plain array of cells, cache-line aligned (or offset by `offset` bytes, to measure what
// cells straddling two lines cost).
struct PlainGrid {
  std::int32_t nx, ny;
  bench::AlignedBytes bytes;
  PlainGrid(std::int32_t nx_, std::int32_t ny_, std::size_t offset = 0)
      : nx(nx_),
        ny(ny_),
        bytes(sizeof(CellStats) * static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_),
              offset) {}
  [[nodiscard]] CellStats* cells() const noexcept {
    return reinterpret_cast<CellStats*>(bytes.data());
  }
};

// The plain reference loop: what ingest does, written the obvious way.
std::size_t plain_ingest(const SoaSlice& r, const Pose& pose, const Extrinsic& e,
                         const TerrainMapConfig& c, CellIndex origin, PlainGrid& g) {
  const RigidTransform tf = compose(pose, e);
  float m[9];
  for (std::size_t i = 0; i < 9; ++i) {
    m[i] = static_cast<float>(tf.r[i]);
  }
  const auto x0 = static_cast<float>(tf.t[0] - origin.x * c.resolution_m);
  const auto y0 = static_cast<float>(tf.t[1] - origin.y * c.resolution_m);
  const auto inv_res = static_cast<float>(1.0 / c.resolution_m);
  const auto r2_min = static_cast<float>(c.min_range_m * c.min_range_m);
  const auto r2_max = static_cast<float>(c.max_range_m * c.max_range_m);
  const auto dz_lo = static_cast<float>(pose.z + c.min_height_m - tf.t[2]);
  const auto dz_hi = static_cast<float>(pose.z + c.max_height_m - tf.t[2]);
  const WeightTerms wt = weight_terms(c.weight, pose.sigma.pitch, pose.sigma.roll);
  const auto ang = static_cast<float>(wt.angular_var);
  const auto flo = static_cast<float>(wt.floor_var);
  CellStats* cells = g.cells();
  std::size_t accepted = 0;
  for (std::size_t i = 0; i < r.n; ++i) {
    const float x = r.x[i], y = r.y[i], z = r.z[i];
    const float rr = x * x + y * y + z * z;
    const float dz = m[6] * x + m[7] * y + m[8] * z;
    const float lx = (m[0] * x + m[1] * y + m[2] * z + x0) * inv_res;
    const float ly = (m[3] * x + m[4] * y + m[5] * z + y0) * inv_res;
    if (!(rr >= r2_min && rr <= r2_max) || !(dz >= dz_lo && dz <= dz_hi) ||
        !(lx >= 0.0F && lx < static_cast<float>(g.nx) && ly >= 0.0F &&
          ly < static_cast<float>(g.ny))) {
      continue;
    }
    const std::size_t slot =
        static_cast<std::size_t>(static_cast<std::int32_t>(ly)) * static_cast<std::size_t>(g.nx) +
        static_cast<std::size_t>(static_cast<std::int32_t>(lx));
    cells[slot].add(tf.t[2] + static_cast<double>(dz),
                    static_cast<double>(1.0F / (rr * ang + flo)));
    ++accepted;
  }
  return accepted;
}

double total_weight(std::span<const CellStats> cells) {
  double s = 0.0;
  for (const CellStats& c : cells) {
    s += c.sw;
  }
  return s;
}

// Random returns: the map's ingest against the plain loop over the same returns, slice by
// slice (0.3-0.5 ms each, alternating): on a loaded machine, the shorter the sample the
// likelier some samples of each are undisturbed, and the minimum is taken over all of them.
constexpr std::size_t kSlice = 50'000;

BestPair ingest_random(TerrainMap& map, const std::vector<LidarPoint>& pts, const Pose& pose,
                       std::size_t grid_offset, const char* check_name) {
  const Soa soa(pts);
  PlainGrid plain(map.window().nx(), map.window().ny(), grid_offset);
  BestPair best;
  for (int rep = 0; rep < kReps; ++rep) {
    for (std::size_t b = 0; b + kSlice <= pts.size(); b += kSlice) {
      const std::span<const LidarPoint> slice(pts.data() + b, kSlice);
      const double t_map = bench::time_ns([&] { map.ingest(slice, pose, Extrinsic{}); });
      const double t_plain = bench::time_ns([&] {
        bench::keep(plain_ingest(SoaSlice(soa, b, kSlice), pose, Extrinsic{}, map.config(),
                                 map.window().origin(), plain));
      });
      best.add(t_map / kSlice, t_plain / kSlice);
    }
  }
  // Same returns, same cells: the totals of weight must agree (float weights summed in a
  // different order: 1e-9 relative is far above the rounding, far below one lost return).
  const double a = total_weight(map.slots());
  const double b = total_weight({plain.cells(), map.slots().size()});
  std::printf("%s: %.2e relative\n", check_name, std::abs(a - b) / b);
  return best;
}

// Plain loop alone, cells at an offset from the cache line vs aligned, same returns.
void alignment_effect(const std::vector<LidarPoint>& pts, const Pose& pose,
                      const TerrainMapConfig& cfg, CellIndex origin) {
  const Soa soa(pts);
  PlainGrid aligned(cfg.cells_x, cfg.cells_y, 0);
  PlainGrid straddling(cfg.cells_x, cfg.cells_y, 16);  // every other cell crosses a line
  BestPair best;
  for (int rep = 0; rep < kReps; ++rep) {
    for (std::size_t b = 0; b + kSlice <= pts.size(); b += kSlice) {
      const SoaSlice slice(soa, b, kSlice);
      const double t_off = bench::time_ns(
          [&] { bench::keep(plain_ingest(slice, pose, Extrinsic{}, cfg, origin, straddling)); });
      const double t_al = bench::time_ns(
          [&] { bench::keep(plain_ingest(slice, pose, Extrinsic{}, cfg, origin, aligned)); });
      best.add(t_off, t_al);
    }
  }
  bench::print_ratio("plain_cells_offset16_vs_aligned", best.ratio());
}

// Real scans arrive in azimuth order, so consecutive returns hit neighbouring cells: the
// simulated VLP-16 sectors of a short drive, each ingested with its own reported pose.
BestPair ingest_scan_order() {
  sim::DriveConfig drive;
  drive.length_m = 4.0;
  const auto seq = sim::simulate_drive(sim::Scene::demo(), sim::LidarModel::vlp16(), drive);
  std::vector<Soa> soa;
  std::size_t n = 0;
  for (const auto& b : seq.batches) {
    soa.emplace_back(b.points);
    n += b.points.size();
  }
  TerrainMap map(TerrainMapConfig{});
  PlainGrid plain(map.window().nx(), map.window().ny());
  // Samples of kGroup consecutive sectors, alternating (see kSlice).
  constexpr std::size_t kGroup = 10;
  BestPair best;
  for (int rep = 0; rep < kReps; ++rep) {
    for (std::size_t g = 0; g + kGroup <= soa.size(); g += kGroup) {
      std::size_t m = 0;
      const double t_map = bench::time_ns([&] {
        for (std::size_t k = g; k < g + kGroup; ++k) {
          m += map.ingest(seq.batches[k].points, seq.batches[k].reported, seq.mount).total();
        }
      });
      const double t_plain = bench::time_ns([&] {
        for (std::size_t k = g; k < g + kGroup; ++k) {
          bench::keep(plain_ingest(SoaSlice(soa[k]), seq.batches[k].reported, seq.mount,
                                   map.config(), map.window().origin(), plain));
        }
      });
      best.add(t_map / static_cast<double>(m), t_plain / static_cast<double>(m));
    }
  }
  std::printf("ingest_vlp16_scan_order_returns: %zu returns\n", n);
  return best;
}

struct Run {
  std::size_t first;  // slot
  std::size_t count;
};

// Storage runs of the window's first `cells` columns (the slots a scroll by `cells` along x
// clears, in either direction): one or two runs per row.
std::vector<Run> leaving_runs(const RingWindow& w, std::int32_t cells) {
  std::vector<Run> runs;
  for (std::int32_t ly = 0; ly < w.ny(); ++ly) {
    const std::size_t s0 = w.slot_local(0, ly);
    const std::size_t row = s0 - s0 % static_cast<std::size_t>(w.nx());
    const std::size_t sx = s0 - row;
    const std::size_t first =
        std::min(static_cast<std::size_t>(cells), static_cast<std::size_t>(w.nx()) - sx);
    runs.push_back({s0, first});
    if (first < static_cast<std::size_t>(cells)) {
      runs.push_back({row, static_cast<std::size_t>(cells) - first});
    }
  }
  return runs;
}

// Scrolling back and forth by `cells` along x, every cell populated at the start, against a
// memset of the same cells. Per scroll, best of kReps rounds of kRound scrolls.
BestPair scroll(std::int32_t block_cells, std::int32_t cells) {
  TerrainMapConfig cfg;
  cfg.block_cells = block_cells;
  TerrainMap map(cfg);
  for (auto& p : random_points(400000)) {
    map.add_sample(p.x, p.y, p.z, 1.0);
  }
  struct Null final : CellSink {
    std::size_t n = 0;
    void absorb(CellIndex, const CellStats&) noexcept override { ++n; }
  } sink;
  const std::vector<Run> runs = leaving_runs(map.window(), cells);
  bench::AlignedBytes shadow(map.slots().size_bytes());
  auto* shadow_cells = reinterpret_cast<CellStats*>(shadow.data());
  const double step = cfg.resolution_m * cells;
  constexpr int kRound = 500;
  BestPair best;
  for (int rep = 0; rep < kReps; ++rep) {
    const double t_scroll = bench::time_ns([&] {
      for (int i = 0; i < kRound; ++i) {
        map.scroll_to((i % 2 == 0 ? step : 0.0) + 0.5 * cfg.resolution_m, 0.0, &sink);
      }
    });
    const double t_memset = bench::time_ns([&] {
      for (int i = 0; i < kRound; ++i) {
        for (const Run& r : runs) {
          std::memset(static_cast<void*>(shadow_cells + r.first), 0, r.count * sizeof(CellStats));
        }
        bench::keep(shadow_cells);
      }
    });
    best.add(t_scroll / kRound, t_memset / kRound);
  }
  bench::keep(sink.n);
  return best;
}

void print_pair(const char* name, const char* ratio_name, const BestPair& b, const char* unit,
                double scale) {
  bench::print_figure(name, b.figure * scale, unit);
  bench::print_ratio(ratio_name, b.ratio());
}

std::size_t alignment_of(const void* p) {
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  return static_cast<std::size_t>(a & (~a + 1U));
}

void scrolls() {
  const BestPair s1 = scroll(1, 1);
  print_pair("scroll_1_cell", "scroll_1_cell_vs_memset", s1, "ns", 1.0);
  const BestPair s10 = scroll(1, 10);
  print_pair("scroll_10_cells", "scroll_10_cells_vs_memset", s10, "ns", 1.0);
  bench::print_figure("scroll_10_cells_memset", s10.floor, "ns");
  const BestPair sb = scroll(2, 2);
  print_pair("scroll_1_block_2_cells", "scroll_1_block_2_cells_vs_memset", sb, "ns", 1.0);
}

}  // namespace

// usage: bench_terrain [scroll|scan]   (one part only, e.g. under callgrind)
int main(int argc, char** argv) {
  if (argc > 1 && std::string_view(argv[1]) == "scroll") {
    scrolls();
    return 0;
  }
  if (argc > 1 && std::string_view(argv[1]) == "scan") {
    const BestPair scan = ingest_scan_order();
    print_pair("ingest_vlp16_scan_order", "ingest_vlp16_scan_order_vs_plain", scan, "ns/point",
               1.0);
    return 0;
  }
  constexpr std::size_t kPoints = 1'000'000;
  const auto pts = random_points(kPoints);
  TerrainMapConfig cfg;  // the default 300 x 300 x 0.2 m map
  Pose pose;
  pose.sigma.roll = 0.01;
  pose.sigma.pitch = 0.01;
  pose.yaw = 0.3;

  TerrainMap at_origin(cfg);
  std::printf("cells_alignment: %zu bytes\n",
              std::min<std::size_t>(4096, alignment_of(at_origin.slots().data())));
  std::printf("map_bytes: %zu bytes\n", at_origin.slots().size_bytes());
  const BestPair origin = ingest_random(at_origin, pts, pose, 0, "ingest_origin_weight_check");
  print_pair("ingest_origin", "ingest_origin_vs_plain", origin, "ns/point", 1.0);

  // Wrapped: the ring origin sits mid-buffer in both axes, so about three quarters of the
  // returns land in cells whose slot index wrapped.
  TerrainMap wrapped(cfg);
  pose.x = 137 * cfg.resolution_m;
  pose.y = -89 * cfg.resolution_m;
  wrapped.scroll_to(pose.x, pose.y, nullptr);
  const auto o = wrapped.window().origin();
  std::printf("wrap_offset: %d,%d cells\n", floor_mod(o.x, cfg.cells_x),
              floor_mod(o.y, cfg.cells_y));
  const BestPair wr = ingest_random(wrapped, pts, pose, 0, "ingest_wrapped_weight_check");
  print_pair("ingest_wrapped", "ingest_wrapped_vs_plain", wr, "ns/point", 1.0);
  bench::print_figure("ingest_plain_reference_random", wr.floor, "ns/point");
  alignment_effect(pts, pose, cfg, o);

  const BestPair scan = ingest_scan_order();
  print_pair("ingest_vlp16_scan_order", "ingest_vlp16_scan_order_vs_plain", scan, "ns/point", 1.0);
  bench::print_figure("ingest_plain_reference_scan_order", scan.floor, "ns/point");

  scrolls();
  return 0;
}
