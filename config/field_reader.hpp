#pragma once
// The loader's typed field reader for one TOML table (config.cpp, section_reader.cpp): the
// rules every section shares. A value of the wrong type or out of the target's range, and
// any key nobody asked for, is an error "line N: [section] ..." (the first one wins); an
// absent key keeps the default the caller set (equal to the shipped file: test/config).
// Internal to config/ (it names toml++ types, which only config links). Start-up only.
#include <toml++/toml.h>

#include <cstdint>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>

namespace terrastat::config {

// Reads typed fields of one table, remembering the first problem.
class Reader {
 public:
  Reader(const toml::table& root, std::string_view section, std::string& error)
      : Reader(root, section, section, error) {}
  // The table root[key], named `label` in messages ([tasks.map] is key "map" of [tasks]).
  Reader(const toml::table& root, std::string_view key, std::string_view label, std::string& error)
      : error_(error), section_(label) {
    const toml::node* n = root.get(key);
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
      return;  // absent: the default (equal to the shipped file, test/config) stands
    }
    const auto line = n->source().begin.line;
    if constexpr (std::is_same_v<T, double>) {
      if (auto v = n->value<double>()) {
        out = *v;
        return;
      }
    } else if constexpr (std::is_same_v<T, bool>) {
      // Exact: toml++'s value<bool>() turns an integer into a bool, so `live_socket = 1` read
      // as true (the [can_output] reader refused it; one reader now serves every section).
      if (auto v = n->value_exact<bool>()) {
        out = *v;
        return;
      }
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (auto v = n->value_exact<std::string>()) {
        out = *v;
        return;
      }
    } else {
      // Integers only: toml++'s value<int64_t>() also converts a float node, and a float
      // beyond int64 (cells_x = 3e42) made that conversion undefined (found by config_fuzz).
      if (const auto* i = n->as_integer(); i != nullptr) {
        const std::int64_t v = i->get();
        if (v >= std::numeric_limits<T>::min() && v <= std::numeric_limits<T>::max()) {
          out = static_cast<T>(v);
          return;
        }
      }
    }
    fail_at(line, std::string(key) + " has the wrong type or range: expected " + expected<T>());
  }

  template <class T>
  static std::string expected() {
    if constexpr (std::is_same_v<T, double>) {
      return "a number";
    } else if constexpr (std::is_same_v<T, bool>) {
      return "true or false";
    } else if constexpr (std::is_same_v<T, std::string>) {
      return "a string";
    } else {
      return "an integer in [" + std::to_string(std::numeric_limits<T>::min()) + ", " +
             std::to_string(std::numeric_limits<T>::max()) + "]";
    }
  }

  // A failure of the component's own check (which states the allowed range): reported at
  // the section's line.
  void fail_check(const char* why) {
    if (why != nullptr) {
      fail_at(table_ != nullptr ? table_->source().begin.line : 0, why);
    }
  }

  // Any key this reader was not asked for is a typo or a stale option: refuse it.
  void no_unknown_keys() {
    if (table_ == nullptr || !error_.empty()) {
      return;
    }
    for (const auto& [k, v] : *table_) {
      if (seen_.count(std::string(k.str())) == 0) {
        fail_at(v.source().begin.line, "unknown key '" + std::string(k.str()) + "'");
        return;
      }
    }
  }

  void fail(const std::string& what) {
    fail_at(table_ != nullptr ? table_->source().begin.line : 0, what);
  }
  void fail_key(std::string_view key, const std::string& what) {
    const toml::node* n = table_ != nullptr ? table_->get(key) : nullptr;
    if (n == nullptr) {
      fail(what);
      return;
    }
    fail_at(n->source().begin.line, what);
  }

  // "line N: [section] what" (line 0: unknown, left out).
  void fail_at(std::uint32_t line, const std::string& what) {
    if (error_.empty()) {
      // A stream rather than string concatenation: GCC 12 warns falsely (-Wrestrict, GCC
      // bug 105651) on the inlined operator+ here.
      std::ostringstream os;
      if (line > 0) {
        os << "line " << line << ": ";
      }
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

}  // namespace terrastat::config
