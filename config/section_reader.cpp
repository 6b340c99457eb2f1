// read_section (section_reader.hpp): the typed reader behind the SectionFields interface,
// for the sections defined outside config.cpp (firmware, CAN output, global tiles).
#include "config/section_reader.hpp"

#include <cstdint>
#include <string>
#include <string_view>

#include "config/field_reader.hpp"

namespace terrastat::config {
namespace {

// A Reader behind the SectionFields interface, for sections defined in other files.
class ReaderFields final : public SectionFields {
 public:
  ReaderFields(const toml::table& table, std::string_view name, std::string_view label,
               std::string& error)
      : reader_(table, name, label, error) {}
  void get(std::string_view key, double& out) override { reader_.get(key, out); }
  void get(std::string_view key, bool& out) override { reader_.get(key, out); }
  void get(std::string_view key, std::string& out) override { reader_.get(key, out); }
  void get(std::string_view key, std::int32_t& out) override { reader_.get(key, out); }
  void get(std::string_view key, std::uint32_t& out) override { reader_.get(key, out); }
  // Through int64 (TOML's integer), refusing negatives: the reader's range check compares
  // signed with unsigned for a 64-bit unsigned target.
  void get(std::string_view key, std::uint64_t& out) override {
    auto v = static_cast<std::int64_t>(out);
    reader_.get(key, v);
    if (v < 0) {
      reader_.fail(std::string(key) + " has the wrong type or range");
    } else {
      out = static_cast<std::uint64_t>(v);
    }
  }
  void fail(const std::string& what) override { reader_.fail(what); }
  void fail_key(std::string_view key, const std::string& what) override {
    reader_.fail_key(key, what);
  }
  void done() { reader_.no_unknown_keys(); }

 private:
  Reader reader_;
};

}  // namespace

void read_section(const toml::table& table, std::string_view name, std::string_view label,
                  std::string& error, SectionFill fill, void* context) {
  if (!error.empty() || table.get(name) == nullptr) {
    return;
  }
  // Read in place (a copied toml++ node drops its source position, and with it the line
  // the error must name); a nested one ([tasks.map]) is named by its full label.
  ReaderFields f(table, name, label, error);
  fill(f, context);
  f.done();
}

}  // namespace terrastat::config
