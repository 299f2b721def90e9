// The Ipopt baseline (sec. 4.1) on the paper's four-link arm with a passive tip joint, FD
// formulation with the swing-up settings of docs/experiments.md, swing-up (N = 30, horizon 1.5 s).

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <utility>

#include "idmpc/baselines/ipopt_nmpc.hpp"
#include "idmpc/error.hpp"
#include "idmpc/ocp/forward_dynamics_ocp.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/solvers/cgmres_solver.hpp"
#include "ocp/ocp_fixtures.hpp"

namespace idmpc::test {
namespace {

constexpr double kHorizon = 1.5;
constexpr int kN = 30;

struct SwingUp {
  Model model = buildChain(4, 1);
  std::unique_ptr<ForwardDynamicsOcp> ocp;

  /// The reference is upright (q = 0) unless `hanging`: q = (pi, 0, 0, 0), the stable rest.
  explicit SwingUp(bool hanging = false) {
    const int nq = model.nq, nv = model.nv, nu = model.nactuated();
    VectorX q_target = VectorX::Zero(nq);
    if (hanging) q_target[0] = M_PI;
    const Reference q_ref = Reference::constant(q_target);
    CostSum terminal, stage;
    terminal.add("q", std::make_shared<ConfigurationResidual>(model, q_ref), Weight::scaledIdentity(nq, 1.0));
    terminal.add("v", std::make_shared<VariableResidual>(KnotVariable::Velocity, nv), Weight::scaledIdentity(nv, 0.1));
    stage.add("q", std::make_shared<ConfigurationResidual>(model, q_ref), Weight::scaledIdentity(nq, 1.0));
    stage.add("v", std::make_shared<VariableResidual>(KnotVariable::Velocity, nv), Weight::scaledIdentity(nv, 0.1));
    stage.add("u", std::make_shared<VariableResidual>(KnotVariable::Torque, nu), Weight::scaledIdentity(nu, 1e-4));
    ForwardDynamicsOcpSettings s;
    s.N = kN;
    s.acceleration_weight = Weight::scaledIdentity(nv, 0.005);  // eq. (40)
    ocp = std::make_unique<ForwardDynamicsOcp>(model, stage, terminal, s);
  }

  VectorX initialState() const {
    VectorX x = VectorX::Zero(ocp->dimX());
    x.head(4) << M_PI - 0.3, 0.2, 0.0, 0.0;
    return x;
  }

  /// ||dJ/dU||_inf = dtau ||F||_inf, evaluated here independently of the solver.
  double gradientNorm(double t, const VectorX& x, const VectorX& U) {
    VectorX F;
    ocp->residual(t, x, kHorizon, U, F);
    return (kHorizon / kN) * F.lpNorm<Eigen::Infinity>();
  }
};

void print(const char* what, const IpoptNmpcResult& r) {
  std::cout << "[ipopt] " << what << ": status " << static_cast<int>(r.status) << ", "
            << r.iterations << " iterations, " << r.wall_ms << " ms, J = " << r.objective
            << ", ||grad||_inf = " << r.gradient_norm << "\n";
}

// Ipopt's tol is on the scaled error s ||grad||_inf with s = min(1, 100 / ||grad(U_start)||_inf)
// (gradient-based scaling at the starting point), so the unscaled gradient must satisfy
// ||grad||_inf <= tol / s = tol * max(1, ||grad(U_start)||_inf / 100).
double unscaledBound(double tol, double start_gradient_norm) {
  return tol * std::max(1.0, start_gradient_norm / 100.0);
}

// One cold solve of the first horizon problem, shared by the tests that need it. A cold
// single-shooting solve of the swing-up takes on the order of 1e3 L-BFGS iterations (about
// 1300 with Ipopt 3.11.9), so max_iter is raised from the NMPC default of 100 for it.
class IpoptSwingUp : public ::testing::Test {
 protected:
  static constexpr int kColdMaxIter = 3000;

  static void SetUpTestSuite() {
    problem_ = std::make_unique<SwingUp>();
    x0_ = problem_->initialState();
    IpoptNmpcSettings s;
    s.max_iter = kColdMaxIter;
    IpoptNmpc solver(*problem_->ocp, s);
    cold_ = solver.solve(0.0, x0_, kHorizon);
    U_cold_ = solver.solution();
    tau_cold_ = solver.torque();
    print("cold", cold_);
  }
  static void TearDownTestSuite() { problem_.reset(); }

  static std::unique_ptr<SwingUp> problem_;
  static VectorX x0_, U_cold_, tau_cold_;
  static IpoptNmpcResult cold_;
};

std::unique_ptr<SwingUp> IpoptSwingUp::problem_;
VectorX IpoptSwingUp::x0_, IpoptSwingUp::U_cold_, IpoptSwingUp::tau_cold_;
IpoptNmpcResult IpoptSwingUp::cold_;

TEST_F(IpoptSwingUp, SolvesTheHorizonProblem) {
  ForwardDynamicsOcp& ocp = *problem_->ocp;
  const VectorX zero = VectorX::Zero(ocp.dimU());
  const double J0 = ocp.augmentedCost(0.0, x0_, kHorizon, zero);
  const double g0 = problem_->gradientNorm(0.0, x0_, zero);

  ASSERT_EQ(cold_.status, IpoptNmpcStatus::Solved);
  EXPECT_GT(cold_.iterations, 0);
  ASSERT_EQ(U_cold_.size(), ocp.dimU());
  ASSERT_TRUE(U_cold_.allFinite());
  const double J = ocp.augmentedCost(0.0, x0_, kHorizon, U_cold_);
  const double g = problem_->gradientNorm(0.0, x0_, U_cold_);
  std::cout << "[ipopt] J(0) = " << J0 << ", ||grad(0)||_inf = " << g0 << "; J(U*) = " << J
            << ", ||grad(U*)||_inf = " << g << " (bound " << unscaledBound(0.005, g0) << ")\n";
  EXPECT_LT(J, J0);
  EXPECT_NEAR(cold_.objective, J, 1e-9 * std::max(1.0, std::abs(J)));
  EXPECT_NEAR(cold_.gradient_norm, g, 1e-12 + 1e-9 * g);
  EXPECT_LE(g, unscaledBound(0.005, g0));

  // The torque to apply is S^T u_0 (joint 4 is passive).
  ASSERT_EQ(tau_cold_.size(), problem_->model.nv);
  EXPECT_EQ(tau_cold_[3], 0.0);
  EXPECT_EQ(tau_cold_.head(3), U_cold_.head(3));
}

// The next horizon problem (one 1 ms step of the plant later), solved twice by Ipopt: warm,
// from the previous solution with the default NMPC settings (max_iter = 100), and cold, from
// U = 0 (warm_start = false, max_iter raised as for the first problem). The warm solve must
// need fewer iterations than the cold solve of the same problem (comparing with the cold solve
// of the first problem, as this test once did, compares different problems), and both must
// reach the same optimum. That optimum comes from Newton-GMRES on the optimality conditions
// F = dJ/dU / dtau = 0 (C/GMRES's initialisation, independent of Ipopt; 20 Krylov steps per
// Newton step keep it out of the near-singular directions of single shooting, with all 90 it
// overshoots): started from either Ipopt solution it must converge to one point U*. Ipopt's
// tol = 0.005 on the scaled gradient leaves J a few per cent above J* on this badly
// conditioned problem (and u_0 off by much more), so J is checked against J* to 5 %, and the
// warm solution may not be worse than the cold one by more than 0.1 % of J*.
TEST_F(IpoptSwingUp, WarmStartNeedsFewerIterations) {
  ForwardDynamicsOcp& ocp = *problem_->ocp;
  ASSERT_EQ(cold_.status, IpoptNmpcStatus::Solved);
  const double dt = 1e-3;
  VectorX x1;
  ocp.predictState(x0_, U_cold_, dt, x1);
  IpoptNmpc warm_solver(ocp);
  warm_solver.setSolution(U_cold_);
  const double g_start = problem_->gradientNorm(dt, x1, U_cold_);
  const IpoptNmpcResult warm = warm_solver.solve(dt, x1, kHorizon);
  print("warm", warm);
  IpoptNmpcSettings cs;
  cs.max_iter = kColdMaxIter;
  cs.warm_start = false;
  IpoptNmpc cold_solver(ocp, cs);
  cold_solver.setSolution(U_cold_);  // ignored: warm_start = false starts from U = 0
  const IpoptNmpcResult cold = cold_solver.solve(dt, x1, kHorizon);
  print("cold, same problem", cold);
  ASSERT_EQ(warm.status, IpoptNmpcStatus::Solved);
  ASSERT_EQ(cold.status, IpoptNmpcStatus::Solved);
  EXPECT_LT(warm.iterations, cold.iterations);
  const VectorX& U_warm = warm_solver.solution();
  const VectorX& U_cold = cold_solver.solution();
  EXPECT_LE(problem_->gradientNorm(dt, x1, U_warm), unscaledBound(0.005, g_start));
  EXPECT_LE(problem_->gradientNorm(dt, x1, U_cold),
            unscaledBound(0.005, problem_->gradientNorm(dt, x1, VectorX::Zero(ocp.dimU()))));

  // The optimum of the shifted problem by Newton-GMRES on F = 0 (fixed horizon kHorizon).
  CGmresSettings ns;
  ns.horizon.alpha = 0.0;
  ns.horizon.Tf = kHorizon;
  ns.newton_tolerance = 1e-6;
  ns.newton_kmax = 20;
  ns.newton_max_iterations = 200;
  CGmresSolver newton(ocp, ns);
  ASSERT_EQ(newton.initialize(dt, x1, U_warm), SolverStatus::Ok) << newton.residualNorm();
  const VectorX U_star = newton.solution();
  ASSERT_EQ(newton.initialize(dt, x1, U_cold), SolverStatus::Ok) << newton.residualNorm();
  EXPECT_LT((newton.solution() - U_star).lpNorm<Eigen::Infinity>(),
            1e-3 * U_star.lpNorm<Eigen::Infinity>())
      << "the warm and the cold solution lie near different optima";
  const double J_star = ocp.augmentedCost(dt, x1, kHorizon, U_star);
  const double J_warm = ocp.augmentedCost(dt, x1, kHorizon, U_warm);
  const double J_cold = ocp.augmentedCost(dt, x1, kHorizon, U_cold);
  std::cout << "[ipopt] J* = " << J_star << ", J(warm) - J* = " << J_warm - J_star
            << ", J(cold) - J* = " << J_cold - J_star << "; u_0*: " << ocp.torque(U_star).transpose()
            << ", warm: " << ocp.torque(U_warm).transpose() << "\n";
  EXPECT_NEAR(warm.objective, J_warm, 1e-9 * J_warm);
  for (double J : {J_warm, J_cold}) {
    EXPECT_GE(J, J_star - 1e-9 * J_star);
    EXPECT_LT(J - J_star, 0.05 * J_star);
  }
  EXPECT_LT(J_warm, J_cold + 1e-3 * J_star);
}

// With max_iter = 0 Ipopt returns its starting point: the previous solution when warm
// starting, U = 0 otherwise.
TEST(IpoptNmpc, StartingPoint) {
  SwingUp p;
  ForwardDynamicsOcp& ocp = *p.ocp;
  const VectorX x0 = p.initialState();
  const VectorX guess = VectorX::Constant(ocp.dimU(), 0.5);
  for (const bool warm : {true, false}) {
    IpoptNmpcSettings s;
    s.max_iter = 0;
    s.warm_start = warm;
    IpoptNmpc solver(ocp, s);
    solver.setSolution(guess);
    const IpoptNmpcResult r = solver.solve(0.0, x0, kHorizon);
    EXPECT_EQ(r.status, IpoptNmpcStatus::MaxIterations);
    EXPECT_EQ(r.iterations, 0);
    const VectorX expected = warm ? guess : VectorX::Zero(ocp.dimU());
    EXPECT_EQ(solver.solution(), expected) << "warm_start " << warm;
    EXPECT_NEAR(r.objective, ocp.augmentedCost(0.0, x0, kHorizon, expected), 1e-12);
    EXPECT_NEAR(r.gradient_norm, p.gradientNorm(0.0, x0, expected), 1e-12);
  }
}

// A starting point that already meets tol still gets one iteration: the solution moves and J
// does not grow, so the torque of a warm-started NMPC loop is updated every period
// (ipopt_nmpc.hpp). Here U = 0 for the arm at rest 0.1 urad from hanging, its reference: a
// gradient far below tol = 0.005, which Ipopt alone returned after 0 iterations. The result's
// start_residual_norm is ||F||_2 at that starting point.
TEST(IpoptNmpc, EverySolveTakesAnIteration) {
  SwingUp p(true);
  ForwardDynamicsOcp& ocp = *p.ocp;
  VectorX x0 = VectorX::Zero(ocp.dimX());
  x0[0] = M_PI + 1e-7;
  const VectorX U0 = VectorX::Zero(ocp.dimU());
  ASSERT_GT(p.gradientNorm(0.0, x0, U0), 0.0);
  ASSERT_LT(p.gradientNorm(0.0, x0, U0), 0.5 * 0.005);
  IpoptNmpc solver(ocp);
  const double J_start = ocp.augmentedCost(0.0, x0, kHorizon, U0);
  VectorX F;
  ocp.residual(0.0, x0, kHorizon, U0, F);
  const IpoptNmpcResult r = solver.solve(0.0, x0, kHorizon);
  print("met tol at the start", r);
  EXPECT_EQ(r.status, IpoptNmpcStatus::Solved);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_NE(solver.solution(), U0);
  EXPECT_LE(r.objective, J_start);
  EXPECT_NEAR(r.objective, ocp.augmentedCost(0.0, x0, kHorizon, solver.solution()),
              1e-9 * J_start + 1e-300);
  EXPECT_NEAR(r.start_residual_norm, F.norm(), 1e-12 * F.norm());
  // The settings are back: the next solve meets tol at once again, and is Solved after one
  // iteration (with the one-iteration solve's tol and max_iter left, it would end at max_iter).
  const VectorX U1 = solver.solution();
  const IpoptNmpcResult r2 = solver.solve(0.0, x0, kHorizon);
  EXPECT_EQ(r2.status, IpoptNmpcStatus::Solved);
  EXPECT_EQ(r2.iterations, 1);
  EXPECT_NE(solver.solution(), U1);
}

TEST(IpoptNmpc, BadInputsAreErrors) {
  SwingUp p;
  ForwardDynamicsOcp& ocp = *p.ocp;
  IpoptNmpc solver(ocp);
  const VectorX x0 = p.initialState();
  EXPECT_THROW(solver.solve(0.0, VectorX::Zero(ocp.dimX() + 1), kHorizon), Error);
  VectorX x_nan = x0;
  x_nan[2] = std::nan("");
  EXPECT_THROW(solver.solve(0.0, x_nan, kHorizon), Error);
  EXPECT_THROW(solver.solve(0.0, x0, 0.0), Error);
  EXPECT_THROW(solver.setSolution(VectorX::Zero(ocp.dimU() - 1)), Error);

  IpoptNmpcSettings bad;
  bad.tol = -1.0;
  EXPECT_THROW(IpoptNmpc(ocp, bad), Error);
  bad = IpoptNmpcSettings();
  bad.linear_solver = "no-such-solver";
  EXPECT_THROW(IpoptNmpc(ocp, bad), Error);

  // User constraints are not supported by this baseline.
  OcpCase odd = makeOcpCase("odd", true);
  ForwardDynamicsOcpSettings s;
  s.N = 3;
  ForwardDynamicsOcp constrained(*odd.model, odd.stage, odd.terminal, s, odd.constraints);
  ASSERT_GT(constrained.stageSize(), constrained.nu());
  EXPECT_THROW(IpoptNmpc(constrained, IpoptNmpcSettings()), Error);
}

}  // namespace
}  // namespace idmpc::test
