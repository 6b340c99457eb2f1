#include "core/terrain/map_file.hpp"

#include <cmath>
#include <cstring>

#include "core/common/crc.hpp"
#include "core/common/le_bytes.hpp"

namespace terrastat {
namespace {

constexpr char kMagic[8] = {'T', 'S', 'T', 'A', 'T', 'M', 'A', 'P'};
constexpr std::uint32_t kGeodeticSet = 1U;
// ±100 km about the ellipsoid: beyond any vehicle; a larger value is a corrupt field.
constexpr double kMaxGeodeticHeightM = 1e5;

std::array<std::byte, kMapHeaderBytes> encode_header(const MapFileHeader& h) noexcept {
  std::array<std::byte, kMapHeaderBytes> b{};
  std::memcpy(b.data(), kMagic, sizeof kMagic);
  le::put<std::uint32_t>(b, 8, kMapFormatVersion);
  le::put<std::uint32_t>(b, 12, static_cast<std::uint32_t>(kMapHeaderBytes));
  le::put<std::uint32_t>(b, 16, static_cast<std::uint32_t>(h.kind));
  le::put<std::uint32_t>(b, 20, h.record_bytes);
  le::put<std::int32_t>(b, 24, h.grid.origin.x);
  le::put<std::int32_t>(b, 28, h.grid.origin.y);
  le::put<std::uint32_t>(b, 32, static_cast<std::uint32_t>(h.grid.nx));
  le::put<std::uint32_t>(b, 36, static_cast<std::uint32_t>(h.grid.ny));
  le::put<double>(b, 40, h.grid.resolution_m);
  le::put<std::uint64_t>(b, 48,
                         std::uint64_t{h.record_bytes} * static_cast<std::uint64_t>(h.grid.nx) *
                             static_cast<std::uint64_t>(h.grid.ny));
  le::put<std::uint32_t>(b, 56, h.geodetic.set ? kGeodeticSet : 0U);
  le::put<double>(b, 64, h.geodetic.latitude_deg);
  le::put<double>(b, 72, h.geodetic.longitude_deg);
  le::put<double>(b, 80, h.geodetic.height_m);
  return b;
}

}  // namespace

bool valid_geodetic_origin(const MapGeodeticOrigin& g) noexcept {
  if (!g.set) {
    return g.latitude_deg == 0.0 && g.longitude_deg == 0.0 && g.height_m == 0.0;
  }
  return g.latitude_deg >= -90.0 && g.latitude_deg <= 90.0 && g.longitude_deg >= -180.0 &&
         g.longitude_deg <= 180.0 && std::isfinite(g.height_m) &&
         std::abs(g.height_m) <= kMaxGeodeticHeightM;
}

MapFileWriter::MapFileWriter(ByteSink& sink, const MapFileHeader& header) noexcept
    // Nothing out of range reaches a file: an invalid origin fails the whole write.
    : sink_(sink), header_(header), ok_(valid_geodetic_origin(header.geodetic)) {
  const auto h = encode_header(header);
  emit(h);
}

bool MapFileWriter::emit(std::span<const std::byte> bytes) noexcept {
  crc_ = crc32_update(crc_, bytes);
  ok_ = ok_ && sink_.write(bytes);
  return ok_;
}

bool MapFileWriter::put_record(std::span<const std::byte> record) noexcept {
  if (record.size() != header_.record_bytes) {
    ok_ = false;
    return false;
  }
  ++records_;
  return emit(record);
}

bool MapFileWriter::finish() noexcept {
  const auto expected =
      static_cast<std::uint64_t>(header_.grid.nx) * static_cast<std::uint64_t>(header_.grid.ny);
  std::array<std::byte, 4> t{};
  le::put<std::uint32_t>(t, 0, crc_ ^ 0xFFFFFFFFU);
  ok_ = ok_ && records_ == expected && sink_.write(t);
  return ok_;
}

MapFileReader::MapFileReader(ByteSource& source, MapKind expected_kind,
                             std::uint32_t expected_record_bytes)
    : source_(source), kind_(expected_kind), record_bytes_(expected_record_bytes) {}

bool MapFileReader::fail(const char* why) noexcept {
  if (error_.empty()) {
    error_ = why;
  }
  return false;
}

bool MapFileReader::take(std::span<std::byte> out) noexcept {
  if (source_.read(out) != out.size()) {
    return fail("map file is truncated");
  }
  crc_ = crc32_update(crc_, out);
  return true;
}

bool MapFileReader::open() noexcept {
  std::array<std::byte, kMapHeaderBytes> b{};
  if (!take(std::span(b).first(kMapHeaderBytesV1))) {
    return false;
  }
  if (std::memcmp(b.data(), kMagic, sizeof kMagic) != 0) {
    return fail("not a terrastat map file (bad magic)");
  }
  header_.version = le::get<std::uint32_t>(b, 8);
  const auto header_bytes = le::get<std::uint32_t>(b, 12);
  const bool v1 = header_.version == 1 && header_bytes == kMapHeaderBytesV1;
  const bool v2 = header_.version == 2 && header_bytes == kMapHeaderBytes;
  if (!v1 && !v2) {
    return fail("unsupported map file format version");
  }
  if (v2 && !take(std::span(b).subspan(kMapHeaderBytesV1))) {
    return false;
  }
  header_.kind = static_cast<MapKind>(le::get<std::uint32_t>(b, 16));
  header_.record_bytes = le::get<std::uint32_t>(b, 20);
  header_.grid.origin = CellIndex{le::get<std::int32_t>(b, 24), le::get<std::int32_t>(b, 28)};
  const auto nx = le::get<std::uint32_t>(b, 32);
  const auto ny = le::get<std::uint32_t>(b, 36);
  header_.grid.resolution_m = le::get<double>(b, 40);
  if (header_.kind != kind_ || header_.record_bytes != record_bytes_) {
    return fail("map file holds another kind of map");
  }
  if (nx == 0 || ny == 0 || std::uint64_t{nx} * ny > kMaxGlobalCells ||
      !(header_.grid.resolution_m > 0.0) || !std::isfinite(header_.grid.resolution_m)) {
    return fail("map file header has an impossible grid");
  }
  if (le::get<std::uint64_t>(b, 48) != std::uint64_t{nx} * ny * record_bytes_) {
    return fail("map file header payload size disagrees with its grid");
  }
  // The grid is allocated before its cells are read (up to kMaxGlobalCells, 512 MiB of
  // terrain): where the source knows its size, a header claiming more cells than follow is
  // refused here, so a damaged or cut file costs nothing to refuse.
  if (const auto left = source_.remaining();
      left && *left < std::uint64_t{nx} * ny * record_bytes_) {
    return fail("map file is shorter than its header's grid (truncated, or a damaged header)");
  }
  // Reserved bytes are zero in both versions (b is zero past a version 1 header).
  const auto flags = le::get<std::uint32_t>(b, 56);
  if ((flags & ~kGeodeticSet) != 0 || le::get<std::uint32_t>(b, 60) != 0 ||
      le::get<std::uint64_t>(b, 88) != 0 || (v1 && flags != 0)) {
    return fail("map file header has unknown flags or non-zero reserved bytes");
  }
  header_.geodetic = MapGeodeticOrigin{.set = flags == kGeodeticSet,
                                       .latitude_deg = le::get<double>(b, 64),
                                       .longitude_deg = le::get<double>(b, 72),
                                       .height_m = le::get<double>(b, 80)};
  if (!valid_geodetic_origin(header_.geodetic)) {
    return fail("map file header has an impossible geodetic origin");
  }
  header_.grid.nx = static_cast<std::int32_t>(nx);
  header_.grid.ny = static_cast<std::int32_t>(ny);
  return true;
}

bool MapFileReader::get_record(std::span<std::byte> out) noexcept {
  return out.size() == record_bytes_ ? take(out) : fail("record size mismatch");
}

bool MapFileReader::finish() noexcept {
  std::array<std::byte, 4> t{};
  if (source_.read(t) != t.size()) {
    return fail("map file is truncated (no checksum)");
  }
  if (le::get<std::uint32_t>(t, 0) != (crc_ ^ 0xFFFFFFFFU)) {
    return fail("map file checksum mismatch: the file is corrupted");
  }
  std::array<std::byte, 1> extra{};
  if (source_.read(extra) != 0) {
    return fail("map file has bytes after its checksum");
  }
  return true;
}

}  // namespace terrastat
