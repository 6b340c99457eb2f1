#include "config/config.hpp"

#include <sys/stat.h>
#include <toml++/toml.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <limits>
#include <set>
#include <sstream>
#include <string_view>

#include "config/field_reader.hpp"
#include "config/global_map_config_toml.hpp"
#include "config/section_reader.hpp"

namespace terrastat::config {
namespace {

constexpr off_t kMaxConfigBytes = 1 << 20;

void read_terrain(const toml::table& root, TerrainMapConfig& t, std::string& err) {
  Reader r(root, "terrain_map", err);
  r.get("cells_x", t.cells_x);
  r.get("cells_y", t.cells_y);
  r.get("resolution_m", t.resolution_m);
  r.get("block_cells", t.block_cells);
  r.get("min_height_m", t.min_height_m);
  r.get("max_height_m", t.max_height_m);
  r.get("min_range_m", t.min_range_m);
  r.get("max_range_m", t.max_range_m);
  r.get("edge_zone_m", t.edge_zone_m);
  r.get("edge_ground_m", t.edge_ground_m);
  r.no_unknown_keys();
  if (err.empty()) {
    r.fail_check(check_config(t));
  }
}

void read_weights(const toml::table& root, WeightParams& w, std::string& err) {
  Reader r(root, "weights", err);
  std::string mode = "inverse_variance";
  r.get("mode", mode);
  r.get("mount_sigma_rad", w.mount_sigma_rad);
  r.get("timing_sigma_rad", w.timing_sigma_rad);
  r.get("range_sigma_m", w.range_sigma_m);
  r.get("position_sigma_m", w.position_sigma_m);
  r.no_unknown_keys();
  if (const auto m = parse_weight_mode(mode)) {
    w.mode = *m;
  } else {
    r.fail("mode must be inverse_variance, paper_eq5 or uniform");
  }
  if (err.empty() && !weight_params_valid(w)) {
    r.fail(
        "weight parameters must be finite, non-negative, with a range or position noise "
        "floor above zero (range_sigma_m or position_sigma_m > 0)");
  }
}

void read_global(const toml::table& root, GlobalMapConfig& g, std::string& err) {
  Reader r(root, "global_map", err);
  r.get("extent_x_m", g.extent_x_m);
  r.get("extent_y_m", g.extent_y_m);
  r.get("resolution_m", g.resolution_m);
  r.no_unknown_keys();
  if (err.empty()) {
    r.fail_check(check_config(g));
  }
}

void read_trav(const toml::table& root, TravConfig& t, std::string& err) {
  Reader r(root, "traversability", err);
  std::string rule = "max_step";
  std::string method = "fine_step";
  r.get("method", method);
  r.get("dz_max_m", t.dz_max_m);
  r.get("min_returns", t.min_returns);
  r.get("neighbour_rule", rule);
  r.get("confidence", t.confidence);
  r.get("p_max", t.p_max);
  r.get("floor_from_sw", t.floor_from_sw);
  r.get("min_sigma2_m2", t.min_sigma2_m2);
  r.get("fine_margin_cells", t.fine_margin_cells);
  r.get("min_patch_cells", t.min_patch_cells);
  r.get("noise_spread_factor", t.noise_spread_factor);
  r.get("relief_sigmas", t.relief_sigmas);
  std::string mean_variance = "per_pose";
  r.get("mean_variance", mean_variance);
  r.get("rise_prior_flat_weight", t.rise_prior_flat_weight);
  r.get("rise_prior_flat_sigma_m", t.rise_prior_flat_sigma_m);
  r.get("rise_prior_span_m", t.rise_prior_span_m);
  r.get("claim_edge_faces", t.claim_edge_faces);
  r.no_unknown_keys();
  if (mean_variance == "per_pose") {
    t.mean_variance = MeanVariance::kPerPose;
  } else if (mean_variance == "independent") {
    t.mean_variance = MeanVariance::kIndependent;
  } else if (mean_variance == "shared") {
    t.mean_variance = MeanVariance::kShared;
  } else {
    r.fail("mean_variance must be per_pose, independent or shared");
  }
  if (method == "fine_step") {
    t.method = TravMethod::kFineStep;
  } else if (method == "paper") {
    t.method = TravMethod::kPaper;
  } else {
    r.fail("method must be fine_step or paper");
  }
  if (rule == "max_step") {
    t.rule = NeighbourRule::kMaxStep;
  } else if (rule == "max_probability") {
    t.rule = NeighbourRule::kMaxProbability;
  } else {
    r.fail("neighbour_rule must be max_step or max_probability");
  }
  if (err.empty()) {
    r.fail_check(check_config(t));
  }
}

void read_rollover(const toml::table& root, RolloverConfig& c, std::string& err) {
  Reader r(root, "rollover", err);
  r.get("track_width_m", c.vehicle.track_width_m);
  r.get("wheelbase_m", c.vehicle.wheelbase_m);
  r.get("patch_length_m", c.vehicle.patch_length_m);
  r.get("patch_width_m", c.vehicle.patch_width_m);
  r.get("roll_max_rad", c.roll_max_rad);
  r.get("min_returns_per_cell", c.min_returns_per_cell);
  r.get("min_cells_per_patch", c.min_cells_per_patch);
  r.no_unknown_keys();
  if (err.empty()) {
    r.fail_check(check_config(c));
  }
}

// The first problem any component's own check finds, else nullptr.
const char* check_all(const Config& c) {
  const char* checks[] = {check_config(c.terrain), check_config(c.global), check_config(c.trav),
                          check_config(c.rollover)};
  for (const char* why : checks) {
    if (why != nullptr) {
      return why;
    }
  }
  return nullptr;
}

// 1/S_w is a variance (of the cell's mean) only for inverse-variance weights: with uniform
// or eq. 5 weights the σ² floor it gives is in the wrong units (uniform: 1/n) and wrecks the
// maps (flat-ground median P(O) 0.19 measured), and the fine-step detector reads 1/S_w as a
// variance throughout. Refused rather than silently changed, with what to set instead.
const char* weight_rule(const Config& c) {
  if (c.terrain.weight.mode == WeightMode::kInverseVariance) {
    return nullptr;
  }
  if (c.trav.method == TravMethod::kFineStep) {
    return "traversability.method = \"fine_step\" needs weights.mode = \"inverse_variance\" "
           "(it reads 1/S_w as a variance); use method = \"paper\" for other weights";
  }
  if (c.trav.floor_from_sw) {
    return "traversability.floor_from_sw = true needs weights.mode = \"inverse_variance\"; with "
           "uniform or paper_eq5 weights set floor_from_sw = false and a min_sigma2_m2";
  }
  return nullptr;
}

LoadResult from_table(const toml::table& root, const std::string& base_dir) {
  LoadResult out;
  const std::set<std::string_view> sections = {
      "terrain_map", "weights", "global_map", "traversability", "rollover", "global_tiles",
      "can_output",
      // the firmware's (firmware_config.hpp)
      "executive", "tasks", "lidar", "ins", "map", "clock", "replay", "gpio"};
  if (root.empty()) {
    out.error = "empty configuration (no sections); config/terrastat.toml lists every key";
    return out;
  }
  for (const auto& [k, v] : root) {
    if (sections.count(k.str()) == 0) {
      std::ostringstream os;
      os << "line " << v.source().begin.line << ": unknown section [" << k.str() << "]";
      out.error = os.str();
      return out;
    }
  }
  read_terrain(root, out.config.terrain, out.error);
  read_weights(root, out.config.terrain.weight, out.error);
  read_global(root, out.config.global, out.error);
  read_trav(root, out.config.trav, out.error);
  read_rollover(root, out.config.rollover, out.error);
  if (out.error.empty()) {
    out.error = read_global_tiles(root, out.config.global_tiles);
  }
  read_firmware(root, out.config.firmware, out.error, base_dir);
  complete_firmware(out.config);
  read_can_output(root, out.config.can_output, out.error);
  if (out.error.empty()) {
    if (const char* why = check_all(out.config)) {
      out.error = why;
    } else if (const char* why2 = weight_rule(out.config)) {
      out.error = why2;
    } else if (out.config.global.resolution_m != out.config.terrain.resolution_m) {
      out.error = "[global_map] resolution_m must equal terrain_map.resolution_m";
    } else if (const char* fw = check_config(out.config.firmware)) {
      out.error = fw;
    } else if (std::string why3 = check_scan_buffers(out.config.firmware); !why3.empty()) {
      out.error = std::move(why3);
    } else {
      out.error = resolve_global_tiles(out.config.global_tiles, out.config.terrain);
    }
  }
  return out;
}

}  // namespace

std::optional<WeightMode> parse_weight_mode(std::string_view name) {
  if (name == "inverse_variance") {
    return WeightMode::kInverseVariance;
  }
  if (name == "paper_eq5") {
    return WeightMode::kPaperEq5;
  }
  if (name == "uniform") {
    return WeightMode::kUniform;
  }
  return std::nullopt;
}

// Debian's toml++ is built with exceptions, so a syntax error arrives as toml::parse_error;
// loading runs once at start-up, never on a periodic path.
LoadResult load_string(const std::string& toml_text) {
  try {
    return from_table(toml::parse(toml_text), std::string());
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << "syntax error at line " << e.source().begin.line << ": " << e.description();
    LoadResult out;
    out.error = os.str();
    return out;
  }
}

LoadResult load_file(const std::string& path) {
  LoadResult out;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    out.error = path + ": cannot open: " + std::strerror(errno);
    return out;
  }
  if (!S_ISREG(st.st_mode)) {
    out.error = path + ": not a regular file (a configuration is one .toml file)";
    return out;
  }
  if (st.st_size > kMaxConfigBytes) {
    out.error = path + ": larger than 1 MiB, not a configuration";
    return out;
  }
  try {
    // Relative paths in the file (lidar.calibration) resolve against its folder.
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    auto r = from_table(toml::parse_file(path), parent.string());
    if (!r.error.empty()) {
      // "file: line N: [section] key ..." reads as file:line in editors.
      r.error = path + ": " + r.error;
    }
    return r;
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path << ": line " << e.source().begin.line << ": syntax error: " << e.description();
    out.error = os.str();
    return out;
  }
}

}  // namespace terrastat::config
