#pragma once
// The CAN cost output opened at start-up (o.can set): to a candump log at o.can_log_path
// (hal::AtomicFileSink, committed at the end: nothing partial is left), or with
// o.can_socket live on SocketCAN (can_socket_output.hpp: the socket, the transmitter on
// it, the device queue checked; a short queue is a warning on stderr). Neither set: no CAN
// output, true.
//
// Start-up, main thread: allocates and opens. The caller owns the three objects (they must
// outlive the executive); the run gets plain pointers (RunState::can, RunState::can_log).
// False with rep.error set.
#include <memory>

#include "firmware/can_publisher.hpp"
#include "firmware/can_socket_output.hpp"
#include "firmware/daemon_run.hpp"
#include "firmware/run_state.hpp"
#include "hal/storage/atomic_file.hpp"

namespace terrastat::firmware {

bool open_can(const RunOptions& o, RunState& run, std::unique_ptr<CanCostPublisher>& can,
              std::unique_ptr<hal::AtomicFileSink>& log, std::unique_ptr<CanSocketOutput>& sock,
              RunReport& rep);

}  // namespace terrastat::firmware
