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

#include "core/terrain/map_file.hpp"
#include "core/trav/global_trav_map.hpp"
#include "hal/storage/file_source.hpp"
#include "test/firmware/wire_fixture.hpp"

namespace {

// A 100 m global extent: today's fixed-extent map at 400 m is a 128 MiB checkpoint, whose
// fsync alone can exceed the 1 s shutdown bound on this VM (the tiled global maps remove it).
std::string small_config(const std::string& dir) {
  const std::string path = dir + "/small.toml";
  std::ifstream in(TERRASTAT_DEFAULT_CONFIG);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "extent_x_m = 400.0\nextent_y_m = 400.0";
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), "extent_x_m = 100.0\nextent_y_m = 100.0");
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST_CASE("terrastatd: SIGTERM mid-run exits 0 within 1 s with a loadable checkpoint",
          "[firmware][process]") {
  const auto& d = terrastat::test::wire_drive();
  const std::string out = d.dir + "/sigterm";
  const std::string cfg = small_config(d.dir);
  int err_pipe[2];
  REQUIRE(pipe(err_pipe) == 0);
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, STDOUT_FILENO);
    dup2(err_pipe[1], STDERR_FILENO);
    close(err_pipe[0]);
    execl(TERRASTATD_PATH, "terrastatd", "--replay", d.pcap.c_str(), "--ins", d.ins.c_str(),
          "--config", cfg.c_str(), "--out", out.c_str(), "--allow-non-rt", "--no-progress",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  close(err_pipe[1]);
  // Start-up (loading, allocating, locking memory, warm-up) takes a while on a loaded
  // machine: wait for "init complete", then stop it 0.8 s into the 2.5 s of data.
  std::string said;
  const auto started = std::chrono::steady_clock::now();
  while (said.find("init complete") == std::string::npos &&
         std::chrono::steady_clock::now() - started < std::chrono::seconds(30)) {
    char buf[256];
    const ssize_t n = read(err_pipe[0], buf, sizeof buf);
    if (n <= 0) {
      break;
    }
    said.append(buf, static_cast<std::size_t>(n));
  }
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
  close(err_pipe[0]);
  REQUIRE(done == pid);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(seconds < 1.0);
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
  std::ifstream summary(out + "/summary.txt");
  std::string text((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
  CHECK(text.find("stopped by signal") != std::string::npos);
  CHECK(text.find("output invalidated") != std::string::npos);
}
