#include "sched/available_memory.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

namespace terrastat::sched {
namespace {

constexpr std::uint64_t kNone = std::numeric_limits<std::uint64_t>::max();

// Two "Key:   value kB" lines of one file (/proc/meminfo, /proc/self/status), read once: the
// values in bytes, 0 for a missing key. Line by line: some lines carry no unit.
struct TwoFields {
  std::uint64_t first = 0;
  std::uint64_t second = 0;
};
TwoFields kib_fields(const char* path, const std::string& first, const std::string& second) {
  TwoFields out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const auto value = [&](const std::string& key, std::uint64_t& to) {
      if (line.compare(0, key.size() + 1, key + ":") == 0) {
        std::istringstream fields(line.substr(key.size() + 1));
        std::uint64_t kib = 0;
        fields >> kib;
        to = kib * 1024;
      }
    };
    value(first, out.first);
    value(second, out.second);
  }
  return out;
}

// One number from a cgroup file; kNone for "max", a missing file or anything unreadable.
std::uint64_t cgroup_number(const std::string& path) {
  std::ifstream in(path);
  std::string word;
  if (!(in >> word) || word == "max") {
    return kNone;
  }
  try {
    return std::stoull(word);
  } catch (const std::exception&) {
    return kNone;
  }
}

// A limit less the usage, both read from files; kNone without a limit.
std::uint64_t headroom(const std::string& limit_file, const std::string& usage_file) {
  const std::uint64_t max = cgroup_number(limit_file);
  if (max == kNone) {
    return kNone;
  }
  const std::uint64_t current = cgroup_number(usage_file);
  const std::uint64_t used = current == kNone ? 0 : current;
  return max > used ? max - used : 0;
}

// The process's cgroup memory limit less its usage: v2 ("0::/path" in /proc/self/cgroup:
// memory.max, memory.current) or a v1 memory controller ("N:memory:/path":
// memory.limit_in_bytes, whose "no limit" is a number near 2^63, memory.usage_in_bytes).
std::uint64_t cgroup_headroom() {
  std::ifstream in("/proc/self/cgroup");
  std::string line;
  std::uint64_t room = kNone;
  while (std::getline(in, line)) {
    if (line.rfind("0::", 0) == 0) {
      const std::string dir = "/sys/fs/cgroup" + line.substr(3);
      room = std::min(room, headroom(dir + "/memory.max", dir + "/memory.current"));
    } else if (const auto at = line.find(":memory:"); at != std::string::npos) {
      const std::string dir = "/sys/fs/cgroup/memory" + line.substr(at + 8);
      room =
          std::min(room, headroom(dir + "/memory.limit_in_bytes", dir + "/memory.usage_in_bytes"));
    }
  }
  return room;
}

// A resource limit less what already counts against it; kNone when unlimited.
std::uint64_t rlimit_headroom(int resource, std::uint64_t used) {
  rlimit lim{};
  if (::getrlimit(resource, &lim) != 0 || lim.rlim_cur == RLIM_INFINITY) {
    return kNone;
  }
  const auto cap = static_cast<std::uint64_t>(lim.rlim_cur);
  return cap > used ? cap - used : 0;
}

}  // namespace

std::uint64_t available_memory_bytes(MemoryUse use) {
  std::uint64_t avail = kNone;
  const TwoFields mem = kib_fields("/proc/meminfo", "MemAvailable", "SwapFree");
  if (mem.first > 0) {
    avail = mem.first + (use == MemoryUse::kLocked ? 0 : mem.second);
  }
  const TwoFields vm = kib_fields("/proc/self/status", "VmSize", "VmData");
  avail = std::min(avail, rlimit_headroom(RLIMIT_AS, vm.first));
  avail = std::min(avail, rlimit_headroom(RLIMIT_DATA, vm.second));
  return std::min(avail, cgroup_headroom());
}

}  // namespace terrastat::sched
