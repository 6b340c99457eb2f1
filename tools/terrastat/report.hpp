#pragma once
// One output discipline for every `terrastat` command (docs/cli.md):
//  * exit status: kOk only on success, kFailed on bad input or a failed operation,
//    kUsage on a usage error (which names the option, on stderr);
//  * human text goes to stdout unless --quiet or --json; errors and warnings always go to
//    stderr, prefixed with the command's name;
//  * --json replaces the text with one JSON object on stdout at the end: the command, its
//    exit status, "ok", an "error" string when it failed, and the fields the command added;
//  * a progress bar on stderr, only when stderr is a terminal and not --quiet/--json, and
//    only once the work has run for kProgressAfter (short runs stay silent).
// Writing stdout is checked once at the end (main.cpp): a full disk or a closed pipe turns
// into kFailed, never a silent success.
//
// Not for real-time paths: allocates, formats, calls stdio. Single-threaded.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace terrastat::cli {

inline constexpr int kOk = 0;
inline constexpr int kFailed = 1;
inline constexpr int kUsage = 2;

class Report {
 public:
  Report(std::string_view command, bool json, bool quiet);

  [[nodiscard]] bool json() const { return json_; }
  [[nodiscard]] bool quiet() const { return quiet_; }
  // True when human-readable text should be printed on stdout.
  [[nodiscard]] bool text() const { return !json_ && !quiet_; }

  // printf to stdout when text() is true.
  void say(const char* fmt, ...) __attribute__((format(printf, 2, 3)));
  // "command: warning: ..." on stderr (also with --quiet: warnings are not chatter).
  void warn(const char* fmt, ...) __attribute__((format(printf, 2, 3)));

  // JSON summary fields, in the order added (ignored unless --json).
  void field(std::string_view key, std::int64_t v);
  void field(std::string_view key, std::uint64_t v);
  void field(std::string_view key, int v) { field(key, static_cast<std::int64_t>(v)); }
  void field(std::string_view key, double v);
  void field(std::string_view key, bool v);
  void field(std::string_view key, std::string_view v);
  void field(std::string_view key, const char* v) { field(key, std::string_view(v)); }
  void field(std::string_view key, const std::string& v) { field(key, std::string_view(v)); }
  // A raw JSON value (an object or array the caller built with json_quote()).
  void field_raw(std::string_view key, std::string json_value);

  // Reports an error on stderr ("command: ...") and returns `rc` (kFailed or kUsage), so
  // `return report.fail(kFailed, "cannot read %s", path);`.
  int fail(int rc, const char* fmt, ...) __attribute__((format(printf, 3, 4)));
  // A usage error: the message, then "(terrastat CMD --help)"; returns kUsage.
  int usage(const char* fmt, ...) __attribute__((format(printf, 2, 3)));

  // Ends the command: with --json prints the summary object. Returns rc.
  int finish(int rc);

  [[nodiscard]] std::string_view command() const { return command_; }

 private:
  std::string command_;
  bool json_;
  bool quiet_;
  std::string error_;
  std::vector<std::pair<std::string, std::string>> fields_;
};

// JSON string literal of `s` (quotes and escapes included).
std::string json_quote(std::string_view s);

// A progress bar on stderr for work of `total` units. Draws only on a terminal, not when
// quiet, and only after the work has taken kProgressAfter; at most 10 redraws a second.
// The destructor (or done()) erases the bar.
class Progress {
 public:
  static constexpr std::chrono::milliseconds kProgressAfter{2000};
  Progress(const Report& report, std::string_view label, std::uint64_t total);
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  Progress(Progress&&) = delete;
  Progress& operator=(Progress&&) = delete;
  ~Progress();
  void update(std::uint64_t done);
  void done();

 private:
  bool enabled_;
  bool drawn_ = false;
  std::string label_;
  std::uint64_t total_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

// For work that cannot report its own progress (one library call): after kProgressAfter,
// a helper thread redraws "label ... N s" on stderr once a second until destruction, so a
// long run is visibly alive. Same conditions as Progress (terminal, not quiet/json). The
// caller must not write stderr while it is alive (errors are reported after it ends).
class Activity {
 public:
  Activity(const Report& report, std::string_view label);
  Activity(const Activity&) = delete;
  Activity& operator=(const Activity&) = delete;
  Activity(Activity&&) = delete;
  Activity& operator=(Activity&&) = delete;
  ~Activity();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// For commands that print their text with stdio directly (audit, can-decode, can-encode):
// runs `body` with standard output sent to /dev/null when the arguments hold --quiet or
// --json, so those options hold for them too; then ends through a Report (so --json prints
// the summary object: command, exit, ok). `body` parses and validates its own arguments.
// Errors still go to stderr. Returns body's exit status (kFailed if stdout could not be
// redirected).
using CommandBody = int (*)(std::span<const std::string_view> args, Report& report);
int run_with_stdout_gate(std::string_view command, std::span<const std::string_view> args,
                         CommandBody body);

}  // namespace terrastat::cli
