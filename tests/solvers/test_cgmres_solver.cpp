// The C/GMRES update against eq. (35) itself, through the solver's public API: the Udot it
// used satisfies the forward-difference form of (35) to the GMRES tolerance, and the
// stabilisation zeta makes one update shrink F by the factor (1 - zeta dt) the continuation
// predicts.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include "idmpc/experiments/chain_problem.hpp"
#include "idmpc/experiments/twist_experiment.hpp"
#include "idmpc/error.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/solvers/cgmres_solver.hpp"
#include "support/random_state.hpp"

namespace idmpc::test {
namespace {

/// x + h xdot on the manifold, written out (docs/optimality_conditions.md, continuation): (q (+) h v, v + h a_0).
VectorX advancedState(const Model& model, const VectorX& x, const VectorX& a0, double h) {
  VectorX xh(x.size());
  xh << integrate(model, x.head(model.nq), h * x.tail(model.nv)), x.tail(model.nv) + h * a0;
  return xh;
}

/// T(t) of eq. (37), written out.
double horizonOf(const CGmresSettings& s, double t) {
  return s.horizon.alpha == 0.0 ? s.horizon.Tf : s.horizon.Tf * (1.0 - std::exp(-s.horizon.alpha * t));
}

struct Eq35Case {
  std::string name;
  int kmax;
};

void PrintTo(const Eq35Case& c, std::ostream* os) { *os << c.name << " kmax " << c.kmax; }

class CGmresEq35Test : public ::testing::TestWithParam<Eq35Case> {};

// One update at a state off the solution, then, with the U it started from, the Udot it
// reports and the state advanced by h along (v, a_0):
//   r = (F(U + h Udot, x + h xdot, t + h) - F(U, x, t)) / h + zeta F(U, x, t),
// the forward-difference form of F_U Udot + F_x xdot + F_t + zeta F. GMRES minimised
// ||b - A Udot|| = ||r||: r must be the residual the solver reports, below ||b|| (GMRES
// made progress from Udot = 0), and tiny when the Krylov space is the whole space; the
// solution moved by Udot dt (eq. 36).
TEST_P(CGmresEq35Test, UdotSatisfiesTheContinuationEquation) {
  const Eq35Case& p = GetParam();
  Model model = p.name == "anymal" ? loadModel("anymal") : buildChain(4, 1);
  std::unique_ptr<InverseDynamicsOcp> ocp;
  CGmresSettings cs;
  VectorX x(model.nq + model.nv), U;
  std::mt19937 rng(75);
  double t = 0.7;
  if (p.name == "anymal") {
    experiments::TwistSettings ts;
    ts.N = 10;
    ts.threads = 1;
    const VectorX q0 = experiments::twistStandingConfiguration(model, ts.base_height);
    experiments::TwistProblem tp = experiments::makeTwistProblem(model, ts, q0);
    ocp = std::move(tp.ocp);
    cs = tp.solver;
    U = tp.U0 + randomVector(ocp->dimU(), rng, 0.5);
    x << integrate(model, q0, randomVector(model.nv, rng, 0.02)), randomVector(model.nv, rng, 0.3);
    t = 2.5;  // the yaw reference moves: F_t is not zero
  } else {
    std::unique_ptr<OcpProblem> problem = experiments::makeChainProblem(
        model, VectorX::Zero(model.nq), experiments::ChainProblemSettings{10, 1.0, 0.1, 0.005, 1e-4, false, true});
    ocp.reset(dynamic_cast<InverseDynamicsOcp*>(problem.release()));
    cs.horizon.Tf = 1.5;  // the horizon grows (alpha = 1): F_t is not zero
    U = randomVector(ocp->dimU(), rng, 0.3);
    x << M_PI - 0.5, 0.3, -0.2, 0.4, randomVector(4, rng, 1.0);
  }
  cs.kmax = p.kmax;
  CGmresSolver solver(*ocp, cs);
  const CGmresSettings& used = solver.settings();
  ASSERT_EQ(used.zeta, 1.0 / cs.sampling_period);
  solver.setSolution(U);
  ASSERT_EQ(solver.update(t, x), SolverStatus::Ok);
  const VectorX& Udot = solver.solutionRate();
  const double h = cs.h, zeta = used.zeta, dt = cs.sampling_period;
  const VectorX a0 = ocp->blocks(U).a(0);
  const VectorX xh = advancedState(model, x, a0, h);
  VectorX F, Fxh, FUh;
  ocp->residual(t, x, horizonOf(cs, t), U, F);
  ocp->residual(t + h, xh, horizonOf(cs, t + h), U, Fxh);
  ocp->residual(t + h, xh, horizonOf(cs, t + h), VectorX(U + h * Udot), FUh);
  const VectorX b = -zeta * F - (Fxh - F) / h;
  const VectorX r = (FUh - F) / h + zeta * F;
  const double bnorm = b.norm(), rnorm = r.norm();
  ASSERT_GT(bnorm, 1.0);
  EXPECT_NEAR(solver.residualNorm(), F.norm(), 1e-12 * F.norm());
  // The residual GMRES reports is that of (35) with the Udot it returned.
  EXPECT_NEAR(rnorm / bnorm, solver.lastGmresRelativeResidual(), 1e-4)
      << "||r|| " << rnorm << ", ||b|| " << bnorm;
  EXPECT_LT(rnorm, 0.9 * bnorm);
  if (p.kmax >= ocp->dimU()) {
    EXPECT_LT(rnorm, 1e-4 * bnorm);  // the whole space: only the differences' noise, ~ 1e-6
  }
  EXPECT_LT((solver.solution() - (U + dt * Udot)).norm(), 1e-12 * (1.0 + U.norm()));
  RecordProperty("relative_residual", std::to_string(rnorm / bnorm));
}

INSTANTIATE_TEST_SUITE_P(Cases, CGmresEq35Test,
                         ::testing::Values(Eq35Case{"arm", 5}, Eq35Case{"arm", 50},
                                           Eq35Case{"anymal", 30}),
                         [](const auto& info) {
                           return info.param.name + "_kmax" + std::to_string(info.param.kmax);
                         });

// The stabilisation of (35), dF/dt = -zeta F: with the state at rest at an equilibrium
// (xdot = (v, a_0) = 0), a fixed horizon and a time-invariant cost (F_x xdot = F_t = 0), an
// exact GMRES solve (kmax = dim U) and U a small perturbation of the solution U* = 0 with
// a_0 = 0, one update gives F(U + Udot dt) = (1 - zeta dt) F(U) to first order in the step.
// zeta = 0 is the code's shorthand for 1 / dt (the paper's choice): the same update as
// zeta = 1 / dt, a full Newton step that leaves F only second-order small.
TEST(CGmresSolver, ZetaSetsTheResidualDecayOfOneUpdate) {
  const Model model = buildChain(4, 1);
  const std::unique_ptr<OcpProblem> ocp = experiments::makeChainProblem(
      model, VectorX::Zero(model.nq), experiments::ChainProblemSettings{10, 1.0, 0.1, 0.005, 1e-4, false, true});
  const auto& id_ocp = dynamic_cast<const InverseDynamicsOcp&>(*ocp);
  const VectorX x = VectorX::Zero(8);  // upright, at rest
  const double t = 0.3, dt = 1e-3;
  VectorX F;
  ocp->residual(t, x, 1.0, VectorX::Zero(ocp->dimU()), F);
  ASSERT_LT(F.norm(), 1e-12) << "U = 0 solves the upright problem";
  std::mt19937 rng(76);
  VectorX U = randomVector(ocp->dimU(), rng, 0.01);
  id_ocp.blocks(U).a(0).setZero();  // a_0 = 0: the predicted state does not move
  VectorX F0, F1;
  ocp->residual(t, x, 1.0, U, F0);
  auto oneUpdate = [&](double zeta, VectorX& U1) {
    CGmresSettings cs;
    cs.sampling_period = dt;
    cs.zeta = zeta;
    cs.horizon.alpha = 0.0;  // fixed horizon Tf
    cs.horizon.Tf = 1.0;
    cs.kmax = ocp->dimU();
    CGmresSolver solver(*ocp, cs);
    solver.setSolution(U);
    EXPECT_EQ(solver.update(t, x), SolverStatus::Ok);
    EXPECT_LT(solver.lastGmresRelativeResidual(), 1e-6);
    U1 = solver.solution();
    return solver.settings().zeta;
  };
  double worst = 0.0;  // ||F1 - (1 - zeta dt) F0|| / (zeta dt ||F0||)
  for (double zeta_dt : {0.05, 0.2, 0.5}) {
    VectorX U1;
    oneUpdate(zeta_dt / dt, U1);
    ocp->residual(t + dt, x, 1.0, U1, F1);
    const double predicted = 1.0 - zeta_dt;
    EXPECT_LT((F1 - predicted * F0).norm(), 0.01 * zeta_dt * F0.norm())
        << "zeta dt " << zeta_dt << ": ||F|| " << F0.norm() << " -> " << F1.norm() << ", predicted "
        << predicted * F0.norm();
    worst = std::max(worst, (F1 - predicted * F0).norm() / (zeta_dt * F0.norm()));
  }
  RecordProperty("worst_relative_deviation", std::to_string(worst));
  VectorX U_zero, U_inv;
  EXPECT_EQ(oneUpdate(0.0, U_zero), 1.0 / dt);
  oneUpdate(1.0 / dt, U_inv);
  EXPECT_EQ(U_zero, U_inv);
  ocp->residual(t + dt, x, 1.0, U_zero, F1);
  EXPECT_LT(F1.norm(), 0.01 * F0.norm()) << F0.norm() << " -> " << F1.norm();
  // zeta < 0 is no stabilisation: refused.
  CGmresSettings bad;
  bad.zeta = -1.0;
  EXPECT_THROW(CGmresSolver(*ocp, bad), Error);
}

// A problem that throws an idmpc::Error from its n-th residual evaluation on (as the
// algorithms do for an iterate they refuse, a diverged quaternion say), else the chain's.
class ThrowingProblem final : public OcpProblem {
 public:
  ThrowingProblem(OcpProblem& inner, int throw_at) : inner_(inner), throw_at_(throw_at) {}
  int dimU() const override { return inner_.dimU(); }
  int dimX() const override { return inner_.dimX(); }
  void residual(double t, const VectorX& x, double T, const VectorX& U, VectorX& F) override {
    if (++calls_ == throw_at_) fail("ThrowingProblem: refused");
    inner_.residual(t, x, T, U, F);
  }
  void predictState(const VectorX& x, const VectorX& U, double h, VectorX& xh) override {
    inner_.predictState(x, U, h, xh);
  }
  const VectorX& appliedTorque(const VectorX& x, const VectorX& U) override { return inner_.appliedTorque(x, U); }
  const VectorX& inequalityValues(int i) const override { return inner_.inequalityValues(i); }
  int calls_ = 0;

 private:
  OcpProblem& inner_;
  int throw_at_;
};

// An exception from inside the problem, at any evaluation of an update (F, F at x + h xdot,
// or inside GMRES), is a Diverged status, never an exception, and leaves the last good
// solution; the next update runs as if the failed one had not happened.
TEST(CGmresSolver, AnErrorInsideAnUpdateIsAFailureThatKeepsTheLastGoodSolution) {
  const Model model = buildChain(4, 1);
  const std::unique_ptr<OcpProblem> chain = experiments::makeChainProblem(
      model, VectorX::Zero(model.nq), experiments::ChainProblemSettings{10, 1.0, 0.1, 0.005, 1e-4, false, true});
  std::mt19937 rng(77);
  const VectorX U0 = randomVector(chain->dimU(), rng, 0.01);
  VectorX x = VectorX::Zero(8);
  x[0] = 0.1;
  CGmresSettings cs;
  cs.kmax = 5;
  // The reference: two good updates.
  CGmresSolver reference(*chain, cs);
  reference.setSolution(U0);
  ASSERT_EQ(reference.update(0.2, x), SolverStatus::Ok);
  const VectorX U_ref1 = reference.solution();
  ASSERT_EQ(reference.update(0.2 + cs.sampling_period, x), SolverStatus::Ok);
  for (int throw_at : {1, 2, 4}) {  // F, F(x + h xdot), a GMRES product
    ThrowingProblem problem(*chain, throw_at);
    CGmresSolver solver(problem, cs);
    solver.setSolution(U0);
    EXPECT_EQ(solver.update(0.2, x), SolverStatus::Diverged) << "throw at evaluation " << throw_at;
    EXPECT_EQ(solver.solution(), U0) << "throw at evaluation " << throw_at;
    problem.calls_ = 1000;  // no more throws
    ASSERT_EQ(solver.update(0.2, x), SolverStatus::Ok);
    EXPECT_LT((solver.solution() - U_ref1).norm(), 1e-12 * (1.0 + U_ref1.norm()))
        << "the retried update starts from Udot = 0, as the reference's first";
  }
}

}  // namespace
}  // namespace idmpc::test
