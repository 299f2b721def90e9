// One residual evaluation F(U, x, t) per model and formulation: the paper's chains at N = 50
// (the sweep's costs) and ANYmal on four feet at N = 20 (Table 3), with the vector-Jacobian
// and the full-matrix derivative paths side by side.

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
  auto q = std::make_shared<ConfigurationCost>(m, Weight::scaledIdentity(m.nq, 1.0), Reference(qref));
  auto v = std::make_shared<QuadraticCost>(KnotVariable::Velocity, Weight::scaledIdentity(m.nv, 0.1));
  c.stage.add("q", q);
  c.stage.add("v", v);
  if (!fd) c.stage.add("a", std::make_shared<QuadraticCost>(KnotVariable::Acceleration, Weight::scaledIdentity(m.nv, 0.1)));
  c.stage.add("u", std::make_shared<QuadraticCost>(KnotVariable::Torque, Weight::scaledIdentity(nu, 0.01)));
  c.terminal.add("q", q);
  c.terminal.add("v", v);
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

void BM_anymal(benchmark::State& state, DerivativeMode mode) {
  const Model model = loadModel("anymal");
  VectorX qref = neutralConfiguration(model);
  qref[2] = 0.48;
  const double legs[4][3] = {{0.0315, 0.4, -0.806}, {-0.0315, 0.4, -0.806}, {0.0315, -0.4, 0.806},
                             {-0.0315, -0.4, 0.806}};
  const char* prefixes[4] = {"LF", "RF", "LH", "RH"};
  const char* joints[3] = {"_HAA", "_HFE", "_KFE"};
  for (int l = 0; l < 4; ++l) {
    for (int j = 0; j < 3; ++j) {
      qref[model.joints[model.jointIndex(std::string(prefixes[l]) + joints[j])].idx_q] = legs[l][j];
    }
  }
  VectorX qw = VectorX::Constant(model.nq, 0.1);
  qw.head<7>() << 1, 1, 10, 100, 100, 100, 100;
  VectorX vw = VectorX::Constant(model.nv, 0.1);
  vw.head<6>().setConstant(10.0);
  VectorX aw = VectorX::Constant(model.nv, 0.01);
  aw.head<6>().setConstant(0.1);
  auto qc = std::make_shared<ConfigurationCost>(model, Weight::diagonal(qw), Reference(qref));
  auto vc = std::make_shared<QuadraticCost>(KnotVariable::Velocity, Weight::diagonal(vw));
  CostSum stage, terminal;
  stage.add("q", qc);
  stage.add("v", vc);
  stage.add("a", std::make_shared<QuadraticCost>(KnotVariable::Acceleration, Weight::diagonal(aw)));
  stage.add("u", std::make_shared<QuadraticCost>(KnotVariable::Torque, Weight::scaledIdentity(model.nv, 1e-4)));
  stage.add("f", std::make_shared<QuadraticCost>(KnotVariable::Force, Weight::scaledIdentity(12, 1e-4)));
  terminal.add("q", qc);
  terminal.add("v", vc);
  InverseDynamicsOcpSettings s;
  s.N = 20;
  s.baumgarte = {20.0, 400.0};
  s.derivatives = mode;
  for (const char* foot : {"LF_FOOT", "LH_FOOT", "RF_FOOT", "RH_FOOT"}) {
    Contact c;
    c.frame = foot;
    s.contacts.push_back(c);
  }
  InverseDynamicsOcp ocp(model, stage, terminal, s);
  std::mt19937 rng(6);
  VectorX x(ocp.dimX());
  x << qref, randomVec(model.nv, rng, 0.1);
  const VectorX U = randomVec(ocp.dimU(), rng, 1.0);
  VectorX F;
  for (auto _ : state) {
    ocp.residual(0.1, x, 0.2, U, F);
    benchmark::DoNotOptimize(F.data());
  }
  state.counters["nv"] = model.nv;
  state.counters["N"] = 20;
}

int registerAll() {
  for (int nj : {4, 8, 16, 24, 32}) {
    const std::string m = "chain:" + std::to_string(nj);
    benchmark::RegisterBenchmark(("id_vjp/" + m).c_str(), BM_chain, nj, false, DerivativeMode::VectorJacobian)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("id_matrix/" + m).c_str(), BM_chain, nj, false, DerivativeMode::FullMatrix)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("fd_vjp/" + m).c_str(), BM_chain, nj, true, DerivativeMode::VectorJacobian)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("fd_matrix/" + m).c_str(), BM_chain, nj, true, DerivativeMode::FullMatrix)->Unit(benchmark::kMicrosecond);
  }
  benchmark::RegisterBenchmark("id_vjp/anymal", BM_anymal, DerivativeMode::VectorJacobian)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("id_matrix/anymal", BM_anymal, DerivativeMode::FullMatrix)->Unit(benchmark::kMicrosecond);
  return 0;
}
const int kRegistered = registerAll();

}  // namespace

BENCHMARK_MAIN();
