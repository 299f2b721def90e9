// Closed loop: the C/GMRES (ID) swing-up of the four-link arm reaches and holds upright; the
// controller never outputs NaN; the solver's pieces against direct computations.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "idmpc/experiments/chain_problem.hpp"
#include "idmpc/experiments/swingup_experiment.hpp"
#include "idmpc/error.hpp"
#include "idmpc/mpc/nmpc_controller.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/crba.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/rnea.hpp"
#include "idmpc/sim/rigid_body_sim.hpp"
#include "idmpc/solvers/gmres.hpp"
#include "idmpc/solvers/solver_factory.hpp"
#include "ocp/ocp_fixtures.hpp"
#include "support/random_state.hpp"

namespace idmpc::test {
namespace {

// The controller's settings without a torque bound (nv entries of +inf), for the tests that
// set their own or none.
NmpcSettings unbounded(int nv) {
  NmpcSettings ns;
  ns.torque_limit = VectorX::Constant(nv, std::numeric_limits<double>::infinity());
  return ns;
}

TEST(SwingUp, CGmresInverseDynamicsSwingsUpWithin10s) {
  experiments::SwingUpSettings s;  // the paper's settings
  std::vector<experiments::SwingUpRow> log;
  const experiments::SwingUpSummary r = experiments::runSwingUp(s, &log, nullptr);
  EXPECT_TRUE(r.success) << "upright from " << r.time_to_upright_s << ", final error "
                         << r.final_q_error << ", " << r.status;
  EXPECT_EQ(r.failures, 0);
  EXPECT_LT(r.final_q_error, 1e-2);
  ASSERT_EQ(log.size(), 10000u);
  // Joint 4 is passive: nothing is applied to it (appliedTorque zeroes the entry; that the
  // plan needs no torque there, eq. 33 with row (21), is PassiveTorqueOfEq33Vanishes...).
  double max_passive = 0.0;
  for (const auto& row : log) max_passive = std::max(max_passive, std::abs(row.u[3]));
  EXPECT_EQ(max_passive, 0.0);
  RecordProperty("mean_update_ms", std::to_string(r.mean_update_ms));
}

// C/GMRES (ID) with a torque limit of 56 N m, 80 % of the unconstrained swing-up's peak (70 N
// m on joint 1), held by the relaxed barrier with its defaults (docs/inequalities.md, "C/GMRES:
// relaxed barrier"): the arm still swings up, later than without the limit, and no torque of
// any plan nor any applied torque exceeds the limit (the plant does not clip).
TEST(SwingUp, CGmresHoldsATorqueLimitByTheRelaxedBarrier) {
  experiments::SwingUpSettings s;
  s.torque_limit = 56.0;
  std::vector<experiments::SwingUpRow> log;
  const experiments::SwingUpSummary r = experiments::runSwingUp(s, &log, nullptr);
  EXPECT_TRUE(r.success) << "upright from " << r.time_to_upright_s << ", final error "
                         << r.final_q_error << ", " << r.status;
  EXPECT_EQ(r.failures, 0);
  EXPECT_GT(r.time_to_upright_s, 5.0) << "slower than the unconstrained 4.7 s";
  EXPECT_LE(r.peak_applied_torque, s.torque_limit);
  EXPECT_GT(r.peak_applied_torque, 0.9 * s.torque_limit) << "the limit is active";
  EXPECT_LE(r.peak_planned_torque, s.torque_limit);
  double peak = 0.0;
  for (const auto& row : log) peak = std::max(peak, row.u.lpNorm<Eigen::Infinity>());
  EXPECT_EQ(peak, r.peak_applied_torque);
  RecordProperty("peak_applied_torque", std::to_string(r.peak_applied_torque));
  RecordProperty("time_to_upright_s", std::to_string(r.time_to_upright_s));
  // Bad barrier parameters are errors that name them.
  s.barrier_weight = 0.0;
  EXPECT_THROW(experiments::runSwingUp(s, nullptr, nullptr), Error);
  s.barrier_weight = 1e-2;
  s.barrier_delta = std::nan("");
  try {
    experiments::runSwingUp(s, nullptr, nullptr);
    ADD_FAILURE() << "no error for a NaN delta";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--barrier-delta"), std::string::npos) << e.what();
  }
}

// The Newton real-time iteration on the multiple-shooting form of the same problem (one
// Gauss-Newton step per update, fixed horizon Tf, docs/newton.md) swings the arm up too.
TEST(SwingUp, NewtonSwingsUpWithin6s) {
  experiments::SwingUpSettings s;
  s.solver = SolverKind::Newton;
  s.duration = 6.0;
  std::vector<experiments::SwingUpRow> log;
  const experiments::SwingUpSummary r = experiments::runSwingUp(s, &log, nullptr);
  EXPECT_EQ(r.initialization, "ok");
  EXPECT_TRUE(r.success) << "upright from " << r.time_to_upright_s << ", final error "
                         << r.final_q_error << ", " << r.status;
  EXPECT_EQ(r.failures, 0);
  EXPECT_LT(r.final_q_error, 1e-2);
  ASSERT_EQ(log.size(), 6000u);
  for (const auto& row : log) ASSERT_EQ(row.u[3], 0.0) << "the passive joint gets no torque";
  RecordProperty("mean_update_ms", std::to_string(r.mean_update_ms));
}

// With a torque limit of 50 N m on the actuated joints, below the unconstrained run's peak
// of about 114 N m, the interior point method (docs/inequalities.md) swings the arm up later
// but within the limit: every applied torque within it, unclipped by the plant, and the
// plan's within it to 1e-6 relative.
TEST(SwingUp, NewtonSwingsUpWithinATorqueLimit) {
  experiments::SwingUpSettings s;
  s.solver = SolverKind::Newton;
  s.duration = 7.5;
  s.torque_limit = 50.0;
  std::vector<experiments::SwingUpRow> log;
  const experiments::SwingUpSummary r = experiments::runSwingUp(s, &log, nullptr);
  EXPECT_EQ(r.initialization, "ok");
  EXPECT_TRUE(r.success) << "upright from " << r.time_to_upright_s << ", final error "
                         << r.final_q_error << ", " << r.status;
  EXPECT_EQ(r.failures, 0);
  double peak = 0.0;
  for (const auto& row : log) peak = std::max(peak, row.u.cwiseAbs().maxCoeff());
  EXPECT_LE(peak, s.torque_limit);
  EXPECT_EQ(peak, r.peak_applied_torque);
  EXPECT_GT(peak, 0.9 * s.torque_limit) << "the limit should bind during the swing";
  EXPECT_LE(r.peak_planned_torque, s.torque_limit * (1 + 1e-6));
  RecordProperty("time_to_upright_s", std::to_string(r.time_to_upright_s));
}

// The Newton controller's failure handling: a non-finite measurement gives the safe torque
// and leaves the solution; a state far off the plan (||KKT|| past the divergence threshold)
// is Diverged, the solution is the last good one, and the controller latches the safe torque.
TEST(NewtonMpc, FailuresKeepTheLastGoodSolutionAndGiveTheSafeTorque) {
  const Model model = buildChain(4, 1);
  std::unique_ptr<OcpProblem> p = experiments::makeChainProblem(
      model, VectorX::Zero(4), experiments::ChainProblemSettings{10, 1.0, 0.1, 0.005, 1e-4, false, true});
  auto& ocp = dynamic_cast<InverseDynamicsOcp&>(*p);
  NewtonMpcSettings ns;
  ns.horizon.Tf = 1.0;
  ns.divergence_threshold = 1e3;
  MpcSolverSettings ms;
  ms.kind = SolverKind::Newton;
  ms.newton = ns;
  const MpcSolverStack c = makeMpcSolver(ocp, ms);
  ASSERT_NE(c.newton, nullptr);
  NmpcController controller(*c.solver, model);
  VectorX x = VectorX::Zero(8);
  x[0] = 0.3;
  ASSERT_EQ(controller.initialize(0.0, x.head(4), x.tail(4)), SolverStatus::Ok);
  const ControlOutput ok = controller.update(1e-3, x.head(4), x.tail(4));
  ASSERT_EQ(ok.status, ControlStatus::Ok);
  const ShootingIterate good = c.newton->solution();
  VectorX q = x.head(4);
  q[1] = std::nan("");
  const ControlOutput nan = controller.update(2e-3, q, x.tail(4));
  EXPECT_EQ(nan.status, ControlStatus::NonFiniteInput);
  EXPECT_EQ(*nan.torque, controller.safeTorque());
  EXPECT_EQ(c.newton->solution().a[0], good.a[0]);
  const VectorX v_far = VectorX::Constant(4, 1e4);
  const ControlOutput far = controller.update(2e-3, x.head(4), v_far);
  EXPECT_EQ(far.status, ControlStatus::SolverFailure);
  EXPECT_EQ(far.solver_status, SolverStatus::Diverged) << far.residual_norm;
  EXPECT_EQ(*far.torque, controller.safeTorque());
  EXPECT_EQ(c.newton->solution().a[0], good.a[0]) << "the last good solution";
  EXPECT_EQ(c.newton->solution().q[3], good.q[3]);
  const ControlOutput latched = controller.update(3e-3, x.head(4), x.tail(4));
  EXPECT_EQ(latched.status, ControlStatus::SolverFailure);
  controller.reset();
  EXPECT_EQ(controller.update(3e-3, x.head(4), x.tail(4)).status, ControlStatus::Ok);
  EXPECT_EQ(&controller.solver(), c.newton);
}

// The same controller against the arm simulated by MuJoCo (models/arm/arm.xml).
#ifdef IDMPC_HAVE_MUJOCO
TEST(SwingUp, SwingsUpTheMujocoArmToo) {
  experiments::SwingUpSettings s;
  s.plant = "mujoco";
  const experiments::SwingUpSummary r = experiments::runSwingUp(s, nullptr, nullptr);
  EXPECT_TRUE(r.success) << "upright from " << r.time_to_upright_s << ", " << r.status;
  EXPECT_LT(r.final_q_error, 1e-2);
}
#endif

// Eq. (33) at converged solutions of the swing-up problem (the passive tip joint): the full
// torque ID(q, v, a_0, f_0) has a passive entry ~ 0 because row (21) of stage 0 is that entry
// and Newton-GMRES drove F to ~ 0; the actuated entries are not small, and the plant's forward
// dynamics under the applied torque (passive entry zero) gives back the planned a_0. The
// states are taken from 1.5 s of the closed-loop swing-up (the paper's settings), where
// C/GMRES only tracks the solution: there the passive entry must stay small beside the
// actuated ones; at three of them Newton-GMRES converges from the tracked solution.
TEST(SwingUp, PassiveTorqueOfEq33VanishesAtAConvergedSolution) {
  const Model model = buildChain(4, 1);
  ASSERT_EQ(model.passive_dofs, std::vector<int>{3});
  const std::unique_ptr<OcpProblem> problem =
      experiments::makeChainProblem(model, VectorX::Zero(model.nq), experiments::ChainProblemSettings());
  auto& ocp = dynamic_cast<InverseDynamicsOcp&>(*problem);
  CGmresSettings cs;  // the paper's: Tf = 1.5, alpha = 1, kmax = 5, 1 ms
  cs.horizon.Tf = 1.5;
  cs.newton_tolerance = 1e-10;
  CGmresSolver controller_solver(ocp, cs);
  NmpcController controller(controller_solver, model, unbounded(4));
  CGmresSolver newton(ocp, cs);
  RigidBodySim plant(model, 1e-4);
  Data data(model);
  VectorX q0(4);
  q0 << M_PI, 0.0, 0.0, 0.0;
  plant.reset(q0, VectorX::Zero(4));
  ASSERT_EQ(controller.initialize(0.0, q0, VectorX::Zero(4), VectorX::Zero(ocp.dimU())),
            SolverStatus::Ok);
  double max_passive = 0.0, max_actuated = 0.0;
  int checked = 0;
  for (int k = 0; k < 1500; ++k) {
    const double t = 1e-3 * k;
    const VectorX q = plant.q(), v = plant.v();
    const ControlOutput out = controller.update(t, q, v);
    ASSERT_EQ(out.status, ControlStatus::Ok) << t;
    const VectorX tau_tracked = ocp.torque(q, v, controller_solver.solution());
    max_passive = std::max(max_passive, std::abs(tau_tracked[3]));
    max_actuated = std::max(max_actuated, tau_tracked.head(3).cwiseAbs().maxCoeff());
    if (k == 500 || k == 1000 || k == 1499) {
      VectorX x(8);
      x << q, v;
      ASSERT_GT(std::abs(rnea(model, data, q, v, VectorX::Zero(4))[3]), 0.1)
          << "at rest (a = 0) the arm would need a passive torque here";
      ASSERT_EQ(newton.initialize(t, x, controller_solver.solution()), SolverStatus::Ok)
          << t << ": " << newton.residualNorm();
      const VectorX& U = newton.solution();
      VectorX F;
      ocp.residual(t, x, newton.horizon(t), U, F);
      ASSERT_LT(F.norm(), 1e-9);
      const VectorX tau = ocp.torque(q, v, U);  // all nv entries
      // Row (21) of stage 0 is the passive entry of eq. (33).
      EXPECT_NEAR(tau[3], ocp.blocks(F).nu(0)[0], 1e-12);
      EXPECT_LT(std::abs(tau[3]), 1e-9) << t << ": " << tau.transpose();
      EXPECT_GT(tau.head(3).norm(), 1.0) << t << ": " << tau.transpose();
      // Eq. (33) is RNEA at (q, v, a_0).
      const VectorX a0 = ocp.blocks(U).a(0);
      EXPECT_LT((tau - rnea(model, data, q, v, a0)).norm(), 1e-12 * (1.0 + tau.norm()));
      // What the actuators can apply moves the arm as planned.
      const VectorX applied = ocp.appliedTorque(x, U);
      EXPECT_EQ(applied[3], 0.0);
      EXPECT_EQ(applied.head(3), tau.head(3));
      EXPECT_LT((aba(model, data, q, v, applied) - a0).norm(), 1e-7 * (1.0 + a0.norm()));
      ++checked;
    }
    plant.step(*out.torque, 1e-3);
  }
  EXPECT_EQ(checked, 3);
  // Tracking (kmax = 5) is not converging: the bound is 2 % of the tip link's own gravity
  // torque m g l / 2 (1 kg, 1 m), against actuated torques of tens of N m.
  const double tip_gravity_torque = 1.0 * 9.81 * 0.5;
  EXPECT_LT(max_passive, 0.02 * tip_gravity_torque) << max_passive << " vs " << max_actuated;
  EXPECT_GT(max_actuated, 10.0);
  RecordProperty("closed_loop_max_passive_torque", std::to_string(max_passive));
  RecordProperty("closed_loop_max_actuated_torque", std::to_string(max_actuated));
}

// Eq. (34): with a delay d the controller applies eq. (33) at the state predicted over d,
// q~ = q (+) d v, v~ = v + d a_0, with a_0, f_0 from the solution of this update (the code's
// choice: the paper's print takes a_0 from the previous sampling time). Checked on the arm and
// on ANYmal (SE(3) base, contact forces); the delay changes the torque, the solution is the
// same with and without it.
TEST(NmpcController, DelayAppliesEq33AtTheStatePredictedOverTheDelay) {
  for (const char* name : {"arm", "anymal"}) {
    OcpCase c = makeOcpCase(name);
    const Model& model = *c.model;
    const int nq = model.nq, nv = model.nv;
    InverseDynamicsOcpSettings s;
    s.N = 10;
    s.contacts = c.contacts;
    s.baumgarte = {20.0, 400.0};
    InverseDynamicsOcp ocp(model, c.stage, c.terminal, s, c.constraints);
    std::mt19937 rng(74);
    const VectorX q = std::string(name) == "anymal" ? anymalStanding(model)
                                                    : VectorX(VectorX::Constant(nq, 0.3));
    const VectorX v = randomVector(nv, rng, 0.5);
    VectorX U0 = VectorX::Zero(ocp.dimU());
    IdBlocks<VectorX> B0 = ocp.blocks(U0);
    for (int i = 0; i < s.N; ++i) {
      B0.a(i) = randomVector(nv, rng, 0.5);
      for (int k = 0; k < ocp.contactSchedule().numContacts(); ++k) B0.f(i, k)[2] = 100.0;
    }
    const double delay = 0.02;
    CGmresSettings cs;
    NmpcSettings ns = unbounded(nv);
    cs.kmax = 10;
    cs.horizon.Tf = 0.5;
    CGmresSolver plain_solver(ocp, cs);
    NmpcController plain(plain_solver, model, ns);
    ns.delay = delay;
    CGmresSolver delayed_solver(ocp, cs);
    NmpcController delayed(delayed_solver, model, ns);
    plain_solver.setSolution(U0);
    delayed_solver.setSolution(U0);
    const double t = 0.4;
    const ControlOutput o1 = plain.update(t, q, v);
    const VectorX tau_plain = *o1.torque;
    const ControlOutput o2 = delayed.update(t, q, v);
    ASSERT_EQ(o1.status, ControlStatus::Ok) << name;
    ASSERT_EQ(o2.status, ControlStatus::Ok) << name;
    const VectorX& U = delayed_solver.solution();
    ASSERT_EQ(U, plain_solver.solution()) << name;  // the delay does not change the solve
    // Eq. (34) written out, then eq. (33) with the passive entries removed.
    const VectorX q_app = integrate(model, q, delay * v);
    const VectorX v_app = v + delay * ocp.blocks(U).a(0);
    VectorX expected = ocp.torque(q_app, v_app, U);
    VectorX expected_plain = ocp.torque(q, v, U);
    for (int k : model.passive_dofs) expected[k] = expected_plain[k] = 0.0;
    EXPECT_LT((*o2.torque - expected).norm(), 1e-10 * (1.0 + expected.norm())) << name;
    EXPECT_LT((tau_plain - expected_plain).norm(), 1e-10 * (1.0 + expected.norm())) << name;
    EXPECT_GT((*o2.torque - tau_plain).norm(), 1e-3) << name << ": the delay changed nothing";
  }
}

// A measurement far from what the solution was computed for (joint velocities of 300 rad/s):
// ||F|| at the start of the update is finite and above the divergence threshold, so the solver
// must report Diverged (cgmres_solver.cpp: residual_norm_ > divergence_threshold), and the
// controller outputs its safe torque and stays failed.
TEST(NmpcController, DivergedSolverGivesSafeTorque) {
  OcpCase c = makeOcpCase("arm");
  InverseDynamicsOcpSettings s;
  s.N = 10;
  InverseDynamicsOcp ocp(*c.model, c.stage, c.terminal, s);
  CGmresSettings cs;
  NmpcSettings ns = unbounded(4);
  cs.kmax = 5;
  cs.divergence_threshold = 1e3;
  CGmresSolver controller_solver(ocp, cs);
  NmpcController controller(controller_solver, *c.model, ns);
  const VectorX q0 = VectorX::Constant(4, 0.1), v0 = VectorX::Zero(4);
  ASSERT_EQ(controller.initialize(0.5, q0, v0, VectorX::Zero(ocp.dimU())), SolverStatus::Ok);
  VectorX safe(4);
  safe << 1.0, -2.0, 3.0, 0.0;
  controller.setSafeTorque(safe);
  ControlOutput out = controller.update(0.5, q0, v0);
  ASSERT_EQ(out.status, ControlStatus::Ok);
  ASSERT_LT(out.residual_norm, 1e-3 * cs.divergence_threshold);
  // The residual the next update starts from, computed here: finite and far above the threshold.
  const VectorX v_bad = VectorX::Constant(4, 300.0);
  VectorX x_bad(8), F;
  x_bad << q0, v_bad;
  ocp.residual(0.501, x_bad, controller_solver.horizon(0.501), controller_solver.solution(), F);
  ASSERT_TRUE(F.allFinite());
  ASSERT_GT(F.norm(), 10.0 * cs.divergence_threshold);
  out = controller.update(0.501, q0, v_bad);
  EXPECT_EQ(out.solver_status, SolverStatus::Diverged) << solverStatusName(out.solver_status);
  EXPECT_EQ(out.status, ControlStatus::SolverFailure);
  EXPECT_NEAR(out.residual_norm, F.norm(), 1e-9 * F.norm());
  EXPECT_EQ(*out.torque, safe);
  EXPECT_TRUE(controller.failed());
  // Latched: a good measurement still gets the safe torque.
  out = controller.update(0.502, q0, v0);
  EXPECT_EQ(out.status, ControlStatus::SolverFailure);
  EXPECT_EQ(*out.torque, safe);
}

// The torque bound: a plan whose torque exceeds the limit on one dof gives the safe torque and
// TorqueLimit, the solver keeps running (not latched), and the same plan under a limit just
// above it passes unchanged. The bound is checked against the torque eq. (33) computes, so the
// test first takes that torque from an unbounded controller.
TEST(NmpcController, TorqueBeyondTheLimitGivesSafeTorqueAndStatus) {
  OcpCase c = makeOcpCase("arm");
  InverseDynamicsOcpSettings s;
  s.N = 10;
  InverseDynamicsOcp ocp(*c.model, c.stage, c.terminal, s);
  CGmresSettings cs;
  NmpcSettings ns = unbounded(4);
  cs.kmax = 5;
  const VectorX q0 = VectorX::Constant(4, 0.3), v0 = VectorX::Constant(4, 0.2);
  CGmresSolver free_controller_solver(ocp, cs);
  NmpcController free_controller(free_controller_solver, *c.model, ns);
  ASSERT_EQ(free_controller.initialize(0.5, q0, v0, VectorX::Zero(ocp.dimU())), SolverStatus::Ok);
  ControlOutput out = free_controller.update(0.5, q0, v0);
  ASSERT_EQ(out.status, ControlStatus::Ok);
  const VectorX tau = *out.torque;
  int k_max = 0;
  tau.cwiseAbs().maxCoeff(&k_max);
  ASSERT_GT(std::abs(tau[k_max]), 1e-6);

  for (const double factor : {0.5, 1.001}) {
    NmpcSettings bounded = ns;
    bounded.torque_limit = VectorX::Constant(4, std::numeric_limits<double>::infinity());
    bounded.torque_limit[k_max] = factor * std::abs(tau[k_max]);
    CGmresSolver controller_solver(ocp, cs);
    NmpcController controller(controller_solver, *c.model, bounded);
    VectorX safe = VectorX::Zero(4);
    safe[k_max] = 0.25 * std::abs(tau[k_max]);
    controller.setSafeTorque(safe);
    ASSERT_EQ(controller.initialize(0.5, q0, v0, VectorX::Zero(ocp.dimU())), SolverStatus::Ok);
    out = controller.update(0.5, q0, v0);
    if (factor < 1.0) {
      EXPECT_EQ(out.status, ControlStatus::TorqueLimit);
      EXPECT_EQ(*out.torque, safe);
      EXPECT_FALSE(controller.failed());
      // Not latched: the next update solves again (and is still past the bound here).
      out = controller.update(0.501, q0, v0);
      EXPECT_EQ(out.solver_status, SolverStatus::Ok);
    } else {
      EXPECT_EQ(out.status, ControlStatus::Ok);
      EXPECT_LT((*out.torque - tau).norm(), 1e-12);
    }
  }
  // A bound that cannot hold is refused, and so is a safe torque beyond it.
  NmpcSettings bad = ns;
  bad.torque_limit = VectorX::Constant(4, 1.0);
  bad.torque_limit[2] = 0.0;
  CGmresSolver solver(ocp, cs);
  EXPECT_THROW(NmpcController(solver, *c.model, bad), Error);
  bad.torque_limit = VectorX::Constant(3, 1.0);
  EXPECT_THROW(NmpcController(solver, *c.model, bad), Error);
  bad.torque_limit = VectorX::Constant(4, 1.0);
  CGmresSolver bounded_solver(ocp, cs);
  NmpcController bounded(bounded_solver, *c.model, bad);
  EXPECT_THROW(bounded.setSafeTorque(VectorX::Constant(4, 2.0)), Error);
}

// With a Model, the controller takes the model's effort limits as its bound.
TEST(NmpcController, ModelEffortLimitsAreTheDefaultBound) {
  OcpCase c = makeOcpCase("arm");
  Model model = *c.model;
  model.setLimits(model.joint_names[2], -1.0, 1.0, 10.0, 7.5);
  InverseDynamicsOcpSettings s;
  s.N = 10;
  InverseDynamicsOcp ocp(*c.model, c.stage, c.terminal, s);
  CGmresSolver solver(ocp, CGmresSettings{});
  const NmpcController controller(solver, model);
  EXPECT_EQ(controller.torqueLimit()[model.joints[2].idx_v], 7.5);
  EXPECT_EQ(controller.torqueLimit()[model.joints[1].idx_v], model.effort_limit[model.joints[1].idx_v]);
  model.setLimits(model.joint_names[1], -1.0, 1.0, 10.0, std::numeric_limits<double>::infinity());
  const NmpcController free(solver, model);
  EXPECT_EQ(free.torqueLimit()[model.joints[1].idx_v], std::numeric_limits<double>::infinity());
}

// A diverged update leaves the last good solution in place (and Udot zero), as the solver
// header says: the next update after reset() starts from it.
TEST(NmpcController, DivergedSolverKeepsTheLastGoodSolution) {
  OcpCase c = makeOcpCase("arm");
  InverseDynamicsOcpSettings s;
  s.N = 10;
  InverseDynamicsOcp ocp(*c.model, c.stage, c.terminal, s);
  CGmresSettings cs;
  NmpcSettings ns = unbounded(4);
  cs.kmax = 5;
  cs.divergence_threshold = 1e3;
  CGmresSolver controller_solver(ocp, cs);
  NmpcController controller(controller_solver, *c.model, ns);
  const VectorX q0 = VectorX::Constant(4, 0.1), v0 = VectorX::Zero(4);
  ASSERT_EQ(controller.initialize(0.5, q0, v0, VectorX::Zero(ocp.dimU())), SolverStatus::Ok);
  ASSERT_EQ(controller.update(0.5, q0, v0).status, ControlStatus::Ok);
  const VectorX good = controller_solver.solution();
  const ControlOutput out = controller.update(0.501, q0, VectorX::Constant(4, 300.0));
  ASSERT_EQ(out.solver_status, SolverStatus::Diverged);
  EXPECT_EQ(controller_solver.solution(), good)
      << "moved by " << (controller_solver.solution() - good).norm();
  EXPECT_EQ(controller_solver.solutionRate().norm(), 0.0);
}

// reset() clears a latched failure: from a finite state the next update is Ok again, from the
// solution the failed update kept, with the torque of eq. (33), not the safe torque.
TEST(NmpcController, ResetAfterALatchedFailureGivesOkAgain) {
  OcpCase c = makeOcpCase("arm");
  InverseDynamicsOcpSettings s;
  s.N = 10;
  InverseDynamicsOcp ocp(*c.model, c.stage, c.terminal, s);
  CGmresSettings cs;
  NmpcSettings ns = unbounded(4);
  cs.kmax = 5;
  CGmresSolver controller_solver(ocp, cs);
  NmpcController controller(controller_solver, *c.model, ns);
  const VectorX q0 = VectorX::Constant(4, 0.1), v0 = VectorX::Zero(4);
  VectorX x0(8);
  x0 << q0, v0;
  ASSERT_EQ(controller.initialize(0.5, q0, v0, VectorX::Zero(ocp.dimU())), SolverStatus::Ok);
  VectorX safe(4);
  safe << 1.0, -2.0, 3.0, 0.0;
  controller.setSafeTorque(safe);
  ASSERT_EQ(controller.update(0.5, q0, v0).status, ControlStatus::Ok);
  const VectorX kept = controller_solver.solution();
  ControlOutput out = controller.update(0.501, q0, VectorX::Constant(4, 1e200));
  ASSERT_EQ(out.status, ControlStatus::SolverFailure);
  ASSERT_TRUE(controller.failed());
  for (int k = 0; k < 3; ++k) {
    out = controller.update(0.502 + 1e-3 * k, q0, v0);
    ASSERT_EQ(out.status, ControlStatus::SolverFailure) << "not latched";
  }
  // The failed update (a non-finite residual) and the latched ones kept the solution.
  EXPECT_EQ(controller_solver.solution(), kept);
  controller.reset();
  EXPECT_FALSE(controller.failed());
  for (int k = 0; k < 5; ++k) {
    const double t = 0.505 + 1e-3 * k;
    VectorX F;
    ocp.residual(t, x0, controller_solver.horizon(t), controller_solver.solution(), F);
    out = controller.update(t, q0, v0);
    ASSERT_EQ(out.status, ControlStatus::Ok) << k;
    EXPECT_EQ(out.solver_status, SolverStatus::Ok);
    EXPECT_NEAR(out.residual_norm, F.norm(), 1e-12 * F.norm());  // from the kept solution on
    ASSERT_TRUE(out.torque->allFinite());
    EXPECT_LT((*out.torque - ocp.appliedTorque(x0, controller_solver.solution())).norm(), 1e-12);
    EXPECT_GT((*out.torque - safe).norm(), 0.1);
  }
}

TEST(NmpcController, NonFiniteStateGivesSafeTorqueAndStatus) {
  OcpCase c = makeOcpCase("arm");
  InverseDynamicsOcpSettings s;
  s.N = 10;
  InverseDynamicsOcp ocp(*c.model, c.stage, c.terminal, s);
  CGmresSettings cs;
  NmpcSettings ns = unbounded(4);
  cs.kmax = 5;
  CGmresSolver controller_solver(ocp, cs);
  NmpcController controller(controller_solver, *c.model, ns);
  const VectorX q0 = VectorX::Constant(4, 0.1), v0 = VectorX::Zero(4);
  // Before initialisation: the safe torque and a status.
  ControlOutput out = controller.update(0.0, q0, v0);
  EXPECT_EQ(out.status, ControlStatus::NotInitialized);
  controller.initialize(0.0, q0, v0, VectorX::Zero(ocp.dimU()));
  VectorX safe(4);
  safe << 1.0, -2.0, 3.0, 0.0;
  controller.setSafeTorque(safe);
  out = controller.update(0.001, q0, v0);
  EXPECT_EQ(out.status, ControlStatus::Ok);
  EXPECT_TRUE(out.torque->allFinite());
  VectorX bad = q0;
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  out = controller.update(0.002, bad, v0);
  EXPECT_EQ(out.status, ControlStatus::NonFiniteInput);
  EXPECT_EQ(*out.torque, safe);
  out = controller.update(std::numeric_limits<double>::infinity(), q0, v0);
  EXPECT_EQ(out.status, ControlStatus::NonFiniteInput);
  out = controller.update(0.003, VectorX::Zero(3), v0);
  EXPECT_EQ(out.status, ControlStatus::NonFiniteInput);
  // A measurement the solution cannot follow (a huge velocity): the solver loses it and
  // the controller answers with the safe torque, never with NaN.
  out = controller.update(0.004, q0, VectorX::Constant(4, 1e200));
  EXPECT_NE(out.status, ControlStatus::Ok);
  EXPECT_TRUE(out.torque->allFinite());
  EXPECT_EQ(*out.torque, safe);
  // It stays failed (latched) until reset.
  out = controller.update(0.005, q0, v0);
  EXPECT_EQ(out.status, ControlStatus::SolverFailure);
  EXPECT_THROW(controller.setSafeTorque(VectorX::Zero(3)), Error);
}

TEST(Gmres, SolvesSmallSystemsExactlyWithFullKrylovSpace) {
  std::mt19937 rng(71);
  for (Orthogonalization o : {Orthogonalization::Modified, Orthogonalization::ClassicalTwice}) {
    for (int n : {1, 5, 20, 37}) {
      const MatrixX A = MatrixX::Identity(n, n) * 3.0 + randomVector(n * n, rng).reshaped(n, n);
      const VectorX b = randomVector(n, rng);
      Gmres gmres(n, n, o);
      VectorX x = randomVector(n, rng);  // any initial guess
      double res = 0.0;
      gmres.solve([&](const Eigen::Ref<const VectorX>& v, VectorX& out) { out = A * v; }, b, x, res);
      EXPECT_LT((A * x - b).norm(), 1e-9 * (1.0 + b.norm())) << n;
      EXPECT_LT(res, 1e-9 * (1.0 + b.norm()));
    }
  }
}

// Both orthogonalisations minimise ||b - A x|| over the same Krylov space: on an
// ill-conditioned non-symmetric system (singular values 1 .. 1e-6) with fewer steps than
// unknowns they agree, and the residual they report is the true one.
TEST(Gmres, OrthogonalisationsAgreeOnIllConditionedSystems) {
  std::mt19937 rng(72);
  const int n = 150;
  const MatrixX Q1 = Eigen::HouseholderQR<MatrixX>(randomVector(n * n, rng).reshaped(n, n)).householderQ();
  const MatrixX Q2 = Eigen::HouseholderQR<MatrixX>(randomVector(n * n, rng).reshaped(n, n)).householderQ();
  VectorX s(n);
  for (int i = 0; i < n; ++i) s[i] = std::pow(10.0, -6.0 * i / (n - 1));
  const MatrixX A = Q1 * s.asDiagonal() * Q2.transpose();
  const VectorX b = randomVector(n, rng);
  const VectorX x0 = randomVector(n, rng);
  for (int k : {10, 60, 120}) {
    VectorX xm = x0, xc = x0;
    double rm = 0.0, rc = 0.0;
    auto apply = [&](const Eigen::Ref<const VectorX>& v, VectorX& out) { out = A * v; };
    Gmres(n, k, Orthogonalization::Modified).solve(apply, b, xm, rm);
    Gmres(n, k, Orthogonalization::ClassicalTwice).solve(apply, b, xc, rc);
    EXPECT_NEAR(rm, (b - A * xm).norm(), 1e-8 * b.norm()) << k;
    EXPECT_NEAR(rc, (b - A * xc).norm(), 1e-8 * b.norm()) << k;
    EXPECT_NEAR(rm, rc, 1e-8 * b.norm()) << k;
    EXPECT_LT(rm, (b - A * x0).norm()) << k;
  }
}

TEST(RigidBodySim, MatchesEnergyConservationWithoutTorque) {
  const Model model = buildChain(3, 0);
  RigidBodySim sim(model, 1e-4);
  VectorX q(3), v(3);
  q << 0.5, -0.3, 0.2;
  v << 0.1, 0.0, -0.2;
  sim.reset(q, v);
  Data data(model);
  auto energy = [&](const VectorX& qq, const VectorX& vv) {
    const MatrixX M = crba(model, data, qq);
    double pe = 0.0;
    forwardKinematics(model, data, qq);
    for (int i = 1; i < model.nbodies; ++i) {
      pe += -model.gravity.dot(data.oMi[i].actPoint(model.inertias[i].com())) * model.inertias[i].m;
    }
    return 0.5 * vv.dot(M * vv) + pe;
  };
  const double e0 = energy(q, v);
  for (int k = 0; k < 1000; ++k) sim.step(VectorX::Zero(3), 1e-3);
  EXPECT_NEAR(energy(sim.q(), sim.v()), e0, 1e-6 * (1.0 + std::abs(e0)));
  EXPECT_THROW(RigidBodySim(loadModel("anymal"), 1e-4), Error);
}

}  // namespace
}  // namespace idmpc::test
