// libFuzzer target for the timing audit log reader: arbitrary bytes as a log file give a
// parsed log or an error, never a crash, an over-read or a huge allocation. The reader
// takes a path, so the bytes go to an anonymous memory file named through /proc/self/fd.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <string>

#include "sched/audit_log.hpp"
#include "test/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const int fd = ::memfd_create("audit_fuzz", MFD_CLOEXEC);
  terrastat::fuzz::require(fd >= 0);
  terrastat::fuzz::require(::ftruncate(fd, 0) == 0);
  terrastat::fuzz::require(::pwrite(fd, data, size, 0) == static_cast<ssize_t>(size));
  static const std::string path = "/proc/self/fd/" + std::to_string(fd);
  terrastat::sched::AuditLog log;
  const std::string err = terrastat::sched::read_audit_log(path, log);
  if (err.empty()) {
    terrastat::fuzz::require(log.tasks.size() == log.counts.size());
  }
  return 0;
}
