#include "tools/terrastat/map_images.hpp"

#include <cstdio>
#include <utility>
#include <vector>

#include "core/trav/grid/trav_grid.hpp"
#include "tools/render/colormap.hpp"
#include "tools/render/figure.hpp"
#include "tools/render/trav_render.hpp"
#include "tools/terrastat/files.hpp"
#include "tools/terrastat/method_layers.hpp"
#include "tools/terrastat/report.hpp"

namespace terrastat::cli {

namespace {

void wrote(Report* report, const std::string& what) {
  if (report != nullptr) {
    report->say("render: wrote %s\n", what.c_str());
  } else {
    std::printf("render: wrote %s\n", what.c_str());
  }
}

// Title lines: what, then the input and configuration, then the grid and the detail.
std::vector<std::string> title(const std::string& what, const Caption& c, const std::string& grid) {
  std::vector<std::string> t{what};
  std::string src;
  if (!c.input.empty()) {
    src = "input: " + c.input;
  }
  if (!c.config.empty()) {
    src += (src.empty() ? "" : "   ") + std::string("config: ") + c.config;
  }
  if (!src.empty()) {
    t.push_back(src);
  }
  std::string last = grid;
  if (!c.detail.empty()) {
    last += (last.empty() ? "" : "; ") + c.detail;
  }
  if (!last.empty()) {
    t.push_back(last);
  }
  return t;
}

std::string grid_text(const render::Crop& c, const GridSpec& g) {
  const double x0 = (g.origin.x + c.x0) * g.resolution_m;
  const double y0 = (g.origin.y + c.y0) * g.resolution_m;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%d x %d cells of %.2f m, x %.1f..%.1f m, y %.1f..%.1f m", c.nx,
                c.ny, g.resolution_m, x0, x0 + c.nx * g.resolution_m, y0,
                y0 + c.ny * g.resolution_m);
  return buf;
}

double px_per_cell(const ImageOptions& o, int nx, double resolution_m) {
  if (o.width_px) {
    return static_cast<double>(*o.width_px) / nx;
  }
  if (o.px_per_m) {
    return *o.px_per_m * resolution_m;
  }
  return o.px_per_cell;
}

std::string write_one(const render::Image& img, const std::string& path, Report* report,
                      const std::string& note) {
  if (auto err = write_png_atomic(img, path); !err.empty()) {
    return err;
  }
  wrote(report, note.empty() ? path : path + " (" + note + ")");
  return {};
}

std::string local_grid_text(const TravLayer& layer) {
  const RingWindow& w = layer.window();
  const render::Crop c{0, 0, w.nx(), w.ny()};
  return grid_text(c, GridSpec{w.origin(), w.nx(), w.ny(), layer.resolution()});
}

}  // namespace

Caption make_caption(const std::string& input, const std::optional<std::string>& config,
                     std::string detail) {
  const auto name = [](const std::string& path) {
    const auto slash = path.find_last_of('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
  };
  return Caption{name(input), config ? name(*config) : "built-in defaults", std::move(detail)};
}

const char* method_name(TravMethod m) { return m == TravMethod::kPaper ? "paper" : "fine_step"; }

std::string write_terrain_images(const GlobalTerrainMap& map, const std::string& prefix,
                                 const ImageOptions& o, Report* report) {
  render::Crop crop = render::known_extent(map, 5);
  if (o.region) {
    const auto c = render::region_crop(map.grid(), *o.region);
    if (!c) {
      return "the region lies outside the map";
    }
    crop = *c;
  }
  const double ppc = px_per_cell(o, crop.nx, map.resolution());
  const std::string grid = grid_text(crop, map.grid());
  struct Layer {
    const char* name = "";
    const char* what = "";
    const char* label = "";
    render::Field field;
    render::ColourMap cmap = nullptr;
  };
  const Layer layers[] = {{"elevation", "Terrain elevation (cell mean height)", "elevation",
                           render::elevation_field(map, crop), &render::viridis},
                          {"sigma", "Terrain roughness (cell height std. dev. sigma)", "sigma",
                           render::sigma_field(map, crop), &render::inferno}};
  for (const Layer& l : layers) {
    const std::string path = prefix + "-" + l.name + ".png";
    const auto img =
        render::render_field(l.field, l.cmap, ppc, title(l.what, o.caption, grid), l.label, "m");
    if (auto err = write_one(img, path, report,
                             std::to_string(crop.nx) + " x " + std::to_string(crop.ny) + " cells");
        !err.empty()) {
      return err;
    }
  }
  return {};
}

std::string write_global_trav_image(const GlobalTravMap& map, const std::string& path,
                                    const ImageOptions& o, Report* report) {
  render::Crop crop = render::known_extent(map, 4);
  if (o.region) {
    const auto c = render::region_crop(map.grid(), *o.region);
    if (!c) {
      return "the region lies outside the map";
    }
    crop = *c;
  }
  const double ppc = px_per_cell(o, crop.nx, map.grid().resolution_m);
  const auto spec = render::cost_spec(
      title("Global traversability: fused cost P(O)", o.caption, grid_text(crop, map.grid())),
      map.grid().resolution_m / ppc);
  return write_one(render::compose_figure(render::render_global_cost(map, ppc, crop), spec), path,
                   report, {});
}

namespace {

// Every method of method_layers() as a trinary map of the same final terrain (Stanley of
// the same replay's returns), side by side.
render::Image compare_image(const sim::ReplayResult& r, const TravConfig& trav, int px,
                            const Caption& caption) {
  std::vector<render::Image> panels;
  for (const MethodLayer& m : method_layers(r, trav)) {
    auto spec = render::trinary_spec(title(m.title, caption, local_grid_text(m.layer)),
                                     trav.confidence, m.layer.resolution() / px, false);
    panels.push_back(
        render::compose_figure(render::render_trinary(m.layer, trav.confidence, px), spec));
  }
  return render::side_by_side(panels);
}

}  // namespace

std::string write_trav_images(const sim::ReplayResult& r, const TravConfig& trav,
                              const std::string& prefix, int px, const Caption& caption,
                              Report* report) {
  if (!r.final_layer) {
    return "no traversability layer to render";
  }
  const TravLayer& layer = *r.final_layer;
  const double m_per_px = layer.resolution() / px;
  const std::string grid = local_grid_text(layer);
  const std::string method = std::string(", ") + method_name(trav.method);
  render::Image trinary = render::render_trinary(layer, trav.confidence, px);
  render::draw_rollover(trinary, layer, px, r.path, r.roll);
  char what[96];
  std::snprintf(what, sizeof what, "Traversability: trinary at %.0f %%%s", 100.0 * trav.confidence,
                method.c_str());
  std::vector<std::pair<const char*, render::Image>> images;
  images.emplace_back("trinary",
                      render::compose_figure(
                          trinary, render::trinary_spec(title(what, caption, grid), trav.confidence,
                                                        m_per_px, !r.path.empty())));
  images.emplace_back(
      "cost",
      render::compose_figure(
          render::render_cost(layer, px),
          render::cost_spec(title("Traversability: cost P(O)" + method, caption, grid), m_per_px)));
  images.emplace_back(
      "hybrid", render::compose_figure(
                    render::render_hybrid(layer, trav.p_max, px),
                    render::hybrid_spec(
                        title("Traversability: hybrid cost and lethal" + method, caption, grid),
                        trav.p_max, m_per_px)));
  for (const auto& [name, img] : images) {
    if (auto err = write_one(img, prefix + "-" + name + ".png", report, {}); !err.empty()) {
      return err;
    }
  }
  ImageOptions global;
  global.px_per_cell = 2.0;
  global.caption = caption;
  if (auto err = write_global_trav_image(*r.global_trav, prefix + "-global.png", global, report);
      !err.empty()) {
    return err;
  }
  if (r.final_terrain) {
    if (auto err =
            write_one(compare_image(r, trav, px, caption), prefix + "-compare.png", report, {});
        !err.empty()) {
      return err;
    }
  }
  return {};
}

}  // namespace terrastat::cli
