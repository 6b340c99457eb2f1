#include "tools/terrastat/args.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace terrastat::cli {

namespace {
bool g_describe = false;  // single-threaded: set only by `terrastat --completion`
}  // namespace

void set_describe_mode(bool on) { g_describe = on; }

Args::Args(std::span<const std::string_view> args, std::initializer_list<std::string_view> valued,
           std::initializer_list<std::string_view> flags) {
  const std::set<std::string_view> valued_set(valued);
  std::set<std::string_view> flag_set(flags);
  flag_set.insert({"--help", "--json", "--quiet"});
  if (g_describe) {
    DeclaredOptions d;
    d.valued.assign(valued_set.begin(), valued_set.end());
    d.flags.assign(flag_set.begin(), flag_set.end());
    throw d;  // caught by describe_command (completion.cpp), never by a command
  }
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    if (a == "-h") {
      flags_.emplace("--help");
      continue;
    }
    if (a.size() >= 2 && a[0] == '-' && a != "--" && (a.size() < 3 || a[1] != '-') &&
        !(a[1] >= '0' && a[1] <= '9') && a[1] != '.') {
      error("unknown option " + std::string(a));
      continue;
    }
    if (a.size() < 3 || a.substr(0, 2) != "--") {
      positional_.emplace_back(a);
      continue;
    }
    const auto eq = a.find('=');
    const std::string_view name = a.substr(0, eq);
    if (flag_set.count(name) != 0 && eq == std::string_view::npos) {
      flags_.emplace(name);
    } else if (flag_set.count(name) != 0) {
      error("option " + std::string(name) + " takes no value");
    } else if (valued_set.count(name) != 0) {
      if (eq != std::string_view::npos) {
        values_[std::string(name)] = std::string(a.substr(eq + 1));
      } else if (i + 1 < args.size()) {
        values_[std::string(name)] = std::string(args[++i]);
      } else {
        error("option " + std::string(name) + " needs a value");
      }
    } else {
      error("unknown option " + std::string(name));
    }
  }
}

bool Args::flag(std::string_view name) const { return flags_.find(name) != flags_.end(); }

std::optional<std::string> Args::value(std::string_view name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) {
    return std::nullopt;
  }
  return it->second;
}

std::string Args::value_or(std::string_view name, std::string_view fallback) const {
  const auto v = value(name);
  return v ? *v : std::string(fallback);
}

double Args::number_or(std::string_view name, double fallback) {
  const auto v = value(name);
  if (!v) {
    return fallback;
  }
  double out = 0.0;
  const auto* end = v->data() + v->size();
  const auto [ptr, ec] = std::from_chars(v->data(), end, out);
  if (v->empty() || ec != std::errc() || ptr != end || !std::isfinite(out)) {
    error("option " + std::string(name) + " expects a finite number, got '" + *v + "'");
    return fallback;
  }
  return out;
}

void Args::error(std::string message) {
  if (error_.empty()) {
    error_ = std::move(message);
  }
}

double Args::number_in(std::string_view name, double fallback, double lo, double hi) {
  const double v = number_or(name, fallback);
  if (value(name) && ok() && !(v >= lo && v <= hi)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "option %.*s must be in [%g, %g], got %s",
                  static_cast<int>(name.size()), name.data(), lo, hi, value(name)->c_str());
    error(buf);
    return fallback;
  }
  return v;
}

long long Args::integer_in(std::string_view name, long long fallback, long long lo, long long hi) {
  const auto v = value(name);
  if (!v) {
    return fallback;
  }
  long long out = 0;
  const auto* end = v->data() + v->size();
  const auto [ptr, ec] = std::from_chars(v->data(), end, out);
  if (v->empty() || ec != std::errc() || ptr != end || out < lo || out > hi) {
    error("option " + std::string(name) + " expects an integer in [" + std::to_string(lo) + ", " +
          std::to_string(hi) + "], got '" + *v + "'");
    return fallback;
  }
  return out;
}

}  // namespace terrastat::cli
