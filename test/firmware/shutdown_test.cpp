// terrastatd as a process: SIGTERM in the middle of a threaded replay ends it cleanly
// (exit 0 within 1 s of the signal, output invalidated, checkpoint written and loadable).
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <string>
#include <thread>

#include "config/config.hpp"
#include "core/terrain/map_file.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "hal/storage/file_source.hpp"
#include "hal/storage/file_tile_store.hpp"
#include "pipeline/global_stage.hpp"
#include "test/firmware/wire_fixture.hpp"
#include "test/support/child_process.hpp"

TEST_CASE("terrastatd: SIGTERM mid-run exits 0 within 1 s with a loadable checkpoint",
          "[firmware][process]") {
  const auto& d = terrastat::test::wire_drive();
  const std::string out = d.dir + "/sigterm";
  // The shipped configuration: the tiled global maps checkpoint only changed tiles, so the
  // final checkpoint fits the 1 s bound (a fixed 400 m map was a 128 MiB file to fsync).
  const std::string cfg = TERRASTAT_DEFAULT_CONFIG;
  const terrastat::test::ChildProcess child = terrastat::test::spawn_with_stderr(
      {TERRASTATD_PATH, "--replay", d.pcap, "--ins", d.ins, "--config", cfg, "--out", out,
       "--allow-non-rt", "--no-progress"});
  const pid_t pid = child.pid;
  // Start-up (loading, allocating, locking memory, warm-up) takes a while on a loaded
  // machine: wait for "init complete", then stop it 0.8 s into the 2.5 s of data.
  std::string said;
  (void)terrastat::test::read_until(child.err, "init complete", 30.0, said);
  REQUIRE(said.find("init complete") != std::string::npos);
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  int status = 0;
  REQUIRE(waitpid(pid, &status, WNOHANG) == 0);  // still running
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE(kill(pid, SIGTERM) == 0);
  pid_t done = 0;
  while ((done = waitpid(pid, &status, WNOHANG)) == 0 &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (done == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
  }
  close(child.err);
  INFO("SIGTERM to exit: " << seconds << " s");
  REQUIRE(done == pid);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
#if !defined(__SANITIZE_ADDRESS__)
  CHECK(seconds < 1.0);  // the bound; ASan's exit-time leak scan alone takes longer
#endif
  terrastat::hal::FileSource terrain(out + "/terrain.tstat");
  const auto t = terrastat::load_terrain_map(terrain);
  REQUIRE(t.map);
  std::size_t known = 0;
  for (const auto& c : t.map->cells()) {
    known += c.empty() ? 0U : 1U;
  }
  CHECK(known > 1000);
  terrastat::hal::FileSource trav(out + "/traversability.tstat");
  CHECK(terrastat::load_trav_map(trav).map);
  // The tiled checkpoint in the map folder resumes, and holds every cell of the dense file.
  auto loaded = terrastat::config::load_file(cfg);
  REQUIRE(loaded.error.empty());
  std::string err;
  auto store = terrastat::hal::FileTileStore::open(out + "/maps", err);
  REQUIRE(store);
  terrastat::pipeline::GlobalStage resumed(
      terrastat::pipeline::at_resolutions(loaded.config.firmware.pipeline.global,
                                          loaded.config.terrain),
      store.get());
  REQUIRE(resumed.start(terrastat::pipeline::GlobalStart::kResume).empty());
  CHECK(resumed.terrain().checkpoint_sequence() >= 1);
  std::size_t same = 0;
  const terrastat::GridSpec g = t.map->grid();
  for (std::int32_t y = 0; y < g.ny; ++y) {
    for (std::int32_t x = 0; x < g.nx; ++x) {
      const terrastat::CellIndex at{g.origin.x + x, g.origin.y + y};
      const terrastat::CellStats* want = t.map->find(at);
      if (want == nullptr || want->empty()) {
        continue;
      }
      const terrastat::CellStats* got = resumed.terrain().find(at);
      // Bit for bit: the records hold every field exactly (the struct has padding).
      same += got != nullptr && terrastat::encode_terrain_record(*got) ==
                                    terrastat::encode_terrain_record(*want)
                  ? 1U
                  : 0U;
    }
  }
  CHECK(same == known);
  std::ifstream summary(out + "/summary.txt");
  std::string text((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
  CHECK(text.find("stopped by signal") != std::string::npos);
  CHECK(text.find("output invalidated") != std::string::npos);
}
