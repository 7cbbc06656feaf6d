#include "kinema/runtime/thread_pool.h"

#include <algorithm>
#include <atomic>

namespace kinema {

struct ThreadPool::Batch {
  const std::function<void(std::size_t)>* task = nullptr;
  std::size_t parts = 0;
  std::atomic<std::size_t> next{0};
  // Guarded by the pool's mutex: parts run to their end, and workers still
  // holding the batch (it lives on the caller's stack until both settle).
  std::size_t done = 0, attached = 0;
  std::condition_variable settled;
};

ThreadPool::ThreadPool(unsigned workers) {
  threads_.reserve(workers);
  for (unsigned w = 0; w < workers; ++w) threads_.emplace_back([this] { work(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  work_.notify_all();
  for (std::thread& t : threads_) t.join();
}

ThreadPool& ThreadPool::shared() {
  static ThreadPool pool(std::max(1u, std::thread::hardware_concurrency()) - 1);
  return pool;
}

std::size_t ThreadPool::take_parts(Batch& batch) {
  std::size_t ran = 0;
  for (std::size_t part; (part = batch.next.fetch_add(1)) < batch.parts; ++ran) (*batch.task)(part);
  return ran;
}

void ThreadPool::run(std::size_t parts, const std::function<void(std::size_t)>& task) {
  if (parts == 0) return;
  if (parts == 1 || threads_.empty()) {
    for (std::size_t part = 0; part < parts; ++part) task(part);
    return;
  }
  Batch batch;
  batch.task = &task;
  batch.parts = parts;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(&batch);
  }
  work_.notify_all();
  const std::size_t ran = take_parts(batch);
  std::unique_lock<std::mutex> lock(mutex_);
  const auto queued = std::find(queue_.begin(), queue_.end(), &batch);
  if (queued != queue_.end()) queue_.erase(queued);  // every part is taken: no worker may attach now
  batch.done += ran;
  batch.settled.wait(lock, [&] { return batch.done == batch.parts && batch.attached == 0; });
}

void ThreadPool::work() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    work_.wait(lock, [&] { return stop_ || !queue_.empty(); });
    if (stop_) return;
    Batch& batch = *queue_.front();
    ++batch.attached;
    lock.unlock();
    const std::size_t ran = take_parts(batch);
    lock.lock();
    const auto queued = std::find(queue_.begin(), queue_.end(), &batch);
    if (queued != queue_.end()) queue_.erase(queued);
    batch.done += ran;
    --batch.attached;
    if (batch.done == batch.parts && batch.attached == 0) batch.settled.notify_all();
  }
}

}  // namespace kinema
