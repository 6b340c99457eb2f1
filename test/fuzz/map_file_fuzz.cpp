// libFuzzer target for the map file readers (terrain and traversability, format versions 1
// and 2): arbitrary bytes give a map or an error; a map that loads must save again (what
// was accepted is representable) with its geodetic origin, which must be a valid one (set
// within range, or unset and zero), and the saved file must load back with the same origin
// and the same grid.
#include <cstdint>
#include <span>
#include <vector>

#include "core/terrain/map_file.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "test/fuzz/fuzz_support.hpp"

namespace {

class VectorSink final : public terrastat::ByteSink {
 public:
  bool write(std::span<const std::byte> data) noexcept override {
    bytes.insert(bytes.end(), data.begin(), data.end());
    return true;
  }
  std::vector<std::byte> bytes;
};

std::span<const std::uint8_t> as_u8(const std::vector<std::byte>& b) {
  return {reinterpret_cast<const std::uint8_t*>(b.data()), b.size()};
}

// The invariants for one loaded map; `save` writes it with an origin, `load` reads it back.
template <class Load, class Save, class Reload>
void check(const Load& loaded, Save save, Reload reload) {
  terrastat::fuzz::require(loaded.map != nullptr || !loaded.error.empty());
  if (!loaded.map) {
    return;
  }
  terrastat::fuzz::require(terrastat::valid_geodetic_origin(loaded.geodetic));
  terrastat::fuzz::require(loaded.version == 1 || loaded.version == 2);
  VectorSink sink;
  terrastat::fuzz::require(save(*loaded.map, sink, loaded.geodetic));
  terrastat::fuzz::SpanSource again(as_u8(sink.bytes));
  const auto back = reload(again);
  terrastat::fuzz::require(back.map != nullptr && back.geodetic == loaded.geodetic &&
                           back.version == terrastat::kMapFormatVersion &&
                           back.map->grid().nx == loaded.map->grid().nx &&
                           back.map->grid().ny == loaded.map->grid().ny);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> in(data, size);
  {
    terrastat::fuzz::SpanSource src(in);
    check(
        terrastat::load_terrain_map(src),
        [](const auto& m, auto& s, const auto& g) { return terrastat::save_terrain_map(m, s, g); },
        [](auto& s) { return terrastat::load_terrain_map(s); });
  }
  terrastat::fuzz::SpanSource src(in);
  check(
      terrastat::load_trav_map(src),
      [](const auto& m, auto& s, const auto& g) { return terrastat::save_trav_map(m, s, g); },
      [](auto& s) { return terrastat::load_trav_map(s); });
  return 0;
}
