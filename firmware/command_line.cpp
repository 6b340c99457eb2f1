#include "firmware/command_line.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace terrastat::firmware {
namespace {

// The options, as tables: those taking a string and where it goes, and the switches with the
// value each sets. --stop-after, the one number, is parsed on its own.
struct StringOption {
  std::string_view name;
  std::string CommandLine::*field;
};
constexpr std::array kStringOptions{
    StringOption{"--config", &CommandLine::config},   StringOption{"--replay", &CommandLine::pcap},
    StringOption{"--ins", &CommandLine::ins},         StringOption{"--out", &CommandLine::out},
    StringOption{"--summary", &CommandLine::summary},
};
struct Switch {
  std::string_view name;
  bool CommandLine::*field;
  bool value;
};
constexpr std::array kSwitches{
    Switch{"--virtual-clock", &CommandLine::virtual_clock, true},
    Switch{"--check-config", &CommandLine::check, true},
    Switch{"--print-config", &CommandLine::print, true},
    Switch{"--version", &CommandLine::version, true},
    Switch{"--allow-non-rt", &CommandLine::allow_non_rt, true},
    Switch{"--no-progress", &CommandLine::progress, false},
    Switch{"--resume", &CommandLine::resume, true},
    Switch{"--help", &CommandLine::help, true},
    Switch{"-h", &CommandLine::help, true},
};

// --inject-map-stall JOB:S (fault injection on the bench: map job JOB runs S seconds).
bool parse_stall(const char* text, CommandLine& c) {
  char* end = nullptr;
  const unsigned long long job = std::strtoull(text, &end, 10);
  if (end == text || *end != ':') {
    std::fprintf(stderr, "terrastatd: --inject-map-stall needs JOB:SECONDS\n");
    return false;
  }
  const char* s = end + 1;
  c.stall_map_s = std::strtod(s, &end);
  if (end == s || *end != '\0' || job == 0 || !(c.stall_map_s > 0.0 && c.stall_map_s <= 60.0)) {
    std::fprintf(stderr, "terrastatd: --inject-map-stall needs JOB >= 1 and 0 < S <= 60\n");
    return false;
  }
  c.stall_map_job = job;
  return true;
}

bool parse_stop_after(const char* text, CommandLine& c) {
  char* end = nullptr;
  c.stop_after_s = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(c.stop_after_s > 0.0)) {
    std::fprintf(stderr, "terrastatd: --stop-after needs seconds > 0\n");
    return false;
  }
  return true;
}

}  // namespace

bool parse_command_line(int argc, char** argv, CommandLine& c) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    const auto sw = std::find_if(kSwitches.begin(), kSwitches.end(),
                                 [&](const Switch& s) { return s.name == a; });
    if (sw != kSwitches.end()) {
      c.*(sw->field) = sw->value;
      continue;
    }
    const auto so = std::find_if(kStringOptions.begin(), kStringOptions.end(),
                                 [&](const StringOption& s) { return s.name == a; });
    const bool stop_after = a == "--stop-after";
    const bool stall = a == "--inject-map-stall";
    if (so == kStringOptions.end() && !stop_after && !stall) {
      std::fprintf(stderr, "terrastatd: unknown option %s\n%s", argv[i], kUsage);
      return false;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "terrastatd: %s needs a value\n", argv[i]);
      return false;
    }
    const char* value = argv[++i];
    if (stop_after || stall) {
      if (!(stop_after ? parse_stop_after(value, c) : parse_stall(value, c))) {
        return false;
      }
    } else {
      c.*(so->field) = value;
    }
  }
  return true;
}

}  // namespace terrastat::firmware
