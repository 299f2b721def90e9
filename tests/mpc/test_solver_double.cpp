// A new solver is one class: a 30-line MpcSolver, here a computed-torque PD law on a
// two-link arm (no horizon to solve over), runs in NmpcController in closed loop on
// RigidBodySim and brings the arm to its target. The controller's contract holds for it as for
// the library's solvers: a failure of the solver gives the safe torque and a status.

#include <gtest/gtest.h>

#include "idmpc/mpc/nmpc_controller.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/rnea.hpp"
#include "idmpc/sim/rigid_body_sim.hpp"

namespace idmpc::test {
namespace {

// tau = RNEA(q, v, kp (q_ref - q) - kd v): the arm follows a critically damped second-order
// response to q_ref. update() fails (Diverged) past a velocity of 50 rad/s.
class ComputedTorque final : public MpcSolver {
 public:
  ComputedTorque(const Model& model, VectorX q_ref) : model_(model), data_(model), q_ref_(std::move(q_ref)) {}
  int dimX() const override { return model_.nq + model_.nv; }
  bool initialized() const override { return initialized_; }
  double horizon(double) const override { return 1.0; }
  SolverStatus initialize(double, const VectorX& x0, const VectorX&) override {
    initialized_ = true;
    return update(0.0, x0);
  }
  SolverStatus update(double, const VectorX& x) override {
    const VectorX q = x.head(model_.nq), v = x.tail(model_.nv);
    residual_ = (q_ref_ - q).norm();
    if (v.cwiseAbs().maxCoeff() > 50.0) return SolverStatus::Diverged;
    tau_ = rnea(model_, data_, q, v, kp_ * (q_ref_ - q) - kd_ * v);
    return SolverStatus::Ok;
  }
  const VectorX& appliedTorque(const VectorX&, double) override { return tau_; }
  double residualNorm() const override { return residual_; }
  int lastIterations() const override { return 1; }

 private:
  const Model& model_;
  Data data_;
  VectorX q_ref_, tau_;
  double kp_ = 100.0, kd_ = 20.0, residual_ = 0.0;
  bool initialized_ = false;
};

TEST(SolverDouble, AUserSolverRunsInTheControllerInClosedLoop) {
  const Model model = buildChain(2);
  VectorX q_ref(2);
  q_ref << 0.5, -0.3;
  ComputedTorque solver(model, q_ref);
  NmpcSettings settings;
  settings.torque_limit = VectorX::Constant(2, 200.0);
  NmpcController controller(solver, model, settings);
  RigidBodySim plant(model, 1e-4);
  const VectorX q0 = VectorX::Zero(2), v0 = VectorX::Zero(2);
  plant.reset(q0, v0);
  ASSERT_EQ(controller.initialize(0.0, q0, v0), SolverStatus::Ok);
  for (int k = 0; k < 1000; ++k) {  // 1 s at 1 kHz
    const ControlOutput out = controller.update(1e-3 * k, plant.q(), plant.v());
    ASSERT_EQ(out.status, ControlStatus::Ok) << k;
    plant.step(*out.torque, 1e-3);
  }
  EXPECT_LT((plant.q() - q_ref).norm(), 1e-3) << plant.q().transpose();
  EXPECT_LT(plant.v().norm(), 1e-2);
  // Its failure is the controller's failure: the safe torque, latched.
  const ControlOutput lost = controller.update(1.0, plant.q(), VectorX::Constant(2, 60.0));
  EXPECT_EQ(lost.status, ControlStatus::SolverFailure);
  EXPECT_EQ(lost.solver_status, SolverStatus::Diverged);
  EXPECT_EQ(*lost.torque, controller.safeTorque());
  EXPECT_EQ(controller.update(1.001, plant.q(), plant.v()).status, ControlStatus::SolverFailure);
}

}  // namespace
}  // namespace idmpc::test
