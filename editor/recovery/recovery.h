#pragma once
// Crash recovery for the session's document: when to write its recovery file,
// when to remove it, and offering one left behind by an editor that did not
// quit cleanly (a crash, a SIGKILL, a power cut).
//
// Policy, carried out by frame() once per frame on the main thread:
//   - while the document has unsaved edits, a snapshot of it goes to the
//     writer thread after each edit (a new history state), at most once per
//     RecoveryThrottle interval (1 s): the latest edit is on disk within it
//   - a document with no unsaved edits (saved, saved under a new name, undone
//     back to its file, or replaced by an opened one) has no recovery file:
//     the one this session wrote is removed
//   - after another document is opened, a recovery file for it is offered
//   - while an offer waits for an answer, nothing is written or removed
// look_for_offer  at start-up: the recovery file of the session's document,
//                 or with any = true (no file named) the newest of all. A file
//                 that does not load is reported (a session message naming it
//                 and the problem) and moved aside, never loaded half-way.
//                 Returns whether a recovery file was there.
// recover         the offered document replaces the session's, with no undo
//                 history and unsaved (it differs from its file, if any)
// discard         deletes the offered file
// close           a clean quit: removes this session's recovery file
#include <optional>
#include <string>

#include "editor/recovery/recovery_writer.h"
#include "editor/session/session.h"

namespace kinema::editor {

// At most one write per interval, and only of a state not yet written.
// Times are seconds on any steady clock.
class RecoveryThrottle {
 public:
  explicit RecoveryThrottle(double interval_s = 1.0) : interval_(interval_s) {}
  // True when `revision` (History::state_id) is not the one last written and
  // the interval since the last write has passed.
  bool due(long revision, double now) const {
    return (!written_ || *written_ != revision) && (!last_write_ || now - *last_write_ >= interval_);
  }
  void wrote(long revision, double now) {
    written_ = revision;
    last_write_ = now;
  }
  // The file holds `revision` without this session writing it (it was recovered from).
  void holds(long revision) { written_ = revision; }
  // The file is gone: the next edit is written afresh (still at most once per interval).
  void forget() { written_.reset(); }

 private:
  double interval_;
  std::optional<long> written_;
  std::optional<double> last_write_;
};

class Recovery {
 public:
  explicit Recovery(std::string folder);

  bool look_for_offer(Session& s, bool any);
  void frame(Session& s, double now);
  void recover(Session& s);
  void discard();
  void close();
  // Waits for queued writes (tests, and before reading a file this session writes).
  void flush() { writer_.flush(); }

  bool offering() const { return offer_.has_value(); }
  const std::string& offered_file() const { return offer_file_; }
  // What the offer holds, in words for the prompt.
  std::string offer_summary() const;
  // Where the session's document's recovery file goes.
  const std::string& file() const { return file_; }

 private:
  // Follows the session to its current document (cheap unless it changed).
  bool follow(const Session& s);
  void remove_written();

  std::string folder_;
  RecoveryThrottle throttle_;
  // The document file_ was computed for: its path and rig.
  std::string followed_path_;
  const Model* followed_rig_ = nullptr;
  std::string file_;
  std::string written_;  // the file this session wrote or recovered from, until removed
  std::string last_error_;  // the writer's last failure as reported, so a full disk is one message, not one per edit
  std::optional<Document> offer_;
  std::string offer_file_;
  RecoveryWriter writer_;  // last: its thread is joined before the rest goes
};

}  // namespace kinema::editor
