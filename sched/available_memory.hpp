#pragma once
// How much more this process may allocate: MemAvailable + SwapFree (/proc/meminfo), bounded
// by RLIMIT_AS and RLIMIT_DATA less what is mapped now (/proc/self/statm). UINT64_MAX when
// nothing can be read. The start-up memory checks of terrastatd (firmware/pipeline_setup.cpp)
// and of the offline tools (tools/terrastat/memory_check.hpp) compare their plans with it.
// Reads /proc and allocates (streams): initialisation only, never on a periodic path.
#include <cstdint>

namespace terrastat::sched {

std::uint64_t available_memory_bytes();

}  // namespace terrastat::sched
