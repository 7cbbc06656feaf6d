#pragma once
// Video files from RGBA frames, through FFmpeg's libraries (libavcodec,
// libavformat, libswscale), which a module loads on the first video
// (video_encoder.h): a command that writes none does not load FFmpeg.
//
// Inputs:
//   path           ends in .mp4 or .gif (any case): the container and codec
//                    .mp4  H.264 through libx264 where this FFmpeg has it, else
//                          MPEG-4 Part 2 (FFmpeg's own mpeg4); yuv420p, so both
//                          sides must be even
//                    .gif  FFmpeg's GIF encoder, one palette from the first
//                          frame (gif_palette.h), looping
//   width, height  frame size in pixels, 1 to 8192
//   fps            frames per second, in (0, 1000]
//   mp4_encoder    for .mp4: "libx264" or "mpeg4" to insist on one (tests of
//                  the fallback); empty: libx264 where present, else mpeg4
// Outputs:
//   write()        appends one frame: width·height·4 bytes, rows top to bottom
//   finish()       flushes the encoder, writes the trailer and renames the
//                  temporary file (.NAME.tmpPID beside it) onto `path`
// A writer destroyed before finish() removes its temporary file: `path` is
// written whole or not at all. Every failure is a kinema::Error naming `path`,
// a module that cannot be loaded among them.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace kinema::video {

class VideoEncoder;

enum class VideoFormat { Mp4, Gif };

// The format a path's extension names; nullopt for any other extension.
std::optional<VideoFormat> video_format(const std::string& path);

class VideoWriter {
 public:
  VideoWriter(const std::string& path, int width, int height, double fps, const std::string& mp4_encoder = "");
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  void write(const std::uint8_t* rgba);
  void finish();
  // The encoder in use: "libx264", "mpeg4" or "gif".
  std::string codec() const;

 private:
  std::unique_ptr<VideoEncoder> encoder_;
};

}  // namespace kinema::video
