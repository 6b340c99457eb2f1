// libFuzzer target for the NovAtel framer, decoders and INS gate: arbitrary bytes in
// arbitrary chunk sizes must never crash, overrun, loop or let a non-finite pose into the
// history, and the framer's accounting must add up.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/ins/ins_ingest.hpp"
#include "hal/ins/novatel_decode.hpp"
#include "hal/ins/novatel_framer.hpp"

namespace {

namespace ins = terrastat::hal::ins;
namespace nv = terrastat::hal::novatel;

void require(bool ok) {
  if (!ok) {
    __builtin_trap();
  }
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
  static ins::PoseHistory history({.capacity = 64, .max_gap_ns = terrastat::kNsPerS});
  ins::InsGateConfig cfg;
  cfg.good_status_mask = 0xFFFFFFFFU;  // let every status through to reach the deeper checks
  ins::InsGate gate(cfg, history);
  nv::Framer framer;
  nv::Frame frame;
  nv::Message msg;
  std::size_t offered = 0;
  while (!rest.empty()) {
    const auto piece = rest.first(std::min(chunk, rest.size()));
    const std::size_t taken = framer.write(piece);
    offered += piece.size();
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
  require(s.bytes_in + s.bytes_dropped_full == offered);
  require(s.bytes_dropped_full == 0);  // we always drained before writing more
  require(framer.buffered() == 0);
  return 0;
}
