// libFuzzer target for the timing audit log reader: bytes as a log file give a parsed log
// or an error, never a crash, an over-read or a huge allocation. The reader takes a path,
// so the bytes go to an anonymous memory file named through /proc/self/fd.
//
// Random bytes stop at the header checks, so half of the inputs are patches instead: a
// valid log, written once by the real writer from a short virtual-clock run, with the
// input applied as (offset, value) byte patches and an optional cut. That reaches the task
// records, the snapshot slots and their checksums.
#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "sched/audit_log.hpp"
#include "sched/virtual_executive.hpp"
#include "test/fuzz/fuzz_support.hpp"

namespace {

namespace sched = terrastat::sched;
using terrastat::kNsPerMs;
using terrastat::TimeNs;

void nop(void* /*context*/, const sched::JobContext& /*job*/) noexcept {}
TimeNs cost(void* /*context*/, const sched::JobContext& job) noexcept {
  return (1 + static_cast<TimeNs>(job.job % 3)) * kNsPerMs;
}

std::string fd_path(int fd) { return "/proc/self/fd/" + std::to_string(fd); }

// A real log: two tasks, three snapshots of a 300 ms virtual run.
std::vector<std::uint8_t> make_valid_log() {
  sched::TaskTable table;
  sched::TaskSpec a;
  a.name = "fast";
  a.period_ns = 5 * kNsPerMs;
  a.entry = &nop;
  a.cost = &cost;
  sched::TaskSpec b = a;
  b.name = "slow";
  b.period_ns = 20 * kNsPerMs;
  terrastat::fuzz::require(table.add(a) == sched::SchedError::kOk &&
                           table.add(b) == sched::SchedError::kOk &&
                           table.freeze(50) == sched::SchedError::kOk);
  auto ex = std::make_unique<sched::VirtualExecutive>(table);
  // The writer creates its file (O_EXCL: one log per boot, never an existing file), so the
  // seed log goes to a fresh name in a fresh folder, read back and removed.
  char dir[] = "/tmp/terrastat_audit_fuzz_XXXXXX";
  terrastat::fuzz::require(::mkdtemp(dir) != nullptr);
  const std::string path = std::string(dir) + "/seed.tslog";
  sched::AuditLogWriter w;
  terrastat::fuzz::require(w.open(path.c_str(), table, sched::kAuditFlagVirtualClock, 0));
  for (TimeNs k = 1; k <= 3; ++k) {
    ex->run_until(k * 100 * kNsPerMs);
    terrastat::fuzz::require(w.write_snapshot(ex->audits(), ex->now()));
  }
  w.close();
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  terrastat::fuzz::require(fd >= 0);
  std::vector<std::uint8_t> out(static_cast<std::size_t>(::lseek(fd, 0, SEEK_END)));
  terrastat::fuzz::require(::pread(fd, out.data(), out.size(), 0) ==
                           static_cast<ssize_t>(out.size()));
  ::close(fd);
  ::unlink(path.c_str());
  ::rmdir(dir);
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const int fd = ::memfd_create("audit_fuzz", MFD_CLOEXEC);
  static const std::vector<std::uint8_t> valid = make_valid_log();
  terrastat::fuzz::require(fd >= 0);
  std::vector<std::uint8_t> bytes(data, data + size);
  if (size >= 1 && (data[0] & 1U) != 0) {
    // Patches: [flags][cut u16][offset u16, value]...; flags bit 1 applies the cut.
    bytes = valid;
    for (std::size_t i = 3; i + 2 < size; i += 3) {
      const std::size_t at =
          (data[i] | (static_cast<std::size_t>(data[i + 1]) << 8U)) % bytes.size();
      bytes[at] = data[i + 2];
    }
    if ((data[0] & 2U) != 0 && size >= 3) {
      bytes.resize((data[1] | (static_cast<std::size_t>(data[2]) << 8U)) % (bytes.size() + 1));
    }
  }
  terrastat::fuzz::require(::ftruncate(fd, 0) == 0);
  terrastat::fuzz::require(::pwrite(fd, bytes.data(), bytes.size(), 0) ==
                           static_cast<ssize_t>(bytes.size()));
  static const std::string path = fd_path(fd);
  sched::AuditLog log;
  if (read_audit_log(path, log).empty()) {
    terrastat::fuzz::require(log.tasks.size() == log.counts.size());
  }
  return 0;
}
