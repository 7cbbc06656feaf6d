// Crash recovery without a window: where recovery files go and what they are
// called, the atomic write and its read back, damaged files, the
// once-a-second throttle, and the session keeper writing and removing them.
#include "editor/recovery/recovery.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "editor/recovery/recovery_store.h"
#include "kinema/document/document_file.h"
#include "kinema/offline/file_io.h"
#include "kinema/runtime/error.h"
#include "test_assets.h"

namespace fs = std::filesystem;
using kinema::Document;
using kinema::editor::Recovery;
using kinema::editor::RecoveryThrottle;
using kinema::editor::Session;

namespace {

// Sets (or with nullptr unsets) an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old, had_ = true;
    value ? setenv(name, value, 1) : unsetenv(name);
  }
  ~ScopedEnv() { had_ ? setenv(name_.c_str(), old_.c_str(), 1) : unsetenv(name_.c_str()); }

 private:
  std::string name_, old_;
  bool had_ = false;
};

std::string figure() { return kinema_test::source_path("assets/default/figure.json"); }

// A document on the default figure saved as `name` in `dir`, with bone 1 bent.
Document saved_document(const std::string& dir, const std::string& name) {
  Document doc = kinema::open_document(figure());
  doc.state.skeleton[1].xzx = Eigen::Vector3d(0, 17.25, 0);
  kinema::save_document(doc, dir + "/" + name);
  return doc;
}

nlohmann::json document_json(const Document& doc) { return nlohmann::json::parse(kinema::document_to_json(doc, "/x/d.kinema")); }

std::vector<std::string> names_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

}  // namespace

TEST(RecoveryStore, FolderIsXdgStateHomesKinemaFolderWhenSet) {
  ScopedEnv state("XDG_STATE_HOME", "/tmp/state-here");
  EXPECT_EQ(kinema::editor::recovery_folder(), "/tmp/state-here/kinema");
}

TEST(RecoveryStore, FolderIsUnderHomeWhenXdgStateHomeIsUnsetOrRelative) {
  ScopedEnv home("HOME", "/home/animator");
  {
    ScopedEnv state("XDG_STATE_HOME", nullptr);
    EXPECT_EQ(kinema::editor::recovery_folder(), "/home/animator/.local/state/kinema");
  }
  ScopedEnv relative("XDG_STATE_HOME", "relative/state");  // the XDG rules ignore relative paths
  EXPECT_EQ(kinema::editor::recovery_folder(), "/home/animator/.local/state/kinema");
}

TEST(RecoveryStore, FolderIsAnErrorWithNeitherVariable) {
  ScopedEnv state("XDG_STATE_HOME", nullptr);
  ScopedEnv home("HOME", nullptr);
  EXPECT_THROW(kinema::editor::recovery_folder(), kinema::Error);
}

TEST(RecoveryStore, EachDocumentHasItsOwnFileInTheStateFolderNeverBesideIt) {
  const std::string dir = kinema_test::scratch_dir("recovery_names");
  fs::create_directories(dir + "/a");
  fs::create_directories(dir + "/b");
  const Document a = saved_document(dir + "/a", "shot.kinema");
  const Document b = saved_document(dir + "/b", "shot.kinema");  // the same name in another folder
  const std::string folder = dir + "/state/kinema";
  const std::string fa = kinema::editor::recovery_file(folder, a), fb = kinema::editor::recovery_file(folder, b);
  EXPECT_NE(fa, fb);
  EXPECT_EQ(fs::path(fa).parent_path(), folder);
  EXPECT_EQ(fs::path(fa).extension(), ".kinema");
  EXPECT_EQ(fs::path(fa).filename().string().rfind("shot-", 0), 0u) << fa;
  // The same document reached by a relative path gets the same file.
  Document relative = a;
  relative.path = fs::relative(a.path).string();
  EXPECT_EQ(kinema::editor::recovery_file(folder, relative), fa);
  // An untitled document is named after its rig, apart from any saved one.
  const Document untitled = kinema::open_document(figure());
  const std::string fu = kinema::editor::recovery_file(folder, untitled);
  EXPECT_EQ(fs::path(fu).filename().string().rfind("untitled-figure-", 0), 0u) << fu;
  EXPECT_NE(fu, fa);
}

TEST(RecoveryStore, WrittenFileReadsBackAsTheSameDocumentAndNamesWhatItRecovers) {
  const std::string dir = kinema_test::scratch_dir("recovery_roundtrip");
  Document doc = saved_document(dir, "shot.kinema");
  doc.state.skeleton[2].xzx = Eigen::Vector3d(0, -3.5, 0);  // an edit not saved
  const std::string folder = dir + "/state/kinema";
  const std::string file = kinema::editor::recovery_file(folder, doc);
  kinema::editor::write_recovery(file, doc);
  EXPECT_EQ(names_in(folder), std::vector<std::string>{fs::path(file).filename().string()}) << "no temporary file left";
  EXPECT_EQ(fs::status(folder).permissions() & fs::perms::others_read, fs::perms::none) << "private to the user";
  const nlohmann::json text = nlohmann::json::parse(kinema::read_file(file));
  EXPECT_EQ(text["recovers"], fs::weakly_canonical(doc.path).string());
  const Document back = kinema::editor::read_recovery(file);
  EXPECT_EQ(back.path, fs::weakly_canonical(doc.path).string());
  EXPECT_EQ(document_json(back), document_json(doc));
}

TEST(RecoveryStore, UntitledDocumentsRecoverWithoutAPath) {
  const std::string dir = kinema_test::scratch_dir("recovery_untitled");
  Document doc = kinema::open_document(figure());
  doc.state.skeleton[0].xzx = Eigen::Vector3d(0, 5, 0);
  const std::string file = kinema::editor::recovery_file(dir, doc);
  kinema::editor::write_recovery(file, doc);
  EXPECT_TRUE(nlohmann::json::parse(kinema::read_file(file))["recovers"].is_null());
  const Document back = kinema::editor::read_recovery(file);
  EXPECT_TRUE(back.path.empty());
  EXPECT_EQ(document_json(back), document_json(doc));
}

TEST(RecoveryStore, AFailedWriteLeavesTheOldFileWholeAndNoTemporaryFile) {
  const std::string dir = kinema_test::scratch_dir("recovery_failed_write");
  Document doc = kinema::open_document(figure());
  const std::string file = kinema::editor::recovery_file(dir, doc);
  kinema::editor::write_recovery(file, doc);
  const std::string before = kinema::read_file(file);
  doc.state.skeleton[0].xzx = Eigen::Vector3d(0, 5, 0);
  // A full disk, as far as this process can tell (root included): writes past 1 KiB fail with EFBIG.
  rlimit old{};
  getrlimit(RLIMIT_FSIZE, &old);
  rlimit small = old;
  small.rlim_cur = 1024;
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  setrlimit(RLIMIT_FSIZE, &small);
  EXPECT_THROW(kinema::editor::write_recovery(file, doc), kinema::Error);
  setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_EQ(kinema::read_file(file), before);
  EXPECT_EQ(names_in(dir).size(), 1u);
}

TEST(RecoveryStore, ADamagedFileIsRejectedNamingItAndMovedAside) {
  const std::string dir = kinema_test::scratch_dir("recovery_damaged");
  Document doc = kinema::open_document(figure());
  const std::string file = kinema::editor::recovery_file(dir, doc);
  kinema::editor::write_recovery(file, doc);
  const std::string text = kinema::read_file(file);
  kinema::write_file_atomically(file, text.substr(0, text.size() / 2));  // cut off, as by a failing disk
  try {
    kinema::editor::read_recovery(file);
    FAIL() << "a cut-off recovery file was read";
  } catch (const kinema::Error& e) {
    EXPECT_EQ(e.file(), file);
    EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos) << e.what();
  }
  const std::string aside = kinema::editor::move_aside(file);
  EXPECT_FALSE(fs::exists(file));
  EXPECT_EQ(aside.rfind(file + ".corrupt-", 0), 0u) << aside;
  EXPECT_EQ(kinema::read_file(aside), text.substr(0, text.size() / 2)) << "kept as it was, for a bug report";
  EXPECT_EQ(kinema::editor::newest_recovery(dir), "") << "a file set aside is never offered";
}

TEST(RecoveryStore, AFileWithoutWhatItRecoversIsRejected) {
  const std::string dir = kinema_test::scratch_dir("recovery_no_recovers");
  Document doc = kinema::open_document(figure());
  const std::string file = dir + "/plain.kinema";
  kinema::save_document(doc, file);  // a plain document, not a recovery file
  EXPECT_THROW(kinema::editor::read_recovery(file), kinema::Error);
}

TEST(RecoveryStore, NewestIsTheLastWrittenRecoveryFile) {
  const std::string dir = kinema_test::scratch_dir("recovery_newest");
  const Document a = saved_document(dir, "a.kinema"), b = saved_document(dir, "b.kinema");
  const std::string folder = dir + "/state";
  EXPECT_EQ(kinema::editor::newest_recovery(folder), "") << "no folder yet";
  const std::string fa = kinema::editor::recovery_file(folder, a), fb = kinema::editor::recovery_file(folder, b);
  kinema::editor::write_recovery(fa, a);
  kinema::editor::write_recovery(fb, b);
  fs::last_write_time(fa, fs::last_write_time(fb) - std::chrono::seconds(5));
  EXPECT_EQ(kinema::editor::newest_recovery(folder), fb);
  fs::last_write_time(fa, fs::last_write_time(fb) + std::chrono::seconds(5));
  EXPECT_EQ(kinema::editor::newest_recovery(folder), fa);
}

TEST(RecoveryThrottle, WritesANewStateAtMostOncePerInterval) {
  RecoveryThrottle throttle(1.0);
  EXPECT_TRUE(throttle.due(1, 100.0)) << "the first edit is written at once";
  throttle.wrote(1, 100.0);
  EXPECT_FALSE(throttle.due(1, 105.0)) << "a state already written is not written again";
  EXPECT_FALSE(throttle.due(2, 100.4)) << "a second edit within the second waits";
  EXPECT_FALSE(throttle.due(3, 100.999));
  EXPECT_TRUE(throttle.due(3, 101.0)) << "and goes out once the second has passed";
  throttle.wrote(3, 101.0);
  throttle.forget();  // the file was removed (a save)
  EXPECT_FALSE(throttle.due(3, 101.5)) << "still at most once a second";
  EXPECT_TRUE(throttle.due(3, 102.0)) << "the state is written afresh";
  throttle.holds(4);
  EXPECT_FALSE(throttle.due(4, 200.0)) << "a state recovered from the file is on disk already";
}

TEST(RecoveryKeeper, WritesAfterAnEditAndRemovesTheFileOnSave) {
  const std::string dir = kinema_test::scratch_dir("recovery_keeper_save");
  Session s(kinema::open_document(saved_document(dir, "shot.kinema").path));
  Recovery recovery(dir + "/state");
  EXPECT_FALSE(recovery.look_for_offer(s, false));
  recovery.frame(s, 0.0);
  recovery.flush();
  EXPECT_FALSE(fs::exists(recovery.file())) << "no unsaved edits, no file";
  ASSERT_TRUE(s.execute(kinema::set_angles(1, Eigen::Vector3d(0, 40, 0))));
  recovery.frame(s, 10.0);
  recovery.flush();
  ASSERT_TRUE(fs::exists(recovery.file()));
  EXPECT_EQ(document_json(kinema::editor::read_recovery(recovery.file())), document_json(s.doc));
  // A second edit within the second is held back, then written.
  ASSERT_TRUE(s.execute(kinema::set_angles(1, Eigen::Vector3d(0, 50, 0))));
  recovery.frame(s, 10.5);
  recovery.flush();
  EXPECT_NE(document_json(kinema::editor::read_recovery(recovery.file())), document_json(s.doc));
  recovery.frame(s, 11.0);
  recovery.flush();
  EXPECT_EQ(document_json(kinema::editor::read_recovery(recovery.file())), document_json(s.doc));
  ASSERT_TRUE(s.save(s.doc.path));
  recovery.frame(s, 11.1);
  EXPECT_FALSE(fs::exists(recovery.file()));
  EXPECT_TRUE(s.messages.empty()) << s.messages.front();
}

TEST(RecoveryKeeper, SavingUnderANewNameRemovesTheOldFile) {
  const std::string dir = kinema_test::scratch_dir("recovery_keeper_save_as");
  Session s(kinema::open_document(figure()));  // untitled
  Recovery recovery(dir + "/state");
  ASSERT_TRUE(s.execute(kinema::set_angles(1, Eigen::Vector3d(0, 40, 0))));
  recovery.frame(s, 0.0);
  recovery.flush();
  const std::string untitled = recovery.file();
  ASSERT_TRUE(fs::exists(untitled));
  ASSERT_TRUE(s.save(dir + "/named.kinema"));
  recovery.frame(s, 0.1);
  EXPECT_FALSE(fs::exists(untitled));
  EXPECT_NE(recovery.file(), untitled);
  EXPECT_FALSE(fs::exists(recovery.file()));
}

TEST(RecoveryKeeper, ACleanQuitRemovesTheFileAndUndoingToTheSavedStateToo) {
  const std::string dir = kinema_test::scratch_dir("recovery_keeper_quit");
  Session s(kinema::open_document(figure()));
  Recovery recovery(dir + "/state");
  ASSERT_TRUE(s.execute(kinema::set_angles(1, Eigen::Vector3d(0, 40, 0))));
  recovery.frame(s, 0.0);
  recovery.flush();
  ASSERT_TRUE(fs::exists(recovery.file()));
  s.undo();
  recovery.frame(s, 0.2);
  EXPECT_FALSE(fs::exists(recovery.file())) << "the document is its file again";
  ASSERT_TRUE(s.execute(kinema::set_angles(1, Eigen::Vector3d(0, 30, 0))));
  recovery.frame(s, 2.0);
  recovery.close();
  EXPECT_FALSE(fs::exists(recovery.file()));
}

TEST(RecoveryKeeper, AnOfferRecoversTheLastEditAsUnsavedWithoutHistory) {
  const std::string dir = kinema_test::scratch_dir("recovery_keeper_offer");
  const std::string path = saved_document(dir, "shot.kinema").path;
  nlohmann::json edited;
  std::string file;
  {  // a session that never quits cleanly: its keeper is never closed
    Session s(kinema::open_document(path));
    Recovery recovery(dir + "/state");
    ASSERT_TRUE(s.execute(kinema::set_angles(2, Eigen::Vector3d(0, -20, 0))));
    recovery.frame(s, 0.0);
    recovery.flush();
    edited = document_json(s.doc);
    file = recovery.file();
  }
  ASSERT_TRUE(fs::exists(file));
  Session s(kinema::open_document(path));
  Recovery recovery(dir + "/state");
  ASSERT_TRUE(recovery.look_for_offer(s, false));
  ASSERT_TRUE(recovery.offering());
  EXPECT_EQ(recovery.offered_file(), file);
  // An edit before the answer (a script's) never overwrites the file on offer.
  const std::string on_offer = kinema::read_file(file);
  ASSERT_TRUE(s.execute(kinema::set_angles(1, Eigen::Vector3d(0, 33, 0))));
  recovery.frame(s, 5.0);
  recovery.flush();
  EXPECT_EQ(kinema::read_file(file), on_offer);
  EXPECT_NE(recovery.offer_summary().find(fs::weakly_canonical(path).string()), std::string::npos) << recovery.offer_summary();
  recovery.recover(s);
  EXPECT_FALSE(recovery.offering());
  EXPECT_EQ(document_json(s.doc), edited);
  EXPECT_TRUE(s.history.dirty());
  EXPECT_EQ(s.history.undo_depth(), 0u);
  recovery.frame(s, 0.0);
  recovery.flush();
  EXPECT_TRUE(fs::exists(file)) << "still unsaved, so still recoverable";
  recovery.close();
  EXPECT_FALSE(fs::exists(file));
}

TEST(RecoveryKeeper, DiscardDeletesTheOfferedFile) {
  const std::string dir = kinema_test::scratch_dir("recovery_keeper_discard");
  Document edited = kinema::open_document(figure());
  edited.state.skeleton[1].xzx = Eigen::Vector3d(0, 9, 0);
  const std::string file = kinema::editor::recovery_file(dir + "/state", edited);
  kinema::editor::write_recovery(file, edited);
  Session s(kinema::open_document(figure()));
  Recovery recovery(dir + "/state");
  ASSERT_TRUE(recovery.look_for_offer(s, false));
  recovery.discard();
  EXPECT_FALSE(fs::exists(file));
  EXPECT_FALSE(s.history.dirty());
  EXPECT_EQ(s.doc.state.skeleton[1].xzx, Eigen::Vector3d::Zero());
}

TEST(RecoveryKeeper, ADamagedOfferIsReportedAndMovedAsideNotLoaded) {
  const std::string dir = kinema_test::scratch_dir("recovery_keeper_damaged");
  Session s(kinema::open_document(figure()));
  Recovery recovery(dir + "/state");
  recovery.frame(s, 0.0);
  fs::create_directories(dir + "/state");
  std::ofstream(recovery.file()) << "{\"format\": \"kinema-document\", \"version\": 2, \"rig\": ";
  ASSERT_TRUE(recovery.look_for_offer(s, false));
  EXPECT_FALSE(recovery.offering());
  ASSERT_EQ(s.messages.size(), 1u);
  EXPECT_NE(s.messages[0].find(recovery.file()), std::string::npos) << s.messages[0];
  EXPECT_NE(s.messages[0].find("not valid JSON"), std::string::npos) << s.messages[0];
  EXPECT_FALSE(fs::exists(recovery.file()));
  ASSERT_EQ(names_in(dir + "/state").size(), 1u);
  EXPECT_NE(names_in(dir + "/state")[0].find(".corrupt-"), std::string::npos);
  EXPECT_FALSE(s.history.dirty());
}

TEST(RecoveryKeeper, OpeningADocumentThatHasARecoveryFileOffersIt) {
  const std::string dir = kinema_test::scratch_dir("recovery_keeper_open");
  Document edited = saved_document(dir, "shot.kinema");
  edited.state.skeleton[1].xzx = Eigen::Vector3d(0, 9, 0);
  const std::string file = kinema::editor::recovery_file(dir + "/state", edited);
  kinema::editor::write_recovery(file, edited);
  Session s(kinema::open_document(figure()));
  Recovery recovery(dir + "/state");
  EXPECT_FALSE(recovery.look_for_offer(s, false));
  recovery.frame(s, 0.0);
  ASSERT_TRUE(s.open(edited.path));  // File > Open, or a file dropped on the window
  recovery.frame(s, 0.1);
  ASSERT_TRUE(recovery.offering());
  EXPECT_EQ(recovery.offered_file(), file);
  recovery.recover(s);
  EXPECT_EQ(document_json(s.doc), document_json(edited));
}
