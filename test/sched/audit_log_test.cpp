#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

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
