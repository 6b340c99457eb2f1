#include "tools/terrastat/report.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <condition_variable>
#include <cstdarg>
#include <mutex>
#include <thread>

namespace terrastat::cli {
namespace {

__attribute__((format(printf, 1, 0))) std::string vformat(const char* fmt, std::va_list ap) {
  std::va_list copy;
  va_copy(copy, ap);
  const int n = std::vsnprintf(nullptr, 0, fmt, copy);
  va_end(copy);
  if (n <= 0) {
    return {};
  }
  std::string out(static_cast<std::size_t>(n) + 1, '\0');
  std::vsnprintf(out.data(), out.size(), fmt, ap);
  out.resize(static_cast<std::size_t>(n));
  return out;
}

}  // namespace

std::string json_quote(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  out += '"';
  return out;
}

Report::Report(std::string_view command, bool json, bool quiet)
    : command_(command), json_(json), quiet_(quiet) {}

void Report::say(const char* fmt, ...) {
  if (!text()) {
    return;
  }
  std::va_list ap;
  va_start(ap, fmt);
  std::vfprintf(stdout, fmt, ap);
  va_end(ap);
}

void Report::warn(const char* fmt, ...) {
  std::va_list ap;
  va_start(ap, fmt);
  const std::string msg = vformat(fmt, ap);
  va_end(ap);
  std::fprintf(stderr, "%s: warning: %s\n", command_.c_str(), msg.c_str());
}

void Report::field(std::string_view key, std::int64_t v) {
  fields_.emplace_back(key, std::to_string(v));
}
void Report::field(std::string_view key, std::uint64_t v) {
  fields_.emplace_back(key, std::to_string(v));
}
void Report::field(std::string_view key, double v) {
  if (!std::isfinite(v)) {
    fields_.emplace_back(key, "null");  // JSON has no NaN or infinity
    return;
  }
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  fields_.emplace_back(key, buf);
}
void Report::field(std::string_view key, bool v) {
  fields_.emplace_back(key, v ? "true" : "false");
}
void Report::field(std::string_view key, std::string_view v) {
  fields_.emplace_back(key, json_quote(v));
}
void Report::field_raw(std::string_view key, std::string json_value) {
  fields_.emplace_back(key, std::move(json_value));
}

int Report::fail(int rc, const char* fmt, ...) {
  std::va_list ap;
  va_start(ap, fmt);
  std::string msg = vformat(fmt, ap);
  va_end(ap);
  std::fprintf(stderr, "%s: %s\n", command_.c_str(), msg.c_str());
  if (error_.empty()) {
    error_ = std::move(msg);
  }
  return rc;
}

int Report::usage(const char* fmt, ...) {
  std::va_list ap;
  va_start(ap, fmt);
  std::string msg = vformat(fmt, ap);
  va_end(ap);
  std::fprintf(stderr, "%s: %s (terrastat %s --help)\n", command_.c_str(), msg.c_str(),
               command_.c_str());
  if (error_.empty()) {
    error_ = std::move(msg);
  }
  return kUsage;
}

int Report::finish(int rc) {
  if (!json_) {
    return rc;
  }
  // Appends rather than operator+: GCC 12 warns falsely (-Wrestrict, GCC bug 105651) on
  // chains of inlined string concatenations.
  std::string out = "{\"command\":";
  out.append(json_quote(command_)).append(",\"exit\":").append(std::to_string(rc));
  out.append(",\"ok\":").append(rc == kOk ? "true" : "false");
  if (!error_.empty()) {
    out.append(",\"error\":").append(json_quote(error_));
  }
  for (const auto& [k, v] : fields_) {
    out.append(",").append(json_quote(k)).append(":").append(v);
  }
  out += "}\n";
  std::fputs(out.c_str(), stdout);
  return rc;
}

Progress::Progress(const Report& report, std::string_view label, std::uint64_t total)
    : enabled_(!report.quiet() && !report.json() && ::isatty(STDERR_FILENO) == 1),
      label_(label),
      total_(total),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() { done(); }

void Progress::update(std::uint64_t done) {
  if (!enabled_) {
    return;
  }
  const auto now = std::chrono::steady_clock::now();
  if (now - start_ < kProgressAfter ||
      (drawn_ && now - last_draw_ < std::chrono::milliseconds(100))) {
    return;
  }
  last_draw_ = now;
  drawn_ = true;
  constexpr int kWidth = 30;
  const double f =
      total_ == 0 ? 0.0 : std::min(1.0, static_cast<double>(done) / static_cast<double>(total_));
  const int filled = static_cast<int>(f * kWidth);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::fprintf(stderr, "\r%s [%.*s%*s] %3.0f%% %.0f s", label_.c_str(), filled,
               "##############################", kWidth - filled, "", f * 100.0, elapsed);
  std::fflush(stderr);
}

void Progress::done() {
  if (drawn_) {
    std::fputs("\r\033[K", stderr);  // erase the bar's line
    std::fflush(stderr);
    drawn_ = false;
  }
  enabled_ = false;
}

struct Activity::State {
  std::mutex mutex;
  std::condition_variable wake;
  bool stop = false;
  std::thread thread;
};

Activity::Activity(const Report& report, std::string_view label) {
  if (report.quiet() || report.json() || ::isatty(STDERR_FILENO) != 1) {
    return;
  }
  state_ = std::make_unique<State>();
  state_->thread = std::thread([st = state_.get(), text = std::string(label)] {
    const auto start = std::chrono::steady_clock::now();
    bool drawn = false;
    std::unique_lock lock(st->mutex);
    auto next = start + Progress::kProgressAfter;
    while (!st->wake.wait_until(lock, next, [st] { return st->stop; })) {
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr, "\r%s ... %.0f s", text.c_str(), s);
      std::fflush(stderr);
      drawn = true;
      next += std::chrono::seconds(1);
    }
    if (drawn) {
      std::fputs("\r\033[K", stderr);
      std::fflush(stderr);
    }
  });
}

Activity::~Activity() {
  if (state_) {
    {
      const std::lock_guard lock(state_->mutex);
      state_->stop = true;
    }
    state_->wake.notify_all();
    state_->thread.join();
  }
}

namespace {

// Sends file descriptor 1 to /dev/null while alive (stdio's buffer flushed at both ends), so
// that no printf of a gated command reaches standard output.
int flush_and_dup_stdout() {
  std::fflush(stdout);
  return ::dup(STDOUT_FILENO);
}

class StdoutToNull {
 public:
  StdoutToNull() : saved_(flush_and_dup_stdout()) {
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    ok_ = saved_ >= 0 && null >= 0 && ::dup2(null, STDOUT_FILENO) >= 0;
    if (null >= 0) {
      ::close(null);
    }
  }
  ~StdoutToNull() {
    std::fflush(stdout);
    if (saved_ >= 0) {
      (void)::dup2(saved_, STDOUT_FILENO);
      ::close(saved_);
    }
  }
  StdoutToNull(const StdoutToNull&) = delete;
  StdoutToNull& operator=(const StdoutToNull&) = delete;
  StdoutToNull(StdoutToNull&&) = delete;
  StdoutToNull& operator=(StdoutToNull&&) = delete;
  [[nodiscard]] bool ok() const { return ok_; }

 private:
  int saved_ = -1;
  bool ok_ = false;
};

bool has_flag(std::span<const std::string_view> args, std::string_view flag) {
  for (const auto a : args) {
    if (a == flag) {
      return true;
    }
  }
  return false;
}

}  // namespace

int run_with_stdout_gate(std::string_view command, std::span<const std::string_view> args,
                         CommandBody body) {
  Report report(command, has_flag(args, "--json"), has_flag(args, "--quiet"));
  if (report.text()) {
    return report.finish(body(args, report));
  }
  int rc = kFailed;
  {
    const StdoutToNull gate;
    if (!gate.ok()) {
      return report.fail(kFailed, "cannot redirect standard output for --quiet/--json");
    }
    rc = body(args, report);
  }
  return report.finish(rc);
}

}  // namespace terrastat::cli
