#include "tools/io/pose_file.hpp"

#include <cmath>
#include <string_view>

#include "tools/io/read_bounded.hpp"

namespace terrastat::io {
namespace {

// Orthonormality tolerance: poses are printed with 6-9 significant digits (KITTI's
// ground truth with 6 after the exponent's mantissa, about 1e-6 relative), so a valid
// rotation is orthonormal to ~1e-6; 1e-3 refuses a non-rotation (a scaled or sheared
// matrix, a wrong column order) while accepting every honestly printed one.
constexpr double kRotationTolerance = 1e-3;

std::string check_rotation(const Eigen::Matrix3d& r) {
  if (!r.allFinite()) {
    return "not finite";
  }
  if ((r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() >
          kRotationTolerance ||
      r.determinant() < 0) {
    return "the rotation is not a rotation (not orthonormal, or a reflection)";
  }
  return {};
}

std::string from_quaternion(const double (&v)[7], Eigen::Isometry3d& T) {
  for (const double x : v) {
    if (!std::isfinite(x)) {
      return "a value is not finite";
    }
  }
  Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);  // w, x, y, z
  if (std::abs(q.norm() - 1.0) > kRotationTolerance) {
    return "the quaternion is not of unit norm";
  }
  q.normalize();
  T = Eigen::Isometry3d::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return {};
}

// Z-Y-X (roll about x, then pitch about y, then yaw about z), as core/common/pose.hpp.
Eigen::Matrix3d from_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

bool numbers(const std::vector<std::string_view>& f, double* out, std::size_t n) {
  if (f.size() != n) {
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!parse_double(f[i], out[i])) {
      return false;
    }
  }
  return true;
}

// CSV column layout from the header line.
struct CsvLayout {
  bool quaternion = false;
  std::size_t columns = 0;
};

bool csv_layout(const std::vector<std::string_view>& h, CsvLayout& out) {
  const auto is = [&](std::initializer_list<std::string_view> names) {
    if (h.size() != names.size()) {
      return false;
    }
    std::size_t i = 0;
    for (const auto n : names) {
      if (h[i++] != n) {
        return false;
      }
    }
    return true;
  };
  if (is({"t", "x", "y", "z", "qx", "qy", "qz", "qw"})) {
    out = {true, 8};
  } else if (is({"t", "x", "y", "z", "roll", "pitch", "yaw"})) {
    out = {false, 7};
  } else {
    return false;
  }
  return true;
}

std::string parse_line(PoseFormat format, const std::vector<std::string_view>& f,
                       const CsvLayout& csv, StampedPose& p) {
  switch (format) {
    case PoseFormat::kKitti: {
      double v[12];
      if (!numbers(f, v, 12)) {
        return "expected 12 numbers (a 3x4 pose matrix)";
      }
      return rigid_from_3x4(v, p.T);
    }
    case PoseFormat::kTum: {
      double v[8];
      if (!numbers(f, v, 8)) {
        return "expected 8 numbers (t x y z qx qy qz qw)";
      }
      p.has_time = true;
      p.t_s = v[0];
      const double q[7] = {v[1], v[2], v[3], v[4], v[5], v[6], v[7]};
      return std::isfinite(p.t_s) ? from_quaternion(q, p.T) : "the time is not finite";
    }
    case PoseFormat::kCsv: {
      double v[8];
      if (!numbers(f, v, csv.columns)) {
        return "expected " + std::to_string(csv.columns) + " numbers";
      }
      p.has_time = true;
      p.t_s = v[0];
      if (csv.quaternion) {
        const double q[7] = {v[1], v[2], v[3], v[4], v[5], v[6], v[7]};
        return std::isfinite(p.t_s) ? from_quaternion(q, p.T) : "the time is not finite";
      }
      for (std::size_t i = 0; i < 7; ++i) {
        if (!std::isfinite(v[i])) {
          return "a value is not finite";
        }
      }
      p.T = Eigen::Isometry3d::Identity();
      p.T.linear() = from_rpy(v[4], v[5], v[6]);
      p.T.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
      return {};
    }
  }
  return "unknown pose format";
}

}  // namespace

std::string rigid_from_3x4(const double (&v)[12], Eigen::Isometry3d& out) {
  Eigen::Matrix3d r;
  r << v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10];
  const Eigen::Vector3d t(v[3], v[7], v[11]);
  if (!t.allFinite()) {
    return "a value is not finite";
  }
  if (auto err = check_rotation(r); !err.empty()) {
    return err == "not finite" ? "a value is not finite" : err;
  }
  out = Eigen::Isometry3d::Identity();
  out.linear() = r;
  out.translation() = t;
  return {};
}

std::string read_poses(const std::string& path, PoseFormat format, std::vector<StampedPose>& out) {
  out.clear();
  std::vector<char> bytes;
  if (auto err = read_bounded(path, kMaxTextFileBytes, bytes); !err.empty()) {
    return err;
  }
  const auto lines = split_lines(std::string_view(bytes.data(), bytes.size()));
  const bool comma = format == PoseFormat::kCsv;
  CsvLayout csv;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string where = path + ": line " + std::to_string(i + 1) + ": ";
    if (lines[i].empty() || lines[i].front() == '#') {
      continue;
    }
    const auto f = split_fields(lines[i], comma);
    if (f.empty()) {
      continue;
    }
    if (comma && csv.columns == 0) {
      if (!csv_layout(f, csv)) {
        return where + "expected the header t,x,y,z,qx,qy,qz,qw or t,x,y,z,roll,pitch,yaw";
      }
      continue;
    }
    if (out.size() == kMaxPoses) {
      return path + ": more than " + std::to_string(kMaxPoses) + " poses";
    }
    StampedPose p;
    if (auto err = parse_line(format, f, csv, p); !err.empty()) {
      return where + err;
    }
    if (p.has_time && !out.empty() && !(p.t_s > out.back().t_s)) {
      return where + "the time does not increase";
    }
    out.push_back(p);
  }
  if (out.empty()) {
    return path + ": no poses";
  }
  return {};
}

std::string read_kitti_calibration(const std::string& path, Eigen::Isometry3d& velo_to_cam) {
  std::vector<char> bytes;
  if (auto err = read_bounded(path, kMaxTextFileBytes, bytes); !err.empty()) {
    return err;
  }
  bool have_tr = false;
  bool have_r = false;
  bool have_t = false;
  double tr[12] = {};
  double r[9] = {};
  double t[3] = {};
  const auto lines = split_lines(std::string_view(bytes.data(), bytes.size()));
  for (std::size_t i = 0; i < lines.size(); ++i) {
    auto f = split_fields(lines[i], false);
    if (f.empty()) {
      continue;
    }
    const std::string_view key = f[0];
    f.erase(f.begin());
    const std::string where = path + ": line " + std::to_string(i + 1) + ": ";
    if (key == "Tr:" || key == "Tr_velo_to_cam:") {
      have_tr = numbers(f, tr, 12);
      if (!have_tr) {
        return where + "Tr needs 12 numbers";
      }
    } else if (key == "R:") {
      have_r = numbers(f, r, 9);
      if (!have_r) {
        return where + "R needs 9 numbers";
      }
    } else if (key == "T:") {
      have_t = numbers(f, t, 3);
      if (!have_t) {
        return where + "T needs 3 numbers";
      }
    }
  }
  if (!have_tr && have_r && have_t) {
    const double v[12] = {r[0], r[1], r[2], t[0], r[3], r[4], r[5], t[1], r[6], r[7], r[8], t[2]};
    std::copy(std::begin(v), std::end(v), std::begin(tr));
    have_tr = true;
  }
  if (!have_tr) {
    return path + ": no Tr (or R and T) line: not a KITTI calibration";
  }
  if (auto err = rigid_from_3x4(tr, velo_to_cam); !err.empty()) {
    return path + ": Tr: " + err;
  }
  return {};
}

}  // namespace terrastat::io
