// The cost task's CAN publisher (firmware/can_publisher.hpp) on a recording port, read back
// through the vehicle controller's receiver library: the health it reports follows the
// protocol (docs/can-protocol.md, Status frame). A snapshot that stops being replaced goes
// out stale once older than stale_after_s on the cost job's clock; an operator inhibit
// sends the status frame alone, state inhibited, and the cells resume after the release;
// the clock's state reaches the status frame; no allocation per job.
#include <catch2/catch.hpp>

#include <memory>
#include <vector>

#include "core/cancost/rx/cost_receiver.hpp"
#include "firmware/can_publisher.hpp"
#include "test/support/alloc_counter.hpp"

namespace {

using namespace terrastat;  // NOLINT(google-build-using-namespace)
using cancost::OutputState;

// Frames into a fixed vector (reserved up front: the job must not allocate).
class RecordingPort final : public hal::CanTxPort {
 public:
  RecordingPort() { frames.reserve(100000); }
  void begin_job(TimeNs) noexcept override {}
  hal::CanIo send(const hal::CanFrame& f) noexcept override {
    if (frames.size() == frames.capacity()) {
      return hal::CanIo::no_buffer;
    }
    frames.push_back(f);
    return hal::CanIo::ok;
  }
  [[nodiscard]] bool bus_off() const noexcept override { return false; }
  std::vector<hal::CanFrame> frames;
};

struct Rig {
  cancost::CanOutputConfig cfg;
  RecordingPort port;
  firmware::CanCostPublisher pub;
  std::unique_ptr<pipeline::CostSnapshot> snap = std::make_unique<pipeline::CostSnapshot>();
  cancost::rx::CostReceiver rx;
  std::size_t fed = 0;
  std::uint32_t cells_seen = 0;

  Rig() {
    REQUIRE(pub.init(cfg, cfg.bit_rate, cfg.data_bit_rate, &port) == nullptr);
    rx.init({.base_id = cfg.base_id, .extended_ids = false, .fd = false, .max_age_ms = 600000});
    auto& s = *snap;
    s.nx = 150;
    s.ny = 150;
    s.origin_x = -75;
    s.origin_y = -75;
    s.resolution_m = 0.4F;
    for (std::size_t k = 0; k < std::size_t{150} * 150U; ++k) {
      s.p_obstacle[k] = static_cast<float>(k % 7) / 10.0F;  // 0 .. 0.6: all cost codes
    }
  }
  // One cost job at data time t_ms with the snapshot (republished when `fresh`).
  void job(std::int64_t t_ms, bool fresh, bool inhibit = false, bool synced = true,
           bool ins_bad = false) {
    if (fresh) {
      ++snap->sequence;
      snap->watermark_gps_ns = t_ms * kNsPerMs;
      snap->flags = pipeline::kSnapshotValid;
    }
    pub.set_conditions(synced, inhibit, t_ms * kNsPerMs, ins_bad);
    pub.job(snap.get(), 0, 0, t_ms * kNsPerMs);
    for (; fed < port.frames.size(); ++fed) {
      const hal::CanFrame& f = port.frames[fed];
      cells_seen += f.id == cfg.base_id + 2 ? 1U : 0U;
      (void)rx.on_frame(f.id, f.extended, f.fd, f.data.data(), f.len,
                        static_cast<std::uint32_t>(t_ms));
    }
  }
};

}  // namespace

TEST_CASE("CAN publisher: a snapshot not replaced ages into stale, never sent as fresh",
          "[firmware][can]") {
  Rig r;
  for (int c = 0; c < 5; ++c) {
    r.job(1000 + 100 * c, true);
  }
  CHECK(r.rx.status().state == OutputState::valid);
  CHECK(r.pub.output_valid());
  // The map stops publishing (a stuck task): the same snapshot at later job times. Up to
  // stale_after_s (0.5 s) old it is still valid; beyond, the status says stale.
  r.job(1000 + 100 * 4 + 500, false);
  CHECK(r.rx.status().state == OutputState::valid);
  r.job(1000 + 100 * 4 + 600, false);
  CHECK(r.rx.status().state == OutputState::stale);
  CHECK((r.rx.status().reasons & cancost::kReasonSnapshotStale) != 0);
  CHECK_FALSE(r.pub.output_valid());
  // Control: a fresh snapshot makes it valid again.
  r.job(2200, true);
  CHECK(r.rx.status().state == OutputState::valid);
}

TEST_CASE("CAN publisher: inhibit sends the status alone, cells resume after the release",
          "[firmware][can]") {
  Rig r;
  for (int c = 0; c < 12; ++c) {  // past the first full refresh
    r.job(1000 + 100 * c, true);
  }
  REQUIRE(r.rx.has_snapshot());
  const std::uint32_t cells_before = r.cells_seen;
  const std::uint32_t commits_before = r.rx.counters().snapshots_complete;
  for (int c = 12; c < 17; ++c) {
    r.job(1000 + 100 * c, true, /*inhibit=*/true);
    CHECK(r.rx.status().state == OutputState::inhibited);
    CHECK((r.rx.status().reasons & cancost::kReasonInhibit) != 0);
  }
  CHECK(r.cells_seen == cells_before);  // no cell frame while inhibited
  CHECK(r.rx.counters().snapshots_complete == commits_before);
  CHECK_FALSE(r.pub.output_valid());
  CHECK(r.pub.inhibited_jobs() == 5);
  r.job(2800, true);
  CHECK(r.rx.status().state == OutputState::valid);
  CHECK(r.rx.counters().snapshots_complete == commits_before + 1);
  CHECK(r.rx.counters().crc_mismatches == 0);  // the receiver's region is still the mirror
}

TEST_CASE("CAN publisher: an unsynchronised clock and an invalid map are invalid, not inhibited",
          "[firmware][can]") {
  Rig r;
  r.job(1000, true, false, /*synced=*/false);
  CHECK(r.rx.status().state == OutputState::invalid);
  CHECK((r.rx.status().reasons & cancost::kReasonTimeUnsynced) != 0);
  r.snap->flags = pipeline::kSnapshotNoPose;  // not valid
  ++r.snap->sequence;
  r.pub.set_conditions(true, false, 1100 * kNsPerMs);
  r.pub.job(r.snap.get(), 0, 0, 1100 * kNsPerMs);
  for (; r.fed < r.port.frames.size(); ++r.fed) {
    const auto& f = r.port.frames[r.fed];
    (void)r.rx.on_frame(f.id, f.extended, f.fd, f.data.data(), f.len, 1100);
  }
  CHECK(r.rx.status().state == OutputState::invalid);
  CHECK((r.rx.status().reasons & cancost::kReasonMapInvalid) != 0);
  CHECK((r.rx.status().reasons & cancost::kReasonInhibit) == 0);
  // Shutdown (invalidate) is inhibited.
  r.pub.invalidate();
  r.job(1200, true);
  CHECK(r.rx.status().state == OutputState::inhibited);
}

TEST_CASE("CAN publisher: a bad INS status is invalid with InsBad at once, valid after it",
          "[firmware][can]") {
  // Issue 12 fault 2: the INS reports a status outside the gate's good set. The poses stop,
  // but the snapshot still says fresh (its NoPose flag waits for pose_wait_s): the status
  // frame must say why from the first job, not go on as valid.
  Rig r;
  for (int c = 0; c < 3; ++c) {
    r.job(1000 + 100 * c, true);
  }
  REQUIRE(r.rx.status().state == OutputState::valid);
  r.job(1300, true, false, true, /*ins_bad=*/true);
  CHECK(r.rx.status().state == OutputState::invalid);
  CHECK((r.rx.status().reasons & cancost::kReasonInsBad) != 0);
  CHECK_FALSE(r.pub.output_valid());
  // Control: a good status again, the same snapshot stream: valid, no InsBad.
  r.job(1400, true);
  CHECK(r.rx.status().state == OutputState::valid);
  CHECK((r.rx.status().reasons & cancost::kReasonInsBad) == 0);
}

TEST_CASE("CAN publisher: no allocation per job", "[firmware][can]") {
  Rig r;
  r.job(1000, true);
  const auto before = test::allocation_count();
  for (int c = 1; c < 30; ++c) {
    r.job(1000 + 100 * c, c % 3 != 0, c % 7 == 0);
  }
  CHECK(test::allocation_count() == before);
}
