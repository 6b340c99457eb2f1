#pragma once
// Temporaries left by killed runs in an output folder that no lock protects (the CLI's
// --out folders; the map folder has FileTileStore's lock and its own cleanup). A file is
// removed only when all of these hold: it is directly in `folder` (no recursion, no
// sub-folder), a regular file, named "<name>.tmp.<pid>" as AtomicFileSink names its
// temporaries, <name> starts with one of `prefixes`, and no process <pid> exists
// (kill(pid, 0) fails with ESRCH) — so a save running concurrently is never disturbed.
// Thread role: start-up of a command; blocking, allocates.
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>

namespace terrastat::hal {

struct StaleCleanup {
  std::uint64_t removed = 0;
  std::uint64_t kept_alive = 0;  // temporaries of a process that still runs
  std::uint64_t failed = 0;
  std::string error;  // the first failure, empty if none
};

StaleCleanup remove_dead_temporaries(const std::string& folder,
                                     std::initializer_list<std::string_view> prefixes);

}  // namespace terrastat::hal
