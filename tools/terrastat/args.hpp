#pragma once
// Minimal option parsing shared by the subcommands: `--name value`, `--name=value`,
// `--flag`, and positional arguments. Options are declared up front so that an unknown or
// malformed option is an error, not a silently ignored typo; every error message names
// the option. `--help`, `--json` and `--quiet` are accepted by every command (report.hpp).
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace terrastat::cli {

// The options a command declares, as its Args constructor received them (plus --help,
// --json and --quiet). For shell completion (completion.hpp): while describe mode is on,
// every Args constructor throws its DeclaredOptions instead of parsing. Each command builds
// its Args before it does anything else, so describing a command runs none of its work, and
// the completion is generated from the very tables the parser uses.
struct DeclaredOptions {
  std::vector<std::string> valued;
  std::vector<std::string> flags;
};
void set_describe_mode(bool on);

class Args {
 public:
  Args(std::span<const std::string_view> args, std::initializer_list<std::string_view> valued,
       std::initializer_list<std::string_view> flags);

  [[nodiscard]] bool ok() const { return error_.empty(); }
  [[nodiscard]] const std::string& error() const { return error_; }

  [[nodiscard]] bool flag(std::string_view name) const;
  [[nodiscard]] std::optional<std::string> value(std::string_view name) const;
  [[nodiscard]] std::string value_or(std::string_view name, std::string_view fallback) const;
  // Parses a number option; records an error (see ok()) when it is present but malformed.
  double number_or(std::string_view name, double fallback);
  // As number_or, and records an error naming the range when the value is outside
  // [lo, hi].
  double number_in(std::string_view name, double fallback, double lo, double hi);
  // An integer option in [lo, hi] (no fraction, no exponent overflow).
  long long integer_in(std::string_view name, long long fallback, long long lo, long long hi);
  // Records a usage error (the first one wins).
  void error(std::string message);
  [[nodiscard]] bool help() const { return flag("--help"); }
  [[nodiscard]] bool json() const { return flag("--json"); }
  [[nodiscard]] bool quiet() const { return flag("--quiet"); }
  [[nodiscard]] const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string, std::less<>> values_;
  std::set<std::string, std::less<>> flags_;
  std::vector<std::string> positional_;
  std::string error_;
};

}  // namespace terrastat::cli
