// ThreadPool (thread_pool.h): every part runs exactly once, on the workers
// and the caller; parts really run at once; the same workers serve every
// call; several callers at once each get all of their own parts; and a pool
// without workers runs everything on the caller.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "kinema/runtime/thread_pool.h"

using kinema::ThreadPool;

TEST(ThreadPool, RunsEveryPartOnceAndReturnsWhenAllHaveRun) {
  ThreadPool pool(3);
  for (std::size_t parts : {1u, 2u, 4u, 7u, 100u}) {
    std::vector<std::atomic<int>> runs(parts);
    pool.run(parts, [&](std::size_t part) {
      std::this_thread::sleep_for(std::chrono::microseconds(part % 3 * 200));
      ++runs[part];
    });
    for (std::size_t p = 0; p < parts; ++p) EXPECT_EQ(runs[p].load(), 1) << parts << " parts, part " << p;
  }
  pool.run(0, [](std::size_t) { FAIL() << "no part to run"; });
}

TEST(ThreadPool, PartsRunAtOnceOnTheWorkersAndTheCaller) {
  ThreadPool pool(2);
  std::atomic<int> arrived{0};
  std::mutex mutex;
  std::set<std::thread::id> threads;
  // Each part waits until all three have started: only three threads at once get past it.
  pool.run(3, [&](std::size_t) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      threads.insert(std::this_thread::get_id());
    }
    ++arrived;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (arrived.load() < 3 && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
  });
  EXPECT_EQ(arrived.load(), 3);
  EXPECT_EQ(threads.size(), 3u);
  EXPECT_EQ(threads.count(std::this_thread::get_id()), 1u) << "the caller runs parts too";
}

TEST(ThreadPool, TheSameWorkersServeEveryCall) {
  ThreadPool pool(2);
  std::mutex mutex;
  std::set<std::thread::id> threads;
  for (int call = 0; call < 200; ++call)
    pool.run(8, [&](std::size_t) {
      std::lock_guard<std::mutex> lock(mutex);
      threads.insert(std::this_thread::get_id());
    });
  EXPECT_LE(threads.size(), 3u) << "no thread is started per call";
  EXPECT_EQ(pool.workers(), 2u);
}

TEST(ThreadPool, SeveralCallersAtOnceEachGetAllOfTheirParts) {
  ThreadPool pool(2);
  std::vector<std::thread> callers;
  std::vector<long> sums(4, 0);
  for (int c = 0; c < 4; ++c)
    callers.emplace_back([&, c] {
      for (int round = 0; round < 50; ++round) {
        std::vector<std::atomic<long>> parts(16);
        pool.run(16, [&](std::size_t part) { parts[part] += static_cast<long>(part) + 1; });
        for (const auto& p : parts) sums[c] += p.load();
      }
    });
  for (std::thread& t : callers) t.join();
  for (int c = 0; c < 4; ++c) EXPECT_EQ(sums[c], 50 * 136) << "caller " << c;  // 1 + … + 16 = 136 a round
}

TEST(ThreadPool, APoolWithoutWorkersRunsEverythingOnTheCaller) {
  ThreadPool pool(0);
  std::set<std::thread::id> threads;
  pool.run(5, [&](std::size_t) { threads.insert(std::this_thread::get_id()); });
  EXPECT_EQ(threads, std::set<std::thread::id>{std::this_thread::get_id()});
}

TEST(ThreadPool, TheSharedPoolHasAWorkerForEachCoreButTheCallers) {
  EXPECT_EQ(ThreadPool::shared().workers(), std::max(1u, std::thread::hardware_concurrency()) - 1);
}
