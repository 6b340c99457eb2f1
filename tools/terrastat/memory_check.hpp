#pragma once
// Memory a map configuration will allocate, checked against what the machine (and the
// process's limits) can give before anything is allocated, so that a configuration which
// validates but cannot be held is refused with "needs N MiB" instead of std::bad_alloc.
// An estimate from the cell counts and record sizes; the per-cell terms dominate.
#include <cstdint>
#include <string>

#include "tools/sim/replay.hpp"

namespace terrastat::cli {

// Bytes the replay pipeline allocates for these options (local and global terrain maps,
// traversability grid and global traversability map, their change tracking).
std::uint64_t replay_memory_bytes(const sim::ReplayOptions& options);

// Bytes this process may still allocate: MemAvailable + SwapFree, bounded by RLIMIT_AS and
// RLIMIT_DATA less what is mapped now. UINT64_MAX when nothing can be read.
std::uint64_t available_memory_bytes();

// Empty when `needed` (+ `other` bytes already known, such as a loaded sequence) fits,
// else "needs about N MiB (...), M MiB available".
std::string check_memory(const sim::ReplayOptions& options, std::uint64_t other_bytes);

}  // namespace terrastat::cli
