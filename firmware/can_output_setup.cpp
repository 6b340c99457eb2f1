#include "firmware/can_output_setup.hpp"

#include <cstdio>
#include <string>

namespace terrastat::firmware {
namespace {

// The CAN cost output live on SocketCAN: the socket, the transmitter on it, the device
// queue checked. False with rep.error set.
bool open_can_socket(const RunOptions& o, RunState& run, std::unique_ptr<CanCostPublisher>& can,
                     std::unique_ptr<CanSocketOutput>& sock, RunReport& rep) {
  sock = std::make_unique<CanSocketOutput>();
  config::CanOutputSection section = o.can_section;
  section.protocol = *o.can;
  if (!sock->open(section, &rep.error)) {
    return false;
  }
  can = std::make_unique<CanCostPublisher>();
  if (const char* why = can->init(*o.can, o.can->bit_rate, o.can->data_bit_rate, &sock->port())) {
    rep.error = std::string("CAN output: ") + why;
    return false;
  }
  std::string warning;
  if (!sock->check_queue(section, can->transmitter_state().frames_per_slice(), &rep.error,
                         &warning)) {
    return false;
  }
  if (!warning.empty()) {
    std::fprintf(stderr, "terrastatd: warning: %s\n", warning.c_str());
  }
  run.can = can.get();
  return true;
}

}  // namespace

bool open_can(const RunOptions& o, RunState& run, std::unique_ptr<CanCostPublisher>& can,
              std::unique_ptr<hal::AtomicFileSink>& log, std::unique_ptr<CanSocketOutput>& sock,
              RunReport& rep) {
  if (o.can && o.can_socket) {
    return open_can_socket(o, run, can, sock, rep);
  }
  if (!o.can || o.can_log_path.empty()) {
    return true;
  }
  can = std::make_unique<CanCostPublisher>();
  if (const char* why = can->init(*o.can, o.can->bit_rate, o.can->data_bit_rate)) {
    rep.error = std::string("CAN output: ") + why;
    return false;
  }
  log = std::make_unique<hal::AtomicFileSink>(o.can_log_path);
  if (!log->is_open()) {
    rep.error = "cannot create " + o.can_log_path + ": " + log->error();
    return false;
  }
  run.can = can.get();
  run.can_log = log.get();
  return true;
}

}  // namespace terrastat::firmware
