#pragma once
// Where the real captures of ../shared/data live for this test run.
#include <filesystem>
#include <optional>

namespace terrastat::test {

// The folder named by TERRASTAT_SHARED_DATA, if it exists.
std::optional<std::filesystem::path> shared_data_dir();

// Path of a file under the shared data folder. Only valid in tests linked with the data
// main, which refuses to run (exit 77, "skipped") when the folder is absent.
std::filesystem::path shared_data(const std::filesystem::path& relative);

}  // namespace terrastat::test
