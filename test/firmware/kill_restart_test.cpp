// terrastatd killed with SIGKILL at random moments, many times, and restarted as the systemd
// unit restarts it (--resume on the same folder), issue 12 fault 12: every restart starts
// (no checkpoint is ever left unloadable, every tile it names reads back), continues the
// newest committed checkpoint
// (its sequence never goes back, its cells never fewer), and a last run to the end leaves
// maps that load. The checkpoint period is cut to 0.2 s so that kills fall between, during
// and after checkpoints alike.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "config/config.hpp"
#include "core/terrain/map_file.hpp"
#include "hal/storage/file_source.hpp"
#include "hal/storage/file_tile_store.hpp"
#include "pipeline/global_stage.hpp"
#include "test/firmware/wire_fixture.hpp"
#include "test/support/child_process.hpp"

namespace {

struct Started {
  pid_t pid = -1;
  int err = -1;
  std::string said;
};

// terrastatd on the fixture's drive at 1x, until "init complete" is on its stderr.
Started start(const std::string& cfg, const std::string& out, bool resume) {
  const auto& d = terrastat::test::wire_drive();
  std::vector<std::string> args = {TERRASTATD_PATH, "--replay", d.pcap,  "--ins", d.ins,
                                   "--config",      cfg,        "--out", out,     "--allow-non-rt",
                                   "--no-progress"};
  if (resume) {
    args.emplace_back("--resume");
  }
  const terrastat::test::ChildProcess child = terrastat::test::spawn_with_stderr(args);
  Started s{child.pid, child.err, {}};
  (void)terrastat::test::read_until(s.err, "init complete", 30.0, s.said);
  return s;
}

struct Resumed {
  bool ok = false;
  std::string error;
  std::uint64_t terrain_sequence = 0;
  std::uint64_t trav_sequence = 0;
  std::uint64_t terrain_tiles = 0;
};

// The map folder as the next start will find it, opened the way terrastatd --resume does.
Resumed resume_folder(const terrastat::config::Config& c, const std::string& maps) {
  Resumed r;
  std::string err;
  auto store = terrastat::hal::FileTileStore::open(maps, err);
  if (!store) {
    r.error = err;
    return r;
  }
  terrastat::pipeline::GlobalStage g(
      terrastat::pipeline::at_resolutions(c.firmware.pipeline.global, c.terrain), store.get());
  r.error = g.start(terrastat::pipeline::GlobalStart::kResumeOrFresh);
  r.ok = r.error.empty();
  r.terrain_sequence = g.resumed_terrain() ? g.terrain().checkpoint_sequence() : 0;
  r.trav_sequence = g.resumed_trav() ? g.trav().checkpoint_sequence() : 0;
  r.terrain_tiles = g.terrain().known_tiles();
  // Every tile the checkpoints name read back whole (a resume reads them lazily): a torn or
  // corrupt file fails its checksum and the copy is refused.
  if (r.ok) {
    if (const auto b = g.terrain().known_bounds()) {
      r.ok = g.terrain().to_dense(*b, 512, r.error) != nullptr;
    }
  }
  if (r.ok) {
    if (const auto b = g.trav().known_bounds()) {
      r.ok = g.trav().to_dense(*b, 512, r.error) != nullptr;
    }
  }
  return r;
}

}  // namespace

TEST_CASE(
    "terrastatd: kill -9 at random moments, restarted with --resume, never loses a "
    "checkpoint",
    "[firmware][process]") {
  const auto& d = terrastat::test::wire_drive();
  const std::string dir = d.dir + "/kill9";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // The shipped configuration with checkpoints every 0.2 s of data.
  std::string text;
  {
    std::ifstream in(TERRASTAT_DEFAULT_CONFIG);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::string key = "checkpoint_period_s = 10.0";
  const auto at = text.find(key);
  REQUIRE(at != std::string::npos);
  text.replace(at, key.size(), "checkpoint_period_s = 0.2");
  const std::string cfg = dir + "/kill9.toml";
  std::ofstream(cfg) << text;
  auto loaded = terrastat::config::load_file(cfg);
  REQUIRE(loaded.error.empty());
  const std::string out = dir + "/out";
  const std::string maps = out + "/maps";

  std::mt19937 rng(20261217);
  // After "init complete": 0 to 2 s into the 2.5 s of data at 1x (start-up itself is
  // excluded: it writes nothing). Trial 0 is killed at once, before any checkpoint.
  std::uniform_int_distribution<int> kill_after_ms(0, 2000);
  // Control: trial 0 dies before its first checkpoint, so trial 1 restarts with --resume on
  // a folder with none; before resume-or-fresh that start was refused, and a unit with
  // Restart=on-failure could never come back.
  constexpr int kTrials = 8;
  Resumed last;
  int with_checkpoint = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const int wait_ms = trial == 0 ? 0 : kill_after_ms(rng);
    Started s = start(cfg, out, /*resume=*/trial > 0);
    INFO("trial " << trial << ", killed " << wait_ms << " ms after init complete");
    INFO(s.said);
    // Every restart starts: the folder a killed run left is always one it can continue.
    REQUIRE(s.said.find("init complete") != std::string::npos);
    if (trial > 0) {
      CHECK(s.said.find("map folder") != std::string::npos);  // it says what it resumed
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(wait_ms));
    kill(s.pid, SIGKILL);
    int status = 0;
    REQUIRE(waitpid(s.pid, &status, 0) == s.pid);
    close(s.err);
    const Resumed r = resume_folder(loaded.config, maps);
    INFO(r.error);
    REQUIRE(r.ok);
    // The newest committed checkpoint: never older than the one before the restart, and
    // never fewer tiles (the same drive replayed over it only adds).
    CHECK(r.terrain_sequence >= last.terrain_sequence);
    CHECK(r.trav_sequence >= last.trav_sequence);
    CHECK(r.terrain_tiles >= last.terrain_tiles);
    with_checkpoint += r.terrain_sequence > 0 ? 1 : 0;
    std::printf(
        "kill_restart: trial %d killed at +%d ms: terrain checkpoint #%llu (%llu tiles), "
        "traversability #%llu\n",
        trial, wait_ms, static_cast<unsigned long long>(r.terrain_sequence),
        static_cast<unsigned long long>(r.terrain_tiles),
        static_cast<unsigned long long>(r.trav_sequence));
    last = r;
  }
  // Not vacuous: most kills came after at least one checkpoint.
  CHECK(with_checkpoint >= kTrials / 2);
  // A last restart runs to the end: exit 0, its checkpoint continues the killed runs' and the
  // final map files load.
  Started s = start(cfg, out, true);
  REQUIRE(s.said.find("init complete") != std::string::npos);
  int status = 0;
  REQUIRE(waitpid(s.pid, &status, 0) == s.pid);
  close(s.err);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  const Resumed end = resume_folder(loaded.config, maps);
  REQUIRE(end.ok);
  CHECK(end.terrain_sequence > last.terrain_sequence);
  CHECK(end.terrain_tiles >= last.terrain_tiles);
  terrastat::hal::FileSource terrain(out + "/terrain.tstat");
  CHECK(terrastat::load_terrain_map(terrain).map);
  terrastat::hal::FileSource trav(out + "/traversability.tstat");
  CHECK(terrastat::load_trav_map(trav).map);
}
