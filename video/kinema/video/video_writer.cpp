#include "kinema/video/video_writer.h"

#include "kinema/offline/module.h"
#include "kinema/video/video_encoder.h"

namespace kinema::video {
namespace {

VideoEncoder* open_encoder(const std::string& path, int width, int height, double fps, const std::string& mp4_encoder) {
  auto open = reinterpret_cast<OpenVideoEncoder>(module_function("libkinema_video_ffmpeg.so", "kinema_open_video_encoder", path));
  return open(path, width, height, fps, mp4_encoder);
}

}  // namespace

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps, const std::string& mp4_encoder)
    : encoder_(open_encoder(path, width, height, fps, mp4_encoder)) {}

VideoWriter::~VideoWriter() = default;

void VideoWriter::write(const std::uint8_t* rgba) { encoder_->write(rgba); }
void VideoWriter::finish() { encoder_->finish(); }
std::string VideoWriter::codec() const { return encoder_->codec(); }

}  // namespace kinema::video
