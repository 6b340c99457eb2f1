// The incremental snapshot fill (pipeline/snapshot_cells.hpp) against the full one it
// replaced on the map stage's path (fill_cells, which re-quantises every cell): 3 000 random
// steps on an odd-sized layer (37 × 23, so rows wrap at every offset) of stamped writes,
// whole-layer writes, scrolls by up to a window and more (the recycled slots written as
// FineStepGrid writes them), and fills between them into a pool of three snapshots (as the
// triple buffer hands them out: each holds an older publication). Every fill equals the
// full fill byte for byte (geometry, costs, P(O), known count); fills after stamped writes
// only re-quantise the slots written (their count checked against the writes), and fill
// allocates nothing. Negative control: a write that bypasses the stamps (through the const
// view) leaves the mirror stale, which the same comparison sees.
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <set>

#include "pipeline/cost_snapshot.hpp"
#include "pipeline/snapshot_cells.hpp"
#include "test/support/alloc_counter.hpp"

namespace {

using terrastat::CellIndex;
using terrastat::TravCell;
using terrastat::TravLayer;
using terrastat::TravState;
using terrastat::pipeline::CostSnapshot;
using terrastat::pipeline::fill_cells;
using terrastat::pipeline::SnapshotCells;

TravCell random_cell(std::mt19937_64& rng) {
  TravCell c;
  std::uniform_int_distribution<int> kind(0, 9);
  std::uniform_real_distribution<float> p(0.0F, 1.0F);
  const int k = kind(rng);
  if (k == 0) {
    return c;  // unknown
  }
  c.state = TravState::kKnown;
  // Mostly ordinary probabilities; also the ends, values just off a rounding boundary and
  // out-of-range ones (clamped by the quantisation).
  c.p_obstacle = k == 1 ? 0.0F : k == 2 ? 1.0F : k == 3 ? 0.002F : k == 4 ? 1.5F : p(rng);
  c.p_flat = 1.0F - c.p_obstacle;
  return c;
}

bool same(const CostSnapshot& a, const CostSnapshot& b) {
  return a.origin_x == b.origin_x && a.origin_y == b.origin_y && a.nx == b.nx && a.ny == b.ny &&
         a.resolution_m == b.resolution_m && a.known_cells == b.known_cells &&
         std::memcmp(a.cells().data(), b.cells().data(), a.cells().size()) == 0 &&
         std::memcmp(a.probabilities().data(), b.probabilities().data(),
                     a.probabilities().size_bytes()) == 0;
}

// The recycling of a scroll, as FineStepGrid::follow writes it; the recycled slots into
// `written`.
void scroll(TravLayer& layer, CellIndex to, std::set<std::size_t>& written) {
  const auto nx = static_cast<std::size_t>(layer.window().nx());
  (void)layer.mutable_window().move_to(to, [&](CellIndex, std::size_t slot) {
    layer.set(CellIndex{static_cast<std::int32_t>(slot % nx), static_cast<std::int32_t>(slot / nx)},
              TravCell{});
    written.insert(slot);
  });
}

}  // namespace

TEST_CASE("the incremental snapshot fill equals the full fill byte for byte", "[firmware]") {
  constexpr std::int32_t kNx = 37;
  constexpr std::int32_t kNy = 23;
  TravLayer layer(kNx, kNy, CellIndex{-5, 11}, 0.4);
  SnapshotCells mirror(layer.slots().size());
  // Heap: three snapshots are ~1 MB.
  auto pool = std::make_unique<CostSnapshot[]>(3);
  auto reference = std::make_unique<CostSnapshot>();
  std::mt19937_64 rng(20261218);
  std::uniform_int_distribution<int> op(0, 99);
  std::uniform_int_distribution<std::int32_t> sx(0, kNx - 1);
  std::uniform_int_distribution<std::int32_t> sy(0, kNy - 1);
  std::uniform_int_distribution<std::int32_t> step(-3, 3);
  std::uniform_int_distribution<std::int32_t> jump(-60, 60);
  std::size_t fills = 0;
  std::size_t differ = 0;
  std::size_t incremental = 0;
  std::size_t update_count_off = 0;
  std::uint64_t fill_allocations = 0;
  std::set<std::size_t> written;  // distinct slots stamped since the last fill
  bool whole = true;              // the first fill quantises everything
  for (int i = 0; i < 3000; ++i) {
    const int o = op(rng);
    if (o < 70) {  // a burst of stamped writes
      const int n = 1 + op(rng) % 40;
      for (int k = 0; k < n; ++k) {
        const CellIndex s{sx(rng), sy(rng)};
        layer.set(s, random_cell(rng));
        written.insert(layer.window().slot_of_xy(s));
      }
    } else if (o < 74) {  // a whole-layer write
      for (TravCell& c : layer.mutable_slots()) {
        c = op(rng) < 50 ? random_cell(rng) : c;
      }
      whole = true;
    } else if (o < 84) {  // a scroll by a few cells, sometimes by more than the window
      const CellIndex a = layer.window().origin();
      const bool far = op(rng) < 10;
      scroll(layer,
             CellIndex{a.x + (far ? jump(rng) : step(rng)), a.y + (far ? jump(rng) : step(rng))},
             written);
    } else {  // a publication into the oldest snapshot of the pool
      CostSnapshot& out = pool[fills % 3];
      const std::uint64_t before = mirror.counts().slots_updated;
      const std::uint64_t whole_before = mirror.counts().whole_fills;
      {
        const terrastat::test::AllocationScope scope;
        mirror.fill(layer, out);
        fill_allocations += scope.count();
      }
      fill_cells(layer, *reference);
      ++fills;
      differ += same(out, *reference) ? 0U : 1U;
      if (!whole) {
        ++incremental;
        update_count_off += mirror.counts().whole_fills != whole_before ||
                                    mirror.counts().slots_updated - before != written.size()
                                ? 1U
                                : 0U;
      }
      written.clear();
      whole = false;
    }
  }
  CHECK(differ == 0);
  CHECK(update_count_off == 0);
  CHECK(fill_allocations == 0);
  CHECK(fills > 300);
  CHECK(incremental > 250);
  CHECK(mirror.counts().fills == fills);

  SECTION("negative control: a write that bypasses the stamps is seen as a stale cell") {
    scroll(layer, CellIndex{layer.window().origin().x + 1, layer.window().origin().y}, written);
    mirror.fill(layer, pool[0]);
    fill_cells(layer, *reference);
    REQUIRE(same(pool[0], *reference));
    TravCell bypass = layer.slots()[5];
    bypass.state = TravState::kKnown;
    bypass.p_obstacle = bypass.p_obstacle == 0.75F ? 0.25F : 0.75F;
    const_cast<TravCell&>(layer.slots()[5]) = bypass;  // NOLINT: the mutation under test
    layer.set(CellIndex{7, 3}, random_cell(rng));      // a tracked write beside it
    mirror.fill(layer, pool[1]);
    fill_cells(layer, *reference);
    CHECK_FALSE(same(pool[1], *reference));
    // reset() forgets what was seen: the next fill quantises every slot again.
    mirror.reset();
    mirror.fill(layer, pool[2]);
    CHECK(same(pool[2], *reference));
  }
}
