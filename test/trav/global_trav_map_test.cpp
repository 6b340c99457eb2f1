// Global traversability map: variance-weighted fusion (paper §3.5) and persistence.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstring>
#include <limits>
#include <vector>

#include "core/terrain/map_file.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "core/trav/grid/trav_grid.hpp"
#include "test/trav/trav_fixture.hpp"

using namespace terrastat;

namespace {

struct MemorySink final : ByteSink {
  std::vector<std::byte> bytes;
  bool write(std::span<const std::byte> d) noexcept override {
    bytes.insert(bytes.end(), d.begin(), d.end());
    return true;
  }
};

struct MemorySource final : ByteSource {
  explicit MemorySource(std::span<const std::byte> b) : bytes(b) {}
  std::span<const std::byte> bytes;
  std::size_t pos = 0;
  std::size_t read(std::span<std::byte> out) noexcept override {
    const std::size_t n = std::min(out.size(), bytes.size() - pos);
    std::memcpy(out.data(), bytes.data() + pos, n);
    pos += n;
    return n;
  }
};

GlobalMapConfig small_global() {
  GlobalMapConfig c;
  c.extent_x_m = 40.0;
  c.extent_y_m = 40.0;
  c.resolution_m = 0.4;
  return c;
}

}  // namespace

TEST_CASE("fusion is the variance-weighted mean, and keeps the fused variance", "[trav][global]") {
  GlobalTravMap g(small_global());
  const CellIndex c{3, -4};
  g.fuse(c, 0.2, 0.04);
  g.fuse(c, 0.8, 0.01);
  const GlobalTravCell* cell = g.find(c);
  REQUIRE(cell != nullptr);
  CHECK(cell->visits == 2);
  CHECK(cell->tau == Approx((0.01 * 0.2 + 0.04 * 0.8) / 0.05));
  CHECK(cell->variance == Approx(0.04 * 0.01 / 0.05));
  // A third visit fuses with the fused state: the same as fusing all three at once by
  // inverse-variance weights, whatever the order.
  g.fuse(c, 0.5, 0.02);
  const double w = 1 / 0.04 + 1 / 0.01 + 1 / 0.02;
  CHECK(cell->tau == Approx((0.2 / 0.04 + 0.8 / 0.01 + 0.5 / 0.02) / w));
  CHECK(cell->variance == Approx(1.0 / w));
  GlobalTravMap h(small_global());
  h.fuse(c, 0.5, 0.02);
  h.fuse(c, 0.8, 0.01);
  h.fuse(c, 0.2, 0.04);
  CHECK(h.find(c)->tau == Approx(cell->tau));
}

TEST_CASE("unknown, outside and invalid visits are counted, not fused", "[trav][global]") {
  GlobalTravMap g(small_global());
  g.absorb(CellIndex{0, 0}, TravCell{});
  g.fuse(CellIndex{100000, 0}, 0.5, 0.01);
  g.fuse(CellIndex{0, 0}, 1.5, 0.01);
  g.fuse(CellIndex{0, 0}, 0.5, std::numeric_limits<double>::quiet_NaN());
  CHECK(g.dropped_unknown() == 1);
  CHECK(g.dropped_outside() == 1);
  CHECK(g.dropped_invalid() == 2);
  CHECK_FALSE(g.find(CellIndex{0, 0})->known());
}

TEST_CASE("the local grid hands over to the global map as it scrolls", "[trav][global]") {
  TerrainMap map = test::make_map(40);
  test::fill_blocks(
      map, [](int bx, int) { return bx == 5 ? 0.6 : 0.0; }, 0.03);
  TravGrid grid(map, TravConfig{});
  grid.update(map, nullptr);
  GlobalTravMap g(small_global());
  map.scroll_to(4.0 + 30.0, 4.0, nullptr);  // everything leaves
  grid.update(map, &g);
  CHECK(g.fused() == 400);
  const GlobalTravCell* step = g.find(CellIndex{5, 3});
  const TravCell* none = grid.layer().find(CellIndex{5, 3});
  CHECK(none == nullptr);
  REQUIRE(step != nullptr);
  CHECK(step->tau > 0.99);
  CHECK(g.find(CellIndex{15, 3})->tau < 1e-6);
}

TEST_CASE("save and load round-trip; corruption is refused", "[trav][global]") {
  GlobalTravMap g(small_global());
  g.fuse(CellIndex{1, 2}, 0.25, 0.01);
  g.fuse(CellIndex{-7, 9}, 1.0, 0.5);
  MemorySink sink;
  REQUIRE(save_trav_map(g, sink));
  {
    MemorySource src(sink.bytes);
    TravMapLoad l = load_trav_map(src);
    REQUIRE(l.map != nullptr);
    CHECK(l.map->grid().nx == g.grid().nx);
    CHECK(std::memcmp(l.map->cells().data(), g.cells().data(), g.cells().size_bytes()) == 0);
  }
  std::vector<std::byte> bad = sink.bytes;
  bad[200] ^= std::byte{0x10};
  MemorySource src(bad);
  TravMapLoad l = load_trav_map(src);
  CHECK(l.map == nullptr);
  CHECK_FALSE(l.error.empty());
  // A terrain-kind reader refuses a traversability file.
  MemorySource src2(sink.bytes);
  CHECK(load_terrain_map(src2).map == nullptr);
}
