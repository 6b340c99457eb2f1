#pragma once
// Whole-file reads for the cloud and pose readers (tools/io): the path must be a regular
// file of at most `max_bytes`; every read is checked. Errors name the file. Allocates; not
// for real-time paths.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace terrastat::io {

// Bounds of one input file: a cloud (one scan; the largest real scans are a few MiB) and
// a pose or calibration text file (a few MiB for hours of poses).
inline constexpr std::uint64_t kMaxCloudFileBytes = std::uint64_t{1} << 30U;   // 1 GiB
inline constexpr std::uint64_t kMaxTextFileBytes = std::uint64_t{256} << 20U;  // 256 MiB

// Empty string on success, else "PATH: reason".
std::string read_bounded(const std::string& path, std::uint64_t max_bytes, std::vector<char>& out);

// The lines of a text file without their end ("\n" or "\r\n"); a last line without "\n"
// is kept. Views into `text`.
std::vector<std::string_view> split_lines(std::string_view text);

// Whitespace- (or, with `comma`, comma-) separated fields of one line; empty fields are
// kept for commas (so "1,,2" has three fields).
std::vector<std::string_view> split_fields(std::string_view line, bool comma);

// A whole field as a finite or non-finite double (strtod syntax, nothing left over).
// False on anything else; non-finite values ("nan", "inf") parse and are the caller's to
// judge.
bool parse_double(std::string_view field, double& out);

}  // namespace terrastat::io
