#include "tools/terrastat/command.hpp"

#include <algorithm>
#include <vector>

namespace terrastat::cli {
namespace {
std::vector<Command>& registry() {
  static std::vector<Command> all;
  return all;
}
}  // namespace

bool register_command(const Command& command) {
  auto& all = registry();
  all.push_back(command);
  std::sort(all.begin(), all.end(),
            [](const Command& a, const Command& b) { return a.name < b.name; });
  return true;
}

std::span<const Command> commands() { return registry(); }

}  // namespace terrastat::cli
