#pragma once
// `terrastat reproduce`: every experiment with fixed seeds, then docs/reproduction.md with
// the figures (docs/img/repro-*.png) and the paper's numbers side by side.
#include <string>

namespace terrastat::repro {

struct ReportOptions {
  std::string docs_dir = "docs";
  std::string worlds_dir;
  bool quick = false;  // fewer scenarios; prints the scoreboard, writes nothing
};

// Empty on success, else what failed (nothing partial is left: files are written whole
// to a temporary name and renamed).
std::string reproduce(const ReportOptions& o);

}  // namespace terrastat::repro
