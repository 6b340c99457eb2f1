#include "tools/terrastat/map_images.hpp"

#include <cstdio>

#include "tools/render/colormap.hpp"
#include "tools/render/map_render.hpp"
#include "tools/render/png_writer.hpp"

namespace terrastat::cli {

namespace {

struct Layer {
  const char* name = "";
  render::Field field;
  render::ColourMap cmap = nullptr;
};

}  // namespace

std::string write_terrain_images(const GlobalTerrainMap& map, const std::string& prefix, int px) {
  const auto crop = render::known_extent(map, 5);
  const Layer layers[] = {{"elevation", render::elevation_field(map, crop), &render::viridis},
                          {"sigma", render::sigma_field(map, crop), &render::inferno}};
  for (const Layer& l : layers) {
    const std::string path = prefix + "-" + l.name + ".png";
    if (auto err = render::write_png(render::render_field(l.field, l.cmap, px), path);
        !err.empty()) {
      return err;
    }
    std::printf("render: wrote %s (%d x %d cells)\n", path.c_str(), crop.nx, crop.ny);
  }
  return {};
}

}  // namespace terrastat::cli
