// Assimp and FFmpeg (with the hundred-odd libraries FFmpeg pulls in) are
// modules loaded on first use (engine/kinema/offline/module.h): a command
// loads Assimp only to read an FBX, Collada, BVH, OBJ or PLY (in its importer
// child), and FFmpeg only to write a video. The dynamic loader's own log
// (LD_DEBUG=files, on stderr, also the child's) says which objects a
// command opened.
#include <gtest/gtest.h>

#include <fstream>

#include "cli_run.h"
#include "engine/bvh_walk.h"
#include "test_assets.h"

using kinema_test::quoted;

namespace {

kinema_test::CliResult traced(const std::string& arguments) {
  return kinema_test::run_command("LD_DEBUG=files " + quoted(KINEMA_CLI_PATH) + " " + arguments);
}

bool opened(const kinema_test::CliResult& r, const std::string& library) {
  return r.output.find("file=" + library) != std::string::npos;
}

}  // namespace

TEST(ModulesCli, ACommandLoadsAssimpOrFfmpegOnlyWhenItReadsOrWritesWithThem) {
  const std::string dir = kinema_test::scratch_dir("module_cli");
  const std::string scene = quoted(kinema_test::source_path("assets/default/figure.json"));

  const auto help = traced("--help");
  ASSERT_EQ(help.status, 0) << help.output;
  ASSERT_TRUE(opened(help, "libstdc++")) << "the loader's log is there:\n" << help.output;
  EXPECT_FALSE(opened(help, "libavcodec")) << help.output;
  EXPECT_FALSE(opened(help, "libassimp")) << help.output;

  const auto info = traced("info " + scene);
  ASSERT_EQ(info.status, 0) << info.output;
  EXPECT_FALSE(opened(info, "libavcodec")) << info.output;
  EXPECT_FALSE(opened(info, "libassimp")) << info.output;

  const std::string bvh = dir + "/walk.bvh";
  std::ofstream(bvh) << bvh_walk::bvh_text();
  const auto imported = traced("info " + quoted(bvh));
  ASSERT_EQ(imported.status, 0) << imported.output;
  EXPECT_NE(imported.output.find("/libkinema_assimp.so"), std::string::npos) << imported.output;
  EXPECT_NE(imported.output.find("libassimp.so"), std::string::npos) << imported.output;
  EXPECT_FALSE(opened(imported, "libavcodec")) << imported.output;

  const auto video = traced("render " + scene + " --frames 2 --size 64x48 --out " + quoted(dir + "/two.gif"));
  ASSERT_EQ(video.status, 0) << video.output;
  EXPECT_NE(video.output.find("/libkinema_video_ffmpeg.so"), std::string::npos) << video.output;
  EXPECT_NE(video.output.find("libavcodec.so"), std::string::npos) << video.output;
}
