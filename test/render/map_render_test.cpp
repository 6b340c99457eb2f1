// Renderer: unknown cells are grey and distinct from every colour-map value, north is up,
// and the PNG on disk decodes to the image that was rendered.
#include <png.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "tools/render/colormap.hpp"
#include "tools/render/map_render.hpp"
#include "tools/render/png_writer.hpp"

namespace {

terrastat::GlobalTerrainMap small_map() {
  terrastat::GlobalMapConfig c;
  c.extent_x_m = 4.0;
  c.extent_y_m = 4.0;
  c.resolution_m = 1.0;
  terrastat::GlobalTerrainMap m(c);
  m.mutable_cells()[0].add(10.0, 1.0);   // south-west corner: lowest
  m.mutable_cells()[15].add(20.0, 1.0);  // north-east corner: highest
  m.mutable_cells()[5].add(15.0, 1.0);
  return m;
}

bool same(terrastat::render::Rgb a, terrastat::render::Rgb b) {
  return a.r == b.r && a.g == b.g && a.b == b.b;
}

}  // namespace

TEST_CASE("unknown cells are the neutral grey, known ones follow the colour map", "[render]") {
  const auto m = small_map();
  const terrastat::render::Crop all{0, 0, 4, 4};
  const auto f = terrastat::render::elevation_field(m, all);
  CHECK(std::isnan(f.v[1]));
  CHECK(f.v[0] == 10.0);
  const auto [lo, hi] = terrastat::render::robust_range(f);
  const auto img = terrastat::render::field_raster(f, &terrastat::render::viridis, 1, lo, hi);
  // Row 0 of the image is the northern row.
  const auto sw = img.at(0, 3);
  const auto ne = img.at(3, 0);
  const auto unknown = img.at(1, 3);
  CHECK(same(unknown, terrastat::render::kUnknown));
  CHECK(same(sw, terrastat::render::viridis(0.0)));
  CHECK(same(ne, terrastat::render::viridis(1.0)));
  for (int i = 0; i <= 100; ++i) {
    CHECK_FALSE(same(terrastat::render::viridis(i / 100.0), terrastat::render::kUnknown));
    CHECK_FALSE(same(terrastat::render::inferno(i / 100.0), terrastat::render::kUnknown));
  }
}

TEST_CASE("a written PNG decodes to the rendered pixels", "[render]") {
  const auto m = small_map();
  const auto img = terrastat::render::render_field(
      terrastat::render::elevation_field(m, terrastat::render::known_extent(m, 0)),
      &terrastat::render::inferno, 2, {"Terrain elevation", "input: test"}, "elevation", "m");
  const auto path =
      std::filesystem::temp_directory_path() / ("render-" + std::to_string(::getpid()) + ".png");
  REQUIRE(terrastat::render::write_png(img, path.string()).empty());
  png_image read{};
  read.version = PNG_IMAGE_VERSION;
  REQUIRE(png_image_begin_read_from_file(&read, path.c_str()) != 0);
  read.format = PNG_FORMAT_RGB;
  std::vector<terrastat::render::Rgb> px(PNG_IMAGE_SIZE(read) / 3);
  REQUIRE(png_image_finish_read(&read, nullptr, px.data(), 0, nullptr) != 0);
  CHECK(static_cast<int>(read.width) == img.width);
  CHECK(static_cast<int>(read.height) == img.height);
  bool equal = true;
  for (std::size_t i = 0; i < px.size(); ++i) {
    equal = equal && same(px[i], img.pixels[i]);
  }
  CHECK(equal);
  std::filesystem::remove(path);
  CHECK_FALSE(terrastat::render::write_png(img, "/nonexistent-dir/x.png").empty());
}
