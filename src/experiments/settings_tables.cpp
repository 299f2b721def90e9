// The experiments' settings, each declared once (experiments/settings_table.hpp): the command
// line, YAML files, validate() and summary.json read these tables. What relates two settings
// is checked in settings_checks.cpp.

#include "idmpc/experiments/sweep_experiment.hpp"
#include "idmpc/experiments/swingup_experiment.hpp"
#include "idmpc/experiments/twist_experiment.hpp"
#include "idmpc/experiments/walk_experiment.hpp"

namespace idmpc::experiments {

namespace {

// The horizon and C/GMRES settings the chain experiments and the twist share.
template <class S>
SettingsTable<S> horizonSettings() {
  return {
      {"N", "--N", "N", "horizon stages", field(&S::N), in(1, 10000)},
      {"kmax", "--kmax", "kmax", "GMRES iterations per update", field(&S::kmax), in(1, 100000)},
      {"Tf", "--Tf", "Tf", "final horizon length [s]", field(&S::Tf), above(0.0, 1e3)},
      {"alpha", "--alpha", "alpha", "horizon growth rate [1/s]", field(&S::alpha), above(0.0, 1e6)},
      {"sampling_period", "--dt", "the sampling period", "sampling period [s]", field(&S::sampling_period),
       above(0.0, 1.0)},
      {"h", "--h", "h (the forward-difference step)", "forward-difference step", field(&S::h), above(0.0, 1e-2)},
  };
}

// The chain experiments' cost weights (38)-(40).
template <class S>
SettingsTable<S> chainWeightSettings() {
  return {
      {"Qq", "--Qq", "Qq", "configuration weight", field(&S::Qq), in(0.0, 1e12)},
      {"Qv", "--Qv", "Qv", "velocity weight", field(&S::Qv), in(0.0, 1e12)},
      {"Qa", "--Qa", "Qa", "acceleration weight", field(&S::Qa), in(0.0, 1e12)},
      {"R", "--R", "R", "torque weight", field(&S::R), in(0.0, 1e12)},
  };
}

// The parts in order, as one table.
template <class S>
SettingsTable<S> join(std::initializer_list<SettingsTable<S>> parts) {
  SettingsTable<S> table;
  for (const SettingsTable<S>& part : parts) table.insert(table.end(), part.begin(), part.end());
  return table;
}

}  // namespace

const SettingsTable<SwingUpSettings>& swingUpSettingsTable() {
  using S = SwingUpSettings;
  static const SettingsTable<S> table = join<S>({{
      {"formulation", "--formulation", "the formulation", "id (inverse dynamics) or fd (forward dynamics)",
       choice(&S::formulation, formulationName, parseFormulation)},
      {"solver", "--solver", "the solver",
       "cgmres, newton (the Newton real-time iteration) or ipopt (the baseline: multiple shooting with "
       "--formulation id, the paper's single shooting with fd)",
       choice(&S::solver, solverKindName, parseSolverKind)},
      {"newton_iterations", "--newton-iterations", "newton_iterations (per update)",
       "Newton iterations per update (--solver newton)", field(&S::newton_iterations), in(1, 1000)},
      {"threads", "--threads", "threads", "threads for the stage evaluations (0: all cores)", field(&S::threads),
       in(0, 1e6)},
      {"duration", "--duration", "the duration", "simulated time [s]", field(&S::duration), above(0.0, 1e6)},
  }, horizonSettings<S>(), {
      {"zeta", "--zeta", "zeta", "continuation stabilisation (0: 1/dt)", field(&S::zeta), in(0.0, 1e9)},
  }, chainWeightSettings<S>(), {
      {"q0", "--q0", "an entry of q0", "initial configuration (4 angles from upright)", field(&S::q0),
       in(-1e3, 1e3)},
      {"ipopt_tol", "--ipopt-tol", "ipopt_tol", "Ipopt tolerance", field(&S::ipopt_tol), above(0.0, 1e6)},
      {"derivatives", "--derivatives", "the derivatives", "vjp or matrix",
       namedFlag(&S::derivatives_vjp, "swingup: --derivatives", "vjp", "matrix")},
      {"plant", "--plant", "the plant", "rbd (ABA + RK4) or mujoco", field(&S::plant)},
      {"mass_scale", "--mass-scale", "the tip link's mass scale",
       "the simulated tip link's mass times this (the controller's model keeps 1)", field(&S::mass_scale),
       above(0.0, 10.0)},
      {"push", "--push", "the push force", "push on the tip link along x [N] for 0.1 s", field(&S::push_force),
       in(-1e4, 1e4)},
      {"push_time", "--push-time", "the push time", "start of the push [s]", field(&S::push_time), in(0.0, 1e6)},
      {"torque_limit", "--torque-limit", "the torque limit",
       "|u| <= this on the actuated joints [N m], enforced by the solver (0: none)", field(&S::torque_limit),
       in(0.0, 1e4)},
      {"barrier_weight", "--barrier-weight", "the relaxed barrier's weight",
       "C/GMRES: the relaxed barrier's weight on the torque limit in the stage cost", field(&S::barrier_weight),
       above(0.0, 1e6)},
      {"barrier_delta", "--barrier-delta", "the relaxed barrier's delta",
       "C/GMRES: below this margin to the limit [N m] the barrier is quadratic", field(&S::barrier_delta),
       above(0.0, 1e4)},
      {"video_fps", "--video-fps", "the video's frame rate",
       "--video: target frame rate (a frame every round(1/(fps dt)) periods, played in real time)",
       field(&S::video, &VideoRequest::fps), above(0.0, 1000.0)},
  }});
  return table;
}

const SettingsTable<SweepSettings>& sweepSettingsTable() {
  using S = SweepSettings;
  static const SettingsTable<S> table = join<S>({{
      {"duration", "--duration", "the duration per cell", "simulated time per cell [s]", field(&S::duration),
       above(0.0, 1e6)},
      {"derivatives", "--derivatives", "the derivatives", "vjp or matrix",
       namedFlag(&S::derivatives_vjp, "sweep: --derivatives", "vjp", "matrix")},
      {"joints", "--joints", "an nJ value", "the nJ values", field(&S::joints), in(1, 256)},
      {"passive", "--passive", "an nP value", "the nP values", field(&S::passive), in(0, 255)},
  }, horizonSettings<S>(), chainWeightSettings<S>()});
  return table;
}

const SettingsTable<TwistSettings>& twistSettingsTable() {
  using S = TwistSettings;
  static const SettingsTable<S> table = join<S>({{
      {"duration", "--duration", "the duration", "simulated time [s]", field(&S::duration), above(0.0, 1e6)},
      {"solver", "--solver", "the solver", "cgmres or newton (the Newton real-time iteration)",
       choice(&S::solver, solverKindName, parseSolverKind)},
      {"newton_iterations", "--newton-iterations", "newton_iterations (per update)",
       "Newton iterations per update (--solver newton)", field(&S::newton_iterations), in(1, 1000)},
  }, horizonSettings<S>(), {
      {"terminal_weight", "--terminal-weight", "the terminal weight",
       "terminal cost = the stage cost's q and v terms times this", field(&S::terminal_weight), in(0.0, 1e6)},
      {"terminal_ramp", "--terminal-ramp", "the terminal ramp",
       "the terminal cost grows with the horizon up to this length [s] (0: off)", field(&S::terminal_ramp),
       in(0.0, 1e3)},
      {"k_v", "--kv", "k_v", "Baumgarte velocity gain", field(&S::k_v), in(0.0, 1e6)},
      {"k_q", "--kq", "k_q", "Baumgarte position gain", field(&S::k_q), in(0.0, 1e9)},
      {"sim_timestep", "--sim-dt", "the MuJoCo time step", "MuJoCo time step [s]", field(&S::sim_timestep),
       above(0.0, 5e-4)},
      {"yaw_amplitude", "--yaw-amplitude", "the yaw amplitude", "yaw amplitude [rad]", field(&S::yaw_amplitude),
       in(-1.5, 1.5)},
      {"threads", "--threads", "threads", "threads for the stage evaluations (0: all cores)", field(&S::threads),
       in(0, 1e6)},
      {"derivatives", "--derivatives", "the derivatives", "vjp or matrix",
       namedFlag(&S::derivatives_vjp, "twist: --derivatives", "vjp", "matrix")},
      {"delay", "--delay", "the measurement delay (control periods)", "measurement delay [control periods]",
       field(&S::measurement, &MeasurementSettings::delay_periods), in(0, 1000)},
      {"mass_scale", "--mass-scale", "the base mass scale",
       "the simulated base's mass times this (the controller's model keeps 1)", field(&S::mass_scale),
       above(0.0, 10.0)},
      {"push", "--push", "the push force", "lateral push on the base [N] for 0.1 s", field(&S::push_force),
       in(-1e4, 1e4)},
      {"push_time", "--push-time", "the push time", "start of the push [s]", field(&S::push_time), in(0.0, 1e6)},
      {"push_duration", "--push-duration", "the push duration", "length of the push [s]", field(&S::push_duration),
       in(0.0, 1e6)},
      {"friction_mu", "--mu", "the friction coefficient", "friction coefficient of the cones (--inequalities)",
       field(&S::friction_mu), above(0.0, 10.0)},
      {"height_integral_gain", "--height-gain", "the height integral gain",
       "integral action on the base height [N/(m s)] (0: off)", field(&S::height_integral_gain), in(0.0, 1e6)},
      {"height_integral_limit", "--height-limit", "the height integral limit",
       "bound of the integral action's extra weight [N]", field(&S::height_integral_limit), in(0.0, 1e4)},
      {"video_fps", "--video-fps", "the video's frame rate",
       "--video: target frame rate (a frame every round(1/(fps dt)) periods, played in real time)",
       field(&S::video, &VideoRequest::fps), above(0.0, 1000.0)},
  }});
  return table;
}

namespace {

// The walk's command and run.
SettingsTable<WalkSettings> walkRunSettings() {
  using S = WalkSettings;
  return {
      {"gait", "--gait", "the gait", "trot, crawl, pace or stand", choice(&S::gait, gaitKindName, parseGaitKind)},
      {"solver", "--solver", "the solver", "newton (the only solver of the walk)",
       choice(&S::solver, solverKindName, parseSolverKind)},
      {"vx", "--vx", "the forward velocity", "commanded forward velocity (heading frame) [m/s]", field(&S::vx),
       in(-1.5, 1.5)},
      {"vy", "--vy", "the lateral velocity", "commanded lateral velocity (heading frame) [m/s]", field(&S::vy),
       in(-1.5, 1.5)},
      {"yaw_rate", "--yaw-rate", "the yaw rate", "commanded yaw rate [rad/s]", field(&S::yaw_rate), in(-2.0, 2.0)},
      {"duration", "--duration", "the duration", "simulated time [s]", field(&S::duration), above(0.0, 1e6)},
      {"stand_time", "--stand-time", "the standing time",
       "standing on four feet before the gait starts (the command then ramps in over 1 s) [s]", field(&S::stand_time),
       in(0.0, 1e6)},
  };
}

// The walk's problem and its solver.
SettingsTable<WalkSettings> walkProblemSettings() {
  using S = WalkSettings;
  return {
      {"newton_iterations", "--newton-iterations", "newton_iterations (per update)", "Newton iterations per update",
       field(&S::newton_iterations), in(1, 1000)},
      {"N", "--N", "N (the horizon's stages)", "horizon stages", field(&S::N), in(1, 10000)},
      {"T", "--T", "the horizon T", "horizon length [s]", field(&S::T), above(0.0, 1e3)},
      {"sampling_period", "--dt", "the sampling period", "sampling period [s]", field(&S::sampling_period),
       above(0.0, 1.0)},
      {"sim_timestep", "--sim-dt", "the MuJoCo time step", "MuJoCo time step [s]", field(&S::sim_timestep),
       above(0.0, 5e-4)},
      {"period", "--period", "the gait period", "gait period [s] (0: the gait's own)",
       field(&S::period), in(0.0, 100.0)},
      {"duty", "--duty", "the duty factor",
       "duty factor, the stance fraction of a cycle (0: the gait's own)", field(&S::duty), in(0.0, 1.0)},
      {"swing_height", "--swing-height", "the swing height", "apex of the swing curve [m]", field(&S::swing_height),
       in(0.0, 1.0)},
      {"raibert_gain", "--raibert-gain", "the Raibert gain", "foothold += gain (v_measured - v_command) [s]",
       field(&S::raibert_gain), in(0.0, 10.0)},
      {"swing_weight", "--swing-weight", "the swing weight", "weight of the swing feet's tracking",
       field(&S::swing_weight), in(0.0, 1e12)},
      {"terminal_weight", "--terminal-weight", "the terminal weight", "terminal cost weight",
       field(&S::terminal_weight), in(0.0, 1e6)},
      {"base_height", "--base-height", "the base height", "reference base height [m]", field(&S::base_height),
       above(0.0, 2.0)},
      {"k_v", "--kv", "k_v", "Baumgarte velocity gain", field(&S::k_v), in(0.0, 1e6)},
      {"k_q", "--kq", "k_q", "Baumgarte position gain", field(&S::k_q), in(0.0, 1e9)},
      {"friction_mu", "--mu", "the friction coefficient", "friction coefficient of the cones", field(&S::friction_mu),
       above(0.0, 10.0)},
      {"threads", "--threads", "threads", "threads for the stage evaluations (0: all cores)",
       field(&S::threads), in(0, 1e6)},
      {"push", "--push", "the push force", "lateral (world y) push on the base [N]", field(&S::push_force),
       in(-1e4, 1e4)},
      {"push_time", "--push-time", "the push time", "start of the push [s]", field(&S::push_time), in(0.0, 1e6)},
      {"push_duration", "--push-duration", "the push duration", "length of the push [s]", field(&S::push_duration),
       in(0.0, 1e6)},
      {"height_integral_gain", "--height-gain", "the height integral gain",
       "integral action on the base height [N/(m s)] (0: off)", field(&S::height_integral_gain), in(0.0, 1e6)},
      {"height_integral_limit", "--height-limit", "the height integral limit",
       "bound of the integral action's extra weight [N]", field(&S::height_integral_limit), in(0.0, 1e4)},
  };
}

// The walk's success criteria and its video.
SettingsTable<WalkSettings> walkSuccessSettings() {
  using S = WalkSettings;
  return {
      {"min_height", "--min-height", "the minimum base height", "success: the base stays above this [m]",
       field(&S::min_height), above(0.0, 2.0)},
      {"velocity_tol", "--velocity-tol", "the velocity tolerance",
       "success: relative error of the mean velocity and yaw rate", field(&S::velocity_tol), above(0.0, 1e3)},
      {"velocity_floor", "--velocity-floor", "the velocity floor",
       "success: the mean velocities' error may always reach this [m/s]", field(&S::velocity_floor),
       above(0.0, 10.0)},
      {"yaw_rate_floor", "--yaw-rate-floor", "the yaw rate floor",
       "success: the mean yaw rate's error may always reach this [rad/s]", field(&S::yaw_rate_floor),
       above(0.0, 10.0)},
      {"drift_tol", "--drift-tol", "the lateral drift tolerance", "success: largest lateral drift [m]",
       field(&S::drift_tol), above(0.0, 1e3)},
      {"slip_tol", "--slip-tol", "the slip tolerance", "success: largest stance-foot slip [m]", field(&S::slip_tol),
       above(0.0, 1e3)},
      {"cone_tol", "--cone-tol", "the cone tolerance", "success: how far a plan's force may leave its cone [N]",
       field(&S::cone_tol), above(0.0, 1e6)},
      {"video_fps", "--video-fps", "the video's frame rate",
       "--video: target frame rate (a frame every round(1/(fps dt)) periods, played in real time)",
       field(&S::video, &VideoRequest::fps), above(0.0, 1000.0)},
  };
}

}  // namespace

const SettingsTable<WalkSettings>& walkSettingsTable() {
  static const SettingsTable<WalkSettings> table = join<WalkSettings>(
      {walkRunSettings(), walkProblemSettings(), walkSuccessSettings()});
  return table;
}

}  // namespace idmpc::experiments
