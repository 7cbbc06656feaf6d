#include "kinema/video/video_writer.h"

#include <dlfcn.h>

#include <filesystem>
#include <vector>

#include "kinema/runtime/error.h"
#include "kinema/video/video_encoder.h"

namespace kinema::video {
namespace {

namespace fs = std::filesystem;

constexpr const char* kModule = "libkinema_video_ffmpeg.so";

// The module beside the binary that holds this code (an installed Python
// package), in its lib/kinema folder (an installed kinema), or in the build
// tree. Loaded once and never unloaded: the encoders' code lives in it.
OpenVideoEncoder open_function(const std::string& path) {
  static void* module = nullptr;
  static std::string failure;
  if (!module && failure.empty()) {
    std::vector<fs::path> dirs, candidates;
    Dl_info self{};
    if (dladdr(reinterpret_cast<void*>(&open_function), &self) && self.dli_fname && fs::path(self.dli_fname).is_absolute())
      dirs.push_back(fs::path(self.dli_fname).parent_path());
    std::error_code no_exe;
    const fs::path exe = fs::read_symlink("/proc/self/exe", no_exe);
    if (!no_exe) dirs.push_back(exe.parent_path());
    for (const fs::path& dir : dirs) {
      candidates.push_back(dir / kModule);
      candidates.push_back(dir.parent_path() / KINEMA_INSTALL_LIBDIR / "kinema" / kModule);
    }
    candidates.push_back(KINEMA_VIDEO_MODULE_BUILD_PATH);
    for (const fs::path& candidate : candidates) {
      std::error_code ignored;
      if (!fs::exists(candidate, ignored)) continue;
      module = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (module) break;
      failure = std::string(dlerror());
    }
    if (!module && failure.empty()) failure = std::string(kModule) + " is not installed beside kinema";
  }
  if (!module) throw Error(path, "", "cannot load the video encoder: " + failure);
  auto open = reinterpret_cast<OpenVideoEncoder>(dlsym(module, "kinema_open_video_encoder"));
  if (!open) throw Error(path, "", std::string("cannot load the video encoder: ") + kModule + " has no kinema_open_video_encoder");
  return open;
}

}  // namespace

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps, const std::string& mp4_encoder)
    : encoder_(open_function(path)(path, width, height, fps, mp4_encoder)) {}

VideoWriter::~VideoWriter() = default;

void VideoWriter::write(const std::uint8_t* rgba) { encoder_->write(rgba); }
void VideoWriter::finish() { encoder_->finish(); }
std::string VideoWriter::codec() const { return encoder_->codec(); }

}  // namespace kinema::video
