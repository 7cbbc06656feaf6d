#include "fuzz_support.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

namespace kinema::fuzz {

namespace fs = std::filesystem;

const std::string& scratch_folder() {
  static const std::string folder = [] {
    std::string pattern = (fs::temp_directory_path() / "kinema-fuzz-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot make a scratch folder under " + pattern);
    return pattern;
  }();
  static const bool removed_at_exit = [] {
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(folder, ignored);
    });
    return true;
  }();
  (void)removed_at_exit;
  return folder;
}

std::string scratch_file(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch_folder() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out.flush()) throw std::runtime_error("cannot write " + path);
  return path;
}

void copy_to_scratch(const std::string& repository_path) {
  static std::set<std::string> copied;
  if (!copied.insert(repository_path).second) return;
  const fs::path from = fs::path(KINEMA_SOURCE_DIR) / repository_path;
  fs::copy_file(from, fs::path(scratch_folder()) / from.filename(), fs::copy_options::overwrite_existing);
}

}  // namespace kinema::fuzz
