#pragma once
// Reads a video back through FFmpeg's libraries (the ones kinema_video writes
// with), for tests: every frame decoded to RGB, the size, the stream's frame
// rate and the time the frames span.
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace kinema_test {

struct DecodedVideo {
  std::string codec;  // the decoder's name: h264, mpeg4, gif
  int width = 0, height = 0;
  double fps = 0;      // the stream's average frame rate
  double seconds = 0;  // from the first frame's start to the last one's end
  std::vector<std::vector<std::uint8_t>> frames;  // RGB, width·height·3 bytes each
};

// The mean absolute difference of two frames' bytes, 0 to 255.
inline double mean_difference(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  if (a.size() != b.size() || a.empty()) return 255.0;
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += std::abs(int(a[i]) - int(b[i]));
  return sum / a.size();
}

inline DecodedVideo decode_video(const std::string& path) {
  auto fail = [&](const std::string& what) -> DecodedVideo { throw std::runtime_error(path + ": " + what); };
  AVFormatContext* raw = nullptr;
  if (avformat_open_input(&raw, path.c_str(), nullptr, nullptr) < 0) return fail("cannot open");
  std::unique_ptr<AVFormatContext, void (*)(AVFormatContext*)> input(raw, [](AVFormatContext* f) { avformat_close_input(&f); });
  if (avformat_find_stream_info(input.get(), nullptr) < 0) return fail("no stream info");
  const AVCodec* decoder = nullptr;
  const int index = av_find_best_stream(input.get(), AVMEDIA_TYPE_VIDEO, -1, -1, &decoder, 0);
  if (index < 0 || !decoder) return fail("no video stream");
  const AVStream* stream = input->streams[index];
  std::unique_ptr<AVCodecContext, void (*)(AVCodecContext*)> codec(avcodec_alloc_context3(decoder),
                                                                   [](AVCodecContext* c) { avcodec_free_context(&c); });
  avcodec_parameters_to_context(codec.get(), stream->codecpar);
  if (avcodec_open2(codec.get(), decoder, nullptr) < 0) return fail("cannot open the decoder");
  std::unique_ptr<AVFrame, void (*)(AVFrame*)> frame(av_frame_alloc(), [](AVFrame* f) { av_frame_free(&f); });
  std::unique_ptr<AVPacket, void (*)(AVPacket*)> packet(av_packet_alloc(), [](AVPacket* p) { av_packet_free(&p); });

  DecodedVideo video;
  video.codec = decoder->name;
  video.width = stream->codecpar->width;
  video.height = stream->codecpar->height;
  video.fps = av_q2d(stream->avg_frame_rate);
  std::int64_t first = AV_NOPTS_VALUE, last_end = 0;
  SwsContext* scale = nullptr;
  auto receive = [&] {
    while (avcodec_receive_frame(codec.get(), frame.get()) == 0) {
      const std::int64_t pts = frame->best_effort_timestamp;
      if (first == AV_NOPTS_VALUE) first = pts;
      last_end = std::max(last_end, pts + frame->pkt_duration);
      scale = sws_getCachedContext(scale, frame->width, frame->height, AVPixelFormat(frame->format), frame->width,
                                   frame->height, AV_PIX_FMT_RGB24, SWS_POINT, nullptr, nullptr, nullptr);
      std::vector<std::uint8_t> rgb(std::size_t(frame->width) * frame->height * 3);
      std::uint8_t* planes[1] = {rgb.data()};
      const int strides[1] = {3 * frame->width};
      sws_scale(scale, frame->data, frame->linesize, 0, frame->height, planes, strides);
      video.frames.push_back(std::move(rgb));
    }
  };
  while (av_read_frame(input.get(), packet.get()) >= 0) {
    if (packet->stream_index == index) {
      avcodec_send_packet(codec.get(), packet.get());
      receive();
    }
    av_packet_unref(packet.get());
  }
  avcodec_send_packet(codec.get(), nullptr);
  receive();
  sws_freeContext(scale);
  video.seconds = first == AV_NOPTS_VALUE ? 0.0 : (last_end - first) * av_q2d(stream->time_base);
  return video;
}

}  // namespace kinema_test
