// terrastat export: a saved terrain or traversability map file -> per-cell CSV, PCD and PLY
// point clouds of the cell centres, and a GeoTIFF with one band per layer (docs/export.md).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/terrain/map_file.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "core/trav/grid/trav_config.hpp"
#include "hal/storage/file_source.hpp"
#include "tools/export/map_table.hpp"
#include "tools/export/point_export.hpp"
#include "tools/terrastat/args.hpp"
#include "tools/terrastat/command.hpp"
#include "tools/terrastat/files.hpp"
#include "tools/terrastat/report.hpp"
#if TERRASTAT_HAVE_GEOTIFF
#include "tools/export/geotiff_export.hpp"
#endif

namespace {

namespace cli = terrastat::cli;
namespace ex = terrastat::exporter;

// Map files hold at most kMaxGlobalCells records of 32 bytes plus a header (docs/cli.md).
constexpr std::uint64_t kMaxMapBytes = 640 * cli::kMiB;

constexpr const char* kHelp =
    "usage: terrastat export MAP.tstat --out PREFIX [--format csv,pcd,ply,tif]\n"
    "                        [--confidence C] [--json] [--quiet]\n"
    "Exports a terrain map file (mean_z_m, sigma_m, returns, sum_w) or a traversability\n"
    "map file (p_obstacle, sigma_m, visits, cost, trinary at confidence C, 0.95 by default)\n"
    "as PREFIX.csv (one row per known cell: centre x_m,y_m, cell index, the layers),\n"
    "PREFIX.pcd and PREFIX.ply (binary float32 points at the cell centres, z = mean\n"
    "elevation or 0) and PREFIX.tif (GeoTIFF, one float32 band per layer, NaN nodata, the\n"
    "map frame's origin and cell size; its CRS is transverse Mercator on WGS 84 about the\n"
    "map origin when the map file has the map frame's geodetic origin, from an INS, else\n"
    "a local metric one). --format picks some (default: all). Every file is written to a\n"
    "temporary and renamed only when all are complete.\n"
    "Exit 0 success, 1 bad input or failed write, 2 usage error.\n";

enum class Format { kCsv, kPcd, kPly, kTif };

struct Target {
  Format format;
  const char* ext;
};

constexpr Target kTargets[] = {
    {Format::kCsv, "csv"}, {Format::kPcd, "pcd"}, {Format::kPly, "ply"}, {Format::kTif, "tif"}};

// "csv,ply" -> the targets, in the list's order; false on an unknown or repeated name.
bool parse_formats(const std::string& list, std::vector<Target>& out, std::string& bad) {
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = list.find(',', start);
    const std::string name =
        list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    bool found = false;
    for (const auto& t : kTargets) {
      if (name == t.ext) {
        for (const auto& have : out) {
          if (have.format == t.format) {
            bad = name + " (given twice)";
            return false;
          }
        }
        out.push_back(t);
        found = true;
      }
    }
    if (!found) {
      bad = name.empty() ? std::string("an empty name") : name;
      return false;
    }
    if (comma == std::string::npos) {
      break;
    }
    start = comma + 1;
  }
  return true;
}

// An OutputFile as the exporters' ByteSink; the file records why a write failed.
class OutputSink final : public terrastat::ByteSink {
 public:
  explicit OutputSink(cli::OutputFile& file) : file_(file) {}
  bool write(std::span<const std::byte> data) noexcept override {
    try {
      file_.write(data);
    } catch (...) {  // the buffer's growth; the output is discarded by the caller
      return false;
    }
    return file_.ok();
  }

 private:
  cli::OutputFile& file_;
};

// One export into `file`; empty on success, else the reason.
std::string export_one(const ex::MapTable& table, const terrastat::MapGeodeticOrigin& geodetic,
                       Format f, cli::OutputFile& file) {
  OutputSink sink(file);
  bool ok = false;
  switch (f) {
    case Format::kCsv:
      ok = ex::write_csv(table, sink);
      break;
    case Format::kPcd:
      ok = ex::write_pcd(table, sink);
      break;
    case Format::kPly:
      ok = ex::write_ply(table, sink);
      break;
    case Format::kTif: {
#if TERRASTAT_HAVE_GEOTIFF
      const std::string err = ex::write_geotiff(table, sink, geodetic);
      if (!err.empty()) {
        return file.ok() ? file.path() + ": " + err : file.error();
      }
      ok = true;
#else
      (void)geodetic;
#endif
      break;
    }
  }
  if (!ok || !file.ok()) {
    return file.ok() ? "writing " + file.path() + " failed" : file.error();
  }
  return {};
}

// The map file as a terrain map, else as a traversability map; refused with the reader's
// reason (the terrain reader's, unless the file is a map of another kind).
struct LoadedMap {
  terrastat::TerrainMapLoad terrain;
  terrastat::TravMapLoad trav;
  std::string error;
};

LoadedMap load_map(const std::string& path) {
  LoadedMap m;
  {
    terrastat::hal::FileSource src(path);
    if (!src.is_open()) {
      m.error = "cannot open " + path;
      return m;
    }
    m.terrain = terrastat::load_terrain_map(src);
  }
  if (m.terrain.map) {
    return m;
  }
  terrastat::hal::FileSource src(path);
  m.trav = terrastat::load_trav_map(src);
  if (!m.trav.map) {
    const bool other_kind = m.terrain.error.find("another kind") != std::string::npos;
    m.error = path + ": " + (other_kind ? m.trav.error : m.terrain.error);
  }
  return m;
}

struct Options {
  std::vector<Target> targets;
  double confidence = 0.95;
};

// The command line as options; a usage or build error has been reported when it returns a
// code other than kOk.
int parse_options(cli::Args& a, cli::Report& r, Options& o) {
  o.confidence = a.number_in("--confidence", terrastat::TravConfig{}.confidence, 0.5, 0.999999);
  if (!a.value("--out")) {
    a.error("option --out PREFIX is required");
  }
  std::string bad;
  if (a.ok() && !parse_formats(a.value_or("--format", "csv,pcd,ply,tif"), o.targets, bad)) {
    a.error("option --format: unknown format " + bad + " (csv, pcd, ply, tif)");
  }
  if (!a.ok()) {
    return r.usage("%s", a.error().c_str());
  }
  if (a.positional().size() != 1) {
    return r.usage("needs exactly one MAP file, got %zu arguments", a.positional().size());
  }
#if !TERRASTAT_HAVE_GEOTIFF
  for (auto it = o.targets.begin(); it != o.targets.end(); ++it) {
    if (it->format == Format::kTif) {
      if (a.value("--format")) {
        return r.fail(cli::kFailed,
                      "this build has no GeoTIFF support (libgeotiff-dev, libtiff-dev)");
      }
      r.warn("no GeoTIFF written: this build has no GeoTIFF support (libgeotiff-dev)");
      o.targets.erase(it);
      break;
    }
  }
#endif
  return cli::kOk;
}

void report_table(cli::Report& r, const ex::MapTable& table,
                  const terrastat::MapGeodeticOrigin& geodetic) {
  const std::size_t known = table.known_cells();
  const char* kind = table.is_terrain() ? "terrain" : "traversability";
  r.say("export: %s map, %d x %d cells of %.3g m, %zu known\n", kind, table.grid().nx,
        table.grid().ny, table.grid().resolution_m, known);
  r.field("kind", kind);
  r.field("cells_x", static_cast<std::int64_t>(table.grid().nx));
  r.field("cells_y", static_cast<std::int64_t>(table.grid().ny));
  r.field("resolution_m", table.grid().resolution_m);
  r.field("known_cells", static_cast<std::uint64_t>(known));
  r.field("geodetic_origin", geodetic.set);
  if (geodetic.set) {
    r.say(
        "export: map origin at %.9f, %.9f deg, %.3f m (WGS 84): the GeoTIFF is transverse "
        "Mercator about it\n",
        geodetic.latitude_deg, geodetic.longitude_deg, geodetic.height_m);
    r.field("origin_latitude_deg", geodetic.latitude_deg);
    r.field("origin_longitude_deg", geodetic.longitude_deg);
    r.field("origin_height_m", geodetic.height_m);
  } else {
    r.say("export: no geodetic origin in the map file: the GeoTIFF's CRS is local (metres)\n");
  }
}

int run(cli::Args& a, cli::Report& r) {
  Options o;
  if (const int rc = parse_options(a, r, o); rc != cli::kOk) {
    return rc;
  }
  const std::string& path = a.positional()[0];
  const std::string prefix = *a.value("--out");
  r.field("file", path);
  if (auto err = cli::check_input(path, kMaxMapBytes, false); !err.empty()) {
    return r.fail(cli::kFailed, "%s", err.c_str());
  }
  // Every output is opened (its temporary created) before the map is read.
  std::vector<std::unique_ptr<cli::OutputFile>> files;
  for (const auto& t : o.targets) {
    files.push_back(std::make_unique<cli::OutputFile>(prefix + "." + t.ext));
    if (!files.back()->ok()) {
      return r.fail(cli::kFailed, "%s", files.back()->error().c_str());
    }
  }
  const LoadedMap m = load_map(path);
  if (!m.error.empty()) {
    return r.fail(cli::kFailed, "%s", m.error.c_str());
  }
  const ex::MapTable table =
      m.terrain.map ? ex::MapTable(*m.terrain.map) : ex::MapTable(*m.trav.map, o.confidence);
  const terrastat::MapGeodeticOrigin geodetic =
      m.terrain.map ? m.terrain.geodetic : m.trav.geodetic;
  for (std::size_t k = 0; k < o.targets.size(); ++k) {
    if (auto err = export_one(table, geodetic, o.targets[k].format, *files[k]); !err.empty()) {
      return r.fail(cli::kFailed, "%s", err.c_str());
    }
  }
  // Renamed only once every file is complete: a failure above leaves no output at all.
  for (auto& f : files) {
    if (auto err = f->commit(); !err.empty()) {
      return r.fail(cli::kFailed, "%s", err.c_str());
    }
    r.say("export: wrote %s\n", f->path().c_str());
  }
  report_table(r, table, geodetic);
  return cli::kOk;
}

int run_export(std::span<const std::string_view> argv) {
  cli::Args a(argv, {"--out", "--format", "--confidence"}, {});
  cli::Report r("export", a.json(), a.quiet());
  if (a.help()) {
    std::fputs(kHelp, stdout);
    return cli::kOk;
  }
  return r.finish(run(a, r));
}

}  // namespace

TERRASTAT_COMMAND(export, "export a map file as CSV, PCD/PLY points and GeoTIFF", run_export)
