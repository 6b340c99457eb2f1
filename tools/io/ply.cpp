// PLY 1.0 (Stanford polygon format) as lidar tools write clouds: "ply", a format line
// (ascii or binary_little_endian; binary_big_endian is refused by name), elements with
// scalar properties, "end_header", then the data. The vertex element must come first
// (its records are then at the start of the data whatever follows); elements after it
// (faces, with list properties) are ignored. A list property on the vertex is refused:
// records would not have a fixed size.
#include <cmath>
#include <string_view>

#include "tools/io/cloud.hpp"
#include "tools/io/field_table.hpp"
#include "tools/io/read_bounded.hpp"

namespace terrastat::io {
namespace {

constexpr std::size_t kMaxHeaderLines = 256;

bool ply_type(std::string_view s, ScalarKind& kind, std::size_t& size) {
  struct Name {
    std::string_view a, b;
    ScalarKind kind;
    std::size_t size;
  };
  constexpr Name kNames[] = {
      {"char", "int8", ScalarKind::kSigned, 1},    {"uchar", "uint8", ScalarKind::kUnsigned, 1},
      {"short", "int16", ScalarKind::kSigned, 2},  {"ushort", "uint16", ScalarKind::kUnsigned, 2},
      {"int", "int32", ScalarKind::kSigned, 4},    {"uint", "uint32", ScalarKind::kUnsigned, 4},
      {"float", "float32", ScalarKind::kFloat, 4}, {"double", "float64", ScalarKind::kFloat, 8}};
  for (const Name& n : kNames) {
    if (s == n.a || s == n.b) {
      kind = n.kind;
      size = n.size;
      return true;
    }
  }
  return false;
}

struct PlyHeader {
  bool binary = false;
  double vertices = -1;
  FieldTable vertex;
  std::size_t data_offset = 0;
};

// "element NAME COUNT": only the vertex element, first, is read.
std::string element_line(const std::vector<std::string_view>& f, PlyHeader& h, bool& in_vertex) {
  double n = 0;
  if (f.size() != 3 || !parse_double(f[2], n) || n < 0 ||
      n > static_cast<double>(kMaxCloudPoints) || n != std::floor(n)) {
    return "bad element line";
  }
  in_vertex = f[1] == "vertex";
  if (in_vertex && h.vertices >= 0) {
    return "a second vertex element";
  }
  if (!in_vertex && h.vertices < 0) {
    return "element " + std::string(f[1]) + " before vertex is not supported";
  }
  if (in_vertex) {
    h.vertices = n;
  }
  return {};
}

// "property TYPE NAME" of the vertex element.
std::string property_line(const std::vector<std::string_view>& f, PlyHeader& h) {
  Field p;
  if (f.size() != 3 || !ply_type(f[1], p.kind, p.size)) {
    return f.size() > 1 && f[1] == "list" ? "a list property on vertex" : "bad vertex property";
  }
  p.name = std::string(f[2]);
  return h.vertex.add(p) ? std::string{} : "bad vertex property";
}

// "format KIND 1.0".
std::string format_line(const std::vector<std::string_view>& f, PlyHeader& h) {
  if (f.size() != 3 || f[2] != "1.0") {
    return "unsupported format line";
  }
  if (f[1] == "ascii" || f[1] == "binary_little_endian") {
    h.binary = f[1] != "ascii";
    return {};
  }
  return "format " + std::string(f[1]) + " is not supported";
}

std::string parse_header(std::string_view text, PlyHeader& h) {
  std::size_t at = 0;
  bool in_vertex = false;
  bool seen_format = false;
  for (std::size_t line_no = 1; line_no <= kMaxHeaderLines; ++line_no) {
    const std::size_t nl = text.find('\n', at);
    if (nl == std::string_view::npos) {
      return "header without end_header (truncated, or not a PLY file)";
    }
    const auto f = split_fields(text.substr(at, nl - at), false);
    at = nl + 1;
    if (line_no == 1) {
      if (f.size() != 1 || f[0] != "ply") {
        return "not a PLY file (no \"ply\" first line)";
      }
      continue;
    }
    if (f.empty() || f[0] == "comment" || f[0] == "obj_info") {
      continue;
    }
    std::string err;
    if (f[0] == "format") {
      err = format_line(f, h);
      seen_format = true;
    } else if (f[0] == "element") {
      err = element_line(f, h, in_vertex);
    } else if (f[0] == "property") {
      // Properties of the elements after vertex: their data is not read.
      err = in_vertex ? property_line(f, h) : std::string{};
    } else if (f[0] == "end_header") {
      if (!seen_format || h.vertices < 0) {
        return "header without a format line or a vertex element";
      }
      h.data_offset = at;
      return {};
    } else {
      err = "unknown keyword " + std::string(f[0]);
    }
    if (!err.empty()) {
      return "header line " + std::to_string(line_no) + ": " + err;
    }
  }
  return "no end_header in the first " + std::to_string(kMaxHeaderLines) + " lines";
}

}  // namespace

std::string read_ply(const std::string& path, Cloud& out) {
  std::vector<char> bytes;
  if (auto err = read_bounded(path, kMaxCloudFileBytes, bytes); !err.empty()) {
    return err;
  }
  const std::string_view text(bytes.data(), bytes.size());
  PlyHeader h;
  PointFields pf;
  std::string err = parse_header(text, h);
  if (err.empty()) {
    err = point_fields(h.vertex, pf);
  }
  if (!err.empty()) {
    return path + ": " + err;
  }
  if (pf.time && pf.time_scale != 1.0) {
    return path + ": PLY time is a float property named time (seconds)";
  }
  const auto n = static_cast<std::size_t>(h.vertices);
  const FieldTable& t = h.vertex;
  out.has_time = pf.time.has_value();
  out.points.reserve(n);
  const std::string_view body = text.substr(h.data_offset);
  if (h.binary) {
    // Data of later elements may follow the vertices: only a short body is an error.
    if (body.size() < n * t.record_bytes) {
      return path + ": truncated: " + std::to_string(body.size()) + " data bytes, " +
             std::to_string(n) + " vertices need " + std::to_string(n * t.record_bytes);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const char* rec = body.data() + i * t.record_bytes;
      const auto v = [&](std::size_t f) { return binary_value(t.fields[f], rec); };
      add_point(out, v(pf.x), v(pf.y), v(pf.z), pf.intensity ? v(*pf.intensity) : 0.0,
                pf.time ? v(*pf.time) : 0.0);
    }
    return {};
  }
  const auto lines = split_lines(body);
  std::vector<double> v(t.fields.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (i >= lines.size()) {
      return path + ": truncated: " + std::to_string(i) + " of " + std::to_string(n) + " vertices";
    }
    const auto tok = split_fields(lines[i], false);
    if (tok.size() != t.tokens) {
      return path + ": vertex " + std::to_string(i) + ": " + std::to_string(tok.size()) +
             " values, the header says " + std::to_string(t.tokens);
    }
    for (std::size_t k = 0; k < t.fields.size(); ++k) {
      if (!parse_double(tok[k], v[k])) {
        return path + ": vertex " + std::to_string(i) + ": " + t.fields[k].name +
               " is not a number";
      }
    }
    add_point(out, v[pf.x], v[pf.y], v[pf.z], pf.intensity ? v[*pf.intensity] : 0.0,
              pf.time ? v[*pf.time] : 0.0);
  }
  return {};
}

}  // namespace terrastat::io
