#include "tools/io/field_table.hpp"

#include <bit>
#include <cstring>

namespace terrastat::io {

bool FieldTable::add(Field f) {
  const bool int_ok = f.size == 1 || f.size == 2 || f.size == 4 || f.size == 8;
  const bool float_ok = f.size == 4 || f.size == 8;
  if ((f.kind == ScalarKind::kFloat ? !float_ok : !int_ok) || f.count == 0 || f.count > 4096) {
    return false;
  }
  f.offset = record_bytes;
  f.token = tokens;
  record_bytes += f.size * f.count;
  tokens += f.count;
  fields.push_back(std::move(f));
  return true;
}

std::optional<std::size_t> FieldTable::find(std::string_view name) const {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].name == name) {
      return i;
    }
  }
  return std::nullopt;
}

namespace {

static_assert(std::endian::native == std::endian::little,
              "binary records are read in the host's order: little-endian only");

template <class T>
double load(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<double>(v);
}

}  // namespace

double binary_value(const Field& f, const char* record) {
  const char* p = record + f.offset;
  switch (f.kind) {
    case ScalarKind::kFloat:
      return f.size == 4 ? load<float>(p) : load<double>(p);
    case ScalarKind::kSigned:
      switch (f.size) {
        case 1:
          return load<std::int8_t>(p);
        case 2:
          return load<std::int16_t>(p);
        case 4:
          return load<std::int32_t>(p);
        default:
          return load<std::int64_t>(p);
      }
    case ScalarKind::kUnsigned:
      switch (f.size) {
        case 1:
          return load<std::uint8_t>(p);
        case 2:
          return load<std::uint16_t>(p);
        case 4:
          return load<std::uint32_t>(p);
        default:
          return load<std::uint64_t>(p);
      }
  }
  return 0.0;
}

std::string point_fields(const FieldTable& t, PointFields& out) {
  const auto x = t.find("x");
  const auto y = t.find("y");
  const auto z = t.find("z");
  if (!x || !y || !z) {
    return "no x, y, z fields";
  }
  for (const auto i : {*x, *y, *z}) {
    if (t.fields[i].kind != ScalarKind::kFloat) {
      return "field " + t.fields[i].name + " is not floating point";
    }
  }
  out.x = *x;
  out.y = *y;
  out.z = *z;
  out.intensity = t.find("intensity");
  out.time = std::nullopt;
  if (const auto s = t.find("time")) {
    if (t.fields[*s].kind != ScalarKind::kFloat) {
      return "field time must be floating point (seconds)";
    }
    out.time = s;
    out.time_scale = 1.0;
  } else if (const auto ns = t.find("t")) {
    if (t.fields[*ns].kind != ScalarKind::kUnsigned) {
      return "field t must be unsigned (nanoseconds)";
    }
    out.time = ns;
    out.time_scale = 1e-9;
  }
  return {};
}

}  // namespace terrastat::io
