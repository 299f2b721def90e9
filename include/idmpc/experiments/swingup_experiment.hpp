#pragma once

// The paper's first experiment (section 4.1, docs/experiments.md): swing-up of the four-link arm
// with a passive tip joint, in closed loop at 1 kHz. Two independent choices: the formulation
// (inverse or forward dynamics) and the solver (C/GMRES, the Newton real-time iteration, or the
// Ipopt baseline, which runs the ID formulation's multiple-shooting problem and the FD
// formulation by the paper's single shooting).

#include <string>
#include <vector>

#include "idmpc/experiments/settings_table.hpp"
#include "idmpc/experiments/solver_choice.hpp"
#include "idmpc/experiments/video_recording.hpp"
#include "idmpc/ocp/relaxed_barrier.hpp"
#include "idmpc/spatial/fwd.hpp"

namespace idmpc::experiments {

enum class Formulation { InverseDynamics, ForwardDynamics };
const char* formulationName(Formulation f);
/// "id" or "fd"; anything else is an idmpc::Error ("ipopt" says it is a solver now).
Formulation parseFormulation(const std::string& s);

struct SwingUpSettings {
  Formulation formulation = Formulation::InverseDynamics;
  /// C/GMRES, the Newton real-time iteration or Ipopt, on either formulation (Ipopt: the
  /// multiple-shooting problem of the ID formulation, single shooting of the FD one;
  /// docs/experiments.md, "Ipopt transcriptions").
  SolverKind solver = SolverKind::CGmres;
  int newton_iterations = 1;  // Newton iterations per update
  /// Threads for the stage evaluations (C/GMRES's residual and the Newton linearisation):
  /// 1 (the default, as the paper) or more; 0: all cores.
  int threads = 1;
  double duration = 10.0;  // s
  // Horizon and solver (docs/experiments.md).
  int N = 30;
  int kmax = 5;
  double Tf = 1.5;
  double alpha = 1.0;
  double sampling_period = 1e-3;
  double h = 1e-8;
  double zeta = 0.0;  // 0: 1 / sampling_period
  // Costs: terminal (38), stage (39), and eq. (40) for FD.
  double Qq = 1.0, Qv = 0.1, Qa = 0.005, R = 1e-4;
  // Start hanging, reference upright.
  std::vector<double> q0 = {M_PI, 0.0, 0.0, 0.0};
  // Plant: "rbd" (ABA + RK4) or "mujoco".
  std::string plant = "rbd";
  double ipopt_tol = 0.005;
  bool derivatives_vjp = true;
  // Success: within these of upright for the final `hold` seconds.
  double success_q_tol = 0.05, success_v_tol = 0.1, hold = 2.0;
  // Perturbations of the plant the controller's model does not know (either plant), off by
  // default: the tip link (link4, passive) mass_scale times as heavy, and a push of
  // push_force N along world x (in the arm's plane) at its centre of mass for push_duration s
  // from push_time.
  double mass_scale = 1.0;
  double push_force = 0.0, push_time = 6.0, push_duration = 0.1;
  /// > 0: |u_j| <= torque_limit [N m] on the actuated joints, as inequality terms of the
  /// problem (docs/inequalities.md); the plant applies the controller's torque unclipped.
  double torque_limit = 0.0;
  /// C/GMRES's relaxed barrier on that limit (docs/inequalities.md, "C/GMRES: relaxed
  /// barrier"): its weight in the stage cost and its delta [N m]. The Newton solver has its
  /// own interior point and ignores them.
  double barrier_weight = RelaxedBarrier{}.weight, barrier_delta = RelaxedBarrier{}.delta;
  /// A video of the arm (docs/video.md), off by default: a view of models/arm/arm_view.xml
  /// posed from the plant's q, whichever plant runs.
  VideoRequest video;
};

struct SwingUpRow {
  double t;
  VectorX q, v, u;
  double residual_norm_before_update;  // ||F(U, x, t)|| at the start of the update
  double update_ms;
  int status;
};

struct SwingUpSummary {
  std::string formulation;
  /// cgmres or newton; for the Ipopt baseline ipopt-multiple or ipopt-single.
  std::string solver = "cgmres";
  bool success = false;
  double time_to_upright_s = -1.0;  // first time from which it stays within tolerance
  double final_q_error = 0.0;
  double mean_update_ms = 0.0, median_update_ms = 0.0, p99_update_ms = 0.0, max_update_ms = 0.0;
  double mean_residual_norm_before_update = 0.0;  // over the updates that succeeded
  int updates = 0;   // successful updates (the timing statistics are over these)
  int failures = 0;  // control periods with a failure status
  std::string status;  // "ok" or the first failure
  /// The Newton-GMRES initialisation's status (solverStatusName; "-" for Ipopt). A run whose
  /// initialisation did not converge is reported so, whatever the closed loop did after.
  std::string initialization = "-";
  /// The largest |u_j| the plant applied over the run (after its saturation at the effort
  /// limits), and (--torque-limit, either solver) planned at any
  /// stage of any update's plan (-1: not recorded).
  double peak_applied_torque = 0.0, peak_planned_torque = -1.0;
  VideoRecord video;  ///< what was written of the video, if one was asked
};

/// Every setting of the swing-up with its key, flag, name, help and range (settings_table.hpp).
const SettingsTable<SwingUpSettings>& swingUpSettingsTable();

/// Runs the closed loop. `progress` (may be null) gets a line now and then.
SwingUpSummary runSwingUp(const SwingUpSettings& s, std::vector<SwingUpRow>* log,
                          std::ostream* progress);

/// Writes DIR/log.csv and DIR/summary.json.
void writeSwingUp(const std::string& dir, const SwingUpSettings& s, const SwingUpSummary& summary,
                  const std::vector<SwingUpRow>& log);

}  // namespace idmpc::experiments
