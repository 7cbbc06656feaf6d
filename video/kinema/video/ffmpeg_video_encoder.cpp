// The FFmpeg half of VideoWriter (video_writer.h), built as the module
// libkinema_video_ffmpeg.so: only a command that writes a video loads FFmpeg
// and the hundred-odd libraries it pulls in.
#include "kinema/video/video_encoder.h"
#include "kinema/video/video_writer.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <unistd.h>

#include "kinema/runtime/error.h"
#include "kinema/video/gif_palette.h"

namespace kinema::video {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxSide = 8192;

std::string av_error(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

// RAII for every FFmpeg object the writer holds.
struct OutputDeleter {
  void operator()(AVFormatContext* f) const {
    if (f->pb) avio_closep(&f->pb);
    avformat_free_context(f);
  }
};
struct CodecDeleter {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameDeleter {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketDeleter {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct ScaleDeleter {
  void operator()(SwsContext* s) const { sws_freeContext(s); }
};

struct State {
  std::string path, temporary;
  VideoFormat format = VideoFormat::Mp4;
  int width = 0, height = 0;
  std::unique_ptr<AVFormatContext, OutputDeleter> output;
  std::unique_ptr<AVCodecContext, CodecDeleter> codec;
  std::unique_ptr<AVFrame, FrameDeleter> frame;
  std::unique_ptr<AVPacket, PacketDeleter> packet;
  std::unique_ptr<SwsContext, ScaleDeleter> scale;  // RGBA -> yuv420p (mp4)
  std::optional<GifPalette> palette;                // chosen at the first frame (gif)
  AVStream* stream = nullptr;                        // owned by `output`
  std::int64_t next_pts = 0;
  bool created = false;  // the temporary file exists
  bool finished = false;

  // Unfinished (a failure, or destroyed early): the temporary file goes.
  ~State() {
    if (finished || !created) return;
    output.reset();
    std::error_code ignored;
    fs::remove(temporary, ignored);
  }

  [[noreturn]] void fail(const std::string& problem) const { throw Error(path, "", problem); }
  void check(int code, const char* what) const {
    if (code < 0) fail(std::string(what) + ": " + av_error(code));
  }

  // Sends a frame (nullptr: flush) and writes every packet the encoder has ready.
  void encode(const AVFrame* input) {
    check(avcodec_send_frame(codec.get(), input), "encoding a frame");
    for (;;) {
      const int status = avcodec_receive_packet(codec.get(), packet.get());
      if (status == AVERROR(EAGAIN) || status == AVERROR_EOF) return;
      check(status, "encoding a frame");
      av_packet_rescale_ts(packet.get(), codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      check(av_interleaved_write_frame(output.get(), packet.get()), "writing a frame");
    }
  }
};

class FfmpegVideoEncoder final : public VideoEncoder {
 public:
  FfmpegVideoEncoder(const std::string& path, int width, int height, double fps, const std::string& mp4_encoder);
  void write(const std::uint8_t* rgba) override;
  void finish() override;
  std::string codec() const override { return state_.codec->codec->name; }

 private:
  State state_;
};

FfmpegVideoEncoder::FfmpegVideoEncoder(const std::string& path, int width, int height, double fps,
                                       const std::string& mp4_encoder) {
  State& s = state_;
  // FFmpeg's own notes (libx264's statistics) would bury the progress bar; errors come as kinema::Error.
  av_log_set_level(AV_LOG_ERROR);
  s.path = path;
  s.width = width;
  s.height = height;
  const auto format = video_format(path);
  if (!format) s.fail("a video must end in .mp4 or .gif, not \"" + fs::path(path).extension().string() + "\"");
  s.format = *format;
  if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide)
    s.fail("frame size " + std::to_string(width) + "x" + std::to_string(height) + " is outside 1 to " +
           std::to_string(kMaxSide) + " a side");
  if (s.format == VideoFormat::Mp4 && (width % 2 || height % 2))
    s.fail("MP4 (yuv420p) needs even sides, not " + std::to_string(width) + "x" + std::to_string(height));
  if (!(fps > 0.0 && fps <= 1000.0)) s.fail("the frame rate must lie in (0, 1000] frames per second");

  const fs::path target(path);
  if (!target.parent_path().empty() && !fs::is_directory(target.parent_path()))
    s.fail("the folder " + target.parent_path().string() + " does not exist");
  s.temporary = (target.parent_path() / ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()))).string();

  const char* muxer = s.format == VideoFormat::Mp4 ? "mp4" : "gif";
  AVFormatContext* output = nullptr;
  s.check(avformat_alloc_output_context2(&output, nullptr, muxer, s.temporary.c_str()), "no muxer");
  s.output.reset(output);

  const AVCodec* encoder = nullptr;
  if (s.format == VideoFormat::Gif) encoder = avcodec_find_encoder(AV_CODEC_ID_GIF);
  else if (!mp4_encoder.empty()) {
    if (mp4_encoder != "libx264" && mp4_encoder != "mpeg4") s.fail("no MP4 encoder \"" + mp4_encoder + "\"");
    encoder = avcodec_find_encoder_by_name(mp4_encoder.c_str());
  } else if (!(encoder = avcodec_find_encoder_by_name("libx264"))) encoder = avcodec_find_encoder(AV_CODEC_ID_MPEG4);
  if (!encoder)
    s.fail("this FFmpeg has no " + (s.format == VideoFormat::Gif ? std::string("GIF") : mp4_encoder.empty() ? "H.264 or MPEG-4" : mp4_encoder) + " encoder");

  s.codec.reset(avcodec_alloc_context3(encoder));
  if (!s.codec) s.fail("out of memory");
  const AVRational rate = av_d2q(fps, 1000000);
  s.codec->width = width;
  s.codec->height = height;
  s.codec->time_base = av_inv_q(rate);
  s.codec->framerate = rate;
  s.codec->pix_fmt = s.format == VideoFormat::Gif ? AV_PIX_FMT_PAL8 : AV_PIX_FMT_YUV420P;
  if (std::strcmp(encoder->name, "libx264") == 0) {
    av_opt_set(s.codec->priv_data, "preset", "medium", 0);
    av_opt_set(s.codec->priv_data, "crf", "20", 0);
  } else if (encoder->id == AV_CODEC_ID_MPEG4) {
    // Constant quality: FFmpeg's mpeg4 otherwise aims at 200 kbit/s whatever the size.
    s.codec->flags |= AV_CODEC_FLAG_QSCALE;
    s.codec->global_quality = FF_QP2LAMBDA * 3;
    s.codec->gop_size = 12;
  }
  if (s.output->oformat->flags & AVFMT_GLOBALHEADER) s.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  s.check(avcodec_open2(s.codec.get(), encoder, nullptr), "opening the encoder");

  s.stream = avformat_new_stream(s.output.get(), nullptr);
  if (!s.stream) s.fail("out of memory");
  s.stream->time_base = s.codec->time_base;
  s.stream->avg_frame_rate = rate;
  s.stream->r_frame_rate = rate;
  s.check(avcodec_parameters_from_context(s.stream->codecpar, s.codec.get()), "stream parameters");

  s.frame.reset(av_frame_alloc());
  s.packet.reset(av_packet_alloc());
  if (!s.frame || !s.packet) s.fail("out of memory");
  s.frame->format = s.codec->pix_fmt;
  s.frame->width = width;
  s.frame->height = height;
  s.check(av_frame_get_buffer(s.frame.get(), 0), "allocating a frame");
  if (s.format == VideoFormat::Mp4) {
    s.scale.reset(sws_getContext(width, height, AV_PIX_FMT_RGBA, width, height, AV_PIX_FMT_YUV420P, SWS_BICUBIC, nullptr,
                                 nullptr, nullptr));
    if (!s.scale) s.fail("no RGBA to yuv420p conversion");
  }

  const int opened = avio_open(&s.output->pb, s.temporary.c_str(), AVIO_FLAG_WRITE);
  if (opened < 0) s.fail("cannot write: " + av_error(opened));
  s.created = true;
  s.check(avformat_write_header(s.output.get(), nullptr), "writing the header");
}

void FfmpegVideoEncoder::write(const std::uint8_t* rgba) {
  State& s = state_;
  if (s.finished) s.fail("a frame after the end of the video");
  s.check(av_frame_make_writable(s.frame.get()), "allocating a frame");
  if (s.format == VideoFormat::Mp4) {
    const std::uint8_t* planes[1] = {rgba};
    const int strides[1] = {4 * s.width};
    sws_scale(s.scale.get(), planes, strides, 0, s.height, s.frame->data, s.frame->linesize);
  } else {
    if (!s.palette) s.palette.emplace(rgba, s.width, s.height);
    s.palette->map(rgba, s.width, s.height, s.frame->data[0], s.frame->linesize[0]);
    std::memcpy(s.frame->data[1], s.palette->argb().data(), AVPALETTE_SIZE);
  }
  s.frame->pts = s.next_pts++;
  s.encode(s.frame.get());
}

void FfmpegVideoEncoder::finish() {
  State& s = state_;
  if (s.finished) return;
  if (s.next_pts == 0) s.fail("a video needs at least one frame");
  s.encode(nullptr);
  s.check(av_write_trailer(s.output.get()), "writing the trailer");
  const int closed = avio_closep(&s.output->pb);
  if (closed < 0) s.fail("write failed: " + av_error(closed));
  std::error_code error;
  fs::rename(s.temporary, s.path, error);
  if (error) s.fail("cannot replace the file: " + error.message());
  s.finished = true;
}

}  // namespace

}  // namespace kinema::video

extern "C" kinema::video::VideoEncoder* kinema_open_video_encoder(const std::string& path, int width, int height,
                                                                  double fps, const std::string& mp4_encoder) {
  return new kinema::video::FfmpegVideoEncoder(path, width, height, fps, mp4_encoder);
}
