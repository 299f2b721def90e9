// Where the time of one Newton real-time iteration goes (docs/newton.md), on the paper's
// ANYmal twist problem (N = 20, nv = 18, four point feet) and the swing-up arm (N = 30,
// nv = 4): the linearisation (the stage derivatives, RNEA derivatives inside, with the
// condensing of u and the stage equalities' Jacobians) with one and two threads, the RNEA
// derivatives alone, the Riccati recursion's backward and forward sweeps, one line-search
// trial point (the problem's value and equalities), and the whole update.

#include <benchmark/benchmark.h>

#include <memory>

#include "idmpc/experiments/chain_problem.hpp"
#include "idmpc/experiments/twist_experiment.hpp"
#include "idmpc/ocp/multiple_shooting.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/rnea_derivatives.hpp"
#include "idmpc/solvers/newton_mpc.hpp"
#include "idmpc/solvers/riccati.hpp"

namespace {

using namespace idmpc;

// range: 0 the twist, 1 the swing-up arm.
struct Fixture {
  std::unique_ptr<Model> model;
  std::unique_ptr<InverseDynamicsOcp> ocp;
  std::unique_ptr<MultipleShootingProblem> ms;
  VectorX x;
  double t = 2.5, horizon = 0.2;
  ShootingIterate z;
  LqProblem lq;

  Fixture(int problem, int threads) {
    if (problem == 0) {
      model = std::make_unique<Model>(loadModel("anymal"));
      experiments::TwistSettings s;
      s.threads = threads;
      const VectorX q0 = experiments::twistStandingConfiguration(*model, s.base_height);
      experiments::TwistProblem tp = experiments::makeTwistProblem(*model, s, q0);
      ocp = std::move(tp.ocp);
      x = VectorX::Zero(model->nq + model->nv);
      x.head(model->nq) = q0;
      ms = std::make_unique<MultipleShootingProblem>(*ocp);
      z = ms->createIterate();
      ms->iterateFromU(x, horizon, tp.U0, z);
    } else {
      model = std::make_unique<Model>(buildChain(4, 1));
      std::unique_ptr<OcpProblem> p = experiments::makeChainProblem(
          *model, VectorX::Zero(4), experiments::ChainProblemSettings{30, 1.0, 0.1, 0.005, 1e-4, false, true});
      ocp.reset(static_cast<InverseDynamicsOcp*>(p.release()));
      x = VectorX::Zero(8);
      x[0] = 2.0;
      t = 1.0;
      horizon = 1.5;
      ms = std::make_unique<MultipleShootingProblem>(*ocp);
      z = ms->createIterate();
      ms->iterateAtState(x, z);
    }
    lq = ms->createLqProblem();
    ms->linearize(t, x, horizon, z, lq);
  }
};

const char* name(int problem) { return problem == 0 ? "twist (ANYmal, N 20)" : "swing-up arm (N 30)"; }

void BM_linearize(benchmark::State& state) {
  Fixture fx(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  for (auto _ : state) benchmark::DoNotOptimize(fx.ms->linearize(fx.t, fx.x, fx.horizon, fx.z, fx.lq));
  state.SetLabel(name(static_cast<int>(state.range(0))));
}

void BM_rneaDerivatives(benchmark::State& state) {
  Fixture fx(static_cast<int>(state.range(0)), 1);
  const Model& m = *fx.model;
  Data data(m);
  const VectorX q = fx.z.q[0], v = VectorX::Constant(m.nv, 0.1), a = VectorX::Constant(m.nv, 0.2);
  for (auto _ : state) {
    for (int i = 0; i < fx.ms->N(); ++i) computeRneaDerivatives(m, data, q, v, a);
    benchmark::DoNotOptimize(data.dtau_dq.data());
  }
  state.SetLabel(std::string(name(static_cast<int>(state.range(0)))) + ", N passes, no contacts");
}

void BM_riccatiBackward(benchmark::State& state) {
  Fixture fx(static_cast<int>(state.range(0)), 1);
  RiccatiRecursion r(fx.ms->N(), fx.ms->nx(), fx.ms->nw(), fx.ms->m());
  for (auto _ : state) benchmark::DoNotOptimize(r.backward(fx.lq));
  state.SetLabel(name(static_cast<int>(state.range(0))));
}

void BM_riccatiForward(benchmark::State& state) {
  Fixture fx(static_cast<int>(state.range(0)), 1);
  RiccatiRecursion r(fx.ms->N(), fx.ms->nx(), fx.ms->nw(), fx.ms->m());
  LqSolution sol(fx.ms->N(), fx.ms->nx(), fx.ms->nw(), fx.ms->m());
  r.backward(fx.lq);
  for (auto _ : state) {
    r.forward(fx.lq, sol);
    benchmark::DoNotOptimize(sol.dx.back().data());
  }
  state.SetLabel(name(static_cast<int>(state.range(0))));
}

void BM_lineSearchTrial(benchmark::State& state) {
  Fixture fx(static_cast<int>(state.range(0)), 1);
  for (auto _ : state) benchmark::DoNotOptimize(fx.ms->evaluate(fx.t, fx.x, fx.horizon, fx.z).cost);
  state.SetLabel(name(static_cast<int>(state.range(0))));
}

void BM_update(benchmark::State& state) {
  const int problem = static_cast<int>(state.range(0));
  Fixture fx(problem, static_cast<int>(state.range(1)));
  NewtonMpcSettings s;
  s.Tf = fx.horizon;
  s.sampling_period = problem == 0 ? 2.5e-3 : 1e-3;
  NewtonMpc mpc(*fx.ms, s);
  mpc.initialize(fx.t, fx.x, fx.z);
  double t = fx.t;
  for (auto _ : state) {
    t += s.sampling_period;
    mpc.update(t, fx.x);
    benchmark::DoNotOptimize(mpc.solution().a[0].data());
  }
  state.SetLabel(name(problem));
}

BENCHMARK(BM_linearize)->ArgNames({"problem", "threads"})->Args({0, 1})->Args({0, 2})->Args({1, 1})
    ->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_rneaDerivatives)->ArgName("problem")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_riccatiBackward)->ArgName("problem")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_riccatiForward)->ArgName("problem")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_lineSearchTrial)->ArgName("problem")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_update)->ArgNames({"problem", "threads"})->Args({0, 1})->Args({0, 2})->Args({1, 1})
    ->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
