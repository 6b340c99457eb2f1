#pragma once
// How much more this process may allocate, for the start-up memory checks of terrastatd
// (firmware/pipeline_setup.cpp) and of the offline tools (tools/terrastat/memory_check.hpp):
//   - MemAvailable (/proc/meminfo), plus SwapFree unless the memory will be locked
//     (kLocked: terrastatd's threaded runs mlockall, and locked pages cannot be swapped);
//   - within RLIMIT_AS less the mapped size (VmSize) and RLIMIT_DATA less the data segments
//     (VmData, /proc/self/status);
//   - within the process's cgroup v2 memory.max less its memory.current (a systemd unit's
//     MemoryMax=, a container's limit), where /proc/self/cgroup names one.
// UINT64_MAX when nothing can be read. Reads /proc and /sys and allocates (streams, strings):
// initialisation only, never on a periodic path.
#include <cstdint>

namespace terrastat::sched {

enum class MemoryUse : std::uint8_t {
  kPageable,  // may be swapped out
  kLocked,    // will be locked in RAM (mlockall)
};

std::uint64_t available_memory_bytes(MemoryUse use);

}  // namespace terrastat::sched
