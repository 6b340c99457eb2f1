#pragma once
// candump -L log lines, as can-utils writes them:
//   (1436509052.249713) vcan0 123#DEADBEEF          classic, 3 hex digits: 11-bit id
//   (1436509052.249713) vcan0 1ABCDEF0#00           8 hex digits: 29-bit id
//   (1436509052.249713) vcan0 123##5AABB            CAN FD: flags nibble (BRS 1, ESI 2, FDF 4),
//   data (1436509052.249713) vcan0 123#R                 remote request
// format_candump_line and parse_candump_line are pure; CandumpLogPort writes each line to a
// ByteSink (e.g. hal/storage's AtomicFileSink) in one call, no allocation; a failed write is
// os_error.
#include <cstddef>
#include <string_view>

#include "core/common/byte_io.hpp"
#include "hal/can/can_tx_port.hpp"

namespace terrastat::hal {

inline constexpr std::size_t kCandumpLineMax = 192;  // "(s.us) ifname id##f" + 128 hex + \n

// Writes the line with a trailing newline into out (at least kCandumpLineMax bytes);
// returns its length.
std::size_t format_candump_line(TimeNs realtime_ns, std::string_view ifname, const CanFrame& f,
                                char* out) noexcept;

struct CandumpRecord {
  TimeNs realtime_ns = 0;
  char ifname[16] = {};
  CanFrame frame;
};

// False for a line that is not a well-formed candump -L frame.
bool parse_candump_line(std::string_view line, CandumpRecord& out) noexcept;

class CandumpLogPort final : public CanTxPort {
 public:
  // sink: owned by the caller, outlives the port. Stamps start at begin_job's time and advance by
  // each frame's worst-case bus time at `rates` (nominal / data bit/s), as the bus would space
  // them; the log so shows the load the frames put on the bus.
  CandumpLogPort(ByteSink& sink, std::string_view ifname, std::uint32_t nominal_bps,
                 std::uint32_t data_bps) noexcept;
  void begin_job(TimeNs realtime_ns) noexcept override;
  CanIo send(const CanFrame& frame) noexcept override;
  [[nodiscard]] bool bus_off() const noexcept override { return false; }
  [[nodiscard]] std::size_t lines() const noexcept { return lines_; }
  [[nodiscard]] std::size_t failed_writes() const noexcept { return failed_writes_; }

 private:
  ByteSink& sink_;
  char ifname_[16] = {};
  std::uint32_t nominal_bps_;
  std::uint32_t data_bps_;
  TimeNs clock_ns_ = 0;
  std::size_t lines_ = 0;
  std::size_t failed_writes_ = 0;
};

}  // namespace terrastat::hal
