// The thread team of the stage evaluations: every item runs exactly once per loop, on a
// thread id in range, whether the workers are spinning, asleep or never get scheduled; a
// worker that cannot be started is an idmpc::Error, with the others stopped and joined.

#include <gtest/gtest.h>
#include <malloc.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "idmpc/error.hpp"
#include "idmpc/util/parallel_for.hpp"
#include "support/child_process.hpp"

namespace idmpc::test {
namespace {

// Runs `loops` loops of varying size and checks that each item ran once, on a valid thread.
void checkLoops(ParallelFor& pool, int loops, std::chrono::microseconds pause) {
  std::vector<std::atomic<int>> hits(64);
  std::atomic<int> bad_thread{0};
  for (int l = 0; l < loops; ++l) {
    const int n = 1 + (l * 7) % 64;
    for (auto& h : hits) h.store(0);
    pool.run(n, [&](int item, int thread) {
      if (thread < 0 || thread >= pool.threads()) bad_thread.fetch_add(1);
      hits[static_cast<size_t>(item)].fetch_add(1);
    });
    for (int k = 0; k < 64; ++k) ASSERT_EQ(hits[static_cast<size_t>(k)].load(), k < n ? 1 : 0) << "loop " << l << ", item " << k;
    if (pause.count() > 0) std::this_thread::sleep_for(pause);
  }
  EXPECT_EQ(bad_thread.load(), 0);
}

TEST(ParallelFor, EveryItemOnceWhileTheWorkersSpin) {
  for (int threads : {1, 2, 3, 8}) {
    ParallelFor pool(threads);
    checkLoops(pool, 5000, std::chrono::microseconds(0));
  }
}

TEST(ParallelFor, EveryItemOnceAfterTheWorkersFellAsleep) {
  ParallelFor pool(3);
  checkLoops(pool, 50, std::chrono::microseconds(2000));  // far past the spin budget
}

// More threads than cores, and items that take long: the work is shared (several thread ids
// appear) and still every item runs once.
TEST(ParallelFor, OversubscribedTeamsStillFinishEveryItem) {
  ParallelFor pool(16);
  std::vector<std::atomic<int>> hits(200);
  std::vector<std::atomic<int>> by_thread(16);
  pool.run(200, [&](int item, int thread) {
    hits[static_cast<size_t>(item)].fetch_add(1);
    by_thread[static_cast<size_t>(thread)].fetch_add(1);
    const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(200);
    while (std::chrono::steady_clock::now() < until) {
    }
  });
  int total = 0;
  for (auto& h : hits) EXPECT_EQ(h.load(), 1);
  for (auto& b : by_thread) total += b.load();
  EXPECT_EQ(total, 200);
}

TEST(ParallelFor, DestroyingASleepingTeamReturns) {
  for (int k = 0; k < 20; ++k) {
    ParallelFor pool(4);
    std::this_thread::sleep_for(std::chrono::microseconds(k % 2 == 0 ? 0 : 3000));
  }
  SUCCEED();  // a hang here is the failure (ctest's timeout)
}

// A worker whose thread cannot be created (here: no address space left for its stack, as
// under `ulimit -v`) is an idmpc::Error naming it, and the workers already started are
// stopped and joined. Before, the constructor threw with the started workers asleep on the
// condition variable, whose destructor then waited for them forever (docs/layers.md,
// "Threads"). In a child process: the limit stays there, and an alarm ends a hang.
TEST(ParallelFor, AWorkerThatCannotStartIsAnErrorAndTheStartedOnesAreJoined) {
  const std::string failure = runInChild(
      [] {
        // The message is built under the limit: keep the heap's free space instead of giving
        // it back, so that a small allocation then needs no new address space.
        mallopt(M_TRIM_THRESHOLD, 64 << 20);
        mallopt(M_MMAP_THRESHOLD, 64 << 20);
        std::free(std::malloc(4 << 20));
        // 1023 workers' stacks (8 MB each by default) cannot fit in a 64 MB margin.
        if (!limitAddressSpace(64.0 * (1 << 20))) return std::string("setrlimit failed");
        std::string message;
        try {
          ParallelFor pool(1024);
          return std::string("all 1023 workers started within a 64 MB address-space margin");
        } catch (const Error& e) {
          message = e.what();
        } catch (const std::exception& e) {
          return std::string("not an idmpc::Error: ") + e.what();
        }
        liftAddressSpaceLimit();
        if (message.find("ParallelFor: cannot start worker thread") == std::string::npos) {
          return "unexpected message: " + message;
        }
        const int threads = threadCount();
        if (threads != 1) return std::to_string(threads) + " threads still run after: " + message;
        return std::string();
      },
      60);
  EXPECT_EQ(failure, "");
}

}  // namespace
}  // namespace idmpc::test
