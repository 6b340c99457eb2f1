#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "core/common/point.hpp"
#include "core/common/pose.hpp"
#include "core/terrain/terrain_map.hpp"
#include "sched/lockfree/latest_value.hpp"
#include "sched/lockfree/spsc_ring.hpp"
#include "sched/virtual_executive.hpp"

using namespace terrastat;
using namespace terrastat::sched;

namespace {

constexpr std::size_t kPacketPoints = 64;
constexpr std::size_t kPackets = 300;  // 3 s of a 100 Hz packet stream

struct Packet {
  std::uint64_t seq = 0;
  std::array<LidarPoint, kPacketPoints> points{};
};

// The "recording": packets and poses made once from a seed before the run, as a replayed
// capture would be read before the run.
struct Recording {
  std::vector<Packet> packets;
  std::vector<Pose> poses;
};

std::uint64_t xorshift(std::uint64_t& s) {
  s ^= s << 13;
  s ^= s >> 7;
  s ^= s << 17;
  return s;
}

Recording make_recording(std::uint64_t seed) {
  Recording r;
  std::uint64_t s = seed;
  for (std::size_t k = 0; k < kPackets; ++k) {
    Packet p;
    p.seq = k;
    for (LidarPoint& pt : p.points) {
      const double u = static_cast<double>(xorshift(s) % 10'000) / 10'000.0;
      const double v = static_cast<double>(xorshift(s) % 10'000) / 10'000.0;
      pt.x = static_cast<float>(2.0 + 18.0 * u);
      pt.y = static_cast<float>(-10.0 + 20.0 * v);
      pt.z = static_cast<float>(-1.5 + 0.2 * std::sin(pt.x) + 0.01 * v);
      pt.t_ns = static_cast<TimeNs>(k) * 10 * kNsPerMs;
    }
    r.packets.push_back(p);
    Pose pose;
    pose.t_ns = static_cast<TimeNs>(k) * 10 * kNsPerMs;
    pose.x = 0.05 * static_cast<double>(k);  // 5 m/s east
    pose.yaw = 0.001 * static_cast<double>(k);
    r.poses.push_back(pose);
  }
  return r;
}

// FNV-1a over 64-bit words (a byte tail, if any, byte by byte): every bit of the outputs
// reaches the hash, at an eighth of the byte-wise cost (this runs under TSan too).
std::uint64_t fnv1a(std::uint64_t h, const void* data, std::size_t n) {
  const auto* b = static_cast<const unsigned char*>(data);
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t w = 0;
    std::memcpy(&w, b + i, 8);
    h = (h ^ w) * 0x100000001B3ULL;
    h ^= h >> 29;
  }
  for (; i < n; ++i) {
    h = (h ^ b[i]) * 0x100000001B3ULL;
  }
  return h;
}

// Three tasks: the lidar source and the INS at 100 Hz hand packets and poses over through
// the lock-free primitives to the mapper at 20 Hz, which ingests, scrolls and hashes the map.
struct Pipeline {
  const Recording& rec;
  SpscRing<Packet, 16> ring;
  LatestValue<Pose> pose;
  TerrainMap map{TerrainMapConfig{}};
  std::size_t next_packet = 0;
  std::size_t next_pose = 0;
  std::uint64_t hash = 0xCBF29CE484222325ULL;
  std::uint64_t dropped = 0;
  std::uint64_t last_points = 0;

  explicit Pipeline(const Recording& r) : rec(r) {}

  static void lidar(void* c, const JobContext&) noexcept {
    auto* p = static_cast<Pipeline*>(c);
    if (p->next_packet < p->rec.packets.size()) {
      p->dropped += p->ring.push(p->rec.packets[p->next_packet++]) ? 0U : 1U;
    }
  }
  static void ins(void* c, const JobContext&) noexcept {
    auto* p = static_cast<Pipeline*>(c);
    if (p->next_pose < p->rec.poses.size()) {
      p->pose.publish(p->rec.poses[p->next_pose++]);
    }
  }
  static void mapper(void* c, const JobContext& job) noexcept {
    auto* p = static_cast<Pipeline*>(c);
    const auto& latest = p->pose.latest();
    p->map.scroll_to(latest.value.x, latest.value.y, nullptr);
    Packet pk;
    p->last_points = 0;
    while (p->ring.pop(pk)) {
      p->map.ingest(pk.points, latest.value, Extrinsic{});
      p->last_points += kPacketPoints;
    }
    const auto cells = p->map.slots();
    p->hash = fnv1a(p->hash, cells.data(), cells.size_bytes());
    p->hash = fnv1a(p->hash, &job.release_ns, sizeof(job.release_ns));
  }
  // Modelled costs: the mapper's grows with the points it ingested.
  static TimeNs small_cost(void*, const JobContext&) noexcept { return 50 * kNsPerUs; }
  static TimeNs mapper_cost(void* c, const JobContext&) noexcept {
    const auto* p = static_cast<const Pipeline*>(c);
    return 2 * kNsPerMs + static_cast<TimeNs>(p->last_points) * 20 * kNsPerUs;
  }
};

struct RunResult {
  std::uint64_t map_hash = 0;
  std::uint64_t audit_hash = 0xCBF29CE484222325ULL;
  std::uint64_t mapper_jobs = 0;
};

RunResult run(const Recording& rec) {
  auto pipe = std::make_unique<Pipeline>(rec);
  TaskTable table;
  const TaskSpec lidar{.name = "lidar",
                       .period_ns = 10 * kNsPerMs,
                       .entry = &Pipeline::lidar,
                       .context = pipe.get(),
                       .cost = &Pipeline::small_cost};
  const TaskSpec ins{.name = "ins",
                     .period_ns = 10 * kNsPerMs,
                     .offset_ns = 5 * kNsPerMs,
                     .entry = &Pipeline::ins,
                     .context = pipe.get(),
                     .cost = &Pipeline::small_cost};
  const TaskSpec mapper{.name = "mapper",
                        .period_ns = 50 * kNsPerMs,
                        .budget_ns = 20 * kNsPerMs,
                        .entry = &Pipeline::mapper,
                        .context = pipe.get(),
                        .cost = &Pipeline::mapper_cost};
  REQUIRE(table.add(lidar) == SchedError::kOk);
  REQUIRE(table.add(ins) == SchedError::kOk);
  REQUIRE(table.add(mapper) == SchedError::kOk);
  REQUIRE(table.freeze() == SchedError::kOk);
  auto ex = std::make_unique<VirtualExecutive>(table);
  ex->run_until(3200 * kNsPerMs);
  RunResult r;
  r.map_hash = pipe->hash;
  for (std::size_t i = 0; i < table.size(); ++i) {
    auto c = std::make_unique<TaskAuditCounts>();
    ex->audit(i).snapshot(*c);
    r.audit_hash = fnv1a(r.audit_hash, c.get(), sizeof(TaskAuditCounts));
  }
  auto m = std::make_unique<TaskAuditCounts>();
  ex->audit(2).snapshot(*m);
  r.mapper_jobs = m->jobs;
  REQUIRE(pipe->dropped == 0);
  REQUIRE(pipe->map.totals().accepted > 0);
  return r;
}

}  // namespace

TEST_CASE("Replaying the same recording under the virtual clock is bit-identical",
          "[sched][determinism]") {
  const Recording rec = make_recording(0x1234'5678'9ABCULL);
  const RunResult a = run(rec);
  const RunResult b = run(rec);
  REQUIRE(a.mapper_jobs == 64);  // releases 0, 50, ... 3150 ms
  REQUIRE(a.map_hash == b.map_hash);
  REQUIRE(a.audit_hash == b.audit_hash);

  // The hash does see the data: one point moved by 1 cm gives a different map.
  Recording changed = rec;
  changed.packets[150].points[7].z += 0.01F;
  const RunResult c = run(changed);
  REQUIRE(c.map_hash != a.map_hash);
}
