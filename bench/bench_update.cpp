// Where the time of one C/GMRES update goes, on the paper's ANYmal problem (section 4.3,
// N = 20, kmax = 400, n = dim U = 960): one residual evaluation F (an update makes kmax + 3 of
// them), the GMRES orthogonalisation alone (400 Krylov steps with an operator that costs next
// to nothing), and the whole update, with one and two threads for the stage evaluations.

#include <benchmark/benchmark.h>

#include <random>

#include "idmpc/experiments/twist_experiment.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/solvers/gmres.hpp"

namespace {

using namespace idmpc;

struct Fixture {
  Model model = loadModel("anymal");
  experiments::TwistSettings settings;
  VectorX q0, x;
  experiments::TwistProblem problem;

  explicit Fixture(int threads, bool vjp = true) {
    settings.threads = threads;
    settings.derivatives_vjp = vjp;
    q0 = experiments::twistStandingConfiguration(model, settings.base_height);
    problem = experiments::makeTwistProblem(model, settings, q0);
    x = VectorX::Zero(model.nq + model.nv);
    x.head(model.nq) = q0;
  }
};

// range(1) = 0: the full derivative matrices instead of the vector-Jacobian products.
void BM_residual(benchmark::State& state) {
  Fixture fx(static_cast<int>(state.range(0)), state.range(1) != 0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  VectorX U = fx.problem.U0;
  for (int k = 0; k < U.size(); ++k) U[k] += u(rng);
  VectorX F;
  for (auto _ : state) {
    fx.problem.ocp->residual(2.5, fx.x, 0.2, U, F);
    benchmark::DoNotOptimize(F.data());
  }
  state.counters["stages"] = fx.settings.N;
}

void BM_orthogonalisation(benchmark::State& state) {
  const int n = 960, kmax = 400;
  const auto method = static_cast<Orthogonalization>(state.range(0));
  Gmres gmres(n, kmax, method);
  // A cheap non-normal operator (a diagonal plus a cyclic shift) whose Krylov space does not
  // close before kmax steps: out_i = d_i v_i + v_{i+1}.
  VectorX d(n), b(n);
  for (int i = 0; i < n; ++i) {
    d[i] = 1.0 + 0.5 * std::sin(0.37 * i);
    b[i] = std::cos(0.1 * i);
  }
  auto apply = [&](const Eigen::Ref<const VectorX>& v, VectorX& out) {
    out.head(n - 1) = d.head(n - 1).cwiseProduct(v.head(n - 1)) + v.tail(n - 1);
    out[n - 1] = d[n - 1] * v[n - 1] + v[0];
  };
  VectorX x(n);
  double res = 0.0;
  for (auto _ : state) {
    x.setZero();
    const int steps = gmres.solve(apply, b, x, res);
    benchmark::DoNotOptimize(x.data());
    state.counters["steps"] = steps;
  }
  state.SetLabel(method == Orthogonalization::Modified ? "modified Gram-Schmidt"
                                                       : "classical Gram-Schmidt twice");
}

void BM_update(benchmark::State& state) {
  Fixture fx(static_cast<int>(state.range(0)));
  CGmresSettings cs = fx.problem.solver;
  cs.orthogonalization = static_cast<Orthogonalization>(state.range(1));
  CGmresSolver solver(*fx.problem.ocp, cs);
  solver.initialize(0.0, fx.x, fx.problem.U0);
  double t = 2.0;  // the twist starts: the yaw reference moves
  for (auto _ : state) {
    solver.update(t, fx.x);
    t += cs.sampling_period;
    benchmark::DoNotOptimize(solver.solution().data());
  }
  state.counters["residuals"] = cs.kmax + 3;
  state.SetLabel(cs.orthogonalization == Orthogonalization::Modified ? "modified Gram-Schmidt"
                                                                     : "classical Gram-Schmidt twice");
}

const int kMgs = static_cast<int>(Orthogonalization::Modified);
const int kCgs2 = static_cast<int>(Orthogonalization::ClassicalTwice);

BENCHMARK(BM_residual)
    ->ArgNames({"threads", "vjp"})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({1, 0})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK(BM_orthogonalisation)->ArgName("method")->Arg(kMgs)->Arg(kCgs2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_update)
    ->ArgNames({"threads", "method"})
    ->Args({1, kMgs})
    ->Args({2, kMgs})
    ->Args({2, kCgs2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
