#pragma once

// ANYmal walking (docs/walking.md): whole-body NMPC on the inverse-dynamics formulation
// through contact switches, a gait filling the contact schedule of every update, swing feet
// on reference curves to Raibert-type footholds, the touch-down constraint at each landing
// stage, Newton's real-time iteration with a Riccati recursion at 400 Hz, the plant
// simulated in MuJoCo.

#include <array>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "idmpc/experiments/settings_table.hpp"
#include "idmpc/experiments/solver_choice.hpp"
#include "idmpc/experiments/video_recording.hpp"
#include "idmpc/ocp/gait.hpp"
#include "idmpc/spatial/fwd.hpp"

namespace idmpc::experiments {

struct WalkSettings {
  GaitKind gait = GaitKind::Trot;
  /// Gait period [s] and duty factor; 0 takes the gait's own (Gait::standard).
  double period = 0.0, duty = 0.0;
  /// The command: forward and lateral velocity in the heading frame [m/s], yaw rate [rad/s].
  double vx = 0.0, vy = 0.0, yaw_rate = 0.0;
  double duration = 10.0;
  /// Standing on four feet before the gait starts [s]; the command then ramps in over 1 s.
  double stand_time = 0.5;
  SolverKind solver = SolverKind::Newton;  // Newton only: the touch-down rows are Newton's
  int newton_iterations = 1;
  int N = 15;
  double T = 0.3;  // the fixed horizon [s]
  double sampling_period = 2.5e-3, sim_timestep = 5e-4;
  double k_v = 20.0, k_q = 400.0;  // Baumgarte
  double base_height = 0.48;
  double swing_height = 0.08;   // apex of the swing curve above the ground [m]
  double raibert_gain = 0.1;    // foothold += gain (v_measured - v_command) [s]
  double swing_weight = 1e5;    // the swing feet's frame-translation cost
  double terminal_weight = 10.0;
  double friction_mu = 0.6;
  bool inequalities = true;  // friction cones, unilateral forces, torque limits
  int threads = 2;
  double push_force = 0.0;   // N, a lateral (world y) push on the base ...
  double push_time = 3.0, push_duration = 0.1;
  double height_integral_gain = 1000.0, height_integral_limit = 150.0;
  // Success: the base above min_height and no base contact; each of the mean forward and
  // lateral velocity and yaw rate over the last half of the run within
  // max(velocity_tol |command|, floor) of its command (velocityWithinTolerance; the floor is
  // velocity_floor [m/s] or yaw_rate_floor [rad/s]); lateral drift below drift_tol; no stance
  // foot slipping more than slip_tol; every plan's force in its cone (to cone_tol N).
  double min_height = 0.35, velocity_tol = 0.1, drift_tol = 0.1, slip_tol = 0.02, cone_tol = 1e-6;
  double velocity_floor = 0.02, yaw_rate_floor = 0.02;
  VideoRequest video;
};

/// Every setting of the walk with its key, flag, name, help and range (settings_table.hpp).
const SettingsTable<WalkSettings>& walkSettingsTable();

/// One control period.
struct WalkRow {
  double t;
  Vec3 base_pos;
  Vec4 base_quat;  // xyzw
  double yaw;
  Vec3 v_heading;  // base velocity in the heading (yaw) frame: forward, lateral, vertical
  double yaw_rate;
  double cmd_vx, cmd_vy, cmd_yaw_rate;  // the command at t (ramped in over 1 s after stand_time)
  std::array<double, 4> foot_z;         // LF, LH, RF, RH foot heights [m]
  std::array<int, 4> stance;            // the gait's stance flags at t
  std::array<Vec3, 4> force;            // the plan's f_0 per foot (world, N)
  double min_cone_margin;               // smallest cone row of f_0 (N; +inf without cones)
  double update_ms;
  int iterations;
  int status;
};

/// The horizontal slip of one stance phase of one foot: its largest distance from where it
/// landed, while the gait held it in stance.
struct StanceSlip {
  int foot;
  double t_start, t_end, slip_m;
};

struct WalkSummary {
  bool success = false;
  std::string status = "ok";
  std::string initialization;
  double cmd_vx = 0.0, cmd_vy = 0.0, cmd_yaw_rate = 0.0;
  /// Means over the last half of the run (heading frame).
  double mean_vx = 0.0, mean_vy = 0.0, mean_yaw_rate = 0.0;
  /// |mean - cmd| / |cmd| (0 without a command).
  double vx_error_rel = 0.0, vy_error_rel = 0.0, yaw_rate_error_rel = 0.0;
  /// |mean - cmd| [m/s, rad/s], which the success bar checks (velocityWithinTolerance).
  double vx_error = 0.0, vy_error = 0.0, yaw_rate_error = 0.0;
  /// Largest distance of the base across the commanded path from the start (the ramped
  /// command integrated), or from the start for a turn on the spot.
  double lateral_drift_m = 0.0;
  double distance_m = 0.0;        // base travel in the plane
  double min_base_height_m = 0.0;
  bool base_contact = false;      // the MJCF's base box reaching the floor (only the feet collide)
  double max_slip_m = 0.0;
  std::vector<StanceSlip> slips;
  double min_plan_contact_margin = std::numeric_limits<double>::infinity();
  double min_plan_torque_margin = std::numeric_limits<double>::infinity();
  /// The largest |tau| the controller commanded on an actuated joint, and the largest the
  /// plant applied after saturating at the URDF's effort limits (Plant::setEffortLimit).
  double max_commanded_torque_nm = 0.0;
  double max_applied_torque_nm = 0.0;
  double mean_update_ms = 0.0, median_update_ms = 0.0, p99_update_ms = 0.0, max_update_ms = 0.0;
  double mean_residual_norm_before_update = 0.0;
  int updates = 0, failures = 0;
  VideoRecord video;
};

/// The velocity bar of a walk's success (docs/walking.md, "Success"): true when the mean
/// forward and lateral velocity are each within max(velocity_tol |command|, velocity_floor)
/// of their commands and the mean yaw rate within max(velocity_tol |command|, yaw_rate_floor)
/// of its own. The floor checks a zero command and a tiny one alike.
bool velocityWithinTolerance(const WalkSettings& s, double mean_vx, double mean_vy,
                             double mean_yaw_rate);

/// The closed loop in MuJoCo (idmpc::Error in a build without it).
WalkSummary runWalk(const WalkSettings& s, std::vector<WalkRow>* log, std::ostream* progress);

/// log.csv and summary.json into dir.
void writeWalk(const std::string& dir, const WalkSettings& s, const WalkSummary& r,
               const std::vector<WalkRow>& log);

/// idmpc::Error naming the first setting out of range.
void validate(const WalkSettings& s);

}  // namespace idmpc::experiments
