// A real kill -9: a child process drives and checkpoints in a loop on a map folder and is
// killed at a random moment; the parent then resumes the folder and compares the newest
// committed checkpoint, bit for bit, with a reference replay of the same deterministic drive.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <random>
#include <thread>

#include "core/terrain/global_terrain_map_tiled.hpp"
#include "core/terrain/terrain_map.hpp"
#include "hal/storage/file_tile_store.hpp"
#include "test/core/tile_test_support.hpp"
#include "test/storage/storage_scratch.hpp"

using terrastat::CellIndex;
using terrastat::CellStats;
using terrastat::TiledMapConfig;
using terrastat::TiledTerrainMap;

namespace {

TiledMapConfig tiles() {
  TiledMapConfig c;
  c.resolution_m = 0.5;
  c.tile_cells = 8;
  c.pool_tiles = 3;
  c.max_tiles = 1024;
  c.memory_budget_mib = 4;
  return c;
}

terrastat::TerrainMapConfig local_config() {
  terrastat::TerrainMapConfig c;
  c.cells_x = 8;
  c.cells_y = 8;
  c.resolution_m = 0.5;
  return c;
}

// Leg k of the drive: ten deterministic steps.
void leg(terrastat::TerrainMap& local, terrastat::CellSink& sink, std::uint64_t k) {
  std::mt19937_64 rng(k);
  std::uniform_real_distribution<double> around(-2.0, 2.0), w(0.5, 5.0), dir(-4.0, 4.0);
  for (int i = 0; i < 10; ++i) {
    const double x = dir(rng) * static_cast<double>(k % 5);
    const double y = dir(rng);
    local.scroll_to(x, y, &sink);
    for (int j = 0; j < 20; ++j) {
      local.add_sample(x + around(rng), y + around(rng), 1.0 + 0.01 * around(rng), w(rng));
    }
  }
}

[[noreturn]] void child(const std::string& folder) {
  std::string err;
  auto store = terrastat::hal::FileTileStore::open(folder, err);
  if (!store) {
    _exit(2);
  }
  TiledTerrainMap m(tiles(), store.get());
  if (!m.open_fresh().empty()) {
    _exit(3);
  }
  terrastat::TerrainMap local(local_config());
  for (std::uint64_t k = 1; k < 100000; ++k) {
    leg(local, m, k);
    if (!m.checkpoint().ok) {
      _exit(4);
    }
  }
  _exit(0);
}

// Whether a checkpoint manifest (FileTileStore's "<kind>_manifest.tstat") is in the folder.
bool has_manifest(const std::string& folder) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(folder, ec)) {
    if (e.path().filename().string().ends_with("_manifest.tstat")) {
      return true;
    }
  }
  return false;
}

}  // namespace

TEST_CASE("kill -9 at a random moment: the newest committed checkpoint resumes bit for bit",
          "[storage][tiles][crash]") {
  std::mt19937_64 rng(2026);
  int resumed_nonzero = 0;
  for (int trial = 0; trial < 6; ++trial) {
    terrastat::test::Scratch s("kill");
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      child(s.str());
    }
    // Trial 0 kills early (most likely before any checkpoint); the others once the first
    // checkpoint's manifest exists, then after a random 0-150 ms, so the moment falls among
    // the later checkpoints' writes on a fast host and under qemu-user alike (emulated, the
    // child needs far longer than 170 ms for its first one).
    if (trial > 0) {
      const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
      while (!has_manifest(s.str()) && std::chrono::steady_clock::now() < give_up) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(trial == 0 ? 20 : rng() % 150));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    INFO("trial " << trial << ", child status " << status);
    REQUIRE((WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL));

    std::string err;
    auto store = terrastat::hal::FileTileStore::open(s.str(), err);
    REQUIRE(store != nullptr);
    TiledTerrainMap back(tiles(), store.get());
    const std::string why = back.resume();
    if (!why.empty()) {  // killed before its first checkpoint committed
      CHECK(why.find("no checkpoint") != std::string::npos);
      CHECK(back.open_fresh().empty());
      continue;
    }
    const std::uint64_t seq = back.checkpoint_sequence();
    terrastat::test::ReferenceTerrain ref;
    terrastat::TerrainMap local(local_config());
    for (std::uint64_t k = 1; k <= seq; ++k) {
      leg(local, ref, k);
    }
    std::size_t bad = 0;
    for (const auto& [xy, want] : ref.cells) {
      const CellStats* got = back.find(CellIndex{xy.first, xy.second});
      bad += got == nullptr || !terrastat::test::same_bits(*got, want) ? 1U : 0U;
    }
    INFO("checkpoint " << seq);
    CHECK(bad == 0);
    CHECK(back.counters().read_failures == 0);
    ++resumed_nonzero;
  }
  CHECK(resumed_nonzero >= 3);  // most kills land after a few checkpoints
}
