#pragma once
// The per-point record layout shared by the PCD and PLY readers: named scalar fields of a
// stated type at byte offsets in a fixed-size record (binary) or at token positions in a
// line (ASCII). Little-endian only (PCD binary is the host's order, written on x86 in
// practice; PLY binary_big_endian is refused by its reader).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace terrastat::io {

enum class ScalarKind : std::uint8_t { kFloat, kSigned, kUnsigned };

struct Field {
  std::string name;
  ScalarKind kind = ScalarKind::kFloat;
  std::size_t size = 4;    // bytes: 1, 2, 4 or 8 (floats: 4 or 8)
  std::size_t count = 1;   // elements (PCD COUNT); only the first is used
  std::size_t offset = 0;  // bytes into a binary record
  std::size_t token = 0;   // position of the first element on an ASCII line
};

struct FieldTable {
  std::vector<Field> fields;
  std::size_t record_bytes = 0;
  std::size_t tokens = 0;
  // Appends a field after the others; false when the size does not suit the kind.
  bool add(Field f);
  [[nodiscard]] std::optional<std::size_t> find(std::string_view name) const;
};

// The value of field `f` in a binary record (record_bytes long).
double binary_value(const Field& f, const char* record);

// Which fields a cloud reader takes: x, y, z required (floats); intensity (any kind);
// time in seconds (float) or t in nanoseconds (unsigned, Ouster). Empty string, or why not.
struct PointFields {
  std::size_t x = 0, y = 0, z = 0;
  std::optional<std::size_t> intensity;
  std::optional<std::size_t> time;
  double time_scale = 1.0;  // to seconds
};
std::string point_fields(const FieldTable& t, PointFields& out);

}  // namespace terrastat::io
