// Closed loop: the C/GMRES (ID) swing-up of the four-link arm reaches and holds upright; the
// controller never outputs NaN; the solver's pieces against direct computations.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "idmpc/experiments/swingup_experiment.hpp"
#include "idmpc/error.hpp"
#include "idmpc/mpc/nmpc_controller.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/crba.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/sim/rigid_body_sim.hpp"
#include "idmpc/solvers/gmres.hpp"
#include "ocp/ocp_fixtures.hpp"
#include "support/random_state.hpp"

namespace idmpc::test {
namespace {

TEST(SwingUp, CGmresInverseDynamicsSwingsUpWithin10s) {
  experiments::SwingUpSettings s;  // the paper's settings
  std::vector<experiments::SwingUpRow> log;
  const experiments::SwingUpSummary r = experiments::runSwingUp(s, &log, nullptr);
  EXPECT_TRUE(r.success) << "upright from " << r.time_to_upright_s << ", final error "
                         << r.final_q_error << ", " << r.status;
  EXPECT_EQ(r.failures, 0);
  EXPECT_LT(r.final_q_error, 1e-2);
  ASSERT_EQ(log.size(), 10000u);
  // Joint 4 is passive: nothing is applied to it.
  double max_passive = 0.0;
  for (const auto& row : log) max_passive = std::max(max_passive, std::abs(row.u[3]));
  EXPECT_EQ(max_passive, 0.0);
  RecordProperty("mean_update_ms", std::to_string(r.mean_update_ms));
}

// The same controller against the arm simulated by MuJoCo (models/arm/arm.xml).
TEST(SwingUp, SwingsUpTheMujocoArmToo) {
  experiments::SwingUpSettings s;
  s.plant = "mujoco";
  const experiments::SwingUpSummary r = experiments::runSwingUp(s, nullptr, nullptr);
  EXPECT_TRUE(r.success) << "upright from " << r.time_to_upright_s << ", " << r.status;
  EXPECT_LT(r.final_q_error, 1e-2);
}

TEST(NmpcController, NonFiniteStateGivesSafeTorqueAndStatus) {
  OcpCase c = makeOcpCase("arm");
  InverseDynamicsOcpSettings s;
  s.N = 10;
  InverseDynamicsOcp ocp(*c.model, c.stage, c.terminal, s);
  NmpcSettings ns;
  ns.solver.kmax = 5;
  NmpcController controller(ocp, 4, 4, ns);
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
