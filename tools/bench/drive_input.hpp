#pragma once
// bench_firmware's inputs: simulated drives written in the real wire formats (a Velodyne
// pcap through hal/velodyne's encoder, a NovAtel stream through hal/ins's), then read back
// into memory whole so that the offline loop times the pipeline and not the disk. Bench only
// (heap, files).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/time.hpp"
#include "tools/sim/wire_writer.hpp"

namespace terrastat::bench {

constexpr double kHdl64eMountM = 1.73;  // tools/sim's HDL-64E (KITTI-like mount)

struct Datagram {
  TimeNs capture_utc_ns;  // the pcap record's time (CLOCK_REALTIME of the capture)
  std::vector<std::uint8_t> bytes;
};
struct InsFrame {
  TimeNs t_gps_ns;
  std::vector<std::byte> bytes;  // one NovAtel frame, as framed
};
struct Input {
  std::vector<Datagram> lidar;
  std::vector<InsFrame> ins;
};

struct Paths {
  std::string pcap, ins;
};

// The drives: a VLP-16 one and an HDL-64E S3 dual-return one (echo_separation_m: a second
// echo only past an edge that far; 0: every farther echo), `seconds` long at 2 m/s.
sim::WireConfig vlp16_drive(double seconds);
sim::WireConfig hdl64e_drive(double seconds, double echo_separation_m);

// Writes a drive into p.pcap and p.ins. False on failure (said on stderr).
bool generate(const sim::WireConfig& w, const Paths& p);

// Reads p back; false (said) when it cannot or it holds no lidar or no INS data.
bool load_or_say(const Paths& p, Input& in);

// Seconds of lidar data in a drive: rates are per second of it (the INS runs half a second
// longer on each side). A span, so the UTC -> GPS offset cancels.
double lidar_seconds(const Input& in);

}  // namespace terrastat::bench
