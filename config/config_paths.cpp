#include "config/config_paths.hpp"

#include <vector>

namespace terrastat::config {

std::optional<std::string> path_within(std::string_view dir, std::string_view name,
                                       std::string_view key, std::string* why) {
  auto refuse = [&](const char* what) -> std::optional<std::string> {
    if (why != nullptr) {
      *why = std::string(key) + ": '" + std::string(name) + "' " + what + " (must stay inside " +
             std::string(dir) + ")";
    }
    return std::nullopt;
  };
  if (dir.empty()) {
    return refuse("has no folder to stay in");
  }
  if (name.empty()) {
    return refuse("is empty");
  }
  if (name.front() == '/') {
    return refuse("is an absolute path");
  }
  for (const char c : name) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) {
      return refuse("contains a control character");
    }
  }
  // Walk the components: depth may never go below zero ("a/../.." climbs out), and the
  // result must name something inside, not the folder itself.
  int depth = 0;
  std::size_t at = 0;
  while (at <= name.size()) {
    const std::size_t slash = std::min(name.find('/', at), name.size());
    const std::string_view part = name.substr(at, slash - at);
    if (part == "..") {
      if (--depth < 0) {
        return refuse("climbs out with '..'");
      }
    } else if (!part.empty() && part != ".") {
      ++depth;
    }
    at = slash + 1;
  }
  if (depth == 0) {
    return refuse("names the folder itself, not a file in it");
  }
  std::string out(dir);
  if (out.back() != '/') {
    out += '/';
  }
  out.append(name);
  return out;
}

}  // namespace terrastat::config
