#include "test/ins/sample_stream.hpp"

#include <array>

#include "hal/ins/novatel_encode.hpp"

namespace terrastat::test {

namespace nv = hal::novatel;

nv::InsPva sample_pva(int i) {
  nv::InsPva p;
  const double t = 0.05 * i;
  p.ins_status = 3;
  p.position_type = 56;
  p.latitude_deg = 45.0 + t * 0.7071 / 111'132.0;
  p.longitude_deg = 7.0 + t * 0.7071 / 78'847.0;
  p.height_m = 250.0 + 0.01 * t;
  p.undulation_m = 47.5F;
  p.north_mps = 0.7071;
  p.east_mps = 0.7071;
  p.up_mps = 0.0;
  p.roll_deg = 1.5;
  p.pitch_deg = -2.0;
  p.azimuth_deg = 45.0 + 0.1 * t;
  p.sigma = {0.02F, 0.03F, 0.05F, 0.01F, 0.01F, 0.02F, 0.015F, 0.016F, 0.08F};
  p.extended_status = 0x1234U;
  p.time_since_update_s = 1;
  return p;
}

nv::Header sample_header(int i) {
  nv::Header h;
  h.week = 2200;
  h.ms_of_week = 100'000U + 50U * static_cast<std::uint32_t>(i);
  h.time_status = 180;
  h.port = 0x20;
  h.sequence = static_cast<std::uint16_t>(i);
  return h;
}

std::vector<std::byte> inspvax_stream(int n, std::vector<std::size_t>* offsets) {
  std::vector<std::byte> out;
  std::array<std::byte, nv::kInsPvaXFrameBytes> buf{};
  for (int i = 0; i < n; ++i) {
    const std::size_t len = nv::encode_inspvax(sample_header(i), sample_pva(i), buf);
    if (offsets != nullptr) {
      offsets->push_back(out.size());
    }
    out.insert(out.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(len));
  }
  return out;
}

}  // namespace terrastat::test
