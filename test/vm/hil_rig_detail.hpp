#pragma once
// What the HIL rig's own files share (hil_rig.cpp, hil_feeders.cpp, hil_platform.cpp); not
// for the scenarios, which use hil_rig.hpp.
#include "core/common/time.hpp"
#include "hal/replay/replay_feed.hpp"

namespace terrastat::test::hil::detail {

// The drive select_drive() chose, its pcap and INS stream loaded once (a failed load fails
// the test).
const hal::replay::ReplayFeed& selected_feed();
// clock_nanosleep to `t` on CLOCK_MONOTONIC (absolute).
void sleep_until_mono(TimeNs t);

}  // namespace terrastat::test::hil::detail
