#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>

#include "hal/ins/pose_history.hpp"
#include "test/support/alloc_counter.hpp"

namespace ins = terrastat::hal::ins;
using terrastat::kNsPerMs;
using terrastat::Pose;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Pose pose_at(terrastat::TimeNs t, double x, double yaw_deg, double roll_deg = 0.0) {
  Pose p;
  p.t_ns = t;
  p.x = x;
  p.y = -x;
  p.z = 0.5 * x;
  p.yaw = yaw_deg * kDeg;
  p.roll = roll_deg * kDeg;
  p.sigma = {0.1, 0.2, 0.3, 0.01, 0.02, 0.03};
  return p;
}

}  // namespace

TEST_CASE("pose history interpolates position linearly and attitude by slerp", "[ins]") {
  ins::PoseHistory h({.capacity = 8, .max_gap_ns = 100 * kNsPerMs});
  REQUIRE(h.push(pose_at(0, 0.0, 170.0, 0.0)) == ins::PushResult::kOk);
  Pose b = pose_at(50 * kNsPerMs, 1.0, -170.0, 20.0);
  b.sigma.yaw = 0.5;
  REQUIRE(h.push(b) == ins::PushResult::kOk);

  const auto q = h.at(10 * kNsPerMs);
  REQUIRE(q.ok());
  CHECK(q.pose.t_ns == 10 * kNsPerMs);
  CHECK(q.pose.x == Approx(0.2));
  CHECK(q.pose.y == Approx(-0.2));
  CHECK(q.pose.z == Approx(0.1));
  // Yaw crosses +-180 the short way: 170 -> 190 (= -170), a fifth of the way is 174.
  CHECK(q.pose.yaw == Approx(174.0 * kDeg).margin(1e-3));
  CHECK(q.pose.roll == Approx(4.0 * kDeg).margin(1e-3));
  CHECK(q.pose.sigma.yaw == 0.5);  // never more confident than either neighbour
  CHECK(q.pose.sigma.east == 0.1);

  const auto exact = h.at(50 * kNsPerMs);
  REQUIRE(exact.ok());
  CHECK(exact.pose.x == 1.0);
}

TEST_CASE("pose history: no pose outside the history or across a long gap", "[ins]") {
  ins::PoseHistory h({.capacity = 8, .max_gap_ns = 100 * kNsPerMs});
  CHECK(h.at(0).status == ins::LookupStatus::kEmpty);
  h.push(pose_at(1000 * kNsPerMs, 0, 0));
  h.push(pose_at(1050 * kNsPerMs, 1, 0));
  h.push(pose_at(1300 * kNsPerMs, 2, 0));  // 250 ms gap
  CHECK(h.at(999 * kNsPerMs).status == ins::LookupStatus::kBeforeHistory);
  CHECK(h.at(1301 * kNsPerMs).status == ins::LookupStatus::kAfterHistory);
  CHECK(h.at(1100 * kNsPerMs).status == ins::LookupStatus::kGap);
  CHECK(h.at(1025 * kNsPerMs).ok());
  CHECK(h.at(1300 * kNsPerMs).ok());
}

TEST_CASE("pose history rejects time going backwards and non-finite poses", "[ins]") {
  ins::PoseHistory h({.capacity = 4, .max_gap_ns = 100 * kNsPerMs});
  h.push(pose_at(100, 0, 0));
  CHECK(h.push(pose_at(100, 1, 0)) == ins::PushResult::kNotIncreasing);
  CHECK(h.push(pose_at(50, 1, 0)) == ins::PushResult::kNotIncreasing);
  Pose bad = pose_at(200, 1, 0);
  bad.sigma.pitch = std::numeric_limits<double>::quiet_NaN();
  CHECK(h.push(bad) == ins::PushResult::kInvalid);
  CHECK(h.size() == 1);
  CHECK(h.stats().rejected_not_increasing == 2);
  CHECK(h.stats().rejected_invalid == 1);
}

TEST_CASE("pose history ring keeps the newest samples and never allocates", "[ins]") {
  ins::PoseHistory h({.capacity = 16, .max_gap_ns = 100 * kNsPerMs});
  terrastat::test::AllocationScope scope;
  for (int i = 0; i < 100; ++i) {
    h.push(pose_at(terrastat::TimeNs{i} * 10 * kNsPerMs, i, 0));
  }
  double sum = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const auto q = h.at((840 + i % 150) * kNsPerMs);
    sum += q.ok() ? q.pose.x : 0.0;
  }
  CHECK(scope.count() == 0);
  CHECK(sum > 0.0);
  CHECK(h.size() == 16);
  CHECK(h.stats().overwritten == 84);
  CHECK(h.oldest().t_ns == 840 * kNsPerMs);
  CHECK(h.at(835 * kNsPerMs).status == ins::LookupStatus::kBeforeHistory);
  CHECK(h.at(905 * kNsPerMs).pose.x == Approx(90.5));
}
