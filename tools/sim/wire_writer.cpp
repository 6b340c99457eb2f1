#include "tools/sim/wire_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "core/terrain/rotation.hpp"
#include "hal/ins/geodetic.hpp"
#include "hal/ins/novatel_encode.hpp"
#include "hal/ins/time_base.hpp"
#include "hal/storage/atomic_file.hpp"
#include "hal/velodyne/calibration.hpp"
#include "hal/velodyne/encoder.hpp"
#include "tools/sim/lidar_sim.hpp"

namespace terrastat::sim {
namespace {

namespace hv = hal::velodyne;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr TimeNs kUnixToGpsNs = 315'964'800 * kNsPerS;
// 2026-01-05 12:00:00 GPS: week 2400 (a Monday noon), a whole microsecond.
constexpr TimeNs kDefaultStartGpsNs =
    2400LL * 604'800 * kNsPerS + 86'400LL * kNsPerS + 43'200LL * kNsPerS;

// A file written through hal::AtomicFileSink (buffered; a temporary in the same folder,
// renamed into place by commit() only when every write succeeded; the destructor removes an
// uncommitted one), so a failure leaves nothing behind and an existing file is kept whole.
class TempFile {
 public:
  explicit TempFile(std::string path) : path_(std::move(path)), sink_(path_) {}
  [[nodiscard]] bool ok() const { return sink_.is_open() && ok_; }
  void write(const void* data, std::size_t n) {
    if (ok_ && !sink_.write(std::span(static_cast<const std::byte*>(data), n))) {
      ok_ = false;
    }
  }
  std::string commit() {
    if (ok_ && sink_.commit()) {
      return {};
    }
    return sink_.error().empty() ? "writing " + path_ + " failed" : sink_.error();
  }

 private:
  std::string path_;
  hal::AtomicFileSink sink_;
  bool ok_ = true;
};

void put_le16(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v & 0xFFU);
  p[1] = static_cast<std::uint8_t>((v >> 8U) & 0xFFU);
}
void put_le32(std::uint8_t* p, std::uint32_t v) {
  put_le16(p, v & 0xFFFFU);
  put_le16(p + 2, v >> 16U);
}
void put_be16(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>((v >> 8U) & 0xFFU);
  p[1] = static_cast<std::uint8_t>(v & 0xFFU);
}

// pcap (microsecond, Ethernet) writer for UDP datagrams from the sensor's address.
class PcapWriter {
 public:
  explicit PcapWriter(TempFile& f) : f_(f) {
    std::uint8_t h[24] = {};
    put_le32(h, 0xA1B2C3D4U);
    put_le16(h + 4, 2);
    put_le16(h + 6, 4);
    put_le32(h + 16, 65535);
    put_le32(h + 20, 1);  // LINKTYPE_ETHERNET
    f_.write(h, sizeof h);
  }
  void datagram(TimeNs t_utc_ns, std::uint16_t port, std::span<const std::uint8_t> payload) {
    constexpr std::size_t kHeaders = 14 + 20 + 8;
    std::uint8_t rec[16] = {};
    const auto len = static_cast<std::uint32_t>(kHeaders + payload.size());
    put_le32(rec, static_cast<std::uint32_t>(t_utc_ns / kNsPerS));
    put_le32(rec + 4, static_cast<std::uint32_t>((t_utc_ns % kNsPerS) / kNsPerUs));
    put_le32(rec + 8, len);
    put_le32(rec + 12, len);
    f_.write(rec, sizeof rec);
    std::uint8_t h[kHeaders] = {};
    for (int i = 0; i < 6; ++i) {
      h[i] = 0xFF;  // broadcast, as the sensor sends by default
    }
    const std::uint8_t src_mac[6] = {0x60, 0x76, 0x88, 0x00, 0x00, 0x01};
    std::copy(std::begin(src_mac), std::end(src_mac), h + 6);
    put_be16(h + 12, 0x0800);
    std::uint8_t* ip = h + 14;
    ip[0] = 0x45;
    put_be16(ip + 2, static_cast<std::uint32_t>(20 + 8 + payload.size()));
    ip[8] = 64;
    ip[9] = 17;  // UDP
    const std::uint8_t src[4] = {192, 168, 1, 201};
    std::copy(std::begin(src), std::end(src), ip + 12);
    for (int i = 16; i < 20; ++i) {
      ip[i] = 255;
    }
    std::uint32_t sum = 0;
    for (int i = 0; i < 20; i += 2) {
      sum += (static_cast<std::uint32_t>(ip[i]) << 8U) | ip[i + 1];
    }
    sum = (sum & 0xFFFFU) + (sum >> 16U);
    sum = (sum & 0xFFFFU) + (sum >> 16U);
    put_be16(ip + 10, ~sum & 0xFFFFU);
    std::uint8_t* udp = ip + 20;
    put_be16(udp, port);
    put_be16(udp + 2, port);
    put_be16(udp + 4, static_cast<std::uint32_t>(8 + payload.size()));
    f_.write(h, sizeof h);
    f_.write(payload.data(), payload.size());
  }

 private:
  TempFile& f_;
};

// Local ENU (the firmware's map frame: origin = the first INS position) → WGS-84, by
// Newton steps on the exact forward transform (the small-area formula is off by x²/2R in
// height: 8 cm at 1 km).
hal::ins::Geodetic geodetic_of(const hal::ins::LocalEnu& frame, double e, double n, double u) {
  hal::ins::Geodetic g = frame.origin();
  const double r = hal::ins::kWgs84A;
  for (int i = 0; i < 6; ++i) {
    const hal::ins::Vec3 got = frame.to_enu(g);
    g.latitude_rad += (n - got.y) / r;
    g.longitude_rad += (e - got.x) / (r * std::cos(g.latitude_rad));
    g.height_m += u - got.z;
  }
  return g;
}

// Vehicle pose at time t of the drive (t = 0 at the start line; before it, standing).
Pose truth_at_time(const Scene& scene, const DriveConfig& d, double t_s, TimeNs t_gps_ns) {
  const double length_s = d.length_m / d.speed_mps;
  const double s = d.speed_mps * std::clamp(t_s, 0.0, length_s);
  return truth_at(scene, s, t_gps_ns);
}

std::string write_ins(const Scene& scene, const WireConfig& c, TimeNs t0_gps, double duration_s,
                      const std::string& path, WireResult& r) {
  TempFile f(path);
  const hal::ins::Geodetic origin{c.origin_latitude_deg * kDeg, c.origin_longitude_deg * kDeg,
                                  c.origin_height_m};
  const hal::ins::LocalEnu frame(origin);
  std::mt19937_64 rng(c.drive.seed ^ 0x1A5ULL);
  std::normal_distribution<double> att(0.0, c.drive.ins_attitude_sigma_rad);
  std::normal_distribution<double> pos(0.0, c.drive.ins_position_sigma_m);
  const double dt = 1.0 / c.ins_rate_hz;
  const auto n = static_cast<long>(std::floor((duration_s + 2.0 * c.ins_lead_s) / dt));
  std::array<std::byte, hal::novatel::kInsPvaXFrameBytes> buf{};
  for (long i = 0; i <= n; ++i) {
    const double t_s = -c.ins_lead_s + static_cast<double>(i) * dt;
    const TimeNs t_gps = t0_gps + static_cast<TimeNs>(std::llround(t_s * 1e9));
    Pose p = truth_at_time(scene, c.drive, t_s, t_gps);
    p.roll += att(rng);
    p.pitch += att(rng);
    const double z = p.z + pos(rng);
    const hal::ins::Geodetic g = geodetic_of(frame, p.x, p.y, z);
    hal::novatel::Header h;
    h.week = static_cast<std::uint16_t>(t_gps / hal::ins::kNsPerWeek);
    const TimeNs in_week = t_gps % hal::ins::kNsPerWeek;
    h.ms_of_week = static_cast<std::uint32_t>(in_week / kNsPerMs);
    h.time_status = 180;  // FINESTEERING
    h.sequence = 0;
    hal::novatel::InsPva v;
    v.week = h.week;
    v.seconds = static_cast<double>(in_week) * 1e-9;
    v.latitude_deg = g.latitude_rad / kDeg;
    v.longitude_deg = g.longitude_rad / kDeg;
    v.height_m = g.height_m;  // undulation 0: the height is ellipsoidal
    const bool moving = t_s >= 0.0 && t_s <= c.drive.length_m / c.drive.speed_mps;
    v.east_mps = moving ? c.drive.speed_mps : 0.0;
    // NovAtel attitude (attitude.hpp): roll as ours, pitch negated, azimuth = 90° − yaw.
    v.roll_deg = p.roll / kDeg;
    v.pitch_deg = -p.pitch / kDeg;
    v.azimuth_deg = 90.0 - p.yaw / kDeg;
    v.ins_status = 3;      // INS_SOLUTION_GOOD
    v.position_type = 56;  // INS_RTKFIXED
    v.has_sigma = true;
    const auto sp = static_cast<float>(c.drive.ins_position_sigma_m);
    const auto sa = static_cast<float>(c.drive.ins_attitude_sigma_rad / kDeg);
    v.sigma = {sp, sp, sp, 0.02F, 0.02F, 0.02F, sa, sa, sa};
    const std::size_t len = hal::novatel::encode_inspvax(h, v, buf);
    if (len == 0) {
      return "INSPVAX did not fit its buffer";
    }
    f.write(buf.data(), len);
    ++r.ins_logs;
  }
  return f.commit();
}

// An upper bound of the scene's height less its x slope (Scene::ground and ::height:
// boxes add where they overlap, so their positive heights are summed).
double scene_top(const Scene& scene) {
  double top_box = 0.0;
  for (const Box& b : scene.boxes()) {
    top_box += std::max(0.0, b.height);
  }
  return scene.base + std::abs(scene.undulation) + top_box;
}

struct RayCast {
  const Scene* scene;
  const LidarModel* model;
  double top;
  double divergence_rad;  // second echo: <= 0 none
  double separation_m;
};

// Distance along the beam at elevation `el`, azimuth `az` (Velodyne: clockwise from forward)
// from the lidar origin `o` with attitude `rv`; <= 0 nothing within range.
double cast(const RayCast& c, const Mat3& rv, const double (&o)[3], double az, double el) {
  const double sx = std::cos(el) * std::cos(az);
  const double sy = -std::cos(el) * std::sin(az);
  const double sz = std::sin(el);
  const double d[3] = {rv[0] * sx + rv[1] * sy + rv[2] * sz, rv[3] * sx + rv[4] * sy + rv[5] * sz,
                       rv[6] * sx + rv[7] * sy + rv[8] * sz};
  // Surface height <= top + slope_x · x: a rising ray is past every hit once above that.
  const double rise = d[2] - c.scene->slope_x * d[0];
  const double room = c.top + c.scene->slope_x * o[0] - o[2];
  const double reach = rise > 0.0 ? room / rise : c.model->max_range_m;
  if (reach <= 0.0) {
    return -1.0;
  }
  return ray_distance(*c.scene, *c.model, o, d, reach + c.model->march_step_m);
}

// The ray caster the encoder calls for each firing of one packet, from the lidar origin `o`
// with attitude `rv`; counts the firings that return and those with a second echo.
auto packet_rays(const RayCast& c, const Mat3& rv, const double (&o)[3], std::mt19937_64& rng,
                 std::normal_distribution<double>& noise, WireResult& r) {
  return [&c, rv, o, &rng, &noise, &r](std::uint8_t, double az, double el) {
    const double hit = cast(c, rv, o, az, el);
    if (hit <= 0.0) {
      return hv::SceneReturn{};
    }
    ++r.returns;
    hv::SceneReturn ret{hit + noise(rng), 100};
    if (c.divergence_rad > 0.0) {
      const double far = cast(c, rv, o, az, el + c.divergence_rad);
      if (far > hit + c.separation_m) {
        ret.last_range_m = far + noise(rng);
        ret.last_intensity = 40;  // a partial footprint: dimmer than the strongest
        ++r.second_echoes;
      }
    }
    return ret;
  };
}

// One position packet (GPRMC, PPS locked) at `t_utc`.
void write_position(PcapWriter& pcap, const WireConfig& c, TimeNs t_utc, WireResult& r) {
  char nmea[96];
  const std::string_view s =
      hv::make_gprmc(t_utc, c.origin_latitude_deg, c.origin_longitude_deg, true, nmea);
  const hv::PositionPacketBytes pp = hv::encode_position_packet(t_utc, hv::PpsStatus::kLocked, s);
  pcap.datagram(t_utc + 100 * kNsPerUs, 8308, pp);
  ++r.position_packets;
}

std::string write_pcap(const Scene& scene, const WireConfig& c, TimeNs t0_gps, double duration_s,
                       const std::string& path, WireResult& r) {
  const bool hdl64 = c.lidar_model == hv::Model::kHdl64e;
  if (!hdl64 && c.lidar_model != hv::Model::kVlp16) {
    return "wire drive: the lidar must be a VLP-16 or an HDL-64E";
  }
  const auto cal = hdl64 ? std::optional<hv::Calibration>(hv::simulated_hdl64e_calibration())
                         : hv::default_calibration(hv::Model::kVlp16);
  if (!cal) {
    return "no built-in VLP-16 calibration";
  }
  const TimeNs t0_utc = t0_gps + kUnixToGpsNs - static_cast<TimeNs>(c.leap_seconds) * kNsPerS;
  hv::PacketEncoder enc;
  if (!enc.init(c.lidar_model, *cal, c.lidar_return, c.lidar_spin_hz, 0.0, t0_utc)) {
    return std::string("the ") + std::string(hv::model_info(c.lidar_model).name) +
           " encoder refused its configuration (return mode, spin rate)";
  }
  // One echo per firing unless the packets carry last echoes.
  const bool two_echoes = hdl64 && c.lidar_return != hv::ReturnMode::kStrongest;
  TempFile f(path);
  PcapWriter pcap(f);
  LidarModel model = LidarModel::vlp16();
  std::mt19937_64 rng(c.drive.seed ^ 0x11DA5ULL);
  std::normal_distribution<double> noise(0.0, c.range_sigma_m);
  const Extrinsic mount{0.0, 0.0, c.drive.lidar_height_m, 0.0, 0.0, 0.0};
  const RayCast caster{&scene, &model, scene_top(scene), two_echoes ? c.beam_divergence_rad : 0.0,
                       c.echo_separation_m};
  const TimeNs end_utc = t0_utc + static_cast<TimeNs>(std::llround(duration_s * 1e9));
  TimeNs next_position = t0_utc;
  while (enc.next_packet_time_ns() < end_utc) {
    const TimeNs t_utc = enc.next_packet_time_ns();
    const double t_s = static_cast<double>(t_utc - t0_utc) * 1e-9;
    const Pose v = truth_at_time(scene, c.drive, t_s, 0);
    // The pose of the packet's middle firing: over one packet (1.3 ms) the vehicle moves
    // under 3 mm at 2 m/s, below the range noise.
    const Mat3 rv = rotation_zyx(v.roll, v.pitch, v.yaw);
    const double o[3] = {v.x + rv[2] * mount.z, v.y + rv[5] * mount.z, v.z + rv[8] * mount.z};
    auto scene_fn = packet_rays(caster, rv, o, rng, noise, r);
    const hv::DataPacket p = enc.next_packet(scene_fn);
    if (c.progress && r.data_packets % (hdl64 ? 5787 : 754) == 0) {
      std::fprintf(stderr, "\rsimulate: %5.1f / %.1f s of lidar", t_s, duration_s);
    }
    // Captured when its last firing is on the wire.
    pcap.datagram(t_utc + enc.packet_period_ns(), 2368, p);
    ++r.data_packets;
    if (t_utc >= next_position) {
      write_position(pcap, c, t_utc, r);
      next_position += kNsPerS;
    }
  }
  if (c.progress) {
    std::fputc('\n', stderr);
  }
  return f.commit();
}

}  // namespace

WireResult write_wire_drive(const Scene& scene, const WireConfig& config,
                            const std::string& pcap_path, const std::string& ins_path) {
  WireResult r;
  if (!(config.drive.length_m > 0.0) || !(config.drive.speed_mps > 0.0) ||
      !(config.ins_rate_hz >= 1.0 && config.ins_rate_hz <= 1000.0) ||
      !(config.lidar_spin_hz >= 5.0 && config.lidar_spin_hz <= 20.0) ||
      !(config.beam_divergence_rad >= 0.0 && config.beam_divergence_rad <= 0.1) ||
      !(config.echo_separation_m >= 0.0)) {
    r.error =
        "wire drive: need length > 0, speed > 0, INS 1..1000 Hz, lidar 5..20 Hz, beam "
        "divergence 0..0.1 rad, echo separation >= 0";
    return r;
  }
  const TimeNs t0 = config.start_gps_ns != 0 ? config.start_gps_ns : kDefaultStartGpsNs;
  r.duration_s = config.drive.length_m / config.drive.speed_mps;
  r.error = write_ins(scene, config, t0, r.duration_s, ins_path, r);
  if (r.error.empty()) {
    r.error = write_pcap(scene, config, t0, r.duration_s, pcap_path, r);
  }
  if (!r.error.empty()) {
    std::error_code ec;
    std::filesystem::remove(ins_path, ec);  // both or neither
  }
  return r;
}

}  // namespace terrastat::sim
