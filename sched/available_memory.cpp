#include "sched/available_memory.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <string>

namespace terrastat::sched {
namespace {

std::uint64_t meminfo_kib(const std::string& key) {
  std::ifstream in("/proc/meminfo");
  std::string name;
  std::uint64_t value = 0;
  std::string unit;
  while (in >> name >> value >> unit) {
    if (name == key + ":") {
      return value;
    }
  }
  return 0;
}

std::uint64_t vm_size_bytes() {
  std::ifstream in("/proc/self/statm");
  std::uint64_t pages = 0;
  in >> pages;
  return pages * 4096;
}

}  // namespace

std::uint64_t available_memory_bytes() {
  std::uint64_t avail = std::numeric_limits<std::uint64_t>::max();
  const std::uint64_t mem = meminfo_kib("MemAvailable");
  if (mem > 0) {
    avail = (mem + meminfo_kib("SwapFree")) * 1024;
  }
  for (const int res : {RLIMIT_AS, RLIMIT_DATA}) {
    rlimit lim{};
    if (::getrlimit(res, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY) {
      const std::uint64_t used = vm_size_bytes();
      const auto cap = static_cast<std::uint64_t>(lim.rlim_cur);
      avail = std::min(avail, cap > used ? cap - used : 0);
    }
  }
  return avail;
}

}  // namespace terrastat::sched
