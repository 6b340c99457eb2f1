// terrastat render's region and scale options size the image as asked, --compare puts map
// files side by side, and --quiet / --json keep stdout as the rule says (docs/cli.md) for
// replay and the commands that print with stdio directly (can-encode, can-decode).
// Sizes are read back from the PNG header, not from the tool's own report.
#include <catch2/catch.hpp>
#include <cstdint>
#include <string>

#include "test/cli/cli_fixture.hpp"

namespace {

using terrastat::test::CliFixture;
using terrastat::test::read_text;
using terrastat::test::run_terrastat;

struct PngSize {
  std::uint32_t w = 0, h = 0;
};

// Width and height from the IHDR chunk (bytes 16..23, big-endian), which every PNG starts
// with after its 8-byte signature and the chunk's length and type.
PngSize png_size(const std::string& bytes) {
  REQUIRE(bytes.size() > 24);
  REQUIRE(bytes.substr(1, 3) == "PNG");
  REQUIRE(bytes.substr(12, 4) == "IHDR");
  auto be = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) {
      v = (v << 8U) | static_cast<unsigned char>(bytes[at + i]);
    }
    return v;
  };
  return PngSize{be(16), be(20)};
}

std::string json_field(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\":");
  if (at == std::string::npos) {
    return {};
  }
  const auto from = at + key.size() + 3;
  return json.substr(from, json.find_first_of(",}", from) - from);
}

}  // namespace

TEST_CASE("render: --width, --px-per-m and --region size the map raster", "[cli]") {
  CliFixture fx;
  auto render = [&](const std::string& out, std::vector<std::string> extra) {
    std::vector<std::string> args = {"render", "{W}/terrain.tstat", "--out", "{W}/" + out,
                                     "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    auto r = run_terrastat(fx.expand(args));
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    return r;
  };
  // The map raster is exactly W pixels wide, and the rest of the figure (title, bar,
  // margins) does not depend on W once W is wider than the title: so two widths give
  // figures whose widths differ by exactly the difference.
  const auto a = render("w800", {"--width", "800"});
  const auto b = render("w1000", {"--width", "1000"});
  CHECK(json_field(a.out, "map_width_px") == "800");
  const PngSize pa = png_size(read_text(fx.dir / "w800-elevation.png"));
  const PngSize pb = png_size(read_text(fx.dir / "w1000-elevation.png"));
  CHECK(pb.w - pa.w == 200);
  CHECK(pb.h > pa.h);  // the height follows the width (square cells)
  // --px-per-m 10 on 0.2 m cells is 2 px per cell; --px 4 is 4: twice the raster.
  const auto m = render("pm", {"--px-per-m", "10"});
  const auto p = render("px", {"--px", "4"});
  const long cells = std::stol(json_field(m.out, "cells_x"));
  CHECK(std::stol(json_field(m.out, "map_width_px")) == 2 * cells);
  CHECK(std::stol(json_field(p.out, "map_width_px")) == 4 * cells);
  // --region 0,0,2,1 on 0.2 m cells: centres (i + 0.5) 0.2 in [0, 2] are i = 0..9 (10
  // cells), in [0, 1] i = 0..4 (5 cells); at --px 10, a 100 x 50 raster.
  const auto g = render("reg", {"--region", "0,0,2,1", "--px", "10"});
  CHECK(json_field(g.out, "cells_x") == "10");
  CHECK(json_field(g.out, "cells_y") == "5");
  CHECK(json_field(g.out, "map_width_px") == "100");
  CHECK(json_field(g.out, "map_height_px") == "50");
  // The title sets a small figure's width; the height follows the raster (50 rows against
  // the whole map's 4 px per cell).
  CHECK(png_size(read_text(fx.dir / "reg-elevation.png")).h + 100 <
        png_size(read_text(fx.dir / "px-elevation.png")).h);
}

TEST_CASE("render: option errors and --compare", "[cli]") {
  CliFixture fx;
  terrastat::test::check_cases(
      fx,
      {
          {"two scales",
           {"render", "{W}/terrain.tstat", "--out", "{W}/o/x", "--px", "2", "--width", "300"},
           2,
           "give one"},
          {"empty region",
           {"render", "{W}/terrain.tstat", "--out", "{W}/o/x", "--region", "1,1,0,0"},
           2,
           "--region"},
          {"malformed region",
           {"render", "{W}/terrain.tstat", "--out", "{W}/o/x", "--region", "1,2,3"},
           2,
           "--region"},
          {"region outside",
           {"render", "{W}/terrain.tstat", "--out", "{W}/o/x", "--region", "5000,5000,5001,5001"},
           1,
           "outside"},
          {"compare one file",
           {"render", "--compare", "{W}/terrain.tstat", "--out", "{W}/o/x"},
           2,
           "--compare"},
          {"compare two kinds",
           {"render", "--compare", "{W}/terrain.tstat", "{W}/traversability.tstat", "--out",
            "{W}/o/x"},
           1,
           "different kinds"},
      });
  const auto ok = run_terrastat(fx.expand({"render", "--compare", "{W}/terrain.tstat",
                                           "{W}/terrain.tstat", "--out", "{W}/cmp", "--quiet"}));
  REQUIRE(ok.exit_code == 0);
  CHECK(ok.out.empty());
  const auto one =
      run_terrastat(fx.expand({"render", "{W}/terrain.tstat", "--out", "{W}/one", "--json"}));
  REQUIRE(one.exit_code == 0);
  // Two panels, each its raster and two 10 px margins, and the 16 px gap between them.
  const long raster = std::stol(json_field(one.out, "map_width_px"));
  CHECK(png_size(read_text(fx.dir / "cmp-compare.png")).w >= 2 * (raster + 20) + 16);
}

TEST_CASE("replay: --quiet prints nothing, --json one object", "[cli]") {
  CliFixture fx;
  const auto q = run_terrastat(
      fx.expand({"replay", "{W}/seq.tsq", "--extent", "10", "--out", "{W}/rq", "--quiet"}));
  REQUIRE(q.exit_code == 0);
  CHECK(q.out.empty());
  CHECK(read_text(fx.dir / "rq/trav-compare.png").substr(1, 3) == "PNG");
  const auto j = run_terrastat(
      fx.expand({"replay", "{W}/seq.tsq", "--extent", "10", "--out", "{W}/rj", "--json"}));
  REQUIRE(j.exit_code == 0);
  CHECK(j.out.rfind("{\"command\":\"replay\",\"exit\":0,\"ok\":true", 0) == 0);
  CHECK(j.out.find('\n') == j.out.size() - 1);  // one line: the object alone
  CHECK_FALSE(json_field(j.out, "mapped").empty());
  // Negative control: without either, the text is there.
  const auto t =
      run_terrastat(fx.expand({"replay", "{W}/seq.tsq", "--extent", "10", "--out", "{W}/rt"}));
  CHECK(t.out.find("replay: wrote") != std::string::npos);
}

TEST_CASE("replay: all methods side by side, as images and as map files", "[cli]") {
  CliFixture fx;
  const auto r =
      run_terrastat(fx.expand({"replay", "{W}/seq.tsq", "--extent", "10", "--out", "{W}/rm"}));
  REQUIRE(r.exit_code == 0);
  // Four panels (both probabilistic detectors, GESTALT, Stanley), each as wide as the
  // trinary figure of the same grid: three would be 3 widths and two gaps.
  const PngSize one = png_size(read_text(fx.dir / "rm/trav-trinary.png"));
  CHECK(png_size(read_text(fx.dir / "rm/trav-compare.png")).w >= 4 * one.w);
  for (const char* m : {"fine_step", "paper", "gestalt", "stanley"}) {
    const std::string file = std::string("{W}/rm/trav-") + m + ".tstat";
    INFO(m);
    CHECK(r.out.find(std::string("rm/trav-") + m + ".tstat") != std::string::npos);
    // Each exports and renders as any traversability map file does.
    const auto e = run_terrastat(fx.expand(
        {"export", file, "--out", std::string("{W}/rm/") + m, "--format", "csv", "--json"}));
    CHECK(e.exit_code == 0);
    CHECK(json_field(e.out, "kind") == "\"traversability\"");
    CHECK(std::stol(json_field(e.out, "known_cells")) > 100);
  }
}

TEST_CASE("stdio commands: --quiet prints nothing, --json only the object", "[cli]") {
  CliFixture fx;
  const auto enc = run_terrastat(
      fx.expand({"can-encode", "--random", "3", "--cycles", "6", "--out", "{W}/c.log", "--quiet"}));
  REQUIRE(enc.exit_code == 0);
  CHECK(enc.out.empty());
  CHECK_FALSE(read_text(fx.dir / "c.log").empty());
  const auto j = run_terrastat(fx.expand({"can-decode", "{W}/c.log", "--json"}));
  REQUIRE(j.exit_code == 0);
  CHECK(j.out.rfind("{\"command\":\"can-decode\",\"exit\":0,\"ok\":true", 0) == 0);
  CHECK(j.out.find('\n') == j.out.size() - 1);
  CHECK(json_field(j.out, "snapshots_complete") == "6");
  // A failure under --json: the object says so, the message is on stderr.
  const auto bad = run_terrastat(fx.expand({"can-decode", "{W}/random.bin", "--json"}));
  CHECK(bad.exit_code == 1);
  CHECK(bad.out.find("\"ok\":false") != std::string::npos);
  CHECK_FALSE(bad.err.empty());
  // Negative control: without the options the report is printed.
  const auto t = run_terrastat(fx.expand({"can-decode", "{W}/c.log"}));
  CHECK(t.out.find("snapshots:") != std::string::npos);
}
