#include "editor/recovery/recovery.h"

#include <chrono>
#include <ctime>
#include <filesystem>

#include "editor/recovery/recovery_store.h"
#include "kinema/runtime/error.h"

namespace kinema::editor {

namespace fs = std::filesystem;

Recovery::Recovery(std::string folder) : folder_(std::move(folder)) {}

bool Recovery::follow(const Session& s) {
  if (s.doc.path == followed_path_ && s.doc.rig.get() == followed_rig_ && !file_.empty()) return false;
  followed_path_ = s.doc.path;
  followed_rig_ = s.doc.rig.get();
  file_ = recovery_file(folder_, s.doc);
  return true;
}

bool Recovery::look_for_offer(Session& s, bool any) {
  follow(s);
  const std::string file = any ? newest_recovery(folder_) : file_;
  std::error_code ec;
  if (file.empty() || file == written_ || !fs::exists(file, ec)) return false;
  try {
    offer_ = read_recovery(file);
    offer_file_ = file;
  } catch (const Error& e) {
    offer_.reset();
    std::string where;
    try {
      where = "it was moved aside to " + move_aside(file);
    } catch (const Error& moved) {
      where = moved.what();
    }
    s.report(std::string(e.what()) + " (this recovery file cannot be loaded; " + where + ")");
  }
  return true;
}

std::string Recovery::offer_summary() const {
  if (!offer_) return "";
  const std::string what = offer_->path.empty() ? "an untitled document on " + fs::path(offer_->rig->path).filename().string()
                                                : offer_->path;
  std::string when;
  std::error_code ec;
  const auto written = fs::last_write_time(offer_file_, ec);
  if (!ec) {
    // file_time_type's clock is not system_clock in C++17: carry the age over instead.
    const auto age = fs::file_time_type::clock::now() - written;
    const std::time_t t = std::chrono::system_clock::to_time_t(
        std::chrono::system_clock::now() - std::chrono::duration_cast<std::chrono::system_clock::duration>(age));
    char text[64];
    std::tm local{};
    localtime_r(&t, &local);
    std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S", &local);
    when = std::string(" at ") + text;
  }
  return "Kinema did not quit cleanly while " + what + " had unsaved edits. Its recovery file holds them as of the last edit" +
         when + ":\n" + offer_file_;
}

void Recovery::recover(Session& s) {
  if (!offer_) return;
  Document recovered = std::move(*offer_);
  offer_.reset();
  s.replace_document(std::move(recovered), false);
  follow(s);
  if (file_ == offer_file_) {
    // The file already holds this state: it is this session's now.
    written_ = offer_file_;
    throttle_.holds(s.history.state_id());
  } else {
    // Found under another name (renamed by hand): write it afresh under its own.
    writer_.remove(offer_file_);
    throttle_.forget();
  }
}

void Recovery::discard() {
  if (!offer_) return;
  offer_.reset();
  writer_.remove(offer_file_);
}

void Recovery::remove_written() {
  if (written_.empty()) return;
  writer_.remove(written_);
  written_.clear();
  throttle_.forget();
}

void Recovery::frame(Session& s, double now) {
  if (offer_) return;
  if (follow(s)) {  // another document: the last one's file goes, this one's may be offered
    remove_written();
    if (look_for_offer(s, false)) return;
  }
  if (!s.history.dirty()) {
    remove_written();
  } else if (throttle_.due(s.history.state_id(), now)) {
    writer_.write(s.doc, file_);
    written_ = file_;
    throttle_.wrote(s.history.state_id(), now);
  }
  if (std::string error = writer_.take_error(); !error.empty() && error != last_error_) {
    s.report(error);
    last_error_ = error;
  }
}

void Recovery::close() {
  remove_written();
  writer_.flush();
}

}  // namespace kinema::editor
