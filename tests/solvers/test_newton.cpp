// The Newton-type solver on the multiple-shooting problem (docs/newton.md): its linearisation
// against finite differences, the Riccati step against the dense KKT system of the same
// linearisation, convergence from a cold start, and the optimum against C/GMRES's.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>

#include "idmpc/experiments/chain_problem.hpp"
#include "idmpc/experiments/twist_experiment.hpp"
#include "idmpc/ocp/multiple_shooting.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/solvers/cgmres_solver.hpp"
#include "idmpc/solvers/newton_solver.hpp"
#include "idmpc/solvers/riccati.hpp"
#include "support/dense_kkt.hpp"
#include "support/random_state.hpp"
#include "support/shooting_checks.hpp"

namespace idmpc::test {
namespace {

// A problem of the experiments with a state and a time off its trivial solution.
struct Case {
  std::unique_ptr<Model> model;
  std::unique_ptr<InverseDynamicsOcp> ocp;
  VectorX x, U;  // the state, and a guess of U for the C/GMRES problem
  double t = 0.0, horizon = 1.0;
};

Case makeCase(const std::string& name, std::mt19937& rng) {
  Case c;
  if (name == "anymal") {
    c.model = std::make_unique<Model>(loadModel("anymal"));
    experiments::TwistSettings ts;
    ts.N = 5;
    ts.threads = 1;
    const VectorX q0 = experiments::twistStandingConfiguration(*c.model, ts.base_height);
    experiments::TwistProblem tp = experiments::makeTwistProblem(*c.model, ts, q0);
    c.ocp = std::move(tp.ocp);
    c.U = tp.U0;
    c.x.resize(c.model->nq + c.model->nv);
    c.x << integrate(*c.model, q0, randomVector(c.model->nv, rng, 0.02)), randomVector(c.model->nv, rng, 0.2);
    c.t = 2.5;  // the yaw reference moves
    c.horizon = tp.solver.horizon.Tf;
    return c;
  }
  const bool arm = name == "arm";
  c.model = std::make_unique<Model>(arm ? buildChain(4, 1) : buildChain(16, 4));
  const int nv = c.model->nv;
  const experiments::ChainProblemSettings s =
      arm ? experiments::ChainProblemSettings{10, 1.0, 0.1, 0.005, 1e-4, false, true}
          : experiments::ChainProblemSettings{10, 1.0, 0.1, 0.1, 0.01, false, true};
  std::unique_ptr<OcpProblem> p = experiments::makeChainProblem(*c.model, VectorX::Zero(nv), s);
  c.ocp.reset(dynamic_cast<InverseDynamicsOcp*>(p.release()));
  c.x.resize(2 * nv);
  c.x << randomVector(nv, rng, 0.8), randomVector(nv, rng, 0.5);
  if (arm) c.x[0] = M_PI - 0.5;
  c.U = randomVector(c.ocp->dimU(), rng, 0.1);
  c.t = 0.2;
  return c;
}

// An iterate off the solution and off the state equations: the rollout of the guess, each
// state then moved a little.
ShootingIterate perturbedIterate(const Case& c, MultipleShootingProblem& ms, std::mt19937& rng) {
  ShootingIterate z = ms.createIterate();
  ms.iterateFromU(c.x, c.horizon, c.U, z);
  const Model& model = *c.model;
  for (size_t i = 1; i < z.q.size(); ++i) {
    z.q[i] = integrate(model, z.q[i], randomVector(model.nv, rng, 0.01));
    z.v[i] += randomVector(model.nv, rng, 0.05);
  }
  for (size_t i = 0; i < z.a.size(); ++i) {
    z.a[i] += randomVector(model.nv, rng, 0.5);
    z.f[i] += randomVector(z.f[i].size(), rng, 2.0);
  }
  return z;
}

class NewtonTest : public ::testing::TestWithParam<std::string> {};

TEST_P(NewtonTest, RiccatiStepEqualsTheDenseKktSolution) {
  std::mt19937 rng(1210);
  const Case c = makeCase(GetParam(), rng);
  MultipleShootingProblem ms(*c.ocp);
  const ShootingIterate z = perturbedIterate(c, ms, rng);
  LqProblem lq = ms.createLqProblem();
  ms.linearize(c.t, c.x, c.horizon, z, lq);
  expectRiccatiEqualsDenseKkt(ms, lq);
}

// The LQ problem is the linearisation of the problem: its gradient gives the objective's
// directional derivative (central differences along a random direction, on the manifold),
// and its step, which solves the linearised equalities, reduces their l1 norm at the rate
// the linearisation promises: |c(z (+) e dz)|_1 = (1 - e) |c(z)|_1 + O(e^2).
TEST_P(NewtonTest, LinearisationMatchesFiniteDifferences) {
  std::mt19937 rng(1211);
  const Case c = makeCase(GetParam(), rng);
  MultipleShootingProblem ms(*c.ocp);
  const ShootingIterate z = perturbedIterate(c, ms, rng);
  LqProblem lq = ms.createLqProblem();
  const double J = ms.linearize(c.t, c.x, c.horizon, z, lq);
  const MultipleShootingProblem::Evaluation e = ms.evaluate(c.t, c.x, c.horizon, z);
  EXPECT_NEAR(J, e.cost, 1e-12 * std::abs(J));

  expectObjectiveSlope(ms, c.t, c.x, c.horizon, z, lq, rng);

  expectViolationRate(ms, c.t, c.x, c.horizon, z, lq);
}

// From a cold start (every knot at the measured state, no acceleration, no force) the solve
// reaches a KKT residual of 1e-9. The residual per iteration is printed.
// With Gauss-Newton Hessians the rate is linear; with the Lagrangian's Hessian
// (LagrangianDifferences) Newton's: the residual ratio of the last iterations falls towards 0.
TEST_P(NewtonTest, SolveConvergesFromAColdStart) {
  std::mt19937 rng(1212);
  const Case c = makeCase(GetParam(), rng);
  MultipleShootingProblem ms(*c.ocp);
  for (const HessianMode mode : {HessianMode::GaussNewton, HessianMode::LagrangianDifferences}) {
    const bool exact = mode == HessianMode::LagrangianDifferences;
    ShootingIterate z = ms.createIterate();
    ms.iterateAtState(c.x, z);
    if (GetParam() == "anymal") ms.iterateFromU(c.x, c.horizon, c.U, z);  // standing, the weight on the feet
    NewtonSettings settings;
    settings.hessian = mode;
    NewtonSolver solver(ms, settings);
    const SolverStatus status = solver.solve(c.t, c.x, c.horizon, z);
    const std::vector<double>& r = solver.kktHistory();
    std::printf("%s, %s: KKT residual per iteration (step length, ratio)\n", GetParam().c_str(),
                exact ? "Lagrangian Hessian" : "Gauss-Newton");
    for (size_t k = 0; k < r.size(); ++k) {
      std::printf("  %2zu  %.3e  %s  %.3f\n", k, r[k],
                  k < solver.stepHistory().size() ? std::to_string(solver.stepHistory()[k]).c_str() : "        ",
                  k > 0 ? r[k] / r[k - 1] : 0.0);
    }
    ASSERT_EQ(status, SolverStatus::Ok) << solverStatusName(status);
    EXPECT_LT(solver.kktResidual(), 1e-9);
    std::printf("  %d iterations fell back to Gauss-Newton\n", solver.gaussNewtonFallbacks());
    if (exact) {
      ASSERT_GE(r.size(), 3u);
      const size_t n = r.size();
      EXPECT_LT(r[n - 1] / r[n - 2], 0.01) << "superlinear: the last ratio";
      EXPECT_LT(r[n - 1] / r[n - 2], r[n - 2] / r[n - 3]) << "superlinear: ratios falling";
    }
  }
}

// The multiple-shooting problem has the optimum of the C/GMRES problem (the same
// discretisation): Newton-GMRES on F(U) = 0, started from the Newton solve's a_i and f_i
// with zero multipliers (from the random guess it does not converge for chain:16:4), stays
// there and agrees on every knot.
TEST_P(NewtonTest, OptimumEqualsTheCGmresOne) {
  std::mt19937 rng(1213);
  Case c = makeCase(GetParam(), rng);
  MultipleShootingProblem ms(*c.ocp);
  ShootingIterate reference = ms.createIterate(), z = ms.createIterate();
  ms.iterateAtState(c.x, z);
  if (GetParam() == "anymal") ms.iterateFromU(c.x, c.horizon, c.U, z);
  NewtonSettings settings;
  settings.hessian = HessianMode::LagrangianDifferences;
  NewtonSolver solver(ms, settings);
  ASSERT_EQ(solver.solve(c.t, c.x, c.horizon, z), SolverStatus::Ok)
      << solver.kktResidual() << " after " << solver.iterations() << " iterations, last step "
      << (solver.stepHistory().empty() ? 0.0 : solver.stepHistory().back());

  CGmresSettings cs;
  cs.horizon.Tf = c.horizon;
  cs.horizon.alpha = 0.0;  // T = Tf at every t
  cs.newton_tolerance = 1e-9;
  cs.newton_max_iterations = 100;
  CGmresSolver cgmres(*c.ocp, cs);
  VectorX U0 = VectorX::Zero(c.ocp->dimU());
  for (int i = 0; i < ms.N(); ++i) {
    c.ocp->blocks(U0).a(i) = z.a[i];
    c.ocp->blocks(U0).f(i) = z.f[i];
  }
  ASSERT_EQ(cgmres.initialize(c.t, c.x, U0), SolverStatus::Ok) << cgmres.residualNorm();
  ms.iterateFromU(c.x, c.horizon, cgmres.solution(), reference);
  EXPECT_LT(maxRelativeError(z.a, reference.a), 1e-6);
  EXPECT_LT(maxRelativeError(z.v, reference.v), 1e-6);
  EXPECT_LT(maxRelativeError(z.q, reference.q), 1e-6);
  if (ms.nw() > c.model->nv) {
    EXPECT_LT(maxRelativeError(z.f, reference.f), 1e-6);
  }
  // u_0 of both: eq. (33).
  const VectorX u_ms = ms.torque(z.q[0], z.v[0], z);
  const VectorX u_cg = c.ocp->torque(c.x.head(c.model->nq), c.x.tail(c.model->nv), cgmres.solution());
  EXPECT_LT((u_ms - u_cg).norm(), 1e-6 * (1.0 + u_cg.norm()));
}

INSTANTIATE_TEST_SUITE_P(Problems, NewtonTest, ::testing::Values("arm", "chain:16:4", "anymal"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& ch : n) if (ch == ':') ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace idmpc::test
