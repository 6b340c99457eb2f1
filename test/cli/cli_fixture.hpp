#pragma once
// A scratch folder with the inputs of the bad-input classes, made by the built tool itself
// (a small simulated drive, its replayed map files) plus damaged copies: empty, random,
// truncated, cut at a batch boundary, bit-flipped, a folder, a regular file where a folder
// is needed, and pre-existing outputs whose content must survive every failed run.
#include <filesystem>
#include <string>
#include <vector>

#include "test/cli/cli_driver.hpp"

namespace terrastat::test {

struct CliFixture {
  CliFixture();
  ~CliFixture();
  CliFixture(const CliFixture&) = delete;
  CliFixture& operator=(const CliFixture&) = delete;
  CliFixture(CliFixture&&) = delete;
  CliFixture& operator=(CliFixture&&) = delete;

  std::filesystem::path dir;  // everything lives here
  [[nodiscard]] std::string at(const std::string& name) const { return (dir / name).string(); }
  // "{W}" in an argument is replaced by the folder.
  [[nodiscard]] std::vector<std::string> expand(const std::vector<std::string>& args) const;
};

// One row of a table: a command line, the exit status and a piece of the message it must
// give on stderr. Every failing row must also leave the whole fixture folder unchanged
// (inputs, the pre-existing outputs under out/, and no temporary left behind).
struct CliCase {
  std::string what;
  std::vector<std::string> args;
  int rc;
  std::string err;
  RunOptions options{};
};

void check_cases(const CliFixture& fx, const std::vector<CliCase>& cases);

}  // namespace terrastat::test
