#pragma once

// The paper's third experiment (section 4.3, docs/experiments.md): whole-body twisting of ANYmal
// standing on four point feet, C/GMRES on the inverse-dynamics formulation at 400 Hz, the
// plant simulated in MuJoCo.

#include <limits>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/sim/measurement.hpp"
#include "idmpc/solvers/cgmres_solver.hpp"
#include "idmpc/experiments/settings_table.hpp"
#include "idmpc/experiments/solver_choice.hpp"
#include "idmpc/experiments/video_recording.hpp"
#include "idmpc/spatial/fwd.hpp"

namespace idmpc {
class MujocoSim;
}  // namespace idmpc

namespace idmpc::experiments {

struct TwistSettings {
  double duration = 14.0;
  /// C/GMRES (the paper's), or the Newton real-time iteration on the same problem with the
  /// fixed horizon Tf (docs/newton.md).
  SolverKind solver = SolverKind::CGmres;
  int newton_iterations = 1;  // Newton iterations per update
  int N = 20;
  int kmax = 400;
  double Tf = 0.2, alpha = 0.3, sampling_period = 2.5e-3, h = 1e-8;
  double k_v = 20.0, k_q = 400.0;
  double sim_timestep = 5e-4;
  // Yaw reference (42): amplitude, start, length, period.
  double yaw_amplitude = 0.12, t1 = 2.0, t2 = 10.0, period = 5.0;
  double base_height = 0.48;
  // The paper gives no terminal cost for this experiment: phi is the stage cost's
  // configuration and velocity terms (44) with their weights times this factor. With 1 the
  // yaw lags the reference (Table 3's acceleration weights let a horizon of 0.09-0.2 s
  // correct only about a tenth of a yaw error: yaw RMS 0.028 rad); 10 tracks it (README);
  // 40 loses the solution at the start, where the horizon is still short.
  double terminal_weight = 10.0;
  /// The terminal cost grows with the horizon up to this length (InverseDynamicsOcpSettings::
  /// terminal_ramp): without it, the first control periods (T(t) of eq. (37) near 0) act as
  /// a velocity feedback too stiff for 400 Hz, and measurement noise makes the loop diverge.
  double terminal_ramp = 0.02;
  int threads = 2;  // stage evaluations in parallel (0: hardware threads)
  /// Inequality terms (docs/inequalities.md): per foot a friction cone of friction_mu (the
  /// inscribed 4-face pyramid) and a unilateral normal force, and the model's torque limits.
  bool inequalities = false;
  double friction_mu = 0.6;
  bool derivatives_vjp = true;
  // Success: base height within this of base_height, feet slip less than this.
  double height_tol = 0.05, slip_tol = 0.02;
  /// ... and, with inequality terms, no plan's contact force outside its cone by more than this [N].
  double cone_tol = 1e-6;

  // Perturbations the controller's model does not know (docs/experiments.md, "Perturbed
  // twists"), all off by default.
  MeasurementSettings measurement;  ///< sensor noise and delay (the control periods' states)
  double mass_scale = 1.0;          ///< the plant's base mass and inertia times this
  double push_force = 0.0;          ///< N, a lateral (world y) push on the base ...
  double push_time = 3.0, push_duration = 0.1;  ///< ... from push_time for push_duration s
  /// Integral action on the base height: the problem is told of a vertical force on the base
  /// (InverseDynamicsOcp::setDisturbance) of height_integral_gain * integral of (base_height -
  /// measured height) dt [N / (m s)], at most height_integral_limit [N] either way; 0 turns
  /// it off. It stands for the weight the model lacks (docs/experiments.md).
  double height_integral_gain = 1000.0, height_integral_limit = 150.0;
  /// Safe torque at the standing configuration (gravity and a quarter of the weight on each
  /// foot) instead of zero, and ANYmal's effort limits as the torque bound.
  bool bound_torque = true;
  /// A video of the MuJoCo plant (docs/video.md), off by default.
  VideoRequest video;
};

/// Every setting of the twist with its key, flag, name, help and range (settings_table.hpp).
const SettingsTable<TwistSettings>& twistSettingsTable();

struct TwistRow {
  double t;
  Vec3 base_pos;
  Vec4 base_quat;  // xyzw
  double yaw, yaw_ref;
  // F(U, x, t) at the start of the update (U the solution it started from, x the measured
  // state; ControlOutput::residual_norm): ||F||, the norm of its Baumgarte rows (20), of the
  // other rows, and that plan's original contact error sqrt(sum_i ||psi_i||^2).
  double residual_norm_before_update, residual_baumgarte_before_update,
      residual_without_baumgarte_before_update, contact_error_before_update;
  double update_ms;
  double gmres_relres;      // ||b - A Udot|| / ||b|| of the update's GMRES solve
  double plan_yaw_end;      // yaw of that plan's last configuration q_N, and its reference
  double plan_yaw_end_ref;
  double max_slip;
  int status;
};

struct TwistSummary {
  bool success = false;
  double yaw_rms_error_rad = 0.0, yaw_amplitude_rad = 0.0, max_foot_slip_m = 0.0;
  double min_base_height_m = 0.0, max_base_height_m = 0.0;
  double mean_update_ms = 0.0, median_update_ms = 0.0, p99_update_ms = 0.0, max_update_ms = 0.0;
  /// Means over the updates that succeeded (ControlOutput::residual_norm) and over all periods.
  double mean_residual_norm_before_update = 0.0, mean_contact_error_before_update_m = 0.0;
  double final_base_height_m = 0.0;       ///< at the end of the run
  double steady_height_error_m = 0.0;     ///< mean |height - base_height| over the last second
  /// The largest |tau| the controller commanded on an actuated joint, and the largest the
  /// plant applied after saturating at the URDF's effort limits (Plant::setEffortLimit).
  double max_commanded_torque_nm = 0.0;
  double max_applied_torque_nm = 0.0;
  int torque_limit_periods = 0;           ///< periods whose plan exceeded the torque bound
  double extra_weight_n = 0.0;            ///< the integral action's final estimate
  /// With inequality terms (Newton): the smallest value over every update's plan, every stage,
  /// of the contact rows (friction cones and normal forces, N) and of the torque-limit rows
  /// (N m); +inf when not recorded. A plan inside its cones has the first >= 0.
  double min_plan_contact_margin = std::numeric_limits<double>::infinity();
  double min_plan_torque_margin = std::numeric_limits<double>::infinity();
  int updates = 0, failures = 0;
  std::string status = "ok";
  std::string initialization;  ///< the Newton-GMRES initialisation's status (solverStatusName)
  VideoRecord video;  ///< what was written of the video, if one was asked
};

/// theta_ref(t) and its derivative (42), (43).
double yawReference(const TwistSettings& s, double t, double* rate = nullptr);

/// Table 3's standing configuration of ANYmal, the base at `height`.
VectorX twistStandingConfiguration(const Model& model, double height);

/// The experiment's optimal control problem and solver settings, the feet held where they are
/// at q0 (the model must outlive the problem).
struct TwistProblem {
  std::unique_ptr<InverseDynamicsOcp> ocp;
  CGmresSettings solver;  // the paper's C/GMRES settings
  VectorX U0;             // at rest, a quarter of the weight on each foot
  std::vector<Vec3> feet; // the contact references p_ref
};
TwistProblem makeTwistProblem(const Model& model, const TwistSettings& s, const VectorX& q0);

/// The single-shooting guess at rest: every acceleration zero, the weight shared equally by the
/// problem's contacts at every stage (vertical forces).
VectorX restingGuess(const Model& model, const InverseDynamicsOcp& ocp);

/// The generalized torque (nv, zero on the free-flyer) that holds ANYmal at rest at q with a
/// quarter of its weight on each foot: the twist's safe torque.
VectorX standingTorque(const Model& model, const VectorX& q);

/// The twist's start: `sim` reset to the standing configuration at s.base_height with the foot
/// spheres on the floor, held for 0.5 s by the standing torque plus a joint PD while MuJoCo's
/// soft contacts settle, then reset at rest there. Returns that configuration. (Only in a build
/// with MuJoCo.)
VectorX settleOnFeet(const Model& model, const TwistSettings& s, MujocoSim& sim);

/// The closed loop in MuJoCo; in a build without MuJoCo it throws idmpc::Error saying so.
TwistSummary runTwist(const TwistSettings& s, std::vector<TwistRow>* log, std::ostream* progress,
                      const std::string& snapshot_dir = "");

void writeTwist(const std::string& dir, const TwistSettings& s, const TwistSummary& r,
                const std::vector<TwistRow>& log);

}  // namespace idmpc::experiments
