// PCD (Point Cloud Library's format, v0.7; v0.6 files have no VIEWPOINT line): a text
// header of keyword lines (FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS,
// DATA) followed by POINTS records, as text lines (DATA ascii) or packed little-endian
// binary records (DATA binary). DATA binary_compressed (LZF, column-major) is refused by
// name. A VIEWPOINT other than the identity is refused: it would move the points, and
// silently ignoring it would misplace them.
#include <cmath>
#include <string_view>

#include "tools/io/cloud.hpp"
#include "tools/io/field_table.hpp"
#include "tools/io/read_bounded.hpp"

namespace terrastat::io {
namespace {

constexpr std::size_t kMaxHeaderLines = 64;

struct PcdHeader {
  std::vector<std::string_view> names, sizes, types, counts;
  double width = -1, height = 1, points = -1;
  std::string data;
  std::size_t data_offset = 0;  // first byte after the DATA line
};

bool parse_count(std::string_view s, double& out) {
  return parse_double(s, out) && out >= 0 && out == std::floor(out) &&
         out <= static_cast<double>(kMaxCloudPoints);
}

std::string parse_header(std::string_view text, PcdHeader& h) {
  std::size_t at = 0;
  for (std::size_t line_no = 1; line_no <= kMaxHeaderLines; ++line_no) {
    const std::size_t nl = text.find('\n', at);
    if (nl == std::string_view::npos) {
      return "header without a DATA line (truncated, or not a PCD file)";
    }
    const std::string_view line = text.substr(at, nl - at);
    at = nl + 1;
    const auto f = split_fields(line, false);
    if (f.empty() || f[0].front() == '#') {
      continue;
    }
    const std::vector<std::string_view> rest(f.begin() + 1, f.end());
    const std::string_view key = f[0];
    const std::string where = "header line " + std::to_string(line_no) + ": ";
    if (key == "VERSION") {
      continue;
    }
    if (key == "FIELDS") {
      h.names = rest;
    } else if (key == "SIZE") {
      h.sizes = rest;
    } else if (key == "TYPE") {
      h.types = rest;
    } else if (key == "COUNT") {
      h.counts = rest;
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      double v = 0;
      if (rest.size() != 1 || !parse_count(rest[0], v)) {
        return where + std::string(key) + " is not a point count";
      }
      (key == "WIDTH" ? h.width : key == "HEIGHT" ? h.height : h.points) = v;
    } else if (key == "VIEWPOINT") {
      const double identity[] = {0, 0, 0, 1, 0, 0, 0};
      double v = 0;
      bool same = rest.size() == 7;
      for (std::size_t i = 0; same && i < 7; ++i) {
        same = parse_double(rest[i], v) && v == identity[i];
      }
      if (!same) {
        return where + "VIEWPOINT is not the identity (0 0 0 1 0 0 0): not supported";
      }
    } else if (key == "DATA") {
      if (rest.size() != 1) {
        return where + "DATA without a kind";
      }
      h.data = std::string(rest[0]);
      h.data_offset = at;
      return {};
    } else {
      return where + "unknown keyword " + std::string(key) + " (not a PCD file?)";
    }
  }
  return "no DATA line in the first " + std::to_string(kMaxHeaderLines) + " header lines";
}

std::string build_table(const PcdHeader& h, FieldTable& t) {
  const std::size_t n = h.names.size();
  if (n == 0 || h.sizes.size() != n || h.types.size() != n ||
      (!h.counts.empty() && h.counts.size() != n)) {
    return "FIELDS, SIZE, TYPE and COUNT do not list the same number of fields";
  }
  for (std::size_t i = 0; i < n; ++i) {
    Field f;
    f.name = std::string(h.names[i]);
    double size = 0;
    double count = 1;
    if (!parse_double(h.sizes[i], size) ||
        (!h.counts.empty() && !parse_double(h.counts[i], count))) {
      return "field " + f.name + ": bad SIZE or COUNT";
    }
    f.size = static_cast<std::size_t>(size);
    f.count = static_cast<std::size_t>(count);
    const std::string_view type = h.types[i];
    if (type == "F") {
      f.kind = ScalarKind::kFloat;
    } else if (type == "I") {
      f.kind = ScalarKind::kSigned;
    } else if (type == "U") {
      f.kind = ScalarKind::kUnsigned;
    } else {
      return "field " + f.name + ": unknown TYPE " + std::string(type);
    }
    if (static_cast<double>(f.size) != size || static_cast<double>(f.count) != count || !t.add(f)) {
      return "field " + f.name + ": SIZE " + std::string(h.sizes[i]) + " does not suit TYPE " +
             std::string(type);
    }
  }
  return {};
}

std::string read_ascii(std::string_view body, const FieldTable& t, const PointFields& pf,
                       std::size_t n, Cloud& out) {
  const auto lines = split_lines(body);
  std::size_t line_i = 0;
  std::vector<double> v(t.fields.size());
  for (std::size_t i = 0; i < n; ++i) {
    // Blank lines between records are tolerated (some writers end with one).
    while (line_i < lines.size() && split_fields(lines[line_i], false).empty()) {
      ++line_i;
    }
    if (line_i == lines.size()) {
      return "truncated: " + std::to_string(i) + " of " + std::to_string(n) + " points";
    }
    const auto tok = split_fields(lines[line_i++], false);
    if (tok.size() != t.tokens) {
      return "point " + std::to_string(i) + ": " + std::to_string(tok.size()) +
             " values, the header says " + std::to_string(t.tokens);
    }
    for (std::size_t k = 0; k < t.fields.size(); ++k) {
      if (!parse_double(tok[t.fields[k].token], v[k])) {
        return "point " + std::to_string(i) + ": field " + t.fields[k].name + " is not a number";
      }
    }
    add_point(out, v[pf.x], v[pf.y], v[pf.z], pf.intensity ? v[*pf.intensity] : 0.0,
              pf.time ? v[*pf.time] * pf.time_scale : 0.0);
  }
  for (; line_i < lines.size(); ++line_i) {
    if (!split_fields(lines[line_i], false).empty()) {
      return "more points than the header's " + std::to_string(n);
    }
  }
  return {};
}

std::string read_binary(std::string_view body, const FieldTable& t, const PointFields& pf,
                        std::size_t n, Cloud& out) {
  const std::size_t need = n * t.record_bytes;
  if (body.size() < need) {
    return "truncated: " + std::to_string(body.size()) + " data bytes, " + std::to_string(n) +
           " points need " + std::to_string(need);
  }
  if (body.size() > need) {
    return std::to_string(body.size() - need) + " bytes after the last point";
  }
  const auto value = [&](std::size_t f, const char* rec) { return binary_value(t.fields[f], rec); };
  for (std::size_t i = 0; i < n; ++i) {
    const char* rec = body.data() + i * t.record_bytes;
    add_point(out, value(pf.x, rec), value(pf.y, rec), value(pf.z, rec),
              pf.intensity ? value(*pf.intensity, rec) : 0.0,
              pf.time ? value(*pf.time, rec) * pf.time_scale : 0.0);
  }
  return {};
}

}  // namespace

std::string read_pcd(const std::string& path, Cloud& out) {
  std::vector<char> bytes;
  if (auto err = read_bounded(path, kMaxCloudFileBytes, bytes); !err.empty()) {
    return err;
  }
  const std::string_view text(bytes.data(), bytes.size());
  PcdHeader h;
  FieldTable t;
  PointFields pf;
  std::string err = parse_header(text, h);
  if (err.empty()) {
    err = build_table(h, t);
  }
  if (err.empty()) {
    err = point_fields(t, pf);
  }
  if (err.empty() && h.points < 0) {
    err = "no POINTS line";
  }
  if (err.empty() && h.width >= 0 && h.width * h.height != h.points) {
    err = "WIDTH x HEIGHT is not POINTS";
  }
  if (!err.empty()) {
    return path + ": " + err;
  }
  const auto n = static_cast<std::size_t>(h.points);
  out.has_time = pf.time.has_value();
  out.points.reserve(n);
  const std::string_view body = text.substr(h.data_offset);
  if (h.data == "ascii") {
    err = read_ascii(body, t, pf, n, out);
  } else if (h.data == "binary") {
    err = read_binary(body, t, pf, n, out);
  } else if (h.data == "binary_compressed") {
    err = "DATA binary_compressed is not supported (save it as binary or ascii)";
  } else {
    err = "unknown DATA kind " + h.data;
  }
  return err.empty() ? err : path + ": " + err;
}

}  // namespace terrastat::io
