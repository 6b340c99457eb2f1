#pragma once
// Reading figures out of terrastatd's summary text (firmware/outputs.cpp: one line per
// stage, "<number> <label>" or "<label> <number>"), for the tests that run the daemon as a
// process and judge it by what it reports. Header-only; allocates (test code).
#include <fstream>
#include <iterator>
#include <string>

namespace terrastat::test {

// A whole file as bytes ("" if it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The number right before " label" at its first occurrence (e.g. "12 scans ingested"), or
// -1 when the label is missing or no number precedes it.
inline long long count_before(const std::string& text, const std::string& label) {
  const auto at = text.find(" " + label);
  if (at == std::string::npos) {
    return -1;
  }
  auto b = at;
  while (b > 0 && text[b - 1] >= '0' && text[b - 1] <= '9') {
    --b;
  }
  return b == at ? -1 : std::stoll(text.substr(b, at - b));
}

// The number right after "label " at its first occurrence (e.g. "refused scans 0"), or -1.
inline long long count_after(const std::string& text, const std::string& label) {
  const auto at = text.find(label + " ");
  if (at == std::string::npos) {
    return -1;
  }
  const auto b = at + label.size() + 1;
  auto e = b;
  while (e < text.size() && text[e] >= '0' && text[e] <= '9') {
    ++e;
  }
  return e == b ? -1 : std::stoll(text.substr(b, e - b));
}

}  // namespace terrastat::test
