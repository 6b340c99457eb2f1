#include "config/config.hpp"

#include <toml++/toml.h>

#include <limits>
#include <set>
#include <sstream>
#include <string_view>

#include "config/global_map_config_toml.hpp"
#include "config/section_reader.hpp"

namespace terrastat::config {
namespace {

// Reads typed fields of one table, remembering the first problem.
class Reader {
 public:
  Reader(const toml::table& root, std::string_view section, std::string& error)
      : error_(error), section_(section) {
    const toml::node* n = root.get(section);
    table_ = n != nullptr ? n->as_table() : nullptr;
    if (n != nullptr && table_ == nullptr) {
      fail("is not a table");
    }
  }

  template <class T>
  void get(std::string_view key, T& out) {
    seen_.insert(std::string(key));
    if (table_ == nullptr || !error_.empty()) {
      return;
    }
    const toml::node* n = table_->get(key);
    if (n == nullptr) {
      return;  // absent: the documented default stands
    }
    if constexpr (std::is_same_v<T, double>) {
      if (auto v = n->value<double>()) {
        out = *v;
        return;
      }
    } else if constexpr (std::is_same_v<T, bool>) {
      if (auto v = n->value<bool>()) {
        out = *v;
        return;
      }
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (auto v = n->value<std::string>()) {
        out = *v;
        return;
      }
    } else {
      if (auto v = n->value<std::int64_t>();
          v && *v >= std::numeric_limits<T>::min() && *v <= std::numeric_limits<T>::max()) {
        out = static_cast<T>(*v);
        return;
      }
    }
    fail(std::string(key) + " has the wrong type or range");
  }

  // Any key this reader was not asked for is a typo or a stale option: refuse it.
  void no_unknown_keys() {
    if (table_ == nullptr || !error_.empty()) {
      return;
    }
    for (const auto& [k, v] : *table_) {
      if (seen_.count(std::string(k.str())) == 0) {
        fail("unknown key '" + std::string(k.str()) + "'");
        return;
      }
    }
  }

  void fail(const std::string& what) {
    if (error_.empty()) {
      // A stream rather than string concatenation: GCC 12 warns falsely (-Wrestrict, GCC
      // bug 105651) on the inlined operator+ here.
      std::ostringstream os;
      os << '[' << section_ << "] " << what;
      error_ = os.str();
    }
  }

 private:
  std::string& error_;
  std::string_view section_;
  const toml::table* table_ = nullptr;
  std::set<std::string> seen_;
};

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
  r.no_unknown_keys();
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
  if (mode == "inverse_variance") {
    w.mode = WeightMode::kInverseVariance;
  } else if (mode == "paper_eq5") {
    w.mode = WeightMode::kPaperEq5;
  } else if (mode == "uniform") {
    w.mode = WeightMode::kUniform;
  } else {
    r.fail("mode must be inverse_variance, paper_eq5 or uniform");
  }
}

void read_global(const toml::table& root, GlobalMapConfig& g, std::string& err) {
  Reader r(root, "global_map", err);
  r.get("extent_x_m", g.extent_x_m);
  r.get("extent_y_m", g.extent_y_m);
  r.get("resolution_m", g.resolution_m);
  r.no_unknown_keys();
}

void read_trav(const toml::table& root, TravConfig& t, std::string& err) {
  Reader r(root, "traversability", err);
  std::string rule = "max_step";
  r.get("dz_max_m", t.dz_max_m);
  r.get("min_returns", t.min_returns);
  r.get("neighbour_rule", rule);
  r.get("confidence", t.confidence);
  r.get("p_max", t.p_max);
  r.get("floor_from_sw", t.floor_from_sw);
  r.get("min_sigma2_m2", t.min_sigma2_m2);
  r.no_unknown_keys();
  if (rule == "max_step") {
    t.rule = NeighbourRule::kMaxStep;
  } else if (rule == "max_probability") {
    t.rule = NeighbourRule::kMaxProbability;
  } else {
    r.fail("neighbour_rule must be max_step or max_probability");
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

LoadResult from_table(const toml::table& root) {
  LoadResult out;
  const std::set<std::string_view> sections = {
      "terrain_map", "weights", "global_map", "traversability", "rollover", "can_output",
      "global_tiles",
      // the firmware's (firmware_config.hpp)
      "executive", "tasks", "lidar", "ins", "map", "clock", "replay"};
  for (const auto& [k, v] : root) {
    if (sections.count(k.str()) == 0) {
      out.error = "unknown section [" + std::string(k.str()) + "]";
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
  read_firmware(root, out.config.firmware, out.error);
  complete_firmware(out.config);
  read_can_output(root, out.config.can_output, out.error);
  if (out.error.empty()) {
    if (const char* why = check_all(out.config)) {
      out.error = why;
    } else if (out.config.global.resolution_m != out.config.terrain.resolution_m) {
      out.error = "global_map.resolution_m must equal terrain_map.resolution_m";
    } else if (const char* fw = check_config(out.config.firmware)) {
      out.error = fw;
    } else {
      out.error = resolve_global_tiles(out.config.global_tiles, out.config.terrain);
    }
  }
  return out;
}

// A Reader behind the SectionFields interface, for sections defined in other files.
class ReaderFields final : public SectionFields {
 public:
  ReaderFields(const toml::table& table, std::string_view name, std::string& error)
      : reader_(table, name, error) {}
  void get(std::string_view key, double& out) override { reader_.get(key, out); }
  void get(std::string_view key, bool& out) override { reader_.get(key, out); }
  void get(std::string_view key, std::string& out) override { reader_.get(key, out); }
  void get(std::string_view key, std::int32_t& out) override { reader_.get(key, out); }
  void get(std::string_view key, std::uint32_t& out) override { reader_.get(key, out); }
  // Through int64 (TOML's integer), refusing negatives: the reader's range check compares
  // signed with unsigned for a 64-bit unsigned target.
  void get(std::string_view key, std::uint64_t& out) override {
    auto v = static_cast<std::int64_t>(out);
    reader_.get(key, v);
    if (v < 0) {
      reader_.fail(std::string(key) + " has the wrong type or range");
    } else {
      out = static_cast<std::uint64_t>(v);
    }
  }
  void fail(const std::string& what) override { reader_.fail(what); }
  void done() { reader_.no_unknown_keys(); }

 private:
  Reader reader_;
};

}  // namespace

void read_section(const toml::table& table, std::string_view name, std::string_view label,
                  std::string& error, SectionFill fill, void* context) {
  if (!error.empty() || table.get(name) == nullptr) {
    return;
  }
  // The reader names the section by the key it looks up; a nested one ([tasks.map]) is
  // re-rooted under its full label so that errors carry the whole path.
  toml::table rooted;
  if (const toml::table* sub = table.get(name)->as_table()) {
    rooted.insert(label, *sub);
  } else {
    rooted.insert(label, false);  // not a table: the reader says so
  }
  ReaderFields f(rooted, label, error);
  fill(f, context);
  f.done();
}

// Debian's toml++ is built with exceptions, so a syntax error arrives as toml::parse_error;
// loading runs once at start-up, never on a periodic path.
LoadResult load_string(const std::string& toml_text) {
  try {
    return from_table(toml::parse(toml_text));
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << "syntax error at line " << e.source().begin.line << ": " << e.description();
    LoadResult out;
    out.error = os.str();
    return out;
  }
}

LoadResult load_file(const std::string& path) {
  try {
    auto r = from_table(toml::parse_file(path));
    if (!r.error.empty()) {
      r.error = path + ": " + r.error;
    }
    return r;
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path << ": " << e.description() << " (line " << e.source().begin.line << ")";
    LoadResult out;
    out.error = os.str();
    return out;
  }
}

}  // namespace terrastat::config
