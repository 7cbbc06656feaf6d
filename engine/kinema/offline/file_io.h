#pragma once
// Reading and writing whole files safely.
//
// read_file        the bytes of a file, refusing files over max_bytes (no
//                  unbounded allocation on untrusted input)
// resolve_relative a path named inside `referrer` (a URI or relative file name),
//                  resolved against referrer's folder; refuses absolute paths and
//                  any that would leave that folder
// write_file_atomically
//                  writes to a temporary file beside `path` and renames it over
//                  `path`, so the file is whole or untouched
// All throw kinema::Error naming the file.
#include <cstddef>
#include <string>

namespace kinema {

constexpr std::size_t kMaxInputBytes = std::size_t(2) << 30;  // 2 GiB

std::string read_file(const std::string& path, std::size_t max_bytes = kMaxInputBytes);

std::string resolve_relative(const std::string& referrer, const std::string& relative);

void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace kinema
