// `kinema render --out X.mp4|X.gif`: the default scene's clip played into a
// video, read back through FFmpeg's libraries, with the frames, size and rate
// asked for; bad outputs are errors that name the file and leave nothing.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_run.h"
#include "test_assets.h"
#include "video_probe.h"

using kinema_test::quoted;
using kinema_test::run_kinema;

namespace {

// The default scene: a figure whose 4-second clip waves its arm.
std::string scene() { return quoted(kinema_test::source_path("assets/default/figure.json")); }

}  // namespace

TEST(PlayblastCli, RenderWritesAnMp4WithTheFramesSizeAndRateAskedFor) {
  const std::string dir = kinema_test::scratch_dir("playblast_cli_mp4");
  const std::string out = dir + "/clip.mp4";
  const auto result = run_kinema("render " + scene() + " --frames 24 --size 128x96 --out " + quoted(out));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("] 24/24 frames"), std::string::npos) << "a progress bar on stderr:\n" << result.output;
  EXPECT_NE(result.output.find("libx264"), std::string::npos) << result.output;
  const auto video = kinema_test::decode_video(out);
  EXPECT_EQ(video.codec, "h264");
  EXPECT_EQ(video.frames.size(), 24u);
  EXPECT_EQ(video.width, 128);
  EXPECT_EQ(video.height, 96);
  EXPECT_DOUBLE_EQ(video.fps, 30.0) << "the editor's timeline rate";
  EXPECT_GT(kinema_test::mean_difference(video.frames[0], video.frames[8]), 0.5) << "the arm moved";
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1)
      << "no temporary file stays";
}

TEST(PlayblastCli, RenderWritesAGifAtTheRateGiven) {
  const std::string dir = kinema_test::scratch_dir("playblast_cli_gif");
  const std::string out = dir + "/clip.gif";
  const auto result = run_kinema("render " + scene() + " --frames 12 --fps 12 --size 120x90 --out " + quoted(out));
  ASSERT_EQ(result.status, 0) << result.output;
  const auto video = kinema_test::decode_video(out);
  EXPECT_EQ(video.codec, "gif");
  EXPECT_EQ(video.frames.size(), 12u);
  EXPECT_EQ(video.width, 120);
  EXPECT_EQ(video.height, 90);
  EXPECT_NEAR(video.seconds, 1.0, 0.011) << "12 frames at 12 fps";
  EXPECT_GT(kinema_test::mean_difference(video.frames[0], video.frames[3]), 0.5);
}

TEST(PlayblastCli, AVideoWithoutFramesTakesTheClipsOwnFrames) {
  const std::string dir = kinema_test::scratch_dir("playblast_cli_default_frames");
  const std::string out = dir + "/clip.mp4";
  const auto result = run_kinema("render " + scene() + " --size 64x48 --out " + quoted(out));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_EQ(kinema_test::decode_video(out).frames.size(), 121u) << "4 s at 30 fps, and the last key";
}

TEST(PlayblastCli, AnUnknownExtensionIsAnErrorNamingTheFile) {
  const std::string dir = kinema_test::scratch_dir("playblast_cli_extension");
  const std::string out = dir + "/clip.avi";
  const auto result = run_kinema("render " + scene() + " --frames 3 --size 64x48 --out " + quoted(out));
  EXPECT_EQ(result.status, 1) << result.output;
  EXPECT_NE(result.output.find("kinema: error: " + out + ": "), std::string::npos) << result.output;
  EXPECT_NE(result.output.find(".mp4"), std::string::npos) << "it says what works:\n" << result.output;
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(PlayblastCli, AFolderThatDoesNotExistIsAnErrorNamingTheFile) {
  const std::string dir = kinema_test::scratch_dir("playblast_cli_folder");
  const std::string out = dir + "/missing/clip.gif";
  const auto result = run_kinema("render " + scene() + " --frames 3 --size 64x48 --out " + quoted(out));
  EXPECT_EQ(result.status, 1) << result.output;
  EXPECT_NE(result.output.find("kinema: error: " + out + ": "), std::string::npos) << result.output;
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(PlayblastCli, AnOddSizeForMp4IsAnError) {
  const std::string dir = kinema_test::scratch_dir("playblast_cli_odd");
  const std::string out = dir + "/clip.mp4";
  const auto result = run_kinema("render " + scene() + " --frames 3 --size 65x48 --out " + quoted(out));
  EXPECT_EQ(result.status, 1) << result.output;
  EXPECT_NE(result.output.find("even"), std::string::npos) << result.output;
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(PlayblastCli, FpsWithoutAVideoIsAUsageError) {
  const std::string dir = kinema_test::scratch_dir("playblast_cli_fps");
  EXPECT_EQ(run_kinema("render " + scene() + " --fps 24 --out " + quoted(dir + "/f.png")).status, 2);
  EXPECT_EQ(run_kinema("render " + scene() + " --fps 0 --out " + quoted(dir + "/c.mp4")).status, 2);
}
