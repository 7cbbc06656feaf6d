#pragma once
// The thread that writes recovery files, so that serialising and flushing a
// document to disk never holds up a frame. The frame hands over a snapshot
// of the document; a newer snapshot replaces one not yet written (only the
// latest state matters). Errors come back to the frame through take_error().
//
// write      queues the snapshot for `file`, replacing any queued one
// remove     drops a queued write of `file`, waits for a write in flight,
//            then deletes the file: once it returns, nothing brings it back
// flush      waits until nothing is queued or in flight
// take_error the last write or removal failure (kinema: error: text), once;
//            "" when none
// The destructor finishes a queued write (the newest edit is worth keeping
// when the editor ends without a clean quit), then joins the thread.
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "kinema/document/document.h"

namespace kinema::editor {

class RecoveryWriter {
 public:
  RecoveryWriter();
  ~RecoveryWriter();
  RecoveryWriter(const RecoveryWriter&) = delete;
  RecoveryWriter& operator=(const RecoveryWriter&) = delete;

  void write(Document snapshot, std::string file);
  void remove(const std::string& file);
  void flush();
  std::string take_error();

 private:
  struct Job {
    Document snapshot;
    std::string file;
  };
  void run();

  std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::optional<Job> queued_;
  bool busy_ = false, stop_ = false;
  std::string error_;
  std::thread thread_;  // last: it starts once everything above exists
};

}  // namespace kinema::editor
