// Whole-file reading with a size limit, references confined to a folder, and
// writes that leave a file whole or untouched.
#include "kinema/offline/file_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "kinema/runtime/error.h"
#include "test_assets.h"

using namespace kinema;
namespace fs = std::filesystem;

namespace {

void write_plain(const fs::path& path, const std::string& content) {
  std::ofstream(path, std::ios::binary) << content;
}

std::string read_plain(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::vector<std::string> names_in(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

TEST(ReadFile, ReturnsEveryByteIncludingNulls) {
  const fs::path dir = kinema_test::scratch_dir("ReadFile.ReturnsEveryByte");
  const std::string bytes("a\0b\r\n\xff", 6);
  write_plain(dir / "f.bin", bytes);
  EXPECT_EQ(read_file((dir / "f.bin").string()), bytes);
}

TEST(ReadFile, ReadsAnEmptyFile) {
  const fs::path dir = kinema_test::scratch_dir("ReadFile.ReadsAnEmptyFile");
  write_plain(dir / "empty", "");
  EXPECT_EQ(read_file((dir / "empty").string()), "");
}

TEST(ReadFile, RefusesFilesOverTheLimitNamingBothSizes) {
  const fs::path dir = kinema_test::scratch_dir("ReadFile.RefusesFilesOverTheLimit");
  write_plain(dir / "f", "0123456789");
  try {
    read_file((dir / "f").string(), 9);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), (dir / "f").string());
    EXPECT_NE(e.problem().find("10 bytes"), std::string::npos) << e.what();
    EXPECT_NE(e.problem().find("9"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_file((dir / "f").string(), 10), "0123456789");
}

TEST(ReadFile, MissingFileSaysItCannotBeOpened) {
  const fs::path dir = kinema_test::scratch_dir("ReadFile.MissingFile");
  const std::string path = (dir / "nothing.json").string();
  try {
    read_file(path);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(e.problem().find("cannot open"), std::string::npos) << e.what();
    EXPECT_NE(e.problem().find("No such file"), std::string::npos) << e.what();
  }
}

TEST(ReadFile, RefusesAFolder) {
  const fs::path dir = kinema_test::scratch_dir("ReadFile.RefusesAFolder");
  EXPECT_THROW(read_file(dir.string()), Error);
}

TEST(ResolveRelative, AcceptsAFileInASubfolder) {
  const fs::path dir = kinema_test::scratch_dir("ResolveRelative.AcceptsSubfolder");
  const std::string referrer = (dir / "model.gltf").string();
  EXPECT_EQ(fs::path(resolve_relative(referrer, "sub/x.bin")), dir / "sub" / "x.bin");
}

TEST(ResolveRelative, AcceptsADetourThatStaysInside) {
  const fs::path dir = kinema_test::scratch_dir("ResolveRelative.AcceptsDetour");
  EXPECT_EQ(fs::path(resolve_relative((dir / "model.gltf").string(), "a/../x.bin")), dir / "x.bin");
}

TEST(ResolveRelative, ResolvesBesideAReferrerWithNoFolder) {
  EXPECT_EQ(resolve_relative("model.json", "model.ply"), "model.ply");
}

TEST(ResolveRelative, RejectsTheParentFolder) {
  const fs::path dir = kinema_test::scratch_dir("ResolveRelative.RejectsParent");
  EXPECT_THROW(resolve_relative((dir / "model.gltf").string(), "../x"), Error);
}

TEST(ResolveRelative, RejectsAnEscapeThroughASubfolder) {
  const fs::path dir = kinema_test::scratch_dir("ResolveRelative.RejectsEscape");
  EXPECT_THROW(resolve_relative((dir / "model.gltf").string(), "a/../../x"), Error);
}

TEST(ResolveRelative, RejectsASiblingFolderWithACommonPrefix) {
  // "<dir>-other" starts with the same characters as "<dir>" but is outside it.
  const fs::path dir = kinema_test::scratch_dir("ResolveRelative.RejectsSibling");
  const std::string sibling = "../" + dir.filename().string() + "-other/x";
  EXPECT_THROW(resolve_relative((dir / "model.gltf").string(), sibling), Error);
}

TEST(ResolveRelative, RejectsAnAbsolutePath) {
  const fs::path dir = kinema_test::scratch_dir("ResolveRelative.RejectsAbsolute");
  try {
    resolve_relative((dir / "model.gltf").string(), "/etc/passwd");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), (dir / "model.gltf").string());
    EXPECT_NE(e.problem().find("absolute"), std::string::npos) << e.what();
  }
}

TEST(ResolveRelative, RejectsAnEmptyReference) {
  EXPECT_THROW(resolve_relative("model.gltf", ""), Error);
}

TEST(WriteFileAtomically, CreatesTheFileWithExactlyTheContent) {
  const fs::path dir = kinema_test::scratch_dir("WriteFileAtomically.Creates");
  const std::string content("x\0y\n", 4);
  write_file_atomically((dir / "out.obj").string(), content);
  EXPECT_EQ(read_plain(dir / "out.obj"), content);
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"out.obj"});
}

TEST(WriteFileAtomically, ReplacesAnOldFileAndLeavesNoTemporary) {
  const fs::path dir = kinema_test::scratch_dir("WriteFileAtomically.Replaces");
  write_plain(dir / "out.obj", "old content that is longer");
  write_file_atomically((dir / "out.obj").string(), "new");
  EXPECT_EQ(read_plain(dir / "out.obj"), "new");
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"out.obj"});
}

TEST(WriteFileAtomically, FailsIntoAMissingFolderCreatingNothing) {
  const fs::path dir = kinema_test::scratch_dir("WriteFileAtomically.MissingFolder");
  const std::string path = (dir / "no-such-folder" / "out.obj").string();
  try {
    write_file_atomically(path, "data");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), path);
  }
  EXPECT_TRUE(names_in(dir).empty());
}

TEST(WriteFileAtomically, FailedReplaceLeavesTheOldTargetAndNoTemporary) {
  // The target is a non-empty folder: the rename must fail, the folder and its
  // file must survive, and the temporary beside it must be gone.
  const fs::path dir = kinema_test::scratch_dir("WriteFileAtomically.FailedReplace");
  fs::create_directory(dir / "out.obj");
  write_plain(dir / "out.obj" / "keep", "old");
  EXPECT_THROW(write_file_atomically((dir / "out.obj").string(), "new"), Error);
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"out.obj"});
  EXPECT_EQ(read_plain(dir / "out.obj" / "keep"), "old");
}
