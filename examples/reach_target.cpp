// A user's own robot in one file: a 7-joint arm loaded from its URDF reaches for a target that
// moves on a circle, by the inverse-dynamics NMPC (C/GMRES) in closed loop with the rigid-body
// simulator. The costs: the tool frame's placement (SE(3) error against the moving target),
// joint velocities, accelerations and torques. Prints the tracking error and exits 0 when the
// tool has stayed within 1 cm of the target for the last two seconds.
//
//   reach_target [path/to/arm7.urdf]

#include <cmath>
#include <cstdio>

#include "idmpc/mpc/nmpc_controller.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/urdf.hpp"
#include "idmpc/sim/rigid_body_sim.hpp"
#include "idmpc/solvers/cgmres_solver.hpp"

using namespace idmpc;

// The target: 0.1 m circle in a vertical plane in front of the arm, one turn in 5 s, tool
// pointing down.
SE3 target(double t) {
  const double w = 2.0 * M_PI / 5.0;
  const Mat3 down = Eigen::AngleAxisd(M_PI, Vec3::UnitY()).toRotationMatrix();
  return SE3(down, Vec3(0.5, 0.1 * std::sin(w * t), 0.6 - 0.1 * std::cos(w * t)));
}

int main(int argc, char** argv) try {
  const Model model = loadUrdf(argc > 1 ? argv[1] : "arm7.urdf");
  const int nv = model.nv, tool = model.frameIndex("tool0");
  CostSum stage, terminal;
  const auto reach = std::make_shared<FramePlacementResidual>(
      model, "tool0", Reference::function(7, [](double t, Eigen::Ref<VectorX> out) { placementToVector(target(t), out); }));
  VectorX w_reach(6);
  w_reach << 2000, 2000, 2000, 50, 50, 50;  // position (m) weighs more than orientation (rad)
  stage.add("reach", reach, Weight::diagonal(w_reach));
  stage.add("velocity", std::make_shared<VariableResidual>(KnotVariable::Velocity, nv), Weight::scaledIdentity(nv, 1.0));
  stage.add("acceleration", std::make_shared<VariableResidual>(KnotVariable::Acceleration, nv), Weight::scaledIdentity(nv, 0.01));
  stage.add("torque", std::make_shared<VariableResidual>(KnotVariable::Torque, nv), Weight::scaledIdentity(nv, 1e-4));
  terminal.add("reach", reach, Weight::diagonal(w_reach));
  InverseDynamicsOcpSettings ocp_settings;
  ocp_settings.N = 20;
  ocp_settings.terminal_ramp = 0.2;  // docs/optimality_conditions.md, terminal cost at short horizons
  InverseDynamicsOcp ocp(model, stage, terminal, ocp_settings);

  CGmresSettings settings;  // 1 kHz, horizon growing to 0.5 s
  settings.sampling_period = 1e-3;
  settings.horizon.Tf = 0.5;
  settings.kmax = 8;
  CGmresSolver solver(ocp, settings);
  NmpcController controller(solver, model);  // torques bounded by the URDF's efforts
  RigidBodySim sim(model, 1e-3);
  VectorX q = VectorX::Zero(model.nq), v = VectorX::Zero(nv);
  q << 0.0, 0.3, 0.0, 1.5, 0.0, 1.34, 0.0;  // tool 5.7 cm from the start of the circle
  sim.reset(q, v);
  controller.initialize(0.0, q, v);  // from U = 0

  Data data(model);
  double worst = 0.0;  // the largest position error over the last two seconds
  int not_ok = 0;
  for (int k = 0; k < 8000; ++k) {
    const double t = k * 1e-3;
    const ControlOutput out = controller.update(t, sim.q(), sim.v());
    if (out.status != ControlStatus::Ok && ++not_ok < 4) std::printf("t = %.3f s: %s\n", t, controlStatusName(out.status));
    sim.step(*out.torque, 1e-3);
    forwardKinematics(model, data, sim.q());
    const double error = (framePlacement(model, data, tool).p - target(t + 1e-3).p).norm();
    if (k % 1000 == 999) std::printf("t = %.0f s: tool %.1f mm from the target\n", t + 1e-3, 1e3 * error);
    if (t >= 6.0) worst = std::max(worst, error);
  }
  std::printf("largest error over the last 2 s: %.2f mm (%s)\n", 1e3 * worst, worst < 0.01 ? "tracked" : "not tracked");
  return worst < 0.01 ? 0 : 1;
} catch (const Error& e) {
  std::fprintf(stderr, "reach_target: error: %s\n", e.what());
  return 2;
}
