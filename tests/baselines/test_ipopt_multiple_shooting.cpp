// The multiple-shooting Ipopt baseline (ipopt_multiple_shooting.hpp, docs/experiments.md,
// "Ipopt transcriptions"): its optimum is the Newton solver's on the same problem, with the
// same multipliers; it runs the swing-up in closed loop; bad input is an idmpc::Error.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "idmpc/baselines/ipopt_multiple_shooting.hpp"
#include "idmpc/error.hpp"
#include "idmpc/experiments/chain_problem.hpp"
#include "idmpc/experiments/swingup_experiment.hpp"
#include "idmpc/experiments/twist_experiment.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/solvers/newton_solver.hpp"
#include "support/dense_kkt.hpp"
#include "support/random_state.hpp"

namespace idmpc::test {
namespace {

// The arm of the swing-up with N = 10 at a state off its trivial solution (as test_newton's
// "arm" case): horizon 1 s at t = 0.2.
struct Arm {
  Model model = buildChain(4, 1);
  std::unique_ptr<InverseDynamicsOcp> ocp;
  VectorX x;
  double t = 0.2, horizon = 1.0;

  Arm() {
    std::mt19937 rng(1213);
    std::unique_ptr<OcpProblem> p = experiments::makeChainProblem(
        model, VectorX::Zero(model.nv), experiments::ChainProblemSettings{10, 1.0, 0.1, 0.005, 1e-4, false, true});
    ocp.reset(dynamic_cast<InverseDynamicsOcp*>(p.release()));
    x.resize(2 * model.nv);
    x << randomVector(model.nv, rng, 0.8), randomVector(model.nv, rng, 0.5);
    x[0] = M_PI - 0.5;
  }
};

// The Newton solver with the Lagrangian's Hessian converges quadratically to a KKT residual
// of 1e-9: the reference optimum. Ipopt from the same cold start, with the Gauss-Newton
// Hessian or L-BFGS and a tight tol, must reach it to 1e-6 relative in every variable and in
// the multipliers (so their signs are the LqProblem's), and F of the InverseDynamicsOcp at its
// solution must vanish.
TEST(IpoptMultipleShooting, OptimumEqualsTheNewtonOne) {
  Arm arm;
  MultipleShootingProblem ms(*arm.ocp);
  ShootingIterate reference = ms.createIterate();
  ms.iterateAtState(arm.x, reference);
  NewtonSettings ns;
  ns.hessian = HessianMode::LagrangianDifferences;
  NewtonSolver newton(ms, ns);
  ASSERT_EQ(newton.solve(arm.t, arm.x, arm.horizon, reference), SolverStatus::Ok) << newton.kktResidual();

  for (const IpoptHessian hessian : {IpoptHessian::GaussNewton, IpoptHessian::LimitedMemory}) {
    IpoptMultipleShootingSettings s;
    s.hessian = hessian;
    s.tol = 1e-10;
    s.max_iter = 1000;
    IpoptMultipleShooting ipopt(*arm.ocp, s);
    const IpoptMultipleShootingResult r = ipopt.solve(arm.t, arm.x, arm.horizon);
    std::printf("%s: status %d, %d iterations, %.2f ms, J = %.12g, violation %.2e\n",
                hessian == IpoptHessian::GaussNewton ? "Gauss-Newton" : "L-BFGS", static_cast<int>(r.status),
                r.iterations, r.wall_ms, r.objective, r.violation);
    ASSERT_EQ(r.status, IpoptNmpcStatus::Solved);
    const ShootingIterate& z = ipopt.solution();
    EXPECT_LT(maxRelativeError(z.q, reference.q), 1e-6);
    EXPECT_LT(maxRelativeError(z.v, reference.v), 1e-6);
    EXPECT_LT(maxRelativeError(z.a, reference.a), 1e-6);
    EXPECT_LT(maxRelativeError(ipopt.multipliers().lambda, newton.multipliers().lambda), 1e-6);
    EXPECT_LT(maxRelativeError(ipopt.multipliers().mu, newton.multipliers().mu), 1e-6);
    const double J = ms.evaluate(arm.t, arm.x, arm.horizon, reference).cost;
    EXPECT_NEAR(r.objective, J, 1e-9 * J);

    VectorX U, F;
    ms.toU(z, ipopt.multipliers(), arm.horizon, U);
    arm.ocp->residual(arm.t, arm.x, arm.horizon, U, F);
    std::printf("  ||F||_inf at its solution %.2e\n", F.lpNorm<Eigen::Infinity>());
    EXPECT_LT(F.lpNorm<Eigen::Infinity>(), 1e-5) << "F(U) of the InverseDynamicsOcp at Ipopt's solution";
    // Eq. (33) at the measured state, the passive joint's entry zero.
    const VectorX tau = ipopt.torque(arm.x.head(4), arm.x.tail(4));
    const VectorX u_ref = ms.torque(arm.x.head(4), arm.x.tail(4), reference);
    EXPECT_EQ(tau[3], 0.0);
    EXPECT_LT((tau.head(3) - u_ref.head(3)).norm(), 1e-6 * (1.0 + u_ref.norm()));
  }
}

// The next problem, one control period later, warm-started from the shifted solution: fewer
// iterations than from the cold start, and the same optimum as the cold solve.
TEST(IpoptMultipleShooting, WarmStartNeedsFewerIterations) {
  Arm arm;
  IpoptMultipleShootingSettings s;
  s.tol = 1e-8;
  s.max_iter = 500;
  IpoptMultipleShooting warm(*arm.ocp, s);
  ASSERT_EQ(warm.solve(arm.t, arm.x, arm.horizon).status, IpoptNmpcStatus::Solved);
  const double dt = 1e-3;
  VectorX x1 = arm.x;
  x1.head(4) += dt * arm.x.tail(4);
  x1.tail(4) += dt * warm.solution().a[0];
  const IpoptMultipleShootingResult rw = warm.solve(arm.t + dt, x1, arm.horizon);
  s.warm_start = false;
  IpoptMultipleShooting cold(*arm.ocp, s);
  const IpoptMultipleShootingResult rc = cold.solve(arm.t + dt, x1, arm.horizon);
  std::printf("warm: %d iterations, cold: %d\n", rw.iterations, rc.iterations);
  ASSERT_EQ(rw.status, IpoptNmpcStatus::Solved);
  ASSERT_EQ(rc.status, IpoptNmpcStatus::Solved);
  EXPECT_GE(rw.iterations, 1);
  EXPECT_LT(rw.iterations, rc.iterations);
  EXPECT_LT(maxRelativeError(warm.solution().a, cold.solution().a), 1e-5);
  EXPECT_LT(rw.start_residual_norm, rc.start_residual_norm);
}

// The swing-up in closed loop with the multiple-shooting transcription, 0.5 s: every update
// succeeds, the passive joint gets no torque, and the summary says which transcription ran.
TEST(IpoptMultipleShooting, ClosedLoopSwingUpRuns) {
  experiments::SwingUpSettings s;
  s.formulation = experiments::Formulation::InverseDynamics;
  s.solver = SolverKind::Ipopt;
  s.duration = 0.5;
  std::vector<experiments::SwingUpRow> log;
  const experiments::SwingUpSummary r = experiments::runSwingUp(s, &log, nullptr);
  std::printf("mean update %.3f ms, median %.3f ms, status %s\n", r.mean_update_ms, r.median_update_ms,
              r.status.c_str());
  EXPECT_EQ(r.status, "ok");
  EXPECT_EQ(r.failures, 0);
  EXPECT_EQ(r.updates, 500);
  EXPECT_EQ(r.solver, "ipopt");
  EXPECT_EQ(r.formulation, "id");
  ASSERT_EQ(log.size(), 500u);
  double moved = 0.0;
  for (const experiments::SwingUpRow& row : log) {
    ASSERT_TRUE(row.u.allFinite());
    EXPECT_EQ(row.u[3], 0.0);
    moved = std::max(moved, std::abs(row.q[0] - M_PI));
  }
  EXPECT_GT(moved, 0.05) << "the arm is driven";
}

TEST(IpoptMultipleShooting, BadInputsAreErrors) {
  Model anymal = loadModel("anymal");
  experiments::TwistSettings ts;
  ts.N = 5;
  ts.threads = 1;
  experiments::TwistProblem tp =
      experiments::makeTwistProblem(anymal, ts, experiments::twistStandingConfiguration(anymal, ts.base_height));
  try {
    IpoptMultipleShooting bad(*tp.ocp);
    ADD_FAILURE() << "a free-flyer model was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("vector space"), std::string::npos) << e.what();
  }

  Arm arm;
  IpoptMultipleShooting ipopt(*arm.ocp);
  EXPECT_THROW(ipopt.solve(0.0, VectorX::Zero(9), 1.0), Error);
  VectorX x_nan = arm.x;
  x_nan[1] = std::nan("");
  EXPECT_THROW(ipopt.solve(0.0, x_nan, 1.0), Error);
  EXPECT_THROW(ipopt.solve(0.0, arm.x, 0.0), Error);
  EXPECT_THROW(ipopt.solve(std::nan(""), arm.x, 1.0), Error);
  IpoptMultipleShootingSettings s;
  s.tol = 0.0;
  EXPECT_THROW(IpoptMultipleShooting(*arm.ocp, s), Error);
  s = IpoptMultipleShootingSettings();
  s.linear_solver = "no-such-solver";
  EXPECT_THROW(IpoptMultipleShooting(*arm.ocp, s), Error);
}

}  // namespace
}  // namespace idmpc::test
