#include "test/ins/serial_feed.hpp"

#include <array>
#include <vector>

namespace terrastat::test {

SerialFeedResult feed_through_pty(PtyPair& pty, hal::serial::SerialPort& port,
                                  std::span<const std::byte> stream) {
  std::vector<std::byte> received;
  received.reserve(stream.size());
  std::array<std::byte, 4096> buf{};
  std::span<const std::byte> rest = stream;
  // One thread, alternating: the pty buffer is small, so write what it takes, then drain.
  for (int idle = 0; idle < 200 && received.size() < stream.size();) {
    rest = rest.subspan(pty.write_master(rest.first(std::min<std::size_t>(rest.size(), 1500))));
    const auto w = port.wait_readable(10);
    if (!w.ok()) {
      break;
    }
    const auto r = port.read(buf);
    if (!r.ok()) {
      break;
    }
    idle = r.bytes == 0 ? idle + 1 : 0;
    received.insert(received.end(), buf.begin(),
                    buf.begin() + static_cast<std::ptrdiff_t>(r.bytes));
  }
  SerialFeedResult out;
  out.all_delivered = received.size() == stream.size() &&
                      std::equal(received.begin(), received.end(), stream.begin());
  out.census = run_census(received);
  out.serial = port.stats();
  return out;
}

}  // namespace terrastat::test
