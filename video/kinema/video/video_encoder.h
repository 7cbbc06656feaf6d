#pragma once
// The interface between VideoWriter (video_writer.h) and the module that does
// its work through FFmpeg (libkinema_video_ffmpeg.so), which VideoWriter loads
// with dlopen on the first video. The module's one export,
// kinema_open_video_encoder, takes VideoWriter's arguments, and it and the
// encoder's functions throw a kinema::Error naming the path.
#include <cstdint>
#include <string>

namespace kinema::video {

class VideoEncoder {
 public:
  virtual ~VideoEncoder() = default;
  virtual void write(const std::uint8_t* rgba) = 0;
  virtual void finish() = 0;
  virtual std::string codec() const = 0;
};

using OpenVideoEncoder = VideoEncoder* (*)(const std::string& path, int width, int height, double fps,
                                           const std::string& mp4_encoder);

}  // namespace kinema::video
