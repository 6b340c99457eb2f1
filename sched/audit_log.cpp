#include "sched/audit_log.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <unistd.h>

#include <charconv>
#include <cstdio>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include "core/common/crc.hpp"

namespace terrastat::sched {
namespace {

template <typename T>
std::span<const std::byte> bytes_of(const T& v) noexcept {
  return {reinterpret_cast<const std::byte*>(&v), sizeof(T)};
}

bool write_all(int fd, const void* data, std::size_t n, std::uint64_t offset) noexcept {
  const auto* p = static_cast<const char*>(data);
  std::size_t done = 0;
  // Bounded: each pass writes at least one byte or fails out.
  while (done < n) {
    const ssize_t w = ::pwrite(fd, p + done, n - done, static_cast<off_t>(offset + done));
    if (w < 0 && errno == EINTR) {
      continue;
    }
    if (w <= 0) {
      return false;
    }
    done += static_cast<std::size_t>(w);
  }
  return true;
}

AuditTaskRecord record_of(const TaskInfo& t) noexcept {
  AuditTaskRecord r;
  std::memcpy(r.name, t.name.data(), kTaskNameCapacity);
  r.period_ns = t.period_ns;
  r.deadline_ns = t.deadline_ns;
  r.budget_ns = t.budget_ns;
  r.offset_ns = t.offset_ns;
  r.priority = t.priority;
  r.rank = static_cast<std::int32_t>(t.rank);
  r.cpu = t.cpu;
  return r;
}

}  // namespace

AuditLogWriter::~AuditLogWriter() { close(); }

bool AuditLogWriter::open(const char* path, const TaskTable& table, std::uint32_t flags,
                          TimeNs epoch_ns) {
  close();
  tasks_ = static_cast<std::uint32_t>(table.size());
  slot_ = std::make_unique<std::byte[]>(audit_slot_bytes(tasks_));
  path_ = path;
  fd_ = ::open(path, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    errno_ = errno;
    return false;
  }
  AuditFileHeader h;
  std::memcpy(h.magic, kAuditMagic, sizeof(kAuditMagic));
  h.task_count = tasks_;
  h.flags = flags;
  h.task_record_bytes = sizeof(AuditTaskRecord);
  h.slot_bytes = static_cast<std::uint32_t>(audit_slot_bytes(tasks_));
  h.epoch_ns = epoch_ns;
  h.crc = crc32_iso(bytes_of(h));
  header_ = h;
  bool ok = write_all(fd_, &h, sizeof(h), 0);
  for (std::uint32_t i = 0; ok && i < tasks_; ++i) {
    const AuditTaskRecord r = record_of(table[i]);
    ok = write_all(fd_, &r, sizeof(r), sizeof(h) + std::uint64_t{i} * sizeof(r));
  }
  // Both slots exist from the start (zeroed, sequence 0 = never written) so the file has
  // its final size and a reader never sees a short file.
  std::memset(slot_.get(), 0, audit_slot_bytes(tasks_));
  for (std::uint32_t s = 0; ok && s < 2; ++s) {
    ok = write_all(fd_, slot_.get(), audit_slot_bytes(tasks_), audit_slot_offset(tasks_, s));
  }
  if (!ok) {
    errno_ = errno;
    ::close(fd_);
    fd_ = -1;
    ::unlink(path);  // ours (O_EXCL): leave nothing partial behind
  }
  return ok;
}

bool AuditLogWriter::write_snapshot(std::span<const TaskAudit> audits, TimeNs now_ns) noexcept {
  if (fd_ < 0 || audits.size() < tasks_) {
    ++write_errors_;
    return false;
  }
  AuditSlotHeader h;
  h.sequence = sequence_ + 1;
  h.written_ns = now_ns;
  h.task_count = tasks_;
  auto* counts = reinterpret_cast<TaskAuditCounts*>(slot_.get() + sizeof(AuditSlotHeader));
  for (std::uint32_t i = 0; i < tasks_; ++i) {
    audits[i].snapshot(counts[i]);
  }
  std::memcpy(slot_.get(), &h, sizeof(h));
  h.crc = crc32_iso({slot_.get(), audit_slot_bytes(tasks_)});
  std::memcpy(slot_.get(), &h, sizeof(h));
  const auto slot = static_cast<std::uint32_t>(h.sequence & 1U);
  if (!write_all(fd_, slot_.get(), audit_slot_bytes(tasks_), audit_slot_offset(tasks_, slot))) {
    errno_ = errno;
    ++write_errors_;
    return false;
  }
  sequence_ = h.sequence;
  return true;
}

bool AuditLogWriter::set_epoch(TimeNs epoch_ns) noexcept {
  if (fd_ < 0) {
    return false;
  }
  header_.epoch_ns = epoch_ns;
  header_.crc = 0;
  header_.crc = crc32_iso(bytes_of(header_));
  if (!write_all(fd_, &header_, sizeof(header_), 0)) {
    errno_ = errno;
    ++write_errors_;
    return false;
  }
  return true;
}

void AuditLogWriter::close() noexcept {
  if (fd_ >= 0) {
    sync();
    ::close(fd_);
    fd_ = -1;
  }
}

bool AuditLogWriter::sync() noexcept {
  if (fd_ < 0 || ::fdatasync(fd_) != 0) {
    errno_ = fd_ < 0 ? EBADF : errno;
    ++sync_errors_;
    return false;
  }
  ++syncs_;
  return true;
}

std::uint32_t audit_log_index(std::string_view name) noexcept {
  constexpr std::string_view kPrefix = "audit-";
  constexpr std::string_view kSuffix = ".tslog";
  if (name.size() != kPrefix.size() + 6 + kSuffix.size() || !name.starts_with(kPrefix) ||
      !name.ends_with(kSuffix)) {
    return 0;
  }
  const std::string_view digits = name.substr(kPrefix.size(), 6);
  std::uint32_t v = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  return ec == std::errc{} && end == digits.data() + digits.size() ? v : 0;
}

bool AuditLogWriter::open_next(const char* dir, const TaskTable& table, std::uint32_t flags,
                               TimeNs epoch_ns) {
  DIR* d = ::opendir(dir);
  if (d == nullptr) {
    errno_ = errno;
    return false;
  }
  std::uint32_t highest = 0;
  // Bounded by the directory's entries.
  for (const dirent* e = ::readdir(d); e != nullptr; e = ::readdir(d)) {
    highest = std::max(highest, audit_log_index(e->d_name));
  }
  ::closedir(d);
  if (highest >= 999'999) {
    errno_ = ENOSPC;  // six digits used up: refuse rather than reuse a name
    return false;
  }
  // Another process may take the same index between our scan and the create: O_EXCL
  // makes that an EEXIST, and the next index is tried (a few times, then give up).
  for (std::uint32_t k = highest + 1; k <= highest + 8 && k <= 999'999; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "/audit-%06u.tslog", k);
    if (open((std::string(dir) + name).c_str(), table, flags, epoch_ns) || errno_ != EEXIST) {
      return is_open();
    }
  }
  return false;
}

namespace {

std::string check_header(const AuditFileHeader& h, std::size_t file_bytes) {
  AuditFileHeader copy = h;
  copy.crc = 0;
  if (std::memcmp(h.magic, kAuditMagic, sizeof(kAuditMagic)) != 0) {
    return "not a terrastat audit log (bad magic)";
  }
  if (h.version != kAuditVersion) {
    return "unsupported audit log version " + std::to_string(h.version);
  }
  if (crc32_iso(bytes_of(copy)) != h.crc) {
    return "header CRC mismatch";
  }
  if (h.hist_sub_bits != kHistSubBits || h.hist_max_bits != kHistMaxBits ||
      h.hist_bins != kHistBins || h.task_record_bytes != sizeof(AuditTaskRecord) ||
      h.task_count == 0 || h.task_count > kMaxTasks ||
      h.slot_bytes != audit_slot_bytes(h.task_count)) {
    return "header geometry does not match this build";
  }
  if (file_bytes < audit_slot_offset(h.task_count, 2)) {
    return "file truncated";
  }
  return {};
}

// Slot validity: CRC over the slot with its crc field zeroed.
bool slot_valid(const std::byte* slot, std::uint32_t tasks, AuditSlotHeader& h) {
  std::memcpy(&h, slot, sizeof(h));
  if (h.sequence == 0 || h.task_count != tasks) {
    return false;
  }
  std::vector<std::byte> copy(slot, slot + audit_slot_bytes(tasks));
  AuditSlotHeader zeroed = h;
  zeroed.crc = 0;
  std::memcpy(copy.data(), &zeroed, sizeof(zeroed));
  return crc32_iso(copy) == h.crc;
}

}  // namespace

std::string read_audit_log(const std::string& path, AuditLog& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return "cannot open " + path;
  }
  const std::vector<char> raw((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
  if (raw.size() < sizeof(AuditFileHeader)) {
    return "file too short for an audit log header";
  }
  const auto* base = reinterpret_cast<const std::byte*>(raw.data());
  std::memcpy(&out.header, base, sizeof(AuditFileHeader));
  if (std::string e = check_header(out.header, raw.size()); !e.empty()) {
    return e;
  }
  const std::uint32_t n = out.header.task_count;
  out.tasks.resize(n);
  std::memcpy(out.tasks.data(), base + sizeof(AuditFileHeader), n * sizeof(AuditTaskRecord));
  for (auto& t : out.tasks) {
    t.name[kTaskNameCapacity - 1] = '\0';  // never trust a file's terminator
  }
  int best = -1;
  AuditSlotHeader best_h{};
  for (std::uint32_t s = 0; s < 2; ++s) {
    AuditSlotHeader h{};
    if (slot_valid(base + audit_slot_offset(n, s), n, h) && h.sequence > best_h.sequence) {
      best = static_cast<int>(s);
      best_h = h;
    }
  }
  if (best < 0) {
    return "no valid snapshot in the log (never written, or both slots corrupt)";
  }
  out.sequence = best_h.sequence;
  out.written_ns = best_h.written_ns;
  out.counts.resize(n);
  std::memcpy(
      out.counts.data(),
      base + audit_slot_offset(n, static_cast<std::uint32_t>(best)) + sizeof(AuditSlotHeader),
      n * sizeof(TaskAuditCounts));
  return {};
}

}  // namespace terrastat::sched
