#pragma once
// The typed field reader of the loader (config.cpp), for sections defined in other files
// (firmware_config.cpp): one reader per section, the same rules — wrong type or range and
// unknown keys are errors with the key's path, an absent key keeps the documented default.
// Internal to config/ (it names toml++ types, which only config links).
#include <toml++/toml.h>

#include <cstdint>
#include <string>
#include <string_view>

namespace terrastat::config {

class SectionFields {
 public:
  SectionFields() = default;
  SectionFields(const SectionFields&) = delete;
  SectionFields& operator=(const SectionFields&) = delete;
  SectionFields(SectionFields&&) = delete;
  SectionFields& operator=(SectionFields&&) = delete;
  virtual ~SectionFields() = default;
  virtual void get(std::string_view key, double& out) = 0;
  virtual void get(std::string_view key, bool& out) = 0;
  virtual void get(std::string_view key, std::string& out) = 0;
  virtual void get(std::string_view key, std::int32_t& out) = 0;
  virtual void get(std::string_view key, std::uint32_t& out) = 0;
  virtual void get(std::string_view key, std::uint64_t& out) = 0;
  virtual void fail(const std::string& what) = 0;
  // A failure of one key's value, reported at that key's line (the section's when absent).
  virtual void fail_key(std::string_view key, const std::string& what) = 0;
};

// Reads `table[name]` (absent: nothing happens) through `fill`, reports errors as
// "[<label>] ..." into `error` (first problem wins), then refuses keys `fill` did not ask for.
using SectionFill = void (*)(SectionFields& fields, void* context);
void read_section(const toml::table& table, std::string_view name, std::string_view label,
                  std::string& error, SectionFill fill, void* context);

}  // namespace terrastat::config

namespace terrastat::config {

struct Config;
struct FirmwareConfig;
// The loader's hooks for the firmware sections (firmware_config.cpp): read them from the
// root table, then copy the map sections into the pipeline configuration.
// `base_dir`: the configuration file's folder, against which relative paths in it resolve
// ("" for a configuration given as text: the working directory).
void read_firmware(const toml::table& root, FirmwareConfig& c, std::string& error,
                   const std::string& base_dir);
void complete_firmware(Config& c);

}  // namespace terrastat::config
