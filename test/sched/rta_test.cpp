#include <catch2/catch.hpp>

#include <array>
#include <cmath>

#include "sched/rta.hpp"

using namespace terrastat::sched;

namespace {

// Times in the textbooks are abstract units; 1 unit = 1 ns here, exact in integers.
RtaTask task(terrastat::TimeNs c, terrastat::TimeNs t, terrastat::TimeNs b = 0,
             terrastat::TimeNs j = 0) {
  return {t, t, c, b, j};
}

}  // namespace

TEST_CASE("Liu-Layland bound values", "[sched][rta]") {
  REQUIRE(liu_layland_bound(1) == Approx(1.0));
  REQUIRE(liu_layland_bound(2) == Approx(2.0 * (std::sqrt(2.0) - 1.0)));  // 0.8284
  REQUIRE(liu_layland_bound(3) == Approx(0.7798).epsilon(1e-4));
  REQUIRE(liu_layland_bound(1000) == Approx(std::log(2.0)).epsilon(1e-3));
}

// Burns & Wellings, "Real-Time Systems and Programming Languages", the three-task set
// used to show RTA succeeding where the utilisation test fails:
//   a: T=7 C=3, b: T=12 C=3, c: T=20 C=5, D=T, rate-monotonic order a, b, c.
//   U = 3/7 + 3/12 + 5/20 = 0.929 > 0.780 (Liu-Layland inconclusive).
//   R_a = 3.
//   R_b: w0 = 3+3 = 6; w1 = 3 + ceil(6/7)*3 = 6 -> R_b = 6.
//   R_c: w0 = 11; w1 = 5 + ceil(11/7)*3 + ceil(11/12)*3 = 14; w2 = 5 + 6 + 6 = 17;
//        w3 = 5 + ceil(17/7)*3 + ceil(17/12)*3 = 5 + 9 + 6 = 20; w4 = 5 + 9 + 6 = 20.
//   R_c = 20 <= 20: schedulable with zero slack.
TEST_CASE("RTA: Burns & Wellings three-task set", "[sched][rta]") {
  const std::array<RtaTask, 3> set{task(3, 7), task(3, 12), task(5, 20)};
  std::array<RtaResult, 3> r{};
  REQUIRE(utilisation(set) == Approx(3.0 / 7 + 0.25 + 0.25));
  REQUIRE(utilisation(set) > liu_layland_bound(3));
  REQUIRE(response_time_analysis(set, r));
  REQUIRE(r[0].response_ns == 3);
  REQUIRE(r[1].response_ns == 6);
  REQUIRE(r[2].response_ns == 20);
  REQUIRE(r[2].slack_ns == 0);
  REQUIRE(r[1].slack_ns == 6);
}

// Buttazzo, "Hard Real-Time Computing Systems": tau1 (C=1,T=4), tau2 (C=2,T=6),
// tau3 (C=3,T=10), D=T.
//   R1 = 1. R2: w0 = 3; w1 = 2 + ceil(3/4)*1 = 3 -> 3.
//   R3: w0 = 6; w1 = 3 + ceil(6/4) + ceil(6/6)*2 = 7; w2 = 3 + 2 + 4 = 9;
//       w3 = 3 + ceil(9/4) + ceil(9/6)*2 = 3 + 3 + 4 = 10; w4 = 3 + 3 + 4 = 10 -> 10.
TEST_CASE("RTA: Buttazzo three-task set", "[sched][rta]") {
  const std::array<RtaTask, 3> set{task(1, 4), task(2, 6), task(3, 10)};
  std::array<RtaResult, 3> r{};
  REQUIRE(response_time_analysis(set, r));
  REQUIRE(r[0].response_ns == 1);
  REQUIRE(r[1].response_ns == 3);
  REQUIRE(r[2].response_ns == 10);
}

// tau1 (C=2,T=5), tau2 (C=4,T=7): U = 0.971 <= 1 but not RM-schedulable.
//   R2: w0 = 4; w1 = 4 + ceil(4/5)*2 = 6; w2 = 4 + ceil(6/5)*2 = 8 > 7 -> miss.
TEST_CASE("RTA: a set under 100 % utilisation that misses", "[sched][rta]") {
  const std::array<RtaTask, 2> set{task(2, 5), task(4, 7)};
  std::array<RtaResult, 2> r{};
  REQUIRE(utilisation(set) < 1.0);
  REQUIRE_FALSE(response_time_analysis(set, r));
  REQUIRE(r[0].schedulable);
  REQUIRE_FALSE(r[1].schedulable);
  REQUIRE(r[1].response_ns == 8);
  REQUIRE(r[1].slack_ns == -1);
}

// Blocking: the Burns & Wellings set where a and b can each be blocked for 1 unit by a
// lower-priority critical section (c, the lowest, cannot be blocked).
//   R_a = 3 + 1 = 4.
//   R_b: w0 = 3+1 = 4; w1 = 4 + ceil(4/7)*3 = 7; w2 = 4 + ceil(7/7)*3 = 7 -> 7.
//   R_c unchanged = 20.
TEST_CASE("RTA: blocking terms", "[sched][rta]") {
  const std::array<RtaTask, 3> set{task(3, 7, 1), task(3, 12, 1), task(5, 20)};
  std::array<RtaResult, 3> r{};
  REQUIRE(response_time_analysis(set, r));
  REQUIRE(r[0].response_ns == 4);
  REQUIRE(r[1].response_ns == 7);
  REQUIRE(r[2].response_ns == 20);
}

// Release jitter (Audsley/Tindell form): hp (C=2,T=10,J=3), lp (C=7,T=20).
//   R_hp = 2 + 3 = 5.
//   lp without jitter: w0 = 7; w1 = 7 + ceil(7/10)*2 = 9; w2 = 9 -> 9.
//   lp with hp's jitter: w1 = 7 + ceil((7+3)/10)*2 = 9; w2 = 7 + ceil(12/10)*2 = 11;
//   w3 = 7 + ceil(14/10)*2 = 11 -> 11.
TEST_CASE("RTA: release jitter of higher-priority tasks", "[sched][rta]") {
  std::array<RtaResult, 2> r{};
  const std::array<RtaTask, 2> no_jitter{task(2, 10), task(7, 20)};
  REQUIRE(response_time_analysis(no_jitter, r));
  REQUIRE(r[1].response_ns == 9);
  const std::array<RtaTask, 2> jitter{task(2, 10, 0, 3), task(7, 20)};
  REQUIRE(response_time_analysis(jitter, r));
  REQUIRE(r[0].response_ns == 5);
  REQUIRE(r[1].response_ns == 11);
}

TEST_CASE("RTA: a task set over 100 % stops and says no", "[sched][rta]") {
  const std::array<RtaTask, 2> set{task(6, 10), task(6, 10)};
  std::array<RtaResult, 2> r{};
  REQUIRE_FALSE(response_time_analysis(set, r));
  REQUIRE(r[0].schedulable);
  REQUIRE_FALSE(r[1].schedulable);
  REQUIRE(r[1].iterations < 100);
  const std::array<RtaTask, 1> broken{RtaTask{0, 10, 1, 0, 0}};
  REQUIRE_FALSE(response_time_analysis(broken, r));
}
