#pragma once
// Writing and reading the timing audit log (format: audit_log_format.hpp).
//
// The writer opens the file and preallocates its snapshot buffer at initialisation;
// write_snapshot() then copies the live audits into it and pwrite()s one slot: no heap,
// no lock. pwrite is a system call that can block on I/O, which is why only the
// lowest-priority task calls it (the executive adds that task itself).
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "sched/audit_log_format.hpp"
#include "sched/task_audit.hpp"
#include "sched/task_table.hpp"

namespace terrastat::sched {

class AuditLogWriter {
 public:
  AuditLogWriter() = default;
  AuditLogWriter(const AuditLogWriter&) = delete;
  AuditLogWriter& operator=(const AuditLogWriter&) = delete;
  AuditLogWriter(AuditLogWriter&&) = delete;
  AuditLogWriter& operator=(AuditLogWriter&&) = delete;
  ~AuditLogWriter();

  // Creates `path`, which must not exist (O_EXCL: an earlier run's log is never
  // truncated; EEXIST otherwise), and writes the header and task records. Returns false
  // and leaves the writer closed on any error (last_errno() says which).
  bool open(const char* path, const TaskTable& table, std::uint32_t flags, TimeNs epoch_ns);
  // Per-boot log: creates DIR/audit-NNNNNN.tslog with NNNNNN (6 digits, from 000001) one
  // more than the highest index already in `dir`, as open() does. Logs from earlier boots
  // are kept; deleting old ones is the operator's (or logrotate's) call.
  bool open_next(const char* dir, const TaskTable& table, std::uint32_t flags, TimeNs epoch_ns);
  // fdatasync: the snapshots written so far survive a power cut. Blocks on the disk, so
  // only a non-real-time thread calls it (the executive's background audit-log task, or a
  // worker). Not concurrently with write_snapshot(). Returns false (and counts) on error.
  bool sync() noexcept;
  // Snapshot of `audits` (one per table entry) stamped `now_ns`. Returns false on a write
  // error, which is also counted.
  bool write_snapshot(std::span<const TaskAudit> audits, TimeNs now_ns) noexcept;
  // Records the run's epoch in the header once it is known (start() comes after open()).
  bool set_epoch(TimeNs epoch_ns) noexcept;
  void close() noexcept;

  [[nodiscard]] bool is_open() const noexcept { return fd_ >= 0; }
  [[nodiscard]] int last_errno() const noexcept { return errno_; }
  [[nodiscard]] std::uint64_t snapshots() const noexcept { return sequence_; }
  [[nodiscard]] std::uint64_t write_errors() const noexcept { return write_errors_; }
  [[nodiscard]] std::uint64_t syncs() const noexcept { return syncs_; }
  [[nodiscard]] std::uint64_t sync_errors() const noexcept { return sync_errors_; }
  // The file opened last (empty before).
  [[nodiscard]] const char* path() const noexcept { return path_.c_str(); }

 private:
  std::string path_;
  std::uint64_t syncs_ = 0;
  std::uint64_t sync_errors_ = 0;
  int fd_ = -1;
  int errno_ = 0;
  AuditFileHeader header_;
  std::uint32_t tasks_ = 0;
  std::uint64_t sequence_ = 0;
  std::uint64_t write_errors_ = 0;
  std::unique_ptr<std::byte[]> slot_;  // audit_slot_bytes(tasks_), allocated by open()
};

// A parsed log: the newest valid snapshot.
struct AuditLog {
  AuditFileHeader header;
  std::vector<AuditTaskRecord> tasks;
  std::vector<TaskAuditCounts> counts;  // same order as tasks
  std::uint64_t sequence = 0;
  TimeNs written_ns = 0;
};

// The index of a per-boot log name ("audit-000042.tslog" -> 42), or 0 if `name` is not one.
std::uint32_t audit_log_index(std::string_view name) noexcept;

// Reads and validates `path`. Returns an empty string on success, else what is wrong.
std::string read_audit_log(const std::string& path, AuditLog& out);

}  // namespace terrastat::sched
