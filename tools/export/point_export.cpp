#include "tools/export/point_export.hpp"

#include <array>
#include <bit>
#include <cstdio>
#include <cstring>
#include <span>
#include <string>

namespace terrastat::exporter {

namespace {

static_assert(std::endian::native == std::endian::little,
              "the binary PCD/PLY writers copy float32 in host order");

// Accumulates output and hands it to the sink in chunks of about kChunk bytes.
class Chunked {
 public:
  explicit Chunked(ByteSink& sink) : sink_(sink) { buffer_.reserve(kChunk + 256); }
  void text(const std::string& s) {
    buffer_ += s;
    maybe_flush();
  }
  void number(double v) {
    std::array<char, 32> b{};
    const int n = std::snprintf(b.data(), b.size(), "%.17g", v);
    buffer_.append(b.data(), static_cast<std::size_t>(n));
  }
  void put(char c) { buffer_ += c; }
  void f32(double v) {
    const auto f = static_cast<float>(v);
    std::array<char, sizeof f> b{};
    std::memcpy(b.data(), &f, sizeof f);
    buffer_.append(b.data(), b.size());
  }
  void maybe_flush() {
    if (buffer_.size() >= kChunk) {
      flush();
    }
  }
  bool flush() {
    if (!buffer_.empty()) {
      ok_ = ok_ && sink_.write(std::as_bytes(std::span(buffer_.data(), buffer_.size())));
      buffer_.clear();
    }
    return ok_;
  }
  [[nodiscard]] bool ok() const { return ok_; }

 private:
  static constexpr std::size_t kChunk = std::size_t{64} * 1024;
  ByteSink& sink_;
  std::string buffer_;
  bool ok_ = true;
};

// Every point field: x y z, then the table's columns.
std::string field_names(const MapTable& t, const char* separator) {
  std::string s = std::string("x") + separator + "y" + separator + "z";
  for (const auto& c : t.columns()) {
    s += separator;
    s += c.name;
  }
  return s;
}

// The points of the known cells, float32 each, in field order; stops at a failed write.
bool write_points(const MapTable& t, Chunked& out) {
  const std::size_t ncol = t.columns().size();
  for (std::size_t i = 0; i < t.cells() && out.ok(); ++i) {
    if (!t.known(i)) {
      continue;
    }
    out.f32(t.centre_x_m(i));
    out.f32(t.centre_y_m(i));
    out.f32(t.point_z_m(i));
    for (std::size_t c = 0; c < ncol; ++c) {
      out.f32(t.value(c, i));
    }
    out.maybe_flush();
  }
  return out.flush();
}

}  // namespace

bool write_csv(const MapTable& t, ByteSink& sink) {
  Chunked out(sink);
  std::string header = "x_m,y_m,cell_x,cell_y";
  for (const auto& c : t.columns()) {
    header += ',';
    header += c.name;
  }
  out.text(header + "\n");
  const std::size_t ncol = t.columns().size();
  for (std::size_t i = 0; i < t.cells() && out.ok(); ++i) {
    if (!t.known(i)) {
      continue;
    }
    const CellIndex g = t.index(i);
    out.number(t.centre_x_m(i));
    out.put(',');
    out.number(t.centre_y_m(i));
    out.put(',');
    out.number(g.x);
    out.put(',');
    out.number(g.y);
    for (std::size_t c = 0; c < ncol; ++c) {
      out.put(',');
      out.number(t.value(c, i));
    }
    out.put('\n');
    out.maybe_flush();
  }
  return out.flush();
}

bool write_pcd(const MapTable& t, ByteSink& sink) {
  Chunked out(sink);
  const std::size_t nfield = t.columns().size() + 3;
  const std::string n = std::to_string(t.known_cells());
  std::string size;
  std::string type;
  std::string count;
  for (std::size_t f = 0; f < nfield; ++f) {
    size += " 4";
    type += " F";
    count += " 1";
  }
  out.text("# .PCD v0.7 - terrastat export: one point per known map cell\nVERSION 0.7\nFIELDS " +
           field_names(t, " ") + "\nSIZE" + size + "\nTYPE" + type + "\nCOUNT" + count +
           "\nWIDTH " + n + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n + "\nDATA binary\n");
  return write_points(t, out);
}

bool write_ply(const MapTable& t, ByteSink& sink) {
  Chunked out(sink);
  std::string header = "ply\nformat binary_little_endian 1.0\ncomment terrastat export: ";
  header += t.is_terrain() ? "terrain" : "traversability";
  header += " map, one vertex per known cell, map frame (local ENU), metres\n";
  header += "element vertex " + std::to_string(t.known_cells()) + "\n";
  header += "property float x\nproperty float y\nproperty float z\n";
  for (const auto& c : t.columns()) {
    header += std::string("property float ") + c.name + "\n";
  }
  out.text(header + "end_header\n");
  return write_points(t, out);
}

}  // namespace terrastat::exporter
