// The ring-buffered terrain map against an unwrapped reference: random scroll sequences
// (small, large, negative, whole-window jumps), random samples, and after every step every
// cell of the window and its four neighbours compared. This is the bug class of grid_map
// issues #186 and #215 (wrong cell or neighbour once the buffer has wrapped).
#include <catch2/catch.hpp>
#include <map>
#include <random>
#include <utility>

#include "core/terrain/terrain_map.hpp"

namespace {

using terrastat::CellIndex;
using terrastat::CellStats;

using Key = std::pair<std::int32_t, std::int32_t>;

struct RecordingSink final : terrastat::CellSink {
  std::map<Key, CellStats> got;
  void absorb(CellIndex c, const CellStats& s) noexcept override {
    auto& slot = got[{c.x, c.y}];
    REQUIRE(slot.empty());  // a cell leaves at most once between two checks
    slot = s;
  }
};

bool same(const CellStats& a, const CellStats& b) {
  return a.n == b.n && a.sw == b.sw && a.swd == b.swd && a.swd2 == b.swd2 && a.zref == b.zref;
}

struct Harness {
  terrastat::TerrainMapConfig cfg;
  terrastat::TerrainMap map;
  std::map<Key, CellStats> ref;  // cells inside the window, unwrapped
  explicit Harness(const terrastat::TerrainMapConfig& c) : cfg(c), map(c) {}

  [[nodiscard]] bool in_window(CellIndex g) const {
    const auto o = map.window().origin();
    return g.x >= o.x && g.x < o.x + cfg.cells_x && g.y >= o.y && g.y < o.y + cfg.cells_y;
  }

  void check_all() const {
    const auto o = map.window().origin();
    for (std::int32_t y = o.y - 1; y <= o.y + cfg.cells_y; ++y) {
      for (std::int32_t x = o.x - 1; x <= o.x + cfg.cells_x; ++x) {
        const CellIndex g{x, y};
        const CellStats* got = map.find(g);
        if (!in_window(g)) {
          REQUIRE(got == nullptr);
          continue;
        }
        REQUIRE(got != nullptr);
        const auto it = ref.find({x, y});
        INFO("cell " << x << "," << y);
        REQUIRE(same(*got, it == ref.end() ? CellStats{} : it->second));
        REQUIRE(map.window().cell_at_slot(map.window().slot(g)) == g);
      }
    }
  }
};

}  // namespace

TEST_CASE("ring map equals an unwrapped reference under random scrolls", "[ring][property]") {
  terrastat::TerrainMapConfig cfg;
  cfg.cells_x = 12;
  cfg.cells_y = 10;
  cfg.block_cells = 2;
  cfg.resolution_m = 0.5;
  std::mt19937_64 rng(1234);
  Harness h(cfg);
  std::uniform_int_distribution<int> step(-9, 9);
  std::uniform_int_distribution<int> jump(0, 9);
  double vx = 0.0, vy = 0.0;
  for (int iter = 0; iter < 400; ++iter) {
    // Samples anywhere around the window, including just outside it.
    std::uniform_real_distribution<double> ux(vx - 4.0, vx + 4.0), uy(vy - 3.5, vy + 3.5);
    std::normal_distribution<double> z(100.0, 0.1);
    for (int k = 0; k < 30; ++k) {
      const double x = ux(rng), y = uy(rng), zz = z(rng);
      const CellIndex g = h.map.cell_of(x, y);
      const bool inside = h.in_window(g);
      REQUIRE(h.map.add_sample(x, y, zz, 1.0 + k) == inside);
      if (inside) {
        h.ref[{g.x, g.y}].add(zz, 1.0 + k);
      }
    }
    h.check_all();
    // Move: mostly short steps in any direction, sometimes a jump beyond the window.
    const double f = jump(rng) == 0 ? 10.0 : 1.0;
    vx += step(rng) * cfg.resolution_m * f;
    vy += step(rng) * cfg.resolution_m * f;
    RecordingSink sink;
    h.map.scroll_to(vx, vy, &sink);
    std::map<Key, CellStats> expected_out;
    for (auto it = h.ref.begin(); it != h.ref.end();) {
      if (!h.in_window({it->first.first, it->first.second})) {
        expected_out.insert(*it);
        it = h.ref.erase(it);
      } else {
        ++it;
      }
    }
    REQUIRE(sink.got.size() == expected_out.size());
    for (const auto& [k, v] : expected_out) {
      REQUIRE(sink.got.count(k) == 1);
      REQUIRE(same(sink.got[k], v));
    }
    h.check_all();
  }
}

TEST_CASE("scroll clears in proportion to the cells that leave", "[ring]") {
  terrastat::TerrainMapConfig cfg;
  cfg.cells_x = 300;
  cfg.cells_y = 300;
  terrastat::TerrainMap map(cfg);
  map.scroll_to(0.0, 0.0, nullptr);
  // One block (2 cells = 0.4 m) east: two columns of 300 leave.
  auto r = map.scroll_to(0.4, 0.0, nullptr);
  CHECK(r.shift == CellIndex{2, 0});
  CHECK(r.cells_recycled == 600);
  // Diagonal by one block: two columns plus two rows, the corner counted once.
  r = map.scroll_to(0.8, 0.4, nullptr);
  CHECK(r.cells_recycled == 600 + 600 - 4);
  // Less than a block: nothing moves.
  r = map.scroll_to(0.9, 0.5, nullptr);
  CHECK(r.cells_recycled == 0);
  // A jump larger than the map clears everything once.
  r = map.scroll_to(500.0, -300.0, nullptr);
  CHECK(r.cells_recycled == std::size_t{300} * 300);
}

TEST_CASE("window is centred on the vehicle in whole blocks", "[ring]") {
  terrastat::TerrainMapConfig cfg;  // 300 x 300 at 0.2 m, blocks of 2
  terrastat::TerrainMap map(cfg);
  map.scroll_to(-37.3, 12.1, nullptr);
  const auto o = map.window().origin();
  CHECK(o.x % 2 == 0);
  CHECK(o.y % 2 == 0);
  const auto c = map.cell_of(-37.3, 12.1);
  CHECK(std::abs(c.x - (o.x + 150)) <= 1);
  CHECK(std::abs(c.y - (o.y + 150)) <= 1);
}

// Scrolling marks exactly the blocks whose slots it recycled: those of the cells entering the
// window (each slot's new cell). The change marks drive incremental traversability, so a
// missed block is a stale traversability cell and an extra one is wasted work. Checked
// against the ring rule alone, over random scrolls with block sizes 1, 2 and 4 (a run that
// covers part of a block, whole blocks, or wraps). A mutation marking only the first block
// of each run (or skipping the wrapped part of a row) fails it.
TEST_CASE("scroll marks exactly the blocks of the recycled slots", "[ring][property]") {
  for (const std::int32_t bc : {1, 2, 4}) {
    terrastat::TerrainMapConfig cfg;
    cfg.cells_x = 16;
    cfg.cells_y = 12;
    cfg.block_cells = bc;
    cfg.resolution_m = 0.5;
    terrastat::TerrainMap map(cfg);
    std::mt19937_64 rng(99 + static_cast<std::uint64_t>(bc));
    std::uniform_int_distribution<int> step(-7, 7);
    std::uniform_int_distribution<int> jump(0, 12);
    double vx = 0.0, vy = 0.0;
    map.drain_changed_blocks([](CellIndex) {});
    for (int iter = 0; iter < 300; ++iter) {
      const CellIndex before = map.window().origin();
      const double f = jump(rng) == 0 ? 20.0 : 1.0;
      vx += step(rng) * cfg.resolution_m * f;
      vy += step(rng) * cfg.resolution_m * f;
      map.scroll_to(vx, vy, nullptr);
      const CellIndex after = map.window().origin();
      std::map<Key, int> expected;
      for (std::int32_t y = after.y; y < after.y + cfg.cells_y; ++y) {
        for (std::int32_t x = after.x; x < after.x + cfg.cells_x; ++x) {
          const bool was_inside = x >= before.x && x < before.x + cfg.cells_x && y >= before.y &&
                                  y < before.y + cfg.cells_y;
          if (!was_inside) {
            expected[{terrastat::floor_div(x, bc), terrastat::floor_div(y, bc)}] = 1;
          }
        }
      }
      std::map<Key, int> got;
      map.drain_changed_blocks([&](CellIndex b) { ++got[{b.x, b.y}]; });
      INFO("block " << bc << " iteration " << iter);
      REQUIRE(got == expected);  // also: each block reported once
    }
  }
}
