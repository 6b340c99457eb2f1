// The global-map stage over the tiled maps and a FileTileStore: a 600 m drive (longer than
// the old fixed 400 m window) keeps every cell through a pool of a few tiles, checkpoints,
// and resumes from the map folder bit for bit. References: dense GlobalTerrainMap and
// GlobalTravMap large enough for the whole drive, fed the same hand-overs (the tiled maps
// pool the same bytes, so equality is exact). Negative controls: the old 400 m window, and
// the same small pool without a store, both lose the far cells — and say so in counters.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <string>

#include "core/terrain/global_terrain_map.hpp"
#include "core/terrain/map_file.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "hal/storage/file_tile_store.hpp"
#include "pipeline/global_stage.hpp"
#include "pipeline/handoff.hpp"
#include "test/storage/storage_scratch.hpp"

namespace {

using terrastat::CellIndex;
using terrastat::CellStats;
using terrastat::TravCell;
using terrastat::pipeline::CellHandover;
using terrastat::pipeline::GlobalStage;
using terrastat::pipeline::GlobalStageConfig;
using terrastat::pipeline::TravHandover;

constexpr double kRes = 0.2;             // terrain cell (m); traversability cells are 0.4 m
constexpr std::int32_t kLen = 3000;      // 600 m of cells along x
constexpr std::int32_t kHalfWidth = 10;  // y in [-2 m, 2 m)

// Small tiles and pools so that a 600 m drive evicts hundreds of times: 12.8 m tiles, four
// of each map in RAM (the drive spans 47 terrain tiles).
GlobalStageConfig small_pools() {
  GlobalStageConfig c;
  c.terrain.resolution_m = kRes;
  c.terrain.tile_cells = 64;
  c.terrain.pool_tiles = 4;
  c.terrain.max_tiles = 4096;
  c.trav.resolution_m = 2 * kRes;
  c.trav.tile_cells = 32;
  c.trav.pool_tiles = 4;
  c.trav.max_tiles = 4096;
  return c;
}

CellStats stats_at(std::int32_t x, std::int32_t y) {
  CellStats s;
  // A few returns per cell, heights that vary with position (not a constant map).
  for (int k = 0; k < 3; ++k) {
    s.add(0.01 * x + 0.1 * std::sin(0.3 * y) + 0.001 * k, 1.0 + 0.5 * k);
  }
  return s;
}

TravCell trav_at(std::int32_t x, std::int32_t y) {
  TravCell t;
  t.state = terrastat::TravState::kKnown;
  const int bin = (((x * 7 + y * 3) % 10) + 10) % 10;  // 0..9 for negative y too
  t.p_obstacle = static_cast<float>(0.05 + 0.09 * bin);
  t.p_flat = 1.0F - t.p_obstacle;
  t.sigma2_m2 = 0.01F;
  t.returns = 12;
  t.neighbours = 4;
  return t;
}

struct Rings {
  std::unique_ptr<terrastat::pipeline::CellRing> cells =
      std::make_unique<terrastat::pipeline::CellRing>();
  std::unique_ptr<terrastat::pipeline::TravRing> trav =
      std::make_unique<terrastat::pipeline::TravRing>();
};

// Drives x in [x0, x1) through the rings into `stage` (and the reference sinks), a column
// of cells at a time, draining as the worker would.
void drive(GlobalStage& stage, Rings& r, std::int32_t x0, std::int32_t x1,
           terrastat::CellSink* ref = nullptr, terrastat::TravSink* ref_trav = nullptr) {
  for (std::int32_t x = x0; x < x1; ++x) {
    for (std::int32_t y = -kHalfWidth; y < kHalfWidth; ++y) {
      const CellHandover h{CellIndex{x, y}, stats_at(x, y)};
      REQUIRE(r.cells->push(h));
      if (ref != nullptr) {
        ref->absorb(h.cell, h.stats);
      }
      if (x % 2 == 0 && y % 2 == 0) {
        const TravHandover t{CellIndex{x / 2, y / 2}, trav_at(x / 2, y / 2)};
        REQUIRE(r.trav->push(t));
        if (ref_trav != nullptr) {
          ref_trav->absorb(t.cell, t.result);
        }
      }
    }
    (void)stage.drain(*r.cells, *r.trav, 4096);
  }
  stage.drain_all(*r.cells, *r.trav);
}

// Bit for bit: the map file's records hold every field exactly (padding excluded).
bool same(const CellStats& a, const CellStats& b) {
  return terrastat::encode_terrain_record(a) == terrastat::encode_terrain_record(b);
}
bool same(const terrastat::GlobalTravCell& a, const terrastat::GlobalTravCell& b) {
  return terrastat::encode_trav_record(a) == terrastat::encode_trav_record(b);
}

terrastat::GlobalMapConfig reference_extent(double resolution) {
  terrastat::GlobalMapConfig g;
  g.extent_x_m = 640.0;
  g.extent_y_m = 20.0;
  g.center_x_m = 300.0;
  g.resolution_m = resolution;
  return g;
}

// Every handed-over cell of `stage` equals the reference's, byte for byte.
std::size_t same_as_reference(GlobalStage& stage, const terrastat::GlobalTerrainMap& ref,
                              const terrastat::GlobalTravMap& ref_trav) {
  std::size_t checked = 0;
  for (std::int32_t x = 0; x < kLen; ++x) {
    for (std::int32_t y = -kHalfWidth; y < kHalfWidth; ++y) {
      const CellStats* want = ref.find({x, y});
      REQUIRE(want != nullptr);
      const CellStats* got = stage.terrain().find({x, y});
      REQUIRE(got != nullptr);
      REQUIRE(same(*got, *want));
      ++checked;
      if (x % 2 == 0 && y % 2 == 0) {
        const auto* tw = ref_trav.find({x / 2, y / 2});
        const auto* tg = stage.trav().find({x / 2, y / 2});
        REQUIRE(tw != nullptr);
        REQUIRE(tg != nullptr);
        REQUIRE(same(*tg, *tw));
      }
    }
  }
  return checked;
}

}  // namespace

TEST_CASE("global stage: a 600 m drive keeps every cell past 200 m through a small pool",
          "[firmware][global][tiles]") {
  terrastat::test::Scratch dir("global-stage");
  Rings rings;
  terrastat::GlobalTerrainMap ref(reference_extent(kRes));
  terrastat::GlobalTravMap ref_trav(reference_extent(2 * kRes));
  {
    std::string err;
    auto store = terrastat::hal::FileTileStore::open(dir.str(), err);
    REQUIRE(store);
    GlobalStage stage(small_pools(), store.get());
    REQUIRE(stage.start(terrastat::pipeline::GlobalStart::kFresh).empty());
    drive(stage, rings, 0, kLen / 2, &ref, &ref_trav);
    CHECK(stage.checkpoint());
    drive(stage, rings, kLen / 2, kLen, &ref, &ref_trav);
    CHECK(stage.checkpoint());
    CHECK(stage.counters().checkpoints == 2);
    CHECK(stage.counters().checkpoint_failures == 0);
    // Bounded RAM really was exercised: tiles went out to the folder and came back.
    CHECK(stage.terrain().resident_tiles() <= 4);
    CHECK(stage.terrain().known_tiles() >= 47);
    CHECK(stage.terrain().counters().evictions > 40);
    CHECK(stage.terrain().counters().dropped_total() == 0);
    CHECK(stage.trav().counters().dropped_total() == 0);
    CHECK(stage.counters().cells == std::uint64_t{kLen} * 2 * kHalfWidth);
    REQUIRE(ref.dropped_outside() == 0);
    // Cells 550 m out, and the whole drive, as the dense reference holds them.
    const CellStats* far = stage.terrain().find({2750, 0});
    REQUIRE(far != nullptr);
    CHECK(far->n == 3);
    CHECK(same_as_reference(stage, ref, ref_trav) == std::size_t{kLen} * 2 * kHalfWidth);
    // The single-file output: a dense window over the known tiles, bit for bit too.
    std::string derr;
    const auto dense = stage.dense_terrain(derr);
    REQUIRE(dense);
    CHECK(dense->nx() * static_cast<double>(kRes) >= 600.0);
    const CellStats* d = dense->find({2750, 5});
    REQUIRE(d != nullptr);
    CHECK(same(*d, *ref.find({2750, 5})));
  }
  // A new process on the folder: a fresh start is refused (it would hide the checkpoint),
  // resume() brings the whole drive back.
  std::string err;
  auto store = terrastat::hal::FileTileStore::open(dir.str(), err);
  REQUIRE(store);
  {
    GlobalStage fresh(small_pools(), store.get());
    CHECK_FALSE(fresh.start(terrastat::pipeline::GlobalStart::kFresh).empty());
  }
  GlobalStage resumed(small_pools(), store.get());
  REQUIRE(resumed.start(terrastat::pipeline::GlobalStart::kResume).empty());
  CHECK(resumed.terrain().checkpoint_sequence() == 2);
  CHECK(same_as_reference(resumed, ref, ref_trav) == std::size_t{kLen} * 2 * kHalfWidth);
  CHECK(resumed.terrain().counters().dropped_total() == 0);
}

TEST_CASE("global stage: the controls lose the far cells and count them",
          "[firmware][global][tiles]") {
  Rings rings;
  // The old fixed window: 400 m centred on the start.
  terrastat::GlobalMapConfig old;
  old.resolution_m = kRes;
  terrastat::GlobalTerrainMap window(old);
  terrastat::GlobalTravMap window_trav(terrastat::GlobalMapConfig{400.0, 400.0, 2 * kRes, 0, 0});
  // The same small pool as above, without a store.
  GlobalStage ram_only(small_pools(), nullptr);
  REQUIRE(ram_only.start(terrastat::pipeline::GlobalStart::kFresh).empty());
  drive(ram_only, rings, 0, kLen, &window, &window_trav);
  const CellStats* w = window.find({1250, 0});  // 250 m out
  CHECK((w == nullptr || w->empty()));
  CHECK(window.dropped_outside() > 0);
  CHECK(ram_only.terrain().find({2750, 0}) == nullptr);
  CHECK(ram_only.terrain().counters().dropped_by(terrastat::TileDrop::kPoolExhausted) > 0);
  CHECK_FALSE(ram_only.checkpoint());  // nothing to checkpoint to: counted, not hidden
  CHECK(ram_only.counters().checkpoints_skipped == 1);
}

namespace {
CellStats one_return() {
  CellStats c;
  c.add(1.25, 2.0);  // z = 1.25 m, weight 2
  return c;
}
}  // namespace

TEST_CASE("global stage: resume-or-fresh takes each map's checkpoint where there is one",
          "[firmware][global][tiles]") {
  terrastat::test::Scratch dir("global-resume-or-fresh");
  std::string err;
  auto store = terrastat::hal::FileTileStore::open(dir.str(), err);
  REQUIRE(store);
  {
    // An empty folder (a first boot, or a run killed before its first checkpoint): both
    // fresh; a strict resume refuses it.
    GlobalStage strict(small_pools(), store.get());
    CHECK_FALSE(strict.start(terrastat::pipeline::GlobalStart::kResume).empty());
    GlobalStage g(small_pools(), store.get());
    REQUIRE(g.start(terrastat::pipeline::GlobalStart::kResumeOrFresh).empty());
    CHECK_FALSE(g.resumed_terrain());
    CHECK_FALSE(g.resumed_trav());
  }
  {
    // A run killed between the terrain map's first manifest and the traversability map's:
    // written here as the terrain map alone checkpointing.
    terrastat::TiledTerrainMap terrain(small_pools().terrain, store.get());
    REQUIRE(terrain.open_fresh().empty());
    terrain.absorb({3, 4}, one_return());
    REQUIRE(terrain.checkpoint().ok);
  }
  GlobalStage strict(small_pools(), store.get());
  CHECK_FALSE(strict.start(terrastat::pipeline::GlobalStart::kResume).empty());
  GlobalStage g(small_pools(), store.get());
  REQUIRE(g.start(terrastat::pipeline::GlobalStart::kResumeOrFresh).empty());
  CHECK(g.resumed_terrain());
  CHECK_FALSE(g.resumed_trav());
  CHECK(g.terrain().checkpoint_sequence() == 1);
  const CellStats* back = g.terrain().find({3, 4});
  REQUIRE(back != nullptr);
  CHECK(same(*back, one_return()));
}
