#include "test/io/io_fixture.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>

#include "core/terrain/map_file.hpp"
#include "hal/storage/file_source.hpp"

namespace terrastat::test {
namespace {

Eigen::Matrix3d zyx(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d iso(double x, double y, double z, double roll, double pitch, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = zyx(roll, pitch, yaw);
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

// KITTI's camera frame (x right, y down, z forward) in terrastat's (x forward, y left, up).
Eigen::Isometry3d cam_to_flu() {
  Eigen::Isometry3d f = Eigen::Isometry3d::Identity();
  f.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return f;
}

// A Velodyne-to-camera transform like KITTI's: the axis change, a small rotation and the
// offset between the sensors.
Eigen::Isometry3d test_tr() {
  return iso(0.27, -0.08, -0.06, 0.01, -0.02, 0.015) * cam_to_flu().inverse();
}

void put_3x4(std::FILE* f, const Eigen::Isometry3d& t) {
  const Eigen::Matrix<double, 3, 4> m = t.matrix().topRows<3>();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      std::fprintf(f, r + c == 0 ? "%.17g" : " %.17g", m(r, c));
    }
  }
  std::fputc('\n', f);
}

std::FILE* open_or_throw(const std::filesystem::path& p) {
  std::FILE* f = std::fopen(p.c_str(), "wb");
  if (f == nullptr) {
    throw std::runtime_error("cannot write " + p.string());
  }
  return f;
}

}  // namespace

Eigen::Isometry3d lidar_in_map(const Pose& v, const Extrinsic& m) {
  return iso(v.x, v.y, v.z, v.roll, v.pitch, v.yaw) * iso(m.x, m.y, m.z, m.roll, m.pitch, m.yaw);
}

namespace {

void write_pcd(std::FILE* f, bool bin, const std::vector<LidarPoint>& pts) {
  std::fprintf(f,
               "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
               "FIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
               "WIDTH %zu\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %zu\nDATA %s\n",
               pts.size(), pts.size(), bin ? "binary" : "ascii");
  for (const LidarPoint& p : pts) {
    const float v[4] = {p.x, p.y, p.z, p.intensity};
    if (bin) {
      std::fwrite(v, sizeof v, 1, f);
    } else {
      std::fprintf(f, "%.9g %.9g %.9g %.9g\n", v[0], v[1], v[2], v[3]);
    }
  }
}

// Extra fields around the ones read, as real sensors write them (ring), and a time.
void write_pcd_timed(std::FILE* f, const std::vector<LidarPoint>& pts, float time_s) {
  std::fprintf(f,
               "VERSION 0.7\nFIELDS x y z intensity ring time\nSIZE 4 4 4 4 2 4\n"
               "TYPE F F F F U F\nCOUNT 1 1 1 1 1 1\nWIDTH %zu\nHEIGHT 1\nPOINTS %zu\n"
               "DATA binary\n",
               pts.size(), pts.size());
  for (const LidarPoint& p : pts) {
    const float v[4] = {p.x, p.y, p.z, p.intensity};
    const std::uint16_t ring = p.ring;
    std::fwrite(v, sizeof v, 1, f);
    std::fwrite(&ring, 2, 1, f);
    std::fwrite(&time_s, 4, 1, f);
  }
}

// A double z and a face element after the vertices: both must be handled.
void write_ply(std::FILE* f, bool bin, const std::vector<LidarPoint>& pts) {
  std::fprintf(f,
               "ply\nformat %s 1.0\ncomment terrastat test\nelement vertex %zu\n"
               "property float x\nproperty float y\nproperty double z\n"
               "property uchar intensity\nelement face 0\n"
               "property list uchar int vertex_indices\nend_header\n",
               bin ? "binary_little_endian" : "ascii", pts.size());
  for (const LidarPoint& p : pts) {
    const auto in = static_cast<unsigned char>(p.intensity);
    if (bin) {
      const double z = p.z;
      std::fwrite(&p.x, 4, 1, f);
      std::fwrite(&p.y, 4, 1, f);
      std::fwrite(&z, 8, 1, f);
      std::fwrite(&in, 1, 1, f);
    } else {
      std::fprintf(f, "%.9g %.9g %.17g %u\n", p.x, p.y, static_cast<double>(p.z), in);
    }
  }
}

// One scan in format `kind` to an open file.
void write_cloud(std::FILE* f, CloudKind kind, const std::vector<LidarPoint>& pts, float time_s) {
  switch (kind) {
    case CloudKind::kKittiBin:
      for (const LidarPoint& p : pts) {
        const float v[4] = {p.x, p.y, p.z, p.intensity / 255.0F};
        std::fwrite(v, sizeof v, 1, f);
      }
      break;
    case CloudKind::kPcdAscii:
    case CloudKind::kPcdBinary:
      write_pcd(f, kind == CloudKind::kPcdBinary, pts);
      break;
    case CloudKind::kPcdTimed:
      write_pcd_timed(f, pts, time_s);
      break;
    case CloudKind::kPlyAscii:
    case CloudKind::kPlyBinary:
      write_ply(f, kind == CloudKind::kPlyBinary, pts);
      break;
    case CloudKind::kCsv:
      std::fputs("x,y,z\n", f);
      for (const LidarPoint& p : pts) {
        std::fprintf(f, "%.9g,%.9g,%.9g\n", p.x, p.y, p.z);
      }
      break;
  }
}

}  // namespace

std::vector<std::string> write_clouds(const sim::Sequence& seq, CloudKind kind,
                                      const std::filesystem::path& dir, float time_s) {
  std::filesystem::create_directories(dir);
  const char* ext[] = {".bin", ".pcd", ".pcd", ".ply", ".ply", ".csv", ".pcd"};
  std::vector<std::string> paths;
  for (std::size_t i = 0; i < seq.batches.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "scan_%06zu%s", i, ext[static_cast<int>(kind)]);
    const auto path = dir / name;
    paths.push_back(path.string());
    std::FILE* f = open_or_throw(path);
    write_cloud(f, kind, seq.batches[i].points, time_s);
    if (std::fclose(f) != 0) {
      throw std::runtime_error("cannot write " + path.string());
    }
  }
  return paths;
}

void write_poses(const sim::Sequence& seq, PoseKind kind, const std::filesystem::path& path,
                 const std::filesystem::path& calib, double shift_east_m, std::size_t shift_index) {
  std::FILE* f = open_or_throw(path);
  if (kind == PoseKind::kCsvQuat) {
    std::fputs("t,x,y,z,qx,qy,qz,qw\n", f);
  } else if (kind == PoseKind::kCsvRpy) {
    std::fputs("t,x,y,z,roll,pitch,yaw\n", f);
  } else if (kind == PoseKind::kTum) {
    std::fputs("# timestamp tx ty tz qx qy qz qw\n", f);
  }
  for (std::size_t i = 0; i < seq.batches.size(); ++i) {
    Pose v = seq.batches[i].reported;
    if (i == shift_index) {
      v.x += shift_east_m;
    }
    const Eigen::Isometry3d l = lidar_in_map(v, seq.mount);
    const double t = static_cast<double>(v.t_ns) * 1e-9;
    const Eigen::Vector3d p = l.translation();
    const Eigen::Quaterniond q(l.linear());
    switch (kind) {
      case PoseKind::kKitti:  // camera 0 = the lidar, KITTI's nominal axes
        put_3x4(f, cam_to_flu().inverse() * l * cam_to_flu());
        break;
      case PoseKind::kKittiCalib:
        put_3x4(f, cam_to_flu().inverse() * l * test_tr().inverse());
        break;
      case PoseKind::kTum:
        std::fprintf(f, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", t, p.x(), p.y(), p.z(),
                     q.x(), q.y(), q.z(), q.w());
        break;
      case PoseKind::kCsvQuat:
        std::fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", t, p.x(), p.y(), p.z(),
                     q.x(), q.y(), q.z(), q.w());
        break;
      case PoseKind::kCsvRpy: {
        // The lidar's attitude in the Z-Y-X convention, from its rotation (pose.hpp).
        const Eigen::Matrix3d& r = l.linear();
        std::fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", t, p.x(), p.y(), p.z(),
                     std::atan2(r(2, 1), r(2, 2)), -std::asin(r(2, 0)),
                     std::atan2(r(1, 0), r(0, 0)));
        break;
      }
    }
  }
  std::fclose(f);
  if (kind == PoseKind::kKittiCalib) {
    std::FILE* c = open_or_throw(calib);
    std::fputs("P0: 7.1e+02 0 6.0e+02 0 0 7.1e+02 1.8e+02 0 0 0 1 0\nTr: ", c);
    put_3x4(c, test_tr());
    std::fclose(c);
  }
}

std::string mount_arg(const Extrinsic& m) {
  constexpr double kToDeg = 180.0 / std::numbers::pi;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", m.x, m.y, m.z,
                m.roll * kToDeg, m.pitch * kToDeg, m.yaw * kToDeg);
  return buf;
}

MapDiff compare_terrain_files(const std::string& a, const std::string& b, double tol_m) {
  MapDiff d;
  hal::FileSource fa(a);
  hal::FileSource fb(b);
  auto la = load_terrain_map(fa);
  auto lb = load_terrain_map(fb);
  if (!la.map || !lb.map) {
    d.error = "cannot load: " + la.error + " / " + lb.error;
    return d;
  }
  const auto& ma = *la.map;
  const auto& mb = *lb.map;
  if (ma.nx() != mb.nx() || ma.ny() != mb.ny() || ma.origin().x != mb.origin().x ||
      ma.origin().y != mb.origin().y) {
    d.error = "different grids";
    return d;
  }
  for (std::size_t i = 0; i < ma.cells().size(); ++i) {
    const CellStats& x = ma.cells()[i];
    const CellStats& y = mb.cells()[i];
    d.known_a += x.empty() ? 0U : 1U;
    d.returns_a += x.n;
    if (x.n != y.n) {
      ++d.count_cells;
      d.moved_returns += x.n > y.n ? x.n - y.n : y.n - x.n;
      continue;
    }
    if (x.empty()) {
      continue;
    }
    const double mx = x.zref + x.swd / x.sw;
    const double my = y.zref + y.swd / y.sw;
    const double vx = x.swd2 / x.sw - (x.swd / x.sw) * (x.swd / x.sw);
    const double vy = y.swd2 / y.sw - (y.swd / y.sw) * (y.swd / y.sw);
    d.max_mean_diff_m = std::max(d.max_mean_diff_m, std::abs(mx - my));
    if (std::abs(mx - my) > tol_m || std::abs(vx - vy) > tol_m * tol_m ||
        std::abs(x.sw - y.sw) > 1e-5 * x.sw) {
      ++d.differing;
    }
  }
  d.moved_returns = (d.moved_returns + 1) / 2;
  return d;
}

}  // namespace terrastat::test
