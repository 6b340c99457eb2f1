#include <catch2/catch.hpp>

#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "core/common/crc.hpp"
#include "sched/audit_log.hpp"
#include "sched/virtual_executive.hpp"

using namespace terrastat::sched;
using terrastat::kNsPerMs;
using terrastat::TimeNs;

namespace {

void nop(void*, const JobContext&) noexcept {}
TimeNs cost(void*, const JobContext& j) noexcept {
  return (1 + static_cast<TimeNs>(j.job % 3)) * kNsPerMs;
}

std::filesystem::path temp_log(const char* tag) {
  return std::filesystem::temp_directory_path() /
         ("terrastat_audit_" + std::string(tag) + "_" + std::to_string(::getpid()) + ".bin");
}

void flip_bits(const std::filesystem::path& p, std::uint64_t offset, unsigned mask) {
  std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(offset));
  char c = 0;
  f.read(&c, 1);
  c = static_cast<char>(static_cast<unsigned char>(c) ^ mask);
  f.seekp(static_cast<std::streamoff>(offset));
  f.write(&c, 1);
}

void flip_byte(const std::filesystem::path& p, std::uint64_t offset) {
  std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(offset));
  char c = 0;
  f.read(&c, 1);
  c = static_cast<char>(c ^ 0x5A);
  f.seekp(static_cast<std::streamoff>(offset));
  f.write(&c, 1);
}

struct Fixture {
  TaskTable table;
  std::unique_ptr<VirtualExecutive> ex;
  Fixture() {
    TaskSpec a;
    a.name = "fast";
    a.period_ns = 5 * kNsPerMs;
    a.entry = &nop;
    a.cost = &cost;
    TaskSpec b = a;
    b.name = "slow";
    b.period_ns = 20 * kNsPerMs;
    b.deadline_ns = 8 * kNsPerMs;
    REQUIRE(table.add(b) == SchedError::kOk);
    REQUIRE(table.add(a) == SchedError::kOk);
    REQUIRE(table.freeze(50) == SchedError::kOk);
    ex = std::make_unique<VirtualExecutive>(table);
  }
};

}  // namespace

TEST_CASE("Audit log round-trips a run's counters and histograms", "[sched][audit]") {
  Fixture fx;
  const auto path = temp_log("roundtrip");
  AuditLogWriter w;
  REQUIRE(w.open(path.c_str(), fx.table, kAuditFlagVirtualClock, 0));
  for (TimeNs k = 1; k <= 3; ++k) {
    fx.ex->run_until(k * 100 * kNsPerMs);
    REQUIRE(w.write_snapshot(fx.ex->audits(), fx.ex->now()));
  }
  w.close();
  AuditLog log;
  REQUIRE(read_audit_log(path.string(), log).empty());
  REQUIRE(log.sequence == 3);
  REQUIRE(log.written_ns == 300 * kNsPerMs);
  REQUIRE(log.header.flags == kAuditFlagVirtualClock);
  REQUIRE(log.tasks.size() == 2);
  REQUIRE(std::string(log.tasks[0].name) == "slow");
  REQUIRE(log.tasks[0].deadline_ns == 8 * kNsPerMs);
  REQUIRE(log.tasks[0].priority == 49);
  REQUIRE(log.tasks[1].priority == 50);
  for (std::size_t i = 0; i < 2; ++i) {
    auto live = std::make_unique<TaskAuditCounts>();
    fx.ex->audit(i).snapshot(*live);
    REQUIRE(std::memcmp(live.get(), &log.counts[i], sizeof(TaskAuditCounts)) == 0);
  }
  REQUIRE(log.counts[1].jobs == 60);  // 300 ms / 5 ms

  SECTION("a corrupt newest slot falls back to the previous snapshot") {
    // Sequence 3 lives in slot 1.
    flip_byte(path, audit_slot_offset(2, 1) + sizeof(AuditSlotHeader) + 100);
    AuditLog older;
    REQUIRE(read_audit_log(path.string(), older).empty());
    REQUIRE(older.sequence == 2);
    REQUIRE(older.counts[1].jobs == 40);
    flip_byte(path, audit_slot_offset(2, 0) + sizeof(AuditSlotHeader) + 100);
    REQUIRE(read_audit_log(path.string(), older).find("no valid snapshot") != std::string::npos);
  }
  SECTION("a flipped bit in a task record is refused, not analysed") {
    // The review's case: priority 79 read as 75 (bit 2 of the priority's low byte). Here
    // the record of "fast" (index 1) holds priority 50 = 0x32; bit 2 flips it to 54.
    const std::uint64_t prio =
        sizeof(AuditFileHeader) + sizeof(AuditTaskRecord) + offsetof(AuditTaskRecord, priority);
    AuditLog fine;
    REQUIRE(read_audit_log(path.string(), fine).empty());  // control: intact, accepted
    REQUIRE(fine.tasks[1].priority == 50);
    flip_bits(path, prio, 0x04);
    AuditLog bad;
    const std::string e = read_audit_log(path.string(), bad);
    REQUIRE(e == "task record 1 CRC mismatch (the log's task table is corrupt)");
    flip_bits(path, prio, 0x04);
    REQUIRE(read_audit_log(path.string(), bad).empty());
  }
  SECTION("bad magic, bad header and truncation are reported") {
    flip_byte(path, 20);
    REQUIRE_FALSE(read_audit_log(path.string(), log).empty());
    flip_byte(path, 20);
    flip_byte(path, 0);
    REQUIRE(read_audit_log(path.string(), log).find("magic") != std::string::npos);
    flip_byte(path, 0);
    std::filesystem::resize_file(path, audit_slot_offset(2, 2) - 1);
    REQUIRE(read_audit_log(path.string(), log) == "file truncated");
  }
  std::filesystem::remove(path);
  REQUIRE(read_audit_log(path.string(), log).find("cannot open") != std::string::npos);
}

TEST_CASE("Audit log reader refuses directories, devices, huge files and old versions",
          "[sched][audit]") {
  AuditLog log;
  const auto dir = temp_log("dir");
  std::filesystem::create_directories(dir);
  REQUIRE(read_audit_log(dir.string(), log) == "is a directory, not an audit log");
  std::filesystem::remove(dir);
  REQUIRE(read_audit_log("/dev/null", log) == "not a regular file");
  const auto big = temp_log("big");
  {
    std::ofstream f(big, std::ios::binary);
    f.seekp(static_cast<std::streamoff>(kAuditLogMaxBytes));
    f.put('x');
  }
  REQUIRE(read_audit_log(big.string(), log).find("too large") != std::string::npos);
  std::filesystem::remove(big);
  // A version 1 header (valid CRC) is refused by name.
  Fixture fx;
  const auto v1 = temp_log("v1");
  AuditLogWriter w;
  REQUIRE(w.open(v1.c_str(), fx.table, 0, 0));
  REQUIRE(w.write_snapshot(fx.ex->audits(), 1));
  w.close();
  {
    std::fstream f(v1, std::ios::in | std::ios::out | std::ios::binary);
    AuditFileHeader h;
    f.read(reinterpret_cast<char*>(&h), sizeof h);
    h.version = 1;
    h.crc = 0;
    h.crc = terrastat::crc32_iso({reinterpret_cast<const std::byte*>(&h), sizeof h});
    f.seekp(0);
    f.write(reinterpret_cast<const char*>(&h), sizeof h);
  }
  REQUIRE(read_audit_log(v1.string(), log) ==
          "unsupported audit log version 1 (this build reads 2)");
  std::filesystem::remove(v1);
}

TEST_CASE("Audit logs are per boot: the next index, never an overwrite", "[sched][audit]") {
  Fixture fx;
  const auto dir = temp_log("boots");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir / "audit-000007.tslog.bak") << "not a log name";  // ignored
    std::ofstream(dir / "notes.txt") << "x";
  }
  AuditLogWriter first;
  REQUIRE(first.open_next(dir.c_str(), fx.table, 0, 0));
  REQUIRE(std::string(first.path()) == (dir / "audit-000001.tslog").string());
  fx.ex->run_until(100 * kNsPerMs);
  REQUIRE(first.write_snapshot(fx.ex->audits(), fx.ex->now()));
  REQUIRE(first.sync());
  REQUIRE(first.syncs() == 1);
  first.close();
  std::ifstream in(first.path(), std::ios::binary);
  const std::string before((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());

  AuditLogWriter second;  // the next boot
  REQUIRE(second.open_next(dir.c_str(), fx.table, 0, 0));
  REQUIRE(std::string(second.path()) == (dir / "audit-000002.tslog").string());
  REQUIRE(second.write_snapshot(fx.ex->audits(), fx.ex->now()));
  second.close();
  std::ifstream again((dir / "audit-000001.tslog"), std::ios::binary);
  const std::string after((std::istreambuf_iterator<char>(again)),
                          std::istreambuf_iterator<char>());
  REQUIRE(after == before);  // the previous boot's log is untouched
  AuditLog log;
  REQUIRE(read_audit_log((dir / "audit-000002.tslog").string(), log).empty());
  REQUIRE(log.header.boot_index == 2);

  // An exact path that exists is refused (EEXIST) and left as it was.
  AuditLogWriter third;
  REQUIRE_FALSE(third.open((dir / "audit-000001.tslog").c_str(), fx.table, 0, 0));
  REQUIRE(third.last_errno() == EEXIST);
  std::ifstream still((dir / "audit-000001.tslog"), std::ios::binary);
  REQUIRE(std::string((std::istreambuf_iterator<char>(still)), std::istreambuf_iterator<char>()) ==
          before);
  // A folder that does not exist: a clean failure, nothing created.
  AuditLogWriter fourth;
  REQUIRE_FALSE(fourth.open_next((dir / "missing").c_str(), fx.table, 0, 0));
  REQUIRE(fourth.last_errno() == ENOENT);
  REQUIRE(audit_log_index("audit-000042.tslog") == 42);
  REQUIRE(audit_log_index("audit-00004x.tslog") == 0);
  REQUIRE(audit_log_index("audit-0000042.tslog") == 0);
  std::filesystem::remove_all(dir);
}
