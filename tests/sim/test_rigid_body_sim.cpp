// RigidBodySim's perturbations against physics computed here, independently of the plant: a
// wrench on a body acts as the joint torque J^T w (J: the Jacobian of a frame this test puts at
// the body's centre of mass), a heavier body or a payload needs exactly its extra gravity
// torque to be held at rest, and bad input is an idmpc::Error naming what is wrong.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "idmpc/error.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/sim/rigid_body_sim.hpp"

namespace idmpc::test {
namespace {

constexpr double kLinkCom = 0.5;  // buildChain: each link's centre of mass, on its z axis

VectorX someConfiguration() {
  VectorX q(3);
  q << 0.7, -0.4, 1.1;
  return q;
}

/// The 6 x nv Jacobian (linear, angular; world axes) of a point of a body, in body axes.
Matrix6X pointJacobian(const Model& model, const VectorX& q, const std::string& body,
                       const Vec3& point) {
  Model m = model;
  const int b = m.frames[m.frameIndex(body)].body;
  const int f = m.addFrame(Frame{"probe", b, SE3(Mat3::Identity(), point), FrameKind::Operational});
  Data data(m);
  Matrix6X J(6, m.nv);
  computeFrameJacobian(m, data, q, f, ReferenceFrame::LocalWorldAligned, J);
  return J;
}

/// The torque that holds the chain at rest at q: minus the gravity force of every link (and
/// of `extra` kg at `extra_point` on link `extra_body`) through its Jacobian.
VectorX holdingTorque(const Model& model, const VectorX& q, const std::string& scaled_body,
                      double scale, const std::string& extra_body = "", double extra = 0.0,
                      const Vec3& extra_point = Vec3::Zero()) {
  VectorX tau = VectorX::Zero(model.nv);
  for (int i = 1; i < model.nbodies; ++i) {
    const std::string& name = model.body_names[i];
    const double m = model.inertias[i].m * (name == scaled_body ? scale : 1.0);
    tau -= pointJacobian(model, q, name, Vec3(0, 0, kLinkCom)).topRows<3>().transpose() *
           (m * model.gravity);
  }
  if (extra > 0.0) {
    tau -= pointJacobian(model, q, extra_body, extra_point).topRows<3>().transpose() *
           (extra * model.gravity);
  }
  return tau;
}

// From rest, one short step: the velocity change of the wrench (against no wrench) equals that
// of the torque J^T w, and there is none outside the window.
TEST(RigidBodySim, WrenchActsAsTheJointTorqueJTransposeW) {
  const Model model = buildChain(3, 0);
  const VectorX q0 = someConfiguration(), v0 = VectorX::Zero(3), zero = VectorX::Zero(3);
  const Vec3 force(4.0, -1.0, 2.5), torque(0.3, -0.8, 0.2);
  Vec6 w;
  w << force, torque;
  const VectorX tau = pointJacobian(model, q0, "link2", Vec3(0, 0, kLinkCom)).transpose() * w;
  const double dt = 1e-5;
  auto velocityAfter = [&](const VectorX& torque_in, bool wrench, double t_begin) {
    RigidBodySim sim(model, dt);
    if (wrench) sim.addExternalWrench({"link2", force, torque, t_begin, t_begin + 0.5});
    sim.reset(q0, v0);
    sim.step(torque_in, dt);
    return VectorX(sim.v());
  };
  const VectorX free = velocityAfter(zero, false, 0.0);
  const VectorX by_wrench = velocityAfter(zero, true, 0.0) - free;
  const VectorX by_torque = velocityAfter(tau, false, 0.0) - free;
  ASSERT_GT(by_torque.norm(), 1e-6);
  EXPECT_LT((by_wrench - by_torque).norm(), 1e-7 * by_torque.norm())
      << by_wrench.transpose() << " vs " << by_torque.transpose();
  EXPECT_EQ(velocityAfter(zero, true, dt), free);  // the window starts after this step
  // Applied at the body origin instead of the centre of mass it would differ: the check sees it.
  const VectorX at_origin = pointJacobian(model, q0, "link2", Vec3::Zero()).transpose() * w;
  EXPECT_GT((velocityAfter(at_origin, false, 0.0) - free - by_torque).norm(),
            0.1 * by_torque.norm());
}

// A 1.5 times heavier link 2, and a 2 kg payload on link 3: held at rest by the holding torque
// with the extra weight, not by the nominal one.
TEST(RigidBodySim, HeavierBodyAndPayloadNeedTheirGravityTorque) {
  const Model model = buildChain(3, 0);
  const VectorX q0 = someConfiguration(), v0 = VectorX::Zero(3);
  const Vec3 payload(0.1, 0.0, 0.9);
  RigidBodySim sim(model, 1e-3);
  sim.scaleBodyMass("link2", 1.5);
  sim.addPayload("link3", 2.0, payload);
  EXPECT_DOUBLE_EQ(sim.bodyMass("link2"), 1.5 * model.inertias[2].m);
  EXPECT_DOUBLE_EQ(sim.bodyMass("link3"), model.inertias[3].m + 2.0);
  EXPECT_EQ(sim.model().inertias[2].com(), model.inertias[2].com());  // the centre stays
  const VectorX hold = holdingTorque(model, q0, "link2", 1.5, "link3", 2.0, payload);
  sim.reset(q0, v0);
  sim.step(hold, 0.05);
  EXPECT_LT(sim.v().norm(), 1e-9) << sim.v().transpose();
  EXPECT_LT((sim.q() - q0).norm(), 1e-9);
  sim.reset(q0, v0);
  sim.step(holdingTorque(model, q0, "", 1.0), 0.05);
  EXPECT_GT(sim.v().norm(), 0.05) << "the nominal torque holds the heavier arm";
  // The rotational inertia about the centre of mass scales too.
  const Inertia& I = model.inertias[2];
  EXPECT_LT((sim.model().inertias[2].inertiaAboutCom() - 1.5 * I.inertiaAboutCom()).norm(), 1e-12);
}

void expectErrorNaming(const std::function<void()>& call, const std::string& piece) {
  try {
    call();
    ADD_FAILURE() << "no idmpc::Error (expected one naming '" << piece << "')";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(piece), std::string::npos) << e.what();
  }
}

TEST(RigidBodySim, BadPerturbationsAreErrors) {
  const Model model = buildChain(3, 0);
  RigidBodySim sim(model, 1e-3);
  const double nan = std::nan("");
  expectErrorNaming([&] { sim.addExternalWrench({"link9", Vec3::UnitX(), Vec3::Zero(), 0, 1}); },
                    "no body named 'link9'");
  expectErrorNaming([&] { sim.addExternalWrench({"link1", Vec3(nan, 0, 0), Vec3::Zero(), 0, 1}); },
                    "finite");
  expectErrorNaming([&] { sim.addExternalWrench({"link1", Vec3::UnitX(), Vec3::Zero(), 1, 0.5}); },
                    "t_end >= t_begin");
  expectErrorNaming([&] { sim.scaleBodyMass("base", 2.0); }, "no body named 'base'");
  for (double bad : {0.0, -1.0, nan, std::numeric_limits<double>::infinity()}) {
    expectErrorNaming([&] { sim.scaleBodyMass("link1", bad); }, "scale must be finite and > 0");
  }
  for (double bad : {-1.0, nan}) {
    expectErrorNaming([&] { sim.addPayload("link1", bad, Vec3::Zero()); }, ">= 0");
  }
  expectErrorNaming([&] { sim.addPayload("link1", 1.0, Vec3(0, nan, 0)); }, "position finite");
  expectErrorNaming([&] { sim.bodyMass("tip"); }, "no body named 'tip'");
  EXPECT_DOUBLE_EQ(sim.bodyMass("link1"), model.inertias[1].m);  // nothing changed
}

// A plant never returns a NaN state: a non-finite torque, or a step that overflows, leaves the
// last finite state and reports a failure; a dt needing more than kMaxSubsteps is an error.
TEST(RigidBodySim, NonFiniteInputIsAFailureNotANaNState) {
  const Model model = buildChain(2, 0);
  RigidBodySim sim(model, 1e-3);
  const VectorX q0 = VectorX::Constant(2, 0.3), v0 = VectorX::Zero(2);
  sim.reset(q0, v0);
  sim.step(VectorX::Zero(2), 0.01);
  EXPECT_TRUE(sim.failure().empty());
  const VectorX q1 = sim.q();
  sim.step(VectorX::Constant(2, std::nan("")), 0.01);
  EXPECT_NE(sim.failure().find("non-finite torque"), std::string::npos) << sim.failure();
  EXPECT_EQ(sim.q(), q1);
  EXPECT_TRUE(sim.v().allFinite());
  sim.step(VectorX::Zero(2), 0.01);  // still failed: the state stays
  EXPECT_EQ(sim.q(), q1);
  sim.reset(q0, v0);  // a reset clears it
  EXPECT_TRUE(sim.failure().empty());
  // A torque that overflows the state within the step.
  sim.step(VectorX::Constant(2, 1e300), 0.01);
  EXPECT_NE(sim.failure().find("stopped being finite"), std::string::npos) << sim.failure();
  EXPECT_TRUE(sim.q().allFinite());
  sim.reset(q0, v0);
  expectErrorNaming([&] { sim.step(VectorX::Zero(2), 1e9); }, "sub-steps");
  EXPECT_EQ(sim.q(), q0);  // nothing ran
}

// Actuator saturation: with an effort limit set, a torque past it moves the arm exactly as the
// limit itself does, the applied torque is the clamped one (zero on the passive dof, whatever its limit), and a
// bad limit is an error naming it.
TEST(RigidBodySim, EffortLimitSaturatesTheTorqueAsAMotorWould) {
  const Model model = buildChain(3, 1);  // joint3 (dof 2) passive
  RigidBodySim limited(model, 1e-3), reference(model, 1e-3);
  VectorX limit(3);
  limit << 5.0, 5.0, std::numeric_limits<double>::infinity();
  limited.setEffortLimit(limit);
  EXPECT_EQ(limited.appliedTorque().size(), 0) << "no step yet";
  const VectorX q0 = someConfiguration(), v0 = VectorX::Zero(3);
  limited.reset(q0, v0);
  reference.reset(q0, v0);
  VectorX tau(3), clamped(3);
  tau << 7.0, -40.0, 300.0;
  clamped << 5.0, -5.0, 0.0;
  limited.step(tau, 0.01);
  reference.step(clamped, 0.01);
  EXPECT_EQ(limited.appliedTorque(), clamped);
  EXPECT_EQ(limited.q(), reference.q());
  EXPECT_EQ(limited.v(), reference.v());
  // Without a limit the torque is applied as given: the unsaturated run differs.
  RigidBodySim free_run(model, 1e-3);
  free_run.reset(q0, v0);
  free_run.step(tau, 0.01);
  EXPECT_EQ(free_run.appliedTorque()[1], -40.0);
  EXPECT_GT((free_run.q() - reference.q()).norm(), 1e-6);
  expectErrorNaming([&] { limited.setEffortLimit(VectorX::Ones(2)); }, "need 3 entries");
  limit[1] = std::nan("");
  expectErrorNaming([&] { limited.setEffortLimit(limit); }, "entry 1 = nan must be >= 0");
  limit[1] = -1.0;
  expectErrorNaming([&] { limited.setEffortLimit(limit); }, "entry 1 = -1 must be >= 0");
}

}  // namespace
}  // namespace idmpc::test
