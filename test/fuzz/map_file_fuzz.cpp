// libFuzzer target for the map file readers (terrain and traversability): arbitrary bytes
// give a map or an error; a map that loads must save again (what was accepted is
// representable).
#include <cstdint>
#include <span>
#include <vector>

#include "core/terrain/map_file.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "test/fuzz/fuzz_support.hpp"

namespace {

class NullSink final : public terrastat::ByteSink {
 public:
  bool write(std::span<const std::byte> data) noexcept override {
    bytes += data.size();
    return true;
  }
  std::size_t bytes = 0;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> in(data, size);
  {
    terrastat::fuzz::SpanSource src(in);
    const auto t = terrastat::load_terrain_map(src);
    terrastat::fuzz::require(t.map != nullptr || !t.error.empty());
    if (t.map) {
      NullSink sink;
      terrastat::fuzz::require(terrastat::save_terrain_map(*t.map, sink));
    }
  }
  terrastat::fuzz::SpanSource src(in);
  const auto g = terrastat::load_trav_map(src);
  terrastat::fuzz::require(g.map != nullptr || !g.error.empty());
  if (g.map) {
    NullSink sink;
    terrastat::fuzz::require(terrastat::save_trav_map(*g.map, sink));
  }
  return 0;
}
