#include "tools/io/read_bounded.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace terrastat::io {

std::string read_bounded(const std::string& path, std::uint64_t max_bytes, std::vector<char>& out) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    return path + ": cannot open: " + std::strerror(errno);
  }
  if (S_ISDIR(st.st_mode)) {
    return path + ": is a directory";
  }
  if (!S_ISREG(st.st_mode)) {
    return path + ": not a regular file";
  }
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes) {
    return path + ": larger than " + std::to_string(max_bytes >> 20U) + " MiB";
  }
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return path + ": cannot open: " + std::strerror(errno);
  }
  out.resize(static_cast<std::size_t>(st.st_size));
  const std::size_t got = std::fread(out.data(), 1, out.size(), f);
  const bool failed = std::ferror(f) != 0;
  // One byte more than stat said: the file grew while read, so it is not the file checked.
  const bool grew = std::fgetc(f) != EOF;
  (void)std::fclose(f);
  if (failed || got != out.size()) {
    return path + ": read failed";
  }
  if (grew) {
    return path + ": changed while being read";
  }
  return {};
}

std::vector<std::string_view> split_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  while (!text.empty()) {
    const std::size_t nl = text.find('\n');
    std::string_view line = text.substr(0, nl);
    if (!line.empty() && line.back() == '\r') {
      line.remove_suffix(1);
    }
    lines.push_back(line);
    if (nl == std::string_view::npos) {
      break;
    }
    text.remove_prefix(nl + 1);
  }
  return lines;
}

std::vector<std::string_view> split_fields(std::string_view line, bool comma) {
  std::vector<std::string_view> f;
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  if (comma) {
    while (true) {
      const std::size_t at = line.find(',');
      std::string_view v = line.substr(0, at);
      while (!v.empty() && space(v.front())) {
        v.remove_prefix(1);
      }
      while (!v.empty() && space(v.back())) {
        v.remove_suffix(1);
      }
      f.push_back(v);
      if (at == std::string_view::npos) {
        return f;
      }
      line.remove_prefix(at + 1);
    }
  }
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && space(line[i])) {
      ++i;
    }
    const std::size_t b = i;
    while (i < line.size() && !space(line[i])) {
      ++i;
    }
    if (i > b) {
      f.push_back(line.substr(b, i - b));
    }
  }
  return f;
}

bool parse_double(std::string_view field, double& out) {
  // strtod needs a terminated string; fields are short (a number), longer ones are not.
  constexpr std::size_t kMaxField = 64;
  if (field.empty() || field.size() > kMaxField) {
    return false;
  }
  char buf[kMaxField + 1];
  std::memcpy(buf, field.data(), field.size());
  buf[field.size()] = '\0';
  char* end = nullptr;
  errno = 0;
  out = std::strtod(buf, &end);
  // ERANGE on underflow still gives a usable (denormal or zero) value; on overflow ±HUGE_VAL
  // is infinite and judged by the caller like any non-finite value.
  return end == buf + field.size();
}

}  // namespace terrastat::io
