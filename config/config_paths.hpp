#pragma once
// Paths named in terrastat.toml (map files, audit log, ...) must stay inside the folders
// the deployment grants (the map directory; docs/hardening.md): a key holds a name relative
// to its folder, and neither an absolute path, nor a ".." that climbs out, nor an empty
// name, nor a control character is accepted. Lexical: the check does not touch the file
// system (the files may not exist yet), and the folder itself is the operator's to make
// safe (owned by the service user, no symlinks planted by others).
#include <optional>
#include <string>
#include <string_view>

namespace terrastat::config {

// The joined path `dir/name` when `name` stays inside `dir`; otherwise nullopt and *why
// (if given) says what is wrong, naming `key`.
std::optional<std::string> path_within(std::string_view dir, std::string_view name,
                                       std::string_view key, std::string* why);

}  // namespace terrastat::config
