#include "tools/bench/drive_input.hpp"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <span>

#include "hal/ins/novatel_decode.hpp"
#include "hal/ins/novatel_framer.hpp"
#include "hal/ins/time_base.hpp"
#include "hal/velodyne/pcap_reader.hpp"
#include "tools/sim/scene.hpp"

namespace terrastat::bench {
namespace {

bool load(const std::string& pcap, const std::string& ins_path, Input& in) {
  hal::velodyne::PcapReader r;
  std::string err;
  if (!r.open(pcap, &err)) {
    std::fprintf(stderr, "bench_firmware: %s\n", err.c_str());
    return false;
  }
  hal::velodyne::UdpDatagram d;
  while (r.next(d)) {
    in.lidar.push_back({d.capture_time_ns, {d.payload.begin(), d.payload.end()}});
  }
  std::ifstream f(ins_path, std::ios::binary);
  std::vector<char> raw((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  hal::novatel::Framer framer;
  std::span<const std::byte> rest(reinterpret_cast<const std::byte*>(raw.data()), raw.size());
  hal::novatel::Frame fr;
  hal::novatel::Message m;
  while (!rest.empty()) {
    const std::size_t n = framer.write(rest);
    rest = rest.subspan(n);
    while (framer.next(fr)) {
      if (hal::novatel::decode(fr, m) == hal::novatel::DecodeResult::kOk) {
        if (const auto t = hal::ins::gps_time_from_ms(m.header.week, m.header.ms_of_week)) {
          in.ins.push_back({*t, {fr.bytes.begin(), fr.bytes.end()}});
        }
      }
    }
    if (n == 0) {
      break;
    }
  }
  return !in.lidar.empty() && !in.ins.empty();
}

}  // namespace

bool generate(const sim::WireConfig& w, const Paths& p) {
  const auto r = sim::write_wire_drive(sim::Scene::demo(), w, p.pcap, p.ins);
  if (!r.error.empty()) {
    std::fprintf(stderr, "bench_firmware: %s\n", r.error.c_str());
    return false;
  }
  return true;
}

sim::WireConfig vlp16_drive(double seconds) {
  sim::WireConfig w;
  w.drive.length_m = 2.0 * seconds;  // at the drive's 2 m/s
  return w;
}

sim::WireConfig hdl64e_drive(double seconds, double echo_separation_m) {
  sim::WireConfig w;
  w.drive.length_m = 2.0 * seconds;  // at the drive's 2 m/s
  w.drive.lidar_height_m = kHdl64eMountM;
  w.lidar_model = hal::velodyne::Model::kHdl64e;
  w.lidar_return = hal::velodyne::ReturnMode::kDual;
  w.echo_separation_m = echo_separation_m;
  return w;
}

bool load_or_say(const Paths& p, Input& in) {
  if (!load(p.pcap, p.ins, in)) {
    std::fprintf(stderr, "bench_firmware: cannot read the generated input %s\n", p.pcap.c_str());
    return false;
  }
  return true;
}

double lidar_seconds(const Input& in) {
  return static_cast<double>(in.lidar.back().capture_utc_ns - in.lidar.front().capture_utc_ns) *
         1e-9;
}

}  // namespace terrastat::bench
