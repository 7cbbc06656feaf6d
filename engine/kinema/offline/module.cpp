#include "kinema/offline/module.h"

#include <dlfcn.h>

#include <filesystem>
#include <map>
#include <mutex>
#include <vector>

#include "kinema/runtime/error.h"

namespace kinema {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> candidates(const std::string& module) {
  std::vector<fs::path> dirs, paths;
  Dl_info self{};
  if (dladdr(reinterpret_cast<void*>(&candidates), &self) && self.dli_fname && fs::path(self.dli_fname).is_absolute())
    dirs.push_back(fs::path(self.dli_fname).parent_path());
  std::error_code no_exe;
  const fs::path exe = fs::read_symlink("/proc/self/exe", no_exe);
  if (!no_exe) dirs.push_back(exe.parent_path());
  for (const fs::path& dir : dirs) {
    paths.push_back(dir / module);
    paths.push_back(dir.parent_path() / KINEMA_INSTALL_LIBDIR / "kinema" / module);
  }
  paths.push_back(fs::path(KINEMA_MODULE_INSTALL_DIR) / module);
  paths.push_back(fs::path(KINEMA_MODULE_BUILD_DIR) / module);
  return paths;
}

}  // namespace

void* module_function(const std::string& module, const std::string& function, const std::string& file) {
  static std::mutex mutex;
  static std::map<std::string, void*> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  void*& handle = loaded[module];
  std::string failure;
  for (const fs::path& path : handle ? std::vector<fs::path>{} : candidates(module)) {
    std::error_code ignored;
    if (!fs::exists(path, ignored)) continue;
    if ((handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL))) break;
    failure = dlerror();
  }
  if (!handle)
    throw Error(file, "", "cannot load " + module + ": " + (failure.empty() ? "it is not installed beside kinema" : failure));
  void* address = dlsym(handle, function.c_str());
  if (!address) throw Error(file, "", "cannot load " + module + ": it has no " + function);
  return address;
}

}  // namespace kinema
