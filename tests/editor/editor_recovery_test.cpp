// Crash recovery in the real editor under real X input (editor_harness.h):
// edits made with the mouse and keyboard survive `kill -9` and come back with
// Recover; Discard, a damaged recovery file, starting with no file, and the
// --recover / --discard-recovery flags. Every editor here keeps its recovery
// files in the test's own XDG_STATE_HOME.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "editor/recovery/recovery_store.h"
#include "editor_harness.h"
#include "kinema/document/document_file.h"
#include "kinema/offline/file_io.h"

namespace fs = std::filesystem;
using kinema_test::Editor;

namespace {

std::string figure() { return kinema_test::source_path("assets/default/figure.json"); }

// A saved document on the default figure, in the test's folder.
std::string saved_document(const std::string& dir) {
  kinema::Document doc = kinema::open_document(figure());
  const std::string path = dir + "/shot.kinema";
  kinema::save_document(doc, path);
  return path;
}

// The XDG_STATE_HOME of an editor the harness starts with scratch folder `dir`.
std::string state_home_of(const std::string& dir) { return dir + "/xdg-state"; }

// A recovery file as a crashed editor leaves it: the document at `path` with
// bone 2 bent; `document` is what recovering it must give.
std::string leave_recovery(const std::string& state_home, const std::string& path, nlohmann::json& document) {
  kinema::Document doc = kinema::open_document(path);
  doc.state.skeleton[2].xzx = Eigen::Vector3d(0, 21.5, 0);
  doc.state.posed[2] = 1;
  const std::string file = kinema::editor::recovery_file(state_home + "/kinema", doc);
  kinema::editor::write_recovery(file, doc);
  document = nlohmann::json::parse(kinema::document_to_json(doc, path));
  return file;
}

// The document part of a recovery file, without what only a recovery file has
// (its rig path is relative to the state folder; what it recovers).
nlohmann::json recovered_part(const std::string& file) {
  nlohmann::json j = nlohmann::json::parse(kinema::read_file(file));
  j.erase("rig");
  j.erase("recovers");
  return j;
}

nlohmann::json without_rig(nlohmann::json document) {
  document.erase("rig");
  return document;
}

bool click_named(const Editor& editor, const std::string& name) {
  double x, y;
  if (!editor.centre(name, x, y)) return false;
  editor.click(x, y);
  return true;
}

}  // namespace

TEST(EditorRecovery, EditsMadeBeforeKillNineComeBackWithRecoverAndACleanQuitRemovesTheFile) {
  const std::string dir = kinema_test::scratch_dir("editor_recovery_kill");
  const std::string path = saved_document(dir);
  const std::string script = dir + "/select.txt";
  std::ofstream(script) << "select 2\nwait-frames 1\n";  // a selection, not an edit
  nlohmann::json before_kill;
  std::string file;
  {
    START_EDITOR(editor, path, dir, {"--script", script});
    editor.wait_frames(2);
    // Real edits: bend bone 2 on its slider, then key it.
    const nlohmann::json s = editor.state();
    ASSERT_TRUE(s["ui"]["rects"].contains("pose.slider.1")) << s["ui"]["rects"].dump();
    const auto& r = s["ui"]["rects"]["pose.slider.1"];
    const double y = 0.5 * (r[1].get<double>() + r[3].get<double>());
    editor.click(r[0].get<double>() + 0.8 * (r[2].get<double>() - r[0].get<double>()), y);
    editor.key("i");
    nlohmann::json now = editor.state();
    ASSERT_EQ(now["undo_depth"], 2) << now["messages"].dump();
    file = now["recovery"]["file"];
    EXPECT_EQ(fs::path(file).parent_path(), fs::path(state_home_of(dir)) / "kinema") << "in the state folder, not beside " << path;
    // The writer has at most a second to catch up with the last edit.
    for (int i = 0; i < 100 && !(fs::exists(file) && recovered_part(file) == without_rig(now["document"])); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      now = editor.state();
    }
    before_kill = editor.state();
    ASSERT_TRUE(fs::exists(file));
    ASSERT_EQ(recovered_part(file), without_rig(before_kill["document"]));
    editor.kill_hard();
  }
  ASSERT_TRUE(fs::exists(file)) << "a killed editor leaves its recovery file";
  START_EDITOR(again, path, dir);
  nlohmann::json s = again.state();
  EXPECT_EQ(s["recovery"]["offered"], file);
  EXPECT_FALSE(s["dirty"].get<bool>()) << "nothing is recovered until asked";
  ASSERT_TRUE(click_named(again, "recovery.recover")) << s["ui"]["rects"].dump();
  again.wait_frames(2);
  s = again.state();
  EXPECT_TRUE(s["recovery"]["offered"].is_null());
  EXPECT_EQ(s["document"], before_kill["document"]) << "the document as it was dumped just before the kill";
  EXPECT_TRUE(s["dirty"].get<bool>()) << "recovered edits are not saved yet";
  EXPECT_EQ(s["undo_depth"], 0) << "undo history is not recovered";
  EXPECT_EQ(s["path"], fs::weakly_canonical(path).string());
  EXPECT_TRUE(s["messages"].empty()) << s["messages"].dump();
  EXPECT_EQ(again.quit(), 0) << again.log();
  EXPECT_EQ(again.state()["validation_messages"], 0) << again.log();
  EXPECT_FALSE(fs::exists(file)) << "a clean quit leaves nothing to recover";
}

TEST(EditorRecovery, SavingWithCtrlSRemovesTheRecoveryFile) {
  const std::string dir = kinema_test::scratch_dir("editor_recovery_save");
  const std::string path = saved_document(dir);
  const std::string script = dir + "/select.txt";
  std::ofstream(script) << "select 2\nwait-frames 1\n";
  START_EDITOR(editor, path, dir, {"--script", script});
  editor.wait_frames(2);
  editor.key("i");  // an edit: a key for bone 2
  const std::string file = editor.state()["recovery"]["file"];
  for (int i = 0; i < 100 && !fs::exists(file); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(fs::exists(file));
  editor.key("ctrl+s");
  editor.wait_frames(2);
  const nlohmann::json s = editor.state();
  EXPECT_FALSE(s["dirty"].get<bool>()) << s["messages"].dump();
  EXPECT_FALSE(fs::exists(file));
  EXPECT_EQ(editor.quit(), 0) << editor.log();
}

TEST(EditorRecovery, DiscardDeletesTheRecoveryFileAndKeepsTheDocumentAsSaved) {
  const std::string dir = kinema_test::scratch_dir("editor_recovery_discard");
  const std::string path = saved_document(dir);
  const nlohmann::json saved = nlohmann::json::parse(kinema::document_to_json(kinema::open_document(path), path));
  nlohmann::json edited;
  const std::string file = leave_recovery(state_home_of(dir), path, edited);
  START_EDITOR(editor, path, dir);
  ASSERT_EQ(editor.state()["recovery"]["offered"], file);
  ASSERT_TRUE(click_named(editor, "recovery.discard"));
  editor.wait_frames(2);
  const nlohmann::json s = editor.state();
  EXPECT_TRUE(s["recovery"]["offered"].is_null());
  EXPECT_FALSE(fs::exists(file));
  EXPECT_EQ(s["document"], saved);
  EXPECT_FALSE(s["dirty"].get<bool>());
  EXPECT_EQ(editor.quit(), 0) << editor.log();
}

TEST(EditorRecovery, ADamagedRecoveryFileIsAnErrorInTheWindowAndIsMovedAside) {
  const std::string dir = kinema_test::scratch_dir("editor_recovery_damaged");
  const std::string path = saved_document(dir);
  nlohmann::json edited;
  const std::string file = leave_recovery(state_home_of(dir), path, edited);
  const std::string text = kinema::read_file(file);
  kinema::write_file_atomically(file, text.substr(0, text.size() / 3));
  START_EDITOR(editor, path, dir);
  const nlohmann::json s = editor.state();
  ASSERT_EQ(s["messages"].size(), 1u) << s["messages"].dump();
  const std::string message = s["messages"][0];
  EXPECT_NE(message.find(file), std::string::npos) << message;
  EXPECT_NE(message.find("not valid JSON"), std::string::npos) << message;
  EXPECT_TRUE(s["recovery"]["offered"].is_null()) << "nothing offered from a damaged file";
  EXPECT_FALSE(s["dirty"].get<bool>()) << "nothing loaded half-way";
  EXPECT_FALSE(fs::exists(file));
  int aside = 0;
  for (const auto& e : fs::directory_iterator(fs::path(file).parent_path()))
    aside += e.path().string().rfind(file + ".corrupt-", 0) == 0;
  EXPECT_EQ(aside, 1);
  editor.key("Return");  // dismiss the message
  EXPECT_EQ(editor.quit(), 0) << editor.log();
}

TEST(EditorRecovery, StartingWithNoFileOffersTheNewestRecoveryFile) {
  const std::string dir = kinema_test::scratch_dir("editor_recovery_no_file");
  const std::string path = saved_document(dir);
  nlohmann::json edited;
  const std::string file = leave_recovery(state_home_of(dir), path, edited);
  START_EDITOR(editor, "", dir);
  ASSERT_EQ(editor.state()["recovery"]["offered"], file);
  ASSERT_TRUE(click_named(editor, "recovery.recover"));
  editor.wait_frames(2);
  const nlohmann::json s = editor.state();
  EXPECT_EQ(s["path"], fs::weakly_canonical(path).string()) << "the document it recovers, ready to save over";
  EXPECT_EQ(s["document"], edited);
  EXPECT_TRUE(s["dirty"].get<bool>());
  EXPECT_EQ(editor.quit(), 0) << editor.log();
  EXPECT_EQ(editor.state()["validation_messages"], 0) << editor.log();
}

TEST(EditorRecovery, RecoverFlagRestoresWithoutAPrompt) {
  const std::string dir = kinema_test::scratch_dir("editor_recovery_flag");
  const std::string path = saved_document(dir);
  nlohmann::json edited;
  const std::string file = leave_recovery(state_home_of(dir), path, edited);
  START_EDITOR(editor, path, dir, {"--recover"});
  const nlohmann::json s = editor.state();
  EXPECT_TRUE(s["recovery"]["offered"].is_null());
  EXPECT_FALSE(s["ui"]["rects"].contains("recovery.recover"));
  EXPECT_EQ(s["document"], edited);
  EXPECT_TRUE(s["dirty"].get<bool>());
  EXPECT_TRUE(fs::exists(file)) << "still unsaved, so still recoverable";
  EXPECT_EQ(editor.quit(), 0) << editor.log();
  EXPECT_FALSE(fs::exists(file));
}

TEST(EditorRecovery, DiscardRecoveryFlagDeletesTheFileWithoutAPrompt) {
  const std::string dir = kinema_test::scratch_dir("editor_recovery_discard_flag");
  const std::string path = saved_document(dir);
  nlohmann::json edited;
  const std::string file = leave_recovery(state_home_of(dir), path, edited);
  START_EDITOR(editor, path, dir, {"--discard-recovery"});
  const nlohmann::json s = editor.state();
  EXPECT_TRUE(s["recovery"]["offered"].is_null());
  EXPECT_FALSE(fs::exists(file));
  EXPECT_FALSE(s["dirty"].get<bool>());
  EXPECT_NE(s["document"], edited);
  EXPECT_EQ(editor.quit(), 0) << editor.log();
}

TEST(EditorRecovery, RecoverFlagWithNothingToRecoverIsAnError) {
  const std::string dir = kinema_test::scratch_dir("editor_recovery_flag_none");
  const std::string path = saved_document(dir);
  const std::string out = kinema_test::shell_output("XDG_STATE_HOME='" + dir + "/xdg-state' '" KINEMA_BINARY_DIR "/cli/kinema' edit '" +
                                                    path + "' --recover --quit-after-frames 1 2>&1; echo status=$?");
  EXPECT_NE(out.find("no recovery file to recover"), std::string::npos) << out;
  EXPECT_NE(out.find("status=1"), std::string::npos) << out;
}
