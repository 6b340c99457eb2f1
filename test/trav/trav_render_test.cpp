// The renderers keep unknown grey, obstacles red, and put the path where it is.
#include <catch2/catch.hpp>

#include "core/trav/grid/trav_grid.hpp"
#include "test/trav/trav_fixture.hpp"
#include "tools/render/trav_render.hpp"

using namespace terrastat;

namespace {
bool same(render::Rgb a, render::Rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; }
}  // namespace

TEST_CASE("trinary and cost images: unknown is grey, north is up", "[trav][render]") {
  TerrainMap map = test::make_map(40);
  // Data only in the southern half; a 0.6 m box at block (5, 2).
  for (int by = 0; by < 10; ++by) {
    for (int bx = 0; bx < 20; ++bx) {
      test::put_block(map, bx, by, bx == 5 && by == 2 ? 0.6 : 0.0, 0.01);
    }
  }
  TravGrid grid(map, test::paper_config());
  grid.update(map, nullptr);
  const int px = 3;
  const render::Image tri = render::render_trinary(grid.layer(), 0.95, px);
  REQUIRE(tri.width == 20 * px);
  REQUIRE(tri.height == 20 * px);
  // Block (bx, by) is drawn at column bx, row 19 - by.
  const auto pixel = [&](const render::Image& im, int bx, int by) {
    return im.at(bx * px + 1, (19 - by) * px + 1);
  };
  CHECK(same(pixel(tri, 5, 2), render::kObstacle));
  CHECK(same(pixel(tri, 12, 2), render::kFree));
  CHECK(same(pixel(tri, 12, 15), render::kUnknown));
  const render::Image cost = render::render_cost(grid.layer(), px);
  CHECK(cost.height == 20 * px);  // the raster alone: the figure adds the colour bar
  CHECK(same(pixel(cost, 12, 15), render::kUnknown));
  CHECK_FALSE(same(pixel(cost, 12, 2), render::kUnknown));
  const render::Image hyb = render::render_hybrid(grid.layer(), 0.8, px);
  CHECK(same(pixel(hyb, 5, 2), render::kLethal));
  CHECK(same(pixel(hyb, 12, 15), render::kUnknown));
}

TEST_CASE("rollover poses land on their cells; unknown poses are magenta", "[trav][render]") {
  TerrainMap map = test::make_map(40);
  TravGrid grid(map, test::paper_config());
  grid.update(map, nullptr);
  render::Image img = render::render_trinary(grid.layer(), 0.95, 4);
  const PathPose pose{2.2, 6.2, 0.0};  // block (5, 15)
  RollResult ok;
  ok.status = RollStatus::kOk;
  ok.p_roll = 0.0;
  RollResult unknown;
  const PathPose poses[] = {pose, PathPose{6.2, 1.0, 0.0}};  // second: block (15, 2)
  const RollResult results[] = {ok, unknown};
  render::draw_rollover(img, grid.layer(), 4, poses, results);
  const render::Rgb a = img.at(5 * 4 + 2, (19 - 15) * 4 + 2);
  const render::Rgb b = img.at(15 * 4 + 2, (19 - 2) * 4 + 2);
  CHECK(same(a, render::Rgb{0, 255, 0}));
  CHECK(same(b, render::Rgb{255, 0, 255}));
}
