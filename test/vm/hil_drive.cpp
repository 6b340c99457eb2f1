// Host side of the HIL test (docs/hil.md): writes the simulated drive that the bench VM's
// vm_hil_tests replays, in the sensors' wire formats (a VLP-16 pcap through the HAL
// encoder, a NovAtel INSPVAX stream), starting at the host's present GPS time: the lidar's
// top-of-hour stamps resolve only within 30 minutes of the receive stamp, so a fixed date
// would not map. Generated on the host because the ray casting runs about twenty times
// slower under the VM's emulation.
//   hil_drive OUTDIR LENGTH_M INS_RATE_HZ
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "pipeline/clock_domains.hpp"
#include "tools/sim/wire_writer.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: hil_drive OUTDIR LENGTH_M INS_RATE_HZ\n");
    return 2;
  }
  const std::string dir = argv[1];
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    std::fprintf(stderr, "hil_drive: cannot create %s: %s\n", dir.c_str(), ec.message().c_str());
    return 1;
  }
  timespec rt{};
  clock_gettime(CLOCK_REALTIME, &rt);
  terrastat::sim::WireConfig c;
  c.drive.length_m = std::atof(argv[2]);
  c.ins_rate_hz = std::atof(argv[3]);
  c.start_gps_ns = terrastat::pipeline::gps_from_realtime(
                       terrastat::pipeline::RealtimeNs{rt.tv_sec * terrastat::kNsPerS},
                       terrastat::pipeline::kDefaultLeapSeconds)
                       .ns;
  const auto r = terrastat::sim::write_wire_drive(terrastat::sim::Scene::demo(), c,
                                                  dir + "/drive.pcap", dir + "/drive-ins.bin");
  if (!r.error.empty()) {
    std::fprintf(stderr, "hil_drive: %s\n", r.error.c_str());
    return 1;
  }
  std::printf("hil_drive: %.2f s, %llu data packets, %llu INS logs in %s\n", r.duration_s,
              static_cast<unsigned long long>(r.data_packets),
              static_cast<unsigned long long>(r.ins_logs), dir.c_str());
  return 0;
}
