#pragma once

// A fixed team of worker threads for short, regular parallel loops (the stage evaluations of
// one residual, some 10-100 us each).
//
// Items are claimed one at a time from a shared counter by the caller and by the workers, so
// the caller never waits for a worker that has not started: on a loaded machine, where a
// worker may not be scheduled for milliseconds, the caller simply runs the items itself and
// the loop costs what one thread costs (plus at most the one item a preempted worker holds).
// Idle workers spin briefly (a loop started within that time costs about a microsecond to
// hand out), then sleep on a condition variable, so they take no CPU from other processes.
// And when the team still makes loops slower than the caller alone would be (a worker
// preempted while it holds an item), the caller runs the next loops by itself for a while.
// docs/layers.md, "Threads".

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "idmpc/error.hpp"

namespace idmpc {

/// The machine's hardware threads (std::thread::hardware_concurrency), at least 1.
inline int hardwareThreads() {
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

/// The size of a team for a loop of `items` items, from a request of `requested` threads (0:
/// all hardware threads): at most the hardware threads and the items, at least 1. Threads
/// beyond the cores only take turns on them: 256 threads made the twist 2.3 times slower on
/// 2 cores. Every setting's thread count goes through this where its team is built
/// (docs/layers.md, "Threads").
inline int teamSize(int requested, int items) {
  const int cores = hardwareThreads();
  const int threads = requested <= 0 ? cores : std::min(requested, cores);
  return std::max(1, std::min(threads, items));
}

class ParallelFor {
 public:
  /// threads >= 1 (1: everything runs on the caller), as given: teamSize lowers a setting to
  /// the cores. Throws idmpc::Error when the team cannot be allocated or a worker's thread
  /// cannot be started (no memory for its stack, a limit on threads or processes), after
  /// stopping and joining the workers already started (docs/layers.md, "Threads").
  explicit ParallelFor(int threads) : threads_(threads < 1 ? 1 : threads) {
    const size_t wanted = static_cast<size_t>(threads_ - 1);
    try {
      workers_.reserve(wanted);
      for (int w = 1; w < threads_; ++w) workers_.emplace_back([this, w] { workerLoop(w); });
    } catch (const std::exception& e) {
      // Leaving with the workers still running would destroy the condition variable they
      // sleep on (glibc's pthread_cond_destroy then waits for them forever) and joinable
      // std::threads (std::terminate): stop and join them first.
      stopWorkers();
      if (workers_.capacity() < wanted) {
        fail("ParallelFor: cannot allocate a team of ", threads_, " threads (", e.what(), ")");
      }
      if (workers_.empty()) {
        fail("ParallelFor: cannot start worker thread 1 of ", wanted, " (", e.what(), ")");
      }
      fail("ParallelFor: cannot start worker thread ", workers_.size() + 1, " of ", wanted, " (",
           e.what(), "); the ", workers_.size(), " started were stopped and joined");
    }
  }
  ~ParallelFor() { stopWorkers(); }
  ParallelFor(const ParallelFor&) = delete;
  ParallelFor& operator=(const ParallelFor&) = delete;

  int threads() const { return threads_; }

  /// Calls fn(item, thread) for item = 0 .. n-1 and returns when all are done; `thread`
  /// (0 .. threads-1, 0 the caller) names the thread so that fn can use per-thread scratch.
  /// fn must not throw. It is called through a plain function pointer (no std::function, so
  /// no heap allocation however much it captures). Not reentrant: one run at a time.
  template <typename Fn>
  void run(int n, const Fn& fn) {
    if (threads_ == 1 || n <= 1 || serial_loops_ > 0) {
      if (serial_loops_ > 0) --serial_loops_;
      for (int k = 0; k < n; ++k) fn(k, 0);
      return;
    }
    const auto start = std::chrono::steady_clock::now();
    fn_ = &fn;
    call_ = [](const void* f, int item, int thread) { (*static_cast<const Fn*>(f))(item, thread); };
    n_.store(n, std::memory_order_relaxed);
    done_.store(0, std::memory_order_relaxed);
    // The claim word of the new loop (index 0) releases fn_, call_ and n_; it is published
    // before the generation, so a worker that sees the generation finds the items.
    const std::uint64_t g = generation_.load(std::memory_order_relaxed) + 1;
    claim_.store(tag(g) << 32, std::memory_order_release);
    generation_.store(g);  // seq_cst, with the load of sleepers_: see workerLoop
    if (sleepers_.load() > 0) {
      std::lock_guard<std::mutex> lock(mutex_);  // a sleeper between its check and its wait
      wake_.notify_all();
    }
    const int mine = work(g, 0);
    const auto mine_done = std::chrono::steady_clock::now();
    // Wait only for items other threads have claimed and are running: about one item's time
    // if they run; if one was preempted, give the core away at once rather than spin.
    int spins = 0;
    while (done_.load(std::memory_order_acquire) + mine < n) {
      if (++spins < kWaitSpins) {
        spinPause();
      } else {
        std::this_thread::yield();
      }
    }
    judge(start, mine_done, mine, n);
  }

 private:
  // Wakes every worker with the stop flag set and joins it (the destructor, and a constructor
  // that could not start them all).
  void stopWorkers() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
      generation_.fetch_add(1, std::memory_order_acq_rel);
    }
    wake_.notify_all();
    for (std::thread& t : workers_) t.join();
  }

  // Whether the team helps: the loop's wall time against what the caller alone would have
  // taken (its own items' time per item, times n). A team slower than that, as on a machine
  // with more runnable threads than cores where a worker holding an item is preempted, runs
  // the next kSerialLoops loops on the caller alone, then tries again.
  void judge(std::chrono::steady_clock::time_point start,
             std::chrono::steady_clock::time_point mine_done, int mine, int n) {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (mine <= 0) return;
    const double alone = std::chrono::duration<double>(mine_done - start).count() / mine * n;
    slow_ = 0.9 * slow_ + 0.1 * (wall > alone ? 1.0 : 0.0);
    if (slow_ > 0.5) {
      serial_loops_ = kSerialLoops;
      slow_ = 0.0;
    }
  }

  static void spinPause() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }

  static std::uint64_t tag(std::uint64_t generation) { return generation & 0xffffffffu; }

  // Claims and runs items of generation g until none is left; returns how many it ran. A
  // claim is a compare-and-swap on (generation << 32 | next item), so a thread that woke late
  // can never claim an item of a loop that has already moved on; fn_ and call_ are read only
  // after a successful claim, when they cannot change until that item is done.
  int work(std::uint64_t g, int thread) {
    int count = 0;
    std::uint64_t c = claim_.load(std::memory_order_acquire);
    for (;;) {
      if ((c >> 32) != tag(g)) break;
      const int item = static_cast<int>(c & 0xffffffffu);
      if (item >= n_.load(std::memory_order_relaxed)) break;
      if (!claim_.compare_exchange_weak(c, c + 1, std::memory_order_acq_rel,
                                        std::memory_order_acquire)) {
        continue;
      }
      call_(fn_, item, thread);
      ++count;
      if (thread != 0) done_.fetch_add(1, std::memory_order_release);  // the caller waits on it
      c = claim_.load(std::memory_order_acquire);
    }
    return count;
  }

  void workerLoop(int w) {
    std::uint64_t seen = 0;  // the generation the team was created with; never missed
    for (;;) {
      int spins = 0;
      std::uint64_t g;
      while ((g = generation_.load(std::memory_order_acquire)) == seen) {
        if (++spins < kSpins) {
          spinPause();
          continue;
        }
        // Nothing for a while: sleep until the next loop (or the destructor). The increment of
        // sleepers_ and the caller's store of the generation are both sequentially
        // consistent, so either the caller sees a sleeper and notifies under the mutex, or
        // this thread sees the new generation before it waits: no wake-up is lost.
        std::unique_lock<std::mutex> lock(mutex_);
        sleepers_.fetch_add(1);
        wake_.wait(lock, [&] { return generation_.load() != seen; });
        sleepers_.fetch_sub(1);
        spins = 0;
      }
      seen = g;
      if (stop_) return;
      work(g, w);
    }
  }

  static constexpr int kSpins = 4000;     // about 20-100 us of spinning before sleeping
  static constexpr int kWaitSpins = 200;  // about 1-5 us, a short item, before yielding
  static constexpr int kSerialLoops = 200;  // loops on the caller alone once the team is slow
  double slow_ = 0.0;     // moving share of recent loops in which the team was slower
  int serial_loops_ = 0;  // loops left to run on the caller alone
  int threads_;
  std::vector<std::thread> workers_;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<std::uint64_t> claim_{0};  // generation << 32 | next item
  std::atomic<int> done_{0};             // items finished by the workers in this loop
  std::atomic<int> sleepers_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;  // written under mutex_ before the last generation
  const void* fn_ = nullptr;
  void (*call_)(const void*, int, int) = nullptr;
  std::atomic<int> n_{0};
};

}  // namespace idmpc
