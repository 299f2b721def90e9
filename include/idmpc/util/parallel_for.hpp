#pragma once

// A fixed team of worker threads for short, regular parallel loops (the stage evaluations of
// one residual, some 10-100 us each): the caller takes part, the workers spin briefly on an
// atomic generation counter and then yield, so starting a loop costs about a microsecond.
// Thread w takes the contiguous block of items [w n / threads, (w + 1) n / threads) (thread 0
// is the caller): neighbouring items, whose outputs often share cache lines, stay on one core.

#include <atomic>
#include <thread>
#include <vector>

namespace idmpc {

class ParallelFor {
 public:
  /// threads >= 1 (1: everything runs on the caller).
  explicit ParallelFor(int threads) : threads_(threads < 1 ? 1 : threads) {
    for (int w = 1; w < threads_; ++w) workers_.emplace_back([this, w] { workerLoop(w); });
  }
  ~ParallelFor() {
    stop_.store(true, std::memory_order_release);
    generation_.fetch_add(1, std::memory_order_acq_rel);
    for (std::thread& t : workers_) t.join();
  }
  ParallelFor(const ParallelFor&) = delete;
  ParallelFor& operator=(const ParallelFor&) = delete;

  int threads() const { return threads_; }

  /// Calls fn(item, thread) for item = 0 .. n-1 and returns when all are done. fn must not
  /// throw. fn is called through a plain function pointer (no std::function, so no heap
  /// allocation however much it captures).
  template <typename Fn>
  void run(int n, const Fn& fn) {
    if (threads_ == 1 || n <= 1) {
      for (int k = 0; k < n; ++k) fn(k, 0);
      return;
    }
    fn_ = &fn;
    call_ = [](const void* f, int item, int thread) { (*static_cast<const Fn*>(f))(item, thread); };
    n_ = n;
    pending_.store(threads_ - 1, std::memory_order_release);
    generation_.fetch_add(1, std::memory_order_acq_rel);
    for (int k = begin(0), e = begin(1); k < e; ++k) fn(k, 0);
    int spins = 0;
    while (pending_.load(std::memory_order_acquire) != 0) {
      // Yield when the workers are late: on a busy machine they may not be running.
      if (++spins < kSpins) {
        spinPause();
      } else {
        std::this_thread::yield();
      }
    }
  }

 private:
  int begin(int w) const { return static_cast<int>(static_cast<long>(w) * n_ / threads_); }

  static void spinPause() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }

  void workerLoop(int w) {
    unsigned seen = 0;  // the generation the team was created with; never missed
    for (;;) {
      int spins = 0;
      unsigned g;
      while ((g = generation_.load(std::memory_order_acquire)) == seen) {
        if (++spins < kSpins) {
          spinPause();
        } else {
          std::this_thread::yield();
        }
      }
      seen = g;
      if (stop_.load(std::memory_order_acquire)) return;
      for (int k = begin(w), e = begin(w + 1); k < e; ++k) call_(fn_, k, w);
      pending_.fetch_sub(1, std::memory_order_acq_rel);
    }
  }

  static constexpr int kSpins = 2000;  // about 10-50 us of spinning before yielding
  int threads_;
  std::vector<std::thread> workers_;
  std::atomic<unsigned> generation_{0};
  std::atomic<int> pending_{0};
  std::atomic<bool> stop_{false};
  const void* fn_ = nullptr;
  void (*call_)(const void*, int, int) = nullptr;
  int n_ = 0;
};

}  // namespace idmpc
