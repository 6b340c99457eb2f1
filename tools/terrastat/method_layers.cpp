#include "tools/terrastat/method_layers.hpp"

#include <cstdio>

#include "core/trav/baselines/gestalt.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "core/trav/grid/trav_grid.hpp"
#include "hal/storage/atomic_file.hpp"
#include "tools/terrastat/map_images.hpp"
#include "tools/terrastat/report.hpp"

namespace terrastat::cli {

std::vector<MethodLayer> method_layers(const sim::ReplayResult& r, const TravConfig& trav) {
  std::vector<MethodLayer> out;
  if (!r.final_terrain) {
    return out;
  }
  const TerrainMap& terrain = *r.final_terrain;
  for (const TravMethod m : {trav.method, trav.method == TravMethod::kPaper ? TravMethod::kFineStep
                                                                            : TravMethod::kPaper}) {
    TravConfig c = trav;
    c.method = m;
    TravGrid grid(terrain, c);
    grid.recompute_all(terrain, nullptr);
    out.push_back(
        {method_name(m), std::string("Probabilistic (") + method_name(m) + ")", grid.layer()});
  }
  GestaltConfig g;
  g.dz_max_m = trav.dz_max_m;
  GestaltAnalysis gestalt(terrain, g);
  gestalt.run(terrain);
  out.push_back({"gestalt", "GESTALT (step > dz_max, no data quality)", gestalt.layer()});
  if (r.stanley_layer) {
    char what[96];
    std::snprintf(what, sizeof what, "Stanley (point pairs > %.2g m, returns of the last %.3g s)",
                  r.stanley_config.delta_m, r.stanley_config.max_age_s);
    out.push_back({"stanley", what, *r.stanley_layer});
  }
  return out;
}

std::string write_method_maps(const sim::ReplayResult& r, const TravConfig& trav,
                              const std::string& dir, Report* report) {
  for (const MethodLayer& m : method_layers(r, trav)) {
    const RingWindow& w = m.layer.window();
    GlobalTravMap map(GridSpec{w.origin(), w.nx(), w.ny(), m.layer.resolution()});
    for (std::int32_t y = 0; y < w.ny(); ++y) {
      for (std::int32_t x = 0; x < w.nx(); ++x) {
        const CellIndex g{w.origin().x + x, w.origin().y + y};
        const TravCell* c = m.layer.find(g);
        if (c != nullptr && c->known()) {
          map.absorb(g, *c);
        }
      }
    }
    const std::string path = dir + "/trav-" + m.name + ".tstat";
    hal::AtomicFileSink sink(path);
    if (!save_trav_map(map, sink, r.geodetic) || !sink.commit()) {
      return "saving " + path + " failed: " + sink.error();
    }
    if (report != nullptr) {
      report->say("wrote %s (%s, %llu cells)\n", path.c_str(), m.title.c_str(),
                  static_cast<unsigned long long>(map.fused()));
    }
  }
  return {};
}

}  // namespace terrastat::cli
