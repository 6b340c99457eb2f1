// Stale temporaries in an unlocked output folder: only those of dead processes, with our
// prefixes, regular files directly in the folder, are removed.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "hal/storage/stale_temporaries.hpp"
#include "test/storage/storage_scratch.hpp"

namespace fs = std::filesystem;

namespace {

// The pid of a process that has exited and been reaped (so no process has it, unless the
// kernel reuses it within the test: it allocates pids in increasing order).
pid_t dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) {
    _exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

void touch(const fs::path& p) { std::ofstream(p) << "partial"; }

}  // namespace

TEST_CASE("temporaries of dead processes are removed, live ones and others kept", "[storage]") {
  terrastat::test::Scratch s("tmpclean");
  const std::string dead = std::to_string(dead_pid());
  const std::string alive = std::to_string(::getpid());
  const fs::path gone[] = {s.path() / ("terrain.tstat.tmp." + dead),
                           s.path() / ("trav-cost.png.tmp." + dead)};
  const fs::path kept[] = {
      s.path() / ("terrain.tstat.tmp." + alive),  // a save running now
      s.path() / ("notes.txt.tmp." + dead),       // not one of our prefixes
      s.path() / ("terrain.tstat.tmp." + dead + "x"),
      s.path() / "terrain.tstat",
  };
  for (const auto& p : gone) {
    touch(p);
  }
  for (const auto& p : kept) {
    touch(p);
  }
  fs::create_directory(s.path() / ("terrain.dir.tmp." + dead));  // a folder is never removed
  fs::create_directory(s.path() / "sub");
  touch(s.path() / "sub" / ("terrain.tstat.tmp." + dead));  // nor anything below the folder
  const auto r = terrastat::hal::remove_dead_temporaries(s.str(), {"terrain", "trav"});
  CHECK(r.error.empty());
  CHECK(r.removed == 2);
  CHECK(r.kept_alive == 1);
  for (const auto& p : gone) {
    CHECK_FALSE(fs::exists(p));
  }
  for (const auto& p : kept) {
    CHECK(fs::exists(p));
  }
  CHECK(fs::exists(s.path() / ("terrain.dir.tmp." + dead)));
  CHECK(fs::exists(s.path() / "sub" / ("terrain.tstat.tmp." + dead)));
  CHECK_FALSE(
      terrastat::hal::remove_dead_temporaries((s.path() / "nope").string(), {"t"}).error.empty());
}
