#include "config/can_config.hpp"

#include <toml++/toml.h>

#include "config/section_reader.hpp"

namespace terrastat::config {
namespace {

// The same typed reader as every other section (section_reader.hpp): wrong types, ranges and
// unknown keys refused at their line.
void fill_can_output(SectionFields& f, void* ctx) {
  auto& out = *static_cast<CanOutputSection*>(ctx);
  cancost::CanOutputConfig& c = out.protocol;
  f.get("enabled", c.enabled);
  f.get("interface", out.interface);
  f.get("fd", c.fd);
  f.get("bit_rate", c.bit_rate);
  f.get("data_bit_rate", c.data_bit_rate);
  f.get("extended_ids", c.extended_ids);
  f.get("base_id", c.base_id);
  f.get("budget_fraction", c.budget_fraction);
  f.get("period_s", c.period_s);
  f.get("slices_per_period", c.slices_per_period);
  f.get("roi_ahead_m", c.roi_ahead_m);
  f.get("roi_behind_m", c.roi_behind_m);
  f.get("roi_width_m", c.roi_width_m);
  f.get("roi_resolution_m", c.roi_resolution_m);
  f.get("refresh_period_s", c.refresh_period_s);
  f.get("cost_levels", c.cost_levels);
  f.get("lethal_p", c.lethal_p);
  f.get("stale_after_s", c.stale_after_s);
  f.get("txqueuelen", c.txqueuelen);
  f.get("live_socket", out.live_socket);
  f.get("check_txqueuelen", out.check_txqueuelen);
  if (out.interface.empty() || out.interface.size() >= 16) {
    f.fail_key("interface", "interface must be 1..15 characters");
  }
}

}  // namespace

template <class Table>
void read_can_output(const Table& root, CanOutputSection& out, std::string& err) {
  read_section(root, "can_output", "can_output", err, fill_can_output, &out);
  if (!err.empty()) {
    return;
  }
  if (const char* why = cancost::check_config(out.protocol)) {
    err = why;  // already names the key as can_output.<key>
  }
}

template void read_can_output<toml::table>(const toml::table&, CanOutputSection&, std::string&);

}  // namespace terrastat::config
