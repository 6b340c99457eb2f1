// Clouds as CSV text: one point per line, x,y,z[,t] in metres (sensor frame) and, when
// present, t in seconds relative to the scan's time. A first line that is not numbers is
// a header and must name the columns x,y,z[,t] (or time); every other line must have the
// same number of numeric fields. Blank lines and lines starting with '#' are skipped.
#include "tools/io/cloud.hpp"
#include "tools/io/read_bounded.hpp"

namespace terrastat::io {

std::string read_csv_cloud(const std::string& path, Cloud& out) {
  std::vector<char> bytes;
  if (auto err = read_bounded(path, kMaxCloudFileBytes, bytes); !err.empty()) {
    return err;
  }
  const auto lines = split_lines(std::string_view(bytes.data(), bytes.size()));
  std::size_t columns = 0;  // 3 or 4, from the header or the first point
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].empty() || lines[i].front() == '#') {
      continue;
    }
    const auto f = split_fields(lines[i], true);
    const std::string where = path + ": line " + std::to_string(i + 1) + ": ";
    double v[4] = {0, 0, 0, 0};
    bool numeric = f.size() == 3 || f.size() == 4;
    for (std::size_t k = 0; numeric && k < f.size(); ++k) {
      numeric = parse_double(f[k], v[k]);
    }
    if (columns == 0 && !numeric) {
      const bool header = (f.size() == 3 || f.size() == 4) && f[0] == "x" && f[1] == "y" &&
                          f[2] == "z" && (f.size() == 3 || f[3] == "t" || f[3] == "time");
      if (!header) {
        return where + "expected x,y,z[,t] (a header naming them, or numbers)";
      }
      columns = f.size();
      continue;
    }
    if (!numeric || (columns != 0 && f.size() != columns)) {
      return where + "expected " + std::to_string(columns == 0 ? 3 : columns) + " numbers";
    }
    columns = f.size();
    if (out.points.size() == kMaxCloudPoints) {
      return path + ": more than " + std::to_string(kMaxCloudPoints) + " points";
    }
    add_point(out, v[0], v[1], v[2], 0.0, v[3]);
  }
  out.has_time = columns == 4;
  if (out.points.empty() && out.non_finite == 0) {
    return path + ": no points";
  }
  return {};
}

}  // namespace terrastat::io
