// The reference side of the export round trips (docs/export.md): a map file loaded through
// the library's own readers (load_terrain_map / load_trav_map), its grid and every known
// cell's statistics printed straight from the loaded cells — not through tools/export — so
// the checker compares each exported file against the map itself.
//   grid terrain|traversability ORIGIN_X ORIGIN_Y NX NY RESOLUTION_M
//   geodetic SET LATITUDE_DEG LONGITUDE_DEG HEIGHT_M   (SET 1: the file has the map frame's
//                                                       geodetic origin; 0: it has none)
//   cell GX GY V1 V2 ...      (terrain: mean_z sigma n sw; traversability: tau sigma visits)
// Exit 0 after printing, 1 when the file is not a map.
#include <cmath>
#include <cstdio>
#include <string>

#include "core/terrain/map_file.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "hal/storage/file_source.hpp"

namespace {

void print_grid(const char* kind, const terrastat::GridSpec& g,
                const terrastat::MapGeodeticOrigin& geo) {
  std::printf("grid %s %d %d %d %d %.17g\n", kind, g.origin.x, g.origin.y, g.nx, g.ny,
              g.resolution_m);
  std::printf("geodetic %d %.17g %.17g %.17g\n", geo.set ? 1 : 0, geo.latitude_deg,
              geo.longitude_deg, geo.height_m);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fputs("usage: export_dump MAP.tstat\n", stderr);
    return 2;
  }
  const std::string path = argv[1];
  {
    terrastat::hal::FileSource src(path);
    const auto t = terrastat::load_terrain_map(src);
    if (t.map) {
      print_grid("terrain", t.map->grid(), t.geodetic);
      for (std::int32_t y = 0; y < t.map->ny(); ++y) {
        for (std::int32_t x = 0; x < t.map->nx(); ++x) {
          const terrastat::CellIndex g{t.map->origin().x + x, t.map->origin().y + y};
          const terrastat::CellStats* c = t.map->find(g);
          if (c != nullptr && !c->empty()) {
            std::printf("cell %d %d %.17g %.17g %u %.17g\n", g.x, g.y, c->mean(),
                        std::sqrt(c->variance()), c->n, c->sw);
          }
        }
      }
      return 0;
    }
  }
  terrastat::hal::FileSource src(path);
  const auto v = terrastat::load_trav_map(src);
  if (!v.map) {
    std::fprintf(stderr, "export_dump: %s: %s\n", path.c_str(), v.error.c_str());
    return 1;
  }
  const terrastat::GridSpec& grid = v.map->grid();
  print_grid("traversability", grid, v.geodetic);
  for (std::int32_t y = 0; y < grid.ny; ++y) {
    for (std::int32_t x = 0; x < grid.nx; ++x) {
      const terrastat::CellIndex g{grid.origin.x + x, grid.origin.y + y};
      const terrastat::GlobalTravCell* c = v.map->find(g);
      if (c != nullptr && c->known()) {
        std::printf("cell %d %d %.17g %.17g %u\n", g.x, g.y, c->tau, std::sqrt(c->variance),
                    c->visits);
      }
    }
  }
  return 0;
}
