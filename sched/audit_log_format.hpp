#pragma once
// On-disk layout of the timing audit log, version 2. Little-endian, fixed-width fields,
// written and read as these structs (both targets, x86-64 and aarch64, are little-endian;
// the static_asserts pin sizes so a compiler change cannot silently change the format).
//
//   AuditFileHeader | AuditTaskRecord x task_count | slot 0 | slot 1
//   slot = AuditSlotHeader | TaskAuditCounts x task_count
//
// The two slots are written alternately, each with its own CRC-32 and sequence number, so
// a crash in the middle of a write leaves the previous snapshot intact. The counts are
// cumulative since the start, so the newest valid slot is the whole story.
//
// Every part carries its own CRC-32/ISO: the header, each task record (new in version 2:
// in version 1 a flipped bit in a record, e.g. a priority 79 read as 75, went unnoticed),
// each slot. A reader refuses a log whose header or any task record fails its CRC, and
// falls back to the other slot when one slot fails.
//
// Version 2 also records each task's class (TaskClass) and the boot index of a per-boot
// log (audit-NNNNNN.tslog) in the header. Version 1 logs are refused by name.
#include <bit>
#include <cstdint>
#include <type_traits>

#include "sched/histogram.hpp"
#include "sched/task.hpp"
#include "sched/task_audit.hpp"

namespace terrastat::sched {

inline constexpr char kAuditMagic[8] = {'T', 'S', 'A', 'U', 'D', 'I', 'T', '\0'};
inline constexpr std::uint32_t kAuditVersion = 2;

// Header flags: what the run was, so that an analysis of a degraded run says so.
inline constexpr std::uint32_t kAuditFlagNonRtScheduling = 1U << 0;  // SCHED_FIFO refused
inline constexpr std::uint32_t kAuditFlagMemoryNotLocked = 1U << 1;  // mlockall refused/skipped
inline constexpr std::uint32_t kAuditFlagVirtualClock = 1U << 2;     // simulated time

struct AuditFileHeader {
  char magic[8] = {};
  std::uint32_t version = kAuditVersion;
  std::uint32_t task_count = 0;
  std::uint32_t flags = 0;
  std::uint32_t hist_sub_bits = kHistSubBits;
  std::uint32_t hist_max_bits = kHistMaxBits;
  std::uint32_t hist_bins = kHistBins;
  std::uint32_t task_record_bytes = 0;
  std::uint32_t slot_bytes = 0;
  TimeNs epoch_ns = 0;
  std::uint32_t boot_index = 0;  // NNNNNN of a per-boot log; 0 for a log at a given path
  std::uint32_t crc = 0;         // CRC-32/ISO of this header with crc = 0
};
static_assert(sizeof(AuditFileHeader) == 56 && std::is_trivially_copyable_v<AuditFileHeader>);

struct AuditTaskRecord {
  char name[kTaskNameCapacity] = {};
  TimeNs period_ns = 0;
  TimeNs deadline_ns = 0;
  TimeNs budget_ns = 0;
  TimeNs offset_ns = 0;
  std::int32_t priority = 0;
  std::int32_t rank = 0;
  std::int32_t cpu = -1;
  std::uint32_t task_class = 0;  // TaskClass
  std::uint32_t reserved = 0;
  std::uint32_t crc = 0;  // CRC-32/ISO of this record with crc = 0
};
static_assert(sizeof(AuditTaskRecord) == 88 && std::is_trivially_copyable_v<AuditTaskRecord>);

struct AuditSlotHeader {
  std::uint64_t sequence = 0;  // 0: never written
  TimeNs written_ns = 0;
  std::uint32_t task_count = 0;
  std::uint32_t crc = 0;  // CRC-32/ISO of this header (crc = 0) and the counts after it
};
static_assert(sizeof(AuditSlotHeader) == 24);

static_assert(std::is_trivially_copyable_v<TaskAuditCounts>);
static_assert(sizeof(TaskAuditCounts) == std::size_t{88} + std::size_t{12} * kHistBins,
              "format v2 layout");
static_assert(std::endian::native == std::endian::little, "the log is little-endian");

constexpr std::uint64_t audit_slot_bytes(std::uint32_t tasks) noexcept {
  return sizeof(AuditSlotHeader) + std::uint64_t{tasks} * sizeof(TaskAuditCounts);
}
constexpr std::uint64_t audit_slot_offset(std::uint32_t tasks, std::uint32_t slot) noexcept {
  return sizeof(AuditFileHeader) + std::uint64_t{tasks} * sizeof(AuditTaskRecord) +
         slot * audit_slot_bytes(tasks);
}

// The largest valid log (kMaxTasks tasks): readers refuse anything bigger before reading.
inline constexpr std::uint64_t kAuditLogMaxBytes = audit_slot_offset(kMaxTasks, 2);

}  // namespace terrastat::sched
