// Where the time of one Newton real-time iteration goes (docs/newton.md), on the paper's
// ANYmal twist problem (N = 20, nv = 18, four point feet) and the swing-up arm (N = 30,
// nv = 4): the linearisation (the stage derivatives, RNEA derivatives inside, with the
// condensing of u and the stage equalities' Jacobians) with one and two threads, the RNEA
// derivatives alone, the stage linearisation in parts (BM_stageParts: its RNEA-derivative
// pass, its cost pass, the condensing and equalities as the difference, and the condensing
// products timed on their own), the Riccati recursion's backward and forward sweeps, one
// line-search trial point (the problem's value and equalities), and the whole update.

#include <benchmark/benchmark.h>

#include <ctime>
#include <memory>
#include <vector>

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

// The stage linearisation in parts (issue 12 item 8's "condensing"), on the same stage data
// in the same run: per iteration, over the N stages of the fixture's iterate on one thread,
// each stage with its own data, workspace and blocks (as MultipleShootingProblem::linearize
// keeps them), in microseconds of the thread's CPU time per iteration (all N stages):
//  * linearize_us: InverseDynamicsStage::linearize, the whole stage linearisation;
//  * rnea_derivatives_us: its RNEA-derivative pass alone (computeRneaDerivatives with the
//    declared contacts' forces, as the stage calls it);
//  * cost_us: its cost pass alone (CostSum::linearize into zeroed g_z and H_z, on that pass);
//  * condensing_and_equalities_us = linearize - rnea_derivatives - cost: a difference, not a
//    timing of its own. What the stage adds to its two passes: u condensed out of the cost
//    (condenseCost), the equalities and their Jacobians (passive rows, Baumgarte's rows, user
//    constraints), and the copies between them;
//  * condensing_products_us: the condensing alone, timed on each stage's own matrices after
//    its linearisation: H = H_nn + X + X^T with X = Jid^T (1/2 Hz_uu Jid + Hz_un) and
//    g = g_n + Jid^T g_u (docs/newton.md, "Linearisation"), the block copies included. These
//    products are written again below, with the same Eigen expressions on the same dynamic
//    sizes as InverseDynamicsStage::condenseCost (src/ocp/stage_linearization.cpp), which is
//    private: a copy, so it times those products but does not follow later changes there.
// The benchmark's time column is the sum of the four timed loops.
void condensingProducts(int nv, int nf, const KnotGradient& gz, StageLinearization& lin) {
  const int n3 = 3 * nv, u = n3, f = n3 + nv;
  const MatrixX& Hz = lin.Hz;
  lin.H.topLeftCorner(n3, n3) = Hz.topLeftCorner(n3, n3);
  lin.Hun.leftCols(n3) = Hz.block(u, 0, nv, n3);
  if (nf > 0) {
    lin.H.topRightCorner(n3, nf) = Hz.block(0, f, n3, nf);
    lin.H.bottomLeftCorner(nf, n3) = Hz.block(f, 0, nf, n3);
    lin.H.bottomRightCorner(nf, nf) = Hz.block(f, f, nf, nf);
    lin.Hun.rightCols(nf) = Hz.block(u, f, nv, nf);
  }
  lin.HuJ = lin.Hun;
  lin.HuJ.noalias() += 0.5 * Hz.block(u, u, nv, nv) * lin.Jid;
  lin.X.noalias() = lin.Jid.transpose() * lin.HuJ;
  lin.H += lin.X + lin.X.transpose();
  lin.g.segment(0, nv) = gz.q;
  lin.g.segment(nv, nv) = gz.v;
  lin.g.segment(2 * nv, nv) = gz.a;
  lin.g.tail(nf) = gz.f;
  lin.g.noalias() += lin.Jid.transpose() * gz.u;
}

void BM_stageParts(benchmark::State& state) {
  const int problem = static_cast<int>(state.range(0));
  Fixture fx(problem, 1);
  const Model& m = *fx.model;
  const InverseDynamicsStage& stage = fx.ocp->stage();
  const ContactSchedule& schedule = fx.ocp->contactSchedule();
  const std::vector<FrameForce>& contacts = stage.contacts();
  const int N = fx.ms->N(), nf = totalDim(contacts);
  const double dtau = fx.horizon / N;
  std::vector<StageData> d;
  std::vector<StageWorkspace> w;
  std::vector<StageLinearization> lin;
  d.reserve(N);
  w.reserve(N);
  lin.reserve(N);
  for (int i = 0; i < N; ++i) {
    d.push_back(stage.createData());
    w.push_back(stage.createLinearizationWorkspace());
    lin.push_back(stage.createLinearization());
    d[i].t = fx.t + i * dtau;
    d[i].a = fx.z.a[i];
    d[i].f = fx.z.f[i];
  }
  // The thread's CPU time, as the cpu_time column (wall time counts the preemptions of a
  // shared machine).
  struct Clock {
    static double now() {
      timespec ts;
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
      return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
    }
  };
  auto us = [](double a, double b) { return b - a; };
  double t_lin = 0.0, t_rnea = 0.0, t_cost = 0.0, t_cond = 0.0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    for (int i = 0; i < N; ++i) {
      benchmark::DoNotOptimize(stage.linearize(schedule, i, fx.z.q[i], fx.z.v[i], w[i], d[i], lin[i]));
    }
    const auto t1 = Clock::now();
    for (int i = 0; i < N; ++i) {
      if (nf > 0) {
        computeRneaDerivatives(m, w[i].dynamics, fx.z.q[i], fx.z.v[i], d[i].a, contacts, d[i].f, w[i].dtau_df);
      } else {
        computeRneaDerivatives(m, w[i].dynamics, fx.z.q[i], fx.z.v[i], d[i].a);
      }
      benchmark::DoNotOptimize(w[i].dynamics.dtau_dq.data());
    }
    const auto t2 = Clock::now();
    for (int i = 0; i < N; ++i) {
      const KnotPoint x{d[i].t, fx.z.q[i], fx.z.v[i], d[i].a, d[i].u, d[i].f, w[i].dynamics};
      d[i].g.setZero();
      lin[i].Hz.setZero();
      benchmark::DoNotOptimize(stage.cost().linearize(x, d[i].cost, d[i].g, lin[i].Hz));
    }
    const auto t3 = Clock::now();
    for (int i = 0; i < N; ++i) {
      condensingProducts(m.nv, nf, d[i].g, lin[i]);
      benchmark::DoNotOptimize(lin[i].H.data());
    }
    const auto t4 = Clock::now();
    t_lin += us(t0, t1);
    t_rnea += us(t1, t2);
    t_cost += us(t2, t3);
    t_cond += us(t3, t4);
  }
  const auto avg = benchmark::Counter::kAvgIterations;
  state.counters["linearize_us"] = benchmark::Counter(t_lin, avg);
  state.counters["rnea_derivatives_us"] = benchmark::Counter(t_rnea, avg);
  state.counters["cost_us"] = benchmark::Counter(t_cost, avg);
  state.counters["condensing_and_equalities_us"] = benchmark::Counter(t_lin - t_rnea - t_cost, avg);
  state.counters["condensing_products_us"] = benchmark::Counter(t_cond, avg);
  state.SetLabel(std::string(name(problem)) + ", one thread; counters: us per iteration, all stages");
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
  s.horizon.Tf = fx.horizon;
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
BENCHMARK(BM_stageParts)->ArgName("problem")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_riccatiBackward)->ArgName("problem")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_riccatiForward)->ArgName("problem")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_lineSearchTrial)->ArgName("problem")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_update)->ArgNames({"problem", "threads"})->Args({0, 1})->Args({0, 2})->Args({1, 1})
    ->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
