#pragma once
// Worker threads that jobs share (SkinJob), started once and kept: a job that
// started its own threads paid for them on every Run, which at 60 frames a
// second and a small mesh is most of the gain threads could give.
//
// shared() is the process's pool: hardware_concurrency() − 1 workers, the
// calling thread being the last. run(parts, task) calls task(part) for every
// part in [0, parts), on the workers and on the caller, and returns when all
// have returned; several threads may call it at once (their parts queue).
// A task must not throw. A process that forks must not call run() in the child.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace kinema {

class ThreadPool {
 public:
  explicit ThreadPool(unsigned workers);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  static ThreadPool& shared();
  unsigned workers() const { return static_cast<unsigned>(threads_.size()); }
  void run(std::size_t parts, const std::function<void(std::size_t)>& task);

 private:
  struct Batch;
  void work();
  // Runs parts of `batch` until none is left; returns how many it ran.
  static std::size_t take_parts(Batch& batch);

  std::mutex mutex_;
  std::condition_variable work_;
  std::deque<Batch*> queue_;  // batches with parts not yet taken
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace kinema
