#include "config/can_config.hpp"

#include <toml++/toml.h>

#include <cstdint>
#include <limits>
#include <set>
#include <string_view>

namespace terrastat::config {
namespace {

class CanReader {
 public:
  CanReader(const toml::table* t, std::string& err) : table_(t), err_(err) {}

  template <class T>
  void get(std::string_view key, T& out) {
    seen_.insert(std::string(key));
    const toml::node* n = table_ != nullptr ? table_->get(key) : nullptr;
    if (n == nullptr || !err_.empty()) {
      return;
    }
    bool ok = false;
    if constexpr (std::is_same_v<T, bool>) {
      if (auto v = n->value_exact<bool>()) {
        out = *v;
        ok = true;
      }
    } else if constexpr (std::is_same_v<T, double>) {
      if (auto v = n->value<double>()) {
        out = *v;
        ok = true;
      }
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (auto v = n->value_exact<std::string>()) {
        out = *v;
        ok = true;
      }
    } else {
      if (auto v = n->value_exact<std::int64_t>();
          v && *v >= 0 && static_cast<std::uint64_t>(*v) <= std::numeric_limits<T>::max()) {
        out = static_cast<T>(*v);
        ok = true;
      }
    }
    if (!ok) {
      fail(std::string(key) + " has the wrong type or range");
    }
  }

  void no_unknown_keys() {
    if (table_ == nullptr) {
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
    if (err_.empty()) {
      err_ = "[can_output] " + what;
    }
  }

 private:
  const toml::table* table_;
  std::string& err_;
  std::set<std::string> seen_;
};

}  // namespace

template <class Table>
void read_can_output(const Table& root, CanOutputSection& out, std::string& err) {
  const toml::node* n = root.get("can_output");
  const toml::table* t = n != nullptr ? n->as_table() : nullptr;
  CanReader r(t, err);
  if (n != nullptr && t == nullptr) {
    r.fail("is not a table");
    return;
  }
  cancost::CanOutputConfig& c = out.protocol;
  r.get("enabled", c.enabled);
  r.get("interface", out.interface);
  r.get("fd", c.fd);
  r.get("bit_rate", c.bit_rate);
  r.get("data_bit_rate", c.data_bit_rate);
  r.get("extended_ids", c.extended_ids);
  r.get("base_id", c.base_id);
  r.get("budget_fraction", c.budget_fraction);
  r.get("period_s", c.period_s);
  r.get("slices_per_period", c.slices_per_period);
  r.get("roi_ahead_m", c.roi_ahead_m);
  r.get("roi_behind_m", c.roi_behind_m);
  r.get("roi_width_m", c.roi_width_m);
  r.get("roi_resolution_m", c.roi_resolution_m);
  r.get("refresh_period_s", c.refresh_period_s);
  r.get("cost_levels", c.cost_levels);
  r.get("lethal_p", c.lethal_p);
  r.get("stale_after_s", c.stale_after_s);
  r.get("txqueuelen", c.txqueuelen);
  r.get("live_socket", out.live_socket);
  r.get("check_txqueuelen", out.check_txqueuelen);
  r.no_unknown_keys();
  if (!err.empty()) {
    return;
  }
  if (out.interface.empty() || out.interface.size() >= 16) {
    r.fail("interface must be 1..15 characters");
  } else if (const char* why = cancost::check_config(c)) {
    err = why;  // already names the key as can_output.<key>
  }
}

template void read_can_output<toml::table>(const toml::table&, CanOutputSection&, std::string&);

}  // namespace terrastat::config
