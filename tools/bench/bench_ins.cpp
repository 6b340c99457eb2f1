// bench_ins: NovAtel framing + CRC + decode throughput (target >= 200 MB/s on one core, far
// above any serial link: 921600 baud is 0.09 MB/s) and pose-history lookup cost.
//
// Times are thread CPU time, so a loaded machine does not understate the per-core figure.
// Beside each throughput, its ratio to a floor measured in the same process (issue 15): a
// memory pass over the same stream, read in the same 4 KiB chunks and copied to a buffer
// (what a serial read into the framer's buffer costs at least).
//
// usage: bench_ins [FILE]   (default: ../shared/data/novatel/propak6-ins-ppp_stream.bin when
//                            present, else a synthetic INSPVAX stream)
#include <time.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "hal/ins/ins_gate.hpp"
#include "hal/ins/novatel_decode.hpp"
#include "hal/ins/novatel_encode.hpp"
#include "hal/ins/novatel_framer.hpp"
#include "tools/bench/floors.hpp"

namespace {

namespace ins = terrastat::hal::ins;
namespace nv = terrastat::hal::novatel;

// CPU time of this thread: the machine may be shared, and the target is per core.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

std::vector<std::byte> load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> c((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> out(c.size());
  std::transform(c.begin(), c.end(), out.begin(), [](char x) { return static_cast<std::byte>(x); });
  return out;
}

std::vector<std::byte> synthetic(int n) {
  std::vector<std::byte> out;
  std::array<std::byte, nv::kInsPvaXFrameBytes> buf{};
  for (int i = 0; i < n; ++i) {
    nv::Header h;
    h.week = 2200;
    h.ms_of_week = 1000U + 50U * static_cast<unsigned>(i);
    nv::InsPva p;
    p.ins_status = 3;
    p.latitude_deg = 45.0 + 1e-7 * i;
    p.longitude_deg = 7.0;
    p.sigma.fill(0.05F);
    const auto len = nv::encode_inspvax(h, p, buf);
    out.insert(out.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(len));
  }
  return out;
}

// Frames (and optionally decodes) the stream `reps` times in 4 KiB chunks, as serial reads
// would deliver it; returns MB/s and the message count as a check value.
double throughput(const std::vector<std::byte>& s, int reps, bool decode, std::uint64_t& msgs) {
  nv::Framer framer;
  nv::Frame frame;
  nv::Message msg;
  msgs = 0;
  const double t0 = cpu_seconds();
  for (int r = 0; r < reps; ++r) {
    std::span<const std::byte> rest(s);
    while (!rest.empty()) {
      rest = rest.subspan(framer.write(rest.first(std::min<std::size_t>(rest.size(), 4096))));
      while (framer.next(frame)) {
        msgs += decode ? (nv::decode(frame, msg) == nv::DecodeResult::kOk ? 1U : 0U) : 1U;
      }
    }
  }
  const double sec = cpu_seconds() - t0;
  return static_cast<double>(s.size()) * reps / sec / 1e6;
}

// The floor: the stream read in 4 KiB chunks and copied into a buffer, MB/s.
double memory_pass_mbs(const std::vector<std::byte>& s, int reps) {
  std::vector<std::byte> buf(4096);
  const double t0 = cpu_seconds();
  for (int r = 0; r < reps; ++r) {
    for (std::size_t off = 0; off < s.size(); off += 4096) {
      const std::size_t n = std::min<std::size_t>(4096, s.size() - off);
      std::memcpy(buf.data(), s.data() + off, n);
      terrastat::bench::keep(buf);
    }
  }
  const double sec = cpu_seconds() - t0;
  return static_cast<double>(s.size()) * reps / sec / 1e6;
}

double lookup_ns(std::uint64_t& hits) {
  ins::PoseHistory h({.capacity = 4096, .max_gap_ns = 100 * terrastat::kNsPerMs});
  for (int i = 0; i < 4096; ++i) {
    terrastat::Pose p;
    p.t_ns = static_cast<terrastat::TimeNs>(i) * 50 * terrastat::kNsPerMs;
    p.x = i;
    p.yaw = 0.001 * i;
    p.roll = 0.01;
    h.push(p);
  }
  constexpr int kCalls = 2'000'000;
  const terrastat::TimeNs span = terrastat::TimeNs{4095} * 50 * terrastat::kNsPerMs;
  terrastat::TimeNs t = 0;
  double sink = 0.0;
  hits = 0;
  const double t0 = cpu_seconds();
  for (int i = 0; i < kCalls; ++i) {
    t = (t + 7'919'113) % span;  // scattered times, like returns from different scans
    const auto q = h.at(t);
    hits += q.ok() ? 1U : 0U;
    sink += q.pose.x;
  }
  const double ns = (cpu_seconds() - t0) * 1e9 / kCalls;
  return sink > -1.0 ? ns : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  const char* env = std::getenv("TERRASTAT_SHARED_DATA");
  std::string path = argc > 1 ? argv[1]
                              : std::string(env != nullptr ? env : "../shared/data") +
                                    "/novatel/propak6-ins-ppp_stream.bin";
  std::vector<std::byte> stream = load(path);
  if (stream.empty()) {
    path = "synthetic INSPVAX";
    stream = synthetic(20000);
  }
  std::printf("input: %s (%zu bytes)\n", path.c_str(), stream.size());
  const int reps = std::max(1, static_cast<int>(400'000'000 / stream.size()));
  std::uint64_t frames = 0;
  std::uint64_t decoded = 0;
  throughput(stream, 1, true, decoded);  // warm-up
  const double frame_mbs = throughput(stream, reps, false, frames);
  const double memory_mbs = memory_pass_mbs(stream, reps);
  const double decode_mbs = throughput(stream, reps, true, decoded);
  std::printf("frames per pass: %llu\n",
              static_cast<unsigned long long>(frames / static_cast<std::uint64_t>(reps)));
  std::printf("ins_framing_crc: %.1f MB/s\n", frame_mbs);
  std::printf("ins_framing_crc_decode: %.1f MB/s\n", decode_mbs);
  std::printf("ins_memory_pass: %.1f MB/s\n", memory_mbs);
  // Time per byte against the floor's (throughputs inverted).
  terrastat::bench::print_ratio("ins_framing_crc_vs_memory_pass", memory_mbs / frame_mbs);
  terrastat::bench::print_ratio("ins_framing_crc_decode_vs_memory_pass", memory_mbs / decode_mbs);
  std::uint64_t hits = 0;
  const double ns = lookup_ns(hits);
  std::printf("pose_lookup: %.1f ns/call\n", ns);
  std::printf("pose_lookup_hits: %llu\n", static_cast<unsigned long long>(hits));
  return decode_mbs >= 200.0 ? 0 : 1;
}
