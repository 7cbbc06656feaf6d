#include <algorithm>
#include <cctype>
#include <filesystem>

#include "kinema/video/video_writer.h"

namespace kinema::video {

namespace fs = std::filesystem;

std::optional<VideoFormat> video_format(const std::string& path) {
  std::string extension = fs::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
  if (extension == ".mp4") return VideoFormat::Mp4;
  if (extension == ".gif") return VideoFormat::Gif;
  return std::nullopt;
}

}  // namespace kinema::video
