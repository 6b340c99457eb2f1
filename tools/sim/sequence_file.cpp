#include "tools/sim/sequence_file.hpp"

#include <array>
#include <cstring>
#include <fstream>

#include "core/common/crc.hpp"
#include "core/common/le_bytes.hpp"

namespace terrastat::sim {
namespace {

constexpr char kMagic[8] = {'T', 'S', 'T', 'A', 'T', 'S', 'E', 'Q'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kPoseBytes = 8 + 12 * 8;
constexpr std::size_t kMaxPointsPerBatch = 1U << 22;

void put_pose(std::vector<std::byte>& b, const Pose& p) {
  const std::size_t at = b.size();
  b.resize(at + kPoseBytes);
  const std::span<std::byte> s(b);
  le::put<std::int64_t>(s, at, p.t_ns);
  const double v[] = {p.x,        p.y,          p.z,           p.roll,
                      p.pitch,    p.yaw,        p.sigma.east,  p.sigma.north,
                      p.sigma.up, p.sigma.roll, p.sigma.pitch, p.sigma.yaw};
  for (std::size_t i = 0; i < 12; ++i) {
    le::put<double>(s, at + 8 + 8 * i, v[i]);
  }
}

Pose get_pose(std::span<const std::byte> s, std::size_t at) {
  Pose p;
  p.t_ns = le::get<std::int64_t>(s, at);
  double* v[] = {&p.x,        &p.y,          &p.z,           &p.roll,
                 &p.pitch,    &p.yaw,        &p.sigma.east,  &p.sigma.north,
                 &p.sigma.up, &p.sigma.roll, &p.sigma.pitch, &p.sigma.yaw};
  for (std::size_t i = 0; i < 12; ++i) {
    *v[i] = le::get<double>(s, at + 8 + 8 * i);
  }
  return p;
}

std::vector<std::byte> encode_batch(const Batch& b) {
  std::vector<std::byte> out(8);
  le::put<std::uint32_t>(out, 0, 0x48435442U);  // "BTCH"
  le::put<std::uint32_t>(out, 4, static_cast<std::uint32_t>(b.points.size()));
  put_pose(out, b.reported);
  put_pose(out, b.truth);
  const std::size_t at = out.size();
  out.resize(at + b.points.size() * sizeof(LidarPoint));
  std::memcpy(out.data() + at, b.points.data(), b.points.size() * sizeof(LidarPoint));
  const std::uint32_t crc = crc32_iso(out);
  out.resize(out.size() + 4);
  le::put<std::uint32_t>(out, out.size() - 4, crc);
  return out;
}

}  // namespace

std::string write_sequence(const Sequence& seq, const std::string& path) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) {
    return "cannot write " + path;
  }
  std::vector<std::byte> head(16);
  std::memcpy(head.data(), kMagic, 8);
  le::put<std::uint32_t>(head, 8, kVersion);
  const double m[] = {seq.mount.x,    seq.mount.y,     seq.mount.z,
                      seq.mount.roll, seq.mount.pitch, seq.mount.yaw};
  for (const double v : m) {
    head.resize(head.size() + 8);
    le::put<double>(head, head.size() - 8, v);
  }
  f.write(reinterpret_cast<const char*>(head.data()), static_cast<std::streamsize>(head.size()));
  for (const Batch& b : seq.batches) {
    const auto bytes = encode_batch(b);
    f.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  }
  return f ? std::string{} : "write failed: " + path;
}

namespace {

bool read_exact(std::ifstream& f, std::vector<std::byte>& buf, std::size_t n) {
  buf.resize(n);
  f.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(n));
  return static_cast<std::size_t>(f.gcount()) == n;
}

// One batch after its 8-byte preamble; empty string on success.
std::string read_batch(std::ifstream& f, std::vector<std::byte>& pre, Batch& b) {
  const auto n = le::get<std::uint32_t>(pre, 4);
  if (le::get<std::uint32_t>(pre, 0) != 0x48435442U || n > kMaxPointsPerBatch) {
    return "corrupt batch header";
  }
  std::vector<std::byte> body;
  if (!read_exact(f, body, 2 * kPoseBytes + n * sizeof(LidarPoint) + 4)) {
    return "truncated batch";
  }
  std::vector<std::byte> all(pre);
  all.insert(all.end(), body.begin(), body.end() - 4);
  if (crc32_iso(all) != le::get<std::uint32_t>(body, body.size() - 4)) {
    return "batch checksum mismatch";
  }
  b.reported = get_pose(body, 0);
  b.truth = get_pose(body, kPoseBytes);
  b.points.resize(n);
  std::memcpy(b.points.data(), body.data() + 2 * kPoseBytes, n * sizeof(LidarPoint));
  return {};
}

}  // namespace

std::string read_sequence(const std::string& path, Sequence& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    return "cannot open " + path;
  }
  std::vector<std::byte> head;
  if (!read_exact(f, head, 16 + 48) || std::memcmp(head.data(), kMagic, 8) != 0 ||
      le::get<std::uint32_t>(head, 8) != kVersion) {
    return path + ": not a terrastat sequence file (version 1)";
  }
  double* m[] = {&out.mount.x,    &out.mount.y,     &out.mount.z,
                 &out.mount.roll, &out.mount.pitch, &out.mount.yaw};
  for (std::size_t i = 0; i < 6; ++i) {
    *m[i] = le::get<double>(head, 16 + 8 * i);
  }
  std::vector<std::byte> pre;
  while (read_exact(f, pre, 8)) {
    Batch b;
    if (auto err = read_batch(f, pre, b); !err.empty()) {
      std::string msg = path;
      msg.append(": batch ").append(std::to_string(out.batches.size())).append(": ").append(err);
      return msg;
    }
    out.batches.push_back(std::move(b));
  }
  return f.gcount() == 0 ? std::string{} : path + ": truncated batch header";
}

}  // namespace terrastat::sim
