#pragma once

// The paper's third experiment (section 4.3, docs/experiments.md): whole-body twisting of ANYmal
// standing on four point feet, C/GMRES on the inverse-dynamics formulation at 400 Hz, the
// plant simulated in MuJoCo.

#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/solvers/cgmres_solver.hpp"
#include "idmpc/spatial/fwd.hpp"

namespace idmpc::experiments {

struct TwistSettings {
  double duration = 14.0;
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
  int threads = 2;  // stage evaluations in parallel (0: hardware threads)
  bool derivatives_vjp = true;
  // Success: base height within this of base_height, feet slip less than this.
  double height_tol = 0.05, slip_tol = 0.02;
};

struct TwistRow {
  double t;
  Vec3 base_pos;
  Vec4 base_quat;  // xyzw
  double yaw, yaw_ref;
  double residual, residual_baumgarte, residual_without_baumgarte, contact_error;
  double update_ms;
  double gmres_relres;      // ||b - A Udot|| / ||b|| of the update's GMRES solve
  double plan_yaw_end;      // yaw of the plan's last configuration q_N, and its reference
  double plan_yaw_end_ref;
  double max_slip;
  int status;
};

struct TwistSummary {
  bool success = false;
  double yaw_rms_error_rad = 0.0, yaw_amplitude_rad = 0.0, max_foot_slip_m = 0.0;
  double min_base_height_m = 0.0, max_base_height_m = 0.0;
  double mean_update_ms = 0.0, median_update_ms = 0.0, p99_update_ms = 0.0, max_update_ms = 0.0;
  double mean_residual_norm = 0.0, mean_contact_error_m = 0.0;
  int updates = 0, failures = 0;
  std::string status = "ok";
  std::string initialization;  ///< the Newton-GMRES initialisation's status (solverStatusName)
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

/// The closed loop in MuJoCo; in a build without MuJoCo it throws idmpc::Error saying so.
TwistSummary runTwist(const TwistSettings& s, std::vector<TwistRow>* log, std::ostream* progress,
                      const std::string& snapshot_dir = "");

void writeTwist(const std::string& dir, const TwistSettings& s, const TwistSummary& r,
                const std::vector<TwistRow>& log);

}  // namespace idmpc::experiments
