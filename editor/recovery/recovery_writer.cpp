#include "editor/recovery/recovery_writer.h"

#include <filesystem>

#include "editor/recovery/recovery_store.h"
#include "kinema/runtime/error.h"

namespace kinema::editor {

RecoveryWriter::RecoveryWriter() : thread_([this] { run(); }) {}

RecoveryWriter::~RecoveryWriter() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void RecoveryWriter::write(Document snapshot, std::string file) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queued_ = Job{std::move(snapshot), std::move(file)};
  }
  wake_.notify_all();
}

void RecoveryWriter::remove(const std::string& file) {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (queued_ && queued_->file == file) queued_.reset();
    idle_.wait(lock, [this] { return !busy_; });
  }
  std::error_code ec;
  std::filesystem::remove(file, ec);
  if (ec) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = Error(file, "", "cannot remove the recovery file: " + ec.message()).what();
  }
}

void RecoveryWriter::flush() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [this] { return !busy_ && !queued_; });
}

std::string RecoveryWriter::take_error() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string error;
  error.swap(error_);
  return error;
}

void RecoveryWriter::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || queued_; });
    if (!queued_) return;  // stopping, with nothing left to write
    Job job = std::move(*queued_);
    queued_.reset();
    busy_ = true;
    lock.unlock();
    std::string error;
    try {
      write_recovery(job.file, job.snapshot);
    } catch (const std::exception& e) {  // kinema::Error, or bad_alloc on a huge document
      error = e.what();
    }
    lock.lock();
    busy_ = false;
    if (!error.empty()) error_ = error;
    idle_.notify_all();
  }
}

}  // namespace kinema::editor
