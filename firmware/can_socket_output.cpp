#include "firmware/can_socket_output.hpp"

#include <array>

#include "hal/can/cost_transmitter.hpp"

namespace terrastat::firmware {

bool CanSocketOutput::open(const config::CanOutputSection& section, std::string* error) {
  const cancost::CanOutputConfig& c = section.protocol;
  // Our identifiers span base+0..base+11 (classic +0..+3, FD +8..+11): one rule of 16
  // identifiers around the base keeps another node's traffic out of this socket's queue.
  const std::uint32_t id_mask = c.extended_ids ? 0x1FFFFFF0U : 0x7F0U;
  const std::array<hal::CanFilterRule, 1> own{
      {{.id = c.base_id & id_mask, .mask = id_mask, .extended = c.extended_ids}}};
  hal::CanSocketOptions opt;
  opt.fd = c.fd;
  opt.error_frames = true;
  opt.filters = own;
  const hal::CanOpenStatus st = socket_.open(section.interface.c_str(), opt);
  if (st != hal::CanOpenStatus::ok) {
    *error =
        "can_output.interface '" + section.interface + "': " + hal::to_string(st) +
        (st == hal::CanOpenStatus::fd_not_supported ? " (can_output.fd = true needs MTU 72)" : "");
    return false;
  }
  interface_ = section.interface;
  return true;
}

bool CanSocketOutput::check_queue(const config::CanOutputSection& section,
                                  unsigned frames_per_slice, std::string* error,
                                  std::string* warning) const {
  const int q = hal::interface_txqueuelen(section.interface.c_str());
  if (q < 0) {
    *warning = "cannot read the device queue of " + section.interface +
               " (/sys/class/net/IF/tx_queue_len): not checked";
    return true;
  }
  if (q == 0 || static_cast<unsigned>(q) >= frames_per_slice || !section.check_txqueuelen) {
    if (q > 0 && static_cast<unsigned>(q) < frames_per_slice) {
      *warning = section.interface + " txqueuelen " + std::to_string(q) + " < " +
                 std::to_string(frames_per_slice) + " frames per slice: ENOBUFS will pace cycles";
    }
    return true;
  }
  *error = section.interface + " txqueuelen " + std::to_string(q) + " holds fewer than the " +
           std::to_string(frames_per_slice) + " frames one slice queues: ip link set " +
           section.interface + " txqueuelen " + std::to_string(section.protocol.txqueuelen) +
           " (or can_output.check_txqueuelen = false)";
  return false;
}

}  // namespace terrastat::firmware
