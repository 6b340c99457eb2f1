#include "tools/terrastat/map_images.hpp"

#include <cstdio>

#include "tools/render/colormap.hpp"
#include "tools/render/map_render.hpp"
#include "tools/render/trav_render.hpp"
#include "tools/terrastat/files.hpp"
#include "tools/terrastat/report.hpp"

namespace terrastat::cli {

namespace {

struct Layer {
  const char* name = "";
  render::Field field;
  render::ColourMap cmap = nullptr;
};

void wrote(Report* report, const std::string& what) {
  if (report != nullptr) {
    report->say("render: wrote %s\n", what.c_str());
  } else {
    std::printf("render: wrote %s\n", what.c_str());
  }
}

}  // namespace

std::string write_terrain_images(const GlobalTerrainMap& map, const std::string& prefix, int px,
                                 Report* report) {
  const auto crop = render::known_extent(map, 5);
  const Layer layers[] = {{"elevation", render::elevation_field(map, crop), &render::viridis},
                          {"sigma", render::sigma_field(map, crop), &render::inferno}};
  for (const Layer& l : layers) {
    const std::string path = prefix + "-" + l.name + ".png";
    if (auto err = write_png_atomic(render::render_field(l.field, l.cmap, px), path);
        !err.empty()) {
      return err;
    }
    wrote(report,
          path + " (" + std::to_string(crop.nx) + " x " + std::to_string(crop.ny) + " cells)");
  }
  return {};
}

std::string write_trav_images(const sim::ReplayResult& r, const TravConfig& trav,
                              const std::string& prefix, int px, Report* report) {
  if (!r.final_layer) {
    return "no traversability layer to render";
  }
  const TravLayer& layer = *r.final_layer;
  render::Image trinary = render::render_trinary(layer, trav.confidence, px);
  render::draw_rollover(trinary, layer, px, r.path, r.roll);
  const std::pair<const char*, render::Image> images[] = {
      {"trinary", std::move(trinary)},
      {"cost", render::render_cost(layer, px)},
      {"hybrid", render::render_hybrid(layer, trav.p_max, px)},
      {"global", render::render_global_cost(*r.global_trav, 2)},
  };
  for (const auto& [name, img] : images) {
    const std::string path = prefix + "-" + name + ".png";
    if (auto err = write_png_atomic(img, path); !err.empty()) {
      return err;
    }
    wrote(report, path);
  }
  return {};
}

}  // namespace terrastat::cli
