// The interior point method of the Newton solver (docs/inequalities.md): the inequalities'
// condensed Jacobian against differences, the condensed Newton step against the dense KKT
// system of the same barrier problem (slacks and duals as unknowns), an offline solve whose
// unconstrained optimum violates a torque limit, and the real-time iteration's bookkeeping.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "idmpc/error.hpp"
#include "idmpc/experiments/chain_problem.hpp"
#include "idmpc/experiments/twist_experiment.hpp"
#include "idmpc/ocp/forward_dynamics_shooting.hpp"
#include "idmpc/ocp/multiple_shooting.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/solvers/newton_solver.hpp"
#include "support/dense_kkt.hpp"
#include "support/random_state.hpp"

namespace idmpc::test {
namespace {

// One problem twice, with and without its inequality terms (the same costs and equalities),
// at a state off its solution.
struct IpCase {
  std::unique_ptr<Model> model;
  std::unique_ptr<OcpProblem> with, without;
  std::unique_ptr<ShootingProblem> ms, ms0;
  VectorX x, U;
  double t = 0.2, horizon = 0.5;
};

IpCase makeIpCase(const std::string& name, std::mt19937& rng, int N = 5) {
  IpCase c;
  if (name == "anymal") {
    c.model = std::make_unique<Model>(loadModel("anymal"));
    experiments::TwistSettings ts;
    ts.N = N;
    ts.threads = 1;
    const VectorX q0 = experiments::twistStandingConfiguration(*c.model, ts.base_height);
    experiments::TwistProblem plain = experiments::makeTwistProblem(*c.model, ts, q0);
    ts.inequalities = true;
    experiments::TwistProblem cones = experiments::makeTwistProblem(*c.model, ts, q0);
    c.U = plain.U0;
    c.with = std::move(cones.ocp);
    c.without = std::move(plain.ocp);
    c.x.resize(c.model->nq + c.model->nv);
    c.x << integrate(*c.model, q0, randomVector(c.model->nv, rng, 0.02)), randomVector(c.model->nv, rng, 0.2);
    c.t = 2.5;
    c.horizon = plain.solver.horizon.Tf;
  } else {
    const bool fd = name == "arm-fd";
    c.model = std::make_unique<Model>(buildChain(4, 1));
    const int nv = c.model->nv;
    experiments::ChainProblemSettings s{N, 1.0, 0.1, 0.005, 1e-4, fd, true};
    c.without = experiments::makeChainProblem(*c.model, VectorX::Zero(nv), s);
    s.torque_limit = 20.0;
    s.velocity_limits = true;
    c.with = experiments::makeChainProblem(*c.model, VectorX::Zero(nv), s);
    c.x.resize(2 * nv);
    c.x << randomVector(nv, rng, 0.8), randomVector(nv, rng, 0.5);
    c.x[0] = M_PI - 0.5;
    c.U = randomVector(c.with->dimU(), rng, 0.1);
  }
  if (auto* id = dynamic_cast<InverseDynamicsOcp*>(c.with.get())) {
    c.ms = std::make_unique<MultipleShootingProblem>(*id);
    c.ms0 = std::make_unique<MultipleShootingProblem>(dynamic_cast<InverseDynamicsOcp&>(*c.without));
  } else {
    c.ms = std::make_unique<ForwardDynamicsShootingProblem>(dynamic_cast<ForwardDynamicsOcp&>(*c.with));
    c.ms0 = std::make_unique<ForwardDynamicsShootingProblem>(dynamic_cast<ForwardDynamicsOcp&>(*c.without));
  }
  return c;
}

// The rollout of the guess, moved off the state equations, with random positive slacks and
// duals (not at g = s: the step must also close that gap).
ShootingIterate perturbedIterate(const IpCase& c, std::mt19937& rng) {
  ShootingProblem& ms = *c.ms;
  ShootingIterate z = ms.createIterate();
  ms.iterateFromU(c.x, c.horizon, c.U, z);
  const Model& model = *c.model;
  std::uniform_real_distribution<double> positive(0.2, 2.0);
  for (size_t i = 0; i < z.a.size(); ++i) {
    z.q[i + 1] = integrate(model, z.q[i + 1], randomVector(model.nv, rng, 0.01));
    z.v[i + 1] += randomVector(model.nv, rng, 0.05);
    z.a[i] += randomVector(z.a[i].size(), rng, 0.5);
    z.f[i] += randomVector(z.f[i].size(), rng, 2.0);
    z.u[i] += randomVector(z.u[i].size(), rng, 0.5);
    for (int r = 0; r < ms.ni(); ++r) {
      z.slack[i][r] = positive(rng);
      z.dual[i][r] = positive(rng);
    }
  }
  return z;
}

// Stage i's increment along y = [dx, dw] applied to z (q on the manifold).
ShootingIterate moved(const ShootingProblem& ms, const ShootingIterate& z, int i, const VectorX& dy) {
  const Model& model = ms.model();
  const int nv = model.nv;
  ShootingIterate out = z;
  const size_t k = static_cast<size_t>(i);
  out.q[k] = integrate(model, z.q[k], dy.head(nv));
  out.v[k] += dy.segment(nv, nv);
  const VectorX dw = dy.tail(ms.nw());
  out.a[k] += dw.head(z.a[k].size());
  out.f[k] += dw.segment(z.a[k].size(), z.f[k].size());
  out.u[k] += dw.tail(z.u[k].size());
  return out;
}

// u_i = ID(q_i, v_i, a_i, f_i) of stage i (MultipleShootingProblem::torque reads stage 0).
VectorX stageTorque(MultipleShootingProblem& ms, const ShootingIterate& z, int i) {
  ShootingIterate w = z;
  w.a[0] = z.a[static_cast<size_t>(i)];
  w.f[0] = z.f[static_cast<size_t>(i)];
  return ms.torque(z.q[static_cast<size_t>(i)], z.v[static_cast<size_t>(i)], w);
}

class InteriorPointTest : public ::testing::TestWithParam<std::string> {};

// G_y, the inequalities' Jacobian over y that the stage condenses (u through the RNEA
// derivatives, or a through the ABA ones), against central differences of their values.
TEST_P(InteriorPointTest, InequalityJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(1301);
  IpCase c = makeIpCase(GetParam(), rng);
  ShootingProblem& ms = *c.ms;
  ASSERT_GT(ms.ni(), 0);
  const ShootingIterate z = perturbedIterate(c, rng);
  LqProblem lq = ms.createLqProblem();
  ms.linearize(c.t, c.x, c.horizon, z, lq);
  const int ny = ms.nx() + ms.nw();
  for (int i : {0, ms.N() - 1}) {
    const MatrixX G = ms.inequalityJacobian(i);
    const VectorX g = ms.inequalityValues(i);
    MatrixX Gd(G.rows(), ny);
    const double eps = 1e-6;
    for (int j = 0; j < ny; ++j) {
      VectorX e = VectorX::Zero(ny);
      e[j] = eps;
      ms.evaluate(c.t, c.x, c.horizon, moved(ms, z, i, e));
      const VectorX gp = ms.inequalityValues(i);
      ms.evaluate(c.t, c.x, c.horizon, moved(ms, z, i, -e));
      Gd.col(j) = (gp - ms.inequalityValues(i)) / (2 * eps);
    }
    ms.evaluate(c.t, c.x, c.horizon, z);
    EXPECT_LT((ms.inequalityValues(i) - g).lpNorm<Eigen::Infinity>(), 1e-12) << "evaluate = linearize's values";
    const double scale = std::max(1.0, G.lpNorm<Eigen::Infinity>());
    EXPECT_LT((G - Gd).lpNorm<Eigen::Infinity>(), 1e-6 * scale) << "stage " << i;
  }
}

// The condensed step (Riccati on the stages with the interior-point terms, then ds and
// dlambda per stage) equals the dense KKT solution of the barrier problem's Newton system
// with the slacks as variables of their own: per stage the variables [dw, ds], the cost
// dtau (1/2 ds^T Sigma ds - (mu / s)^T ds) on ds, and the rows G dy - ds + g - s = 0, whose
// multipliers are -dtau (lambda + dlambda) (docs/inequalities.md). The costs and equalities
// come from the same problem built without its inequality terms.
TEST_P(InteriorPointTest, CondensedStepEqualsTheDenseBarrierKkt) {
  std::mt19937 rng(1302);
  IpCase c = makeIpCase(GetParam(), rng);
  ShootingProblem& ms = *c.ms;
  const ShootingIterate z0 = perturbedIterate(c, rng);
  const double mu = 0.05;
  NewtonSettings settings;
  settings.barrier = mu;
  NewtonSolver solver(ms, settings);
  ShootingIterate z = z0;
  ASSERT_EQ(solver.iterate(c.t, c.x, c.horizon, z, 1, false, HessianMode::GaussNewton), SolverStatus::Ok);
  const LqSolution& step = solver.step();

  LqProblem lq0 = c.ms0->createLqProblem();
  ShootingIterate plain = z0;  // without slacks and duals
  for (size_t k = 0; k < plain.slack.size(); ++k) plain.slack[k].resize(0), plain.dual[k].resize(0);
  c.ms0->linearize(c.t, c.x, c.horizon, plain, lq0);
  LqProblem lqi = ms.createLqProblem();
  ms.linearize(c.t, c.x, c.horizon, z0, lqi);  // G_i and g_i at z0
  const int N = ms.N(), nx = ms.nx(), nw = ms.nw(), m = ms.m(), ni = ms.ni();
  const double dtau = c.horizon / N;
  LqProblem big(N, nx, nw + ni, m + ni);
  big.QN = lq0.QN;
  big.qN = lq0.qN;
  big.dx0 = lq0.dx0;
  for (int i = 0; i < N; ++i) {
    const size_t k = static_cast<size_t>(i);
    const LqStage& s0 = lq0.stages[k];
    LqStage& s = big.stages[k];
    const VectorX& sl = z0.slack[k];
    const VectorX& du = z0.dual[k];
    s.Qxx = s0.Qxx;
    s.Qxw.leftCols(nw) = s0.Qxw;
    s.Qww.topLeftCorner(nw, nw) = s0.Qww;
    s.Qww.bottomRightCorner(ni, ni) = (dtau * du.array() / sl.array()).matrix().asDiagonal();
    s.qx = s0.qx;
    s.qw << s0.qw, -dtau * mu / sl.array();
    s.A = s0.A;
    s.B.leftCols(nw) = s0.B;
    s.b = s0.b;
    const MatrixX& G = ms.inequalityJacobian(i);
    s.Dx.topRows(m) = s0.Dx;
    s.Dx.bottomRows(ni) = G.leftCols(nx);
    s.Dw.topLeftCorner(m, nw) = s0.Dw;
    s.Dw.bottomLeftCorner(ni, nw) = G.rightCols(nw);
    s.Dw.bottomRightCorner(ni, ni) = -MatrixX::Identity(ni, ni);
    s.d << s0.d, ms.inequalityValues(i) - sl;
  }
  const LqSolution ref = denseKktSolve(big);
  std::vector<VectorX> dw, dw_ref, ds, ds_ref, dl, dl_ref, mu_ref, mu_eq;
  for (int i = 0; i < N; ++i) {
    const size_t k = static_cast<size_t>(i);
    dw.push_back(step.dw[k]);
    dw_ref.push_back(ref.dw[k].head(nw));
    ds.push_back(solver.slackStep()[k]);
    ds_ref.push_back(ref.dw[k].tail(ni));
    dl.push_back(z0.dual[k] + solver.dualStep()[k]);
    dl_ref.push_back(-ref.mu[k].tail(ni) / dtau);
    mu_eq.push_back(step.mu[k]);
    mu_ref.push_back(ref.mu[k].head(m));
  }
  EXPECT_LT(maxRelativeError(step.dx, ref.dx), 1e-9);
  EXPECT_LT(maxRelativeError(dw, dw_ref), 1e-9);
  EXPECT_LT(maxRelativeError(step.lambda, ref.lambda), 1e-9);
  if (m > 0) {
    EXPECT_LT(maxRelativeError(mu_eq, mu_ref), 1e-9);
  }
  EXPECT_LT(maxRelativeError(ds, ds_ref), 1e-9);
  EXPECT_LT(maxRelativeError(dl, dl_ref), 1e-9);
  // The step kept every slack and dual inside the fraction-to-the-boundary bound.
  for (size_t k = 0; k < z.slack.size(); ++k) {
    EXPECT_GE((z.slack[k] - (1 - settings.fraction_to_boundary) * z0.slack[k]).minCoeff(), -1e-15);
    EXPECT_GE((z.dual[k] - (1 - settings.fraction_to_boundary) * z0.dual[k]).minCoeff(), -1e-15);
  }
}

// The affine rows (docs/inequalities.md, "Affine rows"): every term's rows but the torque
// limits of the inverse-dynamics formulation (u = ID(...) is condensed out), each moving by
// exactly its linearisation along a large step; and the real-time iteration keeps every
// feasible one feasible, g >= (1 - tau) g_before, from slacks far above g (g + 50), where the slacks'
// own rule alone would let g cross zero; and the steps stay long.
TEST_P(InteriorPointTest, AffineRowsStayFeasible) {
  std::mt19937 rng(1303);
  IpCase c = makeIpCase(GetParam(), rng);
  ShootingProblem& ms = *c.ms;
  const auto* id = dynamic_cast<const InverseDynamicsOcp*>(c.with.get());
  const StageInequalities& terms =
      id ? id->stage().inequalities() : dynamic_cast<const ForwardDynamicsOcp&>(*c.with).stage().inequalities();
  const std::vector<char>& affine = ms.affineInequalities();
  ASSERT_EQ(static_cast<int>(affine.size()), ms.ni());
  int r = 0, n_affine = 0;
  for (const auto& t : terms.terms()) {
    const bool torque = dynamic_cast<const TorqueLimits*>(t.get()) != nullptr;
    for (int j = 0; j < t->dim(); ++j, ++r) {
      EXPECT_EQ(affine[static_cast<size_t>(r)] != 0, !(id && torque)) << t->describe();
      n_affine += affine[static_cast<size_t>(r)];
    }
  }
  ASSERT_GT(n_affine, 0);

  ShootingIterate z = perturbedIterate(c, rng);
  LqProblem lq = ms.createLqProblem();
  ms.linearize(c.t, c.x, c.horizon, z, lq);
  const int ny = ms.nx() + ms.nw();
  for (int i : {0, ms.N() - 1}) {
    const VectorX g = ms.inequalityValues(i);
    const VectorX dy = randomVector(ny, rng, 0.5);
    const VectorX predicted = g + ms.inequalityJacobian(i) * dy;
    ms.evaluate(c.t, c.x, c.horizon, moved(ms, z, i, dy));
    const VectorX& moved_g = ms.inequalityValues(i);
    for (int j = 0; j < ms.ni(); ++j) {
      if (affine[static_cast<size_t>(j)]) {
        EXPECT_NEAR(moved_g[j], predicted[j], 1e-9 * (1 + std::abs(g[j]))) << j;
      }
    }
  }

  ms.evaluate(c.t, c.x, c.horizon, z);
  for (int i = 0; i < ms.N(); ++i) {
    const VectorX& g = ms.inequalityValues(i);
    for (int j = 0; j < ms.ni(); ++j) z.slack[static_cast<size_t>(i)][j] = std::max(g[j], 0.0) + 50.0;
  }
  NewtonSettings settings;
  NewtonSolver solver(ms, settings);
  const double tau = settings.fraction_to_boundary;
  int checked = 0;
  std::vector<double> alphas;
  for (int iteration = 0; iteration < 6; ++iteration) {
    ms.evaluate(c.t, c.x, c.horizon, z);
    std::vector<VectorX> before;
    for (int i = 0; i < ms.N(); ++i) before.push_back(ms.inequalityValues(i));
    ASSERT_EQ(solver.iterate(c.t, c.x, c.horizon, z, 1, false, HessianMode::GaussNewton), SolverStatus::Ok);
    ASSERT_EQ(solver.stepHistory().size(), 1u);
    alphas.push_back(solver.stepHistory().back());
    ms.evaluate(c.t, c.x, c.horizon, z);
    for (int i = 0; i < ms.N(); ++i) {
      const VectorX& g = ms.inequalityValues(i);
      const VectorX& g0 = before[static_cast<size_t>(i)];
      for (int j = 0; j < ms.ni(); ++j) {
        if (!affine[static_cast<size_t>(j)] || g0[j] <= 0.0) continue;
        ++checked;
        EXPECT_GE(g[j], (1 - tau) * g0[j] - 1e-12 * (1 + g0[j])) << "iteration " << iteration << " stage " << i << " row " << j;
      }
    }
  }
  EXPECT_GT(checked, 0);
  // And the rule does not stall the iteration: every step is a good part of the Newton step
  // (0.57 to 1 on these problems).
  for (double a : alphas) EXPECT_GT(a, 0.1);
}

INSTANTIATE_TEST_SUITE_P(Problems, InteriorPointTest, ::testing::Values("arm", "arm-fd", "anymal"));

// The swing-up arm's offline problem with a torque limit below the peak torque of its
// unconstrained optimum: the solve converges from a cold start to a KKT point of the
// constrained problem (residual 1e-9 at the smallest barrier parameter, complementarity
// s lambda below 1e-8), every torque within the limit, the limit active at the peak and the
// rows strictly complementary (each either active with a positive dual or inactive with a
// vanishing one).
TEST(InteriorPoint, OfflineSolveActivatesTheTorqueLimit) {
  const Model model = buildChain(4, 1);
  const int nv = model.nv;
  experiments::ChainProblemSettings s{20, 1.0, 0.1, 0.005, 1e-4, false, true};
  VectorX x(2 * nv);
  x << M_PI - 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  const double t = 0.0, horizon = 1.0;
  // Unconstrained: its peak torque.
  auto plain = experiments::makeChainProblem(model, VectorX::Zero(nv), s);
  MultipleShootingProblem ms0(dynamic_cast<InverseDynamicsOcp&>(*plain));
  ShootingIterate z0 = ms0.createIterate();
  ms0.iterateAtState(x, z0);
  NewtonSolver solver0(ms0, NewtonSettings{});
  ASSERT_EQ(solver0.solve(t, x, horizon, z0), SolverStatus::Ok);
  double peak = 0.0;
  for (int i = 0; i < ms0.N(); ++i) peak = std::max(peak, stageTorque(ms0, z0, i).lpNorm<Eigen::Infinity>());
  ASSERT_GT(peak, 1.0);
  const double limit = 0.7 * peak;
  std::printf("unconstrained peak torque %.3f N m; limit %.3f N m\n", peak, limit);

  s.torque_limit = limit;
  auto limited = experiments::makeChainProblem(model, VectorX::Zero(nv), s);
  MultipleShootingProblem ms(dynamic_cast<InverseDynamicsOcp&>(*limited));
  ShootingIterate z = ms.createIterate();
  ms.iterateAtState(x, z);
  NewtonSettings settings;
  settings.max_iterations = 200;
  NewtonSolver solver(ms, settings);
  const SolverStatus status = solver.solve(t, x, horizon, z);
  std::printf("%zu measurements, %d iterations, barrier %.1e, KKT %.2e\n", solver.kktHistory().size(),
              solver.iterations(), solver.barrier(), solver.kktResidual());
  {
    LqProblem lq = ms.createLqProblem();
    ms.linearize(t, x, horizon, z, lq);
    std::printf("stationarity+equalities %.3e, inequality rows %.3e\n", solver.kktResidual(lq, solver.multipliers(), &z, horizon / ms.N()),
                solver.inequalityResidual(z));
  }
  const std::vector<double>& r = solver.kktHistory();
  for (size_t k = 0; k < r.size(); k += std::max<size_t>(1, r.size() / 40)) {
    std::printf("  %3zu  %.3e  %s\n", k, r[k],
                k < solver.stepHistory().size() ? std::to_string(solver.stepHistory()[k]).c_str() : "");
  }
  ASSERT_EQ(status, SolverStatus::Ok) << solverStatusName(status);
  EXPECT_LT(solver.kktResidual(), 1e-9);
  ms.evaluate(t, x, horizon, z);
  int active = 0;
  double complementarity = 0.0, worst = std::numeric_limits<double>::infinity();
  for (int i = 0; i < ms.N(); ++i) {
    const VectorX& g = ms.inequalityValues(i);
    const size_t k = static_cast<size_t>(i);
    for (int r = 0; r < ms.ni(); ++r) {
      complementarity = std::max(complementarity, z.slack[k][r] * z.dual[k][r]);
      worst = std::min(worst, g[r]);
      const bool is_active = g[r] < 1e-6;
      active += is_active;
      if (is_active) {
        EXPECT_GT(z.dual[k][r], 1e-4) << "stage " << i << " row " << r << ": active with a vanishing dual";
      } else {
        EXPECT_LT(z.dual[k][r], 1e-6) << "stage " << i << " row " << r << ": inactive (g = " << g[r]
                                      << ") with a dual";
        EXPECT_GT(g[r], 1e-4) << "stage " << i << " row " << r << ": neither active nor inactive";
      }
    }
  }
  std::printf("%d active rows, complementarity %.2e, min g %.2e\n", active, complementarity, worst);
  EXPECT_LT(complementarity, 1e-8);
  EXPECT_GT(worst, -1e-8) << "a torque beyond the limit";
  EXPECT_GE(active, 1) << "the limit is not active anywhere";
}

// Bad input: a barrier parameter or step rule out of range, slacks of the wrong size.
TEST(InteriorPoint, RejectsBadSettingsAndIterates) {
  std::mt19937 rng(1303);
  IpCase c = makeIpCase("arm", rng);
  for (auto set : std::vector<void (*)(NewtonSettings&)>{
           [](NewtonSettings& s) { s.barrier = 0.0; }, [](NewtonSettings& s) { s.barrier = NAN; },
           [](NewtonSettings& s) { s.barrier_min = -1.0; }, [](NewtonSettings& s) { s.barrier_decrease = 1.0; },
           [](NewtonSettings& s) { s.barrier_superlinear = 2.0; },
           [](NewtonSettings& s) { s.fraction_to_boundary = 1.0; }}) {
    NewtonSettings s;
    set(s);
    EXPECT_THROW(NewtonSolver(*c.ms, s), Error);
  }
  EXPECT_THROW(c.ms->setBarrier(-1e-3), Error);
  ShootingIterate z = c.ms->createIterate();
  z.slack[2].resize(1);
  EXPECT_THROW(c.ms->checkIterate(z), Error);
  z = c.ms->createIterate();
  EXPECT_THROW(experiments::makeChainProblem(*c.model, VectorX::Zero(c.model->nv),
                                             experiments::ChainProblemSettings{5, 1, 0.1, 0.005, 1e-4, false, true, 1,
                                                                               -2.0}),
               Error);
}

}  // namespace
}  // namespace idmpc::test
