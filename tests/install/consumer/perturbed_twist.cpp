// A user's perturbed twist, written outside the idmpc tree against the installed package: one
// second of the ANYmal twist in MuJoCo with a 30 N push, a base 20 % heavier than the model,
// a measurement one period late and noisy; then one Ipopt solve of the swing-up's horizon.
// Exit 0 when the robot stayed up with every update Ok and Ipopt solved.
#include <algorithm>
#include <cstdio>

#include <idmpc/baselines/ipopt_nmpc.hpp>
#include <idmpc/experiments/chain_problem.hpp>
#include <idmpc/experiments/twist_experiment.hpp>
#include <idmpc/mpc/nmpc_controller.hpp>
#include <idmpc/ocp/forward_dynamics_ocp.hpp>
#include <idmpc/rbd/builders.hpp>
#include <idmpc/sim/measurement.hpp>
#include <idmpc/sim/mujoco_sim.hpp>
#include <idmpc/solvers/cgmres_solver.hpp>

using namespace idmpc;

int main() try {
  const Model model = loadModel("anymal");
  experiments::TwistSettings s;
  MujocoSim sim(model, modelDirectory() + "/anymal/anymal.xml", s.sim_timestep);
  const VectorX q0 = experiments::settleOnFeet(model, s, sim);
  sim.scaleBodyMass("base", 1.2);
  sim.addExternalWrench({"base", Vec3(0.0, 30.0, 0.0), Vec3::Zero(), 0.3, 0.4});
  experiments::TwistProblem problem = experiments::makeTwistProblem(model, s, q0);
  CGmresSolver solver(*problem.ocp, problem.solver);
  NmpcController controller(solver, model);
  controller.setSafeTorque(experiments::standingTorque(model, q0));
  if (controller.initialize(0.0, q0, VectorX::Zero(model.nv), problem.U0) != SolverStatus::Ok) return 1;
  MeasurementSettings noise;
  noise.delay_periods = 1;
  noise.sigma_angle = 1e-3;
  noise.sigma_position = 1e-3;
  noise.sigma_velocity = 1e-2;
  Measurement sensor(model, noise);
  VectorX q(model.nq), v(model.nv), weight = VectorX::Zero(model.nv);
  double lowest = q0[2], extra = 0.0;
  for (int k = 0; k < static_cast<int>(1.0 / s.sampling_period); ++k) {
    sensor.measure(sim.q(), sim.v(), q, v);
    // Integral action on the base height: the problem is told of an extra weight on the base
    // (a world force, R^T F in the free-flyer's coordinates) that grows while the base is low.
    extra += s.height_integral_gain * (s.base_height - q[2]) * s.sampling_period;
    const Mat3 R = Eigen::Quaterniond(q[6], q[3], q[4], q[5]).normalized().toRotationMatrix();
    weight.head<3>() = R.transpose() * Vec3(0.0, 0.0, -extra);
    problem.ocp->setDisturbance(weight);
    const ControlOutput out = controller.update(k * s.sampling_period, q, v);
    if (out.status != ControlStatus::Ok) {
      std::printf("t = %.4f s: %s\n", k * s.sampling_period, controlStatusName(out.status));
      return 1;
    }
    sim.step(*out.torque, s.sampling_period);
    if (!sim.failure().empty()) return std::printf("MuJoCo: %s\n", sim.failure().c_str()), 1;
    lowest = std::min(lowest, sim.q()[2]);
  }
  std::printf("twist: 1 s, base height %.4f m (lowest %.4f m)\n", sim.q()[2], lowest);
  if (lowest < q0[2] - 0.05) return 1;

  // The swing-up's horizon problem in the forward-dynamics formulation, solved by Ipopt.
  const Model arm = buildChain(4, 1);
  experiments::ChainProblemSettings cs;
  cs.forward_dynamics = true;
  auto ocp = experiments::makeChainProblem(arm, VectorX::Zero(arm.nq), cs);
  IpoptNmpcSettings is;
  is.max_iter = 2000;  // a cold start (see ipopt_nmpc.hpp)
  IpoptNmpc ipopt(dynamic_cast<ForwardDynamicsOcp&>(*ocp), is);
  VectorX x = VectorX::Zero(arm.nq + arm.nv);
  x[0] = 0.3;  // tilted from upright
  const IpoptNmpcResult r = ipopt.solve(0.0, x, 0.5);
  std::printf("ipopt: %d iterations, J = %.4g\n", r.iterations, r.objective);
  return r.status == IpoptNmpcStatus::Solved ? 0 : 1;
} catch (const Error& e) {
  std::fprintf(stderr, "perturbed_twist: %s\n", e.what());
  return 2;
}
