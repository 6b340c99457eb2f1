// libFuzzer target for the NovAtel framer, decoders and INS gate: arbitrary bytes in
// arbitrary chunk sizes must never crash, overrun, loop or let a non-finite pose into the
// history, and the framer's accounting must add up.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "hal/ins/ins_gate.hpp"
#include "hal/ins/novatel_decode.hpp"
#include "hal/ins/novatel_framer.hpp"
#include "hal/ins/novatel_protocol.hpp"

namespace {

namespace ins = terrastat::hal::ins;
namespace nv = terrastat::hal::novatel;

void require(bool ok) {
  if (!ok) {
    __builtin_trap();
  }
}

// The decoders behind the CRC, fed directly: random bytes almost never pass the CRC, so
// without this the field parsers would hardly be exercised.
void fuzz_decoders(std::span<const std::byte> in) {
  static constexpr std::uint16_t kIds[] = {42, 101, 264, 507, 508, 812, 1465, 2051, 2264, 7};
  nv::Message msg;
  nv::Frame f;
  f.format = nv::FrameFormat::kAsciiLong;
  f.text = std::string_view(reinterpret_cast<const char*>(in.data()), in.size());
  static_cast<void>(nv::decode(f, msg));
  f.format = nv::FrameFormat::kAsciiShort;
  static_cast<void>(nv::decode(f, msg));
  if (in.size() < 29) {
    return;
  }
  std::array<std::byte, nv::kLongHeaderBytes> header{};
  std::copy(in.begin(), in.begin() + nv::kLongHeaderBytes, header.begin());
  f = {};
  f.format = static_cast<std::uint8_t>(in[0]) % 2 == 0 ? nv::FrameFormat::kBinaryLong
                                                       : nv::FrameFormat::kBinaryShort;
  f.message_id = kIds[static_cast<std::uint8_t>(in[1]) % std::size(kIds)];
  f.header = header;
  f.body = in.subspan(nv::kLongHeaderBytes);
  static_cast<void>(nv::decode(f, msg));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) {
    return 0;
  }
  // The first byte picks the chunk size, so the fuzzer explores frame boundaries that fall
  // across reads.
  const std::size_t chunk = 1U + data[0] % 97U;
  std::span<const std::byte> rest(reinterpret_cast<const std::byte*>(data + 1), size - 1);
  fuzz_decoders(rest);
  static ins::PoseHistory history({.capacity = 64, .max_gap_ns = terrastat::kNsPerS});
  ins::InsGateConfig cfg;
  cfg.good_status_mask = 0xFFFFFFFFU;  // let every status through to reach the deeper checks
  ins::InsGate gate(cfg, history);
  nv::Framer framer;
  nv::Frame frame;
  nv::Message msg;
  std::size_t taken_total = 0;
  while (!rest.empty()) {
    const auto piece = rest.first(std::min(chunk, rest.size()));
    const std::size_t taken = framer.write(piece);
    taken_total += taken;
    rest = rest.subspan(taken);
    require(framer.buffered() <= nv::Framer::kCapacity);
    while (framer.next(frame)) {
      require(frame.bytes.size() >= 4 && frame.bytes.size() <= nv::Framer::kCapacity);
      if (nv::decode(frame, msg) == nv::DecodeResult::kOk &&
          gate.on_message(msg) == ins::GateResult::kAccepted) {
        require(ins::pose_is_finite(history.newest()));
      }
    }
  }
  framer.finish();
  const auto& s = framer.stats();
  require(s.bytes_in == taken_total);
  require(s.short_writes == 0);  // we always drained before writing more
  require(framer.buffered() == 0);
  return 0;
}
