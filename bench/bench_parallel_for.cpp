// The stage-evaluation thread team against the one it replaced (a static split of the items
// with a spin-then-yield wait for every worker), quiet and on a loaded machine: a loop of 20
// items of 5 us or 30 us (a twist residual's stages take about 5 us each, a chain:32
// residual's stages about 30 us). Run it twice: quietly, and with two
// busy processes on the two cores (for example `yes > /dev/null &` twice):
//   build/bench/bench_parallel_for --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "idmpc/util/parallel_for.hpp"

namespace {

// The previous implementation (idmpc e8ccace), kept here as the reference.
class SpinTeam {
 public:
  /// threads >= 1 (1: everything runs on the caller).
  explicit SpinTeam(int threads) : threads_(threads < 1 ? 1 : threads) {
    for (int w = 1; w < threads_; ++w) workers_.emplace_back([this, w] { workerLoop(w); });
  }
  ~SpinTeam() {
    stop_.store(true, std::memory_order_release);
    generation_.fetch_add(1, std::memory_order_acq_rel);
    for (std::thread& t : workers_) t.join();
  }
  SpinTeam(const SpinTeam&) = delete;
  SpinTeam& operator=(const SpinTeam&) = delete;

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


void spinFor(std::chrono::microseconds d) {
  const auto until = std::chrono::steady_clock::now() + d;
  while (std::chrono::steady_clock::now() < until) {
  }
}

template <class Team>
void loops(benchmark::State& state) {
  Team team(static_cast<int>(state.range(0)));
  const std::chrono::microseconds item_time(state.range(1));
  std::vector<double> out(20);
  for (auto _ : state) {
    team.run(20, [&](int item, int) {
      spinFor(item_time);
      out[static_cast<size_t>(item)] = item;
    });
    benchmark::DoNotOptimize(out.data());
  }
}

void BM_new_team(benchmark::State& state) { loops<idmpc::ParallelFor>(state); }
void BM_previous_team(benchmark::State& state) { loops<SpinTeam>(state); }

}  // namespace

BENCHMARK(BM_new_team)->ArgNames({"threads", "item_us"})->ArgsProduct({{1, 2}, {5, 30}})
    ->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_previous_team)->ArgNames({"threads", "item_us"})->ArgsProduct({{1, 2}, {5, 30}})
    ->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK_MAIN();
