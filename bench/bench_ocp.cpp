// One residual evaluation F(U, x, t) per formulation on the paper's chains at N = 50 (the
// sweep's costs), with the vector-Jacobian and the full-matrix derivative paths side by side.
// ANYmal's residual (the twist's problem) is in bench_update.

#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <string>

#include "idmpc/ocp/forward_dynamics_ocp.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"

namespace {

using namespace idmpc;

VectorX randomVec(int n, std::mt19937& rng, double s) {
  std::uniform_real_distribution<double> u(-s, s);
  VectorX x(n);
  for (int k = 0; k < n; ++k) x[k] = u(rng);
  return x;
}

struct ChainCosts {
  CostSum stage, terminal;
};

ChainCosts chainCosts(const Model& m, bool fd) {
  ChainCosts c;
  VectorX qref = VectorX::Zero(m.nq);
  qref[0] = -M_PI;
  const int nu = fd ? m.nactuated() : m.nv;
  const auto q = std::make_shared<ConfigurationResidual>(m, Reference(qref));
  const auto v = std::make_shared<VariableResidual>(KnotVariable::Velocity, m.nv);
  c.stage.add("q", q, Weight::scaledIdentity(m.nq, 1.0));
  c.stage.add("v", v, Weight::scaledIdentity(m.nv, 0.1));
  if (!fd) {
    c.stage.add("a", std::make_shared<VariableResidual>(KnotVariable::Acceleration, m.nv),
                Weight::scaledIdentity(m.nv, 0.1));
  }
  c.stage.add("u", std::make_shared<VariableResidual>(KnotVariable::Torque, nu), Weight::scaledIdentity(nu, 0.01));
  c.terminal.add("q", q, Weight::scaledIdentity(m.nq, 1.0));
  c.terminal.add("v", v, Weight::scaledIdentity(m.nv, 0.1));
  return c;
}

void BM_chain(benchmark::State& state, int nj, bool fd, DerivativeMode mode) {
  const Model model = buildChain(nj, 0);
  ChainCosts c = chainCosts(model, fd);
  std::mt19937 rng(5);
  VectorX x(model.nq + model.nv);
  x << randomVec(model.nq, rng, 1.0), randomVec(model.nv, rng, 0.5);
  VectorX F;
  if (fd) {
    ForwardDynamicsOcpSettings s;
    s.N = 50;
    s.acceleration_weight = Weight::scaledIdentity(model.nv, 0.1);
    s.derivatives = mode;
    ForwardDynamicsOcp ocp(model, c.stage, c.terminal, s);
    const VectorX U = randomVec(ocp.dimU(), rng, 1.0);
    for (auto _ : state) {
      ocp.residual(0.1, x, 1.0, U, F);
      benchmark::DoNotOptimize(F.data());
    }
  } else {
    InverseDynamicsOcpSettings s;
    s.N = 50;
    s.derivatives = mode;
    InverseDynamicsOcp ocp(model, c.stage, c.terminal, s);
    const VectorX U = randomVec(ocp.dimU(), rng, 1.0);
    for (auto _ : state) {
      ocp.residual(0.1, x, 1.0, U, F);
      benchmark::DoNotOptimize(F.data());
    }
  }
  state.counters["nv"] = model.nv;
  state.counters["N"] = 50;
}

int registerAll() {
  for (int nj : {4, 8, 16, 24, 32}) {
    const std::string m = "chain:" + std::to_string(nj);
    benchmark::RegisterBenchmark(("id_vjp/" + m).c_str(), BM_chain, nj, false, DerivativeMode::VectorJacobian)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("id_matrix/" + m).c_str(), BM_chain, nj, false, DerivativeMode::FullMatrix)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("fd_vjp/" + m).c_str(), BM_chain, nj, true, DerivativeMode::VectorJacobian)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("fd_matrix/" + m).c_str(), BM_chain, nj, true, DerivativeMode::FullMatrix)->Unit(benchmark::kMicrosecond);
  }
  return 0;
}
const int kRegistered = registerAll();

}  // namespace

BENCHMARK_MAIN();
