// The video encoder on made-up frames, read back through FFmpeg: the frame
// count, size and rate asked for, pictures that follow the input, and files
// written whole or not at all.
#include <gtest/gtest.h>

#include <filesystem>

#include "kinema/runtime/error.h"
#include "kinema/video/gif_palette.h"
#include "kinema/video/video_writer.h"
#include "test_assets.h"
#include "video_probe.h"

using kinema::video::VideoWriter;

namespace {

// A frame: a dark background with a bright square at x = offset and a
// left-to-right gradient band below it (smooth shading, for the palette).
std::vector<std::uint8_t> frame(int width, int height, int offset) {
  std::vector<std::uint8_t> rgba(std::size_t(width) * height * 4);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = &rgba[(std::size_t(y) * width + x) * 4];
      const bool square = x >= offset && x < offset + width / 4 && y < height / 2 && y >= height / 4;
      const bool band = y >= 3 * height / 4;
      p[0] = square ? 240 : band ? std::uint8_t(255 * x / width) : 30;
      p[1] = square ? 200 : band ? 80 : 33;
      p[2] = square ? 40 : band ? std::uint8_t(255 - 255 * x / width) : 41;
      p[3] = 255;
    }
  return rgba;
}

void write_video(const std::string& path, int width, int height, double fps, int frames, const std::string& encoder = "") {
  VideoWriter writer(path, width, height, fps, encoder);
  for (int k = 0; k < frames; ++k) writer.write(frame(width, height, k * (width / 2) / std::max(1, frames - 1)).data());
  writer.finish();
}

// The gradient band's first pixel row, through the file (RGB).
double band_error(const kinema_test::DecodedVideo& video, int k) {
  const std::vector<std::uint8_t> want = frame(video.width, video.height, 0);
  double sum = 0;
  const int y = 7 * video.height / 8;
  for (int x = 0; x < video.width; ++x)
    for (int c = 0; c < 3; ++c)
      sum += std::abs(int(video.frames[k][(std::size_t(y) * video.width + x) * 3 + c]) -
                      int(want[(std::size_t(y) * video.width + x) * 4 + c]));
  return sum / (3.0 * video.width);
}

}  // namespace

TEST(VideoWriter, Mp4HasTheFramesSizeAndRateAskedFor) {
  const std::string dir = kinema_test::scratch_dir("video_writer_mp4");
  const std::string path = dir + "/clip.mp4";
  write_video(path, 160, 96, 30.0, 31);
  const auto video = kinema_test::decode_video(path);
  EXPECT_EQ(video.codec, "h264") << "Debian's FFmpeg carries libx264";
  EXPECT_EQ(video.frames.size(), 31u);
  EXPECT_EQ(video.width, 160);
  EXPECT_EQ(video.height, 96);
  EXPECT_DOUBLE_EQ(video.fps, 30.0);
  EXPECT_NEAR(video.seconds, 31 / 30.0, 1e-6);
  EXPECT_GT(kinema_test::mean_difference(video.frames.front(), video.frames.back()), 5.0) << "the square moved";
  EXPECT_LT(kinema_test::mean_difference(video.frames[10], video.frames[11]), 5.0);
  EXPECT_LT(band_error(video, 0), 6.0) << "yuv420p keeps a smooth gradient close";
}

TEST(VideoWriter, GifHasTheFramesSizeAndRateAskedForInAPaletteThatKeepsGradients) {
  const std::string dir = kinema_test::scratch_dir("video_writer_gif");
  const std::string path = dir + "/clip.gif";
  write_video(path, 120, 80, 30.0, 20);
  const auto video = kinema_test::decode_video(path);
  EXPECT_EQ(video.codec, "gif");
  EXPECT_EQ(video.frames.size(), 20u);
  EXPECT_EQ(video.width, 120);
  EXPECT_EQ(video.height, 80);
  // GIF delays are whole centiseconds: 30 fps is 3 or 4 of them, 1/30 s on average.
  EXPECT_NEAR(video.seconds, 20 / 30.0, 0.011);
  EXPECT_GT(kinema_test::mean_difference(video.frames.front(), video.frames.back()), 5.0);
  EXPECT_LT(band_error(video, 0), 6.0);
  // The background is an exact palette colour: undithered.
  const std::uint8_t* corner = video.frames[5].data();
  EXPECT_EQ(int(corner[0]), 30);
  EXPECT_EQ(int(corner[1]), 33);
  EXPECT_EQ(int(corner[2]), 41);
}

TEST(VideoWriter, Mpeg4TheFallbackWithoutLibx264HasTheFramesSizeAndRateAskedFor) {
  const std::string dir = kinema_test::scratch_dir("video_writer_mpeg4");
  const std::string path = dir + "/clip.mp4";
  write_video(path, 160, 96, 24.0, 25, "mpeg4");
  const auto video = kinema_test::decode_video(path);
  EXPECT_EQ(video.codec, "mpeg4");
  EXPECT_EQ(video.frames.size(), 25u);
  EXPECT_EQ(video.width, 160);
  EXPECT_DOUBLE_EQ(video.fps, 24.0);
  EXPECT_GT(kinema_test::mean_difference(video.frames.front(), video.frames.back()), 5.0);
  EXPECT_LT(band_error(video, 0), 8.0);
}

TEST(VideoWriter, AnOddSizeForMp4IsAnErrorNamingTheFile) {
  const std::string dir = kinema_test::scratch_dir("video_writer_odd");
  try {
    VideoWriter writer(dir + "/odd.mp4", 161, 96, 30.0);
    FAIL() << "an odd width was accepted";
  } catch (const kinema::Error& e) {
    EXPECT_EQ(e.file(), dir + "/odd.mp4");
    EXPECT_NE(e.problem().find("even"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  EXPECT_NO_THROW(VideoWriter(dir + "/odd.gif", 161, 97, 30.0)) << "GIF takes any size";
}

TEST(VideoWriter, AnotherExtensionIsAnErrorNamingIt) {
  const std::string dir = kinema_test::scratch_dir("video_writer_extension");
  try {
    VideoWriter writer(dir + "/clip.avi", 64, 64, 30.0);
    FAIL() << ".avi was accepted";
  } catch (const kinema::Error& e) {
    EXPECT_EQ(e.file(), dir + "/clip.avi");
    EXPECT_NE(e.problem().find(".avi"), std::string::npos) << e.what();
  }
}

TEST(VideoWriter, AMissingFolderIsAnErrorNamingTheFile) {
  const std::string dir = kinema_test::scratch_dir("video_writer_folder");
  EXPECT_THROW(VideoWriter(dir + "/no/such/clip.mp4", 64, 64, 30.0), kinema::Error);
  EXPECT_THROW(VideoWriter(dir + "/clip.mp4", 64, 64, 0.0), kinema::Error) << "a rate of 0";
}

TEST(VideoWriter, AnUnfinishedVideoLeavesNoFileBehind) {
  const std::string dir = kinema_test::scratch_dir("video_writer_unfinished");
  {
    VideoWriter writer(dir + "/clip.mp4", 64, 64, 30.0);
    writer.write(frame(64, 64, 0).data());
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << "neither the video nor its temporary file";
}

TEST(VideoWriter, FinishingReplacesAnOldFileWhole) {
  const std::string dir = kinema_test::scratch_dir("video_writer_replace");
  const std::string path = dir + "/clip.gif";
  write_video(path, 64, 48, 30.0, 3);
  write_video(path, 64, 48, 30.0, 5);
  EXPECT_EQ(kinema_test::decode_video(path).frames.size(), 5u);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1);
}

TEST(GifPalette, KeepsTheCommonColoursExactAndMapsTheRestNearby) {
  const std::vector<std::uint8_t> image = frame(200, 100, 20);
  const kinema::video::GifPalette palette(image.data(), 200, 100);
  std::vector<std::uint8_t> indices(200 * 100);
  palette.map(image.data(), 200, 100, indices.data(), 200);
  EXPECT_EQ(palette.argb()[indices[0]], 0xFF1E2129u) << "the background, exactly";
  EXPECT_EQ(palette.argb()[kinema::video::GifPalette::kTransparent] >> 24, 0u);
  double error = 0;
  for (int i = 0; i < 200 * 100; ++i) {
    EXPECT_NE(indices[i], kinema::video::GifPalette::kTransparent);
    const std::uint32_t c = palette.argb()[indices[i]];
    error += std::abs(int((c >> 16) & 255) - image[4 * i]) + std::abs(int((c >> 8) & 255) - image[4 * i + 1]) +
             std::abs(int(c & 255) - image[4 * i + 2]);
  }
  EXPECT_LT(error / (3.0 * 200 * 100), 4.0);
}
