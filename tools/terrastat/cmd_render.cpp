// terrastat render: a saved terrain map file -> elevation and σ PNGs; a traversability map
// file -> its cost PNG.
#include <cstdio>

#include "core/terrain/map_file.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "hal/storage/file_source.hpp"
#include "tools/render/trav_render.hpp"
#include "tools/terrastat/args.hpp"
#include "tools/terrastat/command.hpp"
#include "tools/terrastat/files.hpp"
#include "tools/terrastat/map_images.hpp"
#include "tools/terrastat/report.hpp"

namespace {

namespace cli = terrastat::cli;

// Map files hold at most kMaxGlobalCells records of 32 bytes plus a header.
constexpr std::uint64_t kMaxMapBytes = 640 * cli::kMiB;

constexpr const char* kHelp =
    "usage: terrastat render MAP.tstat --out PREFIX [--px PIXELS_PER_CELL] [--json] [--quiet]\n"
    "Writes PREFIX-elevation.png (viridis, colour bar in metres, scale bar) and\n"
    "PREFIX-sigma.png (cell standard deviation) of a terrain map file, or PREFIX-cost.png of\n"
    "a traversability map file; unknown cells are grey. Images are written to a temporary\n"
    "file and renamed when complete.\n"
    "Exit 0 success, 1 bad input or failed write, 2 usage error.\n";

// A file that is not a terrain map may be a traversability map; anything else is refused
// with the terrain reader's reason.
int render_trav_file(cli::Report& r, const std::string& path, const std::string& prefix, int px,
                     const std::string& terrain_error) {
  terrastat::hal::FileSource src(path);
  const auto trav = terrastat::load_trav_map(src);
  if (!trav.map) {
    const bool other_kind = terrain_error.find("another kind") != std::string::npos;
    return r.fail(cli::kFailed, "%s: %s", path.c_str(),
                  other_kind ? trav.error.c_str() : terrain_error.c_str());
  }
  const std::string out = prefix + "-cost.png";
  const auto err = cli::write_png_atomic(terrastat::render::render_global_cost(*trav.map, px), out);
  if (!err.empty()) {
    return r.fail(cli::kFailed, "%s", err.c_str());
  }
  r.say("render: wrote %s\n", out.c_str());
  r.field("kind", "traversability");
  r.field("cells_x", static_cast<std::int64_t>(trav.map->grid().nx));
  r.field("cells_y", static_cast<std::int64_t>(trav.map->grid().ny));
  return cli::kOk;
}

int run(cli::Args& a, cli::Report& r) {
  const auto px = static_cast<int>(a.integer_in("--px", 3, 1, 32));
  if (!a.value("--out")) {
    a.error("option --out PREFIX is required");
  }
  if (!a.ok()) {
    return r.usage("%s", a.error().c_str());
  }
  if (a.positional().size() != 1) {
    return r.usage("needs exactly one MAP file, got %zu arguments", a.positional().size());
  }
  const std::string& path = a.positional()[0];
  const std::string prefix = *a.value("--out");
  if (auto err = cli::check_input(path, kMaxMapBytes, false); !err.empty()) {
    return r.fail(cli::kFailed, "%s", err.c_str());
  }
  terrastat::hal::FileSource src(path);
  if (!src.is_open()) {
    return r.fail(cli::kFailed, "cannot open %s", path.c_str());
  }
  const auto loaded = terrastat::load_terrain_map(src);
  r.field("file", path);
  if (!loaded.map) {
    return render_trav_file(r, path, prefix, px, loaded.error);
  }
  if (auto err = cli::write_terrain_images(*loaded.map, prefix, px, &r); !err.empty()) {
    return r.fail(cli::kFailed, "%s", err.c_str());
  }
  r.field("kind", "terrain");
  r.field("cells_x", static_cast<std::int64_t>(loaded.map->nx()));
  r.field("cells_y", static_cast<std::int64_t>(loaded.map->ny()));
  return cli::kOk;
}

int run_render(std::span<const std::string_view> argv) {
  cli::Args a(argv, {"--out", "--px"}, {});
  cli::Report r("render", a.json(), a.quiet());
  if (a.help()) {
    std::fputs(kHelp, stdout);
    return cli::kOk;
  }
  return r.finish(run(a, r));
}

}  // namespace

TERRASTAT_COMMAND(render, "render a saved terrain or traversability map file as PNG", run_render)
