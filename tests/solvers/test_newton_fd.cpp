// The forward-dynamics formulation under the Newton-type solver (docs/newton.md, "Forward
// dynamics"): its linearisation against finite differences, the Riccati step (general A and
// B) against the dense KKT system, an offline solve whose optimum satisfies the optimality
// conditions of the C/GMRES forward-dynamics problem, and a closed-loop swing-up.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "idmpc/error.hpp"
#include "idmpc/experiments/chain_problem.hpp"
#include "idmpc/experiments/swingup_experiment.hpp"
#include "idmpc/ocp/forward_dynamics_shooting.hpp"
#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/solvers/newton_solver.hpp"
#include "idmpc/solvers/riccati.hpp"
#include "ocp/ocp_fixtures.hpp"
#include "support/dense_kkt.hpp"
#include "support/random_state.hpp"
#include "support/shooting_checks.hpp"

namespace idmpc::test {
namespace {

// A forward-dynamics problem of the OCP fixtures (the odd robot with its user constraint),
// at a state off its solution, and a guess of its torques.
struct FdCase {
  OcpCase c;
  std::unique_ptr<ForwardDynamicsOcp> ocp;
  VectorX x, U;
  double t = 0.3, horizon = 0.5;
};

FdCase makeFdCase(const std::string& name, std::mt19937& rng, int N = 5) {
  FdCase f;
  f.c = makeOcpCase(name, true);
  const Model& model = *f.c.model;
  ForwardDynamicsOcpSettings s;
  s.N = N;
  s.acceleration_weight = Weight::scaledIdentity(model.nv, 0.005);
  f.ocp = std::make_unique<ForwardDynamicsOcp>(model, f.c.stage, f.c.terminal, s, f.c.constraints);
  const State st = randomState(model, rng, 0.5);
  f.x.resize(model.nq + model.nv);
  f.x << st.q, st.v;
  const bool light = name == "odd";  // light links: small torques and a short horizon
  f.U = randomVector(f.ocp->dimU(), rng, light ? 0.05 : 2.0);
  if (light) f.horizon = 0.1;
  return f;
}

// The rollout of the guess, each state then moved a little and each torque changed.
ShootingIterate perturbedIterate(const FdCase& f, ForwardDynamicsShootingProblem& ms, std::mt19937& rng) {
  ShootingIterate z = ms.createIterate();
  ms.iterateFromU(f.x, f.horizon, f.U, z);
  const Model& model = *f.c.model;
  for (size_t i = 1; i < z.q.size(); ++i) {
    z.q[i] = integrate(model, z.q[i], randomVector(model.nv, rng, 0.01));
    z.v[i] += randomVector(model.nv, rng, 0.05);
  }
  for (VectorX& u : z.u) u += randomVector(u.size(), rng, 0.02);
  return z;
}

class NewtonFdTest : public ::testing::TestWithParam<std::string> {};

TEST_P(NewtonFdTest, RiccatiStepEqualsTheDenseKktSolution) {
  std::mt19937 rng(1310);
  const FdCase f = makeFdCase(GetParam(), rng);
  ForwardDynamicsShootingProblem ms(*f.ocp);
  const ShootingIterate z = perturbedIterate(f, ms, rng);
  LqProblem lq = ms.createLqProblem();
  ms.linearize(f.t, f.x, f.horizon, z, lq);
  EXPECT_EQ(lq.stages[0].euler_dtau, 0.0) << "the FD state equation has no Euler structure";
  expectRiccatiEqualsDenseKkt(ms, lq);
}

// The velocity rows of the state equation, v_i + dtau FD(q_i, v_i, S^T u_i) - v_{i+1}, and the
// configuration rows in their explicit form F(dq_i, dv_i) = phi(q_i (+) dq_i, v_i + dv_i) (-)
// q_{i+1} (docs/newton.md, "State equation") against central differences along a random
// direction, per stage.
void expectStateEquationRows(const FdCase& f, const ShootingIterate& z, const LqProblem& lq,
                             std::mt19937& rng) {
  const Model& model = *f.c.model;
  const int nv = model.nv, N = lq.N();
  const double dtau = f.horizon / N, eps = 1e-6;
  Data data(model);
  VectorX tau = VectorX::Zero(nv);
  auto velocityRows = [&](const VectorX& q, const VectorX& v, const VectorX& u, const VectorX& v_next) {
    for (int j = 0; j < model.nactuated(); ++j) tau[model.actuated_dofs[j]] = u[j];
    return VectorX(v + dtau * aba(model, data, q, v, tau) - v_next);
  };
  auto configurationRows = [&](const VectorX& q, const VectorX& v, const VectorX& q_next) {
    return difference(model, q_next, integrate(model, q, VectorX(dtau * v)));
  };
  for (int i = 0; i < N; ++i) {
    const LqStage& s = lq.stages[i];
    const VectorX dx = randomVector(2 * nv, rng), dw = randomVector(s.nw(), rng), dv1 = randomVector(nv, rng);
    VectorX rp, rm, cp, cm;
    for (const double sign : {1.0, -1.0}) {
      const VectorX q = integrate(model, z.q[i], VectorX(sign * eps * dx.head(nv)));
      const VectorX v = z.v[i] + sign * eps * dx.tail(nv);
      (sign > 0 ? rp : rm) = velocityRows(q, v, z.u[i] + sign * eps * dw, z.v[i + 1] + sign * eps * dv1);
      (sign > 0 ? cp : cm) = configurationRows(q, v, z.q[i + 1]);
    }
    const VectorX lin_v = s.A.bottomRows(nv) * dx + s.B.bottomRows(nv) * dw - dv1;
    const VectorX lin_q = s.A.topRows(nv) * dx + s.B.topRows(nv) * dw;
    const VectorX fd_v = (rp - rm) / (2 * eps), fd_q = (cp - cm) / (2 * eps);
    EXPECT_LT((lin_v - fd_v).norm(), 1e-6 * (1.0 + fd_v.norm())) << "velocity rows, stage " << i;
    EXPECT_LT((lin_q - fd_q).norm(), 1e-6 * (1.0 + fd_q.norm())) << "configuration rows, stage " << i;
    EXPECT_LT((s.b.tail(nv) - velocityRows(z.q[i], z.v[i], z.u[i], z.v[i + 1])).norm(), 1e-12 * (1.0 + s.b.norm()));
    EXPECT_LT((s.b.head(nv) - configurationRows(z.q[i], z.v[i], z.q[i + 1])).norm(), 1e-12 * (1.0 + s.b.norm()));
  }
}

// As for the ID problem (test_newton.cpp): the LQ gradient gives the objective's directional
// derivative, and the state equation's rows are its linearisation. For vector-space models
// the LQ step also reduces the l1 norm of the equalities at the rate (1 - e) its
// linearisation promises; on a Lie group the explicit form's configuration rows measure the
// new knot's error in the tangent space of the old one, which agrees only up to a term in
// |c_q| |dq| (docs/newton.md, "State equation"), so that rate is not exact there.
TEST_P(NewtonFdTest, LinearisationMatchesFiniteDifferences) {
  std::mt19937 rng(1311);
  const FdCase f = makeFdCase(GetParam(), rng);
  ForwardDynamicsShootingProblem ms(*f.ocp);
  const ShootingIterate z = perturbedIterate(f, ms, rng);
  LqProblem lq = ms.createLqProblem();
  const double J = ms.linearize(f.t, f.x, f.horizon, z, lq);
  const ShootingProblem::Evaluation e = ms.evaluate(f.t, f.x, f.horizon, z);
  EXPECT_NEAR(J, e.cost, 1e-12 * std::abs(J));

  expectObjectiveSlope(ms, f.t, f.x, f.horizon, z, lq, rng);
  expectStateEquationRows(f, z, lq, rng);

  if (f.c.model->nq == f.c.model->nv) expectViolationRate(ms, f.t, f.x, f.horizon, z, lq);
}

INSTANTIATE_TEST_SUITE_P(Problems, NewtonFdTest, ::testing::Values("arm", "chain16p4", "anymal", "odd"));

// The multiple-shooting FD problem has the optimum of the C/GMRES FD problem (the same
// discretisation, eq. (40) equal to 1/2 a^T Q_a a on the state equation): from a cold start the
// Gauss-Newton solve reaches a KKT residual of 1e-9, and there the ForwardDynamicsOcp's
// residual F(U) (docs/optimality_conditions.md), at the solve's u_i and multipliers, vanishes.
// The arm only: Gauss-Newton leaves out the curvature of FD in the state equation, weighted
// by its multipliers, and on chain16p4 from this random state the solve stalls near a
// residual of 0.3 (docs/newton.md, "Forward dynamics").
TEST(NewtonFd, OptimumSatisfiesTheCGmresOptimalityConditions) {
  for (const char* name : {"arm"}) {
    std::mt19937 rng(1312);
    FdCase f = makeFdCase(name, rng, 10);
    ForwardDynamicsShootingProblem ms(*f.ocp);
    ShootingIterate z = ms.createIterate();
    ms.iterateAtState(f.x, z);
    NewtonSettings settings;
    settings.max_iterations = 200;
    NewtonSolver solver(ms, settings);
    const SolverStatus status = solver.solve(f.t, f.x, f.horizon, z);
    const std::vector<double>& r = solver.kktHistory();
    std::printf("%s (FD), Gauss-Newton: %zu iterations, KKT residual", name, r.size());
    for (size_t k = 0; k < r.size(); k += std::max<size_t>(1, r.size() / 8)) std::printf(" %.1e", r[k]);
    std::printf(" ... %.1e\n", solver.kktResidual());
    ASSERT_EQ(status, SolverStatus::Ok) << name << ": " << solverStatusName(status);
    EXPECT_LT(solver.kktResidual(), 1e-9);
    VectorX U, F;
    ms.toU(z, solver.multipliers(), f.horizon, U);
    f.ocp->residual(f.t, f.x, f.horizon, U, F);
    EXPECT_LT(F.lpNorm<Eigen::Infinity>(), 1e-6 * (1.0 + U.lpNorm<Eigen::Infinity>())) << name;
    // The states of the C/GMRES problem's rollout of that U are the solve's.
    ShootingIterate rollout = ms.createIterate();
    ms.iterateFromU(f.x, f.horizon, U, rollout);
    EXPECT_LT(maxRelativeError(rollout.v, z.v), 1e-6) << name;
    EXPECT_LT(maxRelativeError(rollout.q, z.q), 1e-6) << name;
  }
}

TEST(NewtonFd, RefusesLagrangianHessiansAndBadIterates) {
  std::mt19937 rng(1313);
  const FdCase f = makeFdCase("arm", rng);
  ForwardDynamicsShootingProblem ms(*f.ocp);
  ShootingIterate z = ms.createIterate();
  ms.iterateAtState(f.x, z);
  LqProblem lq = ms.createLqProblem();
  const LqSolution y(ms.N(), ms.nx(), ms.nw(), ms.m());
  EXPECT_THROW(ms.linearize(f.t, f.x, f.horizon, z, lq, HessianMode::LagrangianDifferences, y), Error);
  z.u[2].resize(1);
  EXPECT_THROW(ms.linearize(f.t, f.x, f.horizon, z, lq), Error);
  EXPECT_THROW(ForwardDynamicsShootingProblem(*f.ocp, 0), Error);
}

// The swing-up of the arm (`idmpc swingup --formulation fd --solver newton`) in closed loop:
// upright within 6 s, no failed update, no torque on the passive joint.
TEST(NewtonFd, SwingsUpWithin6s) {
  experiments::SwingUpSettings s;
  s.formulation = experiments::Formulation::ForwardDynamics;
  s.solver = SolverKind::Newton;
  s.duration = 6.0;
  std::vector<experiments::SwingUpRow> log;
  const experiments::SwingUpSummary r = experiments::runSwingUp(s, &log, nullptr);
  std::printf("Newton (FD) swing-up: upright from %.2f s, mean update %.3f ms\n", r.time_to_upright_s,
              r.mean_update_ms);
  EXPECT_EQ(r.initialization, "ok");
  EXPECT_TRUE(r.success) << "upright from " << r.time_to_upright_s << ", final error " << r.final_q_error
                         << ", " << r.status;
  EXPECT_EQ(r.failures, 0);
  ASSERT_EQ(log.size(), 6000u);
  for (const auto& row : log) ASSERT_EQ(row.u[3], 0.0) << "the passive joint gets no torque";
}

}  // namespace
}  // namespace idmpc::test
