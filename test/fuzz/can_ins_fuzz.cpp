// libFuzzer target for the INS-over-CAN codec: a stream of CAN frames (fast-packet
// reassembly of NovAtel INSPVACMP/INSPVASDCMP, NMEA 2000 attitude and position) built from
// the fuzzer's bytes. Every sample that comes out must be finite, and the assembler's
// counters must account for every frame offered.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>

#include "hal/ins/ins_can.hpp"
#include "test/fuzz/fuzz_support.hpp"

namespace {

namespace ins = terrastat::hal::ins;
using terrastat::fuzz::require;

// The PGNs the codec knows, so most frames reach a decoder instead of "ignored".
constexpr std::uint32_t kPgns[] = {130816, 130817, 127257, 129025, 129029, 126992};

// Frame record: [pgn index | flags][source][sequence/index byte][dlc][up to 8 bytes].
std::size_t next_frame(std::span<const std::uint8_t> in, terrastat::hal::CanFrame& f) {
  if (in.size() < 4) {
    return 0;
  }
  const std::uint8_t sel = in[0];
  terrastat::hal::n2k::J1939Id id;
  id.pgn = kPgns[(sel & 0x0FU) % std::size(kPgns)];
  id.source = in[1];
  f = {};
  f.extended = (sel & 0x80U) == 0;  // mostly 29-bit; some 11-bit to reach that check
  f.id = f.extended ? terrastat::hal::n2k::make_j1939_id(id) : (in[1] & 0x7FFU);
  f.len = static_cast<std::uint8_t>(std::min<std::size_t>(in[3] % 9U, in.size() - 3));
  f.data[0] = in[2];
  const std::size_t body = f.len > 0 ? f.len - 1U : 0U;
  std::copy_n(in.begin() + 4, std::min(body, in.size() - 4), f.data.begin() + 1);
  return 4 + std::min(body, in.size() - 4);
}

bool finite(const ins::InsSample& s) {
  return std::isfinite(s.latitude_deg) && std::isfinite(s.longitude_deg) &&
         std::isfinite(s.height_ellipsoid_m) && std::isfinite(s.roll_deg) &&
         std::isfinite(s.pitch_deg) && std::isfinite(s.azimuth_deg);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::span<const std::uint8_t> in(data, size);
  // The raw bytes straight into each payload decoder as well: the assembler rarely
  // completes a long message by chance.
  (void)ins::decode_inspvacmp(in);
  (void)ins::decode_inspvasdcmp(in);
  (void)ins::decode_127257(in);
  (void)ins::decode_129025(in);
  (void)ins::decode_129029(in);
  ins::InsCanDecoder dec;
  ins::InsSample sample;
  terrastat::hal::CanFrame frame;
  terrastat::TimeNs t = 0;
  std::uint64_t offered = 0;
  while (const std::size_t used = next_frame(in, frame)) {
    in = in.subspan(used);
    t += 10 * terrastat::kNsPerMs;
    ++offered;
    if (dec.push(frame, t, sample)) {
      require(finite(sample));
    }
  }
  require(dec.fast_packet_stats().frames <= offered);
  return 0;
}
