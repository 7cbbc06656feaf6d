#include "kinema/offline/file_io.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "kinema/runtime/error.h"

namespace kinema {

namespace fs = std::filesystem;

std::string read_file(const std::string& path, std::size_t max_bytes) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw Error(path, "", "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "", std::string("cannot open: ") + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw Error(path, "", "cannot determine the file size");
  if (static_cast<std::size_t>(size) > max_bytes)
    throw Error(path, "", "file is " + std::to_string(size) + " bytes, more than the limit of " +
                              std::to_string(max_bytes));
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  in.read(bytes.data(), size);
  if (in.gcount() != size) throw Error(path, "", "read failed");
  return bytes;
}

std::string resolve_relative(const std::string& referrer, const std::string& relative) {
  const fs::path rel(relative);
  if (relative.empty()) throw Error(referrer, "", "empty file reference");
  if (rel.is_absolute()) throw Error(referrer, "", "refers to an absolute path \"" + relative + "\"; only files beside it are allowed");
  const fs::path folder = fs::path(referrer).parent_path();
  const fs::path base = fs::weakly_canonical(folder.empty() ? fs::path(".") : folder);
  const fs::path target = fs::weakly_canonical(base / rel);
  // target must be base itself or below it, component by component.
  auto b = base.begin(), t = target.begin();
  for (; b != base.end(); ++b, ++t)
    if (t == target.end() || *b != *t)
      throw Error(referrer, "", "refers to \"" + relative + "\", which lies outside the file's folder");
  return (folder / rel).lexically_normal().string();
}

void write_file_atomically(const std::string& path, const std::string& content) {
  const fs::path target(path);
  const fs::path temporary = target.parent_path() /
                             ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()));
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path, "", std::string("cannot write: ") + std::strerror(errno));
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      std::error_code ignored;
      fs::remove(temporary, ignored);
      throw Error(path, "", "write failed (disk full?)");
    }
  }
  std::error_code ec;
  fs::rename(temporary, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw Error(path, "", "cannot replace the file: " + ec.message());
  }
}

}  // namespace kinema
