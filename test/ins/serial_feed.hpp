#pragma once
// Test helper: push a byte stream through a pty into a SerialPort and the NovAtel framer,
// the way the INS reader thread would, and tally the frames.
#include <span>

#include "hal/serial/serial_port.hpp"
#include "test/ins/census.hpp"
#include "test/ins/pty_pair.hpp"

namespace terrastat::test {

struct SerialFeedResult {
  Census census;
  hal::serial::SerialStats serial;
  bool all_delivered = false;
};

SerialFeedResult feed_through_pty(PtyPair& pty, hal::serial::SerialPort& port,
                                  std::span<const std::byte> stream);

}  // namespace terrastat::test
