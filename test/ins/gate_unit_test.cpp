// CRC-valid but wrong INS solutions never reach the pose history; each is counted.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "hal/ins/ins_gate.hpp"
#include "hal/ins/novatel_encode.hpp"
#include "test/ins/census.hpp"
#include "test/ins/sample_stream.hpp"
#include "test/support/alloc_counter.hpp"

namespace ins = terrastat::hal::ins;
namespace nv = terrastat::hal::novatel;
using terrastat::test::sample_header;
using terrastat::test::sample_pva;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Encodes, frames and decodes, so the gate sees exactly what a receiver would deliver.
ins::GateResult feed(ins::InsGate& gate, const nv::Header& h, const nv::InsPva& p) {
  std::array<std::byte, nv::kInsPvaXFrameBytes> buf{};
  const std::size_t n = nv::encode_inspvax(h, p, buf);
  ins::GateResult r = ins::GateResult::kIgnored;
  int frames = 0;
  terrastat::test::run_census(std::span(buf).first(n), [&](const nv::Message& m) {
    r = gate.on_message(m);
    ++frames;
  });
  REQUIRE(frames == 1);
  return r;
}

}  // namespace

TEST_CASE("gate converts an accepted INSPVAX into an ENU pose with SI sigmas", "[ins]") {
  ins::PoseHistory history({});
  ins::InsGate gate({}, history);
  REQUIRE(feed(gate, sample_header(0), sample_pva(0)) == ins::GateResult::kAccepted);
  REQUIRE(feed(gate, sample_header(20), sample_pva(20)) == ins::GateResult::kAccepted);
  const auto& first = history.oldest();
  CHECK(first.x == Approx(0.0).margin(1e-9));  // origin fixed at the first pose
  CHECK(first.t_ns == (2200LL * 604800 + 100) * terrastat::kNsPerS);
  const double deg = std::numbers::pi / 180.0;
  CHECK(first.yaw == Approx(45.0 * deg));
  CHECK(first.pitch == Approx(2.0 * deg));  // NovAtel -2 (nose down) is +2 here
  CHECK(first.roll == Approx(1.5 * deg));
  CHECK(first.sigma.north == Approx(0.02));
  CHECK(first.sigma.east == Approx(0.03));
  CHECK(first.sigma.yaw == Approx(0.08 * deg));
  // One second at 0.7071 m/s north and 0.7071 m/s east.
  const auto& last = history.newest();
  CHECK(last.x == Approx(0.7071).epsilon(0.001));
  CHECK(last.y == Approx(0.7071).epsilon(0.001));
  // The two samples are 1 s apart, longer than the default 200 ms gap limit.
  CHECK(history.at(first.t_ns + terrastat::kNsPerS / 2).status == ins::LookupStatus::kGap);
}

TEST_CASE("gate rejects NaN, absurd values, bad status and time going backwards", "[ins]") {
  ins::PoseHistory history({});
  ins::InsGate gate({}, history);
  REQUIRE(feed(gate, sample_header(10), sample_pva(10)) == ins::GateResult::kAccepted);

  auto with = [](auto mutate) {
    nv::InsPva p = sample_pva(11);
    mutate(p);
    return p;
  };
  const auto h = sample_header(11);
  CHECK(feed(gate, h, with([](nv::InsPva& p) { p.latitude_deg = kNaN; })) ==
        ins::GateResult::kNonFinite);
  CHECK(feed(gate, h, with([](nv::InsPva& p) { p.azimuth_deg = INFINITY; })) ==
        ins::GateResult::kNonFinite);
  CHECK(feed(gate, h, with([](nv::InsPva& p) { p.north_mps = 900.0; })) ==
        ins::GateResult::kOutOfRange);
  CHECK(feed(gate, h, with([](nv::InsPva& p) { p.latitude_deg = 123.0; })) ==
        ins::GateResult::kOutOfRange);
  CHECK(feed(gate, h, with([](nv::InsPva& p) { p.height_m = -6356715.0; })) ==
        ins::GateResult::kOutOfRange);
  CHECK(feed(gate, h, with([](nv::InsPva& p) { p.pitch_deg = 95.0; })) ==
        ins::GateResult::kOutOfRange);
  CHECK(feed(gate, h, with([](nv::InsPva& p) { p.sigma[8] = -1.0F; })) ==
        ins::GateResult::kOutOfRange);
  CHECK(feed(gate, h, with([](nv::InsPva& p) { p.sigma[0] = NAN; })) ==
        ins::GateResult::kOutOfRange);
  CHECK(feed(gate, h, with([](nv::InsPva& p) { p.ins_status = 6; })) == ins::GateResult::kStatus);
  CHECK(feed(gate, h, with([](nv::InsPva& p) { p.ins_status = 0xFFFFFFFFU; })) ==
        ins::GateResult::kStatus);
  CHECK(feed(gate, sample_header(10), sample_pva(10)) == ins::GateResult::kTimeBackwards);
  CHECK(feed(gate, sample_header(5), sample_pva(5)) == ins::GateResult::kTimeBackwards);

  CHECK(history.size() == 1);
  const auto& st = gate.stats();
  CHECK(st.accepted == 1);
  CHECK(st.rejected_non_finite == 2);
  CHECK(st.rejected_out_of_range == 6);
  CHECK(st.rejected_status == 2);
  CHECK(st.rejected_time_backwards == 2);
  CHECK(st.status_changes == 3);  // 3 -> 6 -> 0xFFFFFFFF -> 3; non-finite ones are not read
}

TEST_CASE("INSPVA(S) need a fresh INSSTDEV for their sigmas", "[ins]") {
  ins::PoseHistory history({});
  ins::InsGate gate({}, history);
  nv::Message m;
  nv::InsPva p = sample_pva(0);
  p.has_sigma = false;
  p.week = 2200;
  p.seconds = 100.0;
  p.undulation_m = 0.0F;
  m.body = p;
  CHECK(gate.on_message(m) == ins::GateResult::kNoSigma);

  nv::Message sd;
  sd.header = sample_header(0);
  nv::InsStdev stdev;
  stdev.sigma = {0.1F, 0.2F, 0.3F, 0.1F, 0.1F, 0.1F, 1.0F, 2.0F, 3.0F};
  sd.body = stdev;
  CHECK(gate.on_message(sd) == ins::GateResult::kStdevStored);
  p.seconds = 100.05;
  m.body = p;
  CHECK(gate.on_message(m) == ins::GateResult::kAccepted);
  CHECK(history.newest().sigma.pitch == Approx(2.0 * std::numbers::pi / 180.0));
  p.seconds = 104.0;  // INSSTDEV now 4 s old
  m.body = p;
  CHECK(gate.on_message(m) == ins::GateResult::kNoSigma);
  stdev.sigma[6] = NAN;
  sd.body = stdev;
  CHECK(gate.on_message(sd) == ins::GateResult::kStdevRejected);
  CHECK(gate.stats().rejected_no_sigma == 2);
}

TEST_CASE("gate path allocates nothing", "[ins]") {
  ins::PoseHistory history({});
  ins::InsGate gate({}, history);
  nv::Message m;
  m.header = sample_header(0);
  terrastat::test::AllocationScope scope;
  for (int i = 0; i < 500; ++i) {
    m.header = sample_header(i);
    m.body = sample_pva(i);
    std::get<nv::InsPva>(m.body).has_sigma = true;
    std::get<nv::InsPva>(m.body).week = 2200;
    std::get<nv::InsPva>(m.body).seconds = 100.0 + 0.05 * i;
    gate.on_message(m);
  }
  CHECK(scope.count() == 0);
  CHECK(gate.stats().accepted == 500);
}
