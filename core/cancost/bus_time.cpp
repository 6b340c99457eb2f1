#include "core/cancost/bus_time.hpp"

#include <array>

namespace terrastat::cancost {

std::uint32_t classic_worst_bits(std::uint8_t len, bool extended) noexcept {
  const std::uint32_t g = extended ? 54U : 34U;
  const std::uint32_t payload = 8U * len;
  return payload + g + 13U + (g + payload - 1U) / 4U;
}

WireBits fd_worst_bits(std::uint8_t len, bool extended) noexcept {
  const std::uint32_t arbitration = extended ? 36U : 17U;  // SOF .. BRS
  const std::uint32_t dynamic = 5U + 8U * len;             // ESI, DLC, data
  const std::uint32_t crc = len <= 16 ? 17U : 21U;
  const std::uint32_t fixed_stuff = len <= 16 ? 6U : 7U;
  WireBits b;
  b.nominal = arbitration + (arbitration - 1U) / 4U + 13U;
  b.data = dynamic + (dynamic + 3U) / 4U + 4U + crc + fixed_stuff;
  return b;
}

WireBits worst_bits(const WireFrame& f) noexcept {
  if (f.fd) {
    return fd_worst_bits(f.len, f.extended);
  }
  return WireBits{classic_worst_bits(f.len, f.extended), 0};
}

namespace {

// The unstuffed bit sequence SOF .. data of a classic data frame, MSB first per field.
class BitStream {
 public:
  void push(std::uint32_t value, unsigned bits) noexcept {
    for (unsigned i = bits; i-- > 0;) {
      bits_[n_++] = static_cast<std::uint8_t>((value >> i) & 1U);
    }
  }
  [[nodiscard]] unsigned size() const noexcept { return n_; }
  [[nodiscard]] std::uint8_t at(unsigned i) const noexcept { return bits_[i]; }

 private:
  std::array<std::uint8_t, 160> bits_{};
  unsigned n_ = 0;
};

std::uint32_t can_crc15(const BitStream& s) noexcept {
  std::uint32_t reg = 0;
  for (unsigned i = 0; i < s.size(); ++i) {
    const std::uint32_t next = s.at(i) ^ ((reg >> 14U) & 1U);
    reg = (reg << 1U) & 0x7FFFU;
    if (next != 0) {
      reg ^= 0x4599U;
    }
  }
  return reg;
}

}  // namespace

std::uint32_t classic_exact_bits(const WireFrame& f) noexcept {
  BitStream s;
  s.push(0, 1);  // SOF (dominant)
  if (f.extended) {
    s.push(f.id >> 18U, 11);
    s.push(1, 1);  // SRR (recessive)
    s.push(1, 1);  // IDE
    s.push(f.id & 0x3FFFFU, 18);
    s.push(0, 1);  // RTR
    s.push(0, 2);  // r1, r0
  } else {
    s.push(f.id, 11);
    s.push(0, 1);  // RTR
    s.push(0, 1);  // IDE
    s.push(0, 1);  // r0
  }
  s.push(f.len, 4);
  for (unsigned i = 0; i < f.len && i < 8; ++i) {
    s.push(f.data[i], 8);
  }
  s.push(can_crc15(s), 15);
  // Stuffing: after five equal bits the transmitter inserts one of the other value, which
  // itself starts the next run.
  std::uint32_t stuffed = 0;
  unsigned run = 1;
  std::uint8_t last = s.at(0);
  for (unsigned i = 1; i < s.size(); ++i) {
    if (s.at(i) == last) {
      ++run;
    } else {
      run = 1;
      last = s.at(i);
    }
    if (run == 5) {
      ++stuffed;
      last = static_cast<std::uint8_t>(last ^ 1U);
      run = 1;
    }
  }
  return s.size() + stuffed + 13U;
}

std::int64_t bus_time_ns(WireBits bits, const BusRates& rates) noexcept {
  const auto ceil_div = [](std::int64_t a, std::int64_t b) { return (a + b - 1) / b; };
  std::int64_t t = ceil_div(std::int64_t{bits.nominal} * 1'000'000'000, rates.nominal_bps);
  if (bits.data != 0) {
    t += ceil_div(std::int64_t{bits.data} * 1'000'000'000, rates.data_bps);
  }
  return t;
}

}  // namespace terrastat::cancost
