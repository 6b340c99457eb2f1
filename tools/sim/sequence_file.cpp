#include "tools/sim/sequence_file.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "core/common/crc.hpp"
#include "core/common/le_bytes.hpp"
#include "hal/storage/atomic_file.hpp"
#include "hal/storage/file_source.hpp"

namespace terrastat::sim {
namespace {

constexpr char kMagic[8] = {'T', 'S', 'T', 'A', 'T', 'S', 'E', 'Q'};
constexpr std::uint32_t kVersion = 2;
constexpr std::size_t kHeaderBytes = 64;  // before its CRC
constexpr std::size_t kPoseBytes = 8 + 12 * 8;
constexpr std::uint32_t kBatchTag = 0x48435442U;  // "BTCH"
constexpr std::uint32_t kEndTag = 0x444E4554U;    // "TEND"
// Plausibility bounds of the mount: a lidar sits within metres of the vehicle origin, and
// angles beyond a turn are a corrupted or mis-scaled field, not a calibration.
constexpr double kMaxMountOffsetM = 100.0;
constexpr double kMaxMountAngleRad = 2.0 * 3.14159265358979323846;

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

// False when a value is not finite (the pose is then refused by the reader).
bool get_pose(std::span<const std::byte> s, std::size_t at, Pose& p) {
  p.t_ns = le::get<std::int64_t>(s, at);
  double* v[] = {&p.x,        &p.y,          &p.z,           &p.roll,
                 &p.pitch,    &p.yaw,        &p.sigma.east,  &p.sigma.north,
                 &p.sigma.up, &p.sigma.roll, &p.sigma.pitch, &p.sigma.yaw};
  bool finite = true;
  for (std::size_t i = 0; i < 12; ++i) {
    *v[i] = le::get<double>(s, at + 8 + 8 * i);
    finite = finite && std::isfinite(*v[i]);
  }
  return finite;
}

void append_crc(std::vector<std::byte>& out) {
  const std::uint32_t crc = crc32_iso(out);
  out.resize(out.size() + 4);
  le::put<std::uint32_t>(out, out.size() - 4, crc);
}

std::vector<std::byte> encode_header(const Extrinsic& mount) {
  std::vector<std::byte> head(16);
  std::memcpy(head.data(), kMagic, 8);
  le::put<std::uint32_t>(head, 8, kVersion);
  le::put<std::uint32_t>(head, 12, 0U);
  for (const double v : {mount.x, mount.y, mount.z, mount.roll, mount.pitch, mount.yaw}) {
    head.resize(head.size() + 8);
    le::put<double>(head, head.size() - 8, v);
  }
  append_crc(head);
  return head;
}

std::vector<std::byte> encode_batch(const Batch& b) {
  std::vector<std::byte> out(8);
  le::put<std::uint32_t>(out, 0, kBatchTag);
  le::put<std::uint32_t>(out, 4, static_cast<std::uint32_t>(b.points.size()));
  put_pose(out, b.reported);
  put_pose(out, b.truth);
  const std::size_t at = out.size();
  out.resize(at + b.points.size() * sizeof(LidarPoint));
  std::memcpy(out.data() + at, b.points.data(), b.points.size() * sizeof(LidarPoint));
  append_crc(out);
  return out;
}

// Reads exactly n bytes. The count comes from the file (a batch header allows up to 2^22
// points, 128 MiB), so the buffer grows in 1 MiB steps as the bytes arrive: a corrupt count
// costs at most the file's size plus one step, never the count's.
bool read_exact(ByteSource& src, std::vector<std::byte>& buf, std::size_t n) {
  constexpr std::size_t kStep = std::size_t{1} << 20;
  buf.clear();
  while (buf.size() < n) {
    const std::size_t at = buf.size();
    const std::size_t want = std::min(kStep, n - at);
    buf.resize(at + want);
    if (src.read(std::span<std::byte>(buf).subspan(at, want)) != want) {
      return false;
    }
  }
  return true;
}

bool crc_ok(std::span<const std::byte> with_crc) {
  const auto body = with_crc.first(with_crc.size() - 4);
  return crc32_iso(body) == le::get<std::uint32_t>(with_crc, with_crc.size() - 4);
}

std::string read_header(ByteSource& src, Extrinsic& mount) {
  std::vector<std::byte> head;
  if (!read_exact(src, head, kHeaderBytes + 4) || std::memcmp(head.data(), kMagic, 8) != 0) {
    return "not a terrastat sequence file";
  }
  const auto version = le::get<std::uint32_t>(head, 8);
  if (version != kVersion) {
    return "sequence file version " + std::to_string(version) +
           " (this build reads version 2 only: re-create the file)";
  }
  if (!crc_ok(head)) {
    return "header checksum mismatch (the lidar mount is damaged)";
  }
  if (le::get<std::uint32_t>(head, 12) != 0U) {
    return "unknown header flags";
  }
  double* m[] = {&mount.x, &mount.y, &mount.z, &mount.roll, &mount.pitch, &mount.yaw};
  for (std::size_t i = 0; i < 6; ++i) {
    *m[i] = le::get<double>(head, 16 + 8 * i);
    const double bound = i < 3 ? kMaxMountOffsetM : kMaxMountAngleRad;
    if (!(std::abs(*m[i]) <= bound)) {
      return "implausible lidar mount in the header";
    }
  }
  return {};
}

// One batch after its 8-byte preamble; empty string on success.
std::string read_batch(ByteSource& src, const std::vector<std::byte>& pre, Batch& b) {
  const auto n = le::get<std::uint32_t>(pre, 4);
  if (n > kMaxPointsPerBatch) {
    return "corrupt batch header";
  }
  std::vector<std::byte> all(pre);
  std::vector<std::byte> body;
  if (!read_exact(src, body, 2 * kPoseBytes + n * sizeof(LidarPoint) + 4)) {
    return "truncated batch";
  }
  all.insert(all.end(), body.begin(), body.end());
  if (!crc_ok(all)) {
    return "batch checksum mismatch";
  }
  if (!get_pose(body, 0, b.reported) || !get_pose(body, kPoseBytes, b.truth)) {
    return "non-finite pose";
  }
  b.points.resize(n);
  std::memcpy(b.points.data(), body.data() + 2 * kPoseBytes, n * sizeof(LidarPoint));
  return {};
}

std::string read_end(const std::vector<std::byte>& pre, ByteSource& src, std::size_t batches) {
  std::vector<std::byte> rec(pre);
  std::vector<std::byte> crc;
  std::array<std::byte, 1> extra{};
  if (!read_exact(src, crc, 4)) {
    return "truncated end record";
  }
  rec.insert(rec.end(), crc.begin(), crc.end());
  if (!crc_ok(rec) || le::get<std::uint32_t>(rec, 4) != batches) {
    return "end record does not match the batches read (" + std::to_string(batches) + ")";
  }
  return src.read(extra) == 0 ? std::string{} : "data after the end record";
}

}  // namespace

bool encode_sequence(const Sequence& seq, ByteSink& sink) {
  if (!sink.write(encode_header(seq.mount))) {
    return false;
  }
  for (const Batch& b : seq.batches) {
    if (b.points.size() > kMaxPointsPerBatch || !sink.write(encode_batch(b))) {
      return false;
    }
  }
  std::vector<std::byte> end(8);
  le::put<std::uint32_t>(end, 0, kEndTag);
  le::put<std::uint32_t>(end, 4, static_cast<std::uint32_t>(seq.batches.size()));
  append_crc(end);
  return sink.write(end);
}

std::string decode_sequence(ByteSource& source, Sequence& out) {
  if (auto err = read_header(source, out.mount); !err.empty()) {
    return err;
  }
  std::vector<std::byte> pre;
  while (true) {
    pre.resize(8);
    const std::size_t got = source.read(pre);
    if (got != 8) {
      return got == 0 ? "truncated: the file ends after batch " +
                            std::to_string(out.batches.size()) + " without its end record"
                      : "truncated batch header";
    }
    const auto tag = le::get<std::uint32_t>(pre, 0);
    if (tag == kEndTag) {
      return read_end(pre, source, out.batches.size());
    }
    if (tag != kBatchTag) {
      return "batch " + std::to_string(out.batches.size()) + ": corrupt batch header";
    }
    Batch b;
    if (auto err = read_batch(source, pre, b); !err.empty()) {
      return "batch " + std::to_string(out.batches.size()) + ": " + err;
    }
    out.batches.push_back(std::move(b));
  }
}

std::string write_sequence(const Sequence& seq, const std::string& path) {
  // Never rename over something that is not a regular file (a device node, a folder).
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    return "cannot write " + path + ": exists and is not a regular file";
  }
  hal::AtomicFileSink sink(path);
  if (!encode_sequence(seq, sink) || !sink.commit()) {
    return "cannot write " + path + ": " +
           (sink.error().empty() ? std::string("batch too large") : sink.error());
  }
  return {};
}

std::string read_sequence(const std::string& path, Sequence& out) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    return "cannot open " + path + ": " + std::strerror(errno);
  }
  if (!S_ISREG(st.st_mode)) {
    return path + ": not a regular file";
  }
  hal::FileSource src(path);
  if (!src.is_open()) {
    return "cannot open " + path + ": " + std::strerror(errno);
  }
  if (auto err = decode_sequence(src, out); !err.empty()) {
    return path + ": " + err;
  }
  return {};
}

}  // namespace terrastat::sim
