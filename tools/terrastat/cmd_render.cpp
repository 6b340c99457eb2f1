// terrastat render: a saved terrain map file -> elevation and σ PNGs; a traversability map
// file -> its cost PNG; with --compare, several map files of one kind side by side.
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "core/terrain/map_file.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "hal/storage/file_source.hpp"
#include "tools/render/figure.hpp"
#include "tools/render/map_render.hpp"
#include "tools/render/trav_render.hpp"
#include "tools/terrastat/args.hpp"
#include "tools/terrastat/command.hpp"
#include "tools/terrastat/files.hpp"
#include "tools/terrastat/map_images.hpp"
#include "tools/terrastat/report.hpp"

namespace {

namespace cli = terrastat::cli;
namespace render = terrastat::render;

// Map files hold at most kMaxGlobalCells records of 32 bytes plus a header.
constexpr std::uint64_t kMaxMapBytes = 640 * cli::kMiB;
constexpr std::size_t kMaxCompare = 4;
constexpr int kMaxWidthPx = 16384;  // one figure's map raster, either way

constexpr const char* kHelp =
    "usage: terrastat render MAP.tstat --out PREFIX [--px PIXELS_PER_CELL | --px-per-m P |\n"
    "       --width W] [--region X0,Y0,X1,Y1] [--json] [--quiet]\n"
    "       terrastat render --compare MAP.tstat MAP.tstat [MAP.tstat ...] --out PREFIX [...]\n"
    "Writes PREFIX-elevation.png (colour bar in metres) and PREFIX-sigma.png (cell standard\n"
    "deviation) of a terrain map file, or PREFIX-cost.png of a traversability map file. Every\n"
    "image has a title, a colour bar with ticks and units, a legend (unknown is grey), a scale\n"
    "bar and a north arrow.\n"
    "  --px N         pixels per map cell (default 3; need not be whole)\n"
    "  --px-per-m P   pixels per metre instead\n"
    "  --width W      the map raster W pixels wide instead\n"
    "  --region X0,Y0,X1,Y1  only the cells whose centres lie in this map-frame box (metres);\n"
    "                 default: the known cells and a small margin\n"
    "  --compare      2 to 4 map files of one kind side by side, on one colour scale:\n"
    "                 PREFIX-compare.png (terrain: elevation; traversability: cost)\n"
    "Images are written to a temporary file and renamed when complete.\n"
    "Exit 0 success, 1 bad input or failed write, 2 usage error.\n";

struct Loaded {
  std::unique_ptr<terrastat::GlobalTerrainMap> terrain;
  std::unique_ptr<terrastat::GlobalTravMap> trav;
};

// A terrain map file, or else a traversability one; error text names the file.
std::string load(const std::string& path, Loaded& out) {
  if (auto err = cli::check_input(path, kMaxMapBytes, false); !err.empty()) {
    return err;
  }
  terrastat::hal::FileSource src(path);
  if (!src.is_open()) {
    return "cannot open " + path;
  }
  auto terrain = terrastat::load_terrain_map(src);
  if (terrain.map) {
    out.terrain = std::move(terrain.map);
    return {};
  }
  terrastat::hal::FileSource again(path);
  auto trav = terrastat::load_trav_map(again);
  if (trav.map) {
    out.trav = std::move(trav.map);
    return {};
  }
  const bool other_kind = terrain.error.find("another kind") != std::string::npos;
  return path + ": " + (other_kind ? trav.error : terrain.error);
}

bool parse_region(const std::string& text, render::Region& r) {
  double v[4] = {};
  int n = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf,%lf%n", &v[0], &v[1], &v[2], &v[3], &n) != 4 ||
      static_cast<std::size_t>(n) != text.size()) {
    return false;
  }
  r = render::Region{v[0], v[1], v[2], v[3]};
  return r.x1 > r.x0 && r.y1 > r.y0;
}

int read_image_options(cli::Args& a, cli::Report& r, cli::ImageOptions& o) {
  o.px_per_cell = a.number_in("--px", 3.0, 0.05, 64.0);
  if (a.value("--px-per-m")) {
    o.px_per_m = a.number_in("--px-per-m", 10.0, 0.05, 400.0);
  }
  if (a.value("--width")) {
    o.width_px = static_cast<int>(a.integer_in("--width", 600, 16, kMaxWidthPx));
  }
  const int scales = (a.value("--px") ? 1 : 0) + (o.px_per_m ? 1 : 0) + (o.width_px ? 1 : 0);
  if (scales > 1) {
    a.error("--px, --px-per-m and --width each set the scale: give one");
  }
  if (const auto region = a.value("--region")) {
    if (!parse_region(*region, o.region.emplace())) {
      a.error("option --region expects X0,Y0,X1,Y1 in metres with X0 < X1 and Y0 < Y1, got '" +
              *region + "'");
    }
  }
  if (!a.value("--out")) {
    a.error("option --out PREFIX is required");
  }
  return a.ok() ? cli::kOk : r.usage("%s", a.error().c_str());
}

// Pixels per cell of the chosen scale (as map_images.cpp applies it).
double px_per_cell(const cli::ImageOptions& o, int nx, double resolution_m) {
  if (o.width_px) {
    return static_cast<double>(*o.width_px) / nx;
  }
  return o.px_per_m ? *o.px_per_m * resolution_m : o.px_per_cell;
}

// The map raster must stay within kMaxWidthPx both ways at the chosen scale.
std::string check_size(int nx, int ny, double resolution_m, const cli::ImageOptions& o) {
  const double ppc = px_per_cell(o, nx, resolution_m);
  if (nx * ppc > kMaxWidthPx || ny * ppc > kMaxWidthPx) {
    return "the image would be over " + std::to_string(kMaxWidthPx) +
           " pixels across: choose a smaller scale or a --region";
  }
  return {};
}

void raster_fields(cli::Report& r, int nx, int ny, double resolution_m,
                   const cli::ImageOptions& o) {
  const double ppc = px_per_cell(o, nx, resolution_m);
  r.field("map_width_px", render::raster_size(nx, ppc));
  r.field("map_height_px", render::raster_size(ny, ppc));
}

int render_one(cli::Report& r, const std::string& path, const std::string& prefix,
               cli::ImageOptions& o) {
  Loaded m;
  r.field("file", path);
  if (auto err = load(path, m); !err.empty()) {
    return r.fail(cli::kFailed, "%s", err.c_str());
  }
  o.caption = cli::make_caption(path, std::nullopt, "");
  o.caption.config.clear();
  if (m.terrain) {
    const auto crop = o.region ? render::region_crop(m.terrain->grid(), *o.region)
                               : std::optional(render::known_extent(*m.terrain, 5));
    if (!crop) {
      return r.fail(cli::kFailed, "--region: the region lies outside the map");
    }
    if (auto err = check_size(crop->nx, crop->ny, m.terrain->resolution(), o); !err.empty()) {
      return r.fail(cli::kFailed, "%s", err.c_str());
    }
    if (auto err = cli::write_terrain_images(*m.terrain, prefix, o, &r); !err.empty()) {
      return r.fail(cli::kFailed, "%s", err.c_str());
    }
    r.field("kind", "terrain");
    r.field("cells_x", static_cast<std::int64_t>(crop->nx));
    r.field("cells_y", static_cast<std::int64_t>(crop->ny));
    raster_fields(r, crop->nx, crop->ny, m.terrain->resolution(), o);
    return cli::kOk;
  }
  const auto crop = o.region ? render::region_crop(m.trav->grid(), *o.region)
                             : std::optional(render::known_extent(*m.trav, 4));
  if (!crop) {
    return r.fail(cli::kFailed, "--region: the region lies outside the map");
  }
  if (auto err = check_size(crop->nx, crop->ny, m.trav->grid().resolution_m, o); !err.empty()) {
    return r.fail(cli::kFailed, "%s", err.c_str());
  }
  if (auto err = cli::write_global_trav_image(*m.trav, prefix + "-cost.png", o, &r); !err.empty()) {
    return r.fail(cli::kFailed, "%s", err.c_str());
  }
  r.field("kind", "traversability");
  r.field("cells_x", static_cast<std::int64_t>(crop->nx));
  r.field("cells_y", static_cast<std::int64_t>(crop->ny));
  raster_fields(r, crop->nx, crop->ny, m.trav->grid().resolution_m, o);
  return cli::kOk;
}

// One panel per terrain map, all on the robust range of every file's known cells together.
std::string terrain_panels(const std::vector<std::string>& paths, const std::vector<Loaded>& maps,
                           const cli::ImageOptions& o, std::vector<render::Image>& panels) {
  std::vector<render::Field> fields;
  render::Field all;
  for (std::size_t i = 0; i < maps.size(); ++i) {
    const auto& m = *maps[i].terrain;
    const auto crop = o.region ? render::region_crop(m.grid(), *o.region)
                               : std::optional(render::known_extent(m, 5));
    if (!crop) {
      return "--region: the region lies outside " + paths[i];
    }
    if (auto err = check_size(crop->nx, crop->ny, m.resolution(), o); !err.empty()) {
      return err;
    }
    fields.push_back(render::elevation_field(m, *crop));
    all.v.insert(all.v.end(), fields.back().v.begin(), fields.back().v.end());
  }
  const auto [lo, hi] = render::robust_range(all);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const auto& f = fields[i];
    const double ppc = px_per_cell(o, f.nx, f.cell_m);
    render::FigureSpec spec;
    spec.title = {"Terrain elevation", "input: " + cli::make_caption(paths[i], {}, "").input};
    spec.scale = render::ColourScale{&render::viridis, lo, hi, "elevation", "m"};
    spec.legend = {render::Swatch{render::kUnknown, "unknown (no data)"}};
    spec.m_per_px = f.cell_m / ppc;
    panels.push_back(
        render::compose_figure(render::field_raster(f, &render::viridis, ppc, lo, hi), spec));
  }
  return {};
}

std::string trav_panels(const std::vector<std::string>& paths, const std::vector<Loaded>& maps,
                        const cli::ImageOptions& o, std::vector<render::Image>& panels) {
  for (std::size_t i = 0; i < maps.size(); ++i) {
    const auto& m = *maps[i].trav;
    const double res = m.grid().resolution_m;
    const auto crop = o.region ? render::region_crop(m.grid(), *o.region)
                               : std::optional(render::known_extent(m, 4));
    if (!crop) {
      return "--region: the region lies outside " + paths[i];
    }
    if (auto err = check_size(crop->nx, crop->ny, res, o); !err.empty()) {
      return err;
    }
    const double ppc = px_per_cell(o, crop->nx, res);
    const auto spec = render::cost_spec(
        {"Traversability cost", "input: " + cli::make_caption(paths[i], {}, "").input}, res / ppc);
    panels.push_back(render::compose_figure(render::render_global_cost(m, ppc, crop), spec));
  }
  return {};
}

int render_compare(cli::Report& r, const std::vector<std::string>& paths, const std::string& prefix,
                   const cli::ImageOptions& o) {
  std::vector<Loaded> maps(paths.size());
  for (std::size_t i = 0; i < paths.size(); ++i) {
    if (auto err = load(paths[i], maps[i]); !err.empty()) {
      return r.fail(cli::kFailed, "%s", err.c_str());
    }
    if ((maps[i].terrain != nullptr) != (maps[0].terrain != nullptr)) {
      return r.fail(cli::kFailed, "--compare: %s and %s are maps of different kinds",
                    paths[0].c_str(), paths[i].c_str());
    }
  }
  std::vector<render::Image> panels;
  const std::string err = maps[0].terrain ? terrain_panels(paths, maps, o, panels)
                                          : trav_panels(paths, maps, o, panels);
  if (!err.empty()) {
    return r.fail(cli::kFailed, "%s", err.c_str());
  }
  const std::string out = prefix + "-compare.png";
  if (auto werr = cli::write_png_atomic(render::side_by_side(panels), out); !werr.empty()) {
    return r.fail(cli::kFailed, "%s", werr.c_str());
  }
  r.say("render: wrote %s (%zu maps side by side)\n", out.c_str(), paths.size());
  r.field("kind", maps[0].terrain ? "terrain" : "traversability");
  r.field("maps", static_cast<std::uint64_t>(paths.size()));
  return cli::kOk;
}

int run(cli::Args& a, cli::Report& r) {
  cli::ImageOptions o;
  if (const int rc = read_image_options(a, r, o); rc != cli::kOk) {
    return rc;
  }
  const std::string prefix = *a.value("--out");
  const auto& files = a.positional();
  if (a.flag("--compare")) {
    if (files.size() < 2 || files.size() > kMaxCompare) {
      return r.usage("--compare needs 2 to %zu MAP files, got %zu", kMaxCompare, files.size());
    }
    return render_compare(r, files, prefix, o);
  }
  if (files.size() != 1) {
    return r.usage("needs exactly one MAP file, got %zu arguments", files.size());
  }
  return render_one(r, files[0], prefix, o);
}

int run_render(std::span<const std::string_view> argv) {
  cli::Args a(argv, {"--out", "--px", "--px-per-m", "--width", "--region"}, {"--compare"});
  cli::Report r("render", a.json(), a.quiet());
  if (a.help()) {
    std::fputs(kHelp, stdout);
    return cli::kOk;
  }
  return r.finish(run(a, r));
}

}  // namespace

TERRASTAT_COMMAND(render, "render a saved terrain or traversability map file as PNG", run_render)
