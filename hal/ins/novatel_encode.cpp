#include "hal/ins/novatel_encode.hpp"

#include "core/common/crc.hpp"
#include "core/common/le_bytes.hpp"
#include "hal/ins/novatel_protocol.hpp"

namespace terrastat::hal::novatel {
namespace {

using Out = std::span<std::byte>;
using le::put_f32;
using le::put_f64;
using le::put_u16;
using le::put_u32;
using le::put_u8;

void put_long_header(Out s, const Header& h, MessageId id, std::size_t body) {
  put_u8(s, 0, kSync0);
  put_u8(s, 1, kSync1);
  put_u8(s, 2, kSyncLong);
  put_u8(s, 3, static_cast<std::uint8_t>(kLongHeaderBytes));
  put_u16(s, 4, static_cast<std::uint16_t>(id));
  put_u8(s, 6, 0);  // binary, original message
  put_u8(s, 7, h.port);
  put_u16(s, 8, static_cast<std::uint16_t>(body));
  put_u16(s, 10, h.sequence);
  put_u8(s, 12, 0);
  put_u8(s, 13, h.time_status);
  put_u16(s, 14, h.week);
  put_u32(s, 16, h.ms_of_week);
  put_u32(s, 20, h.receiver_status);
  put_u16(s, 24, 0);
  put_u16(s, 26, 0);
}

void put_short_header(Out s, const Header& h, MessageId id, std::size_t body) {
  put_u8(s, 0, kSync0);
  put_u8(s, 1, kSync1);
  put_u8(s, 2, kSyncShort);
  put_u8(s, 3, static_cast<std::uint8_t>(body));
  put_u16(s, 4, static_cast<std::uint16_t>(id));
  put_u16(s, 6, h.week);
  put_u32(s, 8, h.ms_of_week);
}

std::size_t seal(Out s, std::size_t covered) {
  put_u32(s, covered, crc32_novatel(s.first(covered)));
  return covered + kCrcBytes;
}

void put_pva_tail(Out b, const InsPva& p) {
  put_f64(b, 36, p.north_mps);
  put_f64(b, 44, p.east_mps);
  put_f64(b, 52, p.up_mps);
  put_f64(b, 60, p.roll_deg);
  put_f64(b, 68, p.pitch_deg);
  put_f64(b, 76, p.azimuth_deg);
}

}  // namespace

std::size_t encode_inspvax(const Header& header, const InsPva& pva, Out out) noexcept {
  if (out.size() < kInsPvaXFrameBytes) {
    return 0;
  }
  put_long_header(out, header, MessageId::kInsPvaX, kInsPvaXBody);
  const Out b = out.subspan(kLongHeaderBytes, kInsPvaXBody);
  put_u32(b, 0, pva.ins_status);
  put_u32(b, 4, pva.position_type);
  put_f64(b, 8, pva.latitude_deg);
  put_f64(b, 16, pva.longitude_deg);
  put_f64(b, 24, pva.height_m);
  put_f32(b, 32, pva.undulation_m);
  put_pva_tail(b, pva);
  for (std::size_t i = 0; i < pva.sigma.size(); ++i) {
    put_f32(b, 84 + 4 * i, pva.sigma[i]);
  }
  put_u32(b, 120, pva.extended_status);
  put_u16(b, 124, pva.time_since_update_s);
  return seal(out, kLongHeaderBytes + kInsPvaXBody);
}

std::size_t encode_insstdev(const Header& header, const InsStdev& stdev, Out out) noexcept {
  if (out.size() < kInsStdevFrameBytes) {
    return 0;
  }
  put_long_header(out, header, MessageId::kInsStdev, kInsStdevBody);
  const Out b = out.subspan(kLongHeaderBytes, kInsStdevBody);
  for (std::size_t i = 0; i < stdev.sigma.size(); ++i) {
    put_f32(b, 4 * i, stdev.sigma[i]);
  }
  put_u32(b, 36, stdev.extended_status);
  put_u16(b, 40, stdev.time_since_update_s);
  put_u16(b, 42, 0);
  put_u32(b, 44, 0);
  put_u32(b, 48, 0);
  return seal(out, kLongHeaderBytes + kInsStdevBody);
}

std::size_t encode_inspvas(const Header& header, const InsPva& pva, Out out) noexcept {
  if (out.size() < kInsPvaSFrameBytes) {
    return 0;
  }
  put_short_header(out, header, MessageId::kInsPvaS, kInsPvaBody);
  const Out b = out.subspan(kShortHeaderBytes, kInsPvaBody);
  put_u32(b, 0, pva.week);
  put_f64(b, 4, pva.seconds);
  put_f64(b, 12, pva.latitude_deg);
  put_f64(b, 20, pva.longitude_deg);
  put_f64(b, 28, pva.height_m);
  put_pva_tail(b, pva);
  put_u32(b, 84, pva.ins_status);
  return seal(out, kShortHeaderBytes + kInsPvaBody);
}

}  // namespace terrastat::hal::novatel
