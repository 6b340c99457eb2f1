// terrastat render: a saved terrain map file -> elevation and σ PNGs.
#include <cstdio>

#include "core/terrain/map_file.hpp"
#include "core/trav/global_trav_map.hpp"
#include "hal/storage/file_source.hpp"
#include "tools/render/png_writer.hpp"
#include "tools/render/trav_render.hpp"
#include "tools/terrastat/args.hpp"
#include "tools/terrastat/command.hpp"
#include "tools/terrastat/map_images.hpp"

namespace {

// A file that is not a terrain map may be a traversability map; anything else is refused
// with the terrain reader's reason.
int render_trav_file(const std::string& path, const std::string& prefix, int px,
                     const std::string& terrain_error) {
  terrastat::hal::FileSource src(path);
  const auto trav = terrastat::load_trav_map(src);
  if (!trav.map) {
    const bool other_kind = terrain_error.find("another kind") != std::string::npos;
    std::fprintf(stderr, "render: %s: %s\n", path.c_str(),
                 other_kind ? trav.error.c_str() : terrain_error.c_str());
    return 1;
  }
  const std::string out = prefix + "-cost.png";
  const auto err =
      terrastat::render::write_png(terrastat::render::render_global_cost(*trav.map, px), out);
  if (!err.empty()) {
    std::fprintf(stderr, "render: %s\n", err.c_str());
    return 1;
  }
  std::printf("render: wrote %s\n", out.c_str());
  return 0;
}

int run_render(std::span<const std::string_view> argv) {
  terrastat::cli::Args a(argv, {"--out", "--px"}, {"--help"});
  if (a.flag("--help") || a.positional().size() != 1) {
    std::puts(
        "usage: terrastat render MAP.tstat --out PREFIX [--px PIXELS_PER_CELL]\n"
        "A terrain map file: writes PREFIX-elevation.png (viridis, colour bar in metres,\n"
        "scale bar) and PREFIX-sigma.png (cell standard deviation). A traversability map\n"
        "file (e.g. replay's traversability.tstat): writes PREFIX-cost.png (P(O)).\n"
        "Unknown cells are grey.");
    return a.flag("--help") ? 0 : 2;
  }
  const double px = a.number_or("--px", 3);
  if (!a.ok() || px < 1 || px > 32) {
    std::fprintf(stderr, "render: %s\n", a.ok() ? "--px must be 1..32" : a.error().c_str());
    return 2;
  }
  const std::string& path = a.positional()[0];
  terrastat::hal::FileSource src(path);
  if (!src.is_open()) {
    std::fprintf(stderr, "render: cannot open %s\n", path.c_str());
    return 1;
  }
  const auto loaded = terrastat::load_terrain_map(src);
  if (!loaded.map) {
    return render_trav_file(path, a.value_or("--out", "map"), static_cast<int>(px), loaded.error);
  }
  const auto err = terrastat::cli::write_terrain_images(*loaded.map, a.value_or("--out", "map"),
                                                        static_cast<int>(px));
  if (!err.empty()) {
    std::fprintf(stderr, "render: %s\n", err.c_str());
    return 1;
  }
  return 0;
}

}  // namespace

TERRASTAT_COMMAND(render, "render a saved terrain or traversability map file as PNG", run_render)
